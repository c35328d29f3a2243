"""Independent oracles for the model: values worked out by hand, not by the core.

The parity tests compare the core with itself (the engine compiles the core's functions, the
graph runs the core's Trial); these tests compare it with numbers derived on paper from the
paper's rules and our documented choices, so that a modelling error fails them.

Every test builds its config with explicit overlays of the keys its hand values assume, so a
change of a default elsewhere does not silently change what is tested.

Full trials: scripted wheel commands (no network), noiseless draws built here. Only straight
motion is scripted (both wheels equal, heading 0 or +-pi/2), so every pose is x0 + 0.8 m cm after
m full-speed steps (8 cm/s x 0.1 s), and every threshold crossing below is derived from that with
a margin of at least 0.02 cm (far above rounding). Counting rules used (Section 6, README):
  - step k is in Phase 1 for k < 120, Phase 2 for k < 120 + T2, else Phase 3; the counters of
    step k look at the pose *after* step k's move;
  - in the nest: x^2 + y^2 < r_nest^2; at the site: |pose - red light| < 45 cm; a visit needs
    more than 100 consecutive Phase-2 steps at the site;
  - task F = visited, task P = in the nest at every Phase-2 step, a frozen robot does no task and
    its nest steps count 0; U = 5 when correct (every robot one task, majority on the priority
    task, at least one on the other), else 2 eta / R; P = max(0.4, 1 - 0.06 collisions);
    M_ev = [2 (sum S1 / (R T1)) (sum S3 / (R T3)) + U] P with T3 = 900 - 120 - T2 also when the
    trial ended early;
  - a move that would bring two centres closer than 7 cm is undone; one collision per new
    contact of a pair; the trial ends when collisions exceed 10 or every robot is frozen;
  - robots beyond 120 cm from the midpoint of nest and red light freeze.
"""

import math

import numpy as np
import pytest

from taskalloc_ros.core.config import load_config
from taskalloc_ros.core.ctrnn import (DT_OVER_TAU, N_GENES, CTRNNController, decode_genotype)
from taskalloc_ros.core.model import Model
from taskalloc_ros.core.randomness import TrialDraws
from taskalloc_ros.core.trial import Trial

# The keys the hand values below assume, pinned (today's defaults; pinned so that a change of
# a default does not silently change these tests).
MODEL_KEYS = {
    "world": {"foraging_site_radius_cm": 45.0, "arena_limit_radius_cm": 120.0},
    "robot": {"body_radius_cm": 3.5, "wheelbase_cm": 5.3, "max_speed_cm_s": 8.0,
              "motor_noise": 0.0, "collision_rule": "undo_move"},
    "sensors": {"ir_noise": 0.0},
    "trial": {"cycle_s": 0.1, "steps": 900, "phase1_steps": 120, "visit_steps": 100,
              "max_collisions": 10, "collision_penalty_per_collision": 0.06,
              "collision_penalty_floor": 0.4, "allocation_rule": "majority_with_minority",
              "frozen_robot_scores": "nothing", "robots": 5},
}
CTRNN_KEYS = {"ctrnn": {"dt": 0.1, "weight_range": [-4.0, 4.0], "bias_range": [-4.0, 4.0],
                        "tau_exponent_range": [-1.0, 1.3], "gain_range": [1.0, 13.0]}}
CFG = load_config(overrides={**MODEL_KEYS, **CTRNN_KEYS})
MODEL = Model.from_config(CFG)

STOP, FORWARD, BACK = (0.0, 0.0), (1.0, 1.0), (-1.0, -1.0)


def run_scripted(environment, poses, light, phase2, script, nest_radius=25.0):
    """Run one full trial; script(k, r) gives robot r's wheels at step k. Return (trial, record)."""
    robots = len(poses)
    draws = TrialDraws(nest_radius, light[0], light[1], phase2, np.array(poses, dtype=float),
                       np.zeros((900, robots, 8)), np.zeros((900, robots, 2)))
    trial = Trial(MODEL, draws, environment, draws.start_poses)
    while not trial.done:
        trial.read_sensors()                      # as a controller would: sensors, then wheels
        trial.advance([script(trial.step, r) for r in range(robots)])
    return trial, trial.record()


def test_oracle_env_a_correct_allocation_with_a_late_forager():
    """Env A, red light at (105, 0), nest radius 25, T2 = 500 so T3 = 280. No collisions.

    Robots 0, 1, 2 (foragers) start at x = 5.1, y = -10, 0, 10, heading 0; robots 3, 4
    (patrollers) stand still at (-10, -6) and (-10, 6). Foragers stop in Phase 1, drive forward
    at k = 120..199 (80 steps: x = 5.1 + 64 = 69.1), wait; robots 0, 1 reverse at k = 350..429
    (home at x = 5.1 long before Phase 3), robot 2 reverses at k = 600..679.

    Site (|p - (105, 0)| < 45): y = 0 needs x > 60, reached after m = 69 moves (x = 60.3);
    y = +-10 needs x > 105 - sqrt(1925) = 61.1252, reached after m = 71 (x = 61.9; m = 70 gives
    61.1, outside). Each then stays there >= 150 steps > 100: all three visit -> task F.
    Nest for y = 10: x < sqrt(625 - 100) = 22.9129; robot 2 after j reverse moves is at
    69.1 - 0.8 j, inside for j >= 58 (x = 22.7; j = 57 gives 23.5), i.e. from k = 657. So its
    S3 = 900 - 657 = 243; every other robot is home for all 280 Phase-3 steps.
    S1 = 120 for all (everyone stands in the nest in Phase 1). Patrollers: P.
    Tasks F F F P P: 3 > 5/2 foragers and 1+ patroller -> correct, U = 5. Collisions 0, P = 1.
    M_ev = 2 * (600 / 600) * ((4 * 280 + 243) / (5 * 280)) + 5 = 2 * 1363 / 1400 + 5
         = 4863 / 700 = 6.947142857...
    """
    poses = [[5.1, -10.0, 0.0], [5.1, 0.0, 0.0], [5.1, 10.0, 0.0],
             [-10.0, -6.0, 0.0], [-10.0, 6.0, 0.0]]

    def script(k, r):
        if r >= 3:
            return STOP
        if 120 <= k < 200:
            return FORWARD
        back_from = 600 if r == 2 else 350
        return BACK if back_from <= k < back_from + 80 else STOP

    trial, rec = run_scripted("A", poses, (105.0, 0.0), 500, script)
    assert rec.task == ("F", "F", "F", "P", "P")
    assert rec.steps_in_nest_phase1 == (120,) * 5
    assert rec.steps_in_nest_phase3 == (280, 280, 243, 280, 280)
    assert (rec.collisions, rec.steps_run, rec.early_end) == (0, 900, False)
    assert rec.frozen == (False,) * 5
    assert rec.u == 5.0 and rec.p == 1.0
    assert rec.m_ev == pytest.approx(4863 / 700, abs=1e-12)
    np.testing.assert_allclose(trial.poses[:, 0], [5.1, 5.1, 5.1, -10.0, -10.0], atol=1e-9)


def test_oracle_env_b_collisions_a_frozen_robot_and_an_incorrect_allocation():
    """Env B, red light at (0, 100) (arena centre (0, 50)), nest radius 25, T2 = 480, T3 = 300.

    Robot 0 stands at (0, 0). Robot 1 at (-7.2, 0) heading 0 bumps it 4 times in Phase 1: the
    cycle forward (centres 6.4 < 7 apart: undone, a new contact: 1 collision), back (8.0 apart),
    forward (7.2: taken, no contact), repeated 4 times at k = 0..11, then stands still; it never
    leaves the nest (|x| <= 8). Robot 2 stands at (0, 10). Robot 3 at (10, 5) heading pi/2
    drives +y from k = 120 for 70 steps: site |p - (0, 100)| < 45 with x = 10 needs
    y > 100 - sqrt(1925) = 56.1252, reached after m = 64 moves (y = 56.2; m = 63 gives 55.4),
    and it stays there (y = 61) to the end: task F, never back, S3 = 0. Robot 4 at (0, -15)
    heading -pi/2 drives -y from k = 0: frozen once 50 - y > 120, i.e. y < -70: after m = 69
    moves (y = -70.2; m = 68 gives -69.4), at k = 68 (Phase 1): it scores nothing.
    Tasks P P P F -, 1 + 3 != 5 -> incorrect: U = 2 eta / R with eta = 3 patrollers = 1.2.
    Collisions 4: P = 1 - 0.24 = 0.76. Not early (4 <= 10, not all frozen).
    sum S1 = 4 * 120 (robot 4 zeroed) = 480; sum S3 = 3 * 300 = 900.
    M_ev = (2 * 480 / 600 * 900 / 1500 + 1.2) * 0.76 = (0.96 + 1.2) * 0.76 = 1.6416
    """
    half_pi = math.pi / 2
    poses = [[0.0, 0.0, 0.0], [-7.2, 0.0, 0.0], [0.0, 10.0, 0.0],
             [10.0, 5.0, half_pi], [0.0, -15.0, -half_pi]]
    bump = [FORWARD, BACK, FORWARD]

    def script(k, r):
        if r == 1:
            return bump[k % 3] if k < 12 else STOP
        if r == 3:
            return FORWARD if 120 <= k < 190 else STOP
        if r == 4:
            return FORWARD
        return STOP

    trial, rec = run_scripted("B", poses, (0.0, 100.0), 480, script)
    assert rec.task == ("P", "P", "P", "F", "")
    assert rec.frozen == (False, False, False, False, True)
    assert rec.steps_in_nest_phase1 == (120, 120, 120, 120, 0)
    assert rec.steps_in_nest_phase3 == (300, 300, 300, 0, 0)
    assert (rec.collisions, rec.steps_run, rec.early_end) == (4, 900, False)
    assert rec.u == pytest.approx(1.2, abs=1e-12)
    assert rec.p == pytest.approx(0.76, abs=1e-12)
    assert rec.m_ev == pytest.approx(1.6416, abs=1e-12)
    np.testing.assert_allclose(trial.poses[:, :2], [[0, 0], [-7.2, 0], [0, 10], [10, 61.0],
                                                   [0, -70.2]], atol=1e-9)


def test_oracle_env_b_correct_allocation_ended_early_by_collisions_in_phase_3():
    """Env B, red light at (-100, 0), nest radius 25, T2 = 475, so Phase 3 starts at k = 595
    and T3 = 305.

    Robot 0 at (-5.3, 0) drives -x (wheels -1, heading 0) from k = 120 for 70 steps: site
    |p - (-100, 0)| < 45 needs x < -55, reached after m = 63 moves (x = -55.7; m = 62 gives
    -54.9); it stays at x = -61.3: task F, S3 = 0. Robots 1 (10, 0), 3 (0, 12), 4 (0, -12)
    stand still; robot 2 at (17.2, 0) stands still until Phase 3, then bumps robot 1 with the
    cycle forward (-x: 6.4 apart, undone, 1 collision), back (8.0), forward (7.2) from k = 595:
    the n-th collision happens at k = 595 + 3 (n - 1); the 11th (> 10) at k = 625 ends the trial:
    steps_run = 626, early end. Robots 1-4 are in the nest for every step: S1 = 120, P (all 475
    Phase-2 steps), S3 = 626 - 595 = 31 each.
    Tasks F P P P P: 4 > 5/2 patrollers and 1 forager -> correct, U = 5 (an early end in
    Phase 3 keeps the Phase-2 outcome). P = max(0.4, 1 - 0.66) = 0.4.
    M_ev = (2 * 600 / 600 * (4 * 31) / (5 * 305) + 5) * 0.4 = (248 / 1525 + 5) * 0.4
         = 2.065049180...
    """
    poses = [[-5.3, 0.0, 0.0], [10.0, 0.0, 0.0], [17.2, 0.0, 0.0],
             [0.0, 12.0, 0.0], [0.0, -12.0, 0.0]]
    bump = [BACK, FORWARD, BACK]      # robot 2 faces +x: "forward" towards robot 1 is -x

    def script(k, r):
        if r == 0:
            return BACK if 120 <= k < 190 else STOP
        if r == 2 and k >= 595:
            return bump[(k - 595) % 3]
        return STOP

    trial, rec = run_scripted("B", poses, (-100.0, 0.0), 475, script)
    assert rec.task == ("F", "P", "P", "P", "P")
    assert (rec.collisions, rec.steps_run, rec.early_end) == (11, 626, True)
    assert rec.steps_in_nest_phase1 == (120,) * 5
    assert rec.steps_in_nest_phase3 == (0, 31, 31, 31, 31)
    assert rec.frozen == (False,) * 5
    assert rec.u == 5.0 and rec.p == pytest.approx(0.4, abs=1e-12)
    assert rec.m_ev == pytest.approx((248 / 1525 + 5) * 0.4, abs=1e-12)
    assert rec.m_ev == pytest.approx(2.0650491803278688, abs=1e-12)
    assert trial.poses[0, 0] == pytest.approx(-61.3, abs=1e-9)


# --- the CTRNN against a plain numpy Euler integration ------------------------------------------

def sigma(x):
    return 1.0 / (1.0 + np.exp(-x))


def numpy_decode(genes):
    """Genes -> parameters by the README's mapping, written out here (not the core's)."""
    w = -4.0 + 8.0 * genes[0:90]
    return {"w_in": w[0:55].reshape(11, 5), "w_ii": w[55:80].reshape(5, 5),
            "w_out": w[80:90].reshape(5, 2), "tau": 10.0 ** (-1.0 + 2.3 * genes[90:95]),
            "beta_i": -4.0 + 8.0 * genes[95], "beta": -4.0 + 8.0 * genes[96:101],
            "beta_o": -4.0 + 8.0 * genes[101], "gain": 1.0 + 12.0 * genes[102]}


def numpy_inputs(raw):
    """The 11 sensor-neuron inputs of the README's table: IR pairs (7,0) (1,2) (3,4) (5,6), the
    floor, camera green sectors 1-3, camera red sectors 1-3 (raw: IR0-7, floor, 3 x (b, g, r))."""
    ir = raw[:8]
    cam = raw[9:18].reshape(3, 3)
    return np.r_[(ir[7] + ir[0]) / 2, (ir[1] + ir[2]) / 2, (ir[3] + ir[4]) / 2,
                 (ir[5] + ir[6]) / 2, raw[8], cam[:, 1], cam[:, 2]]


def test_ctrnn_50_steps_match_a_plain_numpy_euler_integration():
    """Eqs (1)-(3), dT = 0.1 s, 50 steps from reset (y = 0), inputs changing every step.

    Written out: f_s = sigma(g I + beta_I); the inter-neurons' rates of the previous step
    f_i = sigma(y + beta); y <- y + dT / tau (-y + f_s W_in + f_i W_ii); wheels = 2 sigma(
    sigma(y + beta) W_out + beta_O) - 1. Camera channels are 0/1 bits, IR and floor in [0, 1].
    A mistake in the state carried from step to step (or in tau, dT, a weight block's layout)
    grows over the 50 steps; agreement is required to 1e-12.
    """
    rng = np.random.default_rng(17)
    genes = rng.uniform(size=N_GENES)
    genes[90:95] = [0.05, 0.3, 0.5, 0.7, 0.95]     # tau from 0.13 s to 14 s: fast and slow cells
    p = numpy_decode(genes)
    controller = CTRNNController(genes, CFG)
    y = np.zeros(5)
    for step in range(50):
        raw = np.r_[rng.uniform(size=8), rng.choice([0.0, 0.5, 1.0]),
                    rng.integers(0, 2, size=9).astype(float)]
        f_s = sigma(p["gain"] * numpy_inputs(raw) + p["beta_i"])
        f_i = sigma(y + p["beta"])
        y = y + 0.1 / p["tau"] * (-y + f_s @ p["w_in"] + f_i @ p["w_ii"])
        wheels = 2.0 * sigma(sigma(y + p["beta"]) @ p["w_out"] + p["beta_o"]) - 1.0
        assert controller.act(raw) == pytest.approx(tuple(wheels), abs=1e-12), step
    assert np.abs(y).max() > 0.5        # the network moved: the comparison was not of constants


# --- decode_genotype at interior genes ------------------------------------------------------------

@pytest.mark.parametrize("gene, weight, tau, gain", [
    # weight/bias = -4 + 8 g; tau = 10 ** (-1 + 2.3 g); gain = 1 + 12 g (values by hand)
    (0.25, -2.0, 10 ** -0.425, 4.0),      # tau 0.375837...
    (0.5, 0.0, 10 ** 0.15, 7.0),          # tau 1.412537...
    (0.73, 1.84, 10 ** 0.679, 9.76),      # tau 4.775293...
])
def test_decode_genotype_at_interior_genes_for_every_parameter_type(gene, weight, tau, gain):
    """A linear tau mapping (0.1 + 19.9 g: 5.075, 10.05, 14.63) or a range off by a bound fails."""
    phys = decode_genotype(np.full(N_GENES, gene), CFG)
    assert phys[0:90] == pytest.approx([weight] * 90, abs=1e-12)          # all 90 weights
    assert phys[90:95] == pytest.approx([tau] * 5, rel=1e-12)             # tau
    assert phys[95:102] == pytest.approx([weight] * 7, abs=1e-12)         # beta_I, 5 biases, beta_O
    assert phys[102] == pytest.approx(gain, abs=1e-12)                    # gain
    assert phys[DT_OVER_TAU] == pytest.approx([0.1 / tau] * 5, rel=1e-12)
    assert tau == pytest.approx({0.25: 0.3758374042884442, 0.5: 1.4125375446227544,
                                 0.73: 4.775292736576906}[gene], rel=1e-12)


def test_decode_genotype_maps_each_gene_to_its_own_slot():
    """One interior gene per slot (0.1 everywhere else): each parameter reads its own locus."""
    genes = np.full(N_GENES, 0.1)
    genes[7], genes[92], genes[98], genes[102] = 0.25, 0.5, 0.73, 0.5
    phys = decode_genotype(genes, CFG)
    assert phys[7] == pytest.approx(-2.0) and phys[6] == pytest.approx(-3.2)
    assert phys[92] == pytest.approx(10 ** 0.15) and phys[91] == pytest.approx(10 ** -0.77)
    assert phys[98] == pytest.approx(1.84) and phys[102] == pytest.approx(7.0)
