"""Swap light and dark grey for a group's wrong-way floor readers: does the team then allocate?

    python docs/evolvability/floor_invert.py RUN_DIR GEN [GEN ...] > floor_invert.csv

For each listed generation's best group: the group as evolved, then the same group with every
robot whose foraging rate in Env A is at least 0.2 below its rate in Env B (a wrong-way reader)
given an inverted floor sensor, reading 0.5 on the dark nest floor and 1.0 on the light one
(white stays 0). Nothing else changes: same genotypes, same held-out trials (20 ABA + 20 BAB
t-sequences, 120 trials), reference core. If the team is right in Env A once its readers read
the floor the other way, the reading's sign is all that stands between it and the task.
"""

import csv
import sys

import numpy as np

import taskalloc_ros  # noqa: F401  (registers the engines)
from taskalloc_ros.core.config import load_config
from taskalloc_ros.core.ctrnn import CTRNNController
from taskalloc_ros.core.evaluate import evaluate_controllers
from taskalloc_ros.core.params import FLOOR
from taskalloc_ros.core.randomness import STREAM_POSTEVALUATION
from taskalloc_ros.evolution.run import load_results
from taskalloc_ros.postevaluation.evolvability import behaviour, postevaluation_sequences

WRONG_WAY = -0.2


class InvertedFloorController(CTRNNController):
    """A controller whose floor sensor reads dark grey as light grey and light as dark."""

    def __init__(self, genes, cfg):
        super().__init__(genes, cfg)
        world = cfg["world"]
        self.dark, self.light = float(world["nest_floor_env_a"]), float(world["nest_floor_env_b"])

    def act(self, raw):
        raw = np.array(raw, dtype=np.float64)
        if raw[FLOOR] == self.dark:
            raw[FLOOR] = self.light
        elif raw[FLOOR] == self.light:
            raw[FLOOR] = self.dark
        return super().act(raw)


def allocation(group, inverted, cfg, seed, sequences):
    """M_bar, correct share in A and B, and each robot's foraging rate in A and B."""
    controllers = [(InvertedFloorController if r in inverted else CTRNNController)(genes, cfg)
                   for r, genes in enumerate(group)]
    ev = evaluate_controllers([controllers], cfg, run_seed=seed, generation=0,
                              stream=STREAM_POSTEVALUATION, sequences=sequences)
    b = behaviour(ev)
    correct = [b["correct_A"], b["correct_B"]]
    rates = [np.array(b["robot_forages_A"]), np.array(b["robot_forages_B"])]
    return float(ev.M_bar[0]), correct, rates


def main():
    folder, generations = sys.argv[1], [int(g) for g in sys.argv[2:]]
    cfg = load_config(f"{folder}/config.yaml")
    seed = int(cfg["evolution"]["seed"])
    best = load_results(folder)["best_groups"]
    sequences = postevaluation_sequences(20)
    out = csv.writer(sys.stdout)
    out.writerow(["run", "generation", "inverted", "M_bar", "correct_A", "correct_B",
                  "robot_forages_A", "robot_forages_B", "M_bar_inverted", "correct_A_inverted",
                  "correct_B_inverted", "robot_forages_A_inverted", "robot_forages_B_inverted"])
    for generation in generations:
        group = best[generation - 1]
        m, correct, rates = allocation(group, set(), cfg, seed, sequences)
        readers = [r for r, gap in enumerate(rates[0] - rates[1]) if gap <= WRONG_WAY]
        row = [folder, generation, " ".join(map(str, readers)), round(m, 3),
               *(round(c, 2) for c in correct), *(" ".join(f"{v:.2f}" for v in r) for r in rates)]
        if readers:
            m, correct, rates = allocation(group, set(readers), cfg, seed, sequences)
            row += [round(m, 3), *(round(c, 2) for c in correct),
                    *(" ".join(f"{v:.2f}" for v in r) for r in rates)]
        out.writerow(row)
        sys.stdout.flush()


if __name__ == "__main__":
    main()
