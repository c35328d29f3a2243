"""`taskalloc postevaluate`: Section 7's tests of a finished run, or of every run of a study."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from taskalloc_ros.core.config import ConfigError
from taskalloc_ros.evolution.run import RunError

NAME = "postevaluate"
HELP = ("Post-evaluate a finished run (or every run of a study) on held-out t-sequences: "
        "best-group, homogeneous, replacement, scalability tests; reuses what is done.")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the verb's options."""
    parser.add_argument("folder", metavar="RUN_DIR|STUDY_DIR",
                        help="a run folder (config.yaml, summary.json) or a study folder "
                             "(study.yaml)")
    parser.add_argument("--config", action="append", default=[], metavar="FILE",
                        help="config overlay on top of the run's recorded config (e.g. a "
                             "`postevaluation:` section); repeat to apply several")
    parser.add_argument("--workers", type=int, metavar="N",
                        help="study: runs post-evaluated at once (default: one per core)")
    parser.add_argument("--no-progress", action="store_true", help="no progress bars")


def main(args: argparse.Namespace) -> int:
    """Run the verb; return the exit code (1 when a run failed or is not finished)."""
    from taskalloc_ros.postevaluation.pipeline import (_stderr, postevaluate_run,
                                                       postevaluate_study)

    folder = Path(args.folder)
    if args.workers is not None and args.workers < 1:
        print("taskalloc postevaluate: error: --workers must be at least 1", file=sys.stderr)
        return 2
    for overlay in args.config:
        if not Path(overlay).is_file():
            print(f"taskalloc postevaluate: error: --config {overlay}: no such file",
                  file=sys.stderr)
            return 2
    try:
        if (folder / "study.yaml").is_file():
            outcomes = postevaluate_study(folder, args.config, workers=args.workers,
                                          progress=not args.no_progress)
            bad = [(c, s, e) for c, s, _, summary, e in outcomes if e]
            done = len(outcomes) - len(bad)
            print(f"post-evaluated {done} of {len(outcomes)} runs -> "
                  f"{folder}/<condition>/seed_<seed>/postevaluation/")
            for condition, seed, error in bad:
                print(f"taskalloc postevaluate: {condition}/seed_{seed}: {error}", file=sys.stderr)
            return 1 if bad else 0
        if not folder.is_dir():
            print(f"taskalloc postevaluate: error: {folder}: no such folder", file=sys.stderr)
            return 2
        summary = postevaluate_run(folder, args.config, progress=not args.no_progress,
                                   log=_stderr)
    except (ConfigError, RunError) as error:
        print(f"taskalloc postevaluate: error: {error}", file=sys.stderr)
        return 2
    except OSError as error:
        print(f"taskalloc postevaluate: error: {error}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print("taskalloc postevaluate: interrupted; run it again to go on", file=sys.stderr)
        return 130
    best, plastic = summary["best_group"], summary["most_plastic"]
    print(f"{summary['condition']} seed {summary['seed']}: best group M_bar {best['M_bar']:.4f} "
          f"(generation {best['generation']}), most plastic robot {plastic['robot']} "
          f"(clonal M_bar {plastic['homogeneous_M_bar']:.4f}) -> {folder / 'postevaluation'}")
    return 0
