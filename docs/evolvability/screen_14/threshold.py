"""Where each robot puts its sensor threshold, and what that leaves of the floor.

    python docs/evolvability/screen_14/threshold.py SOURCE [SOURCE ...] > thresholds.csv

SOURCE is RUN_DIR:GEN (that generation's in-run best group of a run folder) or
GROUP.npy:VARIANT/CONDITION/SEED (a committed best group, with the config that variant of
config/evolvability.yaml gives that run). One row per robot: the sensor gain g and bias
beta_I (eq. 1: one of each for all eleven sensor neurons), the sensor reading at which a sensor
neuron fires half way, -beta_I / g (its threshold; the floor's light grey, 0.5, sits there when
beta_I = -g / 2), the floor neuron's rate on white, light grey (Env B) and dark grey (Env A),
and the robot's share of held-out trials (E = 80) in which it forages in Env A and in Env B,
with the group's M_bar and collisions per trial on those trials.
"""

import csv
import sys
from functools import lru_cache
from pathlib import Path

import numpy as np

import taskalloc_ros  # noqa: F401  (registers the engines)
from taskalloc_ros.core.config import load_config
from taskalloc_ros.core.evaluate import evaluate_groups
from taskalloc_ros.core.randomness import STREAM_POSTEVALUATION
from taskalloc_ros.evolution.run import load_results
from taskalloc_ros.postevaluation.evolvability import (ExperimentRun, behaviour, floor_reading,
                                                       load_experiment, postevaluation_sequences,
                                                       run_config)

EXPERIMENT = Path(__file__).resolve().parents[3] / "config" / "evolvability.yaml"


@lru_cache(maxsize=1)
def experiment():
    """config/evolvability.yaml, parsed once for all sources."""
    return load_experiment(EXPERIMENT)


def held_out(groups, cfg, per_type: int = 40, draw: int = 0):
    """Evaluate groups (G, R, 103) on the held-out stream: per_type ABA + per_type BAB
    t-sequences of draw `draw` (0: the post-evaluation's own trials)."""
    return evaluate_groups(groups, cfg, run_seed=int(cfg["evolution"]["seed"]), generation=draw,
                           stream=STREAM_POSTEVALUATION,
                           sequences=postevaluation_sequences(per_type), engine="batch")


def group_and_config(source: str):
    """(label, group (R, 103), config) of one SOURCE."""
    where, _, which = source.rpartition(":")
    if where.endswith(".npy"):
        variant, condition, seed = which.split("/")
        spec = next(v for v in experiment().variants if v.name == variant)
        run = ExperimentRun(spec, condition, int(seed), Path("runs"))
        return Path(where).name, np.load(where), run_config(experiment(), run, 1)
    generation = int(which)
    best = load_results(where)["best_groups"]
    if best.shape[0] < generation:
        sys.exit(f"{where}: has {best.shape[0]} generations, fewer than {generation}")
    return f"{where}:{generation}", best[generation - 1], load_config(f"{where}/config.yaml")


def main() -> None:
    out = csv.writer(sys.stdout)
    out.writerow(["group", "M_bar", "collisions_per_trial", "robot", "gain", "beta_I",
                  "threshold", "floor_white", "floor_B", "floor_A", "forages_A", "forages_B"])
    for source in sys.argv[1:]:
        label, group, cfg = group_and_config(source)
        ev = held_out(group[None], cfg)
        b = behaviour(ev)
        for r, row in enumerate(floor_reading(group, cfg)):
            out.writerow([label, round(float(ev.M_bar[0]), 4), round(b["collisions_per_trial"], 2),
                          r, row["gain"], row["beta_I"], round(-row["beta_I"] / row["gain"], 3),
                          row["floor_rate_outside"], row["floor_rate_B"], row["floor_rate_A"],
                          round(b["robot_forages_A"][r], 2), round(b["robot_forages_B"][r], 2)])


if __name__ == "__main__":
    main()
