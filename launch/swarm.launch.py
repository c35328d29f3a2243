"""The node graph for a full ROS 2 install: `ros2 launch taskalloc_ros swarm.launch.py`.

Starts the simulator, one CTRNN controller per robot (in namespaces robot_0 .. robot_<R-1>) and
the evolution_manager. It is the graph `taskalloc launch` starts from the venv, where `launch`
is not installable. Examples:

    ros2 launch taskalloc_ros swarm.launch.py group:=/path/group.npy sequences:=ABA,BAB
    ros2 launch taskalloc_ros swarm.launch.py controllers:=external
    ros2 launch taskalloc_ros swarm.launch.py mode:=evolve out:=/tmp/run evaluator:=graph
"""
from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument, OpaqueFunction, Shutdown
from launch.substitutions import LaunchConfiguration
from launch_ros.actions import Node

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
}


def _graph(context):
    arg = {name: LaunchConfiguration(name).perform(context) for name in ARGUMENTS}
    robots = int(arg["robots"])
    config = [arg["config"]] if arg["config"] else []
    common = {"config": config} if config else {}
    nodes = [Node(package="taskalloc_ros", executable="simulator", name="simulator",
                  parameters=[{**common, "robots": robots}])]
    if arg["controllers"] != "external":
        executable = "controller" if arg["controllers"] == "ctrnn" else "rule_based_controller"
        for r in range(robots):
            params = dict(common)
            if arg["group"] and executable == "controller":
                params["genotype_file"] = arg["group"]
            nodes.append(Node(package="taskalloc_ros", executable=executable,
                              namespace=f"robot_{r}", parameters=[params]))
    manager = {**common, "robots": robots, "mode": arg["mode"], "seed": int(arg["seed"]),
               "evaluator": arg["evaluator"]}
    if arg["sequences"]:
        manager["sequences"] = arg["sequences"].split(",")
    if arg["out"]:
        manager["out"] = arg["out"]
    nodes.append(Node(package="taskalloc_ros", executable="evolution_manager",
                      name="evolution_manager", parameters=[manager], output="screen",
                      on_exit=Shutdown()))
    return nodes


def generate_launch_description():
    return LaunchDescription(
        [DeclareLaunchArgument(name, default_value=default, description=text)
         for name, (default, text) in ARGUMENTS.items()] + [OpaqueFunction(function=_graph)])
