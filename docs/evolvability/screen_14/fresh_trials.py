"""Score a run's post-evaluated best group again, on held-out trials it was not picked on.

    python docs/evolvability/screen_14/fresh_trials.py RUN_DIR PER_TYPE DRAW [DRAW ...] > fresh.csv

The best-group test picks the best of a few hundred groups by their M_bar on the held-out
stream's first 240 trials (draw 0), so its figure is biased upwards by the pick. Each DRAW > 0
here is another set of PER_TYPE ABA + PER_TYPE BAB t-sequences of the same held-out stream
(never used in evolution, nor in the pick): an unbiased estimate of the group's M_bar, with
its correct allocations and each robot's share of trials foraged in A and in B.
"""

import csv
import sys

import numpy as np

from threshold import held_out

from taskalloc_ros.core.config import load_config
from taskalloc_ros.postevaluation.evolvability import behaviour


def main(run: str, per_type: int, draws: list[int]) -> None:
    cfg = load_config(f"{run}/config.yaml")
    group = np.load(f"{run}/postevaluation/best_group.npy")
    out = csv.writer(sys.stdout)
    out.writerow(["draw", "trials", "M_bar", "L_bar", "correct_A", "correct_B",
                  "robot_forages_A", "robot_forages_B"])
    for draw in draws:
        ev = held_out(group[None], cfg, per_type, draw)
        b = behaviour(ev)
        out.writerow([draw, 6 * per_type, round(float(ev.M_bar[0]), 4),
                      round(float(ev.L_bar[0]), 4), round(b["correct_A"], 3),
                      round(b["correct_B"], 3),
                      " ".join(f"{v:.2f}" for v in b["robot_forages_A"]),
                      " ".join(f"{v:.2f}" for v in b["robot_forages_B"])])


if __name__ == "__main__":
    main(sys.argv[1], int(sys.argv[2]), [int(d) for d in sys.argv[3:]])
