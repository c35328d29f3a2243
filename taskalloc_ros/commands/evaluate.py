"""`taskalloc evaluate`: score a saved group on t-sequences and print M_bar, L_bar, F_bar."""

from __future__ import annotations

import argparse
import json
import sys
import time

import numpy as np

from ..core.config import ConfigError, load_config
from ..core.evaluate import ENGINES, check_sequences, evaluate_groups
from ..core.randomness import STREAM_DEMO

NAME = "evaluate"
HELP = "evaluate a saved group (.npy of shape (R, 103), or (103,) for R clones) on t-sequences"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--group", required=True, help="genotypes: .npy of shape (R, 103) or (103,)")
    parser.add_argument("--sequences", default=None,
                        help="comma-separated t-sequences, e.g. ABA,BAB (default: config's)")
    parser.add_argument("--seed", type=int, default=0, help="run seed of the trials' random streams")
    parser.add_argument("--config", action="append", default=[],
                        help="config overlay (repeatable; applied in order over default.yaml)")
    parser.add_argument("--engine", choices=ENGINES, default="batch", help="batch (fast) or core (reference)")
    parser.add_argument("--robots", type=int, default=None,
                        help="group size for a single (103,) genotype (default: trial.robots)")
    parser.add_argument("--json", action="store_true",
                        help="end with one JSON line: M_bar, L_bar, F_bar and every trial's record")


def load_group(path: str) -> np.ndarray:
    """Return the genotypes saved in a .npy file, or raise ValueError naming the file."""
    try:
        return np.load(path, allow_pickle=False)
    except FileNotFoundError:
        raise ValueError(f"--group {path}: no such file") from None
    except (OSError, ValueError) as error:
        raise ValueError(f"--group {path}: not a .npy array ({error})") from None


def main(args: argparse.Namespace) -> int:
    try:
        cfg = load_config(*args.config)
        if args.robots is not None:
            cfg = cfg.with_overrides({"trial": {"robots": args.robots}}, source="--robots")
        sequences = check_sequences(args.sequences.split(",")) if args.sequences else None
        group = load_group(args.group)
        started = time.perf_counter()
        result = evaluate_groups(group, cfg, run_seed=args.seed, stream=STREAM_DEMO,
                                 sequences=sequences, engine=args.engine)
        seconds = time.perf_counter() - started
    except (ConfigError, ValueError) as error:
        print(f"taskalloc evaluate: {error}", file=sys.stderr)
        return 2
    trials = result.records(0)
    robots = result.tasks.shape[-1]
    line = (f"M_bar = {result.M_bar[0]:.4f} (of 7)   L_bar = {result.L_bar[0]:.4f} (of {robots})   "
            f"F_bar = {result.F_bar[0]:.4f}   {len(trials)} trials, {args.engine} engine, "
            f"{seconds:.2f} s")
    print(line, file=sys.stderr if args.json else sys.stdout)
    if args.json:
        print(json.dumps(result.summary(0)))
    return 0
