"""A floor reader built by hand in the defaults' gene space: can the network hold the reading?

    python docs/evolvability/hand_reader.py [--out reader.npy] [--per-type 40] [--set K=V ...]

The robot X is written as network parameters (then encoded as genes in [0, 1] under the
shipped group's config: weights and biases in [-4, 4], gain in [1, 8]) and put in the team
(F, F, X, P1, P2) of reader_search.py, with F and P taken from the shipped evo-aclonal-single
group (robot 1 forages in every trial, robots 0 and 2 never). X's design, all inter-neurons
with tau = 0.1 s (they follow their input at once):

* sensor neurons at g = 8, beta_I = -4: a camera bit reads 0.018 (off) or 0.982 (on), the
  floor neuron 0.018 on white, 0.50 on light grey, 0.98 on dark grey;
* h0, turn: +4 from the left camera sector (green and red), -4 from the right one, and IR
  (left -4, right +4, front +4) so that it turns away from nest-mates;
* h1, "a light ahead": +4 from the centre sector (green and red), -4 from IR front, and the
  light-grey band (-4 h2 + 4 h3) so that the floor of Env B weakens it;
* h2 = sigma(4 floor - 1) "on a nest floor", h3 = sigma(4 floor - 3) "on the dark floor",
  h4 a copy of h3: h2 - h3 is 0.23 on white, 0.46 on light grey, 0.23 on dark grey, the one
  answer that is not monotone in the floor;
* wheels: both +4 h1 (go to the light ahead), h0 turns them (-3 / +3), a spin of 1.5, and
  h2 - h3 spins them (+4 / -4 left, -4 / +4 right): on light grey the robot turns on the spot
  instead of leaving for the red light; on dark grey and outside it goes; beta_O = -0.5.

Printed: the team on the held-out stream (E = 2 x per-type t-sequences): M_bar, the share of
trials correctly allocated in each environment, what X does in each, collisions and early
ends; then the same for a group of five clones of X.
"""

import argparse

import numpy as np
import yaml

import taskalloc_ros  # noqa: F401  (registers the engines)
from taskalloc_ros.core.ctrnn import N_GENES, decode_genotype
from taskalloc_ros.core.evaluate import evaluate_groups
from taskalloc_ros.core.logistic import sigmoid
from taskalloc_ros.core.params import TASK_F, TASK_P
from taskalloc_ros.core.randomness import STREAM_POSTEVALUATION
from taskalloc_ros.postevaluation.evolvability import postevaluation_sequences
from taskalloc_ros.postevaluation.shipped import find_shipped

SHIPPED = "evo-aclonal-single_seed1_gen2467"
FORAGER, PATROLLERS = 1, (0, 2)
X = 2               # X's place in the team (F, F, X, P1, P2)
IR_FRONT, IR_LEFT, IR_BACK, IR_RIGHT, FLOOR, G_LEFT, G_CENTRE, G_RIGHT, R_LEFT, R_CENTRE, \
    R_RIGHT = range(11)
INTER = 11          # row of inter-neuron 0 in the (16, 5) weight matrix
DESIGN = dict(turn=3.0, forward=4.0, band=4.0, spin=1.5, ir=4.0, beta_o=-0.5, floor=4.0,
              nest_bias=-1.0, dark_bias=-3.0)
# the same reader for weights and biases in [-8, 8]: sharper floor thresholds, a stronger band
DESIGN_WIDE8 = dict(DESIGN, band=8.0, floor=8.0, nest_bias=-2.0, dark_bias=-6.0)


def encode(weights, motor, tau, beta_i, beta_inter, beta_o, gain, cfg) -> np.ndarray:
    """Genes in [0, 1] of network parameters, the inverse of core.ctrnn.decode_genotype."""
    c = cfg["ctrnn"]
    (w_lo, w_hi), (b_lo, b_hi) = c["weight_range"], c["bias_range"]
    (t_lo, t_hi), (k_lo, k_hi) = c["tau_exponent_range"], c["gain_range"]
    genes = np.empty(N_GENES)
    genes[0:80] = (np.ravel(weights) - w_lo) / (w_hi - w_lo)
    genes[80:90] = (np.ravel(motor) - w_lo) / (w_hi - w_lo)
    genes[90:95] = (np.log10(tau) - t_lo) / (t_hi - t_lo)
    genes[95] = (beta_i - b_lo) / (b_hi - b_lo)
    genes[96:101] = (np.asarray(beta_inter) - b_lo) / (b_hi - b_lo)
    genes[101] = (beta_o - b_lo) / (b_hi - b_lo)
    genes[102] = (gain - k_lo) / (k_hi - k_lo)
    if genes.min() < -1e-12 or genes.max() > 1 + 1e-12:
        worst = int(np.argmax(np.abs(genes - 0.5)))
        raise ValueError(f"a parameter lies outside its gene range (gene {worst})")
    return np.clip(genes, 0.0, 1.0)


def floor_reader(cfg, d=DESIGN) -> np.ndarray:
    """The hand-built reader's genes (module docstring)."""
    white = sigmoid(-4.0)                      # the floor neuron's rate on white (g = 8, beta_I = -4)
    band_on_white = (sigmoid(d["floor"] * white + d["nest_bias"])
                     - sigmoid(d["floor"] * white + d["dark_bias"]))
    w = np.zeros((16, 5))
    w[[G_LEFT, R_LEFT], 0], w[[G_RIGHT, R_RIGHT], 0] = 4.0, -4.0           # h0: turn
    w[IR_LEFT, 0], w[IR_RIGHT, 0], w[IR_FRONT, 0] = -d["ir"], d["ir"], d["ir"]
    w[[G_CENTRE, R_CENTRE], 1], w[IR_FRONT, 1] = 4.0, -d["ir"]              # h1: light ahead
    w[INTER + 2, 1], w[INTER + 3, 1] = -d["band"], d["band"]
    w[FLOOR, 2:5] = d["floor"]                                              # h2, h3, h4: floor
    beta_inter = [0.0, -2.0 + band_on_white * d["band"], d["nest_bias"], d["dark_bias"],
                  d["dark_bias"]]
    motor = np.zeros((5, 2))                                                # (left, right)
    motor[0] = [-d["turn"] + d["spin"], d["turn"] - d["spin"]]
    motor[1] = [d["forward"], d["forward"]]
    motor[2] = [d["band"], -d["band"]]
    motor[3] = [-d["band"], d["band"]]
    return encode(w, motor, np.full(5, 0.1), -4.0, beta_inter, d["beta_o"], 8.0, cfg)


def team(F, P1, P2, x) -> np.ndarray:
    """The team (F, F, X, P1, P2): correct in Env A when X forages, in Env B when it patrols."""
    return np.stack([F, F, x, P1, P2])


def wide8(cfg, genotypes):
    """(cfg with weights and biases in [-8, 8], the same networks as genes of that cfg)."""
    wider = cfg.with_overrides({"ctrnn": {"weight_range": [-8.0, 8.0],
                                          "bias_range": [-8.0, 8.0]}}, source="wide8")
    return wider, team_for(cfg, wider, genotypes)


def team_for(cfg_from, cfg_to, genotypes) -> np.ndarray:
    """The same networks (decoded under cfg_from) as genes under cfg_to's ranges."""
    out = []
    for genes in genotypes:
        phys = decode_genotype(genes, cfg_from)
        out.append(encode(phys[0:80], phys[80:90], phys[90:95], phys[95], phys[96:101],
                          phys[101], phys[102], cfg_to))
    return np.array(out)


def with_settings(cfg, items):
    """cfg with each "section.key=value" of items (a script's --set) applied, values as YAML."""
    for item in items:
        key, value = item.split("=", 1)
        section, name = key.split(".", 1)
        cfg = cfg.with_overrides({section: {name: yaml.safe_load(value)}}, source="--set")
    return cfg


def setup(in_wide8: bool = False, design: dict | None = None):
    """(cfg, F, P1, P2, X): the shipped team and the reader, in the defaults' or [-8, 8] genes."""
    shipped = find_shipped(SHIPPED)
    cfg, group = shipped.cfg, shipped.group
    if in_wide8:
        cfg, group = wide8(cfg, group)
    x = floor_reader(cfg, design or (DESIGN_WIDE8 if in_wide8 else DESIGN))
    return cfg, group[FORAGER], group[PATROLLERS[0]], group[PATROLLERS[1]], x, shipped.seed


def report(name, ev, i, environments, x):
    """One line: M_bar, correct shares, what robot(s) x do in A and B, collisions, early ends."""
    u, tasks = ev.u[i].reshape(-1), ev.tasks[i].reshape(ev.u[i].size, -1)
    does = {(task, e): float(np.mean(tasks[environments == e][:, x] == code))
            for task, code in (("F", TASK_F), ("P", TASK_P)) for e in (0, 1)}
    print(f"{name}: M_bar {ev.M_bar[i]:.3f}, correct A {np.mean(u[environments == 0] == 5):.2f}, "
          f"B {np.mean(u[environments == 1] == 5):.2f}; X forages A {does['F', 0]:.2f}, "
          f"B {does['F', 1]:.2f}, patrols A {does['P', 0]:.2f}, B {does['P', 1]:.2f}; "
          f"collisions {ev.collisions[i].mean():.2f}, early ends {ev.early_end[i].mean():.2f}")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", help="write the reader's genes here (.npy)")
    parser.add_argument("--per-type", type=int, default=40)
    parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                        help=f"change one design value ({', '.join(DESIGN)})")
    parser.add_argument("--x", help="use these genes (.npy) for X instead of the design "
                                    "(e.g. reader_search.py's climbed reader)")
    parser.add_argument("--team-out", help="write the team (F, F, X, P1, P2) here (.npy)")
    parser.add_argument("--wide8", action="store_true",
                        help="weights and biases in [-8, 8]: the team's networks re-encoded "
                             "unchanged, the reader built with DESIGN_WIDE8")
    args = parser.parse_args()
    design = dict(DESIGN_WIDE8 if args.wide8 else DESIGN)
    for item in args.set:
        key, value = item.split("=", 1)
        if key not in DESIGN:
            parser.error(f"--set {item}: unknown design value {key!r}")
        design[key] = float(value)
    cfg, F, P1, P2, x, seed = setup(args.wide8, design)
    if args.x:
        x = np.load(args.x)
    sequences = postevaluation_sequences(args.per_type)
    ev = evaluate_groups(np.stack([team(F, P1, P2, x), np.stack([x] * 5)]), cfg,
                         run_seed=seed, generation=0, stream=STREAM_POSTEVALUATION,
                         sequences=sequences, engine="batch")
    print(f"X: {args.x}" if args.x else f"design: {design}")
    report("team (F, F, X, P1, P2)", ev, 0, ev.environments, X)
    report("five clones of X", ev, 1, ev.environments, slice(None))
    if args.out:
        np.save(args.out, x)
    if args.team_out:
        np.save(args.team_out, team(F, P1, P2, x))


if __name__ == "__main__":
    main()
