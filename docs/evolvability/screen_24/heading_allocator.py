"""Can the robots' headings decide who goes? A hand-built choice of identical robots.

    python docs/evolvability/screen_24/heading_allocator.py [--group NAME] [--forager 1] \
        [--per-type 10] [--window-a 0.6 0.7 0.8] [--window-b 0.2 0.3 0.4] > heading_allocator.csv

The seventeenth screen asked whether contacts in the nest can decide who goes, and found
its hand-built choices on Phase-1 contacts right in at most 47 % / 63 % of trials. This
asks the same of a cue that needs no contact. Robots start in different sectors of the nest,
each facing the nest light (within ±36°), so their headings are spread round the circle,
and the red light's bearing relative to each robot's heading is spread too. A robot that
turns on the spot at a known rate when Phase 2 begins sees the red light after a number of
steps proportional to that relative bearing, so "go if the red light comes into view within
a fraction w of a turn" sends about w x 5 robots, and, because the bearings are spread rather
than independent, the count varies less than five coin tosses would.

Five identical robots (clones), each with a hand-built clock (900 steps per trial, the
hybrid allocator's) and its own sensors:
- Phase 1 (the first `trial.phase1_steps` steps): it stands still;
- at Phase 2's first step it turns on the spot (wheels -TURN, +TURN: about 69 steps a turn)
  until the red light is in its centre camera sector; if that happens within `--window-a`
  (on Env A's dark grey floor) or `--window-b` (Env B's light grey) of a turn it forages,
  else it patrols. A forager drives with an evolved forager's network (robot `--forager` of a
  shipped group, run on its own sensors every step since the t-sequence began, as the
  hybrid allocator does) to the end of the trial; a patroller stops where it is.

Rows (held-out stream, `--per-type` ABA + `--per-type` BAB t-sequences): for each pair of
windows, the group's scores; `split_right_A`/`_B`: the share of trials whose count of
robots choosing to forage is a right allocation (3-4 in Env A, 1-2 in B), whether or not
the foragers then complete their visit; `trial1_right_A`/`_B`: the same for the first
trial of each t-sequence alone (robots freshly placed); `robots_forage_A`/`_B`: the mean count.
"""

import argparse
import csv
import itertools
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "screen_17"))
from held_out import held_out_controllers, scores  # noqa: E402

from taskalloc_ros.core.params import FLOOR  # noqa: E402
from taskalloc_ros.graph.compiled import CompiledCTRNNController, warm_up  # noqa: E402
from taskalloc_ros.graph.rules import GREEN, RED, sector_seen  # noqa: E402
from taskalloc_ros.postevaluation.shipped import find_shipped  # noqa: E402

CENTRE = 1                    # sector_seen's centre camera sector
PHASE1 = ("still", "face_green")
TURN = 0.3                    # wheel command while scanning (turns left on the spot)
RIGHT = {True: (3, 4), False: (1, 2)}   # foragers of a right allocation: Env A, Env B
FIELDS = ["chooser", "start_heading", "phase1", "window_A", "window_B", "M_bar", "correct_A",
          "correct_B", "foragers_A", "foragers_B", "collisions", "split_right_A", "split_right_B",
          "trial1_right_A", "trial1_right_B", "robots_forage_A", "robots_forage_B"]


def steps_per_turn(cfg) -> float:
    """Steps one full turn on the spot takes with wheels (-TURN, +TURN), noise aside."""
    robot, dt = cfg["robot"], float(cfg["trial"]["cycle_s"])
    speed = TURN * float(robot["max_speed_cm_s"])
    omega = 2.0 * speed / float(robot["wheelbase_cm"])          # rad/s
    return 2.0 * np.pi / (omega * dt)


class HeadingChooser:
    """One robot: stand still, scan for the red light, go if it came into view soon enough."""

    decisions: dict = {}   # (t-sequence, trial, robot) -> (dark floor, forages): its last choice

    def __init__(self, forager, cfg, windows: tuple[float, float], phase1: str = "still",
                 robot: int = 0):
        self.forager = CompiledCTRNNController(forager, cfg)
        self.robot, self.sequence = robot, -1   # run_sequence resets it at each t-sequence start
        self.phase1_behaviour = phase1
        self.steps, self.phase1 = int(cfg["trial"]["steps"]), int(cfg["trial"]["phase1_steps"])
        turn = steps_per_turn(cfg)
        self.limits = (windows[0] * turn, windows[1] * turn)

    def reset(self) -> None:
        self.forager.reset()
        self.clock, self.role, self.scanned = 0, "nest", 0
        self.sequence += 1

    def note(self, trial: int, dark: bool) -> None:
        HeadingChooser.decisions[(self.sequence, trial, self.robot)] = (dark, self.role == "forager")

    def act(self, raw) -> tuple[float, float]:
        step, trial = self.clock % self.steps, self.clock // self.steps
        self.clock += 1
        forager = self.forager.act(raw)
        if step == 0:
            self.role, self.scanned = "nest", 0
        if step < self.phase1:
            if self.phase1_behaviour == "face_green" and sector_seen(raw, GREEN) != CENTRE:
                return (-TURN, TURN)      # turn until the nest light is in the centre sector
            return (0.0, 0.0)
        if self.role == "patroller":
            return (0.0, 0.0)
        if self.role == "nest":
            dark = bool(raw[FLOOR] > 0.75)
            limit = self.limits[0 if dark else 1]
            if sector_seen(raw, RED) == CENTRE and self.scanned <= limit:
                self.role = "forager"
            elif self.scanned > limit:
                self.role = "patroller"
            else:
                self.scanned += 1
                return (-TURN, TURN)
            self.note(trial, dark)
            if self.role == "patroller":
                return (0.0, 0.0)
        return forager


class ClocklessChooser(HeadingChooser):
    """The same choice without a clock: a charge set while the nest light is in view decays
    once it is gone and sets the turning speed, so each robot scans a finite angle.

    Roles: `search` (the t-sequence's start) turns until the nest light is in view; `nest`
    (charged, c = 1, while the nest light is in view) turns until it is in the centre sector
    and stands still; with no nest light in view it scans, turning at c x TURN while c decays
    by exp(-1 / tau) a step, tau = the floor's window x the steps of a turn (so it scans
    about that fraction of a turn), and forages if the red light comes into the centre sector
    before c falls below C_MIN, else patrols. A patroller turns slowly (SLOW) until it sees
    the nest light again, ignoring the red one; a forager drives with the evolved network
    until it is back in the nest after leaving it, then searches for the nest light. The
    clock only labels the choices.
    """

    C_MIN, SLOW = 0.05, 0.1

    def __init__(self, forager, cfg, windows: tuple[float, float], phase1: str = "still",
                 robot: int = 0):
        super().__init__(forager, cfg, windows, phase1, robot)
        self.decay = tuple(float(np.exp(-1.0 / limit)) for limit in self.limits)

    def reset(self) -> None:
        super().reset()
        self.role, self.charge, self.left = "search", 0.0, False

    def act(self, raw) -> tuple[float, float]:
        trial = self.clock // self.steps
        self.clock += 1
        forager = self.forager.act(raw)
        green_sector = sector_seen(raw, GREEN)
        green, centred = green_sector >= 0, green_sector == CENTRE
        in_nest = raw[FLOOR] > 0.25
        if self.role == "forager":
            self.left = self.left or not in_nest
            if not (self.left and in_nest):
                return forager
            self.role = "search"           # back in the nest: look for the nest light
        if self.role in ("search", "patroller"):
            if not green:
                return (-TURN, TURN) if self.role == "search" else (-self.SLOW, self.SLOW)
            self.role = "nest"
        if green:
            self.charge = 1.0
            return (0.0, 0.0) if centred else (-TURN, TURN)
        dark = bool(raw[FLOOR] > 0.75)
        if sector_seen(raw, RED) == CENTRE:
            self.role, self.left = "forager", False
        else:
            self.charge *= self.decay[0 if dark else 1]
            if self.charge >= self.C_MIN:
                return (-TURN * self.charge, TURN * self.charge)
            self.role = "patroller"
        self.note(trial, dark)
        return forager if self.role == "forager" else (0.0, 0.0)


CHOOSERS = {"clock": HeadingChooser, "clockless": ClocklessChooser}


def split_shares(decisions: dict) -> dict:
    """Share of trials whose count of chosen foragers is a right allocation, per environment
    (all trials, and each t-sequence's first trial alone), and the mean count; a trial's
    environment is the floor its robots chose on, a robot that made no choice counts as not
    foraging."""
    trials: dict = {}
    for (sequence, trial, _), (dark, forages) in decisions.items():
        count = trials.setdefault((sequence, trial), [dark, 0])
        count[1] += forages
    first = np.array([trial == 0 for (_, trial) in trials])
    dark = np.array([v[0] for v in trials.values()], dtype=bool)
    goes = np.array([v[1] for v in trials.values()])
    out = {}
    for letter, env in (("A", True), ("B", False)):
        low, high = RIGHT[env]
        right = (goes >= low) & (goes <= high)
        out[f"split_right_{letter}"] = round(float(right[dark == env].mean()), 3)
        out[f"trial1_right_{letter}"] = round(float(right[(dark == env) & first].mean()), 3)
        out[f"robots_forage_{letter}"] = round(float(goes[dark == env].mean()), 2)
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--group", default="evo-aclonal-multi_ir_peak2_noise10_seed1_gen2484")
    parser.add_argument("--forager", type=int, default=1)
    parser.add_argument("--per-type", type=int, default=10)
    parser.add_argument("--window-a", type=float, nargs="+", default=[0.6, 0.7, 0.8])
    parser.add_argument("--window-b", type=float, nargs="+", default=[0.2, 0.3, 0.4])
    parser.add_argument("--phase1", nargs="+", choices=PHASE1, default=["still"],
                        help="Phase 1: stand still, or turn until the nest light is in the "
                             "centre camera sector, then stand still (every robot then faces "
                             "the nest centre from where it stands)")
    parser.add_argument("--chooser", nargs="+", choices=list(CHOOSERS), default=["clock"],
                        help="clock: the hand-built clock starts the scan at Phase 2's first "
                             "step; clockless: a decaying charge does (ClocklessChooser)")
    parser.add_argument("--start-heading", choices=["nest_light", "foraging_light"],
                        help="trial.start_heading_towards for these trials (default: the "
                             "group's own model, nest_light)")
    args = parser.parse_args()
    shipped = find_shipped(args.group)
    cfg = shipped.cfg
    if args.start_heading:
        cfg = cfg.with_overrides({"trial": {"start_heading_towards": args.start_heading}},
                                 "--start-heading")
    warm_up()
    out = csv.DictWriter(sys.stdout, FIELDS)
    out.writeheader()
    robots = len(shipped.group)
    for chooser, phase1, wa, wb in itertools.product(args.chooser, args.phase1, args.window_a,
                                                     args.window_b):
        if chooser == "clockless" and phase1 == "still":
            continue              # without a clock it always faces the nest light first
        HeadingChooser.decisions = {}
        group = [CHOOSERS[chooser](shipped.group[args.forager], cfg, (wa, wb), phase1, r)
                 for r in range(robots)]
        row = scores(held_out_controllers(group, cfg, args.per_type, run_seed=1))
        out.writerow({"chooser": chooser, "start_heading": cfg["trial"]["start_heading_towards"],
                      "phase1": phase1,
                      "window_A": wa, "window_B": wb, **row,
                      **split_shares(HeadingChooser.decisions)})
        sys.stdout.flush()


if __name__ == "__main__":
    main()
