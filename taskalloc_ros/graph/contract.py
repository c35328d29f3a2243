"""The topic contract of the node graph: names, the lockstep rules' constants (no rclpy).

Names are relative: the simulator (root namespace) resolves `robot_3/sensors` to
`/robot_3/sensors`; a controller started with `-r __ns:=/robot_3` resolves `sensors` to the
same topic. Nothing here imports rclpy.
"""
import re

# Per-robot topics, relative to the robot's namespace.
SENSORS = "sensors"
WHEELS = "wheels"
# Per-robot services of a controller node, relative to the robot's namespace.
SET_GENOTYPE = "set_genotype"
RESET = "reset"
# Graph-wide topics (relative to the root namespace).
FITNESS = "fitness"
PHASE = "trial/phase"
CLOCK = "/clock"
MARKERS = "world/markers"
PROGRESS = "evolution/progress"
# Simulator services.
SIMULATOR = "simulator"
START_TRIAL = "simulator/start_trial"
RESET_SIMULATOR = "simulator/reset"
PLACE_ROBOTS = "simulator/place_robots"

NAMESPACE_RE = re.compile(r"^/?robot_(\d+)$")


def robot_namespace(robot: int) -> str:
    """Return robot `robot`'s namespace, e.g. 'robot_3'."""
    return f"robot_{int(robot)}"


def robot_topic(robot: int, name: str) -> str:
    """Return a robot topic's name relative to the root namespace, e.g. 'robot_3/sensors'."""
    return f"{robot_namespace(robot)}/{name}"


def robot_id_of(namespace: str) -> int | None:
    """Return the robot id encoded in a namespace ('/robot_3' -> 3), or None."""
    match = NAMESPACE_RE.match(namespace.rstrip("/") or "/")
    return int(match.group(1)) if match else None


def contract_topics(robots: int) -> dict:
    """Return {absolute topic: type name} of the graph with `robots` robots."""
    topics = {}
    for r in range(robots):
        topics[f"/{robot_topic(r, SENSORS)}"] = "taskalloc_msgs/msg/RobotSensors"
        topics[f"/{robot_topic(r, WHEELS)}"] = "taskalloc_msgs/msg/WheelCommand"
    topics.update({
        f"/{FITNESS}": "taskalloc_msgs/msg/TrialFitness",
        f"/{PHASE}": "taskalloc_msgs/msg/TrialPhase",
        CLOCK: "rosgraph_msgs/msg/Clock",
        f"/{MARKERS}": "visualization_msgs/msg/MarkerArray",
    })
    return topics


def sim_time_ns(total_steps: int, cycle_s: float) -> int:
    """Return the simulation time (ns) after `total_steps` cycles since the simulator started."""
    return int(round(total_steps * cycle_s * 1e9))

# The start of the simulator's answer when a trial cannot start because some robot's
# controller is not matched yet (the manager waits and asks again).
WAITING_FOR_CONTROLLERS = "waiting for controllers"
