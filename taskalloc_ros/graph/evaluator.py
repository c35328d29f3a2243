"""evaluate_groups_graph: core.evaluate.evaluate_groups, but through the live ROS 2 graph.

The first call starts a graph (simulator + one CTRNN controller per robot, as separate
processes by default, respawned when they die: graph.respawn) and keeps it for later calls
with the same config; it is stopped at exit (or with `close_graphs()`). Each group's
genotypes are swapped in with set_genotype, the t-sequences run on the simulator, and the
records come back on /fitness: they equal the batch engine's for the same seeds.
"""
from __future__ import annotations

import atexit
import itertools
import os
import tempfile

from ..core.config import Config
from ..core.evaluate import GroupEvaluation, as_groups
from ..core.randomness import STREAM_EVOLUTION
from . import launcher


_COUNTER = itertools.count()


class LiveGraph:
    """A running graph (its nodes in child processes, or in this process) and a client on it."""

    def __init__(self, cfg: Config, *, robots: int | None = None, processes: bool = True,
                 controllers: str = "ctrnn", group=None, log_dir=None, simulator=None,
                 private: bool = False):
        """Start the graph; private=True puts it on a ROS domain of its own (graph.domains)."""
        from . import runtime
        import rclpy

        from .session import GraphClient

        self.cfg, self.robots = cfg, int(robots or cfg["trial"]["robots"])
        self._tmp = tempfile.TemporaryDirectory(prefix="taskalloc-graph-")
        config_file = launcher.write_config(cfg, self._tmp.name)
        self.claim, env = None, None
        if private:
            from .domains import claim_domain

            self.claim = claim_domain()
            env = dict(os.environ, ROS_DOMAIN_ID=str(self.claim.domain))
        self.context = rclpy.Context()
        rclpy.init(context=self.context,
                   domain_id=self.claim.domain if self.claim else None)
        self.executor = runtime.make_executor(cfg["graph"]["executor"], context=self.context)
        self.nodes, self.processes = [], None
        if processes:
            group_file = ""
            if group is not None:
                import numpy as np

                group_file = f"{self._tmp.name}/group.npy"
                np.save(group_file, np.asarray(group, dtype=np.float64))
            self.processes = launcher.ProcessGraph(
                self._tmp.name, log_dir=log_dir, env=env, respawn=bool(cfg["graph"]["respawn"]),
                respawn_delay_s=float(cfg["graph"]["respawn_delay_s"]))
            self.processes.start_all(launcher.graph_specs(
                robots=self.robots, config_file=config_file, controllers=controllers,
                group_file=group_file, simulator=simulator))
        else:
            self.nodes = launcher.compose_nodes(self.context, config_file, robots=self.robots,
                                                controllers=controllers, group=group,
                                                simulator=simulator)
            for node in self.nodes:
                self.executor.add_node(node)
        self.node = rclpy.create_node(f"graph_evaluator_{os.getpid()}_{next(_COUNTER)}",
                                      context=self.context)
        self.executor.add_node(self.node)
        self.client = GraphClient(self.node, self.executor, cfg, self.robots)

    def evaluate(self, groups, **kwargs):
        """Return the GraphResult of groups (G, R, 103), or of the controllers as they are."""
        return self.client.evaluate(groups, **kwargs)

    def close(self) -> None:
        """Stop the nodes and the client."""
        import rclpy

        if self.processes is not None:
            self.processes.stop_all()
            self.processes = None
        self.executor.shutdown()
        for node in self.nodes + [self.node]:
            node.destroy_node()
        self.nodes = []
        rclpy.try_shutdown(context=self.context)
        self._tmp.cleanup()
        if self.claim is not None:
            self.claim.release()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


_GRAPHS: dict[tuple, LiveGraph] = {}


def close_graphs() -> None:
    """Stop every graph evaluate_groups_graph started."""
    while _GRAPHS:
        _GRAPHS.popitem()[1].close()


atexit.register(close_graphs)


def evaluate_groups_graph(groups, cfg: Config, *, run_seed: int, generation: int = 0,
                          stream: int = STREAM_EVOLUTION, sequences=None,
                          processes: bool = True) -> GroupEvaluation:
    """Evaluate CTRNN groups (G, R, 103) on t-sequences through the live graph.

    The graph (on a ROS domain of its own) is started by the first call and kept for later
    calls with the same config and group size.
    """
    groups = as_groups(groups, cfg["trial"]["robots"])
    key = (cfg.fingerprint(), groups.shape[1], bool(processes))
    if key not in _GRAPHS:
        close_graphs()  # one graph at a time: two simulators would share the topics
        _GRAPHS[key] = LiveGraph(cfg, robots=groups.shape[1], processes=processes, private=True)
    return _GRAPHS[key].evaluate(groups, run_seed=run_seed, generation=generation,
                                 stream=stream, sequences=sequences).evaluation
