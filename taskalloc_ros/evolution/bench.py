"""Study throughput: does `taskalloc study`'s process pool keep every core busy?

`taskalloc bench study` times the engine on one thread (clonal generations, as
`taskalloc bench engine`), then runs a small study of clonal runs (one per worker, each its
engine on one thread) in the process pool of `evolution.study`, and reports the study's
robot-steps per second of wall-clock time (from the runs' timings.log, which records the
robot-steps of each generation) beside workers x the one-thread figure (`ratio`). The
wall-clock time covers everything a study does: starting the worker processes, loading the
compiled engine, evolution's own bookkeeping and checkpoints; `generations_ratio` leaves out
the start (each run's robot-steps over the seconds of its generations, summed over the runs
that ran side by side), which is what a long study approaches. Both compare the study with
the engine alone, on random genotypes; `pool_ratio` compares it with itself: the same study
run again in a pool of one worker (its runs one after the other, on one thread), so the
same work and the same overheads, and asks how close `workers` workers come to `workers`
times as fast.
"""

from __future__ import annotations

import os
import tempfile
import time
from pathlib import Path

import numpy as np

from taskalloc_ros.core.config import Config
from taskalloc_ros.core.evaluate import evaluate_groups
from taskalloc_ros.evolution.run import TIMINGS
from taskalloc_ros.evolution.study import run_study


def logged_generations(folder: Path) -> tuple[int, float]:
    """Return the robot-steps and the seconds of the generations in a run folder's timings.log
    (the generations that record their robot-steps)."""
    steps, seconds = 0, 0.0
    for line in (folder / TIMINGS).read_text(encoding="utf-8").splitlines():
        parts = line.split()
        if parts[:1] == ["generation"] and "robot_steps" in parts:
            steps += int(parts[parts.index("robot_steps") + 1])
            seconds += float(parts[parts.index("total_s") + 1])
    return steps, seconds


def one_thread_rate(cfg: Config, *, repeats: int = 3, seed: int = 0) -> float:
    """Return the engine's robot-steps per second on one thread (median of clonal generations)."""
    from taskalloc_ros.engine.batch import set_threads
    from taskalloc_ros.engine.bench import clonal_generation, robot_steps

    one = cfg.with_overrides({"engine": {"threads": 1}}, source="study benchmark")
    groups = clonal_generation(one, seed)
    previous = set_threads(1)
    try:
        evaluate_groups(groups[:1], one, run_seed=seed, sequences=["A"])   # load the engine
        rates = []
        for generation in range(repeats):
            started = time.perf_counter()
            evaluation = evaluate_groups(groups, one, run_seed=seed, generation=generation)
            rates.append(robot_steps(evaluation) / (time.perf_counter() - started))
    finally:
        set_threads(previous)
    return float(np.median(rates))


def timed_study(study: Config, workers: int) -> tuple[float, list[tuple[int, float]]]:
    """Run the study in a fresh folder with `workers` workers; return its wall-clock seconds
    and each run's logged (robot-steps, seconds of its generations)."""
    with tempfile.TemporaryDirectory(prefix="taskalloc-bench-study-") as tmp:
        started = time.perf_counter()
        outcomes = run_study(Path(tmp) / "study", study, workers=workers)
        wall = time.perf_counter() - started
        failed = [run.name for run, _, error in outcomes if error is not None]
        if failed:
            raise RuntimeError(f"study benchmark: runs failed: {', '.join(failed)}")
        return wall, [logged_generations(run.folder) for run, _, _ in outcomes]


def study_benchmark(cfg: Config, *, generations: int = 40, workers: int | None = None,
                    repeats: int = 3, seed: int = 0) -> dict:
    """Run a clonal study of one run per worker in the process pool; return its throughput."""
    from taskalloc_ros.engine.bench import load_average

    workers = workers or os.cpu_count() or 1
    load_before = load_average()
    single = one_thread_rate(cfg, repeats=repeats, seed=seed)
    study = cfg.with_overrides({
        "evolution": {"generations": generations},
        "study": {"conditions": ["clonal"], "seeds": list(range(1, workers + 1))},
    }, source="study benchmark")
    wall, logged = timed_study(study, workers)
    steps = sum(count for count, _ in logged)
    rate = steps / wall
    one_thread = study.with_overrides({"engine": {"threads": 1}}, source="study benchmark")
    one_wall, one_logged = timed_study(one_thread, 1)       # the same runs, one at a time
    one_worker = sum(count for count, _ in one_logged) / one_wall
    # while the runs ran side by side: the sum of each run's own robot-steps per second
    running = sum(count / seconds for count, seconds in logged if seconds > 0)
    return {"benchmark": "study", "runs": workers, "workers": workers,
            "generations": generations, "robot_steps": steps, "wall_s": round(wall, 2),
            "study_robot_steps_per_s": round(rate),
            "one_thread_robot_steps_per_s": round(single),
            "workers_x_one_thread": round(workers * single),
            "ratio": round(rate / (workers * single), 3),
            "generations_robot_steps_per_s": round(running),
            "generations_ratio": round(running / (workers * single), 3),
            "one_worker_robot_steps_per_s": round(one_worker),
            "pool_ratio": round(rate / (workers * one_worker), 3),
            "load_avg_1m": load_before, "load_avg_1m_end": load_average(),
            "cpus": os.cpu_count()}
