"""`taskalloc compare DIR...`: M_bar / L_bar of the best group per generation of several runs."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from taskalloc_ros.evolution.run import RunError

NAME = "compare"
HELP = ("Plot M_bar and L_bar of each generation's best group for several runs side by side "
        "(one PNG) and write them to a CSV; a study stands for its runs.")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the verb's options."""
    parser.add_argument("folders", nargs="+", metavar="DIR",
                        help="run folders (finished or running) or study folders")
    parser.add_argument("--labels", metavar="A,B,...",
                        help="comma-separated labels, one per run (default: folder names, "
                             "with parent folders where names repeat)")
    parser.add_argument("--out", default="compare.png", metavar="PNG",
                        help="the figure (default: compare.png)")
    parser.add_argument("--csv", metavar="CSV",
                        help="the table (default: the figure's path with .csv)")


def main(args: argparse.Namespace) -> int:
    """Run the verb; return the exit code."""
    from taskalloc_ros.evolution.compare import compare_runs

    png = Path(args.out)
    if png.suffix.lower() != ".png":
        print(f"taskalloc compare: error: --out {png}: the figure is a .png", file=sys.stderr)
        return 2
    csv = Path(args.csv) if args.csv else png.with_suffix(".csv")
    labels = None
    if args.labels is not None:
        labels = [label.strip() for label in args.labels.split(",")]
        if any(not label for label in labels):
            print(f"taskalloc compare: error: --labels {args.labels!r}: an empty label",
                  file=sys.stderr)
            return 2
    try:
        runs = compare_runs([Path(f) for f in args.folders], png, csv, labels)
    except (RunError, OSError) as error:
        print(f"taskalloc compare: error: {error}", file=sys.stderr)
        return 2
    for run in runs:
        print(f"{run['label']}: {run['generations']} generations, best M_bar "
              f"{run['best_M_bar']:.4f} ({run['folder']})")
    print(f"-> {png}, {csv}")
    return 0


def standalone(argv: list[str] | None = None) -> int:
    """Run the verb without the dispatcher: python -m taskalloc_ros.commands.compare."""
    parser = argparse.ArgumentParser(prog="taskalloc compare", description=HELP)
    add_arguments(parser)
    return main(parser.parse_args(argv))


if __name__ == "__main__":
    sys.exit(standalone())
