"""The core's Trial and CTRNN controller with their per-step functions compiled (numba).

The nodes step a trial one cycle per message; in plain Python the core's step functions cost
most of a step's time. These subclasses call the very same `register_jitable` functions
(sensors, kinematics, counters, CTRNN), compiled once and cached like the batch engine's, so
the numbers are the core's (the parity tests check it) at a fraction of the cost.
Nothing of the model is written here: each wrapper is one call.
"""
from __future__ import annotations

import numba
from numba import njit

from ..core.ctrnn import CTRNNController, ctrnn_step
from ..core.sensors import read_sensors
from ..core.trial import Trial, ends_early, world_step
from ..engine.batch import cache_dir

_previous_cache_dir = numba.config.CACHE_DIR
numba.config.CACHE_DIR = str(cache_dir() / "graph")


@njit(cache=True, nogil=True, error_model="numpy")
def _read_sensors(poses, trig, environment, phase, nest_radius, light_x, light_y, ir_noise, k, p,
                  axes, table, table_meta, out):
    read_sensors(poses, trig, environment, phase, nest_radius, light_x, light_y, ir_noise, k, p,
                 axes, table, table_meta, out)


@njit(cache=True, nogil=True, error_model="numpy")
def _world_step(poses, trig, wheels, motor_noise, k, frozen, blocked_prev, blocked_now, phase,
                nest_radius, light_x, light_y, p, s1, s3, phase2_in_nest, visit_run, visited,
                motion, moves):
    return world_step(poses, trig, wheels, motor_noise, k, frozen, blocked_prev, blocked_now,
                      phase, nest_radius, light_x, light_y, p, s1, s3, phase2_in_nest,
                      visit_run, visited, motion, moves)


@njit(cache=True, nogil=True, error_model="numpy")
def _ends_early(frozen, collisions, p):
    return ends_early(frozen, collisions, p)


@njit(cache=True, nogil=True, error_model="numpy")
def _ctrnn_step(phys, state, raw, table, counts, scratch, wheels):
    ctrnn_step(phys, state, raw, table, counts, scratch, wheels)


numba.config.CACHE_DIR = _previous_cache_dir


class CompiledTrial(Trial):
    """core.trial.Trial whose read_sensors and advance run the compiled step functions."""

    _read_sensors = staticmethod(_read_sensors)
    _world_step = staticmethod(_world_step)
    _ends_early = staticmethod(_ends_early)


class CompiledCTRNNController(CTRNNController):
    """core.ctrnn.CTRNNController whose act runs the compiled network step."""

    _ctrnn_step = staticmethod(_ctrnn_step)


_warm = False


def warm_up() -> None:
    """Compile the step functions (or load them from numba's cache) now, not at step 0."""
    global _warm
    if _warm:
        return
    from ..core.config import load_config
    from ..core.model import Model
    from ..core.randomness import draw_trial, trial_rng

    cfg = load_config(overrides={"trial": {"steps": 10, "phase1_steps": 2,
                                           "phase2_steps_range": [3, 3], "robots": 2}})
    draws = draw_trial(trial_rng(0, 0, 0, 0, 0), cfg, 2)
    trial = CompiledTrial(Model.from_config(cfg), draws, "A", draws.start_poses)
    controller = CompiledCTRNNController([0.5] * 103, cfg)
    raw = trial.read_sensors()
    trial.advance([controller.act(raw[r]) for r in range(2)])
    _warm = True
