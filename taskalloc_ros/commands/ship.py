"""`taskalloc ship`: copy a run's group into examples/groups/ with its provenance and scores."""

from __future__ import annotations

import argparse
import sys

NAME = "ship"
HELP = ("Ship a group of a finished run into examples/groups/ (.npy + .yaml: condition, seed, "
        "generation, config hash, the run's config, held-out M_bar and L_bar with E = 80).")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the verb's options."""
    parser.add_argument("run", metavar="RUN_DIR", help="a finished run folder")
    which = parser.add_mutually_exclusive_group()
    which.add_argument("--final", action="store_true",
                       help="the best group of the last generation (default: the run's "
                            "post-evaluated best group; needs `taskalloc postevaluate` first)")
    which.add_argument("--generation", type=int, metavar="N",
                       help="the best group of generation N")
    parser.add_argument("--plastic", action="store_true",
                        help="ship that group's most plastic agent cloned into a homogeneous "
                             "group (the agent whose clonal group scores the highest held-out "
                             "M_bar)")
    parser.add_argument("--name", metavar="NAME",
                        help="file name without suffix (default: <condition>_seed<S>_gen<G>"
                             "[_plastic<r>_clones], PROVISIONAL_ in front with --provisional)")
    parser.add_argument("--out", metavar="DIR",
                        help="folder (default: the repository's examples/groups/)")
    parser.add_argument("--provisional", action="store_true",
                        help="mark the group provisional (a stand-in until a real one is shipped)")
    parser.add_argument("--note", default="", help="a line of text kept in the YAML")
    parser.add_argument("--force", action="store_true", help="replace a group of the same name")


def main(args: argparse.Namespace) -> int:
    """Run the verb; return the exit code."""
    from taskalloc_ros.core.config import ConfigError
    from taskalloc_ros.evolution.run import RunError
    from taskalloc_ros.postevaluation.shipped import ship_group

    kind = "final" if args.final else "generation" if args.generation is not None else "best"
    try:
        path = ship_group(args.run, kind=kind, generation=args.generation, plastic=args.plastic,
                          out_dir=args.out, name=args.name, provisional=args.provisional,
                          note=args.note, force=args.force,
                          log=lambda m: print(m, file=sys.stderr, flush=True))
    except (RunError, ConfigError, ValueError, OSError) as error:
        print(f"taskalloc ship: error: {error}", file=sys.stderr)
        return 2
    print(path)
    return 0
