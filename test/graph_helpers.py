"""Shared helpers of the node-graph tests (not a test module)."""
import numpy as np

from taskalloc_ros.core.config import load_config

SHORT = {"trial": {"steps": 60, "phase1_steps": 10, "phase2_steps_range": [20, 25],
                   "visit_steps": 5}}


def short_config(**sections):
    """Return a config with short trials (60 steps) and the given section overrides."""
    overrides = {k: dict(v) for k, v in SHORT.items()}
    for key, value in sections.items():
        overrides.setdefault(key, {}).update(value)
    return load_config(overrides=overrides)


def random_group(seed=1, robots=5):
    return np.random.default_rng(seed).uniform(size=(robots, 103))


def plain(record_dicts, keys):
    """Return dicts restricted to `keys`, tuples as lists (JSON shape)."""
    return [{k: (list(d[k]) if isinstance(d[k], (tuple, list)) else d[k]) for k in keys}
            for d in record_dicts]


class Probe:
    """A node on a context of its own that watches the graph: waits are on events (a message,
    a publisher or subscriber appearing), each with a generous overall timeout, never on a
    sleep. Spin it from one thread at a time."""

    def __init__(self, name="test_probe", listen=True):
        """listen: subscribe to /trial/phase and /fitness (off where it would count itself as
        one of the subscribers waited for)."""
        import rclpy
        from taskalloc_msgs.msg import TrialFitness, TrialPhase

        from taskalloc_ros.graph import qos, runtime

        self.context = rclpy.Context()
        rclpy.init(context=self.context)
        self.node = rclpy.create_node(name, context=self.context)
        self.executor = runtime.make_executor("events", context=self.context)
        self.executor.add_node(self.node)
        self.phases, self.fitness = [], []
        if listen:
            self.node.create_subscription(TrialPhase, "/trial/phase", self.phases.append,
                                          qos.PHASE)
            self.node.create_subscription(TrialFitness, "/fitness", self.fitness.append,
                                          qos.FITNESS)

    def wait(self, predicate, timeout=60.0):
        """Spin until predicate() holds; raise AssertionError after `timeout` seconds."""
        from taskalloc_ros.graph import runtime

        assert runtime.spin_until(self.executor, predicate, timeout), "timed out waiting"

    def wait_for_publishers(self, topics, timeout=60.0):
        self.wait(lambda: all(self.node.count_publishers(t) >= 1 for t in topics), timeout)

    def wait_for_subscribers(self, topics, timeout=60.0):
        self.wait(lambda: all(self.node.count_subscribers(t) >= 1 for t in topics), timeout)

    def wait_for_trial_running(self, timeout=60.0):
        """Return once the latest /trial/phase message says a trial is in a phase (1-3)."""
        self.wait(lambda: bool(self.phases) and self.phases[-1].phase != 0, timeout)

    def close(self):
        import rclpy

        self.executor.shutdown()
        self.node.destroy_node()
        rclpy.try_shutdown(context=self.context)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
