"""Which of five clones goes? Each robot's task against what differs between it and its mates.

    python docs/evolvability/screen_26/who_goes.py GROUP.npy --config RUN/config.yaml \
        [--per-type 40] [--trials-csv FILE] > who_goes.csv

Clones share one network, so whatever splits them into foragers and patrollers is in what
they meet: where they start, what they see and touch in Phase 1, where Phase 2 finds them.
For every robot of every held-out trial this notes, in each environment:

- `start_radius`: distance from the nest centre at the trial's start / nest radius;
- `phase1_ir`: mean over Phase 1 of the robot's strongest IR reading (nest-mates close by);
- `phase1_blocked`: Phase-1 steps in which a move of the robot was undone (contact);
- `p2_radius`: distance from the nest centre when Phase 2 begins / nest radius;
- `p2_towards_light`: that position projected on the nest-to-light axis / nest radius
  (+1: the nest's edge nearest the red light, -1: the far edge);
- `p2_exit_distance`: the way from there to the nest's edge straight towards the red light
  / nest radius (0: at the edge, 2: the far edge);
- `p2_front_rank`: the robot's rank in the group on that axis (0: nearest the light);
- `p2_bearing`: the red light's bearing from the robot's heading then, |degrees| (0: ahead);
- `trial_in_sequence`: 1, 2 or 3 (trials 2 and 3 start where the last left the robots);
- `moved_phase1`: distance travelled in Phase 1 (cm);
- `early_p2_ir`, `early_p2_blocked`: as `phase1_ir` and `phase1_blocked`, over the first 50
  steps of Phase 2 (5 s: the foragers are on their way out of the nest).

Rows: per environment and feature, the mean among robot-trials that foraged and among the
others, the AUC (probability that a forager's value exceeds a non-forager's; 0.5: the
feature says nothing) and the Mann-Whitney p-value. After each environment's features a row
`count`: there `robot_trials` counts trials, `mean_if_forages` is the variance of the number
of foragers per trial, `mean_if_not` the variance that independent choices at the robots' own
rates would give (below it: when one goes, another stays) and `auc` the share of trials
allocated right. `--trials-csv` writes
the per robot-trial table too. `--ir-blind all|phase2` is an intervention, not the model: every
robot's IR channels read only their noise (as with no nest-mate in range), in the whole trial
or from Phase 2 on, while bodies still block each other, to tell what the robots sense of
each other from what they bump into, and when.
"""

import argparse
import csv
import sys
from pathlib import Path

import numpy as np
from scipy.stats import mannwhitneyu

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "screen_17"))
from held_out import held_out_controllers  # noqa: E402

from taskalloc_ros.core.config import load_config  # noqa: E402
from taskalloc_ros.core.params import TASK_F  # noqa: E402
from taskalloc_ros.graph.compiled import CompiledCTRNNController, CompiledTrial, warm_up  # noqa: E402

FEATURES = ("start_radius", "phase1_ir", "phase1_blocked", "moved_phase1", "p2_radius",
            "p2_towards_light", "p2_exit_distance", "p2_front_rank", "p2_bearing", "trial_in_sequence",
            "early_p2_ir", "early_p2_blocked")
EARLY = 50   # the first steps of Phase 2 (5 s) in which the early_p2 features are noted


def light_axis(draws) -> np.ndarray:
    """The unit vector from the nest centre towards the red light."""
    axis = np.array([draws.light_x, draws.light_y])
    return axis / np.hypot(*axis)


class WhoGoesTrial(CompiledTrial):
    """A compiled trial that notes, per robot, what it met before Phase 2."""

    notes: list = []    # one dict of (R,) arrays per trial, in the order trials are run
    ir_blind = ""   # "", "all" or "phase2"

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self._note = {"start_radius": np.hypot(*self.poses[:, :2].T) / self.draws.nest_radius,
                      "phase1_ir": np.zeros(self.robots), "phase1_blocked": np.zeros(self.robots),
                      "moved_phase1": np.zeros(self.robots),
                      "early_p2_ir": np.zeros(self.robots),
                      "early_p2_blocked": np.zeros(self.robots)}
        WhoGoesTrial.notes.append(self._note)

    def read_sensors(self) -> np.ndarray:
        raw = super().read_sensors()
        p1 = self.model.params.phase1_steps
        if WhoGoesTrial.ir_blind == "all" or (WhoGoesTrial.ir_blind == "phase2" and self.step >= p1):
            raw[:, :8] = np.clip(self.draws.ir_noise[self.step], 0.0, 1.0)
        if self.step < p1:
            self._note["phase1_ir"] += raw[:, :8].max(axis=1) / p1
        elif self.step < p1 + EARLY:
            self._note["early_p2_ir"] += raw[:, :8].max(axis=1) / EARLY
        return raw

    def advance(self, wheels) -> None:
        before = self.poses[:, :2].copy()
        super().advance(wheels)
        p1 = self.model.params.phase1_steps
        if self.step <= p1:
            self._note["phase1_blocked"] += self.blocked_now.any(axis=1)
            self._note["moved_phase1"] += np.hypot(*(self.poses[:, :2] - before).T)
        if p1 < self.step <= p1 + EARLY:
            self._note["early_p2_blocked"] += self.blocked_now.any(axis=1)
        if self.step == p1:
            x, y, heading = self.poses[:, 0], self.poses[:, 1], self.poses[:, 2]
            radius = self.draws.nest_radius
            towards = self.poses[:, :2] @ light_axis(self.draws) / radius
            to_light = np.arctan2(self.draws.light_y - y, self.draws.light_x - x)
            bearing = (np.degrees(to_light - heading) + 180.0) % 360.0 - 180.0
            to_u = np.stack([np.cos(to_light), np.sin(to_light)])
            along = (x * to_u[0] + y * to_u[1]) / radius
            exit_distance = -along + np.sqrt(np.maximum(along ** 2 - (x * x + y * y) / radius ** 2
                                                        + 1.0, 0.0))
            self._note.update(p2_radius=np.hypot(x, y) / radius, p2_towards_light=towards,
                              p2_exit_distance=exit_distance,
                              p2_front_rank=np.argsort(np.argsort(-towards)).astype(float),
                              p2_bearing=np.abs(bearing))


def load_group(path: str, cfg) -> np.ndarray:
    """A group (R, genes) from a .npy: a group as saved, or one genotype cloned R times."""
    group = np.load(path)
    if group.ndim == 1:   # one genotype: its clones, as many as the config's robots
        group = np.tile(group, (int(cfg["trial"]["robots"]), 1))
    return group


def auc(went: np.ndarray, stayed: np.ndarray) -> tuple[float, float]:
    """P(forager's value > non-forager's) (ties half) and the two-sided Mann-Whitney p."""
    if len(went) == 0 or len(stayed) == 0 or np.ptp(np.r_[went, stayed]) == 0:
        return float("nan"), float("nan")
    u, p = mannwhitneyu(went, stayed, alternative="two-sided")
    return float(u) / (len(went) * len(stayed)), float(p)


def robot_trials(group: np.ndarray, cfg, per_type: int, ir_blind: str = ""):
    """Per robot-trial features (T, R), tasks (T, R), environment codes (T,), right (T,), M_bar."""
    warm_up()
    WhoGoesTrial.notes = []
    WhoGoesTrial.ir_blind = ir_blind
    ev = held_out_controllers([CompiledCTRNNController(g, cfg) for g in group], cfg, per_type,
                              trial_class=WhoGoesTrial)
    tasks = ev.tasks[0].reshape(-1, len(group))
    notes = WhoGoesTrial.notes
    if len(notes) != len(tasks):
        raise SystemExit(f"{len(notes)} trials noted for {len(tasks)} evaluated")
    nan = np.full(len(group), np.nan)
    rows = {f: np.array([np.broadcast_to(n.get(f, nan), (len(group),)) for n in notes],
                        dtype=float)
            for f in FEATURES if f != "trial_in_sequence"}
    rows["trial_in_sequence"] = np.tile(np.arange(1, 4), len(tasks) // 3)[:, None] \
        * np.ones((1, len(group)))
    right = ev.u[0].reshape(-1) == 5.0
    return rows, tasks, np.asarray(ev.environments), right, float(ev.M_bar[0])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("group", help="a group .npy (R, 103), or one genotype (103,) cloned")
    parser.add_argument("--config", required=True, nargs="+",
                        help="the run's config.yaml (and overlays, in order)")
    parser.add_argument("--per-type", type=int, default=40)
    parser.add_argument("--trials-csv", help="also write the per robot-trial table here")
    parser.add_argument("--ir-blind", choices=["all", "phase2"], default="",
                        help="intervention: IR channels read noise only (bodies still block), "
                             "in the whole trial or from Phase 2 on")
    args = parser.parse_args()
    cfg = load_config(*args.config)
    group = load_group(args.group, cfg)
    rows, tasks, env, right, m_bar = robot_trials(group, cfg, args.per_type, args.ir_blind)
    print(f"# M_bar {m_bar:.4f}", file=sys.stderr)
    forages = tasks == TASK_F
    out = csv.writer(sys.stdout)
    out.writerow(["environment", "feature", "robot_trials", "forage_rate", "mean_if_forages",
                  "mean_if_not", "auc", "mannwhitney_p"])
    reached = np.isfinite(rows["p2_bearing"][:, 0])   # trials that did not end before Phase 2
    print(f"# {int((~reached).sum())} of {len(reached)} trials ended before Phase 2 "
          "(left out of the feature rows)", file=sys.stderr)
    for letter, code in (("A", 0), ("B", 1)):
        mask = env == code
        f = forages[mask & reached].ravel()
        for name in FEATURES:
            v = rows[name][mask & reached].ravel()
            a, p = auc(v[f], v[~f])
            out.writerow([letter, name, len(v), round(float(f.mean()), 3),
                          round(float(v[f].mean()), 3) if f.any() else "",
                          round(float(v[~f].mean()), 3) if (~f).any() else "",
                          round(a, 3), f"{p:.2g}"])
        p = forages[mask].mean(axis=0)
        counts = forages[mask].sum(axis=1)
        out.writerow([letter, "count", int(mask.sum()), round(float(forages[mask].mean()), 3),
                      round(float(counts.var()), 3), round(float(np.sum(p * (1 - p))), 3),
                      round(float(right[mask].mean()), 3), ""])
    if args.trials_csv:
        with open(args.trials_csv, "w", newline="") as handle:
            w = csv.writer(handle)
            w.writerow(["trial", "environment", "robot", "forages", *FEATURES])
            for t in range(len(tasks)):
                for r in range(len(group)):
                    w.writerow([t, "AB"[env[t]], r, int(forages[t, r]),
                                *(round(float(rows[n][t, r]), 4) for n in FEATURES)])


if __name__ == "__main__":
    main()
