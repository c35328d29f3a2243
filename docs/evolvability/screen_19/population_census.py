"""Floor readers in the whole population of a run, snapshot by snapshot.

    python docs/evolvability/screen_19/population_census.py [--every 50] [--first 0] \
        [--per-type 20] [--lineages lineages.csv] RUN ... > population_census.csv

Each RUN was evolved with `evolution.population_every` (its `populations/` folder holds the whole
evaluated population of every k-th generation, with the scores evolution gave it). For every
`--every`-th snapshot from generation `--first` on (and the last), each of its groups is
evaluated on the held-out stream (draw 0, per-type ABA + per-type BAB t-sequences) and each
robot put in a class by its foraging shares in Env A and Env B (screen_16/team_series.py:
reader, wrong-way reader, chance forager, patroller). In a census of 500 robots a chance
forager passes for a reader by luck now and then, so every robot found reading the floor
(either way) is tested again, in its own team, on a second held-out draw (1000): it counts as a
reader (or a wrong-way reader) when it reads so on both. Any condition: an evo-aclonal-multi
snapshot holds the generation's survivors P(g) (60 groups, the parents of its offspring).

One row per (run, generation): the robots of each class on draw 0, the confirmed readers and
wrong-way readers, the groups that hold a reader and the best in-run rank (by F_bar, 1 = the
generation's best) among them, the held-out M_bar of the population (mean), of its best group
and of the best group with a reader.

With `--lineages FILE`, one row per confirmed reader: how many genotypes of its generation's
population lie within 0.2 of it in every gene (its lineage), and the first and last snapshot (of
all the run kept, every k generations) that holds a member of that lineage, so how long the
lineage lived in the population, not only in the archive's best 5 groups.
"""
import argparse
import csv
import functools
import sys
from pathlib import Path

import numpy as np

DOCS = Path(__file__).resolve().parents[1]
sys.path[:0] = [str(DOCS / "screen_17"), str(DOCS / "screen_16")]
from held_out import held_out  # noqa: E402
from team_series import CLASSES, team_classes  # noqa: E402

from taskalloc_ros.core.config import load_config  # noqa: E402
from taskalloc_ros.evolution.run import read_population  # noqa: E402
from taskalloc_ros.storage import csv_bytes, write_atomic  # noqa: E402

RETEST_DRAW = 1000   # the post-evaluation stream's draw for the confirmation
LINEAGE = 0.2        # a lineage: every gene within this of the reader's
READING = ("readers", "wrong_way")

FIELDS = ["run", "generation", "groups", *CLASSES, "confirmed_readers", "confirmed_wrong_way",
          "groups_with_reader", "best_rank_with_reader", "mean_M_bar", "best_M_bar", "best_M_bar_with_reader"]
LINEAGE_FIELDS = ["run", "generation", "group", "robot", "in_run_rank", "held_out_M_bar",
                  "lineage_now", "lineage_first", "lineage_last"]


def snapshot_generations(run: Path) -> list[int]:
    """Every generation whose population the run kept."""
    return sorted(int(p.stem.split("_")[1]) for p in (run / "populations").glob("generation_*.npz"))


def confirmed(groups: np.ndarray, first: list[list[str]], cfg, per_type: int
              ) -> dict[str, set[tuple[int, int]]]:
    """{class: (group, robot) of every robot of that class on draw 0 and again on RETEST_DRAW},
    for the two classes that read the floor (readers and wrong-way readers)."""
    found: dict[str, set[tuple[int, int]]] = {name: set() for name in READING}
    holding = [g for g, classes in enumerate(first) if set(READING) & set(classes)]
    if not holding:
        return found
    again = held_out(groups[holding], cfg, per_type, generation=RETEST_DRAW)
    for i, g in enumerate(holding):
        second = team_classes(again, i)
        for r, name in enumerate(first[g]):
            if name in READING and second[r] == name:
                found[name].add((g, r))
    return found


def in_run_ranks(F_bar: np.ndarray) -> np.ndarray:
    """Each group's place by its in-run F_bar (1 = best; ties: the first)."""
    order = np.lexsort((np.arange(len(F_bar)), -F_bar))
    ranks = np.empty(len(F_bar), dtype=int)
    ranks[order] = np.arange(1, len(F_bar) + 1)
    return ranks


def in_lineage(groups: np.ndarray, genotype: np.ndarray) -> np.ndarray:
    """(G, R) True where a robot's genotype lies within LINEAGE of `genotype` in every gene."""
    return np.abs(groups - genotype).max(axis=-1) <= LINEAGE


@functools.lru_cache(maxsize=None)
def kept_groups(run: Path, generation: int) -> np.ndarray:
    return read_population(run, generation)["groups"]


def lineage_span(run: Path, genotype: np.ndarray, generations: list[int]) -> tuple[int, int]:
    """The first and last kept generation that holds a genotype within LINEAGE of `genotype`."""
    holding = [g for g in generations
               if in_lineage(kept_groups(run, g), genotype).any()]
    return holding[0], holding[-1]


def census(run: Path, generation: int, cfg, per_type: int, all_generations: list[int]
           ) -> tuple[dict, list[dict]]:
    population = read_population(run, generation)
    groups = population["groups"]
    evaluation = held_out(groups, cfg, per_type)
    classes = [team_classes(evaluation, g) for g in range(len(groups))]
    found = confirmed(groups, classes, cfg, per_type)
    readers = found["readers"]
    ranks = in_run_ranks(population["F_bar"])
    holding = sorted({g for g, _ in readers})
    m_bar = evaluation.M_bar
    row = {"run": run.as_posix(), "generation": generation, "groups": len(groups),
           **{name: sum(c.count(name) for c in classes) for name in CLASSES},
           "confirmed_readers": len(readers), "confirmed_wrong_way": len(found["wrong_way"]),
           "groups_with_reader": len(holding),
           "best_rank_with_reader": min((int(ranks[g]) for g in holding), default=""),
           "mean_M_bar": round(float(np.mean(m_bar)), 4),
           "best_M_bar": round(float(np.max(m_bar)), 4),
           "best_M_bar_with_reader": round(max(float(m_bar[g]) for g in holding), 4)
           if holding else ""}
    lineages = []
    for g, r in sorted(readers):
        genotype = groups[g, r]
        now = int(in_lineage(groups, genotype).sum())
        first, last = lineage_span(run, genotype, all_generations)
        lineages.append({"run": run.as_posix(), "generation": generation, "group": g,
                         "robot": r, "in_run_rank": int(ranks[g]),
                         "held_out_M_bar": round(float(m_bar[g]), 4), "lineage_now": now,
                         "lineage_first": first, "lineage_last": last})
    return row, lineages


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("runs", nargs="+", type=Path)
    parser.add_argument("--every", type=int, default=50)
    parser.add_argument("--first", type=int, default=0)
    parser.add_argument("--per-type", type=int, default=20)
    parser.add_argument("--lineages", type=Path)
    args = parser.parse_args()
    out = csv.DictWriter(sys.stdout, FIELDS)
    out.writeheader()
    lineage_rows = []
    for run in args.runs:
        cfg = load_config(run / "config.yaml")
        kept = snapshot_generations(run)
        if not kept:
            raise SystemExit(f"{run}: no populations/ (evolve with evolution.population_every)")
        for generation in kept:
            if generation >= args.first and (generation % args.every == 0
                                             or generation == kept[-1]):
                row, lineages = census(run, generation, cfg, args.per_type, kept)
                out.writerow(row)
                sys.stdout.flush()
                lineage_rows += lineages
    if args.lineages:
        write_atomic(args.lineages, csv_bytes(LINEAGE_FIELDS,
                                              [[r[f] for f in LINEAGE_FIELDS] for r in lineage_rows]))


if __name__ == "__main__":
    main()
