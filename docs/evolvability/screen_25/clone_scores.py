"""Genotypes' five clones on one common held-out set: a CSV row per genotype.

    python docs/evolvability/screen_25/clone_scores.py X.npy... [--per-type 80] \
        [--run-seed 1] [--mutants N [--mutation-seed 1]] > clone_scores.csv

Each X (a genotype (103,), as clone_search.py writes, or a group, robot 0 of it) is
evaluated as five clones on the same held-out trials (`--per-type` ABA + as many BAB
t-sequences of the post-evaluation stream, run seed `--run-seed`; the defaults' model, the
shipped evo-aclonal-multi seed 1 group's config): M_bar, L_bar, the share of trials
allocated right in A and B, mean foragers per trial in A and B, collisions per trial, and
the clones' mean foraging rate in A and in B (each robot's share of trials on task F).
With `--mutants N`, N mutants of each X made with the paper's operator (each gene with
probability 0.04 gets an N(0, 0.1) offset, clipped to [0, 1]) follow it, named `X mutant k`,
on the same trials: how broad the peak X stands on is.
"""

import argparse
import csv
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from clone_search import MODEL, clones, start_genes  # noqa: E402
from reader_search import score  # noqa: E402

from taskalloc_ros.core.randomness import STREAM_POSTEVALUATION  # noqa: E402
from taskalloc_ros.evolution.operators import gaussian_mutation  # noqa: E402
from taskalloc_ros.postevaluation.evolvability import behaviour  # noqa: E402
from taskalloc_ros.postevaluation.shipped import find_shipped  # noqa: E402


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("genotypes", nargs="+")
    parser.add_argument("--per-type", type=int, default=80)
    parser.add_argument("--run-seed", type=int, default=1)
    parser.add_argument("--mutants", type=int, default=0)
    parser.add_argument("--mutation-seed", type=int, default=1)
    args = parser.parse_args()
    cfg = find_shipped(MODEL).cfg
    rng = np.random.default_rng(args.mutation_seed)
    evolution = cfg["evolution"]
    names, xs = [], []
    for path in args.genotypes:
        x = start_genes(path, 0, int(evolution["genes"]))
        names.append(path)
        xs.append(x)
        for k in range(args.mutants):
            names.append(f"{path} mutant {k}")
            xs.append(gaussian_mutation(x, rng, probability=float(evolution["mutation_probability"]),
                                        sigma=float(evolution["mutation_sigma"])))
    ev = score([clones(x) for x in xs], cfg, args.run_seed, 0, STREAM_POSTEVALUATION,
               args.per_type)
    out = csv.writer(sys.stdout)
    out.writerow(["genotype", "trials", "M_bar", "L_bar", "correct_A", "correct_B",
                  "foragers_A", "foragers_B", "collisions", "forage_rate_A", "forage_rate_B"])
    for i, path in enumerate(names):
        b = behaviour(ev, i)
        out.writerow([path, ev.m_ev[i].size, round(float(ev.M_bar[i]), 3),
                      round(float(ev.L_bar[i]), 3), round(b["correct_A"], 3),
                      round(b["correct_B"], 3), round(b["foragers_A"], 2),
                      round(b["foragers_B"], 2), round(b["collisions_per_trial"], 2),
                      round(float(np.mean(b["robot_forages_A"])), 3),
                      round(float(np.mean(b["robot_forages_B"])), 3)])


if __name__ == "__main__":
    main()
