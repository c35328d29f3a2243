"""One floor reader's lineage through a run's kept populations: where it lived, and in which teams.

    python docs/evolvability/screen_19/reader_lineage.py RUN GROUP.npy ROBOT \
        [--first 2200] [--last 2500] [--every-behaviour 5] [--per-type 20] > lineage.csv

GROUP.npy is a group (R, genes) found in RUN (e.g. its best-group test's winner) and ROBOT the
reader in it. RUN was evolved with `evolution.population_every` (populations/). For every kept
generation in [first, last]: how many of the population's genotypes lie within 0.2 of the reader
in every gene (its lineage), in how many groups, the best in-run rank among those groups
(1 = the generation's best, by F_bar) and its in-run F_bar and M_bar, and whether the elite holds
one. Every `--every-behaviour`-th kept generation, each group holding a member is evaluated on the
held-out stream (draw 0) and each member put in a class (screen_16/team_series.py): how many of
the members read the floor in the team they are in, and the best held-out M_bar of those groups.
"""
import argparse
import csv
import sys
from pathlib import Path

import numpy as np

DOCS = Path(__file__).resolve().parents[1]
sys.path[:0] = [str(DOCS / "screen_17"), str(DOCS / "screen_16"), str(DOCS / "screen_19")]
from held_out import held_out  # noqa: E402
from population_census import in_lineage, in_run_ranks, snapshot_generations  # noqa: E402
from team_series import team_classes  # noqa: E402

from taskalloc_ros.core.config import load_config  # noqa: E402
from taskalloc_ros.evolution.run import read_population  # noqa: E402

FIELDS = ["generation", "members", "groups", "best_rank", "best_F_bar", "best_M_bar",
          "elite_holds", "members_reading", "members_tested", "best_held_out_M_bar"]


def lineage_row(run: Path, generation: int, reader: np.ndarray, cfg, per_type: int,
                behaviour: bool) -> dict:
    population = read_population(run, generation)
    near = in_lineage(population["groups"], reader)   # (G, R)
    holding = np.flatnonzero(near.any(axis=1))
    ranks = in_run_ranks(population["F_bar"])
    row = {"generation": generation, "members": int(near.sum()), "groups": len(holding),
           "best_rank": "", "best_F_bar": "", "best_M_bar": "", "elite_holds": "",
           "members_reading": "", "members_tested": "", "best_held_out_M_bar": ""}
    if not len(holding):
        return row
    best = holding[np.argmin(ranks[holding])]
    row.update(best_rank=int(ranks[best]), best_F_bar=round(float(population["F_bar"][best]), 4),
               best_M_bar=round(float(population["M_bar"][best]), 4),
               elite_holds=int(ranks[best] == 1))
    if behaviour:
        evaluation = held_out(population["groups"][holding], cfg, per_type)
        reading = sum(team_classes(evaluation, i)[r] == "readers"
                      for i, g in enumerate(holding) for r in np.flatnonzero(near[g]))
        row.update(members_reading=int(reading), members_tested=int(near.sum()),
                   best_held_out_M_bar=round(float(np.max(evaluation.M_bar)), 4))
    return row


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("run", type=Path)
    parser.add_argument("group", type=Path)
    parser.add_argument("robot", type=int)
    parser.add_argument("--first", type=int, default=0)
    parser.add_argument("--last", type=int, default=10**9)
    parser.add_argument("--every-behaviour", type=int, default=5)
    parser.add_argument("--per-type", type=int, default=20)
    args = parser.parse_args()
    cfg = load_config(args.run / "config.yaml")
    reader = np.load(args.group)[args.robot]
    out = csv.DictWriter(sys.stdout, FIELDS)
    out.writeheader()
    for generation in snapshot_generations(args.run):
        if args.first <= generation <= args.last:
            out.writerow(lineage_row(args.run, generation, reader, cfg, args.per_type,
                                     generation % args.every_behaviour == 0))
            sys.stdout.flush()


if __name__ == "__main__":
    main()
