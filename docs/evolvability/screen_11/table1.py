"""Table 1 of the defaults with NSGA-II's parents re-evaluated (eleventh screen).

    python docs/evolvability/screen_11/table1.py runs/evo/rank_until_frozen_gain8_reevaluate \
        docs/evolvability/screen_11

evo-aclonal-multi: the post-evaluated runs of the study folder given (the paper's best-group
test, `taskalloc postevaluate RUN --config config/postevaluation_light.yaml`). evo-clonal and
evo-aclonal-single: their rows of `docs/evolvability/table1/runs.csv` (the same defaults;
`evolution.multi_parent_scores` touches only evo-aclonal-multi), whose run folders are not
kept. Writes table1.csv, wilcoxon.csv and table1.md (both tables) into the output folder,
with the report's own functions.
"""

import csv
import sys
from pathlib import Path

from taskalloc_ros.postevaluation import report
from taskalloc_ros.storage import records_csv_bytes, write_atomic

HERE = Path(__file__).resolve().parent
KEPT_RUNS = HERE.parent / "table1" / "runs.csv"


def kept_runs(conditions: tuple[str, ...]) -> list[report.RunResult]:
    """The committed runs of the given conditions, as the report's RunResult."""
    with KEPT_RUNS.open(encoding="utf-8") as handle:
        rows = [r for r in csv.DictReader(handle) if r["condition"] in conditions]
    return [report.RunResult(r["condition"], int(r["seed"]), KEPT_RUNS.parent,
                             {"best_group": {"M_bar": float(r["best_M_bar"])}},
                             float(r["evolution_s"]), float(r["postevaluation_s"]))
            for r in rows]


def main(study_dir: Path, out: Path) -> None:
    study = report.load_study(study_dir)
    multi = study.of("multi")
    if not multi:
        raise SystemExit(f"{study_dir}: no post-evaluated evo-aclonal-multi run")
    study.runs = kept_runs(("clonal", "single")) + multi
    table, tests = report.table1(study), report.wilcoxon(study)
    out.mkdir(parents=True, exist_ok=True)
    write_atomic(out / "table1.csv", records_csv_bytes(table))
    write_atomic(out / "wilcoxon.csv", records_csv_bytes(tests))
    per_run = "\n".join(f"| {r.condition} | {r.seed} | {r.best_M_bar:.4f} |"
                        for r in study.runs)
    text = (report.table1_markdown(table) + "\n\n" + report.wilcoxon_markdown(tests) +
            "\n\n| condition | seed | best group's M̄ (held out) |\n| --- | --- | --- |\n" +
            per_run + "\n")
    write_atomic(out / "table1.md", text.encode("utf-8"))
    sys.stdout.write(text)


if __name__ == "__main__":
    if len(sys.argv) != 3:
        raise SystemExit("usage: table1.py STUDY_DIR OUT_DIR")
    main(Path(sys.argv[1]), Path(sys.argv[2]))
