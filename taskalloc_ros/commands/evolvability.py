"""`taskalloc evolvability`: model variants x conditions x seeds, side by side (resumable)."""

from __future__ import annotations

import argparse
import sys

from taskalloc_ros.core.config import ConfigError
from taskalloc_ros.evolution.run import RunError
from taskalloc_ros.postevaluation.evolvability import FIGURE, TABLE, load_experiment, run_experiment

NAME = "evolvability"
HELP = ("Run an evolvability experiment (variants x conditions x seeds of an experiment file, "
        "e.g. config/evolvability.yaml): generations to M_bar thresholds and the final best "
        "group post-evaluated; resumable.")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the verb's options."""
    parser.add_argument("experiment", metavar="FILE", help="experiment file (YAML)")
    parser.add_argument("--out", required=True, metavar="DIR", help="experiment folder")
    parser.add_argument("--workers", type=int, metavar="N",
                        help="parallel runs (default: one per core); each gets cores / N threads")
    parser.add_argument("--threads", type=int, metavar="N",
                        help="engine threads of each run (default: cores / workers)")
    parser.add_argument("--generations", type=int, metavar="N",
                        help="generations of every run (default: the file's)")
    parser.add_argument("--seeds", type=int, nargs="+", metavar="S", help="seeds (default: the file's)")
    parser.add_argument("--variants", nargs="+", metavar="NAME",
                        help="only these variants (default: all)")
    parser.add_argument("--conditions", nargs="+", metavar="C",
                        help="only these conditions (default: the file's)")


def _print_done(run, result, error) -> None:
    if error is not None:
        print(f"{run.name}: failed: {error}", file=sys.stderr, flush=True)
        return
    final = result["final"]
    print(f"{run.name}: {result['generations']} generations, final best group post-evaluated "
          f"M_bar {final['M_bar']:.3f} L_bar {final['L_bar']:.3f} (correct A "
          f"{final['correct_A']:.2f}, B {final['correct_B']:.2f})", flush=True)


def main(args: argparse.Namespace) -> int:
    """Run the verb; return the exit code (1 when a run failed)."""
    if args.workers is not None and args.workers < 1:
        print("taskalloc evolvability: error: --workers must be at least 1", file=sys.stderr)
        return 2
    failed = []
    try:
        experiment = load_experiment(args.experiment, generations=args.generations,
                                     seeds=args.seeds, variants=args.variants,
                                     conditions=args.conditions)

        def on_done(run, result, error):
            _print_done(run, result, error)
            if error is not None:
                failed.append(run.name)

        whole = load_experiment(args.experiment, seeds=sorted(set(args.seeds or []) | set(
            load_experiment(args.experiment).seeds)) if args.seeds else None)
        run_experiment(experiment, args.out, workers=args.workers, on_done=on_done, report=whole,
                       threads=args.threads)
    except (ConfigError, RunError) as error:
        print(f"taskalloc evolvability: error: {error}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("taskalloc evolvability: interrupted; run the same command again to resume",
              file=sys.stderr)
        return 130
    print(f"evolvability: {TABLE} and {FIGURE} -> {args.out}")
    return 1 if failed else 0
