"""Table 1 from post-evaluated study folders beside the committed runs of `table1/runs.csv`.

    python docs/evolvability/table1_combined.py [--alone] OUT_DIR STUDY_DIR [STUDY_DIR ...]

e.g. (eleventh screen) `table1_combined.py docs/evolvability/screen_11
runs/evo/rank_until_frozen_gain8_reevaluate`. Each study folder holds runs post-evaluated with
the paper's best-group test (`taskalloc postevaluate RUN --config
config/postevaluation_light.yaml`). A run of a study replaces the committed run of the same
condition and seed; the committed runs of every other (condition, seed) stay (their run folders
are not kept); with --alone only the studies' runs count (a Table 1 of other defaults than the
committed runs'). Writes table1.csv, wilcoxon.csv and table1.md (both tables and the runs) into
OUT_DIR, with the report's own functions.
"""

import argparse
import sys
from pathlib import Path

from taskalloc_ros.postevaluation import report
from taskalloc_ros.storage import read_csv, records_csv_bytes, write_atomic

KEPT_RUNS = Path(__file__).resolve().parent / "table1" / "runs.csv"


def kept_runs(taken: set[tuple[str, int]]) -> list[report.RunResult]:
    """The committed runs whose (condition, seed) no study gives, as the report's RunResult."""
    rows = [r for r in read_csv(KEPT_RUNS) if (r["condition"], int(r["seed"])) not in taken]
    return [report.RunResult(r["condition"], int(r["seed"]), KEPT_RUNS.parent,
                             {"best_group": {"M_bar": float(r["best_M_bar"])}},
                             float(r["evolution_s"]), float(r["postevaluation_s"]))
            for r in rows]


def main(out: Path, study_dirs: list[Path], alone: bool = False) -> None:
    studies = [report.load_study(d) for d in study_dirs]
    new = [run for study in studies for run in study.runs]
    if not new:
        raise SystemExit(f"{', '.join(map(str, study_dirs))}: no post-evaluated run")
    study = studies[0]
    study.runs = new if alone else kept_runs({(r.condition, r.seed) for r in new}) + new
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
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("out", type=Path, metavar="OUT_DIR")
    parser.add_argument("studies", type=Path, nargs="+", metavar="STUDY_DIR")
    parser.add_argument("--alone", action="store_true",
                        help="only the studies' runs, without the committed runs")
    args = parser.parse_args()
    main(args.out, args.studies, args.alone)
