"""Lockstep bookkeeping of the simulator: who answered which step, and what was wrong (no rclpy).

Rules (the topic contract): step k advances when every attached robot has answered step k
with a WheelCommand of the same `step`, or when the step timeout has passed; a robot that has
not answered by then is stalled for that step (zero wheels). An answer for another step is
stale and rejected; a non-finite wheel value is rejected (that robot's wheels are zero for the
step); a value outside [-1, 1] is clamped. Every case is counted per robot.
"""
from __future__ import annotations

import math
from enum import Enum

import numpy as np


class Answer(Enum):
    ACCEPTED = "accepted"
    CLAMPED = "clamped"
    REJECTED_NONFINITE = "rejected_nonfinite"
    REJECTED_STALE = "rejected_stale"
    REJECTED_ROBOT = "rejected_robot"
    DUPLICATE = "duplicate"
    IGNORED = "ignored"


class Lockstep:
    """One trial's lockstep state for R robots."""

    def __init__(self, robots: int, attached=None):
        self.robots = int(robots)
        self.attached = np.ones(self.robots, dtype=bool) if attached is None else np.array(
            attached, dtype=bool)
        self.stalled_steps = np.zeros(self.robots, dtype=np.int64)
        self.rejected_commands = np.zeros(self.robots, dtype=np.int64)
        self.clamped_commands = np.zeros(self.robots, dtype=np.int64)
        self.consecutive_stalls = np.zeros(self.robots, dtype=np.int64)
        self.wheels = np.zeros((self.robots, 2))
        self.answered = np.zeros(self.robots, dtype=bool)
        self.resent = np.zeros(self.robots, dtype=bool)
        self._resent_previous = np.zeros(self.robots, dtype=bool)
        self.step = -1

    def begin(self, step: int) -> None:
        """Start waiting for the answers to `step`."""
        self._resent_previous[:] = self.resent
        self.resent[:] = False
        self.step = int(step)
        self.wheels[:] = 0.0
        self.answered[:] = ~self.attached
        self.stalled_steps[~self.attached] += 1

    @property
    def complete(self) -> bool:
        """Return whether every attached robot has answered the current step."""
        return bool(self.answered.all())

    def waiting(self) -> list[int]:
        """Return the robots that have not answered the current step."""
        return [int(r) for r in np.flatnonzero(~self.answered)]

    def offer(self, robot: int, step: int, left: float, right: float) -> Answer:
        """Take one WheelCommand; return what was done with it."""
        if self.step < 0:
            return Answer.IGNORED
        if not 0 <= robot < self.robots:
            return Answer.REJECTED_ROBOT
        if step != self.step:
            if step == self.step - 1 and self._resent_previous[robot]:
                return Answer.DUPLICATE  # the answer to a re-sent message, arriving late
            self.rejected_commands[robot] += 1
            return Answer.REJECTED_STALE
        if self.answered[robot]:
            return Answer.DUPLICATE
        self.answered[robot] = True
        self.consecutive_stalls[robot] = 0
        if not (math.isfinite(left) and math.isfinite(right)):
            self.rejected_commands[robot] += 1
            return Answer.REJECTED_NONFINITE
        answer = Answer.ACCEPTED
        if not (-1.0 <= left <= 1.0 and -1.0 <= right <= 1.0):
            self.clamped_commands[robot] += 1
            left, right = min(max(left, -1.0), 1.0), min(max(right, -1.0), 1.0)
            answer = Answer.CLAMPED
        self.wheels[robot, 0], self.wheels[robot, 1] = left, right
        return answer

    def mark_resent(self, robots) -> None:
        """Note that the current step's sensors were published again to `robots`."""
        self.resent[list(robots)] = True

    def time_out(self) -> list[int]:
        """Stall every robot that has not answered (zero wheels); return them."""
        late = self.waiting()
        for r in late:
            self.stalled_steps[r] += 1
            self.consecutive_stalls[r] += 1
            self.answered[r] = True
        return late
