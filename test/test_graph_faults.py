"""Faults: dead or restarted controllers, bad wheel commands, refused genotypes."""
import json
import math
import os
import random
import re
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, __file__.rsplit("/", 1)[0])
from graph_helpers import Probe, random_group, short_config  # noqa: E402

from taskalloc_ros.core.config import load_config  # noqa: E402
from taskalloc_ros.core.evaluate import evaluate_groups  # noqa: E402
from taskalloc_ros.core.randomness import STREAM_DEMO, STREAM_EVOLUTION  # noqa: E402
from taskalloc_ros.graph.lockstep import Answer, Lockstep  # noqa: E402

FAST_FAULTS = {"step_timeout_s": 0.5, "max_stalled_steps": 3, "resend_after_s": 0.1,
               "discovery_timeout_s": 60.0}  # (nodes can take > 20 s to start at load 15)


def test_lockstep_rejects_stale_and_nonfinite_clamps_out_of_range_and_counts_stalls():
    lock = Lockstep(3)
    lock.begin(4)
    assert lock.offer(0, 3, 0.1, 0.1) is Answer.REJECTED_STALE
    assert lock.offer(0, 5, 0.1, 0.1) is Answer.REJECTED_STALE
    assert lock.offer(0, 4, math.nan, 0.1) is Answer.REJECTED_NONFINITE
    assert lock.offer(0, 4, 0.2, 0.2) is Answer.DUPLICATE  # already answered (with zeros)
    assert lock.offer(1, 4, 3.0, -math.inf) is Answer.REJECTED_NONFINITE
    assert not lock.complete
    assert lock.time_out() == [2]
    assert lock.complete
    np.testing.assert_array_equal(lock.wheels, np.zeros((3, 2)))
    lock.begin(5)
    assert lock.offer(1, 5, 3.0, -0.5) is Answer.CLAMPED
    assert lock.offer(9, 5, 0.0, 0.0) is Answer.REJECTED_ROBOT
    np.testing.assert_array_equal(lock.wheels[1], [1.0, -0.5])
    assert list(lock.rejected_commands) == [3, 1, 0]
    assert list(lock.clamped_commands) == [0, 1, 0]
    assert list(lock.stalled_steps) == [0, 0, 1]


def test_lockstep_counts_unattached_robots_as_stalled_without_waiting():
    lock = Lockstep(2, attached=[True, False])
    lock.begin(0)
    lock.offer(0, 0, 0.5, 0.5)
    assert lock.complete and list(lock.stalled_steps) == [0, 1]


def test_simulator_names_every_robot_whose_controller_is_gone():
    from taskalloc_ros.graph.simulation import SimulatorState, TrialSpec

    state = SimulatorState(load_config(overrides={"graph": {"compiled": False}}))
    state.start(TrialSpec("r", 1, STREAM_DEMO, 0, 0, 0, 0, 0, "A", True), [True] * 5)
    for robot in (0, 2, 4):
        state.lockstep.offer(robot, 0, 0.1, 0.1)
    present = {0, 2, 4}
    assert state.watch(0.05, 0, 0.1, 2.0, present.__contains__) == ("wait",)
    assert state.watch(0.15, 0, 0.1, 2.0, lambda r: True) == ("resend", [1, 3])
    assert state.watch(0.25, 1, 0.1, 2.0, present.__contains__) == (
        "fault", "robot_1, robot_3: controller gone (no publisher on /robot_1/wheels, "
                 "/robot_3/wheels) at step 0")


def test_respawn_policy_manager_only_when_killed_and_then_resuming():
    from taskalloc_ros.graph.launcher import exit_text, graph_specs, should_respawn

    specs = {s.label: s for s in graph_specs(robots=2, config_file="c.yaml", manager={
        "mode": "evolve", "out": "run", "resume": False})}
    manager, sim = specs["evolution_manager"], specs["simulator"]
    assert [should_respawn(sim, code) for code in (0, 1, -9)] == [True, True, True]
    assert [should_respawn(manager, code) for code in (0, 1, 2, -9, -11)] == [
        False, False, False, True, True]
    assert manager.respawned().params["resume"] is True and manager.params["resume"] is False
    assert specs["robot_1"].respawned().params == specs["robot_1"].params
    evaluate = graph_specs(robots=1, config_file="c.yaml", manager={"mode": "evaluate"})[-1]
    assert "resume" not in evaluate.respawned().params
    assert exit_text(-9) == "killed by SIGKILL" and exit_text(1) == "exit code 1"


class Killer(threading.Thread):
    """Kill the planned nodes one after the other, each at a random moment after a trial began.

    Each kill waits until the previous victim was respawned and a trial started after that
    (`began`: a /trial/phase message of a trial's step 0, so the graph was whole again and
    the previous kill's fault was raised), then for a seeded random delay; it stops early
    once `done` is set. Waits are on events, with a generous overall timeout.
    """

    def __init__(self, processes, plan, began, done, timeout_s=240.0):
        super().__init__(daemon=True)
        self.processes, self.plan, self.began, self.done = processes, plan, began, done
        self.timeout_s, self.kills, self.error = timeout_s, [], None

    def respawned(self, label, after_pid):
        return any(e["event"] == "respawned" and e["node"] == label and e["pid"] != after_pid
                   for e in list(self.processes.events))

    def run(self):
        try:
            deadline = time.monotonic() + self.timeout_s
            previous = None
            for victim, delay in self.plan:
                while previous and not self.respawned(*previous) and not self.done.is_set():
                    assert time.monotonic() < deadline, f"{previous[0]} was not respawned"
                    time.sleep(0.05)
                self.began.clear()
                while not self.began.wait(0.1) and not self.done.is_set():
                    assert time.monotonic() < deadline, "no trial began"
                if self.done.wait(delay):
                    return
                pid = self.processes.kill(victim)
                self.kills.append({"node": victim, "pid": pid, "delay_s": round(delay, 3),
                                   "time": time.time()})
                previous = (victim, pid)
        except Exception as error:  # reported by the test
            self.error = error


def log_time(line):
    """Return the wall-clock time of an rclpy log line ('[INFO] [1797355553.405] [...]: ...')."""
    match = re.search(r"\[(\d+\.\d+)\]", line)
    return float(match.group(1)) if match else None


def test_killed_controllers_and_simulator_are_respawned_and_the_evaluation_is_exact(capfd):
    """Three controller kills and one simulator kill (SIGKILL, seeded random moments) during a
    4-sequence evaluation of a CTRNN group: every node comes back, every faulted sequence is
    run again with the genotypes sent again, and the result is the batch engine's."""
    from taskalloc_ros.graph.evaluator import LiveGraph
    from taskalloc_ros.graph import qos
    from taskalloc_msgs.msg import TrialPhase
    import rclpy

    cfg = load_config(overrides={
        "graph": {"respawn": True, "respawn_delay_s": 0.2, "max_retries": 8},
        "trial": {"steps": 300, "phase1_steps": 40, "phase2_steps_range": [150, 170]}})
    sequences = list(cfg["evaluation"]["sequences"])
    assert len(sequences) == 4
    group = random_group(7)
    chooser = random.Random(15)
    victims = [f"robot_{chooser.randrange(5)}" for _ in range(3)] + ["simulator"]
    chooser.shuffle(victims)
    plan = [(victim, chooser.uniform(0.0, 0.8)) for victim in victims]
    began, done = threading.Event(), threading.Event()
    with LiveGraph(cfg, processes=True, private=True) as graph:
        watcher = rclpy.create_node("fault_watcher", context=graph.context)
        watcher.create_subscription(TrialPhase, "/trial/phase",
                                    lambda m: m.phase == 1 and m.step == 0 and began.set(),
                                    qos.PHASE)
        graph.executor.add_node(watcher)
        killer = Killer(graph.processes, plan, began, done)
        killer.start()
        try:
            result = graph.evaluate(group[None], run_seed=5, generation=2,
                                    stream=STREAM_EVOLUTION, sequences=sequences)
        finally:
            done.set()
            killer.join()
            watcher.destroy_node()
        events = list(graph.processes.events)
    err = capfd.readouterr().err
    assert killer.error is None, killer.error
    ref = evaluate_groups(group, cfg, run_seed=5, generation=2, stream=STREAM_EVOLUTION,
                          sequences=sequences)

    # every planned kill happened, and every victim died and was respawned
    assert [k["node"] for k in killer.kills] == victims
    for kill in killer.kills:
        assert {"node": kill["node"], "event": "died", "pid": kill["pid"],
                "exit": "killed by SIGKILL"}.items() <= next(
            e for e in events if e["pid"] == kill["pid"] and e["event"] == "died").items()
        assert re.search(rf"{kill['node']} \(pid {kill['pid']}\) died \(killed by SIGKILL\); "
                         r"respawning in 0.2 s", err)
        assert re.search(rf"{kill['node']} respawned \(pid \d+, was {kill['pid']}\)", err)
    # every fault is named in the log with its retry, and every kill faulted the trial it hit:
    # a retry follows it before the next kill. (Which robot a fault names is what the graph
    # saw first: on a loaded machine a live controller can miss its 0.6 s lease at the same
    # moment, so the victim is not always the one named.)
    retries = [line for line in err.splitlines() if "retrying the sequence" in line]
    assert len(result.faults) >= len(victims) and len(retries) == len(result.faults)
    for fault, line in zip(result.faults, retries):
        assert fault["faulted"] and fault["fault_reason"] in line
    ends = [k["time"] for k in killer.kills[1:]] + [math.inf]
    for kill, end in zip(killer.kills, ends):
        assert any(kill["time"] <= log_time(line) < end for line in retries), (kill, retries)
    reasons = [f["fault_reason"] for f in result.faults]
    named = [v for v in set(victims) if any(v in reason for reason in reasons)]
    assert named, reasons
    # ... and the result is exact
    assert result.evaluation.records(0) == ref.records(0)
    np.testing.assert_array_equal(result.evaluation.M_bar, ref.M_bar)
    np.testing.assert_array_equal(result.evaluation.L_bar, ref.L_bar)
    assert len(result.fitness) == 12 and not any(t["faulted"] for t in result.fitness)

    def seconds_after(kill, lines):
        times = [t for t in map(log_time, lines) if t and t >= kill["time"]]
        return f"{min(times) - kill['time']:.2f} s" if times else "-"

    simulator_faults = [line for line in err.splitlines() if "[simulator]: trial faulted" in line]

    def own_faults(kill):  # the simulator's fault lines naming the killed controller
        return [x for x in simulator_faults if kill["node"] != "simulator" and kill["node"] in x]

    print("\nkills (SIGKILL):")
    for kill in killer.kills:
        print(f"  {kill['node']} pid {kill['pid']}, {kill['delay_s']} s after a trial began; "
              f"simulator's fault log {seconds_after(kill, own_faults(kill))} later, "
              f"manager's retry log {seconds_after(kill, retries)} later")
    print("respawns:")
    for e in events:
        print(f"  {e['node']} {e['event']} pid {e['pid']} {e['exit']}")
    print("faults and retries (manager log):")
    for line in retries:
        print("  " + line.split("]: ", 1)[-1])
    print(f"M_bar graph {result.evaluation.M_bar[0]!r} batch {ref.M_bar[0]!r}; "
          f"L_bar graph {result.evaluation.L_bar[0]!r} batch {ref.L_bar[0]!r}")
    print("trial records (graph == batch):")
    for got, want in zip(result.evaluation.records(0), ref.records(0)):
        print(f"  seq {got.sequence_index} trial {got.trial_index} {got.environment}: "
              f"M_ev {got.m_ev!r} U {got.u!r} P {got.p!r} steps {got.steps_run} "
              f"tasks {''.join(t or '-' for t in got.task)} {'==' if got == want else '!='}")


def test_fault_policy_stop_stops_with_a_report_naming_the_robot(tmp_path):
    from taskalloc_ros.graph.evaluator import LiveGraph
    from taskalloc_ros.graph.session import GraphError

    cfg = load_config(overrides={"graph": {**FAST_FAULTS, "fault_policy": "stop"}})
    with LiveGraph(cfg, processes=True, group=random_group(6), log_dir=tmp_path / "logs") as graph:
        graph.evaluate(None, run_seed=1, stream=STREAM_DEMO, sequences=["A"])  # warm up
        probe = Probe()
        probe.wait(lambda: probe.phases and probe.fitness)   # matched: it sees the warm-up's

        def stop_robot_4():
            probe.wait_for_trial_running()
            graph.processes.kill("robot_4", 2)  # SIGINT: clean exit

        timer = threading.Thread(target=stop_robot_4)
        timer.start()
        try:
            with pytest.raises(GraphError, match=r"robot_4.*stopping \(graph.fault_policy=stop"):
                graph.evaluate(None, run_seed=2, stream=STREAM_DEMO, sequences=["ABA"])
        finally:
            timer.join()
            probe.close()
        assert graph.processes.procs["simulator"].poll() is None  # the simulator lives on


class BadController:
    """Per robot: 0 NaN every 5th step, 1 out of range, 2 a stale step first, 3 inf, 4 fine."""

    def __init__(self, node, robot):
        from taskalloc_msgs.msg import RobotSensors, WheelCommand

        from taskalloc_ros.graph import qos

        self.robot, self.WheelCommand = robot, WheelCommand
        self.pub = node.create_publisher(WheelCommand, f"/robot_{robot}/wheels", qos.WHEELS)
        node.create_subscription(RobotSensors, f"/robot_{robot}/sensors", self.on_sensors,
                                 qos.SENSORS)
        self.seen = set()

    def on_sensors(self, msg):
        first = (msg.header.stamp.sec, msg.header.stamp.nanosec) not in self.seen
        self.seen.add((msg.header.stamp.sec, msg.header.stamp.nanosec))
        left = right = 0.2
        if self.robot == 0 and msg.step % 5 == 0:
            left = math.nan
        elif self.robot == 1:
            left, right = 7.5, -3.0
        elif self.robot == 2 and first and msg.step > 0:
            self.pub.publish(self.WheelCommand(robot_id=2, step=msg.step - 1, left=0.1, right=0.1))
        elif self.robot == 3 and msg.step == 7:
            right = math.inf
        self.pub.publish(self.WheelCommand(header=msg.header, robot_id=self.robot, step=msg.step,
                                           left=left, right=right))


def test_bad_wheel_commands_are_rejected_or_clamped_counted_and_never_crash_the_simulator(
        tmp_path):
    from taskalloc_ros.graph.evaluator import LiveGraph
    import rclpy

    cfg = short_config(graph=FAST_FAULTS)
    with LiveGraph(cfg, processes=True, controllers="external",
                   log_dir=tmp_path / "logs") as graph:
        node = rclpy.create_node("bad_controllers", context=graph.context)
        bad = [BadController(node, r) for r in range(5)]
        graph.executor.add_node(node)
        result = graph.evaluate(None, run_seed=3, stream=STREAM_DEMO, sequences=["A"])
        assert graph.processes.procs["simulator"].poll() is None
        node.destroy_node()
    trial = result.fitness[0]
    steps = trial["steps_run"]
    assert not trial["faulted"] and len(result.faults) == 0
    assert trial["rejected_commands"][0] == len(range(0, steps, 5))
    assert trial["clamped_commands"][1] == steps
    assert trial["rejected_commands"][2] == steps - 1
    assert trial["rejected_commands"][3] == (1 if steps > 7 else 0)
    assert trial["rejected_commands"][4] == 0 and trial["clamped_commands"][4] == 0
    assert trial["stalled_steps"] == [0, 0, 0, 0, 0]
    assert bad  # kept alive until here


def test_set_genotype_refuses_wrong_length_non_finite_and_out_of_range_genes_with_a_reason():
    from taskalloc_ros.graph import runtime
    import rclpy
    from taskalloc_msgs.srv import SetGenotype

    from taskalloc_ros.nodes.controller import ControllerNode

    context = rclpy.Context()
    rclpy.init(context=context)
    try:
        node = ControllerNode(context=context, namespace="robot_1")
        caller = rclpy.create_node("caller", context=context)
        executor = runtime.make_executor("events", context=context)
        executor.add_node(node)
        executor.add_node(caller)
        client = caller.create_client(SetGenotype, "/robot_1/set_genotype")
        assert runtime.spin_until(executor, client.service_is_ready, 10)

        def call(robot_id, genes):
            future = client.call_async(SetGenotype.Request(robot_id=robot_id, genes=genes))
            assert runtime.spin_until(executor, future.done, 10)
            return future.result()

        good = [0.5] * 103
        cases = {"expected 103 genes": (1, [0.5] * 102),
                 "finite": (1, good[:10] + [math.nan] + good[11:]),
                 "lie in \\[0, 1\\]": (1, good[:5] + [1.5] + good[6:]),
                 "robot 1's controller, not robot 2's": (2, good)}
        for reason, (robot_id, genes) in cases.items():
            resp = call(robot_id, genes)
            assert not resp.accepted
            assert __import__("re").search(reason, resp.reason), resp.reason
        assert call(1, good).accepted and call(1, good).reason == ""
        executor.shutdown()
        node.destroy_node()
        caller.destroy_node()
    finally:
        rclpy.try_shutdown(context=context)


def test_simulator_services_refuse_bad_requests_and_run_robots_without_controllers():
    from taskalloc_ros.graph import runtime
    import rclpy
    from rclpy.parameter import Parameter
    from taskalloc_msgs.msg import TrialFitness
    from taskalloc_msgs.srv import PlaceRobots, StartTrial, Trigger

    from taskalloc_ros.graph import qos
    from taskalloc_ros.graph.launcher import write_config
    from taskalloc_ros.nodes.simulator import SimulatorNode

    import tempfile

    context = rclpy.Context()
    rclpy.init(context=context)
    folder = tempfile.TemporaryDirectory()
    try:
        sim = SimulatorNode(context=context, parameter_overrides=[
            Parameter("config", value=[write_config(short_config(), folder.name)])])
        caller = rclpy.create_node("caller", context=context)
        executor = runtime.make_executor("events", context=context)
        executor.add_node(sim)
        executor.add_node(caller)
        got = []
        caller.create_subscription(TrialFitness, "/fitness", got.append, qos.FITNESS)

        def call(srv, name, **fields):
            client = caller.create_client(srv, name)
            assert runtime.spin_until(executor, client.service_is_ready, 10)
            future = client.call_async(srv.Request(**fields))
            assert runtime.spin_until(executor, future.done, 10)
            return future.result()

        trial = dict(run_seed=1, stream=2, generation=0, draw_sequence=0, group_index=0,
                     sequence_index=0, trial_index=0)
        assert "poses" in call(StartTrial, "/simulator/start_trial", request_id="a",
                               environment="A", reposition=False, **trial).reason
        assert "'A' or 'B'" in call(StartTrial, "/simulator/start_trial", request_id="b",
                                    environment="C", reposition=True, **trial).reason
        resp = call(PlaceRobots, "/simulator/place_robots", x=[0.0] * 4, y=[0.0] * 4,
                    heading=[0.0] * 4)
        assert not resp.accepted and "need 5 poses" in resp.reason
        xs = [-10.0, -5.0, 0.0, 5.0, 10.0]
        assert call(PlaceRobots, "/simulator/place_robots", x=xs, y=[0.0] * 5,
                    heading=[0.0] * 5).accepted
        assert call(StartTrial, "/simulator/start_trial", request_id="c", environment="B",
                    reposition=False, **trial).accepted  # from the placed poses
        assert runtime.spin_until(executor, lambda: any(m.request_id == "c" for m in got), 10)
        done = next(m for m in got if m.request_id == "c")
        assert not done.faulted and done.steps_run == 60
        assert list(done.stalled_steps) == [60] * 5  # nobody drove: zero wheels every step
        assert call(Trigger, "/simulator/reset").success
        executor.shutdown()
        sim.destroy_node()
        caller.destroy_node()
    finally:
        rclpy.try_shutdown(context=context)
        folder.cleanup()


def launch_command(*args):
    code = "import sys; from taskalloc_ros.cli import main; sys.exit(main())"
    return [sys.executable, "-c", code, "launch", *map(str, args)]


def child_pid(parent: int, module: str):
    """Return the pid of `parent`'s child process running `module` (None if none)."""
    for entry in os.listdir("/proc"):
        if not entry.isdigit():
            continue
        try:
            with open(f"/proc/{entry}/stat", encoding="ascii", errors="replace") as f:
                ppid = int(f.read().rsplit(")", 1)[1].split()[1])
            with open(f"/proc/{entry}/cmdline", "rb") as f:
                cmdline = f.read().decode(errors="replace")
        except (OSError, IndexError, ValueError):
            continue
        if ppid == parent and module in cmdline:
            return int(entry)
    return None


def generations_logged(folder):
    path = Path(folder) / "generations.csv"
    return max(0, len(path.read_text().splitlines()) - 1) if path.exists() else 0


def kill_manager_after(process, folder, generations, delay_s, timeout_s=240.0):
    """SIGKILL the launch's manager once `generations` rows are logged (+ delay); return its pid."""
    deadline = time.monotonic() + timeout_s
    while generations_logged(folder) < generations:
        assert process.poll() is None, process.communicate()[1]
        assert time.monotonic() < deadline, "the run did not get on"
        time.sleep(0.05)
    time.sleep(delay_s)
    pid = child_pid(process.pid, "taskalloc_ros.nodes.evolution_manager")
    assert pid is not None, "no manager process"
    os.kill(pid, signal.SIGKILL)
    return pid


def test_manager_killed_during_graph_evolution_then_resumed_writes_an_uninterrupted_runs_files(
        tmp_path):
    """`taskalloc launch --mode evolve --evaluator graph`: the manager SIGKILLed (respawn off),
    the launch run again with --resume, its manager SIGKILLed again (respawned, resuming by
    itself): the run folder ends byte-identical to an uninterrupted run's."""
    from taskalloc_ros.evolution.run import run_evolution

    overlay = tmp_path / "tiny.yaml"
    overlay.write_text(
        "evolution:\n  condition: clonal\n  groups_clonal: 4\n  truncation: 2\n"
        "  archive_best_groups: 2\n  generations: 5\n  checkpoint_every: 1\n"
        "  archive_last_generations: 2\n  evaluator: graph\n"
        "evaluation:\n  sequences: [ABA, BAB]\n"
        "trial:\n  steps: 60\n  phase1_steps: 10\n  phase2_steps_range: [20, 25]\n"
        "  visit_steps: 5\n"
        "graph:\n  respawn_delay_s: 0.2\n")
    run, chooser = tmp_path / "run", random.Random(1515)
    args = ["--mode", "evolve", "--evaluator", "graph", "--config", overlay, "--seed", 5,
            "--out", run]

    first = subprocess.Popen(launch_command(*args, "--no-respawn"), stdout=subprocess.PIPE,
                             stderr=subprocess.PIPE, text=True)
    killed = kill_manager_after(first, run, 1, chooser.uniform(0.0, 0.5))
    _, err = first.communicate(timeout=120)
    assert first.returncode == 128 + signal.SIGKILL, err
    assert "evolution_manager killed by SIGKILL; stopping every node" in err
    assert not (run / "summary.json").exists()

    second = subprocess.Popen(launch_command(*args, "--resume"), stdout=subprocess.PIPE,
                              stderr=subprocess.PIPE, text=True)
    again = kill_manager_after(second, run, 3, chooser.uniform(0.0, 0.5))
    out, err = second.communicate(timeout=240)
    assert second.returncode == 0, err
    assert re.search(rf"evolution_manager \(pid {again}\) died \(killed by SIGKILL\); "
                     r"respawning in 0.2 s", err), err
    assert re.search(rf"evolution_manager respawned \(pid \d+, was {again}\)", err), err
    summary = json.loads(out.strip().splitlines()[-1])
    assert summary["generations"] == 5

    cfg = load_config(str(overlay), overrides={"evolution": {"seed": 5}})

    def batch(groups, generation):  # an uninterrupted run: the batch engine, same seeds
        ev = evaluate_groups(groups, cfg, run_seed=5, generation=generation,
                             stream=STREAM_EVOLUTION)
        return ev.M_bar, ev.L_bar

    run_evolution(tmp_path / "reference", cfg, evaluator=batch)
    for name in ("config.yaml", "generations.csv", "archive.csv", "best_groups.npy",
                 "archive_groups.npy", "summary.json"):
        assert (run / name).read_bytes() == (tmp_path / "reference" / name).read_bytes(), name
    print(f"\nmanager pid {killed} killed after generation 1 (launch exit 137), relaunched with "
          f"--resume; manager pid {again} killed after generation 3 and respawned; "
          f"{summary['generations']} generations, run files identical to the uninterrupted run")


def test_a_renewed_service_client_replaces_the_old_one_everywhere_and_is_answered():
    """GraphClient.call retries through a new client (a client half-matched with a killed
    server's successor got no reply for 30 s on a loaded CI machine)."""
    import rclpy
    from taskalloc_msgs.srv import Trigger

    from taskalloc_ros.graph import contract as c
    from taskalloc_ros.graph.session import GraphClient

    with Probe("renew_probe", listen=False) as probe:
        server = rclpy.create_node("renew_server", context=probe.context)
        probe.executor.add_node(server)
        answered = []
        server.create_service(Trigger, f"/{c.robot_topic(2, c.RESET)}",
                              lambda request, response: answered.append(1) or response)
        graph = GraphClient(probe.node, probe.executor, short_config())
        old = graph.reset[2]
        fresh = graph.renew(old)
        assert graph.reset[2] is fresh and fresh is not old and old not in graph.reset
        assert fresh.srv_name == old.srv_name and fresh.srv_type is Trigger
        graph.call(graph.reset[2], Trigger.Request(), "reset robot 2")
        assert answered == [1]
        start = graph.start
        assert graph.renew(start) is graph.start and graph.start is not start
