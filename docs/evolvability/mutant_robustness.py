"""How much of a robot's behaviour survives one of the paper's mutations? Reader, forager, patroller.

    python docs/evolvability/mutant_robustness.py [--mutants 200] [--per-type 10] > mutants.csv

In the team (F, F, X, P1, P2) of reader_search.py (shipped evo-aclonal-single group), X is
in turn the hand-built floor reader (hand_reader.py), the forager F and the patroller P1, each
as it is and as N mutants made with the paper's operator (each gene with probability 0.04
gets an N(0, 0.1) offset, clipped to [0, 1]; evolution.operators.gaussian_mutation). Every
team is scored on the same held-out trials (2 x per-type t-sequences). One CSV row per mutant:
M_bar, the share correct in each environment, X's foraging and patrolling rates in A and B.
A summary goes to stderr: per parent, the mean M_bar of its mutants and the share of mutants
that keep the parent's behaviour (for the reader: still forages at least 0.3 more often in A
than in B; for F: forages in 90 % of trials; for P: patrols in 90 %).
"""

import argparse
import csv
import sys

import numpy as np

import taskalloc_ros  # noqa: F401  (registers the engines)
from hand_reader import X, setup, team
from taskalloc_ros.core.evaluate import evaluate_groups
from taskalloc_ros.core.randomness import STREAM_POSTEVALUATION
from taskalloc_ros.evolution.operators import gaussian_mutation
from taskalloc_ros.postevaluation.evolvability import behaviour, postevaluation_sequences

def keeps(parent: str, does: dict) -> bool:
    """Whether a mutant still does what its parent was chosen for."""
    if parent == "reader":
        return does["F", 0] - does["F", 1] >= 0.3
    if parent == "forager":
        return (does["F", 0] + does["F", 1]) / 2 >= 0.9
    return (does["P", 0] + does["P", 1]) / 2 >= 0.9


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--mutants", type=int, default=200)
    parser.add_argument("--per-type", type=int, default=10)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--wide8", action="store_true",
                        help="in genes for weights and biases in [-8, 8] (hand_reader.py --wide8)")
    args = parser.parse_args()
    cfg, F, P1, P2, reader, run_seed = setup(args.wide8)
    evolution = cfg["evolution"]
    rng = np.random.default_rng(args.seed)
    parents = {"reader": reader, "forager": F, "patroller": P1}
    rows = []                                   # (parent, mutant index or -1 for the parent, genes)
    for name, genes in parents.items():
        rows.append((name, -1, genes))
        rows += [(name, i, gaussian_mutation(genes, rng,
                                              probability=float(evolution["mutation_probability"]),
                                              sigma=float(evolution["mutation_sigma"])))
                 for i in range(args.mutants)]
    sequences = postevaluation_sequences(args.per_type)
    ev = evaluate_groups(np.stack([team(F, P1, P2, x) for _, _, x in rows]), cfg,
                         run_seed=run_seed, generation=0, stream=STREAM_POSTEVALUATION,
                         sequences=sequences, engine="batch")
    out = csv.writer(sys.stdout)
    out.writerow(["parent", "mutant", "M_bar", "correct_A", "correct_B", "X_forages_A",
                  "X_forages_B", "X_patrols_A", "X_patrols_B", "keeps_behaviour"])
    summary = {name: [] for name in parents}
    for i, (name, mutant, _) in enumerate(rows):
        b = behaviour(ev, i)
        does = {(t, e): b[f"robot_{verb}_{letter}"][X]
                for t, verb in (("F", "forages"), ("P", "patrols")) for e, letter in ((0, "A"), (1, "B"))}
        kept = keeps(name, does)
        out.writerow([name, mutant, round(float(ev.M_bar[i]), 3),
                      round(b["correct_A"], 2), round(b["correct_B"], 2),
                      *(round(does[t, e], 2) for t in ("F", "P") for e in (0, 1)), int(kept)])
        if mutant >= 0:
            summary[name].append((float(ev.M_bar[i]), kept))
    for name, values in summary.items():
        m, kept = np.array(values).T
        print(f"{name}: {len(values)} mutants, mean M_bar {m.mean():.3f}, "
              f"keep the behaviour {kept.mean():.2f}", file=sys.stderr)


if __name__ == "__main__":
    main()
