"""What the choice of a best group is worth: a best-group test's winners on a second held-out set.

python docs/evolvability/screen_18/retest.py [--top 10] [--generation 1000] RUN ... > retest.csv

Each RUN is a post-evaluated run folder (`taskalloc postevaluate`). Its best-group test scored
every distinct archived group on the held-out trials (the post-evaluation stream's draw 0,
`postevaluation/best_groups.npz`) and took the highest, the group of Table 1. Here the `top`
highest of those candidates are evaluated again on another draw of the same stream (`generation`,
trials that neither evolution nor the test has seen), so the row sets the score a group was
chosen on beside what it scores on fresh trials: the difference is the selection's own luck.
Per run: how many candidates, their median and 99th percentile, the winner's test score and
re-test and its robots' classes on the re-test (screen_16/team_series.py: reader, wrong-way
reader, chance forager, patroller), the mean of the top `top` on the test and on the re-test,
and how many of them hold a reader.
"""
import argparse
import csv
import json
import sys
from pathlib import Path

import numpy as np

DOCS = Path(__file__).resolve().parents[1]
sys.path[:0] = [str(DOCS / "screen_17"), str(DOCS / "screen_16")]
from held_out import held_out, scores  # noqa: E402
from team_series import team_classes  # noqa: E402

from taskalloc_ros.core.config import load_config  # noqa: E402

COLUMNS = ["run", "condition", "seed", "last_generations", "candidates", "median_M_bar",
           "p99_M_bar", "best_generation", "best_M_bar", "best_retest_M_bar",
           "best_retest_correct_A", "best_retest_correct_B", "best_team", "top", "top_M_bar",
           "top_retest_M_bar", "top_with_reader"]


def candidates(run: Path) -> tuple[np.ndarray, np.ndarray]:
    """The best-group test's distinct groups (G, R, genes), ranked as the test ranks them
    (highest held-out M_bar, ties: higher L_bar, then the first), and their held-out M_bar."""
    with np.load(run / "postevaluation" / "best_groups.npz") as data:
        groups, m_bar, l_bar = data["groups"], data["M_bar"], data["L_bar"]
    order = np.lexsort((np.arange(len(m_bar)), -l_bar, -m_bar))
    return groups[order], m_bar[order]


def retest_row(run: Path, top: int, generation: int) -> list:
    cfg = load_config(run / "postevaluation" / "config.yaml")
    groups, tested = candidates(run)
    again = held_out(groups[:top], cfg, int(cfg["postevaluation"]["sequences_per_type"]),
                     generation=generation)
    winner = scores(again, 0)
    teams = [team_classes(again, i) for i in range(len(again.M_bar))]
    best = np.load(run / "postevaluation" / "best_group.npy")
    if not np.array_equal(best, groups[0]):
        raise SystemExit(f"{run}: best_group.npy is not the highest-scoring candidate")
    summary = json.loads((run / "postevaluation" / "summary.json").read_text())
    return [run.as_posix(), cfg["evolution"]["condition"], cfg["evolution"]["seed"],
            cfg["postevaluation"]["last_generations"], len(tested),
            round(float(np.median(tested)), 4), round(float(np.percentile(tested, 99)), 4),
            summary["best_group"]["generation"], round(float(tested[0]), 4),
            winner["M_bar"], winner["correct_A"], winner["correct_B"], " ".join(teams[0]),
            len(teams), round(float(tested[:top].mean()), 4),
            round(float(again.M_bar.mean()), 4), sum("readers" in t for t in teams)]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("runs", nargs="+", type=Path)
    parser.add_argument("--top", type=int, default=10)
    parser.add_argument("--generation", type=int, default=1000,
                        help="the post-evaluation stream's draw of the re-test (0 is the test's)")
    args = parser.parse_args()
    out = csv.writer(sys.stdout)
    out.writerow(COLUMNS)
    for run in args.runs:
        out.writerow(retest_row(run, args.top, args.generation))
        sys.stdout.flush()


if __name__ == "__main__":
    main()
