"""The batch engine: many groups x t-sequences at once, compiled with numba, on every core.

It runs the reference core's own per-step functions (sensors, CTRNN, kinematics, collisions,
counters, scoring: all `register_jitable`), compiled, inside one parallel loop over
(group, t-sequence) jobs. The only code written again here is the loop over trials and steps,
which mirrors `core.trial.run_sequence` line for line; the parity tests hold the two equal.
"""

from __future__ import annotations

import hashlib
import os
from pathlib import Path

import numba
import numpy as np
from numba import njit, prange

from ..core.ctrnn import N_INTER, N_STATE, ctrnn_reset, ctrnn_step
from ..core.fitness import score_trial
from ..core.params import (N_MOTOR, N_RAW, N_SENSOR_NEURONS, OUT_COLLISIONS, OUT_EARLY_END,
                           OUT_FROZEN, OUT_M_EV, OUT_P, OUT_S1, OUT_S3, OUT_STEPS_RUN, OUT_TASK,
                           OUT_U)
from ..core.sensors import read_sensors
from ..core.robot import heading_trig
from ..core.trial import ends_early, phase_of_step, world_step

def _source_fingerprint() -> str:
    """Return a hash of every source file compiled into the engine (and numba's version).

    numba's own cache only watches the file of the decorated function, not the core files
    inlined into it; keying the cache folder on all of them keeps a stale build from running.
    """
    core = Path(__file__).resolve().parents[1] / "core"
    digest = hashlib.sha256(numba.__version__.encode())
    for path in sorted(core.glob("*.py")) + [Path(__file__).resolve()]:
        digest.update(path.name.encode())
        digest.update(path.read_bytes())
    return digest.hexdigest()[:16]


def cache_dir() -> Path:
    """Return the folder of the engine's compiled code ($TASKALLOC_CACHE_DIR or ~/.cache)."""
    root = os.environ.get("TASKALLOC_CACHE_DIR") or os.path.join(
        os.environ.get("XDG_CACHE_HOME") or os.path.expanduser("~/.cache"), "taskalloc_ros")
    return Path(root) / "numba" / _source_fingerprint()


_previous_cache_dir = numba.config.CACHE_DIR
numba.config.CACHE_DIR = str(cache_dir())


@njit(cache=True, nogil=True, error_model="numpy")
def run_sequence_compiled(phys, envs, d, nest_radius, light, phase2, start_poses, ir_noise,
                          motor_noise, p, axes, table, meta, ntable, ncounts,
                          out_float, out_int, out_robot):
    """Run one t-sequence of one group (phys: (R, N_DECODED) decoded parameters) into the outputs."""
    robots = phys.shape[0]
    state = np.zeros((robots, N_STATE))
    ctrnn_reset(phys, state)
    inputs = np.zeros(N_SENSOR_NEURONS)
    net = np.zeros(N_INTER)
    raw = np.zeros((robots, N_RAW))
    wheels = np.zeros((robots, N_MOTOR))
    poses = np.zeros((robots, 3))
    trig = np.zeros((robots, 2))
    frozen = np.zeros(robots, dtype=np.bool_)
    blocked_prev = np.zeros((robots, robots), dtype=np.bool_)
    blocked_now = np.zeros((robots, robots), dtype=np.bool_)
    s1 = np.zeros(robots, dtype=np.int64)
    s3 = np.zeros(robots, dtype=np.int64)
    phase2_in_nest = np.zeros(robots, dtype=np.int64)
    visit_run = np.zeros(robots, dtype=np.int64)
    visited = np.zeros(robots, dtype=np.bool_)
    tasks = np.zeros(robots, dtype=np.int64)
    s1_eff = np.zeros(robots, dtype=np.int64)
    s3_eff = np.zeros(robots, dtype=np.int64)
    reposition = True
    for v in range(envs.shape[0]):
        if reposition:
            poses[:, :] = start_poses[d, v]
        heading_trig(poses, trig)
        frozen[:] = False
        blocked_prev[:, :] = False
        s1[:] = 0
        s3[:] = 0
        phase2_in_nest[:] = 0
        visit_run[:] = 0
        visited[:] = False
        env = envs[v]
        radius = nest_radius[d, v]
        lx = light[d, v, 0]
        ly = light[d, v, 1]
        ph2 = phase2[d, v]
        trial_ir_noise = ir_noise[d, v]
        trial_motor_noise = motor_noise[d, v]
        collisions = 0
        steps_run = 0
        early = False
        for k in range(p.steps):
            phase = phase_of_step(k, p.phase1_steps, ph2)
            read_sensors(poses, trig, env, phase, radius, lx, ly, trial_ir_noise, k, p,
                         axes, table, meta, raw)
            ctrnn_step(phys, state, raw, ntable, ncounts, inputs, net, wheels)
            collisions += world_step(poses, trig, wheels, trial_motor_noise, k, frozen, blocked_prev,
                                     blocked_now, phase, radius, lx, ly, p, s1, s3,
                                     phase2_in_nest, visit_run, visited)
            steps_run = k + 1
            if ends_early(frozen, collisions, p) and steps_run < p.steps:
                early = True
                break
        m_ev, u, penalty = score_trial(frozen, visited, phase2_in_nest, ph2, s1, s3, collisions,
                                       env, p, tasks, s1_eff, s3_eff)
        out_float[v, OUT_M_EV] = m_ev
        out_float[v, OUT_U] = u
        out_float[v, OUT_P] = penalty
        out_int[v, OUT_COLLISIONS] = collisions
        out_int[v, OUT_STEPS_RUN] = steps_run
        out_int[v, OUT_EARLY_END] = 1 if early else 0
        for r in range(robots):
            out_robot[v, OUT_S1, r] = s1_eff[r]
            out_robot[v, OUT_S3, r] = s3_eff[r]
            out_robot[v, OUT_TASK, r] = tasks[r]
            out_robot[v, OUT_FROZEN, r] = 1 if frozen[r] else 0
        reposition = early or frozen.any()


@njit(cache=True, parallel=True, error_model="numpy")
def run_jobs(phys, envs, draw_of_job, nest_radius, light, phase2, start_poses, ir_noise,
             motor_noise, p, axes, table, meta, ntable, ncounts, out_float, out_int, out_robot):
    """Run every (group, sequence) job in parallel; outputs have leading axes (G, S)."""
    groups = phys.shape[0]
    sequences = envs.shape[0]
    for job in prange(groups * sequences):
        g = job // sequences
        s = job % sequences
        run_sequence_compiled(phys[g], envs[s], draw_of_job[g, s], nest_radius, light, phase2,
                              start_poses, ir_noise, motor_noise, p, axes, table, meta,
                              ntable, ncounts, out_float[g, s], out_int[g, s], out_robot[g, s])


numba.config.CACHE_DIR = _previous_cache_dir


def set_threads(threads: int) -> int:
    """Use this many threads (0 = all); return the number in use."""
    if threads and threads > 0:
        numba.set_num_threads(min(int(threads), numba.config.NUMBA_NUM_THREADS))
    else:
        numba.set_num_threads(numba.config.NUMBA_NUM_THREADS)
    return numba.get_num_threads()
