"""Look inside a group: what each robot's network reads, how it answers each input, and what it
does in each environment (`taskalloc probe`).

Three views of every robot of a group:

1. Floor reading: its decoded sensor gain g and beta_I, and the floor neuron's firing rate
   sigma(g I + beta_I) off the nest, on Env B's and on Env A's nest floor (the config's
   world.floor_outside_nest, nest_floor_env_b, nest_floor_env_a: 0, 0.5, 1.0 by default).
2. Input response: the robot's CTRNN alone (one lane), from reset, run PROBE_STEPS steps with
   one constant raw sensor vector (18 channels, core.params.RAW_CHANNELS, mapped to the 11
   sensor neurons by the config's sensors.sensor_neurons), for every combination of
   floor {off nest, B nest, A nest} x camera {nothing, red left / centre / right, green centre}
   x IR {none, a robot close ahead}; the final wheel commands (left, right) in [-1, 1].
   Its floor sensitivity is the largest change of either wheel between Env B's and Env A's
   nest floor over all camera x IR conditions, its red sensitivity the largest change between
   a red light in any sector and nothing over all floor x IR conditions.
3. Behaviour: the group evaluated on the held-out stream (stream 1, the config's evolution.seed,
   N ABA + N BAB t-sequences): M_bar, L_bar, correctly allocated trials per environment, and
   each robot's share of trials as forager and as patroller in A and in B.

Pure: no rclpy; the files are written atomically, all three after everything is computed.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from taskalloc_ros.core.config import Config, ConfigError, load_config
from taskalloc_ros.core.ctrnn import N_GENES, W_SENSOR, CTRNNController, check_genotype, decode_genotype
from taskalloc_ros.core.params import FLOOR, N_RAW, RAW_CHANNELS
from taskalloc_ros.evolution.run import CONFIG, RunError, load_results
from taskalloc_ros.postevaluation.evolvability import behaviour, floor_reading
from taskalloc_ros.postevaluation.selection import held_out_config, postevaluation_sequences
from taskalloc_ros.storage import csv_bytes, json_bytes, write_atomic

PROBE_STEPS = 50            # 5 s of the 0.1 s control cycle: long enough for tau up to ~20 steps
IR_CLOSE = 0.6              # both front IR sensors' reading for "a robot close ahead"
PER_TYPE = 20               # held-out t-sequences of each type (ABA, BAB) for the behaviour view
# (name, the camera bits set to 1): sector 1 is the leftmost, 3 the rightmost (core.sensors)
CAMERA_CONDITIONS = (
    ("nothing", ()),
    ("red left", ("cam1_red",)),
    ("red centre", ("cam2_red",)),
    ("red right", ("cam3_red",)),
    ("green centre", ("cam2_green",)),
)
IR_CONDITIONS = ("none", "robot ahead")
FLOOR_KEYS = (("off nest", "floor_outside_nest"), ("B nest", "nest_floor_env_b"),
              ("A nest", "nest_floor_env_a"))
FLOOR_NEURON = 4            # the row of sensor neuron 4 in the sensor weights (the floor, default)
CSV_COLUMNS = ("robot", "floor", "floor_value", "camera", "ir", "left", "right")
FILES = ("probe.md", "probe.csv", "probe.json")


class ProbeError(RunError):
    """A group cannot be probed: the message names the file and the reason."""


@dataclass
class Subject:
    """The group to probe, the config it is evaluated with, and where it comes from."""

    name: str
    group: np.ndarray     # (R, 103)
    cfg: Config
    source: str           # shipped group, genotypes + config, run folder
    path: str


# --- what GROUP names ----------------------------------------------------------------------------


def _check_group(group, cfg: Config, path: Path) -> np.ndarray:
    group = np.asarray(group)
    robots = int(cfg["trial"]["robots"])
    if group.ndim != 2 or group.shape != (robots, N_GENES):
        raise ProbeError(f"{path}: expected genotypes of shape ({robots}, {N_GENES}) "
                         f"(trial.robots x genes), got {group.shape}")
    for r, genes in enumerate(group):
        try:
            check_genotype(genes, name=f"robot {r}")
        except ValueError as error:
            raise ProbeError(f"{path}: {error}") from None
    return np.ascontiguousarray(group, dtype=np.float64)


def _load_npy(path: Path) -> np.ndarray:
    try:
        return np.load(path, allow_pickle=False)
    except (OSError, ValueError) as error:
        raise ProbeError(f"{path}: not a .npy array ({error})") from None


def load_subject(group: str | Path, config: str | Path | None = None) -> Subject:
    """Return the group GROUP names: a shipped group's .yaml (or its name in examples/groups/),
    a .npy of genotypes with `config`, or a run folder (its final best group and config.yaml)."""
    from taskalloc_ros.postevaluation.shipped import ShipError, find_shipped, read_shipped

    path = Path(group)
    if path.is_dir():
        if config is not None:
            raise ProbeError(f"{path}: a run folder carries its own config ({CONFIG}); "
                             "--config is only for a .npy")
        if not (path / CONFIG).is_file():
            raise ProbeError(f"{path}: not a run folder ({CONFIG} missing)")
        try:
            cfg = load_config(path / CONFIG)
            best = load_results(path).get("best_groups")
        except (ConfigError, RunError, OSError, ValueError) as error:
            raise ProbeError(f"{path}: {error}") from None
        if best is None or len(best) == 0:
            raise ProbeError(f"{path}: no best groups recorded yet (best_groups missing)")
        return Subject(f"{path.name} (generation {len(best) - 1})",
                       _check_group(best[-1], cfg, path), cfg, "run folder", str(path))
    if path.suffix == ".npy":
        if not path.is_file():
            raise ProbeError(f"{path}: no such file")
        if config is None:
            raise ProbeError(f"{path}: a .npy of genotypes needs --config FILE (the config it "
                             "was evolved under); a shipped group is named by its .yaml")
        try:
            cfg = load_config(config)
        except ConfigError as error:
            raise ProbeError(f"--config {config}: {error}") from None
        return Subject(path.stem, _check_group(_load_npy(path), cfg, path), cfg,
                       "genotypes + config", str(path))
    if config is not None:
        raise ProbeError(f"{path}: a shipped group carries its own config; --config is only "
                         "for a .npy")
    try:
        if path.suffix == ".yaml":
            if not path.is_file():
                raise ProbeError(f"{path}: no such file")
            shipped = read_shipped(path)
        elif path.name == str(group) and "/" not in str(group) and path.suffix == "":
            shipped = find_shipped(str(group))
        else:
            what = "not a group" if path.exists() else "no such file or folder"
            raise ProbeError(f"{path}: {what} (GROUP is a shipped group's .yaml or name, a .npy "
                             "with --config, or a run folder)")
    except ShipError as error:
        raise ProbeError(str(error)) from None
    return Subject(shipped.name, _check_group(shipped.group, shipped.cfg, shipped.path),
                   shipped.cfg, "shipped group", str(shipped.path))


# --- 2. input response -------------------------------------------------------------------------


def floor_levels(cfg: Config) -> list[tuple[str, float]]:
    """Return (name, floor reading) off the nest, on Env B's and on Env A's nest floor."""
    return [(name, float(cfg["world"][key])) for name, key in FLOOR_KEYS]


def front_ir_channels(cfg: Config) -> tuple[int, int]:
    """Return the raw channels of the two IR sensors whose axes lie closest to straight ahead."""
    angles = np.asarray(cfg["sensors"]["ir_angles_deg"], dtype=np.float64)
    off_axis = np.abs((angles + 180.0) % 360.0 - 180.0)
    first, second = np.argsort(off_axis, kind="stable")[:2]
    return RAW_CHANNELS.index(f"ir{first}"), RAW_CHANNELS.index(f"ir{second}")


def probe_conditions(cfg: Config) -> list[dict]:
    """Return every probed condition: its floor, camera and IR names and its raw vector (18,)."""
    front = front_ir_channels(cfg)
    out = []
    for floor_name, floor_value in floor_levels(cfg):
        for camera, bits in CAMERA_CONDITIONS:
            for ir in IR_CONDITIONS:
                raw = np.zeros(N_RAW)
                raw[FLOOR] = floor_value
                for bit in bits:
                    raw[RAW_CHANNELS.index(bit)] = 1.0
                if ir == "robot ahead":
                    raw[list(front)] = IR_CLOSE
                out.append({"floor": floor_name, "floor_value": floor_value, "camera": camera,
                            "ir": ir, "raw": raw})
    return out


def constant_input_wheels(genes, cfg: Config, raw, steps: int = PROBE_STEPS) -> tuple[float, float]:
    """Return the wheel commands of a robot's network after `steps` steps of one raw input,
    from reset (cell potentials 0)."""
    controller = CTRNNController(genes, cfg)
    controller.reset()
    wheels = (0.0, 0.0)
    for _ in range(steps):
        wheels = controller.act(raw)
    return wheels


def input_response(genes, cfg: Config, steps: int = PROBE_STEPS) -> list[dict]:
    """Return one row per probed condition: floor, camera, ir and the final (left, right)."""
    rows = []
    for condition in probe_conditions(cfg):
        left, right = constant_input_wheels(genes, cfg, condition["raw"], steps)
        rows.append({k: condition[k] for k in ("floor", "floor_value", "camera", "ir")}
                    | {"left": left, "right": right})
    return rows


def _largest_change(rows: list[dict], axis: str, base: str, others: tuple[str, ...]) -> dict:
    """Return the largest |change of either wheel| when `axis` goes from `base` to one of
    `others`, the rest of the condition held, and where it happens."""
    fixed = [k for k in ("floor", "camera", "ir") if k != axis]
    table = {tuple(r[k] for k in fixed) + (r[axis],): r for r in rows}
    best = {"value": 0.0, "at": None}
    for key, row in table.items():
        if row[axis] != base:
            continue
        for other in others:
            twin = table.get(key[:-1] + (other,))
            if twin is None:
                continue
            change = max(abs(twin["left"] - row["left"]), abs(twin["right"] - row["right"]))
            if change > best["value"]:
                best = {"value": change,
                        "at": dict(zip(fixed, key[:-1])) | {axis: f"{base} -> {other}"}}
    return best


def sensitivities(rows: list[dict]) -> dict:
    """Return a robot's floor sensitivity (B nest vs A nest) and red sensitivity (red vs none)."""
    reds = tuple(name for name, _ in CAMERA_CONDITIONS if name.startswith("red"))
    return {"floor": _largest_change(rows, "floor", "B nest", ("A nest",)),
            "red": _largest_change(rows, "camera", "nothing", reds)}


def floor_weights(genes, cfg: Config) -> list[float]:
    """Return the weights from the floor's sensor neuron to the 5 inter-neurons."""
    rows = cfg["sensors"]["sensor_neurons"]
    neuron = next((j for j, row in enumerate(rows) if list(row) == ["floor"]), FLOOR_NEURON)
    w = decode_genotype(genes, cfg)[W_SENSOR].reshape(len(rows), -1)
    return [float(v) for v in w[neuron]]


# --- 3. behaviour --------------------------------------------------------------------------------


def environment_behaviour(group: np.ndarray, cfg: Config, per_type: int = PER_TYPE) -> dict:
    """Return the group's held-out M_bar, L_bar and what it (and each robot) does in A and B."""
    from taskalloc_ros.core.evaluate import evaluate_groups
    from taskalloc_ros.core.randomness import STREAM_POSTEVALUATION

    sequences = postevaluation_sequences(per_type)
    cfg = held_out_config(cfg)
    evaluation = evaluate_groups(group[None], cfg, run_seed=int(cfg["evolution"]["seed"]),
                                 generation=0, stream=STREAM_POSTEVALUATION,
                                 sequences=sequences, engine="batch")
    environments = evaluation.environments
    return {"sequences_per_type": per_type, "trials": int(environments.size),
            "stream": int(STREAM_POSTEVALUATION), "run_seed": int(cfg["evolution"]["seed"]),
            "M_bar": float(evaluation.M_bar[0]), "L_bar": float(evaluation.L_bar[0]),
            **behaviour(evaluation)}


# --- the whole probe -----------------------------------------------------------------------------


def probe_group(subject: Subject, *, per_type: int = PER_TYPE, steps: int = PROBE_STEPS) -> dict:
    """Return the probe report of a group (JSON-ready)."""
    if steps < 1:
        raise ProbeError(f"steps must be at least 1, got {steps}")
    if per_type < 1:
        raise ProbeError(f"per-type must be at least 1, got {per_type}")
    cfg = subject.cfg
    readings = floor_reading(subject.group, cfg)
    env = environment_behaviour(subject.group, cfg, per_type)
    robots = []
    for r, genes in enumerate(subject.group):
        rows = input_response(genes, cfg, steps)
        robots.append({
            "robot": r, **readings[r], "floor_weights": floor_weights(genes, cfg),
            "response": rows, "sensitivity": sensitivities(rows),
            **{f"{kind}_{letter}": env[f"robot_{kind}_{letter}"][r]
               for kind in ("forages", "patrols") for letter in "AB"}})
    group_keys = ("M_bar", "L_bar", "correct_A", "correct_B", "foragers_A", "foragers_B",
                  "patrollers_A", "patrollers_B", "frozen_per_trial", "collisions_per_trial")
    return {
        "name": subject.name, "source": subject.source, "path": subject.path,
        "condition": cfg["evolution"]["condition"],
        "floor_levels": dict(floor_levels(cfg)), "steps": steps,
        "seconds": steps * float(cfg["ctrnn"]["dt"]), "ir_close": IR_CLOSE,
        "front_ir": [RAW_CHANNELS[c] for c in front_ir_channels(cfg)],
        "evaluation": {k: env[k] for k in ("sequences_per_type", "trials", "stream", "run_seed")},
        "group": {k: env[k] for k in group_keys},
        "robots": robots,
    }


# --- text and files --------------------------------------------------------------------------------


def _pct(x: float) -> str:
    return f"{100.0 * x:.0f} %"


def summary_lines(report: dict) -> list[str]:
    """Return the report's summary: the group's scores, then one line per robot."""
    g, ev = report["group"], report["evaluation"]
    lines = [f"- group: M_bar {g['M_bar']:.3f} of 7, L_bar {g['L_bar']:.3f}; correctly allocated "
             f"A {_pct(g['correct_A'])}, B {_pct(g['correct_B'])}; foragers per trial "
             f"A {g['foragers_A']:.2f}, B {g['foragers_B']:.2f} ({ev['trials']} held-out trials)"]
    for robot in report["robots"]:
        s = robot["sensitivity"]
        lines.append(
            f"- robot {robot['robot']}: floor sensitivity {s['floor']['value']:.3f}, red "
            f"sensitivity {s['red']['value']:.3f}; floor neuron {robot['floor_rate_B']:.3f} (B) vs "
            f"{robot['floor_rate_A']:.3f} (A); forages A {_pct(robot['forages_A'])}, "
            f"B {_pct(robot['forages_B'])}")
    return lines


def _where(at: dict | None) -> str:
    if at is None:
        return "nowhere"
    return ", ".join(f"{k} {v}" for k, v in at.items())


def markdown(report: dict) -> str:
    """Return the report as Markdown tables."""
    floors = report["floor_levels"]
    names = list(floors)
    ev = report["evaluation"]
    out = [f"# Probe: {report['name']}", "",
           f"{report['source']} `{report['path']}`, condition {report['condition']}.", "",
           "## Summary", "", *summary_lines(report), "",
           "Floor sensitivity: the largest change of either wheel command between Env B's and "
           "Env A's nest floor, over every camera x IR input; red sensitivity: the same between "
           "a red light (any sector) and nothing, over every floor x IR input. Wheel commands "
           "lie in [-1, 1].", "",
           "## 1. Floor reading", "",
           "| robot | gain g | beta_I | " + " | ".join(
               f"floor rate {n} ({floors[n]:g})" for n in names)
           + " | w(floor -> inter 0..4) |",
           "| --- | --- | --- | --- | --- | --- | --- |"]
    for robot in report["robots"]:
        weights = " ".join(f"{w:+.2f}" for w in robot["floor_weights"])
        out.append(f"| {robot['robot']} | {robot['gain']:.3f} | {robot['beta_I']:.3f} | "
                   f"{robot['floor_rate_outside']:.4f} | {robot['floor_rate_B']:.4f} | "
                   f"{robot['floor_rate_A']:.4f} | {weights} |")
    out += ["", "## 2. Input response", "",
            f"Each robot's network alone, from reset, {report['steps']} steps "
            f"({report['seconds']:g} s) of one constant input; wheel commands (left, right) at "
            f"the end. IR \"robot ahead\": {' and '.join(report['front_ir'])} at "
            f"{report['ir_close']:g}, the other IR channels 0.", "",
            "| robot | floor sensitivity | where | red sensitivity | where |",
            "| --- | --- | --- | --- | --- |"]
    for robot in report["robots"]:
        s = robot["sensitivity"]
        out.append(f"| {robot['robot']} | {s['floor']['value']:.3f} | {_where(s['floor']['at'])} | "
                   f"{s['red']['value']:.3f} | {_where(s['red']['at'])} |")
    for robot in report["robots"]:
        out += ["", f"### Robot {robot['robot']}", "",
                "| camera | IR | " + " | ".join(f"{n} ({floors[n]:g})" for n in names) + " |",
                "| --- | --- | " + " | ".join("---" for _ in names) + " |"]
        cells = {(r["camera"], r["ir"], r["floor"]): r for r in robot["response"]}
        for camera, _ in CAMERA_CONDITIONS:
            for ir in IR_CONDITIONS:
                pairs = [cells[(camera, ir, n)] for n in names]
                out.append(f"| {camera} | {ir} | " + " | ".join(
                    f"{p['left']:+.3f}, {p['right']:+.3f}" for p in pairs) + " |")
    g = report["group"]
    out += ["", "## 3. In each environment", "",
            f"The group on the held-out stream (stream {ev['stream']}, run seed {ev['run_seed']}, "
            f"{ev['sequences_per_type']} ABA + {ev['sequences_per_type']} BAB t-sequences, "
            f"{ev['trials']} trials): M_bar {g['M_bar']:.3f} of 7, L_bar {g['L_bar']:.3f}, "
            f"frozen robots per trial {g['frozen_per_trial']:.2f}, collisions per trial "
            f"{g['collisions_per_trial']:.2f}.", "",
            "| | correctly allocated | foragers per trial | patrollers per trial |",
            "| --- | --- | --- | --- |",
            f"| Env A | {_pct(g['correct_A'])} | {g['foragers_A']:.2f} | {g['patrollers_A']:.2f} |",
            f"| Env B | {_pct(g['correct_B'])} | {g['foragers_B']:.2f} | {g['patrollers_B']:.2f} |",
            "", "Share of trials in which each robot ends as forager (F) or patroller (P):", "",
            "| robot | F in A | F in B | P in A | P in B |", "| --- | --- | --- | --- | --- |"]
    for robot in report["robots"]:
        out.append(f"| {robot['robot']} | {_pct(robot['forages_A'])} | {_pct(robot['forages_B'])} | "
                   f"{_pct(robot['patrols_A'])} | {_pct(robot['patrols_B'])} |")
    return "\n".join(out) + "\n"


def csv_rows(report: dict) -> list[list]:
    """Return the input-response table: one row per robot x condition (CSV_COLUMNS)."""
    return [[robot["robot"], row["floor"], row["floor_value"], row["camera"], row["ir"],
             row["left"], row["right"]]
            for robot in report["robots"] for row in robot["response"]]


def write_probe(report: dict, out: str | Path) -> list[Path]:
    """Write probe.md, probe.csv and probe.json into `out`; return their paths."""
    out = Path(out)
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as error:
        raise ProbeError(f"{out}: cannot create the folder ({error.strerror})") from None
    contents = (markdown(report).encode("utf-8"), csv_bytes(CSV_COLUMNS, csv_rows(report)),
                json_bytes(report, sort_keys=False))
    paths = [out / name for name in FILES]
    for path, data in zip(paths, contents):
        write_atomic(path, data)
    return paths
