"""One evolutionary run as a folder: resolved config, statistics, best groups, archive, checkpoint.

Layout of a run folder (result files are byte-identical between two runs of the same config):

    config.yaml            the resolved configuration (condition, seed and generations included)
    generations.csv        one row of statistics per generation
    best_groups.npy        float64 (generations, R, genes): the best group of every generation
    best_L_groups.npy      multi only: the non-dominated group of highest L_bar, per generation
    archive_groups.npy     float64 (K, R, genes): the archived groups of the last N generations
    archive.csv            one row per archived group: generation, place, scores, row in the .npy
    summary.json           written last: the run is finished when it exists
    checkpoint.npz         algorithm state and log lengths, rewritten atomically every k gens
    timings.log            wall-clock seconds (and robot-steps) per generation (not a result file)
    populations/           with evolution.population_every = k > 0: generation_NNNNN.npz every k
                           generations, the generation's whole population with its scores
                           (groups, M_bar, L_bar, F_bar: clonal and single the groups evaluated,
                           multi its survivors P(g)); not a result file, written atomically,
                           rewritten identically when a resumed run passes the generation again
    .lock                  flock'ed by the process running the folder; holds its pid and host

Every name inside is relative: a folder can be moved or copied elsewhere and resumed there.

While a run is going, the .npy files are raw float64 logs (`*.bin`); every log is append-only and
the checkpoint records its length, so a resumed run truncates the logs to the checkpoint and
re-appends exactly the bytes an uninterrupted run writes. `summary.json` is written after the
.npy files; the raw logs are removed after it.

Growing a run: `--generations N --resume` continues a run (finished or not) to N generations.
The result is byte-identical to a run started with N: the algorithm never reads the planned
number of generations, and the archive window of the last `archive_last_generations` only moves
forward when N grows, so the archive of the shorter run holds every generation the window of N
keeps; `finish` drops the older rows (and renumbers `row`). Settings that cannot change the
result files (EXECUTION_KEYS) may differ on resume; the folder's config.yaml keeps its values.
"""

from __future__ import annotations

import fcntl
import json
import os
import socket
import sys
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable, Mapping

import numpy as np

from taskalloc_ros.core.config import Config, ConfigError, load_config
from taskalloc_ros.evolution.algorithms import Algorithm, ToldGeneration, make_algorithm
from taskalloc_ros.storage import (csv_line, fsync_dir, json_bytes, npy_bytes, npz_bytes, number,
                                   sha256, write_atomic)

CONFIG = "config.yaml"
GENERATIONS = "generations.csv"
ARCHIVE_INDEX = "archive.csv"
SUMMARY = "summary.json"
CHECKPOINT = "checkpoint.npz"
TIMINGS = "timings.log"
POPULATIONS = "populations"
LOCK = ".lock"
ARCHIVE_LOG = "archive_log.csv"  # the untrimmed archive.csv while `finish` trims a grown run
GROUP_LOGS = ("best_groups", "best_L_groups", "archive_groups")
TEXT_LOGS = (GENERATIONS, ARCHIVE_INDEX)

GENERATION_COLUMNS = (
    "generation",
    "evaluations",
    "max_M_bar",
    "mean_M_bar",
    "max_L_bar",
    "mean_L_bar",
    "max_F_bar",
    "mean_F_bar",
    "best_group",
    "best_M_bar",
    "best_L_bar",
    "best_F_bar",
    "best_L_group",
    "best_L_group_M_bar",
    "best_L_group_L_bar",
    "pareto_front_size",
    "gene_sd",
)
ARCHIVE_COLUMNS = ("generation", "place", "group", "M_bar", "L_bar", "F_bar", "row")

# (groups, generation) -> (M_bar, L_bar), both float64 (groups,)
Evaluator = Callable[[np.ndarray, int], tuple[np.ndarray, np.ndarray]]
EVALUATORS = ("batch", "graph")  # evolution.evaluator's choices: engines of core.engines


class RunError(Exception):
    """The run cannot start or go on: the message says why (bad folder, other run, ...)."""


# --- evaluators -----------------------------------------------------------------------------


def make_evaluator(cfg: Config, name: str | None = None) -> Evaluator:
    """Return the evaluator named by `name` or cfg's evolution.evaluator (batch or graph).

    Evaluators are evaluation engines, chosen by name in `core.engines` (the graph's is
    registered from above): evolution never imports the graph.
    """
    name = name or cfg["evolution"]["evaluator"]
    seed = int(cfg["evolution"]["seed"])
    try:
        from taskalloc_ros.core import engines
        from taskalloc_ros.core.evaluate import STREAM_EVOLUTION
    except ImportError as error:
        raise RunError(
            f"the evaluation API (taskalloc_ros.core.evaluate) is not available: {error}"
        )
    if name not in EVALUATORS:
        raise RunError(f"unknown evaluator {name!r} (known: {', '.join(EVALUATORS)})")
    try:
        evaluate_groups = engines.get(name)
    except ImportError as error:
        raise RunError(f"the {name} evaluator is not available: {error}")

    def evaluate(groups: np.ndarray, generation: int):
        result = evaluate_groups(
            groups, cfg, run_seed=seed, generation=generation, stream=STREAM_EVOLUTION
        )
        # robot-steps simulated, for timings.log (study throughput, `taskalloc bench study`)
        evaluate.robot_steps = int(result.steps_run.sum()) * int(result.tasks.shape[-1])
        return result.M_bar, result.L_bar

    return evaluate


# --- files (their bytes and atomic writes: taskalloc_ros.storage) ---------------------------


def flat_items(node: Any, prefix: str = "") -> dict[str, Any]:
    """Return a nested mapping as {dotted key: leaf value}."""
    if isinstance(node, Mapping):
        items: dict[str, Any] = {}
        for key, child in node.items():
            items.update(flat_items(child, f"{prefix}{key}."))
        return items
    return {prefix[:-1]: node}


def config_differences(mine: Config, theirs: Config) -> list[str]:
    """Return 'key: folder has X, this run has Y' for every differing key."""
    a, b = flat_items(theirs.to_dict()), flat_items(mine.to_dict())
    return [
        f"{key}: folder has {a.get(key, '(absent)')!r}, this run has {b.get(key, '(absent)')!r}"
        for key in sorted(set(a) | set(b))
        if a.get(key) != b.get(key)
    ]


# Settings that decide how a run is computed, not what it computes: the result files
# (generations.csv, the .npy files, archive.csv, summary.json but for config.yaml's digest) are
# the same whatever their values. A key starting with one of these (or equal to it) is ignored
# by the "different run" check; every other key counts, keys added later included.
EXECUTION_KEYS = (
    "engine.",                       # threads, slots: tested not to change a result
    "graph.",                        # the graph's transport, timeouts, retries, replays, markers
    "evolution.evaluator",           # batch or graph: the same numbers (test_graph_record.py)
    "evolution.checkpoint_every",    # checkpoints are not result files
    "evolution.population_every",    # nor are population snapshots
    "postevaluation.",               # read by `taskalloc postevaluate`, from its own overlays too
    "study.",                        # which runs a study holds, not what one run computes
)
GROUP_SIZE_KEYS = {"clonal": "evolution.groups_clonal", "single": "evolution.groups_single",
                   "multi": "evolution.groups_multi"}


def is_execution_key(key: str, condition: str) -> bool:
    """Return True when `key` cannot change the result files of a run of `condition`."""
    if any(key == name or (name.endswith(".") and key.startswith(name))
           for name in EXECUTION_KEYS):
        return True
    # a run reads only its condition's population size (Algorithm.groups_key)
    return bool(condition) and key in GROUP_SIZE_KEYS.values() \
        and key != GROUP_SIZE_KEYS.get(condition)


def result_differences(mine: Config, theirs: Config, *, allow: tuple[str, ...] = (),
                       condition: str | None = None) -> list[str]:
    """Return config_differences for the keys that change a run's results (and not in allow).

    `condition` defaults to theirs; "" (a study: every condition) keeps every population size.
    """
    if condition is None:
        condition = str(theirs["evolution"]["condition"])
    return [line for line in config_differences(mine, theirs)
            if not is_execution_key(line.split(":", 1)[0], condition)
            and line.split(":", 1)[0] not in allow]


# --- the folder -----------------------------------------------------------------------------


@dataclass(frozen=True)
class RunFolder:
    """Paths of one run folder."""

    path: Path

    def __truediv__(self, name: str) -> Path:
        return self.path / name

    def group_log(self, name: str) -> Path:
        return self.path / f"{name}.bin"

    def group_file(self, name: str) -> Path:
        return self.path / f"{name}.npy"

    def exists(self) -> bool:
        return self.path.exists()

    def entries(self) -> list[str]:
        """Return the folder's entries other than our own temporary files."""
        if not self.path.is_dir():
            return []
        return sorted(p.name for p in self.path.iterdir()
                      if not p.name.endswith(".tmp") and p.name != LOCK)

    def lock(self) -> "FolderLock":
        """Hold the folder's lock (released when the process ends); RunError if already held."""
        self.path.mkdir(parents=True, exist_ok=True)
        handle = open(self.path / LOCK, "a")
        for _attempt in range(3):  # `taskalloc status` probes the lock for an instant
            try:
                fcntl.flock(handle, fcntl.LOCK_EX | fcntl.LOCK_NB)
                return FolderLock(handle)
            except OSError:
                time.sleep(0.05)
        handle.close()
        raise RunError(f"{self.path} is being run by another process")


class FolderLock:
    """A held folder lock; the lock file names the holder (pid, host) until it is released."""

    def __init__(self, handle):
        self.handle = handle
        handle.truncate(0)
        since = time.strftime("%Y-%m-%dT%H:%M:%S")
        handle.write(f"{os.getpid()} {socket.gethostname()} {since}\n")
        handle.flush()

    def close(self) -> None:
        if self.handle.closed:
            return
        try:
            self.handle.truncate(0)
        finally:
            self.handle.close()


def lock_holder(folder: Path) -> tuple[bool, str]:
    """Return (held, what the lock file says) without disturbing a holder for long."""
    try:
        handle = open(Path(folder) / LOCK, "r")
    except OSError:
        return False, ""
    with handle:
        try:
            fcntl.flock(handle, fcntl.LOCK_SH | fcntl.LOCK_NB)
        except OSError:
            return True, handle.read().strip()
        try:  # nobody holds it: what it says is stale (a killed holder's)
            return False, handle.read().strip()
        finally:
            fcntl.flock(handle, fcntl.LOCK_UN)


def check_writable(path: Path) -> None:
    """Raise RunError unless `path` is, or can be created as, a writable folder."""
    if path.exists():
        if not path.is_dir():
            raise RunError(f"output folder {path} exists and is not a folder")
        if not os.access(path, os.W_OK | os.X_OK):
            raise RunError(f"output folder {path} is not writable")
        return
    ancestor = path.parent
    while not ancestor.exists() and ancestor != ancestor.parent:
        ancestor = ancestor.parent
    if not ancestor.is_dir():
        raise RunError(f"output folder {path} cannot be created: {ancestor} is not a folder")
    if not os.access(ancestor, os.W_OK | os.X_OK):
        raise RunError(f"output folder {path} cannot be created: {ancestor} is not writable")


def folder_config(folder: RunFolder) -> Config:
    """Return the config recorded in a run folder."""
    try:
        return load_config(folder / CONFIG)
    except ConfigError as error:
        raise RunError(f"{folder.path} holds a config that this version cannot read: {error}")


def refuse_other_run(folder: RunFolder, cfg: Config, recorded: Config | None = None) -> None:
    """Raise RunError when the folder's config.yaml is another run (a key that changes results).

    evolution.generations may differ (the run is grown or its plan changed: check_new_plan).
    """
    recorded = recorded or folder_config(folder)
    differences = result_differences(cfg, recorded, allow=("evolution.generations",))
    if differences:
        shown = "; ".join(differences[:5]) + (" ..." if len(differences) > 5 else "")
        raise RunError(
            f"{folder.path} holds a different run (refusing to overwrite it): {shown}"
        )


def planned_generations(cfg: Config) -> int:
    return int(cfg["evolution"]["generations"])


def first_archived(generations: int, cfg: Config) -> int:
    """Return the first generation a run of `generations` archives."""
    return max(0, generations - int(cfg["evolution"]["archive_last_generations"]))


def archived_generations(folder: RunFolder, finished: bool, length: int) -> set[int]:
    """Return the generations archive.csv holds (up to its checkpoint length, if unfinished)."""
    path = folder / ARCHIVE_INDEX
    if not finished and (folder / ARCHIVE_LOG).exists():
        path = folder / ARCHIVE_LOG
    data = path.read_bytes()
    if not finished:
        data = data[:length]
    return {int(line.split(b",", 1)[0]) for line in data.splitlines()[1:] if line}


def check_new_plan(folder: RunFolder, cfg: Config, planned: int) -> None:
    """Raise RunError unless the run can go on to cfg's generations as a run started with them."""
    wanted = planned_generations(cfg)
    finished = (folder / SUMMARY).exists()
    _, meta = read_checkpoint(folder)
    done = int(meta["generations_done"])
    if done > wanted:
        raise RunError(
            f"{folder.path} has run {done} generations already (of {planned} planned): "
            f"evolution.generations {wanted} would cut it back; a run can only grow")
    needed = set(range(first_archived(wanted, cfg), done))
    missing = sorted(needed - archived_generations(
        folder, finished, int(meta["lengths"][ARCHIVE_INDEX])))
    if missing:
        raise RunError(
            f"{folder.path} cannot go on to {wanted} generations as a run started with "
            f"{wanted}: its archive (evolution.archive_last_generations "
            f"{cfg['evolution']['archive_last_generations']}, planned for {planned}) lacks "
            f"generations {missing[0]}..{missing[-1]}; plan {planned} or more generations, "
            "or run it in a new folder")


def folder_status(folder: RunFolder, cfg: Config, resume: bool) -> str:
    """Return 'fresh', 'resume', 'grow' or 'finished' for this run and folder, or raise RunError.

    'grow': the folder's run (finished or not) goes on to another number of generations.
    """
    entries = folder.entries()
    if not entries:
        return "fresh"
    if CONFIG not in entries:
        raise RunError(
            f"{folder.path} is not empty and holds no run ({CONFIG} missing); "
            "choose another folder"
        )
    recorded = folder_config(folder)
    refuse_other_run(folder, cfg, recorded)
    planned, wanted = planned_generations(recorded), planned_generations(cfg)
    if not resume:
        grow = f" (to grow it to {wanted} generations)" if wanted != planned else ""
        raise RunError(f"{folder.path} already holds this run ({planned} generations); "
                       f"pass --resume to continue it{grow}")
    if planned == wanted:
        if SUMMARY in entries:
            return "finished"
        return "resume" if CHECKPOINT in entries else "fresh"
    if CHECKPOINT not in entries:
        if SUMMARY in entries:
            raise RunError(f"{folder.path} holds a finished run without {CHECKPOINT}: "
                           "it cannot be grown")
        return "fresh"
    check_new_plan(folder, cfg, planned)
    return "grow"


# --- the logs -------------------------------------------------------------------------------


class Recorder:
    """The append-only logs of a run; `sync()` makes them durable and returns their lengths."""

    def __init__(self, folder: RunFolder, group_logs: tuple[str, ...]):
        self.folder = folder
        self.names = tuple(TEXT_LOGS) + tuple(f"{name}.bin" for name in group_logs)
        self.handles: dict[str, Any] = {}
        self.archive_rows = 0

    def create(self) -> dict[str, int]:
        """Start every log anew (with CSV headers) and return their lengths."""
        headers = {
            GENERATIONS: csv_line(GENERATION_COLUMNS),
            ARCHIVE_INDEX: csv_line(ARCHIVE_COLUMNS),
        }
        for name in self.names:
            with open(self.folder / name, "wb") as handle:
                handle.write(headers.get(name, b""))
        return self.open()

    def reopen(self, lengths: Mapping[str, int], archive_rows: int) -> None:
        """Cut every log back to a checkpoint's lengths and reopen it for appending."""
        for name in self.names:
            path = self.folder / name
            if not path.exists() or path.stat().st_size < lengths[name]:
                raise RunError(
                    f"{path} is shorter than its checkpoint says: the folder is damaged"
                )
            with open(path, "r+b") as handle:
                handle.truncate(lengths[name])
        self.archive_rows = archive_rows
        self.open()

    def open(self) -> dict[str, int]:
        for name in self.names:
            self.handles[name] = open(self.folder / name, "ab")
        return self.sync()

    def sync(self) -> dict[str, int]:
        """Flush and fsync every log, return their lengths in bytes."""
        lengths = {}
        for name, handle in self.handles.items():
            handle.flush()
            os.fsync(handle.fileno())
            lengths[name] = handle.tell()
        return lengths

    def close(self) -> None:
        for handle in self.handles.values():
            handle.close()
        self.handles.clear()

    def write_groups(self, name: str, groups: np.ndarray) -> None:
        self.handles[f"{name}.bin"].write(np.ascontiguousarray(groups, dtype="<f8").tobytes())

    def append(self, told: ToldGeneration, *, evaluations: int, archived: bool) -> None:
        """Append one generation's statistics, best group(s) and (if `archived`) archive rows."""
        self.handles[GENERATIONS].write(csv_line(generation_row(told, evaluations)))
        self.write_groups("best_groups", told.groups[told.best][None])
        if "best_L_groups.bin" in self.handles:
            self.write_groups("best_L_groups", told.groups[told.best_L][None])
        if not archived:
            return
        self.write_groups("archive_groups", told.groups[told.archive])
        for place, group in enumerate(told.archive):
            row = (
                told.number, place, int(group), number(told.M_bar[group]),
                number(told.L_bar[group]), number(told.F_bar[group]), self.archive_rows,
            )
            self.handles[ARCHIVE_INDEX].write(csv_line(row))
            self.archive_rows += 1


def generation_row(told: ToldGeneration, evaluations: int) -> list:
    """Return the generations.csv row of a told generation."""
    best, plastic = told.best, told.best_L
    plastic_columns = (
        [plastic, number(told.M_bar[plastic]), number(told.L_bar[plastic])]
        if plastic >= 0 else ["", "", ""]
    )
    return [
        told.number,
        evaluations,
        number(told.M_bar.max()),
        number(told.M_bar.mean()),
        number(told.L_bar.max()),
        number(told.L_bar.mean()),
        number(told.F_bar.max()),
        number(told.F_bar.mean()),
        best,
        number(told.M_bar[best]),
        number(told.L_bar[best]),
        number(told.F_bar[best]),
        *plastic_columns,
        len(told.front),
        number(told.groups.reshape(-1, told.groups.shape[-1]).std(axis=0).mean()),
    ]


# --- checkpoints ----------------------------------------------------------------------------


def write_checkpoint(folder: RunFolder, state: Mapping, meta: Mapping) -> None:
    """Write the algorithm state and the run's bookkeeping atomically."""
    arrays = {f"state__{k}": v for k, v in state.items() if isinstance(v, np.ndarray)}
    plain = {k: v for k, v in state.items() if not isinstance(v, np.ndarray)}
    record = json.dumps({"state": plain, "meta": dict(meta)}, sort_keys=True)
    write_atomic(folder / CHECKPOINT, npz_bytes(record=np.array(record), **arrays))


def read_checkpoint(folder: RunFolder) -> tuple[dict, dict]:
    """Return (algorithm state, meta) of the folder's checkpoint."""
    try:
        with np.load(folder / CHECKPOINT, allow_pickle=False) as data:
            record = json.loads(str(data["record"]))
            state = dict(record["state"])
            for key in data.files:
                if key.startswith("state__"):
                    state[key[len("state__"):]] = data[key]
    except (OSError, ValueError, KeyError) as error:
        raise RunError(f"{folder / CHECKPOINT} cannot be read: {error}")
    return state, record["meta"]


# --- the run --------------------------------------------------------------------------------


@dataclass
class RunPlan:
    """Everything a run needs, checked before anything is written."""

    folder: RunFolder
    cfg: Config
    algorithm: Algorithm
    evaluator: Evaluator
    status: str

    @property
    def generations(self) -> int:
        return int(self.cfg["evolution"]["generations"])

    @property
    def group_logs(self) -> tuple[str, ...]:
        if self.algorithm.condition == "multi":
            return GROUP_LOGS
        return tuple(name for name in GROUP_LOGS if name != "best_L_groups")

    @property
    def first_archived(self) -> int:
        return first_archived(self.generations, self.cfg)


def plan_run(
    out: str | Path, cfg: Config, *, resume: bool = False, evaluator: Evaluator | None = None
) -> RunPlan:
    """Check config, evaluator and folder (ConfigError/RunError); write nothing."""
    algorithm = make_algorithm(cfg)
    evaluator = evaluator or make_evaluator(cfg)
    folder = RunFolder(Path(out))
    check_writable(folder.path)
    return RunPlan(folder, cfg, algorithm, evaluator, folder_status(folder, cfg, resume))


def start(plan: RunPlan, recorder: Recorder) -> int:
    """Create or reopen the run's files; return the first generation still to run."""
    folder, algorithm = plan.folder, plan.algorithm
    if plan.status in ("resume", "grow"):
        if plan.status == "grow":
            grow(plan)
        restore_archive_log(folder)
        state, meta = read_checkpoint(folder)
        algorithm.load_state(state)
        recorder.reopen(meta["lengths"], meta["archive_rows"])
        return int(meta["generations_done"])
    folder.path.mkdir(parents=True, exist_ok=True)
    write_atomic(folder / CONFIG, plan.cfg.dump_yaml().encode("utf-8"))
    lengths = recorder.create()
    checkpoint(plan, recorder, lengths)
    return 0


def grow(plan: RunPlan) -> None:
    """Reopen a finished run, then record the new number of generations in config.yaml.

    The folder's own values of the other keys stay (they equal this run's, or cannot change
    its results), so config.yaml is the one a run started with these generations writes.
    """
    folder = plan.folder
    if (folder / SUMMARY).exists():
        reopen_finished(plan)
    recorded = folder_config(folder).with_overrides(
        {"evolution": {"generations": plan.generations}}, source="grown run")
    write_atomic(folder / CONFIG, recorded.dump_yaml().encode("utf-8"))


def reopen_finished(plan: RunPlan) -> None:
    """Turn a finished folder back into raw logs and a checkpoint that matches its final files.

    Order: raw logs, checkpoint, then summary.json goes (the folder is unfinished from then on),
    then the .npy files; a crash at any point leaves a folder that resumes or grows again.
    """
    folder = plan.folder
    state, meta = read_checkpoint(folder)
    lengths = {name: (folder / name).stat().st_size for name in TEXT_LOGS}
    for name in plan.group_logs:
        groups = np.load(folder.group_file(name), allow_pickle=False)
        data = np.ascontiguousarray(groups, dtype="<f8").tobytes()
        write_atomic(folder.group_log(name), data)
        lengths[f"{name}.bin"] = len(data)
    write_checkpoint(folder, state, {**meta, "lengths": lengths,
                                     "archive_rows": recorder_rows(folder)})
    (folder / SUMMARY).unlink()
    fsync_dir(folder.path)
    for name in plan.group_logs:
        folder.group_file(name).unlink(missing_ok=True)
    fsync_dir(folder.path)


def restore_archive_log(folder: RunFolder) -> None:
    """Put back the untrimmed archive.csv of a run killed while `finish` trimmed it."""
    if (folder / ARCHIVE_LOG).exists():
        os.replace(folder / ARCHIVE_LOG, folder / ARCHIVE_INDEX)
        fsync_dir(folder.path)


def checkpoint(
    plan: RunPlan, recorder: Recorder, lengths: Mapping[str, int] | None = None
) -> None:
    """Make the logs durable, then record them and the algorithm state in the checkpoint."""
    lengths = dict(lengths or recorder.sync())
    meta = {
        "generations_done": plan.algorithm.generation,
        "lengths": lengths,
        "archive_rows": recorder.archive_rows,
    }
    write_checkpoint(plan.folder, plan.algorithm.save_state(), meta)


def finish(plan: RunPlan, recorder: Recorder) -> dict:
    """Turn the raw logs into .npy files, write summary.json, remove the raw logs."""
    recorder.sync()
    recorder.close()
    folder, algorithm = plan.folder, plan.algorithm
    shape = (algorithm.robots, algorithm.genes)
    dropped = trim_archive(plan)
    for name in plan.group_logs:
        groups = np.fromfile(folder.group_log(name), dtype="<f8").reshape(-1, *shape)
        if name == "archive_groups":
            groups = groups[dropped:]
        write_atomic(folder.group_file(name), npy_bytes(groups))
    summary = make_summary(plan)
    write_atomic(folder / SUMMARY, json_bytes(summary))
    remove_raw_logs(plan)
    return summary


def trim_archive(plan: RunPlan) -> int:
    """Drop the archive rows before the run's window (a grown run has some); return how many.

    The untrimmed archive.csv stays linked as ARCHIVE_LOG until summary.json is written, so
    that a run killed in between resumes from logs that match its checkpoint.
    """
    path = plan.folder / ARCHIVE_INDEX
    lines = path.read_bytes().splitlines(keepends=True)
    rows = lines[1:]
    dropped = next((i for i, line in enumerate(rows)
                    if int(line.split(b",", 1)[0]) >= plan.first_archived), len(rows))
    if dropped:
        if not (plan.folder / ARCHIVE_LOG).exists():
            try:
                os.link(path, plan.folder / ARCHIVE_LOG)
            except OSError:  # a file system without hard links
                write_atomic(plan.folder / ARCHIVE_LOG, path.read_bytes())
        kept = []
        for line in rows[dropped:]:
            fields = line.decode("ascii").rstrip("\n").split(",")
            fields[-1] = str(int(fields[-1]) - dropped)      # the row in archive_groups.npy
            kept.append(csv_line(fields))
        write_atomic(path, lines[0] + b"".join(kept))
    return dropped


def remove_raw_logs(plan: RunPlan) -> None:
    """Delete the raw .bin logs (and an untrimmed archive log) of a finished run."""
    for name in GROUP_LOGS:
        plan.folder.group_log(name).unlink(missing_ok=True)
    (plan.folder / ARCHIVE_LOG).unlink(missing_ok=True)


def make_summary(plan: RunPlan) -> dict:
    """Return the run's summary: what it was, its last generation's best group, file digests."""
    folder, algorithm = plan.folder, plan.algorithm
    last = read_last_row(folder / GENERATIONS)
    files = [CONFIG, GENERATIONS, ARCHIVE_INDEX] + [f"{n}.npy" for n in plan.group_logs]
    return {
        "condition": algorithm.condition,
        "seed": algorithm.seed,
        "generations": plan.generations,
        "groups_per_generation": algorithm.n_groups,
        "robots": algorithm.robots,
        "genes": algorithm.genes,
        "evaluations": int(last["evaluations"]),
        "archive_first_generation": plan.first_archived,
        "archive_groups": recorder_rows(folder),
        "final_best_group": {
            "group": int(last["best_group"]),
            "M_bar": float(last["best_M_bar"]),
            "L_bar": float(last["best_L_bar"]),
            "F_bar": float(last["best_F_bar"]),
        },
        "files": {name: sha256(folder / name) for name in files},
    }


def recorder_rows(folder: RunFolder) -> int:
    """Return the number of archived groups (rows of archive.csv)."""
    with open(folder / ARCHIVE_INDEX, "rb") as handle:
        return sum(1 for _ in handle) - 1


def read_last_row(path: Path) -> dict[str, str]:
    """Return the last row of a CSV file as {column: text}."""
    lines = path.read_text(encoding="ascii").splitlines()
    return dict(zip(lines[0].split(","), lines[-1].split(",")))


def finished_summary(plan: RunPlan) -> dict:
    """Return the summary of an already finished run (and tidy leftovers of its last moments)."""
    remove_raw_logs(plan)
    return json.loads((plan.folder / SUMMARY).read_text(encoding="utf-8"))


class Progress:
    """A tqdm bar on stderr: generation, best M_bar and L_bar, seconds per generation."""

    def __init__(self, plan: RunPlan, first: int, enabled: bool):
        self.bar = None
        if enabled:
            from tqdm import tqdm

            label = f"{plan.algorithm.condition} seed {plan.algorithm.seed}"
            self.bar = tqdm(total=plan.generations, initial=first, desc=label, unit="gen",
                            file=sys.stderr, dynamic_ncols=True)

    def update(self, told: ToldGeneration, seconds: float) -> None:
        if self.bar is None:
            return
        self.bar.set_postfix(
            best_M=f"{told.M_bar[told.best]:.3f}", best_L=f"{told.L_bar[told.best]:.3f}",
            s_per_gen=f"{seconds:.2f}", refresh=False,
        )
        self.bar.update(1)

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()


def population_file(folder: RunFolder, generation: int) -> Path:
    """Return the path of a generation's population snapshot."""
    return folder / POPULATIONS / f"generation_{generation:05d}.npz"


def write_population(folder: RunFolder, told: ToldGeneration) -> None:
    """Write a told generation's population (ToldGeneration.groups) with its scores."""
    path = population_file(folder, told.number)
    path.parent.mkdir(exist_ok=True)
    write_atomic(path, npz_bytes(groups=told.groups, M_bar=told.M_bar, L_bar=told.L_bar,
                                 F_bar=told.F_bar))


def read_population(folder: str | Path, generation: int) -> dict[str, np.ndarray]:
    """Return a population snapshot {groups, M_bar, L_bar, F_bar}; RunError if absent."""
    path = population_file(RunFolder(Path(folder)), generation)
    if not path.exists():
        raise RunError(f"{path} does not exist: the run kept no population of generation "
                       f"{generation} (evolution.population_every)")
    with np.load(path) as data:
        return {name: data[name] for name in data.files}


def run_generations(plan: RunPlan, recorder: Recorder, first: int, progress: bool) -> None:
    """Ask, evaluate, tell and record each remaining generation; checkpoint every k."""
    algorithm, every = plan.algorithm, int(plan.cfg["evolution"]["checkpoint_every"])
    snapshot_every = int(plan.cfg["evolution"]["population_every"])
    bar = Progress(plan, first, progress)
    with open(plan.folder / TIMINGS, "a", encoding="utf-8") as timings:
        timings.write(f"# {time.strftime('%Y-%m-%dT%H:%M:%S')} from generation {first}\n")
        try:
            for generation in range(first, plan.generations):
                began = time.perf_counter()
                M_bar, L_bar = plan.evaluator(algorithm.ask(), generation)
                evaluated = time.perf_counter()
                told = algorithm.tell(M_bar, L_bar)
                recorder.append(
                    told,
                    evaluations=algorithm.evaluations(),
                    archived=generation >= plan.first_archived,
                )
                if snapshot_every and told.number % snapshot_every == 0:
                    write_population(plan.folder, told)
                if algorithm.generation % every == 0 or algorithm.generation == plan.generations:
                    checkpoint(plan, recorder)
                seconds = time.perf_counter() - began
                steps = getattr(plan.evaluator, "robot_steps", None)
                timings.write(
                    f"generation {generation} evaluate_s {evaluated - began:.4f} "
                    f"total_s {seconds:.4f}"
                    + ("" if steps is None else f" robot_steps {steps}") + "\n"
                )
                timings.flush()
                bar.update(told, seconds)
        finally:
            bar.close()


def run_evolution(
    out: str | Path,
    cfg: Config,
    *,
    resume: bool = False,
    evaluator: Evaluator | None = None,
    progress: bool = False,
) -> dict:
    """Run (or resume, or just report) one evolutionary run in `out`; return its summary."""
    plan = plan_run(out, cfg, resume=resume, evaluator=evaluator)
    if plan.status == "finished":
        return finished_summary(plan)
    lock = plan.folder.lock()
    recorder = Recorder(plan.folder, plan.group_logs)
    try:
        plan.status = folder_status(plan.folder, cfg, resume)  # again, now that it is ours
        if plan.status == "finished":
            return finished_summary(plan)
        first = start(plan, recorder)
        run_generations(plan, recorder, first, progress)
        return finish(plan, recorder)
    finally:
        recorder.close()
        lock.close()


def load_results(out: str | Path) -> dict[str, np.ndarray]:
    """Return a run folder's best groups and archive (finished, or up to its last checkpoint)."""
    folder = RunFolder(Path(out))
    cfg = folder_config(folder)
    shape = (int(cfg["trial"]["robots"]), int(cfg["evolution"]["genes"]))
    lengths = None if (folder / SUMMARY).exists() else read_checkpoint(folder)[1]["lengths"]
    results = {}
    for name in GROUP_LOGS:
        if lengths is None and folder.group_file(name).exists():
            results[name] = np.load(folder.group_file(name))
        elif lengths and f"{name}.bin" in lengths:
            count = lengths[f"{name}.bin"] // 8
            raw = np.fromfile(folder.group_log(name), dtype="<f8", count=count)
            results[name] = raw.reshape(-1, *shape)
    return results
