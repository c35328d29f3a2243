"""`taskalloc bench graph`: lockstep throughput of the node graph, one JSON line per layout.

Layouts, one-process first: every node in one process and one executor; then the simulator
and each controller in a process of its own (plus this process, the manager). Each layout
runs one warm-up trial, then times full trials of a random CTRNN group (5 robots).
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


def main(argv=None) -> int:
    """Print one JSON line per layout (one process, then separate processes).

    argv: command-line options (--config, --sequences, --layout); None means the defaults.
    """
    import argparse

    parser = argparse.ArgumentParser(prog="taskalloc bench graph", description=__doc__)
    parser.add_argument("--config", action="append", default=[], help="config overlay")
    parser.add_argument("--sequences", default="ABA,BAB",
                        help="timed t-sequences (default ABA,BAB)")
    parser.add_argument("--layout", choices=("both", "one", "processes"), default="both")
    args = parser.parse_args([] if argv is None else argv)
    cfg = load_config(*args.config)
    layouts = {"both": (False, True), "one": (False,), "processes": (True,)}[args.layout]
    for processes in layouts:
        print(json.dumps(measure(cfg, processes=processes,
                                 sequences=args.sequences.split(","))), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
