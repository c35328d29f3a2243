"""ROS 2 nodes of taskalloc_ros (one console script each)."""
from ..graph import stop_signal as _stop_signal

_stop_signal.record_early()  # before the nodes' heavy imports (see stop_signal)
