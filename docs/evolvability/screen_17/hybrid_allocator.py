"""Can Phase-1 contacts decide who goes? Evolved forager and patroller, a hand-built choice.

    python docs/evolvability/screen_17/hybrid_allocator.py [--group NAME] [--forager 1] \
        [--patroller 2] [--per-type 10] > hybrid_allocator.csv

The fair test the first hand-built allocator (contact_allocator.py) could not be: five
identical robots, each running two evolved networks of a shipped group (examples/groups, under
the model it was evolved under) on its own sensors every step, a forager (robot `--forager`,
which forages in most trials of either environment) and a patroller (robot `--patroller`).
Each robot drives with the patroller's wheels through Phase 1 and counts the steps in which it
touches a nest-mate (an IR reading above 0.3): ahead of it (IR0, IR1, IR6, IR7) and not behind
(`front`), behind and not ahead (`rear`), or either (`any`). At Phase 2's first step it
forages (the forager's wheels to the end of the trial) if that count reaches its floor's
threshold, and patrols otherwise. A robot counts the trial's steps itself (900 per trial):
a hand-built clock, not something its networks have.

Rows (held-out stream, `--per-type` ABA + `--per-type` BAB t-sequences):
- `all_forage`, `all_patrol`: every robot forages / patrols, the two networks' reference;
- `threshold`: a grid of thresholds for each rule, as evaluated;
- `best_split`: for each rule, the thresholds that would split the most trials right, from
  the counts of a run in which no robot ever forages (so that no choice moves a robot before
  a later trial's Phase 1): per environment, the share of trials in which the number of robots
  at or above the threshold is a right allocation (3-4 foragers in Env A, 1-2 in B), at the
  best threshold of each environment, if every forager then completed its visit.
"""

import argparse
import csv
import sys

import numpy as np

from held_out import held_out_controllers, scores

from taskalloc_ros.core.params import FLOOR
from taskalloc_ros.graph.compiled import CompiledCTRNNController, warm_up
from taskalloc_ros.postevaluation.shipped import find_shipped

CONTACT = 0.3
AHEAD, BEHIND = (0, 1, 6, 7), (2, 3, 4, 5)
RULES = ("front", "rear", "any")
GRID = ((1, 20), (5, 40), (10, 60), (20, 80))   # (Env A threshold, Env B threshold)
RIGHT = {True: (3, 4), False: (1, 2)}            # foragers of a right allocation: Env A, Env B
FIELDS = ["kind", "rule", "threshold_A", "threshold_B", "M_bar", "correct_A", "correct_B",
          "foragers_A", "foragers_B", "collisions"]


class Hybrid:
    """One robot: two evolved networks, a Phase-1 contact count and a hand-built choice."""

    decisions: list = []   # (dark floor, count) of every choice, for best_split

    def __init__(self, forager, patroller, cfg, rule: str, thresholds: tuple[float, float]):
        self.forager = CompiledCTRNNController(forager, cfg)
        self.patroller = CompiledCTRNNController(patroller, cfg)
        self.rule, self.thresholds = rule, thresholds
        self.steps, self.phase1 = int(cfg["trial"]["steps"]), int(cfg["trial"]["phase1_steps"])
        self.reset()

    def reset(self) -> None:
        self.forager.reset()
        self.patroller.reset()
        self.clock, self.count, self.forages = 0, 0, False

    def touches(self, raw) -> bool:
        ahead = max(raw[i] for i in AHEAD) > CONTACT
        behind = max(raw[i] for i in BEHIND) > CONTACT
        return {"front": ahead and not behind, "rear": behind and not ahead,
                "any": ahead or behind}[self.rule]

    def act(self, raw) -> tuple[float, float]:
        step = self.clock % self.steps
        self.clock += 1
        forager, patroller = self.forager.act(raw), self.patroller.act(raw)
        if step == 0:
            self.count, self.forages = 0, False
        if step < self.phase1:
            self.count += self.touches(raw)
        elif step == self.phase1:
            dark = bool(raw[FLOOR] > 0.75)
            Hybrid.decisions.append((dark, self.count))
            self.forages = self.count >= self.thresholds[0 if dark else 1]
        return forager if self.forages else patroller


def evaluate(shipped, args, rule: str, thresholds) -> dict:
    """One setting's row, and the choices its robots made."""
    Hybrid.decisions = []
    group = [Hybrid(shipped.group[args.forager], shipped.group[args.patroller], shipped.cfg,
                    rule, thresholds) for _ in range(len(shipped.group))]
    return scores(held_out_controllers(group, shipped.cfg, args.per_type, run_seed=1))


def best_split(decisions: list, robots: int) -> dict:
    """Per environment, the best threshold's share of trials split into a right allocation."""
    trials = np.array(decisions, dtype=np.int64).reshape(-1, robots, 2)
    dark, counts = trials[:, 0, 0].astype(bool), trials[:, :, 1]
    row = {}
    for letter, env in (("A", True), ("B", False)):
        low, high = RIGHT[env]
        shares = [(float(np.mean((n >= low) & (n <= high))), t)
                  for t in range(int(counts.max()) + 2)
                  for n in [(counts[dark == env] >= t).sum(axis=1)]]
        share, threshold = max(shares)
        row[f"threshold_{letter}"], row[f"correct_{letter}"] = threshold, round(share, 3)
    return row


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--group", default="evo-aclonal-multi_ir_peak2_noise10_seed1_gen2484")
    parser.add_argument("--forager", type=int, default=1)
    parser.add_argument("--patroller", type=int, default=2)
    parser.add_argument("--per-type", type=int, default=10)
    args = parser.parse_args()
    shipped = find_shipped(args.group)
    warm_up()
    out = csv.DictWriter(sys.stdout, FIELDS)
    out.writeheader()
    never = float("inf")
    for kind, thresholds in (("all_forage", (0, 0)), ("all_patrol", (never, never))):
        out.writerow({"kind": kind, **evaluate(shipped, args, "any", thresholds)})
    for rule in RULES:
        for thresholds in GRID:
            out.writerow({"kind": "threshold", "rule": rule, "threshold_A": thresholds[0],
                          "threshold_B": thresholds[1],
                          **evaluate(shipped, args, rule, thresholds)})
        evaluate(shipped, args, rule, (never, never))
        out.writerow({"kind": "best_split", "rule": rule,
                      **best_split(Hybrid.decisions, len(shipped.group))})
        sys.stdout.flush()


if __name__ == "__main__":
    main()
