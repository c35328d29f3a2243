"""`taskalloc bench graph`: lockstep throughput of the node graph, one JSON line per layout.

Layouts, one-process first: every node in one process and one executor; then the simulator
and each controller in a process of its own (plus this process, the manager). Each layout
runs one warm-up trial, then times full trials of a random CTRNN group (5 robots).

Then a soak: `--soak-seconds` (600; 120 with --short-soak) of continuous evaluation in separate
processes, a new random group for every evaluation of one t-sequence (ABA, BAB, ABA, ...),
reporting steps/s, faults, respawns and every node's resident memory (RSS) after the warm-up
and at the end.
"""
from __future__ import annotations

import json
import os
import sys
import time

import numpy as np

from ..core.config import load_config
from ..core.randomness import STREAM_DEMO


def measure(cfg, *, processes: bool, sequences=("ABA", "BAB"), seed: int = 0) -> dict:
    """Return the layout's JSON record: steps per second over the timed sequences."""
    from .evaluator import LiveGraph

    robots = int(cfg["trial"]["robots"])
    group = np.random.default_rng(seed).uniform(size=(1, robots, int(cfg["evolution"]["genes"])))
    with LiveGraph(cfg, processes=processes, private=True) as graph:
        graph.evaluate(group, run_seed=seed, stream=STREAM_DEMO, sequences=["A"])  # warm up
        began = time.perf_counter()
        result = graph.evaluate(group, run_seed=seed + 1, stream=STREAM_DEMO,
                                sequences=list(sequences))
        seconds = time.perf_counter() - began
    steps = int(result.evaluation.steps_run.sum())
    return {"benchmark": "graph", "steps_per_s": round(steps / seconds, 1),
            "processes": 1 if not processes else robots + 2, "robots": robots,
            "executor": cfg["graph"]["executor"], "steps": steps, "seconds": round(seconds, 3),
            "load_1min": round(os.getloadavg()[0], 2), "cpus": os.cpu_count()}


def rss_kib(pid: int | str = "self") -> int | None:
    """Return a process's resident memory in KiB (/proc, Linux), None if it is gone."""
    try:
        with open(f"/proc/{pid}/status", encoding="ascii") as f:
            return next(int(line.split()[1]) for line in f if line.startswith("VmRSS:"))
    except (OSError, StopIteration, ValueError):
        return None


def node_memory(graph) -> dict:
    """Return {node: RSS KiB} of the graph's node processes and of this one (the manager)."""
    return {**graph.processes.rss_kib(), "manager": rss_kib()}


def soak(cfg, *, seconds: float, sequences=("ABA", "BAB"), seed: int = 0) -> dict:
    """Evaluate new random groups through the graph (separate processes) for `seconds`.

    Each evaluation is one t-sequence (genotypes sent, controllers reset), cycling through
    `sequences`; the soak ends after the evaluation during which `seconds` passed.

    Returns the soak's JSON record: steps/s over the whole soak, evaluations, faults (retried
    sequences), respawns, and {node: [RSS MiB after the warm-up, at the end]}.
    """
    from .evaluator import LiveGraph

    robots, genes = int(cfg["trial"]["robots"]), int(cfg["evolution"]["genes"])
    rng = np.random.default_rng(seed)
    steps = evaluations = trials = faults = 0
    with LiveGraph(cfg, processes=True, private=True) as graph:
        graph.evaluate(rng.uniform(size=(1, robots, genes)), run_seed=seed, stream=STREAM_DEMO,
                       sequences=["A"])  # warm up
        first = node_memory(graph)
        began = time.perf_counter()
        while time.perf_counter() - began < seconds:  # one t-sequence per evaluation
            sequence = sequences[evaluations % len(sequences)]
            result = graph.evaluate(rng.uniform(size=(1, robots, genes)), run_seed=seed,
                                    generation=evaluations, stream=STREAM_DEMO,
                                    sequences=[sequence])
            steps += int(result.evaluation.steps_run.sum())
            trials, faults = trials + len(result.fitness), faults + len(result.faults)
            evaluations += 1
        elapsed = time.perf_counter() - began
        last = node_memory(graph)
        respawns = sum(e["event"] == "respawned" for e in graph.processes.events)
    mib = {node: [round(first[node] / 1024, 1) if first.get(node) else None,
                  round(last[node] / 1024, 1) if last.get(node) else None] for node in last}
    return {"benchmark": "graph_soak", "steps_per_s": round(steps / elapsed, 1),
            "seconds": round(elapsed, 1), "steps": steps, "evaluations": evaluations,
            "trials": trials, "faults": faults, "respawns": respawns,
            "rss_mib_first_last": mib, "processes": robots + 2, "robots": robots,
            "load_1min": round(os.getloadavg()[0], 2), "cpus": os.cpu_count()}


def main(argv=None) -> int:
    """Print one JSON line per layout (one process, then separate processes).

    argv: command-line options (--config, --sequences, --layout); None means the defaults.
    """
    import argparse

    parser = argparse.ArgumentParser(prog="taskalloc bench graph", description=__doc__)
    parser.add_argument("--config", action="append", default=[], help="config overlay")
    parser.add_argument("--sequences", default="ABA,BAB",
                        help="timed t-sequences (default ABA,BAB)")
    parser.add_argument("--layout", choices=("both", "one", "processes", "none"),
                        default="both", help="timed layouts (none: only the soak)")
    add_soak_arguments(parser)
    args = parser.parse_args([] if argv is None else argv)
    cfg = load_config(*args.config)
    layouts = {"both": (False, True), "one": (False,), "processes": (True,),
               "none": ()}[args.layout]
    for processes in layouts:
        print(json.dumps(measure(cfg, processes=processes,
                                 sequences=args.sequences.split(","))), flush=True)
    seconds = SHORT_SOAK_S if args.short_soak else args.soak_seconds
    if seconds > 0:
        print(json.dumps(soak(cfg, seconds=seconds, sequences=args.sequences.split(","))),
              flush=True)
    return 0


SOAK_S, SHORT_SOAK_S = 600.0, 120.0


def add_soak_arguments(parser) -> None:
    """The soak's options (also taken by `taskalloc bench`)."""
    parser.add_argument("--soak-seconds", type=float, default=SOAK_S,
                        help=f"soak: seconds of continuous evaluation in separate processes "
                             f"(default {SOAK_S:g}; 0: no soak)")
    parser.add_argument("--short-soak", action="store_true",
                        help=f"soak for {SHORT_SOAK_S:g} s only")


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
