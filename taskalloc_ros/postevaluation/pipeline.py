"""Section 7's post-evaluation tests of one finished run, as files in `<run>/postevaluation/`.

Every group meets the same held-out t-sequences: `sequences_per_type` ABA then as many BAB
(paper: 40 + 40, 240 trials), drawn from the post-evaluation stream (evolution never draws from
it) with the run's seed, generation index 0, common random numbers. The tests, in order:

    best_groups   the archived groups of the last `last_generations` generations (best 5 per
                  generation in clonal/single, every Pareto-optimal group in multi), distinct
                  groups evaluated once; the run's best group has the highest post-evaluated M_bar
    homogeneous   single/multi: every distinct agent of the groups above homogeneous_threshold x 7
                  (and of the best group), cloned into a group of R (Figure 4); the best group's
                  most plastic agent is the one whose clonal group scores the highest M_bar
    replacement   single/multi: the best group with every combination of 1..R-1 of the other
                  agents replaced by the most plastic one (Figure 6), per-trial M_ev
    scalability   the best group plus 0..max_group_size-R clones of the most plastic agent
                  (Figure 7), per-trial M_ev
    trajectory    single/multi: the best group of every `trajectory_every` generation (multi: also
                  the non-dominated group of highest L_bar) re-evaluated (Figure 5)

Files (each written atomically; `summary.json` last):

    config.yaml         the post-evaluation's resolved config (the run's, plus overlays)
    state.json          per test: the key of its inputs and the seconds it took
    best_groups.csv     one row per archived group: generation, place, distinct id, scores
    best_groups.npz     the distinct groups and their post-evaluated M_bar, L_bar
    best_group.npy      the run's best group (R, 103)
    homogeneous.csv     one row per distinct agent: its clonal group's M_bar, L_bar, qualifies, ...
    homogeneous_agents.npy
    replacement.csv     replaced (count, robots), sequence, trial, environment, m_ev
    scalability.csv     size, draw generation, sequence, trial, environment, m_ev
    trajectory.csv      generation, kind (best_M, best_L), scores from evolution and re-evaluated
    summary.json        what was tested and the headline numbers

A re-run reuses every test whose key (the config values and input files it depends on) is
unchanged, and resumes a long test from its last saved chunk.
"""

from __future__ import annotations

import hashlib
import json
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable, Iterable, Mapping

import numpy as np

from taskalloc_ros.core.config import Config, ConfigError, load_config
from taskalloc_ros.evolution.run import CONFIG, SUMMARY, RunError, RunFolder, flat_items
from taskalloc_ros.postevaluation import selection as sel
from taskalloc_ros.storage import (csv_bytes, json_bytes, npy_bytes, npz_bytes, read_csv,
                                   write_atomic)

FOLDER = "postevaluation"
STATE = "state.json"
VERSION = 1
CHUNK_GROUPS = 64
MAX_PLACEMENT_REDRAWS = 100
ENV_LETTERS = ("A", "B")

# Config keys that decide the numbers (engine threads, graph and study settings do not).
MODEL_PREFIXES = ("world.", "robot.", "sensors.", "ctrnn.", "trial.")
RUN_KEYS = ("evolution.seed", "evolution.condition", "evolution.generations")
STAGE_KEYS = {
    "best_groups": ("postevaluation.sequences_per_type", "postevaluation.last_generations"),
    "homogeneous": ("postevaluation.homogeneous_threshold", "postevaluation.most_plastic_rule"),
    "replacement": (),
    "scalability": ("postevaluation.max_group_size",),
    "trajectory": ("postevaluation.trajectory_sequences_per_type",
                   "postevaluation.trajectory_every"),
}
UPSTREAM = {"best_groups": None, "homogeneous": "best_groups", "replacement": "homogeneous",
            "scalability": "homogeneous", "trajectory": None}
ACLONAL = ("single", "multi")

Log = Callable[[str], None]


class PostevaluationError(RunError):
    """The post-evaluation cannot run: the message says why."""


# --- keys (the files' bytes and atomic writes: taskalloc_ros.storage) -----------------------------


def digest(*parts) -> str:
    """Return a short SHA-256 of some JSON-able values."""
    text = json.dumps(parts, sort_keys=True, default=str)
    return hashlib.sha256(text.encode("utf-8")).hexdigest()[:20]


# --- config -----------------------------------------------------------------------------------


def postevaluation_config(run_dir: str | Path, overlays: Iterable[str | Path] = ()) -> Config:
    """Return the run's recorded config with the overlays on top (common random numbers on)."""
    run_dir = Path(run_dir)
    if not (run_dir / CONFIG).is_file():
        raise PostevaluationError(f"{run_dir} is not a run folder ({CONFIG} missing)")
    try:
        cfg = load_config(run_dir / CONFIG, *overlays)
    except ConfigError as error:
        raise PostevaluationError(str(error)) from None
    return sel.held_out_config(cfg)


def relevant_values(cfg: Config, stage: str) -> dict:
    """Return the config values a test's results depend on."""
    flat = flat_items(cfg.to_dict())
    keys = set(RUN_KEYS) | set(STAGE_KEYS[stage])
    if stage == "trajectory":
        keys.discard("postevaluation.sequences_per_type")
    return {k: v for k, v in sorted(flat.items())
            if k in keys or k.startswith(MODEL_PREFIXES)}


def changed_values(old: Config, new: Config) -> list[str]:
    """Return 'key: old -> new' for every differing value."""
    a, b = flat_items(old.to_dict()), flat_items(new.to_dict())
    return [f"{k}: {a.get(k, '(absent)')!r} -> {b.get(k, '(absent)')!r}"
            for k in sorted(set(a) | set(b)) if a.get(k) != b.get(k)]


# --- evaluation -------------------------------------------------------------------------------


@dataclass
class Scores:
    """Post-evaluated scores of some groups on the same held-out t-sequences."""

    M_bar: np.ndarray            # (G,)
    L_bar: np.ndarray            # (G,)
    m_ev: np.ndarray             # (G, S, V)
    draw_generation: int = 0

    @classmethod
    def empty(cls, sequences: list[str]) -> "Scores":
        return cls(np.zeros(0), np.zeros(0), np.zeros((0, len(sequences), len(sequences[0]))))


class HeldOutEvaluator:
    """Evaluates groups on the held-out t-sequences of one run, in chunks, on the batch engine.

    Where a held-out t-sequence cannot place all robots of a large group in its nest (the start
    placement gives up), the whole held-out set of that group size is redrawn from the next
    post-evaluation generation index until every t-sequence places; the index used is recorded.
    """

    def __init__(self, cfg: Config, sequences: list[str]):
        self.cfg = cfg
        self.sequences = sequences
        self.seed = int(cfg["evolution"]["seed"])
        self.draw_generation: dict[int, int] = {}

    def _evaluate(self, groups: np.ndarray):
        from taskalloc_ros.core.evaluate import evaluate_groups
        from taskalloc_ros.core.randomness import STREAM_POSTEVALUATION

        robots = groups.shape[1]
        start = self.draw_generation.get(robots, 0)
        for generation in range(start, start + MAX_PLACEMENT_REDRAWS):
            try:
                result = evaluate_groups(groups, self.cfg, run_seed=self.seed,
                                         generation=generation, stream=STREAM_POSTEVALUATION,
                                         sequences=self.sequences, engine="batch")
            except ValueError as error:
                if "cannot place" not in str(error):
                    raise
                continue
            self.draw_generation[robots] = generation
            return result, generation
        raise PostevaluationError(
            f"no held-out set of {len(self.sequences)} t-sequences places {robots} robots "
            f"(tried {MAX_PLACEMENT_REDRAWS} draws)")

    def __call__(self, groups: np.ndarray, *, partial: Path | None = None, key: str = "",
                 bar=None) -> Scores:
        """Return the scores of groups (G, R, genes); with `partial`, save after every chunk."""
        groups = np.asarray(groups, dtype=np.float64)
        if len(groups) == 0:
            return Scores.empty(self.sequences)
        done = Scores.empty(self.sequences)
        if partial is not None and partial.exists():
            with np.load(partial, allow_pickle=False) as data:
                if str(data["key"]) == key and int(data["groups"]) == len(groups):
                    done = Scores(data["M_bar"], data["L_bar"], data["m_ev"],
                                  int(data["draw_generation"]))
                    self.draw_generation.setdefault(groups.shape[1], done.draw_generation)
        if bar is not None:
            bar.update(len(done.M_bar))
        parts = [done]
        generation = done.draw_generation
        position = len(done.M_bar)
        while position < len(groups):
            chunk = groups[position:position + CHUNK_GROUPS]
            result, generation = self._evaluate(chunk)
            parts.append(Scores(result.M_bar, result.L_bar, result.m_ev, generation))
            position += len(chunk)
            if partial is not None and position < len(groups):
                so_far = concat(parts)
                write_atomic(partial, npz_bytes(
                    key=np.array(key), groups=np.array(len(groups)), M_bar=so_far.M_bar,
                    L_bar=so_far.L_bar, m_ev=so_far.m_ev, draw_generation=np.array(generation)))
            if bar is not None:
                bar.update(len(chunk))
        out = concat(parts)
        out.draw_generation = generation
        return out


def concat(parts: list[Scores]) -> Scores:
    return Scores(np.concatenate([p.M_bar for p in parts]),
                  np.concatenate([p.L_bar for p in parts]),
                  np.concatenate([p.m_ev for p in parts]), parts[-1].draw_generation)


def trial_rows(sequences: list[str], m_ev: np.ndarray, prefix: list) -> list[list]:
    """Return one CSV row per trial: prefix..., sequence, trial, environment, m_ev."""
    return [prefix + [s, v, env, float(m_ev[s, v])]
            for s, seq in enumerate(sequences) for v, env in enumerate(seq)]


# --- the run's inputs -------------------------------------------------------------------------


@dataclass
class RunInputs:
    """What the post-evaluation reads from a finished run folder."""

    folder: Path
    cfg: Config
    condition: str
    seed: int
    generations: int
    summary: dict
    archive: list[dict]
    archive_groups: np.ndarray
    best_groups: np.ndarray
    best_L_groups: np.ndarray | None
    generation_rows: list[dict]

    @classmethod
    def read(cls, folder: Path, cfg: Config) -> "RunInputs":
        if not (folder / SUMMARY).is_file():
            raise PostevaluationError(f"{folder} is not a finished run ({SUMMARY} missing)")
        try:
            summary = json.loads((folder / SUMMARY).read_text(encoding="utf-8"))
            archive = read_csv(folder / "archive.csv")
            archive_groups = np.load(folder / "archive_groups.npy", allow_pickle=False)
            best_groups = np.load(folder / "best_groups.npy", allow_pickle=False)
            best_L = folder / "best_L_groups.npy"
            best_L_groups = np.load(best_L, allow_pickle=False) if best_L.exists() else None
            generation_rows = read_csv(folder / "generations.csv")
        except (OSError, ValueError, KeyError) as error:
            raise PostevaluationError(f"{folder}: cannot read the run's files: {error}") from None
        if len(archive) != len(archive_groups):
            raise PostevaluationError(f"{folder}: archive.csv and archive_groups.npy disagree "
                                      f"({len(archive)} rows, {len(archive_groups)} groups)")
        return cls(folder, cfg, cfg["evolution"]["condition"], int(cfg["evolution"]["seed"]),
                   int(summary["generations"]), summary, archive, archive_groups, best_groups,
                   best_L_groups, generation_rows)

    @property
    def robots(self) -> int:
        return int(self.archive_groups.shape[1] if len(self.archive_groups)
                   else self.best_groups.shape[1])


# --- the tests --------------------------------------------------------------------------------


@dataclass
class Context:
    """One post-evaluation in progress: inputs, output folder, keys, evaluator, progress."""

    run: RunInputs
    out: Path
    state: dict
    log: Log
    progress: bool
    keys: dict = field(default_factory=dict)
    evaluator: HeldOutEvaluator | None = None
    sequences: list = field(default_factory=list)

    @property
    def cfg(self) -> Config:
        return self.run.cfg

    @property
    def post(self) -> Mapping:
        return self.cfg["postevaluation"]

    def key(self, stage: str) -> str:
        if stage not in self.keys:
            upstream = UPSTREAM[stage]
            self.keys[stage] = digest(VERSION, stage, relevant_values(self.cfg, stage),
                                      self.run.summary.get("files", {}),
                                      self.key(upstream) if upstream else "")
        return self.keys[stage]

    def is_done(self, stage: str) -> bool:
        entry = self.state.get(stage)
        return bool(entry) and entry.get("key") == self.key(stage) and all(
            (self.out / name).exists() for name in entry.get("files", []))

    def record(self, stage: str, files: list[str], seconds: float, **extra) -> None:
        self.state[stage] = {"key": self.key(stage), "files": files,
                             "seconds": round(seconds, 3), **extra}
        write_atomic(self.out / STATE, json_bytes(self.state))
        (self.out / f".partial_{stage}.npz").unlink(missing_ok=True)

    def bar(self, stage: str, total: int):
        if not self.progress or total == 0:
            return None
        from tqdm import tqdm

        return tqdm(total=total, desc=f"{self.run.condition} seed {self.run.seed}: {stage}",
                    unit="group", file=sys.stderr, dynamic_ncols=True, leave=False)

    def evaluate(self, stage: str, groups: np.ndarray, evaluator: HeldOutEvaluator | None = None
                 ) -> Scores:
        bar = self.bar(stage, len(groups))
        try:
            return (evaluator or self.evaluator)(
                groups, partial=self.out / f".partial_{stage}.npz", key=self.key(stage), bar=bar)
        finally:
            if bar is not None:
                bar.close()


def best_groups_test(ctx: Context) -> dict:
    """Evaluate the archive of the last N generations; return the run's best group."""
    run = ctx.run
    last = int(ctx.post["last_generations"])
    generations = np.array([int(row["generation"]) for row in run.archive], dtype=np.int64)
    rows = sel.last_generation_rows(generations, run.generations, last)
    if len(rows) == 0:
        raise PostevaluationError(f"{run.folder}: the archive holds no group of the last {last} "
                                  "generations")
    if not ctx.is_done("best_groups"):
        began = time.perf_counter()
        distinct, inverse = sel.unique_groups(run.archive_groups[rows])
        ctx.log(f"best-group test: {len(rows)} archived groups of generations "
                f"{generations[rows].min()}-{generations[rows].max()}, {len(distinct)} distinct, "
                f"{len(ctx.sequences) * len(ctx.sequences[0])} trials each")
        scores = ctx.evaluate("best_groups", distinct)
        table = [[int(run.archive[i]["generation"]), int(run.archive[i]["place"]), int(i),
                  int(inverse[k]), float(run.archive[i]["M_bar"]), float(run.archive[i]["L_bar"]),
                  float(scores.M_bar[inverse[k]]), float(scores.L_bar[inverse[k]])]
                 for k, i in enumerate(rows)]
        best = sel.best_index(scores.M_bar, scores.L_bar)
        write_atomic(ctx.out / "best_groups.csv", csv_bytes(
            ("generation", "place", "archive_row", "group", "evo_M_bar", "evo_L_bar", "M_bar",
             "L_bar"), table))
        write_atomic(ctx.out / "best_groups.npz", npz_bytes(
            groups=distinct, M_bar=scores.M_bar, L_bar=scores.L_bar))
        write_atomic(ctx.out / "best_group.npy", npy_bytes(distinct[best]))
        first_row = int(rows[np.flatnonzero(inverse == best)[0]])
        ctx.record("best_groups", ["best_groups.csv", "best_groups.npz", "best_group.npy"],
                   time.perf_counter() - began, best=int(best), archive_row=first_row,
                   archived=int(len(rows)), distinct=int(len(distinct)))
    entry = ctx.state["best_groups"]
    with np.load(ctx.out / "best_groups.npz", allow_pickle=False) as data:
        M_bar, L_bar, groups = data["M_bar"], data["L_bar"], data["groups"]
    best = int(entry["best"])
    row = run.archive[int(entry["archive_row"])]
    return {"group": best, "archive_row": int(entry["archive_row"]),
            "generation": int(row["generation"]), "place": int(row["place"]),
            "M_bar": float(M_bar[best]), "L_bar": float(L_bar[best]),
            "evo_M_bar": float(row["M_bar"]), "evo_L_bar": float(row["L_bar"]),
            "archived": int(entry["archived"]), "distinct": int(entry["distinct"]),
            "genotypes": groups[best], "groups": groups, "all_M_bar": M_bar}


def homogeneous_test(ctx: Context, best: dict) -> dict:
    """Clone every agent of the groups above threshold; return the best group's most plastic."""
    robots = ctx.run.robots
    if ctx.run.condition not in ACLONAL:
        # clonal groups are homogeneous already: each agent's clonal group is the group itself
        return {"robot": 0, "homogeneous_M_bar": best["M_bar"],
                "homogeneous_M_bar_of_robots": [best["M_bar"]] * robots,
                "agents": 0, "qualifying_agents": 0, "applies": False}
    threshold = float(ctx.post["homogeneous_threshold"])
    if not ctx.is_done("homogeneous"):
        began = time.perf_counter()
        qualifying = sel.above_threshold(best["all_M_bar"], threshold)
        agents = sel.homogeneous_agents(best["groups"], qualifying, extra=[best["group"]])
        ctx.log(f"homogeneous test: {len(qualifying)} groups above {threshold:.0%} of 7, "
                f"{int(agents.qualifies.sum())} distinct agents (+"
                f"{int((~agents.qualifies).sum())} of the best group), each cloned x{robots}")
        clones = np.array([sel.clone_group(a, robots) for a in agents.genotypes])
        scores = ctx.evaluate("homogeneous", clones)
        in_best = [";".join(str(r) for g, r in pos if g == best["group"])
                   for pos in agents.positions]
        write_atomic(ctx.out / "homogeneous.csv", csv_bytes(
            ("agent", "M_bar", "L_bar", "qualifies", "groups", "best_group_robots"),
            [[a, float(scores.M_bar[a]), float(scores.L_bar[a]), int(agents.qualifies[a]),
              len({g for g, _ in agents.positions[a]}), in_best[a]]
             for a in range(len(agents.genotypes))]))
        write_atomic(ctx.out / "homogeneous_agents.npy", npy_bytes(agents.genotypes))
        ctx.record("homogeneous", ["homogeneous.csv", "homogeneous_agents.npy"],
                   time.perf_counter() - began, agents=len(agents.genotypes),
                   qualifying_agents=int(agents.qualifies.sum()))
    rows = read_csv(ctx.out / "homogeneous.csv")
    per_robot = [0.0] * robots
    for row in rows:
        for r in filter(None, row["best_group_robots"].split(";")):
            per_robot[int(r)] = float(row["M_bar"])
    target = sel.most_plastic(per_robot)
    return {"robot": target, "homogeneous_M_bar": per_robot[target],
            "homogeneous_M_bar_of_robots": per_robot, "agents": len(rows),
            "qualifying_agents": sum(int(row["qualifies"]) for row in rows), "applies": True}


def replacement_test(ctx: Context, best: dict, plastic: dict) -> dict:
    """Replace 0..R-1 of the best group's other agents by its most plastic one."""
    if ctx.run.condition not in ACLONAL:
        return {"applies": False}
    if not ctx.is_done("replacement"):
        began = time.perf_counter()
        hybrids = sel.replacement_groups(best["genotypes"], plastic["robot"])
        ctx.log(f"replacement test: robot {plastic['robot']} replaces 0..{ctx.run.robots - 1} "
                f"others, {len(hybrids)} groups")
        scores = ctx.evaluate("replacement", np.array([h.group for h in hybrids]))
        rows = []
        for h, m_ev in zip(hybrids, scores.m_ev):
            rows += trial_rows(ctx.sequences, m_ev, [h.count, h.label])
        write_atomic(ctx.out / "replacement.csv", csv_bytes(
            ("replaced_count", "replaced", "sequence", "trial", "environment", "m_ev"), rows))
        ctx.record("replacement", ["replacement.csv"], time.perf_counter() - began,
                   groups=len(hybrids), M_bar=[float(m) for m in scores.M_bar])
    return {"applies": True, "groups": ctx.state["replacement"]["groups"]}


def scalability_test(ctx: Context, best: dict, plastic: dict) -> dict:
    """Add clones of the most plastic agent up to max_group_size robots."""
    max_size = int(ctx.post["max_group_size"])
    if not ctx.is_done("scalability"):
        began = time.perf_counter()
        groups = sel.scalability_groups(best["genotypes"], plastic["robot"], max_size)
        ctx.log(f"scalability test: clones of robot {plastic['robot']}, group sizes "
                f"{ctx.run.robots}..{max_size}")
        rows, M_bar, generations = [], {}, {}
        bar = ctx.bar("scalability", len(groups))
        for group in groups:
            scores = ctx.evaluator(group[None])
            size = group.shape[0]
            M_bar[size], generations[size] = float(scores.M_bar[0]), scores.draw_generation
            rows += trial_rows(ctx.sequences, scores.m_ev[0], [size, scores.draw_generation])
            if bar is not None:
                bar.update(1)
        if bar is not None:
            bar.close()
        write_atomic(ctx.out / "scalability.csv", csv_bytes(
            ("size", "draw_generation", "sequence", "trial", "environment", "m_ev"), rows))
        ctx.record("scalability", ["scalability.csv"], time.perf_counter() - began,
                   M_bar={str(k): v for k, v in M_bar.items()},
                   draw_generation={str(k): v for k, v in generations.items()})
    entry = ctx.state["scalability"]
    return {"sizes": sorted(int(k) for k in entry["M_bar"]), "M_bar": entry["M_bar"],
            "draw_generation": entry["draw_generation"]}


def trajectory_test(ctx: Context) -> dict:
    """Re-evaluate every k-th generation's best group(s) (Figure 5)."""
    run = ctx.run
    if run.condition not in ACLONAL:
        return {"applies": False}
    per_type = int(ctx.post["trajectory_sequences_per_type"])
    if not ctx.is_done("trajectory"):
        began = time.perf_counter()
        every = int(ctx.post["trajectory_every"])
        picked = sel.trajectory_generations(len(run.best_groups), every)
        kinds = [("best_M", run.best_groups, "best_M_bar", "best_L_bar")]
        if run.best_L_groups is not None:
            kinds.append(("best_L", run.best_L_groups, "best_L_group_M_bar",
                          "best_L_group_L_bar"))
        stacked = np.concatenate([groups[picked] for _, groups, _, _ in kinds])
        distinct, inverse = sel.unique_groups(stacked)
        if per_type > 0:
            sequences = sel.postevaluation_sequences(per_type)
            ctx.log(f"trajectory: {len(stacked)} best groups of {len(picked)} generations, "
                    f"{len(distinct)} distinct, {3 * len(sequences)} trials each")
            scores = ctx.evaluate("trajectory", distinct, HeldOutEvaluator(ctx.cfg, sequences))
        rows = []
        for k, (kind, _, m_col, l_col) in enumerate(kinds):
            for j, g in enumerate(picked):
                evo = run.generation_rows[int(g)]
                u = inverse[k * len(picked) + j]
                post = ([float(scores.M_bar[u]), float(scores.L_bar[u])] if per_type > 0
                        else ["", ""])
                rows.append([int(g), kind, float(evo[m_col]), float(evo[l_col]), *post])
        write_atomic(ctx.out / "trajectory.csv", csv_bytes(
            ("generation", "kind", "evo_M_bar", "evo_L_bar", "M_bar", "L_bar"), rows))
        ctx.record("trajectory", ["trajectory.csv"], time.perf_counter() - began,
                   distinct=int(len(distinct)), reevaluated=per_type > 0)
    return {"applies": True, "reevaluated": bool(ctx.state["trajectory"]["reevaluated"])}


# --- one run ----------------------------------------------------------------------------------


def _stderr(message: str) -> None:
    print(message, file=sys.stderr, flush=True)


def postevaluate_run(run_dir: str | Path, overlays: Iterable[str | Path] = (), *,
                     progress: bool = False, log: Log | None = None) -> dict:
    """Run (or reuse) every post-evaluation test of a finished run; return its summary."""
    run_dir = Path(run_dir)
    cfg = postevaluation_config(run_dir, overlays)
    run = RunInputs.read(run_dir, cfg)
    out = run_dir / FOLDER
    name = f"{run.condition} seed {run.seed}"
    say = log or (lambda message: None)
    lock = RunFolder(out).lock()
    try:
        state: dict = {}
        if (out / STATE).exists():
            try:
                state = json.loads((out / STATE).read_text(encoding="utf-8"))
            except ValueError:
                state = {}
        if (out / CONFIG).exists():
            try:
                old = load_config(out / CONFIG)
                changes = changed_values(old, cfg)
            except ConfigError:
                changes = ["(the recorded config cannot be read)"]
            if changes:
                say(f"{name}: config changed since the last post-evaluation "
                    f"({'; '.join(changes[:4])}{' ...' if len(changes) > 4 else ''}); "
                    "tests that depend on it are redone")
        write_atomic(out / CONFIG, cfg.dump_yaml().encode("utf-8"))
        ctx = Context(run, out, state, lambda m: say(f"{name}: {m}"), progress)
        per_type = int(cfg["postevaluation"]["sequences_per_type"])
        ctx.sequences = sel.postevaluation_sequences(per_type)
        ctx.evaluator = HeldOutEvaluator(cfg, ctx.sequences)
        reused = [s for s in STAGE_KEYS if ctx.is_done(s)]
        if reused:
            say(f"{name}: reusing {', '.join(reused)}")
        best = best_groups_test(ctx)
        plastic = homogeneous_test(ctx, best)
        replacement = replacement_test(ctx, best, plastic)
        scalability = scalability_test(ctx, best, plastic)
        trajectory = trajectory_test(ctx)
        summary = {
            "condition": run.condition, "seed": run.seed, "generations": run.generations,
            "robots": run.robots,
            "sequences": {"ABA": ctx.sequences.count("ABA"), "BAB": ctx.sequences.count("BAB")},
            "trials_per_group": len(ctx.sequences) * len(ctx.sequences[0]),
            "stream": "postevaluation", "common_random_numbers": True,
            "best_group": {k: v for k, v in best.items()
                           if k not in ("genotypes", "groups", "all_M_bar")},
            "most_plastic": {**plastic, "rule": cfg["postevaluation"]["most_plastic_rule"]},
            "replacement": replacement, "scalability": scalability, "trajectory": trajectory,
            "seconds": {s: state[s]["seconds"] for s in STAGE_KEYS if s in state},
            "keys": {s: ctx.key(s) for s in STAGE_KEYS},
        }
        write_atomic(out / SUMMARY, json_bytes(summary))
        return summary
    finally:
        lock.close()


def read_summary(run_dir: str | Path) -> dict | None:
    """Return a run's post-evaluation summary, or None when there is none."""
    path = Path(run_dir) / FOLDER / SUMMARY
    if not path.exists():
        return None
    return json.loads(path.read_text(encoding="utf-8"))


# --- a study ----------------------------------------------------------------------------------


def study_run_folders(study_dir: Path) -> list[tuple[str, int, Path]]:
    """Return (condition, seed, folder) of every run of the study in study.yaml order."""
    from taskalloc_ros.evolution.study import STUDY_CONFIG, study_runs

    try:
        cfg = load_config(study_dir / STUDY_CONFIG)
    except ConfigError as error:
        raise PostevaluationError(f"{study_dir}: cannot read its study config: {error}") from None
    return [(r.condition, r.seed, r.folder) for r in study_runs(cfg, study_dir)]


def _pool_job(folder: str, overlays: list[str]) -> dict:
    return postevaluate_run(folder, overlays, progress=False, log=_stderr)


def postevaluate_study(study_dir: str | Path, overlays: Iterable[str | Path] = (), *,
                       workers: int | None = None, progress: bool = False,
                       log: Log | None = None) -> list[tuple]:
    """Post-evaluate every finished run of a study.

    Return (condition, seed, folder, summary or None, error or None) per run, study order.
    """
    import os
    from concurrent.futures import FIRST_COMPLETED, wait

    from taskalloc_ros.evolution.study import worker_pool

    study_dir = Path(study_dir).resolve()
    say = log or _stderr
    overlays = [str(Path(o).resolve()) for o in overlays]
    runs = study_run_folders(study_dir)
    outcomes: dict[Path, tuple] = {}
    todo = []
    for condition, seed, folder in runs:
        if not (folder / SUMMARY).exists():
            outcomes[folder] = (condition, seed, folder, None, "not finished")
        else:
            todo.append((condition, seed, folder))
    workers = max(1, min(workers or (os.cpu_count() or 1), len(todo) or 1))
    bar = None
    if progress:
        from tqdm import tqdm

        bar = tqdm(total=len(todo), desc="post-evaluation", unit="run", file=sys.stderr,
                   dynamic_ncols=True)

    def done(condition, seed, folder, summary, error):
        outcomes[folder] = (condition, seed, folder, summary, error)
        if error:
            say(f"{condition} seed {seed}: post-evaluation failed: {error}")
        else:
            b = summary["best_group"]
            say(f"{condition} seed {seed}: best group M_bar {b['M_bar']:.3f} "
                f"({100 * b['M_bar'] / 7:.1f} % of 7), most plastic robot "
                f"{summary['most_plastic']['robot']} (clonal M_bar "
                f"{summary['most_plastic']['homogeneous_M_bar']:.3f})")
        if bar is not None:
            bar.update(1)

    try:
        if workers == 1:
            for condition, seed, folder in todo:
                try:
                    summary = postevaluate_run(folder, overlays, progress=progress, log=say)
                    done(condition, seed, folder, summary, None)
                except (RunError, ConfigError, OSError, ValueError) as error:
                    done(condition, seed, folder, None, str(error))
        else:
            with worker_pool(workers) as pool:
                futures = {pool.submit(_pool_job, str(folder), overlays): (condition, seed, folder)
                           for condition, seed, folder in todo}
                pending = set(futures)
                while pending:
                    finished, pending = wait(pending, return_when=FIRST_COMPLETED)
                    for future in finished:
                        condition, seed, folder = futures[future]
                        try:
                            done(condition, seed, folder, future.result(), None)
                        except Exception as error:  # noqa: BLE001 - one run must not stop the rest
                            done(condition, seed, folder, None, f"{type(error).__name__}: {error}")
    finally:
        if bar is not None:
            bar.close()
    return [outcomes[folder] for _, _, folder in runs]
