"""Benchmarks of the batch engine: speed on a clonal generation, compile time, memory.

Each benchmark returns one JSON-ready dict; `taskalloc bench` prints them as JSON lines. A
robot-step is one robot through one 0.1 s cycle (sensors, network, motion); trials that end
early count only the steps they ran. Timings are wall-clock with the machine's 1-minute load
average beside them, since other processes share the cores.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile
import time

import numpy as np

from ..core.config import Config
from ..core.ctrnn import N_GENES
from ..core.evaluate import evaluate_groups

# The smallest trial that compiles the engine (the compiled code does not depend on lengths).
_TINY = {"trial": {"steps": 10, "phase1_steps": 3, "phase2_steps_range": [3, 4]}}


def clonal_generation(cfg: Config, seed: int = 0) -> np.ndarray:
    """Return a clonal generation's groups: one random genotype per group, cloned R times."""
    groups = int(cfg["evolution"]["groups_clonal"])
    robots = int(cfg["trial"]["robots"])
    genotypes = np.random.default_rng(seed).uniform(size=(groups, 1, N_GENES))
    return np.repeat(genotypes, robots, axis=1)


def robot_steps(result) -> int:
    """Return the robot-steps a GroupEvaluation simulated."""
    return int(result.steps_run.sum()) * int(result.tasks.shape[-1])


def load_average() -> float:
    """Return the 1-minute load average (0.0 where the system does not say)."""
    try:
        return round(os.getloadavg()[0], 2)
    except OSError:
        return 0.0


def rss_mb() -> float:
    """Return this process's resident memory in MiB (Linux /proc; 0.0 elsewhere)."""
    try:
        with open("/proc/self/statm", encoding="ascii") as handle:
            pages = int(handle.read().split()[1])
    except (OSError, ValueError, IndexError):
        return 0.0
    return pages * os.sysconf("SC_PAGE_SIZE") / 2**20


def compile_probe() -> None:
    """Import the engine and run it once on a tiny batch; print seconds and cache use as JSON.

    Run in a fresh process (see `measure_compile`), so that the time covers loading or
    compiling the engine's code and nothing else.
    """
    from ..core.config import load_config

    started = time.perf_counter()
    from . import batch

    cfg = load_config().with_overrides(_TINY)
    evaluate_groups(np.full((1, 2, N_GENES), 0.5), cfg, run_seed=0, sequences=["A"])
    seconds = time.perf_counter() - started
    stats = batch.run_jobs_compiled.stats
    print(json.dumps({"seconds": round(seconds, 3), "cache_hits": sum(stats.cache_hits.values()),
                      "cache_misses": sum(stats.cache_misses.values())}))


def measure_compile() -> dict:
    """Return the engine's first-run compile time and its load time from the cache.

    Two fresh processes share an empty TASKALLOC_CACHE_DIR: the first compiles and writes
    the cache, the second must load it (cache_hit) instead of compiling again.
    """
    runs = []
    with tempfile.TemporaryDirectory(prefix="taskalloc-bench-cache-") as cache:
        env = dict(os.environ, TASKALLOC_CACHE_DIR=cache)
        for _ in range(2):
            done = subprocess.run(
                [sys.executable, "-c", "from taskalloc_ros.engine.bench import compile_probe; "
                                       "compile_probe()"],
                env=env, capture_output=True, text=True, check=False)
            if done.returncode != 0:
                raise RuntimeError(f"compile probe failed: {done.stderr.strip()[-2000:]}")
            runs.append(json.loads(done.stdout.strip().splitlines()[-1]))
    first, second = runs
    return {"compile_s": first["seconds"], "cached_load_s": second["seconds"],
            "cache_hit": second["cache_hits"] > 0 and second["cache_misses"] == 0}


def engine_benchmark(cfg: Config, *, repeats: int = 3, seed: int = 0, compile_time: bool = True,
                     core_sequence: str = "ABA", groups: np.ndarray | None = None,
                     population: str = "random") -> dict:
    """Time the engine on a generation's groups and the reference core on one group.

    `groups` defaults to a random clonal generation (`population` names what they are, for
    the output). The engine's figure is the median of `repeats` generations (each with its
    own trial seeds, as in evolution); the core runs the first group on one t-sequence.
    """
    from .batch import set_threads

    load_before = load_average()
    result = {"benchmark": "engine", "population": population}
    if compile_time:
        result.update(measure_compile())
    if groups is None:
        groups = clonal_generation(cfg, seed)
    threads = set_threads(int(cfg["engine"]["threads"]))
    evaluate_groups(groups[:1], cfg.with_overrides(_TINY), run_seed=seed, sequences=["A"])  # load
    walls, cpus, steps = [], [], []
    for generation in range(repeats):
        wall, cpu = time.perf_counter(), time.process_time()
        evaluation = evaluate_groups(groups, cfg, run_seed=seed, generation=generation)
        walls.append(time.perf_counter() - wall)
        cpus.append(time.process_time() - cpu)
        steps.append(robot_steps(evaluation))
    order = int(np.argsort(walls)[len(walls) // 2])
    wall_core = time.perf_counter()
    core = evaluate_groups(groups[:1], cfg, run_seed=seed, sequences=[core_sequence],
                           engine="core")
    core_rate = robot_steps(core) / (time.perf_counter() - wall_core)
    rate = steps[order] / walls[order]
    result.update({
        "robot_steps_per_s": round(rate), "generation_s": round(walls[order], 3),
        "groups": int(groups.shape[0]), "robots": int(groups.shape[1]),
        "sequences": len(cfg["evaluation"]["sequences"]), "robot_steps": steps[order],
        "threads": threads, "cpu_s": round(cpus[order], 3),
        "robot_steps_per_cpu_s": round(steps[order] / cpus[order]),
        "core_robot_steps_per_s": round(core_rate), "ratio": round(rate / core_rate, 1),
        "load_avg_1m": load_before, "load_avg_1m_end": load_average(),
        "cpus": os.cpu_count()})
    return result


def memory_benchmark(cfg: Config, *, generations: int = 50, seed: int = 0) -> dict:
    """Return resident memory across consecutive clonal-generation evaluations.

    One generation first warms up (code loaded, allocator pools sized); rss_growth_mb is the
    change from after the first measured generation to after the last: a leak would make it
    grow with `generations`.
    """
    groups = clonal_generation(cfg, seed)
    start = rss_mb()
    evaluate_groups(groups, cfg, run_seed=seed, generation=generations)   # warm-up
    samples = []
    for generation in range(generations):
        evaluate_groups(groups, cfg, run_seed=seed, generation=generation)
        samples.append(rss_mb())
    return {"benchmark": "memory", "generations": generations, "groups": int(groups.shape[0]),
            "rss_before_mb": round(start, 1), "rss_first_mb": round(samples[0], 1),
            "rss_last_mb": round(samples[-1], 1), "rss_max_mb": round(max(samples), 1),
            "rss_growth_mb": round(samples[-1] - samples[0], 1), "load_avg_1m": load_average()}
