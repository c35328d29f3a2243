"""Messages <-> core values: sensor channels, trial records, phase and clock (float64)."""
from __future__ import annotations

import numpy as np
from builtin_interfaces.msg import Time
from rosgraph_msgs.msg import Clock
from taskalloc_msgs.msg import RobotSensors, TrialFitness, TrialPhase

from ..core.params import CAMERA, FLOOR, N_IR, N_RAW
from ..core.trial import TrialRecord


def stamp_of(ns: int):
    """Return (sec, nanosec) of a time in nanoseconds."""
    return int(ns // 1_000_000_000), int(ns % 1_000_000_000)


def time_message(ns: int) -> Time:
    """Return a builtin_interfaces/Time of a time in nanoseconds."""
    sec, nanosec = stamp_of(ns)
    return Time(sec=sec, nanosec=nanosec)


def clock_message(ns: int) -> Clock:
    """Return the /clock message of a simulation time in nanoseconds."""
    return Clock(clock=time_message(ns))


def phase_message(trial, spec, ns: int) -> TrialPhase:
    """Return /trial/phase for a running trial (its spec: a TrialSpec), or idle (trial None)."""
    msg = TrialPhase()
    msg.header.stamp = time_message(ns)
    if trial is not None:
        msg.step, msg.phase = trial.step, trial.phase
        msg.sequence_index, msg.trial_index = spec.sequence_index, spec.trial_index
        msg.environment = spec.environment
        msg.green_light, msg.red_light = trial.lights
    return msg


def finished_message(done) -> TrialFitness:
    """Return the /fitness message of a simulation.FinishedTrial."""
    s = done.spec
    return fitness_message(
        done.record, request_id=s.request_id, run_seed=s.run_seed, stream=s.stream,
        generation=s.generation, group_index=s.group_index, faulted=done.faulted,
        fault_reason=done.fault_reason, stalled_steps=done.stalled_steps,
        rejected_commands=done.rejected_commands, clamped_commands=done.clamped_commands)


def sensors_message(robot: int, namespace: str) -> RobotSensors:
    """Return a RobotSensors message for one robot, to be filled each step."""
    msg = RobotSensors()
    msg.robot_id = int(robot)
    msg.header.frame_id = namespace
    return msg


def fill_sensors(msg: RobotSensors, raw, step: int, stamp_ns: int, frozen: bool) -> RobotSensors:
    """Write one robot's 18 raw channels (core layout) and the step into `msg`."""
    msg.header.stamp.sec, msg.header.stamp.nanosec = stamp_of(stamp_ns)
    msg.step = int(step)
    msg.ir = raw[:N_IR]
    msg.floor = float(raw[FLOOR])
    msg.camera = raw[CAMERA:N_RAW].astype(np.uint8)
    msg.frozen = bool(frozen)
    return msg


def raw_from_sensors(msg: RobotSensors) -> np.ndarray:
    """Return the 18 raw channels (core layout, float64) carried by a RobotSensors message."""
    raw = np.empty(N_RAW)
    raw[:N_IR] = msg.ir
    raw[FLOOR] = msg.floor
    raw[CAMERA:] = msg.camera
    return raw


def stamp_key(msg) -> tuple:
    """Return what identifies one published step: (stamp sec, stamp nanosec, step)."""
    return (msg.header.stamp.sec, msg.header.stamp.nanosec, msg.step)


def fitness_message(record: TrialRecord, *, request_id: str = "", run_seed: int, stream: int,
                    generation: int,
                    group_index: int, faulted: bool = False, fault_reason: str = "",
                    stalled_steps=(), rejected_commands=(), clamped_commands=()) -> TrialFitness:
    """Return the TrialFitness message of a trial record and its lockstep counters."""
    msg = TrialFitness()
    msg.request_id = str(request_id)
    msg.run_seed, msg.stream, msg.generation = int(run_seed), int(stream), int(generation)
    msg.group_index = int(group_index)
    msg.sequence_index, msg.trial_index = record.sequence_index, record.trial_index
    msg.environment = record.environment
    msg.m_ev, msg.u, msg.p = record.m_ev, record.u, record.p
    msg.collisions, msg.steps_run = record.collisions, record.steps_run
    msg.early_end, msg.phase2_steps = record.early_end, record.phase2_steps
    msg.faulted, msg.fault_reason = bool(faulted), str(fault_reason)
    msg.steps_in_nest_phase1 = [int(v) for v in record.steps_in_nest_phase1]
    msg.steps_in_nest_phase3 = [int(v) for v in record.steps_in_nest_phase3]
    msg.task = list(record.task)
    msg.frozen = [bool(v) for v in record.frozen]
    msg.stalled_steps = [int(v) for v in stalled_steps]
    msg.rejected_commands = [int(v) for v in rejected_commands]
    msg.clamped_commands = [int(v) for v in clamped_commands]
    return msg


def record_from_fitness(msg: TrialFitness) -> TrialRecord:
    """Return the core's TrialRecord carried by a TrialFitness message."""
    return TrialRecord(
        sequence_index=int(msg.sequence_index), trial_index=int(msg.trial_index),
        environment=msg.environment, m_ev=float(msg.m_ev), u=float(msg.u), p=float(msg.p),
        collisions=int(msg.collisions), steps_run=int(msg.steps_run),
        early_end=bool(msg.early_end), phase2_steps=int(msg.phase2_steps),
        steps_in_nest_phase1=tuple(int(v) for v in msg.steps_in_nest_phase1),
        steps_in_nest_phase3=tuple(int(v) for v in msg.steps_in_nest_phase3),
        task=tuple(msg.task), frozen=tuple(bool(v) for v in msg.frozen))


def fitness_summary(msg: TrialFitness) -> dict:
    """Return a TrialFitness message as JSON-ready values (record plus lockstep counters)."""
    out = record_from_fitness(msg).to_dict()
    out.update(request_id=msg.request_id, run_seed=int(msg.run_seed), stream=int(msg.stream),
               generation=int(msg.generation),
               group_index=int(msg.group_index), faulted=bool(msg.faulted),
               fault_reason=msg.fault_reason, stalled_steps=list(msg.stalled_steps),
               rejected_commands=list(msg.rejected_commands),
               clamped_commands=list(msg.clamped_commands))
    return out
