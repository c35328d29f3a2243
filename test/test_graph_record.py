"""Recording (MCAP round trip), rendering, replaying, and the manager's evolve modes."""
import json
import subprocess
import sys

import numpy as np
import yaml

sys.path.insert(0, __file__.rsplit("/", 1)[0])
from graph_helpers import SHORT, Probe, random_group, short_config  # noqa: E402

from taskalloc_ros.core.config import load_config  # noqa: E402
from taskalloc_ros.core.evaluate import evaluate_groups  # noqa: E402
from taskalloc_ros.core.randomness import STREAM_DEMO  # noqa: E402
from taskalloc_ros.graph.launcher import ProcessGraph, graph_specs, write_config  # noqa: E402

TASKALLOC = [sys.executable, "-m", "taskalloc_ros.cli"]


def test_replay_group_records_an_mcap_that_reads_back_and_renders_a_gif(tmp_path):
    from PIL import Image

    from taskalloc_ros.graph.record import read_bag
    from taskalloc_ros.graph.replay import replay_group

    cfg = short_config()
    group = random_group(4)
    out = replay_group(group, cfg, run_seed=2, sequences=["ABA"], out_dir=tmp_path)
    ref = evaluate_groups(group, cfg, run_seed=2, stream=STREAM_DEMO, sequences=["ABA"],
                          engine="core")
    assert out["M_bar"] == ref.M_bar[0] and out["L_bar"] == ref.L_bar[0]
    by_topic = {}
    for topic, msg, _t in read_bag(out["mcap"]):  # the mcap reader with the ROS 2 decoder
        by_topic.setdefault(topic, []).append(msg)
    fitness = by_topic["/fitness"]
    assert [(f.sequence_index, f.trial_index, f.environment) for f in fitness] == [
        (0, 0, "A"), (0, 1, "B"), (0, 2, "A")]
    for f, r in zip(fitness, ref.records(0)):
        assert (f.m_ev, f.steps_run, list(f.task), list(f.frozen)) == (
            r.m_ev, r.steps_run, list(r.task), list(r.frozen))
    steps = sum(r.steps_run for r in ref.records(0))
    for robot in range(5):
        sensors = by_topic[f"/robot_{robot}/sensors"]
        assert len(sensors) >= 0.9 * steps and len(sensors[0].ir) == 8
        assert all(s.robot_id == robot for s in sensors)
        assert len(by_topic[f"/robot_{robot}/wheels"]) >= 0.9 * steps
    assert {p.phase for p in by_topic["/trial/phase"]} >= {0, 1, 2, 3}
    assert len(by_topic["/clock"]) >= 0.9 * steps
    assert {m.id for m in by_topic["/world/markers"][0].markers} >= {0, 1, 2, 3, 4, 100, 104}
    gif = Image.open(out["gif"])
    assert gif.n_frames > 10 and gif.size == (480, 480)
    # every frame says who counts as forager / patroller so far; a trial's last frame says
    # what the simulator scored
    from taskalloc_ros.graph.render import frame_title, frames_from_mcap

    frames = frames_from_mcap(out["mcap"])
    assert all(f.roles is not None for f in frames)
    for f, r in zip(fitness, ref.records(0)):
        last = [fr for fr in frames if fr.trial[2] == f.trial_index][-1]
        assert last.roles == (tuple(i for i, t in enumerate(r.task) if t == "F"),
                              tuple(i for i, t in enumerate(r.task) if t == "P"))
    assert all(f.roles == ((), ()) for f in frames if f.phase == 1)
    assert "Env A" in frame_title(frames[0]) and "phase 1" in frame_title(frames[0])
    # the nest is pictured in the grey the floor sensor reads: dark in Env A, light in Env B
    greys = {env: {round(f.nest_grey, 5) for f in frames if f.environment == env}
             for env in "AB"}
    assert greys == {"A": {0.35}, "B": {0.675}}


def test_taskalloc_record_writes_a_running_graphs_trials_and_render_draws_them(tmp_path):
    from taskalloc_ros.graph.record import read_bag

    cfg = short_config()
    np.save(tmp_path / "g.npy", random_group(5))
    bag = tmp_path / "live.mcap"
    recorder = subprocess.Popen(TASKALLOC + ["record", "--out", str(bag), "--trials", "3"],
                                stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    with Probe(listen=False) as probe:     # the recorder listens before the graph starts
        probe.wait_for_subscribers(["/fitness", "/trial/phase", "/robot_4/sensors",
                                    "/robot_4/wheels"], timeout=90)
    with ProcessGraph(tmp_path, log_dir=tmp_path / "logs") as graph:
        graph.start_all(graph_specs(robots=5, config_file=write_config(cfg, tmp_path),
                                    group_file=str(tmp_path / "g.npy"),
                                    manager={"mode": "evaluate", "sequences": ["ABA"]}))
        assert graph.wait("evolution_manager", timeout=90) == 0
        out, err = recorder.communicate(timeout=30)
    assert recorder.returncode == 0, err
    counts = json.loads(out)["messages"]
    assert counts["/fitness"] == 3 and counts["/robot_4/sensors"] > 100
    assert [m.trial_index for t, m, _ in read_bag(bag, topics=["/fitness"])] == [0, 1, 2]
    gif = tmp_path / "live.gif"
    run = subprocess.run(TASKALLOC + ["render", "--mcap", str(bag), "--out", str(gif),
                                      "--trial", "1", "--every", "3"],
                         capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, run.stderr
    assert gif.stat().st_size > 10_000
    run = subprocess.run(TASKALLOC + ["render", "--group", str(tmp_path / "g.npy"), "--out",
                                      str(tmp_path / "ev.gif"), "--sequence", "AB",
                                      "--every", "6", "--config", str(tmp_path / "config.yaml")],
                         capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, run.stderr


def tiny_evolution(tmp_path, **graph):
    overlay = {**SHORT, "evolution": {"generations": 2, "groups_clonal": 3, "truncation": 2,
                                      "archive_best_groups": 2, "checkpoint_every": 1,
                                      "archive_last_generations": 1, "seed": 4},
               "evaluation": {"sequences": ["AB", "BA"]}, "graph": graph}
    path = tmp_path / "tiny.yaml"
    path.write_text(yaml.safe_dump(overlay))
    return str(path)


def test_evolve_through_the_graph_gives_the_batch_runs_result_files(tmp_path):
    from taskalloc_ros.evolution.run import run_evolution

    overlay = tiny_evolution(tmp_path)
    run = subprocess.run(TASKALLOC + ["launch", "--mode", "evolve", "--evaluator", "graph",
                                      "--out", str(tmp_path / "graph_run"), "--config", overlay,
                                      "--seed", "4", "--log-dir", str(tmp_path / "logs")],
                         capture_output=True, text=True, timeout=150)
    assert run.returncode == 0, run.stderr
    run_evolution(tmp_path / "batch_run", load_config(overlay))
    for name in ("generations.csv", "best_groups.npy"):
        assert (tmp_path / "graph_run" / name).read_bytes() == (
            tmp_path / "batch_run" / name).read_bytes(), name


def test_evolve_with_the_batch_engine_replays_the_best_group_through_the_graph(tmp_path):
    overlay = tiny_evolution(tmp_path, replay_every=1)
    run = subprocess.run(TASKALLOC + ["launch", "--mode", "evolve", "--evaluator", "batch",
                                      "--out", str(tmp_path / "run"), "--config", overlay,
                                      "--single-process"],
                         capture_output=True, text=True, timeout=150)
    assert run.returncode == 0, run.stderr
    log = run.stderr
    assert log.count("through the graph") == 2 and log.count("records identical") == 2, log


def test_a_model_with_other_nest_greys_is_pictured_as_its_floor_sensor_reads_them():
    from taskalloc_ros.graph.render import frames_from_evaluation

    swapped = load_config(overrides={"world": {"nest_floor_env_a": 0.5, "nest_floor_env_b": 1.0}})
    for cfg, grey_a, grey_b in ((load_config(), 0.35, 0.675), (swapped, 0.675, 0.35)):
        frames = frames_from_evaluation(random_group(3), cfg.with_overrides(
            {"trial": {"steps": 20}}), run_seed=1, stream=STREAM_DEMO, sequence="AB", every=10)
        assert {(f.environment, round(f.nest_grey, 9)) for f in frames} == {
            ("A", grey_a), ("B", grey_b)}
