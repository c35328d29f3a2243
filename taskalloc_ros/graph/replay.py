"""replay_group: run one group through the live graph, record it (MCAP) and render it (GIF)."""
from __future__ import annotations

import time
from pathlib import Path

import numpy as np

from ..core.config import Config
from ..core.randomness import STREAM_DEMO
from .record import BagWriter, Recorder, default_topics


def replay_group(group, cfg: Config, *, run_seed: int, sequences=("ABA",), out_dir,
                 processes: bool = True, stream: int = STREAM_DEMO, generation: int = 0,
                 name: str = "replay", gif: bool = True, gif_every: int = 3,
                 private: bool = True) -> dict:
    """Run a group (R, 103) through the graph (nodes as separate processes by default).

    Writes OUT_DIR/NAME.mcap (every topic of the contract) and OUT_DIR/NAME.gif (rendered
    from the recording). The graph runs on a ROS domain of its own unless private=False (then
    on the current one, where `taskalloc inspect` sees it).
    Returns their paths, M_bar, L_bar, the per-trial records (with the
    lockstep counters) and the seconds it took.
    """
    from .evaluator import LiveGraph
    from .render import frames_from_mcap, render_gif
    from .runtime import spin_until

    began = time.perf_counter()
    group = np.asarray(group, dtype=np.float64)
    robots = group.shape[0]
    cfg = cfg.with_overrides({"trial": {"robots": robots}}, source="replay_group")
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    mcap_path, gif_path = out_dir / f"{name}.mcap", out_dir / f"{name}.gif"
    bag = BagWriter(mcap_path)
    try:
        with LiveGraph(cfg, robots=robots, processes=processes, private=private,
                       log_dir=out_dir / f"{name}_logs") as graph:
            import rclpy

            recorder_node = rclpy.create_node("recorder", context=graph.context)
            topics = default_topics(robots)
            recorder = Recorder(recorder_node, bag, topics)
            graph.executor.add_node(recorder_node)
            # the recorder's subscriptions must be matched before the first trial
            spin_until(graph.executor, lambda: recorder_node.count_publishers(
                "/world/markers") > 0, float(cfg["graph"]["discovery_timeout_s"]))
            spin_until(graph.executor, lambda: False, 0.5)
            result = graph.evaluate(group[None], run_seed=run_seed, generation=generation,
                                    stream=stream, sequences=list(sequences))
            expected = len(result.fitness) + sum(f.get("published", True) for f in result.faults)
            spin_until(graph.executor, lambda: recorder.fitness >= expected, 5.0)
            spin_until(graph.executor, lambda: False, 0.3)  # the last messages
            recorder_node.destroy_node()
    finally:
        bag.close()
    evaluated = time.perf_counter()
    out = {"mcap": str(mcap_path), "gif": None, "M_bar": float(result.evaluation.M_bar[0]),
           "L_bar": float(result.evaluation.L_bar[0]), "trials": result.fitness,
           "faults": result.faults, "messages": dict(bag.counts)}
    if gif:
        frames = frames_from_mcap(mcap_path)
        render_gif(frames, gif_path, every=gif_every,
                   body_radius_cm=float(cfg["robot"]["body_radius_cm"]))
        out["gif"] = str(gif_path)
        out["frames"] = len(frames)
    out["seconds"] = {"evaluate_and_record": round(evaluated - began, 2),
                      "total": round(time.perf_counter() - began, 2)}
    return out
