"""A hand-written forager/patroller (no evolution), using only what RobotSensors carries.

Foragers turn on the spot in the nest until they see the red light (Phase 2), head for it,
and head back for the green (nest) light when the red one is off; patrollers stay in the nest
(or head for the green light when outside it).
With role 'auto' a robot reads the environment from the nest floor (dark grey: A, light grey:
B) and forages when its id is below the number of foragers wanted in that environment.
"""
from __future__ import annotations

import numpy as np

from ..core.params import CAMERA, FLOOR

ROLES = ("auto", "forager", "patroller")
SEARCH = (0.4, -0.4)  # turn on the spot
GREEN, RED = 1, 2


def sector_seen(raw, colour: int) -> int:
    """Return the camera sector (0 left, 1 centre, 2 right) where `colour` is seen, or -1."""
    for s in (1, 0, 2):
        if raw[CAMERA + 3 * s + colour] > 0.5:
            return s
    return -1


def steer(sector: int, speed: float = 1.0) -> tuple[float, float]:
    """Return wheels that head towards a camera sector (-1: search)."""
    if sector < 0:
        return SEARCH
    return ((0.3 * speed, speed), (speed, speed), (speed, 0.3 * speed))[sector]


class RuleBasedController:
    """Forager or patroller; the role can follow the environment read on the nest floor."""

    def __init__(self, robot_id: int, role: str = "auto", foragers_in_a: int = 3,
                 foragers_in_b: int = 2):
        if role not in ROLES:
            raise ValueError(f"role must be one of {ROLES}, got {role!r}")
        self.robot_id, self.role = int(robot_id), role
        self.foragers = {"A": int(foragers_in_a), "B": int(foragers_in_b)}
        self.environment = "A"

    def reset(self) -> None:
        self.environment = "A"

    def forages(self) -> bool:
        if self.role != "auto":
            return self.role == "forager"
        return self.robot_id < self.foragers[self.environment]

    def act(self, raw) -> tuple[float, float]:
        raw = np.asarray(raw, dtype=np.float64)
        floor = raw[FLOOR]
        if floor > 0.75:
            self.environment = "A"
        elif floor > 0.25:
            self.environment = "B"
        in_nest = floor > 0.25
        red = sector_seen(raw, RED)
        if not self.forages():
            return (0.0, 0.0) if in_nest else self.towards(raw, sector_seen(raw, GREEN), 0.6)
        if red >= 0:
            return self.towards(raw, red, 1.0)
        if in_nest:
            return SEARCH  # turn on the spot, watching for the red light
        return self.towards(raw, sector_seen(raw, GREEN), 0.6)

    @staticmethod
    def towards(raw, sector: int, speed: float) -> tuple[float, float]:
        """Head for a camera sector, turning away from a robot close ahead."""
        if max(raw[0], raw[7]) > 0.3:
            return (-0.5, 0.5) if raw[7] > raw[0] else (0.5, -0.5)
        return steer(sector, speed)
