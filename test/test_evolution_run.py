"""Run folders: result files, byte-identical reruns, resume after crashes and SIGKILL, refusals."""

import importlib.util
import json
import os
import random
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from taskalloc_ros.commands import evolve as evolve_command
from taskalloc_ros.core.config import load_config
from taskalloc_ros.evolution import run as run_module
from taskalloc_ros.evolution.run import RunError, load_results, run_evolution

ROOT = Path(__file__).resolve().parents[1]
RESULT_FILES = ("config.yaml", "generations.csv", "archive.csv", "best_groups.npy",
                "archive_groups.npy", "summary.json")

# small populations and few generations; the model and the trials are the paper's
TINY = {
    "groups_clonal": 6, "groups_single": 6, "groups_multi": 6, "truncation": 4,
    "archive_best_groups": 3, "checkpoint_every": 3, "archive_last_generations": 4,
}


def tiny_config(condition="clonal", generations=8, **evolution):
    overrides = {"evolution": {**TINY, "condition": condition, "seed": 3,
                               "generations": generations, **evolution}}
    return load_config(overrides=overrides)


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


# --- the folder -----------------------------------------------------------------------------


@pytest.mark.parametrize("condition", ["clonal", "single", "multi"])
def test_two_runs_of_the_same_seed_write_byte_identical_result_files(tmp_path, condition):
    cfg = tiny_config(condition)
    run_evolution(tmp_path / "a", cfg, evaluator=synthetic)
    run_evolution(tmp_path / "b", cfg, evaluator=synthetic)
    assert result_bytes(tmp_path / "a", condition) == result_bytes(tmp_path / "b", condition)
    other = run_evolution(tmp_path / "c", tiny_config(condition, seed=4), evaluator=synthetic)
    assert other["seed"] == 4
    assert (tmp_path / "a" / "best_groups.npy").read_bytes() != \
        (tmp_path / "c" / "best_groups.npy").read_bytes()


@pytest.mark.parametrize("condition", ["clonal", "single", "multi"])
def test_run_folder_holds_statistics_best_groups_archive_and_summary(tmp_path, condition):
    summary = run_evolution(tmp_path, tiny_config(condition), evaluator=synthetic)
    lines = (tmp_path / "generations.csv").read_text().splitlines()
    header = lines[0].split(",")
    rows = [dict(zip(header, line.split(","))) for line in lines[1:]]
    assert [int(r["generation"]) for r in rows] == list(range(8))
    expected = {"max_M_bar", "mean_M_bar", "max_L_bar", "mean_F_bar", "pareto_front_size"}
    assert expected <= set(header)
    best = np.load(tmp_path / "best_groups.npy")
    assert best.shape == (8, 5, 103) and best.dtype == np.float64
    archive = np.load(tmp_path / "archive_groups.npy")
    index = (tmp_path / "archive.csv").read_text().splitlines()[1:]
    generations = sorted({int(line.split(",")[0]) for line in index})
    assert generations == [4, 5, 6, 7], "the archive keeps the last N generations"
    assert len(index) == len(archive) == summary["archive_groups"]
    if condition == "multi":
        assert np.load(tmp_path / "best_L_groups.npy").shape == (8, 5, 103)
        fronts = [int(r["pareto_front_size"]) for r in rows[4:]]
        assert len(archive) == sum(fronts), "multi archives every Pareto-optimal group"
    else:
        assert len(archive) == 4 * 3
        # the first archived group of a generation is its best group
        first = [i for i, line in enumerate(index) if line.split(",")[1] == "0"]
        assert np.array_equal(archive[first], best[4:])
    assert summary["files"]["best_groups.npy"] == run_module.sha256(tmp_path / "best_groups.npy")
    assert not list(tmp_path.glob("*.bin")) and not list(tmp_path.glob("*.tmp"))
    assert "total_s" in (tmp_path / "timings.log").read_text()
    assert json.loads((tmp_path / "summary.json").read_text()) == summary
    for name in RESULT_FILES:
        assert "seconds" not in (tmp_path / name).read_bytes().decode("latin-1")


def test_progress_bar_shows_generation_best_scores_and_seconds(tmp_path, capsys):
    run_evolution(tmp_path, tiny_config("multi", generations=3), evaluator=synthetic,
                  progress=True)
    err = capsys.readouterr().err
    assert "3/3" in err and "best_M=" in err and "best_L=" in err and "s_per_gen=" in err


# --- resume ---------------------------------------------------------------------------------


@pytest.mark.parametrize("condition", ["clonal", "single", "multi"])
@pytest.mark.parametrize("at", [0, 2, 3, 7])
def test_resume_after_a_crash_at_any_generation_is_byte_identical(tmp_path, condition, at):
    cfg = tiny_config(condition)
    run_evolution(tmp_path / "reference", cfg, evaluator=synthetic)
    with pytest.raises(Crash):
        run_evolution(tmp_path / "run", cfg, evaluator=crashing(synthetic, at))
    run_evolution(tmp_path / "run", cfg, evaluator=synthetic, resume=True)
    assert result_bytes(tmp_path / "run", condition) == \
        result_bytes(tmp_path / "reference", condition)


def test_resume_cuts_torn_log_writes_back_to_the_checkpoint(tmp_path, monkeypatch):
    cfg = tiny_config("single")
    run_evolution(tmp_path / "reference", cfg, evaluator=synthetic)
    real_append = run_module.Recorder.append

    def torn(self, told, **kwargs):
        if told.number == 5:
            real_append(self, told, **kwargs)
            for handle in self.handles.values():
                handle.write(b"\x00half a record")
            self.sync()
            raise Crash("killed while appending")
        real_append(self, told, **kwargs)

    monkeypatch.setattr(run_module.Recorder, "append", torn)
    with pytest.raises(Crash):
        run_evolution(tmp_path / "run", cfg, evaluator=synthetic)
    monkeypatch.setattr(run_module.Recorder, "append", real_append)
    run_evolution(tmp_path / "run", cfg, evaluator=synthetic, resume=True)
    assert result_bytes(tmp_path / "run", "single") == \
        result_bytes(tmp_path / "reference", "single")


@pytest.mark.parametrize("target,call", [
    ("write_checkpoint", 1), ("write_checkpoint", 2), ("npy_bytes", 2), ("make_summary", 1),
    ("remove_raw_logs", 1),
])
def test_resume_after_a_crash_while_checkpointing_or_finishing(
        tmp_path, monkeypatch, target, call):
    cfg = tiny_config("multi")
    run_evolution(tmp_path / "reference", cfg, evaluator=synthetic)
    real = getattr(run_module, target)
    calls = {"n": 0}

    def dying(*args, **kwargs):
        calls["n"] += 1
        if calls["n"] == call:
            raise Crash(f"killed in {target}")
        return real(*args, **kwargs)

    monkeypatch.setattr(run_module, target, dying)
    with pytest.raises(Crash):
        run_evolution(tmp_path / "run", cfg, evaluator=synthetic)
    monkeypatch.setattr(run_module, target, real)
    run_evolution(tmp_path / "run", cfg, evaluator=synthetic, resume=True)
    assert result_bytes(tmp_path / "run", "multi") == result_bytes(tmp_path / "reference", "multi")


def test_resume_of_a_finished_run_rewrites_nothing(tmp_path):
    cfg = tiny_config("clonal")
    first = run_evolution(tmp_path, cfg, evaluator=synthetic)
    stamps = {p.name: p.stat().st_mtime_ns for p in tmp_path.iterdir()}

    def never(groups, generation):
        raise AssertionError("a finished run evaluated again")

    assert run_evolution(tmp_path, cfg, evaluator=never, resume=True) == first
    assert {p.name: p.stat().st_mtime_ns for p in tmp_path.iterdir()} == stamps


def test_load_results_reads_a_partial_run_up_to_its_checkpoint(tmp_path):
    cfg = tiny_config("clonal")
    with pytest.raises(Crash):
        run_evolution(tmp_path, cfg, evaluator=crashing(synthetic, 7))
    results = load_results(tmp_path)
    assert results["best_groups"].shape == (6, 5, 103), "checkpoint after generation 5"
    assert results["archive_groups"].shape == (2 * 3, 5, 103)


# --- refusals -------------------------------------------------------------------------------


def test_folder_of_a_different_run_is_refused_and_left_untouched(tmp_path):
    run_evolution(tmp_path, tiny_config("clonal"), evaluator=synthetic)
    before = {p.name: p.read_bytes() for p in tmp_path.iterdir()}
    for other in (tiny_config("clonal", seed=9), tiny_config("single"),
                  tiny_config("clonal", mutation_sigma=0.2)):
        with pytest.raises(RunError, match="different run"):
            run_evolution(tmp_path, other, evaluator=synthetic, resume=True)
    assert {p.name: p.read_bytes() for p in tmp_path.iterdir()} == before


def test_existing_run_without_resume_is_refused(tmp_path):
    with pytest.raises(Crash):
        run_evolution(tmp_path, tiny_config(), evaluator=crashing(synthetic, 4))
    with pytest.raises(RunError, match="--resume"):
        run_evolution(tmp_path, tiny_config(), evaluator=synthetic)


def test_non_empty_folder_without_a_run_is_refused(tmp_path):
    (tmp_path / "notes.txt").write_text("mine")
    with pytest.raises(RunError, match="holds no run"):
        run_evolution(tmp_path, tiny_config(), evaluator=synthetic, resume=True)
    assert [p.name for p in tmp_path.iterdir()] == ["notes.txt"]


# --- the command: bad input writes nothing ----------------------------------------------------


def cli(argv, capsys):
    code = evolve_command.standalone([str(a) for a in argv])
    return code, capsys.readouterr().err


def test_unknown_condition_is_refused_by_the_command(tmp_path, capsys):
    with pytest.raises(SystemExit) as exit_info:
        evolve_command.standalone(["--condition", "greedy", "--out", str(tmp_path / "out")])
    assert exit_info.value.code != 0
    assert "greedy" in capsys.readouterr().err
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize("content,message", [
    ("evolution:\n  mutation_rate: 0.1\n", "unknown key 'evolution.mutation_rate'"),
    ("evolution:\n  crossover_probability: 1.5\n", "above the maximum"),
    ("evolution:\n  groups_clonal: 10\n", "truncation"),
    ("evolution: [1, 2\n", "not valid YAML"),
])
def test_bad_config_is_named_and_nothing_is_written(tmp_path, capsys, content, message):
    config = tmp_path / "bad.yaml"
    config.write_text(content)
    code, err = cli(["--condition", "clonal", "--config", config, "--out", tmp_path / "out"],
                    capsys)
    assert code != 0 and message in err and "Traceback" not in err
    assert not (tmp_path / "out").exists()


def test_bad_command_line_values_are_named(tmp_path, capsys):
    code, err = cli(["--seed", "-1", "--out", tmp_path / "out"], capsys)
    assert code != 0 and "evolution.seed" in err
    code, err = cli(["--generations", "0", "--out", tmp_path / "out"], capsys)
    assert code != 0 and "evolution.generations" in err
    code, err = cli(["--config", tmp_path / "missing.yaml", "--out", tmp_path / "out"], capsys)
    assert code != 0 and "not found" in err
    assert not (tmp_path / "out").exists()


def test_output_folder_that_cannot_be_created_is_named(tmp_path, capsys):
    blocker = tmp_path / "a_file"
    blocker.write_text("")
    code, err = cli(["--condition", "single", "--out", blocker / "run"], capsys)
    assert code != 0 and "cannot be created" in err and str(blocker) in err
    code, err = cli(["--condition", "single", "--out", blocker], capsys)
    assert code != 0 and "not a folder" in err


@pytest.mark.skipif(os.geteuid() == 0, reason="root may write anywhere: no read-only folder")
def test_read_only_output_folder_is_named(tmp_path, capsys):
    locked = tmp_path / "locked"
    locked.mkdir()
    locked.chmod(0o500)
    try:
        code, err = cli(["--out", locked / "run"], capsys)
        assert code != 0 and "not writable" in err
    finally:
        locked.chmod(0o700)


def graph_evaluator_present():
    try:
        return importlib.util.find_spec("taskalloc_ros.graph.evaluator") is not None
    except ImportError:
        return False


@pytest.mark.skipif(graph_evaluator_present(), reason="the graph evaluator is installed")
def test_missing_graph_evaluator_is_named(tmp_path, capsys):
    code, err = cli(["--evaluator", "graph", "--out", tmp_path / "out"], capsys)
    assert code != 0 and "graph evaluator" in err
    assert not (tmp_path / "out").exists()


# --- the real thing: SIGKILL a `taskalloc evolve` process at random moments --------------------


def evolve_command_line(args):
    if importlib.util.find_spec("taskalloc_ros.cli") is not None:
        launcher = ["-c", "import sys; from taskalloc_ros.cli import main; sys.exit(main())"]
    else:
        launcher = ["-m", "taskalloc_ros.commands.evolve"]
    verb = ["evolve"] if launcher[0] == "-c" else []
    return [sys.executable, *launcher, *verb, *map(str, args)]


def generations_logged(folder):
    """Return how many generation lines timings.log holds (all attempts together)."""
    try:
        return (Path(folder) / "timings.log").read_text().count("\ngeneration ")
    except FileNotFoundError:
        return 0


def kill_at_a_random_moment(process, folder, chooser, startup):
    """SIGKILL `process` at a random moment: during start-up, or inside a random generation."""
    if chooser.random() < 0.25:
        time.sleep(chooser.uniform(0.05, startup))
    else:
        target = generations_logged(folder) + chooser.randint(1, 3)
        while generations_logged(folder) < target and process.poll() is None:
            time.sleep(0.005)
        time.sleep(chooser.uniform(0.0, 0.15))
    if process.poll() is not None:
        return False
    process.send_signal(signal.SIGKILL)
    return True


def test_sigkill_at_random_moments_then_resume_gives_byte_identical_files(tmp_path):
    pytest.importorskip("numba", reason="the batch engine needs numba")
    overlay = tmp_path / "tiny.yaml"
    overlay.write_text(
        "evolution:\n"
        "  groups_multi: 4\n  checkpoint_every: 3\n  archive_last_generations: 5\n"
        "evaluation:\n  sequences: [ABA, BAB]\n"
    )
    args = ["--condition", "multi", "--seed", "11", "--generations", "24", "--config", overlay,
            "--no-progress"]
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(
        [str(ROOT)] + [p for p in os.environ.get("PYTHONPATH", "").split(os.pathsep) if p])}

    began = time.monotonic()
    reference = subprocess.run(evolve_command_line([*args, "--out", tmp_path / "reference"]),
                               env=env, capture_output=True, text=True, timeout=300)
    assert reference.returncode == 0, reference.stderr
    duration = time.monotonic() - began
    startup = min(3.0, max(0.1, duration - generations_logged(tmp_path / "reference") * 0.1))

    chooser = random.Random(20240611)
    folder, killed = tmp_path / "run", 0
    for attempt in range(12):
        process = subprocess.Popen(evolve_command_line([*args, "--out", folder, "--resume"]),
                                   env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
        if attempt < 5:
            killed += kill_at_a_random_moment(process, folder, chooser, startup)
        _, err = process.communicate(timeout=300)
        if process.returncode == 0:
            break
        assert process.returncode == -signal.SIGKILL, err.decode()
    assert process.returncode == 0, err.decode()
    assert killed >= 4, "the kills must interrupt the run"
    assert result_bytes(folder, "multi") == result_bytes(tmp_path / "reference", "multi")


def test_a_run_folder_in_use_by_another_process_is_refused(tmp_path):
    with pytest.raises(Crash):
        run_evolution(tmp_path, tiny_config(), evaluator=crashing(synthetic, 4))
    holder = run_module.RunFolder(tmp_path).lock()
    try:
        # flock locks belong to open files: a second open file description conflicts too
        with pytest.raises(RunError, match="another process"):
            run_evolution(tmp_path, tiny_config(), evaluator=synthetic, resume=True)
    finally:
        holder.close()
    run_evolution(tmp_path, tiny_config(), evaluator=synthetic, resume=True)


@pytest.mark.parametrize("condition", ["clonal", "single"])
def test_result_files_hold_the_scores_a_direct_evaluation_gives(tmp_path, condition):
    """generations.csv, archive.csv and load_results against a direct evaluate_groups of the
    stored groups (evolution stream, the run's seed, each row's generation; common random numbers
    pinned on, so a group's score does not depend on the others). clonal and single: a group's
    scores are those of the generation it is listed in (multi keeps its parents' older scores)."""
    pytest.importorskip("numba", reason="the batch engine needs numba")
    import csv

    from taskalloc_ros.core.evaluate import STREAM_EVOLUTION, evaluate_groups

    cfg = tiny_config(condition, generations=3).with_overrides(
        {"evaluation": {"sequences": ["ABA", "BAB"], "common_random_numbers": True}})
    run_evolution(tmp_path, cfg)
    with open(tmp_path / "generations.csv", newline="") as handle:
        generations = list(csv.DictReader(handle))
    with open(tmp_path / "archive.csv", newline="") as handle:
        archive = list(csv.DictReader(handle))
    best, archived = np.load(tmp_path / "best_groups.npy"), np.load(tmp_path / "archive_groups.npy")
    loaded = load_results(tmp_path)
    assert np.array_equal(loaded["best_groups"], best)
    assert np.array_equal(loaded["archive_groups"], archived)

    def direct(groups, generation):
        result = evaluate_groups(groups, cfg, run_seed=3, generation=generation,
                                 stream=STREAM_EVOLUTION)
        return result.M_bar, result.L_bar

    assert [int(r["generation"]) for r in generations] == [0, 1, 2]
    for g, row in enumerate(generations):
        M, L = direct(best[g][None], g)
        assert float(row["best_M_bar"]) == M[0] and float(row["best_L_bar"]) == L[0]
        assert float(row["best_F_bar"]) == M[0] + L[0]
        assert int(row["evaluations"]) == 6 * (g + 1)
        top = "max_M_bar" if condition == "clonal" else "max_F_bar"
        assert float(row[top]) == float(row["best_M_bar" if condition == "clonal" else
                                            "best_F_bar"])
        assert float(row["mean_M_bar"]) <= float(row["max_M_bar"])
    assert len(archive) == len(archived) == 3 * 3        # 3 best groups of each generation
    for row in archive:
        M, L = direct(archived[int(row["row"])][None], int(row["generation"]))
        assert (float(row["M_bar"]), float(row["L_bar"])) == (M[0], L[0])
        assert float(row["F_bar"]) == M[0] + L[0]
    places = [[float(r["M_bar"] if condition == "clonal" else r["F_bar"]) for r in archive
               if int(r["generation"]) == g] for g in range(3)]
    assert all(p == sorted(p, reverse=True) for p in places)   # best first


def test_timings_log_records_the_robot_steps_of_each_batch_generation(tmp_path):
    from taskalloc_ros.evolution.bench import logged_generations
    from taskalloc_ros.evolution.status import seconds_per_generation

    cfg = tiny_config("clonal", generations=3).with_overrides(
        {"trial": {"steps": 30, "phase1_steps": 10, "phase2_steps_range": [10, 12]},
         "evaluation": {"sequences": ["AB", "BA"]}})
    run_evolution(tmp_path, cfg)   # the batch evaluator
    lines = [line.split() for line in (tmp_path / "timings.log").read_text().splitlines()
             if line.startswith("generation ")]
    steps = [int(parts[parts.index("robot_steps") + 1]) for parts in lines]
    groups, robots = int(cfg["evolution"]["groups_clonal"]), int(cfg["trial"]["robots"])
    most = groups * 2 * 2 * 30 * robots      # groups x sequences x trials x steps x robots
    assert len(steps) == 3 and all(groups * 2 * 2 * robots <= s <= most for s in steps)
    assert logged_generations(tmp_path) == (sum(steps), pytest.approx(
        sum(float(parts[parts.index("total_s") + 1]) for parts in lines)))
    assert seconds_per_generation(tmp_path) is not None   # `taskalloc status` still reads it
