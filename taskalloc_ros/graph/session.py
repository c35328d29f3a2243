"""The manager's side of the graph: swap genotypes, run t-sequences, collect /fitness.

`GraphClient` works on any node and the executor that spins it (the evolution_manager node,
`evaluate_groups_graph`, the launcher's single-process mode): it drives the executor itself
(`spin_until`) while it waits, so the simulator and controllers may share that executor.
The schedule is the reference loop's (core.trial.run_sequence): controllers reset at each
sequence start, robots re-placed when the previous trial ended early or froze a robot, the
seed tuple (run_seed, stream, generation, draw_sequence, trial) of every trial.
"""
from __future__ import annotations

import itertools
import time
import uuid
from dataclasses import dataclass, field

import numpy as np
from rclpy.executors import ExternalShutdownException
from taskalloc_msgs.msg import TrialFitness
from taskalloc_msgs.srv import SetGenotype, StartTrial, Trigger

from ..core.config import Config
from ..core.evaluate import GroupEvaluation, check_sequences
from ..core.params import TASK_LETTERS
from ..core.randomness import STREAM_EVOLUTION
from ..core.trial import TrialRecord, needs_repositioning
from . import contract as c
from . import convert, qos
from .runtime import spin_until
from .stop_signal import stopping


class GraphError(RuntimeError):
    """The graph cannot evaluate (missing nodes, refused request, faults past the policy)."""


def draw_sequence_of(cfg: Config, group: int, sequence: int, n_sequences: int) -> int:
    """Return the seed tuple's sequence index of (group, sequence): CRN shares it across groups."""
    crn = bool(cfg["evaluation"]["common_random_numbers"])
    return sequence if crn else group * n_sequences + sequence


def evaluation_from_records(sequences: list[str],
                            groups: list[list[TrialRecord]]) -> GroupEvaluation:
    """Return the GroupEvaluation of per-group record lists (sequence-major, as records(g))."""
    G, S, V = len(groups), len(sequences), len(sequences[0])
    R = len(groups[0][0].task)
    f = {k: np.zeros((G, S, V)) for k in ("m_ev", "u", "p")}
    i = {k: np.zeros((G, S, V), dtype=np.int64)
         for k in ("collisions", "steps_run", "phase2_steps")}
    early = np.zeros((G, S, V), dtype=bool)
    s1, s3 = np.zeros((G, S, V, R), dtype=np.int64), np.zeros((G, S, V, R), dtype=np.int64)
    tasks, frozen = np.zeros((G, S, V, R), dtype=np.int64), np.zeros((G, S, V, R), dtype=bool)
    for g, records in enumerate(groups):
        for rec in records:
            at = (g, rec.sequence_index, rec.trial_index)
            for k in f:
                f[k][at] = getattr(rec, k)
            for k in i:
                i[k][at] = getattr(rec, k)
            early[at] = rec.early_end
            s1[at], s3[at] = rec.steps_in_nest_phase1, rec.steps_in_nest_phase3
            tasks[at] = [TASK_LETTERS.index(t) for t in rec.task]
            frozen[at] = rec.frozen
    return GroupEvaluation(sequences=sequences, early_end=early, s1=s1, s3=s3, tasks=tasks,
                           frozen=frozen, **f, **i)


@dataclass
class GraphResult:
    """What an evaluation through the graph gave: the evaluation, every /fitness, the faults."""

    evaluation: GroupEvaluation
    fitness: list = field(default_factory=list)   # JSON-ready TrialFitness of kept trials
    faults: list = field(default_factory=list)    # JSON-ready TrialFitness of faulted trials


class TrialFault(Exception):
    """A trial that cannot count: faulted on the simulator, or a node died or restarted."""

    def __init__(self, reason: str, trial_index: int, summary: dict):
        super().__init__(reason)
        self.reason, self.trial_index, self.summary = reason, trial_index, summary


def fault_of(msg: TrialFitness) -> TrialFault:
    """Return the TrialFault of a faulted /fitness message."""
    return TrialFault(msg.fault_reason, int(msg.trial_index), convert.fitness_summary(msg))


class GraphClient:
    """Evaluate groups through a live graph, from one node spun by `executor`.

    Faults (graph.fault_policy: retry): a faulted trial, a simulator that left the graph while
    a trial ran, a node that restarted since the genotypes were sent or the sequence began
    (a new publisher on its topic), a refused trial: the t-sequence runs again from its start
    once the graph is whole again (simulator reset, genotypes sent again).
    """

    def __init__(self, node, executor, cfg: Config, robots: int | None = None):
        self.node, self.executor, self.cfg = node, executor, cfg
        self.robots = int(robots or cfg["trial"]["robots"])
        g = cfg["graph"]
        self.discovery_timeout = float(g["discovery_timeout_s"])
        self.policy, self.max_retries = g["fault_policy"], int(g["max_retries"])
        self.trial_deadline = 30.0 + float(g["step_timeout_s"]) * (
            int(cfg["trial"]["steps"]) + int(g["max_stalled_steps"]))
        self.start = node.create_client(StartTrial, c.START_TRIAL)
        self.reset_sim = node.create_client(Trigger, c.RESET_SIMULATOR)
        self.genotype = [node.create_client(SetGenotype, f"/{c.robot_topic(r, c.SET_GENOTYPE)}")
                         for r in range(self.robots)]
        self.reset = [node.create_client(Trigger, f"/{c.robot_topic(r, c.RESET)}")
                      for r in range(self.robots)]
        self.inbox: dict[str, TrialFitness] = {}
        node.create_subscription(TrialFitness, c.FITNESS, self._on_fitness, qos.FITNESS)
        self._prefix, self._count = f"{node.get_name()}-{uuid.uuid4().hex[:8]}", 0
        self.wheels_topics = [f"/{c.robot_topic(r, c.WHEELS)}" for r in range(self.robots)]
        # publishers (endpoint ids) of each robot's wheels when its genotype was sent / the
        # sequence began, and of /fitness when the sequence began: a newcomer is a restart
        self.known_controllers: list[frozenset] = [frozenset()] * self.robots
        self.known_simulator: frozenset = frozenset()

    def _on_fitness(self, msg):
        if msg.request_id.startswith(self._prefix):
            self.inbox[msg.request_id] = msg

    def log(self, text: str) -> None:
        self.node.get_logger().info(text)

    # --- the graph ------------------------------------------------------------------------
    def publishers(self, topic: str) -> frozenset:
        """Return the endpoint ids of `topic`'s publishers, as this node's graph sees them."""
        return frozenset(bytes(info.endpoint_gid)
                         for info in self.node.get_publishers_info_by_topic(topic))

    def remember_controllers(self) -> None:
        """Note the controllers now answering (their genotypes were just sent, or reset).

        A node's publishers are announced before its services, in order: one that answered
        a call is already in this node's graph.
        """
        self.known_controllers = [self.publishers(t) for t in self.wheels_topics]

    def remember_simulator(self) -> None:
        """Note the simulator now running (it has just answered a call)."""
        self.known_simulator = self.publishers(f"/{c.FITNESS}")

    def restarted(self) -> str:
        """Return which node restarted since it was remembered ('' if none)."""
        for r, topic in enumerate(self.wheels_topics):
            if self.publishers(topic) - self.known_controllers[r]:
                return (f"robot_{r}: its controller restarted (a new publisher on {topic}) "
                        f"since its genotype was sent or the sequence began")
        if self.publishers(f"/{c.FITNESS}") - self.known_simulator:
            return "the simulator restarted (a new publisher on /fitness) since the sequence began"
        return ""

    def missing(self, *, genotypes: bool) -> list[str]:
        """Return what the graph lacks now (simulator services, controllers)."""
        out = [] if self.start.service_is_ready() else [f"service /{c.START_TRIAL} (simulator)"]
        for r in range(self.robots):
            topic = self.wheels_topics[r]
            if self.node.count_publishers(topic) == 0:
                out.append(f"a publisher on {topic} (robot {r}'s controller)")
            elif genotypes and not self.genotype[r].service_is_ready():
                out.append(f"service /{c.robot_topic(r, c.SET_GENOTYPE)}")
        return out

    def wait_for_graph(self, *, genotypes: bool = False, timeout: float | None = None) -> None:
        """Wait until the simulator and every robot's controller are there, or raise GraphError."""
        timeout = self.discovery_timeout if timeout is None else timeout
        if not spin_until(self.executor, lambda: not self.missing(genotypes=genotypes), timeout):
            raise GraphError(f"after {timeout:g} s the graph still lacks: "
                             + "; ".join(self.missing(genotypes=genotypes)))
        # controllers that offer `reset` (ours do; an external one may not): give them a moment
        spin_until(self.executor, lambda: all(cl.service_is_ready() for cl in self.reset), 1.0)

    def call(self, client, request, what: str, attempt_s: float = 2.0):
        """Call a service, again while no answer comes (every call here is idempotent).

        A server that died leaves the graph within the participant lease (config/
        fastdds_localhost.xml); its respawned successor answers a later attempt. From the
        second unanswered attempt on, each retry goes through a new client, matched afresh (added
        when a live controller went unanswered for 30 s after several respawns; the cause
        found later was Fast DDS's shared memory, which the project's profile no longer uses,
        so this is now a second line of defence). Raises
        GraphError after graph.discovery_timeout_s without an answer.
        """
        deadline = time.monotonic() + self.discovery_timeout
        for attempt in itertools.count():
            left = deadline - time.monotonic()
            if left <= 0 or not spin_until(self.executor, client.service_is_ready, left):
                raise GraphError(f"{what}: no answer from {client.srv_name} "
                                 f"within {self.discovery_timeout:g} s")
            future = client.call_async(request)
            if spin_until(self.executor, future.done, min(attempt_s, max(left, 0.01)),
                          step_s=0.01):
                return future.result()
            client.remove_pending_request(future)
            if attempt >= 1:
                client = self.renew(client)

    def renew(self, client):
        """Replace a service client by a new one on the same service (matched afresh)."""
        fresh = self.node.create_client(client.srv_type, client.srv_name)
        for clients in (self.genotype, self.reset):
            clients[:] = [fresh if held is client else held for held in clients]
        if self.start is client:
            self.start = fresh
        if self.reset_sim is client:
            self.reset_sim = fresh
        self.node.destroy_client(client)
        return fresh

    def set_group(self, group: np.ndarray) -> None:
        """Load one genotype into each robot's controller (refusals raise GraphError)."""
        for r, genes in enumerate(np.asarray(group, dtype=np.float64)):
            resp = self.call(self.genotype[r], SetGenotype.Request(robot_id=r, genes=list(genes)),
                             f"set_genotype robot {r}")
            if not resp.accepted:
                raise GraphError(f"robot {r}'s controller refused its genotype: {resp.reason}")
        self.remember_controllers()

    def reset_controllers(self) -> None:
        """Reset every controller that offers `reset` (the start of a t-sequence)."""
        for r, client in enumerate(self.reset):
            if client.service_is_ready():
                self.call(client, Trigger.Request(), f"reset robot {r}")

    def reset_simulator(self) -> None:
        """Abort whatever trial the simulator runs (one of a manager that died, say)."""
        self.call(self.reset_sim, Trigger.Request(), "reset simulator")

    def fault(self, reason: str, spec: dict) -> TrialFault:
        """Return the TrialFault of a trial the simulator did not report as faulted."""
        keys = ("run_seed", "stream", "generation", "group_index", "sequence_index",
                "trial_index", "environment")
        summary = {k: spec[k] for k in keys if k in spec}
        summary.update(faulted=True, fault_reason=reason, steps_run=0, published=False)
        return TrialFault(reason, int(spec["trial_index"]), summary)

    def run_trial(self, **spec) -> TrialFitness:
        """Start one trial on the simulator and wait for its /fitness message.

        Raises TrialFault when the simulator refuses it for another reason than waiting for
        controllers, or leaves the graph before the trial's /fitness came.
        """
        self._count += 1
        request_id = f"{self._prefix}-{self._count}"
        request = StartTrial.Request(request_id=request_id, require_all_controllers=True, **spec)
        resp = self.call(self.start, request, "start_trial")
        waited = time.monotonic() + self.discovery_timeout
        while not resp.accepted and resp.reason.startswith(c.WAITING_FOR_CONTROLLERS):
            if time.monotonic() > waited:  # a controller is gone, or never matched
                raise GraphError(f"the simulator refused the trial: {resp.reason}")
            spin_until(self.executor, lambda: False, 0.1)
            resp = self.call(self.start, request, "start_trial")
        if not resp.accepted:
            raise self.fault(f"the simulator refused the trial: {resp.reason}", spec)
        simulator = self.publishers(f"/{c.FITNESS}")  # the one that accepted (and maybe stale)
        deadline, next_check = time.monotonic() + self.trial_deadline, time.monotonic() + 0.1
        while request_id not in self.inbox:
            if stopping() or not self.executor.context.ok():
                raise ExternalShutdownException()
            self.executor.spin_once(timeout_sec=0.05)
            now = time.monotonic()
            if now > next_check and request_id not in self.inbox:
                next_check = now + 0.1
                present = self.publishers(f"/{c.FITNESS}")
                if simulator and not simulator & present:
                    raise self.fault("the simulator is gone (its publisher on /fitness left "
                                     "the graph) during the trial", spec)
                simulator = simulator or present
            if now > deadline:
                raise GraphError(f"no /fitness for trial {spec} after {self.trial_deadline:g} s")
        return self.inbox.pop(request_id)

    # --- evaluation -----------------------------------------------------------------------
    def run_sequence(self, *, sequence: str, base: dict, swap: bool = True) -> tuple[list, list]:
        """Run one t-sequence; return (records, fitness messages), or raise TrialFault.

        swap: the genotypes were sent by this client (a controller restarted since then is a
        fault); otherwise the controllers that answer the sequence's reset are the ones kept.
        """
        self.reset_controllers()
        if not swap:
            self.remember_controllers()
        self.remember_simulator()
        records, messages = [], []
        for v, environment in enumerate(sequence):
            spec = dict(trial_index=v, environment=environment,
                        reposition=needs_repositioning(records[-1] if records else None), **base)
            self.check_restarts(spec)
            msg = self.run_trial(**spec)
            if msg.faulted:
                raise fault_of(msg)
            self.check_restarts(spec)  # (one that came up while the trial ran)
            messages.append(msg)
            records.append(convert.record_from_fitness(msg))
        return records, messages

    def check_restarts(self, spec: dict) -> None:
        """Raise TrialFault if a node restarted since it was remembered."""
        restarted = self.restarted()
        if restarted:
            raise self.fault(restarted, spec)

    def recover(self, group) -> None:
        """After a fault: wait for a whole graph, reset the simulator, send genotypes again."""
        self.wait_for_graph(genotypes=group is not None)
        self.reset_simulator()
        if group is not None:
            self.set_group(group)

    def evaluate(self, groups, *, run_seed: int, generation: int = 0,
                 stream: int = STREAM_EVOLUTION, sequences=None,
                 group_indices=None) -> GraphResult:
        """Evaluate each group (G, R, 103), or the attached controllers as they are (None).

        group_indices: the population index of each group (its seeds without common random
        numbers, and TrialFitness.group_index); default 0..G-1.
        """
        sequences = check_sequences(sequences or self.cfg["evaluation"]["sequences"])
        swap = groups is not None
        group_list = list(np.asarray(groups, dtype=np.float64)) if swap else [None]
        self.wait_for_graph(genotypes=swap)
        self.reset_simulator()
        all_records, kept, faults = [], [], []
        for position, group in enumerate(group_list):
            g = int(group_indices[position]) if group_indices is not None else position
            if swap:
                self.set_group(group)
            records = []
            for s, sequence in enumerate(sequences):
                base = dict(run_seed=int(run_seed), stream=int(stream), generation=int(generation),
                            draw_sequence=draw_sequence_of(self.cfg, g, s, len(sequences)),
                            group_index=g, sequence_index=s)
                for attempt in range(self.max_retries + 1):
                    try:
                        seq_records, messages = self.run_sequence(sequence=sequence, base=base,
                                                                  swap=swap)
                        break
                    except TrialFault as bad:
                        faults.append(bad.summary)
                        report = (f"group {g} sequence {s} ({sequence}) trial {bad.trial_index} "
                                  f"faulted: {bad.reason}")
                        if self.policy == "stop" or attempt == self.max_retries:
                            raise GraphError(
                                f"{report}; stopping (graph.fault_policy={self.policy}, "
                                f"{attempt} retries of max_retries={self.max_retries})") from None
                        self.log(f"{report}; retrying the sequence "
                                 f"({attempt + 1}/{self.max_retries})")
                        self.recover(group)
                records.extend(seq_records)
                kept.extend(convert.fitness_summary(m) for m in messages)
            all_records.append(records)
        return GraphResult(evaluation_from_records(sequences, all_records), kept, faults)
