"""What the best group of a run is made of, generation after generation.

    python docs/evolvability/screen_16/team_series.py [--every 100] [--per-type 20] RUN [RUN ...] > teams.csv

For every `--every`-th generation of each run folder (and its last), the generation's in-run
best group is evaluated on the held-out stream (per-type ABA + per-type BAB t-sequences, the
post-evaluation's own trials) and each robot is put in one class by its share of trials in
which it forages in Env A (f_A) and in Env B (f_B):

- reader: forages more on the dark nest floor, f_A - f_B >= 0.3 (the right way);
- wrong-way reader: f_B - f_A >= 0.3;
- chance forager: forages in at least 15 % of the trials of some environment, and reads
  neither way;
- patroller (or stay-home robot): forages in fewer than 15 % of both environments' trials.

One row per (run, generation): the held-out M_bar, the share of trials correctly allocated in
A and in B, the mean foragers per trial in each, and how many robots fall in each class.
"""

import argparse
import csv
import sys
from pathlib import Path

import numpy as np

import taskalloc_ros  # noqa: F401  (registers the engines)
from taskalloc_ros.core.config import load_config
from taskalloc_ros.core.evaluate import evaluate_groups
from taskalloc_ros.core.randomness import STREAM_POSTEVALUATION
from taskalloc_ros.evolution.run import load_results
from taskalloc_ros.postevaluation.evolvability import behaviour, postevaluation_sequences

READS = 0.3       # f_A - f_B at which a robot reads the floor
FORAGES = 0.15    # share of trials above which a robot forages at all

CLASSES = ("readers", "wrong_way", "chance", "patrollers")


def robot_class(forages_a: float, forages_b: float) -> str:
    """The class of one robot from its foraging shares in Env A and Env B."""
    if forages_a - forages_b >= READS:
        return "readers"
    if forages_b - forages_a >= READS:
        return "wrong_way"
    if max(forages_a, forages_b) >= FORAGES:
        return "chance"
    return "patrollers"


def held_out_classes(group: np.ndarray, cfg, per_type: int) -> tuple[object, dict, list[str]]:
    """One group (R, 103) on the held-out stream: the evaluation, its behaviour() and each
    robot's class."""
    ev = evaluate_groups(group[None], cfg, run_seed=int(cfg["evolution"]["seed"]), generation=0,
                         stream=STREAM_POSTEVALUATION,
                         sequences=postevaluation_sequences(per_type), engine="batch")
    return ev, behaviour(ev), team_classes(ev)


def team_classes(evaluation, group: int = 0) -> list[str]:
    """Each robot's class from its foraging shares in A and B in one evaluated group."""
    b = behaviour(evaluation, group)
    return [robot_class(a, bb) for a, bb in zip(b["robot_forages_A"], b["robot_forages_B"])]


def team_row(group: np.ndarray, cfg, per_type: int) -> dict:
    """Held-out scores and the class counts of one group (R, 103)."""
    ev, b, classes = held_out_classes(group, cfg, per_type)
    return {"M_bar": round(float(ev.M_bar[0]), 4),
            "correct_A": round(b["correct_A"], 3), "correct_B": round(b["correct_B"], 3),
            "foragers_A": round(b["foragers_A"], 2), "foragers_B": round(b["foragers_B"], 2),
            **{name: classes.count(name) for name in CLASSES}}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("runs", nargs="+", type=Path)
    parser.add_argument("--every", type=int, default=100)
    parser.add_argument("--per-type", type=int, default=20)
    args = parser.parse_args()
    out = csv.DictWriter(sys.stdout, ["run", "generation", "M_bar", "correct_A", "correct_B",
                                      "foragers_A", "foragers_B", *CLASSES])
    out.writeheader()
    for run in args.runs:
        cfg = load_config(run / "config.yaml")
        best = load_results(run)["best_groups"]
        generations = sorted({*range(0, len(best), args.every), len(best) - 1})
        for generation in generations:
            out.writerow({"run": run.as_posix(), "generation": generation,
                          **team_row(best[generation], cfg, args.per_type)})
            sys.stdout.flush()


if __name__ == "__main__":
    main()
