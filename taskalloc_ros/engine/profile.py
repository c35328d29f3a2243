"""Where the batch engine's time goes: each part of a step timed alone on recorded states.

`taskalloc bench profile` records the states of a few clonal-generation groups through their
first trial (the engine's own one-group cycle, `batch.step_compiled`), lays them out in slots
as the engine does (slot i's robots are lanes i R .. i R + R - 1), and then runs each part of
the step on those states, in a compiled loop over the recorded steps, with the very functions
the engine inlines:

    ir        sensors.read_ir, per group
    floor     sensors.read_floor, per robot
    camera    sensors.lit_light + sensors.read_camera, per group
    network   ctrnn.ctrnn_step on every lane (batch.act_compiled)
    drive     robot.motion_inputs per group + robot.candidate_moves on every lane
    settle    trial.settle_step per group: collisions, freezing, nest and site counters

and, to compare with their sum, the whole engine (`batch.run_jobs`, one thread) on the same
groups; the rest of its time is the slot loop's bookkeeping (phases, early ends, scoring,
refilling slots). Beside it, the Python around the engine in `evaluate_groups` (draws,
decoding, results) per robot-step of a whole generation.
"""

from __future__ import annotations

import time

import numba
import numpy as np
from numba import njit

from ..core.config import Config
from ..core.ctrnn import N_SCRATCH, N_STATE, CTRNNController, decode_group
from ..core.evaluate import build_draws, evaluate_groups
from ..core.model import Model
from ..core.params import N_RAW
from ..core.robot import MOTION_ROWS, MOVE_ROWS, heading_trig, motion_inputs
from ..core.sensors import lit_light, read_camera, read_floor, read_ir
from ..core.trial import phase_of_step, settle_step
from . import batch
from .bench import clonal_generation, load_average

PARTS = ("ir", "floor", "camera", "network", "drive", "settle")

_previous_cache_dir = numba.config.CACHE_DIR
numba.config.CACHE_DIR = str(batch.cache_dir())   # beside the engine's build of the same core


def record_states(cfg: Config, groups: np.ndarray, seed: int = 0) -> dict:
    """Run each group through trial 0 of t-sequence 0 (generation 0); return its states per step.

    Arrays have a leading step axis T (the longest trial) and one lane per robot, groups side
    by side; `length[g]` is how many steps group g ran (a part reads step t % length[g]).
    """
    model = Model.from_config(cfg)
    p = model.params
    n_groups, robots = groups.shape[0], groups.shape[1]
    draws = build_draws(cfg, n_groups, robots, ["A"], seed, 0, 0)
    steps = int(cfg["trial"]["steps"])
    lanes = n_groups * robots
    shape = {"poses": (steps, lanes, 3), "trig": (steps, lanes, 2), "raw": (steps, lanes, N_RAW),
             "state": (steps, N_STATE, lanes), "motion": (steps, MOTION_ROWS, lanes),
             "moves": (steps, MOVE_ROWS, lanes), "frozen": (steps, lanes),
             "blocked": (steps, n_groups, robots, robots)}
    rec = {name: np.zeros(dims, dtype=np.bool_ if name in ("frozen", "blocked") else np.float64)
           for name, dims in shape.items()}
    length = np.zeros(n_groups, dtype=np.int64)
    phase_of = np.zeros((n_groups, steps), dtype=np.int64)
    for g in range(n_groups):
        d = draws.draw_of_job[g, 0]
        trial = draws.trials[d][0]
        phys = decode_group(groups[g], cfg)
        state = np.zeros((N_STATE, robots))
        controller = CTRNNController(groups[g][0], cfg)
        state[:] = controller.state[:, :1]
        poses = np.array(trial.start_poses, dtype=np.float64)
        trig = np.zeros((robots, 2))
        heading_trig(poses, trig)
        frozen = np.zeros(robots, dtype=np.bool_)
        blocked = np.zeros((2, robots, robots), dtype=np.bool_)
        counters = np.zeros((4, robots), dtype=np.int64)
        visited = np.zeros(robots, dtype=np.bool_)
        raw, scratch = np.zeros((robots, N_RAW)), np.zeros((N_SCRATCH, robots))
        wheels = np.zeros((robots, 2))
        motion, moves = np.zeros((MOTION_ROWS, robots)), np.zeros((MOVE_ROWS, robots))
        lane = slice(g * robots, (g + 1) * robots)
        collisions = 0
        for k in range(steps):
            rec["poses"][k, lane], rec["trig"][k, lane] = poses, trig
            rec["state"][k, :, lane], rec["frozen"][k, lane] = state, frozen
            rec["blocked"][k, g] = blocked[0]
            phase = phase_of_step(k, p.phase1_steps, trial.phase2_steps)
            phase_of[g, k] = phase
            collisions += batch.step_compiled(
                k, phase, 0, trial.nest_radius, trial.light_x, trial.light_y, trial.ir_noise,
                trial.motor_noise, phys, state, raw, scratch, wheels, poses, trig, frozen,
                blocked[0], blocked[1], counters[0], counters[1], counters[2], counters[3],
                visited, p, model.ir_axes, model.ir_table, model.ir_table_meta,
                model.neuron_table, model.neuron_counts, motion, moves)
            rec["raw"][k, lane], rec["motion"][k, :, lane] = raw, motion
            rec["moves"][k, :, lane] = moves
            length[g] = k + 1
            if collisions > p.max_collisions or frozen.all():
                break
    rec.update(length=length, phase=phase_of, draws=draws, model=model,
               networks=np.ascontiguousarray(np.concatenate(
                   [decode_group(group, cfg) for group in groups], axis=1)))
    return rec


@njit(cache=True, nogil=True, error_model="numpy", _nrt=False)
def time_ir(steps, length, poses, trig, ir_noise, p, axes, table, meta, raw):
    robots = raw.shape[0] // length.shape[0]
    for t in range(steps):
        for g in range(length.shape[0]):
            k = t % length[g]
            lanes = slice(g * robots, (g + 1) * robots)
            read_ir(poses[k, lanes], trig[k, lanes], axes, ir_noise[g], k, p, table, meta,
                    raw[lanes])


@njit(cache=True, nogil=True, error_model="numpy", _nrt=False)
def time_floor(steps, length, poses, nest_radius, p, raw):
    robots = raw.shape[0] // length.shape[0]
    for t in range(steps):
        for g in range(length.shape[0]):
            k = t % length[g]
            for r in range(g * robots, (g + 1) * robots):
                raw[r, 8] = read_floor(poses[k, r, 0], poses[k, r, 1], nest_radius[g], 0, p)


@njit(cache=True, nogil=True, error_model="numpy", _nrt=False)
def time_camera(steps, length, poses, trig, phase, light, p, raw):
    robots = raw.shape[0] // length.shape[0]
    for t in range(steps):
        for g in range(length.shape[0]):
            k = t % length[g]
            lanes = slice(g * robots, (g + 1) * robots)
            lx, ly, colour = lit_light(phase[g, k], light[g, 0], light[g, 1])
            read_camera(poses[k, lanes], trig[k, lanes], lx, ly, colour, p, raw[lanes])


@njit(cache=True, nogil=True, error_model="numpy", _nrt=False)
def time_network(steps, length, raw_steps, phys, state_steps, ntable, ncounts, raw, state,
                 scratch, wheels, run):
    robots = raw.shape[0] // length.shape[0]
    for t in range(steps):
        for g in range(length.shape[0]):        # the lanes' inputs of this step, as the
            k = t % length[g]                   # sensors left them
            for r in range(g * robots, (g + 1) * robots):
                for c in range(raw.shape[1]):
                    raw[r, c] = raw_steps[k, r, c]
                if t % 64 == 0:
                    for row in range(state.shape[0]):
                        state[row, r] = state_steps[k, row, r]
        if run:
            batch.act_compiled(phys, state, raw, ntable, ncounts, scratch, wheels)


@njit(cache=True, nogil=True, error_model="numpy", _nrt=False)
def time_drive(steps, length, poses, trig, motion_steps, motor_noise, p, wheels, motion,
               moves):
    robots = motion.shape[1] // length.shape[0]
    for t in range(steps):
        for g in range(length.shape[0]):
            k = t % length[g]
            lanes = slice(g * robots, (g + 1) * robots)
            for r in range(g * robots, (g + 1) * robots):
                wheels[r, 0] = motion_steps[k, 5, r]
                wheels[r, 1] = motion_steps[k, 6, r]
            motion_inputs(poses[k, lanes], trig[k, lanes], wheels[lanes], motor_noise[g, k],
                          motion[:, lanes])
        batch.drive_compiled(motion, p, moves)


@njit(cache=True, nogil=True, error_model="numpy", _nrt=False)
def time_settle(steps, length, poses_steps, trig_steps, moves_steps, frozen_steps,
                blocked_steps, phase, nest_radius, light, p, poses, trig, frozen, blocked_prev,
                blocked_now, counters, visited, run):
    robots = poses.shape[0] // length.shape[0]
    collisions = 0
    for t in range(steps):
        for g in range(length.shape[0]):
            k = t % length[g]
            lanes = slice(g * robots, (g + 1) * robots)
            for r in range(g * robots, (g + 1) * robots):   # the step's state, restored
                for c in range(3):
                    poses[r, c] = poses_steps[k, r, c]
                trig[r, 0], trig[r, 1] = trig_steps[k, r, 0], trig_steps[k, r, 1]
                frozen[r] = frozen_steps[k, r]
            for r in range(robots):
                for q in range(robots):
                    blocked_prev[g, r, q] = blocked_steps[k, g, r, q]
            if not run:
                continue
            collisions += settle_step(
                poses[lanes], trig[lanes], moves_steps[k, :, lanes], frozen[lanes],
                blocked_prev[g], blocked_now[g], phase[g, k], nest_radius[g], light[g, 0],
                light[g, 1], p, counters[0, g], counters[1, g], counters[2, g],
                counters[3, g], visited[lanes])
    return collisions


numba.config.CACHE_DIR = _previous_cache_dir


def _best_of(repeats: int, call) -> float:
    """Return the shortest wall time of `repeats` calls."""
    best = float("inf")
    for _ in range(repeats):
        started = time.perf_counter()
        call()
        best = min(best, time.perf_counter() - started)
    return best


def part_timings(rec: dict, steps: int, repeats: int) -> dict[str, float]:
    """Return each part's seconds for `steps` steps of every recorded group (best of repeats)."""
    model, draws = rec["model"], rec["draws"]
    p = model.params
    n_groups = rec["length"].shape[0]
    lanes = rec["raw"].shape[1]
    robots = lanes // n_groups
    d = draws.draw_of_job[:, 0]
    ir_noise = np.ascontiguousarray(draws.ir_noise[d, 0])
    motor_noise = np.ascontiguousarray(draws.motor_noise[d, 0])
    nest_radius = np.ascontiguousarray(draws.nest_radius[d, 0])
    light = np.ascontiguousarray(draws.light[d, 0])
    length, phase = rec["length"], rec["phase"]
    raw = np.zeros_like(batch.slot_workspace(n_groups, robots)[3])   # the engine's layout
    state = np.ascontiguousarray(rec["state"][0])
    scratch, wheels = np.zeros((N_SCRATCH, lanes)), np.zeros((lanes, 2))
    motion, moves = np.zeros((MOTION_ROWS, lanes)), np.zeros((MOVE_ROWS, lanes))
    poses, trig = np.zeros((lanes, 3)), np.zeros((lanes, 2))
    frozen, visited = np.zeros(lanes, dtype=np.bool_), np.zeros(lanes, dtype=np.bool_)
    blocked = np.zeros((2, n_groups, robots, robots), dtype=np.bool_)
    counters = np.zeros((4, n_groups, robots), dtype=np.int64)
    def network(run):
        return lambda: time_network(steps, length, rec["raw"], rec["networks"], rec["state"],
                                    model.neuron_table, model.neuron_counts, raw, state,
                                    scratch, wheels, run)

    def settle(run):
        return lambda: time_settle(steps, length, rec["poses"], rec["trig"], rec["moves"],
                                   rec["frozen"], rec["blocked"], phase, nest_radius, light, p,
                                   poses, trig, frozen, blocked[0], blocked[1], counters,
                                   visited, run)

    calls = {
        "ir": lambda: time_ir(steps, length, rec["poses"], rec["trig"], ir_noise, p,
                              model.ir_axes, model.ir_table, model.ir_table_meta, raw),
        "floor": lambda: time_floor(steps, length, rec["poses"], nest_radius, p, raw),
        "camera": lambda: time_camera(steps, length, rec["poses"], rec["trig"], phase, light,
                                      p, raw),
        "network": network(True), "network_inputs": network(False),
        "drive": lambda: time_drive(steps, length, rec["poses"], rec["trig"], rec["motion"],
                                    motor_noise, p, wheels, motion, moves),
        "settle": settle(True), "settle_inputs": settle(False),
    }
    for call in calls.values():   # compile (or load) and warm up
        call()
    seconds = {name: _best_of(repeats, call) for name, call in calls.items()}
    for name in ("network", "settle"):   # less the copying-in of each step's recorded state
        seconds[name] = max(seconds[name] - seconds.pop(name + "_inputs"), 0.0)
    return seconds


def profile_benchmark(cfg: Config, *, repeats: int = 3, seed: int = 0,
                      groups: np.ndarray | None = None, population: str = "random") -> dict:
    """Return ns per robot-step of each part, of the whole engine on one thread, and of the
    Python around it, with each one's share of the engine's one-thread time.

    `groups` defaults to a random clonal generation; the first `engine.slots` of them are
    profiled part by part."""
    load_before = load_average()
    slots = int(cfg["engine"]["slots"])
    if groups is None:
        groups = clonal_generation(cfg, seed)
    profiled = groups[:slots]
    rec = record_states(cfg, profiled, seed)
    robots = groups.shape[1]
    steps = int(cfg["trial"]["steps"])
    parts = part_timings(rec, steps, repeats)
    per_step = 1e9 / (steps * profiled.shape[0] * robots)
    ns = {name: seconds * per_step for name, seconds in parts.items()}

    threads_before = numba.get_num_threads()
    batch.set_threads(1)
    try:
        whole = cfg.with_overrides({"engine": {"threads": 1}}, source="profile")
        evaluate_groups(profiled[:1], whole, run_seed=seed, sequences=["A"])   # load
        timings = []
        for generation in range(repeats):
            started = time.perf_counter()
            done = evaluate_groups(profiled, whole, run_seed=seed, generation=generation)
            timings.append((time.perf_counter() - started, int(done.steps_run.sum()) * robots))
        engine_ns = min(seconds / count for seconds, count in timings) * 1e9
        generation_ns = _python_overhead_ns(groups, whole, seed, repeats)
    finally:
        numba.set_num_threads(threads_before)
    ns["bookkeeping"] = max(engine_ns - sum(ns.values()), 0.0)
    rows = {name: {"ns": round(value, 1), "share": round(value / engine_ns, 3)}
            for name, value in ns.items()}
    return {"benchmark": "profile", "population": population,
            "groups": int(profiled.shape[0]), "robots": robots,
            "steps": steps, "recorded_steps": [int(n) for n in rec["length"]],
            "engine_ns_per_robot_step": round(engine_ns, 1), "parts": rows,
            "python_ns_per_robot_step": round(generation_ns, 1),
            "load_avg_1m": load_before, "load_avg_1m_end": load_average()}


def _python_overhead_ns(groups, cfg: Config, seed: int, repeats: int) -> float:
    """Return the ns per robot-step a whole generation's evaluate_groups spends outside run_jobs."""
    from . import evaluate as engine_evaluate

    inside = []
    run_jobs = engine_evaluate.run_jobs

    def timed_run_jobs(*args, **kwargs):
        started = time.perf_counter()
        run_jobs(*args, **kwargs)
        inside.append(time.perf_counter() - started)

    engine_evaluate.run_jobs = timed_run_jobs
    try:
        best = float("inf")
        for generation in range(repeats):
            started = time.perf_counter()
            done = evaluate_groups(groups, cfg, run_seed=seed, generation=generation)
            outside = time.perf_counter() - started - inside[-1]
            best = min(best, outside / (int(done.steps_run.sum()) * groups.shape[1]))
    finally:
        engine_evaluate.run_jobs = run_jobs
    return best * 1e9


def format_table(result: dict) -> str:
    """Return the profile as a text table: part, ns per robot-step, share of the engine."""
    lines = [f"{'part':<12} {'ns/robot-step':>14} {'share':>7}"]
    for name, row in result["parts"].items():
        lines.append(f"{name:<12} {row['ns']:>14.1f} {100 * row['share']:>6.1f}%")
    lines.append(f"{'engine':<12} {result['engine_ns_per_robot_step']:>14.1f} {'100.0%':>7}"
                 "   (one thread, whole slot loop)")
    lines.append(f"{'python':<12} {result['python_ns_per_robot_step']:>14.1f}"
                 "           (evaluate_groups outside the engine: draws, decoding, results)")
    return "\n".join(lines)
