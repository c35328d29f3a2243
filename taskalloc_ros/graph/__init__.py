"""The ROS 2 node graph's shared helpers: QoS, topic contract, conversions, lockstep, tools.

Modules that need rclpy import it themselves (after `taskalloc_ros.ros_env.apply_defaults()`);
`contract`'s names, `lockstep` and `schedule` are plain Python and testable without ROS.
"""
