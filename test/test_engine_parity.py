"""The batch engine equals the reference core: per-trial records, and state after every step.

Cases are built to force every branch of the trial protocol: random groups (collisions, some
frozen robots, F and P tasks), a jittering genotype in a crowded nest (more than 10 collisions:
early end), a reversing genotype with a near arena limit (every robot frozen: early end),
groups of 5 to 11 robots, common random numbers on and off, short and full-length trials.
The coverage test asserts that those cases actually occurred.
"""

import json

import numpy as np
import pytest

from taskalloc_ros.core.config import load_config
from taskalloc_ros.core.ctrnn import N_GENES, N_SCRATCH, CTRNNController
from taskalloc_ros.core.evaluate import evaluate_groups
from taskalloc_ros.core.model import Model
from taskalloc_ros.core.params import N_RAW, TASK_F, TASK_P
from taskalloc_ros.core.randomness import draw_trial, trial_rng
from taskalloc_ros.core.robot import MOTION_ROWS, MOVE_ROWS
from taskalloc_ros.core.trial import Trial

BASE = load_config()
# Short trials in which the foraging site is reachable, so that F tasks occur too.
SHORT = BASE.with_overrides({
    "trial": {"steps": 150, "phase1_steps": 30, "phase2_steps_range": [60, 80], "visit_steps": 10},
    "world": {"foraging_light_distance_range_cm": [55.0, 65.0]}})
SMALL_NEST = SHORT.with_overrides({"world": {"nest_radius_range_cm": [14.0, 16.0]}})
NEAR_LIMIT = SHORT.with_overrides({"world": {"arena_limit_radius_cm": 80.0}})
NO_CRN = SHORT.with_overrides({"evaluation": {"common_random_numbers": False}})
SEQUENCES = ["ABA", "BAB"]
ARRAYS = ("m_ev", "u", "p", "collisions", "steps_run", "early_end", "phase2_steps", "s1", "s3",
          "tasks", "frozen")
EXACT = ("collisions", "steps_run", "early_end", "phase2_steps", "s1", "s3", "tasks", "frozen")


def jitter_genotype():
    """Return genes whose network flips the wheels between +1 and -0.5 every step.

    Five identical self-inhibiting inter-neurons (tau = 0.1 s, so dT / tau = 1) form a
    period-2 oscillator; the robots creep towards the nest centre, then bump into each other
    on every forward step: a new contact every other step, more than 10 collisions.
    """
    g = np.empty(N_GENES)
    g[0:55], g[55:80], g[80:90] = 0.625, 0.0, 1.0   # sensor->inter +1, inter->inter -4, ->motor +4
    g[90:95], g[95], g[96:101] = 0.0, 1.0, 0.4      # tau 0.1, beta_I +4, inter biases -0.8
    g[101], g[102] = 0.3625, 0.0                    # beta_O -1.1, gain 1
    return g


def reverse_genotype():
    """Return genes that drive both wheels at about -0.96: robots back out of the nest, apart."""
    g = np.full(N_GENES, 0.5)
    g[80:90], g[101] = 0.0, 0.0                     # inter->motor -4, beta_O -4
    return g


def random_groups(seed, groups, robots):
    return np.random.default_rng(seed).uniform(size=(groups, robots, N_GENES))


def mixed(seed, special, count, robots=5):
    """Return one group: `count` robots with the special genotype, the rest random."""
    group = random_groups(seed, 1, robots)
    group[0, :count] = special
    return group


CASES = [  # (name, groups, config, run_seed)
    ("random", random_groups(1, 10, 5), SHORT, 11),
    ("random-no-crn", random_groups(2, 5, 5), NO_CRN, 12),
    ("random-small-nest", random_groups(3, 5, 5), SMALL_NEST, 13),
    ("jitter", np.array([[jitter_genotype()] * 5]), SHORT, 14),
    ("jitter-mixed", mixed(4, jitter_genotype(), 3), SMALL_NEST, 15),
    ("reverse", np.array([[reverse_genotype()] * 5]), NEAR_LIMIT, 16),
    ("reverse-mixed", mixed(5, reverse_genotype(), 2), NEAR_LIMIT, 17),
    ("jitter-groups", np.concatenate([mixed(30 + n, jitter_genotype(), n) for n in (2, 3, 4)]),
     SMALL_NEST, 30),
    ("reverse-groups-no-crn", np.array([[reverse_genotype()] * 5] * 2),
     NO_CRN.with_overrides({"world": {"arena_limit_radius_cm": 80.0}}), 31),
] + [
    (f"random-{robots}-robots", random_groups(20 + robots, 1, robots),
     NO_CRN if robots % 2 else SHORT, 20 + robots)
    for robots in (6, 7, 8, 9, 10, 11)
] + [
    ("random-full-length", random_groups(6, 1, 5), BASE, 18),
    ("reverse-full-length", np.array([[reverse_genotype()] * 5]), BASE, 19),
]


def first_difference(core, batch):
    """Return a message naming the first trial whose records differ, or None."""
    for g in range(core.groups):
        for a, b in zip(core.records(g), batch.records(g)):
            if a != b:
                return f"group {g}: core {a}\n  batch {b}"
    return None


@pytest.fixture(scope="module")
def evaluations():
    """Evaluate every case with both engines (the core is slow: short trials mostly)."""
    out = []
    for name, groups, cfg, seed in CASES:
        sequences = SEQUENCES if cfg is not BASE else ["ABA"]   # full length: one sequence
        kwargs = dict(run_seed=seed, generation=1, sequences=sequences)
        out.append((name, evaluate_groups(groups, cfg, engine="core", **kwargs),
                    evaluate_groups(groups, cfg, engine="batch", **kwargs)))
    return out


def test_engine_trial_records_equal_the_core_records(evaluations):
    for name, core, batch in evaluations:
        for field in EXACT:
            assert np.array_equal(getattr(core, field), getattr(batch, field)), \
                f"{name}: {field} differs\n  {first_difference(core, batch)}"
        for field in ("m_ev", "u", "p"):
            np.testing.assert_allclose(getattr(batch, field), getattr(core, field), rtol=0,
                                       atol=1e-9, err_msg=f"{name}: {field}")
        np.testing.assert_allclose(batch.F_bar, core.F_bar, rtol=0, atol=1e-9, err_msg=name)


def test_parity_trials_include_collisions_frozen_robots_and_both_early_ends(evaluations):
    trials = sum(core.m_ev.size for _, core, _ in evaluations)
    stacked = {field: np.concatenate([getattr(c, field).reshape(-1) for _, c, _ in evaluations])
               for field in ("collisions", "early_end")}
    frozen_any = np.concatenate([c.frozen.any(-1).reshape(-1) for _, c, _ in evaluations])
    frozen_all = np.concatenate([c.frozen.all(-1).reshape(-1) for _, c, _ in evaluations])
    tasks = np.concatenate([c.tasks.reshape(-1) for _, c, _ in evaluations])
    early, collisions = stacked["early_end"], stacked["collisions"]
    assert trials >= 200
    assert (collisions > 0).sum() >= 50
    assert (frozen_any & ~frozen_all).sum() >= 10                 # some robots frozen, not all
    assert (early & frozen_all).sum() >= 5                         # all frozen: early end
    assert (early & (collisions > BASE["trial"]["max_collisions"])).sum() >= 5   # > 10 collisions
    assert (~early).sum() >= 100                                   # and trials that ran to the end
    assert (tasks == TASK_F).sum() >= 10 and (tasks == TASK_P).sum() >= 10
    sizes = {core.tasks.shape[-1] for _, core, _ in evaluations}
    assert sizes == set(range(5, 12))


def test_common_random_numbers_share_draws_across_groups_only_when_on(evaluations):
    by_name = {name: batch for name, _, batch in evaluations}
    shared, own = by_name["random"], by_name["random-no-crn"]
    assert (shared.phase2_steps == shared.phase2_steps[:1]).all()
    assert not (own.phase2_steps == own.phase2_steps[:1]).all()


def test_eighty_sequences_of_the_post_evaluation_run_and_match_the_first_four():
    cfg = SHORT.with_overrides({"trial": {"steps": 40, "phase1_steps": 10,
                                          "phase2_steps_range": [15, 20]}})
    group = random_groups(7, 2, 5)
    many = evaluate_groups(group, cfg, run_seed=3, sequences=["ABA"] * 40 + ["BAB"] * 40)
    few = evaluate_groups(group, cfg, run_seed=3, sequences=["ABA"] * 4)
    assert many.m_ev.shape == (2, 80, 3)
    for field in ARRAYS:
        assert np.array_equal(getattr(many, field)[:, :4], getattr(few, field)), field


def test_engine_equals_the_core_with_an_evorobot_ir_table(tmp_path):
    rng = np.random.default_rng(5)
    n_dist, n_angles = 6, 12                      # 6 distances x 12 angles x 8 sensors
    table = tmp_path / "ir.sample"
    rows = [f"8 {n_angles} {n_dist} 5 10"]
    for d in range(n_dist):
        rows += [" ".join(str(int(v)) for v in rng.integers(0, 1024 * (n_dist - d) // n_dist, 8))
                 for _ in range(n_angles)]
    table.write_text("\n".join(rows) + "\n")
    cfg = SMALL_NEST.with_overrides({"sensors": {"ir_table_file": str(table)}})
    group = random_groups(9, 1, 5)
    core = evaluate_groups(group, cfg, run_seed=2, sequences=SEQUENCES, engine="core")
    batch = evaluate_groups(group, cfg, run_seed=2, sequences=SEQUENCES, engine="batch")
    assert core.records(0) == batch.records(0), first_difference(core, batch)
    assert (core.collisions > 0).any()


def _engine_step_state(trial, controllers):
    """Return copies of a core Trial's and its controllers' state as the engine's arrays."""
    copy = lambda a: np.array(a, copy=True)  # noqa: E731
    return dict(
        phys=np.concatenate([c.phys for c in controllers], axis=1),
        state=np.concatenate([c.state for c in controllers], axis=1),
        raw=np.zeros((trial.robots, N_RAW)), scratch=np.zeros((N_SCRATCH, trial.robots)),
        motion=np.zeros((MOTION_ROWS, trial.robots)), moves=np.zeros((MOVE_ROWS, trial.robots)),
        wheels=np.zeros((trial.robots, 2)), poses=copy(trial.poses), trig=copy(trial.trig),
        frozen=copy(trial.frozen), blocked_prev=copy(trial.blocked_prev),
        blocked_now=copy(trial.blocked_now), s1=copy(trial.s1), s3=copy(trial.s3),
        phase2_in_nest=copy(trial.phase2_in_nest), visit_run=copy(trial.visit_run),
        visited=copy(trial.visited))


@pytest.mark.parametrize("cfg, genotypes", [
    (SMALL_NEST, "jitter-mixed"),
    (NEAR_LIMIT, "reverse-mixed"),
    (SHORT, "random"),
])
def test_compiled_step_equals_the_core_trial_step_from_the_same_state(cfg, genotypes):
    from taskalloc_ros.engine.batch import step_compiled

    group = {name: groups for name, groups, *_ in CASES}[genotypes][0]
    model = Model.from_config(cfg)
    p = model.params
    draws = draw_trial(trial_rng(9, 0, 0, 0, 0), cfg, len(group))
    controllers = [CTRNNController(genes, cfg) for genes in group]
    trial = Trial(model, draws, "A", draws.start_poses)
    seen_collision = False
    while not trial.done:
        k, phase, collisions_before = trial.step, trial.phase, trial.collisions
        engine = _engine_step_state(trial, controllers)
        raw = trial.read_sensors()
        wheels = [controller.act(raw[r]) for r, controller in enumerate(controllers)]
        trial.advance(wheels)
        new = step_compiled(k, phase, trial.env_code, draws.nest_radius, draws.light_x,
                            draws.light_y, draws.ir_noise, draws.motor_noise, engine["phys"],
                            engine["state"], engine["raw"], engine["scratch"], engine["wheels"],
                            engine["poses"], engine["trig"], engine["frozen"],
                            engine["blocked_prev"], engine["blocked_now"], engine["s1"],
                            engine["s3"], engine["phase2_in_nest"], engine["visit_run"],
                            engine["visited"], p, model.ir_axes, model.ir_table,
                            model.ir_table_meta, model.neuron_table, model.neuron_counts,
                            engine["motion"], engine["moves"])
        assert new == trial.collisions - collisions_before, f"step {k}: collisions"
        seen_collision |= new > 0
        assert np.array_equal(engine["raw"], raw), f"step {k}: sensors"
        assert np.array_equal(engine["wheels"], np.array(wheels)), f"step {k}: wheels"
        assert np.array_equal(engine["state"], np.concatenate([c.state for c in controllers], axis=1)), \
            f"step {k}: network state"
        for name in ("poses", "trig", "frozen", "blocked_prev", "s1", "s3", "phase2_in_nest",
                     "visit_run", "visited"):
            assert np.array_equal(engine[name], getattr(trial, name)), f"step {k}: {name}"
    assert trial.step > 10
    if genotypes != "random":
        assert seen_collision or trial.frozen.any()


def test_evaluate_command_gives_the_same_records_with_either_engine(tmp_path, capsys):
    from taskalloc_ros.cli import main

    overlay = tmp_path / "short.yaml"
    overlay.write_text("trial: {steps: 40, phase1_steps: 10, phase2_steps_range: [15, 20]}\n")
    genes = tmp_path / "group.npy"
    np.save(genes, random_groups(8, 1, 5)[0])
    records = {}
    for engine in ("core", "batch", None):
        argv = ["evaluate", "--group", str(genes), "--seed", "4", "--config", str(overlay),
                "--json"]
        assert main(argv + (["--engine", engine] if engine else [])) == 0
        records[engine] = json.loads(capsys.readouterr().out.strip().splitlines()[-1])
    assert records["core"] == records["batch"] == records[None]      # batch is the default


def test_engine_records_do_not_depend_on_slots_or_threads():
    from taskalloc_ros.engine.batch import set_threads

    groups = np.concatenate([random_groups(40, 5, 5), mixed(41, jitter_genotype(), 3),
                             mixed(42, jitter_genotype(), 5)])
    runs = {}
    for slots, threads in ((1, 1), (3, 2), (8, 1), (64, 2)):
        cfg = SMALL_NEST.with_overrides({"engine": {"slots": slots, "threads": threads}})
        runs[slots, threads] = evaluate_groups(groups, cfg, run_seed=5, sequences=SEQUENCES)
    set_threads(0)
    first = runs[1, 1]
    assert first.early_end.any() and not first.early_end.all()   # slots refill at different times
    for key, other in runs.items():
        for name in ARRAYS:
            assert np.array_equal(getattr(first, name), getattr(other, name)), (key, name)
