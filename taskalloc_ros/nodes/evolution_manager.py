"""The evolution_manager node: owns the schedule, tells the simulator when each trial begins.

mode=evaluate scores the attached controllers as they are (no genotype swaps) and prints
M_bar and L_bar; mode=evolve runs an evolutionary run (evolution.condition) into `out`, with
every group evaluated through the graph (evaluator=graph) or by the batch engine with the best
group replayed through the graph every graph.replay_every generations (evaluator=batch).
"""
import json
import sys

from taskalloc_ros.graph import runtime

from rclpy.node import Node  # noqa: E402  (runtime applies the DDS defaults first)
from taskalloc_msgs.msg import EvolutionProgress  # noqa: E402

from taskalloc_ros.core.config import ConfigError  # noqa: E402
from taskalloc_ros.core.randomness import STREAM_DEMO  # noqa: E402
from taskalloc_ros.graph import contract as c, qos  # noqa: E402
from taskalloc_ros.graph.session import GraphClient, GraphError  # noqa: E402

NODE_NAME = "evolution_manager"


class EvolutionManagerNode(Node):
    def __init__(self, **kwargs):
        super().__init__(NODE_NAME, **kwargs)
        cfg = self.cfg = runtime.declare_config(self)
        self.mode = runtime.declare(self, "mode", "evaluate", "evaluate or evolve.")
        self.evaluator = runtime.declare(self, "evaluator", cfg["evolution"]["evaluator"],
                                         "evolve mode: graph or batch.")
        self.robots = runtime.declare(self, "robots", int(cfg["trial"]["robots"]), "Robots R.",
                                      low=1, high=11)
        self.sequences = runtime.declare(self, "sequences", list(cfg["evaluation"]["sequences"]),
                                         "evaluate mode: t-sequences, e.g. [ABA, BAB].",
                                         array_of="string")
        self.seed = runtime.declare(self, "seed", int(cfg["evolution"]["seed"]),
                                    "Run seed of the trials' random streams.", low=0)
        self.stream = runtime.declare(self, "stream", STREAM_DEMO,
                                      "evaluate: random stream (0 evolution, 1 post, 2 demo).",
                                      low=0)
        self.out = runtime.declare(self, "out", "", "evolve mode: the run folder.")
        self.resume = runtime.declare(self, "resume", False,
                                      "evolve mode: continue the run in `out` (or start it).")
        self.result_file = runtime.declare(self, "result_file", "",
                                           "evaluate mode: write the result here as JSON.")
        self.executor_kind = runtime.declare(self, "executor", cfg["graph"]["executor"],
                                             "rclpy executor: events or single_threaded.")
        self.progress = self.create_publisher(EvolutionProgress, c.PROGRESS, qos.PROGRESS)

    def run(self, executor) -> int:
        """Run the mode to the end (driving `executor`); return the exit code."""
        client = GraphClient(self, executor, self.cfg, self.robots)
        try:
            return self.evolve(client) if self.mode == "evolve" else self.evaluate(client)
        except (GraphError, ConfigError, ValueError) as error:
            print(f"evolution_manager: {error}", file=sys.stderr, flush=True)
            return 1

    def evaluate(self, client) -> int:
        result = client.evaluate(None, run_seed=self.seed, stream=self.stream,
                                 sequences=self.sequences)
        ev = result.evaluation
        print(f"M_bar = {ev.M_bar[0]:.4f}   L_bar = {ev.L_bar[0]:.4f}   "
              f"({len(result.fitness)} trials, {len(result.faults)} faulted and retried)",
              flush=True)
        if self.result_file:
            with open(self.result_file, "w", encoding="utf-8") as f:
                json.dump({"M_bar": float(ev.M_bar[0]), "L_bar": float(ev.L_bar[0]),
                           "trials": result.fitness, "faults": result.faults}, f)
        return 0

    def evolve(self, client) -> int:
        from taskalloc_ros.evolution.run import RunError, run_evolution
        from taskalloc_ros.graph.evolve import batch_evaluator, graph_evaluator

        if not self.out:
            raise ValueError("mode=evolve needs the parameter out (the run folder)")
        cfg = self.cfg.with_overrides({"evolution": {"seed": self.seed}}, source="seed")
        make = graph_evaluator if self.evaluator == "graph" else batch_evaluator
        try:
            summary = run_evolution(self.out, cfg, resume=self.resume,
                                    evaluator=make(client, cfg, self.progress.publish))
        except RunError as error:
            raise ValueError(str(error)) from error
        print(json.dumps(summary, default=str), flush=True)
        return 0


def main(args=None):
    return runtime.run_node(EvolutionManagerNode, args)


if __name__ == "__main__":
    raise SystemExit(main())
