"""The simulator node: physics and sensing of the core, in lockstep with the robots' controllers.

Topics: robot_<i>/sensors (out, every step), robot_<i>/wheels (in), fitness, trial/phase,
/clock, world/markers. Services: simulator/start_trial, simulator/reset,
simulator/place_robots. The world and the lockstep rules live in taskalloc_ros.graph.
"""
import time
from functools import partial

from taskalloc_ros.graph import runtime

from rclpy.node import Node  # noqa: E402  (runtime applies the DDS defaults first)
from rosgraph_msgs.msg import Clock  # noqa: E402
from taskalloc_msgs.msg import RobotSensors, TrialFitness, TrialPhase, WheelCommand  # noqa: E402
from taskalloc_msgs.srv import PlaceRobots, StartTrial, Trigger  # noqa: E402
from visualization_msgs.msg import MarkerArray  # noqa: E402

from taskalloc_ros.graph import contract as c, convert, qos  # noqa: E402
from taskalloc_ros.graph.markers import trial_markers  # noqa: E402
from taskalloc_ros.graph.simulation import SimulatorState, TrialSpec  # noqa: E402

NODE_NAME = "simulator"


class SimulatorNode(Node):
    def __init__(self, **kwargs):
        super().__init__(NODE_NAME, **kwargs)
        cfg = runtime.declare_config(self)
        g = cfg["graph"]
        robots = runtime.declare(self, "robots", int(cfg["trial"]["robots"]), "Robots R.",
                                 low=1, high=11)
        self.step_timeout = runtime.declare(self, "step_timeout_s", float(g["step_timeout_s"]),
                                            "Wait for wheel commands before a robot stalls.",
                                            low=0.001)
        self.resend_after = runtime.declare(self, "resend_after_s", float(g["resend_after_s"]),
                                            "Re-publish unanswered sensors after this.", low=0.001)
        self.markers_every = runtime.declare(self, "markers_every", int(g["markers_every"]),
                                             "Publish world/markers every this many steps.", low=1)
        self.executor_kind = runtime.declare(self, "executor", g["executor"],
                                             "rclpy executor: events or single_threaded.")
        self.state = SimulatorState(cfg, robots)
        self.cycle_s = float(cfg["trial"]["cycle_s"])
        self.body = cfg["robot"]["body_radius_cm"]
        self.limit = cfg["world"]["arena_limit_radius_cm"]
        self.sensor_pubs, self.sensor_msgs, self.wheel_subs = [], [], []
        for r in range(robots):
            self.sensor_pubs.append(self.create_publisher(
                RobotSensors, c.robot_topic(r, c.SENSORS), qos.SENSORS))
            self.sensor_msgs.append(convert.sensors_message(r, c.robot_namespace(r)))
            self.wheel_subs.append(self.create_subscription(
                WheelCommand, c.robot_topic(r, c.WHEELS),
                runtime.guarded(self, partial(self.on_wheels, r)), qos.WHEELS))
        self.fitness_pub = self.create_publisher(TrialFitness, c.FITNESS, qos.FITNESS)
        self.phase_pub = self.create_publisher(TrialPhase, c.PHASE, qos.PHASE)
        self.clock_pub = self.create_publisher(Clock, c.CLOCK, qos.CLOCK)
        self.markers_pub = self.create_publisher(MarkerArray, c.MARKERS, qos.MARKERS)
        self.create_service(StartTrial, c.START_TRIAL, self.on_start_trial)
        self.create_service(Trigger, c.RESET_SIMULATOR, self.on_reset)
        self.create_service(PlaceRobots, c.PLACE_ROBOTS, self.on_place_robots)
        self.create_timer(min(0.05, self.resend_after / 2, self.step_timeout / 4),
                          runtime.guarded(self, self.on_watch))
        self.last_request, self.step_started, self.resends, self.phase = "", 0.0, 0, None
        self.publish_phase()

    # --- services -------------------------------------------------------------------------
    def on_start_trial(self, req, resp):
        if req.request_id and req.request_id == self.last_request:
            resp.accepted = True  # a repeated call (its answer was lost): nothing new to start
            return resp
        spec = TrialSpec(req.request_id, req.run_seed, req.stream, req.generation,
                         req.draw_sequence, req.group_index, req.sequence_index, req.trial_index,
                         req.environment, req.reposition)
        resp.reason = self.state.check_spec(spec) or (
            self.unmatched_controllers() if req.require_all_controllers else "")
        resp.accepted = not resp.reason
        if resp.accepted:
            self.last_request = req.request_id
            self.state.start(spec, [s.get_publisher_count() > 0 for s in self.wheel_subs])
            self.publish_phase()
            if self.markers_pub.get_subscription_count():
                self.publish_markers()
            self.publish_sensors()
            if self.state.lockstep.complete:
                self.advance()
        return resp

    def on_reset(self, _req, resp):
        self.state.reset()
        self.publish_phase()
        resp.success, resp.message = True, "idle; robot poses forgotten"
        return resp

    def on_place_robots(self, req, resp):
        if not len(req.x) == len(req.y) == len(req.heading):
            resp.reason = "x, y and heading must have the same length"
        else:
            resp.reason = self.state.place(list(zip(req.x, req.y, req.heading)))
        resp.accepted = not resp.reason
        return resp

    # --- lockstep -------------------------------------------------------------------------
    def on_wheels(self, robot, msg):
        if self.state.running and self.context.ok():
            self.state.lockstep.offer(robot, msg.step, msg.left, msg.right)
            if self.state.lockstep.complete:
                self.advance()

    def on_watch(self):
        if not self.state.running or not self.context.ok():
            return
        action, *detail = self.state.watch(
            time.monotonic() - self.step_started, self.resends, self.resend_after,
            self.step_timeout, lambda r: self.wheel_subs[r].get_publisher_count() > 0)
        if action == "resend":
            self.resends += 1
            for r in detail[0]:
                self.sensor_pubs[r].publish(self.sensor_msgs[r])
        elif action == "fault":
            self.finish(detail[0])
        elif action == "advance":
            self.advance()

    def advance(self):
        while True:  # (robots without a controller do not hold a step up)
            self.state.advance()
            if self.clock_pub.get_subscription_count():
                self.clock_pub.publish(convert.clock_message(self.now_ns()))
            trial = self.state.trial
            if trial.step % self.markers_every == 0 and self.markers_pub.get_subscription_count():
                self.publish_markers()
            if trial.done:
                return self.finish()
            if trial.phase != self.phase:
                self.publish_phase()
            self.publish_sensors()
            if not self.state.lockstep.complete:
                return

    def publish_sensors(self):
        trial, ns = self.state.trial, self.now_ns()
        raw, frozen = trial.read_sensors(), trial.frozen
        for r, pub in enumerate(self.sensor_pubs):
            pub.publish(convert.fill_sensors(self.sensor_msgs[r], raw[r], trial.step, ns,
                                             frozen[r]))
        self.step_started, self.resends = time.monotonic(), 0

    def finish(self, fault_reason=""):
        if self.markers_pub.get_subscription_count():
            self.publish_markers()
        if fault_reason:
            self.get_logger().warning(f"trial faulted: {fault_reason}")
        self.fitness_pub.publish(convert.finished_message(self.state.finish(fault_reason)))
        self.publish_phase()

    # --- status ---------------------------------------------------------------------------
    def now_ns(self):
        return c.sim_time_ns(self.state.clock_steps, self.cycle_s)

    def publish_markers(self):
        self.markers_pub.publish(trial_markers(self.state.trial, self.state.spec,
                                               convert.time_message(self.now_ns()),
                                               self.body, self.limit))

    def unmatched_controllers(self) -> str:
        """Return which robots' wheel commands this node does not receive yet ('' if none).

        Discovery is per participant: a manager can see a controller before this node has
        matched it. A trial starts only when every robot's wheels are matched here.
        """
        missing = [r for r, sub in enumerate(self.wheel_subs) if sub.get_publisher_count() == 0]
        if not missing:
            return ""
        return (c.WAITING_FOR_CONTROLLERS + ": "
                + ", ".join(f"robot_{r}" for r in missing) + " (no matched wheels publisher)")

    def publish_phase(self):
        msg = convert.phase_message(self.state.trial, self.state.spec, self.now_ns())
        self.phase = msg.phase
        self.phase_pub.publish(msg)


def main(args=None):
    return runtime.run_node(SimulatorNode, args)


if __name__ == "__main__":
    raise SystemExit(main())
