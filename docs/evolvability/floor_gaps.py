"""Summarise the floor gaps of best-group series (best_group_series.py CSVs), one row per CSV.

    python docs/evolvability/floor_gaps.py SERIES.csv [SERIES.csv ...] > floor_gaps.csv

A group's floor gap is, for the robot whose foraging rates in Env A and Env B differ most,
its rate in A minus its rate in B (> 0: it forages more on the dark floor, the way the task
needs; < 0: more on the light floor). Per series: how many groups, the mean |gap|, how many
groups have a robot with |gap| >= 0.3, and the most negative and most positive gaps.
"""

import csv
import sys
from pathlib import Path


def floor_gap(row: dict) -> float:
    """The row's gap: A rate minus B rate of the robot where the two differ most."""
    rates_a = [float(v) for v in row["robot_forages_A"].split()]
    rates_b = [float(v) for v in row["robot_forages_B"].split()]
    return max((a - b for a, b in zip(rates_a, rates_b)), key=abs)


def summary(path: str) -> list:
    with open(path, newline="") as f:
        gaps = [floor_gap(row) for row in csv.DictReader(f)]
    return [Path(path).stem, len(gaps), round(sum(map(abs, gaps)) / len(gaps), 3),
            sum(abs(g) >= 0.3 for g in gaps), round(min(gaps), 2), round(max(gaps), 2)]


out = csv.writer(sys.stdout)
out.writerow(["series", "groups", "mean_abs_gap", "groups_gap_0.3", "most_negative",
              "most_positive"])
for name in sys.argv[1:]:
    out.writerow(summary(name))
