"""A reader's worth by the number of readers in its group: recompositions.py's tables, drawn.

    python docs/evolvability/screen_17/recompositions_figure.py recompositions.png \
        recompositions.csv recompositions_readers.csv [--run multi/seed_1]

Left: held-out M_bar of the run's own groups and of the mixed groups (k readers, 5 - k other
robots of the same population), against k (mean and the middle half). Right, mixed groups:
the share of trials correctly allocated in Env A and Env B, and the readers' own share of
trials foraging in Env A and Env B, against k.
"""

import argparse
import csv
from collections import defaultdict
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def by_readers(rows: list[dict], kind: str, column: str, readers_of=None) -> dict:
    """{k: values of `column`} for the rows of one kind, by own readers in their group."""
    out = defaultdict(list)
    for row in rows:
        if row["kind"] == kind:
            k = int(readers_of[(kind, row["team"])] if readers_of else row["own_readers"])
            out[k].append(float(row[column]))
    return dict(sorted(out.items()))


def draw(axis, values: dict, label: str, **style) -> None:
    ks = list(values)
    axis.plot(ks, [np.mean(values[k]) for k in ks], marker="o", label=label, **style)
    axis.fill_between(ks, [np.percentile(values[k], 25) for k in ks],
                      [np.percentile(values[k], 75) for k in ks], alpha=0.15,
                      color=axis.lines[-1].get_color())


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("out", type=Path)
    parser.add_argument("groups", type=Path)
    parser.add_argument("readers", type=Path)
    parser.add_argument("--run", default="multi/seed_1")
    args = parser.parse_args()
    groups = [r for r in csv.DictReader(args.groups.open()) if r["run"].endswith(args.run)]
    readers = [r for r in csv.DictReader(args.readers.open()) if r["run"].endswith(args.run)]
    if not groups:
        raise SystemExit(f"{args.groups}: no rows of a run ending in {args.run!r}")
    readers_of = {(r["kind"], r["team"]): r["own_readers"] for r in groups}
    fig, (left, right) = plt.subplots(1, 2, figsize=(10, 4))
    draw(left, by_readers(groups, "own", "M_bar"), "the run's own groups (NSGA-II parents)")
    draw(left, by_readers(groups, "mixed", "M_bar"), "k readers + 5 − k others, drawn at random")
    left.set(xlabel="readers in the group (k)", ylabel="held-out M̄ (120 trials)",
             title=f"{args.run}: a reader's worth")
    left.legend(fontsize=8)
    for column, label, style in (("correct_A", "group: Env A allocated right", "-"),
                                 ("correct_B", "group: Env B allocated right", "-")):
        draw(right, by_readers(groups, "mixed", column), label, linestyle=style)
    for column, label in (("forages_A", "a reader: forages in Env A"),
                          ("forages_B", "a reader: forages in Env B")):
        draw(right, by_readers(readers, "mixed", column, readers_of), label, linestyle="--")
    right.set(xlabel="readers in the group (k)", ylabel="share of trials", ylim=(0, 1),
              title="mixed groups")
    right.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(args.out, dpi=110)


if __name__ == "__main__":
    main()
