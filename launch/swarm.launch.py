"""The node graph for a full ROS 2 install: `ros2 launch taskalloc_ros swarm.launch.py`.

Starts the simulator, one CTRNN controller per robot (in namespaces robot_0 .. robot_<R-1>) and
the evolution_manager. It is the graph `taskalloc launch` starts from the venv, where `launch`
is not installable. Examples:

    ros2 launch taskalloc_ros swarm.launch.py group:=/path/group.npy sequences:=ABA,BAB
    ros2 launch taskalloc_ros swarm.launch.py controllers:=external
    ros2 launch taskalloc_ros swarm.launch.py mode:=evolve out:=/tmp/run evaluator:=graph
    ros2 launch taskalloc_ros swarm.launch.py group:=/path/group.npy respawn:=false

A node whose process dies is started again after respawn_delay seconds (launch_ros's
`respawn`; defaults: the config's graph.respawn and graph.respawn_delay_s), as `taskalloc
launch` does: the simulator and the controllers whatever their exit; the manager only when a
signal killed it (its own exit ends the launch), and in evolve mode it then resumes its run
(with respawn on, the manager's evolve mode always resumes a run folder holding the same run).
"""
from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument, OpaqueFunction, Shutdown
from launch.substitutions import LaunchConfiguration
from launch_ros.actions import Node

from taskalloc_ros.core.config import load_config

GRAPH = load_config()["graph"]  # the defaults of respawn and respawn_delay

ARGUMENTS = {
    "robots": ("5", "robots R"),
    "controllers": ("ctrnn", "ctrnn, rule_based or external (start none: bring your own)"),
    "mode": ("evaluate", "evaluate (the attached controllers) or evolve"),
    "group": ("", "ctrnn controllers' genotypes: .npy (R, 103) or (103,)"),
    "sequences": ("", "evaluate: comma-separated t-sequences (default: the config's)"),
    "seed": ("0", "run seed of the trials' random streams"),
    "config": ("", "a config overlay file (over default.yaml)"),
    "out": ("", "evolve: the run folder"),
    "evaluator": ("batch", "evolve: graph or batch"),
    "resume": ("false", "evolve: continue the run in `out`"),
    "respawn": (str(GRAPH["respawn"]).lower(), "start a node again when its process dies"),
    "respawn_delay": (str(GRAPH["respawn_delay_s"]), "seconds before a dead node is started again"),
}


def _manager_exited(event, _context):
    """End the launch when the manager exits by itself; one killed by a signal is respawned."""
    if event.returncode is not None and event.returncode >= 0:
        return [Shutdown(reason=f"evolution_manager exited with code {event.returncode}")]
    return None


def _graph(context):
    arg = {name: LaunchConfiguration(name).perform(context) for name in ARGUMENTS}
    robots = int(arg["robots"])
    respawn = {"respawn": arg["respawn"].lower() == "true",
               "respawn_delay": float(arg["respawn_delay"])}
    config = [arg["config"]] if arg["config"] else []
    common = {"config": config} if config else {}
    nodes = [Node(package="taskalloc_ros", executable="simulator", name="simulator",
                  parameters=[{**common, "robots": robots}], **respawn)]
    if arg["controllers"] != "external":
        executable = "controller" if arg["controllers"] == "ctrnn" else "rule_based_controller"
        for r in range(robots):
            params = dict(common)
            if arg["group"] and executable == "controller":
                params["genotype_file"] = arg["group"]
            nodes.append(Node(package="taskalloc_ros", executable=executable,
                              namespace=f"robot_{r}", parameters=[params], **respawn))
    manager = {**common, "robots": robots, "mode": arg["mode"], "seed": int(arg["seed"]),
               "evaluator": arg["evaluator"]}
    if arg["sequences"]:
        manager["sequences"] = arg["sequences"].split(",")
    if arg["out"]:
        manager["out"] = arg["out"]
    if arg["mode"] == "evolve":
        manager["resume"] = arg["resume"].lower() == "true" or respawn["respawn"]
    nodes.append(Node(package="taskalloc_ros", executable="evolution_manager",
                      name="evolution_manager", parameters=[manager], output="screen",
                      on_exit=_manager_exited, **respawn))
    return nodes


def generate_launch_description():
    return LaunchDescription(
        [DeclareLaunchArgument(name, default_value=default, description=text)
         for name, (default, text) in ARGUMENTS.items()] + [OpaqueFunction(function=_graph)])
