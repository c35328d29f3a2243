"""`taskalloc evolvability`: variants x conditions x seeds as run folders, a table and a figure."""

import csv
import json
import subprocess
import sys

import numpy as np
import pytest
import yaml

from taskalloc_ros.core.config import ConfigError, load_config
from taskalloc_ros.evolution.run import load_results
from taskalloc_ros.postevaluation.evolvability import (first_reaching, load_experiment,
                                                       running_median)

TINY = {
    "evolution": {"groups_clonal": 4, "groups_single": 4, "truncation": 3,
                  "archive_last_generations": 2, "archive_best_groups": 2,
                  "checkpoint_every": 1},
}


def experiment_file(tmp_path, **changes):
    (tmp_path / "tiny.yaml").write_text(yaml.safe_dump(TINY))
    spec = {
        "base": ["tiny.yaml"], "conditions": ["clonal", "single"], "seeds": [3],
        "generations": 2, "sequences_per_type": 1,
        "variants": {
            "nothing": {"description": "frozen robots score nothing",
                        "config": {"trial": {"frozen_robot_scores": "nothing"}}},
            "until_frozen": {"description": "they keep what they earned",
                             "config": {"trial": {"frozen_robot_scores": "until_frozen"}},
                             "conditions": ["single"]},
        },
    }
    spec.update(changes)
    path = tmp_path / "experiment.yaml"
    path.write_text(yaml.safe_dump(spec))
    return path


def test_running_median_and_first_generation_reaching_a_threshold():
    values = np.array([3.0, 9.0, 3.0, 4.0, 5.0, 5.0])
    smooth = running_median(values, 3)
    assert smooth.tolist() == [3.0, 3.0, 3.0, 4.0, 4.0, 5.0]   # the lucky 9 does not count
    assert first_reaching(smooth, 4.5) == 5 and first_reaching(smooth, 6.5) is None


def test_experiment_runs_every_variant_and_reports_post_evaluated_finals(tmp_path):
    out = tmp_path / "out"
    done = subprocess.run(
        [sys.executable, "-m", "taskalloc_ros.cli", "evolvability",
         str(experiment_file(tmp_path)), "--out", str(out), "--workers", "1"],
        capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr
    rows = list(csv.DictReader(open(out / "evolvability.csv")))
    assert [(r["variant"], r["condition"]) for r in rows] == [
        ("nothing", "clonal"), ("nothing", "single"), ("until_frozen", "single")]
    assert (out / "evolvability.png").stat().st_size > 0
    # the final best group's post-evaluated M_bar is the one a direct evaluation gives
    from taskalloc_ros.core.evaluate import evaluate_groups
    from taskalloc_ros.core.randomness import STREAM_POSTEVALUATION
    run = out / "until_frozen" / "single" / "seed_3"
    cfg = load_config(tmp_path / "tiny.yaml",
                      overrides={"trial": {"frozen_robot_scores": "until_frozen"},
                                 "evolution": {"condition": "single", "seed": 3}})
    best = load_results(run)["best_groups"][-1:]
    direct = evaluate_groups(best, cfg, run_seed=3, generation=0, stream=STREAM_POSTEVALUATION,
                             sequences=["ABA", "BAB"])
    result = json.loads((run / "evolvability.json").read_text())
    assert result["final"]["M_bar"] == pytest.approx(float(direct.M_bar[0]), abs=1e-12)
    assert float(rows[2]["final_M_bar"]) == pytest.approx(float(direct.M_bar[0]), abs=1e-4)
    # each variant folder is a study for `taskalloc postevaluate` and `taskalloc report`
    study = load_config(out / "until_frozen" / "study.yaml")
    assert study["study"]["conditions"] == ["single"] and study["study"]["seeds"] == [3]
    assert study["trial"]["frozen_robot_scores"] == "until_frozen"
    # run again: everything is reused, nothing recomputed
    again = subprocess.run(
        [sys.executable, "-m", "taskalloc_ros.cli", "evolvability",
         str(experiment_file(tmp_path)), "--out", str(out), "--workers", "1"],
        capture_output=True, text=True, timeout=600)
    assert again.returncode == 0 and list(csv.DictReader(open(out / "evolvability.csv"))) == rows
    # a narrowed invocation (another seed) adds its run to the variant's study, keeping seed 3
    more = subprocess.run(
        [sys.executable, "-m", "taskalloc_ros.cli", "evolvability",
         str(experiment_file(tmp_path)), "--out", str(out), "--workers", "1",
         "--variants", "until_frozen", "--seeds", "4"],
        capture_output=True, text=True, timeout=600)
    assert more.returncode == 0, more.stderr
    assert load_config(out / "until_frozen" / "study.yaml")["study"]["seeds"] == [3, 4]
    rows = list(csv.DictReader(open(out / "evolvability.csv")))
    assert [(r["variant"], r["condition"], r["seed"]) for r in rows] == [
        ("nothing", "clonal", "3"), ("nothing", "single", "3"), ("until_frozen", "single", "3"),
        ("until_frozen", "single", "4")]
    # ... and one narrowed to a condition keeps the variant's other conditions in its study
    single = subprocess.run(
        [sys.executable, "-m", "taskalloc_ros.cli", "evolvability",
         str(experiment_file(tmp_path)), "--out", str(out), "--workers", "1",
         "--variants", "nothing", "--conditions", "single", "--seeds", "4"],
        capture_output=True, text=True, timeout=600)
    assert single.returncode == 0, single.stderr
    study = load_config(out / "nothing" / "study.yaml")["study"]
    assert study["conditions"] == ["clonal", "single"] and study["seeds"] == [3, 4]


@pytest.mark.parametrize("change, message", [
    ({"colour": "red"}, "unknown key"),
    ({"base": ["missing.yaml"]}, "missing.yaml"),
    ({"conditions": ["clonal", "solo"]}, "solo"),
    ({"generations": 0}, "generations"),
    ({"variants": {"bad": {"config": {"trial": {"frozen_robot_scores": "sometimes"}}}}},
     "variants.bad.config"),
])
def test_a_bad_experiment_file_is_refused_naming_what_is_wrong(tmp_path, change, message):
    with pytest.raises(ConfigError, match=message):
        load_experiment(experiment_file(tmp_path, **change))


def test_sizes_that_do_not_fit_are_refused_before_any_run_starts(tmp_path):
    from taskalloc_ros.postevaluation.evolvability import run_experiment

    path = experiment_file(tmp_path)
    (tmp_path / "tiny.yaml").write_text(yaml.safe_dump(
        {"evolution": {**TINY["evolution"], "archive_best_groups": 5}}))
    with pytest.raises(ConfigError, match="archive_best_groups"):
        run_experiment(load_experiment(path), tmp_path / "out", workers=1)
    assert not (tmp_path / "out" / "nothing").exists()


def test_every_variant_of_the_shipped_experiment_resolves_to_a_runnable_config(tmp_path):
    """config/evolvability.yaml: each variant x condition gives a valid config whose algorithm
    builds (a bad overlay is caught here, not hours into a screen)."""
    from pathlib import Path

    from taskalloc_ros.evolution.algorithms import make_algorithm
    from taskalloc_ros.postevaluation.evolvability import experiment_runs, run_config

    path = Path(__file__).resolve().parents[1] / "config" / "evolvability.yaml"
    experiment = load_experiment(path)
    runs = experiment_runs(experiment, tmp_path)
    assert len({r.variant.name for r in runs}) == len(experiment.variants) >= 2
    for run in runs:
        cfg = run_config(experiment, run, threads=1)
        assert cfg["evolution"]["condition"] == run.condition
        assert make_algorithm(cfg).ask().shape[1:] == (cfg["trial"]["robots"], 103), run.name
