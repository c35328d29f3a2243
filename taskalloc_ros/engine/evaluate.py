"""Engine "batch" of `core.evaluate.evaluate_groups`: the draws and networks into the compiled loop.

Registered by name in `core.engines` (from taskalloc_ros/__init__.py); the core never imports
this module. Same signature and result as `core.evaluate.evaluate_groups_core`.
"""

from __future__ import annotations

from typing import Sequence

import numpy as np

from ..core.config import Config
from ..core.ctrnn import N_DECODED, decode_genotype
from ..core.evaluate import (GroupEvaluation, as_groups, build_draws, check_sequences,
                             empty_outputs, evaluation_from_arrays)
from ..core.model import Model
from ..core.randomness import STREAM_EVOLUTION
from ..core.trial import ENVIRONMENTS
from .batch import run_jobs, set_threads


def decode_networks(groups: np.ndarray, cfg: Config) -> np.ndarray:
    """Return every group's decoded networks (G, N_DECODED, R), each distinct genotype decoded
    once (a clonal group is one genotype R times)."""
    decoded: dict[bytes, np.ndarray] = {}
    networks = np.empty((groups.shape[0], N_DECODED, groups.shape[1]))
    for g, group in enumerate(groups):
        for r, genes in enumerate(group):
            key = genes.tobytes()
            if key not in decoded:
                decoded[key] = decode_genotype(genes, cfg)
            networks[g, :, r] = decoded[key]
    return networks


def evaluate_groups_batch(groups, cfg: Config, *, run_seed: int, generation: int = 0,
                          stream: int = STREAM_EVOLUTION,
                          sequences: Sequence[str] | None = None) -> GroupEvaluation:
    """Evaluate CTRNN groups (G, R, 103) on t-sequences with the batch engine."""
    groups = as_groups(groups, cfg["trial"]["robots"])
    sequences = check_sequences(sequences or cfg["evaluation"]["sequences"])
    model = Model.from_config(cfg)
    n_groups, robots = groups.shape[0], groups.shape[1]
    draws = build_draws(cfg, n_groups, robots, sequences, run_seed, generation, stream)
    networks = decode_networks(groups, cfg)
    envs = np.array([[ENVIRONMENTS[ch] for ch in s] for s in sequences], dtype=np.int64)
    outputs = empty_outputs(n_groups, len(sequences), len(sequences[0]), robots)
    set_threads(int(cfg["engine"]["threads"]))
    run_jobs(networks, envs, draws.draw_of_job, draws.nest_radius, draws.light, draws.phase2,
             draws.start_poses, draws.ir_noise, draws.motor_noise, model.params, model.ir_axes,
             model.ir_table, model.ir_table_meta, model.neuron_table, model.neuron_counts, *outputs,
             slots=int(cfg["engine"]["slots"]))
    return evaluation_from_arrays(sequences, *outputs, draws.phase2[draws.draw_of_job])
