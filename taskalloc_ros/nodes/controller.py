"""The controller node: one robot's CTRNN (the core's), answering each sensors message in lockstep.

Run it in the robot's namespace (`-r __ns:=/robot_3`): it subscribes to `sensors`, publishes
`wheels` and offers `set_genotype` and `reset` (call reset at every t-sequence start).
"""
from taskalloc_ros.graph import runtime

from rclpy.node import Node  # noqa: E402  (runtime applies the DDS defaults first)
from taskalloc_msgs.msg import RobotSensors, WheelCommand  # noqa: E402
from taskalloc_msgs.srv import SetGenotype, Trigger  # noqa: E402

from taskalloc_ros.core.ctrnn import CTRNNController, check_genotype  # noqa: E402
from taskalloc_ros.graph import contract as c, convert, qos  # noqa: E402
from taskalloc_ros.graph.groups import genotype_of  # noqa: E402

NODE_NAME = "controller"


class ControllerNode(Node):
    def __init__(self, **kwargs):
        super().__init__(NODE_NAME, **kwargs)
        self.cfg = runtime.declare_config(self)
        from_ns = c.robot_id_of(self.get_namespace())
        self.robot_id = runtime.declare(
            self, "robot_id", -1 if from_ns is None else from_ns,
            "This robot's id (default: from the namespace robot_<i>).", low=-1)
        genes = runtime.declare(self, "genotype", [], "103 genes in [0, 1].", array_of="double")
        path = runtime.declare(self, "genotype_file", "",
                               "A .npy group (R, 103): row robot_id; or one (103,) genotype.")
        self.executor_kind = runtime.declare(self, "executor", self.cfg["graph"]["executor"],
                                             "rclpy executor: events or single_threaded.")
        self.controller_class = CTRNNController
        if self.cfg["graph"]["compiled"]:
            from taskalloc_ros.graph.compiled import CompiledCTRNNController, warm_up

            warm_up()
            self.controller_class = CompiledCTRNNController
        self.controller, self.last_key, self.last_wheels = None, None, (0.0, 0.0)
        self.cmd = WheelCommand(robot_id=max(self.robot_id, 0))
        if genes or path:
            self.load(genes if genes else genotype_of(path, self.robot_id))
        self.wheels = self.create_publisher(WheelCommand, c.WHEELS, qos.WHEELS)
        self.create_subscription(RobotSensors, c.SENSORS, runtime.guarded(self, self.on_sensors),
                                 qos.SENSORS)
        self.create_service(SetGenotype, c.SET_GENOTYPE, self.on_set_genotype)
        self.create_service(Trigger, c.RESET, self.on_reset)

    def load(self, genes):
        self.controller = self.controller_class(check_genotype(genes), self.cfg)
        self.last_key = None

    def on_sensors(self, msg):
        key, cmd = convert.stamp_key(msg), self.cmd
        if key != self.last_key:  # (a re-sent step is answered again, without a network step)
            self.last_key, self.last_wheels = key, (0.0, 0.0)
            if self.controller is not None:
                self.last_wheels = self.controller.act(convert.raw_from_sensors(msg))
        cmd.header, cmd.step = msg.header, msg.step
        cmd.left, cmd.right = self.last_wheels
        self.wheels.publish(cmd)

    def on_set_genotype(self, req, resp):
        if self.robot_id >= 0 and req.robot_id != self.robot_id:
            resp.reason = f"this is robot {self.robot_id}'s controller, not robot {req.robot_id}'s"
        else:
            try:
                self.load(req.genes)
            except ValueError as error:
                resp.reason = str(error)
        resp.accepted = not resp.reason
        return resp

    def on_reset(self, _req, resp):
        if self.controller is not None:
            self.controller.reset()
        self.last_key = None
        resp.success, resp.message = True, "cell potentials set to 0"
        return resp


def main(args=None):
    return runtime.run_node(ControllerNode, args)


if __name__ == "__main__":
    raise SystemExit(main())
