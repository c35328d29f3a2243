"""Operators and selection of Section 6: crossover, mutation, selection rules, NSGA-II parts."""

import numpy as np
import pytest
from pymoo.operators.survival.rank_and_crowding.classes import RankAndCrowding
from pymoo.operators.survival.rank_and_crowding.metrics import get_crowding_function
from pymoo.core.population import Population
from pymoo.core.problem import Problem
from pymoo.util.dominator import Dominator
from pymoo.util.nds.fast_non_dominated_sort import fast_non_dominated_sort

from taskalloc_ros.evolution import operators as op


def rng(seed=0):
    return np.random.default_rng(seed)


# --- crossover and mutation -------------------------------------------------------------------


def test_one_point_crossover_takes_a_prefix_of_one_parent_and_the_rest_of_the_other():
    a, b = np.zeros(103), np.ones(103)
    cuts = set()
    generator = rng()
    for _ in range(3000):
        child = op.one_point_crossover(a, b, generator)
        cut = int(np.argmax(child))
        assert np.all(child[:cut] == 0.0) and np.all(child[cut:] == 1.0)
        cuts.add(cut)
    assert cuts == set(range(1, 103)), "every cut point 1..102 happens, none at the ends"


def test_gaussian_mutation_with_zero_probability_changes_nothing():
    genotype = rng(1).random(103)
    assert np.array_equal(op.gaussian_mutation(genotype, rng(), probability=0.0, sigma=0.1),
                          genotype)


def test_gaussian_mutation_hits_each_gene_with_its_probability_and_sigma():
    genotypes = np.full((2000, 103), 0.5)
    mutated = op.gaussian_mutation(genotypes, rng(2), probability=0.04, sigma=0.1)
    changed = mutated != 0.5
    assert changed.mean() == pytest.approx(0.04, abs=0.003)
    offsets = (mutated - 0.5)[changed]
    assert offsets.mean() == pytest.approx(0.0, abs=0.01)
    assert offsets.std() == pytest.approx(0.1, rel=0.05)


def test_gaussian_mutation_clips_genes_to_the_unit_interval():
    genotypes = rng(3).choice([0.0, 0.02, 0.98, 1.0], size=(500, 103))
    mutated = op.gaussian_mutation(genotypes, rng(4), probability=1.0, sigma=5.0)
    assert mutated.min() == 0.0 and mutated.max() == 1.0
    assert np.all((mutated >= 0.0) & (mutated <= 1.0))
    assert np.mean((mutated == 0.0) | (mutated == 1.0)) > 0.8


def test_genotype_mutation_moves_every_gene_of_a_genotype_with_its_probability():
    generator = rng(7)
    parents = np.full((4000, 103), 0.5)
    mutated = np.stack([op.genotype_mutation(p, generator, probability=0.04, sigma=0.1)
                        for p in parents])
    changed = mutated != 0.5
    hit = changed.any(axis=1)
    assert hit.mean() == pytest.approx(0.04, abs=0.01)
    assert changed[hit].all(), "a mutated genotype has every gene moved"
    assert (mutated - 0.5)[hit].std() == pytest.approx(0.1, rel=0.05)
    assert np.array_equal(op.genotype_mutation(parents[0], generator, probability=0.0, sigma=0.1),
                          parents[0])


def test_reproduce_uses_the_named_mutation_unit_and_refuses_an_unknown_one():
    parent = np.full(103, 0.5)
    genes_hit = [int(np.sum(op.reproduce(parent, None, rng(seed), crossover_probability=0.0,
                                         mutation_probability=0.5, mutation_sigma=0.1,
                                         mutation_unit="genotype") != 0.5)) for seed in range(40)]
    assert set(genes_hit) == {0, 103}
    with pytest.raises(ValueError, match="unknown mutation unit 'allele'"):
        op.reproduce(parent, None, rng(), crossover_probability=0.0, mutation_probability=0.5,
                     mutation_sigma=0.1, mutation_unit="allele")


def test_reproduce_copies_the_first_parent_without_crossover_and_picks_no_second_parent():
    parent = rng(5).random(103)

    def second_parent():
        raise AssertionError("second parent selected although crossover did not happen")

    child = op.reproduce(parent, second_parent, rng(), crossover_probability=0.0,
                         mutation_probability=0.0, mutation_sigma=0.1, mutation_unit="gene")
    assert np.array_equal(child, parent) and child is not parent


def test_reproduce_crosses_over_with_its_probability():
    generator, picked = rng(6), []

    def second_parent():
        picked.append(1)
        return np.ones(103)

    for _ in range(4000):
        op.reproduce(np.zeros(103), second_parent, generator, crossover_probability=0.3,
                     mutation_probability=0.0, mutation_sigma=0.1, mutation_unit="gene")
    assert len(picked) / 4000 == pytest.approx(0.3, abs=0.025)


# --- selection ------------------------------------------------------------------------------


def test_truncation_keeps_the_best_first_and_breaks_ties_by_index():
    fitness = np.array([1.0, 5.0, 3.0, 5.0, 0.0])
    assert list(op.best_first(fitness)) == [1, 3, 2, 0, 4]
    assert list(op.truncate(fitness, 3)) == [1, 3, 2]


def test_fitness_proportional_weights_are_fitness_over_its_sum():
    assert np.allclose(op.fitness_proportional_weights(np.array([1.0, 3.0, 0.0])),
                       [0.25, 0.75, 0.0])
    assert np.allclose(op.fitness_proportional_weights(np.zeros(4)), 0.25), "all zero: uniform"
    assert np.allclose(op.fitness_proportional_weights(np.array([-1.0, 1.0])), [0.0, 1.0])


def test_rank_proportional_weights_are_linear_in_rank():
    weights = op.rank_proportional_weights(np.array([0.1, 7.0, 3.0]))
    assert np.allclose(weights, np.array([1.0, 3.0, 2.0]) / 6.0)
    assert np.allclose(op.selection_weights(np.array([0.1, 7.0, 3.0]), "rank_proportional"),
                       weights)
    with pytest.raises(ValueError, match="unknown selection rule"):
        op.selection_weights(np.ones(3), "linear")


def test_roulette_wheel_draws_with_the_given_probabilities():
    probabilities = np.array([0.5, 0.0, 0.3, 0.2])
    generator = rng(7)
    counts = np.bincount([op.roulette_wheel(probabilities, generator) for _ in range(20000)],
                         minlength=4)
    assert counts[1] == 0, "an individual of zero probability is never chosen"
    assert np.allclose(counts / 20000, probabilities, atol=0.012)


def test_binary_tournament_prefers_lower_rank_then_larger_crowding():
    generator = rng(8)
    rank, crowding = np.array([1, 0]), np.array([np.inf, 0.0])
    assert all(op.binary_tournament(rank, crowding, generator) == 1 for _ in range(50))
    rank, crowding = np.array([0, 0]), np.array([0.2, 0.7])
    assert all(op.binary_tournament(rank, crowding, generator) == 1 for _ in range(50))
    rank, crowding = np.array([2, 0, 1, 0]), np.array([1.0, 0.1, 5.0, 0.3])
    wins = np.bincount([op.binary_tournament(rank, crowding, generator) for _ in range(6000)],
                       minlength=4)
    # 3 wins every pair it is in (3 of 6 pairs), 1 wins against 0 and 2, 2 against 0, 0 never
    assert np.allclose(wins / 6000, [0.0, 2 / 6, 1 / 6, 3 / 6], atol=0.02)


# --- NSGA-II: fronts and crowding, by hand and against pymoo ----------------------------------


def brute_force_fronts(objectives):
    """Peel off non-dominated sets (maximisation) by direct comparison."""
    remaining, fronts = list(range(len(objectives))), []
    while remaining:
        front = [i for i in remaining
                 if not any(np.all(objectives[j] >= objectives[i])
                            and np.any(objectives[j] > objectives[i]) for j in remaining)]
        fronts.append(sorted(front))
        remaining = [i for i in remaining if i not in front]
    return fronts


def test_non_dominated_fronts_of_a_hand_made_population():
    objectives = np.array([
        [7.0, 0.0],  # 0: front 0 (best M_bar)
        [0.0, 5.0],  # 1: front 0 (best L_bar)
        [4.0, 3.0],  # 2: front 0
        [3.0, 3.0],  # 3: dominated by 2 -> front 1
        [4.0, 3.0],  # 4: duplicate of 2 -> front 0 (equal points do not dominate each other)
        [1.0, 1.0],  # 5: dominated by 3 -> front 2
        [3.0, 0.0],  # 6: dominated by 3 -> front 2
    ])
    fronts = op.non_dominated_fronts(objectives)
    assert [list(f) for f in fronts] == [[0, 1, 2, 4], [3], [5, 6]]
    assert list(op.pareto_ranks(objectives)) == [0, 0, 0, 1, 0, 2, 2]


@pytest.mark.parametrize("seed", range(8))
def test_non_dominated_fronts_match_pymoo_and_brute_force(seed):
    generator = rng(seed)
    # small integer grid: many ties and duplicates; continuous: none
    objectives = (generator.integers(0, 6, size=(40, 2)).astype(float) if seed % 2
                  else generator.random((40, 2)))
    ours = [list(f) for f in op.non_dominated_fronts(objectives)]
    pymoo_fronts = fast_non_dominated_sort(-objectives, dominator=Dominator())
    assert ours == [sorted(int(i) for i in f) for f in pymoo_fronts]
    assert ours == brute_force_fronts(objectives)


def test_crowding_distance_of_a_hand_made_front():
    front = np.array([[0.0, 4.0], [1.0, 3.0], [2.0, 2.0], [4.0, 0.0]])
    # pymoo's 'cd': mean over objectives of (next - previous) / range; boundaries infinite
    distances = op.crowding_distance(front)
    assert np.isinf(distances[0]) and np.isinf(distances[3])
    assert distances[1] == pytest.approx((2 / 4 + 2 / 4) / 2)
    assert distances[2] == pytest.approx((3 / 4 + 3 / 4) / 2)
    assert np.all(np.isinf(op.crowding_distance(front[:2]))), "fronts of two are all boundary"


@pytest.mark.parametrize("seed", range(6))
def test_crowding_distance_matches_pymoo_on_random_fronts(seed):
    generator = rng(100 + seed)
    x = np.sort(generator.random(15))
    front = np.column_stack([x, 1.0 - x ** 2])  # a non-dominated curve
    expected = get_crowding_function("cd").do(front)
    assert np.array_equal(op.crowding_distance(front), expected)


@pytest.mark.parametrize("seed", range(6))
def test_nsga2_survival_matches_pymoo_rank_and_crowding(seed):
    generator = rng(200 + seed)
    objectives = generator.random((120, 2))
    survivors, rank, crowding = op.nsga2_survival(objectives, 60, generator)
    population = Population.new(F=-objectives)
    kept = RankAndCrowding().do(Problem(n_var=1, n_obj=2), population, n_survive=60,
                                random_state=np.random.default_rng(0))
    # survivors can differ only where crowding ties are broken at random: compare the multisets
    ours = sorted(zip(rank.tolist(), crowding.tolist()))
    theirs = sorted(zip(kept.get("rank").tolist(), kept.get("crowding").tolist()))
    assert len(survivors) == 60 == len(set(survivors.tolist()))
    assert ours == theirs
    assert np.array_equal(rank, op.pareto_ranks(objectives)[survivors])


def test_nsga2_survival_keeps_whole_fronts_and_the_extremes_of_the_split_front():
    objectives = np.array([
        [5.0, 5.0],                           # front 0
        [4.0, 1.0], [3.0, 2.0], [2.0, 3.0], [1.0, 4.0], [2.5, 2.5],  # front 1
        [0.0, 0.0],                           # front 2
    ])
    survivors, rank, crowding = op.nsga2_survival(objectives, 3, rng())
    assert list(survivors[:1]) == [0] and sorted(survivors[1:]) == [1, 4], (
        "front 0 whole, then the two boundary points of front 1")
    assert list(rank) == [0, 1, 1] and np.all(np.isinf(crowding))
