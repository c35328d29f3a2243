"""The evolution_manager's evaluators for run_evolution: through the graph, or batch + replays."""
from __future__ import annotations

import numpy as np
from taskalloc_msgs.msg import EvolutionProgress

from ..core.config import Config
from ..core.evaluate import evaluate_groups
from ..core.randomness import STREAM_EVOLUTION
from .stop_signal import stopping
from .session import GraphClient


def _check_stop():
    if stopping():  # Ctrl-C / SIGTERM in the manager's process: end the run between generations
        raise KeyboardInterrupt


def pareto_front_size(M_bar, L_bar) -> int:
    """Return how many groups no other group dominates in (M_bar, L_bar)."""
    pts = np.column_stack([M_bar, L_bar])
    dominated = [(np.all(pts >= p, axis=1) & np.any(pts > p, axis=1)).any() for p in pts]
    return int(len(pts) - sum(dominated))


def progress_message(cfg: Config, generation: int, M_bar, L_bar) -> EvolutionProgress:
    """Return /evolution/progress for one evaluated generation (best = highest M_bar + L_bar)."""
    M_bar, L_bar = np.asarray(M_bar), np.asarray(L_bar)
    best = int(np.argmax(M_bar + L_bar))
    return EvolutionProgress(
        condition=cfg["evolution"]["condition"], run_seed=int(cfg["evolution"]["seed"]),
        generation=int(generation), best_m_bar=float(M_bar[best]), best_l_bar=float(L_bar[best]),
        mean_m_bar=float(M_bar.mean()), mean_l_bar=float(L_bar.mean()),
        pareto_front_size=pareto_front_size(M_bar, L_bar))


def graph_evaluator(client: GraphClient, cfg: Config, publish=None):
    """Return run_evolution's evaluator: every group through the live graph."""
    seed = int(cfg["evolution"]["seed"])

    def evaluate(groups, generation):
        _check_stop()
        result = client.evaluate(groups, run_seed=seed, generation=generation,
                                 stream=STREAM_EVOLUTION).evaluation
        if publish:
            publish(progress_message(cfg, generation, result.M_bar, result.L_bar))
        return result.M_bar, result.L_bar

    return evaluate


def batch_evaluator(client: GraphClient, cfg: Config, publish=None, replays=None):
    """Return run_evolution's evaluator: the batch engine, replaying the best group in the graph.

    Every graph.replay_every generations the generation's best group (highest M_bar + L_bar)
    is run through the live graph on the same seeds; `replays` (a list) receives
    (generation, group index, records equal to the batch engine's).
    """
    seed, every = int(cfg["evolution"]["seed"]), int(cfg["graph"]["replay_every"])

    def evaluate(groups, generation):
        _check_stop()
        result = evaluate_groups(groups, cfg, run_seed=seed, generation=generation,
                                 stream=STREAM_EVOLUTION, engine="batch")
        if publish:
            publish(progress_message(cfg, generation, result.M_bar, result.L_bar))
        if every and generation % every == 0:
            best = int(np.argmax(result.M_bar + result.L_bar))
            replay = client.evaluate(np.asarray(groups)[best:best + 1], run_seed=seed,
                                     generation=generation, stream=STREAM_EVOLUTION,
                                     group_indices=[best])
            same = replay.evaluation.records(0) == result.records(best)
            client.log(f"generation {generation}: replayed group {best} through the graph: "
                       f"M_bar {replay.evaluation.M_bar[0]:.4f} (batch {result.M_bar[best]:.4f}), "
                       f"records {'identical' if same else 'DIFFER'}")
            if replays is not None:
                replays.append((generation, best, same))
        return result.M_bar, result.L_bar

    return evaluate
