"""How often does a robot of an evolved group sense a nest-mate, phase by phase?

    python docs/evolvability/screen_17/nest_contacts.py RUN [RUN ...] [--per-type 10] \
        [--contact 0.3] > nest_contacts.csv

Robots can only couple their choices through what they sense of each other, and in this model
that is the IR. For each run folder's best group (the post-evaluation's
`postevaluation/best_group.npy` where there is one, else the final in-run best group), the
core's trial loop (`core.trial.run_sequence`'s, on the compiled step functions) is run on the
held-out stream (`--per-type` ABA + `--per-type` BAB t-sequences) and every robot-step is
counted by environment and phase: Phase 1, the first 100 steps of Phase 2 (where the choice of
task is made), the rest of Phase 2, and Phase 3. One row per (group, environment, phase): the
share of its robot-steps in the nest, and the share in which some IR reading exceeds
`--contact` (a nest-mate within about 3 cm; the IR noise is at most 0.10), in all and in the
nest.
"""

import argparse
import csv
import sys
from collections import defaultdict
from pathlib import Path

import numpy as np

from held_out import best_group, held_out_controllers

from taskalloc_ros.core.config import load_config
from taskalloc_ros.core.params import FLOOR, N_IR
from taskalloc_ros.graph.compiled import CompiledCTRNNController, CompiledTrial, warm_up

CHOICE_STEPS = 100   # the first steps of Phase 2, where a robot's task is decided
PHASES = ("phase1", "phase2_first100", "phase2_rest", "phase3")
FIELDS = ["run", "environment", "phase", "robot_steps", "in_nest", "contact", "contact_in_nest"]


def phase_name(trial) -> str:
    """The phase of the trial's current step, with Phase 2's first CHOICE_STEPS apart."""
    phase = trial.phase
    if phase != 2:
        return f"phase{phase}"
    first = trial.step - trial.model.params.phase1_steps < CHOICE_STEPS
    return "phase2_first100" if first else "phase2_rest"


class CountingTrial(CompiledTrial):
    """The compiled trial, counting each step's robots in the nest and in contact.

    counts: {(environment, phase): [robot-steps, in nest, contact, contact in nest]}, set on
    the class before a run; contact: the IR reading above which a robot is in contact.
    """

    counts: dict = {}
    contact = 0.3

    def read_sensors(self) -> np.ndarray:
        raw = super().read_sensors()
        nest = raw[:, FLOOR] > 0.25
        touch = raw[:, :N_IR].max(axis=1) > self.contact
        self.counts["AB"[self.env_code], phase_name(self)] += [
            len(raw), nest.sum(), touch.sum(), (nest & touch).sum()]
        return raw


def count_contacts(group: np.ndarray, cfg, per_type: int, contact: float) -> dict:
    """{(environment, phase): [robot-steps, in nest, contact, contact in nest]} of a group."""
    CountingTrial.counts = defaultdict(lambda: np.zeros(4, dtype=np.int64))
    CountingTrial.contact = contact
    held_out_controllers([CompiledCTRNNController(genes, cfg) for genes in group], cfg,
                         per_type, trial_class=CountingTrial)
    return CountingTrial.counts


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("runs", nargs="+", type=Path)
    parser.add_argument("--per-type", type=int, default=10)
    parser.add_argument("--contact", type=float, default=0.3)
    args = parser.parse_args()
    warm_up()
    out = csv.DictWriter(sys.stdout, FIELDS)
    out.writeheader()
    for run in args.runs:
        counts = count_contacts(best_group(run), load_config(run / "config.yaml"),
                                args.per_type, args.contact)
        for environment in "AB":
            for phase in PHASES:
                steps, nest, touch, touch_nest = counts[environment, phase]
                out.writerow({"run": run.as_posix(), "environment": environment,
                              "phase": phase, "robot_steps": int(steps),
                              "in_nest": round(nest / max(steps, 1), 3),
                              "contact": round(touch / max(steps, 1), 4),
                              "contact_in_nest": round(touch_nest / max(nest, 1), 4)})
        sys.stdout.flush()


if __name__ == "__main__":
    main()
