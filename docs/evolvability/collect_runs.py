"""Collect a screen's table (one row per run) from the runs' folders.

python docs/evolvability/collect_runs.py runs/evo VARIANT/CONDITION/SEED ... > runs.csv
(e.g. rank_until_frozen_gain8_floor_swapped/single/1). Per run: the generation at which the
running median (25) of the in-run best M_bar first reaches 3.5 / 4.5 / 5.5, the final
generation's best group on the held-out stream (evolvability.json, E = 80), and the
best-group test of `taskalloc postevaluate --config config/postevaluation_light.yaml`
(the last 100 generations' best groups, held-out, E = 80). A run stopped before its end
(no evolvability.json, no post-evaluation) gets its generations and thresholds, the rest
blank.
"""
import csv
import json
import sys
from pathlib import Path

from taskalloc_ros.postevaluation.evolvability import (best_M_bar_per_generation, first_reaching,
                                                       running_median)


COLUMNS = ["variant", "condition", "seed", "generations", "first_3.5", "first_4.5", "first_5.5",
           "final_M_bar", "final_correct_A", "final_correct_B", "best_group_M_bar",
           "best_group_L_bar", "best_group_generation", "distinct_groups_tested"]


def main(root: Path, runs: list[str]) -> None:
    out = csv.writer(sys.stdout)
    out.writerow(COLUMNS)
    for name in runs:
        variant, condition, seed = name.split("/")
        run = root / variant / condition / f"seed_{seed}"
        best = running_median(best_M_bar_per_generation(run), 25)
        thresholds = [("" if (g := first_reaching(best, x)) is None else g)
                      for x in (3.5, 4.5, 5.5)]
        finished = run / "evolvability.json", run / "postevaluation" / "summary.json"
        if not all(path.exists() for path in finished):
            known = [variant, condition, seed, len(best), *thresholds]
            out.writerow(known + [""] * (len(COLUMNS) - len(known)))
            continue
        final = json.loads(finished[0].read_text())["final"]
        group = json.loads(finished[1].read_text())["best_group"]
        out.writerow([variant, condition, seed, len(best), *thresholds,
                      round(final["M_bar"], 4), round(final["correct_A"], 3),
                      round(final["correct_B"], 3), round(group["M_bar"], 4),
                      round(group["L_bar"], 4), group["generation"], group["distinct"]])


if __name__ == "__main__":
    if len(sys.argv) < 3:
        raise SystemExit("usage: collect_runs.py ROOT VARIANT/CONDITION/SEED ...")
    main(Path(sys.argv[1]), sys.argv[2:])
