"""Sensors of the simulated e-puck (Section 4): 8 IR proximity sensors, floor sensor, camera.

Functions here are plain Python, run as they are by the reference core and compiled by numba
(register_jitable) inside the batch engine, so both compute the same numbers.

IR model (open point 3): an obstacle (only other robots are obstacles) at gap `gap` between the
two bodies, seen at angle delta from a sensor's axis, adds
    peak * (1 - gap / ir_range)^n * (cos(delta) - cos(aperture)) / (1 - cos(aperture))
when gap < ir_range and |delta| < aperture (a lobe that is 1 on the axis and 0 at the cone's
edge; n = 2, or 1 with sensors.ir_falloff: linear; peak = sensors.ir_peak, 1 by default); a
sensor's reading is the sum clipped to 1, plus uniform noise, clipped to [0, 1].
An Evorobot-format sample table can replace the parametric response.

Geometry is done in the robot's frame (forward, left) with unit vectors, so no angle needs a
trigonometric call per sensor: the camera's sectors and field are tests on tangents.
"""

from __future__ import annotations

import math

import numpy as np
from .jit import jitable, jitable_arrays

from .params import CAMERA, FLOOR, N_IR
from .trig import arctangent2

PI = math.pi
TWO_PI = 2.0 * math.pi
GREEN = 1
RED = 2


@jitable
def wrap_angle(angle):
    """Return the angle wrapped to [-pi, pi)."""
    return angle - TWO_PI * math.floor((angle + PI) / TWO_PI)


@jitable
def ir_distance_factor(gap, p):
    """Return peak (1 - gap / ir_range)^n / (1 - cos(aperture)), or 0 beyond the IR range.

    n = 2 (sensors.ir_falloff: quadratic) or 1 (linear); peak = sensors.ir_peak (a product
    by 1.0 by default, which changes no bit).
    """
    if gap >= p.ir_range:
        return 0.0
    if gap < 0.0:
        gap = 0.0
    closeness = p.ir_peak * (1.0 - gap / p.ir_range)
    if p.ir_linear:
        return closeness / (1.0 - p.ir_cos_aperture)
    return closeness * (1.0 - gap / p.ir_range) / (1.0 - p.ir_cos_aperture)


@jitable
def ir_response(gap, cos_delta, p):
    """Return one obstacle's contribution to one IR sensor (parametric e-puck model)."""
    if cos_delta <= p.ir_cos_aperture:
        return 0.0
    return ir_distance_factor(gap, p) * (cos_delta - p.ir_cos_aperture)


@jitable_arrays
def ir_table_response(gap, bearing, sensor, table, table_meta):
    """Return one obstacle's contribution from an Evorobot sample table (nearest sample)."""
    init_dist, interval, n_dist, n_angles = table_meta[0], table_meta[1], table_meta[2], table_meta[3]
    index = int(math.floor((gap - init_dist) / interval + 0.5))
    if index < 0:
        index = 0
    if index >= n_dist:
        return 0.0
    turn = bearing - TWO_PI * math.floor(bearing / TWO_PI)
    slot = int(math.floor(turn / TWO_PI * n_angles + 0.5)) % int(n_angles)
    return table[index, slot, sensor]


@jitable_arrays
def read_ir(poses, trig, axes, noise, k, p, table, table_meta, out):
    """Write every robot's 8 IR readings (with step k's noise) into out[:, 0:8].

    trig holds (cos, sin) of each robot's heading.
    """
    robots = poses.shape[0]
    if p.use_ir_table:
        reach = 2.0 * p.body_radius + table_meta[0] + table_meta[1] * (table_meta[2] - 0.5)
    else:
        reach = 2.0 * p.body_radius + p.ir_range
    for r in range(robots):
        x, y, cos_h, sin_h = poses[r, 0], poses[r, 1], trig[r, 0], trig[r, 1]
        for s in range(N_IR):
            out[r, s] = 0.0
        for q in range(robots):
            if q == r:
                continue
            dx = poses[q, 0] - x
            dy = poses[q, 1] - y
            d2 = dx * dx + dy * dy
            if d2 >= reach * reach:
                continue
            distance = math.sqrt(d2)
            gap = distance - 2.0 * p.body_radius
            inverse = 1.0 / distance
            forward = (dx * cos_h + dy * sin_h) * inverse   # obstacle direction, robot frame
            left = (dy * cos_h - dx * sin_h) * inverse
            if p.use_ir_table:
                bearing = arctangent2(left, forward)
                for s in range(N_IR):
                    out[r, s] += ir_table_response(gap, bearing, s, table, table_meta)
                continue
            factor = ir_distance_factor(gap, p)   # ir_response, its distance part hoisted
            if factor == 0.0:
                continue
            for s in range(N_IR):
                cos_delta = forward * axes[s, 0] + left * axes[s, 1]
                if cos_delta > p.ir_cos_aperture:
                    out[r, s] += factor * (cos_delta - p.ir_cos_aperture)
        for s in range(N_IR):
            value = min(out[r, s], 1.0) + noise[k, r, s]
            out[r, s] = min(max(value, 0.0), 1.0)


@jitable
def read_floor(x, y, nest_radius, environment, p):
    """Return the floor sensor: nest grey (dark in Env A, light in Env B) or white outside."""
    if x * x + y * y < nest_radius * nest_radius:
        return p.floor_env_a if environment == 0 else p.floor_env_b
    return p.floor_outside


@jitable
def camera_sector(forward, left, p):
    """Return the sector (0 = leftmost, 1, 2) in which a point (robot frame) is seen, or -1."""
    if forward <= 0.0 or abs(left) > forward * p.camera_tan_half:
        return -1
    if left > forward * p.camera_tan_sector:
        return 0
    if left >= -forward * p.camera_tan_sector:
        return 1
    return 2


@jitable_arrays
def read_camera(poses, trig, light_x, light_y, colour, p, out):
    """Write every robot's 9 camera bits (sector 1..3 x blue, green, red) into out[:, 9:18]."""
    for r in range(poses.shape[0]):
        for i in range(9):
            out[r, CAMERA + i] = 0.0
        dx = light_x - poses[r, 0]
        dy = light_y - poses[r, 1]
        if dx * dx + dy * dy > p.camera_range * p.camera_range:
            continue
        sector = camera_sector(dx * trig[r, 0] + dy * trig[r, 1], dy * trig[r, 0] - dx * trig[r, 1], p)
        if sector >= 0:
            out[r, CAMERA + 3 * sector + colour] = 1.0


@jitable
def lit_light(phase, light_x, light_y):
    """Return (x, y, colour) of the light that is on: green at the nest in Phases 1 and 3, red in 2."""
    if phase == 2:
        return light_x, light_y, RED
    return 0.0, 0.0, GREEN


@jitable_arrays
def read_sensors(poses, trig, environment, phase, nest_radius, light_x, light_y, ir_noise, k, p,
                 axes, table, table_meta, out):
    """Write every robot's 18 raw channels (IR0..7, floor, camera) at step k into out (R, 18)."""
    read_ir(poses, trig, axes, ir_noise, k, p, table, table_meta, out)
    for r in range(poses.shape[0]):
        out[r, FLOOR] = read_floor(poses[r, 0], poses[r, 1], nest_radius, environment, p)
    lx, ly, colour = lit_light(phase, light_x, light_y)
    read_camera(poses, trig, lx, ly, colour, p, out)


def no_ir_table() -> tuple[np.ndarray, np.ndarray]:
    """Return the placeholder (table, meta) passed when the parametric IR model is used."""
    return np.zeros((1, 1, N_IR)), np.array([0.0, 1.0, 1.0, 1.0])


def sample_readings(path: str, words: list[str], block: int) -> list[float]:
    """The readings of a sample file's body (`block` readings per distance), its `TURN k`
    block markers and closing `END` checked and dropped; what is out of place names itself."""
    readings: list[float] = []
    turns, i = 0, 0
    while i < len(words):
        word = words[i]
        if word == "END":
            if i + 1 < len(words):
                raise ValueError(f"{path}: {words[i + 1]!r} after END")
            break
        if word == "TURN":
            got = words[i + 1] if i + 1 < len(words) else "nothing"
            if got != str(turns) or len(readings) != turns * block:
                raise ValueError(f"{path}: 'TURN {got}' after {len(readings)} readings, expected "
                                 f"'TURN {turns}' after {turns * block}")
            turns, i = turns + 1, i + 2
            continue
        try:
            readings.append(float(word))
        except ValueError:
            raise ValueError(f"{path}: {word!r} is not a reading") from None
        i += 1
    return readings


def load_evorobot_table(path: str) -> tuple[np.ndarray, np.ndarray]:
    """Read an Evorobot-format IR sample file into (table (dist, angle, sensor), meta).

    Format: a header line `nsensors nangles ndistances initdist interval` (distances in mm,
    measured as the gap between the two bodies), then ndistances blocks of nangles lines of
    nsensors integer readings in 0..1023, the angles evenly covering 360 degrees CCW from the
    robot's front. As in the files Evorobot and FARSA ship, each block may open with a
    `TURN k` line (k = 0, 1, ... in order) and the file may close with `END`. Readings are
    scaled to [0, 1]; meta holds (initdist cm, interval cm, n, n).
    """
    with open(path, encoding="utf-8") as handle:
        words = handle.read().split()
    try:
        n_sensors, n_angles, n_dist = (int(w) for w in words[:3])
        init_mm, interval_mm = float(words[3]), float(words[4])
    except (ValueError, IndexError):
        raise ValueError(f"{path}: not an Evorobot sample table (bad header)") from None
    values = np.array(sample_readings(path, words[5:], n_sensors * n_angles))
    if n_sensors != N_IR:
        raise ValueError(f"{path}: table has {n_sensors} sensors, the e-puck has {N_IR}")
    if values.size != n_sensors * n_angles * n_dist or interval_mm <= 0:
        raise ValueError(f"{path}: expected {n_sensors * n_angles * n_dist} readings, got {values.size}")
    table = np.clip(values.reshape(n_dist, n_angles, n_sensors) / 1023.0, 0.0, 1.0)
    return table, np.array([init_mm / 10.0, interval_mm / 10.0, float(n_dist), float(n_angles)])
