"""The reference core: one test per equation and per rule of Sections 4-6, with hand-worked values."""

import json
import math
import subprocess
import sys

import numpy as np
import pytest

from taskalloc_ros.core.config import load_config
from taskalloc_ros.core.ctrnn import (BETA_I, BETA_INTER, BETA_O, GAIN, N_GENES, TAU, CTRNNController,
                                      check_genotype, decode_genotype)
from taskalloc_ros.core.evaluate import evaluate_groups
from taskalloc_ros.core.params import allocation_rule_code
from taskalloc_ros.core.fitness import (F_bar, L_bar, M_bar, allocation_score, collision_penalty,
                                        plasticity_index, score_trial, task_counts, theta)
from taskalloc_ros.core.model import Model
from taskalloc_ros.core.params import CAMERA, ENV_A, ENV_B, FLOOR, TASK_F, TASK_NONE, TASK_P
from taskalloc_ros.core.randomness import TrialDraws, draw_trial, sequence_draws, trial_rng
from taskalloc_ros.core.robot import MOTION_ROWS, MOVE_ROWS, drive, freeze_outside_arena, move_group
from taskalloc_ros.core.sensors import load_evorobot_table, read_sensors
from taskalloc_ros.core.trial import Trial, count_nest_and_site, phase_of_step, run_sequence

CFG = load_config()
MODEL = Model.from_config(CFG)
P = MODEL.params
R = 5


def quiet_draws(poses, steps=900, phase2=500, nest_radius=25.0, light=(105.0, 0.0)):
    """Return noiseless TrialDraws with the given start poses."""
    robots = len(poses)
    return TrialDraws(nest_radius, light[0], light[1], phase2, np.array(poses, dtype=float),
                      np.zeros((steps, robots, 8)), np.zeros((steps, robots, 2)))


P_NOTHING = Model.from_config(load_config(overrides={"trial": {"frozen_robot_scores": "nothing"}})).params


def scored_with(p, frozen, visited, in_nest2, phase2, s1, s3, collisions, env):
    tasks, e1, e3 = (np.zeros(R, dtype=np.int64) for _ in range(3))
    m, u, pen = score_trial(np.array(frozen), np.array(visited), np.array(in_nest2), phase2,
                            np.array(s1), np.array(s3), collisions, env, p, tasks, e1, e3)
    return m, u, pen, tasks


def scored(frozen, visited, in_nest2, phase2, s1, s3, collisions, env):
    return scored_with(P, frozen, visited, in_nest2, phase2, s1, s3, collisions, env)


# --- Equations (5), (6) and the collision penalty ---------------------------------------------

def test_group_that_stays_in_the_nest_all_trial_scores_2_in_env_a_and_4_in_env_b():
    phase2 = 500
    t3 = 900 - 120 - phase2
    args = ([False] * R, [False] * R, [phase2] * R, phase2, [120] * R, [t3] * R, 0)
    assert scored(*args, ENV_A)[0] == pytest.approx(2.0)
    assert scored(*args, ENV_B)[0] == pytest.approx(4.0)


def test_correct_allocation_with_everyone_home_in_phases_1_and_3_and_no_collisions_scores_7():
    phase2 = 480
    t3 = 900 - 120 - phase2
    visited = [True, True, True, False, False]          # Env A: 3 forage, 2 patrol
    in_nest2 = [0, 0, 0, phase2, phase2]
    m, u, pen, tasks = scored([False] * R, visited, in_nest2, phase2, [120] * R, [t3] * R, 0, ENV_A)
    assert (m, u, pen) == (pytest.approx(7.0), 5.0, 1.0)
    assert list(tasks) == [TASK_F] * 3 + [TASK_P] * 2
    m_b = scored([False] * R, [True, True, False, False, False], [0, 0] + [phase2] * 3, phase2,
                 [120] * R, [t3] * R, 0, ENV_B)[0]
    assert m_b == pytest.approx(7.0)


def test_incorrect_allocation_scores_two_eta_over_r():
    # Env A, only two foragers: eta = 2 -> U = 0.8
    assert allocation_score(2, 3, 5, ENV_A, 1) == pytest.approx(0.8)
    # Env A, everyone forages: majority but no minority in the nest -> incorrect, U = 2
    assert allocation_score(5, 0, 5, ENV_A, 1) == pytest.approx(2.0)
    assert allocation_score(5, 0, 5, ENV_A, 0) == 5.0  # majority_only rule
    # Env B, a frozen robot does no task: 3 patrol + 1 forage + 1 none -> incorrect, eta = 3
    assert allocation_score(1, 3, 5, ENV_B, 1) == pytest.approx(1.2)


def test_rest_free_rule_lets_a_robot_do_neither_task():
    rest_free = allocation_rule_code("majority_with_minority_rest_free")
    assert rest_free == 2 and allocation_rule_code("majority_with_minority") == 1
    # 3 forage, 1 patrols, 1 does neither: right in A under rest_free only
    assert allocation_score(3, 1, 5, ENV_A, rest_free) == 5.0
    assert allocation_score(3, 1, 5, ENV_A, 1) == pytest.approx(1.2)
    assert allocation_score(1, 3, 5, ENV_B, rest_free) == 5.0
    # the minority is still required, and the majority too
    assert allocation_score(3, 0, 5, ENV_A, rest_free) == pytest.approx(1.2)
    assert allocation_score(2, 2, 5, ENV_A, rest_free) == pytest.approx(0.8)
    assert allocation_score(0, 2, 5, ENV_B, rest_free) == pytest.approx(0.8)


def test_diagnostic_all_by_floor_rule_wants_every_robot_on_the_environment_s_task():
    rule = allocation_rule_code("diagnostic_all_by_floor")
    assert rule == 3
    assert allocation_score(5, 0, 5, ENV_A, rule) == 5.0
    assert allocation_score(0, 5, 5, ENV_B, rule) == 5.0
    # no minority wanted: 4 of 5 is wrong, and scores 2 eta / R
    assert allocation_score(4, 1, 5, ENV_A, rule) == pytest.approx(1.6)
    assert allocation_score(1, 4, 5, ENV_B, rule) == pytest.approx(1.6)
    assert allocation_score(0, 5, 5, ENV_A, rule) == 0.0


def test_collision_penalty_is_1_with_no_collisions_and_0_4_with_10():
    assert collision_penalty(0, P) == 1.0
    assert collision_penalty(10, P) == pytest.approx(0.4)
    assert collision_penalty(5, P) == pytest.approx(0.7)
    assert collision_penalty(11, P) == pytest.approx(0.4)  # never below the floor


def test_frozen_robot_scores_nothing():
    """With frozen_robot_scores: nothing (test_model_readings.py checks until_frozen)."""
    phase2 = 500
    m, u, pen, tasks = scored_with(P_NOTHING, [True] + [False] * 4, [False] * R, [phase2] * R, phase2,
                              [120] * R, [280] * R, 0, ENV_B)
    assert tasks[0] == TASK_NONE and all(t == TASK_P for t in tasks[1:])
    assert m == pytest.approx((2 * (4 * 120 / 600) * (4 * 280 / 1400) + 2 * 4 / 5))


# --- Equations (4), (7), (8), (9) ---------------------------------------------------------------

def test_plasticity_index_is_1_for_q_3333_and_0_for_a_specialist():
    assert plasticity_index(np.array([3, 3, 3, 3]), 12) == pytest.approx(1.0)
    assert plasticity_index(np.array([6, 0, 6, 0]), 12) == pytest.approx(0.0)   # always F
    assert plasticity_index(np.array([0, 6, 0, 6]), 12) == pytest.approx(0.0)   # always P
    assert theta(np.array([1, 3, 4, 6]), 12) == pytest.approx([1 / 3, 1.0, 2 - 4 / 3, 0.0])


def test_task_counts_and_L_bar_over_a_group():
    envs = np.array([ENV_A, ENV_B, ENV_A, ENV_B])
    tasks = np.array([[TASK_F, TASK_P], [TASK_P, TASK_P], [TASK_P, TASK_F], [TASK_F, TASK_NONE]])
    q = task_counts(tasks, envs)
    assert q.tolist() == [[1, 1, 1, 1], [1, 1, 0, 1]]
    assert L_bar(tasks, envs) == pytest.approx(1.0)     # robot 0 generalist, robot 1 has Q3 = 0


def test_M_bar_is_the_mean_and_F_bar_the_sum():
    assert M_bar(np.array([7.0, 2.0, 4.0, 3.0])) == pytest.approx(4.0)
    assert F_bar(4.0, 1.5) == pytest.approx(5.5)


# --- The foraging-site visit rule and the phases -------------------------------------------------

@pytest.mark.parametrize("steps_at_site, visited", [(100, False), (101, True)])
def test_visit_needs_more_than_100_consecutive_phase_2_steps_at_the_site(steps_at_site, visited):
    poses = np.array([[100.0, 0.0, 0.0]])
    frozen = np.zeros(1, dtype=bool)
    counters = [np.zeros(1, dtype=np.int64) for _ in range(4)]
    seen = np.zeros(1, dtype=bool)
    for _ in range(steps_at_site):
        count_nest_and_site(poses, frozen, 2, 25.0, 105.0, 0.0, P, *counters, seen)
    assert bool(seen[0]) is visited


def test_leaving_the_site_restarts_the_consecutive_count():
    frozen = np.zeros(1, dtype=bool)
    counters = [np.zeros(1, dtype=np.int64) for _ in range(4)]
    seen = np.zeros(1, dtype=bool)
    for k in range(150):
        pose = np.array([[100.0 if k != 75 else 0.0, 0.0, 0.0]])
        count_nest_and_site(pose, frozen, 2, 25.0, 105.0, 0.0, P, *counters, seen)
    assert not seen[0]


def test_phase_lengths_phase1_120_phase2_475_to_525_phase3_the_rest():
    lengths = {draw_trial(trial_rng(1, 0, 0, s, 0), CFG, R).phase2_steps for s in range(200)}
    assert min(lengths) >= 475 and max(lengths) <= 525 and len(lengths) > 20
    assert [phase_of_step(k, 120, 500) for k in (0, 119, 120, 619, 620, 899)] == [1, 1, 2, 2, 3, 3]


def test_lights_follow_the_phases():
    trial = Trial(MODEL, quiet_draws([[0, 0, 0]] * 1, steps=900, phase2=500), "A", np.zeros((1, 3)))
    seen = {}
    while not trial.done:
        seen.setdefault(trial.phase, trial.lights)
        trial.advance([[0.0, 0.0]])
    assert seen == {1: (True, False), 2: (False, True), 3: (True, False)}


# --- Kinematics, collisions, freezing -------------------------------------------------------------

def test_full_forward_speed_moves_0_8_cm_per_step():
    x, y, h, *_ = drive(0.0, 0.0, 0.0, 1.0, 0.0, 1.0, 1.0, 0.0, 0.0, P)
    assert (x, y, h) == (pytest.approx(0.8), pytest.approx(0.0), pytest.approx(0.0))


def test_opposite_wheels_turn_in_place():
    x, y, h, *_ = drive(5.0, 5.0, 0.3, math.cos(0.3), math.sin(0.3), 1.0, -1.0, 0.0, 0.0, P)
    assert (x, y) == (pytest.approx(5.0), pytest.approx(5.0))
    assert h == pytest.approx(0.3 - 2 * 0.8 / P.wheelbase)


def test_a_move_into_another_robot_is_undone_and_counted_once_per_contact():
    poses = np.array([[0.0, 0.0, 0.0], [7.5, 0.0, math.pi]])
    trig = np.array([[1.0, 0.0], [-1.0, 0.0]])
    frozen = np.zeros(2, dtype=bool)
    prev, now = np.zeros((2, 2), bool), np.zeros((2, 2), bool)
    noise = np.zeros((3, 2, 2))
    wheels = np.array([[1.0, 1.0], [0.0, 0.0]])
    motion, moves = np.zeros((MOTION_ROWS, 2)), np.zeros((MOVE_ROWS, 2))
    counts = [move_group(poses, trig, wheels, noise[k], frozen, prev, now, P, motion, moves)
              for k in range(3)]
    assert counts == [1, 0, 0]           # the same contact is not counted again
    assert poses[0, 0] == 0.0            # robot 0 stayed where it was
    wheels[0] = (-1.0, -1.0)
    move_group(poses, trig, wheels, noise[0], frozen, prev, now, P, motion, moves)  # back off
    wheels[0] = (1.0, 1.0)
    assert move_group(poses, trig, wheels, noise[1], frozen, prev, now, P, motion, moves) == 0  # 0.3 cm
    assert move_group(poses, trig, wheels, noise[2], frozen, prev, now, P, motion, moves) == 1


def test_robot_beyond_the_120_cm_arena_limit_freezes():
    centre = np.array([52.5, 0.0])
    poses = np.array([[52.5 + 119.9, 0.0, 0.0], [52.5 - 120.1, 0.0, 0.0]])
    frozen = np.zeros(2, dtype=bool)
    freeze_outside_arena(poses, frozen, centre[0], centre[1], P)
    assert frozen.tolist() == [False, True]


def test_trial_ends_early_when_all_robots_are_frozen():
    draws = quiet_draws([[0.0, 0.0, 0.0]], light=(100.0, 0.0))
    trial = Trial(MODEL, draws, "A", draws.start_poses)
    while not trial.done:
        trial.advance([[1.0, -1.0]] if trial.step < 5 else [[-1.0, -1.0]])  # drive away
    record = trial.record()
    assert record.early_end and record.frozen == (True,) and record.steps_run < 900
    assert record.m_ev == 0.0


def test_trial_ends_early_after_more_than_10_collisions():
    # two robots facing each other, touching: pushing forward and back makes new contacts
    draws = quiet_draws([[0.0, 0.0, 0.0], [7.2, 0.0, math.pi]])
    trial = Trial(MODEL, draws, "B", draws.start_poses)
    while not trial.done:
        forward = trial.step % 4 != 3           # three steps on, one step back
        trial.advance([[1.0, 1.0], [0.0, 0.0]] if forward else [[-1.0, -1.0], [0.0, 0.0]])
    record = trial.record()
    assert record.early_end and record.collisions == 11
    assert record.p == pytest.approx(0.4)


# --- Sensors ----------------------------------------------------------------------------------------

def ir_of(distance_between_centres, bearing_deg=17.0, model=MODEL):
    """IR readings of robot 0 (facing +x) with robot 1 at the given distance and bearing."""
    b = math.radians(bearing_deg)
    poses = np.array([[0.0, 0.0, 0.0], [distance_between_centres * math.cos(b),
                                        distance_between_centres * math.sin(b), 0.0]])
    out = np.zeros((2, 18))
    read_sensors(poses, np.array([[1.0, 0.0], [1.0, 0.0]]), ENV_A, 1, 25.0, 105.0, 0.0,
                 np.zeros((1, 2, 8)), 0, model.params, model.ir_axes, model.ir_table,
                 model.ir_table_meta, out)
    return out[0, :8]


def test_ir_readings_fall_with_distance_and_vanish_beyond_range():
    # the response's shape at ir_peak 1, where contact reads exactly 1 (above 1 it saturates
    # close up: test_model_readings)
    unit = Model.from_config(CFG.with_overrides({"sensors": {"ir_peak": 1.0}}))
    readings = [ir_of(7.0 + gap, model=unit)[0] for gap in (0.0, 1.0, 2.5, 4.0, 4.99, 5.01, 8.0)]
    assert readings[0] == pytest.approx(1.0)
    assert all(a > b for a, b in zip(readings[:5], readings[1:5]))
    assert readings[5] == 0.0 and readings[6] == 0.0


def test_ir_sees_an_obstacle_only_with_the_sensors_facing_it():
    behind = ir_of(8.0, bearing_deg=180.0)
    assert behind[3] > 0 and behind[4] > 0        # IR3 (150 deg) and IR4 (210 deg)
    assert behind[0] == 0 and behind[7] == 0      # the front sensors see nothing


def camera_of(light_bearing_deg, distance=100.0, phase=2):
    b = math.radians(light_bearing_deg)
    poses = np.array([[0.0, 0.0, 0.0]])
    out = np.zeros((1, 18))
    read_sensors(poses, np.array([[1.0, 0.0]]), ENV_B, phase, 25.0, distance * math.cos(b),
                 distance * math.sin(b), np.zeros((1, 1, 8)), 0, P, MODEL.ir_axes, MODEL.ir_table,
                 MODEL.ir_table_meta, out)
    return out[0, CAMERA:CAMERA + 9].reshape(3, 3)   # sector x (blue, green, red)


def test_camera_sees_the_red_light_in_the_sector_of_its_bearing():
    assert camera_of(12.0)[:, 2].tolist() == [1, 0, 0]     # left sector
    assert camera_of(0.0)[:, 2].tolist() == [0, 1, 0]
    assert camera_of(-12.0)[:, 2].tolist() == [0, 0, 1]
    assert camera_of(20.0).sum() == 0                       # outside the 30 degree field
    assert camera_of(0.0, distance=151.0).sum() == 0        # beyond 150 cm
    assert camera_of(0.0)[:, :2].sum() == 0                 # only red is lit in Phase 2


def test_floor_sensor_reads_dark_grey_in_env_a_light_grey_in_env_b_white_outside():
    def floor(env, x):
        out = np.zeros((1, 18))
        read_sensors(np.array([[x, 0.0, 0.0]]), np.array([[1.0, 0.0]]), env, 1, 25.0, 105.0, 0.0,
                     np.zeros((1, 1, 8)), 0, P, MODEL.ir_axes, MODEL.ir_table, MODEL.ir_table_meta, out)
        return out[0, FLOOR]
    assert (floor(ENV_A, 10.0), floor(ENV_B, 10.0), floor(ENV_A, 30.0)) == (1.0, 0.5, 0.0)


def test_robots_are_invisible_to_the_camera_and_lights_to_the_ir():
    poses = np.array([[0.0, 0.0, 0.0], [50.0, 0.0, 0.0]])
    out = np.zeros((2, 18))
    read_sensors(poses, np.array([[1.0, 0.0]] * 2), ENV_A, 2, 25.0, 105.0, 0.0, np.zeros((1, 2, 8)),
                 0, P, MODEL.ir_axes, MODEL.ir_table, MODEL.ir_table_meta, out)
    assert out[0, CAMERA:].tolist() == [0, 0, 0, 0, 0, 1, 0, 0, 0]   # only the red light, centre
    assert out[0, :8].sum() == 0


def test_zero_noise_is_a_valid_setting_and_gives_noiseless_draws():
    cfg = CFG.with_overrides({"sensors": {"ir_noise": 0.0}, "robot": {"motor_noise": 0.0}})
    draws = draw_trial(trial_rng(1, 0, 0, 0, 0), cfg, R)
    assert not draws.ir_noise.any() and not draws.motor_noise.any()


def test_evorobot_sample_table_is_read_and_used(tmp_path):
    table = tmp_path / "epuck.sam"
    n_dist, n_angles = 5, 36
    rows = ["8 36 5 0 10"]
    for d in range(n_dist):
        for a in range(n_angles):
            rows.append(" ".join(str(1000 - 200 * d if s == 0 and a == 0 else 0) for s in range(8)))
    table.write_text("\n".join(rows) + "\n")
    cfg = CFG.with_overrides({"sensors": {"ir_table_file": str(table)}})
    model = Model.from_config(cfg)
    assert model.ir_table.shape == (5, 36, 8)
    poses = np.array([[0.0, 0.0, 0.0], [8.0, 0.0, 0.0]])   # gap 1 cm, straight ahead
    out = np.zeros((2, 18))
    read_sensors(poses, np.array([[1.0, 0.0]] * 2), ENV_A, 1, 25.0, 105.0, 0.0, np.zeros((1, 2, 8)),
                 0, model.params, model.ir_axes, model.ir_table, model.ir_table_meta, out)
    assert out[0, 0] == pytest.approx(800 / 1023) and out[0, 1:8].sum() == 0


def sample_file(n_dist: int, n_angles: int, marked: bool, turn_of=lambda d: d) -> str:
    """An Evorobot sample file whose readings are 100 d + s (distance d, sensor s); `marked`
    opens each block with `TURN k` (k = turn_of(d)) and closes the file with END."""
    rows = [f"8 {n_angles} {n_dist} 5 2"]
    for d in range(n_dist):
        if marked:
            rows.append(f"TURN {turn_of(d)}")
        rows += [" ".join(str(100 * d + s) for s in range(8)) for _ in range(n_angles)]
    return "\n".join(rows + (["END"] if marked else [])) + "\n"


def test_the_turn_and_end_markers_of_shipped_sample_files_are_read(tmp_path):
    """Evorobot's and FARSA's own .sam files open each distance block with `TURN k` and end
    with END; the table read from such a file equals the one read from its bare readings."""
    marked, bare = tmp_path / "marked.sam", tmp_path / "bare.sam"
    marked.write_text(sample_file(3, 4, marked=True))
    bare.write_text(sample_file(3, 4, marked=False))
    table, meta = load_evorobot_table(str(marked))
    assert table.shape == (3, 4, 8)
    assert table[2, 3, 7] == pytest.approx(207 / 1023)
    np.testing.assert_array_equal(table, load_evorobot_table(str(bare))[0])
    np.testing.assert_array_equal(meta, [0.5, 0.2, 3.0, 4.0])


@pytest.mark.parametrize("text, message", [
    (sample_file(3, 4, marked=True, turn_of=lambda d: 2 - d), "'TURN 2' after 0 readings"),
    (sample_file(3, 4, marked=True) + "9\n", "'9' after END"),
    (sample_file(3, 4, marked=False).replace("207", "x7"), "'x7' is not a reading"),
])
def test_a_sample_file_out_of_order_names_what_is_wrong(tmp_path, text, message):
    bad = tmp_path / "bad.sam"
    bad.write_text(text)
    with pytest.raises(ValueError, match=f"bad.sam: {message}"):
        load_evorobot_table(str(bad))


def test_a_malformed_ir_table_is_rejected_with_its_name(tmp_path):
    bad = tmp_path / "bad.sam"
    bad.write_text("eight sensors\n")
    with pytest.raises(ValueError, match="bad.sam"):
        Model.from_config(CFG.with_overrides({"sensors": {"ir_table_file": str(bad)}}))


# --- Placement -------------------------------------------------------------------------------------

@pytest.mark.parametrize("robots", [5, 11])
def test_robots_start_in_distinct_nest_sectors_heading_within_36_degrees_of_the_nest_light(robots):
    for seed in range(20):
        draws = draw_trial(trial_rng(seed, 0, 0, 0, 0), CFG, robots)
        x, y, h = draws.start_poses.T
        assert np.all(np.hypot(x, y) < draws.nest_radius)
        sectors = np.floor(np.mod(np.arctan2(y, x), 2 * np.pi) / (2 * np.pi / max(6, robots)))
        assert len(set(sectors)) == robots
        towards = np.arctan2(-y, -x)
        off = np.degrees(np.abs(np.angle(np.exp(1j * (h - towards)))))
        assert np.all(off <= 36.0 + 1e-9)
        d = np.hypot(x[:, None] - x[None], y[:, None] - y[None]) + np.eye(robots) * 100
        assert d.min() >= 7.0                       # no two bodies overlap


class Scripted:
    """A controller that drives forward at full speed for `forward` steps of every 900-step trial
    (counted from the t-sequence's start), then stops; forward=None: always forward."""

    def __init__(self, forward=None):
        self.forward, self.k = forward, 0

    def reset(self):
        self.k = 0

    def act(self, raw):
        k, self.k = self.k, self.k + 1
        return (1.0, 1.0) if self.forward is None or k % 900 < self.forward else (0.0, 0.0)


def test_robots_carry_on_from_where_the_previous_trial_left_them_when_nothing_froze():
    """One robot, nest radius 25, start pose (5.1, 0, 0) drawn for every trial, 15 forward steps
    (12 cm) per trial, no noise. Carried on: trial 1 ends at x = 17.1 (S1 = 120); trial 2 starts
    there and is in the nest for m <= 9 moves (17.1 + 0.8 m < 25; m = 10 gives 25.1): S1 = 9,
    S3 = 0; trial 3 starts at 29.1: S1 = 0. Re-placed every trial, each would score S1 = 120."""
    cfg = CFG.with_overrides({"trial": {"steps": 900, "phase1_steps": 120},
                              "robot": {"max_speed_cm_s": 8.0}})
    model = Model.from_config(cfg)
    draws = [quiet_draws([[5.1, 0.0, 0.0]], phase2=500) for _ in range(3)]
    records = run_sequence(model, [Scripted(forward=15)], "ABA", draws)
    assert not any(r.early_end or r.any_frozen for r in records)
    assert [r.steps_in_nest_phase1 for r in records] == [(120,), (9,), (0,)]
    assert [r.steps_in_nest_phase3 for r in records] == [(280,), (0,), (0,)]


def test_robots_are_re_placed_at_the_trials_own_start_pose_after_a_freeze():
    """Always forward from (5.1, 0), (-5.3, 0), (0.3, 0) (the three trials' drawn start poses),
    red light at (105, 0): the arena limit is x > 52.5 + 120 = 172.5, crossed after m = 210,
    223 and 216 moves (x = 173.1 each; one move fewer gives 172.3): every robot frozen, early end
    at those steps. Not re-placed, trial 2 would start beyond the limit and end after 1 step;
    re-placed at trial 1's pose, it would end after 210."""
    cfg = CFG.with_overrides({"world": {"arena_limit_radius_cm": 120.0},
                              "trial": {"steps": 900}, "robot": {"max_speed_cm_s": 8.0}})
    model = Model.from_config(cfg)
    draws = [quiet_draws([[x, 0.0, 0.0]], phase2=500) for x in (5.1, -5.3, 0.3)]
    records = run_sequence(model, [Scripted()], "ABA", draws)
    assert [r.steps_run for r in records] == [210, 223, 216]
    assert all(r.early_end and r.frozen == (True,) for r in records)


# --- The CTRNN ---------------------------------------------------------------------------------------

def test_103_genes_decode_to_weights_tau_biases_and_gain_in_their_ranges():
    cfg = load_config(overrides={"ctrnn": {"gain_range": [1.0, 13.0]}})
    zeros, ones = decode_genotype(np.zeros(N_GENES), cfg), decode_genotype(np.ones(N_GENES), cfg)
    assert zeros[:90].tolist() == [-4.0] * 90 and ones[:90].tolist() == [4.0] * 90
    assert zeros[TAU] == pytest.approx([0.1] * 5) and ones[TAU] == pytest.approx([10 ** 1.3] * 5)
    assert (zeros[BETA_I], ones[BETA_O]) == (-4.0, 4.0)
    assert zeros[BETA_INTER].tolist() == [-4.0] * 5
    assert (zeros[GAIN], ones[GAIN]) == (1.0, 13.0)


def test_ctrnn_follows_equations_1_to_3_for_one_step():
    rng = np.random.default_rng(0)
    genes = rng.uniform(size=N_GENES)
    phys = decode_genotype(genes, CFG)
    raw = rng.uniform(size=18)
    table = CFG["sensors"]["sensor_neurons"]
    from taskalloc_ros.core.params import RAW_CHANNELS
    inputs = np.array([np.mean([raw[RAW_CHANNELS.index(c)] for c in row]) for row in table])
    sigma = lambda x: 1 / (1 + np.exp(-x))   # noqa: E731
    w_in = phys[0:55].reshape(11, 5)
    w_ii = phys[55:80].reshape(5, 5)
    w_out = phys[80:90].reshape(5, 2)
    y = np.zeros(5)                                             # reset potentials
    f_sensor = sigma(phys[GAIN] * inputs + phys[BETA_I])        # eq (1)
    f_inter = sigma(y + phys[BETA_INTER])
    y = y + 0.1 / phys[TAU] * (-y + f_sensor @ w_in + f_inter @ w_ii)   # eq (2), Euler
    motor = sigma(sigma(y + phys[BETA_INTER]) @ w_out + phys[BETA_O])   # eq (3)
    controller = CTRNNController(genes, CFG)
    assert controller.act(raw) == pytest.approx(tuple(2 * motor - 1), abs=1e-12)
    controller.reset()
    assert controller.act(raw) == pytest.approx(tuple(2 * motor - 1), abs=1e-12)


@pytest.mark.engine
def test_heading_cos_sin_is_within_two_ulp_and_compiles_to_the_same_bits():
    from decimal import Decimal, localcontext

    from numba import njit

    from taskalloc_ros.core.trig import PI_DIGITS, cos_sin

    xs = np.concatenate([np.random.default_rng(6).uniform(-10.0, 10.0, 1500),
                         np.random.default_rng(7).uniform(-1e5, 1e5, 500),
                         [0.0, 1e-300, math.pi / 4, math.pi / 2, -math.pi, 3 * math.pi]])

    def exact(x):   # Taylor series in 80-digit decimals after reducing by 2 pi
        with localcontext() as ctx:
            ctx.prec = 80
            two_pi = 2 * Decimal(PI_DIGITS)
            r = Decimal(x) - two_pi * int(Decimal(x) / two_pi)
            term, cos_sum, sin_sum, n = Decimal(1), Decimal(0), Decimal(0), 0
            while n < 200:
                cos_sum += term if n % 4 == 0 else (-term if n % 4 == 2 else 0)
                sin_sum += term if n % 4 == 1 else (-term if n % 4 == 3 else 0)
                n += 1
                term = term * r / n
            return float(cos_sum), float(sin_sum)

    ours = np.array([cos_sin(float(x)) for x in xs])
    truth = np.array([exact(float(x)) for x in xs])
    ulps = np.abs(ours - truth) / np.spacing(np.abs(truth))
    assert ulps.max() <= 2.0

    @njit
    def compiled(values, out):
        for i in range(values.shape[0]):
            out[i, 0], out[i, 1] = cos_sin(values[i])

    out = np.empty((xs.size, 2))
    compiled(xs, out)
    assert np.array_equal(out, ours)


@pytest.mark.engine
def test_arctangent2_and_power_of_ten_are_within_six_ulp_and_compile_to_the_same_bits():
    from numba import njit

    from taskalloc_ros.core.logistic import power_of_ten
    from taskalloc_ros.core.trig import arctangent2

    rng = np.random.default_rng(8)
    points = rng.normal(size=(20000, 2)) * 10.0 ** rng.uniform(-3, 3, size=(20000, 2))
    points = np.concatenate([points, [[0.0, 1.0], [1.0, 0.0], [0.0, -1.0], [-1.0, 0.0],
                                      [1.0, 1.0], [-1.0, -1.0], [1e-300, -1.0]]])
    ours = np.array([arctangent2(y, x) for y, x in points])
    libm = np.array([math.atan2(y, x) for y, x in points])   # within 1 ulp of the exact angle
    assert (np.abs(ours - libm) / np.spacing(np.abs(libm))).max() <= 6.0
    exponents = rng.uniform(-1.0, 1.3, 5000)
    tens = np.array([power_of_ten(x) for x in exponents])
    assert (np.abs(tens - 10.0 ** exponents) / np.spacing(10.0 ** exponents)).max() <= 6.0

    @njit
    def compiled(values, out):
        for i in range(values.shape[0]):
            out[i] = arctangent2(values[i, 0], values[i, 1])

    out = np.empty(points.shape[0])
    compiled(points, out)
    assert np.array_equal(out, ours)


def test_the_model_calls_no_transcendental_function_of_the_c_library(monkeypatch):
    """sin, cos, tan, atan2, pow and exp of libm (and numpy's vector versions) differ in the
    last bits between processors: the model must not use them, or a run is not the same run
    on another machine. With all of them disabled, a trial still draws, decodes and runs."""
    def refuse(name):
        def call(*args, **kwargs):
            raise AssertionError(f"the model called {name}")
        return call

    for name in ("sin", "cos", "tan", "atan", "atan2", "exp", "pow", "log"):
        monkeypatch.setattr(math, name, refuse(f"math.{name}"))
    for name in ("sin", "cos", "tan", "arctan", "arctan2", "exp", "power", "log"):
        monkeypatch.setattr(np, name, refuse(f"numpy.{name}"))
    cfg = load_config(overrides={"trial": {"steps": 60, "phase1_steps": 10,
                                           "phase2_steps_range": [30, 35]}})
    group = np.random.default_rng(2).uniform(size=(1, 5, N_GENES))
    result = evaluate_groups(group, cfg, run_seed=3, sequences=["ABA"], engine="core")
    assert np.isfinite(result.M_bar).all()


@pytest.mark.engine
def test_the_exponential_behind_sigma_is_within_one_ulp_and_compiles_to_the_same_bits():
    from decimal import Decimal, localcontext

    from numba import njit

    from taskalloc_ros.core.logistic import exponential, sigmoid

    xs = np.concatenate([np.random.default_rng(4).uniform(-700.0, 700.0, 1500),
                         np.random.default_rng(5).normal(0.0, 8.0, 1500), [0.0, -0.0, 1e-300]])
    ours = np.array([exponential(float(x)) for x in xs])
    with localcontext() as ctx:
        ctx.prec = 100
        exact = np.array([float(Decimal(float(x)).exp()) for x in xs])
    ulps = np.abs(ours - exact) / np.spacing(exact)
    assert ulps.max() <= 1.0 and (ulps == 0).mean() > 0.6

    @njit
    def compiled(values, out):
        for i in range(values.shape[0]):
            out[i] = sigmoid(values[i])

    out = np.empty_like(xs)
    compiled(xs, out)
    assert np.array_equal(out, [sigmoid(float(x)) for x in xs])
    assert sigmoid(800.0) == 1.0 and 0.0 < sigmoid(-800.0) < 1e-300 and sigmoid(0.0) == 0.5


def test_sigmoid_rows_gives_sigmoids_bits_interpreted_and_compiled():
    # The engine's σ over rows of lanes (compiled: three passes, k kept a float, its bits by a
    # bit cast) must give `sigmoid`'s bits on every element, compiled and interpreted (where
    # the three passes, run by hand, must agree too), including the clamp at ±700, beyond it,
    # and the arguments where k changes sign.
    from numba import njit

    from taskalloc_ros.core.logistic import sigmoid, sigmoid_rows, sigmoid_rows_in_passes

    rng = np.random.default_rng(6)
    xs = np.concatenate([rng.uniform(-760.0, 760.0, 4000), rng.normal(0.0, 6.0, 4000),
                         [0.0, -0.0, 1e-300, -1e-300, 700.0, -700.0, 701.0, -701.0, 1e308,
                          -1e308, 36.8, -36.8, 0.0054, -0.0054]])
    xs = np.resize(xs, (len(xs) // 40 + 1, 40))
    expected = np.vectorize(lambda x: sigmoid(float(x)))(xs)

    @njit
    def compiled(block, work):
        sigmoid_rows(block, 0, block.shape[0], work, 1)

    block, work = xs.copy(), np.zeros((3, 40))
    compiled(block, work)
    assert np.array_equal(block.view(np.int64), expected.view(np.int64))
    for rows in (sigmoid_rows, sigmoid_rows_in_passes):   # interpreted: rows 1-2 only
        few = xs[:3, :7].copy()
        rows(few, 1, 3, np.zeros((2, 7)), 0)
        assert np.array_equal(few[0], xs[0, :7])
        assert np.array_equal(few[1:].view(np.int64), expected[1:3, :7].view(np.int64))
    passes = xs.copy()
    sigmoid_rows_in_passes(passes, 0, len(xs), np.zeros((2, 40)), 0)
    assert np.array_equal(passes.view(np.int64), expected.view(np.int64))


@pytest.mark.parametrize("genes, reason", [
    (np.full(102, 0.5), "103"),
    (np.r_[np.full(102, 0.5), np.nan], "finite"),
    (np.r_[np.full(102, 0.5), 1.5], r"\[0, 1\]"),
])
def test_a_bad_genotype_is_rejected_with_a_clear_message(genes, reason):
    with pytest.raises(ValueError, match=reason):
        check_genotype(genes)
    with pytest.raises(ValueError, match=reason):
        evaluate_groups(np.stack([genes] * R), CFG, run_seed=1)


# --- Randomness, evaluation, the CLI -----------------------------------------------------------------

def test_identical_seeds_give_identical_records_and_other_seeds_differ():
    group = np.random.default_rng(3).uniform(size=(R, N_GENES))
    short = CFG.with_overrides({"trial": {"steps": 300, "phase1_steps": 40,
                                          "phase2_steps_range": [150, 170]}})
    a = evaluate_groups(group, short, run_seed=7, sequences=["ABA"], engine="core")
    b = evaluate_groups(group, short, run_seed=7, sequences=["ABA"], engine="core")
    c = evaluate_groups(group, short, run_seed=8, sequences=["ABA"], engine="core")
    assert a.records(0) == b.records(0)
    assert a.records(0) != c.records(0)


def test_a_trial_replays_alone_from_its_seed_tuple():
    first = sequence_draws(CFG, R, 5, 0, 2, 1, 3)[2]
    alone = draw_trial(trial_rng(5, 0, 2, 1, 2), CFG, R)
    assert np.array_equal(first.ir_noise, alone.ir_noise)
    assert np.array_equal(first.start_poses, alone.start_poses)


@pytest.mark.engine
def test_groups_of_other_sizes_up_to_11_run():
    short = CFG.with_overrides({"trial": {"steps": 60, "phase1_steps": 10, "phase2_steps_range": [20, 25]}})
    for robots in (3, 8, 11):
        result = evaluate_groups(np.full((robots, N_GENES), 0.5), short, run_seed=1, sequences=["BAB"])
        assert result.tasks.shape == (1, 1, 3, robots)
        assert 0.0 <= result.M_bar[0] <= 7.0 and 0.0 <= result.L_bar[0] <= robots


@pytest.mark.engine
def test_evaluate_cli_prints_m_bar_and_l_bar_in_range_identically_for_the_same_seed(tmp_path):
    group = tmp_path / "group.npy"
    np.save(group, np.random.default_rng(11).uniform(size=(R, N_GENES)))
    command = [sys.executable, "-m", "taskalloc_ros.cli", "evaluate", "--group", str(group),
               "--sequences", "ABA,BAB", "--seed", "4", "--json"]
    runs = [subprocess.run(command, capture_output=True, text=True, check=True) for _ in range(2)]
    outputs = [json.loads(run.stdout.strip().splitlines()[-1]) for run in runs]
    assert outputs[0] == outputs[1]
    assert 0.0 <= outputs[0]["M_bar"] <= 7.0 and 0.0 <= outputs[0]["L_bar"] <= 5.0
    assert outputs[0]["F_bar"] == pytest.approx(outputs[0]["M_bar"] + outputs[0]["L_bar"])
    assert len(outputs[0]["trials"]) == 6
    assert [t["environment"] for t in outputs[0]["trials"]] == list("ABABAB")


def test_evaluate_cli_refuses_a_bad_group_file_with_its_name(tmp_path):
    bad = tmp_path / "bad.npy"
    np.save(bad, np.full((5, 7), 0.5))
    run = subprocess.run([sys.executable, "-m", "taskalloc_ros.cli", "evaluate", "--group", str(bad)],
                         capture_output=True, text=True)
    assert run.returncode == 2 and "103" in run.stderr and "Traceback" not in run.stderr
