"""`taskalloc bench`: measure the batch engine (speed, compile, profile, memory), the study's
process pool and the node graph."""

from __future__ import annotations

import argparse
import importlib
import json
import sys

from ..core.config import ConfigError, load_config
from ..postevaluation.shipped import (ShipError, default_replay_group, load_shipped,
                                      shipped_dir)

NAME = "bench"
HELP = ("benchmark the batch engine, a study's process pool and the node graph; print one JSON "
        "line per benchmark")
WHICH = ("engine", "profile", "study", "memory", "graph", "all")
POPULATIONS = ("random", "evolved")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("which", nargs="?", choices=WHICH, default="all",
                        help="engine: clonal-generation speed vs the core, compile time; profile: "
                             "ns per robot-step of each part of a step (a table on stderr); "
                             "study: a small study in the process pool, its robot-steps/s vs "
                             "workers x one thread; memory: resident memory over consecutive "
                             "generations; graph: the ROS 2 node graph; all (default): each in "
                             "turn")
    parser.add_argument("--config", action="append", default=[],
                        help="config overlay (repeatable; applied in order over default.yaml)")
    parser.add_argument("--repeats", type=int, default=3,
                        help="engine: generations timed (the median is reported)")
    parser.add_argument("--generations", type=int, default=50,
                        help="memory: consecutive generation-sized evaluations")
    parser.add_argument("--study-generations", type=int, default=40,
                        help="study: generations of each run of the study")
    parser.add_argument("--threads", type=int, default=None,
                        help="engine threads (default: config engine.threads; 0 = all cores)")
    parser.add_argument("--seed", type=int, default=0, help="seed of the genotypes and trials")
    parser.add_argument("--population", choices=POPULATIONS, default="random",
                        help="engine, profile: the groups timed. random (default): a random "
                             "clonal generation, whose robots soon scatter and freeze; evolved: "
                             "every group the best shipped evo-aclonal-single group "
                             "(examples/groups/), evaluated under its own model: robots that "
                             "stay in the crowded nest and forage, as in a run past its first "
                             "generations")
    parser.add_argument("--no-compile", action="store_true",
                        help="engine: skip measuring the first-run compile time")
    parser.add_argument("--soak-seconds", type=float, default=None,
                        help="graph: seconds of the soak (continuous evaluation in separate "
                             "processes; default 600, 0: none)")
    parser.add_argument("--short-soak", action="store_true", help="graph: a 120 s soak")


def run_graph_benchmark(configs: list[str], soak: list[str] | None = None) -> int:
    """Run taskalloc_ros.graph.bench:main() if that module exists; return its exit code."""
    try:
        module = importlib.import_module("taskalloc_ros.graph.bench")
    except ModuleNotFoundError as error:
        if error.name not in ("taskalloc_ros.graph", "taskalloc_ros.graph.bench"):
            raise
        print("taskalloc bench: graph benchmark not available (no taskalloc_ros.graph.bench); "
              "skipped", file=sys.stderr)
        return 0
    try:
        argv = [word for path in configs for word in ("--config", path)] + list(soak or [])
        return int(module.main(argv) or 0)
    except SystemExit as stop:
        return stop.code if isinstance(stop.code, int) else 1


def population_groups(population: str, cfg):
    """Return (config, groups) the engine and profile benchmarks time.

    random: (cfg, None), the benchmarks draw a random clonal generation. evolved: the best
    shipped evo-aclonal-single group repeated to a clonal generation's size, with the model
    it was evolved under and cfg's engine settings.
    """
    if population == "random":
        return cfg, None
    import numpy as np

    shipped = default_replay_group(load_shipped())
    if shipped is None:
        raise ShipError(f"no shipped groups in {shipped_dir()}")
    timed = shipped.cfg.with_overrides({"engine": cfg["engine"]}, source="taskalloc bench")
    count = int(cfg["evolution"]["groups_clonal"])
    return timed, np.repeat(shipped.group[np.newaxis], count, axis=0)


def main(args: argparse.Namespace) -> int:
    if args.repeats < 1 or args.generations < 1 or args.study_generations < 1:
        print("taskalloc bench: --repeats, --generations and --study-generations must be at "
              "least 1", file=sys.stderr)
        return 2
    try:
        cfg = load_config(*args.config)
        if args.threads is not None:
            cfg = cfg.with_overrides({"engine": {"threads": args.threads}}, source="--threads")
    except ConfigError as error:
        print(f"taskalloc bench: {error}", file=sys.stderr)
        return 2
    from ..engine import bench

    try:
        timed_cfg, groups = population_groups(args.population, cfg)
    except ShipError as error:
        print(f"taskalloc bench: --population {args.population}: {error}", file=sys.stderr)
        return 2
    code = 0
    if args.which in ("engine", "all"):
        print(json.dumps(bench.engine_benchmark(timed_cfg, repeats=args.repeats, seed=args.seed,
                                                compile_time=not args.no_compile, groups=groups,
                                                population=args.population)), flush=True)
    if args.which in ("profile", "all"):
        from ..engine import profile

        result = profile.profile_benchmark(timed_cfg, repeats=args.repeats, seed=args.seed,
                                           groups=groups, population=args.population)
        print(profile.format_table(result), file=sys.stderr, flush=True)
        print(json.dumps(result), flush=True)
    if args.which in ("study", "all"):
        from ..evolution.bench import study_benchmark

        print(json.dumps(study_benchmark(cfg, generations=args.study_generations,
                                         repeats=args.repeats, seed=args.seed)), flush=True)
    if args.which in ("memory", "all"):
        print(json.dumps(bench.memory_benchmark(cfg, generations=args.generations,
                                                seed=args.seed)), flush=True)
    if args.which in ("graph", "all"):
        soak = ["--short-soak"] if args.short_soak else []
        if args.soak_seconds is not None:
            soak += ["--soak-seconds", str(args.soak_seconds)]
        code = run_graph_benchmark(args.config, soak)
    return code
