"""Side-by-side runs (`taskalloc compare`): M_bar and L_bar of each generation's best group.

Reads generations.csv of each run folder (finished, or as far as it has got: its complete rows)
and writes one figure (M_bar above, L_bar below, one line per run) and one CSV:

    run,generation,best_M_bar,best_L_bar      one row per run and generation, runs in order

A study folder stands for its runs that have started (labelled condition/seed_N).
"""

from __future__ import annotations

import csv as csv_module
import io
from pathlib import Path

from taskalloc_ros.evolution.run import CONFIG, GENERATIONS, RunError
from taskalloc_ros.evolution.status import STUDY_CONFIG, complete_rows, study_entries

M_OPTIMUM = 7.0  # M_bar of a perfect group (postevaluation.selection's M_OPTIMUM)
CSV_COLUMNS = ("run", "generation", "best_M_bar", "best_L_bar")
LINE_STYLES = ("-", "--", "-.", ":")  # with the colours: runs that coincide stay visible


def curves(folder: Path) -> dict[str, list]:
    """Return {generation, best_M_bar, best_L_bar} lists of a run folder's complete rows."""
    rows = complete_rows(Path(folder) / GENERATIONS)
    try:
        return {"generation": [int(r["generation"]) for r in rows],
                "best_M_bar": [float(r["best_M_bar"]) for r in rows],
                "best_L_bar": [float(r["best_L_bar"]) for r in rows],
                "text": [(r["generation"], r["best_M_bar"], r["best_L_bar"]) for r in rows]}
    except (KeyError, ValueError) as error:
        raise RunError(f"{folder / GENERATIONS}: not a generations table ({error})") from None


def default_labels(folders: list[Path]) -> list[str]:
    """Return each folder's name, or as many of its last path parts as make the labels unique."""
    parts = [Path(f).resolve().parts for f in folders]
    for depth in range(1, max(len(p) for p in parts) + 1):
        labels = ["/".join(p[-depth:]) for p in parts]
        if len(set(labels)) == len(labels):
            return labels
    return [str(f) for f in folders]


def expand(dirs: list[Path]) -> list[tuple[Path, str | None]]:
    """Return (run folder, label or None) of each DIR: a run, or a study's started runs."""
    runs: list[tuple[Path, str | None]] = []
    for folder in map(Path, dirs):
        if (folder / STUDY_CONFIG).is_file():
            started = [(f, name) for f, name, _ in study_entries(folder)
                       if (f / GENERATIONS).is_file()]
            if not started:
                raise RunError(f"{folder}: no run of this study has started")
            runs += started
        elif (folder / CONFIG).is_file() and (folder / GENERATIONS).is_file():
            runs.append((folder, None))
        else:
            raise RunError(f"{folder} is not a run folder ({GENERATIONS} missing) or a study "
                           f"({STUDY_CONFIG} missing)")
    return runs


def compare_runs(dirs: list[Path], png: Path, csv: Path,
                 labels: list[str] | None = None) -> list[dict]:
    """Write the figure and the CSV; return [{label, folder, generations, best_M_bar}] per run."""
    runs = expand(dirs)
    if labels is not None and len(labels) != len(runs):
        raise RunError(f"--labels: {len(labels)} labels for {len(runs)} runs")
    if labels is None:
        auto = default_labels([f for f, _ in runs])
        labels = [given or auto[i] for i, (_, given) in enumerate(runs)]
    data = [curves(folder) for folder, _ in runs]
    for (folder, _), curve in zip(runs, data):
        if not curve["generation"]:
            raise RunError(f"{folder}: no generation finished yet")
    table = io.StringIO()
    writer = csv_module.writer(table, lineterminator="\n")
    writer.writerow(CSV_COLUMNS)
    for label, curve in zip(labels, data):
        writer.writerows((label, *row) for row in curve["text"])
    png.parent.mkdir(parents=True, exist_ok=True)
    csv.parent.mkdir(parents=True, exist_ok=True)
    draw(png, labels, data)
    csv.write_text(table.getvalue(), encoding="utf-8")
    return [{"label": label, "folder": str(folder), "generations": len(curve["generation"]),
             "best_M_bar": max(curve["best_M_bar"])}
            for label, (folder, _), curve in zip(labels, runs, data)]


def draw(path: Path, labels: list[str], data: list[dict]) -> None:
    """Plot M_bar (top) and L_bar (bottom) of the best group per generation, one line per run."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (top, bottom) = plt.subplots(2, 1, figsize=(9, 6.4), dpi=110, sharex=True)
    for index, (label, curve) in enumerate(zip(labels, data)):
        style = {"label": label, "linewidth": 1.4,
                 "linestyle": LINE_STYLES[index % len(LINE_STYLES)]}
        top.plot(curve["generation"], curve["best_M_bar"], **style)
        bottom.plot(curve["generation"], curve["best_L_bar"], **style)
    top.axhline(M_OPTIMUM, color="0.6", linestyle=":", linewidth=1)
    top.set_ylim(0, M_OPTIMUM * 1.05)
    top.set_ylabel("M̄ of the best group")
    bottom.set_ylabel("L̄ of the best group")
    bottom.set_xlabel("generation")
    bottom.set_ylim(bottom=0)
    top.set_title("Best group of each generation")
    for ax in (top, bottom):
        ax.grid(True, alpha=0.3)
    top.legend(loc="lower right", fontsize="small")
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
