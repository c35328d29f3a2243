"""The verbs of the `taskalloc` command, one module each (see taskalloc_ros/cli.py)."""
