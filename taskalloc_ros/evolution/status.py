"""Where runs stand, read from their folders without changing them (`taskalloc status`).

Per run: condition, seed, generations done of planned, the best M_bar so far, whether it is
post-evaluated, whether a process runs it now (the folder's lock is held; the lock file names
the pid and host), and an ETA from the pace of its last generations in timings.log.

    generations done   finished: the planned number; running: the rows of generations.csv;
                       idle: the generations of its checkpoint (what a resume keeps)
    planned            the run's config.yaml, or in a study the study's (a run finished at fewer
                       generations than its study now plans is idle: the next `taskalloc study`
                       grows it)
    post-evaluated     yes (postevaluation/summary.json of the run as it is now), stale (of a
                       shorter run: it grew since), partial, running, no
    ETA                median seconds of the last PACE_GENERATIONS generations (timings.log)
                       x generations left (the median: the first one compiles the engine)
"""

from __future__ import annotations

import json
import statistics
import time
from pathlib import Path

from taskalloc_ros.core.config import ConfigError, load_config
from taskalloc_ros.evolution.run import (CHECKPOINT, CONFIG, GENERATIONS, SUMMARY, TIMINGS,
                                         RunError, RunFolder, lock_holder, read_checkpoint)

STUDY_CONFIG = "study.yaml"      # evolution/study.py's (not imported: that pulls in the pool)
POSTEVALUATION = "postevaluation"
PACE_GENERATIONS = 20
SEARCH_DEPTH = 3


def complete_rows(path: Path) -> list[dict[str, str]]:
    """Return generations.csv's complete rows as {column: text} (a torn last line is left out)."""
    try:
        data = path.read_bytes()
    except OSError:
        return []
    lines = data.split(b"\n")[:-1]  # the part after the last newline is not a whole row
    if not lines:
        return []
    header = lines[0].decode("ascii", "replace").split(",")
    rows = []
    for line in lines[1:]:
        fields = line.decode("ascii", "replace").split(",")
        if len(fields) != len(header):
            break
        rows.append(dict(zip(header, fields)))
    return rows


def seconds_per_generation(folder: Path) -> float | None:
    """Return the median total seconds of the last PACE_GENERATIONS generations in timings.log."""
    try:
        lines = (folder / TIMINGS).read_text(encoding="utf-8", errors="replace").splitlines()
    except OSError:
        return None
    seconds = []
    for line in lines:
        parts = line.split()
        if len(parts) >= 6 and parts[0] == "generation" and parts[4] == "total_s":
            try:
                seconds.append(float(parts[5]))
            except ValueError:
                continue
    return statistics.median(seconds[-PACE_GENERATIONS:]) if seconds else None


def postevaluation_state(folder: Path, finished: bool, generations: int) -> str:
    """Return yes, stale, partial, running or no for the run's post-evaluation folder."""
    post = folder / POSTEVALUATION
    if lock_holder(post)[0]:
        return "running"
    summary = post / SUMMARY
    if summary.is_file():
        try:
            done = int(json.loads(summary.read_text(encoding="utf-8"))["generations"])
        except (OSError, ValueError, KeyError, TypeError):
            return "partial"
        return "yes" if finished and done == generations else "stale"
    return "partial" if (post / "state.json").is_file() else "no"


def run_status(folder: Path, name: str, *, condition: str | None = None,
               seed: int | None = None, planned: int | None = None) -> dict:
    """Return the status of one run folder (condition, seed, planned: a study's, if not started)."""
    folder = Path(folder)
    held, holder = lock_holder(folder)
    status = {"run": name, "condition": condition, "seed": seed, "state": "not started",
              "generations_done": 0, "generations_planned": planned, "best_M_bar": None,
              "best_M_bar_generation": None, "last_best_M_bar": None, "postevaluated": "no",
              "pid": None, "host": None, "seconds_per_generation": None, "eta_s": None,
              "eta_at": None}
    if not (folder / CONFIG).is_file():
        return status
    try:
        cfg = load_config(folder / CONFIG)
    except ConfigError as error:
        raise RunError(f"{folder}: cannot read its {CONFIG}: {error}") from None
    evolution = cfg["evolution"]
    status.update(condition=evolution["condition"], seed=int(evolution["seed"]),
                  generations_planned=int(evolution["generations"]))
    own, planned = status["generations_planned"], planned or status["generations_planned"]
    rows = complete_rows(folder / GENERATIONS)
    finished = (folder / SUMMARY).is_file()
    if finished:
        done, state = own, "finished"
    elif held:
        done, state = len(rows), "running"
    else:
        done, state = 0, "idle"
        if (folder / CHECKPOINT).is_file():
            try:
                done = int(read_checkpoint(RunFolder(folder))[1]["generations_done"])
            except (RunError, KeyError, ValueError):
                done = 0
    if planned != own and state == "finished":
        state = "idle"  # a study's run finished at fewer generations than the study now plans
    status.update(state=state, generations_planned=planned,
                  generations_done=min(done, len(rows)) if rows else 0)
    kept = rows[:status["generations_done"]]
    scores = []
    for row in kept:
        try:
            scores.append((float(row["best_M_bar"]), int(row["generation"])))
        except (KeyError, ValueError):
            break
    if scores:
        best = max(scores, key=lambda item: (item[0], -item[1]))
        status.update(best_M_bar=best[0], best_M_bar_generation=best[1],
                      last_best_M_bar=scores[-1][0])
    words = holder.split()
    if words and words[0].isdigit():
        status.update(pid=int(words[0]), host=words[1] if len(words) > 1 else None)
    status["postevaluated"] = postevaluation_state(folder, finished, own)
    pace = seconds_per_generation(folder)
    status["seconds_per_generation"] = pace
    if state != "finished" and pace is not None:
        status["eta_s"] = pace * max(0, planned - status["generations_done"])
        if state == "running":
            status["eta_at"] = time.strftime("%Y-%m-%dT%H:%M:%S",
                                             time.localtime(time.time() + status["eta_s"]))
    return status


# --- what DIR holds -------------------------------------------------------------------------------


def study_entries(study_dir: Path) -> list[tuple[Path, str, dict]]:
    """Return (folder, name, study values) of every run of a study, in study order."""
    from taskalloc_ros.evolution.study import study_runs

    try:
        cfg = load_config(study_dir / STUDY_CONFIG)
        runs = study_runs(cfg, study_dir)
    except ConfigError as error:
        raise RunError(f"{study_dir}: cannot read its {STUDY_CONFIG}: {error}") from None
    planned = int(cfg["evolution"]["generations"])
    return [(run.folder, run.name, {"condition": run.condition, "seed": run.seed,
                                    "planned": planned}) for run in runs]


def find_runs(root: Path) -> list[tuple[Path, str, dict]]:
    """Return (folder, name, study values) of the run, the study, or the runs and studies found
    in the folders under `root` (SEARCH_DEPTH levels); RunError when there is none."""
    root = Path(root)
    if not root.is_dir():
        raise RunError(f"{root} is not a folder")
    if (root / STUDY_CONFIG).is_file():
        return study_entries(root)
    if (root / CONFIG).is_file():
        return [(root, root.name, {})]
    found: list[tuple[Path, str, dict]] = []

    def walk(folder: Path, depth: int) -> None:
        for child in sorted(p for p in folder.iterdir() if p.is_dir()):
            if child.name == POSTEVALUATION or child.name.startswith("."):
                continue
            name = child.relative_to(root).as_posix()
            if (child / STUDY_CONFIG).is_file():
                found.extend((f, f"{name}/{n}", v) for f, n, v in study_entries(child))
            elif (child / CONFIG).is_file():
                found.append((child, name, {}))
            elif depth > 1:
                walk(child, depth - 1)

    walk(root, SEARCH_DEPTH)
    if not found:
        raise RunError(f"{root} holds no run ({CONFIG}) or study ({STUDY_CONFIG})")
    return found


def collect(root: Path) -> dict:
    """Return {"folder", "kind", "runs": [run status, ...], "counts": {state: n}} for DIR."""
    root = Path(root)
    entries = find_runs(root)
    kind = ("study" if (root / STUDY_CONFIG).is_file()
            else "run" if (root / CONFIG).is_file() else "folder")
    runs = [run_status(folder, name, **values) for folder, name, values in entries]
    counts: dict[str, int] = {}
    for run in runs:
        counts[run["state"]] = counts.get(run["state"], 0) + 1
    return {"folder": str(root), "kind": kind, "runs": runs, "counts": counts}


# --- text -----------------------------------------------------------------------------------------


def duration(seconds: float | None) -> str:
    """Return seconds as 45s, 12m05s or 3h07m."""
    if seconds is None:
        return "-"
    seconds = int(round(seconds))
    if seconds < 60:
        return f"{seconds}s"
    if seconds < 3600:
        return f"{seconds // 60}m{seconds % 60:02d}s"
    return f"{seconds // 3600}h{seconds % 3600 // 60:02d}m"


def state_text(run: dict) -> str:
    if run["state"] == "running":
        return f"running (pid {run['pid']})" if run["pid"] else "running"
    if run["state"] == "idle" and run["pid"]:
        return f"idle (stale lock, pid {run['pid']})"
    return run["state"]


def eta_text(run: dict) -> str:
    if run["eta_s"] is None:
        return "-"
    if run["state"] == "running":
        return f"{duration(run['eta_s'])} (at {run['eta_at'][11:16]})"
    return f"{duration(run['eta_s'])} to go"


def table(report: dict) -> str:
    """Return the status as a text table with a one-line heading."""
    order = ("finished", "running", "idle", "not started")
    counts = ", ".join(f"{report['counts'][s]} {s}" for s in order if s in report["counts"])
    lines = [f"{report['kind']} {report['folder']}: {len(report['runs'])} run"
             f"{'s' if len(report['runs']) != 1 else ''} ({counts})"]
    header = ("run", "condition", "seed", "generations", "best M_bar (gen)", "post-evaluated",
              "state", "ETA")
    rows = [header]
    for run in report["runs"]:
        planned = run["generations_planned"]
        best = ("-" if run["best_M_bar"] is None
                else f"{run['best_M_bar']:.4f} ({run['best_M_bar_generation']})")
        rows.append((run["run"], run["condition"] or "-",
                     "-" if run["seed"] is None else str(run["seed"]),
                     f"{run['generations_done']}/{planned if planned is not None else '?'}",
                     best, run["postevaluated"], state_text(run), eta_text(run)))
    widths = [max(len(str(row[i])) for row in rows) for i in range(len(header))]
    lines += ["  ".join(str(cell).ljust(width) for cell, width in zip(row, widths)).rstrip()
              for row in rows]
    return "\n".join(lines)
