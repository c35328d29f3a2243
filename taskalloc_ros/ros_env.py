"""Process-wide ROS 2 environment defaults (DDS hygiene).

Call :func:`apply_defaults` before ``rclpy`` is imported or initialised (every node and tool
does). It only sets variables that are not set already:

- ``ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST``: nodes discover only nodes on this machine
  (ROS 2's default, SUBNET, announces on the network).
- ``FASTDDS_DEFAULT_PROFILES_FILE``: the project's Fast DDS profile
  (``config/fastdds_localhost.xml``) with fast initial announcements, which removes the
  occasional ~2.6 s discovery delay.

This module must not import rclpy.
"""
import os
from pathlib import Path

PACKAGE = "taskalloc_ros"
PROFILE_NAME = "fastdds_localhost.xml"


def fastdds_profile_path():
    """Return the path of the Fast DDS profile, or None if it cannot be found.

    Looked up in the source tree first (editable / venv install), then in the package's
    share directory (colcon or other ament install).
    """
    candidates = [Path(__file__).resolve().parent.parent / "config" / PROFILE_NAME]
    try:
        from ament_index_python.packages import get_package_share_directory

        candidates.append(Path(get_package_share_directory(PACKAGE)) / "config" / PROFILE_NAME)
    except Exception:  # ament_index_python missing, or package not in the index
        pass
    for prefix in os.environ.get("AMENT_PREFIX_PATH", "").split(os.pathsep):
        if prefix:
            candidates.append(Path(prefix) / "share" / PACKAGE / "config" / PROFILE_NAME)
    for path in candidates:
        if path.is_file():
            return path
    return None


def apply_defaults(environ=None):
    """Set the DDS defaults in ``environ`` (default ``os.environ``) where unset.

    Returns the mapping of the variables this call set.
    """
    env = os.environ if environ is None else environ
    applied = {}
    if not env.get("ROS_AUTOMATIC_DISCOVERY_RANGE"):
        env["ROS_AUTOMATIC_DISCOVERY_RANGE"] = applied["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
    if not env.get("FASTDDS_DEFAULT_PROFILES_FILE"):
        profile = fastdds_profile_path()
        if profile is not None:
            env["FASTDDS_DEFAULT_PROFILES_FILE"] = applied["FASTDDS_DEFAULT_PROFILES_FILE"] = str(profile)
    return applied
