"""Post-evaluate the best group of one generation of several runs (E = 80, held-out stream).

    python docs/evolvability/at_generation.py GEN RUN_DIR [RUN_DIR ...] > at_generation.csv

For side-by-side comparisons at equal generations, e.g. a run stopped early against the
same seed of another variant. Columns as docs/evolvability/evolvability.csv's post-evaluated
ones (the group is the GEN-th generation's best by its own in-run score), and floor_gap:
a robot's foraging rate in Env A minus its rate in Env B, for the robot whose two rates differ
most (0: the group does the same in both environments; > 0: that robot forages more in A,
the way the task needs).
"""

import csv
import sys

import numpy as np

import taskalloc_ros  # noqa: F401  (registers the engines)
from taskalloc_ros.core.config import load_config
from taskalloc_ros.core.evaluate import evaluate_groups
from taskalloc_ros.core.randomness import STREAM_POSTEVALUATION
from taskalloc_ros.evolution.run import load_results
from taskalloc_ros.postevaluation.evolvability import behaviour, postevaluation_sequences


def floor_gap(forages_A, forages_B) -> float:
    """The robot's foraging rate in A minus in B, for the robot where it differs most."""
    gap = np.subtract(forages_A, forages_B)
    return round(float(gap[np.argmax(np.abs(gap))]), 3)


def main():
    generation, folders = int(sys.argv[1]), sys.argv[2:]
    out = csv.writer(sys.stdout)
    out.writerow(["run", "generation", "M_bar", "L_bar", "correct_A", "correct_B", "foragers_A",
                  "foragers_B", "robot_forages_A", "robot_forages_B", "floor_gap"])
    for folder in folders:
        cfg = load_config(f"{folder}/config.yaml")
        best = load_results(folder)["best_groups"]
        if best.shape[0] < generation:
            sys.exit(f"{folder}: has {best.shape[0]} generations, fewer than {generation}")
        sequences = postevaluation_sequences(40)
        ev = evaluate_groups(best[generation - 1][None], cfg, run_seed=int(cfg["evolution"]["seed"]),
                             generation=0, stream=STREAM_POSTEVALUATION, sequences=sequences,
                             engine="batch")
        b = behaviour(ev)
        out.writerow([folder, generation, round(float(ev.M_bar[0]), 4), round(float(ev.L_bar[0]), 4),
                      b["correct_A"], b["correct_B"], b["foragers_A"], b["foragers_B"],
                      " ".join(f"{v:.2f}" for v in b["robot_forages_A"]),
                      " ".join(f"{v:.2f}" for v in b["robot_forages_B"]),
                      floor_gap(b["robot_forages_A"], b["robot_forages_B"])])


if __name__ == "__main__":
    main()
