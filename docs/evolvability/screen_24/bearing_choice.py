"""Do evolved robots choose by the red light's bearing? Each robot's task against the bearing.

    python docs/evolvability/screen_24/bearing_choice.py GROUP.npy --config RUN/config.yaml \
        [--per-type 40] [--bins 8] > bearing_choice.csv

For every robot of a group and every held-out trial: the red light's bearing relative to the
robot's heading at Phase 2's first step (degrees counter-clockwise, 0 = straight ahead, 0-360)
and the task it then did (F, P, or neither). Rows: per robot, environment and bearing bin,
the trials and the share in which the robot foraged; after each robot's bins, a row with bin
`all` whose `chi2_p` is the p-value of a chi-square test of its task (forage or not)
against the bearing bin (empty where it always or never forages). Last rows (`robot` = group): per
environment, the variance of the number of foragers per trial against the variance the
robots' own foraging rates would give if they chose independently (sum of p(1 - p)): a ratio
below 1 means their choices are anti-correlated (when one goes, another stays), as a choice
by spread headings makes them (heading_allocator.py), and the share of trials allocated right.
"""

import argparse
import csv
import sys
from pathlib import Path

import numpy as np
from scipy.stats import chi2_contingency

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "screen_17"))
from held_out import held_out_controllers  # noqa: E402

from taskalloc_ros.core.config import load_config  # noqa: E402
from taskalloc_ros.core.params import TASK_F  # noqa: E402
from taskalloc_ros.graph.compiled import CompiledCTRNNController, CompiledTrial, warm_up  # noqa: E402


class BearingTrial(CompiledTrial):
    """A compiled trial that notes each robot's bearing of the red light when Phase 2 begins."""

    bearings: list = []    # one (R,) array per trial, in the order trials are run

    def advance(self, wheels) -> None:
        super().advance(wheels)
        if self.step == self.model.params.phase1_steps:
            x, y, heading = self.poses[:, 0], self.poses[:, 1], self.poses[:, 2]
            to_light = np.arctan2(self.draws.light_y - y, self.draws.light_x - x)
            BearingTrial.bearings.append(np.degrees(to_light - heading) % 360.0)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("group", help="a group .npy (R, 103)")
    parser.add_argument("--config", required=True, help="the run's config.yaml")
    parser.add_argument("--per-type", type=int, default=40)
    parser.add_argument("--bins", type=int, default=8)
    args = parser.parse_args()
    cfg = load_config(args.config)
    group = np.load(args.group)
    warm_up()
    BearingTrial.bearings = []
    ev = held_out_controllers([CompiledCTRNNController(g, cfg) for g in group], cfg,
                              args.per_type, trial_class=BearingTrial)
    tasks = ev.tasks[0].reshape(-1, len(group))
    bearing = np.array(BearingTrial.bearings)
    if bearing.shape != tasks.shape:
        raise SystemExit(f"{len(bearing)} bearings for {len(tasks)} trials: a trial ended "
                         "before Phase 2")
    env = ev.environments
    right = ev.u[0].reshape(-1) == 5.0
    forages = tasks == TASK_F
    width = 360.0 / args.bins
    out = csv.writer(sys.stdout)
    out.writerow(["robot", "environment", "bearing_from", "bearing_to", "trials", "forages",
                  "chi2_p", "count_variance", "independent_variance", "right"])
    for r in range(len(group)):
        for letter, code in (("A", 0), ("B", 1)):
            table = []
            for b in range(args.bins):
                mask = (env == code) & (bearing[:, r] >= b * width) & (bearing[:, r] < (b + 1) * width)
                n, went = int(mask.sum()), int(forages[mask, r].sum())
                table.append((went, n - went))
                out.writerow([r, letter, round(b * width), round((b + 1) * width), n,
                              round(went / n, 3) if n else "", "", "", "", ""])
            table = np.array([row for row in table if sum(row)])
            varies = table[:, 0].sum() not in (0, table.sum())
            out.writerow([r, letter, "all", "", int(table.sum()),
                          round(float(table[:, 0].sum() / table.sum()), 3),
                          round(float(chi2_contingency(table)[1]), 3) if varies else "",
                          "", "", ""])
    for letter, code in (("A", 0), ("B", 1)):
        f = forages[env == code]
        p = f.mean(axis=0)
        out.writerow(["group", letter, "", "", len(f), round(float(f.sum(axis=1).mean()), 3), "",
                      round(float(f.sum(axis=1).var()), 3), round(float(np.sum(p * (1 - p))), 3),
                      round(float(right[env == code].mean()), 3)])
    print(f"# M_bar {ev.M_bar[0]:.4f}", file=sys.stderr)


if __name__ == "__main__":
    main()
