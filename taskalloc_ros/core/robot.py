"""The e-puck body: differential-drive kinematics, motor noise, collisions, freezing (Section 4).

Collisions (open point 5): robots move one after another in index order; a move that would
bring a body within two radii of another is undone (whole, or its translation only: the
robot turns on the spot, `robot.collision_rule`). A collision is counted once per new contact
of a pair: a pair blocked in this step that was not blocked in the previous step.

A robot's move depends only on its own pose, wheels and noise, so every robot's candidate pose
is computed first (`candidate_moves`, one loop over robots that the engine runs, vectorised,
over many groups at once) and the candidates are then taken or undone in index order
(`settle_moves`). Both keep one column per robot: `motion` (MOTION_ROWS, R) holds x, y,
heading, its cos and sin, the two wheel commands and the two noise factors; `moves`
(MOVE_ROWS, R) the candidate x, y, heading, cos and sin.
"""

from __future__ import annotations

import math

from .jit import jitable_arrays
from .trig import cos_sin

MOTION_ROWS = 9
MOVE_ROWS = 5


@jitable_arrays
def wheel_command(value):
    """Return a wheel command clamped to [-1, 1]; a non-finite value becomes 0."""
    if not math.isfinite(value):
        return 0.0
    return min(max(value, -1.0), 1.0)


@jitable_arrays
def drive(x, y, heading, cos_h, sin_h, left, right, noise_left, noise_right, p):
    """Return the pose after one cycle of differential-drive motion (Dudek and Jenkin)."""
    v_left = wheel_command(left) * p.max_speed * (1.0 + noise_left)
    v_right = wheel_command(right) * p.max_speed * (1.0 + noise_right)
    speed = 0.5 * (v_left + v_right)
    turn_rate = (v_right - v_left) / p.wheelbase
    dt = p.cycle_s
    new_heading = heading + turn_rate * dt
    new_cos, new_sin = cos_sin(new_heading)
    if abs(turn_rate) < 1e-12:
        return x + speed * cos_h * dt, y + speed * sin_h * dt, new_heading, new_cos, new_sin
    radius = speed / turn_rate
    return (x + radius * (new_sin - sin_h), y - radius * (new_cos - cos_h),
            new_heading, new_cos, new_sin)


@jitable_arrays
def heading_trig(poses, trig):
    """Write (cos, sin) of every robot's heading into trig (R, 2)."""
    for r in range(poses.shape[0]):
        trig[r, 0], trig[r, 1] = cos_sin(poses[r, 2])


@jitable_arrays
def motion_inputs(poses, trig, wheels, noise, motion):
    """Copy each robot's pose, heading (cos, sin), wheels and motor noise into its motion column."""
    for r in range(poses.shape[0]):
        motion[0, r] = poses[r, 0]
        motion[1, r] = poses[r, 1]
        motion[2, r] = poses[r, 2]
        motion[3, r] = trig[r, 0]
        motion[4, r] = trig[r, 1]
        motion[5, r] = wheels[r, 0]
        motion[6, r] = wheels[r, 1]
        motion[7, r] = noise[r, 0]
        motion[8, r] = noise[r, 1]


@jitable_arrays
def candidate_moves(motion, p, moves):
    """Write every robot's pose after one cycle of `drive` into its column of moves."""
    for r in range(motion.shape[1]):
        x, y, heading, cos_h, sin_h = drive(motion[0, r], motion[1, r], motion[2, r],
                                            motion[3, r], motion[4, r], motion[5, r],
                                            motion[6, r], motion[7, r], motion[8, r], p)
        moves[0, r] = x
        moves[1, r] = y
        moves[2, r] = heading
        moves[3, r] = cos_h
        moves[4, r] = sin_h


@jitable_arrays
def settle_moves(poses, trig, moves, frozen, blocked_prev, blocked_now, p):
    """Take the candidate moves in index order, undoing those that would touch another body.

    robot.collision_rule: `undo_move` undoes the whole move; `undo_translation`
    (p.collision_keeps_turn) undoes the translation only, so the robot still turns on the spot.
    Frozen robots stay; return the new collisions.
    """
    robots = poses.shape[0]
    blocked_before = False
    for r in range(robots):
        for q in range(robots):
            blocked_before |= blocked_prev[r, q]
            blocked_now[r, q] = False
    contact = 2.0 * p.body_radius
    blocked = False
    for r in range(robots):
        if frozen[r]:
            continue
        hit = False
        for q in range(robots):
            if q == r:
                continue
            dx = moves[0, r] - poses[q, 0]
            dy = moves[1, r] - poses[q, 1]
            if dx * dx + dy * dy < contact * contact:
                hit = True
                blocked_now[r, q] = True
                blocked_now[q, r] = True
        if not hit:
            poses[r, 0] = moves[0, r]
            poses[r, 1] = moves[1, r]
        if not hit or p.collision_keeps_turn:
            poses[r, 2] = moves[2, r]
            trig[r, 0] = moves[3, r]
            trig[r, 1] = moves[4, r]
        blocked |= hit
    if not (blocked or blocked_before):   # no contact now nor before: nothing new, nothing kept
        return 0
    collisions = 0
    for r in range(robots):
        for q in range(r + 1, robots):
            if blocked_now[r, q] and not blocked_prev[r, q]:
                collisions += 1
    for r in range(robots):
        for q in range(robots):
            blocked_prev[r, q] = blocked_now[r, q]
    return collisions


@jitable_arrays
def move_group(poses, trig, wheels, noise, frozen, blocked_prev, blocked_now, p, motion, moves):
    """Move every robot that is not frozen (noise: this step's (R, 2)); return new collisions.

    trig holds (cos, sin) of each heading and is kept up to date with poses; motion and moves
    are scratch space.
    """
    motion_inputs(poses, trig, wheels, noise, motion)
    candidate_moves(motion, p, moves)
    return settle_moves(poses, trig, moves, frozen, blocked_prev, blocked_now, p)


@jitable_arrays
def freeze_outside_arena(poses, frozen, centre_x, centre_y, p):
    """Freeze, for the rest of the trial, every robot beyond the arena limit circle."""
    limit2 = p.arena_limit_radius * p.arena_limit_radius
    for r in range(poses.shape[0]):
        dx = poses[r, 0] - centre_x
        dy = poses[r, 1] - centre_y
        if dx * dx + dy * dy > limit2:
            frozen[r] = True
