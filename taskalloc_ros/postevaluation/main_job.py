"""The main job (`taskalloc run`, `make run`): evolve, post-evaluate, replay on ROS 2, report.

    <out>/study/        the quick study: every condition x config/quick.yaml's seeds (batch engine)
    <out>/study/<condition>/seed_<seed>/postevaluation/   Section 7's tests of each run
    <out>/replay/       a shipped group (examples/groups/; default: the best evo-aclonal-single
                        one) replayed through the live ROS 2 graph (one process per node) on
                        ABA and BAB: MCAP recording, one GIF per t-sequence, replay.json
    <out>/report/       Table 1, reference points, Wilcoxon tests, Figures 3-7, report.md (with
                        the replay)
    <out>/timings.log   wall-clock seconds of each stage

The quick study shows the workflow (30 generations stay on the stay-home plateau); the replay
shows what the long runs' groups do.

Every stage resumes or reuses: a second run of the same job only redoes what is missing.
"""

from __future__ import annotations

import hashlib
import json
import shutil
import sys
import time
from pathlib import Path
from dataclasses import dataclass
from typing import Callable, Iterable

import numpy as np

from taskalloc_ros.core.config import Config, config_dir, load_config
from taskalloc_ros.evolution.run import RunError
from taskalloc_ros.postevaluation.pipeline import postevaluate_study, read_summary
from taskalloc_ros.postevaluation.report import write_report
from taskalloc_ros.postevaluation.selection import M_OPTIMUM
from taskalloc_ros.storage import json_bytes, write_atomic

DEFAULT_OUT = Path("results") / "main"
STAGES = 4
REPLAY_SEQUENCES = ["ABA", "BAB"]
RENDER_VERSION = 3  # bump when the GIFs' drawing changes: a second run renders them again


def say(message: str) -> None:
    print(message, file=sys.stderr, flush=True)


def stage(number: int, title: str) -> float:
    say(f"\n== [{number}/{STAGES}] {title} ==")
    return time.perf_counter()


def main_config(overlays: Iterable[str | Path] = ()) -> Config:
    """Return config/quick.yaml (with the user's overlays) on the batch engine."""
    cfg = load_config(config_dir() / "quick.yaml", *overlays)
    return cfg.with_overrides({"evolution": {"evaluator": "batch"}}, source="main job")


def best_run(study_dir: Path) -> tuple[str, int, Path, dict]:
    """Return (condition, seed, folder, summary) of the run whose best group scores highest."""
    from taskalloc_ros.postevaluation.pipeline import study_run_folders

    best = None
    for condition, seed, folder in study_run_folders(study_dir):
        summary = read_summary(folder)
        if summary is None:
            continue
        key = summary["best_group"]["M_bar"]
        if best is None or key > best[3]["best_group"]["M_bar"]:
            best = (condition, seed, folder, summary)
    if best is None:
        raise RunError(f"{study_dir}: no post-evaluated run to replay")
    return best


def _paths_in(value, suffix: str) -> list[str]:
    """Return every string in a nested result that names an existing file ending in suffix."""
    found = []
    if isinstance(value, dict):
        for v in value.values():
            found += _paths_in(v, suffix)
    elif isinstance(value, (list, tuple)):
        for v in value:
            found += _paths_in(v, suffix)
    elif isinstance(value, (str, Path)) and str(value).endswith(suffix) and Path(value).is_file():
        found.append(str(value))
    return found


@dataclass
class ReplaySource:
    """The group the main job replays and where it comes from."""

    group: np.ndarray     # (R, 103)
    cfg: Config           # the model it is evaluated with
    seed: int             # run seed of the replay's trials (demo stream)
    condition: str
    label: str            # what the report calls it
    M_bar: float          # its post-evaluated M_bar (held-out stream, E = 80 or the run's)


def shipped_source(which: str | None = None, folder: str | Path | None = None,
                   log: Callable[[str], None] = say) -> ReplaySource | None:
    """Return the shipped group to replay: `which` (a name in examples/groups/ or a path to its
    YAML), by default the one with the highest held-out M_bar; None when nothing is shipped."""
    from taskalloc_ros.postevaluation.shipped import best_shipped, find_shipped, load_shipped

    if which:
        chosen = find_shipped(which, folder)
    else:
        chosen = best_shipped(load_shipped(folder))
        if chosen is None:
            return None
    if chosen.provisional:
        log(f"note: {chosen.name} is a provisional group (a stand-in until the long runs' "
            "groups are shipped)")
    origin = (f"seed {chosen.seed}, generation {chosen.info['generation']}"
              if chosen.info.get("generation") is not None else "not from one run")
    if chosen.info.get("note"):
        log(f"note on {chosen.name}: {chosen.info['note']}")
    return ReplaySource(chosen.group, chosen.cfg, chosen.seed, chosen.condition,
                        f"shipped group `{chosen.name}` ({chosen.info.get('condition_label')}, "
                        f"{origin})", chosen.M_bar)


def study_best_source(study_dir: Path) -> ReplaySource:
    """Return the study's best group (highest post-evaluated M_bar) as the replay's source."""
    condition, seed, folder, summary = best_run(study_dir)
    group = np.load(folder / "postevaluation" / "best_group.npy", allow_pickle=False)
    return ReplaySource(group, load_config(folder / "config.yaml"), seed, condition,
                        f"the study's best group ({condition}/seed_{seed})",
                        float(summary["best_group"]["M_bar"]))


def render_sequence_gifs(mcap: Path, out: Path, sequences: list[str], body_radius_cm: float,
                         every: int = 3) -> list[str]:
    """Render one GIF per t-sequence of a replay's recording; return their paths."""
    from taskalloc_ros.graph.render import frames_from_mcap, render_gif

    frames = frames_from_mcap(mcap)
    gifs = []
    for s, sequence in enumerate(sequences):
        shown = [f for f in frames if f.trial[1] == s]
        if not shown:
            continue
        path = out / f"replay_{s}_{sequence}.gif"
        render_gif(shown, path, every=every, body_radius_cm=body_radius_cm)
        gifs.append(str(path))
    return gifs


def replay_source(source: ReplaySource, out: Path, sequences: list[str],
                  log: Callable[[str], None] = say) -> dict:
    """Replay a group through the live ROS 2 graph (reused when already done)."""
    from taskalloc_ros.postevaluation.shipped import config_hash

    identity = hashlib.sha256(
        source.group.tobytes() + json.dumps([sequences, source.seed, RENDER_VERSION]).encode()
        + config_hash(source.cfg).encode()).hexdigest()[:16]
    record = out / "replay.json"
    if record.exists():
        old = json.loads(record.read_text(encoding="utf-8"))
        if old.get("identity") == identity and all(Path(p).is_file() for p in old.get("gifs", [])):
            log(f"reusing the replay of {source.label} in {out}")
            return old
    from taskalloc_ros.core.evaluate import evaluate_groups
    from taskalloc_ros.core.randomness import STREAM_DEMO

    try:
        from taskalloc_ros.graph.replay import replay_group
    except ImportError as error:
        raise RunError(f"the ROS 2 replay (taskalloc_ros.graph.replay.replay_group) is not "
                       f"available: {error}") from None
    log(f"replaying {source.label} (post-evaluated M_bar {source.M_bar:.3f}) on t-sequence(s) "
        f"{', '.join(sequences)} through the ROS 2 graph, one process per node")
    out.mkdir(parents=True, exist_ok=True)
    for old_gif in out.glob("replay*.gif"):
        old_gif.unlink()
    result = replay_group(source.group, source.cfg, run_seed=source.seed, sequences=sequences,
                          out_dir=out, processes=True, stream=STREAM_DEMO, gif=False)
    gifs = render_sequence_gifs(Path(result["mcap"]), out, sequences,
                                float(source.cfg["robot"]["body_radius_cm"]))
    # the same trials on the batch engine: the graph must give the same numbers
    batch = evaluate_groups(source.group[None], source.cfg, run_seed=source.seed,
                            stream=STREAM_DEMO, sequences=sequences, engine="batch")
    trials = [{"sequence": t.get("sequence_index"), "trial": t.get("trial_index"),
               "environment": t.get("environment"), "task": t.get("task"),
               "m_ev": t.get("m_ev")} for t in _trial_dicts(result.get("trials"))]
    info = {
        "identity": identity, "label": source.label, "condition": source.condition,
        "seed": source.seed, "sequences": sequences, "stream": "demo",
        "postevaluated_M_bar": source.M_bar,
        "M_bar": _number(result.get("M_bar")), "L_bar": _number(result.get("L_bar")),
        "batch_M_bar": float(batch.M_bar[0]), "batch_L_bar": float(batch.L_bar[0]),
        "gifs": gifs, "mcaps": _paths_in(result, ".mcap"),
        "faults": len(result.get("faults") or []), "trials": trials,
        "result": {k: v for k, v in result.items() if k not in ("records", "trials", "faults")},
    }
    write_atomic(record, json_bytes(info, sort_keys=False, default=str))
    return info


def _trial_dicts(trials) -> list[dict]:
    """Return a replay's per-trial results as dicts (records or plain dicts)."""
    out = []
    for t in trials or []:
        record = getattr(t, "record", t)
        if hasattr(record, "to_dict"):
            record = record.to_dict()
        if isinstance(record, dict):
            out.append(record)
    return out


def _number(value):
    try:
        return float(value)
    except (TypeError, ValueError):
        return None


def replay_section(info: dict | None, report_dir: Path, error: str | None) -> str:
    """Return the report's Markdown section on the replay (and copy its GIF beside it)."""
    if info is None:
        return f"The replay through the ROS 2 graph did not run: {error}\n"
    lines = [f"The {info['label']}, post-evaluated M̄ {info['postevaluated_M_bar']:.3f} = "
             f"{100 * info['postevaluated_M_bar'] / M_OPTIMUM:.1f} % of 7, replayed through the "
             f"live ROS 2 graph (simulator, one controller per robot and the evolution manager, "
             f"each in its own process) on t-sequence(s) {', '.join(info['sequences'])} "
             f"(demo stream, run seed {info['seed']})."]
    if info.get("M_bar") is not None:
        same = (abs(info["M_bar"] - info["batch_M_bar"]) < 1e-9
                and abs(info["L_bar"] - info["batch_L_bar"]) < 1e-9)
        lines.append(f" On the graph: M̄ {info['M_bar']:.4f}, L̄ {info['L_bar']:.4f}; the batch "
                     f"engine on the same trials: M̄ {info['batch_M_bar']:.4f}, L̄ "
                     f"{info['batch_L_bar']:.4f} ({'identical' if same else 'DIFFERENT'}); "
                     f"{info.get('faults', 0)} faulted trials.")
    if info.get("trials"):
        lines.append("\n\n| t-sequence | trial | Env | tasks of robots 0..4 | M_ev |\n"
                     "| --- | --- | --- | --- | --- |\n")
        for t in info["trials"]:
            seq = info["sequences"][t["sequence"]] if t["sequence"] is not None else "?"
            lines.append(f"| {seq} | {t['trial']} | {t['environment']} | "
                         f"{' '.join(x or '–' for x in t['task'] or [])} | {float(t['m_ev']):.3f} |\n")
        lines.append("\nTasks: F forager, P patroller, – neither.")
    lines.append("\n\nEach GIF frame's title names the environment, the phase and the robots "
                 "that count as foragers (a visit of more than 100 Phase-2 steps at the red "
                 "light) and patrollers (in the nest at every Phase-2 step) so far.\n\n")
    for gif in info.get("gifs", []):
        name = Path(gif).name
        shutil.copyfile(gif, report_dir / name)
        lines.append(f"![replay]({name})\n\n")
    for mcap in info.get("mcaps", []):
        lines.append(f"Recording: `{mcap}`\n\n")
    return "".join(lines)


def generations_done(study_dir: Path, cfg: Config) -> int:
    """Return the generations recorded so far by every run of the study (generations.csv)."""
    total = 0
    for condition in cfg["study"]["conditions"]:
        for seed in cfg["study"]["seeds"]:
            path = study_dir / condition / f"seed_{seed}" / "generations.csv"
            try:
                with open(path, "rb") as handle:
                    total += max(0, sum(1 for _ in handle) - 1)
            except OSError:
                pass
    return total


def compile_engine_first(cfg: Config, log: Callable[[str], None] = say) -> None:
    """Compile the batch engine here, once, before the runs' processes start (they then load
    it from the cache instead of each compiling it behind a progress bar at 0 %)."""
    from taskalloc_ros.engine.batch import announce_compile

    if not announce_compile(log):
        return
    from taskalloc_ros.core.evaluate import evaluate_groups

    began = time.perf_counter()
    group = np.full((int(cfg["trial"]["robots"]), int(cfg["evolution"]["genes"])), 0.5)
    evaluate_groups(group[None], cfg, run_seed=0, sequences=["A"], engine="batch")
    log(f"compiled in {time.perf_counter() - began:.0f} s")


def evolve_with_progress(study_dir: Path, cfg: Config, workers: int | None):
    """Run the study in a thread; show a bar of the generations its runs have recorded."""
    import threading

    from tqdm import tqdm

    from taskalloc_ros.evolution.study import run_study

    result: dict = {}

    def target():
        try:
            result["outcomes"] = run_study(study_dir, cfg, workers=workers, progress=False)
        except BaseException as error:  # noqa: BLE001 - re-raised in the main thread
            result["error"] = error

    total = (len(cfg["study"]["conditions"]) * len(cfg["study"]["seeds"])
             * int(cfg["evolution"]["generations"]))
    thread = threading.Thread(target=target, daemon=True)
    thread.start()
    with tqdm(total=total, desc="evolution", unit="gen", file=sys.stderr,
              dynamic_ncols=True) as bar:
        while thread.is_alive():
            thread.join(timeout=1.0)
            bar.update(min(total, generations_done(study_dir, cfg)) - bar.n)
        bar.update(total - bar.n if "outcomes" in result else 0)
    if "error" in result:
        raise result["error"]
    return result["outcomes"]


def run_main_job(out: str | Path = DEFAULT_OUT, *, overlays: Iterable[str | Path] = (),
                 workers: int | None = None, replay: bool = True,
                 replay_sequences: list[str] | None = None, replay_group: str | None = None,
                 shipped_folder: str | Path | None = None) -> int:
    """Run the whole main job; return the exit code (1 if the replay failed).

    replay_group: the shipped group to replay (a name in examples/groups/ or a YAML path);
    default the best shipped evo-aclonal-single group, else the study's best group.
    """
    began = time.perf_counter()
    out = Path(out).resolve()
    study_dir, replay_dir, report_dir = out / "study", out / "replay", out / "report"
    cfg = main_config(overlays)
    conditions, seeds = cfg["study"]["conditions"], cfg["study"]["seeds"]
    times = {}
    source = shipped_source(replay_group, shipped_folder) if replay else None  # bad name: now

    t = stage(1, f"evolve: {', '.join(conditions)} x seeds {seeds}, "
                 f"{cfg['evolution']['generations']} generations (config/quick.yaml, batch "
                 "engine)")
    compile_engine_first(cfg)
    outcomes = evolve_with_progress(study_dir, cfg, workers)
    failed = [run.name for run, _, error in outcomes if error]
    if failed:
        raise RunError(f"evolution failed for {', '.join(failed)} (see above)")
    times["evolve"] = time.perf_counter() - t
    say(f"{len(outcomes)} runs -> {study_dir}")

    post = cfg["postevaluation"]
    t = stage(2, f"post-evaluate: best groups, homogeneous, replacement, scalability "
                 f"(E = {2 * post['sequences_per_type']} held-out t-sequences)")
    results = postevaluate_study(study_dir, workers=workers, progress=True, log=say)
    failed = [f"{c}/seed_{s}: {e}" for c, s, _, _, e in results if e]
    if failed:
        raise RunError("post-evaluation failed: " + "; ".join(failed))
    times["postevaluate"] = time.perf_counter() - t

    sequences = replay_sequences or REPLAY_SEQUENCES
    t = stage(3, f"replay {'a shipped group' if source else 'the best group'} through the live "
                 f"ROS 2 graph on {', '.join(sequences)}")
    info, replay_error = None, None
    if replay:
        try:
            if source is None:
                say("no shipped group in examples/groups/: replaying the study's best group")
                source = study_best_source(study_dir)
            info = replay_source(source, replay_dir, sequences)
            say(f"replay -> {replay_dir}")
        except Exception as error:  # noqa: BLE001 - the report is still written, then exit 1
            replay_error = f"{type(error).__name__}: {error}"
            say(f"replay failed: {replay_error}")
    else:
        replay_error = "skipped (--no-replay)"
        say("replay skipped (--no-replay)")
    times["replay"] = time.perf_counter() - t

    t = stage(4, "report: Table 1, reference points, Wilcoxon tests, Figures 3-7")
    report_dir.mkdir(parents=True, exist_ok=True)
    section = replay_section(info, report_dir, replay_error)
    report = write_report(study_dir, report_dir, extra_sections=[("Replay on ROS 2", section)],
                          shipped_folder=shipped_folder, log=say)
    times["report"] = time.perf_counter() - t
    times["total"] = time.perf_counter() - began
    with open(out / "timings.log", "a", encoding="utf-8") as handle:
        handle.write(f"# {time.strftime('%Y-%m-%dT%H:%M:%S')} main job\n")
        for name, seconds in times.items():
            handle.write(f"{name}_s {seconds:.1f}\n")

    print("\nTable 1 (post-evaluated M_bar of each run's best group; paper in brackets):")
    for row in report["table1"]:
        if row["runs"]:
            print(f"  {row['label']:<20} runs {row['runs']}  median {row['median']:.2f} "
                  f"({row['paper_median']:.2f})  mean {row['mean']:.2f} ({row['paper_mean']:.2f})"
                  f"  s.d. {row['sd']:.2f} ({row['paper_sd']:.2f})")
    if report.get("reference_points"):
        from taskalloc_ros.postevaluation.reference import reference_text

        print(f"\nReference points (same held-out trials: {report['reference_trials']}):")
        print("\n".join(reference_text(report["reference_points"])))
    if info:
        print(f"\nReplay on ROS 2: {info['label']}, on {', '.join(info['sequences'])}: graph "
              f"M_bar {info['M_bar']:.4f}, batch engine on the same trials "
              f"{info['batch_M_bar']:.4f}")
        for t in info.get("trials", []):
            tasks = " ".join(x or "-" for x in t["task"] or [])
            print(f"  {info['sequences'][t['sequence']]} trial {t['trial']} Env "
                  f"{t['environment']}: tasks {tasks}  M_ev {float(t['m_ev']):.3f}")
    print("\nOutputs:")
    print(f"  runs (evolution + post-evaluation)  {study_dir}/<condition>/seed_<seed>/")
    print(f"  report                              {report_dir / 'report.md'}")
    print(f"  table                               {report_dir / 'table1.md'}")
    print(f"  figures                             {report_dir}/fig3..fig7_*.png")
    if info:
        for gif in info.get("gifs", []):
            print(f"  replay GIF                          {gif}")
        for mcap in info.get("mcaps", []):
            print(f"  replay recording (MCAP)             {mcap}")
    else:
        print(f"  replay                              not made: {replay_error}")
    print(f"  timings                             {out / 'timings.log'}")
    print(f"main job: {times['total']:.0f} s (evolve {times['evolve']:.0f} s, post-evaluate "
          f"{times['postevaluate']:.0f} s, replay {times['replay']:.0f} s, report "
          f"{times['report']:.0f} s)")
    return 0 if info or not replay else 1
