"""Move a team's foragers' sensor threshold towards the light grey; write a CSV.

    python docs/evolvability/screen_14/threshold_sweep.py SOURCE ROBOT [ROBOT ...] > sweep.csv

SOURCE as in threshold.py (RUN_DIR:GEN or GROUP.npy:VARIANT/CONDITION/SEED). For each
threshold t (-beta_I / g) from 0.20 to 0.55, the listed robots get beta_I = -t g (their gain and
every other gene as evolved; beta_I stays within the config's bias range), and the group plays
the held-out trials (E = 80). Per t: the group's M_bar, correct allocations in A and B, and each
listed robot's floor-neuron rate on light and dark grey and its share of A and B trials foraged.
It asks how far a team that leans the right way reads the floor once its foragers' floor
neurons leave the nest edge (fourteenth screen), and what that costs them.
"""

import csv
import sys

import numpy as np

from threshold import group_and_config, held_out

from taskalloc_ros.core.ctrnn import BETA_I, GAIN, decode_genotype
from taskalloc_ros.core.logistic import sigmoid
from taskalloc_ros.postevaluation.evolvability import behaviour

THRESHOLDS = (0.20, 0.25, 0.30, 0.35, 0.40, 0.45, 0.50, 0.55)


def main(source: str, robots: list[int]) -> None:
    label, group, cfg = group_and_config(source)
    low, high = cfg["ctrnn"]["bias_range"]
    world = cfg["world"]
    groups = np.repeat(group[None], len(THRESHOLDS), axis=0)
    for i, t in enumerate(THRESHOLDS):
        for r in robots:
            gain = decode_genotype(group[r], cfg)[GAIN]
            groups[i, r, BETA_I] = np.clip((-t * gain - low) / (high - low), 0.0, 1.0)
    ev = held_out(groups, cfg)
    out = csv.writer(sys.stdout)
    out.writerow(["group", "threshold", "M_bar", "correct_A", "correct_B", "robot", "beta_I",
                  "floor_B", "floor_A", "forages_A", "forages_B"])
    for i, t in enumerate(THRESHOLDS):
        b = behaviour(ev, i)
        for r in robots:
            phys = decode_genotype(groups[i, r], cfg)
            g, beta = float(phys[GAIN]), float(phys[BETA_I])
            out.writerow([label, t, round(float(ev.M_bar[i]), 4), round(b["correct_A"], 3),
                          round(b["correct_B"], 3), r, round(beta, 3),
                          round(float(sigmoid(g * world["nest_floor_env_b"] + beta)), 3),
                          round(float(sigmoid(g * world["nest_floor_env_a"] + beta)), 3),
                          round(b["robot_forages_A"][r], 2), round(b["robot_forages_B"][r], 2)])


if __name__ == "__main__":
    main(sys.argv[1], [int(r) for r in sys.argv[2:]])
