"""Foundation (issue #2): both packages build with colcon, as in a ROS 2 Jazzy workspace.

colcon (from PyPI, in .venv) builds a temporary workspace against the venv's ROS prefix
(AMENT_PREFIX_PATH=$VIRTUAL_ENV), and the node executables must land where
`ros2 run taskalloc_ros <node>` looks: install/taskalloc_ros/lib/taskalloc_ros/<node>.
Deselect with -m "not colcon".
"""
import os
import shutil
import subprocess
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parent.parent
VENV = REPO / ".venv"
NODES = ["simulator", "controller", "evolution_manager", "rule_based_controller"]
IGNORE = shutil.ignore_patterns(".venv", ".git", "build", "install", "log", "runs", "results",
                                "*.egg-info", "__pycache__", ".pytest_cache", "*.lock")


@pytest.fixture(scope="module")
def colcon_ws(tmp_path_factory):
    ws = tmp_path_factory.mktemp("colcon_ws")
    src = ws / "src" / "taskalloc_ros"
    shutil.copytree(REPO, src, ignore=IGNORE)
    env = dict(os.environ)
    env.update({
        "VIRTUAL_ENV": str(VENV),
        "PATH": f"{VENV / 'bin'}:{env.get('PATH', '/usr/bin:/bin')}",
        "AMENT_PREFIX_PATH": str(VENV),
        "CMAKE_PREFIX_PATH": str(VENV),
        "COLCON_HOME": str(ws / ".colcon"),
        "PYTHONDONTWRITEBYTECODE": "1",
    })
    # msg_defs is nested inside the taskalloc_ros package, and colcon does not descend into
    # a package, so both base paths are named (as the README tells ROS users to).
    cmd = [str(VENV / "bin" / "colcon"), "build",
           "--base-paths", "src/taskalloc_ros", "src/taskalloc_ros/msg_defs",
           "--event-handlers", "console_cohesion+",
           "--cmake-args", f"-DPython3_EXECUTABLE={VENV / 'bin' / 'python'}",
           "-DBUILD_TESTING=OFF"]
    r = subprocess.run(cmd, cwd=ws, env=env, capture_output=True, text=True, timeout=420)
    return ws, env, r


@pytest.mark.colcon
def test_colcon_build_of_both_packages_succeeds(colcon_ws):
    ws, _, r = colcon_ws
    assert r.returncode == 0, r.stdout[-6000:] + r.stderr[-3000:]
    assert "2 packages finished" in r.stdout + r.stderr, r.stdout[-3000:]
    assert (ws / "install" / "taskalloc_msgs" / "share" / "taskalloc_msgs").is_dir()
    assert (ws / "install" / "taskalloc_ros" / "share" / "taskalloc_ros" / "package.xml").is_file()
    assert (ws / "install" / "taskalloc_ros" / "share" / "ament_index" / "resource_index"
            / "packages" / "taskalloc_ros").is_file()
    assert (ws / "install" / "taskalloc_ros" / "share" / "taskalloc_ros" / "config"
            / "fastdds_localhost.xml").is_file()


@pytest.mark.colcon
@pytest.mark.parametrize("node", NODES)
def test_colcon_installs_node_executables_where_ros2_run_looks(colcon_ws, node):
    ws, _, r = colcon_ws
    assert r.returncode == 0, "colcon build failed"
    exe = ws / "install" / "taskalloc_ros" / "lib" / "taskalloc_ros" / node
    assert exe.is_file() and os.access(exe, os.X_OK), sorted(exe.parent.glob("*"))


def _sourced(ws, env, script, timeout=60):
    return subprocess.run(["bash", "-c", f"source install/setup.bash && {script}"], cwd=ws,
                          env=env, capture_output=True, text=True, timeout=timeout)


@pytest.mark.colcon
def test_colcon_install_imports_its_interfaces_when_sourced(colcon_ws):
    ws, env, r = colcon_ws
    assert r.returncode == 0, "colcon build failed"
    res = _sourced(ws, env, "python -c 'import taskalloc_msgs.msg as m, taskalloc_ros.nodes.simulator as s; "
                            "print(m.__file__); print(s.__file__)'")
    assert res.returncode == 0, res.stderr
    msg_file, node_file = res.stdout.split()
    assert msg_file.startswith(str(ws / "install" / "taskalloc_msgs")), msg_file
    assert node_file.startswith(str(ws / "install" / "taskalloc_ros")), node_file


@pytest.mark.colcon
def test_colcon_installed_node_runs_and_stops_on_sigint(colcon_ws):
    ws, env, r = colcon_ws
    assert r.returncode == 0, "colcon build failed"
    # The node may first compile (or load) its numba step functions: wait until it says it has
    # started, then send SIGINT as Ctrl-C would.
    script = ("true; install/taskalloc_ros/lib/taskalloc_ros/simulator > node.log 2>&1 & pid=$!; "
              "for i in $(seq 1 360); do grep -q 'simulator started' node.log && break; "
              "kill -0 $pid 2>/dev/null || break; sleep 0.5; done; "
              "kill -INT $pid; wait $pid; echo rc=$?; cat node.log")
    res = _sourced(ws, env, script, timeout=240)
    out = res.stdout + res.stderr
    assert "simulator started" in out, out
    assert "Traceback" not in out, out
    assert "rc=0" in out or "rc=130" in out, out  # ended by the SIGINT, cleanly
