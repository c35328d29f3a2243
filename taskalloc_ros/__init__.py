"""taskalloc_ros: Tuci and Raberin's task-allocation swarm experiment on ROS 2."""
__version__ = "0.1.0"
