"""`taskalloc evolve`: one evolutionary run (Section 6) into a resumable run folder."""

from __future__ import annotations

import argparse
import sys

from taskalloc_ros.core.config import Config, ConfigError, load_config
from taskalloc_ros.evolution.algorithms import CONDITIONS
from taskalloc_ros.evolution.run import RunError, run_evolution

NAME = "evolve"
HELP = "Run one evolutionary run (clonal, single or multi) into a run folder; resumable."


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the verb's options."""
    parser.add_argument("--condition", choices=CONDITIONS,
                        help="evo-clonal, evo-aclonal-single or evo-aclonal-multi "
                             "(default: evolution.condition of the config)")
    parser.add_argument("--seed", type=int, help="run seed (default: evolution.seed)")
    parser.add_argument("--generations", type=int,
                        help="generations to run (default: evolution.generations)")
    parser.add_argument("--config", action="append", default=[], metavar="FILE",
                        help="config overlay; repeat to apply several in order")
    parser.add_argument("--out", required=True, metavar="DIR", help="run folder")
    parser.add_argument("--resume", action="store_true",
                        help="continue the run in DIR (or start it if DIR is empty)")
    parser.add_argument("--evaluator", choices=("batch", "graph"),
                        help="evaluate with the batch engine or the live ROS 2 graph "
                             "(default: evolution.evaluator)")
    parser.add_argument("--no-progress", action="store_true", help="no progress bar")


def run_config(args: argparse.Namespace) -> Config:
    """Return the config of the files in args.config with the command-line choices on top."""
    evolution = {
        key: value
        for key, value in (
            ("condition", args.condition),
            ("seed", args.seed),
            ("generations", args.generations),
            ("evaluator", args.evaluator),
        )
        if value is not None
    }
    return load_config(*args.config, overrides={"evolution": evolution} if evolution else None)


def main(args: argparse.Namespace) -> int:
    """Run the verb; return the exit code."""
    try:
        cfg = run_config(args)
        summary = run_evolution(args.out, cfg, resume=args.resume, progress=not args.no_progress)
    except (ConfigError, RunError) as error:
        print(f"taskalloc evolve: error: {error}", file=sys.stderr)
        return 2
    except OSError as error:
        print(f"taskalloc evolve: error: {error}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print("taskalloc evolve: interrupted; continue with --resume", file=sys.stderr)
        return 130
    best = summary["final_best_group"]
    print(
        f"{summary['condition']} seed {summary['seed']}: {summary['generations']} generations, "
        f"last best group M_bar {best['M_bar']:.4f} L_bar {best['L_bar']:.4f} -> {args.out}"
    )
    return 0


def standalone(argv: list[str] | None = None) -> int:
    """Run the verb without the dispatcher: python -m taskalloc_ros.commands.evolve."""
    parser = argparse.ArgumentParser(prog="taskalloc evolve", description=HELP)
    add_arguments(parser)
    return main(parser.parse_args(argv))


if __name__ == "__main__":
    sys.exit(standalone())
