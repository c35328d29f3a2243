"""A hand-written controller node (forager/patroller rules) that uses only the topic contract.

It is the example to copy for plugging in your own controller: subscribe to `sensors`,
publish one `wheels` command per message with the same `step`, in the robot's namespace.
"""
from taskalloc_ros.graph import runtime

from rclpy.node import Node  # noqa: E402  (runtime applies the DDS defaults first)
from taskalloc_msgs.msg import RobotSensors, WheelCommand  # noqa: E402

from taskalloc_ros.graph import contract as c, convert, qos  # noqa: E402
from taskalloc_ros.graph.rules import ROLES, RuleBasedController  # noqa: E402

NODE_NAME = "rule_based_controller"


class RuleBasedControllerNode(Node):
    def __init__(self, **kwargs):
        super().__init__(NODE_NAME, **kwargs)
        from_ns = c.robot_id_of(self.get_namespace())
        robot_id = runtime.declare(self, "robot_id", 0 if from_ns is None else from_ns,
                                   "This robot's id (default: from the namespace).", low=0)
        role = runtime.declare(self, "role", "auto", f"One of {ROLES}.")
        in_a = runtime.declare(self, "foragers_in_a", 3, "auto: foragers in Env A.", low=0)
        in_b = runtime.declare(self, "foragers_in_b", 2, "auto: foragers in Env B.", low=0)
        self.executor_kind = runtime.declare(self, "executor", "events",
                                             "rclpy executor: events or single_threaded.")
        self.rules = RuleBasedController(robot_id, role, in_a, in_b)
        self.robot_id = robot_id
        self.wheels = self.create_publisher(WheelCommand, c.WHEELS, qos.WHEELS)
        self.create_subscription(RobotSensors, c.SENSORS, runtime.guarded(self, self.on_sensors),
                                 qos.SENSORS)

    def on_sensors(self, msg):
        left, right = self.rules.act(convert.raw_from_sensors(msg))
        self.wheels.publish(WheelCommand(header=msg.header, robot_id=self.robot_id,
                                         step=msg.step, left=left, right=right))


def main(args=None):
    return runtime.run_node(RuleBasedControllerNode, args)


if __name__ == "__main__":
    raise SystemExit(main())
