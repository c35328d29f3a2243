"""The core's Trial and CTRNN controller with their per-step functions compiled (numba).

The nodes step a trial one cycle per message; in plain Python the core's step functions cost
most of a step's time. These subclasses call the very same `register_jitable` functions
(sensors, kinematics, counters, CTRNN), compiled once and cached like the batch engine's, so
the numbers are the core's (the parity tests check it) at a fraction of the cost.
Nothing of the model is written here: each wrapper is one call.
"""
from __future__ import annotations

import numba
import numpy as np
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
                nest_radius, light_x, light_y, p, s1, s3, phase2_in_nest, visit_run, visited):
    return world_step(poses, trig, wheels, motor_noise, k, frozen, blocked_prev, blocked_now,
                      phase, nest_radius, light_x, light_y, p, s1, s3, phase2_in_nest,
                      visit_run, visited)


@njit(cache=True, nogil=True, error_model="numpy")
def _ends_early(frozen, collisions, p):
    return ends_early(frozen, collisions, p)


@njit(cache=True, nogil=True, error_model="numpy")
def _ctrnn_step(phys, state, raw, table, counts, inputs, net, wheels):
    ctrnn_step(phys, state, raw, table, counts, inputs, net, wheels)


numba.config.CACHE_DIR = _previous_cache_dir


class CompiledTrial(Trial):
    """core.trial.Trial whose read_sensors and advance run the compiled step functions."""

    def read_sensors(self) -> np.ndarray:
        m = self.model
        _read_sensors(self.poses, self.trig, self.env_code, self.phase, self.draws.nest_radius,
                      self.draws.light_x, self.draws.light_y, self.draws.ir_noise, self.step,
                      m.params, m.ir_axes, m.ir_table, m.ir_table_meta, self._raw)
        return self._raw.copy()

    def advance(self, wheels) -> None:
        if self.done:
            raise RuntimeError("the trial is over")
        wheels = np.ascontiguousarray(wheels, dtype=np.float64).reshape(self.robots, 2)
        p = self.model.params
        self.collisions += _world_step(
            self.poses, self.trig, wheels, self.draws.motor_noise, self.step, self.frozen,
            self.blocked_prev, self.blocked_now, self.phase, self.draws.nest_radius,
            self.draws.light_x, self.draws.light_y, p, self.s1, self.s3,
            self.phase2_in_nest, self.visit_run, self.visited)
        self.step += 1
        self.early_end = bool(_ends_early(self.frozen, self.collisions, p)) and self.step < p.steps


class CompiledCTRNNController(CTRNNController):
    """core.ctrnn.CTRNNController whose act runs the compiled network step."""

    def act(self, raw) -> tuple[float, float]:
        raw = np.ascontiguousarray(raw, dtype=np.float64).reshape(1, -1)
        _ctrnn_step(self.phys, self.state, raw, self.table, self.counts, self._inputs, self._net,
                    self._wheels)
        return float(self._wheels[0, 0]), float(self._wheels[0, 1])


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
