"""The model's numbers as one immutable record built from config (usable inside numba code)."""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from .config import Config
from .trig import cos_sin, tangent

# Raw sensor channels of one robot, in this order: IR0..IR7, floor, then camera sectors 1..3,
# each (blue, green, red). 18 channels; RobotSensors carries the same values.
RAW_CHANNELS = tuple(
    [f"ir{i}" for i in range(8)]
    + ["floor"]
    + [f"cam{s}_{c}" for s in (1, 2, 3) for c in ("blue", "green", "red")]
)
N_RAW = len(RAW_CHANNELS)
N_IR = 8
FLOOR = 8
CAMERA = 9
N_SENSOR_NEURONS = 11
N_MOTOR = 2
ENV_A = 0
ENV_B = 1
TASK_NONE = 0
TASK_F = 1
TASK_P = 2
TASK_LETTERS = ("", "F", "P")

# Columns of the per-trial output arrays shared by the reference core and the batch engine
OUT_M_EV, OUT_U, OUT_P = 0, 1, 2                        # float outputs (..., 3)
OUT_COLLISIONS, OUT_STEPS_RUN, OUT_EARLY_END = 0, 1, 2  # integer outputs (..., 3)
OUT_S1, OUT_S3, OUT_TASK, OUT_FROZEN = 0, 1, 2, 3       # per-robot outputs (..., 4, R)


# trial.allocation_rule (open point 6) as the integer the compiled code reads
RULE_MAJORITY_ONLY, RULE_WITH_MINORITY, RULE_REST_FREE, RULE_ALL_BY_FLOOR = 0, 1, 2, 3
ALLOCATION_RULES = {"majority_only": RULE_MAJORITY_ONLY,
                    "majority_with_minority": RULE_WITH_MINORITY,
                    "majority_with_minority_rest_free": RULE_REST_FREE,
                    "diagnostic_all_by_floor": RULE_ALL_BY_FLOOR}


def allocation_rule_code(name: str) -> int:
    """Return the integer of a trial.allocation_rule name (the config schema checks the name)."""
    return ALLOCATION_RULES[name]


class WorldParams(NamedTuple):
    """Scalar parameters of world, robot, sensors and trial (plain floats and ints)."""

    body_radius: float
    wheelbase: float
    max_speed: float
    cycle_s: float
    motor_noise: float
    ir_range: float
    ir_cos_aperture: float
    ir_noise: float
    ir_linear: int
    ir_peak: float
    use_ir_table: int
    camera_tan_half: float
    camera_tan_sector: float
    camera_range: float
    foraging_site_radius: float
    arena_limit_radius: float
    floor_env_a: float
    floor_env_b: float
    floor_outside: float
    steps: int
    phase1_steps: int
    visit_steps: int
    max_collisions: int
    penalty_per_collision: float
    penalty_floor: float
    minority_required: int
    frozen_keep_earned: int
    foragers_excused: int
    collision_keeps_turn: int
    ctrnn_dt: float


def world_params(cfg: Config) -> WorldParams:
    """Return the WorldParams of a validated config."""
    robot, sensors, world, trial = cfg["robot"], cfg["sensors"], cfg["world"], cfg["trial"]
    return WorldParams(
        body_radius=float(robot["body_radius_cm"]),
        wheelbase=float(robot["wheelbase_cm"]),
        max_speed=float(robot["max_speed_cm_s"]),
        cycle_s=float(trial["cycle_s"]),
        motor_noise=float(robot["motor_noise"]),
        ir_range=float(sensors["ir_range_cm"]),
        ir_cos_aperture=cos_sin(math.radians(sensors["ir_aperture_deg"]))[0],
        ir_noise=float(sensors["ir_noise"]),
        ir_linear=int(sensors["ir_falloff"] == "linear"),
        ir_peak=float(sensors["ir_peak"]),
        use_ir_table=int(bool(sensors["ir_table_file"])),
        camera_tan_half=tangent(math.radians(sensors["camera_field_deg"]) / 2.0),
        camera_tan_sector=tangent(math.radians(sensors["camera_field_deg"]) / 6.0),
        camera_range=float(world["camera_range_cm"]),
        foraging_site_radius=float(world["foraging_site_radius_cm"]),
        arena_limit_radius=float(world["arena_limit_radius_cm"]),
        floor_env_a=float(world["nest_floor_env_a"]),
        floor_env_b=float(world["nest_floor_env_b"]),
        floor_outside=float(world["floor_outside_nest"]),
        steps=int(trial["steps"]),
        phase1_steps=int(trial["phase1_steps"]),
        visit_steps=int(trial["visit_steps"]),
        max_collisions=int(trial["max_collisions"]),
        penalty_per_collision=float(trial["collision_penalty_per_collision"]),
        penalty_floor=float(trial["collision_penalty_floor"]),
        minority_required=allocation_rule_code(trial["allocation_rule"]),
        frozen_keep_earned=int(trial["frozen_robot_scores"] == "until_frozen"),
        foragers_excused=int(trial["forager_phase3"] == "diagnostic_excused"),
        collision_keeps_turn=int(robot["collision_rule"] == "undo_translation"),
        ctrnn_dt=float(cfg["ctrnn"]["dt"]),
    )


def ir_axes(cfg: Config) -> np.ndarray:
    """Return each IR sensor's axis as a unit vector (cos, sin) in the robot's frame, (8, 2)."""
    angles = [math.radians(float(a)) for a in cfg["sensors"]["ir_angles_deg"]]
    return np.ascontiguousarray([cos_sin(a) for a in angles], dtype=np.float64)


def sensor_neuron_table(cfg: Config) -> tuple[np.ndarray, np.ndarray]:
    """Return (index table (11, k) padded with -1, counts (11,)) for the sensor-neuron means."""
    rows = cfg["sensors"]["sensor_neurons"]
    width = max(len(row) for row in rows)
    table = np.full((len(rows), width), -1, dtype=np.int64)
    counts = np.zeros(len(rows), dtype=np.int64)  # how many channels each neuron averages
    for neuron, row in enumerate(rows):
        if not row:
            raise ValueError(f"sensors.sensor_neurons[{neuron}]: a neuron needs at least one channel")
        for slot, channel in enumerate(row):
            if channel not in RAW_CHANNELS:
                raise ValueError(
                    f"sensors.sensor_neurons[{neuron}]: unknown channel {channel!r} "
                    f"(known: {', '.join(RAW_CHANNELS)})"
                )
            table[neuron, slot] = RAW_CHANNELS.index(channel)
        counts[neuron] = len(row)
    return table, counts
