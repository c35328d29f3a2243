"""ROS 2 nodes of taskalloc_ros (one console script each)."""
