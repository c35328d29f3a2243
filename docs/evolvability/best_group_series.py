"""Post-evaluate the best group of a series of generations of one run, and follow one robot.

    python docs/evolvability/best_group_series.py RUN_DIR FIRST LAST STEP [GEN ROBOT] > series.csv

Each listed generation's best group (by its in-run score) on the held-out stream, 20 ABA + 20
BAB t-sequences (120 trials): M_bar, the share of trials correctly allocated in each
environment, each robot's foraging rate in A and in B; with GEN ROBOT, also the member whose
genotype is nearest that robot of generation GEN's best group (mean |gene difference|; 0 is
the same genotype), to see whether a robot found once stays in the best groups.

Generations are numbered as in the run's generations.csv (0 is the first). Until the
twenty-fourth screen this script read the best group of generation g - 1 for g, so in the
series CSVs of earlier screens every row is one generation early and row 0 is the run's last
generation.
"""

import csv
import sys

import numpy as np

import taskalloc_ros  # noqa: F401  (registers the engines)
from taskalloc_ros.core.config import load_config
from taskalloc_ros.core.evaluate import evaluate_groups
from taskalloc_ros.core.params import TASK_F
from taskalloc_ros.core.randomness import STREAM_POSTEVALUATION
from taskalloc_ros.evolution.run import load_results
from taskalloc_ros.postevaluation.evolvability import postevaluation_sequences

folder, first, last, step = sys.argv[1], *map(int, sys.argv[2:5])
cfg = load_config(f"{folder}/config.yaml")
best = load_results(folder)["best_groups"]
generations = sorted(set(range(first, last + 1, step)) | set(map(int, sys.argv[5:6])))
sequences = postevaluation_sequences(20)
ev = evaluate_groups(best[generations], cfg,
                     run_seed=int(cfg["evolution"]["seed"]), generation=0,
                     stream=STREAM_POSTEVALUATION, sequences=sequences, engine="batch")
environments = ev.environments
followed = best[int(sys.argv[5])][int(sys.argv[6])] if len(sys.argv) > 6 else None
out = csv.writer(sys.stdout)
out.writerow(["generation", "M_bar", "correct_A", "correct_B", "robot_forages_A",
              "robot_forages_B"] + (["nearest_to_followed", "its_distance"]
                                    if followed is not None else []))
for i, generation in enumerate(generations):
    u, tasks = ev.u[i].reshape(-1), ev.tasks[i].reshape(ev.u[i].size, -1)
    rates = [(tasks[environments == e] == TASK_F).mean(axis=0) for e in (0, 1)]
    row = [generation, round(float(ev.M_bar[i]), 3)]
    row += [round(float(np.mean(u[environments == e] == 5.0)), 2) for e in (0, 1)]
    row += [" ".join(f"{v:.2f}" for v in r) for r in rates]
    if followed is not None:
        distance = np.abs(best[generation] - followed).mean(axis=1)
        row += [int(distance.argmin()), round(float(distance.min()), 3)]
    out.writerow(row)
