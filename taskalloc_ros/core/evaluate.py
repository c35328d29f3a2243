"""Evaluate groups on t-sequences: per-trial records and the aggregates M_bar, L_bar, F_bar.

Two engines give the same numbers: `core` (the readable reference loop, any controllers) and
`batch` (the compiled engine, CTRNN genotypes only). Both read the same per-trial draws. The
engine is chosen by name in `core.engines`; `batch` lives in taskalloc_ros.engine.evaluate
and is registered from above (taskalloc_ros/__init__.py), so the core never imports it.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Sequence

import numpy as np

from . import engines
from .config import Config
from .ctrnn import N_GENES, CTRNNController, check_genotype
from .fitness import F_bar, L_bar, M_bar
from .model import Model
from .params import (OUT_COLLISIONS, OUT_EARLY_END, OUT_FROZEN, OUT_M_EV, OUT_P, OUT_S1, OUT_S3,
                     OUT_STEPS_RUN, OUT_TASK, OUT_U, TASK_LETTERS)
from .randomness import STREAM_EVOLUTION, TrialDraws, sequence_draws
from .trial import ENVIRONMENTS, Controller, Trial, TrialRecord, run_sequence

# The engines of `taskalloc evaluate --engine`; core.engines has every registered one (graph too).
ENGINES = ("batch", "core")
__all__ = ["GroupEvaluation", "STREAM_EVOLUTION", "evaluate_groups", "evaluate_controllers",
           "check_sequences", "as_groups"]


def check_sequences(sequences: Sequence[str]) -> list[str]:
    """Return the t-sequences as a list, or raise ValueError naming the bad one."""
    sequences = list(sequences)
    if not sequences:
        raise ValueError("sequences: at least one t-sequence is needed")
    for s in sequences:
        if not s or any(ch not in ENVIRONMENTS for ch in s):
            raise ValueError(f"sequences: {s!r} is not a string of environments 'A'/'B' (e.g. 'ABA')")
    if len({len(s) for s in sequences}) != 1:
        raise ValueError(f"sequences: all t-sequences must have the same length, got {sequences}")
    return sequences


def as_groups(groups, robots: int | None = None) -> np.ndarray:
    """Return genotypes as float64 (G, R, 103); a (103,) or (R, 103) array is one group."""
    array = np.asarray(groups, dtype=np.float64)
    if array.ndim == 1:
        if robots is None:
            raise ValueError("a single genotype needs the group size")
        array = np.repeat(array[None, :], robots, axis=0)
    if array.ndim == 2:
        array = array[None]
    if array.ndim != 3 or array.shape[-1] != N_GENES:
        raise ValueError(f"groups: expected shape (G, R, {N_GENES}), (R, {N_GENES}) or ({N_GENES},), "
                         f"got {np.asarray(groups).shape}")
    for g in range(array.shape[0]):
        for r in range(array.shape[1]):
            check_genotype(array[g, r], name=f"group {g} robot {r}")
    return array


@dataclass
class GroupEvaluation:
    """Results of G groups on S t-sequences of V trials (arrays with leading axes G, S, V)."""

    sequences: list[str]
    m_ev: np.ndarray        # (G, S, V)
    u: np.ndarray           # (G, S, V)
    p: np.ndarray           # (G, S, V)
    collisions: np.ndarray  # (G, S, V)
    steps_run: np.ndarray   # (G, S, V)
    early_end: np.ndarray   # (G, S, V) bool
    phase2_steps: np.ndarray  # (G, S, V)
    s1: np.ndarray          # (G, S, V, R)
    s3: np.ndarray          # (G, S, V, R)
    tasks: np.ndarray       # (G, S, V, R) task codes
    frozen: np.ndarray      # (G, S, V, R) bool
    environments: np.ndarray = field(init=False)  # (S * V,) environment code of each trial
    M_bar: np.ndarray = field(init=False)
    L_bar: np.ndarray = field(init=False)
    F_bar: np.ndarray = field(init=False)

    def __post_init__(self):
        groups = self.m_ev.shape[0]
        self.environments = np.array([ENVIRONMENTS[ch] for s in self.sequences for ch in s])
        trials = self.tasks.reshape(groups, -1, self.tasks.shape[-1])
        self.M_bar = np.array([M_bar(self.m_ev[g]) for g in range(groups)])
        self.L_bar = np.array([L_bar(trials[g], self.environments) for g in range(groups)])
        self.F_bar = np.array([F_bar(m, l_bar) for m, l_bar in zip(self.M_bar, self.L_bar)])

    @property
    def groups(self) -> int:
        return self.m_ev.shape[0]

    def records(self, g: int) -> list[TrialRecord]:
        """Return group g's trial records, in order (sequence, then trial)."""
        out = []
        for s, sequence in enumerate(self.sequences):
            for v, environment in enumerate(sequence):
                out.append(TrialRecord(
                    sequence_index=s, trial_index=v, environment=environment,
                    m_ev=float(self.m_ev[g, s, v]), u=float(self.u[g, s, v]),
                    p=float(self.p[g, s, v]), collisions=int(self.collisions[g, s, v]),
                    steps_run=int(self.steps_run[g, s, v]),
                    early_end=bool(self.early_end[g, s, v]),
                    phase2_steps=int(self.phase2_steps[g, s, v]),
                    steps_in_nest_phase1=tuple(int(x) for x in self.s1[g, s, v]),
                    steps_in_nest_phase3=tuple(int(x) for x in self.s3[g, s, v]),
                    task=tuple(TASK_LETTERS[t] for t in self.tasks[g, s, v]),
                    frozen=tuple(bool(x) for x in self.frozen[g, s, v])))
        return out

    def summary(self, g: int = 0) -> dict:
        """Return group g's aggregates and records as JSON-ready values."""
        return {"M_bar": float(self.M_bar[g]), "L_bar": float(self.L_bar[g]),
                "F_bar": float(self.F_bar[g]), "trials": [r.to_dict() for r in self.records(g)]}


@dataclass
class DrawSet:
    """The draws of every (distinct) t-sequence as stacked arrays, and which job uses which."""

    draw_of_job: np.ndarray  # (G, S) index into the leading axis below
    nest_radius: np.ndarray  # (D, V)
    light: np.ndarray        # (D, V, 2)
    phase2: np.ndarray       # (D, V)
    start_poses: np.ndarray  # (D, V, R, 3)
    ir_noise: np.ndarray     # (D, V, T, R, 8)
    motor_noise: np.ndarray  # (D, V, T, R, 2)
    trials: list             # [D][V] TrialDraws


def build_draws(cfg: Config, groups: int, robots: int, sequences: list[str], run_seed: int,
                generation: int, stream: int) -> DrawSet:
    """Draw every trial; with common random numbers all groups share the sequences' draws."""
    crn = bool(cfg["evaluation"]["common_random_numbers"])
    n_seq, trials = len(sequences), len(sequences[0])
    sets = n_seq if crn else groups * n_seq
    per_set = [sequence_draws(cfg, robots, run_seed, stream, generation, d, trials) for d in range(sets)]
    draw_of_job = np.array([[s if crn else g * n_seq + s for s in range(n_seq)] for g in range(groups)],
                           dtype=np.int64)

    def stack(getter, dtype=np.float64):
        return np.ascontiguousarray(np.array([[getter(t) for t in row] for row in per_set], dtype=dtype))

    return DrawSet(
        draw_of_job=draw_of_job,
        nest_radius=stack(lambda t: t.nest_radius),
        light=stack(lambda t: (t.light_x, t.light_y)),
        phase2=stack(lambda t: t.phase2_steps, np.int64),
        start_poses=stack(lambda t: t.start_poses),
        ir_noise=stack(lambda t: t.ir_noise),
        motor_noise=stack(lambda t: t.motor_noise),
        trials=per_set)


def evaluation_from_arrays(sequences, out_float, out_int, out_robot, phase2) -> GroupEvaluation:
    return GroupEvaluation(
        sequences=sequences, m_ev=out_float[..., OUT_M_EV], u=out_float[..., OUT_U],
        p=out_float[..., OUT_P], collisions=out_int[..., OUT_COLLISIONS],
        steps_run=out_int[..., OUT_STEPS_RUN], early_end=out_int[..., OUT_EARLY_END].astype(bool),
        phase2_steps=phase2, s1=out_robot[..., OUT_S1, :], s3=out_robot[..., OUT_S3, :],
        tasks=out_robot[..., OUT_TASK, :], frozen=out_robot[..., OUT_FROZEN, :].astype(bool))


def empty_outputs(groups: int, n_seq: int, trials: int, robots: int):
    return (np.zeros((groups, n_seq, trials, 3)), np.zeros((groups, n_seq, trials, 3), dtype=np.int64),
            np.zeros((groups, n_seq, trials, 4, robots), dtype=np.int64))


def _fill_from_records(records: list[TrialRecord], g: int, s: int, outputs) -> None:
    out_float, out_int, out_robot = outputs
    letters = {letter: code for code, letter in enumerate(TASK_LETTERS)}
    for rec in records:
        v = rec.trial_index
        out_float[g, s, v, [OUT_M_EV, OUT_U, OUT_P]] = (rec.m_ev, rec.u, rec.p)
        out_int[g, s, v, [OUT_COLLISIONS, OUT_STEPS_RUN, OUT_EARLY_END]] = (
            rec.collisions, rec.steps_run, int(rec.early_end))
        out_robot[g, s, v, OUT_S1] = rec.steps_in_nest_phase1
        out_robot[g, s, v, OUT_S3] = rec.steps_in_nest_phase3
        out_robot[g, s, v, OUT_TASK] = [letters[t] for t in rec.task]
        out_robot[g, s, v, OUT_FROZEN] = rec.frozen


def evaluate_controllers(controller_groups: Sequence[Sequence[Controller]], cfg: Config, *,
                         run_seed: int, generation: int = 0, stream: int = STREAM_EVOLUTION,
                         sequences: Sequence[str] | None = None,
                         trial_class: type = Trial) -> GroupEvaluation:
    """Evaluate groups of arbitrary controller objects with the reference core.

    trial_class: the core's `Trial`, or a subclass with compiled step functions.
    """
    sequences = check_sequences(sequences or cfg["evaluation"]["sequences"])
    model = Model.from_config(cfg)
    robots = len(controller_groups[0])
    draws = build_draws(cfg, len(controller_groups), robots, sequences, run_seed, generation, stream)
    outputs = empty_outputs(len(controller_groups), len(sequences), len(sequences[0]), robots)
    for g, controllers in enumerate(controller_groups):
        for s, sequence in enumerate(sequences):
            trials: list[TrialDraws] = draws.trials[draws.draw_of_job[g, s]]
            records = run_sequence(model, controllers, sequence, trials, s, trial_class=trial_class)
            _fill_from_records(records, g, s, outputs)
    phase2 = draws.phase2[draws.draw_of_job]
    return evaluation_from_arrays(sequences, *outputs, phase2)


def evaluate_groups(groups, cfg: Config, *, run_seed: int, generation: int = 0,
                    stream: int = STREAM_EVOLUTION, sequences: Sequence[str] | None = None,
                    engine: str = "batch") -> GroupEvaluation:
    """Evaluate CTRNN groups (G, R, 103) on t-sequences with the chosen engine (core.engines)."""
    evaluate = engines.get(engine)
    return evaluate(groups, cfg, run_seed=run_seed, generation=generation, stream=stream,
                    sequences=sequences)


def evaluate_groups_core(groups, cfg: Config, *, run_seed: int, generation: int = 0,
                         stream: int = STREAM_EVOLUTION,
                         sequences: Sequence[str] | None = None) -> GroupEvaluation:
    """Evaluate CTRNN groups with the reference core (engine "core")."""
    groups = as_groups(groups, cfg["trial"]["robots"])
    controller_groups = [[CTRNNController(genes, cfg) for genes in group] for group in groups]
    return evaluate_controllers(controller_groups, cfg, run_seed=run_seed,
                                generation=generation, stream=stream, sequences=sequences)


engines.register("core", lambda: evaluate_groups_core)
