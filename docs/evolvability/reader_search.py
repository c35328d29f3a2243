"""Can a floor reader be found at all, with the team around it fixed? CMA-ES on one genotype.

    python docs/evolvability/reader_search.py SHIPPED_GROUP --forager 1 --patrollers 0 2 \
        [--start patroller] [--iterations 300] [--seed 1] [--set world.nest_floor_env_b=0.25] \
        [--reencode ctrnn.tau_exponent_range=[-1,2]] > log

SHIPPED_GROUP is a group of examples/groups/ (its name or YAML), evaluated with its own config;
--set changes one config value (repeatable), e.g. a diagnostic floor coding; --reencode
changes a gene range (repeatable) with the team's networks re-encoded unchanged under it, so
that only the searched robot X meets the new range (`--wide8` is the two ranges [-8, 8]).

An evolved group is taken apart into a forager F and two patrollers P1, P2, and the team
(F, F, X, P1, P2) is formed: it is correct in Env A when X forages (three of five) and in
Env B when X patrols (two of five), so the only way to score well is an X that reads the floor
the right way (forages on dark grey, patrols on light grey). X alone is searched, from P1, F,
a random genotype or a given one (hand_reader.py's), over its 103 genes in [0, 1]:

* `--search cma`: CMA-ES (the `cma` package), which moves every gene at each step;
* `--search mutation`: a (1 + 16) climb with the paper's mutation operator (each gene with
  probability 0.04 gets an N(0, 0.1) offset), the parent re-scored with its mutants.

Each iteration scores every candidate's team on new evolution-stream trials (4 ABA + 4 BAB
t-sequences, the same for all candidates). Printed: the bound of a perfect reader X
(ideal_bound), progress every 20 iterations, and at the end X's team post-evaluated on the
held-out stream (E = 80): M_bar, share correct in A and in B, X's foraging rate in A and B.
"""

import argparse

import cma
import numpy as np

import taskalloc_ros  # noqa: F401  (registers the engines)
from hand_reader import X, team, team_for, wide8, with_settings
from taskalloc_ros.core.evaluate import evaluate_groups
from taskalloc_ros.core.randomness import STREAM_EVOLUTION, STREAM_POSTEVALUATION
from taskalloc_ros.evolution.operators import gaussian_mutation
from taskalloc_ros.postevaluation.evolvability import behaviour, postevaluation_sequences
from taskalloc_ros.postevaluation.shipped import find_shipped

def score(groups, cfg, seed, iteration, stream, per_type):
    sequences = postevaluation_sequences(per_type)
    ev = evaluate_groups(np.asarray(groups), cfg, run_seed=seed, generation=iteration, stream=stream,
                         sequences=sequences, engine="batch")
    return ev


def describe(ev, i=0):
    b = behaviour(ev, i)
    return (f"M_bar {ev.M_bar[i]:.3f}, correct A {b['correct_A']:.2f}, B {b['correct_B']:.2f}, "
            f"X forages A {b['robot_forages_A'][X]:.2f}, B {b['robot_forages_B'][X]:.2f}")


def ideal_bound(F, P1, P2, cfg, seed):
    """M_bar and correct shares if X foraged in every Env A trial and patrolled in every B trial.

    Env A trials of (F, F, F, P1, P2) with Env B trials of (F, F, P1, P1, P2): a perfect reader,
    as far as F and P behave as they do beside it (the sequences' carried-over poses aside).
    """
    ev = score([team(F, P1, P2, F), team(F, P1, P2, P1)], cfg, seed, 0, STREAM_POSTEVALUATION, 40)
    environments = ev.environments
    m, u = ev.m_ev.reshape(2, -1), ev.u.reshape(2, -1)
    a, b = environments == 0, environments == 1
    return (float((m[0][a].sum() + m[1][b].sum()) / environments.size),
            float(np.mean(u[0][a] == 5.0)), float(np.mean(u[1][b] == 5.0)))


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("group", help="a shipped group: name in examples/groups/ or its YAML")
    parser.add_argument("--forager", type=int, required=True)
    parser.add_argument("--patrollers", type=int, nargs=2, required=True)
    parser.add_argument("--start", default="patroller",
                        help="patroller, forager, random, or a .npy of X's genes (103,)")
    parser.add_argument("--iterations", type=int, default=300)
    parser.add_argument("--sigma", type=float, default=0.15)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--per-type", type=int, default=4)
    parser.add_argument("--search", choices=["cma", "mutation"], default="cma",
                        help="CMA-ES, or a (1 + mutants) climb with the paper's mutation operator")
    parser.add_argument("--mutants", type=int, default=16)
    parser.add_argument("--out", help="write the final X's genes here (.npy)")
    parser.add_argument("--set", action="append", default=[], metavar="SECTION.KEY=VALUE")
    parser.add_argument("--wide8", action="store_true",
                        help="weights and biases in [-8, 8], the team's networks re-encoded unchanged")
    parser.add_argument("--reencode", action="append", default=[], metavar="SECTION.KEY=VALUE",
                        help="a gene range, the team's networks re-encoded unchanged under it")
    args = parser.parse_args()

    shipped = find_shipped(args.group)
    cfg, group = shipped.cfg, shipped.group
    if args.wide8:
        cfg, group = wide8(cfg, group)
    if args.reencode:
        wider = with_settings(cfg, args.reencode)
        cfg, group = wider, team_for(cfg, wider, group)
    cfg = with_settings(cfg, args.set)
    F, P1, P2 = group[args.forager], group[args.patrollers[0]], group[args.patrollers[1]]
    m_ideal, a_ideal, b_ideal = ideal_bound(F, P1, P2, cfg, args.seed)
    print(f"perfect reader's bound: M_bar {m_ideal:.3f}, correct A {a_ideal:.2f}, B {b_ideal:.2f}")
    for name, x in (("X = F", F), ("X = P1", P1)):
        ev = score([team(F, P1, P2, x)], cfg, args.seed, 0, STREAM_POSTEVALUATION, 40)
        print(f"{name}: {describe(ev)}")
    starts = {"patroller": P1, "forager": F, "random": np.random.default_rng(args.seed).random(F.size)}
    x0 = starts[args.start] if args.start in starts else np.load(args.start)
    if args.start not in starts:
        ev = score([team(F, P1, P2, x0)], cfg, args.seed, 0, STREAM_POSTEVALUATION, 40)
        print(f"X = {args.start}: {describe(ev)}")
    search = cma_search if args.search == "cma" else mutation_search
    finals = search(x0, args, lambda xs, it: np.asarray(score(
        [team(F, P1, P2, x) for x in xs], cfg, args.seed, it, STREAM_EVOLUTION,
        args.per_type).M_bar), cfg)
    for name, x in finals:
        ev = score([team(F, P1, P2, x)], cfg, args.seed, 0, STREAM_POSTEVALUATION, 40)
        print(f"{name}, held-out (E = 80): {describe(ev)}")
    if args.out:
        np.save(args.out, finals[-1][1])


def cma_search(x0, args, scores, cfg):
    """CMA-ES over X's genes; returns [(label, genes)] of its mean and best-scored candidate."""
    es = cma.CMAEvolutionStrategy(x0, args.sigma, {"bounds": [0, 1], "seed": args.seed,
                                                   "verbose": -9})
    best_x, best_m = x0, -1.0
    for iteration in range(1, args.iterations + 1):
        candidates = es.ask()
        m = scores(candidates, iteration)
        es.tell(candidates, list(-m))
        if m.max() > best_m:
            best_m, best_x = float(m.max()), np.asarray(candidates[int(m.argmax())])
        if iteration % 20 == 0:
            print(f"iteration {iteration}: best {m.max():.3f}, mean {m.mean():.3f}, "
                  f"sigma {es.sigma:.3f}", flush=True)
    return [("CMA mean", np.clip(es.mean, 0, 1)), ("best scored", best_x)]


def mutation_search(x0, args, scores, cfg, on_iteration=None):
    """(1 + lambda) climb with the paper's mutation; the parent is re-scored every iteration
    on the same new trials as its mutants, and the best of them becomes the next parent.

    on_iteration(iteration, parent), if given, is called after each iteration (and its
    progress line)."""
    rng = np.random.default_rng(args.seed)
    evolution = cfg["evolution"]
    parent, kept = x0, 0
    for iteration in range(1, args.iterations + 1):
        mutants = [gaussian_mutation(parent, rng, probability=float(evolution["mutation_probability"]),
                                     sigma=float(evolution["mutation_sigma"]))
                   for _ in range(args.mutants)]
        m = scores([parent] + mutants, iteration)
        best = int(m.argmax())
        kept += best == 0
        parent = ([parent] + mutants)[best]
        if iteration % 20 == 0:
            print(f"iteration {iteration}: parent {m[0]:.3f}, best mutant {m[1:].max():.3f}, "
                  f"mean mutant {m[1:].mean():.3f}, parent kept {kept} of {iteration}", flush=True)
        if on_iteration is not None:
            on_iteration(iteration, parent)
    return [("final parent", parent)]

if __name__ == "__main__":
    main()
