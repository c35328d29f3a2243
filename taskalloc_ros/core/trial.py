"""The trial protocol (Section 6): Phases 1-3, t-sequences, outcomes, early ends, repositioning.

`Trial` is one trial's world, stepped by whoever supplies wheel commands: the reference loop
`run_sequence` below (any controller objects) or the ROS 2 simulator node (controllers over
DDS). The per-step functions are shared with the batch engine, which compiles them.

Order of one step k: sensors are read in the pose after step k-1 with the lights of step k's
phase; controllers answer; robots move with step k's motor noise (collisions counted); robots
beyond the arena limit freeze; nest and foraging-site counters are updated; the trial ends
early when every robot is frozen or the collisions exceed the maximum.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass
from typing import Protocol, Sequence

import numpy as np
from .jit import jitable, jitable_arrays

from .fitness import score_trial as _score
from .model import Model
from .params import ENV_A, ENV_B, N_RAW, TASK_LETTERS
from .randomness import TrialDraws
from .robot import (MOTION_ROWS, MOVE_ROWS, candidate_moves, freeze_outside_arena, heading_trig,
                    motion_inputs, settle_moves)
from .sensors import read_sensors

ENVIRONMENTS = {"A": ENV_A, "B": ENV_B}


@jitable
def phase_of_step(k, phase1_steps, phase2_steps):
    """Return the phase (1, 2 or 3) of step k."""
    if k < phase1_steps:
        return 1
    if k < phase1_steps + phase2_steps:
        return 2
    return 3


@jitable_arrays
def count_nest_and_site(poses, frozen, phase, nest_radius, light_x, light_y, p,
                        s1, s3, phase2_in_nest, visit_run, visited):
    """Update each robot's nest-step counts and its consecutive steps at the foraging site."""
    nest2 = nest_radius * nest_radius
    site2 = p.foraging_site_radius * p.foraging_site_radius
    for r in range(poses.shape[0]):
        if frozen[r]:
            continue
        x, y = poses[r, 0], poses[r, 1]
        in_nest = x * x + y * y < nest2
        if phase == 1:
            if in_nest:
                s1[r] += 1
        elif phase == 2:
            if in_nest:
                phase2_in_nest[r] += 1
            dx, dy = x - light_x, y - light_y
            if dx * dx + dy * dy < site2:
                visit_run[r] += 1
                if visit_run[r] > p.visit_steps:
                    visited[r] = True
            else:
                visit_run[r] = 0
        elif in_nest:
            s3[r] += 1


@jitable_arrays
def settle_step(poses, trig, moves, frozen, blocked_prev, blocked_now, phase, nest_radius,
                light_x, light_y, p, s1, s3, phase2_in_nest, visit_run, visited):
    """Take the candidate moves, collide, freeze and count; return the new collisions."""
    collisions = settle_moves(poses, trig, moves, frozen, blocked_prev, blocked_now, p)
    freeze_outside_arena(poses, frozen, 0.5 * light_x, 0.5 * light_y, p)
    count_nest_and_site(poses, frozen, phase, nest_radius, light_x, light_y, p,
                        s1, s3, phase2_in_nest, visit_run, visited)
    return collisions


@jitable_arrays
def world_step(poses, trig, wheels, motor_noise, k, frozen, blocked_prev, blocked_now, phase,
               nest_radius, light_x, light_y, p, s1, s3, phase2_in_nest, visit_run, visited,
               motion, moves):
    """Move (step k's motor noise), collide, freeze and count; return the new collisions.

    motion and moves are scratch space (see core.robot).
    """
    motion_inputs(poses, trig, wheels, motor_noise[k], motion)
    candidate_moves(motion, p, moves)
    return settle_step(poses, trig, moves, frozen, blocked_prev, blocked_now, phase, nest_radius,
                       light_x, light_y, p, s1, s3, phase2_in_nest, visit_run, visited)


@jitable_arrays
def ends_early(frozen, collisions, p):
    """Return whether the trial stops now: every robot frozen, or too many collisions."""
    return collisions > p.max_collisions or frozen.all()


@dataclass(frozen=True)
class TrialRecord:
    """One trial's result (the content of a /fitness message)."""

    sequence_index: int
    trial_index: int
    environment: str
    m_ev: float
    u: float
    p: float
    collisions: int
    steps_run: int
    early_end: bool
    phase2_steps: int
    steps_in_nest_phase1: tuple
    steps_in_nest_phase3: tuple
    task: tuple
    frozen: tuple

    def to_dict(self) -> dict:
        """Return the record as JSON-ready plain values."""
        return asdict(self)

    @property
    def any_frozen(self) -> bool:
        return any(self.frozen)


class Controller(Protocol):
    """Anything that turns one robot's 18 raw sensor channels into wheel commands."""

    def reset(self) -> None: ...

    def act(self, raw: np.ndarray) -> tuple[float, float]: ...


class Trial:
    """One trial's world: state arrays, stepped one cycle at a time."""

    # The per-step functions; a subclass may put compiled builds of the same functions here
    # (graph/compiled.py does, for the simulator node).
    _read_sensors = staticmethod(read_sensors)
    _world_step = staticmethod(world_step)
    _ends_early = staticmethod(ends_early)

    def __init__(self, model: Model, draws: TrialDraws, environment: str, poses: np.ndarray):
        if environment not in ENVIRONMENTS:
            raise ValueError(f"environment must be 'A' or 'B', got {environment!r}")
        robots = draws.robots
        if poses.shape != (robots, 3):
            raise ValueError(f"poses must have shape ({robots}, 3), got {poses.shape}")
        self.model, self.draws, self.environment = model, draws, environment
        self.env_code = ENVIRONMENTS[environment]
        self.poses = np.array(poses, dtype=np.float64)
        self.trig = np.zeros((robots, 2))
        heading_trig(self.poses, self.trig)
        self.frozen = np.zeros(robots, dtype=np.bool_)
        self.blocked_prev = np.zeros((robots, robots), dtype=np.bool_)
        self.blocked_now = np.zeros((robots, robots), dtype=np.bool_)
        self.s1 = np.zeros(robots, dtype=np.int64)
        self.s3 = np.zeros(robots, dtype=np.int64)
        self.phase2_in_nest = np.zeros(robots, dtype=np.int64)
        self.visit_run = np.zeros(robots, dtype=np.int64)
        self.visited = np.zeros(robots, dtype=np.bool_)
        self.motion = np.zeros((MOTION_ROWS, robots))  # scratch of a step's motion
        self.moves = np.zeros((MOVE_ROWS, robots))
        self.collisions = 0
        self.step = 0
        self.early_end = False
        self._raw = np.zeros((robots, N_RAW))

    @property
    def robots(self) -> int:
        return self.poses.shape[0]

    @property
    def phase(self) -> int:
        """Return the phase of the current step (1, 2, 3)."""
        p = self.model.params
        return phase_of_step(self.step, p.phase1_steps, self.draws.phase2_steps)

    @property
    def lights(self) -> tuple[bool, bool]:
        """Return (green on, red on) for the current step."""
        return (self.phase != 2, self.phase == 2)

    @property
    def done(self) -> bool:
        return self.early_end or self.step >= self.model.params.steps

    def read_sensors(self) -> np.ndarray:
        """Return every robot's raw channels (R, 18) for the current step."""
        m = self.model
        self._read_sensors(self.poses, self.trig, self.env_code, self.phase, self.draws.nest_radius,
                     self.draws.light_x, self.draws.light_y, self.draws.ir_noise, self.step,
                     m.params, m.ir_axes, m.ir_table, m.ir_table_meta, self._raw)
        return self._raw.copy()

    def advance(self, wheels) -> None:
        """Apply one step's wheel commands (R, 2) and update the world and the outcomes."""
        if self.done:
            raise RuntimeError("the trial is over")
        wheels = np.ascontiguousarray(wheels, dtype=np.float64).reshape(self.robots, 2)
        p = self.model.params
        self.collisions += self._world_step(
            self.poses, self.trig, wheels, self.draws.motor_noise, self.step, self.frozen,
            self.blocked_prev, self.blocked_now, self.phase, self.draws.nest_radius,
            self.draws.light_x, self.draws.light_y, p, self.s1, self.s3,
            self.phase2_in_nest, self.visit_run, self.visited, self.motion, self.moves)
        self.step += 1
        self.early_end = (bool(self._ends_early(self.frozen, self.collisions, p))
                          and self.step < p.steps)

    def record(self, sequence_index: int = 0, trial_index: int = 0) -> TrialRecord:
        """Return the trial's outcomes and M_ev."""
        p = self.model.params
        tasks = np.zeros(self.robots, dtype=np.int64)
        s1 = np.zeros(self.robots, dtype=np.int64)
        s3 = np.zeros(self.robots, dtype=np.int64)
        m_ev, u, penalty = _score(self.frozen, self.visited, self.phase2_in_nest,
                                  self.draws.phase2_steps, self.s1, self.s3, self.collisions,
                                  self.env_code, p, tasks, s1, s3)
        return TrialRecord(
            sequence_index=int(sequence_index), trial_index=int(trial_index),
            environment=self.environment, m_ev=float(m_ev), u=float(u), p=float(penalty),
            collisions=int(self.collisions), steps_run=int(self.step),
            early_end=bool(self.early_end), phase2_steps=int(self.draws.phase2_steps),
            steps_in_nest_phase1=tuple(int(v) for v in s1),
            steps_in_nest_phase3=tuple(int(v) for v in s3),
            task=tuple(TASK_LETTERS[t] for t in tasks),
            frozen=tuple(bool(v) for v in self.frozen))


def needs_repositioning(previous: TrialRecord | None) -> bool:
    """Return whether robots are re-placed: at a sequence start, after an early end or a freeze."""
    return previous is None or previous.early_end or previous.any_frozen


def run_sequence(model: Model, controllers: Sequence[Controller], sequence: str,
                 draws: Sequence[TrialDraws], sequence_index: int = 0, *,
                 trial_class: type = Trial) -> list[TrialRecord]:
    """Run one t-sequence (e.g. 'ABA') with the given controllers; return its trial records.

    trial_class: `Trial` or a subclass with compiled step functions (graph/compiled.py).
    """
    if len(draws) != len(sequence):
        raise ValueError(f"sequence {sequence!r} needs {len(sequence)} trial draws, got {len(draws)}")
    for controller in controllers:
        controller.reset()
    records: list[TrialRecord] = []
    poses = None
    for v, environment in enumerate(sequence):
        if needs_repositioning(records[-1] if records else None):
            poses = draws[v].start_poses
        trial = trial_class(model, draws[v], environment, poses)
        while not trial.done:
            raw = trial.read_sensors()
            trial.advance([controller.act(raw[r]) for r, controller in enumerate(controllers)])
        records.append(trial.record(sequence_index, v))
        poses = trial.poses.copy()
    return records
