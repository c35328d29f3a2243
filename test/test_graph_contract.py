"""The topic contract across processes, inspect, plugging in controllers, `taskalloc launch`."""
import json
import signal
import subprocess
import sys
import time
import warnings
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, __file__.rsplit("/", 1)[0])
from graph_helpers import SHORT, Probe, random_group  # noqa: E402

from taskalloc_ros.core.config import load_config  # noqa: E402
from taskalloc_ros.core.evaluate import evaluate_controllers, evaluate_groups  # noqa: E402
from taskalloc_ros.core.randomness import STREAM_DEMO  # noqa: E402
from taskalloc_ros.graph.contract import contract_topics  # noqa: E402
from taskalloc_ros.graph.launcher import ProcessGraph, graph_specs, write_config  # noqa: E402
from taskalloc_ros.graph.rules import RuleBasedController  # noqa: E402
from taskalloc_ros.graph.stop_signal import needed_last_resort  # noqa: E402

TASKALLOC = [sys.executable, "-m", "taskalloc_ros.cli"]


def short_yaml(tmp_path):
    import yaml

    path = tmp_path / "short.yaml"
    path.write_text(yaml.safe_dump(SHORT))
    return str(path)


def m_bar_line(out: str) -> str:
    return next(line for line in out.splitlines() if line.startswith("M_bar ="))


def children_of(pid: int) -> list[int]:
    kids = []
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            fields = stat.read_text().rsplit(")", 1)[1].split()
        except OSError:
            continue
        if int(fields[1]) == pid:
            kids.append(int(stat.parent.name))
    return kids


def probe_contract(tmp_path):
    """From this process: every contract topic with its type, QoS, owners; the services."""
    from taskalloc_ros.graph import runtime
    import rclpy
    from rclpy.qos import ReliabilityPolicy

    context = rclpy.Context()
    rclpy.init(context=context)
    try:
        node = rclpy.create_node("contract_probe", context=context)
        executor = runtime.make_executor("events", context=context)
        executor.add_node(node)
        expected = contract_topics(5)

        def all_there():
            seen = dict(node.get_topic_names_and_types())
            return all(t in seen and seen[t] == [k] for t, k in expected.items())

        assert runtime.spin_until(executor, all_there, 30), node.get_topic_names_and_types()
        services = ["/simulator/start_trial", "/simulator/reset", "/simulator/place_robots"] + [
            f"/robot_{r}/{s}" for r in range(5) for s in ("set_genotype", "reset")]
        owners = {f"/robot_{r}/wheels": (f"/robot_{r}", "controller") for r in range(5)}
        owners.update({f"/robot_{r}/sensors": ("/", "simulator") for r in range(5)})
        owners["/fitness"] = ("/", "simulator")

        def problems():  # discovery data (node names, services) may come in late: poll
            out = [f"no service {s}" for s in services
                   if s not in dict(node.get_service_names_and_types())]
            for topic, owner in owners.items():
                infos = node.get_publishers_info_by_topic(topic)
                got = [(i.node_namespace, i.node_name, i.qos_profile.reliability) for i in infos]
                if got != [owner + (ReliabilityPolicy.RELIABLE,)]:
                    out.append(f"{topic}: publishers {got}")
            return out

        assert runtime.spin_until(executor, lambda: not problems(), 20), problems()
        executor.shutdown()
        node.destroy_node()
    finally:
        rclpy.try_shutdown(context=context)


def test_contract_and_inspect_list_echo_hz_are_seen_from_other_processes(tmp_path):
    cfg = load_config()  # full-length trials: the graph keeps publishing while we look
    np.save(tmp_path / "g.npy", random_group(1))
    with ProcessGraph(tmp_path, log_dir=tmp_path / "logs") as graph:
        graph.start_all(graph_specs(robots=5, config_file=write_config(cfg, tmp_path),
                                    group_file=str(tmp_path / "g.npy"),
                                    manager={"mode": "evaluate", "sequences": ["ABA", "BAB"] * 8}))
        probe_contract(tmp_path)  # (the graph is stopped when we have seen enough)
        runs = {
            "list": ["list", "--json", "--wait", "3"],
            "hz": ["hz", "/robot_0/sensors", "--duration", "1.5", "--json", "--timeout", "20"],
            "echo": ["echo", "/robot_2/wheels", "--count", "3", "--json", "--timeout", "20"],
            "phase": ["echo", "/trial/phase", "--json", "--timeout", "20"],
        }
        procs = {k: subprocess.Popen(TASKALLOC + ["inspect"] + a, stdout=subprocess.PIPE,
                                     stderr=subprocess.PIPE, text=True) for k, a in runs.items()}
        outs = {k: p.communicate(timeout=60) for k, p in procs.items()}
        assert graph.procs["evolution_manager"].poll() is None, "the graph ended too early"
    for k, p in procs.items():
        assert p.returncode == 0, (k, outs[k])
    listed = {d["topic"]: d for d in map(json.loads, outs["list"][0].splitlines())}
    for topic, kind in contract_topics(5).items():
        assert listed[topic]["types"] == [kind]
    assert listed["/robot_0/sensors"]["publishers"] == 1
    assert listed["/robot_0/wheels"]["subscribers"] >= 1
    rate = json.loads(outs["hz"][0])      # its statistics agree (no rate is asserted here)
    assert rate["window"] >= 2 and rate["min"] <= 1.0 / rate["rate"] <= rate["max"]
    wheels = [json.loads(line) for line in outs["echo"][0].splitlines()]
    assert len(wheels) == 3 and all(w["robot_id"] == 2 for w in wheels)
    assert wheels[1]["step"] > wheels[0]["step"] or wheels[1]["step"] == 0
    assert listed["/robot_0/wheels"]["publishers"] == 1
    phase = json.loads(outs["phase"][0])
    assert set(phase) >= {"step", "phase", "environment", "green_light", "red_light"}


def test_inspect_names_a_missing_topic_without_a_traceback():
    run = subprocess.run(TASKALLOC + ["inspect", "echo", "/no_such_topic", "--timeout", "1"],
                         capture_output=True, text=True, timeout=60)
    assert run.returncode == 1
    assert "/no_such_topic not found" in run.stderr and "Traceback" not in run.stderr


def stopped_within(process, timeout_s) -> bool:
    """Wait for process; abort it (stack dump) if it has not stopped in timeout_s, then kill
    it if need be, so that it cannot leak into later tests."""
    try:
        process.wait(timeout_s)
        return True
    except subprocess.TimeoutExpired:
        process.send_signal(signal.SIGABRT)   # faulthandler (on in rclpy's EventsExecutor): stacks
        try:
            process.wait(5)
        except subprocess.TimeoutExpired:
            process.kill()
            process.wait()
        return False


def test_external_controllers_plug_in_with_taskalloc_launch_and_score_as_the_core(tmp_path):
    overlay = short_yaml(tmp_path)
    launch = subprocess.Popen(TASKALLOC + [
        "launch", "--controllers", "external", "--mode", "evaluate", "--sequences", "ABA,BAB",
        "--seed", "3", "--config", overlay], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
        text=True)
    with Probe() as probe:   # the user's controllers may come later than the graph
        probe.wait_for_publishers(["/robot_0/sensors", "/trial/phase"], timeout=90)
    logs = [tmp_path / f"robot_{r}.log" for r in range(5)]
    mine = [subprocess.Popen([sys.executable, "-m", "taskalloc_ros.nodes.rule_based_controller",
                              "--ros-args", "-r", f"__ns:=/robot_{r}"],
                             stdout=subprocess.DEVNULL, stderr=open(logs[r], "w"))
            for r in range(5)]
    try:
        out, err = launch.communicate(timeout=90)
    finally:
        for p in mine:
            p.send_signal(signal.SIGINT)
        deaf = [r for r, p in enumerate(mine) if not stopped_within(p, 10)]
    assert not deaf, (f"controllers of robots {deaf} still ran 10 s after Ctrl-C (stack from "
                      "SIGABRT):\n" + "\n".join(logs[r].read_text()[-3000:] for r in deaf))
    for r, log in enumerate(logs):   # stopped by stop_signal's last resorts: say where
        text = log.read_text()
        if needed_last_resort(text):
            warnings.warn(f"robot {r}'s controller needed the stop grace:\n{text[-3000:]}",
                          stacklevel=1)
    assert launch.returncode == 0, err
    cfg = load_config(overlay)
    ref = evaluate_controllers([[RuleBasedController(r) for r in range(5)]], cfg, run_seed=3,
                               stream=STREAM_DEMO, sequences=["ABA", "BAB"])
    assert m_bar_line(out).split()[:6] == (
        f"M_bar = {ref.M_bar[0]:.4f} L_bar = {ref.L_bar[0]:.4f}".split())
    assert "waiting for a controller" in err


def test_launch_single_process_scores_a_group_as_the_core(tmp_path):
    overlay = short_yaml(tmp_path)
    np.save(tmp_path / "g.npy", random_group(2))
    run = subprocess.run(TASKALLOC + ["launch", "--single-process", "--group",
                                      str(tmp_path / "g.npy"), "--sequences", "ABA,BAB",
                                      "--seed", "5", "--config", overlay],
                         capture_output=True, text=True, timeout=90)
    assert run.returncode == 0, run.stderr
    ref = evaluate_groups(random_group(2), load_config(overlay), run_seed=5, stream=STREAM_DEMO,
                          sequences=["ABA", "BAB"], engine="core")
    assert m_bar_line(run.stdout).split()[:6] == (
        f"M_bar = {ref.M_bar[0]:.4f} L_bar = {ref.L_bar[0]:.4f}".split())


def wait_until_trials_run(timeout=60):
    """Return once the graph's trials are going (a /trial/phase message with a phase)."""
    from taskalloc_ros.graph import qos, runtime
    import rclpy
    from taskalloc_msgs.msg import TrialPhase

    context = rclpy.Context()
    rclpy.init(context=context)
    try:
        node = rclpy.create_node("phase_probe", context=context)
        executor = runtime.make_executor("events", context=context)
        executor.add_node(node)
        phases = []
        node.create_subscription(TrialPhase, "/trial/phase", lambda m: phases.append(m.phase),
                                 qos.PHASE)
        assert runtime.spin_until(executor, lambda: any(phases), timeout)
        executor.shutdown()
        node.destroy_node()
    finally:
        rclpy.try_shutdown(context=context)


def test_ctrl_c_on_taskalloc_launch_stops_every_process_it_started(tmp_path):
    np.save(tmp_path / "g.npy", random_group(3))
    launch = subprocess.Popen(TASKALLOC + ["launch", "--group", str(tmp_path / "g.npy"),
                                           "--sequences", "ABA,BAB,ABA,BAB",
                                           "--log-dir", str(tmp_path / "logs")],
                              stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 90      # an overall timeout on an event: 7 children
    while len(children_of(launch.pid)) < 7 and time.monotonic() < deadline:
        time.sleep(0.2)
    kids = children_of(launch.pid)
    assert len(kids) == 7  # simulator, 5 controllers, manager
    wait_until_trials_run()
    launch.send_signal(signal.SIGINT)
    launch.communicate(timeout=60)
    assert launch.returncode == 130
    assert not [k for k in kids if Path(f"/proc/{k}").exists()
                and "Z" not in Path(f"/proc/{k}/stat").read_text().rsplit(")", 1)[1].split()[0]]
    logs = "".join(p.read_text() for p in (tmp_path / "logs").glob("*.log"))
    assert "Traceback" not in logs


@pytest.mark.parametrize("argv, message", [
    (["--mode", "evaluate"], "needs --group"),
    (["--controllers", "external", "--sequences", "AXA"], "'AXA' is not a string of environments"),
    (["--controllers", "external", "--mode", "evolve"], "needs --controllers ctrnn"),
    (["--mode", "evolve"], "needs --out"),
    (["--controllers", "external", "--robots", "12"], "--robots must be in 1..11"),
])
def test_launch_refuses_bad_input_naming_the_problem(argv, message):
    run = subprocess.run(TASKALLOC + ["launch"] + argv, capture_output=True, text=True, timeout=60)
    assert run.returncode == 2
    assert message in run.stderr and "Traceback" not in run.stderr
