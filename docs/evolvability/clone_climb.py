"""Is there a climbable path for clones? A (1 + 16) climb on one genotype cloned five times.

    python docs/evolvability/clone_climb.py [--start forager|patroller|random|X.npy] \
        [--iterations 300] [--seed 1] [--set section.key=value] [--out X.npy] > log

The evo-clonal condition stays home (M_bar 3.0) in every run so far, where the paper's median
is 5.26. Five clones can only allocate the tasks through what differs between them (start
pose, noise, IR contacts), so a clone group that allocates needs each robot's chance of
foraging to depend on those. This climb asks whether such a group can be reached by the
paper's mutation operator from a given start (the shipped evo-aclonal-single group's forager,
robot 1, or a patroller, robot 0), with the group always five clones of the parent or of a
mutant: each iteration scores the parent and 16 mutants on new evolution-stream trials
(4 ABA + 4 BAB, the same for all), and the best becomes the parent.

Printed: the start's clones on the held-out stream (E = 80), progress every 20 iterations, and
the final parent's clones held-out: M_bar, share correct in A and B, mean foragers per trial in
A and B, the distribution of forager counts, collisions per trial.
"""

import argparse

import numpy as np

import taskalloc_ros  # noqa: F401  (registers the engines)
from hand_reader import FORAGER, PATROLLERS, SHIPPED, with_settings
from reader_search import mutation_search
from taskalloc_ros.core.evaluate import evaluate_groups
from taskalloc_ros.core.params import TASK_F
from taskalloc_ros.core.randomness import STREAM_EVOLUTION, STREAM_POSTEVALUATION
from taskalloc_ros.postevaluation.evolvability import behaviour, postevaluation_sequences
from taskalloc_ros.postevaluation.shipped import find_shipped

ROBOTS = 5


def clones(genes):
    return np.repeat(np.asarray(genes)[None, :], ROBOTS, axis=0)


def score(genotypes, cfg, seed, iteration, stream, per_type):
    sequences = postevaluation_sequences(per_type)
    return evaluate_groups(np.stack([clones(g) for g in genotypes]), cfg, run_seed=seed,
                           generation=iteration, stream=stream, sequences=sequences, engine="batch")


def describe(genes, cfg, seed):
    ev = score([genes], cfg, seed, 0, STREAM_POSTEVALUATION, 40)
    environments = ev.environments
    b = behaviour(ev)
    tasks = ev.tasks[0].reshape(environments.size, -1)
    counts = {letter: np.bincount((tasks[environments == code] == TASK_F).sum(axis=1),
                                  minlength=ROBOTS + 1).tolist()
              for letter, code in (("A", 0), ("B", 1))}
    return (f"M_bar {ev.M_bar[0]:.3f}, correct A {b['correct_A']:.2f}, B {b['correct_B']:.2f}, "
            f"foragers A {b['foragers_A']:.2f}, B {b['foragers_B']:.2f}, "
            f"forager counts 0..5 A {counts['A']}, B {counts['B']}, "
            f"collisions {b['collisions_per_trial']:.2f}")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--start", default="forager",
                        help="forager, patroller, random, or a .npy of genes (103,)")
    parser.add_argument("--iterations", type=int, default=300)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--per-type", type=int, default=4)
    parser.add_argument("--mutants", type=int, default=16)
    parser.add_argument("--out", help="write the final parent's genes here (.npy)")
    parser.add_argument("--set", action="append", default=[], metavar="SECTION.KEY=VALUE")
    args = parser.parse_args()

    shipped = find_shipped(SHIPPED)
    cfg, group = shipped.cfg, shipped.group
    cfg = with_settings(cfg, args.set)
    starts = {"forager": group[FORAGER], "patroller": group[PATROLLERS[0]],
              "random": np.random.default_rng(args.seed).random(group.shape[1])}
    parent = starts[args.start] if args.start in starts else np.load(args.start)
    print(f"start ({args.start}) clones, held-out (E = 80): {describe(parent, cfg, args.seed)}",
          flush=True)

    def held_out_check(iteration, genes):
        if iteration % 100 == 0:
            print(f"  held-out at {iteration}: {describe(genes, cfg, args.seed)}", flush=True)

    [(_, parent)] = mutation_search(parent, args, lambda xs, it: np.asarray(score(
        xs, cfg, args.seed, it, STREAM_EVOLUTION, args.per_type).M_bar), cfg, held_out_check)
    print(f"final parent clones, held-out (E = 80): {describe(parent, cfg, args.seed)}")
    if args.out:
        np.save(args.out, parent)


if __name__ == "__main__":
    main()
