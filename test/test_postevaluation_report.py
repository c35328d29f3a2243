"""Post-evaluation (Section 7's tests) and the report: selection logic, and the smoke study end
to end (study -> postevaluate -> report) with its table, tests and figures checked."""

import csv
import json
import shutil
from itertools import combinations
from pathlib import Path

import numpy as np
import pytest

from taskalloc_ros.core.config import load_config
from taskalloc_ros.postevaluation import selection as sel

ROOT = Path(__file__).resolve().parents[1]
SMOKE = ROOT / "config" / "study_smoke.yaml"
CONDITIONS = ("clonal", "single", "multi")
FIGURES = ("fig3_best_groups.png", "fig4_homogeneous.png", "fig5_trajectories.png",
           "fig6_replacement.png", "fig7_scalability.png")


def rows(path):
    with open(path, newline="") as handle:
        return list(csv.DictReader(handle))


def genotypes(robots, seed=0):
    return np.random.default_rng(seed).uniform(size=(robots, 103))


# --- selection logic ----------------------------------------------------------------------------


@pytest.mark.parametrize("overlay, last_generations", [("postevaluation_paper_best.yaml", 1000),
                                                       ("postevaluation_light.yaml", 100)])
def test_postevaluation_overlays_change_only_what_they_cut(overlay, last_generations):
    """The two cut post-evaluations: the best-group test over the paper's last 1000 generations
    or the last 100, Figure 5 every 25th generation; no other key moves."""
    default, cut = load_config(), load_config(ROOT / "config" / overlay)
    assert cut["postevaluation"]["last_generations"] == last_generations
    assert cut["postevaluation"]["trajectory_every"] == 25
    changed = {(section, key) for section in default.keys() for key in default[section]
               if default[section][key] != cut[section][key]}
    assert changed <= {("postevaluation", "last_generations"),
                       ("postevaluation", "trajectory_every")}


def test_postevaluation_uses_40_aba_and_40_bab_sequences_240_trials():
    cfg = load_config()
    sequences = sel.postevaluation_sequences(cfg["postevaluation"]["sequences_per_type"])
    assert sequences.count("ABA") == 40 and sequences.count("BAB") == 40
    assert sum(len(s) for s in sequences) == 240


def test_replacement_test_makes_every_combination_of_1_to_4_replaced_agents():
    group, target = genotypes(5), 2
    hybrids = sel.replacement_groups(group, target)
    counts = [h.count for h in hybrids]
    assert counts == [0] + [1] * 4 + [2] * 6 + [3] * 4 + [4]      # 1 + 4 + 6 + 4 + 1
    assert len([h for h in hybrids if h.count]) == 15
    others = [0, 1, 3, 4]
    assert [h.replaced for h in hybrids] == [c for k in range(5) for c in combinations(others, k)]
    for h in hybrids:
        for r in range(5):
            expected = group[target] if r in h.replaced else group[r]
            assert np.array_equal(h.group[r], expected)
        assert np.array_equal(h.group[target], group[target])
    assert np.array_equal(hybrids[0].group, group)
    assert np.array_equal(hybrids[-1].group, sel.clone_group(group[target], 5))


def test_scalability_test_adds_clones_of_the_target_up_to_11_robots():
    group, target = genotypes(5), 4
    grown = sel.scalability_groups(group, target, 11)
    assert [g.shape[0] for g in grown] == [5, 6, 7, 8, 9, 10, 11]
    for g in grown:
        assert np.array_equal(g[:5], group)
        assert all(np.array_equal(row, group[target]) for row in g[5:])
    with pytest.raises(ValueError, match="smaller than the group"):
        sel.scalability_groups(group, target, 4)


def test_homogeneous_test_takes_groups_strictly_above_75_percent_and_distinct_agents():
    M_bar = np.array([5.25, 5.26, 7.0, 2.0])            # 0.75 * 7 = 5.25 is not above
    qualifying = sel.above_threshold(M_bar, 0.75)
    assert qualifying.tolist() == [1, 2]
    groups = np.stack([genotypes(5, s) for s in range(4)])
    groups[2, 3] = groups[1, 0]                          # one agent sits in two groups
    agents = sel.homogeneous_agents(groups, qualifying, extra=[3])
    assert len(agents.genotypes) == 5 + 4 + 5            # 9 distinct qualifying + the extras
    assert int(agents.qualifies.sum()) == 9
    shared = next(a for a, pos in enumerate(agents.positions) if len(pos) == 2)
    assert sorted(agents.positions[shared]) == [(1, 0), (2, 3)] and agents.qualifies[shared]
    assert not agents.qualifies[-5:].any()               # the extra group's agents


def test_most_plastic_agent_is_the_one_whose_clonal_group_scores_best():
    assert sel.most_plastic([1.0, 4.5, 4.5, 3.0, 0.0]) == 1     # ties: the lowest index
    with pytest.raises(ValueError):
        sel.most_plastic([])


def test_best_group_is_the_highest_post_evaluated_m_bar():
    assert sel.best_index([3.0, 5.0, 5.0, 4.0], [0.0, 1.0, 2.0, 5.0]) == 2
    assert sel.best_index([3.0, 5.0, 5.0]) == 1


def test_distinct_groups_keep_first_appearance_and_map_every_row():
    a, b = genotypes(5, 1), genotypes(5, 2)
    distinct, inverse = sel.unique_groups(np.stack([a, b, a, a[::-1], b]))
    assert len(distinct) == 3 and inverse.tolist() == [0, 1, 0, 2, 1]


def test_last_generations_and_trajectory_generations():
    gens = np.array([0, 0, 5, 7, 9, 9])
    assert sel.last_generation_rows(gens, 10, 3).tolist() == [3, 4, 5]
    assert sel.trajectory_generations(10, 4).tolist() == [0, 4, 8, 9]
    assert sel.trajectory_generations(9, 4).tolist() == [0, 4, 8]


def test_report_statistics_median_mean_and_sample_sd():
    from taskalloc_ros.postevaluation.report import describe

    d = describe([1.0, 2.0, 6.0])
    sd = pytest.approx(np.std([1, 2, 6], ddof=1))
    assert d == {"n": 3, "median": 2.0, "mean": 3.0, "sd": sd}
    assert describe([4.0])["sd"] == 0.0


# --- the smoke study end to end -----------------------------------------------------------------

pytest.importorskip("numba", reason="the post-evaluation runs the batch engine")


@pytest.fixture(scope="module")
def smoke(tmp_path_factory):
    """The smoke study, post-evaluated and reported through the CLI."""
    from taskalloc_ros.cli import main

    study = tmp_path_factory.mktemp("smoke") / "study"
    assert main(["study", "--config", str(SMOKE), "--out", str(study), "--no-progress"]) == 0
    assert main(["postevaluate", str(study), "--no-progress"]) == 0
    assert main(["report", str(study)]) == 0
    return study


def summaries(study):
    return {(c, s): json.loads((study / c / f"seed_{s}" / "postevaluation" / "summary.json")
                               .read_text()) for c in CONDITIONS for s in (1, 2)}


def test_smoke_study_runs_every_test_of_every_run(smoke):
    cfg = load_config(SMOKE)
    per_type = cfg["postevaluation"]["sequences_per_type"]
    trials = 6 * per_type
    for (condition, seed), summary in summaries(smoke).items():
        folder = smoke / condition / f"seed_{seed}" / "postevaluation"
        best = rows(folder / "best_groups.csv")
        assert {int(r["generation"]) for r in best} == {2, 3}     # the last 2 of 4 generations
        best_M = max(float(r["M_bar"]) for r in best)
        assert summary["best_group"]["M_bar"] == pytest.approx(best_M)
        assert summary["trials_per_group"] == trials
        scal = rows(folder / "scalability.csv")
        assert sorted({int(r["size"]) for r in scal}) == list(range(5, 12))
        assert len(scal) == 7 * trials
        target = summary["most_plastic"]["robot"]
        if condition == "clonal":
            assert not (folder / "replacement.csv").exists()
            continue
        rep = rows(folder / "replacement.csv")
        labels = {r["replaced"] for r in rep}
        assert len(labels) == 16 and len(rep) == 16 * trials
        assert all(str(target) not in label.split("+") for label in labels)
        homo = rows(folder / "homogeneous.csv")
        # threshold 0 in the smoke config: every agent of every tested group qualifies
        groups = np.load(folder / "best_groups.npz")["groups"]
        assert len(homo) == len({g.tobytes() for g in groups.reshape(-1, 103)})
        assert all(r["qualifies"] == "1" for r in homo)
        traj = rows(folder / "trajectory.csv")
        assert {r["kind"] for r in traj} == ({"best_M", "best_L"} if condition == "multi"
                                             else {"best_M"})


def held_out(cfg, groups, seed, generation=0, stream=None):
    """A direct evaluation on the held-out t-sequences, written out here: 2 ABA then 2 BAB (the
    smoke config's sequences_per_type = 2), post-evaluation stream, the run's seed, draw
    generation 0, common random numbers on."""
    from taskalloc_ros.core.evaluate import evaluate_groups
    from taskalloc_ros.core.randomness import STREAM_POSTEVALUATION

    assert cfg["postevaluation"]["sequences_per_type"] == 2
    crn = cfg.with_overrides({"evaluation": {"common_random_numbers": True}})
    return evaluate_groups(np.asarray(groups), crn, run_seed=seed, generation=generation,
                           stream=STREAM_POSTEVALUATION if stream is None else stream,
                           sequences=["ABA", "ABA", "BAB", "BAB"], engine="batch")


def per_trial(rows_, column):
    """m_ev of CSV rows in (sequence, trial) order, as an (S, V) array."""
    rows_ = sorted(rows_, key=lambda r: (int(r["sequence"]), int(r["trial"])))
    return np.array([float(r[column]) for r in rows_]).reshape(4, 3)


@pytest.mark.parametrize("condition", CONDITIONS)
def test_postevaluation_numbers_equal_a_direct_evaluation_on_the_held_out_stream(smoke, condition):
    """Every post-evaluated number of the smoke runs (best-group, homogeneous, replacement and
    scalability tests) against a direct `evaluate_groups(..., stream=post-evaluation)` of the
    groups rebuilt here from the best group and its most plastic agent (the agent whose clonal
    group scores the highest M_bar, found here by evaluating each robot's clones)."""
    from taskalloc_ros.core.randomness import STREAM_EVOLUTION

    for seed in (1, 2):
        run = smoke / condition / f"seed_{seed}"
        post = run / "postevaluation"
        cfg = load_config(run / "config.yaml")
        summary = json.loads((post / "summary.json").read_text())
        # best-group test: every distinct archived group, and the best one
        data = np.load(post / "best_groups.npz")
        direct = held_out(cfg, data["groups"], seed)
        np.testing.assert_allclose(data["M_bar"], direct.M_bar, rtol=0, atol=1e-12)
        np.testing.assert_allclose(data["L_bar"], direct.L_bar, rtol=0, atol=1e-12)
        for r in rows(post / "best_groups.csv"):
            assert float(r["M_bar"]) == pytest.approx(direct.M_bar[int(r["group"])], abs=1e-12)
        best = int(np.lexsort((-direct.L_bar, -direct.M_bar))[0])
        best_group = np.load(post / "best_group.npy")
        assert np.array_equal(best_group, data["groups"][best])
        assert summary["best_group"]["M_bar"] == pytest.approx(direct.M_bar.max(), abs=1e-12)
        # the held-out stream is the one used: the evolution stream gives other numbers
        other = held_out(cfg, data["groups"], seed, stream=STREAM_EVOLUTION)
        assert not np.array_equal(other.m_ev, direct.m_ev)
        # most plastic agent: each robot of the best group cloned x5, evaluated directly
        clones = np.repeat(best_group[:, None, :], 5, axis=1)
        homogeneous = held_out(cfg, clones, seed).M_bar
        target = int(np.argmax(homogeneous))
        assert summary["most_plastic"]["robot"] == target
        if condition != "clonal":
            assert summary["most_plastic"]["homogeneous_M_bar_of_robots"] == pytest.approx(
                list(homogeneous), abs=1e-12)
            agents = np.load(post / "homogeneous_agents.npy")
            agent_scores = held_out(cfg, np.repeat(agents[:, None, :], 5, axis=1), seed)
            homo = rows(post / "homogeneous.csv")
            assert [float(r["M_bar"]) for r in homo] == pytest.approx(
                list(agent_scores.M_bar), abs=1e-12)
            assert [float(r["L_bar"]) for r in homo] == pytest.approx(
                list(agent_scores.L_bar), abs=1e-12)
            # replacement test: each hybrid rebuilt here
            replacement = rows(post / "replacement.csv")
            for label in {r["replaced"] for r in replacement}:
                hybrid = best_group.copy()
                for robot in ([] if label == "none" else map(int, label.split("+"))):
                    hybrid[robot] = best_group[target]
                want = held_out(cfg, hybrid[None], seed).m_ev[0]
                got = per_trial([r for r in replacement if r["replaced"] == label], "m_ev")
                np.testing.assert_allclose(got, want, rtol=0, atol=1e-12, err_msg=label)
        else:
            assert not (post / "replacement.csv").exists()
        # scalability test: the best group plus 0..6 clones of the target
        scalability = rows(post / "scalability.csv")
        for size in range(5, 12):
            mine = [r for r in scalability if int(r["size"]) == size]
            generation = int(mine[0]["draw_generation"])
            if generation > 0:                 # the first held-out set could not place them
                with pytest.raises(ValueError, match="cannot place"):
                    held_out(cfg, np.zeros((1, size, 103)) + 0.5, seed)
            grown = np.vstack([best_group, np.repeat(best_group[target][None], size - 5, 0)])
            want = held_out(cfg, grown[None], seed, generation=generation).m_ev[0]
            np.testing.assert_allclose(per_trial(mine, "m_ev"), want, rtol=0, atol=1e-12,
                                       err_msg=f"size {size}")


def test_held_out_draws_are_disjoint_from_every_draw_evolution_makes():
    """Post-evaluation draws (stream 1, generation 0, 80 t-sequences) against evolution's
    (stream 0, generations 0..199, the 4 t-sequences of each): no trial shares its nest
    radius, its red light or its first noise sample with any evolution trial."""
    from taskalloc_ros.core.randomness import (STREAM_EVOLUTION, STREAM_POSTEVALUATION,
                                               draw_trial, trial_rng)

    cfg = load_config(overrides={"sensors": {"ir_noise": 0.05}, "robot": {"motor_noise": 0.1}})

    def keys(stream, generations, sequences):
        out = set()
        for g in generations:
            for s in range(sequences):
                for v in range(3):
                    d = draw_trial(trial_rng(3, stream, g, s, v), cfg, 5)
                    out |= {("nest", d.nest_radius), ("light", d.light_x, d.light_y),
                            ("ir", d.ir_noise[0, 0, 0]), ("motor", d.motor_noise[0, 0, 0])}
        return out

    held = keys(STREAM_POSTEVALUATION, [0], 80)
    evolution = keys(STREAM_EVOLUTION, range(200), 4)
    assert len(held) == 4 * 240 and len(evolution) == 4 * 2400    # all distinct within each
    assert held.isdisjoint(evolution)


def test_report_table1_matches_the_post_evaluation_files(smoke):
    from scipy import stats

    table = {r["condition"]: r for r in rows(smoke / "report" / "table1.csv")}
    best = {c: [s["best_group"]["M_bar"] for (cc, _), s in summaries(smoke).items() if cc == c]
            for c in CONDITIONS}
    paper = {"clonal": (5.26, 5.02, 1.21), "single": (6.81, 6.58, 0.50),
             "multi": (6.45, 6.12, 0.72)}
    for c in CONDITIONS:
        assert int(table[c]["runs"]) == 2
        assert float(table[c]["median"]) == pytest.approx(np.median(best[c]))
        assert float(table[c]["mean"]) == pytest.approx(np.mean(best[c]))
        assert float(table[c]["sd"]) == pytest.approx(np.std(best[c], ddof=1))
        assert tuple(float(table[c][k]) for k in ("paper_median", "paper_mean", "paper_sd")) \
            == paper[c]
    markdown = (smoke / "report" / "table1.md").read_text()
    assert "5.26" in markdown and "6.81" in markdown and "6.45" in markdown
    for r in rows(smoke / "report" / "wilcoxon.csv"):
        p = stats.ranksums(best[r["a"]], best[r["b"]]).pvalue
        assert float(r["p_ranksums"]) == pytest.approx(p)


def test_report_figures_are_real_images_and_report_md_shows_them(smoke):
    from PIL import Image

    report = smoke / "report"
    text = (report / "report.md").read_text()
    for name in FIGURES:
        path = report / name
        assert path.stat().st_size > 15_000, name
        with Image.open(path) as image:
            image.load()
            assert image.format == "PNG" and image.width >= 800 and image.height >= 400, name
            pixels = np.asarray(image.convert("L"))
        assert pixels.std() > 10 and (pixels < 100).mean() > 0.005, name   # drawn, not blank
        assert f"]({name})" in text
    for heading in ("Table 1", "Wilcoxon", "Settings", "Run times"):
        assert heading in text


def test_postevaluation_reuses_what_is_done_and_redoes_what_a_changed_config_touches(
        smoke, tmp_path):
    from taskalloc_ros.postevaluation.pipeline import postevaluate_run

    run = tmp_path / "multi_1"
    shutil.copytree(smoke / "multi" / "seed_1", run)
    post = run / "postevaluation"
    before = {p.name: p.read_bytes() for p in post.iterdir() if p.suffix in (".csv", ".npz")}
    state = json.loads((post / "state.json").read_text())
    messages = []
    postevaluate_run(run, log=messages.append)
    assert any("reusing best_groups, homogeneous, replacement, scalability, trajectory" in m
               for m in messages)
    assert json.loads((post / "state.json").read_text()) == state

    overlay = tmp_path / "eight.yaml"
    overlay.write_text("postevaluation: {max_group_size: 8}\n")
    messages.clear()
    postevaluate_run(run, [overlay], log=messages.append)
    assert any("config changed" in m and "max_group_size" in m for m in messages)
    new_state = json.loads((post / "state.json").read_text())
    for stage in ("best_groups", "homogeneous", "replacement", "trajectory"):
        assert new_state[stage] == state[stage]
    assert sorted({int(r["size"]) for r in rows(post / "scalability.csv")}) == [5, 6, 7, 8]

    shutil.rmtree(post)                                   # from scratch: the same numbers
    postevaluate_run(run)
    for name, data in before.items():
        assert (post / name).read_bytes() == data, name


def test_cli_errors_name_the_problem(tmp_path, capsys):
    from taskalloc_ros.cli import main

    assert main(["postevaluate", str(tmp_path)]) == 2
    assert "not a run folder" in capsys.readouterr().err
    assert main(["report", str(tmp_path)]) == 2
    assert "not a study folder" in capsys.readouterr().err
    assert main(["postevaluate", str(tmp_path), "--config", str(tmp_path / "none.yaml")]) == 2
    assert "no such file" in capsys.readouterr().err
    assert list(tmp_path.iterdir()) == []


def test_main_job_wires_evolution_postevaluation_and_report(tmp_path, capsys):
    from taskalloc_ros.cli import main

    out = tmp_path / "main"
    assert main(["run", "--out", str(out), "--config", str(SMOKE), "--no-replay"]) == 0
    printed = capsys.readouterr().out
    assert str(out / "report" / "report.md") in printed
    for name in FIGURES:
        assert (out / "report" / name).is_file()
    assert "Replay on ROS 2" in (out / "report" / "report.md").read_text()
    assert "total_s" in (out / "timings.log").read_text()
