"""The thirteenth screen's figure: room for memory (weights in [-8, 8]; tau up to 100 s) against the defaults.

    python docs/evolvability/screen_13/figure.py runs/evo docs/evolvability/screen_13/memory.png

Left: the in-run best group's M_bar per generation (running median of 25 generations) of
each post-evaluated run of `rank_until_frozen_gain8_weights8` and `rank_until_frozen_gain8_tau100`
(each run's generations.csv) and of the defaults on the same seed and condition (dashed;
panels.defaults_series). Right: each run's best-group test (held out, E = 80), the defaults'
first in each condition (panels.defaults_test).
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

VARIANTS = {  # variant: (tick label, legend, colour)
    "rank_until_frozen_gain8_weights8": ("w 8", "weights in [-8, 8]", "tab:green"),
    "rank_until_frozen_gain8_tau100": ("tau 100", "tau up to 100 s", "tab:red")}
CONDITIONS = ("single", "multi")


def finished_runs(root: Path) -> list[tuple[str, str, int, Path]]:
    """(variant, condition, seed, run folder) of every post-evaluated run of the screen."""
    return [(variant, summary.parent.parent.parent.name,
             int(summary.parent.parent.name.split("_")[1]), summary.parent.parent)
            for variant in VARIANTS
            for summary in sorted((root / variant).glob("*/seed_*/postevaluation/summary.json"))]


def main(root: Path, out: Path) -> None:
    fig, (left, right) = plt.subplots(1, 2, figsize=(12, 4.2), width_ratios=(3, 1.4))
    runs = finished_runs(root)
    ticks = []
    for condition in CONDITIONS:
        for seed in sorted({s for _, c, s, _ in runs if c == condition}):
            generations, values = defaults_series(root, condition, seed)
            left.plot(generations, values, color="black", lw=1,
                      ls="--" if condition == "single" else ":",
                      label=f"{condition} seed {seed}, defaults")
            before, x0 = defaults_test(condition, seed), len(ticks)
            right.plot([x0], [before], "o", color="black", mfc="none")
            ticks.append(f"{condition}\ndefault")
            for variant, c, s, run in runs:
                if (c, s) != (condition, seed):
                    continue
                tick, legend, colour = VARIANTS[variant]
                left.plot(*run_series(run), color=colour, lw=1.1,
                          ls="-" if condition == "single" else "-.",
                          label=f"{condition} seed {seed}, {legend}")
                test = run_test(run)
                right.plot([len(ticks)], [test], "o", color=colour)
                right.plot([x0, len(ticks)], [before, test], color=colour, lw=0.8)
                ticks.append(f"{condition}\n{tick}")
    label_panels(fig, left, right, "the paper's coding: in-run scores, defaults (black) and room for memory",
                 ticks, out, levels=(3.0, 5.0))


if __name__ == "__main__":
    script_main(main, "figure.py")
