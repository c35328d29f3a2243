"""The two readings offered for each silent choice of the evolvability issue, with hand values.

Each test builds the config with the reading it checks named explicitly, so a change of default
does not change what it checks.
"""

import math

import numpy as np
import pytest

from taskalloc_ros.core.config import ConfigError, load_config
from taskalloc_ros.core.fitness import score_trial
from taskalloc_ros.core.model import Model
from taskalloc_ros.core.params import ENV_A, TASK_F, TASK_NONE, TASK_P, world_params
from taskalloc_ros.core.randomness import draw_placement
from taskalloc_ros.core.robot import MOTION_ROWS, MOVE_ROWS, move_group
from taskalloc_ros.core.sensors import ir_distance_factor, read_ir
from taskalloc_ros.evolution.algorithms import make_algorithm

R = 5


def params(**sections):
    return world_params(load_config(overrides=sections))


def score(p, frozen, visited, in_nest2, phase2, s1, s3):
    tasks, e1, e3 = (np.zeros(R, dtype=np.int64) for _ in range(3))
    m, u, _ = score_trial(np.array(frozen), np.array(visited), np.array(in_nest2), phase2,
                          np.array(s1), np.array(s3), 0, ENV_A, p, tasks, e1, e3)
    return m, u, tasks, e1, e3


# --- trial.frozen_robot_scores ----------------------------------------------------------------

# Env A, Phase 2 of 500 steps (T3 = 280): robots 0-2 visited the site, robots 3-4 patrolled.
# Robot 0 froze in Phase 3 after 40 steps in the nest (it had its 120 Phase-1 steps).
FROZEN_TRIAL = dict(frozen=[True, False, False, False, False],
                    visited=[True, True, True, False, False],
                    in_nest2=[0, 0, 0, 500, 500], phase2=500,
                    s1=[120] * R, s3=[40, 280, 280, 280, 280])


def test_nothing_reading_takes_a_frozen_robots_task_and_nest_steps_away():
    p = params(trial={"frozen_robot_scores": "nothing"})
    m, u, tasks, e1, e3 = score(p, **FROZEN_TRIAL)
    # 2 foragers, 2 patrollers: not a majority on F, U = 2 * 2 / 5
    assert tasks.tolist() == [TASK_NONE, TASK_F, TASK_F, TASK_P, TASK_P]
    assert (e1[0], e3[0]) == (0, 0) and u == pytest.approx(0.8)
    assert m == pytest.approx(2 * (4 * 120 / 600) * (4 * 280 / 1400) + 0.8)


def test_until_frozen_reading_keeps_what_the_robot_earned_before_freezing():
    p = params(trial={"frozen_robot_scores": "until_frozen"})
    m, u, tasks, e1, e3 = score(p, **FROZEN_TRIAL)
    # its visit stands: 3 F + 2 P is a correct allocation in Env A
    assert tasks.tolist() == [TASK_F, TASK_F, TASK_F, TASK_P, TASK_P]
    assert (e1[0], e3[0]) == (120, 40) and u == 5.0
    assert m == pytest.approx(2 * 1.0 * ((40 + 4 * 280) / 1400) + 5.0)


# --- trial.forager_phase3 ---------------------------------------------------------------------

# Env A, Phase 2 of 500 steps (T3 = 280): robots 0-2 visited the site and were back in the
# nest for 100, 150 and 0 steps of Phase 3; robot 3 patrolled; robot 4 left the nest and
# came back without a visit, 200 steps of Phase 3 in the nest.
RETURN_TRIAL = dict(frozen=[False] * R, visited=[True, True, True, False, False],
                    in_nest2=[0, 0, 0, 500, 300], phase2=500,
                    s1=[120] * R, s3=[100, 150, 0, 280, 200])


def test_counted_reading_charges_each_robot_its_phase3_steps_outside_the_nest():
    m, u, tasks, _, e3 = score(params(), **RETURN_TRIAL)
    assert tasks.tolist() == [TASK_F, TASK_F, TASK_F, TASK_P, TASK_NONE] and u == pytest.approx(1.2)
    assert e3.tolist() == RETURN_TRIAL["s3"]
    assert m == pytest.approx(2 * 1.0 * (730 / 1400) + 1.2)


def test_excused_diagnostic_counts_only_foragers_as_home_for_all_of_phase3():
    p = params(trial={"forager_phase3": "diagnostic_excused"})
    m, u, tasks, _, e3 = score(p, **RETURN_TRIAL)
    # the three foragers count 280 each; the robot with no task keeps its own 200
    assert e3.tolist() == [280, 280, 280, 280, 200] and u == pytest.approx(1.2)
    assert m == pytest.approx(2 * 1.0 * (1320 / 1400) + 1.2)


# --- robot.collision_rule ---------------------------------------------------------------------


def blocked_turn(rule):
    """Robot 0 drives forward-left into robot 1 standing 7.2 cm ahead; return robot 0's pose."""
    cfg = load_config(overrides={"robot": {"collision_rule": rule, "motor_noise": 0.0}})
    p = world_params(cfg)
    poses = np.array([[0.0, 0.0, 0.0], [7.2, 0.0, 0.0]])
    trig = np.array([[1.0, 0.0], [1.0, 0.0]])
    wheels = np.array([[0.5, 1.0], [0.0, 0.0]])
    hits = move_group(poses, trig, wheels, np.zeros((2, 2)), np.zeros(2, dtype=np.bool_),
                      np.zeros((2, 2), dtype=np.bool_), np.zeros((2, 2), dtype=np.bool_), p,
                      np.zeros((MOTION_ROWS, 2)), np.zeros((MOVE_ROWS, 2)))
    return poses[0], trig[0], hits


def test_undo_move_keeps_a_blocked_robot_exactly_where_and_how_it_was():
    pose, trig, hits = blocked_turn("undo_move")
    assert hits == 1 and pose.tolist() == [0.0, 0.0, 0.0] and trig.tolist() == [1.0, 0.0]


def test_undo_translation_lets_a_blocked_robot_turn_on_the_spot():
    pose, trig, hits = blocked_turn("undo_translation")
    # (v_r - v_l) / wheelbase * dt = (8 - 4) / 5.3 * 0.1 rad
    turn = 0.4 / 5.3
    assert hits == 1 and pose[:2].tolist() == [0.0, 0.0]
    assert pose[2] == pytest.approx(turn) and trig == pytest.approx([math.cos(turn), math.sin(turn)])


# --- trial.start_heading_towards ----------------------------------------------------------------


@pytest.mark.parametrize("towards", ["nest_light", "foraging_light"])
def test_start_heading_points_at_the_named_light_within_36_degrees(towards):
    cfg = load_config(overrides={"trial": {"start_heading_towards": towards}})
    light = (-60.0, 90.0)
    rng = np.random.default_rng(3)
    worst = 0.0
    for _ in range(40):
        poses = draw_placement(rng, cfg, R, 25.0, light)
        for x, y, heading in poses:
            tx, ty = light if towards == "foraging_light" else (0.0, 0.0)
            off = (heading - math.atan2(ty - y, tx - x) + math.pi) % (2 * math.pi) - math.pi
            worst = max(worst, abs(off))
    assert worst <= math.radians(36.0) + 1e-12
    assert worst > math.radians(30.0)   # the whole +/- 36 degree range is used


# --- sensors.ir_falloff -----------------------------------------------------------------------


def test_ir_falloff_quadratic_and_linear_at_half_range():
    for falloff, closeness in (("quadratic", 0.25), ("linear", 0.5)):
        p = params(sensors={"ir_falloff": falloff, "ir_range_cm": 5.0, "ir_aperture_deg": 60.0,
                            "ir_peak": 1.0})
        assert ir_distance_factor(2.5, p) * (1.0 - 0.5) == pytest.approx(closeness)
        assert ir_distance_factor(5.0, p) == 0.0


def test_ir_peak_scales_the_response_and_the_reading_saturates_at_one():
    base = params(sensors={"ir_range_cm": 5.0, "ir_aperture_deg": 60.0, "ir_peak": 1.0})
    strong = params(sensors={"ir_range_cm": 5.0, "ir_aperture_deg": 60.0, "ir_peak": 2.0})
    for gap in (0.0, 1.0, 2.0, 4.0):
        assert ir_distance_factor(gap, strong) == pytest.approx(2.0 * ir_distance_factor(gap, base))
    assert ir_distance_factor(5.0, strong) == 0.0
    # a robot on IR0's axis at a 1.5 cm gap: 3 x 0.7^2 = 1.47, clipped to 1.0; IR1 (33 degrees off) below 1
    cfg = load_config(overrides={"sensors": {"ir_noise": 0.0, "ir_peak": 3.0}})
    m = Model.from_config(cfg)
    angle = math.radians(float(cfg["sensors"]["ir_angles_deg"][0]))
    distance = 7.0 + 1.5
    poses = np.array([[0.0, 0.0, 0.0], [distance * math.cos(angle), distance * math.sin(angle), 0.0]])
    trig = np.array([[1.0, 0.0], [1.0, 0.0]])
    out = np.zeros((2, 18))
    read_ir(poses, trig, m.ir_axes, np.zeros((1, 2, 8)), 0, m.params, m.ir_table, m.ir_table_meta, out)
    assert out[0, 0] == 1.0
    assert 0.0 < out[0, 1] < 1.0


def test_an_unknown_reading_is_a_config_error_naming_the_key():
    with pytest.raises(ConfigError, match="frozen_robot_scores"):
        load_config(overrides={"trial": {"frozen_robot_scores": "sometimes"}})


# --- evolution.multi_parent_scores --------------------------------------------------------------


def multi(parent_scores):
    return make_algorithm(load_config(overrides={"evolution": {
        "condition": "multi", "seed": 5, "multi_parent_scores": parent_scores}}))


def test_keep_asks_only_the_offspring_and_parents_keep_their_lucky_scores():
    algorithm = multi("keep")
    algorithm.ask()
    algorithm.tell(np.full(60, 6.0), np.full(60, 1.0))       # P0 scored high by luck
    assert algorithm.ask().shape == (60, 5, 103)
    told = algorithm.tell(np.full(60, 5.0), np.full(60, 1.0))
    assert np.all(told.M_bar == 6.0) and algorithm.evaluations() == 120


def test_reevaluate_asks_parents_and_offspring_and_uses_the_fresh_scores():
    algorithm = multi("reevaluate")
    p0 = algorithm.ask()
    algorithm.tell(np.full(60, 6.0), np.full(60, 1.0))
    pool = algorithm.ask()
    assert pool.shape == (120, 5, 103) and np.array_equal(pool[:60], p0)
    # re-evaluated, the parents score 3 and the offspring 5: the offspring survive
    told = algorithm.tell(np.r_[np.full(60, 3.0), np.full(60, 5.0)], np.full(120, 1.0))
    assert np.all(told.M_bar == 5.0)
    assert {g.tobytes() for g in told.groups} == {g.tobytes() for g in pool[60:]}
    assert algorithm.evaluations() == 60 + 120


# --- evolution.team_formation ----------------------------------------------------------


def single_generation(formation, crossover=0.0):
    """One generation of evo-aclonal-single where only groups 7 and 3 score (truncation 2), so
    every parent is a member of one of them; member r of group g has genes g/100 + r/1000, so a
    child's first gene tells which group and place it came from."""
    algorithm = make_algorithm(load_config(overrides={"evolution": {
        "condition": "single", "seed": 3, "team_formation": formation, "truncation": 2,
        "crossover_probability": crossover, "mutation_probability": 0.0}}))
    n, robots, genes = algorithm.ask().shape
    origin = np.arange(n)[:, None] / 100 + np.arange(robots)[None, :] / 1000
    algorithm.groups = np.repeat(origin[:, :, None], genes, axis=2)
    M_bar = np.zeros(n)
    M_bar[7], M_bar[3] = 5.0, 4.0
    algorithm.tell(M_bar, np.zeros(n))
    children = algorithm.ask()[1:]      # the elite is group 7 unchanged
    return np.round(children[..., 0] * 100, 6) // 1, np.round(children[..., 0] * 1000) % 10


@pytest.mark.parametrize("formation", ["recomposed", "per_group", "kept_teams"])
def test_every_team_formation_breeds_from_the_best_groups_only(formation):
    group, _ = single_generation(formation)
    assert set(np.unique(group)) == {3.0, 7.0}


def test_kept_teams_keep_each_member_in_its_place_and_recomposed_mixes_them():
    _, place = single_generation("kept_teams")
    assert np.array_equal(place, np.broadcast_to(np.arange(5), place.shape))
    _, recomposed = single_generation("recomposed")
    assert not np.array_equal(recomposed, place)


def test_per_group_draws_each_new_group_from_one_parent_group_and_recomposed_from_several():
    # without crossover a child is a copy of a member of its first parent group
    per_group, _ = single_generation("per_group")
    assert np.all(per_group == per_group[:, :1])
    recomposed, _ = single_generation("recomposed")
    assert np.any(recomposed != recomposed[:, :1])


def test_multi_breeds_with_the_same_team_formations():
    def offspring_places(formation):
        algorithm = make_algorithm(load_config(overrides={"evolution": {
            "condition": "multi", "seed": 3, "team_formation": formation,
            "crossover_probability": 0.0, "mutation_probability": 0.0}}))
        n, robots, genes = algorithm.ask().shape
        origin = np.arange(n)[:, None] / 100 + np.arange(robots)[None, :] / 1000
        algorithm.offspring = np.repeat(origin[:, :, None], genes, axis=2)
        algorithm.tell(np.linspace(0, 7, n), np.linspace(1, 0, n))
        return np.round(algorithm.ask()[..., 0] * 1000) % 10

    places = offspring_places("kept_teams")
    assert np.array_equal(places, np.broadcast_to(np.arange(5), places.shape))
    assert not np.array_equal(offspring_places("recomposed"), places)


# --- evolution.mutation_unit -----------------------------------------------------------------


@pytest.mark.parametrize("condition", ["clonal", "single"])
def test_mutation_unit_genotype_leaves_most_children_exact_copies(condition):
    """Without crossover every bred genotype is a parent's copy, mutated: by the per-gene
    reading nearly every one moves a few genes; by the per-genotype one about 1 in 25 moves
    them all."""
    def moved_genes(unit):
        algorithm = make_algorithm(load_config(overrides={"evolution": {
            "condition": condition, "seed": 4, "mutation_unit": unit,
            "crossover_probability": 0.0}}))
        groups = algorithm.ask()
        parents, n = groups.reshape(-1, 103), len(groups)
        algorithm.tell(np.linspace(0.0, 7.0, n), np.zeros(n))
        children = algorithm.ask()[1:].reshape(-1, 103)
        nearest = np.abs(children[:, None, :] - parents[None, :, :]).sum(axis=2).argmin(axis=1)
        return (children != parents[nearest]).sum(axis=1)

    gene, genotype = moved_genes("gene"), moved_genes("genotype")
    assert np.mean(gene > 0) > 0.9 and np.median(gene[gene > 0]) < 10
    assert np.mean(genotype > 0) < 0.1 and set(np.unique(genotype)) <= {0, 103}


def test_model_from_config_carries_the_readings():
    model = Model.from_config(load_config(overrides={
        "trial": {"frozen_robot_scores": "until_frozen"},
        "robot": {"collision_rule": "undo_translation"},
        "sensors": {"ir_falloff": "linear"}}))
    p = model.params
    assert (p.frozen_keep_earned, p.collision_keeps_turn, p.ir_linear) == (1, 1, 1)
