"""Does a clone go alone? Foragers by group size, and by place in the queue towards the light.

    python docs/evolvability/screen_26/crowd_scan.py GENOTYPE.npy --config RUN/config.yaml \
        [--robots 1 2 3 4 5 7] [--per-type 40] > crowd_scan.csv
    python docs/evolvability/screen_26/crowd_scan.py GROUP.npy --config RUN/config.yaml \
        --per-robot > per_robot.csv

First form: one genotype's clones in groups of each size (the same held-out trials, the
nest and phases unchanged, start sectors max(6, R)), per environment: M_bar of the group,
foragers per trial, the share of trials allocated right (by the rule for R robots), and the
forage rate of the robot at each place of the queue when Phase 2 begins (`rank_0`: the robot
nearest the red light along the nest-to-light axis, who_goes.py's `p2_front_rank`).

Second form (`--per-robot`, a group as saved): per robot and environment, its forage rate,
the forage rate when it is in the front two of the queue and when in the back three, and the
AUC of its front rank (0.5: its place says nothing of whether it goes; below 0.5: it goes
from the front).
"""

import argparse
import csv
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from who_goes import auc, load_group, robot_trials  # noqa: E402

from taskalloc_ros.core.config import load_config  # noqa: E402
from taskalloc_ros.core.params import TASK_F  # noqa: E402

MAX_RANKS = 7


def by_group_size(genotype: np.ndarray, configs: list, sizes: list, per_type: int, out) -> None:
    out.writerow(["robots", "environment", "M_bar", "foragers_per_trial", "right",
                  *(f"rank_{k}" for k in range(MAX_RANKS))])
    for size in sizes:
        cfg = load_config(*configs, overrides={"trial": {"robots": size}})
        rows, tasks, env, right, m_bar = robot_trials(np.tile(genotype, (size, 1)), cfg, per_type)
        forages = tasks == TASK_F
        rank = rows["p2_front_rank"]
        for letter, code in (("A", 0), ("B", 1)):
            mask = (env == code)[:, None] & np.isfinite(rank)
            rates = [round(float(forages[mask & (rank == k)].mean()), 3) if k < size else ""
                     for k in range(MAX_RANKS)]
            out.writerow([size, letter, round(m_bar, 4),
                          round(float(forages[env == code].sum(axis=1).mean()), 2),
                          round(float(right[env == code].mean()), 3), *rates])


def share(went: np.ndarray):
    """The share of True in `went`, rounded; empty where there is none to count."""
    return round(float(went.mean()), 3) if len(went) else ""


def robot_places(group: np.ndarray, cfg, per_type: int) -> tuple[list[dict], float]:
    """Per robot and environment of a group: forage rates overall, from the front two and the
    back three places of the queue, and the AUC of the front rank; and the group's M_bar."""
    rows, tasks, env, _, m_bar = robot_trials(group, cfg, per_type)
    forages = tasks == TASK_F
    rank = rows["p2_front_rank"]
    found = []
    for r in range(len(group)):
        for letter, code in (("A", 0), ("B", 1)):
            mask = (env == code) & np.isfinite(rank[:, r])
            f, k = forages[mask, r], rank[mask, r]
            a, p = auc(k[f], k[~f])
            found.append({"robot": r, "environment": letter,
                          "forage_rate": round(float(f.mean()), 3),
                          "forage_rate_front_two": share(f[k < 2]),
                          "forage_rate_back_three": share(f[k >= 2]),
                          "auc_front_rank": round(a, 3), "mannwhitney_p": f"{p:.2g}"})
    return found, m_bar


def per_robot(group: np.ndarray, cfg, per_type: int, out) -> None:
    found, _ = robot_places(group, cfg, per_type)
    out.writerow(list(found[0]))
    for row in found:
        out.writerow(list(row.values()))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("group", help="one genotype (103,) or, with --per-robot, a group (R, 103)")
    parser.add_argument("--config", required=True, nargs="+",
                        help="the run's config.yaml (and overlays, in order)")
    parser.add_argument("--robots", type=int, nargs="+", default=[1, 2, 3, 4, 5, 7])
    parser.add_argument("--per-type", type=int, default=40)
    parser.add_argument("--per-robot", action="store_true",
                        help="per robot of a saved group instead of clones by group size")
    args = parser.parse_args()
    out = csv.writer(sys.stdout)
    if args.per_robot:
        cfg = load_config(*args.config)
        per_robot(load_group(args.group, cfg), cfg, args.per_type, out)
        return
    genotype = np.load(args.group)
    if genotype.ndim != 1:
        if not np.all(genotype == genotype[0]):
            raise SystemExit(f"{args.group}: a group of different genotypes; give one genotype "
                             "or use --per-robot")
        genotype = genotype[0]
    by_group_size(genotype, args.config, args.robots, args.per_type, out)


if __name__ == "__main__":
    main()
