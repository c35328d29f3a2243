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
from taskalloc_msgs.msg import TrialFitness, TrialPhase, WheelCommand, RobotSensors  # noqa: E402
from taskalloc_msgs.srv import PlaceRobots, StartTrial, Trigger  # noqa: E402
from visualization_msgs.msg import MarkerArray  # noqa: E402

from taskalloc_ros.graph import contract as c, convert, qos  # noqa: E402
from taskalloc_ros.graph.markers import status_label, world_markers  # noqa: E402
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
        self.body, self.limit = cfg["robot"]["body_radius_cm"], cfg["world"]["arena_limit_radius_cm"]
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
        resp.reason = self.state.check_spec(spec)
        resp.accepted = not resp.reason
        if resp.accepted:
            self.last_request = req.request_id
            self.state.start(spec, [s.get_publisher_count() > 0 for s in self.wheel_subs])
            self.publish_phase()
            if self.markers_pub.get_subscription_count():
                self.publish_markers()
            self.publish_sensors()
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
        lock, elapsed = self.state.lockstep, time.monotonic() - self.step_started
        if elapsed < min(self.resend_after * (self.resends + 1), self.step_timeout):
            return
        waiting = lock.waiting()
        gone = [r for r in waiting if self.wheel_subs[r].get_publisher_count() == 0]
        if gone:
            return self.finish(f"robot_{gone[0]}: controller gone (no publisher on "
                               f"/robot_{gone[0]}/wheels) at step {self.state.trial.step}")
        if elapsed >= self.step_timeout:
            lock.time_out()
            fault = self.state.stall_fault()
            return self.finish(fault) if fault else self.advance()
        self.resends += 1
        lock.mark_resent(waiting)
        for r in waiting:
            self.sensor_pubs[r].publish(self.sensor_msgs[r])

    def advance(self):
        state = self.state
        state.advance()
        stamp = convert.stamp_of(c.sim_time_ns(state.clock_steps, self.cycle_s))
        if self.clock_pub.get_subscription_count():
            clock = Clock()
            clock.clock.sec, clock.clock.nanosec = stamp
            self.clock_pub.publish(clock)
        trial = state.trial
        if trial.step % self.markers_every == 0 and self.markers_pub.get_subscription_count():
            self.publish_markers()
        if trial.done:
            return self.finish()
        if trial.phase != self.phase:
            self.publish_phase()
        self.publish_sensors()

    def publish_sensors(self):
        trial, ns = self.state.trial, c.sim_time_ns(self.state.clock_steps, self.cycle_s)
        raw, frozen = trial.read_sensors(), trial.frozen
        for r, pub in enumerate(self.sensor_pubs):
            pub.publish(convert.fill_sensors(self.sensor_msgs[r], raw[r], trial.step, ns, frozen[r]))
        self.step_started, self.resends = time.monotonic(), 0

    def finish(self, fault_reason=""):
        if self.markers_pub.get_subscription_count():
            self.publish_markers()
        done = self.state.finish(fault_reason)
        if fault_reason:
            self.get_logger().warning(f"trial faulted: {fault_reason}")
        s = done.spec
        self.fitness_pub.publish(convert.fitness_message(
            done.record, request_id=s.request_id, run_seed=s.run_seed, stream=s.stream,
            generation=s.generation, group_index=s.group_index, faulted=done.faulted,
            fault_reason=done.fault_reason, stalled_steps=done.stalled_steps,
            rejected_commands=done.rejected_commands, clamped_commands=done.clamped_commands))
        self.publish_phase()

    # --- status ---------------------------------------------------------------------------
    def header_stamp(self):
        from builtin_interfaces.msg import Time

        sec, nanosec = convert.stamp_of(c.sim_time_ns(self.state.clock_steps, self.cycle_s))
        return Time(sec=sec, nanosec=nanosec)

    def publish_markers(self):
        trial, spec = self.state.trial, self.state.spec
        label = status_label(spec.group_index, spec.sequence_index, spec.trial_index,
                             spec.environment, trial.phase, trial.step)
        self.markers_pub.publish(world_markers(trial, self.header_stamp(), self.body, self.limit,
                                               label))

    def publish_phase(self):
        msg, trial, spec = TrialPhase(), self.state.trial, self.state.spec
        msg.header.stamp = self.header_stamp()
        if trial is not None:
            msg.step, msg.phase = trial.step, trial.phase
            msg.sequence_index, msg.trial_index = spec.sequence_index, spec.trial_index
            msg.environment = spec.environment
            msg.green_light, msg.red_light = trial.lights
        self.phase = msg.phase
        self.phase_pub.publish(msg)


def main(args=None):
    return runtime.run_node(SimulatorNode, args)


if __name__ == "__main__":
    raise SystemExit(main())
