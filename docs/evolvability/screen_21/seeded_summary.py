"""Seeded evo-aclonal-single runs side by side: the readers' lineage and the best groups' M_bar.

    python docs/evolvability/screen_21/seeded_summary.py FIGURE.png SEEDED.csv ... \
        [--figure-variants NAME ...] [--figure-files SEEDED.csv ...] > summary.csv

Each SEEDED.csv is an output of screen_16/seeded_population.py (one or more variants and
seeds, all seeded from the same population). One row per (file, variant, seed): the held-out
M_bar of the in-run best group at the first and the last generation, its median from
generation 100 on, the readers in the last best group, and the readers' lineage share at the
first, the 100th and the last generation. The figure plots the lineage share and the held-out
M_bar per generation, one line per (variant, seed) of `--figure-variants` in `--figure-files`
(default: all), in the seed's colour, dashed for every variant but the first named.
"""
import argparse
import csv
import statistics
import sys
from collections import defaultdict
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

FIELDS = ["file", "variant", "seed", "M_bar_first", "M_bar_last", "M_bar_median_from_100",
          "readers_last", "lineage_first", "lineage_100", "lineage_last"]


def runs(paths: list[Path]) -> dict[tuple[str, str, str], list[dict]]:
    """The seeded CSVs' rows grouped by (file name, variant, seed), in generation order."""
    grouped = defaultdict(list)
    for path in paths:
        with path.open() as handle:
            for row in csv.DictReader(handle):
                grouped[path.name, row["variant"], row["seed"]].append(row)
    return {key: sorted(rows, key=lambda r: int(r["generation"])) for key, rows in grouped.items()}


def summary(rows: list[dict]) -> dict:
    late = [float(r["M_bar"]) for r in rows if int(r["generation"]) >= 100]
    at_100 = next((r for r in rows if int(r["generation"]) == 100), rows[-1])
    return {"M_bar_first": rows[0]["M_bar"], "M_bar_last": rows[-1]["M_bar"],
            "M_bar_median_from_100": round(statistics.median(late), 4) if late else "",
            "readers_last": rows[-1]["readers"], "lineage_first": rows[0]["reader_lineage_share"],
            "lineage_100": at_100["reader_lineage_share"],
            "lineage_last": rows[-1]["reader_lineage_share"]}


def figure(grouped: dict, path: Path, variants: list[str] | None, files: list[str] | None) -> None:
    fig, (lineage, score) = plt.subplots(1, 2, figsize=(11, 4), sharex=True)
    for (name, variant, seed), rows in grouped.items():
        if (variants and variant not in variants) or (files and name not in files):
            continue
        generation = [int(r["generation"]) for r in rows]
        label = f"{variant.replace('rank_until_frozen_gain8_ir_peak2_noise10', 'defaults')}, seed {seed}"
        style = {"label": label, "color": f"C{int(seed) - 1}",
                 "linestyle": "-" if not variants or variant == variants[0] else "--"}
        lineage.plot(generation, [float(r["reader_lineage_share"]) for r in rows], **style)
        score.plot(generation, [float(r["M_bar"]) for r in rows], **style)
    lineage.set(xlabel="generation", ylabel="readers' lineage (share of the population)")
    score.set(xlabel="generation", ylabel="best group's held-out M̄")
    score.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("figure", type=Path)
    parser.add_argument("seeded", type=Path, nargs="+")
    parser.add_argument("--figure-variants", nargs="+")
    parser.add_argument("--figure-files", nargs="+", type=Path)
    args = parser.parse_args()
    grouped = runs(args.seeded)
    out = csv.DictWriter(sys.stdout, FIELDS)
    out.writeheader()
    for (name, variant, seed), rows in grouped.items():
        out.writerow({"file": name, "variant": variant, "seed": seed, **summary(rows)})
    figure(grouped, args.figure, args.figure_variants,
           [path.name for path in args.figure_files] if args.figure_files else None)


if __name__ == "__main__":
    main()
