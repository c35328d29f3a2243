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
