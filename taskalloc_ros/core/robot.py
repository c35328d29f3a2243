"""The e-puck body: differential-drive kinematics, motor noise, collisions, freezing (Section 4).

Collisions (open point 5): robots move one after another in index order; a move that would
bring a body within two radii of another is undone. A collision is counted once per new contact
of a pair: a pair blocked in this step that was not blocked in the previous step.
"""

from __future__ import annotations

import math

from .jit import jitable, jitable_arrays


@jitable
def wheel_command(value):
    """Return a wheel command clamped to [-1, 1]; a non-finite value becomes 0."""
    if not math.isfinite(value):
        return 0.0
    return min(max(value, -1.0), 1.0)


@jitable
def drive(x, y, heading, cos_h, sin_h, left, right, noise_left, noise_right, p):
    """Return the pose after one cycle of differential-drive motion (Dudek and Jenkin)."""
    v_left = wheel_command(left) * p.max_speed * (1.0 + noise_left)
    v_right = wheel_command(right) * p.max_speed * (1.0 + noise_right)
    speed = 0.5 * (v_left + v_right)
    turn_rate = (v_right - v_left) / p.wheelbase
    dt = p.cycle_s
    new_heading = heading + turn_rate * dt
    new_cos = math.cos(new_heading)
    new_sin = math.sin(new_heading)
    if abs(turn_rate) < 1e-12:
        return x + speed * cos_h * dt, y + speed * sin_h * dt, new_heading, new_cos, new_sin
    radius = speed / turn_rate
    return (x + radius * (new_sin - sin_h), y - radius * (new_cos - cos_h),
            new_heading, new_cos, new_sin)


@jitable_arrays
def heading_trig(poses, trig):
    """Write (cos, sin) of every robot's heading into trig (R, 2)."""
    for r in range(poses.shape[0]):
        trig[r, 0] = math.cos(poses[r, 2])
        trig[r, 1] = math.sin(poses[r, 2])


@jitable_arrays
def move_group(poses, trig, wheels, motor_noise, k, frozen, blocked_prev, blocked_now, p):
    """Move every robot that is not frozen (step k's motor noise); return the new collisions.

    trig holds (cos, sin) of each heading and is kept up to date with poses.
    """
    robots = poses.shape[0]
    for r in range(robots):
        for q in range(robots):
            blocked_now[r, q] = False
    contact = 2.0 * p.body_radius
    for r in range(robots):
        if frozen[r]:
            continue
        nx, ny, nh, nc, ns = drive(poses[r, 0], poses[r, 1], poses[r, 2], trig[r, 0], trig[r, 1],
                                   wheels[r, 0], wheels[r, 1], motor_noise[k, r, 0],
                                   motor_noise[k, r, 1], p)
        hit = False
        for q in range(robots):
            if q == r:
                continue
            dx = nx - poses[q, 0]
            dy = ny - poses[q, 1]
            if dx * dx + dy * dy < contact * contact:
                hit = True
                blocked_now[r, q] = True
                blocked_now[q, r] = True
        if not hit:
            poses[r, 0] = nx
            poses[r, 1] = ny
            poses[r, 2] = nh
            trig[r, 0] = nc
            trig[r, 1] = ns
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
def freeze_outside_arena(poses, frozen, centre_x, centre_y, p):
    """Freeze, for the rest of the trial, every robot beyond the arena limit circle."""
    limit2 = p.arena_limit_radius * p.arena_limit_radius
    for r in range(poses.shape[0]):
        dx = poses[r, 0] - centre_x
        dy = poses[r, 1] - centre_y
        if dx * dx + dy * dy > limit2:
            frozen[r] = True
