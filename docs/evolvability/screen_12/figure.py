"""The twelfth screen's figure: the IR response twice as strong against the defaults, same seeds.

    python docs/evolvability/screen_12/figure.py runs/evo docs/evolvability/screen_12/ir_peak2.png

Left: the in-run best group's M_bar per generation (running median of 25 generations) of
`rank_until_frozen_gain8_reevaluate_ir_peak2` (each run's generations.csv) and of the
defaults on the same seed: evo-aclonal-single from docs/evolvability/trajectories.csv (every
5th generation, so a running median of 5 points), evo-aclonal-multi from the eleventh
screen's `rank_until_frozen_gain8_reevaluate` run folders. Right: each run's best-group test
(held out, E = 80): the defaults' from table1/runs.csv (single) and screen_11/runs.csv
(multi), the new runs' from their folders' post-evaluation.
"""

import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

DOCS = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(DOCS))
from panels import (defaults_series, defaults_test, label_panels, run_series,  # noqa: E402
                    run_test, script_main)

VARIANT = "rank_until_frozen_gain8_reevaluate_ir_peak2"
COLOURS = {"single": "tab:blue", "multi": "tab:orange"}


def main(root: Path, out: Path) -> None:
    fig, (left, right) = plt.subplots(1, 2, figsize=(11, 4.2), width_ratios=(3, 1))
    runs = sorted((root / VARIANT).glob("*/seed_*/postevaluation/summary.json"))
    for summary in runs:
        run = summary.parent.parent
        condition, seed = run.parent.name, int(run.name.split("_")[1])
        colour = COLOURS[condition]
        generations, values = defaults_series(root, condition, seed)
        left.plot(generations, values, color=colour, ls="--", lw=1,
                  label=f"{condition} seed {seed}, defaults")
        left.plot(*run_series(run), color=colour, lw=1.2,
                  label=f"{condition} seed {seed}, ir_peak 2")
        test = run_test(run)
        before = defaults_test(condition, seed)
        x = 0 if condition == "single" else 2
        right.plot([x], [before], "o", color=colour, mfc="none")
        right.plot([x + 1], [test], "o", color=colour)
        right.plot([x, x + 1], [before, test], color=colour, lw=0.8)
    label_panels(fig, left, right,
                 "the paper's coding: in-run scores, IR response x1 (dashed) and x2",
                 ["single\nx1", "single\nx2", "multi\nx1", "multi\nx2"], out, levels=(3.0, 5.0))


if __name__ == "__main__":
    script_main(main, "figure.py")
