"""What a forager costs its group, and how much of that is the way back.

    python docs/evolvability/forager_cost.py [GROUP.npy | SHIPPED_NAME] [--per-type 20]
        [--config RUN_DIR/config.yaml]

Eq. (5) scores the nest term 2 x (share of robot-steps in the nest in Phase 1) x (share in
Phase 3), so a forager costs its group 2/R of its own share of Phase 3 spent outside the
nest (R = 5: 0.4 x that share), on top of any collisions. Beside the one reader that would
make Env A right, a second forager gains 2/R = 0.4 of U in Env A only and pays this cost in
both environments (seventh screen), so whether a two-forager team pays depends on it.

This runs the reference core on the held-out stream (2 x per-type t-sequences) with a Trial
that records every robot's pose each step, and reports, per robot that foraged (task F):
its share of Phase 3 in the nest, where it was when Phase 3 began (distance from the red
light and from the nest's edge), the steps it took to be back in the nest, and the fewest
steps the way back could take at full speed in a straight line (the gap to the nest's edge
over max speed x cycle), plus where it stayed during its visit. `--ceiling` prints the best
M_bar a group can reach when its foragers wait at the site until Phase 3 begins. The default group is the
shipped evo-aclonal-single group; a .npy group runs under --config (default: that group's).
"""

import argparse

import numpy as np

import taskalloc_ros  # noqa: F401  (registers the engines)
from hand_reader import SHIPPED
from taskalloc_ros.core.config import load_config
from taskalloc_ros.core.ctrnn import CTRNNController
from taskalloc_ros.core.evaluate import evaluate_controllers
from taskalloc_ros.core.params import TASK_F
from taskalloc_ros.core.randomness import STREAM_POSTEVALUATION
from taskalloc_ros.core.trial import Trial
from taskalloc_ros.postevaluation.selection import postevaluation_sequences
from taskalloc_ros.postevaluation.shipped import find_shipped

TRIALS = []


class PoseTrial(Trial):
    """The core's Trial, keeping every step's poses and phase."""

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self.path, self.phases = [], []
        TRIALS.append(self)

    def advance(self, wheels):
        self.phases.append(self.phase)
        super().advance(wheels)
        self.path.append(self.poses[:, :2].copy())


def forager_rows(trial, task_row, cfg):
    """One dict per robot of the trial that foraged."""
    path, phases = np.array(trial.path), np.array(trial.phases)
    light = np.array([trial.draws.light_x, trial.draws.light_y])
    radius = trial.draws.nest_radius
    from_nest = np.hypot(path[..., 0], path[..., 1])            # (steps, R)
    from_light = np.hypot(path[..., 0] - light[0], path[..., 1] - light[1])
    per_step = cfg["robot"]["max_speed_cm_s"] * cfg["trial"]["cycle_s"]
    site = cfg["world"]["foraging_site_radius_cm"]
    phase3 = np.flatnonzero(phases == 3)
    rows = []
    for r in np.flatnonzero(np.asarray(task_row) == TASK_F):
        if phase3.size == 0:
            continue
        start = phase3[0]
        gap = max(from_nest[start - 1, r] - radius, 0.0)       # to the nest's edge
        inside = from_nest[phase3, r] < radius
        back = int(np.argmax(inside)) if inside.any() else len(phase3)
        at_site = (phases == 2) & (from_light[:, r] < site)
        rows.append({"phase3_in_nest": inside.mean(),
                     "from_light_at_phase3": from_light[start - 1, r],
                     "from_edge_at_phase3": gap,
                     "steps_back": back,
                     "fewest_steps_back": gap / per_step,
                     "phase3_in_nest_if_straight": max(1.0 - gap / per_step / len(phase3), 0.0),
                     "from_light_at_site": float(np.median(from_light[at_site, r]))
                     if at_site.any() else float("nan"),
                     "phase2_steps_at_site": int(at_site.sum())})
    return rows


def ceiling(cfg, wait_cm, turn_steps, samples=200_000, seed=0):
    """The best M_bar of a group whose foragers wait wait_cm from the red light until Phase 3
    and then go straight home at full speed (after turn_steps): every trial right, no
    collisions, the best of the paper's teams (three foragers in Env A, one or two in B).
    Nest radius, light distance and Phase 2's length drawn from the config's ranges."""
    rng = np.random.default_rng(seed)
    world, trial = cfg["world"], cfg["trial"]
    radius = rng.uniform(*world["nest_radius_range_cm"], samples)
    distance = rng.uniform(*world["foraging_light_distance_range_cm"], samples)
    low, high = trial["phase2_steps_range"]
    phase3 = trial["steps"] - trial["phase1_steps"] - rng.integers(low, high + 1, samples)
    per_step = cfg["robot"]["max_speed_cm_s"] * cfg["trial"]["cycle_s"]
    steps_back = np.maximum(distance - wait_cm - radius, 0.0) / per_step + turn_steps
    away = 1.0 - np.clip(1.0 - steps_back / phase3, 0.0, 1.0)
    robots = int(trial["robots"])

    def m_ev(foragers):
        return float(np.mean(2.0 * (1.0 - foragers * away / robots) + 5.0))

    return max((m_ev(3) + m_ev(b)) / 2.0 for b in (1, 2))


def print_ceilings(cfg):
    site = cfg["world"]["foraging_site_radius_cm"]
    print("ceiling of M_bar, foragers waiting until Phase 3 (straight home at full speed):")
    for wait in (5.0, site / 2, site):
        for turn in (0, 10):
            print(f"  {wait:4.1f} cm from the light, {turn:2d} steps to turn: "
                  f"{ceiling(cfg, wait, turn):.3f}")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("group", nargs="?", default=SHIPPED)
    parser.add_argument("--ceiling", action="store_true",
                        help="print only the ceiling of M_bar when foragers wait at the site "
                             "until Phase 3, 5 cm, half and all the site's radius from the light")
    parser.add_argument("--per-type", type=int, default=20)
    parser.add_argument("--config", help="the run's config.yaml (for a .npy group)")
    args = parser.parse_args()
    if args.ceiling:
        print_ceilings(find_shipped(SHIPPED).cfg)
        return
    if args.group.endswith(".npy"):
        group = np.load(args.group)
        cfg = load_config(args.config) if args.config else find_shipped(SHIPPED).cfg
    else:
        shipped = find_shipped(args.group)
        group, cfg = shipped.group, shipped.cfg
    controllers = [[CTRNNController(g, cfg) for g in group]]
    ev = evaluate_controllers(controllers, cfg, run_seed=1, stream=STREAM_POSTEVALUATION,
                              sequences=postevaluation_sequences(args.per_type),
                              trial_class=PoseTrial)
    tasks = ev.tasks[0].reshape(len(TRIALS), -1)
    rows = [row for trial, task_row in zip(TRIALS, tasks)
            for row in forager_rows(trial, task_row, cfg)]
    robots = group.shape[0]
    print(f"{len(TRIALS)} trials, M_bar {ev.M_bar[0]:.3f}, {len(rows)} forager-trials, "
          f"{ev.collisions[0].mean():.2f} collisions per trial")
    if not rows:
        return
    mean = {key: float(np.nanmean([row[key] for row in rows])) for key in rows[0]}
    for key, value in mean.items():
        print(f"  {key}: {value:.2f}")
    print(f"  each forager's cost in M_ev: {2.0 / robots * (1.0 - mean['phase3_in_nest']):.3f} "
          f"(2/R x its share of Phase 3 outside the nest); straight home at full speed from "
          f"where it was: {2.0 / robots * (1.0 - mean['phase3_in_nest_if_straight']):.3f}")


if __name__ == "__main__":
    main()
