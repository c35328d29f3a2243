"""The eleventh screen's figure: NSGA-II's parents kept against re-evaluated, three seeds.

    python docs/evolvability/screen_11/figure.py runs/evo docs/evolvability/screen_11/multi_parent_scores.png

Left: the in-run best group's M_bar per generation (running median of 25 generations), for
the runs as published (`keep`: docs/evolvability/trajectories.csv, every 5th generation, so
a running median of 5 points) and with re-evaluated parents (`reevaluate`: each run's
generations.csv). Right: each run's best-group test (held out, E = 80): `keep` from
docs/evolvability/table1/runs.csv, `reevaluate` from the run folders' post-evaluation.
"""

import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

DOCS = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(DOCS))
from panels import label_panels, run_series, run_test, script_main, trajectory_series  # noqa: E402

from taskalloc_ros.storage import read_csv  # noqa: E402

VARIANT = "rank_until_frozen_gain8_reevaluate"
SEEDS = (1, 2, 3)


def kept_tests() -> dict[int, float]:
    return {int(r["seed"]): float(r["best_M_bar"]) for r in read_csv(DOCS / "table1" / "runs.csv")
            if r["condition"] == "multi"}


def main(root: Path, out: Path) -> None:
    fig, (left, right) = plt.subplots(1, 2, figsize=(11, 4.2), width_ratios=(3, 1))
    kept = kept_tests()
    for seed in SEEDS:
        colour = plt.get_cmap("tab10")(seed - 1)
        generations, values = trajectory_series("rank_until_frozen_gain8", "multi", seed)
        left.plot(generations, values, color=colour, ls="--", lw=1,
                  label=f"keep, seed {seed}")
        run = root / VARIANT / "multi" / f"seed_{seed}"
        left.plot(*run_series(run), color=colour, lw=1.2, label=f"reevaluate, seed {seed}")
        test = run_test(run)
        right.plot([0], [kept[seed]], "o", color=colour, mfc="none")
        right.plot([1], [test], "o", color=colour)
        right.plot([0, 1], [kept[seed], test], color=colour, lw=0.8)
    label_panels(fig, left, right, "evo-aclonal-multi, the paper's coding: in-run scores",
                 ["keep", "reevaluate"], out)


if __name__ == "__main__":
    script_main(main, "figure.py")
