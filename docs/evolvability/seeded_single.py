"""Does evo-aclonal-single keep a floor reader once it has one? A run seeded with the reader's team.

    python docs/evolvability/seeded_single.py --seeding all|one [--generations 300] \
        [--reader FILE.npy] [--seed 1] [--elites 5] [--kept-teams] > seeded.csv

The paper's evo-aclonal-single (Section 6.2, the new defaults, the shipped group's config) run
for G generations, but generation 0 holds the team (F, F, X, P1, P2) of reader_search.py,
with X the hand-built floor reader (hand_reader.py) or a given one: in every group
(`--seeding all`, a population that had converged on the team) or in group 0 only, the
others random (`--seeding one`). Every 20 generations the generation's best group (by its
in-run score) is post-evaluated on the held-out stream (20 ABA + 20 BAB t-sequences):
M_bar, the share correct in A and B, each robot's foraging rate in A and B, and X's lineage:
the share of the population's genotypes nearer (mean |gene difference|) to the seeded X than
to F, P1 and P2 (a mutation moves a genotype by about 0.003; F, P1 and P2 lie about 0.11
apart, the hand-built X about 0.35 from each), and how many groups hold one of them.
"""

import argparse
import csv
import sys

import numpy as np

import taskalloc_ros  # noqa: F401  (registers the engines)
from hand_reader import setup, team
from taskalloc_ros.core.evaluate import evaluate_groups
from taskalloc_ros.core.randomness import STREAM_EVOLUTION, STREAM_POSTEVALUATION
from taskalloc_ros.evolution.algorithms import make_algorithm
from taskalloc_ros.postevaluation.evolvability import behaviour, postevaluation_sequences



def nearest_is_x(genotypes, F, P1, P2, x):
    """Per genotype (..., genes): whether the seeded X is the nearest of F, P1, P2 and X."""
    references = np.stack([F, P1, P2, x])
    distance = np.abs(genotypes[..., None, :] - references).mean(axis=-1)
    return distance.argmin(axis=-1) == 3


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeding", choices=["all", "one"], required=True)
    parser.add_argument("--generations", type=int, default=300)
    parser.add_argument("--reader", help="X's genes (.npy); default: hand_reader.py's")
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--every", type=int, default=20)
    parser.add_argument("--elites", type=int, help="groups kept unchanged (default: the config's, 1)")
    parser.add_argument("--kept-teams", action="store_true",
                        help="diagnostic: teams inherited whole (evolution.team_formation "
                             "kept_teams), not recomposed")
    args = parser.parse_args()
    cfg, F, P1, P2, x, _ = setup()
    if args.reader:
        x = np.load(args.reader)
    evolution = {"condition": "single", "seed": args.seed}
    if args.elites is not None:
        evolution["elites"] = args.elites
    if args.kept_teams:
        evolution["team_formation"] = "kept_teams"
    cfg = cfg.with_overrides({"evolution": evolution}, source="seeded_single.py")
    algorithm = make_algorithm(cfg)
    if args.seeding == "all":
        algorithm.groups[:] = team(F, P1, P2, x)
    else:
        algorithm.groups[0] = team(F, P1, P2, x)
    held_out = postevaluation_sequences(20)
    out = csv.writer(sys.stdout)
    out.writerow(["generation", "in_run_M_bar", "M_bar", "correct_A", "correct_B",
                  "robot_forages_A", "robot_forages_B", "X_lineage_share",
                  "groups_with_X_lineage"])
    for generation in range(args.generations):
        groups = algorithm.ask()
        ev = evaluate_groups(groups, cfg, run_seed=args.seed, generation=generation,
                             stream=STREAM_EVOLUTION, engine="batch")
        fitness = ev.M_bar + ev.L_bar
        best = groups[int(np.argmax(fitness))]
        algorithm.tell(ev.M_bar, ev.L_bar)
        if generation % args.every and generation != args.generations - 1:
            continue
        post = evaluate_groups(best[None], cfg, run_seed=args.seed, generation=0,
                               stream=STREAM_POSTEVALUATION, sequences=held_out, engine="batch")
        b = behaviour(post)
        lineage = nearest_is_x(groups, F, P1, P2, x)
        out.writerow([generation, round(float(ev.M_bar[int(np.argmax(fitness))]), 3),
                      round(float(post.M_bar[0]), 3), round(b["correct_A"], 2), round(b["correct_B"], 2),
                      *(" ".join(f"{v:.2f}" for v in b[f"robot_forages_{e}"]) for e in "AB"),
                      round(float(lineage.mean()), 3), int(lineage.any(axis=1).sum())])
        sys.stdout.flush()


if __name__ == "__main__":
    main()
