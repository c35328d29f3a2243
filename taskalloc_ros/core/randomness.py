"""One explicit random stream per trial, and the trial's draws made from it in a fixed order.

A trial's stream is derived from (run seed, stream, generation, sequence, trial), so any trial
can be replayed alone. Everything random about a trial is drawn here, before it runs: the
environment's features, the start placement (used at a sequence start and when robots are
repositioned) and every noise sample. The reference core, the batch engine and the ROS 2
simulator all consume these same arrays, which is what makes their results identical.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .config import Config
from .trig import arctangent2, cos_sin

STREAM_EVOLUTION = 0
STREAM_POSTEVALUATION = 1
STREAM_DEMO = 2


def trial_rng(run_seed: int, stream: int, generation: int, sequence: int, trial: int) -> np.random.Generator:
    """Return the Generator of one trial."""
    for name, value in (("run_seed", run_seed), ("stream", stream), ("generation", generation),
                        ("sequence", sequence), ("trial", trial)):
        if int(value) < 0:
            raise ValueError(f"{name} must be >= 0, got {value}")
    entropy = [int(run_seed), int(stream), int(generation), int(sequence), int(trial)]
    return np.random.default_rng(np.random.SeedSequence(entropy))


@dataclass(frozen=True)
class TrialDraws:
    """Everything random about one trial, for R robots."""

    nest_radius: float
    light_x: float
    light_y: float
    phase2_steps: int
    start_poses: np.ndarray   # (R, 3): x, y, heading
    ir_noise: np.ndarray      # (T, R, 8) additive, uniform in [-ir_noise, ir_noise]
    motor_noise: np.ndarray   # (T, R, 2) multiplicative factors minus one

    @property
    def robots(self) -> int:
        return self.start_poses.shape[0]


def squared(x: float) -> float:
    """Return x * x (a product: Python's x ** 2 is the C library's pow)."""
    return x * x


def draw_placement(rng: np.random.Generator, cfg: Config, robots: int, nest_radius: float,
                   light: tuple[float, float] = (0.0, 0.0)) -> np.ndarray:
    """Place robots in distinct random sectors of the nest, heading within ±h of a light.

    The light is the nest light (the centre) or, with `trial.start_heading_towards:
    foraging_light`, the red light at `light`.

    A robot whose spot would overlap an earlier robot's body is redrawn in its sector; if that
    fails 200 times the whole placement is drawn again with a new order of sectors (this only
    happens with crowded nests, e.g. 10-11 robots).
    """
    trial = cfg["trial"]
    body = cfg["robot"]["body_radius_cm"]
    sectors = max(int(trial["nest_sectors"]), robots)
    width = 2.0 * math.pi / sectors
    low, high = trial["start_radius_fraction"]
    half = math.radians(trial["start_heading_half_range_deg"])
    target = light if trial["start_heading_towards"] == "foraging_light" else (0.0, 0.0)
    for _placement in range(100):
        order = rng.permutation(sectors)[:robots]
        poses = np.zeros((robots, 3))
        for r, sector in enumerate(order):
            for _attempt in range(200):
                angle = (sector + rng.uniform()) * width
                radius = nest_radius * rng.uniform(low, high)
                cos_a, sin_a = cos_sin(angle)
                x, y = radius * cos_a, radius * sin_a
                if all(squared(x - poses[q, 0]) + squared(y - poses[q, 1]) >= squared(2.0 * body)
                       for q in range(r)):
                    break
            else:
                break  # this robot found no room: draw the whole placement again
            towards_light = arctangent2(target[1] - y, target[0] - x)
            poses[r] = (x, y, towards_light + rng.uniform(-half, half))
        else:
            return poses
    raise ValueError(f"cannot place {robots} robots without overlap in a nest of radius {nest_radius:.1f} cm")


def draw_trial(rng: np.random.Generator, cfg: Config, robots: int) -> TrialDraws:
    """Draw a trial's environment, placement and noise, always in the same order."""
    world, trial = cfg["world"], cfg["trial"]
    env_rng, place_rng, noise_rng = rng.spawn(3)
    nest_radius = float(env_rng.uniform(*world["nest_radius_range_cm"]))
    distance = float(env_rng.uniform(*world["foraging_light_distance_range_cm"]))
    bearing = float(env_rng.uniform(0.0, 2.0 * math.pi))
    if world["foraging_light_bearing"] == "fixed":
        bearing = 0.0
    low, high = trial["phase2_steps_range"]
    phase2 = int(env_rng.integers(low, high + 1))
    cos_b, sin_b = cos_sin(bearing)
    light_x, light_y = distance * cos_b, distance * sin_b
    poses = draw_placement(place_rng, cfg, robots, nest_radius, (light_x, light_y))
    steps = int(trial["steps"])
    ir = cfg["sensors"]["ir_noise"]
    motor = cfg["robot"]["motor_noise"]
    ir_noise = noise_rng.uniform(-ir, ir, size=(steps, robots, 8)) if ir > 0 else np.zeros((steps, robots, 8))
    motor_noise = (noise_rng.uniform(-motor, motor, size=(steps, robots, 2))
                   if motor > 0 else np.zeros((steps, robots, 2)))
    return TrialDraws(nest_radius, light_x, light_y, phase2, poses, ir_noise, motor_noise)


def sequence_draws(cfg: Config, robots: int, run_seed: int, stream: int, generation: int,
                   sequence: int, trials: int) -> list[TrialDraws]:
    """Return the draws of every trial of one t-sequence."""
    return [draw_trial(trial_rng(run_seed, stream, generation, sequence, v), cfg, robots)
            for v in range(trials)]
