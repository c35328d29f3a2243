"""Which groups each Section 7 test evaluates: plain functions on arrays, no evaluation here."""

from __future__ import annotations

from dataclasses import dataclass
from itertools import combinations
from typing import Sequence

import numpy as np

M_OPTIMUM = 7.0


def postevaluation_sequences(per_type: int) -> list[str]:
    """Return the held-out t-sequences: `per_type` ABA then `per_type` BAB (paper: 40 + 40)."""
    if per_type < 1:
        raise ValueError(f"sequences_per_type must be at least 1, got {per_type}")
    return ["ABA"] * per_type + ["BAB"] * per_type


def unique_groups(groups: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Return (distinct groups in order of first appearance, index of each input's distinct group).

    Two groups are the same when their genotypes are bit-identical, robot order included (the
    order decides start sectors and movement order, so it can change a trial's outcome).
    """
    groups = np.ascontiguousarray(groups, dtype=np.float64)
    first: dict[bytes, int] = {}
    inverse = np.empty(len(groups), dtype=np.int64)
    keep = []
    for i, group in enumerate(groups):
        key = group.tobytes()
        if key not in first:
            first[key] = len(keep)
            keep.append(i)
        inverse[i] = first[key]
    return groups[keep], inverse


def last_generation_rows(generations: np.ndarray, total: int, last: int) -> np.ndarray:
    """Return the indices of archive rows from the last `last` of `total` generations."""
    generations = np.asarray(generations, dtype=np.int64)
    return np.flatnonzero(generations >= total - last)


def best_index(M_bar: np.ndarray, L_bar: np.ndarray | None = None) -> int:
    """Return the index of the highest M_bar (ties: higher L_bar, then the first)."""
    M_bar = np.asarray(M_bar, dtype=np.float64)
    if M_bar.size == 0:
        raise ValueError("no groups to choose from")
    L_bar = np.zeros_like(M_bar) if L_bar is None else np.asarray(L_bar, dtype=np.float64)
    order = np.lexsort((np.arange(M_bar.size), -L_bar, -M_bar))
    return int(order[0])


def above_threshold(M_bar: np.ndarray, threshold: float) -> np.ndarray:
    """Return the indices of groups whose M_bar exceeds threshold x 7 (strictly)."""
    return np.flatnonzero(np.asarray(M_bar, dtype=np.float64) > threshold * M_OPTIMUM)


def clone_group(genotype: np.ndarray, robots: int) -> np.ndarray:
    """Return a homogeneous group: `robots` clones of one genotype."""
    genotype = np.asarray(genotype, dtype=np.float64)
    return np.repeat(genotype[None, :], robots, axis=0)


@dataclass(frozen=True)
class Agents:
    """Distinct agents of some groups and where each one sits."""

    genotypes: np.ndarray       # (A, genes)
    qualifies: np.ndarray       # (A,) bool: sits in a group above the homogeneous threshold
    positions: list             # [A] list of (group, robot) pairs


def homogeneous_agents(groups: np.ndarray, qualifying: Sequence[int],
                       extra: Sequence[int] = ()) -> Agents:
    """Return every distinct agent of the qualifying groups, plus those of the `extra` groups.

    Agents of `extra` groups that sit in no qualifying group are included (they are needed,
    e.g. to find the most plastic agent of a run's best group) but marked as not qualifying.
    """
    qualifying = [int(g) for g in qualifying]
    wanted = qualifying + [int(g) for g in extra if int(g) not in set(qualifying)]
    index: dict[bytes, int] = {}
    genotypes, qualifies, positions = [], [], []
    for g in wanted:
        for r, genotype in enumerate(groups[g]):
            key = np.ascontiguousarray(genotype, dtype=np.float64).tobytes()
            if key not in index:
                index[key] = len(genotypes)
                genotypes.append(np.asarray(genotype, dtype=np.float64))
                qualifies.append(False)
                positions.append([])
            a = index[key]
            qualifies[a] = qualifies[a] or g in qualifying
            positions[a].append((g, r))
    genes = groups.shape[-1]
    return Agents(np.array(genotypes).reshape(-1, genes), np.array(qualifies, dtype=bool),
                  positions)


def most_plastic(homogeneous_M_bar: Sequence[float]) -> int:
    """Return the robot whose clonal group scores the highest M_bar (ties: the lowest index)."""
    values = np.asarray(homogeneous_M_bar, dtype=np.float64)
    if values.size == 0:
        raise ValueError("no agents to choose from")
    return int(np.argmax(values))


@dataclass(frozen=True)
class Replacement:
    """One hybrid group of the replacement test."""

    replaced: tuple[int, ...]   # robots replaced by clones of the target (empty: the original)
    group: np.ndarray           # (R, genes)

    @property
    def count(self) -> int:
        return len(self.replaced)

    @property
    def label(self) -> str:
        return "+".join(str(r) for r in self.replaced) or "none"


def replacement_groups(group: np.ndarray, target: int) -> list[Replacement]:
    """Return the original group and every way of replacing 1..R-1 other robots by the target.

    For R = 5: 1 + 4 + 6 + 4 + 1 groups (the last one is the target's homogeneous group).
    """
    group = np.asarray(group, dtype=np.float64)
    robots = group.shape[0]
    if not 0 <= target < robots:
        raise ValueError(f"target robot {target} is not in a group of {robots}")
    others = [r for r in range(robots) if r != target]
    out = []
    for count in range(len(others) + 1):
        for replaced in combinations(others, count):
            hybrid = group.copy()
            hybrid[list(replaced)] = group[target]
            out.append(Replacement(tuple(replaced), hybrid))
    return out


def scalability_groups(group: np.ndarray, target: int, max_size: int) -> list[np.ndarray]:
    """Return the group with 0, 1, ... clones of the target appended, up to `max_size` robots."""
    group = np.asarray(group, dtype=np.float64)
    robots = group.shape[0]
    if max_size < robots:
        raise ValueError(f"max_group_size {max_size} is smaller than the group ({robots})")
    if not 0 <= target < robots:
        raise ValueError(f"target robot {target} is not in a group of {robots}")
    return [np.concatenate([group, clone_group(group[target], size - robots)])
            for size in range(robots, max_size + 1)]


def trajectory_generations(total: int, every: int) -> np.ndarray:
    """Return generations 0, k, 2k, ... and always the last one."""
    if total < 1:
        return np.zeros(0, dtype=np.int64)
    picked = list(range(0, total, max(1, every)))
    if picked[-1] != total - 1:
        picked.append(total - 1)
    return np.array(picked, dtype=np.int64)


def percent_of_optimum(values) -> np.ndarray:
    """Return M_bar or M_ev values as percentages of the optimum 7."""
    return 100.0 * np.asarray(values, dtype=np.float64) / M_OPTIMUM


def held_out_config(cfg):
    """Return cfg (a Config) as every held-out evaluation uses it: common random numbers on
    (the post-evaluation's tests, shipped groups, reference points, probes)."""
    return cfg.with_overrides({"evaluation": {"common_random_numbers": True}},
                              source="held-out evaluation (common random numbers)")
