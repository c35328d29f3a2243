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

from at_generation import floor_gap   # the same gap as at_generation.py's column


def rates(row: dict, environment: str) -> list:
    """A series row's foraging rate of each robot in one environment ('A' or 'B')."""
    return [float(v) for v in row[f"robot_forages_{environment}"].split()]


def summary(path: str) -> list:
    with open(path, newline="") as f:
        gaps = [floor_gap(rates(row, "A"), rates(row, "B")) for row in csv.DictReader(f)]
    return [Path(path).stem, len(gaps), round(sum(map(abs, gaps)) / len(gaps), 3),
            sum(abs(g) >= 0.3 for g in gaps), round(min(gaps), 2), round(max(gaps), 2)]


out = csv.writer(sys.stdout)
out.writerow(["series", "groups", "mean_abs_gap", "groups_gap_0.3", "most_negative",
              "most_positive"])
for name in sys.argv[1:]:
    out.writerow(summary(name))
