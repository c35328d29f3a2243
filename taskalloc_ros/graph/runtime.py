"""rclpy plumbing shared by the nodes and tools: executors, spinning, parameter descriptors."""
from __future__ import annotations

import signal
import time

from .. import ros_env

ros_env.apply_defaults()

import rclpy  # noqa: E402
from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor  # noqa: E402
from rclpy.exceptions import ParameterUninitializedException  # noqa: E402
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor  # noqa: E402
from rclpy.signals import SignalHandlerOptions  # noqa: E402

from ..core.config import load_config  # noqa: E402
from .stop_signal import cleanup_started, on_signal, set_grace, stopping, watch  # noqa: E402

EXECUTORS = ("events", "single_threaded")


def make_executor(kind: str = "events", context=None):
    """Return an executor: 'events' (rclpy.experimental.EventsExecutor) or 'single_threaded'."""
    if kind == "events":
        try:
            from rclpy.experimental import EventsExecutor
        except ImportError:  # older rclpy: no EventsExecutor
            return SingleThreadedExecutor(context=context)
        return EventsExecutor(context=context)
    if kind == "single_threaded":
        return SingleThreadedExecutor(context=context)
    raise ValueError(f"executor must be one of {EXECUTORS}, got {kind!r}")


def spin_until(executor, predicate, timeout_s: float, step_s: float = 0.05) -> bool:
    """Spin `executor` until predicate() is true or `timeout_s` passes; return predicate().

    Raises ExternalShutdownException when the context shuts down (Ctrl-C) meanwhile.
    """
    deadline = time.monotonic() + timeout_s
    while not predicate():
        if stopping() or not executor.context.ok():
            raise ExternalShutdownException()
        left = deadline - time.monotonic()
        if left <= 0:
            return bool(predicate())
        executor.spin_once(timeout_sec=min(step_s, left))
    return True


def spin_forever(executor, context=None) -> None:
    """Spin until the context shuts down (Ctrl-C).

    A loop of spin_once: EventsExecutor.spin() of rclpy 7.1 busy-loops without serving
    services or noticing Ctrl-C when run this way; spin_once serves everything.
    """
    context = context or rclpy.get_default_context()
    while context.ok() and not stopping():
        executor.spin_once(timeout_sec=0.1)


def run_node(node_factory, args=None) -> int:
    """Init rclpy, build the node, spin it with its executor (node.executor_kind), clean up.

    Ctrl-C, SIGTERM and an external shutdown end quietly (exit code 0): the signals only set
    a flag that the spin loops check, so no callback is cut off half way. A node may define
    `run(executor) -> int` to drive the executor itself (the manager does); its result is
    the exit code.
    """
    # The flag handlers go in before rclpy.init, and a Ctrl-C recorded earlier (stop_signal:
    # one that came during the imports, which an extension module may have swallowed) or
    # during rclpy.init stops the node before it starts.
    previous = {sig: signal.signal(sig, on_signal) for sig in (signal.SIGINT, signal.SIGTERM)}
    node, executor, code = None, None, 0
    try:
        if stopping():
            return 0
        graph = load_config()["graph"]
        watch(graph["stop_grace_s"], graph["stop_backstop_s"],
              from_signal=not hasattr(node_factory, "run"))
        rclpy.init(args=args, signal_handler_options=SignalHandlerOptions.NO)
        if stopping():
            return 0
        try:
            node = node_factory()
        except Exception:
            if rclpy.ok() and not stopping():
                raise
            return 0  # shut down (Ctrl-C, external shutdown) while the node was starting
        executor = make_executor(getattr(node, "executor_kind", "events"))
        executor.add_node(node)
        node.get_logger().info(f"{node.get_name()} started")
        if hasattr(node, "run"):
            try:
                code = int(node.run(executor) or 0)
            except Exception:
                if rclpy.ok() and not stopping():
                    raise
                code = 0  # shut down (Ctrl-C, external shutdown) while the node was working
        else:
            spin_forever(executor)
    except (KeyboardInterrupt, ExternalShutdownException):
        code = 0
    finally:
        cleanup_started()
        for _ in range(3):  # a late KeyboardInterrupt must not skip the clean-up
            try:
                if executor is not None:
                    executor.shutdown()
                if node is not None:
                    node.destroy_node()
                rclpy.try_shutdown()
                break
            except KeyboardInterrupt:
                continue
        for sig, handler in previous.items():
            signal.signal(sig, handler)
    return code


def guarded(node, callback):
    """Wrap a callback so that the shutdown race (Ctrl-C while it runs) ends it quietly."""
    def run(*args):
        try:
            return callback(*args)
        except Exception:
            if node.context.ok():
                raise
    return run


def declare(node, name: str, default, description: str, *, low=None, high=None,
            read_only: bool = True, array_of: str | None = None):
    """Declare a parameter with a descriptor (description, range, read-only); return its value.

    An empty list default needs `array_of` ('string' or 'double') to give the parameter a type.
    """
    from rclpy.parameter import Parameter

    descriptor = ParameterDescriptor(description=description, read_only=read_only)
    if (low is not None or high is not None) and not isinstance(default, bool):
        if isinstance(default, int):
            descriptor.integer_range = [IntegerRange(
                from_value=int(low if low is not None else -2**62),
                to_value=int(high if high is not None else 2**62), step=1)]
        elif isinstance(default, float):
            descriptor.floating_point_range = [FloatingPointRange(
                from_value=float(low if low is not None else -1e300),
                to_value=float(high if high is not None else 1e300), step=0.0)]
    if array_of is not None:
        kind = {"string": Parameter.Type.STRING_ARRAY,
                "double": Parameter.Type.DOUBLE_ARRAY}[array_of]
        descriptor.dynamic_typing = False
        node.declare_parameter(name, list(default) if default else kind, descriptor)
        try:
            return list(node.get_parameter(name).value)
        except ParameterUninitializedException:
            return []
    return node.declare_parameter(name, default, descriptor).value


def declare_config(node):
    """Declare the `config` parameter (overlay files over default.yaml) and return the Config.

    The overlays' graph.stop_grace_s and stop_backstop_s replace the defaults that run_node's
    watch began with.
    """
    paths = declare(node, "config", [], "Config overlays, applied in order over default.yaml.",
                    array_of="string")
    cfg = load_config(*[p for p in paths if p])
    set_grace(cfg["graph"]["stop_grace_s"], cfg["graph"]["stop_backstop_s"])
    return cfg
