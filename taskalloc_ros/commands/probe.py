"""`taskalloc probe GROUP`: look inside a group (floor reading, input response, behaviour)."""

from __future__ import annotations

import argparse
import json
import sys

from taskalloc_ros.postevaluation.probe import (PER_TYPE, PROBE_STEPS, ProbeError, load_subject,
                                                markdown, probe_group, summary_lines, write_probe)

NAME = "probe"
HELP = ("Look inside a group: each robot's floor reading (gain, beta_I, floor-neuron rate per "
        "floor), its network's wheel commands for every floor x camera x IR input (floor and "
        "red sensitivity), and what it does in Env A and Env B on the held-out stream.")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the verb's options."""
    parser.add_argument("group", metavar="GROUP",
                        help="a shipped group (examples/groups/NAME.yaml or NAME), a .npy of "
                             "genotypes (R, 103) with --config, or a run folder (its final best "
                             "group)")
    parser.add_argument("--config", metavar="FILE",
                        help="the config a .npy's genotypes were evolved under (overlay on "
                             "config/default.yaml)")
    parser.add_argument("--out", metavar="DIR",
                        help="write probe.md, probe.csv and probe.json here (default: print the "
                             "Markdown only)")
    parser.add_argument("--per-type", type=int, default=PER_TYPE, metavar="N",
                        help=f"held-out t-sequences of each type, ABA and BAB (default {PER_TYPE})")
    parser.add_argument("--steps", type=int, default=PROBE_STEPS, metavar="N",
                        help=f"control steps of each constant input (default {PROBE_STEPS})")
    parser.add_argument("--json", action="store_true",
                        help="print the report as JSON instead of Markdown")


def main(args: argparse.Namespace) -> int:
    """Run the verb; return the exit code."""
    try:
        subject = load_subject(args.group, args.config)
        report = probe_group(subject, per_type=args.per_type, steps=args.steps)
        paths = write_probe(report, args.out) if args.out else []
    except ProbeError as error:
        print(f"taskalloc probe: error: {error}", file=sys.stderr)
        return 2
    if args.json:
        print(json.dumps(report, indent=1))
    elif paths:
        print("\n".join(summary_lines(report)))
    else:
        print(markdown(report), end="")
    if paths:
        print(f"probe: {', '.join(p.name for p in paths)} -> {args.out}",
              file=sys.stderr if args.json else sys.stdout)
    return 0
