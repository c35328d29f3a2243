"""The teams the population census found floor readers in: what the reader and its team do.

    python docs/evolvability/screen_19/reader_teams.py lineages.csv ... > reader_teams.csv

For every confirmed reader of population_census.py's `--lineages` CSVs, its group (from the
run's kept population of that generation) on the held-out stream (draw 0, 20 ABA + 20 BAB
t-sequences, as the census): the reader's foraging shares in Env A and Env B, the group's held-out
scores (screen_17/held_out.py) and each robot's class (screen_16/team_series.py).
"""
import argparse
import csv
import sys
from pathlib import Path

DOCS = Path(__file__).resolve().parents[1]
sys.path[:0] = [str(DOCS / "screen_17"), str(DOCS / "screen_16")]
from held_out import held_out, scores  # noqa: E402
from team_series import team_classes  # noqa: E402

from taskalloc_ros.core.config import load_config  # noqa: E402
from taskalloc_ros.evolution.run import read_population  # noqa: E402
from taskalloc_ros.postevaluation.evolvability import behaviour  # noqa: E402
from taskalloc_ros.storage import read_csv  # noqa: E402

PER_TYPE = 20
FIELDS = ["run", "generation", "group", "robot", "in_run_rank", "reader_forages_A",
          "reader_forages_B", "M_bar", "correct_A", "correct_B", "foragers_A", "foragers_B",
          "collisions", "team"]


def team_row(row: dict) -> dict:
    run, generation = Path(row["run"]), int(row["generation"])
    group, robot = int(row["group"]), int(row["robot"])
    cfg = load_config(run / "config.yaml")
    evaluation = held_out(read_population(run, generation)["groups"][group][None], cfg, PER_TYPE)
    b = behaviour(evaluation, 0)
    return {"run": row["run"], "generation": generation, "group": group, "robot": robot,
            "in_run_rank": row["in_run_rank"],
            "reader_forages_A": round(float(b["robot_forages_A"][robot]), 3),
            "reader_forages_B": round(float(b["robot_forages_B"][robot]), 3),
            **scores(evaluation, 0), "team": " ".join(team_classes(evaluation, 0))}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("lineages", nargs="+", type=Path)
    args = parser.parse_args()
    out = csv.DictWriter(sys.stdout, FIELDS)
    out.writeheader()
    for path in args.lineages:
        for row in read_csv(path):
            out.writerow(team_row(row))
            sys.stdout.flush()


if __name__ == "__main__":
    main()
