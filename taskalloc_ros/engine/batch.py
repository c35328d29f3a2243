"""The batch engine: many groups x t-sequences at once, compiled with numba, on every core.

It runs the reference core's own per-step functions (sensors, CTRNN, kinematics, collisions,
counters, scoring: all `register_jitable`), compiled. Each thread takes its share of the
(group, t-sequence) jobs and runs several of them side by side, in *slots*: every cycle it
reads the sensors of each slot's group, steps the networks of all slots' robots in one call
and drives all of them in another (one lane per robot, so the loops over robots are long
enough for vector instructions), then settles each slot's group (collisions in index order,
freezing, counters). A slot whose t-sequence is over takes the thread's next job. Per
slot, this is the loop of `core.trial.run_sequence` line for line; the parity tests hold
the two equal.
"""

from __future__ import annotations

import hashlib
import os
import sys
from pathlib import Path

import numba
import numpy as np
from numba import njit, prange

from ..core.ctrnn import N_DECODED, N_SCRATCH, N_STATE, ctrnn_reset, ctrnn_step
from ..core.fitness import score_trial
from ..core.params import (N_RAW, OUT_COLLISIONS, OUT_EARLY_END, OUT_FROZEN, OUT_M_EV, OUT_P,
                           OUT_S1, OUT_S3, OUT_STEPS_RUN, OUT_TASK, OUT_U)
from ..core.robot import MOTION_ROWS, MOVE_ROWS, candidate_moves, heading_trig, motion_inputs
from ..core.sensors import read_sensors
from ..core.trial import ends_early, phase_of_step, settle_step, world_step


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

# Slot bookkeeping, one column per slot: the job, its trial, the trial's step, the trial's
# collisions, whether the next trial re-places the robots (core.trial.needs_repositioning),
# and the job's group, t-sequence and draw set.
JOB, TRIAL, STEP, COLLISIONS, REPOSITION, GROUP, SEQUENCE, DRAW = range(8)
IDLE = -1


@njit(cache=True, nogil=True, error_model="numpy", _nrt=False)
def step_compiled(k, phase, env, radius, light_x, light_y, ir_noise, motor_noise, phys, state,
                  raw, scratch, wheels, poses, trig, frozen, blocked_prev, blocked_now, s1, s3,
                  phase2_in_nest, visit_run, visited, p, axes, table, meta, ntable, ncounts,
                  motion, moves):
    """Run step k of one group's trial (one lane per robot); return its new collisions.

    The same three calls as one cycle of `core.trial.run_sequence`: `Trial.read_sensors`,
    every robot's `CTRNNController.act` (here all robots' networks at once) and
    `Trial.advance`; the slot loop below makes the same calls for several groups. Compiled
    for the step-by-step comparison with the core's Trial.
    """
    read_sensors(poses, trig, env, phase, radius, light_x, light_y, ir_noise, k, p, axes, table,
                 meta, raw)
    ctrnn_step(phys, state, raw, ntable, ncounts, scratch, wheels)
    return world_step(poses, trig, wheels, motor_noise, k, frozen, blocked_prev, blocked_now,
                      phase, radius, light_x, light_y, p, s1, s3, phase2_in_nest, visit_run,
                      visited, motion, moves)


@njit(cache=True, nogil=True, error_model="numpy", _nrt=False)
def act_compiled(phys, state, raw, ntable, ncounts, scratch, wheels):
    """Run `ctrnn_step` on every lane, compiled on its own.

    A function of its own, so that LLVM vectorises its loops over lanes: inlined into the slot
    loop, most of them stay scalar (measured: 2x slower).
    """
    ctrnn_step(phys, state, raw, ntable, ncounts, scratch, wheels)


@njit(cache=True, nogil=True, error_model="numpy", _nrt=False)
def drive_compiled(motion, p, moves):
    """Run `candidate_moves` on every lane, compiled on its own (vectorised, as `act_compiled`)."""
    candidate_moves(motion, p, moves)


@njit(nogil=True, _nrt=False, inline="always")
def start_trial(slot, start_poses, draw, v, poses, trig, frozen, visited, blocked_prev, counters,
                book):
    """Begin trial v of a slot's t-sequence: re-place if due, clear counters (Trial.__init__)."""
    robots = frozen.shape[1]
    first = slot * robots
    if book[REPOSITION, slot]:
        for r in range(robots):
            for c in range(3):
                poses[first + r, c] = start_poses[draw, v, r, c]
    heading_trig(poses[first:first + robots], trig[first:first + robots])
    for r in range(robots):
        frozen[slot, r] = False
        visited[slot, r] = False
        for row in range(counters.shape[0]):
            counters[row, slot, r] = 0
        for q in range(robots):
            blocked_prev[slot, r, q] = False
    book[TRIAL, slot] = v
    book[STEP, slot] = 0
    book[COLLISIONS, slot] = 0


@njit(nogil=True, _nrt=False, inline="always")
def load_job(slot, job, sequences, draw_of_job, networks, phys, state, start_poses, poses, trig,
             frozen, visited, blocked_prev, counters, book):
    """Put job (group x sequence) in a slot: its networks in the slot's lanes, from rest."""
    robots = frozen.shape[1]
    g, s = job // sequences, job % sequences
    for row in range(phys.shape[0]):
        for r in range(robots):
            phys[row, slot * robots + r] = networks[g, row, r]
    ctrnn_reset(phys, state, slot * robots, (slot + 1) * robots)   # a t-sequence starts from rest
    book[JOB, slot] = job
    book[GROUP, slot] = g
    book[SEQUENCE, slot] = s
    book[DRAW, slot] = draw_of_job[g, s]
    book[REPOSITION, slot] = 1
    start_trial(slot, start_poses, book[DRAW, slot], 0, poses, trig, frozen, visited,
                blocked_prev, counters, book)


@njit(cache=True, nogil=True, error_model="numpy", _nrt=False)
def run_slots_compiled(jobs, networks, envs, draw_of_job, nest_radius, light, phase2,
                       start_poses, ir_noise, motor_noise, p, axes, table, meta, ntable,
                       ncounts, phys, state, scratch, raw, wheels, poses, trig, motion, moves,
                       flags, blocked, counters, scored, book, out_float, out_int, out_robot):
    """Run the given jobs (indices g * S + s) through the slots; write their outputs (G, S, ...).

    Compiled without numba's reference counting (`_nrt=False`): it allocates nothing (the
    work arrays come from `slot_workspace`), so the arrays passed to the core's step functions
    in the inner loop cost no atomic increments and decrements.
    """
    slots, robots = flags.shape[1], flags.shape[2]
    sequences, trials = envs.shape[0], envs.shape[1]
    frozen, visited = flags[0], flags[1]
    blocked_prev, blocked_now = blocked[0], blocked[1]
    s1, s3, phase2_in_nest, visit_run = counters[0], counters[1], counters[2], counters[3]
    tasks, s1_eff, s3_eff = scored[0], scored[1], scored[2]
    taken = 0
    active = 0
    for slot in range(slots):
        book[JOB, slot] = IDLE
        if taken < jobs.shape[0]:
            load_job(slot, jobs[taken], sequences, draw_of_job, networks, phys, state,
                     start_poses, poses, trig, frozen, visited, blocked_prev, counters, book)
            taken += 1
            active += 1
    while active > 0:
        for slot in range(slots):                     # Trial.read_sensors, per group
            if book[JOB, slot] == IDLE:
                continue
            v, k = book[TRIAL, slot], book[STEP, slot]
            s, d = book[SEQUENCE, slot], book[DRAW, slot]
            lanes = slice(slot * robots, (slot + 1) * robots)
            read_sensors(poses[lanes], trig[lanes], envs[s, v],
                         phase_of_step(k, p.phase1_steps, phase2[d, v]), nest_radius[d, v],
                         light[d, v, 0], light[d, v, 1], ir_noise[d, v], k, p, axes, table,
                         meta, raw[lanes])
        act_compiled(phys, state, raw, ntable, ncounts, scratch, wheels)  # every robot's act
        for slot in range(slots):                     # Trial.advance: every robot's drive,
            if book[JOB, slot] == IDLE:
                continue
            v, k, d = book[TRIAL, slot], book[STEP, slot], book[DRAW, slot]
            lanes = slice(slot * robots, (slot + 1) * robots)
            motion_inputs(poses[lanes], trig[lanes], wheels[lanes], motor_noise[d, v, k],
                          motion[:, lanes])
        drive_compiled(motion, p, moves)
        for slot in range(slots):                     # then the rest of it, per group
            if book[JOB, slot] == IDLE:
                continue
            v, k = book[TRIAL, slot], book[STEP, slot]
            s, d = book[SEQUENCE, slot], book[DRAW, slot]
            g = book[GROUP, slot]
            lanes = slice(slot * robots, (slot + 1) * robots)
            book[COLLISIONS, slot] += settle_step(
                poses[lanes], trig[lanes], moves[:, lanes], frozen[slot], blocked_prev[slot],
                blocked_now[slot], phase_of_step(k, p.phase1_steps, phase2[d, v]),
                nest_radius[d, v], light[d, v, 0], light[d, v, 1], p, s1[slot], s3[slot],
                phase2_in_nest[slot], visit_run[slot], visited[slot])
            steps_run = k + 1
            book[STEP, slot] = steps_run
            early = ends_early(frozen[slot], book[COLLISIONS, slot], p) and steps_run < p.steps
            if not early and steps_run < p.steps:
                continue
            m_ev, u, penalty = score_trial(frozen[slot], visited[slot], phase2_in_nest[slot],
                                           phase2[d, v], s1[slot], s3[slot],
                                           book[COLLISIONS, slot], envs[s, v], p, tasks,
                                           s1_eff, s3_eff)   # Trial.record
            out_float[g, s, v, OUT_M_EV] = m_ev
            out_float[g, s, v, OUT_U] = u
            out_float[g, s, v, OUT_P] = penalty
            out_int[g, s, v, OUT_COLLISIONS] = book[COLLISIONS, slot]
            out_int[g, s, v, OUT_STEPS_RUN] = steps_run
            out_int[g, s, v, OUT_EARLY_END] = 1 if early else 0
            any_frozen = False
            for r in range(robots):
                out_robot[g, s, v, OUT_S1, r] = s1_eff[r]
                out_robot[g, s, v, OUT_S3, r] = s3_eff[r]
                out_robot[g, s, v, OUT_TASK, r] = tasks[r]
                out_robot[g, s, v, OUT_FROZEN, r] = 1 if frozen[slot, r] else 0
                any_frozen = any_frozen or frozen[slot, r]
            book[REPOSITION, slot] = 1 if (early or any_frozen) else 0
            if v + 1 < trials:
                start_trial(slot, start_poses, d, v + 1, poses, trig, frozen, visited,
                            blocked_prev, counters, book)
            elif taken < jobs.shape[0]:
                load_job(slot, jobs[taken], sequences, draw_of_job, networks, phys, state,
                         start_poses, poses, trig, frozen, visited, blocked_prev, counters, book)
                taken += 1
            else:
                book[JOB, slot] = IDLE
                active -= 1


@njit(cache=True, nogil=True)
def slot_workspace(slots, robots):
    """Return the work arrays of `slots` slots of `robots` robots, for `run_slots_compiled`.

    Per lane (slots x robots; slot i's robots are lanes i R .. i R + R - 1): decoded networks,
    network state and scratch, motion inputs and candidate moves (one column per lane), raw
    channels, wheels, poses and heading (cos, sin) (one row per lane; the raw channels stored
    channel by channel, so that the network reads each channel of all lanes along memory,
    about a fifth faster); per slot: the
    frozen/visited flags, the two blocked-pair matrices, the four step counters; the scored
    outputs of one trial; and the slots' bookkeeping.
    """
    lanes = slots * robots
    return (np.zeros((N_DECODED, lanes)), np.zeros((N_STATE, lanes)),
            np.zeros((N_SCRATCH, lanes)), np.zeros((N_RAW, lanes)).T, np.zeros((lanes, 2)),
            np.zeros((lanes, 3)), np.zeros((lanes, 2)), np.zeros((MOTION_ROWS, lanes)),
            np.zeros((MOVE_ROWS, lanes)), np.zeros((2, slots, robots), dtype=np.bool_),
            np.zeros((2, slots, robots, robots), dtype=np.bool_),
            np.zeros((4, slots, robots), dtype=np.int64), np.zeros((3, robots), dtype=np.int64),
            np.zeros((8, slots), dtype=np.int64))


@njit(cache=True, parallel=True, error_model="numpy")
def run_jobs_compiled(networks, envs, draw_of_job, nest_radius, light, phase2, start_poses,
                      ir_noise, motor_noise, p, axes, table, meta, ntable, ncounts, workers,
                      slots, out_float, out_int, out_robot):
    """Share the (group, sequence) jobs among `workers` threads, each running `slots` at once."""
    n_jobs = networks.shape[0] * envs.shape[0]
    for w in prange(workers):
        jobs = np.arange(w, n_jobs, workers)
        (phys, state, scratch, raw, wheels, poses, trig, motion, moves, flags, blocked,
         counters, scored, book) = slot_workspace(max(1, min(slots, jobs.shape[0])),
                                                  networks.shape[2])
        run_slots_compiled(jobs, networks, envs, draw_of_job, nest_radius, light, phase2,
                           start_poses, ir_noise, motor_noise, p, axes, table, meta, ntable,
                           ncounts, phys, state, scratch, raw, wheels, poses, trig, motion,
                           moves, flags, blocked, counters, scored, book, out_float, out_int,
                           out_robot)


numba.config.CACHE_DIR = _previous_cache_dir


COMPILE_MESSAGE = "compiling the batch engine, once, about 40 s (cached in {where})"


def cache_is_cold(dispatcher=None) -> bool:
    """Return whether calling the engine now compiles it (no usable entry in numba's cache).

    Cold: nothing compiled or loaded in this process yet, and numba's index file of
    `run_jobs_compiled` (`*.nbi` under `cache_dir()`) is missing, written by another numba
    version, stale (its source stamp differs) or holds no entry for this function's bytecode
    and this machine's target.
    """
    dispatcher = dispatcher or run_jobs_compiled
    if dispatcher.signatures:
        return False
    cache = getattr(dispatcher, "_cache", None)
    try:
        overloads = cache._cache_file._load_index()
        codegen = dispatcher.targetctx.codegen()
        return not any(cache._index_key(key[0], codegen) == key for key in overloads)
    except Exception:  # noqa: BLE001 - numba internals moved: say nothing rather than fail
        return False


_announced = False  # whether this process has said it compiles (it says so once)


def announce_compile(log=None) -> bool:
    """Say on stderr (or through log) that the engine is about to compile, if it is and this
    process has not said so yet; return whether it did."""
    global _announced
    if _announced or not cache_is_cold():
        return False
    _announced = True
    message = COMPILE_MESSAGE.format(where=cache_dir())
    if log is None:
        print(message, file=sys.stderr, flush=True)
    else:
        log(message)
    return True


def run_jobs(networks, envs, draw_of_job, nest_radius, light, phase2, start_poses, ir_noise,
             motor_noise, p, axes, table, meta, ntable, ncounts, out_float, out_int, out_robot,
             slots: int) -> None:
    """Run every (group, sequence) job, one share per thread in use, `slots` jobs side by side.

    The first call with a cold cache compiles the engine (30-45 s) and says so on stderr.
    """
    announce_compile()
    n_jobs = networks.shape[0] * envs.shape[0]
    workers = max(1, min(numba.get_num_threads(), n_jobs))
    previous = numba.set_parallel_chunksize(1)
    try:
        run_jobs_compiled(networks, envs, draw_of_job, nest_radius, light, phase2, start_poses,
                          ir_noise, motor_noise, p, axes, table, meta, ntable, ncounts, workers,
                          int(slots), out_float, out_int, out_robot)
    finally:
        numba.set_parallel_chunksize(previous)


def set_threads(threads: int) -> int:
    """Use this many threads (0 = all); return the number in use."""
    if threads and threads > 0:
        numba.set_num_threads(min(int(threads), numba.config.NUMBA_NUM_THREADS))
    else:
        numba.set_num_threads(numba.config.NUMBA_NUM_THREADS)
    return numba.get_num_threads()
