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

from ..core.ctrnn import N_RATES, N_STATE, ctrnn_reset, ctrnn_step
from ..core.fitness import score_trial
from ..core.jit import jitable_arrays
from ..core.params import (N_RAW, OUT_COLLISIONS, OUT_EARLY_END,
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


# Jobs (group x sequence) a thread takes at a time: single jobs balance trials that end
# early and threads that the machine's other processes slow down.
JOB_CHUNK = 1

_previous_cache_dir = numba.config.CACHE_DIR
numba.config.CACHE_DIR = str(cache_dir())


@jitable_arrays
def group_step(k, phase, env, radius, light_x, light_y, ir_noise, motor_noise, phys, state,
               raw, rates, wheels, poses, trig, frozen, blocked_prev, blocked_now, s1, s3,
               phase2_in_nest, visit_run, visited, p, axes, table, meta, ntable, ncounts):
    """Run step k of one group's trial; return its new collisions.

    The same three calls as one cycle of `core.trial.run_sequence`: `Trial.read_sensors`,
    every robot's `CTRNNController.act` (here all robots' networks at once) and
    `Trial.advance`.
    """
    read_sensors(poses, trig, env, phase, radius, light_x, light_y, ir_noise, k, p, axes, table,
                 meta, raw)
    ctrnn_step(phys, state, raw, ntable, ncounts, rates, wheels)
    return world_step(poses, trig, wheels, motor_noise, k, frozen, blocked_prev, blocked_now,
                      phase, radius, light_x, light_y, p, s1, s3, phase2_in_nest, visit_run,
                      visited)


@njit(cache=True, nogil=True, error_model="numpy", _nrt=False)
def step_compiled(k, phase, env, radius, light_x, light_y, ir_noise, motor_noise, phys, state,
                  raw, rates, wheels, poses, trig, frozen, blocked_prev, blocked_now, s1,
                  s3, phase2_in_nest, visit_run, visited, p, axes, table, meta, ntable,
                  ncounts):
    """Run `group_step` once, compiled (for step-by-step comparison with the core's Trial)."""
    return group_step(k, phase, env, radius, light_x, light_y, ir_noise, motor_noise, phys,
                      state, raw, rates, wheels, poses, trig, frozen, blocked_prev,
                      blocked_now, s1, s3, phase2_in_nest, visit_run, visited, p, axes, table,
                      meta, ntable, ncounts)


@njit(cache=True, nogil=True, error_model="numpy", _nrt=False)
def run_sequence_compiled(phys, envs, d, nest_radius, light, phase2, start_poses, ir_noise,
                          motor_noise, p, axes, table, meta, ntable, ncounts, work_float,
                          work_int, work_bool, out_float, out_int, out_robot):
    """Run one t-sequence of one group (phys: (R, N_DECODED) decoded parameters) into the outputs.

    Compiled without numba's reference counting (`_nrt=False`): it allocates nothing (its
    state arrays are rows of the work arrays of `sequence_workspace`), so the arrays passed to
    the core's step functions in the inner loop cost no atomic increments and decrements.
    """
    robots = phys.shape[0]
    state, raw, poses, trig, wheels = (work_float[0], work_float[1], work_float[2],
                                       work_float[3], work_float[4])
    rates = work_float[5, 0]
    s1, s3, phase2_in_nest, visit_run = work_int[0], work_int[1], work_int[2], work_int[3]
    tasks, s1_eff, s3_eff = work_int[4], work_int[5], work_int[6]
    frozen, visited = work_bool[0, 0], work_bool[1, 0]
    blocked_prev, blocked_now = work_bool[2], work_bool[3]
    ctrnn_reset(phys, state)                          # a t-sequence starts from rest
    reposition = True                                 # core.trial.needs_repositioning
    for v in range(envs.shape[0]):
        if reposition:
            for r in range(robots):
                for c in range(3):
                    poses[r, c] = start_poses[d, v, r, c]
        heading_trig(poses, trig)                     # Trial.__init__
        for r in range(robots):
            frozen[r] = False
            visited[r] = False
            s1[r] = 0
            s3[r] = 0
            phase2_in_nest[r] = 0
            visit_run[r] = 0
            for q in range(robots):
                blocked_prev[r, q] = False
        env = envs[v]
        radius = nest_radius[d, v]
        light_x = light[d, v, 0]
        light_y = light[d, v, 1]
        ph2 = phase2[d, v]
        trial_ir_noise = ir_noise[d, v]
        trial_motor_noise = motor_noise[d, v]
        collisions = 0
        steps_run = 0
        early = False
        for k in range(p.steps):                      # while not trial.done
            phase = phase_of_step(k, p.phase1_steps, ph2)
            collisions += group_step(k, phase, env, radius, light_x, light_y, trial_ir_noise,
                                     trial_motor_noise, phys, state, raw, rates, wheels,
                                     poses, trig, frozen, blocked_prev, blocked_now, s1, s3,
                                     phase2_in_nest, visit_run, visited, p, axes, table, meta,
                                     ntable, ncounts)
            steps_run = k + 1
            if ends_early(frozen, collisions, p) and steps_run < p.steps:
                early = True
                break
        m_ev, u, penalty = score_trial(frozen, visited, phase2_in_nest, ph2, s1, s3, collisions,
                                       env, p, tasks, s1_eff, s3_eff)   # Trial.record
        out_float[v, OUT_M_EV] = m_ev
        out_float[v, OUT_U] = u
        out_float[v, OUT_P] = penalty
        out_int[v, OUT_COLLISIONS] = collisions
        out_int[v, OUT_STEPS_RUN] = steps_run
        out_int[v, OUT_EARLY_END] = 1 if early else 0
        any_frozen = False
        for r in range(robots):
            out_robot[v, OUT_S1, r] = s1_eff[r]
            out_robot[v, OUT_S3, r] = s3_eff[r]
            out_robot[v, OUT_TASK, r] = tasks[r]
            out_robot[v, OUT_FROZEN, r] = 1 if frozen[r] else 0
            any_frozen = any_frozen or frozen[r]
        reposition = early or any_frozen


@njit(cache=True, nogil=True)
def sequence_workspace(robots):
    """Return the (float, int, bool) work arrays of one t-sequence run of `robots` robots.

    float rows: CTRNN state, raw channels, poses, heading (cos, sin), wheels, then the
    network's scratch vector of firing rates; int rows: the counters and scored outputs;
    bool: frozen, visited and the two blocked-pair matrices.
    """
    width = max(N_STATE, N_RAW, N_RATES, robots)
    return (np.zeros((6, robots, width)), np.zeros((7, robots), dtype=np.int64),
            np.zeros((4, robots, robots), dtype=np.bool_))


@njit(cache=True, parallel=True, error_model="numpy")
def run_jobs_compiled(phys, envs, draw_of_job, nest_radius, light, phase2, start_poses,
                      ir_noise, motor_noise, p, axes, table, meta, ntable, ncounts, out_float,
                      out_int, out_robot):
    """Run every (group, sequence) job in parallel; outputs have leading axes (G, S)."""
    groups = phys.shape[0]
    sequences = envs.shape[0]
    for job in prange(groups * sequences):
        g = job // sequences
        s = job % sequences
        work_float, work_int, work_bool = sequence_workspace(phys.shape[1])
        run_sequence_compiled(phys[g], envs[s], draw_of_job[g, s], nest_radius, light, phase2,
                              start_poses, ir_noise, motor_noise, p, axes, table, meta,
                              ntable, ncounts, work_float, work_int, work_bool,
                              out_float[g, s], out_int[g, s], out_robot[g, s])


numba.config.CACHE_DIR = _previous_cache_dir


def run_jobs(*args) -> None:
    """Run `run_jobs_compiled(*args)`, JOB_CHUNK jobs at a time per thread."""
    previous = numba.set_parallel_chunksize(JOB_CHUNK)
    try:
        run_jobs_compiled(*args)
    finally:
        numba.set_parallel_chunksize(previous)


def set_threads(threads: int) -> int:
    """Use this many threads (0 = all); return the number in use."""
    if threads and threads > 0:
        numba.set_num_threads(min(int(threads), numba.config.NUMBA_NUM_THREADS))
    else:
        numba.set_num_threads(numba.config.NUMBA_NUM_THREADS)
    return numba.get_num_threads()
