"""`taskalloc run` (`make run`): the main job -- evolve, post-evaluate, replay on ROS 2, report."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from taskalloc_ros.core.config import ConfigError
from taskalloc_ros.evolution.run import RunError

NAME = "run"
HELP = ("The main job: evolve all three conditions with config/quick.yaml (batch engine), "
        "post-evaluate, replay a shipped group (examples/groups/) through the live ROS 2 graph "
        "on ABA and BAB, write the report with its reference points.")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the verb's options."""
    parser.add_argument("--out", default="results/main", metavar="DIR",
                        help="output folder (default: results/main); a second run reuses it")
    parser.add_argument("--config", action="append", default=[], metavar="FILE",
                        help="config overlay on top of config/quick.yaml; repeat to apply several")
    parser.add_argument("--workers", type=int, metavar="N",
                        help="runs evolved / post-evaluated at once (default: one per core)")
    parser.add_argument("--replay-sequences", default="ABA,BAB", metavar="SEQ[,SEQ]",
                        help="t-sequences of the ROS 2 replay (default: ABA,BAB)")
    parser.add_argument("--replay-group", metavar="NAME",
                        help="the shipped group to replay: a name in examples/groups/ or the "
                             "path of its .yaml (default: the best evo-aclonal-single group)")
    parser.add_argument("--shipped", metavar="DIR",
                        help="folder of shipped groups (default: the repository's "
                             "examples/groups/)")
    parser.add_argument("--no-replay", action="store_true", help="skip the ROS 2 replay")


def main(args: argparse.Namespace) -> int:
    """Run the verb; return the exit code."""
    from taskalloc_ros.core.evaluate import check_sequences
    from taskalloc_ros.postevaluation.main_job import run_main_job

    if args.workers is not None and args.workers < 1:
        print("taskalloc run: error: --workers must be at least 1", file=sys.stderr)
        return 2
    for overlay in args.config:
        if not Path(overlay).is_file():
            print(f"taskalloc run: error: --config {overlay}: no such file", file=sys.stderr)
            return 2
    try:
        sequences = check_sequences(args.replay_sequences.split(","))
        return run_main_job(args.out, overlays=args.config, workers=args.workers,
                            replay=not args.no_replay, replay_sequences=sequences,
                            replay_group=args.replay_group, shipped_folder=args.shipped)
    except (ConfigError, RunError, ValueError) as error:
        print(f"taskalloc run: error: {error}", file=sys.stderr)
        return 2
    except OSError as error:
        print(f"taskalloc run: error: {error}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print("taskalloc run: interrupted; run it again to go on where it stopped",
              file=sys.stderr)
        return 130
