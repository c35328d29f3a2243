"""Foundation (issue #2): install, interfaces, DDS, packaging metadata, console scripts."""
import importlib.metadata as md
import os
import re
import runpy
import signal
import subprocess
import sys
import time
import uuid
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

from taskalloc_ros.core.config import load_config

REPO = Path(__file__).resolve().parent.parent
VENV_PY = REPO / ".venv" / "bin" / "python"
DIST = "taskalloc_ros"
NODES = ["simulator", "controller", "evolution_manager", "rule_based_controller"]
CONSOLE_SCRIPTS = NODES + ["taskalloc"]

# The field names and types other issues rely on (taskalloc_msgs, issue #2).
EXPECTED_FIELDS = {
    "msg.RobotSensors": {
        "header": "std_msgs/Header", "robot_id": "uint32", "step": "uint32",
        "ir": "double[8]", "floor": "double", "camera": "uint8[9]", "frozen": "boolean"},
    "msg.WheelCommand": {
        "header": "std_msgs/Header", "robot_id": "uint32", "step": "uint32",
        "left": "double", "right": "double"},
    "msg.Genotype": {"robot_id": "uint32", "genes": "sequence<double>"},
    "msg.TrialFitness": {
        "run_seed": "uint64", "generation": "uint32", "group_index": "uint32",
        "sequence_index": "uint32", "trial_index": "uint32", "environment": "string",
        "m_ev": "double", "u": "double", "p": "double", "collisions": "uint32",
        "steps_run": "uint32", "early_end": "boolean", "faulted": "boolean",
        "fault_reason": "string", "steps_in_nest_phase1": "sequence<uint32>",
        "steps_in_nest_phase3": "sequence<uint32>", "task": "sequence<string>",
        "frozen": "sequence<boolean>", "stalled_steps": "sequence<uint32>",
        "rejected_commands": "sequence<uint32>", "request_id": "string", "stream": "uint32",
        "phase2_steps": "uint32", "clamped_commands": "sequence<uint32>"},
    "msg.TrialPhase": {
        "header": "std_msgs/Header", "step": "uint32", "sequence_index": "uint32",
        "trial_index": "uint32", "environment": "string", "phase": "uint8",
        "green_light": "boolean", "red_light": "boolean"},
    "msg.EvolutionProgress": {
        "condition": "string", "run_seed": "uint64", "generation": "uint32",
        "best_m_bar": "double", "best_l_bar": "double", "mean_m_bar": "double",
        "mean_l_bar": "double", "pareto_front_size": "uint32"},
    "srv.SetGenotype.Request": {"robot_id": "uint32", "genes": "sequence<double>"},
    "srv.SetGenotype.Response": {"accepted": "boolean", "reason": "string"},
    "srv.Trigger.Request": {},
    "srv.Trigger.Response": {"success": "boolean", "message": "string"},
}


def _clean_env(**extra):
    """An environment with nothing ROS-related sourced."""
    env = {"PATH": "/usr/bin:/bin", "HOME": os.environ.get("HOME", "/root"),
           "ROS_DOMAIN_ID": os.environ["ROS_DOMAIN_ID"]}
    env.update(extra)
    return env


def test_interfaces_import_in_venv_with_nothing_sourced():
    assert VENV_PY.exists(), "run `make setup` first"
    code = ("from taskalloc_msgs.msg import RobotSensors, WheelCommand, Genotype, "
            "TrialFitness, TrialPhase, EvolutionProgress\n"
            "from taskalloc_msgs.srv import SetGenotype, Trigger\n"
            "print(RobotSensors().ir.dtype)")
    r = subprocess.run([str(VENV_PY), "-c", code], env=_clean_env(), cwd="/",
                       capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip() == "float64"


def _interface(path):
    import importlib

    kind, name, *part = path.split(".")
    cls = getattr(importlib.import_module(f"taskalloc_msgs.{kind}"), name)
    return getattr(cls, part[0]) if part else cls


@pytest.mark.parametrize("path", sorted(EXPECTED_FIELDS))
def test_interface_fields_keep_their_names_and_types(path):
    assert _interface(path).get_fields_and_field_types() == EXPECTED_FIELDS[path]


def shared_memory_segments():
    """Return the names of Fast DDS's shared-memory segments on this machine."""
    shm = Path("/dev/shm")
    return {p.name for p in shm.glob("fastrtps_*")} if shm.is_dir() else set()


def test_message_published_in_one_process_is_received_in_another():
    """...over the loopback interface only, and without shared memory (the project's profile)."""
    topic = f"/foundation_test_{uuid.uuid4().hex[:8]}"
    peer = str(Path(__file__).with_name("dds_peer.py"))
    env = dict(os.environ)
    assert env["ROS_AUTOMATIC_DISCOVERY_RANGE"] == "SYSTEM_DEFAULT"
    segments_before = shared_memory_segments()
    listener = subprocess.Popen([sys.executable, peer, "listener", topic], env=env,
                                stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    talker = subprocess.Popen([sys.executable, peer, "talker", topic], env=env,
                              stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    try:
        l_out, _ = listener.communicate(timeout=40)
        t_out, _ = talker.communicate(timeout=40)
    finally:
        for p in (listener, talker):
            if p.poll() is None:
                p.kill()
                p.wait()
    assert listener.returncode == 0, l_out
    assert "RECEIVED" in l_out and "fields_ok=True" in l_out, l_out
    assert talker.returncode == 0, t_out
    assert "UDP_ADDRESSES=127.0.0.1\n" in l_out, l_out     # bound to the loopback only
    assert not shared_memory_segments() - segments_before   # no shared-memory transport


def test_each_test_run_has_its_own_ros_domain_id():
    domain = int(os.environ["ROS_DOMAIN_ID"])
    assert domain != 0
    assert 0 <= domain <= 101 or 215 <= domain <= 232


def test_ros_env_confines_to_localhost_and_points_at_fastdds_profile(monkeypatch):
    from taskalloc_ros import ros_env

    env = {}
    ros_env.apply_defaults(env)
    # the profile applied as it is (it confines to the loopback itself)
    assert env["ROS_AUTOMATIC_DISCOVERY_RANGE"] == "SYSTEM_DEFAULT"
    profile = Path(env["FASTDDS_DEFAULT_PROFILES_FILE"])
    assert profile.is_file() and profile.name == "fastdds_localhost.xml"
    # Fast DDS 2.14 (Jazzy) reads FASTRTPS_DEFAULT_PROFILES_FILE only
    assert env["FASTRTPS_DEFAULT_PROFILES_FILE"] == str(profile)
    # values already set are kept (and one given profile is passed on under both names)
    env = {"ROS_AUTOMATIC_DISCOVERY_RANGE": "SUBNET", "FASTDDS_DEFAULT_PROFILES_FILE": "/x.xml"}
    assert ros_env.apply_defaults(env) == {"FASTRTPS_DEFAULT_PROFILES_FILE": "/x.xml"}
    assert env == {"ROS_AUTOMATIC_DISCOVERY_RANGE": "SUBNET",
                   "FASTDDS_DEFAULT_PROFILES_FILE": "/x.xml",
                   "FASTRTPS_DEFAULT_PROFILES_FILE": "/x.xml"}
    # no profile to be found: ROS 2's own LOCALHOST range confines the nodes
    monkeypatch.setattr(ros_env, "fastdds_profile_path", lambda: None)
    env = {}
    assert ros_env.apply_defaults(env) == {"ROS_AUTOMATIC_DISCOVERY_RANGE": "LOCALHOST"}


def test_fastdds_profile_has_fast_announcements():
    ns = {"d": "http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles"}
    root = ET.parse(REPO / "config" / "fastdds_localhost.xml").getroot()
    part = root.find("d:profiles/d:participant", ns)
    assert part.get("is_default_profile") == "true"
    disc = part.find("d:rtps/d:builtin/d:discovery_config", ns)
    assert disc.findtext("d:initialAnnouncements/d:count", namespaces=ns) == "20"
    assert disc.findtext("d:initialAnnouncements/d:period/d:nanosec", namespaces=ns) == "50000000"
    assert disc.findtext("d:leaseAnnouncement/d:nanosec", namespaces=ns) == "150000000"
    # a participant that dies without a word leaves the graph within 0.6 s
    assert disc.findtext("d:leaseDuration/d:sec", namespaces=ns) == "0"
    assert disc.findtext("d:leaseDuration/d:nanosec", namespaces=ns) == "600000000"
    # one UDP transport on the loopback, and no built-in (shared-memory) transport
    assert part.findtext("d:rtps/d:useBuiltinTransports", namespaces=ns) == "false"
    used = part.findtext("d:rtps/d:userTransports/d:transport_id", namespaces=ns)
    transport = next(t for t in root.find("d:profiles/d:transport_descriptors", ns)
                     if t.findtext("d:transport_id", namespaces=ns) == used)
    assert transport.findtext("d:type", namespaces=ns) == "UDPv4"
    assert transport.findtext("d:interfaceWhiteList/d:address", namespaces=ns) == "127.0.0.1"


# ---------------------------------------------------------------------------- packaging
def _package_xml():
    root = ET.parse(REPO / "package.xml").getroot()
    deps = {e.tag: [] for e in root}
    for e in root:
        deps[e.tag].append((e.text or "").strip())
    return root, deps


def _setup_py():
    """Run setup.py with setuptools.setup() captured: its keyword arguments and globals."""
    import setuptools

    captured = {}
    real = setuptools.setup
    setuptools.setup = lambda **kw: captured.update(kw)
    try:
        g = runpy.run_path(str(REPO / "setup.py"), run_name="__setup_probe__")
    finally:
        setuptools.setup = real
    return captured, g


def _req_name(req):
    return re.split(r"[\s\[<>=!~;]", req, maxsplit=1)[0].lower()


def test_package_xml_and_setup_py_agree_on_name_version_and_dependencies():
    root, deps = _package_xml()
    kw, g = _setup_py()
    assert root.get("format") == "3"
    assert root.findtext("export/build_type") == "ament_python"
    assert kw["name"] == root.findtext("name") == DIST
    assert kw["version"] == root.findtext("version").strip() == "0.1.0"
    import taskalloc_ros

    assert taskalloc_ros.__version__ == kw["version"]

    exec_deps = set(deps.get("exec_depend", []) + deps.get("depend", []))
    rosdep_of = g["PYTHON_DEPENDENCIES"]
    assert {_req_name(r) for r in kw["install_requires"]} == set(rosdep_of)
    # every python3-* key in package.xml is a pip requirement, and vice versa
    assert {k for k in exec_deps if k.startswith("python3-")} == \
        {k for k in rosdep_of.values() if k}
    # the ROS dependencies are exactly these
    assert {k for k in exec_deps if not k.startswith("python3-")} == {
        "rclpy", "std_msgs", "builtin_interfaces", "rosgraph_msgs", "rcl_interfaces", "visualization_msgs",
        "geometry_msgs", "taskalloc_msgs"}
    assert "python3-pytest" in deps.get("test_depend", [])
    assert "pytest" in kw["extras_require"]["test"]
    # ... and each ROS dependency is installed by `make setup` (pinned wheel or msg_defs)
    ros_reqs = (REPO / "requirements" / "ros2-jazzy.txt").read_text()
    for dep in exec_deps - {"taskalloc_msgs"}:
        if not dep.startswith("python3-"):
            assert "ros-" + dep.replace("_", "-") in ros_reqs, dep
    msg_root = ET.parse(REPO / "msg_defs" / "package.xml").getroot()
    assert msg_root.findtext("name") == "taskalloc_msgs"
    assert msg_root.findtext("member_of_group") == "rosidl_interface_packages"

    # the installed distribution's metadata is the same (the editable install is current)
    dist = md.distribution(DIST)
    assert dist.version == kw["version"]
    installed = {_req_name(r) for r in (dist.requires or []) if "extra ==" not in r}
    assert installed == set(rosdep_of)


def test_setup_py_installs_what_ament_python_needs():
    kw, _ = _setup_py()
    data = dict(kw["data_files"])
    assert data["share/ament_index/resource_index/packages"] == ["resource/taskalloc_ros"]
    assert (REPO / "resource" / "taskalloc_ros").is_file()
    assert data["share/taskalloc_ros"] == ["package.xml"]
    assert "config/fastdds_localhost.xml" in data["share/taskalloc_ros/config"]
    import configparser

    cfg = configparser.ConfigParser()
    cfg.read(REPO / "setup.cfg")
    assert cfg["develop"]["script_dir"] == "$base/lib/taskalloc_ros"
    assert cfg["install"]["install_scripts"] == "$base/lib/taskalloc_ros"


def test_every_console_script_resolves_to_a_callable():
    eps = [ep for ep in md.distribution(DIST).entry_points if ep.group == "console_scripts"]
    assert sorted(ep.name for ep in eps) == sorted(CONSOLE_SCRIPTS)
    failures = {}
    for ep in eps:
        try:
            assert callable(ep.load())
        except Exception as exc:  # report them all
            failures[ep.name] = f"{ep.value}: {exc!r}"
    assert not failures, failures


def test_console_scripts_are_on_the_venv_path():
    # setup.cfg's ament_python script_dir must not divert pip's scripts from .venv/bin
    bindir = Path(sys.executable).parent
    for name in CONSOLE_SCRIPTS:
        assert os.access(bindir / name, os.X_OK), bindir / name


@pytest.mark.parametrize("node", NODES)
def test_node_main_starts_a_node_with_its_name_and_shuts_down_cleanly(node):
    code = f"""
import threading, rclpy
from rclpy.node import Node
import taskalloc_ros.nodes.{node} as mod
orig = Node.__init__
names = []
def spy(self, name, *a, **k):
    orig(self, name, *a, **k); names.append(name)
    threading.Timer(0.3, rclpy.shutdown).start()   # an external shutdown
Node.__init__ = spy
rc = mod.main([])
print("NAME", names[0], "RC", rc)
"""
    # On a fresh machine the simulator compiles its step functions at start (numba, about a
    # minute on 2 loaded cores; shut down meanwhile, it still finishes the compile first)
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    assert f"NAME {node} RC 0" in r.stdout, r.stdout + r.stderr


def test_a_ctrl_c_swallowed_during_a_nodes_imports_still_stops_it():
    # An extension module being imported (numpy.random's, seen in the stress test of
    # taskalloc_ros.graph.stop_signal) can swallow the KeyboardInterrupt of a Ctrl-C; the
    # node must not then start and spin on, deaf to it. Here the swallowing is done by hand.
    code = """
import signal
signal.signal(signal.SIGINT, signal.default_int_handler)  # as from a terminal, even if this
import taskalloc_ros.nodes                                # test runs with Ctrl-C ignored
from taskalloc_ros.graph.stop_signal import stopping
try:
    signal.raise_signal(signal.SIGINT)
except KeyboardInterrupt:
    pass  # swallowed, as an extension module's import may do
print("FLAG", stopping())
from rclpy.node import Node
built = []
Node.__init__ = lambda self, *a, **k: built.append(1)
import taskalloc_ros.nodes.rule_based_controller as mod
print("RC", mod.main([]), "BUILT", len(built))
"""
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    assert "FLAG True" in r.stdout and "RC 0 BUILT 0" in r.stdout, r.stdout + r.stderr


def _stuck_node_after_ctrl_c(code, started, grace, *, code_is=0, says=None, stack="<lambda>"):
    p = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True)
    lines = []
    for line in p.stderr:          # wait until it spins
        lines.append(line)
        if started in line:
            break
    start = time.monotonic()
    p.send_signal(signal.SIGINT)
    try:
        rest = p.communicate(timeout=grace + 30)[1]
    finally:
        p.kill()                   # a node that outlived the test must not outlive it further
    took = time.monotonic() - start
    says = says or f"still running {grace:g} s after the stop signal"
    assert p.returncode == code_is, "".join(lines) + rest
    assert says in rest, "".join(lines) + rest
    assert stack in rest and took >= grace                 # its stack, printed after the grace


def test_a_node_stuck_after_ctrl_c_exits_after_the_grace_period_with_its_stacks():
    # The last resort of graph/stop_signal.watch: here the node's spin loop is made deaf by
    # hand (a sleep that the stop flag does not end); the process must still end, and say why.
    code = """
import time
from taskalloc_ros.graph import runtime
runtime.spin_forever = lambda executor, context=None: time.sleep(120)
import taskalloc_ros.nodes.rule_based_controller as mod
mod.main([])
"""
    _stuck_node_after_ctrl_c(code, "rule_based_controller started",
                             load_config()["graph"]["stop_grace_s"])


def test_a_node_whose_clean_up_holds_the_gil_is_ended_by_the_backstop():
    # CI, full suite: a controller hung in rclpy's destroy_node after Ctrl-C, holding the GIL,
    # so the stop watch's Python thread could not wake from its sleep. Here the clean-up holds
    # the GIL by hand (libc's sleep through ctypes.PyDLL, which keeps it); faulthandler's
    # watchdog must still end the process, graph.stop_backstop_s after the grace, code 1.
    code = """
import ctypes
from rclpy.node import Node
def destroy_holding_the_gil(self):
    while True:
        ctypes.PyDLL(None).sleep(120)
Node.destroy_node = destroy_holding_the_gil
import taskalloc_ros.nodes.rule_based_controller as mod
mod.main([])
"""
    graph = load_config()["graph"]
    wait = graph["stop_grace_s"] + graph["stop_backstop_s"]
    _stuck_node_after_ctrl_c(code, "rule_based_controller started", wait, code_is=1,
                             says="Timeout (", stack="destroy_holding_the_gil")


def test_a_nodes_config_overlay_sets_its_stop_grace(tmp_path):
    # graph.stop_grace_s flows from the node's own config (its `config` overlays), not only
    # from default.yaml: a controller given an overlay waits the overlay's grace.
    grace = load_config()["graph"]["stop_grace_s"] / 4
    overlay = tmp_path / "grace.yaml"
    overlay.write_text(f"graph: {{stop_grace_s: {grace}, compiled: false}}\n")
    code = f"""
import time
from taskalloc_ros.graph import runtime
runtime.spin_forever = lambda executor, context=None: time.sleep(120)
import taskalloc_ros.nodes.controller as mod
mod.main(["--ros-args", "-p", "config:=['{overlay}']"])
"""
    _stuck_node_after_ctrl_c(code, "controller started", grace)
