"""Shipped groups: evolved groups kept in the repository (examples/groups/) with their provenance.

Each shipped group is two files side by side:

    <name>.npy    the group's genotypes, (R, 103)
    <name>.yaml   where it comes from and what it scores:
                    condition, seed, generation, kind (which group of the run), source run
                    config_hash   sha256 of the run's resolved config (`Config.fingerprint()`,
                                  the canonical JSON of every value), as recorded in `config`
                    config        the run's full resolved config (its config.yaml); re-evaluation
                                  overlays it on the current defaults (common random numbers
                                  on), so a changed default cannot change the model, and a key
                                  the current schema lacks is a clear error
                    non_default   the keys of `config` that differ from the defaults at ship
                                  time (for a reader: the model readings the group evolved under)
                    postevaluation  M_bar, L_bar, F_bar on the held-out stream (stream 1, the
                                  run's seed, draw generation 0, 40 ABA + 40 BAB: E = 80)
                    genotype_sha256  of the .npy file

`ship_group` writes them from a run folder; `load_shipped` reads them back and `reevaluate`
scores a shipped group again on the trials its YAML names (test/test_shipped_groups.py checks
every shipped group's stated M_bar and L_bar to 1e-9).
"""

from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import yaml

from taskalloc_ros.core.config import Config, ConfigError, load_config
from taskalloc_ros.evolution.run import (CONFIG, SUMMARY, RunError, flat_items, npy_bytes,
                                         write_atomic)
from taskalloc_ros.postevaluation import selection as sel

SEQUENCES_PER_TYPE = 40          # E = 80 held-out t-sequences, as the paper's post-evaluation
KINDS = ("best", "final", "generation")
CONDITION_LABELS = {"clonal": "evo-clonal", "single": "evo-aclonal-single",
                    "multi": "evo-aclonal-multi"}
MODEL_SECTIONS = ("world", "robot", "sensors", "ctrnn", "trial")


class ShipError(RunError):
    """A group cannot be shipped or read back: the message names the file and the reason."""


def shipped_dir() -> Path:
    """Return the repository's examples/groups folder (it may not exist yet)."""
    return Path(__file__).resolve().parents[2] / "examples" / "groups"


def config_hash(cfg: Config) -> str:
    """Return the hex sha256 of a resolved config's fingerprint (canonical JSON of its values)."""
    return hashlib.sha256(cfg.fingerprint().encode("utf-8")).hexdigest()


def values_hash(values: dict) -> str:
    """Return config_hash of a config given as plain nested values (e.g. a YAML's `config`)."""
    text = json.dumps(values, sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


def model_key(cfg: Config) -> str:
    """Return a short hash of the model's sections only (which model scores a group)."""
    model = {s: cfg[s] for s in MODEL_SECTIONS}
    return values_hash(model)[:12]


def non_default(cfg: Config) -> dict:
    """Return {dotted key: value} of every value that differs from the current defaults."""
    defaults = flat_items(load_config().to_dict())
    return {k: v for k, v in sorted(flat_items(cfg.to_dict()).items()) if defaults.get(k) != v}


# --- choosing the group -----------------------------------------------------------------------


@dataclass
class Picked:
    """A group taken from a run: its genotypes and where in the run it was found."""

    group: np.ndarray     # (R, 103)
    kind: str             # best, final, generation (+ "_most_plastic_clones")
    generation: int
    robot: int | None = None       # the cloned agent's index (most plastic), else None
    source_M_bar: float | None = None  # the source group's held-out M_bar (most plastic only)


def _load(path: Path) -> np.ndarray:
    try:
        return np.load(path, allow_pickle=False)
    except (OSError, ValueError) as error:
        raise ShipError(f"{path}: cannot read: {error}") from None


def pick_group(run_dir: Path, kind: str = "best", generation: int | None = None) -> Picked:
    """Return the run's group of that kind.

    best        the post-evaluated best group (`<run>/postevaluation/best_group.npy`, the
                archived group with the highest held-out M_bar; `taskalloc postevaluate` first)
    final       the best group of the run's last generation (evolution's own score)
    generation  the best group of generation `generation`
    """
    if kind not in KINDS:
        raise ShipError(f"kind must be one of {KINDS}, got {kind!r}")
    if not (run_dir / SUMMARY).is_file():
        raise ShipError(f"{run_dir} is not a finished run ({SUMMARY} missing)")
    if kind == "best":
        post = run_dir / "postevaluation"
        summary_path = post / SUMMARY
        if not summary_path.is_file():
            raise ShipError(f"{run_dir}: not post-evaluated ({summary_path} missing); run "
                            f"`taskalloc postevaluate {run_dir}` first, or ship --final / "
                            "--generation N")
        summary = json.loads(summary_path.read_text(encoding="utf-8"))
        return Picked(_load(post / "best_group.npy"), "best",
                      int(summary["best_group"]["generation"]))
    best_groups = _load(run_dir / "best_groups.npy")
    if kind == "final":
        generation = len(best_groups) - 1
    if generation is None or not 0 <= generation < len(best_groups):
        raise ShipError(f"{run_dir}: --generation must be in 0..{len(best_groups) - 1}, got "
                        f"{generation}")
    return Picked(best_groups[generation], kind, int(generation))


def most_plastic_clones(picked: Picked, evaluator) -> Picked:
    """Return the picked group's most plastic agent cloned into a homogeneous group.

    The most plastic agent is the one whose clonal group scores the highest held-out M_bar
    (postevaluation.most_plastic_rule; ties: the lowest index).
    """
    robots = picked.group.shape[0]
    clones = np.array([sel.clone_group(agent, robots) for agent in picked.group])
    scores = evaluator(clones)
    robot = sel.most_plastic(scores.M_bar)
    return Picked(clones[robot], f"{picked.kind}_most_plastic_clones", picked.generation,
                  robot=int(robot))


# --- writing ----------------------------------------------------------------------------------


def default_name(condition: str, seed: int, picked: Picked, provisional: bool) -> str:
    label = CONDITION_LABELS.get(condition, condition)
    plastic = f"_plastic{picked.robot}_clones" if picked.robot is not None else ""
    base = f"{label}_seed{seed}_gen{picked.generation}{plastic}"
    return f"PROVISIONAL_{base}" if provisional else base


def ship_group(run_dir: str | Path, *, kind: str = "best", generation: int | None = None,
               plastic: bool = False, out_dir: str | Path | None = None,
               name: str | None = None, provisional: bool = False, note: str = "",
               force: bool = False, log=None) -> Path:
    """Write a run's group and its provenance into out_dir (default examples/groups/).

    Evaluates it on the held-out stream (E = 80) for the stated M_bar and L_bar. Returns the
    YAML's path. Refuses to overwrite an existing group of that name unless force.
    """
    from taskalloc_ros.postevaluation.pipeline import HeldOutEvaluator

    say = log or (lambda message: None)
    run_dir = Path(run_dir)
    if not (run_dir / CONFIG).is_file():
        raise ShipError(f"{run_dir} is not a run folder ({CONFIG} missing)")
    try:
        run_cfg = load_config(run_dir / CONFIG)
    except ConfigError as error:
        raise ShipError(str(error)) from None
    condition, seed = run_cfg["evolution"]["condition"], int(run_cfg["evolution"]["seed"])
    picked = pick_group(run_dir, kind, generation)
    if plastic:
        say(f"finding the most plastic agent of {condition} seed {seed}'s {kind} group "
            f"(generation {picked.generation}): each agent cloned, E = {2 * SEQUENCES_PER_TYPE}")
        evaluator = HeldOutEvaluator(sel.held_out_config(run_cfg),
                                     sel.postevaluation_sequences(SEQUENCES_PER_TYPE))
        picked = most_plastic_clones(picked, evaluator)
    provenance = {"condition": condition,
                  "condition_label": CONDITION_LABELS.get(condition, condition),
                  "seed": seed, "generation": picked.generation, "kind": picked.kind,
                  "cloned_robot": picked.robot, "source_run": run_label(run_dir)}
    return _write_shipped(picked.group, run_cfg, provenance,
                          name or default_name(condition, seed, picked, provisional),
                          out_dir=out_dir, provisional=provisional, note=note, force=force,
                          say=say)


def run_label(run_dir: Path) -> str:
    """Return where a run folder is, relative to the working directory when it lies inside it
    (`runs/evo/...`, which travels with the repository), else its absolute path."""
    path = Path(run_dir).resolve()
    try:
        return path.relative_to(Path.cwd().resolve()).as_posix()
    except ValueError:
        return str(path)


def ship_genotypes(group_file: str | Path, run_cfg: Config, *, name: str, label: str,
                   source: str, out_dir: str | Path | None = None, note: str = "",
                   force: bool = False, log=None) -> Path:
    """Write a group that no single run produced (a .npy of genotypes, e.g. a team built and
    climbed by hand) with the model config it is evaluated under, as `ship_group` does.

    Its condition is "file" and its generation null; `label` says what it is (the report
    and the main job print it), `source` where it comes from. The held-out trials are those
    of run seed `run_cfg`'s evolution.seed.
    """
    group = _load(Path(group_file))
    if group.ndim != 2 or group.shape[1] != 103:
        raise ShipError(f"{group_file}: expected genotypes of shape (R, 103), got {group.shape}")
    provenance = {"condition": "file", "condition_label": label,
                  "seed": int(run_cfg["evolution"]["seed"]), "generation": None,
                  "kind": "file", "cloned_robot": None, "source_run": source}
    return _write_shipped(group, run_cfg, provenance, name, out_dir=out_dir, provisional=False,
                          note=note, force=force, say=log or (lambda message: None))


def _write_shipped(group: np.ndarray, run_cfg: Config, provenance: dict, name: str, *,
                   out_dir, provisional: bool, note: str, force: bool, say) -> Path:
    """Evaluate a group on the held-out stream and write its .npy and provenance YAML."""
    from taskalloc_ros.core.randomness import STREAM_POSTEVALUATION
    from taskalloc_ros.postevaluation.pipeline import HeldOutEvaluator

    out_dir = Path(out_dir) if out_dir is not None else shipped_dir()
    if not name or "/" in name or name.startswith("."):
        raise ShipError(f"--name {name!r}: a plain file name is needed")
    npy_path, yaml_path = out_dir / f"{name}.npy", out_dir / f"{name}.yaml"
    if not force and (npy_path.exists() or yaml_path.exists()):
        raise ShipError(f"{yaml_path} already exists (use --force to replace it)")
    sequences = sel.postevaluation_sequences(SEQUENCES_PER_TYPE)
    group = np.ascontiguousarray(group, dtype=np.float64)
    say(f"evaluating {name} on the held-out stream: {len(sequences)} t-sequences, "
        f"{3 * len(sequences)} trials")
    scores = HeldOutEvaluator(sel.held_out_config(run_cfg), sequences)(group[None])
    data = npy_bytes(group)
    info = {
        "name": name,
        "provisional": bool(provisional),
        "note": note,
        **{k: provenance[k] for k in ("condition", "condition_label", "seed", "generation",
                                      "kind", "cloned_robot")},
        "robots": int(group.shape[0]),
        "source_run": provenance["source_run"],
        "genotype_file": npy_path.name,
        "genotype_sha256": hashlib.sha256(data).hexdigest(),
        "config_hash": config_hash(run_cfg),
        "postevaluation": {
            "stream": int(STREAM_POSTEVALUATION), "run_seed": int(provenance["seed"]),
            "draw_generation": int(scores.draw_generation),
            "sequences_per_type": SEQUENCES_PER_TYPE, "trials": 3 * len(sequences),
            "engine": "batch", "common_random_numbers": True,
            "M_bar": float(scores.M_bar[0]), "L_bar": float(scores.L_bar[0]),
            "F_bar": float(scores.M_bar[0] + scores.L_bar[0]),
        },
        "non_default": non_default(run_cfg),
        "config": run_cfg.to_dict(),
    }
    out_dir.mkdir(parents=True, exist_ok=True)
    config = {"config": info.pop("config")}
    text = ("# A shipped group: written by `taskalloc ship`; see "
            "taskalloc_ros/postevaluation/shipped.py\n"
            + yaml.safe_dump(info, sort_keys=False, default_flow_style=False, width=100)
            + "# the run's resolved config: re-evaluation overlays it on config/default.yaml\n"
            + yaml.safe_dump(config, sort_keys=False, default_flow_style=None, width=100))
    write_atomic(npy_path, data)
    write_atomic(yaml_path, text.encode("utf-8"))
    say(f"{name}: M_bar {info['postevaluation']['M_bar']:.4f}, L_bar "
        f"{info['postevaluation']['L_bar']:.4f} -> {yaml_path}")
    return yaml_path


# --- reading ----------------------------------------------------------------------------------


@dataclass
class ShippedGroup:
    """A shipped group read back: genotypes, provenance and the config it is evaluated with."""

    name: str
    path: Path            # the YAML
    group: np.ndarray     # (R, 103)
    info: dict
    cfg: Config

    @property
    def condition(self) -> str:
        return self.info["condition"]

    @property
    def seed(self) -> int:
        return int(self.info["seed"])

    @property
    def M_bar(self) -> float:
        return float(self.info["postevaluation"]["M_bar"])

    @property
    def L_bar(self) -> float:
        return float(self.info["postevaluation"]["L_bar"])

    @property
    def provisional(self) -> bool:
        return bool(self.info.get("provisional"))

    @property
    def label(self) -> str:
        text = f"{self.name}"
        return f"{text} (provisional)" if self.provisional and "PROVISIONAL" not in text else text


REQUIRED = ("condition", "seed", "generation", "config_hash", "config", "postevaluation",
            "genotype_file")


def read_shipped(yaml_path: str | Path) -> ShippedGroup:
    """Read one shipped group (its YAML and the .npy it names); errors name the file."""
    yaml_path = Path(yaml_path)
    try:
        info = yaml.safe_load(yaml_path.read_text(encoding="utf-8"))
    except (OSError, yaml.YAMLError) as error:
        raise ShipError(f"{yaml_path}: cannot read: {error}") from None
    if not isinstance(info, dict):
        raise ShipError(f"{yaml_path}: expected a mapping")
    missing = [k for k in REQUIRED if k not in info]
    if missing:
        raise ShipError(f"{yaml_path}: missing {', '.join(missing)}")
    for key in ("M_bar", "L_bar", "run_seed", "stream", "sequences_per_type"):
        if key not in info["postevaluation"]:
            raise ShipError(f"{yaml_path}: missing postevaluation.{key}")
    npy_path = yaml_path.with_name(str(info["genotype_file"]))
    group = _load(npy_path)
    if group.ndim != 2 or group.shape[1] != 103:
        raise ShipError(f"{npy_path}: expected genotypes of shape (R, 103), got {group.shape}")
    try:
        cfg = load_config().with_overrides(info["config"], source=str(yaml_path))
    except ConfigError as error:
        raise ShipError(f"{yaml_path}: its config does not load with this version's "
                        f"config/default.yaml: {error}") from None
    return ShippedGroup(yaml_path.stem, yaml_path, group, info, cfg)


def load_shipped(folder: str | Path | None = None) -> list[ShippedGroup]:
    """Return every shipped group of a folder (default examples/groups/), sorted by name."""
    folder = Path(folder) if folder is not None else shipped_dir()
    if not folder.is_dir():
        return []
    return [read_shipped(p) for p in sorted(folder.glob("*.yaml"))]


def find_shipped(which: str, folder: str | Path | None = None) -> ShippedGroup:
    """Return the shipped group named `which` (a name in the folder or a path to its YAML)."""
    path = Path(which)
    if path.suffix in (".yaml", ".npy") and path.exists():
        return read_shipped(path.with_suffix(".yaml"))
    groups = load_shipped(folder)
    for g in groups:
        if g.name == which:
            return g
    known = ", ".join(g.name for g in groups) or "none"
    raise ShipError(f"no shipped group {which!r} in {folder or shipped_dir()} (there: {known})")


def best_shipped(groups: list[ShippedGroup]) -> ShippedGroup | None:
    """Return the shipped group with the highest stated M_bar (real ones before provisional
    ones), of any condition, a group shipped from a file included; None when none is."""
    if not groups:
        return None
    return max(groups, key=lambda g: (not g.provisional, g.M_bar, g.name))


def default_replay_group(groups: list[ShippedGroup]) -> ShippedGroup | None:
    """Return the best evo-aclonal-single group (highest stated M_bar; real ones before
    provisional ones), else the best group of any condition, else None."""
    if not groups:
        return None
    single = [g for g in groups if g.condition == "single"] or groups
    return max(single, key=lambda g: (not g.provisional, g.M_bar, g.name))


def reevaluate(shipped: ShippedGroup):
    """Evaluate a shipped group again on the held-out trials its YAML names; return the
    GroupEvaluation (one group)."""
    from taskalloc_ros.core.evaluate import evaluate_groups

    post = shipped.info["postevaluation"]
    sequences = sel.postevaluation_sequences(int(post["sequences_per_type"]))
    cfg = sel.held_out_config(shipped.cfg)
    return evaluate_groups(shipped.group[None], cfg, run_seed=int(post["run_seed"]),
                           generation=int(post.get("draw_generation", 0)),
                           stream=int(post["stream"]), sequences=sequences, engine="batch")
