"""Invariants of the model, checked with hypothesis on generated inputs.

Example counts are kept small (the suite runs on a 2-core CI machine); the runs are
derandomized, so a CI run is reproducible, and no deadline is set (no test here times anything).
"""

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st

from taskalloc_ros.core.config import load_config
from taskalloc_ros.core.fitness import L_bar, plasticity_index, score_trial, task_counts
from taskalloc_ros.core.model import Model
from taskalloc_ros.core.params import ENV_A, ENV_B, TASK_F, TASK_NONE, TASK_P
from taskalloc_ros.core.randomness import TrialDraws
from taskalloc_ros.core.trial import Trial

SETTINGS = dict(deadline=None, derandomize=True, database=None,
                suppress_health_check=[HealthCheck.too_slow])

# Keys the invariants below rely on, pinned.
PINNED = {"trial": {"steps": 900, "phase1_steps": 120, "collision_penalty_per_collision": 0.06,
                    "collision_penalty_floor": 0.4, "max_collisions": 10,
                    "frozen_robot_scores": "nothing"},
          "robot": {"body_radius_cm": 3.5, "collision_rule": "undo_move"}}
CFG = load_config(overrides=PINNED)
MODEL = Model.from_config(CFG)
P = MODEL.params


# --- scoring: 0 <= M_ev <= 7, P in [0.4, 1], 0 <= L_r <= 1 -------------------------------------

@st.composite
def trial_outcomes(draw):
    robots = draw(st.integers(1, 11))
    phase2 = draw(st.integers(475, 525))
    t3 = 900 - 120 - phase2
    per_robot = st.tuples(st.booleans(), st.booleans(), st.integers(0, phase2),
                          st.integers(0, 120), st.integers(0, t3))
    rows = draw(st.lists(per_robot, min_size=robots, max_size=robots))
    frozen, visited, in_nest2, s1, s3 = (np.array(c) for c in zip(*rows))
    return (frozen.astype(bool), visited.astype(bool), in_nest2.astype(np.int64), phase2,
            s1.astype(np.int64), s3.astype(np.int64), draw(st.integers(0, 40)),
            draw(st.sampled_from([ENV_A, ENV_B])))


@settings(max_examples=200, **SETTINGS)
@given(trial_outcomes())
def test_m_ev_lies_in_0_7_and_p_in_0_4_1_for_any_outcome(outcome):
    frozen, visited, in_nest2, phase2, s1, s3, collisions, env = outcome
    robots = len(frozen)
    tasks, e1, e3 = (np.zeros(robots, dtype=np.int64) for _ in range(3))
    m_ev, u, penalty = score_trial(frozen, visited, in_nest2, phase2, s1, s3, collisions, env, P,
                                   tasks, e1, e3)
    assert 0.0 <= m_ev <= 7.0 + 1e-12
    assert 0.4 <= penalty <= 1.0
    assert u == 5.0 or 0.0 <= u <= 2.0
    assert not np.any(e1[frozen]) and not np.any(e3[frozen]) and not np.any(tasks[frozen])


@settings(max_examples=150, **SETTINGS)
@given(st.data())
def test_plasticity_index_lies_in_0_1_for_any_sequence_set_balanced_or_not(data):
    """Unbalanced sets too (e.g. only ABA): a count above half the trials scores 0, not < 0."""
    sequence = data.draw(st.text(alphabet="AB", min_size=1, max_size=4))
    sequences = data.draw(st.integers(1, 5))
    robots = data.draw(st.integers(1, 11))
    envs = np.array([ENV_A if c == "A" else ENV_B for c in sequence * sequences])
    tasks = np.array(data.draw(st.lists(
        st.lists(st.sampled_from([TASK_NONE, TASK_F, TASK_P]), min_size=robots, max_size=robots),
        min_size=len(envs), max_size=len(envs))))
    l_r = plasticity_index(task_counts(tasks, envs), len(envs))
    assert np.all((0.0 <= l_r) & (l_r <= 1.0))
    assert 0.0 <= L_bar(tasks, envs) <= robots


def test_theta_floor_gives_0_not_a_negative_plasticity_on_an_unbalanced_set():
    """The issue's case: four ABA t-sequences (8 A, 4 B trials); the robot does F in 7 A trials,
    P in 1, F in 2 B trials, P in 2: q = [7, 1, 2, 2]. Unfloored, Theta = (2 - 7/3, 1/3, 2/3,
    2/3) and L_r = -4/81 = -0.049; Theta floored at 0 gives L_r = 0 (a full specialist's score).
    On a balanced set no count exceeds half the trials and the floor never acts."""
    envs = np.array([ENV_A, ENV_B, ENV_A] * 4)
    codes = {"F": TASK_F, "P": TASK_P}
    tasks = np.array([[codes[t]] for t in "FFFFFFFPFFPP"])   # trial by trial, in envs order
    assert task_counts(tasks, envs).tolist() == [[7, 1, 2, 2]]
    assert plasticity_index(np.array([7, 1, 2, 2]), 12) == 0.0
    assert L_bar(tasks, envs) == 0.0
    assert plasticity_index(np.array([1, 2, 4, 3]), 12) == pytest.approx(1 / 3 * 2 / 3 * 2 / 3 * 1)
    assert plasticity_index(np.array([3, 3, 3, 3]), 12) == 1.0
    assert plasticity_index(np.array([6, 0, 6, 0]), 12) == 0.0


# --- motion: no overlap, a stopped robot stays, a frozen robot stays frozen and still ---------

@st.composite
def crowded_scenes(draw):
    """2-8 robots on distinct cells of a 4 x 4 grid of 8 cm (jittered by < 0.5 cm: bodies
    7.0+ cm apart, crowded) and a wheel script: mostly full speed, `runners` straight ahead;
    `still` robots always get (0, 0). The arena limit (22 cm) is near: some robots freeze."""
    robots = draw(st.integers(2, 8))
    cells = draw(st.lists(st.integers(0, 15), min_size=robots, max_size=robots, unique=True))
    rng = np.random.default_rng(draw(st.integers(0, 2 ** 31)))
    grid = np.array([[8.0 * (c % 4) - 12.0, 8.0 * (c // 4) - 12.0] for c in cells])
    poses = np.column_stack([grid + rng.uniform(-0.45, 0.45, size=(robots, 2)),
                             rng.uniform(-math.pi, math.pi, size=robots)])
    still = np.array(draw(st.lists(st.booleans(), min_size=robots, max_size=robots)))
    steps = draw(st.integers(5, 60))
    # wheel commands: mostly full speed (contacts and freezes happen), some in between
    script = np.where(rng.uniform(size=(steps, robots, 2)) < 0.7,
                      rng.choice([-1.0, 1.0], size=(steps, robots, 2)),
                      rng.uniform(-1.0, 1.0, size=(steps, robots, 2)))
    runners = np.array(draw(st.lists(st.booleans(), min_size=robots, max_size=robots)))
    script[:, runners] = 1.0                  # straight ahead: towards a neighbour or the limit
    noise = draw(st.floats(0.0, 0.2))
    return poses, still, script, noise


@settings(max_examples=40, **SETTINGS)
@given(crowded_scenes(), st.integers(0, 2 ** 31))
def test_robots_never_overlap_stopped_ones_never_move_frozen_ones_never_move_again(scene, seed):
    poses, still, script, noise = scene
    robots, steps = len(poses), len(script)
    cfg = CFG.with_overrides({"world": {"arena_limit_radius_cm": 22.0}})
    model = Model.from_config(cfg)
    rng = np.random.default_rng(seed)
    # the red light at the nest centre puts the arena's centre there too
    draws = TrialDraws(25.0, 0.0, 0.0, 500, poses, np.zeros((900, robots, 8)),
                       rng.uniform(-noise, noise, size=(900, robots, 2)))
    trial = Trial(model, draws, "A", poses)
    frozen_at = {}
    for k in range(steps):
        before = trial.poses.copy()
        wheels = np.where(still[:, None], 0.0, script[k])
        trial.advance(wheels)
        gap2 = ((trial.poses[:, None, :2] - trial.poses[None, :, :2]) ** 2).sum(axis=-1)
        assert np.all(gap2[~np.eye(robots, dtype=bool)] >= 49.0 - 1e-9), k    # no overlap
        assert np.array_equal(trial.poses[still], before[still]), k          # stopped: still
        for r, pose in frozen_at.items():
            assert trial.frozen[r] and np.array_equal(trial.poses[r], pose), k
        for r in np.flatnonzero(trial.frozen):
            frozen_at.setdefault(int(r), trial.poses[r].copy())
        if trial.done:
            break
    event(f"collisions: {'some' if trial.collisions else 'none'}")
    event(f"frozen: {'some' if trial.frozen.any() else 'none'}")


# --- nest counts and M_ev of real evaluations; threads and slots change nothing ---------------

SHORT = {"trial": {"steps": 120, "phase1_steps": 20, "phase2_steps_range": [40, 60],
                   "visit_steps": 10}}


@pytest.fixture(scope="module")
def short_cfg():
    pytest.importorskip("numba")
    return CFG.with_overrides(SHORT)


genotype_groups = st.integers(0, 2 ** 31).map(
    lambda seed: np.random.default_rng(seed).uniform(size=(3, 5, 103)))


@settings(max_examples=8, **SETTINGS)
@given(groups=genotype_groups, run_seed=st.integers(0, 1000))
def test_evaluated_trials_keep_nest_counts_within_phase_lengths_and_scores_in_range(
        short_cfg, groups, run_seed):
    from taskalloc_ros.core.evaluate import evaluate_groups

    result = evaluate_groups(groups, short_cfg, run_seed=run_seed, sequences=["ABA", "BAB"])
    t1 = 20
    t3 = 120 - 20 - result.phase2_steps
    assert np.all((0 <= result.s1) & (result.s1 <= t1))
    assert np.all((0 <= result.s3) & (result.s3 <= t3[..., None]))
    assert np.all(result.s3 <= (result.steps_run - 20 - result.phase2_steps)[..., None].clip(0))
    assert np.all((0.0 <= result.m_ev) & (result.m_ev <= 7.0))
    assert np.all((0.4 <= result.p) & (result.p <= 1.0))
    assert np.all((0.0 <= result.L_bar) & (result.L_bar <= 5.0))
    assert np.all(result.tasks[result.frozen] == TASK_NONE)


@settings(max_examples=6, **SETTINGS)
@given(groups=genotype_groups, threads=st.sampled_from([1, 2]), slots=st.integers(1, 24),
       crn=st.booleans())
def test_results_do_not_depend_on_engine_threads_or_slots(short_cfg, groups, threads, slots,
                                                           crn):
    from taskalloc_ros.core.evaluate import evaluate_groups

    base = short_cfg.with_overrides({"evaluation": {"common_random_numbers": crn},
                                     "engine": {"threads": 1, "slots": 1}})
    other = base.with_overrides({"engine": {"threads": threads, "slots": slots}})
    kwargs = dict(run_seed=4, generation=2, sequences=["ABA", "BAB", "BAB"])
    a, b = evaluate_groups(groups, base, **kwargs), evaluate_groups(groups, other, **kwargs)
    for name in ("m_ev", "u", "p", "collisions", "steps_run", "early_end", "s1", "s3", "tasks",
                 "frozen", "M_bar", "L_bar"):
        assert np.array_equal(getattr(a, name), getattr(b, name)), name
