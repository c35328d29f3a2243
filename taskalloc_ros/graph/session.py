"""The manager's side of the graph: swap genotypes, run t-sequences, collect /fitness.

`GraphClient` works on any node and the executor that spins it (the evolution_manager node,
`evaluate_groups_graph`, the launcher's single-process mode): it drives the executor itself
(`spin_until`) while it waits, so the simulator and controllers may share that executor.
The schedule is the reference loop's (core.trial.run_sequence): controllers reset at each
sequence start, robots re-placed when the previous trial ended early or froze a robot, the
seed tuple (run_seed, stream, generation, draw_sequence, trial) of every trial.
"""
from __future__ import annotations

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
from .runtime import spin_until, stopping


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


class GraphClient:
    """Evaluate groups through a live graph, from one node spun by `executor`."""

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

    def _on_fitness(self, msg):
        if msg.request_id.startswith(self._prefix):
            self.inbox[msg.request_id] = msg

    def log(self, text: str) -> None:
        self.node.get_logger().info(text)

    # --- the graph ------------------------------------------------------------------------
    def missing(self, *, genotypes: bool) -> list[str]:
        """Return what the graph lacks now (simulator services, controllers)."""
        out = [] if self.start.service_is_ready() else [f"service /{c.START_TRIAL} (simulator)"]
        for r in range(self.robots):
            topic = f"/{c.robot_topic(r, c.WHEELS)}"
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

    def call(self, client, request, what: str, timeout: float = 5.0, attempts: int = 3):
        """Call a service (again if no answer came: every call here is idempotent)."""
        for _ in range(attempts):
            if not spin_until(self.executor, client.service_is_ready, self.discovery_timeout):
                raise GraphError(f"{what}: service {client.srv_name} is not available")
            future = client.call_async(request)
            if spin_until(self.executor, future.done, timeout, step_s=0.01):
                return future.result()
            client.remove_pending_request(future)
        raise GraphError(f"{what}: no answer from {client.srv_name} after {attempts} calls")

    def set_group(self, group: np.ndarray) -> None:
        """Load one genotype into each robot's controller (refusals raise GraphError)."""
        for r, genes in enumerate(np.asarray(group, dtype=np.float64)):
            resp = self.call(self.genotype[r], SetGenotype.Request(robot_id=r, genes=list(genes)),
                             f"set_genotype robot {r}")
            if not resp.accepted:
                raise GraphError(f"robot {r}'s controller refused its genotype: {resp.reason}")

    def reset_controllers(self) -> None:
        """Reset every controller that offers `reset` (the start of a t-sequence)."""
        for r, client in enumerate(self.reset):
            if client.service_is_ready():
                self.call(client, Trigger.Request(), f"reset robot {r}")

    def run_trial(self, **spec) -> TrialFitness:
        """Start one trial on the simulator and wait for its /fitness message."""
        self._count += 1
        request_id = f"{self._prefix}-{self._count}"
        request = StartTrial.Request(request_id=request_id, require_all_controllers=True, **spec)
        resp = self.call(self.start, request, "start_trial")
        waited = time.monotonic() + self.discovery_timeout
        while not resp.accepted and resp.reason.startswith(c.WAITING_FOR_CONTROLLERS):
            if time.monotonic() > waited:  # a controller is gone, or never matched
                break
            spin_until(self.executor, lambda: False, 0.1)
            resp = self.call(self.start, request, "start_trial")
        if not resp.accepted:
            raise GraphError(f"the simulator refused the trial: {resp.reason}")
        deadline, next_check = time.monotonic() + self.trial_deadline, time.monotonic() + 1.0
        while request_id not in self.inbox:
            if stopping() or not self.executor.context.ok():
                raise ExternalShutdownException()
            self.executor.spin_once(timeout_sec=0.05)
            now = time.monotonic()
            if now > next_check:
                next_check = now + 1.0
                if self.node.count_publishers(f"/{c.FITNESS}") == 0:
                    raise GraphError("the simulator is gone (no publisher on /fitness)")
            if now > deadline:
                raise GraphError(f"no /fitness for trial {spec} after {self.trial_deadline:g} s")
        return self.inbox.pop(request_id)

    # --- evaluation -----------------------------------------------------------------------
    def run_sequence(self, *, sequence: str, base: dict) -> tuple[list, list]:
        """Run one t-sequence; return (records, fitness messages), or stop at a faulted trial."""
        self.reset_controllers()
        records, messages = [], []
        for v, environment in enumerate(sequence):
            msg = self.run_trial(trial_index=v, environment=environment,
                                 reposition=needs_repositioning(records[-1] if records else None),
                                 **base)
            messages.append(msg)
            if msg.faulted:
                break
            records.append(convert.record_from_fitness(msg))
        return records, messages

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
                    seq_records, messages = self.run_sequence(sequence=sequence, base=base)
                    if not messages[-1].faulted:
                        break
                    bad = messages[-1]
                    faults.append(convert.fitness_summary(bad))
                    report = (f"group {g} sequence {s} ({sequence}) trial {bad.trial_index} "
                              f"faulted: {bad.fault_reason}")
                    if self.policy == "stop" or attempt == self.max_retries:
                        raise GraphError(f"{report}; stopping (graph.fault_policy={self.policy}, "
                                         f"{attempt} retries of max_retries={self.max_retries})")
                    self.log(f"{report}; retrying the sequence ({attempt + 1}/{self.max_retries})")
                    self.wait_for_graph(genotypes=swap)
                    if swap:
                        self.set_group(group)
                records.extend(seq_records)
                kept.extend(convert.fitness_summary(m) for m in messages)
            all_records.append(records)
        return GraphResult(evaluation_from_records(sequences, all_records), kept, faults)
