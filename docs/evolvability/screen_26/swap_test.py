"""Is the choice made by where a robot is, or already in its network? Swap places at Phase 2.

    python docs/evolvability/screen_26/swap_test.py GENOTYPE.npy --config RUN/config.yaml \
        [--per-type 40] > swap_test.csv

An intervention, not the model. When Phase 2 begins, the robot at the front of the queue
(nearest the red light along the nest-to-light axis, who_goes.py's `p2_front_rank` 0) and the
robot at its back (rank R - 1) trade places: each takes the other's position and heading and
keeps its own network state. For clones the network is all that differs between them, so if
the choice was already made in Phase 1 the robot that was in front still goes from the back;
if it is made by where a robot stands when the red light comes on, the one moved to the front
goes. Rows: per environment and condition (`none`, `swapped`), the forage rate of the robot
that was at the front before the swap and of the one that was at the back, and M_bar.
"""

import argparse
import csv
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "screen_17"))
sys.path.insert(0, str(Path(__file__).resolve().parent))
from held_out import held_out_controllers  # noqa: E402
from who_goes import light_axis, load_group  # noqa: E402

from taskalloc_ros.core.config import load_config  # noqa: E402
from taskalloc_ros.core.params import TASK_F  # noqa: E402
from taskalloc_ros.core.robot import heading_trig  # noqa: E402
from taskalloc_ros.graph.compiled import CompiledCTRNNController, CompiledTrial, warm_up  # noqa: E402


class SwapTrial(CompiledTrial):
    """A compiled trial whose front and back robots trade places when Phase 2 begins."""

    swap = False
    ends: list = []    # per trial: (front robot, back robot) before any swap

    def advance(self, wheels) -> None:
        super().advance(wheels)
        if self.step != self.model.params.phase1_steps:
            return
        towards = self.poses[:, :2] @ light_axis(self.draws)
        front, back = int(np.argmax(towards)), int(np.argmin(towards))
        SwapTrial.ends.append((front, back))
        if SwapTrial.swap and not (self.frozen[front] or self.frozen[back]):
            self.poses[[front, back]] = self.poses[[back, front]]
            heading_trig(self.poses, self.trig)
            self.blocked_prev[:] = False


def run(group: np.ndarray, cfg, per_type: int, swap: bool):
    SwapTrial.swap, SwapTrial.ends = swap, []
    ev = held_out_controllers([CompiledCTRNNController(g, cfg) for g in group], cfg, per_type,
                              trial_class=SwapTrial)
    tasks = ev.tasks[0].reshape(-1, len(group))
    if len(SwapTrial.ends) != len(tasks):
        raise SystemExit("a trial ended before Phase 2: no place to swap")
    return tasks == TASK_F, np.array(SwapTrial.ends), np.asarray(ev.environments), float(ev.M_bar[0])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("group", help="one genotype (103,), cloned, or a group (R, 103)")
    parser.add_argument("--config", required=True, nargs="+",
                        help="the run's config.yaml (and overlays, in order)")
    parser.add_argument("--per-type", type=int, default=40)
    args = parser.parse_args()
    cfg = load_config(*args.config)
    group = load_group(args.group, cfg)
    warm_up()
    out = csv.writer(sys.stdout)
    out.writerow(["environment", "swap", "trials", "forage_rate_was_front",
                  "forage_rate_was_back", "foragers_per_trial", "M_bar"])
    for swap in (False, True):
        forages, ends, env, m_bar = run(group, cfg, args.per_type, swap)
        rows = np.arange(len(ends))
        was_front, was_back = forages[rows, ends[:, 0]], forages[rows, ends[:, 1]]
        for letter, code in (("A", 0), ("B", 1)):
            m = env == code
            out.writerow([letter, "swapped" if swap else "none", int(m.sum()),
                          round(float(was_front[m].mean()), 3), round(float(was_back[m].mean()), 3),
                          round(float(forages[m].sum(axis=1).mean()), 2), round(m_bar, 4)])


if __name__ == "__main__":
    main()
