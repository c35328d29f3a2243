"""What a floor reader is worth in the teams evo-aclonal-single would draw it into.

    python docs/evolvability/screen_17/recompositions.py MULTI_RUN [MULTI_RUN ...] \
        [--teams 300] [--mixed 50] [--per-type 20] [--seed 1] \
        [--readers recompositions_readers.csv] > recompositions.csv 2> summary.txt

For each finished evo-aclonal-multi run, its 60 final parents (the checkpoint's NSGA-II
survivors) are evaluated as they are, on the held-out stream (the post-evaluation's own
trials: `--per-type` ABA + `--per-type` BAB t-sequences, the same for every group), and each of
their 300 robots is classed as in screen_16/team_series.py by what it does *in its own group*.
Then `--teams` new groups are drawn at random from those 300 genotypes (five distinct ones,
uniformly: the teams Section 6.2's recomposition forms from a population with no selection
among its groups) and evaluated on the same trials. With `--mixed N`, N more groups for each
number k = 0..R of own readers in them (k distinct readers and R - k distinct other robots,
uniformly; kind `mixed`): a reader's worth and behaviour as readers become common.

One row per evaluated group: the run, whether the group is one of the run's own (`own`) or a
random one (`random`), its held-out M_bar, the share of trials correctly allocated in each
environment, the mean foragers per trial in each, the collisions and frozen robots per
trial, how many of its robots read the floor in their own group (`own_readers`), and how
many read it in this group (`readers_here`). A summary table goes to stderr: per run, the
groups' M_bar by their number of own readers, and the share of the reader slots in random
groups in which the reader still reads. With `--readers FILE`, one row per slot of an own
reader (in its own group and in each random group it was drawn into): its shares of trials
foraging and patrolling in each environment there.
"""

import argparse
import csv
import sys
from pathlib import Path

import numpy as np

from held_out import held_out, scores

from taskalloc_ros.core.config import load_config
from taskalloc_ros.postevaluation.evolvability import behaviour

READS = 0.3   # f_A - f_B at which a robot reads the floor (screen_16/team_series.py)
FIELDS = ["run", "kind", "team", "M_bar", "correct_A", "correct_B", "foragers_A",
          "foragers_B", "collisions", "frozen", "own_readers", "readers_here"]
READER_FIELDS = ["run", "kind", "team", "genotype", "forages_A", "forages_B", "patrols_A",
                 "patrols_B"]


def final_parents(run: Path) -> np.ndarray:
    """The final NSGA-II parents of a multi run (groups, R, genes), from its checkpoint."""
    with np.load(run / "checkpoint.npz") as state:
        return np.array(state["state__parents"])


def reads_in(evaluation, group: int) -> np.ndarray:
    """Whether each robot of one evaluated group reads the floor the right way, in it."""
    b = behaviour(evaluation, group)
    return np.array(b["robot_forages_A"]) - np.array(b["robot_forages_B"]) >= READS


def group_row(run: str, kind: str, team: int, evaluation, group: int, own_readers: int) -> dict:
    """One evaluated group's row: its scores, behaviour and readers."""
    return {"run": run, "kind": kind, "team": team, **scores(evaluation, group),
            "frozen": round(behaviour(evaluation, group)["frozen_per_trial"], 2),
            "own_readers": own_readers, "readers_here": int(reads_in(evaluation, group).sum())}


def reader_rows(run: str, kind: str, team: int, evaluation, group: int, members,
                reads: np.ndarray) -> list[dict]:
    """The task shares of every own reader among one evaluated group's members."""
    b = behaviour(evaluation, group)
    return [{"run": run, "kind": kind, "team": team, "genotype": int(genotype),
             **{f"{task}_{env}": round(b[f"robot_{task}_{env}"][slot], 3)
                for task in ("forages", "patrols") for env in ("A", "B")}}
            for slot, genotype in enumerate(members) if reads[genotype]]


def random_teams(population: int, robots: int, teams: int, rng) -> np.ndarray:
    """`teams` sets of `robots` distinct genotype indices, uniformly."""
    return np.array([rng.choice(population, size=robots, replace=False) for _ in range(teams)])


def mixed_teams(reads: np.ndarray, robots: int, per_count: int, rng) -> np.ndarray:
    """`per_count` teams for each number k of readers (k of the readers, robots - k others)."""
    readers, others = np.flatnonzero(reads), np.flatnonzero(~reads)
    teams = [np.concatenate([rng.choice(readers, size=k, replace=False),
                             rng.choice(others, size=robots - k, replace=False)])
             for k in range(robots + 1) if k <= len(readers) and robots - k <= len(others)
             for _ in range(per_count)]
    return np.array(teams, dtype=np.int64).reshape(-1, robots)


def summary(rows: list[dict], kept: list, run: str) -> str:
    """The stderr table of one run: M_bar by own readers, and how often readers still read."""
    lines = [f"{run}: a reader (in its own group) still reads in {100 * np.mean(kept):.0f} % "
             "of its slots in random groups" if kept else
             f"{run}: no robot reads the floor in its own group"]
    for kind in ("own", "random", "mixed"):
        chosen = [r for r in rows if r["kind"] == kind]
        for n in sorted({r["own_readers"] for r in chosen}):
            scores = [r["M_bar"] for r in chosen if r["own_readers"] == n]
            lines.append(f"  {kind:6s} groups with {n} own readers: {len(scores):3d} groups, "
                         f"M_bar median {np.median(scores):.2f}, mean {np.mean(scores):.2f}")
    return "\n".join(lines)


def one_run(run: Path, args) -> tuple[list[dict], list[dict], list]:
    """A run's group rows, reader rows, and whether each reader still reads in random groups."""
    cfg = load_config(run / "config.yaml")
    parents = final_parents(run)
    robots = parents.shape[1]
    name = run.as_posix()
    own = held_out(parents, cfg, args.per_type)
    reads = np.concatenate([reads_in(own, g) for g in range(len(parents))])
    own_members = np.arange(reads.size).reshape(len(parents), robots)
    rows = [group_row(name, "own", g, own, g, int(reads[team].sum()))
            for g, team in enumerate(own_members)]
    readers = [row for g, team in enumerate(own_members)
               for row in reader_rows(name, "own", g, own, g, team, reads)]
    genotypes = parents.reshape(-1, parents.shape[-1])
    rng = np.random.default_rng(args.seed)
    kept = []
    for kind, members in (("random", random_teams(len(genotypes), robots, args.teams, rng)),
                          ("mixed", mixed_teams(reads, robots, args.mixed, rng))):
        if not len(members):
            continue
        drawn = held_out(genotypes[members], cfg, args.per_type)
        for t, team in enumerate(members):
            rows.append(group_row(name, kind, t, drawn, t, int(reads[team].sum())))
            readers += reader_rows(name, kind, t, drawn, t, team, reads)
            if kind == "random":
                kept += list(reads_in(drawn, t)[reads[team]])
    return rows, readers, kept


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("runs", nargs="+", type=Path)
    parser.add_argument("--teams", type=int, default=300)
    parser.add_argument("--per-type", type=int, default=20)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--readers", type=Path)
    parser.add_argument("--mixed", type=int, default=0)
    args = parser.parse_args()
    out = csv.DictWriter(sys.stdout, FIELDS)
    out.writeheader()
    readers = []
    for run in args.runs:
        rows, run_readers, kept = one_run(run, args)
        out.writerows(rows)
        sys.stdout.flush()
        readers += run_readers
        print(summary(rows, kept, run.as_posix()), file=sys.stderr, flush=True)
    if args.readers:
        with open(args.readers, "w", newline="") as handle:
            table = csv.DictWriter(handle, READER_FIELDS)
            table.writeheader()
            table.writerows(readers)


if __name__ == "__main__":
    main()
