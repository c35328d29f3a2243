"""Does evo-clonal improve a clone group that forages by chance? A run seeded with its genotype.

    python docs/evolvability/seeded_clonal.py --start X.npy [--generations 300] [--seed 1] \
        [--set section.key=value] [--model SHIPPED_GROUP] [--condition clonal|single] \
        > seeded_clonal.csv

The paper's evo-clonal (Section 6.1, the new defaults, the shipped group's config) run for G
generations, but with every genotype of generation 0 set to X (clone_climb.py's result, a
genotype whose five clones forage by chance, each in about a third of the trials, the same in
both environments). Five such clones are right in about 65 % of Env B trials and 20 % of
Env A trials; clones whose chance of foraging is higher on the dark floor than on the light
one would be right in both more often (chance_bound.py). `--condition single` runs the
paper's evo-aclonal-single instead, every group of generation 0 five copies of X. Every 20
generations the best genotype (by its in-run M_bar; in single the best group by F_bar) is
post-evaluated as five clones (in single: as the group) on the held-out stream (20 ABA + 20
BAB t-sequences): M_bar, share correct in A and B, mean foragers per trial in A and in B,
collisions per trial.
"""

import argparse
import csv
import sys

import numpy as np

import taskalloc_ros  # noqa: F401  (registers the engines)
from hand_reader import SHIPPED, with_settings
from taskalloc_ros.core.evaluate import evaluate_groups
from taskalloc_ros.core.randomness import STREAM_EVOLUTION, STREAM_POSTEVALUATION
from taskalloc_ros.evolution.algorithms import make_algorithm
from taskalloc_ros.postevaluation.evolvability import behaviour, postevaluation_sequences
from taskalloc_ros.postevaluation.shipped import find_shipped


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--start", required=True, help="the seeded genotype (.npy, (103,))")
    parser.add_argument("--generations", type=int, default=300)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--every", type=int, default=20)
    parser.add_argument("--set", action="append", default=[], metavar="SECTION.KEY=VALUE")
    parser.add_argument("--condition", choices=["clonal", "single"], default="clonal",
                        help="evo-clonal (every genotype X), or evo-aclonal-single (every "
                             "group five copies of X)")
    parser.add_argument("--model", default=SHIPPED,
                        help="the shipped group whose config is the model (default: the sixth "
                             "screen's, %(default)s; today's defaults: "
                             "evo-aclonal-multi_ir_peak2_noise10_seed1_gen2484)")
    args = parser.parse_args()
    cfg = find_shipped(args.model).cfg
    cfg = with_settings(cfg, args.set)
    cfg = cfg.with_overrides({"evolution": {"condition": args.condition, "seed": args.seed}},
                             source="seeded_clonal.py")
    algorithm = make_algorithm(cfg)
    seeded = algorithm.genotypes if args.condition == "clonal" else algorithm.groups
    seeded[:] = np.load(args.start)
    held_out = postevaluation_sequences(20)
    out = csv.writer(sys.stdout)
    out.writerow(["generation", "in_run_M_bar", "mean_in_run_M_bar", "M_bar", "correct_A",
                  "correct_B", "foragers_A", "foragers_B", "collisions_per_trial"])
    for generation in range(args.generations):
        groups = algorithm.ask()
        ev = evaluate_groups(groups, cfg, run_seed=args.seed, generation=generation,
                             stream=STREAM_EVOLUTION, engine="batch")
        best = int(np.argmax(ev.F_bar if args.condition == "single" else ev.M_bar))
        algorithm.tell(ev.M_bar, ev.L_bar)
        if generation % args.every and generation != args.generations - 1:
            continue
        post = evaluate_groups(groups[best][None], cfg, run_seed=args.seed, generation=0,
                               stream=STREAM_POSTEVALUATION, sequences=held_out, engine="batch")
        b = behaviour(post)
        out.writerow([generation, round(float(ev.M_bar[best]), 3), round(float(ev.M_bar.mean()), 3),
                      round(float(post.M_bar[0]), 3), round(b["correct_A"], 2),
                      round(b["correct_B"], 2), round(b["foragers_A"], 2),
                      round(b["foragers_B"], 2), round(b["collisions_per_trial"], 2)])
        sys.stdout.flush()


if __name__ == "__main__":
    main()
