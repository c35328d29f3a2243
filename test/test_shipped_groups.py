"""Shipped groups (examples/groups/): each re-evaluated on the held-out stream gives the M_bar
and L_bar its YAML states; `taskalloc ship` writes them from a run; the reference points."""

import hashlib
import json
import shutil
from pathlib import Path

import numpy as np
import pytest
import yaml

from taskalloc_ros.cli import main as taskalloc
from taskalloc_ros.core.config import load_config
from taskalloc_ros.core.evaluate import evaluate_controllers, evaluate_groups
from taskalloc_ros.core.randomness import STREAM_POSTEVALUATION
from taskalloc_ros.postevaluation import reference as ref
from taskalloc_ros.postevaluation import shipped as sh

ROOT = Path(__file__).resolve().parents[1]
SHIPPED = sorted((ROOT / "examples" / "groups").glob("*.yaml"))


def test_examples_groups_holds_at_least_one_group_with_its_genotypes():
    assert SHIPPED, "examples/groups/ holds no shipped group"
    for path in SHIPPED:
        assert path.with_suffix(".npy").is_file(), f"{path}: no .npy beside it"


@pytest.mark.parametrize("path", SHIPPED, ids=[p.stem for p in SHIPPED])
def test_shipped_group_reevaluates_to_its_stated_M_bar_and_L_bar(path):
    group = sh.read_shipped(path)
    post = group.info["postevaluation"]
    assert post["stream"] == STREAM_POSTEVALUATION
    assert post["run_seed"] == group.info["seed"] == group.info["config"]["evolution"]["seed"]
    assert post["sequences_per_type"] == 40 and post["trials"] == 240          # E = 80
    result = sh.reevaluate(group)
    assert result.m_ev.shape == (1, 80, 3)
    again = sh.reevaluate(group)                     # on one machine: the same bits every time
    assert np.array_equal(again.m_ev, result.m_ev)
    # The same on every machine: the model uses none of the C library's transcendental
    # functions (test_core_model), whose last bits depend on the processor.
    assert result.M_bar[0] == pytest.approx(post["M_bar"], abs=1e-9), path.name
    assert result.L_bar[0] == pytest.approx(post["L_bar"], abs=1e-9), path.name


@pytest.mark.parametrize("path", SHIPPED, ids=[p.stem for p in SHIPPED])
def test_shipped_group_provenance_is_complete_and_intact(path):
    info = yaml.safe_load(path.read_text(encoding="utf-8"))
    npy = path.with_name(info["genotype_file"])
    assert hashlib.sha256(npy.read_bytes()).hexdigest() == info["genotype_sha256"]
    group = np.load(npy)
    assert group.shape == (info["robots"], 103) and ((group >= 0) & (group <= 1)).all()
    if info["kind"] == "file":      # shipped from a .npy (taskalloc ship --group): no run
        assert info["condition"] == "file" and info["generation"] is None
        assert info["condition_label"] and info["note"]
    else:
        assert info["condition"] in sh.CONDITION_LABELS
        assert info["condition"] == info["config"]["evolution"]["condition"]
        assert isinstance(info["generation"], int) and info["generation"] >= 0
    # the hash is that of the stored config, i.e. of the run's Config.fingerprint()
    assert sh.values_hash(info["config"]) == info["config_hash"]
    assert ("PROVISIONAL" in path.stem) == bool(info["provisional"])


# --- taskalloc ship on a small run -------------------------------------------------------------


@pytest.fixture(scope="module")
def small_run(tmp_path_factory):
    """A finished 3-generation single run with a non-default model reading (IR noise 0)."""
    from taskalloc_ros.evolution.run import run_evolution

    folder = tmp_path_factory.mktemp("ship") / "run"
    cfg = load_config(overrides={
        "evolution": {"condition": "single", "seed": 4, "generations": 3, "groups_single": 4,
                      "truncation": 3, "archive_best_groups": 2,
                      "archive_last_generations": 2},
        "evaluation": {"sequences": ["ABA"]}, "sensors": {"ir_noise": 0.0}})
    run_evolution(folder, cfg, progress=False)
    return folder


def test_ship_writes_the_final_group_with_provenance_and_held_out_scores(small_run, tmp_path,
                                                                         capsys):
    out = tmp_path / "groups"
    assert taskalloc(["ship", str(small_run), "--final", "--out", str(out), "--provisional"]) == 0
    yaml_path = Path(capsys.readouterr().out.strip().splitlines()[-1])
    assert yaml_path.name == "PROVISIONAL_evo-aclonal-single_seed4_gen2.yaml"
    group = sh.read_shipped(yaml_path)
    assert np.array_equal(group.group, np.load(small_run / "best_groups.npy")[-1])
    assert group.info["generation"] == 2 and group.info["kind"] == "final"
    # the run's own model is carried: IR noise 0, which is not the default
    assert group.info["non_default"]["sensors.ir_noise"] == 0.0
    assert group.cfg["sensors"]["ir_noise"] == 0.0 != load_config()["sensors"]["ir_noise"]
    assert group.info["config_hash"] == sh.config_hash(load_config(small_run / "config.yaml"))
    # the stated scores are the held-out ones, and differ from the same group under defaults
    held_out = dict(run_seed=4, stream=STREAM_POSTEVALUATION, generation=0,
                    sequences=["ABA"] * 40 + ["BAB"] * 40)
    direct = evaluate_groups(group.group[None], group.cfg, **held_out)
    assert direct.M_bar[0] == group.M_bar and direct.L_bar[0] == group.L_bar
    defaults = evaluate_groups(group.group[None], load_config(), **held_out)
    assert not np.array_equal(defaults.m_ev, direct.m_ev)
    # a second ship of the same name is refused, nothing overwritten
    before = yaml_path.read_bytes()
    assert taskalloc(["ship", str(small_run), "--final", "--out", str(out),
                      "--provisional"]) == 2
    assert "already exists" in capsys.readouterr().err and yaml_path.read_bytes() == before


def test_source_run_is_relative_inside_the_working_directory_else_absolute(tmp_path,
                                                                          monkeypatch):
    run = tmp_path / "runs" / "evo" / "v" / "single" / "seed_1"
    run.mkdir(parents=True)
    monkeypatch.chdir(tmp_path)
    assert sh.run_label(run) == "runs/evo/v/single/seed_1"
    assert sh.run_label(Path("runs/evo/v/single/seed_1")) == "runs/evo/v/single/seed_1"
    monkeypatch.chdir(run)
    assert sh.run_label(tmp_path / "runs") == str((tmp_path / "runs").resolve())


def test_ship_plastic_clones_the_agent_whose_clonal_group_scores_highest(small_run, tmp_path):
    path = sh.ship_group(small_run, kind="generation", generation=1, plastic=True,
                         out_dir=tmp_path)
    group = sh.read_shipped(path)
    source = np.load(small_run / "best_groups.npy")[1]
    robot = group.info["cloned_robot"]
    assert group.info["kind"] == "generation_most_plastic_clones"
    assert all(np.array_equal(row, source[robot]) for row in group.group)
    clones = np.array([np.repeat(a[None], 5, axis=0) for a in source])
    cfg = group.cfg.with_overrides({"evaluation": {"common_random_numbers": True}})
    scores = evaluate_groups(clones, cfg, run_seed=4, stream=STREAM_POSTEVALUATION,
                             sequences=["ABA"] * 40 + ["BAB"] * 40).M_bar
    assert robot == int(np.argmax(scores)) and group.M_bar == scores[robot]


def test_ship_group_file_writes_genotypes_with_the_model_it_names(small_run, tmp_path, capsys):
    group = np.random.default_rng(3).random((5, 103))
    np.save(tmp_path / "team.npy", group)
    overlay = tmp_path / "model.yaml"
    overlay.write_text("sensors: {ir_noise: 0.0}\nevolution: {seed: 6}\n", encoding="utf-8")
    out = tmp_path / "groups"
    assert taskalloc(["ship", "--group", str(tmp_path / "team.npy"), "--config", str(overlay),
                      "--name", "team", "--label", "a test team", "--out", str(out)]) == 0
    shipped = sh.read_shipped(out / "team.yaml")
    assert np.array_equal(shipped.group, group) and shipped.info["kind"] == "file"
    assert shipped.info["generation"] is None and shipped.seed == 6
    assert shipped.cfg["sensors"]["ir_noise"] == 0.0
    assert sh.reevaluate(shipped).M_bar[0] == shipped.M_bar
    # the model of a shipped group instead of overlays: the same model, the same score
    assert taskalloc(["ship", "--group", str(tmp_path / "team.npy"), "--model",
                      str(out / "team.yaml"), "--name", "again", "--label", "x",
                      "--out", str(out)]) == 0
    assert sh.read_shipped(out / "again.yaml").M_bar == shipped.M_bar
    capsys.readouterr()
    for argv, message in ((["--group", str(tmp_path / "team.npy"), "--label", "x"], "--name"),
                          ([str(small_run), "--group", str(tmp_path / "team.npy")], "one of the two"),
                          ([str(small_run), "--final", "--label", "x"], "go with --group"),
                          (["--group", str(tmp_path / "none.npy"), "--name", "n", "--label", "x"],
                           "none.npy")):
        assert taskalloc(["ship", *argv, "--out", str(out)]) == 2, argv
        assert message in capsys.readouterr().err, argv
    assert sorted(p.name for p in out.iterdir()) == ["again.npy", "again.yaml", "team.npy",
                                                     "team.yaml"]


def test_ship_refuses_unfinished_or_unevaluated_runs_and_bad_generations(small_run, tmp_path,
                                                                          capsys):
    assert taskalloc(["ship", str(tmp_path), "--final", "--out", str(tmp_path / "g")]) == 2
    assert "not a run folder" in capsys.readouterr().err
    assert taskalloc(["ship", str(small_run), "--out", str(tmp_path / "g")]) == 2
    assert "taskalloc postevaluate" in capsys.readouterr().err      # best needs it
    assert taskalloc(["ship", str(small_run), "--generation", "7",
                      "--out", str(tmp_path / "g")]) == 2
    assert "--generation must be in 0..2" in capsys.readouterr().err
    assert not (tmp_path / "g").exists()


def test_a_shipped_config_the_schema_does_not_know_is_a_clear_error(tmp_path):
    source = SHIPPED[0]
    info = yaml.safe_load(source.read_text(encoding="utf-8"))
    info["config"]["robot"]["wheel_magic"] = 1.0
    shutil.copyfile(source.with_name(info["genotype_file"]), tmp_path / info["genotype_file"])
    bad = tmp_path / source.name
    bad.write_text(yaml.safe_dump(info), encoding="utf-8")
    with pytest.raises(sh.ShipError, match=r"robot\.wheel_magic"):
        sh.read_shipped(bad)


def test_default_replay_group_is_the_best_single_group_real_before_provisional():
    def fake(name, condition, m, provisional=False):
        return sh.ShippedGroup(name, Path(name), np.zeros((5, 103)),
                               {"condition": condition, "provisional": provisional,
                                "postevaluation": {"M_bar": m, "L_bar": 0.0}}, load_config())

    groups = [fake("a", "multi", 6.9), fake("b", "single", 5.0), fake("c", "single", 6.0),
              fake("d", "single", 6.5, provisional=True)]
    assert sh.default_replay_group(groups).name == "c"
    assert sh.default_replay_group(groups[:1]).name == "a"
    assert sh.default_replay_group([]) is None


def test_the_main_job_replays_the_shipped_group_that_scores_highest_of_any_kind():
    def fake(name, condition, m, provisional=False):
        return sh.ShippedGroup(name, Path(name), np.zeros((5, 103)),
                               {"condition": condition, "provisional": provisional,
                                "postevaluation": {"M_bar": m, "L_bar": 0.0}}, load_config())

    groups = [fake("a", "single", 4.4), fake("b", "file", 6.3), fake("c", "multi", 6.9, True)]
    assert sh.best_shipped(groups).name == "b"
    assert sh.best_shipped(groups[2:]).name == "c" and sh.best_shipped([]) is None


# --- reference points ----------------------------------------------------------------------------


def test_reference_controllers_on_the_compiled_loop_equal_the_reference_core():
    cfg = load_config().with_overrides({"evaluation": {"common_random_numbers": True}})
    for name in (ref.STAY_HOME, ref.RULE_BASED):
        fast = ref.evaluate_reference(name, cfg, run_seed=1, stream=STREAM_POSTEVALUATION,
                                      sequences=["ABA", "BAB"])
        core = evaluate_controllers([ref.controllers_of(name, 5)], cfg, run_seed=1,
                                    stream=STREAM_POSTEVALUATION, sequences=["ABA", "BAB"])
        for field in ("m_ev", "tasks", "collisions", "steps_run", "s1", "s3", "frozen"):
            assert np.array_equal(getattr(fast, field), getattr(core, field)), (name, field)
        if name == ref.STAY_HOME:  # every robot P in every trial: 2 in Env A, 4 in Env B
            assert (fast.tasks == 2).all()
            assert fast.m_ev[0].tolist() == [[2.0, 4.0, 2.0], [4.0, 2.0, 4.0]]
        else:  # the rule-based controller sends some robots out to forage
            assert (fast.tasks == 1).any()


def test_reference_table_stay_home_is_3_optimum_7_and_shipped_rows_on_the_same_trials(tmp_path):
    shipped = sh.load_shipped()
    trials = ref.Trials(run_seed=1, sequences_per_type=2)
    cache = tmp_path / "cache.json"
    rows = ref.reference_points(shipped, trials, models=[("defaults", load_config())],
                                cache=cache)
    names = [r["name"] for r in rows]
    assert names[-1] == ref.OPTIMUM and rows[-1]["M_bar"] == 7.0
    stay = [r for r in rows if r["name"] == ref.STAY_HOME]
    assert stay and all(r["M_bar"] == 3.0 and r["percent"] == pytest.approx(300 / 7)
                        for r in stay)
    assert sum(r["name"] == ref.RULE_BASED for r in rows) == len(stay)
    for group in shipped:
        row = next(r for r in rows if r["name"] == group.name)
        direct = evaluate_groups(group.group[None], group.cfg.with_overrides(
            {"evaluation": {"common_random_numbers": True}}), run_seed=1,
            stream=STREAM_POSTEVALUATION, sequences=trials.sequences)
        assert row["M_bar"] == direct.M_bar[0] and row["stated_M_bar"] == group.M_bar
    # a second call reads the controllers' results from the cache
    stored = json.loads(cache.read_text())
    for key in stored:
        stored[key]["M_bar"] = -1.0
    cache.write_text(json.dumps(stored))
    again = ref.reference_points(shipped, trials, models=[("defaults", load_config())],
                                 cache=cache)
    assert all(r["M_bar"] == -1.0 for r in again if r["kind"] == "reference")
    text = ref.reference_markdown(rows, trials)
    assert "stay-home" in text and "optimum" in text and "run seed 1" in text


# --- the main job's choice of replay ----------------------------------------------------------


def test_main_job_names_an_unknown_replay_group_before_evolving_anything(tmp_path, capsys):
    code = taskalloc(["run", "--out", str(tmp_path / "main"), "--replay-group", "no_such"])
    err = capsys.readouterr().err
    assert code == 2 and "no shipped group 'no_such'" in err
    assert SHIPPED[0].stem in err                       # it lists what is there
    assert not (tmp_path / "main").exists()


def test_main_job_replays_the_best_shipped_group_by_default():
    from taskalloc_ros.postevaluation.main_job import shipped_source

    source = shipped_source(log=lambda m: None)
    best = sh.best_shipped(sh.load_shipped())
    assert np.array_equal(source.group, best.group) and source.seed == best.seed
    assert source.M_bar == best.M_bar and best.name in source.label
    named = shipped_source(str(SHIPPED[0]), log=lambda m: None)     # a YAML path works too
    assert np.array_equal(named.group, np.load(SHIPPED[0].with_suffix(".npy")))


def test_bench_evolved_population_is_the_best_shipped_single_group_under_its_own_model():
    from taskalloc_ros.commands.bench import population_groups

    cfg = load_config(overrides={"engine": {"threads": 2, "slots": 4}})
    assert population_groups("random", cfg) == (cfg, None)
    timed, groups = population_groups("evolved", cfg)
    best = sh.default_replay_group(sh.load_shipped())
    assert best.condition == "single"
    assert groups.shape == (cfg["evolution"]["groups_clonal"],) + best.group.shape
    assert all(np.array_equal(g, best.group) for g in groups)
    for section in sh.MODEL_SECTIONS:               # the model it evolved under ...
        assert timed[section] == best.cfg[section]
    assert timed["engine"] == cfg["engine"]          # ... on the engine settings asked for
