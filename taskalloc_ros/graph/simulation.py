"""The simulator node's state, without ROS: trials rebuilt from seed tuples, stepped in lockstep.

`SimulatorState` owns the core's `Trial` and the `Lockstep` bookkeeping; the node only moves
messages in and out. A trial's draws come from the seed tuple
(run_seed, stream, generation, draw_sequence, trial_index), exactly as the batch engine draws
them, which is what makes the graph's records equal to the engine's.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..core.config import Config
from ..core.model import Model
from ..core.randomness import draw_trial, trial_rng
from ..core.trial import ENVIRONMENTS, Trial, TrialRecord
from .lockstep import Lockstep


@dataclass(frozen=True)
class TrialSpec:
    """What the manager asks for (the fields of StartTrial.srv)."""

    request_id: str
    run_seed: int
    stream: int
    generation: int
    draw_sequence: int
    group_index: int
    sequence_index: int
    trial_index: int
    environment: str
    reposition: bool


@dataclass
class FinishedTrial:
    """A finished (or faulted) trial: the core's record and the lockstep counters."""

    spec: TrialSpec
    record: TrialRecord
    faulted: bool
    fault_reason: str
    stalled_steps: np.ndarray
    rejected_commands: np.ndarray
    clamped_commands: np.ndarray


class SimulatorState:
    """Trials one after the other; robots keep their poses between trials unless re-placed."""

    def __init__(self, cfg: Config, robots: int | None = None):
        self.cfg = cfg
        self.robots = int(robots or cfg["trial"]["robots"])
        self.model = Model.from_config(cfg)
        self.max_stalled = int(cfg["graph"]["max_stalled_steps"])
        self.trial_class = Trial
        if cfg["graph"]["compiled"]:
            from .compiled import CompiledTrial, warm_up

            warm_up()
            self.trial_class = CompiledTrial
        self.poses: np.ndarray | None = None  # where the robots are between trials
        self.trial: Trial | None = None
        self.spec: TrialSpec | None = None
        self.lockstep: Lockstep | None = None
        self.clock_steps = 0  # cycles simulated since start (sim time = clock_steps * cycle_s)

    @property
    def running(self) -> bool:
        return self.trial is not None

    def check_spec(self, spec: TrialSpec) -> str:
        """Return why `spec` cannot start now ('' if it can)."""
        if self.running:
            return "a trial is running (call simulator/reset first)"
        if spec.environment not in ENVIRONMENTS:
            return f"environment must be 'A' or 'B', got {spec.environment!r}"
        if not spec.reposition and self.poses is None:
            return "reposition=false but the robots have no poses yet (place them or reposition)"
        return ""

    def start(self, spec: TrialSpec, attached) -> None:
        """Build the trial of `spec` (draws from its seed tuple) and wait for step 0's answers."""
        reason = self.check_spec(spec)
        if reason:
            raise ValueError(reason)
        rng = trial_rng(spec.run_seed, spec.stream, spec.generation, spec.draw_sequence,
                        spec.trial_index)
        draws = draw_trial(rng, self.cfg, self.robots)
        poses = draws.start_poses if spec.reposition else self.poses
        self.trial = self.trial_class(self.model, draws, spec.environment, poses)
        self.spec = spec
        self.lockstep = Lockstep(self.robots, attached)
        self.lockstep.begin(0)

    def place(self, poses) -> str:
        """Set the robots' poses (R, 3) for the next trial; return why not ('' if done)."""
        poses = np.asarray(poses, dtype=np.float64)
        if self.running:
            return "a trial is running"
        if poses.shape != (self.robots, 3):
            return f"need {self.robots} poses (x, y, heading), got {poses.shape[0]}"
        if not np.isfinite(poses).all():
            return "poses must be finite"
        self.poses = poses.copy()
        return ""

    def reset(self) -> None:
        """Abort any trial; forget the poses."""
        self.trial = self.spec = self.lockstep = None
        self.poses = None

    def advance(self) -> None:
        """Apply the lockstep's wheels to the world (one cycle) and wait for the next step."""
        self.trial.advance(self.lockstep.wheels)
        self.clock_steps += 1
        if not self.trial.done:
            self.lockstep.begin(self.trial.step)

    def watch(self, elapsed: float, resends: int, resend_after: float, step_timeout: float,
              has_controller) -> tuple:
        """Decide what a waiting step needs after `elapsed` seconds; return one of

        ("wait",), ("resend", robots), ("fault", reason) or ("advance",) (after stalling the
        robots that did not answer in time). has_controller(robot) -> bool.
        """
        if elapsed < min(resend_after * (resends + 1), step_timeout):
            return ("wait",)
        waiting = self.lockstep.waiting()
        gone = [r for r in waiting if not has_controller(r)]
        if gone:  # (every one gone now is named: two can leave the graph together)
            names = ", ".join(f"robot_{r}" for r in gone)
            topics = ", ".join(f"/robot_{r}/wheels" for r in gone)
            return ("fault", f"{names}: controller gone (no publisher on {topics}) "
                             f"at step {self.trial.step}")
        if elapsed >= step_timeout:
            self.lockstep.time_out()
            fault = self.stall_fault()
            return ("fault", fault) if fault else ("advance",)
        self.lockstep.mark_resent(waiting)
        return ("resend", waiting)

    def stall_fault(self) -> str:
        """Return a fault reason if a robot has stalled too many steps in a row ('' if none)."""
        worst = int(np.argmax(self.lockstep.consecutive_stalls))
        stalls = self.lockstep.consecutive_stalls[worst]
        if self.lockstep.attached[worst] and stalls >= self.max_stalled:
            return (f"robot_{worst}: no wheel command for {self.max_stalled} steps in a row "
                    f"(step {self.trial.step})")
        return ""

    def finish(self, fault_reason: str = "") -> FinishedTrial:
        """End the trial (done, or faulted with a reason); return its result."""
        trial, lock = self.trial, self.lockstep
        result = FinishedTrial(
            self.spec, trial.record(self.spec.sequence_index, self.spec.trial_index),
            bool(fault_reason), fault_reason, lock.stalled_steps.copy(),
            lock.rejected_commands.copy(), lock.clamped_commands.copy())
        self.poses = trial.poses.copy()
        self.trial = self.spec = self.lockstep = None
        return result
