"""Does evo-aclonal-single keep the floor readers of an evolved evo-aclonal-multi population?

    python docs/evolvability/screen_16/seeded_population.py MULTI_RUN --variant NAME \
        [--seed 1] [--generations 300] [--every 20] > seeded.csv
    python docs/evolvability/screen_16/seeded_population.py --population RUN:GENERATION \
        [--insert TEAM.npy:K] ...

Generation 0 of evo-aclonal-single, under the config that variant of config/evolvability.yaml
gives its single run of `--seed`, is the final population of a finished evo-aclonal-multi run
(its checkpoint): the 60 surviving parents, then the first 40 of the offspring they bred. From
there single's own algorithm (selection, team formation, elites, fitness of that variant) runs
on the evolution stream of `--seed`. Every `--every` generations (and at the last) the
generation's in-run best group (by the variant's fitness) is evaluated on the held-out stream
(20 ABA + 20 BAB t-sequences) and its robots are classed as in team_series.py; the last
column is the share of the population's genotypes nearest (mean |gene difference|) to a seeded
multi parent that reads the floor (f_A - f_B >= 0.3 on the same held-out trials, in its own
group): the readers' lineage. With `--population RUN:GENERATION` generation 0 is instead a kept
population of an evo-aclonal-single run (`evolution.population_every`), all its groups, and
the lineage is that of its readers (twenty-first screen). `--insert TEAM.npy:K` puts K copies
of a team (R, 103) in place of the seeded population's last K groups: how many readers a
population needs before a reading keeps them.
"""

import argparse
import csv
import sys
from pathlib import Path

import numpy as np

import taskalloc_ros  # noqa: F401  (registers the engines)
from taskalloc_ros.core.evaluate import evaluate_groups
from taskalloc_ros.core.randomness import STREAM_EVOLUTION
from taskalloc_ros.evolution.algorithms import make_algorithm
from taskalloc_ros.postevaluation.evolvability import ExperimentRun, load_experiment, run_config
from team_series import CLASSES, held_out_classes, team_row

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "screen_19"))
from reader_value import population_at  # noqa: E402

EXPERIMENT = Path(__file__).resolve().parents[3] / "config" / "evolvability.yaml"


def multi_population(run: Path, groups: int) -> np.ndarray:
    """The final parents of a multi run, then its pending offspring, `groups` groups in all."""
    with np.load(run / "checkpoint.npz") as state:
        population = np.concatenate([state["state__parents"], state["state__offspring"]])
    if population.shape[0] < groups:
        sys.exit(f"{run}: its checkpoint holds {population.shape[0]} groups, fewer than {groups}")
    return population[:groups]


def kept_population(spec: str, groups: int) -> np.ndarray:
    """The groups of a kept population, RUN:GENERATION, `groups` of them."""
    population = population_at(spec)[2]["groups"]
    if population.shape[0] != groups:
        sys.exit(f"--population {spec}: {population.shape[0]} groups, evo-aclonal-single has {groups}")
    return population


def insert_copies(groups: np.ndarray, spec: str) -> None:
    """Put K copies of TEAM.npy (TEAM.npy:K) in place of the last K of groups."""
    path, k = spec.rsplit(":", 1)
    team, k = np.load(path), int(k)
    if team.shape != groups.shape[1:] or not 0 < k <= len(groups):
        sys.exit(f"--insert {spec}: a team of shape {groups.shape[1:]} and 1..{len(groups)} copies")
    groups[len(groups) - k:] = team


def seeded_genotypes(parents: np.ndarray, cfg) -> tuple[np.ndarray, np.ndarray]:
    """The multi parents' genotypes (N, 103) and whether each robot reads the floor the right
    way (on the held-out trials, in its own group)."""
    genotypes, reads = [], []
    for group in parents:
        _, _, classes = held_out_classes(group, cfg, per_type=20)
        genotypes += list(group)
        reads += [name == "readers" for name in classes]
    return np.array(genotypes), np.array(reads)


def reader_lineage(groups: np.ndarray, seeded: np.ndarray, reads: np.ndarray) -> float:
    """The share of the population's genotypes whose nearest seeded genotype (mean |gene
    difference|) is a reader's: the readers' lineage, as long as crossover has not blended it."""
    genotypes = groups.reshape(-1, groups.shape[-1])
    distance = np.abs(genotypes[:, None, :] - seeded[None]).mean(axis=-1)
    return float(reads[distance.argmin(axis=1)].mean())


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("multi_run", type=Path, nargs="?")
    parser.add_argument("--population", help="RUN:GENERATION, a kept single population instead")
    parser.add_argument("--insert", help="TEAM.npy:K, K copies of a team in the last K groups")
    parser.add_argument("--variant", required=True)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--generations", type=int, default=300)
    parser.add_argument("--every", type=int, default=20)
    args = parser.parse_args()
    experiment = load_experiment(EXPERIMENT)
    spec = next((v for v in experiment.variants if v.name == args.variant), None)
    if spec is None:
        sys.exit(f"--variant {args.variant}: not a variant of {EXPERIMENT}")
    cfg = run_config(experiment, ExperimentRun(spec, "single", args.seed, Path("runs")), 1)
    algorithm = make_algorithm(cfg)
    n = classified = algorithm.groups.shape[0]
    if args.population:
        algorithm.groups[:] = kept_population(args.population, n)
    elif args.multi_run:
        algorithm.groups[:] = multi_population(args.multi_run, n)
        classified = 60     # the parents; the offspring after them are theirs
    else:
        sys.exit("give MULTI_RUN or --population RUN:GENERATION")
    if args.insert:
        insert_copies(algorithm.groups, args.insert)
        classified = n
    seeded, reads = seeded_genotypes(algorithm.groups[:classified], cfg)
    out = csv.DictWriter(sys.stdout, ["variant", "seed", "generation", "in_run_M_bar", "M_bar",
                                      "correct_A", "correct_B", "foragers_A", "foragers_B",
                                      *CLASSES, "reader_lineage_share"])
    out.writeheader()
    for generation in range(args.generations):
        groups = algorithm.ask()
        ev = evaluate_groups(groups, cfg, run_seed=args.seed, generation=generation,
                             stream=STREAM_EVOLUTION, engine="batch")
        told = algorithm.tell(ev.M_bar, ev.L_bar)
        if generation % args.every and generation != args.generations - 1:
            continue
        row = team_row(groups[told.best], cfg, per_type=20)
        out.writerow({"variant": args.variant, "seed": args.seed, "generation": generation,
                      "in_run_M_bar": round(float(ev.M_bar[told.best]), 3), **row,
                      "reader_lineage_share": round(reader_lineage(groups, seeded, reads), 3)})
        sys.stdout.flush()


if __name__ == "__main__":
    main()
