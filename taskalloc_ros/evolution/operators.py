"""Genetic operators and selection rules of Section 6, as pure functions of arrays and a Generator.

Every function takes the random number generator explicitly and draws from it in a fixed order,
so an algorithm that owns one `numpy.random.Generator` is reproducible from its seed and resumes
identically from a saved bit-generator state.
"""

from __future__ import annotations

import numpy as np
from pymoo.operators.survival.rank_and_crowding.metrics import calc_crowding_distance
from pymoo.util.nds.non_dominated_sorting import NonDominatedSorting

GENE_MIN = 0.0
GENE_MAX = 1.0


# --- variation ------------------------------------------------------------------------------


def random_genotypes(rng: np.random.Generator, shape: tuple[int, ...]) -> np.ndarray:
    """Return genotypes with every gene drawn uniformly in [0, 1) (generation 0)."""
    return rng.random(shape)


def one_point_crossover(
    parent_a: np.ndarray, parent_b: np.ndarray, rng: np.random.Generator
) -> np.ndarray:
    """Return a child made of parent_a's genes before a random cut point and parent_b's after."""
    genes = parent_a.shape[-1]
    cut = int(rng.integers(1, genes)) if genes > 1 else 0
    return np.concatenate([parent_a[:cut], parent_b[cut:]])


def gaussian_mutation(
    genotype: np.ndarray, rng: np.random.Generator, *, probability: float, sigma: float
) -> np.ndarray:
    """Return a copy where each gene, with `probability`, gets an N(0, sigma) offset; clip."""
    mutate = rng.random(genotype.shape) < probability
    offsets = rng.normal(0.0, sigma, genotype.shape)
    return np.clip(genotype + np.where(mutate, offsets, 0.0), GENE_MIN, GENE_MAX)


def genotype_mutation(
    genotype: np.ndarray, rng: np.random.Generator, *, probability: float, sigma: float
) -> np.ndarray:
    """Return a copy that, with `probability`, gets an N(0, sigma) offset on every gene; clip.

    The other reading of Section 6.2's "the resulting new genotype is mutated with probability
    0.04": the genotype, not each gene, is mutated with that probability. One uniform draw,
    then (only when it mutates) one normal draw per gene.
    """
    if rng.random() >= probability:
        return genotype.copy()
    return np.clip(genotype + rng.normal(0.0, sigma, genotype.shape), GENE_MIN, GENE_MAX)


MUTATIONS = {"gene": gaussian_mutation, "genotype": genotype_mutation}


def mutation(unit: str):
    """Return the mutation operator of `unit` (gene: each gene with p; genotype: all or none)."""
    try:
        return MUTATIONS[unit]
    except KeyError:
        raise ValueError(f"unknown mutation unit {unit!r} (known: {sorted(MUTATIONS)})")


def reproduce(
    parent_a: np.ndarray,
    pick_parent_b,
    rng: np.random.Generator,
    *,
    crossover_probability: float,
    mutation_probability: float,
    mutation_sigma: float,
    mutation_unit: str,
) -> np.ndarray:
    """Return one new genotype: crossover with p (else a copy of parent_a), then mutation.

    `pick_parent_b()` is called only when crossover happens, so the second parent is selected
    (and costs random draws) only then. `mutation_unit` names the operator (`mutation`).
    """
    if rng.random() < crossover_probability:
        child = one_point_crossover(parent_a, pick_parent_b(), rng)
    else:
        child = parent_a.copy()
    return mutation(mutation_unit)(
        child, rng, probability=mutation_probability, sigma=mutation_sigma
    )


# --- selection ------------------------------------------------------------------------------


def best_first(fitness: np.ndarray) -> np.ndarray:
    """Return indices from the highest to the lowest fitness; ties keep the lower index first."""
    return np.argsort(-np.asarray(fitness, dtype=float), kind="stable")


def truncate(fitness: np.ndarray, truncation: int) -> np.ndarray:
    """Return the indices of the best `truncation` individuals, best first."""
    return best_first(fitness)[:truncation]


def fitness_proportional_weights(fitness: np.ndarray) -> np.ndarray:
    """Return probabilities proportional to fitness (negative counts as 0; all 0: uniform)."""
    weights = np.maximum(np.asarray(fitness, dtype=float), 0.0)
    total = weights.sum()
    if not np.isfinite(total) or total <= 0.0:
        return np.full(len(weights), 1.0 / len(weights))
    return weights / total


def rank_proportional_weights(fitness: np.ndarray) -> np.ndarray:
    """Return linear-ranking probabilities: the best of n gets weight n, the worst 1."""
    n = len(fitness)
    weights = np.empty(n)
    weights[best_first(fitness)] = np.arange(n, 0, -1, dtype=float)
    return weights / weights.sum()


SELECTION_WEIGHTS = {
    "fitness_proportional": fitness_proportional_weights,
    "rank_proportional": rank_proportional_weights,
}


def selection_weights(fitness: np.ndarray, rule: str) -> np.ndarray:
    """Return the selection probabilities of `rule` (fitness_proportional or rank_proportional)."""
    try:
        return SELECTION_WEIGHTS[rule](fitness)
    except KeyError:
        raise ValueError(f"unknown selection rule {rule!r} (known: {sorted(SELECTION_WEIGHTS)})")


def roulette_wheel(probabilities: np.ndarray, rng: np.random.Generator) -> int:
    """Return one index drawn with the given probabilities (one uniform draw)."""
    cumulative = np.cumsum(probabilities)
    index = int(np.searchsorted(cumulative, rng.random() * cumulative[-1], side="right"))
    return min(index, len(cumulative) - 1)


def binary_tournament(rank: np.ndarray, crowding: np.ndarray, rng: np.random.Generator) -> int:
    """Return the winner of two distinct random candidates: lower rank, then larger crowding.

    A full tie goes to the first candidate drawn (itself random).
    """
    first, second = (int(i) for i in rng.choice(len(rank), size=2, replace=False))
    if rank[first] != rank[second]:
        return first if rank[first] < rank[second] else second
    return second if crowding[second] > crowding[first] else first


# --- NSGA-II parts (objectives are maximised) ------------------------------------------------


def non_dominated_fronts(objectives: np.ndarray) -> list[np.ndarray]:
    """Return the Pareto fronts (index arrays, best front first) of maximised objectives."""
    objectives = np.asarray(objectives, dtype=float)
    if len(objectives) == 0:
        return []
    fronts = NonDominatedSorting().do(-objectives)
    return [np.sort(np.asarray(front, dtype=int)) for front in fronts]


def pareto_ranks(objectives: np.ndarray) -> np.ndarray:
    """Return each point's front number (0 = non-dominated)."""
    rank = np.empty(len(objectives), dtype=int)
    for number, front in enumerate(non_dominated_fronts(objectives)):
        rank[front] = number
    return rank


def crowding_distance(objectives: np.ndarray) -> np.ndarray:
    """Return NSGA-II crowding distances of the points of one front (pymoo's 'cd').

    Boundary points get infinity, as do all points of a front of one or two.
    """
    objectives = np.asarray(objectives, dtype=float)
    if len(objectives) <= 2:
        return np.full(len(objectives), np.inf)
    return calc_crowding_distance(objectives)


def nsga2_survival(
    objectives: np.ndarray, n_survive: int, rng: np.random.Generator
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Return (survivors, their rank, their crowding) by NSGA-II's elitist survival.

    Whole fronts are kept while they fit; the front that does not fit keeps its points of largest
    crowding distance, ties broken at random (as pymoo's RankAndCrowding). Crowding is computed
    over each whole front, as in Deb et al. (2002).
    """
    survivors: list[np.ndarray] = []
    ranks: list[np.ndarray] = []
    crowdings: list[np.ndarray] = []
    kept = 0
    for number, front in enumerate(non_dominated_fronts(objectives)):
        if kept >= n_survive:
            break
        crowding = crowding_distance(objectives[front])
        if kept + len(front) > n_survive:
            order = np.lexsort((rng.random(len(front)), -crowding))[: n_survive - kept]
            front, crowding = front[order], crowding[order]
        survivors.append(front)
        ranks.append(np.full(len(front), number))
        crowdings.append(crowding)
        kept += len(front)
    return np.concatenate(survivors), np.concatenate(ranks), np.concatenate(crowdings)
