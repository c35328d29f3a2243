"""The three ask/tell algorithms of Section 6: groups, elitism, selection, survival, state."""

import json

import numpy as np
import pytest

from taskalloc_ros.core.config import ConfigError, load_config
from taskalloc_ros.evolution.algorithms import (EvoAclonalMulti, EvoAclonalSingle, EvoClonal,
                                                make_algorithm)


def config(condition="clonal", **evolution):
    """The condition's config; selection pinned (fitness-proportional unless given), and
    NSGA-II's parents keep their scores (the ask/tell shapes below are those of `keep`;
    test_model_readings covers `reevaluate`)."""
    evolution = {"condition": condition, "seed": 7, "selection": "fitness_proportional",
                 "truncation": 60, "elites": 1, "multi_parent_scores": "keep", **evolution}
    return load_config(overrides={"evolution": evolution})


def objective(groups):
    """A deterministic stand-in for the evaluation: M_bar in [0, 7], L_bar in [0, R]."""
    M = 7.0 * (1.0 - np.abs(groups - 0.8).mean(axis=(1, 2)))
    L = (1.0 - np.abs(groups[:, :, :10] - 0.2).mean(axis=2)).sum(axis=1)
    return M, L


def step(algorithm, scores=objective):
    return algorithm.tell(*scores(algorithm.ask()))


def member_set(genotypes):
    return {row.tobytes() for row in np.asarray(genotypes).reshape(-1, 103)}


FROZEN = {"mutation_probability": 0.0, "crossover_probability": 0.0}


# --- what ask() returns ---------------------------------------------------------------------


def test_clonal_groups_are_five_clones_of_one_genotype():
    groups = make_algorithm(config("clonal")).ask()
    assert groups.shape == (100, 5, 103) and groups.dtype == np.float64
    assert np.all(groups == groups[:, :1, :])
    assert len(member_set(groups[:, 0])) == 100


@pytest.mark.parametrize("condition,n", [("single", 100), ("multi", 60)])
def test_aclonal_groups_are_heterogeneous(condition, n):
    groups = make_algorithm(config(condition)).ask()
    assert groups.shape == (n, 5, 103)
    assert len(member_set(groups)) == n * 5
    assert groups.min() >= 0.0 and groups.max() <= 1.0


@pytest.mark.parametrize("condition", ["clonal", "single", "multi"])
def test_ask_repeats_until_tell_and_genes_stay_in_the_unit_interval(condition):
    algorithm = make_algorithm(config(condition, mutation_sigma=2.0, mutation_probability=0.5))
    for _ in range(3):
        first = algorithm.ask()
        assert np.array_equal(first, algorithm.ask())
        step(algorithm)
        groups = algorithm.ask()
        assert groups.min() >= 0.0 and groups.max() <= 1.0


def test_group_size_is_trial_robots():
    cfg = load_config(overrides={"trial": {"robots": 3}, "evolution": {"condition": "single"}})
    assert make_algorithm(cfg).ask().shape == (100, 3, 103)


# --- evo-clonal -----------------------------------------------------------------------------


def test_clonal_elite_survives_unchanged():
    algorithm = make_algorithm(config("clonal"))
    groups = algorithm.ask()
    M, L = objective(groups)
    told = algorithm.tell(M, L)
    best = int(np.argmax(M))
    assert told.best == best
    assert np.array_equal(algorithm.ask()[0, 0], groups[best, 0])


def test_clonal_fitness_is_M_bar_and_parents_come_from_the_best_60():
    algorithm = make_algorithm(config("clonal", **FROZEN))
    groups = algorithm.ask()
    M = np.arange(100, dtype=float)[::-1].copy()  # group i has rank i
    L = 2.0 * (99.0 - M)           # M + L = 198 - M ranks the groups the other way round
    algorithm.tell(M, L)
    children = algorithm.ask()[:, 0]
    assert np.array_equal(children[0], groups[0, 0])               # the elite: highest M_bar
    assert member_set(children) <= member_set(groups[:60, 0])     # F_bar would pick 40..99


def test_clonal_selection_is_proportional_to_fitness_among_the_best():
    algorithm = make_algorithm(config("clonal", selection="fitness_proportional", **FROZEN))
    groups = algorithm.ask()
    M = np.zeros(100)
    M[[3, 41]] = [3.0, 1.0]  # only two genotypes of the best 60 have fitness
    algorithm.tell(M, np.zeros(100))
    children = algorithm.ask()[1:, 0]
    from_3 = np.all(children == groups[3, 0], axis=1).sum()
    from_41 = np.all(children == groups[41, 0], axis=1).sum()
    assert from_3 + from_41 == 99
    assert from_3 / 99 == pytest.approx(0.75, abs=0.12)


def test_clonal_rank_proportional_selection_weights_the_best_60_by_linear_rank():
    """M_bar nearly flat but strictly decreasing (group i has rank i): fitness-proportional
    selection would be almost uniform over the best 60 (mean rank 29.5); linear ranking (weight
    60 - i) gives mean rank sum i (60 - i) / 1830 = 19.67 (sd of one pick 14.2; 5 x 99 picks:
    sd of the mean 0.64)."""
    positions = []
    for seed in range(5):
        algorithm = make_algorithm(config("clonal", selection="rank_proportional", seed=seed,
                                          **FROZEN))
        groups = algorithm.ask()
        M = 3.0 - np.arange(100) * 1e-4
        algorithm.tell(M, np.zeros(100))
        children = algorithm.ask()[1:, 0]
        assert member_set(children) <= member_set(groups[:60, 0])   # only the best 60
        lookup = {groups[i, 0].tobytes(): i for i in range(100)}
        positions += [lookup[child.tobytes()] for child in children]
    assert np.mean(positions) == pytest.approx(35990 / 1830, abs=2.5)


def test_clonal_offspring_use_crossover_and_mutation():
    algorithm = make_algorithm(config("clonal", crossover_probability=1.0,
                                      mutation_probability=0.0))
    groups = algorithm.ask()
    algorithm.tell(np.ones(100), np.zeros(100))
    children = algorithm.ask()[1:, 0]
    parents = groups[:60, 0]
    for child in children[:10]:
        # every gene comes from a parent at the same locus, and a cut joins two parents
        assert all(np.any(parents[:, locus] == child[locus]) for locus in range(103))
    assert not member_set(children) <= member_set(parents)


# --- evo-aclonal-single ---------------------------------------------------------------------


def test_single_fitness_is_M_bar_plus_L_bar_and_the_elite_group_survives():
    algorithm = make_algorithm(config("single"))
    groups = algorithm.ask()
    M = np.full(100, 3.0)
    L = np.zeros(100)
    M[17], L[42] = 4.0, 2.0  # F_bar: group 42 best (5.0), group 17 second (4.0)
    told = algorithm.tell(M, L)
    assert told.best == 42 and list(told.archive[:2]) == [42, 17]
    assert np.allclose(told.F_bar, M + L)
    assert np.array_equal(algorithm.ask()[0], groups[42])


def test_single_fitness_M_bar_alone_ignores_the_plasticity_index():
    """evolution.single_fitness M_bar (a diagnostic): the same scores as above, but the group
    with the higher M_bar is the elite and ranks first, whatever its L_bar."""
    algorithm = make_algorithm(config("single", single_fitness="M_bar", elites=2))
    groups = algorithm.ask()
    M = np.full(100, 3.0)
    L = np.zeros(100)
    M[17], L[42] = 4.0, 2.0
    told = algorithm.tell(M, L)
    assert told.best == 17 and told.archive[0] == 17
    assert np.allclose(told.F_bar, M + L), "F_bar is still reported as eq. 7's"
    kept = algorithm.ask()[:2]
    assert np.array_equal(kept[0], groups[17])
    assert not any(np.array_equal(k, groups[42]) for k in kept), "L_bar does not count"


def test_single_genotypes_come_from_members_of_roulette_chosen_groups():
    algorithm = make_algorithm(config("single", selection="fitness_proportional", **FROZEN))
    groups = algorithm.ask()
    M = np.zeros(100)
    M[[5, 6]] = [1.0, 1.0]
    algorithm.tell(M, np.zeros(100))
    children = algorithm.ask()[1:]
    assert member_set(children) <= member_set(groups[[5, 6]])
    assert len(member_set(children)) > 5, "members are drawn at random inside a group"


# --- evo-aclonal-multi ----------------------------------------------------------------------


def test_multi_generation_0_asks_the_parents_then_offspring_from_them():
    algorithm = make_algorithm(config("multi", **FROZEN))
    parents = algorithm.ask()
    told = algorithm.tell(*objective(parents))
    assert told.number == 0 and member_set(told.groups) == member_set(parents)
    offspring = algorithm.ask()
    assert offspring.shape == parents.shape
    assert member_set(offspring) <= member_set(parents)


def test_multi_survival_is_elitist():
    algorithm = make_algorithm(config("multi"))
    parents = algorithm.ask()
    algorithm.tell(np.linspace(1, 2, 60), np.linspace(2, 1, 60))  # all parents non-dominated
    algorithm.ask()
    told = algorithm.tell(np.zeros(60), np.zeros(60))  # offspring dominated by every parent
    assert member_set(told.groups) == member_set(parents)
    assert len(told.front) == 60 and told.archive.shape == (60,)


def test_multi_dominating_offspring_replace_parents():
    algorithm = make_algorithm(config("multi"))
    algorithm.ask()
    algorithm.tell(np.ones(60), np.ones(60))
    offspring = algorithm.ask()
    told = algorithm.tell(np.full(60, 2.0) + np.arange(60) / 100, np.full(60, 2.0))
    assert member_set(told.groups) == member_set(offspring)


def test_multi_best_groups_are_the_two_ends_of_the_front():
    algorithm = make_algorithm(config("multi"))
    algorithm.ask()
    M = np.r_[np.linspace(0, 6, 10), np.zeros(50)]
    L = np.r_[np.linspace(4, 0, 10), np.zeros(50)]
    told = algorithm.tell(M, L)
    assert told.M_bar[told.best] == 6.0 and told.L_bar[told.best_L] == 4.0
    assert len(told.front) == 10 and told.archive[0] == told.best


def test_multi_group_selection_prefers_low_rank():
    """20 of 60 groups form front 0, the other 40 are dominated. A binary tournament (two
    distinct groups) picks a front-0 group unless both are dominated:
    1 - (40/60)(39/59) = 0.559; uniform selection would give 1/3. 3 seeds x 300 picks: sd of
    the fraction 0.017."""
    from_front = 0
    for seed in range(3):
        algorithm = make_algorithm(config("multi", seed=seed, **FROZEN))
        parents = algorithm.ask()
        M, L = np.zeros(60), np.zeros(60)
        M[:20], L[:20] = np.linspace(1.0, 5.0, 20), np.linspace(5.0, 1.0, 20)
        algorithm.tell(M, L)
        offspring = algorithm.ask()
        front = member_set(parents[:20])
        from_front += sum(row.tobytes() in front for row in offspring.reshape(-1, 103))
    assert from_front / 900 == pytest.approx(1 - (40 / 60) * (39 / 59), abs=0.05)


# --- state and reproducibility ----------------------------------------------------------------


@pytest.mark.parametrize("condition", ["clonal", "single", "multi"])
def test_save_and_load_state_continue_identically(condition):
    original = make_algorithm(config(condition))
    for _ in range(3):
        step(original)
    state = original.save_state()
    json.dumps({k: v for k, v in state.items() if not isinstance(v, np.ndarray)})
    restored = make_algorithm(config(condition))
    restored.load_state(state)
    for _ in range(3):
        a, b = step(original), step(restored)
        assert a.number == b.number
        assert np.array_equal(a.groups, b.groups) and np.array_equal(a.M_bar, b.M_bar)
    assert np.array_equal(original.ask(), restored.ask())


def test_state_of_another_condition_is_refused():
    state = make_algorithm(config("clonal")).save_state()
    with pytest.raises(ValueError, match="condition"):
        make_algorithm(config("single")).load_state(state)


@pytest.mark.parametrize("condition", ["clonal", "single", "multi"])
def test_same_seed_same_run_other_seed_other_run(condition):
    a, b = make_algorithm(config(condition)), make_algorithm(config(condition))
    c = make_algorithm(config(condition, seed=8))
    for _ in range(2):
        ta, tb, tc = step(a), step(b), step(c)
    assert np.array_equal(ta.groups, tb.groups) and not np.array_equal(ta.groups, tc.groups)


def test_tell_refuses_scores_of_the_wrong_shape_or_nan():
    algorithm = make_algorithm(config("multi"))
    with pytest.raises(ValueError, match=r"shape \(60,\)"):
        algorithm.tell(np.zeros(59), np.zeros(59))
    with pytest.raises(ValueError, match="NaN"):
        algorithm.tell(np.full(60, np.nan), np.zeros(60))


def test_sizes_that_do_not_fit_are_config_errors():
    with pytest.raises(ConfigError, match="truncation"):
        make_algorithm(config("clonal", groups_clonal=10))
    with pytest.raises(ConfigError, match="elites"):
        make_algorithm(config("single", groups_single=4, truncation=4, elites=4))


def test_make_algorithm_picks_the_condition():
    assert isinstance(make_algorithm(config("clonal")), EvoClonal)
    assert isinstance(make_algorithm(config("single")), EvoAclonalSingle)
    assert isinstance(make_algorithm(config("multi")), EvoAclonalMulti)
