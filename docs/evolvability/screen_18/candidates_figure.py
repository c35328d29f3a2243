"""The paper's best-group test, drawn: every candidate's held-out M_bar against its generation.

    python docs/evolvability/screen_18/candidates_figure.py candidates.png retest.csv RUN ...

One panel per RUN (a run folder post-evaluated over its last 1000 generations), one row of
panels per condition: each archived group's held-out M_bar (`postevaluation/best_groups.csv`,
E = 80) at its generation, the window `config/postevaluation_light.yaml` tests (the last 100
generations) shaded, the winner marked, and the winner's re-test on fresh trials from
`retest.csv` (retest.py) beside it.
"""

import argparse
import csv
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

LIGHT_WINDOW = 100


def candidates(run: Path) -> tuple[list[int], list[float]]:
    rows = list(csv.DictReader((run / "postevaluation" / "best_groups.csv").open()))
    return [int(r["generation"]) for r in rows], [float(r["M_bar"]) for r in rows]


def panel(axis, run: Path, row: dict) -> None:
    """One run: its candidates, the light test's window, the winner and its re-test."""
    generations, m_bar = candidates(run)
    last = max(generations) + 1
    axis.axvspan(last - LIGHT_WINDOW, last, color="0.85", label="light test's window")
    axis.scatter(generations, m_bar, s=2, alpha=0.35, label="archived group (held out)")
    best_generation, best = int(row["best_generation"]), float(row["best_M_bar"])
    again = float(row["best_retest_M_bar"])
    axis.scatter([best_generation], [best], color="red", marker="*", s=90,
                 label=f"winner {best:.2f}")
    axis.scatter([best_generation], [again], color="black", marker="x", s=50,
                 label=f"its re-test {again:.2f}")
    axis.set(title=f"{row['condition']} seed {row['seed']}", xlabel="generation")
    axis.legend(fontsize=7, loc="lower left")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("out", type=Path)
    parser.add_argument("retest", type=Path)
    parser.add_argument("runs", nargs="+", type=Path)
    args = parser.parse_args()
    retest = {row["run"]: row for row in csv.DictReader(args.retest.open())}
    missing = [run.as_posix() for run in args.runs if run.as_posix() not in retest]
    if missing:
        raise SystemExit(f"{args.retest}: no row for {', '.join(missing)}")
    conditions = list(dict.fromkeys(retest[run.as_posix()]["condition"] for run in args.runs))
    rows = {c: [run for run in args.runs if retest[run.as_posix()]["condition"] == c]
            for c in conditions}
    columns = max(len(runs) for runs in rows.values())
    fig, axes = plt.subplots(len(conditions), columns, figsize=(4.2 * columns,
                             3.4 * len(conditions)), sharey=True, squeeze=False)
    for line, condition in zip(axes, conditions):
        for axis in line[len(rows[condition]):]:
            axis.set_visible(False)
        for axis, run in zip(line, rows[condition]):
            panel(axis, run, retest[run.as_posix()])
        line[0].set_ylabel("M̄ on the 240 held-out trials")
    fig.tight_layout()
    fig.savefig(args.out, dpi=80)


if __name__ == "__main__":
    main()
