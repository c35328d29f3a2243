"""Outcomes and fitness: tasks, U, P, M_ev (eqs 5-6), M_bar (4), Theta, L_r, L_bar (8-9), F_bar (7)."""

from __future__ import annotations

import numpy as np
from .jit import jitable, jitable_arrays

from .params import (ENV_A, RULE_ALL_BY_FLOOR, RULE_MAJORITY_ONLY, RULE_REST_FREE, TASK_F,
                     TASK_NONE, TASK_P)

M_OPTIMUM = 7.0


@jitable
def task_done(frozen, visited, phase2_in_nest, phase2_steps, keep_earned=0):
    """Return the robot's Phase-2 task: F (visited the site), P (in the nest all Phase 2) or none.

    A frozen robot does no task, unless keep_earned (frozen_robot_scores: until_frozen), when a
    task it completed before freezing stands.
    """
    if frozen and not keep_earned:
        return TASK_NONE
    if visited:
        return TASK_F
    if phase2_in_nest == phase2_steps:
        return TASK_P
    return TASK_NONE


@jitable
def allocation_correct(n_f, n_p, robots, environment, minority_required):
    """Return whether Phase 2 is correctly allocated (open point 6).

    minority_required (trial.allocation_rule): 0 majority_only, 1 majority_with_minority (both:
    every robot does one task), 2 majority_with_minority_rest_free (a majority on the priority
    task and at least one robot on the other; the rest may do neither), 3
    diagnostic_all_by_floor (not the paper's task: every robot forages in Env A and patrols
    in Env B, so each robot is scored on reading the floor alone).
    """
    if minority_required == RULE_ALL_BY_FLOOR:
        return (n_f if environment == ENV_A else n_p) == robots
    if minority_required != RULE_REST_FREE and n_f + n_p != robots:
        return False
    if environment == ENV_A:
        return 2 * n_f > robots and (n_p >= 1 or minority_required == RULE_MAJORITY_ONLY)
    return 2 * n_p > robots and (n_f >= 1 or minority_required == RULE_MAJORITY_ONLY)


@jitable
def allocation_score(n_f, n_p, robots, environment, minority_required):
    """Return U_ph2 (eq 6): 5 if correctly allocated, else 2 * eta / R."""
    if allocation_correct(n_f, n_p, robots, environment, minority_required):
        return 5.0
    eta = n_f if environment == ENV_A else n_p
    return 2.0 * eta / robots


@jitable
def collision_penalty(collisions, p):
    """Return P = 1 - 0.06 * collisions, never below the floor (0.4)."""
    return max(p.penalty_floor, 1.0 - p.penalty_per_collision * collisions)


@jitable
def trial_score(sum_s1, sum_s3, robots, t1, t3, u, penalty):
    """Return M_ev (eq 5) from the summed nest steps of Phases 1 and 3, U and P."""
    nest1 = sum_s1 / (robots * t1) if t1 > 0 else 0.0
    nest3 = sum_s3 / (robots * t3) if t3 > 0 else 0.0
    return (2.0 * nest1 * nest3 + u) * penalty


@jitable_arrays
def score_trial(frozen, visited, phase2_in_nest, phase2_steps, s1, s3, collisions,
                environment, p, tasks_out, s1_out, s3_out):
    """Score a finished trial: write tasks and effective nest steps, return (M_ev, U, P).

    trial.frozen_robot_scores: with `nothing`, a robot frozen at any time in the trial scores
    nothing (no task, no nest steps); with `until_frozen` (p.frozen_keep_earned), it stops
    contributing when it freezes: its nest steps so far and a task completed before stand.
    trial.forager_phase3 `diagnostic_excused` (p.foragers_excused, not the paper) counts a
    robot on task F as in the nest for all of Phase 3, so foraging costs no way back.
    """
    keep = p.frozen_keep_earned
    robots = frozen.shape[0]
    t3 = p.steps - p.phase1_steps - phase2_steps
    n_f = 0
    n_p = 0
    sum_s1 = 0
    sum_s3 = 0
    for r in range(robots):
        task = task_done(frozen[r], visited[r], phase2_in_nest[r], phase2_steps, keep)
        tasks_out[r] = task
        if task == TASK_F:
            n_f += 1
        elif task == TASK_P:
            n_p += 1
        s1_out[r] = 0 if frozen[r] and not keep else s1[r]
        s3_out[r] = 0 if frozen[r] and not keep else s3[r]
        if task == TASK_F and p.foragers_excused:
            s3_out[r] = t3
        sum_s1 += s1_out[r]
        sum_s3 += s3_out[r]
    u = allocation_score(n_f, n_p, robots, environment, p.minority_required)
    penalty = collision_penalty(collisions, p)
    return trial_score(sum_s1, sum_s3, robots, p.phase1_steps, t3, u, penalty), u, penalty


def task_counts(tasks: np.ndarray, environments: np.ndarray) -> np.ndarray:
    """Return Q (R, 4): times each robot did F in A, P in A, F in B, P in B.

    tasks: (trials, R) task codes; environments: (trials,) ENV_A / ENV_B codes.
    """
    tasks = np.asarray(tasks)
    env = np.asarray(environments)[:, None]
    in_a, in_b = env == ENV_A, env != ENV_A
    return np.stack([
        ((tasks == TASK_F) & in_a).sum(axis=0),
        ((tasks == TASK_P) & in_a).sum(axis=0),
        ((tasks == TASK_F) & in_b).sum(axis=0),
        ((tasks == TASK_P) & in_b).sum(axis=0),
    ], axis=-1)


def theta(q: np.ndarray, trials: int) -> np.ndarray:
    """Return Theta (eq 9) of task counts Q over EV trials, floored at 0.

    Eq. 9 assumes each environment fills half the EV trials (a count is then at most 0.5 EV
    and Theta lies in [0, 1], the range eq. 8 states). Where a set is unbalanced (e.g. only
    'ABA'), a count above 0.5 EV would make 2 - Q / (0.25 EV) negative; it scores 0, as a
    full specialist does. On balanced sets the floor never acts.
    """
    quarter = 0.25 * trials
    q = np.asarray(q, dtype=np.float64)
    return np.maximum(np.where(q <= quarter, q / quarter, 2.0 - q / quarter), 0.0)


def plasticity_index(q: np.ndarray, trials: int) -> np.ndarray:
    """Return L_r (eq 8) of each robot: the product of its four Theta values."""
    return np.prod(theta(q, trials), axis=-1)


def L_bar(tasks: np.ndarray, environments: np.ndarray) -> float:
    """Return the group plasticity L_bar = sum over robots of L_r (eq 8)."""
    return float(plasticity_index(task_counts(tasks, environments), len(environments)).sum())


def M_bar(m_ev: np.ndarray) -> float:
    """Return the group evaluation score M_bar (eq 4): the mean M_ev over the EV trials."""
    return float(np.mean(m_ev))


def F_bar(m_bar: float, l_bar: float) -> float:
    """Return the single-objective fitness F_bar = M_bar + L_bar (eq 7)."""
    return m_bar + l_bar
