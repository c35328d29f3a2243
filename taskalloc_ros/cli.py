"""`taskalloc`: one command, one verb per module in taskalloc_ros/commands (ros2cli's shape).

Each verb module defines NAME, HELP, add_arguments(parser) and main(args) -> exit code.
Verbs are found by listing the package, so a new verb is a new file and nothing else.
"""

from __future__ import annotations

import argparse
import importlib
import pkgutil
import sys

from . import __version__, commands


def verb_modules() -> dict:
    """Return {verb name: module} for every module in taskalloc_ros.commands."""
    verbs = {}
    for info in sorted(pkgutil.iter_modules(commands.__path__), key=lambda i: i.name):
        if info.name.startswith("_"):
            continue
        module = importlib.import_module(f"{commands.__name__}.{info.name}")
        verbs[getattr(module, "NAME", info.name)] = module
    return verbs


def build_parser() -> argparse.ArgumentParser:
    """Return the parser with one sub-command per verb."""
    parser = argparse.ArgumentParser(
        prog="taskalloc",
        description="Evolve, evaluate and run task-allocation swarms (Tuci & Raberin) on ROS 2.")
    parser.add_argument("--version", action="version", version=f"taskalloc_ros {__version__}")
    sub = parser.add_subparsers(dest="verb", metavar="VERB")
    for name, module in verb_modules().items():
        verb_parser = sub.add_parser(name, help=module.HELP, description=module.HELP)
        module.add_arguments(verb_parser)
        verb_parser.set_defaults(_main=module.main)
    return parser


def main(argv: list[str] | None = None) -> int:
    """Run one verb; return its exit code."""
    parser = build_parser()
    args = parser.parse_args(argv)
    if not getattr(args, "_main", None):
        parser.print_help()
        return 2
    try:
        return int(args._main(args) or 0)
    except KeyboardInterrupt:
        print("taskalloc: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
