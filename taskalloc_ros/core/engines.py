"""Evaluation engines by name: what `core.evaluate.evaluate_groups(..., engine=NAME)` runs.

An engine is a function with evaluate_groups's signature and result,
`(groups, cfg, *, run_seed, generation, stream, sequences) -> GroupEvaluation`. The core's own
reference loop is "core" (registered by core.evaluate). The engines of the layers above --
"batch" (the compiled engine, taskalloc_ros.engine) and "graph" (the live ROS 2 graph,
taskalloc_ros.graph) -- are registered by the package's composition root,
taskalloc_ros/__init__.py, as loaders that import them when first used: the core never imports
a layer above it, and naming an engine costs nothing until it runs. Evolution's evaluators
(`evolution.evaluator`: batch, graph) are these engines.
"""

from __future__ import annotations

from typing import Callable

Loader = Callable[[], Callable]

_LOADERS: dict[str, Loader] = {}


def register(name: str, loader: Loader) -> None:
    """Offer engine `name`: `loader()` imports it and returns its evaluate function."""
    _LOADERS[name] = loader


def names() -> tuple[str, ...]:
    """Return the registered engines' names, sorted."""
    return tuple(sorted(_LOADERS))


def get(name: str) -> Callable:
    """Return engine `name`'s evaluate function.

    ValueError names the known engines for an unknown name; an engine that cannot be
    imported here (e.g. "graph" without rclpy) raises its ImportError.
    """
    try:
        loader = _LOADERS[name]
    except KeyError:
        raise ValueError(f"engine must be one of {names()}, got {name!r}") from None
    return loader()
