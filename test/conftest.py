"""Shared pytest set-up.

FOUNDATION (issue #2) -- DDS hygiene for the whole test run:
  * each test run gets a ROS_DOMAIN_ID of its own, exported in os.environ so that every
    subprocess inherits it: two test runs on one machine never see each other's nodes.
    The id is derived from the pid and made unique among concurrent runs by holding a lock
    file for the run's lifetime. Set TASKALLOC_TEST_ROS_DOMAIN_ID to force one.
  * the project's Fast DDS profile and ROS_AUTOMATIC_DISCOVERY_RANGE=SYSTEM_DEFAULT, as defaults
    (taskalloc_ros.ros_env), also when pytest is run without the Makefile.
  * the `colcon` marker (slow colcon-build test; deselect with -m "not colcon").
Other sections may be added below; keep this one as it is.
"""
import fcntl
import os
import sys
from pathlib import Path

REPO_ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(REPO_ROOT))  # the source tree, also without `pip install -e .`

# Valid ROS 2 domain ids are 0-101 and 215-232; 0 (everyone's default) is left out.
_DOMAIN_POOL = list(range(1, 102)) + list(range(215, 233))
_domain_lock = None  # held open for the whole run


def _claim_ros_domain_id():
    global _domain_lock
    forced = os.environ.get("TASKALLOC_TEST_ROS_DOMAIN_ID")
    if forced:
        return int(forced)
    lock_dir = Path(os.environ.get("TMPDIR", "/tmp"))
    start = os.getpid() % len(_DOMAIN_POOL)
    for k in range(len(_DOMAIN_POOL)):
        domain = _DOMAIN_POOL[(start + k) % len(_DOMAIN_POOL)]
        f = open(lock_dir / f"taskalloc_ros-test-domain-{domain}.lock", "w")
        try:
            fcntl.flock(f, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            f.close()
            continue
        _domain_lock = f
        return domain
    raise RuntimeError("no free ROS_DOMAIN_ID for this test run")


def pytest_configure(config):
    config.addinivalue_line(
        "markers", "colcon: builds the packages with colcon in a temporary workspace (slow)")
    if not hasattr(config, "workerinput"):  # once per run (xdist workers inherit the env)
        os.environ["ROS_DOMAIN_ID"] = str(_claim_ros_domain_id())
    from taskalloc_ros import ros_env

    ros_env.apply_defaults()


def pytest_report_header(config):
    return (f"ROS_DOMAIN_ID={os.environ.get('ROS_DOMAIN_ID')} "
            f"ROS_AUTOMATIC_DISCOVERY_RANGE={os.environ.get('ROS_AUTOMATIC_DISCOVERY_RANGE')}")
