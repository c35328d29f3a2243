"""`taskalloc ship`: copy a run's group into examples/groups/ with its provenance and scores."""

from __future__ import annotations

import argparse
import sys

NAME = "ship"
HELP = ("Ship a group of a finished run into examples/groups/ (.npy + .yaml: condition, seed, "
        "generation, config hash, the run's config, held-out M_bar and L_bar with E = 80); "
        "or, with --group, a .npy of genotypes that no single run produced.")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the verb's options."""
    parser.add_argument("run", metavar="RUN_DIR", nargs="?", help="a finished run folder")
    parser.add_argument("--group", metavar="NPY",
                        help="instead of a run: a .npy of genotypes (R, 103), shipped with the "
                             "model of --config or --model (needs --name and --label)")
    model = parser.add_mutually_exclusive_group()
    model.add_argument("--config", nargs="+", metavar="YAML", default=[],
                       help="with --group: config overlays over config/default.yaml")
    model.add_argument("--model", metavar="SHIPPED",
                       help="with --group: the config of a shipped group (its name or YAML)")
    parser.add_argument("--label", help="with --group: what it is, in a few words")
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

    log = lambda m: print(m, file=sys.stderr, flush=True)  # noqa: E731
    try:
        if (args.run is None) == (args.group is None):
            raise ValueError("give a run folder or --group NPY (one of the two)")
        if args.group is not None:
            path = _ship_file(args, log)
        else:
            if args.config or args.model or args.label:
                raise ValueError("--config, --model and --label go with --group")
            kind = ("final" if args.final else
                    "generation" if args.generation is not None else "best")
            path = ship_group(args.run, kind=kind, generation=args.generation,
                              plastic=args.plastic, out_dir=args.out, name=args.name,
                              provisional=args.provisional, note=args.note, force=args.force,
                              log=log)
    except (RunError, ConfigError, ValueError, OSError) as error:
        print(f"taskalloc ship: error: {error}", file=sys.stderr)
        return 2
    print(path)
    return 0


def _ship_file(args: argparse.Namespace, log):
    """`--group NPY`: ship a file of genotypes with the model it is named with."""
    from taskalloc_ros.core.config import load_config
    from taskalloc_ros.postevaluation.shipped import find_shipped, ship_genotypes

    missing = [f"--{k}" for k in ("name", "label") if not getattr(args, k)]
    if missing:
        raise ValueError(f"--group needs {' and '.join(missing)}")
    if args.final or args.generation is not None or args.plastic or args.provisional:
        raise ValueError("--final, --generation, --plastic and --provisional go with a run")
    if args.model:
        model = find_shipped(args.model)
        cfg, source = model.cfg, f"{args.group} (the model of shipped group {model.name})"
    else:
        cfg = load_config(*args.config)
        source = f"{args.group} (config: {', '.join(args.config) or 'the defaults'})"
    return ship_genotypes(args.group, cfg, name=args.name, label=args.label, source=source,
                          out_dir=args.out, note=args.note, force=args.force, log=log)
