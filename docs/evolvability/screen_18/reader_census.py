"""Floor readers among the archived best groups of a run's last 1000 generations.

    python docs/evolvability/screen_18/reader_census.py [--every 10] [--per-type 20] RUN ... > census.csv

For every `--every`-th generation of the archive (`archive.csv`, `archive_groups.npy`: the best
5 groups of each of the last 1000 generations in evo-clonal and evo-aclonal-single, every
Pareto-optimal group in evo-aclonal-multi), each archived group is evaluated on the held-out
stream (`--per-type` ABA + `--per-type` BAB t-sequences) and each robot is put in a class by
its foraging shares in Env A and Env B (screen_16/team_series.py: reader, wrong-way reader,
chance forager, patroller). One row per (run, generation): how many archived groups, how many
of them hold a reader, how many readers in all, and the held-out M_bar of the best group with
a reader and of the best without one.
"""
import argparse
import csv
import sys
from pathlib import Path

import numpy as np

DOCS = Path(__file__).resolve().parents[1]
sys.path[:0] = [str(DOCS / "screen_17"), str(DOCS / "screen_16")]
from held_out import held_out  # noqa: E402
from team_series import team_classes  # noqa: E402

from taskalloc_ros.core.config import load_config  # noqa: E402
from taskalloc_ros.storage import read_csv  # noqa: E402

FIELDS = ["run", "generation", "groups", "with_reader", "readers", "best_with_reader",
          "best_without_reader"]


def archive_by_generation(run: Path) -> dict[int, np.ndarray]:
    """{generation: its archived groups (G, R, genes)}."""
    rows = read_csv(run / "archive.csv")
    groups = np.load(run / "archive_groups.npy")
    out: dict[int, list[int]] = {}
    for row in rows:
        out.setdefault(int(row["generation"]), []).append(int(row["row"]))
    return {g: groups[r] for g, r in sorted(out.items())}


def census_row(run: Path, generation: int, groups: np.ndarray, cfg, per_type: int) -> dict:
    evaluation = held_out(groups, cfg, per_type)
    readers = [team_classes(evaluation, i).count("readers") for i in range(len(groups))]
    with_reader = [float(m) for m, k in zip(evaluation.M_bar, readers) if k]
    without = [float(m) for m, k in zip(evaluation.M_bar, readers) if not k]
    return {"run": run.as_posix(), "generation": generation, "groups": len(groups),
            "with_reader": sum(k > 0 for k in readers), "readers": sum(readers),
            "best_with_reader": round(max(with_reader), 4) if with_reader else "",
            "best_without_reader": round(max(without), 4) if without else ""}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("runs", nargs="+", type=Path)
    parser.add_argument("--every", type=int, default=10)
    parser.add_argument("--per-type", type=int, default=20)
    args = parser.parse_args()
    out = csv.DictWriter(sys.stdout, FIELDS)
    out.writeheader()
    for run in args.runs:
        cfg = load_config(run / "config.yaml")
        archive = archive_by_generation(run)
        last = max(archive)
        for generation, groups in archive.items():
            if generation % args.every == 0 or generation == last:
                out.writerow(census_row(run, generation, groups, cfg, args.per_type))
                sys.stdout.flush()


if __name__ == "__main__":
    main()
