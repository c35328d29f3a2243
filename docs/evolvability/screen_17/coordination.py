"""Do a group's robots decide together who goes, or each by its own chance?

    python docs/evolvability/screen_17/coordination.py RUN [RUN ...] [--parents] \
        [--group VARIANT GROUP.npy ...] [--per-type 20] > coordination.csv

For each run folder, its best group (the post-evaluation's, `postevaluation/best_group.npy`,
the group of Table 1, where the run has been post-evaluated; else its final in-run best group)
or, with `--parents`, every final NSGA-II parent group of a multi run's checkpoint; and each
`--group VARIANT GROUP.npy`, a saved group (R, genes) under that variant of
config/evolvability.yaml (its evo-aclonal-single run of seed 1). Each is evaluated on the
held-out stream (`--per-type` ABA + `--per-type` BAB t-sequences). Per environment, the
share of trials correctly allocated (trial.allocation_rule of the config) is set beside the
share that robots deciding independently would give: each robot does F, P or neither with
its own frequencies in that environment's trials, and the 3^R combinations are weighed by
the products of those frequencies. Observed above independent means the robots' choices are
coupled the right way (one goes because another stays); equal means each robot decides
alone, by chance.
"""

import argparse
import csv
import itertools
import sys
from pathlib import Path

import numpy as np

from held_out import best_group, held_out

from taskalloc_ros.core.config import load_config
from taskalloc_ros.core.fitness import allocation_correct
from taskalloc_ros.core.params import (ENV_A, ENV_B, TASK_F, TASK_NONE, TASK_P,
                                       allocation_rule_code)
from taskalloc_ros.postevaluation.evolvability import ExperimentRun, load_experiment, run_config

EXPERIMENT = Path(__file__).resolve().parents[3] / "config" / "evolvability.yaml"

TASKS = (TASK_F, TASK_P, TASK_NONE)
FIELDS = ["run", "group", "M_bar", "observed_A", "independent_A", "observed_B",
          "independent_B"]


def independent_correct(tasks: np.ndarray, environment: int, rule: int) -> float:
    """P(correct allocation) if each robot drew its task alone with its own frequencies."""
    robots = tasks.shape[1]
    shares = np.array([[np.mean(tasks[:, r] == task) for task in TASKS] for r in range(robots)])
    total = 0.0
    for choice in itertools.product(range(len(TASKS)), repeat=robots):
        weight = float(np.prod(shares[np.arange(robots), choice]))
        n_f, n_p = choice.count(0), choice.count(1)
        if weight and allocation_correct(n_f, n_p, robots, environment, rule):
            total += weight
    return total


def coordination_row(run: str, group: int, evaluation, g: int, rule: int) -> dict:
    """Observed and independent shares of correct allocations of one evaluated group."""
    u = evaluation.u[g].reshape(-1)
    tasks = evaluation.tasks[g].reshape(len(u), -1)
    row = {"run": run, "group": group, "M_bar": round(float(evaluation.M_bar[g]), 4)}
    for letter, code in (("A", ENV_A), ("B", ENV_B)):
        mask = evaluation.environments == code
        row[f"observed_{letter}"] = round(float(np.mean(u[mask] == 5.0)), 3)
        row[f"independent_{letter}"] = round(independent_correct(tasks[mask], code, rule), 3)
    return row


def groups_of(run: Path, parents: bool) -> np.ndarray:
    """The run's best group (1, R, genes), or its checkpoint's NSGA-II parents."""
    if parents:
        with np.load(run / "checkpoint.npz") as state:
            return np.array(state["state__parents"])
    return best_group(run)[None]


def variant_config(name: str):
    """The config of a variant's evo-aclonal-single run of seed 1."""
    experiment = load_experiment(EXPERIMENT)
    spec = next((v for v in experiment.variants if v.name == name), None)
    if spec is None:
        sys.exit(f"--group {name}: not a variant of {EXPERIMENT}")
    return run_config(experiment, ExperimentRun(spec, "single", 1, Path("runs")), 1)


def write_rows(out, name: str, groups: np.ndarray, cfg, per_type: int) -> None:
    """Evaluate the groups on the held-out trials and write one row each."""
    rule = allocation_rule_code(cfg["trial"]["allocation_rule"])
    evaluation = held_out(groups, cfg, per_type)
    for g in range(len(groups)):
        out.writerow(coordination_row(name, g, evaluation, g, rule))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("runs", nargs="*", type=Path)
    parser.add_argument("--parents", action="store_true")
    parser.add_argument("--group", nargs=2, action="append", default=[],
                        metavar=("VARIANT", "NPY"))
    parser.add_argument("--per-type", type=int, default=20)
    args = parser.parse_args()
    out = csv.DictWriter(sys.stdout, FIELDS)
    out.writeheader()
    for run in args.runs:
        write_rows(out, run.as_posix(), groups_of(run, args.parents),
                   load_config(run / "config.yaml"), args.per_type)
        sys.stdout.flush()
    for variant, path in args.group:
        write_rows(out, Path(path).as_posix(), np.load(path)[None], variant_config(variant),
                   args.per_type)
        sys.stdout.flush()


if __name__ == "__main__":
    main()
