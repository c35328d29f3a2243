"""Shared entry-point plumbing for the nodes: init, spin, clean shutdown."""
from taskalloc_ros import ros_env

ros_env.apply_defaults()

import rclpy  # noqa: E402  (after the environment defaults)
from rclpy.executors import ExternalShutdownException  # noqa: E402


def spin_node(node_factory, args=None):
    """Create the node with ``node_factory()``, spin it until shutdown, clean up.

    Ctrl-C (KeyboardInterrupt) and an external shutdown end the spin quietly; returns 0.
    """
    rclpy.init(args=args)
    node = None
    try:
        node = node_factory()
        rclpy.spin(node)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        _cleanup(node)
    return 0


def _cleanup(node):
    # On Ctrl-C rclpy's signal handler shuts the context down (spin may then end with
    # ExternalShutdownException) and Python raises KeyboardInterrupt a moment later, which
    # can land in here: finish the clean-up anyway.
    for _ in range(3):
        try:
            if node is not None:
                node.destroy_node()
            rclpy.try_shutdown()
            return
        except KeyboardInterrupt:
            continue
