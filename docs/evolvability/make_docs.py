"""Copy the evolvability experiment's summaries from a run folder into docs/evolvability/.

    python docs/evolvability/make_docs.py runs/evo [DEST]

DEST (default: this folder) is where the files go, e.g. docs/evolvability/screen_2 for a
later screen whose run folder no longer holds the earlier runs.

Writes evolvability.csv (one row per run), trajectories.csv (best group's in-run M_bar, every
5th generation), the figures, table.md (the CSV as a Markdown table) and final_groups.csv
(what each run's final best group does: per robot, foraging rate in A and B, gain, beta_I,
floor-neuron rates), and best_groups/: each post-evaluated run's best group (the paper's
best-group test, `taskalloc postevaluate`) as .npy beside a .json of its provenance, so the
groups outlive the run folders.
"""

import csv
import json
import shutil
import sys
from pathlib import Path

src = Path(sys.argv[1])
here = Path(sys.argv[2]) if len(sys.argv) > 2 else Path(__file__).resolve().parent
here.mkdir(parents=True, exist_ok=True)
shutil.copy(src / "evolvability.csv", here / "evolvability.csv")
for png in src.glob("evolvability*.png"):
    shutil.copy(png, here / png.name)
with open(src / "trajectories.csv") as handle, open(here / "trajectories.csv", "w") as out:
    rows = csv.reader(handle)
    out.write(",".join(next(rows)) + "\n")
    for row in rows:
        if int(row[3]) % 5 == 0:
            out.write(",".join(row) + "\n")
rows = list(csv.DictReader(open(src / "evolvability.csv")))
lines = ["| " + " | ".join(rows[0]) + " |", "|" + " --- |" * len(rows[0])]
lines += ["| " + " | ".join(r.values()) + " |" for r in rows]
(here / "table.md").write_text("\n".join(lines) + "\n")
with open(here / "final_groups.csv", "w") as out:
    out.write("variant,condition,seed,generation,robot,forages_A,forages_B,gain,beta_I,"
              "floor_rate_outside,floor_rate_B,floor_rate_A\n")
    for r in rows:
        path = src / r["variant"] / r["condition"] / f"seed_{r['seed']}" / "evolvability.json"
        final = json.loads(path.read_text())["final"]
        for i, robot in enumerate(final.get("robots", [])):
            out.write(f"{r['variant']},{r['condition']},{r['seed']},{final['generation']},{i},"
                      f"{final['robot_forages_A'][i]:.3f},{final['robot_forages_B'][i]:.3f},"
                      f"{robot['gain']},{robot['beta_I']},{robot['floor_rate_outside']},"
                      f"{robot['floor_rate_B']},{robot['floor_rate_A']}\n")
groups = here / "best_groups"
groups.mkdir(exist_ok=True)
shipped = 0
for r in rows:
    run = src / r["variant"] / r["condition"] / f"seed_{r['seed']}"
    summary = run / "postevaluation" / "summary.json"
    if not summary.is_file():
        continue
    best = json.loads(summary.read_text())["best_group"]
    name = f"{r['variant']}_{r['condition']}_seed{r['seed']}"
    shutil.copy(run / "postevaluation" / "best_group.npy", groups / f"{name}.npy")
    (groups / f"{name}.json").write_text(json.dumps(
        {"variant": r["variant"], "condition": r["condition"], "seed": int(r["seed"]),
         "run_generations": int(r["generations"]), "generation": best["generation"],
         "M_bar": best["M_bar"], "L_bar": best["L_bar"], "held_out_trials": 240,
         "config": f"{r['variant']} of config/evolvability.yaml"}, indent=1) + "\n")
    shipped += 1
print(f"{here}: {len(rows)} runs, {shipped} best groups")
