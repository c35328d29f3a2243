"""Does evo-aclonal-single keep a floor reader once it has one? A run seeded with the reader's team.

    python docs/evolvability/seeded_single.py --seeding all|one [--generations 300] \
        [--reader FILE.npy] [--seed 1] > seeded.csv

The paper's evo-aclonal-single (Section 6.2, the new defaults, the shipped group's config) run
for G generations, but generation 0 holds the team (F, F, X, P1, P2) of reader_search.py,
with X the hand-built floor reader (hand_reader.py) or a given one: in every group
(`--seeding all`, a population that had converged on the team) or in group 0 only, the
others random (`--seeding one`). Every 20 generations the generation's best group (by its
in-run score) is post-evaluated on the held-out stream (20 ABA + 20 BAB t-sequences):
M_bar, the share correct in A and B, each robot's foraging rate in A and B, and how many of
the population's groups hold a member within 0.02 (mean |gene difference|) of the seeded X.
"""

import argparse
import csv
import sys

import numpy as np

import taskalloc_ros  # noqa: F401  (registers the engines)
from hand_reader import setup
from taskalloc_ros.core.evaluate import ENVIRONMENTS, evaluate_groups
from taskalloc_ros.core.params import TASK_F
from taskalloc_ros.core.randomness import STREAM_EVOLUTION, STREAM_POSTEVALUATION
from taskalloc_ros.evolution.algorithms import make_algorithm
from taskalloc_ros.postevaluation.evolvability import postevaluation_sequences

NEAR = 0.02


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeding", choices=["all", "one"], required=True)
    parser.add_argument("--generations", type=int, default=300)
    parser.add_argument("--reader", help="X's genes (.npy); default: hand_reader.py's")
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--every", type=int, default=20)
    args = parser.parse_args()
    cfg, F, P1, P2, x, _ = setup()
    if args.reader:
        x = np.load(args.reader)
    cfg = cfg.with_overrides({"evolution": {"condition": "single", "seed": args.seed}},
                             source="seeded_single.py")
    algorithm = make_algorithm(cfg)
    team = np.stack([F, F, x, P1, P2])
    if args.seeding == "all":
        algorithm.groups[:] = team
    else:
        algorithm.groups[0] = team
    held_out = postevaluation_sequences(20)
    environments = np.array([ENVIRONMENTS[c] for s in held_out for c in s])
    out = csv.writer(sys.stdout)
    out.writerow(["generation", "in_run_M_bar", "M_bar", "correct_A", "correct_B",
                  "robot_forages_A", "robot_forages_B", "groups_holding_X"])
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
        u, tasks = post.u[0].reshape(-1), post.tasks[0].reshape(post.u[0].size, -1)
        rates = [(tasks[environments == e] == TASK_F).mean(axis=0) for e in (0, 1)]
        holding = int((np.abs(groups - x).mean(axis=2) < NEAR).any(axis=1).sum())
        out.writerow([generation, round(float(ev.M_bar[int(np.argmax(fitness))]), 3),
                      round(float(post.M_bar[0]), 3),
                      *(round(float(np.mean(u[environments == e] == 5.0)), 2) for e in (0, 1)),
                      *(" ".join(f"{v:.2f}" for v in r) for r in rates), holding])
        sys.stdout.flush()


if __name__ == "__main__":
    main()
