"""Run folders a researcher can extend, move and watch: the resume check names only keys that
change results, runs grow to more generations byte-identically, folders move, status, compare."""

import json
import os
import shutil
import signal
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from taskalloc_ros.commands import compare as compare_command
from taskalloc_ros.commands import evolve as evolve_command
from taskalloc_ros.commands import status as status_command
from taskalloc_ros.core.config import load_config
from taskalloc_ros import storage
from taskalloc_ros.evolution import run as run_module
from taskalloc_ros.evolution.run import RunError, is_execution_key, run_evolution
from taskalloc_ros.evolution.status import collect

ROOT = Path(__file__).resolve().parents[1]
RESULT_FILES = ("config.yaml", "generations.csv", "archive.csv", "best_groups.npy",
                "archive_groups.npy", "summary.json")
TINY = {
    "groups_clonal": 6, "groups_single": 6, "groups_multi": 6, "truncation": 4,
    "archive_best_groups": 3, "checkpoint_every": 3, "archive_last_generations": 4,
}


def tiny_config(condition="clonal", generations=8, overrides=None, **evolution):
    values = {"evolution": {**TINY, "condition": condition, "seed": 3,
                            "generations": generations, **evolution}}
    for section, keys in (overrides or {}).items():
        values.setdefault(section, {}).update(keys)
    return load_config(overrides=values)


def synthetic(groups, generation):
    """Deterministic stand-in for evaluate_groups: depends on the groups and the generation."""
    M = 7.0 * (1.0 - np.abs(groups - 0.8).mean(axis=(1, 2))) - 0.01 * (generation % 3)
    L = (1.0 - np.abs(groups[:, :, :10] - 0.2).mean(axis=2)).sum(axis=1)
    return M, L


def result_bytes(folder, condition="clonal"):
    names = RESULT_FILES + (("best_L_groups.npy",) if condition == "multi" else ())
    return {name: (Path(folder) / name).read_bytes() for name in names}


class Crash(Exception):
    """Stands for the process dying at that moment."""


def crashing(evaluator, at_generation):
    def evaluate(groups, generation):
        if generation == at_generation:
            raise Crash(f"crash at generation {generation}")
        return evaluator(groups, generation)
    return evaluate


def never(groups, generation):
    raise AssertionError("nothing should be evaluated")


def archive_generations(folder):
    lines = (Path(folder) / "archive.csv").read_text().splitlines()[1:]
    return sorted({int(line.split(",")[0]) for line in lines})


# --- 1. the "different run" check -------------------------------------------------------------


@pytest.mark.parametrize("execution", [
    {"engine": {"threads": 1, "slots": 3}},
    {"graph": {"step_timeout_s": 9.0, "replay_every": 0, "executor": "single_threaded"}},
    {"evolution": {"checkpoint_every": 2, "evaluator": "graph", "groups_single": 30,
                   "groups_multi": 10, "population_every": 2}},
    {"postevaluation": {"sequences_per_type": 3}, "study": {"seeds": [7]}},
])
def test_resume_with_settings_that_cannot_change_results_goes_on_byte_identically(
        tmp_path, execution):
    reference = tmp_path / "reference"
    run_evolution(reference, tiny_config(), evaluator=synthetic)
    with pytest.raises(Crash):
        run_evolution(tmp_path / "run", tiny_config(), evaluator=crashing(synthetic, 5))
    other = tiny_config(overrides=execution)
    run_evolution(tmp_path / "run", other, evaluator=synthetic, resume=True)
    # config.yaml keeps the folder's own values: every result file is the reference's
    assert result_bytes(tmp_path / "run") == result_bytes(reference)
    # and a finished run is reported as it is with them, nothing evaluated again
    assert run_evolution(tmp_path / "run", other, evaluator=never, resume=True)["generations"] == 8


@pytest.mark.parametrize("overrides,named", [
    ({"evolution": {"mutation_sigma": 0.2}}, ["evolution.mutation_sigma"]),
    ({"evolution": {"groups_clonal": 8}}, ["evolution.groups_clonal"]),
    ({"trial": {"steps": 800}, "engine": {"threads": 1}}, ["trial.steps"]),
    ({"evolution": {"archive_best_groups": 2, "seed": 4}, "graph": {"max_retries": 5}},
     ["evolution.archive_best_groups", "evolution.seed"]),
    ({"evaluation": {"sequences": ["ABA"]}, "evolution": {"generations": 12}},
     ["evaluation.sequences"]),
])
def test_the_check_names_exactly_the_keys_that_change_results(tmp_path, overrides, named):
    run_evolution(tmp_path, tiny_config(), evaluator=synthetic)
    before = {p.name: p.read_bytes() for p in tmp_path.iterdir()}
    with pytest.raises(RunError, match="different run") as error:
        run_evolution(tmp_path, tiny_config(overrides=overrides), evaluator=never, resume=True)
    message = str(error.value)
    listed = [part.split(":")[0].strip() for part in message.split("overwrite it): ")[1].split(";")]
    assert listed == named, message
    assert {p.name: p.read_bytes() for p in tmp_path.iterdir()} == before


def test_execution_keys_are_the_listed_ones_and_new_keys_count():
    for key in ("engine.threads", "engine.slots", "graph.replay_every", "graph.compiled",
                "evolution.checkpoint_every", "evolution.evaluator",
                "evolution.population_every", "postevaluation.last_generations", "study.seeds"):
        assert is_execution_key(key, "clonal"), key
    for key in ("evolution.seed", "evolution.generations", "evolution.archive_last_generations",
                "evolution.selection", "trial.steps", "world.nest_radius_range_cm",
                "sensors.ir_table_file", "evaluation.common_random_numbers",
                "evolution.some_key_added_later", "engine_new.section"):
        assert not is_execution_key(key, "clonal"), key
    assert is_execution_key("evolution.groups_multi", "clonal")
    assert not is_execution_key("evolution.groups_multi", "multi")
    assert not is_execution_key("evolution.groups_multi", ""), "a study keeps every size"


@pytest.mark.parametrize("condition", ["single", "multi"])
def test_population_snapshots_hold_each_kth_population_and_change_no_result(tmp_path, condition):
    # multi keeps its survivors P(g); with re-evaluated parents all of them scored this generation
    scored = {"multi_parent_scores": "reevaluate"} if condition == "multi" else {}
    reference = tmp_path / "reference"
    run_evolution(reference, tiny_config(condition, **scored), evaluator=synthetic)
    snapshots = tiny_config(condition, population_every=2, **scored)
    with pytest.raises(Crash):  # dies between two checkpoints, after snapshot 4
        run_evolution(tmp_path / "run", snapshots, evaluator=crashing(synthetic, 5))
    run_evolution(tmp_path / "run", snapshots, evaluator=synthetic, resume=True)
    mine, theirs = result_bytes(tmp_path / "run", condition), result_bytes(reference, condition)
    for name in ("config.yaml", "summary.json"):  # config.yaml records population_every
        mine.pop(name), theirs.pop(name)
    assert mine == theirs
    summaries = [json.loads((folder / "summary.json").read_text())
                 for folder in (tmp_path / "run", reference)]
    for summary in summaries:
        summary["files"].pop("config.yaml")
    assert summaries[0] == summaries[1]
    kept = sorted(p.name for p in (tmp_path / "run" / "populations").iterdir())
    assert kept == [f"generation_{g:05d}.npz" for g in (0, 2, 4, 6)]
    best = np.load(reference / "best_groups.npy")
    rows = (reference / "generations.csv").read_text().splitlines()
    header = rows[0].split(",")
    for generation in (0, 2, 4, 6):
        population = run_module.read_population(tmp_path / "run", generation)
        M_bar, L_bar = synthetic(population["groups"], generation)
        np.testing.assert_array_equal(population["M_bar"], M_bar)  # the scores of these groups
        np.testing.assert_array_equal(population["L_bar"], L_bar)
        row = dict(zip(header, rows[1 + generation].split(",")))
        place = int(row["best_group"])
        np.testing.assert_array_equal(population["groups"][place], best[generation])
        assert population["groups"].shape == (6, 5, 103)
    with pytest.raises(RunError, match="population_every"):
        run_module.read_population(tmp_path / "run", 3)


# --- 2. growing a run -------------------------------------------------------------------------


@pytest.mark.parametrize("condition", ["clonal", "single", "multi"])
def test_a_finished_run_grown_to_n_generations_is_a_run_started_with_n(tmp_path, condition):
    reference = tmp_path / "reference"
    run_evolution(reference, tiny_config(condition, generations=13), evaluator=synthetic)
    run = tmp_path / "run"
    first = run_evolution(run, tiny_config(condition, generations=5), evaluator=synthetic)
    assert first["generations"] == 5 and archive_generations(run) == [1, 2, 3, 4]
    grown = run_evolution(run, tiny_config(condition, generations=13), evaluator=synthetic,
                          resume=True)
    assert result_bytes(run, condition) == result_bytes(reference, condition)
    assert archive_generations(run) == [9, 10, 11, 12], "the window of a run of 13"
    assert json.loads((run / "summary.json").read_text()) == grown
    assert grown["generations"] == 13 and grown["archive_first_generation"] == 9
    assert sorted(p.name for p in run.iterdir()) == sorted(p.name for p in reference.iterdir())


@pytest.mark.parametrize("steps", [(5, 8, 13), (2, 3, 13), (9, 10, 13)])
def test_growing_in_steps_and_windows_that_overlap_or_not(tmp_path, steps):
    reference = tmp_path / "reference"
    run_evolution(reference, tiny_config("single", generations=steps[-1]), evaluator=synthetic)
    for generations in steps:
        run_evolution(tmp_path / "run", tiny_config("single", generations=generations),
                      evaluator=synthetic, resume=True)
    assert result_bytes(tmp_path / "run", "single") == result_bytes(reference, "single")


@pytest.mark.parametrize("at", [2, 6, 11])
def test_an_unfinished_run_grown_to_more_generations_is_a_run_started_with_them(tmp_path, at):
    reference = tmp_path / "reference"
    run_evolution(reference, tiny_config("multi", generations=14), evaluator=synthetic)
    with pytest.raises(Crash):
        run_evolution(tmp_path / "run", tiny_config("multi", generations=12),
                      evaluator=crashing(synthetic, at))
    run_evolution(tmp_path / "run", tiny_config("multi", generations=14), evaluator=synthetic,
                  resume=True)
    assert result_bytes(tmp_path / "run", "multi") == result_bytes(reference, "multi")


def test_a_plan_cut_back_needs_the_archive_of_its_window_and_cannot_undo_generations(tmp_path):
    # planned 12 (window 8..11), stopped after the checkpoint at 6: a run of 8 archives 4..7
    with pytest.raises(Crash):
        run_evolution(tmp_path / "a", tiny_config(generations=12), evaluator=crashing(synthetic, 7))
    with pytest.raises(RunError, match="lacks generations 4..5"):
        run_evolution(tmp_path / "a", tiny_config(generations=8), evaluator=never, resume=True)
    # stopped before its window: nothing archived yet, so a run of 9 is still possible
    with pytest.raises(Crash):
        run_evolution(tmp_path / "b", tiny_config(generations=12), evaluator=crashing(synthetic, 4))
    run_evolution(tmp_path / "b", tiny_config(generations=9), evaluator=synthetic, resume=True)
    run_evolution(tmp_path / "reference", tiny_config(generations=9), evaluator=synthetic)
    assert result_bytes(tmp_path / "b") == result_bytes(tmp_path / "reference")
    # a finished run of 9 cannot become a run of 7
    before = {p.name: p.read_bytes() for p in (tmp_path / "b").iterdir()}
    with pytest.raises(RunError, match="has run 9 generations already"):
        run_evolution(tmp_path / "b", tiny_config(generations=7), evaluator=never, resume=True)
    assert {p.name: p.read_bytes() for p in (tmp_path / "b").iterdir()} == before


@pytest.mark.parametrize("target,call", [
    ("write_checkpoint", 1),   # reopening the finished run: raw logs written
    ("fsync_dir", 1),
    ("write_atomic", 2),
    ("fsync_dir", 4),          # summary.json removed, .npy files not yet
    ("fsync_dir", 5),          # .npy files removed, config.yaml not yet rewritten
    ("write_atomic", 4),       # config.yaml
    ("npy_bytes", 1),          # finishing the grown run: archive.csv already trimmed
    ("make_summary", 1),
    ("remove_raw_logs", 1),
])
def test_a_growth_killed_at_any_step_resumes_to_the_same_files(tmp_path, monkeypatch, target,
                                                              call):
    run_evolution(tmp_path / "reference", tiny_config("single", generations=11),
                  evaluator=synthetic)
    run = tmp_path / "run"
    run_evolution(run, tiny_config("single", generations=6), evaluator=synthetic)
    real = getattr(run_module, target)
    calls = {"n": 0}
    armed = {"on": target in ("write_checkpoint", "fsync_dir", "write_atomic")}

    def dying(*args, **kwargs):
        if armed["on"]:
            calls["n"] += 1
            if calls["n"] == call:
                raise Crash(f"killed in {target}")
        return real(*args, **kwargs)

    def arm_at_finish(plan, recorder, _real=run_module.finish):
        armed["on"] = True
        return _real(plan, recorder)

    monkeypatch.setattr(run_module, target, dying)
    if target == "fsync_dir":  # write_atomic's own folder fsync (taskalloc_ros.storage) counts too
        monkeypatch.setattr(storage, "fsync_dir", dying)
    if not armed["on"]:
        monkeypatch.setattr(run_module, "finish", arm_at_finish)
    with pytest.raises(Crash):
        run_evolution(run, tiny_config("single", generations=11), evaluator=synthetic,
                      resume=True)
    monkeypatch.undo()
    run_evolution(run, tiny_config("single", generations=11), evaluator=synthetic, resume=True)
    assert result_bytes(run, "single") == result_bytes(tmp_path / "reference", "single")
    assert not (run / run_module.ARCHIVE_LOG).exists()


def test_grow_command_line_with_the_batch_engine_and_other_threads(tmp_path, capsys):
    """`taskalloc evolve --generations N --resume` on a finished quick.yaml run, real engine."""
    pytest.importorskip("numba", reason="the batch engine needs numba")
    overlay = tmp_path / "small.yaml"
    overlay.write_text("evolution: {groups_single: 4, truncation: 3, archive_best_groups: 2, "
                       "checkpoint_every: 2, archive_last_generations: 2}\n"
                       "evaluation: {sequences: [ABA, BAB]}\n")
    quick = ROOT / "config" / "quick.yaml"
    base = ["--condition", "single", "--seed", "5", "--config", quick, "--config", overlay,
            "--no-progress"]

    def evolve(*args):
        code = evolve_command.standalone([str(a) for a in (*base, *args)])
        return code, capsys.readouterr()

    code, out = evolve("--generations", "5", "--out", tmp_path / "reference")
    assert code == 0, out.err
    code, out = evolve("--generations", "3", "--out", tmp_path / "run")
    assert code == 0, out.err
    code, out = evolve("--generations", "5", "--out", tmp_path / "run")
    assert code == 2 and "pass --resume" in out.err and "grow it to 5" in out.err
    threads = tmp_path / "threads.yaml"
    threads.write_text("engine: {threads: 1, slots: 2}\n")
    code, out = evolve("--generations", "5", "--out", tmp_path / "run", "--resume",
                       "--config", threads)
    assert code == 0, out.err
    assert "5 generations" in out.out
    assert result_bytes(tmp_path / "run", "single") == \
        result_bytes(tmp_path / "reference", "single")


def test_a_study_grows_to_more_generations_run_by_run(tmp_path):
    pytest.importorskip("numba", reason="studies run the batch engine")
    from taskalloc_ros.evolution.study import STUDY_CONFIG, run_config, run_study, study_runs

    small = {"study": {"conditions": ["clonal", "multi"], "seeds": [1]},
             "evolution": {"groups_clonal": 4, "groups_multi": 4, "truncation": 3,
                           "archive_best_groups": 2, "checkpoint_every": 2,
                           "archive_last_generations": 2},
             "evaluation": {"sequences": ["ABA", "BAB"]}}
    short = load_config(overrides={**small, "evolution": {**small["evolution"], "generations": 2}})
    full = short.with_overrides({"evolution": {"generations": 5}})
    for run in study_runs(full, tmp_path / "reference"):
        run_evolution(run.folder, run_config(full, run))
    study = tmp_path / "study"
    run_study(study, short, workers=1)
    outcomes = run_study(study, full.with_overrides({"engine": {"threads": 1}}), workers=1)
    assert [summary["generations"] for _, summary, _ in outcomes] == [5, 5]
    for run in study_runs(full, study):
        condition = run.condition
        reference = tmp_path / "reference" / condition / "seed_1"
        assert result_bytes(run.folder, condition) == result_bytes(reference, condition)
    assert (study / STUDY_CONFIG).read_text() == full.dump_yaml()
    with pytest.raises(RunError, match="study.seeds"):
        run_study(study, full.with_overrides({"study": {"seeds": [1, 2]}}), workers=1)


# --- 5. moving a run folder ---------------------------------------------------------------------


def files_mentioning(folder, text):
    needle = str(text).encode()
    return [p for p in Path(folder).rglob("*") if p.is_file() and needle in p.read_bytes()]


def test_a_moved_run_folder_resumes_grows_and_post_evaluates_where_it_is(tmp_path):
    pytest.importorskip("numba", reason="the post-evaluation runs the batch engine")
    from taskalloc_ros.postevaluation.pipeline import postevaluate_run

    post = {"postevaluation": {"sequences_per_type": 1, "last_generations": 2,
                               "homogeneous_threshold": 0.0, "trajectory_sequences_per_type": 0,
                               "max_group_size": 6},
            "evaluation": {"sequences": ["ABA", "BAB"]}}
    cfg = tiny_config("single", generations=6, overrides=post, groups_single=4, truncation=3,
                      archive_best_groups=2)
    run_evolution(tmp_path / "reference", cfg, evaluator=synthetic)
    first = tmp_path / "machine_a" / "runs" / "single_3"
    with pytest.raises(Crash):
        run_evolution(first, cfg, evaluator=crashing(synthetic, 4))
    assert files_mentioning(first, tmp_path) == []
    second = tmp_path / "machine_b" / "elsewhere" / "it"
    second.parent.mkdir(parents=True)
    shutil.move(first, second)
    run_evolution(second, cfg, evaluator=synthetic, resume=True)
    assert result_bytes(second, "single") == result_bytes(tmp_path / "reference", "single")
    summary = postevaluate_run(second)
    assert files_mentioning(second, tmp_path) == [], "no path inside the folder"
    # copied once more (as to another machine): the post-evaluation is found done there
    third = tmp_path / "machine_c" / "copy"
    shutil.copytree(second, third)
    shutil.rmtree(second)
    said = []
    again = postevaluate_run(third, log=said.append)
    assert any("reusing best_groups, homogeneous, replacement, scalability" in m for m in said)
    assert again == summary
    # and it grows there too
    grown = run_evolution(third, cfg.with_overrides({"evolution": {"generations": 8}}),
                          evaluator=synthetic, resume=True)
    assert grown["generations"] == 8


# --- 3. status ----------------------------------------------------------------------------------


def hold_lock_in_another_process(folder):
    """Start a process that holds `folder`'s run lock as `taskalloc evolve` does; return it."""
    code = ("import sys; from pathlib import Path; from taskalloc_ros.evolution.run import "
            "RunFolder; lock = RunFolder(Path(sys.argv[1])).lock(); print('locked', flush=True); "
            "sys.stdin.read()")
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(
        [str(ROOT)] + [p for p in os.environ.get("PYTHONPATH", "").split(os.pathsep) if p])}
    process = subprocess.Popen([sys.executable, "-c", code, str(folder)], env=env,
                               stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True)
    assert process.stdout.readline().strip() == "locked"
    return process


def test_status_of_a_run_finished_idle_running_and_stale(tmp_path, capsys):
    run = tmp_path / "run"
    with pytest.raises(Crash):
        run_evolution(run, tiny_config("multi", generations=12), evaluator=crashing(synthetic, 8))
    (idle,) = collect(run)["runs"]
    rows = (run / "generations.csv").read_text().splitlines()[1:]
    best = max(float(r.split(",")[9]) for r in rows[:6])
    assert idle["state"] == "idle" and idle["pid"] is None
    assert (idle["condition"], idle["seed"]) == ("multi", 3)
    assert (idle["generations_done"], idle["generations_planned"]) == (6, 12), \
        "idle: what the checkpoint keeps (generations 6 and 7 are redone)"
    assert idle["best_M_bar"] == best and idle["postevaluated"] == "no"
    timings = [float(line.split()[-1]) for line in (run / "timings.log").read_text().splitlines()
               if line.startswith("generation ")]
    assert idle["seconds_per_generation"] == pytest.approx(float(np.median(timings)))
    assert idle["eta_s"] == pytest.approx(6 * float(np.median(timings)))

    holder = hold_lock_in_another_process(run)
    try:
        (running,) = collect(run)["runs"]
        assert running["state"] == "running" and running["pid"] == holder.pid
        assert running["generations_done"] == 8, "running: every row written so far"
        code = status_command.standalone([str(run), "--json"])
        report = json.loads(capsys.readouterr().out)
        assert code == 0 and report["runs"][0]["pid"] == holder.pid
        status_command.standalone([str(run)])
        assert f"running (pid {holder.pid})" in capsys.readouterr().out
    finally:
        holder.send_signal(signal.SIGKILL)
        holder.wait()
    (stale,) = collect(run)["runs"]
    assert stale["state"] == "idle" and stale["pid"] == holder.pid, "a stale lock is idle"
    run_evolution(run, tiny_config("multi", generations=12), evaluator=synthetic, resume=True)
    (finished,) = collect(run)["runs"]
    assert finished["state"] == "finished" and finished["pid"] is None
    assert finished["generations_done"] == 12 and finished["eta_s"] is None


def test_status_of_a_study_with_finished_running_and_not_started_runs(tmp_path, capsys):
    from taskalloc_ros.evolution.study import STUDY_CONFIG, run_config, study_runs

    cfg = tiny_config(generations=6).with_overrides(
        {"study": {"conditions": ["clonal", "multi"], "seeds": [1, 2]}})
    study = tmp_path / "study"
    study.mkdir()
    (study / STUDY_CONFIG).write_text(cfg.dump_yaml())
    runs = study_runs(cfg, study)
    run_evolution(runs[0].folder, run_config(cfg, runs[0]), evaluator=synthetic)
    with pytest.raises(Crash):
        run_evolution(runs[2].folder, run_config(cfg, runs[2]), evaluator=crashing(synthetic, 4))
    holder = hold_lock_in_another_process(runs[2].folder)
    try:
        code = status_command.standalone([str(study)])
        text = capsys.readouterr().out
        report = collect(study)
    finally:
        holder.kill()
        holder.wait()
    assert code == 0
    states = [(r["run"], r["state"], r["generations_done"], r["generations_planned"])
              for r in report["runs"]]
    assert states == [("clonal/seed_1", "finished", 6, 6), ("clonal/seed_2", "not started", 0, 6),
                      ("multi/seed_1", "running", 4, 6), ("multi/seed_2", "not started", 0, 6)]
    assert report["kind"] == "study"
    assert report["counts"] == {"finished": 1, "not started": 2, "running": 1}
    assert "4 runs (1 finished, 1 running, 2 not started)" in text
    assert f"running (pid {holder.pid})" in text
    # the folder above the study finds it too
    assert [r["run"] for r in collect(tmp_path)["runs"]][0] == "study/clonal/seed_1"
    # a study that now plans more generations: its finished run is idle until the study grows it
    (study / STUDY_CONFIG).write_text(cfg.with_overrides({"evolution": {"generations": 9}})
                                      .dump_yaml())
    first = collect(study)["runs"][0]
    assert (first["state"], first["generations_done"], first["generations_planned"]) == \
        ("idle", 6, 9)


def test_status_of_a_folder_without_runs_is_an_error(tmp_path, capsys):
    (tmp_path / "notes.txt").write_text("mine")
    assert status_command.standalone([str(tmp_path)]) == 2
    assert "holds no run" in capsys.readouterr().err
    assert status_command.standalone([str(tmp_path / "missing")]) == 2


# --- 4. compare ---------------------------------------------------------------------------------


def test_compare_writes_one_figure_and_a_csv_of_several_runs(tmp_path, capsys):
    from PIL import Image

    for name, condition, generations in (("a/seed_3", "clonal", 7), ("b/seed_3", "multi", 5)):
        run_evolution(tmp_path / name, tiny_config(condition, generations=generations),
                      evaluator=synthetic)
    png = tmp_path / "out" / "cmp.png"
    code = compare_command.standalone([str(tmp_path / "a" / "seed_3"), str(tmp_path / "b/seed_3"),
                                       "--out", str(png)])
    assert code == 0, capsys.readouterr().err
    with Image.open(png) as image:
        assert image.format == "PNG" and image.size[0] > 500
        colours = len(image.convert("RGB").getcolors(1 << 24))
    assert colours > 10, "lines were drawn"
    rows = (tmp_path / "out" / "cmp.csv").read_text().splitlines()
    assert rows[0] == "run,generation,best_M_bar,best_L_bar"
    assert [r.split(",")[0] for r in rows[1:]] == ["a/seed_3"] * 7 + ["b/seed_3"] * 5
    generations = (tmp_path / "b/seed_3/generations.csv").read_text().splitlines()
    header = generations[0].split(",")
    last = dict(zip(header, generations[-1].split(",")))
    assert rows[-1] == f"b/seed_3,4,{last['best_M_bar']},{last['best_L_bar']}"

    code = compare_command.standalone([str(tmp_path / "a/seed_3"), str(tmp_path / "b/seed_3"),
                                       "--labels", "clonal,multi", "--out", str(png),
                                       "--csv", str(tmp_path / "t.csv")])
    assert code == 0
    assert (tmp_path / "t.csv").read_text().splitlines()[1].startswith("clonal,0,")


def test_compare_refuses_bad_input_and_writes_nothing(tmp_path, capsys):
    run_evolution(tmp_path / "run", tiny_config(generations=3), evaluator=synthetic)
    (tmp_path / "empty").mkdir()
    out = tmp_path / "out" / "x.png"
    cases = [
        ([tmp_path / "run", tmp_path / "empty"], [], "not a run folder"),
        ([tmp_path / "run"], ["--labels", "a,b"], "2 labels for 1 runs"),
        ([tmp_path / "run"], ["--labels", "a,"], "empty label"),
        ([tmp_path / "run"], ["--out", tmp_path / "x.jpg"], "is a .png"),
    ]
    for folders, options, message in cases:
        code = compare_command.standalone([str(f) for f in folders] + ["--out", str(out)]
                                          + [str(o) for o in options])
        err = capsys.readouterr().err
        assert code == 2 and message in err, err
    assert not (tmp_path / "out").exists()
