"""`taskalloc report`: Table 1, Wilcoxon tests, Figures 3-7 and report.md of a study."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from taskalloc_ros.core.config import ConfigError
from taskalloc_ros.evolution.run import RunError

NAME = "report"
HELP = ("Write a post-evaluated study's report: table1.csv/.md (beside the paper's), Wilcoxon "
        "rank-sum tests, fig3..fig7 PNGs and report.md.")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the verb's options."""
    parser.add_argument("study", metavar="STUDY_DIR", help="a post-evaluated study folder")
    parser.add_argument("--out", metavar="DIR", help="report folder (default: STUDY_DIR/report)")
    parser.add_argument("--shipped", metavar="DIR",
                        help="shipped groups of the reference-points table (default: the "
                             "repository's examples/groups/)")
    parser.add_argument("--no-reference", action="store_true",
                        help="leave out the reference-points table (stay-home, rule-based, "
                             "shipped groups, optimum)")


def main(args: argparse.Namespace) -> int:
    """Run the verb; return the exit code."""
    from taskalloc_ros.postevaluation.report import write_report

    if not Path(args.study).is_dir():
        print(f"taskalloc report: error: {args.study}: no such folder", file=sys.stderr)
        return 2
    try:
        info = write_report(args.study, args.out, reference=not args.no_reference,
                            shipped_folder=args.shipped,
                            log=lambda m: print(m, file=sys.stderr, flush=True))
    except (ConfigError, RunError) as error:
        print(f"taskalloc report: error: {error}", file=sys.stderr)
        return 2
    except OSError as error:
        print(f"taskalloc report: error: {error}", file=sys.stderr)
        return 1
    for row in info["table1"]:
        if row["runs"]:
            print(f"{row['label']:<20} runs {row['runs']:>2}  median {row['median']:.2f}  "
                  f"mean {row['mean']:.2f}  s.d. {row['sd']:.2f}   "
                  f"(paper {row['paper_median']:.2f}"
                  f" / {row['paper_mean']:.2f} / {row['paper_sd']:.2f})")
    if info["reference_points"]:
        from taskalloc_ros.postevaluation.reference import reference_text

        print(f"reference points ({info['reference_trials']}):")
        print("\n".join(reference_text(info["reference_points"])))
    if info["missing"]:
        print(f"taskalloc report: runs without post-evaluation left out: "
              f"{', '.join(info['missing'])}", file=sys.stderr)
    print(f"report -> {Path(info['out']) / 'report.md'}")
    return 0
