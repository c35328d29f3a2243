"""Genotype files (.npy) for the graph: one group (R, 103) or one genotype (103,) for clones."""
from __future__ import annotations

import numpy as np

from ..core.ctrnn import N_GENES, check_genotype


def load_group(path: str, robots: int | None = None) -> np.ndarray:
    """Return the (R, 103) float64 group saved at `path`, or raise ValueError naming the file."""
    try:
        array = np.load(path, allow_pickle=False)
    except FileNotFoundError:
        raise ValueError(f"{path}: no such file") from None
    except (OSError, ValueError) as error:
        raise ValueError(f"{path}: not a .npy array ({error})") from None
    array = np.asarray(array, dtype=np.float64)
    if array.ndim == 1 and robots is not None:
        array = np.repeat(array[None], robots, axis=0)
    if array.ndim != 2 or array.shape[1] != N_GENES:
        raise ValueError(f"{path}: expected shape (R, {N_GENES}) or ({N_GENES},), "
                         f"got {array.shape}")
    if robots is not None and array.shape[0] != robots:
        raise ValueError(f"{path}: holds {array.shape[0]} genotypes, the graph has "
                         f"{robots} robots")
    for r, genes in enumerate(array):
        check_genotype(genes, name=f"{path} robot {r}")
    return array


def genotype_of(path: str, robot: int) -> np.ndarray:
    """Return robot `robot`'s genotype from a group file (a (103,) file is every robot's)."""
    array = np.load(path, allow_pickle=False) if path else None
    if array is None:
        raise ValueError("no genotype file")
    if np.asarray(array).ndim == 1:
        return check_genotype(array, name=path)
    group = load_group(path)
    if not 0 <= robot < group.shape[0]:
        raise ValueError(f"{path}: has no genotype for robot {robot} ({group.shape[0]} rows)")
    return group[robot]
