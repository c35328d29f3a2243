"""/world/markers: nest, lights, arena limit and robots as a MarkerArray (metres, frame 'world').

Marker ids are fixed (see the constants) so that tools (and `taskalloc render`) can read a
recorded picture back: robot r is the CYLINDER with id ROBOT_ID0 + r; its orientation is its
heading.
"""
from __future__ import annotations

import math

from geometry_msgs.msg import Point
from visualization_msgs.msg import Marker, MarkerArray

FRAME = "world"
NEST_ID, GREEN_ID, RED_ID, LIMIT_ID, LABEL_ID, ROBOT_ID0, HEADING_ID0 = 0, 1, 2, 3, 4, 100, 200
CM = 0.01


def nest_grey(floor_reading: float) -> float:
    """Return the grey level (0 black .. 1 white) that pictures a nest floor the floor sensor
    reads as floor_reading (0 white, 1/2 light grey, 1 dark grey: 0.675 and 0.35)."""
    return 1.0 - 0.65 * float(floor_reading)


def nest_grey_of(params, environment: str) -> float:
    """Return the grey level of a trial's nest under its model (the floor reading of Env A or
    B, as the model's floor sensor reads it: a model with other greys is pictured as it is)."""
    return nest_grey(params.floor_env_a if environment == "A" else params.floor_env_b)


def _marker(mid, kind, stamp, ns):
    m = Marker()
    m.header.frame_id = FRAME
    m.header.stamp = stamp
    m.ns, m.id, m.type, m.action = ns, mid, kind, Marker.ADD
    m.pose.orientation.w = 1.0
    m.color.a = 1.0
    return m


def _color(m, r, g, b, a=1.0):
    m.color.r, m.color.g, m.color.b, m.color.a = float(r), float(g), float(b), float(a)


def ids_text(ids) -> str:
    """Return robot ids as '0,2' ('-' for none)."""
    return ",".join(str(int(r)) for r in ids) or "-"


def roles_so_far(trial) -> tuple[list[int], list[int], list[int]]:
    """Return (foragers, patrollers, frozen) of a core Trial after its steps so far.

    Forager: has done task F (more than `visit_steps` consecutive Phase-2 steps at the red
    light). Patroller: inside the nest at every Phase-2 step so far (none before Phase 2).
    Frozen robots are listed apart and are neither. Once the trial is over this is its outcome
    (Phase-2 steps an early end cut off count as out of the nest, as in the scoring).
    """
    p = trial.model.params
    phase2 = int(trial.draws.phase2_steps)
    counted = phase2 if trial.done else min(max(trial.step - p.phase1_steps, 0), phase2)
    frozen = [r for r in range(trial.robots) if trial.frozen[r]]
    foragers = [r for r in range(trial.robots) if trial.visited[r] and not trial.frozen[r]]
    patrollers = [r for r in range(trial.robots) if counted > 0 and not trial.frozen[r]
                  and int(trial.phase2_in_nest[r]) == counted]
    return foragers, patrollers, frozen


def status_label(group: int, sequence: int, trial_index: int, environment: str, phase: int,
                 step: int, roles: tuple | None = None) -> str:
    """Return the status text shown above the arena (and parsed back by the renderer).

    roles: (foragers, patrollers, frozen) robot ids so far (`roles_so_far`), appended as
    `| F 0,2 | P 1,3,4 | frozen -`.
    """
    text = (f"group {group} sequence {sequence} trial {trial_index} | Env {environment} | "
            f"phase {phase} | step {step}")
    if roles is not None:
        foragers, patrollers, frozen = roles
        text += f" | F {ids_text(foragers)} | P {ids_text(patrollers)} | frozen {ids_text(frozen)}"
    return text


def world_markers(trial, stamp, body_radius_cm: float, arena_limit_cm: float,
                  label: str = "") -> MarkerArray:
    """Return the picture of a core Trial at its current step (label: the status text)."""
    d, out = trial.draws, MarkerArray()
    green, red = trial.lights
    nest = _marker(NEST_ID, Marker.CYLINDER, stamp, "nest")
    nest.scale.x = nest.scale.y = 2 * d.nest_radius * CM
    nest.scale.z = 0.001
    grey = nest_grey_of(trial.model.params, trial.environment)
    _color(nest, grey, grey, grey)
    out.markers.append(nest)
    for mid, (x, y), on, rgb in ((GREEN_ID, (0.0, 0.0), green, (0, 1, 0)),
                                 (RED_ID, (d.light_x, d.light_y), red, (1, 0, 0))):
        light = _marker(mid, Marker.SPHERE, stamp, "lights")
        light.pose.position.x, light.pose.position.y, light.pose.position.z = x * CM, y * CM, 0.06
        light.scale.x = light.scale.y = light.scale.z = 0.05
        _color(light, *rgb, 1.0 if on else 0.25)
        out.markers.append(light)
    limit = _marker(LIMIT_ID, Marker.LINE_STRIP, stamp, "arena")
    limit.scale.x = 0.005
    cx, cy = 0.5 * d.light_x, 0.5 * d.light_y
    for k in range(65):
        a = 2 * math.pi * k / 64
        limit.points.append(Point(x=(cx + arena_limit_cm * math.cos(a)) * CM,
                                  y=(cy + arena_limit_cm * math.sin(a)) * CM, z=0.0))
    _color(limit, 0.5, 0.5, 0.5, 0.6)
    out.markers.append(limit)
    if label:
        text = _marker(LABEL_ID, Marker.TEXT_VIEW_FACING, stamp, "status")
        text.pose.position.x, text.pose.position.y, text.pose.position.z = cx * CM, cy * CM, 0.3
        text.scale.z = 0.08
        text.text = label
        out.markers.append(text)
    for r in range(trial.robots):
        x, y, h = trial.poses[r]
        robot = _marker(ROBOT_ID0 + r, Marker.CYLINDER, stamp, "robots")
        robot.pose.position.x, robot.pose.position.y, robot.pose.position.z = x * CM, y * CM, 0.02
        robot.pose.orientation.z, robot.pose.orientation.w = math.sin(h / 2), math.cos(h / 2)
        robot.scale.x = robot.scale.y = 2 * body_radius_cm * CM
        robot.scale.z = 0.04
        if trial.frozen[r]:
            _color(robot, 0.4, 0.4, 0.4)
        else:
            _color(robot, 0.1, 0.3, 0.9)
        robot.text = f"robot_{r}"
        out.markers.append(robot)
    return out


def trial_markers(trial, spec, stamp, body_radius_cm: float, arena_limit_cm: float):
    """Return world_markers of a running trial, labelled with its spec (a TrialSpec)."""
    label = status_label(spec.group_index, spec.sequence_index, spec.trial_index,
                         spec.environment, trial.phase, trial.step, roles_so_far(trial))
    return world_markers(trial, stamp, body_radius_cm, arena_limit_cm, label)


def poses_from_markers(markers) -> dict:
    """Return {robot: (x_cm, y_cm, heading, frozen)} from a (decoded) MarkerArray."""
    out = {}
    for m in markers:
        if ROBOT_ID0 <= m.id < HEADING_ID0:
            q = m.pose.orientation
            out[m.id - ROBOT_ID0] = (m.pose.position.x / CM, m.pose.position.y / CM,
                                     2 * math.atan2(q.z, q.w), m.color.b < 0.5)
    return out
