"""Faults: dead or restarted controllers, bad wheel commands, refused genotypes."""
import math
import sys
import threading

import numpy as np
import pytest

sys.path.insert(0, __file__.rsplit("/", 1)[0])
from graph_helpers import Probe, random_group, short_config  # noqa: E402

from taskalloc_ros.core.config import load_config  # noqa: E402
from taskalloc_ros.core.evaluate import evaluate_groups  # noqa: E402
from taskalloc_ros.core.randomness import STREAM_DEMO  # noqa: E402
from taskalloc_ros.graph.lockstep import Answer, Lockstep  # noqa: E402

FAST_FAULTS = {"step_timeout_s": 0.5, "max_stalled_steps": 3, "resend_after_s": 0.1,
               "discovery_timeout_s": 20.0}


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


def test_killed_controller_faults_the_trial_and_a_restarted_one_lets_evaluation_go_on(tmp_path):
    from taskalloc_ros.graph.evaluator import LiveGraph

    cfg = load_config(overrides={"graph": FAST_FAULTS, "trial": {
        "steps": 300, "phase1_steps": 40, "phase2_steps_range": [150, 170]}})
    group = random_group(5)
    with LiveGraph(cfg, processes=True, group=group, log_dir=tmp_path / "logs") as graph:
        graph.evaluate(None, run_seed=1, stream=STREAM_DEMO, sequences=["A"])  # warm up
        probe = Probe()
        probe.wait(lambda: probe.phases and probe.fitness)   # matched: it sees the warm-up's

        def crash_and_restart():
            probe.wait_for_trial_running()
            graph.processes.kill("robot_2")      # SIGKILL: no goodbye on the DDS graph
            probe.wait(lambda: any(f.faulted for f in probe.fitness))
            graph.processes.restart("robot_2")   # same parameters: same genotype file

        timer = threading.Thread(target=crash_and_restart)
        timer.start()
        try:
            result = graph.evaluate(None, run_seed=9, stream=STREAM_DEMO, sequences=["ABA"])
        finally:
            timer.join()
            probe.close()
    assert len(result.faults) >= 1
    fault = result.faults[0]
    assert fault["faulted"] and "robot_2" in fault["fault_reason"]
    assert fault["stalled_steps"][2] >= 1 and fault["steps_run"] < 300
    ref = evaluate_groups(group, cfg, run_seed=9, stream=STREAM_DEMO, sequences=["ABA"])
    assert result.evaluation.records(0) == ref.records(0)  # the retried sequence is exact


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
