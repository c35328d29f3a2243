"""A study: every condition x seed of the config's `study` section, each run in its own folder.

    study.yaml                      the resolved study config (a different study is refused)
    <condition>/seed_<seed>/        one run folder per (condition, seed), see run.py
    study.csv                       one row per run, written when the study ends

Runs go to a local process pool, or to a Ray cluster (`ray_address`). A study resumes: finished
runs are skipped and interrupted ones resumed from their checkpoints; with more
`evolution.generations` the study grows (each run as `taskalloc evolve --resume` grows it), and
settings that cannot change results may differ. On Ray, a worker that sees the study folder (a
shared file system) writes its run folder in place; one that does not runs in a temporary folder
(seeded with the run's partial folder, if any) and sends the files back.
"""

from __future__ import annotations

import multiprocessing
import os
import sys
import tempfile
import threading
import time
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from dataclasses import dataclass
from pathlib import Path
from typing import Callable, Iterable, Mapping

from taskalloc_ros.core.config import Config, ConfigError
from taskalloc_ros.evolution.run import (SUMMARY, RunError, check_writable, config_differences,
                                         plan_run, run_evolution)
from taskalloc_ros.evolution.run import RunFolder, folder_status, result_differences
from taskalloc_ros.storage import csv_line, fsync_dir, number, sha256, write_atomic
from taskalloc_ros.core.config import load_config

STUDY_CONFIG = "study.yaml"
STUDY_TABLE = "study.csv"
PARENT_POLL_S = 1.0  # how often a pool worker checks that the study process is still there
EXIT_PARENT_GONE = 143  # 128 + SIGTERM: the exit of a worker whose study was killed
TABLE_COLUMNS = ("condition", "seed", "status", "generations", "best_M_bar", "best_L_bar",
                 "best_F_bar", "folder")


@dataclass(frozen=True)
class StudyRun:
    """One (condition, seed) of a study and its run folder."""

    condition: str
    seed: int
    folder: Path

    @property
    def name(self) -> str:
        return f"{self.condition}/seed_{self.seed}"


def study_runs(cfg: Config, out: Path) -> list[StudyRun]:
    """Return the study's runs, conditions outer and seeds inner, in config order."""
    study = cfg["study"]
    if not study["conditions"]:
        raise ConfigError("study.conditions: at least one condition is needed")
    if not study["seeds"]:
        raise ConfigError("study.seeds: at least one seed is needed")
    for key in ("conditions", "seeds"):
        if len(set(study[key])) != len(study[key]):
            raise ConfigError(f"study.{key}: {study[key]} repeats a value")
    return [
        StudyRun(condition, int(seed), out / condition / f"seed_{seed}")
        for condition in study["conditions"]
        for seed in study["seeds"]
    ]


def run_config(cfg: Config, run: StudyRun) -> Config:
    """Return the study config with the run's condition and seed."""
    overrides = {"evolution": {"condition": run.condition, "seed": run.seed}}
    return cfg.with_overrides(overrides, source=f"study run {run.name}")


def refuse_other_study(out: Path, cfg: Config) -> Config | None:
    """Raise RunError when `out` holds another study's config; return the recorded one.

    Keys that cannot change a run's results may differ, and evolution.generations (the study
    grows); `study.*` (which runs the study holds) may not.
    """
    path = out / STUDY_CONFIG
    if not path.exists():
        if out.is_dir() and any(not p.name.endswith(".tmp") for p in out.iterdir()):
            raise RunError(f"{out} is not empty and holds no study ({STUDY_CONFIG} missing)")
        return None
    try:
        theirs = load_config(path)
    except ConfigError as error:
        raise RunError(f"{out} holds a study config that this version cannot read: {error}")
    # a study's own condition and seed are overridden by each run's
    differences = [line for line in config_differences(cfg, theirs) if line.startswith("study.")]
    differences += result_differences(cfg, theirs, condition="", allow=(
        "evolution.generations", "evolution.condition", "evolution.seed"))
    if differences:
        raise RunError(f"{out} holds a different study (refusing to overwrite it): "
                       + "; ".join(differences[:5]))
    return theirs


def study_record(cfg: Config, recorded: Config | None) -> Config | None:
    """Return the study.yaml to write: cfg for a new study, the recorded one with cfg's
    generations for a grown one, None when it stays as it is."""
    if recorded is None:
        return cfg
    changes = {"evolution": {"generations": cfg["evolution"]["generations"]}}
    grown = recorded.with_overrides(changes, source="grown study")
    return None if grown.to_dict() == recorded.to_dict() else grown


def plan_study(out: str | Path, cfg: Config, *, ray: bool = False) -> list[StudyRun]:
    """Check everything a study needs before anything is written; return its runs."""
    out = Path(out).resolve()
    runs = study_runs(cfg, out)
    check_writable(out)
    refuse_other_study(out, cfg)
    for run in runs:
        plan_run(run.folder, run_config(cfg, run), resume=True)
    if ray:
        try:
            import ray as _ray  # noqa: F401
        except ImportError:
            raise RunError("--ray needs Ray: pip install 'ray[default]' (the package's ray extra)")
    return runs


# --- one run, wherever it goes --------------------------------------------------------------


def run_one(folder: str, cfg: Config) -> dict:
    """Run or resume one study run in its folder; return its summary."""
    return run_evolution(folder, cfg, resume=True, progress=False)


def limit_threads(threads: int) -> None:
    """Give this process's batch engine this many threads, before it launches any.

    A spawned worker has imported numba (through the module of its initialiser) before the
    initialiser runs, so numba read its thread count from an environment without this value.
    The variable alone would then clash at the first compile, which re-reads the environment
    and refuses a count that differs from the launched threads': numba's config is re-read here.
    """
    os.environ["NUMBA_NUM_THREADS"] = str(threads)
    numba = sys.modules.get("numba")
    if numba is not None:
        numba.core.config.reload_config()


def start_pool_worker(threads: int, parent: int) -> None:
    """Pool initialiser: limit the engine's threads, and end this worker when its parent dies.

    A study killed by SIGTERM or SIGKILL cannot shut its pool down; without this its workers
    would go on evolving (and holding their run folders' locks) for the rest of their runs.
    A run's files are written atomically, so the interrupted run resumes from its checkpoint.
    """
    limit_threads(threads)

    def watch_parent() -> None:
        while os.getppid() == parent:
            time.sleep(PARENT_POLL_S)
        os._exit(EXIT_PARENT_GONE)

    threading.Thread(target=watch_parent, name="watch-parent", daemon=True).start()


def threads_per_worker(workers: int) -> int:
    """Return the batch engine's threads for each of `workers` processes sharing the cores."""
    return max(1, (os.cpu_count() or 1) // workers)


def worker_pool(workers: int, threads: int | None = None) -> ProcessPoolExecutor:
    """Return a pool of `workers` spawned processes, each ending with this one.

    threads: the batch engine's threads in each worker (default: threads_per_worker).
    """
    threads = threads or threads_per_worker(workers)
    return ProcessPoolExecutor(workers, mp_context=multiprocessing.get_context("spawn"),
                               initializer=start_pool_worker, initargs=(threads, os.getpid()))


def pack_folder(folder: Path) -> dict[str, bytes]:
    """Return a folder's files as {name: bytes}, hidden ones (lock, temporaries) left out."""
    if not folder.is_dir():
        return {}
    return {p.name: p.read_bytes() for p in sorted(folder.iterdir())
            if p.is_file() and not p.name.startswith(".")}


def unpack_folder(files: Mapping[str, bytes], folder: Path) -> None:
    """Write files into a folder, summary.json last (it marks a finished run)."""
    folder.mkdir(parents=True, exist_ok=True)
    for name in sorted(files, key=lambda n: n == SUMMARY):
        write_atomic(folder / name, files[name])
    fsync_dir(folder)


def ray_run_one(folder: str, cfg: Config, study_digest: str, packed: dict[str, bytes],
                threads: int = 1) -> dict:
    """Ray task: run in place on a shared file system, else in a temporary folder and ship back."""
    limit_threads(threads)
    study_file = Path(folder).parent.parent / STUDY_CONFIG
    if study_digest and study_file.is_file() and sha256(study_file) == study_digest:
        return {"summary": run_one(folder, cfg), "files": None}
    with tempfile.TemporaryDirectory(prefix="taskalloc-run-") as tmp:
        local = Path(tmp) / "run"
        if packed:
            unpack_folder(packed, local)
        summary = run_one(str(local), cfg)
        return {"summary": summary, "files": pack_folder(local)}


# --- executors ------------------------------------------------------------------------------

Outcome = tuple[StudyRun, dict | None, str | None]  # run, summary, error


def run_local(runs: list[StudyRun], cfg: Config, workers: int, on_done: Callable) -> None:
    """Run the study's runs in a pool of `workers` spawned processes."""
    with worker_pool(workers) as pool:
        futures = {pool.submit(run_one, str(run.folder), run_config(cfg, run)): run
                   for run in runs}
        pending = set(futures)
        while pending:
            done, pending = wait(pending, return_when=FIRST_COMPLETED)
            for future in done:
                run = futures[future]
                try:
                    on_done((run, future.result(), None))
                except Exception as error:  # noqa: BLE001 - one failed run must not stop the study
                    on_done((run, None, f"{type(error).__name__}: {error}"))


def run_ray(runs: list[StudyRun], cfg: Config, address: str, on_done: Callable, *,
            cpus_per_run: float = 1.0, shared_folder: bool | None = None) -> None:
    """Run the study's runs as Ray tasks (an already initialised Ray is used as it is)."""
    import ray

    if not ray.is_initialized():
        ray.init(address=address, log_to_driver=False)
    task = ray.remote(num_cpus=cpus_per_run, max_retries=2)(ray_run_one)
    study_digest = "" if shared_folder is False else sha256(runs[0].folder.parent.parent
                                                            / STUDY_CONFIG)
    refs = {}
    for run in runs:
        packed = {} if shared_folder else pack_folder(run.folder)
        refs[task.remote(str(run.folder), run_config(cfg, run), study_digest, packed,
                         max(1, int(cpus_per_run)))] = run
    pending = list(refs)
    while pending:
        done, pending = ray.wait(pending, num_returns=1)
        run = refs[done[0]]
        try:
            result = ray.get(done[0])
            if result["files"] is not None:
                unpack_folder(result["files"], run.folder)
            on_done((run, result["summary"], None))
        except Exception as error:  # noqa: BLE001 - one failed run must not stop the study
            on_done((run, None, f"{type(error).__name__}: {error}"))


# --- the study ------------------------------------------------------------------------------


def table_row(run: StudyRun, out: Path, summary: dict | None, error: str | None) -> list:
    """Return the study.csv row of one run."""
    folder = run.folder.relative_to(out).as_posix()
    if summary is None:
        return [run.condition, run.seed, "failed", "", "", "", "", folder]
    best = summary["final_best_group"]
    return [run.condition, run.seed, "finished", summary["generations"], number(best["M_bar"]),
            number(best["L_bar"]), number(best["F_bar"]), folder]


def write_table(out: Path, runs: Iterable[StudyRun], outcomes: Mapping[StudyRun, Outcome]) -> None:
    """Write study.csv, one row per run in study order."""
    lines = [csv_line(TABLE_COLUMNS)]
    lines += [csv_line(table_row(run, out, *outcomes[run][1:])) for run in runs]
    write_atomic(out / STUDY_TABLE, b"".join(lines))


def run_study(out: str | Path, cfg: Config, *, workers: int | None = None,
              ray_address: str | None = None, progress: bool = False,
              cpus_per_run: float = 1.0, shared_folder: bool | None = None) -> list[Outcome]:
    """Run or resume every run of the study; return (run, summary, error) per run, study order."""
    out = Path(out).resolve()
    runs = plan_study(out, cfg, ray=ray_address is not None)
    record = study_record(cfg, refuse_other_study(out, cfg))
    out.mkdir(parents=True, exist_ok=True)
    if record is not None:
        write_atomic(out / STUDY_CONFIG, record.dump_yaml().encode("utf-8"))
    outcomes: dict[StudyRun, Outcome] = {}
    todo = []
    for run in runs:
        if folder_status(RunFolder(run.folder), run_config(cfg, run), True) == "finished":
            outcomes[run] = (run, run_one(str(run.folder), run_config(cfg, run)), None)
        else:
            todo.append(run)
    bar = None
    if progress:
        from tqdm import tqdm

        bar = tqdm(total=len(runs), initial=len(outcomes), desc="study", unit="run",
                   file=sys.stderr, dynamic_ncols=True)

    def on_done(outcome: Outcome) -> None:
        outcomes[outcome[0]] = outcome
        if outcome[2] is not None:
            print(f"taskalloc study: {outcome[0].name} failed: {outcome[2]}", file=sys.stderr)
        if bar is not None:
            bar.update(1)

    try:
        if todo and ray_address is not None:
            run_ray(todo, cfg, ray_address, on_done, cpus_per_run=cpus_per_run,
                    shared_folder=shared_folder)
        elif todo:
            run_local(todo, cfg, workers or min(len(todo), os.cpu_count() or 1), on_done)
    finally:
        if bar is not None:
            bar.close()
    write_table(out, runs, outcomes)
    return [outcomes[run] for run in runs]
