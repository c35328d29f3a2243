"""The evolvability experiment: model variants x conditions x seeds, side by side.

An experiment file (e.g. config/evolvability.yaml) names a base config, the conditions, seeds and
generations, and the variants, each a config overlay (the model's silent choices, one reading or
the other). Every (variant, condition, seed) is an ordinary resumable run folder:

    OUT/experiment.yaml                       the experiment as run
    OUT/<variant>/<condition>/seed_<s>/       run folder (run.py); evolvability.json beside it
    OUT/evolvability.csv                      one row per run (the table below)
    OUT/trajectories.csv                      best group's M_bar per generation of every run
    OUT/evolvability.png                      running median of that, one panel per condition

Per run: the first generation at which the running median (over `running_median` generations)
of the best group's in-run M_bar reaches each threshold (evolution's own, noisy, scores: the
median keeps one lucky generation from counting), and the final generation's best group
post-evaluated on the held-out stream (E = 2 x sequences_per_type t-sequences), with what it does
in each environment (correctly allocated trials, foragers per trial).
"""

from __future__ import annotations

import csv
import json
import os
from concurrent.futures import FIRST_COMPLETED, wait
from dataclasses import dataclass
from pathlib import Path
from typing import Callable, Mapping

import numpy as np
import yaml

from taskalloc_ros.core.config import Config, ConfigError, config_dir, load_config
from taskalloc_ros.core.params import TASK_F, TASK_P
from taskalloc_ros.evolution.algorithms import CONDITIONS, make_algorithm
from taskalloc_ros.evolution.run import GENERATIONS, RunError, load_results, run_evolution
from taskalloc_ros.evolution.study import threads_per_worker, worker_pool
from taskalloc_ros.storage import write_atomic
from taskalloc_ros.postevaluation.selection import postevaluation_sequences

EXPERIMENT = "experiment.yaml"
RESULT = "evolvability.json"
TABLE = "evolvability.csv"
TRAJECTORIES = "trajectories.csv"
FIGURE = "evolvability.png"
SPEC_KEYS = {"base", "conditions", "seeds", "generations", "thresholds", "running_median",
             "sequences_per_type", "variants"}
TABLE_COLUMNS = ("variant", "condition", "seed", "generations", "first_3.5", "first_4.5",
                 "first_5.5", "final_M_bar", "final_L_bar", "correct_A", "correct_B",
                 "foragers_A", "foragers_B", "frozen_per_trial", "collisions_per_trial")


@dataclass(frozen=True)
class Variant:
    """One reading of the model: a name, what it means, its overlay and conditions."""

    name: str
    description: str
    overlay: Mapping
    conditions: tuple


@dataclass(frozen=True)
class Experiment:
    """A parsed experiment file."""

    base: tuple
    conditions: tuple
    seeds: tuple
    generations: int
    thresholds: tuple
    running_median: int
    sequences_per_type: int
    variants: tuple
    source: str


@dataclass(frozen=True)
class ExperimentRun:
    """One (variant, condition, seed) and its run folder."""

    variant: Variant
    condition: str
    seed: int
    folder: Path

    @property
    def name(self) -> str:
        return f"{self.variant.name}/{self.condition}/seed_{self.seed}"


def _need(spec: Mapping, key: str, kind, path: str):
    if key not in spec:
        raise ConfigError(f"{path}: missing key {key!r}")
    value = spec[key]
    if not isinstance(value, kind) or isinstance(value, bool):
        raise ConfigError(f"{path}: {key} must be {kind.__name__ if isinstance(kind, type) else kind}, "
                          f"got {value!r}")
    return value


def _resolve_base(name: str, path: Path) -> str:
    """Return the path of a base overlay: as given, beside the experiment file, or in config/."""
    for candidate in (Path(name), path.parent / name, config_dir() / name):
        if candidate.is_file():
            return str(candidate.resolve())
    raise ConfigError(f"{path}: base config {name!r} not found (looked beside the experiment "
                      f"file and in {config_dir()})")


def load_experiment(path: str | Path, *, generations: int | None = None,
                    seeds: list[int] | None = None, variants: list[str] | None = None,
                    conditions: list[str] | None = None) -> Experiment:
    """Read and check an experiment file; the keyword arguments narrow or replace its values."""
    path = Path(path)
    try:
        spec = yaml.safe_load(path.read_text(encoding="utf-8"))
    except OSError as error:
        raise ConfigError(f"{path}: cannot read the experiment file ({error.strerror})") from None
    except yaml.YAMLError as error:
        raise ConfigError(f"{path}: not valid YAML ({error})") from None
    if not isinstance(spec, dict):
        raise ConfigError(f"{path}: an experiment file is a mapping with keys {sorted(SPEC_KEYS)}")
    unknown = sorted(set(spec) - SPEC_KEYS)
    if unknown:
        raise ConfigError(f"{path}: unknown key(s) {unknown} (known: {sorted(SPEC_KEYS)})")
    base = tuple(_resolve_base(str(b), path) for b in _need(spec, "base", list, str(path)))
    all_conditions = tuple(conditions or _need(spec, "conditions", list, str(path)))
    for condition in all_conditions:
        if condition not in CONDITIONS:
            raise ConfigError(f"{path}: conditions: {condition!r} is not one of {list(CONDITIONS)}")
    parsed = []
    for name, entry in _need(spec, "variants", dict, str(path)).items():
        where = f"{path}: variants.{name}"
        if not isinstance(entry, dict):
            raise ConfigError(f"{where} must be a mapping with description, config, conditions")
        extra = sorted(set(entry) - {"description", "config", "conditions"})
        if extra:
            raise ConfigError(f"{where}: unknown key(s) {extra}")
        overlay = entry.get("config") or {}
        own = tuple(c for c in entry.get("conditions", all_conditions) if c in all_conditions)
        try:
            load_config(*base, overrides=overlay)
        except ConfigError as error:
            raise ConfigError(f"{where}.config: {error}") from None
        parsed.append(Variant(str(name), str(entry.get("description", "")), overlay, own))
    if variants:
        missing = sorted(set(variants) - {v.name for v in parsed})
        if missing:
            raise ConfigError(f"{path}: no variant(s) {missing} (known: {[v.name for v in parsed]})")
        parsed = [v for v in parsed if v.name in variants]
    run_generations = int(generations or _need(spec, "generations", int, str(path)))
    run_seeds = tuple(int(s) for s in (seeds or _need(spec, "seeds", list, str(path))))
    if run_generations < 1 or not run_seeds or not parsed:
        raise ConfigError(f"{path}: needs generations >= 1, at least one seed and one variant")
    return Experiment(
        base=base, conditions=all_conditions, seeds=run_seeds, generations=run_generations,
        thresholds=tuple(float(t) for t in spec.get("thresholds", [3.5, 4.5, 5.5])),
        running_median=int(spec.get("running_median", 25)),
        sequences_per_type=int(spec.get("sequences_per_type", 40)),
        variants=tuple(parsed), source=str(path))


def experiment_runs(experiment: Experiment, out: Path) -> list[ExperimentRun]:
    """Return every run of the experiment, variants outer, then conditions, then seeds."""
    return [ExperimentRun(variant, condition, seed, out / variant.name / condition / f"seed_{seed}")
            for variant in experiment.variants
            for condition in variant.conditions
            for seed in experiment.seeds]


def reported_runs(experiment: Experiment, out: Path) -> list[ExperimentRun]:
    """Return the runs a report covers: the experiment's, plus every run of its variants and
    conditions measured on disk with another seed (a narrowed `--seeds` invocation)."""
    runs = []
    for variant in experiment.variants:
        for condition in variant.conditions:
            measured = finished_seeds(out / variant.name / condition, RESULT)
            for seed in sorted(set(experiment.seeds) | set(measured)):
                runs.append(ExperimentRun(variant, condition, seed,
                                          out / variant.name / condition / f"seed_{seed}"))
    return runs


def run_config(experiment: Experiment, run: ExperimentRun, threads: int) -> Config:
    """Return the resolved config of one run."""
    cfg = load_config(*experiment.base, overrides=run.variant.overlay)
    return cfg.with_overrides({
        "evolution": {"condition": run.condition, "seed": run.seed,
                      "generations": experiment.generations},
        "engine": {"threads": threads},
    }, source=f"evolvability run {run.name}")


# --- measuring one run -----------------------------------------------------------------------


def best_M_bar_per_generation(folder: Path) -> np.ndarray:
    """Return the best group's in-run M_bar of every generation recorded in a run folder."""
    with open(folder / GENERATIONS, encoding="utf-8", newline="") as handle:
        return np.array([float(row["best_M_bar"]) for row in csv.DictReader(handle)])


def running_median(values: np.ndarray, window: int) -> np.ndarray:
    """Return the median of each value and the window - 1 before it (fewer at the start).

    Of an even count the lower middle value, so that one lucky generation never counts, not
    even among the first few.
    """
    out = np.empty(len(values))
    for i in range(len(values)):
        part = np.sort(values[max(0, i - window + 1):i + 1])
        out[i] = part[(len(part) - 1) // 2]
    return out


def first_reaching(values: np.ndarray, threshold: float) -> int | None:
    """Return the first index whose value is at least threshold, or None."""
    hits = np.flatnonzero(values >= threshold)
    return int(hits[0]) if hits.size else None


def behaviour(evaluation, group: int = 0) -> dict:
    """Return what one group of an evaluation (default the first) does per environment: correct
    allocations, foragers, patrollers (the group's mean per trial, and each robot's share of
    trials), freezes and collisions."""
    u = evaluation.u[group].reshape(-1)
    tasks = evaluation.tasks[group].reshape(len(u), -1)
    frozen = evaluation.frozen[group].reshape(len(u), -1)
    out = {}
    for letter, code in (("A", 0), ("B", 1)):
        mask = evaluation.environments == code
        out[f"correct_{letter}"] = float(np.mean(u[mask] == 5.0))
        out[f"foragers_{letter}"] = float(np.mean((tasks[mask] == TASK_F).sum(axis=1)))
        out[f"patrollers_{letter}"] = float(np.mean((tasks[mask] == TASK_P).sum(axis=1)))
        out[f"robot_forages_{letter}"] = [float(v) for v in (tasks[mask] == TASK_F).mean(axis=0)]
        out[f"robot_patrols_{letter}"] = [float(v) for v in (tasks[mask] == TASK_P).mean(axis=0)]
    out["frozen_per_trial"] = float(frozen.sum(axis=1).mean())
    out["collisions_per_trial"] = float(evaluation.collisions[group].mean())
    return out


def floor_reading(group: np.ndarray, cfg: Config) -> list[dict]:
    """Return each robot's sensor gain, beta_I and floor-neuron rate off, in B's and A's nest."""
    from taskalloc_ros.core.ctrnn import BETA_I, GAIN, decode_genotype
    from taskalloc_ros.core.logistic import sigmoid

    world = cfg["world"]
    rows = []
    for genes in group:
        phys = decode_genotype(genes, cfg)
        g, beta = float(phys[GAIN]), float(phys[BETA_I])
        rows.append({"gain": round(g, 3), "beta_I": round(beta, 3), **{
            f"floor_rate_{name}": round(float(sigmoid(g * world[key] + beta)), 4)
            for name, key in (("outside", "floor_outside_nest"), ("B", "nest_floor_env_b"),
                              ("A", "nest_floor_env_a"))}})
    return rows


def postevaluate_final(folder: Path, cfg: Config, per_type: int) -> dict:
    """Return the final generation's best group post-evaluated on the held-out stream."""
    from taskalloc_ros.core.evaluate import evaluate_groups
    from taskalloc_ros.core.randomness import STREAM_POSTEVALUATION

    best = load_results(folder)["best_groups"]
    sequences = postevaluation_sequences(per_type)
    evaluation = evaluate_groups(best[-1:], cfg, run_seed=int(cfg["evolution"]["seed"]),
                                 generation=0, stream=STREAM_POSTEVALUATION,
                                 sequences=sequences, engine="batch")
    return {"generation": len(best) - 1, "M_bar": float(evaluation.M_bar[0]),
            "L_bar": float(evaluation.L_bar[0]), **behaviour(evaluation),
            "robots": floor_reading(best[-1], cfg)}


def measure_run(folder: str, cfg: Config, per_type: int) -> dict:
    """Run (or resume) one run, post-evaluate its final best group, cache the result beside it."""
    folder_path = Path(folder)
    summary = run_evolution(folder_path, cfg, resume=True, progress=False)
    cached = folder_path / RESULT
    generations = int(summary["generations"])
    if cached.is_file():
        result = json.loads(cached.read_text(encoding="utf-8"))
        if result.get("generations") == generations and result.get("sequences_per_type") == per_type:
            return result
    result = {"generations": generations, "sequences_per_type": per_type,
              "final": postevaluate_final(folder_path, cfg, per_type)}
    write_atomic(cached, (json.dumps(result, indent=1, sort_keys=True) + "\n").encode())
    return result


# --- the experiment ----------------------------------------------------------------------------


def cached_results(runs: list[ExperimentRun]) -> dict[str, dict]:
    """Return the measured results already in the runs' folders (evolvability.json)."""
    found = {}
    for run in runs:
        path = run.folder / RESULT
        if path.is_file():
            found[run.name] = json.loads(path.read_text(encoding="utf-8"))
    return found


def run_experiment(experiment: Experiment, out: str | Path, *, workers: int | None = None,
                   on_done: Callable[[ExperimentRun, dict | None, str | None], None] | None = None,
                   report: Experiment | None = None, threads: int | None = None
                   ) -> dict[str, dict]:
    """Run every missing run (resuming interrupted ones) in a process pool; return results.

    The table and figure cover every run of `report` (default: this experiment) measured so far,
    so narrowed invocations (--variants, --seeds) add up to one report.
    """
    out = Path(out).resolve()
    runs = experiment_runs(experiment, out)
    workers = max(1, min(workers or os.cpu_count() or 1, len(runs)))
    threads = threads or threads_per_worker(workers)
    configs = {run.name: run_config(experiment, run, threads) for run in runs}
    for name, cfg in configs.items():   # sizes that do not fit: refused before anything runs
        try:
            make_algorithm(cfg)
        except ConfigError as error:
            raise ConfigError(f"{experiment.source}: run {name}: {error}") from None
    out.mkdir(parents=True, exist_ok=True)
    write_atomic(out / EXPERIMENT, Path(experiment.source).read_bytes())
    results: dict[str, dict] = {}
    with worker_pool(workers, threads) as pool:
        futures = {pool.submit(measure_run, str(run.folder), configs[run.name],
                               experiment.sequences_per_type): run for run in runs}
        pending = set(futures)
        while pending:
            done, pending = wait(pending, return_when=FIRST_COMPLETED)
            for future in done:
                run = futures[future]
                try:
                    results[run.name] = future.result()
                    error = None
                except (RunError, ConfigError, OSError, ValueError) as failure:
                    error = f"{type(failure).__name__}: {failure}"
                if on_done is not None:
                    on_done(run, results.get(run.name), error)
    for variant in experiment.variants:
        write_variant_study(experiment, variant, out)
    report = report or experiment
    report_runs = reported_runs(report, out)
    write_report(report, out, report_runs, cached_results(report_runs))
    return results


def finished_seeds(condition_folder: Path, summary: str) -> list[int]:
    """Return the seeds of the finished runs (seed_N/<summary>) in a condition folder, sorted."""
    if not condition_folder.is_dir():
        return []
    seeds = []
    for run in condition_folder.glob("seed_*"):
        tail = run.name[len("seed_"):]
        if tail.isdigit() and (run / summary).is_file():
            seeds.append(int(tail))
    return sorted(seeds)


def write_variant_study(experiment: Experiment, variant: Variant, out: Path) -> None:
    """Write OUT/<variant>/study.yaml naming its finished runs, so that `taskalloc postevaluate`
    and `taskalloc report` take the variant's folder as a study (Table 1, Figures 3-7).

    Every finished run on disk counts, not only those of this invocation's `--seeds` and
    `--conditions`, so that narrowed invocations add up to one study."""
    from taskalloc_ros.evolution.run import SUMMARY
    from taskalloc_ros.evolution.study import STUDY_CONFIG

    folder = out / variant.name
    done = [(c, s) for c in CONDITIONS for s in finished_seeds(folder / c, SUMMARY)]
    if not done:
        return
    conditions = [c for c in CONDITIONS if any(c == d for d, _ in done)]
    seeds = sorted({s for _, s in done})
    cfg = load_config(*experiment.base, overrides=variant.overlay).with_overrides(
        {"evolution": {"generations": experiment.generations},
         "study": {"conditions": conditions, "seeds": seeds}}, source=f"variant {variant.name}")
    write_atomic(folder / STUDY_CONFIG, cfg.dump_yaml().encode())


def table_rows(experiment: Experiment, runs: list[ExperimentRun], results: Mapping) -> list[dict]:
    """Return one row per finished run (TABLE_COLUMNS, thresholds as in the experiment)."""
    rows = []
    for run in runs:
        if run.name not in results:
            continue
        final = results[run.name]["final"]
        measured = results[run.name]["generations"]
        smooth = running_median(best_M_bar_per_generation(run.folder)[:measured],
                                experiment.running_median)
        row = {"variant": run.variant.name, "condition": run.condition, "seed": run.seed,
               "generations": results[run.name]["generations"]}
        for threshold in experiment.thresholds:
            first = first_reaching(smooth, threshold)
            row[f"first_{threshold:g}"] = "" if first is None else first
        row.update({"final_M_bar": round(final["M_bar"], 4), "final_L_bar": round(final["L_bar"], 4),
                    "correct_A": round(final["correct_A"], 3), "correct_B": round(final["correct_B"], 3),
                    "foragers_A": round(final["foragers_A"], 2),
                    "foragers_B": round(final["foragers_B"], 2),
                    "frozen_per_trial": round(final["frozen_per_trial"], 3),
                    "collisions_per_trial": round(final["collisions_per_trial"], 2)})
        rows.append(row)
    return rows


def write_report(experiment: Experiment, out: Path, runs: list[ExperimentRun],
                 results: Mapping) -> None:
    """Write evolvability.csv, trajectories.csv and evolvability.png for the finished runs."""
    rows = table_rows(experiment, runs, results)
    columns = list(rows[0]) if rows else list(TABLE_COLUMNS)
    lines = [",".join(columns)] + [",".join(str(r[c]) for c in columns) for r in rows]
    write_atomic(out / TABLE, ("\n".join(lines) + "\n").encode())
    curves = {run.name: best_M_bar_per_generation(run.folder)[:results[run.name]["generations"]]
              for run in runs if run.name in results}
    traj = ["variant,condition,seed,generation,best_M_bar"]
    for run in runs:
        if run.name in curves:
            traj += [f"{run.variant.name},{run.condition},{run.seed},{g},{v:.4f}"
                     for g, v in enumerate(curves[run.name])]
    write_atomic(out / TRAJECTORIES, ("\n".join(traj) + "\n").encode())
    plot_trajectories(experiment, runs, curves, out / FIGURE)
    lengths = sorted({len(c) for c in curves.values()})
    if len(lengths) > 1:   # a screen of short runs beside long ones: also a zoom on the short
        plot_trajectories(experiment, runs, curves, out / f"evolvability_first_{lengths[0]}.png",
                          last=lengths[0])


def plot_trajectories(experiment: Experiment, runs: list[ExperimentRun],
                      curves: Mapping[str, np.ndarray], path: Path, last: int | None = None
                      ) -> None:
    """Plot each run's running-median best M_bar per generation, one panel per condition."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    conditions = [c for c in experiment.conditions
                  if any(r.condition == c and r.name in curves for r in runs)]
    fig, axes = plt.subplots(1, max(1, len(conditions)), figsize=(5.5 * max(1, len(conditions)), 4.2),
                             squeeze=False, sharey=True)
    colours = {v.name: f"C{i % 10}" for i, v in enumerate(experiment.variants)}
    for ax, condition in zip(axes[0], conditions):
        labelled = set()
        for run in runs:
            if run.condition != condition or run.name not in curves:
                continue
            smooth = running_median(curves[run.name], experiment.running_median)[:last]
            label = None if run.variant.name in labelled else run.variant.name
            labelled.add(run.variant.name)
            ax.plot(smooth, color=colours[run.variant.name], lw=1.2, label=label)
        for threshold in experiment.thresholds:
            ax.axhline(threshold, color="grey", lw=0.5, ls=":")
        ax.set_title(f"evo-{'clonal' if condition == 'clonal' else 'aclonal-' + condition}")
        ax.set_xlabel("generation" if last is None else f"generation (first {last})")
        ax.set_ylim(1.5, 7.0)
        if labelled:
            ax.legend(fontsize=7, loc="lower right")
    axes[0][0].set_ylabel(f"best group's M_bar (running median of {experiment.running_median})")
    fig.tight_layout()
    tmp = path.with_suffix(".tmp.png")
    fig.savefig(tmp, dpi=110)
    plt.close(fig)
    os.replace(tmp, path)
