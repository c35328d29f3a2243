"""Can local search make an evolved forager read the floor? A (1 + 39) hill-climb of one genotype.

    python docs/evolvability/fixed_composition_climb.py RUN_DIR [--iterations 25]
        [--allocation-rule majority_with_minority_rest_free] > climb.log

The run's final best group is taken apart: its forager F (the robot that forages most), and
two of its patrollers P. The candidate X starts as F with one gene changed (gene 80, the
first inter-neuron's weight to the left motor, set to 0.75: of the 412 one-gene changes
tried, the one with the largest gap between foraging in A and in B that kept M_bar above 3.5)
and plays in the group (F, X, X, P, P), which is correct in both environments when X forages
in A only. Each iteration mutates X 39 times with the paper's operator (probability 0.04 per
gene, Gaussian sigma 0.1, clipped to [0, 1]), evaluates the 40 groups on 10 ABA + 10 BAB new
evolution-stream trials, and keeps the best. The final X is post-evaluated on the held-out
stream (E = 80).
"""

import argparse

import numpy as np

import taskalloc_ros  # noqa: F401  (registers the engines)
from taskalloc_ros.core.config import load_config
from taskalloc_ros.core.evaluate import evaluate_groups
from taskalloc_ros.core.params import TASK_F
from taskalloc_ros.core.randomness import STREAM_EVOLUTION, STREAM_POSTEVALUATION
from taskalloc_ros.evolution.run import load_results
from taskalloc_ros.postevaluation.selection import postevaluation_sequences

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("run_dir")
parser.add_argument("--iterations", type=int, default=25)
parser.add_argument("--seed", type=int, default=5)
parser.add_argument("--allocation-rule", default=None,
                    help="evaluate under this trial.allocation_rule instead of the run's")
args = parser.parse_args()

cfg = load_config(f"{args.run_dir}/config.yaml", overrides=(
    {"trial": {"allocation_rule": args.allocation_rule}} if args.allocation_rule else None))
print(f"allocation rule: {cfg['trial']['allocation_rule']}")
best = load_results(args.run_dir)["best_groups"][-1]
sequences = postevaluation_sequences(40)
held_out = evaluate_groups(best[None], cfg, run_seed=1, generation=0, stream=STREAM_POSTEVALUATION,
                           sequences=sequences, engine="batch")
forages = (held_out.tasks[0].reshape(-1, best.shape[0]) == TASK_F).mean(axis=0)
f = int(np.argmax(forages))
patrollers = [r for r in np.argsort(forages) if r != f][:2]
F, P1, P2 = best[f], best[patrollers[0]], best[patrollers[1]]
print(f"forager robot {f} (forages {forages[f]:.2f}), patrollers {patrollers}")
rng = np.random.default_rng(args.seed)
x = F.copy()
x[80] = 0.75


def group(candidate):
    return np.stack([F, candidate, candidate, P1, P2])


def describe(ev, k):
    envs = ev.environments
    tasks = ev.tasks[k].reshape(-1, 5)
    u = ev.u[k].reshape(-1)
    return (f"M {ev.M_bar[k]:.2f} X forages A {(tasks[envs == 0][:, 1:3] == TASK_F).mean():.2f} "
            f"B {(tasks[envs == 1][:, 1:3] == TASK_F).mean():.2f}; correct A "
            f"{np.mean(u[envs == 0] == 5):.2f} B {np.mean(u[envs == 1] == 5):.2f}")


short = ["ABA"] * 10 + ["BAB"] * 10
for it in range(args.iterations):
    candidates = [x]
    for _ in range(39):
        c = x.copy()
        hit = rng.random(c.size) < 0.04
        c[hit] = np.clip(c[hit] + rng.normal(0.0, 0.1, hit.sum()), 0.0, 1.0)
        candidates.append(c)
    ev = evaluate_groups(np.stack([group(c) for c in candidates]), cfg, run_seed=1, generation=it,
                         stream=STREAM_EVOLUTION, sequences=short, engine="batch")
    k = int(np.argmax(ev.M_bar))
    x = candidates[k]
    print(f"iteration {it:2d}: best {describe(ev, k)} (incumbent M {ev.M_bar[0]:.2f})",
          flush=True)
ev = evaluate_groups(group(x)[None], cfg, run_seed=1, generation=0, stream=STREAM_POSTEVALUATION,
                     sequences=sequences, engine="batch")
print("held-out, E = 80:", describe(ev, 0))
