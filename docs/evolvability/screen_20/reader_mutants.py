"""Does a child of a floor reader still read? Each robot's children in its own team.

    python docs/evolvability/screen_20/reader_mutants.py GROUP.npy --config RUN/config.yaml ... \
        [--children 100] [--population RUN:GENERATION] [--per-type 20] > mutants.csv

For every robot of GROUP.npy (a team, (R, 103)), `--children` new genotypes are made from it
with the run's own operators and rates (`evolution.mutation_probability`, `mutation_sigma`,
`mutation_unit`, `crossover_probability`): by mutation alone, and, with `--population`, as Section 6.2 makes
them, one-point crossover (with the configured probability) with a random member of a random
group of that kept population, then mutation. Each child takes its parent's place in the team,
and the team is tested on the held-out trials (as screen_16's classes are: reader, wrong-way
reader, chance forager, patroller, from the robot's foraging shares in Env A and Env B). One
row per (robot, way of making children): the parent's class and its team's M_bar, the share of
children in each class, the share that keep the parent's class, the children's teams' mean
and best M_bar, and the floor gap (foraging share in Env A minus that in Env B) of the parent
and the children's mean, and their ratio (how much of the parent's gap the children keep, on
average). Seeded by the robot's index, so a row is reproducible.
"""
import argparse
import csv
import sys
from pathlib import Path

import numpy as np

DOCS = Path(__file__).resolve().parents[1]
sys.path[:0] = [str(DOCS / "screen_19"), str(DOCS / "screen_17"), str(DOCS / "screen_16")]
from held_out import held_out  # noqa: E402
from reader_value import population_at  # noqa: E402
from team_series import CLASSES, robot_class  # noqa: E402

from taskalloc_ros.core.config import load_config  # noqa: E402
from taskalloc_ros.evolution.algorithms import Variation  # noqa: E402
from taskalloc_ros.postevaluation.evolvability import behaviour  # noqa: E402

FIELDS = ["robot", "children_by", "parent_class", "parent_team_M_bar", "children",
          *[f"share_{c}" for c in CLASSES], "keep_class", "children_team_M_bar_mean",
          "children_team_M_bar_best", "parent_gap", "children_gap_mean", "children_gap_kept"]


def children(parent: np.ndarray, n: int, evolution, rng, partners: np.ndarray | None):
    """n children of parent: mutation alone (partners None), or crossover with a random
    partner genotype with the configured probability, then mutation (Section 6.2)."""
    variation = Variation.from_config(evolution)
    if partners is None:
        return np.stack([variation.mutant(parent, rng) for _ in range(n)])
    return np.stack([variation.child(parent, lambda: partners[rng.integers(len(partners))], rng)
                     for _ in range(n)])


def class_of_robot(groups: np.ndarray, robot: int, cfg, per_type: int):
    """Each group's held-out M_bar, the class of its robot `robot` and that robot's floor gap
    (its foraging share in Env A minus that in Env B)."""
    ev = held_out(groups, cfg, per_type)
    shares = [(b["robot_forages_A"][robot], b["robot_forages_B"][robot])
              for b in (behaviour(ev, g) for g in range(len(groups)))]
    return (ev.M_bar, [robot_class(a, b) for a, b in shares],
            np.array([a - b for a, b in shares]))


def robot_rows(team: np.ndarray, robot: int, cfg, per_type: int, n: int,
               partners: np.ndarray | None):
    parent_M, parent_class, parent_gap = class_of_robot(team[None], robot, cfg, per_type)
    kids = children(team[robot], n, cfg["evolution"], np.random.default_rng(robot), partners)
    groups = np.repeat(team[None], n, axis=0)
    groups[:, robot] = kids
    M, classes, gaps = class_of_robot(groups, robot, cfg, per_type)
    return {"robot": robot, "parent_class": parent_class[0],
            "parent_team_M_bar": round(float(parent_M[0]), 4), "children": n,
            **{f"share_{c}": round(classes.count(c) / n, 3) for c in CLASSES},
            "keep_class": round(classes.count(parent_class[0]) / n, 3),
            "children_team_M_bar_mean": round(float(M.mean()), 4),
            "children_team_M_bar_best": round(float(M.max()), 4),
            "parent_gap": round(float(parent_gap[0]), 3),
            "children_gap_mean": round(float(gaps.mean()), 3),
            "children_gap_kept": round(float(gaps.mean() / parent_gap[0]), 3)
            if parent_gap[0] else ""}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("group", type=Path)
    parser.add_argument("--config", type=Path, action="append", required=True,
                        help="the team's run config (repeat to overlay files, as taskalloc does)")
    parser.add_argument("--children", type=int, default=100)
    parser.add_argument("--population", help="RUN:GENERATION, the crossover partners' population")
    parser.add_argument("--per-type", type=int, default=20)
    args = parser.parse_args()
    cfg = load_config(*args.config)
    team = np.load(args.group)
    ways = [("mutation", None)]
    if args.population:
        run, generation, population = population_at(args.population)
        members = population["groups"]
        ways.append((f"crossover with {run.name} {generation}, mutation",
                     members.reshape(-1, members.shape[-1])))
    out = csv.DictWriter(sys.stdout, FIELDS)
    out.writeheader()
    for robot in range(len(team)):
        for by, partners in ways:
            out.writerow({"children_by": by,
                          **robot_rows(team, robot, cfg, args.per_type, args.children, partners)})
            sys.stdout.flush()


if __name__ == "__main__":
    main()
