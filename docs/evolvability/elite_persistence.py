"""How often the elite stays the best group, per run (evo-aclonal-single and evo-clonal).

    python docs/evolvability/elite_persistence.py RUN_DIR [RUN_DIR ...] > elite_persistence.csv

Each generation's new population starts with the elite (the previous generation's best group,
copied unchanged, index 0), and every group is evaluated anew on that generation's trials. The
elite is the best group again only when it outscores the 99 new groups on those 12 trials.
Columns: the fraction of generations (after the first) whose best group is the elite, the
longest run of generations with the same elite, and the mean in-run best M_bar.
"""

import csv
import sys

import numpy as np


def elite_streaks(best_group: np.ndarray) -> list[int]:
    """Return the lengths of the runs of generations in which the elite stayed the best."""
    streaks, current = [], 0
    for index in best_group:
        current = current + 1 if index == 0 else 0
        if current:
            streaks.append(current)
    return streaks or [0]


out = csv.writer(sys.stdout)
out.writerow(["run", "generations", "elite_stays_best", "longest_elite_streak",
              "mean_best_M_bar"])
for folder in sys.argv[1:]:
    with open(f"{folder}/generations.csv", encoding="utf-8") as handle:
        rows = list(csv.DictReader(handle))
    best_group = np.array([int(r["best_group"]) for r in rows[1:]])
    best = np.array([float(r["best_M_bar"]) for r in rows])
    out.writerow([folder, len(rows), round(float(np.mean(best_group == 0)), 3),
                  max(elite_streaks(best_group)), round(float(best.mean()), 3)])
