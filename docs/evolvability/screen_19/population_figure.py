"""Floor readers in whole populations: one figure from population_census.py's two CSVs.

    python docs/evolvability/screen_19/population_figure.py OUT.png --census C.csv ... --lineages L.csv ...

Top: the confirmed readers (and wrong-way readers, dashed) of each run's population, snapshot
by snapshot; middle: the held-out M_bar of the best group with a reader beside the population's
best. Bottom: each confirmed reader's lineage (genotypes within 0.2 in every gene) as a line
from the first to the last kept generation that holds one, a dot where the census found the
reader (a dot alone: no other kept generation holds the lineage).
"""
import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from taskalloc_ros.storage import read_csv  # noqa: E402


def by_run(rows: list[dict]) -> dict[str, list[dict]]:
    out: dict[str, list[dict]] = {}
    for row in rows:
        out.setdefault(row["run"], []).append(row)
    return out


def label(run: str) -> str:
    parts = Path(run).parts
    return f"{parts[-2]} {parts[-1].replace('_', ' ')}"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("out", type=Path)
    parser.add_argument("--census", nargs="+", type=Path, required=True)
    parser.add_argument("--lineages", nargs="+", type=Path, default=[])
    args = parser.parse_args()
    census = by_run([row for path in args.census for row in read_csv(path)])
    lineages = by_run([row for path in args.lineages for row in read_csv(path)])
    fig, (top, middle, bottom) = plt.subplots(3, 1, figsize=(9, 9), sharex=True)
    for i, (run, rows) in enumerate(census.items()):
        colour = f"C{i}"
        x = [int(r["generation"]) for r in rows]
        top.plot(x, [int(r["confirmed_readers"]) for r in rows], "o-", ms=3, color=colour,
                 label=f"{label(run)}: readers")
        top.plot(x, [int(r["confirmed_wrong_way"]) for r in rows], "--", lw=1, color=colour,
                 alpha=0.6, label=f"{label(run)}: wrong-way readers")
        middle.plot(x, [float(r["best_M_bar"]) for r in rows], "-", color=colour, alpha=0.5)
        with_reader = [(int(r["generation"]), float(r["best_M_bar_with_reader"]))
                       for r in rows if r["best_M_bar_with_reader"]]
        if with_reader:
            middle.plot(*zip(*with_reader), "^", color=colour, ms=5)
        for j, row in enumerate(lineages.get(run, [])):
            y = i + (j + 1) / (len(lineages[run]) + 1)
            bottom.plot([int(row["lineage_first"]), int(row["lineage_last"])], [y, y], "-",
                        color=colour, lw=2)
            bottom.plot([int(row["generation"])], [y], "o", color=colour, ms=3)
    top.set_ylabel("confirmed readers in the population\n(of 500; of 300 for multi)")
    top.legend(fontsize=8)
    middle.set_ylabel("held-out M̄: best group (line),\nbest with a reader (triangles)")
    bottom.set_ylabel("reader lineages\n(first to last kept)")
    bottom.set_yticks([])
    bottom.set_xlabel("generation")
    fig.tight_layout()
    fig.savefig(args.out, dpi=110)


if __name__ == "__main__":
    main()
