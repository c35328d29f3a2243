"""The simulator node (placeholder: a real rclpy node; its body is written by the node-graph issue)."""
from taskalloc_ros.nodes._spin import spin_node
from rclpy.node import Node

NODE_NAME = "simulator"


class SimulatorNode(Node):
    def __init__(self):
        super().__init__(NODE_NAME)
        self.get_logger().info(f"{NODE_NAME} started (placeholder node)")


def main(args=None):
    return spin_node(SimulatorNode, args)


if __name__ == "__main__":
    raise SystemExit(main())
