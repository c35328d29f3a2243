"""Process-wide ROS 2 environment defaults (DDS hygiene).

Call :func:`apply_defaults` before ``rclpy`` is imported or initialised (every node and tool
does). It only sets variables that are not set already:

- ``FASTRTPS_DEFAULT_PROFILES_FILE`` (the name Fast DDS 2.x, Jazzy's, reads) and
  ``FASTDDS_DEFAULT_PROFILES_FILE`` (Fast DDS 3.x): the project's Fast DDS profile
  (``config/fastdds_localhost.xml``): one UDP transport on the loopback interface, no shared
  memory (which does not recover from a SIGKILLed node), fast initial announcements, which
  remove the occasional ~2.6 s discovery delay, and a 0.6 s participant lease, so that a node
  killed without a word leaves the graph within a second.
- ``ROS_AUTOMATIC_DISCOVERY_RANGE=SYSTEM_DEFAULT`` with that profile, so that ROS 2 applies
  the profile as it is: nodes discover only nodes on this machine, through the profile's
  loopback transport (ROS 2's LOCALHOST range would add a shared-memory transport of its
  own). Without a profile: ``LOCALHOST`` (ROS 2's default, SUBNET, announces on the network).

This module must not import rclpy.
"""
import os
from pathlib import Path

PACKAGE = "taskalloc_ros"
PROFILE_NAME = "fastdds_localhost.xml"
# Fast DDS 2.x (ROS 2 Jazzy) reads the first name, Fast DDS 3.x the second.
PROFILE_VARIABLES = ("FASTRTPS_DEFAULT_PROFILES_FILE", "FASTDDS_DEFAULT_PROFILES_FILE")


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
    given = next((env[name] for name in PROFILE_VARIABLES if env.get(name)), None)
    profile = given or fastdds_profile_path()
    if profile is not None:
        for name in PROFILE_VARIABLES:  # one profile under both names
            if not env.get(name):
                env[name] = applied[name] = str(profile)
    if not env.get("ROS_AUTOMATIC_DISCOVERY_RANGE"):
        env["ROS_AUTOMATIC_DISCOVERY_RANGE"] = applied["ROS_AUTOMATIC_DISCOVERY_RANGE"] = (
            "LOCALHOST" if profile is None else "SYSTEM_DEFAULT")
    return applied
