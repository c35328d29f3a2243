"""How near the nest's edge must a robot be to go? A lone clone moved there at Phase 2.

    python docs/evolvability/screen_26/exit_test.py GENOTYPE.npy --config RUN/config.yaml \
        [--exit 0.1 0.3 ... 1.9] [--per-type 40] > exit_test.csv

An intervention, not the model. One robot alone (`trial.robots` 1) lives Phase 1 as the
trial makes it; when Phase 2 begins it is moved onto the nest-to-light axis so that its way to
the nest's edge straight towards the red light is `exit` nest radii (0.1: just inside the
edge on the light's side; 1: the centre; 1.9: near the far edge), keeping its heading and
its network state. Rows: per environment and distance, the share of trials in which it
forages (visits the site in Phase 2).
"""

import argparse
import csv
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "screen_17"))
sys.path.insert(0, str(Path(__file__).resolve().parent))
from held_out import held_out_controllers  # noqa: E402
from who_goes import light_axis  # noqa: E402

from taskalloc_ros.core.config import load_config  # noqa: E402
from taskalloc_ros.core.params import TASK_F  # noqa: E402
from taskalloc_ros.core.robot import heading_trig  # noqa: E402
from taskalloc_ros.graph.compiled import CompiledCTRNNController, CompiledTrial, warm_up  # noqa: E402


def onto_axis(trial, robot: int, exit_distance: float) -> None:
    """Move a robot onto the nest-to-light axis, `exit_distance` nest radii from the edge."""
    trial.poses[robot, :2] = (1.0 - exit_distance) * trial.draws.nest_radius * light_axis(trial.draws)


def check_exit(distances) -> None:
    for e in distances:
        if not 0.0 <= e <= 2.0:
            raise SystemExit(f"--exit {e}: a way to the edge of 0 to 2 nest radii")


def genotype_parser(doc: str) -> argparse.ArgumentParser:
    """The arguments every lone-clone test takes: a genotype, the run's config, per_type."""
    parser = argparse.ArgumentParser(description=doc.splitlines()[0])
    parser.add_argument("genotype", help="one genotype (103,)")
    parser.add_argument("--config", required=True, nargs="+",
                        help="the run's config.yaml (and overlays, in order)")
    parser.add_argument("--per-type", type=int, default=40)
    return parser


def load_genotype(path: str) -> np.ndarray:
    genotype = np.load(path)
    if genotype.ndim != 1:
        raise SystemExit(f"{path}: shape {genotype.shape}, expected one genotype (103,)")
    return genotype


class ExitTrial(CompiledTrial):
    """A compiled trial whose robots are moved to a given way from the nest's edge at Phase 2."""

    exit = 1.0

    def advance(self, wheels) -> None:
        super().advance(wheels)
        if self.step == self.model.params.phase1_steps:
            onto_axis(self, 0, ExitTrial.exit)
            heading_trig(self.poses, self.trig)


def main() -> None:
    parser = genotype_parser(__doc__)
    parser.add_argument("--exit", type=float, nargs="+",
                        default=[0.1, 0.3, 0.5, 0.7, 0.9, 1.1, 1.3, 1.5, 1.7, 1.9])
    args = parser.parse_args()
    check_exit(args.exit)
    cfg = load_config(*args.config, overrides={"trial": {"robots": 1}})
    genotype = load_genotype(args.genotype)
    warm_up()
    out = csv.writer(sys.stdout)
    out.writerow(["exit_distance", "environment", "trials", "forage_rate"])
    for e in args.exit:
        ExitTrial.exit = e
        ev = held_out_controllers([CompiledCTRNNController(genotype, cfg)], cfg, args.per_type,
                                  trial_class=ExitTrial)
        forages = ev.tasks[0].reshape(-1) == TASK_F
        env = np.asarray(ev.environments)
        for letter, code in (("A", 0), ("B", 1)):
            out.writerow([e, letter, int((env == code).sum()),
                          round(float(forages[env == code].mean()), 3)])


if __name__ == "__main__":
    main()
