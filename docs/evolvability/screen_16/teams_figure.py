"""Figure of team_series.py's CSVs: the best group's foragers and readers per generation.

    python docs/evolvability/screen_16/teams_figure.py OUT.png TEAMS.csv [TEAMS.csv ...] \
        [--seeded SEEDED.csv]

One panel per condition (the run folder's condition directory): per run, the number of robots
that forage (chance foragers, readers either way) in the generation's best group, and, marked,
the generations whose best group holds a right-way reader. With --seeded, a last panel of
seeded_population.py's CSV: the held-out M_bar of each seeded run's best group per generation,
marked where it holds a reader.
"""

import argparse
import csv
from collections import defaultdict
from pathlib import PurePosixPath

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


DEFAULTS = "rank_until_frozen_gain8_ir_peak2_noise10"


def variant_label(variant: str, defaults: str = "defaults") -> str:
    """A variant's name past the defaults' ('M_only'), or `defaults` for the defaults' own."""
    return variant.removeprefix(DEFAULTS).lstrip("_") or defaults


def run_label(run: PurePosixPath) -> str:
    """'defaults seed_1' or 'M_only seed_1': the variant's label and the seed."""
    return f"{variant_label(run.parts[-3])} {run.parts[-1]}"


def read_series(paths):
    """{condition: {run label: [(generation, foragers, readers)]}} of the CSVs."""
    series = defaultdict(lambda: defaultdict(list))
    for path in paths:
        with open(path) as f:
            for row in csv.DictReader(f):
                run = PurePosixPath(row["run"])
                label = run_label(run)
                foragers = int(row["readers"]) + int(row["wrong_way"]) + int(row["chance"])
                series[run.parts[-2]][label].append(
                    (int(row["generation"]), foragers, int(row["readers"])))
    return series


def seeded_panel(ax, path) -> None:
    """seeded_population.py's runs: the best group's held-out M_bar per generation."""
    runs = defaultdict(list)
    with open(path) as f:
        for row in csv.DictReader(f):
            variant = variant_label(row["variant"], "defaults (paper)")
            runs[f"{variant}, seed {row['seed']}"].append(
                (int(row["generation"]), float(row["M_bar"]), int(row["readers"])))
    for label, points in sorted(runs.items()):
        line, = ax.plot([g for g, _, _ in points], [m for _, m, _ in points], lw=1, label=label)
        read = [(g, m) for g, m, r in points if r > 0]
        if read:
            ax.plot(*zip(*read), "o", color=line.get_color(), ms=4)
    ax.set_ylabel("seeded single:\nheld-out M̄")
    ax.legend(fontsize=7, loc="lower left", ncol=3)
    ax.set_xlabel("generation of evo-aclonal-single seeded with multi seed 1's final population")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("out")
    parser.add_argument("csvs", nargs="+")
    parser.add_argument("--seeded")
    args = parser.parse_args()
    series = read_series(args.csvs)
    conditions = sorted(series)
    panels = len(conditions) + (1 if args.seeded else 0)
    fig, axes = plt.subplots(panels, 1, figsize=(9, 2.6 * panels), squeeze=False)
    for ax, condition in zip(axes[:, 0], conditions):
        for offset, (label, points) in enumerate(sorted(series[condition].items())):
            gens = [g for g, _, _ in points]
            foragers = [f + 0.06 * offset for _, f, _ in points]
            line, = ax.plot(gens, foragers, drawstyle="steps-post", lw=1, label=label)
            read = [(g, f) for (g, _, r), f in zip(points, foragers) if r > 0]
            if read:
                ax.plot(*zip(*read), "o", color=line.get_color(), ms=4)
        ax.set_ylabel(f"{condition}\nforagers")
        ax.set_ylim(-0.3, 5.5)
        ax.legend(fontsize=7, loc="upper left", ncol=3)
    axes[len(conditions) - 1, 0].set_xlabel(
        "generation (dots: the best group holds a right-way floor reader)")
    if args.seeded:
        seeded_panel(axes[-1, 0], args.seeded)
    fig.tight_layout()
    fig.savefig(args.out, dpi=110)


if __name__ == "__main__":
    main()
