"""Are collisions counted too often? Contact episodes of a group under longer memories.

    python docs/evolvability/contact_episodes.py GENES.npy [--per-type 2] [--memory 1 5 10 30]

The product counts a collision when a pair of robots is blocked in a step and was not in the
step before (open point 5). A robot pressed against another whose motor noise lets it move
away and back would then be counted again and again. This runs the reference core on the
held-out stream (2 x per-type t-sequences) with a Trial that records every step's blocked
pairs and where each new contact happens (in the nest, by phase; at the site; elsewhere),
and counts contacts again with a memory of N steps (a pair blocked again within N steps of
its last block is the same contact): N = 1 is the product's rule. GENES.npy is one genotype
(103,), cloned five times, or a group (R, 103); the shipped group's config is used.
"""

import argparse
import collections

import numpy as np

import taskalloc_ros  # noqa: F401  (registers the engines)
from hand_reader import SHIPPED
from taskalloc_ros.core.ctrnn import CTRNNController
from taskalloc_ros.core.evaluate import evaluate_controllers
from taskalloc_ros.core.randomness import STREAM_POSTEVALUATION
from taskalloc_ros.core.trial import Trial
from taskalloc_ros.postevaluation.evolvability import postevaluation_sequences
from taskalloc_ros.postevaluation.shipped import find_shipped

TRIALS = []
WHERE = collections.Counter()


class RecordingTrial(Trial):
    """The core's Trial, keeping each step's blocked pairs."""

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self.blocked_steps = []
        TRIALS.append(self)

    def advance(self, wheels):
        before = self.blocked_prev.copy()
        super().advance(wheels)
        # after a step with a contact (or one just ended) blocked_prev holds this step's pairs
        self.blocked_steps.append(self.blocked_prev.copy())
        for r, q in zip(*np.nonzero(np.triu(self.blocked_prev & ~before))):
            WHERE[where(self, (self.poses[r, :2] + self.poses[q, :2]) / 2)] += 1


def where(trial, point):
    """Where a contact happened: in the nest, at the foraging site, or between."""
    light = np.array([trial.draws.light_x, trial.draws.light_y])
    if np.hypot(*point) < trial.draws.nest_radius:
        return f"nest, phase {trial.phase}"
    if np.hypot(*(point - light)) < trial.model.params.foraging_site_radius:
        return "foraging site"
    return "elsewhere"


def episodes(blocked_steps, memory):
    """Contacts of one trial, a pair blocked within `memory` steps of its last block counting once."""
    robots = blocked_steps[0].shape[0]
    last = np.full((robots, robots), -10 ** 9)
    count = 0
    for k, blocked in enumerate(blocked_steps):
        for r in range(robots):
            for q in range(r + 1, robots):
                if blocked[r, q]:
                    count += k - last[r, q] > memory
                    last[r, q] = k
    return count


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("genes")
    parser.add_argument("--per-type", type=int, default=2)
    parser.add_argument("--memory", type=int, nargs="+", default=[1, 5, 10, 30])
    args = parser.parse_args()
    cfg = find_shipped(SHIPPED).cfg
    genes = np.load(args.genes)
    group = genes if genes.ndim == 2 else np.repeat(genes[None], 5, axis=0)
    controllers = [[CTRNNController(g, cfg) for g in group]]
    ev = evaluate_controllers(controllers, cfg, run_seed=1, stream=STREAM_POSTEVALUATION,
                              sequences=postevaluation_sequences(args.per_type),
                              trial_class=RecordingTrial)
    print(f"product's count: {ev.collisions[0].mean():.2f} collisions per trial "
          f"({len(TRIALS)} trials)")
    for memory in args.memory:
        counts = [episodes(t.blocked_steps, memory) for t in TRIALS]
        print(f"memory {memory:2d} steps: {np.mean(counts):.2f} contacts per trial")
    print("where new contacts happen (product's rule): " + ", ".join(
        f"{name} {count / len(TRIALS):.2f}" for name, count in sorted(WHERE.items())))


if __name__ == "__main__":
    main()
