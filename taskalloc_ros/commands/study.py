"""`taskalloc study`: every condition x seed of a study config, locally or on a Ray cluster."""

from __future__ import annotations

import argparse
import sys

from taskalloc_ros.core.config import ConfigError, load_config
from taskalloc_ros.evolution.run import RunError
from taskalloc_ros.evolution.study import run_study

NAME = "study"
HELP = "Run conditions x seeds (config section `study`) in a process pool or on Ray; resumable."


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the verb's options."""
    parser.add_argument("--config", action="append", default=[], metavar="FILE",
                        help="config overlay with a `study` section; repeat to apply several")
    parser.add_argument("--out", required=True, metavar="DIR", help="study folder")
    parser.add_argument("--workers", type=int, metavar="N",
                        help="local worker processes (default: one per core, at most one per run)")
    parser.add_argument("--ray", metavar="ADDRESS",
                        help="run on the Ray cluster at ADDRESS (e.g. auto, ray://host:10001)")
    parser.add_argument("--cpus-per-run", type=float, default=1.0, metavar="N",
                        help="CPUs Ray reserves for each run (default 1)")
    parser.add_argument("--no-progress", action="store_true", help="no progress bar")


def main(args: argparse.Namespace) -> int:
    """Run the verb; return the exit code (1 when a run failed)."""
    if args.workers is not None and args.workers < 1:
        print("taskalloc study: error: --workers must be at least 1", file=sys.stderr)
        return 2
    if args.cpus_per_run <= 0:
        print("taskalloc study: error: --cpus-per-run must be positive", file=sys.stderr)
        return 2
    try:
        cfg = load_config(*args.config)
        outcomes = run_study(args.out, cfg, workers=args.workers, ray_address=args.ray,
                             progress=not args.no_progress, cpus_per_run=args.cpus_per_run)
    except (ConfigError, RunError) as error:
        print(f"taskalloc study: error: {error}", file=sys.stderr)
        return 2
    except OSError as error:
        print(f"taskalloc study: error: {error}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print("taskalloc study: interrupted; run the same command again to resume",
              file=sys.stderr)
        return 130
    failed = [run.name for run, _, error in outcomes if error is not None]
    print(f"study: {len(outcomes) - len(failed)} of {len(outcomes)} runs finished -> {args.out}")
    if failed:
        print(f"taskalloc study: failed runs: {', '.join(failed)}", file=sys.stderr)
        return 1
    return 0


def standalone(argv: list[str] | None = None) -> int:
    """Run the verb without the dispatcher: python -m taskalloc_ros.commands.study."""
    parser = argparse.ArgumentParser(prog="taskalloc study", description=HELP)
    add_arguments(parser)
    return main(parser.parse_args(argv))


if __name__ == "__main__":
    sys.exit(standalone())
