"""Table 1 from post-evaluated study folders beside the committed runs of `table1/runs.csv`.

    python docs/evolvability/table1_combined.py [--alone | --kept TABLE1_MD] OUT_DIR STUDY_DIR ...

e.g. (eleventh screen) `table1_combined.py docs/evolvability/screen_11
runs/evo/rank_until_frozen_gain8_reevaluate`. Each study folder holds runs post-evaluated with
the paper's best-group test (`taskalloc postevaluate RUN --config
config/postevaluation_light.yaml`). A run of a study replaces the committed run of the same
condition and seed; the committed runs of every other (condition, seed) stay (their run folders
are not kept); with --alone only the studies' runs count (a Table 1 of other defaults than the
committed runs'); with --kept, the runs listed in an earlier screen's table1.md stand
for the committed ones (a Table 1 grown by more seeds of the same defaults). Writes
table1.csv, wilcoxon.csv and table1.md (both tables and the runs) into OUT_DIR, with the
report's own functions.
"""

import argparse
import sys
from pathlib import Path

from taskalloc_ros.postevaluation import paper, report
from taskalloc_ros.storage import read_csv, records_csv_bytes, write_atomic

KEPT_RUNS = Path(__file__).resolve().parent / "table1" / "runs.csv"


def runs_of_table1_md(path: Path) -> list[dict]:
    """The runs listed in a table1.md this script wrote: rows '| condition | seed | M̄ |'."""
    rows = []
    for line in path.read_text(encoding="utf-8").splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) == 3 and cells[0] in paper.CONDITIONS and cells[1].isdigit():
            rows.append({"condition": cells[0], "seed": cells[1], "best_M_bar": cells[2],
                         "evolution_s": "nan", "postevaluation_s": "nan"})
    if not rows:
        raise SystemExit(f"{path}: no run rows '| condition | seed | M̄ |'")
    return rows


def kept_runs(taken: set[tuple[str, int]], kept: Path | None = None) -> list[report.RunResult]:
    """The committed runs (or those of `kept`, a table1.md) whose (condition, seed) no study
    gives, as the report's RunResult."""
    source = read_csv(KEPT_RUNS) if kept is None else runs_of_table1_md(kept)
    rows = [r for r in source if (r["condition"], int(r["seed"])) not in taken]
    folder = KEPT_RUNS.parent if kept is None else kept.parent
    return [report.RunResult(r["condition"], int(r["seed"]), folder,
                             {"best_group": {"M_bar": float(r["best_M_bar"])}},
                             float(r["evolution_s"]), float(r["postevaluation_s"]))
            for r in rows]


def main(out: Path, study_dirs: list[Path], alone: bool = False,
         kept: Path | None = None) -> None:
    studies = [report.load_study(d) for d in study_dirs]
    new = [run for study in studies for run in study.runs]
    if not new:
        raise SystemExit(f"{', '.join(map(str, study_dirs))}: no post-evaluated run")
    study = studies[0]
    study.runs = new if alone else kept_runs({(r.condition, r.seed) for r in new}, kept) + new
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
    which = parser.add_mutually_exclusive_group()
    which.add_argument("--alone", action="store_true",
                       help="only the studies' runs, without the committed runs")
    which.add_argument("--kept", type=Path, metavar="TABLE1_MD",
                       help="an earlier table1.md whose runs stand for the committed ones")
    args = parser.parse_args()
    main(args.out, args.studies, args.alone, args.kept)
