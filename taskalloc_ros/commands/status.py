"""`taskalloc status DIR`: where the runs of a run folder, a study or a folder of them stand."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from taskalloc_ros.evolution.run import RunError

NAME = "status"
HELP = ("Show per run: condition, seed, generations done/planned, best M_bar so far, "
        "post-evaluated, running or idle, ETA (of a run folder, a study, or the runs under DIR).")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the verb's options."""
    parser.add_argument("folder", metavar="DIR",
                        help="a run folder, a study folder, or a folder with runs or studies "
                             "below it")
    parser.add_argument("--json", action="store_true",
                        help="print one JSON object (folder, kind, counts, runs) for scripts")


def main(args: argparse.Namespace) -> int:
    """Run the verb; return the exit code."""
    from taskalloc_ros.evolution.status import collect, table

    try:
        report = collect(Path(args.folder))
    except (RunError, OSError) as error:
        print(f"taskalloc status: error: {error}", file=sys.stderr)
        return 2
    print(json.dumps(report, indent=2) if args.json else table(report))
    return 0


def standalone(argv: list[str] | None = None) -> int:
    """Run the verb without the dispatcher: python -m taskalloc_ros.commands.status."""
    parser = argparse.ArgumentParser(prog="taskalloc status", description=HELP)
    add_arguments(parser)
    return main(parser.parse_args(argv))


if __name__ == "__main__":
    sys.exit(standalone())
