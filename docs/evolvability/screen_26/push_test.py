"""What does a lone clone need from its mates to go? A still robot set beside it at Phase 2.

    python docs/evolvability/screen_26/push_test.py GENOTYPE.npy --config RUN/config.yaml \
        [--exit 0.5] [--per-type 40] > push_test.csv

An intervention, not the model. Two robots: the evolved network and a still one that never
moves (wheels 0, a body its IR sees, as a nest-mate at rest). Both live Phase 1 as the trial
makes them; when Phase 2 begins the evolved robot is moved onto the nest-to-light axis, `exit`
nest radii from the nest's edge towards the red light (exit_test.py's placement, heading and
network state kept), and the still robot is set at a 1 cm gap from it: behind it (on the side
away from its heading), ahead, on its left, on its right, or away (outside the nest, 60 cm
off to the side, out of IR range). Rows: per environment and place, the share of trials in
which the evolved robot forages.
"""

import csv
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "screen_17"))
sys.path.insert(0, str(Path(__file__).resolve().parent))
from exit_test import check_exit, genotype_parser, load_genotype, onto_axis  # noqa: E402
from held_out import held_out_controllers  # noqa: E402
from who_goes import light_axis  # noqa: E402

from taskalloc_ros.core.config import load_config  # noqa: E402
from taskalloc_ros.core.params import TASK_F  # noqa: E402
from taskalloc_ros.core.robot import heading_trig  # noqa: E402
from taskalloc_ros.graph.compiled import CompiledCTRNNController, CompiledTrial, warm_up  # noqa: E402

# where the still robot goes, as an angle from the evolved robot's heading (None: away)
PLACES = {"behind": np.pi, "ahead": 0.0, "left": np.pi / 2, "right": -np.pi / 2, "away": None}


class StillRobot:
    """A controller that never moves its wheels."""

    def reset(self) -> None:
        pass

    def act(self, raw: np.ndarray) -> tuple[float, float]:
        return 0.0, 0.0


class PushTrial(CompiledTrial):
    """A compiled trial that places robot 0 near the nest's edge and robot 1 by it at Phase 2."""

    exit, place = 0.5, "behind"

    def advance(self, wheels) -> None:
        super().advance(wheels)
        if self.step != self.model.params.phase1_steps:
            return
        axis = light_axis(self.draws)
        onto_axis(self, 0, PushTrial.exit)
        angle = PLACES[PushTrial.place]
        body = 2.0 * self.model.params.body_radius
        if angle is None:
            self.poses[1, :2] = self.poses[0, :2] + 60.0 * np.array([-axis[1], axis[0]])
        else:
            a = self.poses[0, 2] + angle
            self.poses[1, :2] = self.poses[0, :2] + (body + 1.0) * np.array([np.cos(a), np.sin(a)])
        self.frozen[1] = False
        self.blocked_prev[:] = False
        heading_trig(self.poses, self.trig)


def main() -> None:
    parser = genotype_parser(__doc__)
    parser.add_argument("--exit", type=float, default=0.5)
    args = parser.parse_args()
    check_exit([args.exit])
    cfg = load_config(*args.config, overrides={"trial": {"robots": 2}})
    genotype = load_genotype(args.genotype)
    warm_up()
    PushTrial.exit = args.exit
    out = csv.writer(sys.stdout)
    out.writerow(["place", "environment", "trials", "forage_rate"])
    for place in PLACES:
        PushTrial.place = place
        ev = held_out_controllers([CompiledCTRNNController(genotype, cfg), StillRobot()], cfg,
                                  args.per_type, trial_class=PushTrial)
        forages = ev.tasks[0].reshape(-1, 2)[:, 0] == TASK_F
        env = np.asarray(ev.environments)
        for letter, code in (("A", 0), ("B", 1)):
            out.writerow([place, letter, int((env == code).sum()),
                          round(float(forages[env == code].mean()), 3)])


if __name__ == "__main__":
    main()
