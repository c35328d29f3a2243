"""`taskalloc probe`: hand-built genotypes whose wheel commands are computed by hand, the three
files from a shipped group and a run folder, and bad input refused with the file's name."""

import csv
import json
import math
from pathlib import Path

import numpy as np
import pytest

from taskalloc_ros.cli import main as taskalloc
from taskalloc_ros.core.config import load_config
from taskalloc_ros.core.ctrnn import BETA_O, N_GENES, N_INTER
from taskalloc_ros.core.params import N_MOTOR
from taskalloc_ros.evolution.run import load_results, run_evolution
from taskalloc_ros.postevaluation import probe as pr

ROOT = Path(__file__).resolve().parents[1]
SHIPPED = ROOT / "examples" / "groups" / "evo-aclonal-single_seed1_gen2467.yaml"
FLOOR_NEURON = 4                      # sensor neuron 4 reads the floor (default sensor_neurons)
CONDITIONS = 3 * len(pr.CAMERA_CONDITIONS) * len(pr.IR_CONDITIONS)


def logistic(x):
    return 1.0 / (1.0 + math.exp(-x))


def neutral_genotype():
    """Every weight and bias 0 (gene 0.5 with the symmetric default ranges)."""
    return np.full(N_GENES, 0.5)


# A floor path centred where the sigmoids are steep: sensor gain 1 (gene 0), inter-neuron 0's
# bias and beta_O chosen so that neither the inter-neuron nor the motor neuron saturates.
CENTRED = {"gain": 0.0, "inter_bias": 0.5 - 2.7 / 8.0, "beta_O": 0.25}


def floor_to_left_wheel(w_in_gene, w_out_gene=1.0, gain=0.0, inter_bias=0.5, beta_O=0.5):
    """Only path: floor neuron -> inter-neuron 0 -> left motor."""
    genes = neutral_genotype()
    genes[FLOOR_NEURON * N_INTER + 0] = w_in_gene            # w(floor -> inter 0)
    genes[80 + 0 * N_MOTOR + 0] = w_out_gene                 # w(inter 0 -> left motor)
    genes[102], genes[96], genes[BETA_O] = gain, inter_bias, beta_O
    return genes


def by_hand(cfg, floor, steps, w_in_gene, w_out_gene=1.0, gain=0.0, inter_bias=0.5, beta_O=0.5):
    """(left, right) of floor_to_left_wheel(...) after `steps` steps of one floor reading."""
    ctrnn = cfg["ctrnn"]
    w_lo, w_hi = ctrnn["weight_range"]
    b_lo, b_hi = ctrnn["bias_range"]
    k_lo, k_hi = ctrnn["gain_range"]
    t_lo, t_hi = ctrnn["tau_exponent_range"]
    g = k_lo + (k_hi - k_lo) * gain                          # beta_I = 0 (gene 0.5)
    w_in = w_lo + (w_hi - w_lo) * w_in_gene
    w_out = w_lo + (w_hi - w_lo) * w_out_gene
    b_inter = b_lo + (b_hi - b_lo) * inter_bias
    b_out = b_lo + (b_hi - b_lo) * beta_O
    a = ctrnn["dt"] / 10.0 ** (t_lo + (t_hi - t_lo) * 0.5)   # dT / tau, tau gene 0.5
    y = w_in * logistic(g * floor) * (1.0 - (1.0 - a) ** steps)   # y_k+1 = y_k + a (net - y_k)
    return 2.0 * logistic(w_out * logistic(y + b_inter) + b_out) - 1.0, 2.0 * logistic(b_out) - 1.0


def test_floor_path_genotype_answers_the_floor_with_the_left_wheel_as_computed_by_hand():
    cfg = load_config()
    genes = floor_to_left_wheel(1.0, **CENTRED)              # w(floor -> inter 0) = +4
    rows = pr.input_response(genes, cfg, steps=pr.PROBE_STEPS)
    assert len(rows) == CONDITIONS
    floors = dict(pr.floor_levels(cfg))
    for row in rows:          # camera and IR reach nothing: only the floor moves the left wheel
        left, right = by_hand(cfg, row["floor_value"], pr.PROBE_STEPS, 1.0, **CENTRED)
        assert row["left"] == pytest.approx(left, abs=1e-12)
        assert row["right"] == pytest.approx(right, abs=1e-12)
    expected = abs(by_hand(cfg, floors["A nest"], pr.PROBE_STEPS, 1.0, **CENTRED)[0]
                   - by_hand(cfg, floors["B nest"], pr.PROBE_STEPS, 1.0, **CENTRED)[0])
    sens = pr.sensitivities(rows)
    assert expected > 0.1
    assert sens["floor"]["value"] == pytest.approx(expected, abs=1e-12)
    assert sens["floor"]["at"]["floor"] == "B nest -> A nest"
    assert sens["red"]["value"] == 0.0 and sens["red"]["at"] is None


def test_the_sign_of_the_floor_weight_decides_which_way_the_left_wheel_moves():
    cfg = load_config()
    for w_in_gene, faster_in_A in ((1.0, True), (0.0, False)):    # w = +4, -4
        rows = pr.input_response(floor_to_left_wheel(w_in_gene, **CENTRED), cfg, steps=5)
        left = {r["floor"]: r["left"] for r in rows if r["camera"] == "nothing" and r["ir"] == "none"}
        assert (left["A nest"] > left["B nest"] > left["off nest"]) == faster_in_A
        assert (left["A nest"] < left["B nest"] < left["off nest"]) == (not faster_in_A)
        for name, value in pr.floor_levels(cfg):
            assert left[name] == pytest.approx(by_hand(cfg, value, 5, w_in_gene, **CENTRED)[0],
                                               abs=1e-12)


def test_saturated_floor_path_is_nearly_blind_to_the_nest_colour():
    """Gain and weights at their top: the floor neuron and the motor saturate (the evolved groups'
    case), so B and A move the wheel by far less than off-nest and nest do."""
    cfg = load_config()
    rows = pr.input_response(floor_to_left_wheel(1.0, gain=1.0), cfg)
    left = {r["floor"]: r["left"] for r in rows if r["camera"] == "nothing" and r["ir"] == "none"}
    nest_colour = pr.sensitivities(rows)["floor"]["value"]
    assert nest_colour == pytest.approx(abs(left["A nest"] - left["B nest"]), abs=1e-15)
    assert 0.0 < nest_colour < 0.1 * abs(left["B nest"] - left["off nest"])


def test_all_weights_zero_gives_sigma_of_beta_O_in_every_condition():
    cfg = load_config()
    rng = np.random.default_rng(5)
    genes = rng.random(N_GENES)
    genes[0:90] = 0.5                                         # every weight 0
    genes[BETA_O] = 0.75
    b_lo, b_hi = cfg["ctrnn"]["bias_range"]
    wheel = 2.0 * logistic(b_lo + (b_hi - b_lo) * 0.75) - 1.0
    rows = pr.input_response(genes, cfg)
    assert len(rows) == CONDITIONS and wheel > 0.5
    for row in rows:
        assert row["left"] == pytest.approx(wheel, abs=1e-12)
        assert row["right"] == pytest.approx(wheel, abs=1e-12)
    sens = pr.sensitivities(rows)
    assert sens["floor"]["value"] == 0.0 and sens["red"]["value"] == 0.0


def test_conditions_cover_floor_camera_and_ir_and_set_the_front_sensors():
    cfg = load_config()
    conditions = pr.probe_conditions(cfg)
    assert len(conditions) == CONDITIONS
    assert pr.front_ir_channels(cfg) == (0, 7)              # ir0 at 17 deg, ir7 at 343 deg
    ahead = [c for c in conditions if c["ir"] == "robot ahead"][0]["raw"]
    assert ahead[0] == ahead[7] == pr.IR_CLOSE and ahead[1:7].sum() == 0.0
    red_left = [c for c in conditions if c["camera"] == "red left"][0]["raw"]
    assert red_left[9:18].tolist() == [0, 0, 1, 0, 0, 0, 0, 0, 0]   # cam1_red
    assert {c["floor_value"] for c in conditions} == {0.0, 0.5, 1.0}
    turned = cfg.with_overrides({"sensors": {"ir_angles_deg": [90, 50, 10, 150, 210, 270, 355, 343]}},
                                source="test")
    assert pr.front_ir_channels(turned) == (6, 2)


# --- the verb ---------------------------------------------------------------------------------


def _check_files(out: Path, robots: int = 5) -> dict:
    for name in pr.FILES:
        assert (out / name).is_file(), name
    with open(out / "probe.csv", newline="", encoding="utf-8") as handle:
        rows = list(csv.DictReader(handle))
    assert len(rows) == robots * CONDITIONS
    assert all(-1.0 <= float(r["left"]) <= 1.0 and -1.0 <= float(r["right"]) <= 1.0 for r in rows)
    report = json.loads((out / "probe.json").read_text(encoding="utf-8"))
    assert len(report["robots"]) == robots
    group = report["group"]
    for letter in "AB":   # each robot's share of trials adds up to the group's count per trial
        assert sum(r[f"forages_{letter}"] for r in report["robots"]) == pytest.approx(
            group[f"foragers_{letter}"])
        assert sum(r[f"patrols_{letter}"] for r in report["robots"]) == pytest.approx(
            group[f"patrollers_{letter}"])
    text = (out / "probe.md").read_text(encoding="utf-8")
    for heading in ("## Summary", "## 1. Floor reading", "## 2. Input response",
                    "## 3. In each environment"):
        assert heading in text
    return report


@pytest.mark.engine
def test_probe_of_a_shipped_group_writes_markdown_csv_and_json(tmp_path, capsys):
    out = tmp_path / "probe"
    assert taskalloc(["probe", str(SHIPPED), "--out", str(out), "--per-type", "2"]) == 0
    printed = capsys.readouterr().out
    assert "- group: M_bar" in printed and "- robot 4: floor sensitivity" in printed
    report = _check_files(out)
    assert report["evaluation"]["trials"] == 12 and report["evaluation"]["run_seed"] == 1
    csv_rows = list(csv.DictReader(open(out / "probe.csv", encoding="utf-8")))
    for robot in report["robots"]:   # the summary's sensitivity is the table's largest change
        mine = {(r["floor"], r["camera"], r["ir"]): r for r in csv_rows
                if r["robot"] == str(robot["robot"])}

        largest = max(abs(float(mine[("A nest", c, i)][w]) - float(mine[("B nest", c, i)][w]))
                      for c, _ in pr.CAMERA_CONDITIONS for i in pr.IR_CONDITIONS
                      for w in ("left", "right"))
        assert robot["sensitivity"]["floor"]["value"] == pytest.approx(largest, abs=1e-12)
        assert 0.0 < robot["floor_rate_B"] < robot["floor_rate_A"] < 1.0   # gain > 0


@pytest.mark.engine
def test_probe_of_a_run_folder_takes_its_final_best_group(tmp_path, capsys):
    def synthetic(groups, generation):   # evolution's scores only: a stand-in, deterministic
        return 7.0 * (1.0 - np.abs(groups - 0.8).mean(axis=(1, 2))), np.zeros(len(groups))

    run = tmp_path / "run"
    cfg = load_config(overrides={"evolution": {
        "condition": "single", "seed": 3, "generations": 3, "groups_single": 6, "truncation": 4,
        "archive_best_groups": 3, "checkpoint_every": 3, "archive_last_generations": 2}})
    run_evolution(run, cfg, evaluator=synthetic)
    assert taskalloc(["probe", str(run), "--per-type", "1", "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    final = load_results(run)["best_groups"][-1]
    from taskalloc_ros.postevaluation.evolvability import floor_reading
    assert [r["gain"] for r in report["robots"]] == [r["gain"] for r in floor_reading(final, load_config(
        run / "config.yaml"))]
    assert report["source"] == "run folder" and report["evaluation"]["run_seed"] == 3


def test_bad_input_exits_2_naming_the_file_and_writes_nothing(tmp_path, capsys):
    out = tmp_path / "out"
    missing = tmp_path / "nowhere.yaml"
    assert taskalloc(["probe", str(missing), "--out", str(out)]) == 2
    assert str(missing) in capsys.readouterr().err
    genotypes = tmp_path / "group.npy"
    np.save(genotypes, np.full((5, N_GENES), 0.5))
    assert taskalloc(["probe", str(genotypes), "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert str(genotypes) in err and "--config" in err
    wrong = tmp_path / "wrong.npy"
    np.save(wrong, np.full((4, N_GENES), 0.5))
    assert taskalloc(["probe", str(wrong), "--config", str(ROOT / "config" / "quick.yaml"),
                      "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert str(wrong) in err and "(4, 103)" in err
    assert taskalloc(["probe", str(tmp_path), "--out", str(out)]) == 2   # not a run folder
    assert "config.yaml missing" in capsys.readouterr().err
    assert not out.exists()
