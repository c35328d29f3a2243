"""taskalloc_ros: Tuci and Raberin's task-allocation swarm experiment on ROS 2.

This module is also the package's composition root. A lower layer chooses an implementation
that lives in a higher one by name: `core.evaluate.evaluate_groups(..., engine=NAME)` and
evolution's `evolution.evaluator` look the name up in `core.engines`. The engines of the upper
layers are registered here, as loaders that import them only when first used, so that no layer
imports one above it (pyproject.toml's import-linter contracts; CONTRIBUTING.md) and importing
the package stays cheap. Of the layers, only the top one (cli) imports this module.
"""
from .core import engines as _engines

__version__ = "0.1.0"


def _batch_engine():
    from .engine.evaluate import evaluate_groups_batch

    return evaluate_groups_batch


def _graph_engine():
    from .graph.evaluator import evaluate_groups_graph

    return evaluate_groups_graph


_engines.register("batch", _batch_engine)
_engines.register("graph", _graph_engine)
