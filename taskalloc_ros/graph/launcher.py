"""Process management for the graph: start nodes as processes (or in one), stop them cleanly.

`ros2 launch` is not installable from PyPI, so `taskalloc launch` (and the tests, the
benchmark and `replay_group`) start the same graph as launch/swarm.launch.py with this
module: each node is `python -m taskalloc_ros.nodes.<node> --ros-args ...` with a
parameters file. With `respawn` (graph.respawn) a node whose process dies is started again
after graph.respawn_delay_s, as launch_ros does with `respawn=True`: the simulator and the
controllers whatever their exit, the manager only when a signal killed it (then with its
`respawn_params`, e.g. resume=true). Stopping sends SIGINT (the nodes shut down cleanly), then
SIGTERM, then SIGKILL to whatever is left. No rclpy import at module level.
"""
from __future__ import annotations

import os
import signal
import subprocess
import sys
import tempfile
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path

import yaml

from .contract import robot_namespace


@dataclass
class NodeSpec:
    """One node to start: its module (taskalloc_ros.nodes.<node>), namespace and parameters."""

    label: str
    node: str
    namespace: str = ""
    params: dict = field(default_factory=dict)
    # A node whose own exit ends its job (the manager): respawned only when a signal killed it.
    finishes: bool = False
    # Parameters added when the node is started again (the manager: resume its run).
    respawn_params: dict = field(default_factory=dict)

    def respawned(self) -> "NodeSpec":
        """Return the spec a respawn starts (the respawn parameters added)."""
        return NodeSpec(self.label, self.node, self.namespace,
                        {**self.params, **self.respawn_params}, self.finishes,
                        self.respawn_params)


def should_respawn(spec: NodeSpec, returncode: int) -> bool:
    """Return whether a node that exited with `returncode` is started again."""
    return returncode < 0 if spec.finishes else True


def exit_text(returncode: int) -> str:
    """Return how a process ended, in words ('killed by SIGKILL', 'exit code 1')."""
    if returncode < 0:
        try:
            return f"killed by {signal.Signals(-returncode).name}"
        except ValueError:
            return f"killed by signal {-returncode}"
    return f"exit code {returncode}"


def graph_specs(*, robots: int, config_file: str, controllers: str = "ctrnn",
                manager: dict | None = None, group_file: str = "",
                simulator: dict | None = None) -> list[NodeSpec]:
    """Return the graph's nodes: simulator, one controller per robot (ctrnn), the manager."""
    common = {"config": [config_file], "robots": robots}
    specs = [NodeSpec("simulator", "simulator", params={**common, **(simulator or {})})]
    if controllers in ("ctrnn", "rule_based"):
        node = "controller" if controllers == "ctrnn" else "rule_based_controller"
        for r in range(robots):
            params = {"config": [config_file]}
            if group_file and controllers == "ctrnn":
                params["genotype_file"] = group_file
            specs.append(NodeSpec(robot_namespace(r), node, f"/{robot_namespace(r)}", params))
    elif controllers != "external":
        raise ValueError(f"controllers must be ctrnn, rule_based or external, got {controllers!r}")
    if manager is not None:
        resume = {"resume": True} if manager.get("mode") == "evolve" else {}
        specs.append(NodeSpec("evolution_manager", "evolution_manager",
                              params={**common, **manager}, finishes=True,
                              respawn_params=resume))
    return specs


def node_command(spec: NodeSpec, params_file: str) -> list[str]:
    """Return the command line that runs one node."""
    cmd = [sys.executable, "-m", f"taskalloc_ros.nodes.{spec.node}", "--ros-args",
           "--params-file", params_file]
    if spec.namespace:
        cmd += ["-r", f"__ns:={spec.namespace}"]
    return cmd


def write_params(spec: NodeSpec, folder: Path) -> str:
    """Write a node's parameters file (the /** wildcard) and return its path."""
    path = folder / f"{spec.label}.params.yaml"
    path.write_text(yaml.safe_dump({"/**": {"ros__parameters": spec.params}}), encoding="utf-8")
    return str(path)


class ProcessGraph:
    """Nodes running as child processes (a context manager that stops them all on exit).

    With respawn=True a supervisor thread starts a node again `respawn_delay_s` after its
    process died (see should_respawn), logging both on stderr; `events` lists every death and
    respawn ({"node", "event", "pid", "exit", "time"}).
    """

    def __init__(self, folder: str | Path | None = None, *, log_dir: str | Path | None = None,
                 env: dict | None = None, respawn: bool = False, respawn_delay_s: float = 1.0,
                 name: str = "graph"):
        self._tmp = None if folder else tempfile.TemporaryDirectory(prefix="taskalloc-graph-")
        self.folder = Path(folder or self._tmp.name)
        self.folder.mkdir(parents=True, exist_ok=True)
        self.log_dir = Path(log_dir) if log_dir else None
        self.env = dict(os.environ if env is None else env)
        self.procs: dict[str, subprocess.Popen] = {}
        self.specs: dict[str, NodeSpec] = {}
        self.respawn, self.respawn_delay_s, self.name = bool(respawn), float(respawn_delay_s), name
        self.events: list[dict] = []
        self.exited: dict[str, int] = {}       # nodes that ended for good: their exit code
        self._due: dict[str, float] = {}       # nodes waiting for their respawn: when
        self._lock = threading.RLock()
        self._stopping = threading.Event()
        self._supervisor: threading.Thread | None = None

    def log(self, text: str) -> None:
        print(f"[{self.name}] {text}", file=sys.stderr, flush=True)

    def start(self, spec: NodeSpec) -> subprocess.Popen:
        """Start one node (in a session of its own: Ctrl-C reaches it through `stop`)."""
        out = None
        if self.log_dir is not None:
            self.log_dir.mkdir(parents=True, exist_ok=True)
            out = open(self.log_dir / f"{spec.label}.log", "ab")
        with self._lock:
            proc = subprocess.Popen(node_command(spec, write_params(spec, self.folder)),
                                    env=self.env, stdout=out,
                                    stderr=subprocess.STDOUT if out else None,
                                    start_new_session=True)
            self.procs[spec.label], self.specs[spec.label] = proc, spec
            self.exited.pop(spec.label, None)
        if out is not None:
            out.close()
        if self.respawn and self._supervisor is None:
            self._supervisor = threading.Thread(target=self._supervise, daemon=True,
                                                name=f"{self.name}-supervisor")
            self._supervisor.start()
        return proc

    def start_all(self, specs) -> None:
        warm_up_compiled()  # compile once here: the nodes then load numba's cache
        for spec in specs:
            self.start(spec)

    def restart(self, label: str) -> subprocess.Popen:
        """Start a node again with the same parameters (after it died or was stopped)."""
        return self.start(self.specs[label])

    def kill(self, label: str, sig: int = signal.SIGKILL) -> int:
        """Send a signal to one node (SIGKILL: it dies without a word, as in a crash).

        Returns the pid signalled.
        """
        with self._lock:
            proc = self.procs[label]
        if proc.poll() is None:
            proc.send_signal(sig)
            if sig == signal.SIGKILL:
                proc.wait()
        return proc.pid

    def wait(self, label: str, timeout: float | None = None) -> int:
        return self.procs[label].wait(timeout)

    def exit_code(self, label: str) -> int | None:
        """Return the exit code of a node that ended for good (None: running or respawning)."""
        with self._lock:
            if not self.respawn:
                return self.procs[label].poll()
            return self.exited.get(label)

    def alive(self, label: str) -> bool:
        with self._lock:
            return self.procs[label].poll() is None

    def rss_kib(self) -> dict[str, int]:
        """Return each running node's resident memory (KiB, from /proc; Linux)."""
        out = {}
        with self._lock:
            procs = dict(self.procs)
        for label, proc in procs.items():
            try:
                with open(f"/proc/{proc.pid}/status", encoding="ascii") as f:
                    out[label] = next(int(line.split()[1]) for line in f
                                      if line.startswith("VmRSS:"))
            except (OSError, StopIteration, ValueError):
                pass
        return out

    def _supervise(self) -> None:
        while not self._stopping.wait(0.05):
            with self._lock:
                self._supervise_once(time.monotonic())

    def _supervise_once(self, now: float) -> None:
        for label, proc in list(self.procs.items()):
            code = proc.poll()
            if code is None or label in self.exited or label in self._due:
                continue
            spec = self.specs[label]
            event = {"node": label, "event": "died", "pid": proc.pid,
                     "exit": exit_text(code), "time": time.time()}
            self.events.append(event)
            if should_respawn(spec, code):
                self._due[label] = now + self.respawn_delay_s
                self.log(f"{label} (pid {proc.pid}) died ({event['exit']}); "
                         f"respawning in {self.respawn_delay_s:g} s")
            else:
                self.exited[label] = code
        for label, due in list(self._due.items()):
            if now >= due and not self._stopping.is_set():
                del self._due[label]
                old = self.procs[label].pid
                proc = self.start(self.specs[label].respawned())
                self.events.append({"node": label, "event": "respawned", "pid": proc.pid,
                                    "exit": "", "time": time.time()})
                self.log(f"{label} respawned (pid {proc.pid}, was {old})")

    def stop_all(self, grace_s: float = 5.0) -> dict:
        """Stop every node: SIGINT, then SIGTERM, then SIGKILL; return {label: exit code}."""
        self._stopping.set()
        if self._supervisor is not None and self._supervisor is not threading.current_thread():
            self._supervisor.join()
        steps = ((signal.SIGINT, grace_s), (signal.SIGTERM, 2.0), (signal.SIGKILL, 2.0))
        for sig, wait_s in steps:
            alive = [p for p in self.procs.values() if p.poll() is None]
            for proc in alive:
                try:
                    os.killpg(proc.pid, sig)
                except ProcessLookupError:
                    pass
            deadline = time.monotonic() + wait_s
            for proc in alive:
                try:
                    proc.wait(max(0.0, deadline - time.monotonic()))
                except subprocess.TimeoutExpired:
                    pass
        return {label: p.returncode for label, p in self.procs.items()}

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.stop_all()
        if self._tmp is not None:
            self._tmp.cleanup()


def warm_up_compiled() -> None:
    """Compile (or load from numba's cache) the step functions the nodes use."""
    from .compiled import warm_up

    warm_up()


def write_config(cfg, folder: str | Path) -> str:
    """Write the resolved config as one overlay file the nodes load; return its path."""
    path = Path(folder) / "config.yaml"
    path.write_text(cfg.dump_yaml(), encoding="utf-8")
    return str(path)


class _Interrupted(Exception):
    pass


def run_launch(specs, *, folder=None, wait_for: str = "evolution_manager",
               log_dir=None, respawn: bool = False, respawn_delay_s: float = 1.0) -> int:
    """Start the nodes; wait for `wait_for` to end (or Ctrl-C / SIGTERM); stop every node.

    With respawn, a node that dies is started again (ProcessGraph); `wait_for` ends when it
    exits by itself, or dies while respawn is off. Returns its exit code (128 + the signal's
    number when a signal killed it; 130 after Ctrl-C).
    """
    def on_signal(_sig, _frame):
        raise _Interrupted()

    # Both handled explicitly: a launcher started in the background of a non-interactive shell
    # inherits an ignored SIGINT, and Ctrl-C must still stop it.
    previous = {sig: signal.signal(sig, on_signal) for sig in (signal.SIGINT, signal.SIGTERM)}
    code = 0
    with ProcessGraph(folder, log_dir=log_dir, respawn=respawn, respawn_delay_s=respawn_delay_s,
                      name="taskalloc launch") as graph:
        try:
            graph.start_all(specs)
            while True:
                if wait_for in graph.procs:
                    code = graph.exit_code(wait_for)
                    if code is not None:
                        break
                elif any(graph.exit_code(label) is not None for label in graph.procs):
                    break
                time.sleep(0.1)
            if code is not None and code < 0:
                graph.log(f"{wait_for} {exit_text(code)}; stopping every node")
                code = 128 - code
        except (KeyboardInterrupt, _Interrupted):
            code = 130
        finally:
            for sig, handler in previous.items():
                signal.signal(sig, handler)
            graph.stop_all()
    return code or 0


def compose_nodes(context, config_file: str, *, robots: int, controllers: str = "ctrnn",
                  group=None, simulator: dict | None = None) -> list:
    """Create the simulator and the controller nodes in this process (not spun)."""
    from rclpy.parameter import Parameter

    from ..nodes.controller import ControllerNode
    from ..nodes.rule_based_controller import RuleBasedControllerNode
    from ..nodes.simulator import SimulatorNode

    def params(d):
        return [Parameter(k, value=v) for k, v in d.items()]

    nodes = [SimulatorNode(context=context, parameter_overrides=params(
        {"config": [config_file], "robots": robots, **(simulator or {})}))]
    if controllers == "external":
        return nodes
    for r in range(robots):
        if controllers == "rule_based":
            nodes.append(RuleBasedControllerNode(context=context, namespace=robot_namespace(r)))
            continue
        p = {"config": [config_file]}
        if group is not None:
            p["genotype"] = [float(x) for x in group[r]]
        nodes.append(ControllerNode(context=context, namespace=robot_namespace(r),
                                    parameter_overrides=params(p)))
    return nodes


def run_single_process(cfg, *, robots: int, controllers: str, manager: dict | None,
                       group=None) -> int:
    """Compose every node in one process and one executor; return the manager's exit code."""
    from . import runtime  # DDS defaults before rclpy
    import rclpy
    from rclpy.executors import ExternalShutdownException
    from rclpy.parameter import Parameter

    from ..nodes.evolution_manager import EvolutionManagerNode

    tmp = tempfile.TemporaryDirectory(prefix="taskalloc-graph-")
    config_file = write_config(cfg, tmp.name)
    context = rclpy.Context()
    rclpy.init(context=context)
    nodes, executor, code = [], None, 0
    try:
        nodes = compose_nodes(context, config_file, robots=robots, controllers=controllers,
                              group=group)
        executor = runtime.make_executor(cfg["graph"]["executor"], context=context)
        for node in nodes:
            executor.add_node(node)
        if manager is not None:
            mgr = EvolutionManagerNode(context=context, parameter_overrides=[
                Parameter(k, value=v) for k, v in
                {"config": [config_file], "robots": robots, **manager}.items()])
            nodes.append(mgr)
            executor.add_node(mgr)
            code = mgr.run(executor)
        else:
            runtime.spin_forever(executor, context)
    except (KeyboardInterrupt, ExternalShutdownException):
        code = 130
    finally:
        if executor is not None:
            executor.shutdown()
        for node in nodes:
            node.destroy_node()
        rclpy.try_shutdown(context=context)
        tmp.cleanup()
    return code
