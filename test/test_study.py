"""Studies: conditions x seeds in a local process pool or on Ray, resumable, refusing others."""

import importlib.util
import os
import subprocess
import sys
from pathlib import Path

import pytest

from taskalloc_ros.commands import study as study_command
from taskalloc_ros.core.config import ConfigError, load_config
from taskalloc_ros.evolution.run import RunError, make_evaluator, run_evolution
from taskalloc_ros.evolution.study import STUDY_TABLE, run_config, run_study, study_runs

pytest.importorskip("numba", reason="studies run the batch engine, which needs numba")

ROOT = Path(__file__).resolve().parents[1]
RESULT_FILES = ("config.yaml", "generations.csv", "archive.csv", "best_groups.npy",
                "archive_groups.npy", "summary.json")
TINY = {
    "study": {"conditions": ["clonal", "multi"], "seeds": [1, 2]},
    "evolution": {"generations": 4, "groups_clonal": 4, "groups_multi": 4, "truncation": 3,
                  "archive_best_groups": 2, "checkpoint_every": 2,
                  "archive_last_generations": 2},
    "evaluation": {"sequences": ["ABA", "BAB"]},
}


def study_config(**study):
    cfg = load_config(overrides=TINY)
    return cfg.with_overrides({"study": study}) if study else cfg


def result_bytes(folder):
    folder = Path(folder)
    names = list(RESULT_FILES) + (["best_L_groups.npy"] if "multi" in str(folder) else [])
    return {name: (folder / name).read_bytes() for name in names}


@pytest.fixture(scope="module")
def references(tmp_path_factory):
    """Each study run made alone, in this process: the bytes the study must reproduce."""
    cfg, base = study_config(), tmp_path_factory.mktemp("references")
    out = {}
    for run in study_runs(cfg, base):
        run_evolution(run.folder, run_config(cfg, run))
        out[run.name] = result_bytes(run.folder)
    return out


def check_against(references, out):
    for run in study_runs(study_config(), Path(out).resolve()):
        assert result_bytes(run.folder) == references[run.name], run.name


def interrupt_at_generation_3(run, cfg):
    """Leave `run` as a stopped process leaves it: checkpointed at generation 2, then more."""
    evaluate = make_evaluator(run_config(cfg, run))

    def dies_at_generation_3(groups, generation):
        if generation == 3:
            raise KeyboardInterrupt
        return evaluate(groups, generation)

    with pytest.raises(KeyboardInterrupt):
        run_evolution(run.folder, run_config(cfg, run), evaluator=dies_at_generation_3)


def test_local_pool_runs_every_condition_and_seed(tmp_path, references):
    outcomes = run_study(tmp_path, study_config(), workers=2)
    assert [(run.condition, run.seed, error) for run, _, error in outcomes] == [
        ("clonal", 1, None), ("clonal", 2, None), ("multi", 1, None), ("multi", 2, None)]
    check_against(references, tmp_path)
    table = (tmp_path / STUDY_TABLE).read_text().splitlines()
    assert table[0].startswith("condition,seed,status")
    assert [line.split(",")[:3] for line in table[1:]] == [
        ["clonal", "1", "finished"], ["clonal", "2", "finished"],
        ["multi", "1", "finished"], ["multi", "2", "finished"]]


def test_study_skips_finished_runs_and_resumes_interrupted_ones(tmp_path, references):
    cfg = study_config()
    out = tmp_path.resolve()
    runs = study_runs(cfg, out)
    # a study that was stopped: one run finished, one interrupted after its first checkpoint
    (out / "study.yaml").write_text(cfg.dump_yaml())
    run_evolution(runs[0].folder, run_config(cfg, runs[0]))
    finished_stamp = (runs[0].folder / "summary.json").stat().st_mtime_ns
    interrupt_at_generation_3(runs[2], cfg)
    assert not (runs[2].folder / "summary.json").exists()

    outcomes = run_study(out, cfg, workers=2)
    assert all(error is None for _, _, error in outcomes)
    assert (runs[0].folder / "summary.json").stat().st_mtime_ns == finished_stamp
    check_against(references, out)


def test_a_folder_of_another_study_is_refused(tmp_path):
    run_study(tmp_path, study_config(conditions=["clonal"], seeds=[1]), workers=1)
    before = sorted(p.relative_to(tmp_path) for p in tmp_path.rglob("*"))
    with pytest.raises(RunError, match="different study"):
        run_study(tmp_path, study_config(conditions=["clonal"], seeds=[1, 2]), workers=1)
    assert sorted(p.relative_to(tmp_path) for p in tmp_path.rglob("*")) == before


def test_bad_study_input_is_named_and_writes_nothing(tmp_path, capsys):
    with pytest.raises(ConfigError, match="study.seeds"):
        run_study(tmp_path / "a", study_config(seeds=[]))
    with pytest.raises(ConfigError, match="repeats"):
        run_study(tmp_path / "a", study_config(seeds=[1, 1]))
    bad = tmp_path / "bad.yaml"
    bad.write_text("study:\n  conditions: [clonal, greedy]\n")
    code = study_command.standalone(["--config", str(bad), "--out", str(tmp_path / "a")])
    err = capsys.readouterr().err
    assert code != 0 and "'greedy' is not one of" in err and "Traceback" not in err
    code = study_command.standalone(["--workers", "0", "--out", str(tmp_path / "a")])
    assert code != 0 and "--workers" in capsys.readouterr().err
    assert not (tmp_path / "a").exists()


def test_study_command_runs_and_reports(tmp_path, capsys):
    overlay = tmp_path / "study.yaml"
    overlay.write_text(
        "study: {conditions: [clonal], seeds: [5]}\n"
        "evolution: {generations: 2, groups_clonal: 4, truncation: 3, archive_best_groups: 2}\n"
        "evaluation: {sequences: [ABA]}\n")
    code = study_command.standalone(["--config", str(overlay), "--out", str(tmp_path / "s"),
                                     "--workers", "1", "--no-progress"])
    assert code == 0, capsys.readouterr().err
    assert "1 of 1 runs finished" in capsys.readouterr().out
    assert (tmp_path / "s" / "clonal" / "seed_5" / "summary.json").exists()


@pytest.mark.skipif(importlib.util.find_spec("ray") is None,
                    reason="Ray is not installed (optional extra: pip install 'ray[default]')")
def test_ray_path_on_a_local_ray_instance(tmp_path, references):
    import ray

    pythonpath = os.pathsep.join([str(ROOT)] + [p for p in os.environ.get("PYTHONPATH", "")
                                                .split(os.pathsep) if p])
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False,
             runtime_env={"env_vars": {"PYTHONPATH": pythonpath}})
    try:
        # a worker that sees the study folder writes the run folders in place
        outcomes = run_study(tmp_path / "shared", study_config(), ray_address="auto")
        assert all(error is None for _, _, error in outcomes)
        check_against(references, tmp_path / "shared")
        # one that does not runs in a temporary folder and ships the files back, resuming
        # the partial run folder it is sent
        cfg, partial = study_config(), (tmp_path / "shipped").resolve()
        partial.mkdir()
        (partial / "study.yaml").write_text(cfg.dump_yaml())
        interrupted = study_runs(cfg, partial)[3]
        interrupt_at_generation_3(interrupted, cfg)
        outcomes = run_study(partial, study_config(), ray_address="auto", shared_folder=False)
        assert all(error is None for _, _, error in outcomes)
        check_against(references, partial)
    finally:
        ray.shutdown()


def child_pids(pid):
    """Pids whose parent is pid (read from /proc)."""
    children = []
    for status in Path("/proc").glob("[0-9]*/status"):
        try:
            fields = dict(line.split(":\t", 1) for line in status.read_text().splitlines()
                          if ":\t" in line)
        except OSError:
            continue
        if fields.get("PPid", "").strip() == str(pid):
            children.append(int(status.parent.name))
    return children


def alive(pid):
    try:
        state = Path(f"/proc/{pid}/status").read_text().split("State:\t", 1)[1][0]
    except (OSError, IndexError):
        return False
    return state != "Z"


@pytest.mark.skipif(not Path("/proc/self/status").exists(), reason="reads /proc (Linux)")
def test_killed_study_leaves_no_worker_running(tmp_path):
    import signal
    import subprocess
    import sys
    import time

    overlay = tmp_path / "long.yaml"
    overlay.write_text(
        "study: {conditions: [clonal], seeds: [1, 2]}\n"
        "evolution: {generations: 100000, groups_clonal: 4, truncation: 3, "
        "archive_best_groups: 2}\n"
        "evaluation: {sequences: [ABA]}\n")
    out = tmp_path / "s"
    study = subprocess.Popen([sys.executable, "-m", "taskalloc_ros.cli", "study", "--config",
                              str(overlay), "--out", str(out), "--workers", "2",
                              "--no-progress"], stdout=subprocess.DEVNULL,
                             stderr=subprocess.DEVNULL)
    try:
        deadline = time.monotonic() + 300
        while not all((out / "clonal" / f"seed_{s}" / "generations.csv").exists()
                      for s in (1, 2)):
            assert study.poll() is None and time.monotonic() < deadline, "study did not start"
            time.sleep(0.5)
        workers = [pid for pid in child_pids(study.pid) if alive(pid)]
        assert len(workers) >= 2, workers
        study.send_signal(signal.SIGKILL)
        study.wait()
        deadline = time.monotonic() + 30
        while any(alive(pid) for pid in workers) and time.monotonic() < deadline:
            time.sleep(0.2)
        assert not [pid for pid in workers if alive(pid)], "workers outlived their study"
    finally:
        if study.poll() is None:
            study.kill()


def test_a_pool_worker_that_imported_numba_first_gets_its_thread_count_and_can_compile():
    """Spawned workers import numba before their initialiser runs; a cold-cache compile
    re-reads numba's config and refused the count the initialiser set (fresh machines)."""
    script = (
        "import numba, numba.core.config as config\n"
        "from taskalloc_ros.evolution.study import limit_threads\n"
        "wanted = config.NUMBA_NUM_THREADS + 1\n"
        "limit_threads(wanted)\n"
        "numba.get_num_threads()\n"          # launches the threads
        "config.reload_config()\n"           # what every compile does first
        "assert numba.config.NUMBA_NUM_THREADS == wanted, numba.config.NUMBA_NUM_THREADS\n"
        "print('threads', numba.get_num_threads())\n")
    env = {k: v for k, v in os.environ.items() if k != "NUMBA_NUM_THREADS"}
    done = subprocess.run([sys.executable, "-c", script], env=env, capture_output=True,
                          text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    assert done.stdout.startswith("threads ")
