"""When in a run do robots start to choose by place? The best group every N generations.

    python docs/evolvability/screen_26/place_census.py RUN_DIR [RUN_DIR ...] --every 100 \
        [--per-type 40] > place_census.csv

For each run and every N-th generation (and the last one written), the generation's best group
by its own in-run score, on the held-out trials: its M_bar, and per robot its forage rates in
Env A and Env B and the AUC of its place in the queue towards the red light when Phase 2
begins (crowd_scan.py --per-robot; below 0.5: it goes from the front). Each robot is also
classed: `patroller` (forages in under 5 % of trials in both environments), `forager` (in over
95 % in both), `place` (a chooser whose front-rank AUC is below 0.35 with p < 0.01 in either
environment), `reader` (forages at least 30 points more often in Env A than in Env B,
the way the task needs), or `other`; a robot can be both `place` and `reader`.
Runs still going are read up to their last checkpoint.
"""

import argparse
import csv
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from crowd_scan import robot_places  # noqa: E402

from taskalloc_ros.core.config import load_config  # noqa: E402
from taskalloc_ros.evolution.run import load_results  # noqa: E402


def robot_class(a: dict, b: dict) -> str:
    """The census class of one robot from its Env A and Env B rows of robot_places."""
    fa, fb = a["forage_rate"], b["forage_rate"]
    if fa < 0.05 and fb < 0.05:
        return "patroller"
    if fa > 0.95 and fb > 0.95:
        return "forager"
    classes = []
    if any(r["auc_front_rank"] < 0.35 and float(r["mannwhitney_p"]) < 0.01 for r in (a, b)):
        classes.append("place")
    if fa - fb >= 0.3:
        classes.append("reader")
    return "+".join(classes) or "other"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("runs", nargs="+", type=Path, help="run folders")
    parser.add_argument("--every", type=int, default=100)
    parser.add_argument("--per-type", type=int, default=40)
    args = parser.parse_args()
    if args.every < 1:
        raise SystemExit(f"--every {args.every}: at least 1")
    out = csv.writer(sys.stdout)
    out.writerow(["run", "generation", "M_bar", "robot", "forage_A", "forage_B", "auc_A",
                  "auc_B", "class"])
    for run in args.runs:
        cfg = load_config(run / "config.yaml")
        best = load_results(run)["best_groups"]
        generations = sorted(set(range(0, len(best), args.every)) | {len(best) - 1})
        for g in generations:
            found, m_bar = robot_places(best[g], cfg, args.per_type)
            for r in range(best.shape[1]):
                a, b = found[2 * r], found[2 * r + 1]
                out.writerow([run, g, round(m_bar, 4), r, a["forage_rate"], b["forage_rate"],
                              a["auc_front_rank"], b["auc_front_rank"], robot_class(a, b)])
            sys.stdout.flush()


if __name__ == "__main__":
    main()
