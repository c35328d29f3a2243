"""Can contacts in the nest decide who goes? A hand-built allocator of identical robots.

    python docs/evolvability/screen_17/contact_allocator.py [--per-type 10] [--rule edge crowded] \
        [--env-a 2] [--env-b 0] [--contact 0.3] [--window 50] > contact_allocator.csv

Five identical robots (clones, no robot ids), each using only its own 18 raw channels:

- nest: seeing the green light, a robot heads for it (the nest centre), and stops while a
  nest-mate is close ahead (IR0 or IR7 above `--contact`); not seeing it, it turns on the spot;
- decision: from the first time it sees the red light after seeing the green one (Phase 2
  has begun), it counts the nest-mates touching it (runs of adjacent IR sensors above `--contact`) against
  the limit of its nest floor (`--env-a` on the dark grey of Env A, `--env-b` on the light
  grey of Env B). Rule `edge`: at that first sight it forages if the count is at most the
  limit, and patrols otherwise (the robots at the edge of the crowd go). Rule `crowded`: for
  `--window` steps it turns on the spot and forages as soon as the count reaches the limit;
  if it never does, it patrols (the crowded robots go, and each one that leaves thins the
  crowd for the rest: a negative feedback on the number of foragers). Rule `queue`: for
  `--window` steps it heads for the red light, and it patrols once a nest-mate has blocked
  its way (IR0 or IR7 above `--contact`) for as many steps as the limit, else it forages (the
  robots ahead go; the ones behind them stay);
- forager: heads for the red light; blocked by a nest-mate close ahead, it turns away until
  its front is clear and drives on for `DETOUR` steps before it looks for the light again;
  once the red light is off, it heads back for the green one; patroller: turns on the spot
  where it is until it sees the green light again (Phase 3).

So the robots of a group differ only by where they stand when the red light comes on. For
each setting, one row: the
share of trials allocated right in each environment, the group's M_bar on the held-out stream
(`--per-type` ABA + `--per-type` BAB t-sequences of the defaults), the mean foragers per trial
in each environment, collisions per trial, and how the robots' contact counts at their
decision were spread (share with 0, 1, 2, 3+ touching). With `--reference`, first the same
row for the project's reference controllers on the same trials (postevaluation/reference.py:
stay-home, and graph/rules.py's rule-based robots, which know their ids: robots 0-2 forage in
Env A, 0-1 in Env B).
"""

import argparse
import csv
import itertools
import sys
from collections import Counter

import numpy as np

from held_out import held_out_controllers, scores

from taskalloc_ros.core.config import load_config
from taskalloc_ros.core.params import CAMERA, FLOOR
from taskalloc_ros.core.randomness import STREAM_POSTEVALUATION
from taskalloc_ros.graph.compiled import warm_up
from taskalloc_ros.postevaluation.selection import postevaluation_sequences

GREEN, RED = 1, 2
TURN = (0.4, -0.4)
DETOUR = 15   # steps a blocked forager drives on once its front is clear
NEST, DECIDING, FORAGER, PATROLLER = "nest", "deciding", "forager", "patroller"
RULES = ("edge", "crowded", "queue")


def seen(raw, colour: int) -> int:
    """The camera sector (0 left, 1 centre, 2 right) where `colour` is seen, or -1."""
    for sector in (1, 0, 2):
        if raw[CAMERA + 3 * sector + colour] > 0.5:
            return sector
    return -1


def head_for(sector: int, speed: float) -> tuple[float, float]:
    """Wheels that turn towards a camera sector and drive on when it is in the centre."""
    if sector < 0:
        return TURN
    return ((0.2 * speed, speed), (speed, speed), (speed, 0.2 * speed))[sector]


class ContactAllocator:
    """One robot of the hand-built allocator (see the module's docstring)."""

    def __init__(self, rule: str, env_a: int, env_b: int, contact: float, window: int,
                 decisions: Counter):
        self.rule, self.limit = rule, {"A": env_a, "B": env_b}
        self.contact, self.window, self.decisions = contact, window, decisions
        self.reset()

    def reset(self) -> None:
        self.role, self.saw_green, self.detour, self.waited = NEST, False, 0, 0
        self.blocked_for = 0

    def touching(self, raw) -> int:
        """Nest-mates touching it: the runs of adjacent IR sensors (around the ring) above
        `contact` (one robot close by lights two or three neighbouring sensors)."""
        active = np.asarray(raw[:8]) > self.contact
        if active.all():
            return 1
        return int(np.sum(active & ~np.roll(active, 1)))

    def blocked(self, raw) -> bool:
        return max(raw[0], raw[7]) > self.contact

    def decide(self, raw) -> None:
        """Take (rule edge) or keep taking (rule crowded) the forage-or-patrol decision."""
        count, limit = self.touching(raw), self.limit["A" if raw[FLOOR] > 0.75 else "B"]
        if self.rule == "edge":
            self.role = FORAGER if count <= limit else PATROLLER
        elif self.rule == "queue":
            self.blocked_for += self.blocked(raw)
            self.waited += 1
            if self.blocked_for >= limit:
                self.role = PATROLLER
            elif self.waited >= self.window:
                self.role = FORAGER
        elif count >= limit:
            self.role = FORAGER
        else:
            self.waited += 1
            if self.waited >= self.window:
                self.role = PATROLLER

    def act(self, raw) -> tuple[float, float]:
        green, red = seen(raw, GREEN), seen(raw, RED)
        if green >= 0:
            if self.role == PATROLLER:
                self.role = NEST
                return (0.0, 0.0)
            self.role, self.saw_green = NEST, True
            return (0.0, 0.0) if self.blocked(raw) else head_for(green, 0.5)
        if self.role == NEST and red >= 0 and self.saw_green:
            self.saw_green, self.waited, self.blocked_for = False, 0, 0
            self.decisions[min(self.touching(raw), 3)] += 1
            self.role = DECIDING
        if self.role == DECIDING:
            self.decide(raw)
            if self.role == DECIDING and self.rule == "queue":
                return (0.0, 0.0) if self.blocked(raw) else head_for(red, 0.6)
        if self.role == FORAGER:
            if self.blocked(raw):
                self.detour = DETOUR
                return (-0.5, 0.5) if raw[7] > raw[0] else (0.5, -0.5)
            if self.detour:
                self.detour -= 1
                return (1.0, 1.0)
            return head_for(red, 1.0)
        return TURN


def reference_rows(cfg, per_type: int) -> list[dict]:
    """Stay-home and the rule-based robots (with ids) on the same trials."""
    from taskalloc_ros.postevaluation.reference import RULE_BASED, STAY_HOME, evaluate_reference

    return [{"rule": name, "env_a": "", "env_b": "", "contact": "", "window": "",
             **scores(evaluate_reference(name, cfg, run_seed=int(cfg["evolution"]["seed"]),
                                         stream=STREAM_POSTEVALUATION,
                                         sequences=postevaluation_sequences(per_type)))}
            for name in (STAY_HOME, RULE_BASED)]


def measure(cfg, per_type: int, rule: str, env_a: int, env_b: int, contact: float,
            window: int) -> dict:
    """One setting of the allocator on the held-out trials."""
    decisions = Counter()
    group = [ContactAllocator(rule, env_a, env_b, contact, window, decisions)
             for _ in range(int(cfg["trial"]["robots"]))]
    ev = held_out_controllers(group, cfg, per_type)
    total = max(1, sum(decisions.values()))
    return {"rule": rule, "env_a": env_a, "env_b": env_b, "contact": contact, "window": window,
            **scores(ev), **{f"touching_{n}": round(decisions[n] / total, 3) for n in range(4)}}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--per-type", type=int, default=10)
    parser.add_argument("--env-a", type=int, nargs="+", default=[2])
    parser.add_argument("--env-b", type=int, nargs="+", default=[0])
    parser.add_argument("--contact", type=float, nargs="+", default=[0.3])
    parser.add_argument("--rule", nargs="+", choices=RULES, default=list(RULES))
    parser.add_argument("--window", type=int, nargs="+", default=[50])
    parser.add_argument("--reference", action="store_true")
    args = parser.parse_args()
    cfg = load_config()
    warm_up()
    out = csv.DictWriter(sys.stdout, ["rule", "env_a", "env_b", "contact", "window", "M_bar",
                                      "correct_A", "correct_B", "foragers_A", "foragers_B",
                                      "collisions", *(f"touching_{n}" for n in range(4))])
    out.writeheader()
    for row in reference_rows(cfg, args.per_type) if args.reference else []:
        out.writerow(row)
    for rule, contact, window, env_a, env_b in itertools.product(
            args.rule, args.contact, args.window, args.env_a, args.env_b):
        out.writerow(measure(cfg, args.per_type, rule, env_a, env_b, contact, window))
        sys.stdout.flush()


if __name__ == "__main__":
    main()
