"""What a floor reader is worth to selection in the teams of a kept evo-aclonal-single population.

    python docs/evolvability/screen_19/reader_value.py RUN GENERATION READER.npy:ROBOT ... > value.csv

For a kept population of RUN (`evolution.population_every`), every robot of every group is
replaced in turn by a given genotype (READER.npy's robot ROBOT: a group file and the index of the
reader in it), and the 500 new groups are evaluated on the very trials evolution scored that
generation on (the evolution stream, the run's seed, the generation: common random numbers), so
their F_bar = M_bar + L_bar stands beside the population's own. The same is done with a control:
each robot replaced by a genotype drawn at random from another group of the same population
(what an ordinary newcomer is worth). Section 6.2 draws every parent from the 60 best groups, so
one row per replacement genotype says how often the new group would rank among the 60 best of
the population, its mean rank, its mean chance to be drawn as a parent in the group's place
(times the number of groups: 1 for an average group; `evolution.selection`'s weights), and the
mean change of F_bar and M_bar against the group it entered. The first row checks the method:
the population's own robots put back in place give its own scores (parent share 1).
"""
import argparse
import csv
import sys
from pathlib import Path

import numpy as np

import taskalloc_ros  # noqa: F401  (registers the engines)
from taskalloc_ros.core.config import load_config
from taskalloc_ros.core.evaluate import evaluate_groups
from taskalloc_ros.evolution import operators as op
from taskalloc_ros.evolution.run import read_population

FIELDS = ["run", "generation", "newcomer", "groups", "within_60_best", "mean_rank",
          "parent_share", "mean_delta_F_bar", "mean_delta_M_bar"]


def in_run_scores(groups: np.ndarray, cfg, generation: int) -> tuple[np.ndarray, np.ndarray]:
    """(M_bar, F_bar) of groups on the trials evolution met in `generation`."""
    ev = evaluate_groups(groups, cfg, run_seed=int(cfg["evolution"]["seed"]),
                         generation=generation, engine="batch")
    return ev.M_bar, ev.M_bar + ev.L_bar


def rank_among(F_new: np.ndarray, F_population: np.ndarray) -> np.ndarray:
    """Each new group's place (1 = best) were it in the population beside its other groups."""
    return 1 + (F_population[None, :] > F_new[:, None]).sum(axis=1)


def parent_shares(F_new: np.ndarray, F_population: np.ndarray, entered: np.ndarray,
                  evolution) -> np.ndarray:
    """Each new group's chance to be drawn as a parent (Section 6.2: from the 60 best, by
    `rule`) in the population where it takes the place of the group it entered, times the
    number of groups (an average group: 1)."""
    shares = np.zeros(len(F_new))
    for i, (F, g) in enumerate(zip(F_new, entered)):
        fitness = F_population.copy()
        fitness[g] = F
        best = op.truncate(fitness, int(evolution["truncation"]))
        weights = op.selection_weights(fitness[best], str(evolution["selection"]))
        shares[i] = len(fitness) * weights[best == g].sum()
    return shares


def group_robot(spec: str) -> tuple[str, np.ndarray, int]:
    """A GROUP.npy:ROBOT argument: its name ("STEM robot ROBOT"), the group (R, genes), the index."""
    path, robot = spec.rsplit(":", 1)
    return f"{Path(path).stem} robot {robot}", np.load(path), int(robot)


def population_at(spec: str) -> tuple[Path, int, dict]:
    """A RUN:GENERATION argument: the run folder, the generation and its kept population
    (`read_population`: groups and scores)."""
    run, generation = spec.rsplit(":", 1)
    return Path(run), int(generation), read_population(Path(run), int(generation))


def replaced(groups: np.ndarray, newcomers: np.ndarray) -> np.ndarray:
    """Every group with each robot r replaced by newcomers[g, r]: (G * R, R, genes)."""
    G, R, _ = groups.shape
    out = np.repeat(groups, R, axis=0)
    out[np.arange(G * R), np.tile(np.arange(R), G)] = newcomers.reshape(G * R, -1)
    return out


def value_row(run: Path, generation: int, name: str, population: dict, newcomers: np.ndarray,
              cfg) -> dict:
    groups = population["groups"]
    R = groups.shape[1]
    M_new, F_new = in_run_scores(replaced(groups, newcomers), cfg, generation)
    ranks = rank_among(F_new, population["F_bar"])
    shares = parent_shares(F_new, population["F_bar"], np.repeat(np.arange(len(groups)), R),
                           cfg["evolution"])
    return {"run": run.as_posix(), "generation": generation, "newcomer": name,
            "groups": len(F_new),
            "within_60_best": round(float(np.mean(ranks <= cfg["evolution"]["truncation"])), 3),
            "mean_rank": round(float(np.mean(ranks)), 1),
            "parent_share": round(float(np.mean(shares)), 3),
            "mean_delta_F_bar": round(float(np.mean(F_new - np.repeat(population["F_bar"], R))), 4),
            "mean_delta_M_bar": round(float(np.mean(M_new - np.repeat(population["M_bar"], R))), 4)}


def random_others(groups: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    """For each (group, robot), a genotype drawn from another group of the population."""
    G, R, _ = groups.shape
    other = (np.arange(G)[:, None] + rng.integers(1, G, size=(G, R))) % G
    return groups[other, rng.integers(0, R, size=(G, R))]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("run", type=Path)
    parser.add_argument("generation", type=int)
    parser.add_argument("readers", nargs="+", help="GROUP.npy:ROBOT")
    args = parser.parse_args()
    cfg = load_config(args.run / "config.yaml")
    population = read_population(args.run, args.generation)
    groups = population["groups"]
    M_own, F_own = in_run_scores(groups, cfg, args.generation)
    if not (np.allclose(M_own, population["M_bar"]) and np.allclose(F_own, population["F_bar"])):
        raise SystemExit(f"{args.run} generation {args.generation}: re-evaluated scores differ "
                         "from the kept ones")
    out = csv.DictWriter(sys.stdout, FIELDS)
    out.writeheader()
    G, R, _ = groups.shape
    same = value_row(args.run, args.generation, "itself", population, groups, cfg)
    out.writerow(same)
    control = random_others(groups, np.random.default_rng(args.generation))
    out.writerow(value_row(args.run, args.generation, "a random member of another group",
                           population, control, cfg))
    for spec in args.readers:
        name, group, robot = group_robot(spec)
        out.writerow(value_row(args.run, args.generation, name, population,
                               np.broadcast_to(group[robot], groups.shape), cfg))
        sys.stdout.flush()


if __name__ == "__main__":
    main()
