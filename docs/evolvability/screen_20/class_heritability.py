"""How often a robot's children keep its class, class by class, in a kept population.

    python docs/evolvability/screen_20/class_heritability.py RUN GENERATION [--per-class 8] \
        [--children 50] [--per-type 20] > heritability.csv

The population of RUN's GENERATION (`evolution.population_every`) is classed on the held-out
trials as `screen_19/population_census.py` does (readers and wrong-way readers confirmed on a
second draw). Up to `--per-class` robots of each class (all confirmed readers; wrong-way readers,
chance foragers and patrollers drawn at random, seeded by the generation) each get `--children`
children, by mutation alone and by Section 6.2's crossover with a random member of the same
population then mutation (`reader_mutants.py`), each tested in its parent's place in the team.
One row per (robot, way): `reader_mutants.py`'s columns with the run, generation and group.
"""
import argparse
import csv
import sys
from pathlib import Path

import numpy as np

DOCS = Path(__file__).resolve().parents[1]
sys.path[:0] = [str(DOCS / "screen_20"), str(DOCS / "screen_19"), str(DOCS / "screen_17"),
                str(DOCS / "screen_16")]
from population_census import confirmed  # noqa: E402
from reader_mutants import FIELDS as MUTANT_FIELDS  # noqa: E402
from reader_mutants import robot_rows  # noqa: E402
from held_out import held_out  # noqa: E402
from team_series import CLASSES, team_classes  # noqa: E402

from taskalloc_ros.core.config import load_config  # noqa: E402
from taskalloc_ros.evolution.run import read_population  # noqa: E402

FIELDS = ["run", "generation", "group", *MUTANT_FIELDS]


def sampled_robots(groups: np.ndarray, cfg, per_type: int, per_class: int,
                   rng: np.random.Generator) -> list[tuple[int, int]]:
    """(group, robot) of up to per_class robots of each class, reading confirmed."""
    evaluation = held_out(groups, cfg, per_type)
    classes = [team_classes(evaluation, g) for g in range(len(groups))]
    found = confirmed(groups, classes, cfg, per_type)
    chosen = []
    for name in CLASSES:
        pool = sorted(found[name]) if name in found else sorted(
            (g, r) for g, c in enumerate(classes) for r, k in enumerate(c) if k == name)
        take = rng.permutation(len(pool))[:per_class]
        chosen += [pool[i] for i in sorted(take)]
    return chosen


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("run", type=Path)
    parser.add_argument("generation", type=int)
    parser.add_argument("--per-class", type=int, default=8)
    parser.add_argument("--children", type=int, default=50)
    parser.add_argument("--per-type", type=int, default=20)
    args = parser.parse_args()
    cfg = load_config(args.run / "config.yaml")
    groups = read_population(args.run, args.generation)["groups"]
    members = groups.reshape(-1, groups.shape[-1])
    out = csv.DictWriter(sys.stdout, FIELDS)
    out.writeheader()
    for g, r in sampled_robots(groups, cfg, args.per_type, args.per_class,
                               np.random.default_rng(args.generation)):
        for by, partners in (("mutation", None), ("crossover + mutation", members)):
            out.writerow({"run": args.run.as_posix(), "generation": args.generation, "group": g,
                          "children_by": by,
                          **robot_rows(groups[g], r, cfg, args.per_type, args.children, partners)})
            sys.stdout.flush()


if __name__ == "__main__":
    main()
