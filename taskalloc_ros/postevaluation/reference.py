"""Reference points: where evolved groups stand between staying home and the optimum.

On the same held-out trials (post-evaluation stream, run seed `postevaluation.reference_seed`,
draw generation 0, `sequences_per_type` ABA then as many BAB, common random numbers), per model
(the world/robot/sensors/ctrnn/trial sections a group is evaluated with):

    stay-home      every robot's wheels are always 0: the whole group stays in the nest (M_bar 3:
                   2 in Env A, 4 in Env B; a little less where a robot left outside the next
                   trial's smaller nest counts no nest steps)
    rule-based     graph/rules.py's hand-written forager/patroller, role 'auto' (reads the
                   environment from the nest floor; robots 0..2 forage in A, 0..1 in B)
    shipped groups each group of examples/groups/ evaluated with its own model
    optimum        7 (eq. 5 at its maximum: U = 5, every robot home in Phases 1 and 3, no
                   collision); a ceiling, not an evaluated controller

The controllers without genotypes run the core's trial loop (`core.trial.run_sequence`, here
on the compiled step functions of graph/compiled.py: the same numbers, about 50x
faster); genotypes run on the batch engine. Results of the controllers are cached in a JSON
file keyed on everything they depend on.
"""

from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass
from pathlib import Path
from typing import Iterable

from taskalloc_ros.core.config import Config
from taskalloc_ros.storage import write_atomic
from taskalloc_ros.postevaluation import selection as sel
from taskalloc_ros.postevaluation.shipped import ShippedGroup, model_key

VERSION = 1
STAY_HOME, RULE_BASED, OPTIMUM = "stay-home", "rule-based (auto)", "optimum"


class StayHome:
    """A robot whose wheels are always 0."""

    def reset(self) -> None:
        pass

    def act(self, raw) -> tuple[float, float]:
        return (0.0, 0.0)


def controllers_of(name: str, robots: int) -> list:
    """Return one group of the named reference controllers."""
    if name == STAY_HOME:
        return [StayHome() for _ in range(robots)]
    if name == RULE_BASED:
        from taskalloc_ros.graph.rules import RuleBasedController

        return [RuleBasedController(r, role="auto") for r in range(robots)]
    raise ValueError(f"no reference controller {name!r}")


def evaluate_reference(name: str, cfg: Config, *, run_seed: int, stream: int,
                       sequences: list[str], generation: int = 0):
    """Evaluate one group of the named reference controllers; return a GroupEvaluation.

    The core's trial loop (`core.evaluate.evaluate_controllers`) on graph/compiled.py's
    CompiledTrial: the same numbers as the plain core, compiled.
    """
    from taskalloc_ros.core.evaluate import evaluate_controllers
    from taskalloc_ros.graph.compiled import CompiledTrial, warm_up

    warm_up()
    controllers = controllers_of(name, int(cfg["trial"]["robots"]))
    return evaluate_controllers([controllers], cfg, run_seed=run_seed, generation=generation,
                                stream=stream, sequences=sequences, trial_class=CompiledTrial)


@dataclass
class Trials:
    """The held-out trials every reference point meets."""

    run_seed: int
    sequences_per_type: int
    stream: int = 1
    generation: int = 0

    @property
    def sequences(self) -> list[str]:
        return sel.postevaluation_sequences(self.sequences_per_type)

    def describe(self) -> str:
        n = self.sequences_per_type
        return (f"post-evaluation stream, run seed {self.run_seed}, {n} ABA + {n} BAB "
                f"t-sequences ({6 * n} trials), common random numbers")


def _cache_key(name: str, cfg: Config, trials: Trials) -> str:
    model = {s: cfg[s] for s in ("world", "robot", "sensors", "ctrnn", "trial")}
    text = json.dumps([VERSION, name, model, trials.run_seed, trials.stream, trials.generation,
                       trials.sequences_per_type], sort_keys=True, default=str)
    return hashlib.sha256(text.encode("utf-8")).hexdigest()[:24]


def _row(model: str, kind: str, name: str, M_bar: float, L_bar: float | None, **extra) -> dict:
    return {"model": model, "kind": kind, "name": name, "M_bar": float(M_bar),
            "L_bar": None if L_bar is None else float(L_bar),
            "percent": 100.0 * float(M_bar) / sel.M_OPTIMUM, **extra}


def reference_points(shipped: Iterable[ShippedGroup], trials: Trials, *,
                     models: Iterable[tuple[str, Config]] = (), cache: Path | None = None,
                     log=None) -> list[dict]:
    """Return the reference table's rows: per model stay-home, rule-based, the shipped groups
    of that model; then the optimum.

    models: extra (label, config) pairs whose references are shown even without a shipped
    group (e.g. the study's own model). Rows: model, kind (reference, shipped, optimum), name,
    M_bar, L_bar, percent (of 7), and for shipped groups their stated (own run's) M_bar.
    """
    from taskalloc_ros.core.evaluate import evaluate_groups

    say = log or (lambda message: None)
    stored = {}
    if cache is not None and cache.exists():
        try:
            stored = json.loads(cache.read_text(encoding="utf-8"))
        except ValueError:
            stored = {}
    blocks: dict[str, dict] = {}
    for label, cfg in models:
        blocks.setdefault(model_key(cfg), {"cfg": cfg, "labels": [], "groups": []})
        blocks[model_key(cfg)]["labels"].append(label)
    for group in shipped:
        key = model_key(group.cfg)
        blocks.setdefault(key, {"cfg": group.cfg, "labels": [], "groups": []})
        blocks[key]["groups"].append(group)
    rows = []
    for key, block in blocks.items():
        cfg = sel.held_out_config(block["cfg"])
        for name in (STAY_HOME, RULE_BASED):
            cache_key = _cache_key(name, cfg, trials)
            if cache_key not in stored:
                say(f"reference points: {name} on model {key} ({trials.describe()})")
                result = evaluate_reference(name, cfg, run_seed=trials.run_seed,
                                            stream=trials.stream, sequences=trials.sequences,
                                            generation=trials.generation)
                stored[cache_key] = {"M_bar": float(result.M_bar[0]),
                                     "L_bar": float(result.L_bar[0])}
            value = stored[cache_key]
            rows.append(_row(key, "reference", name, value["M_bar"], value["L_bar"],
                             models=", ".join(block["labels"])))
        for group in block["groups"]:
            result = evaluate_groups(group.group[None], sel.held_out_config(group.cfg),
                                     run_seed=trials.run_seed, generation=trials.generation,
                                     stream=trials.stream, sequences=trials.sequences,
                                     engine="batch")
            rows.append(_row(key, "shipped", group.name, result.M_bar[0], result.L_bar[0],
                             condition=group.condition, seed=group.seed,
                             provisional=group.provisional, stated_M_bar=group.M_bar,
                             stated_L_bar=group.L_bar,
                             stated_run_seed=int(group.info["postevaluation"]["run_seed"])))
    rows.append(_row("–", "optimum", OPTIMUM, sel.M_OPTIMUM, None))
    if cache is not None:
        cache.parent.mkdir(parents=True, exist_ok=True)
        write_atomic(cache, (json.dumps(stored, indent=2, sort_keys=True) + "\n").encode())
    return rows


def reference_markdown(rows: list[dict], trials: Trials) -> str:
    """Return the table as Markdown, with a line on the trials."""
    lines = [f"Every row on the same held-out trials: {trials.describe()}. `model` is a hash of "
             "the model's config sections (world, robot, sensors, ctrnn, trial); each shipped "
             "group is evaluated with the model it was evolved under, and the references with "
             "each such model.\n",
             "| model | controller | M̄ | % of 7 | L̄ | stated M̄ (own run's held-out trials) |",
             "| --- | --- | --- | --- | --- | --- |"]
    for r in rows:
        name = r["name"]
        if r["kind"] == "shipped":
            name = f"shipped: `{name}` ({r['condition']}, seed {r['seed']}" + (
                ", provisional)" if r.get("provisional") else ")")
        elif r["kind"] == "optimum":
            name = "optimum (ceiling of eq. 5, not evaluated)"
        l_bar = "–" if r["L_bar"] is None else f"{r['L_bar']:.3f}"
        stated = (f"{r['stated_M_bar']:.4f} (seed {r['stated_run_seed']})"
                  if r["kind"] == "shipped" else "–")
        model = r["model"] + (f" ({r['models']})" if r.get("models") else "")
        lines.append(f"| {model} | {name} | {r['M_bar']:.4f} | {r['percent']:.1f} % | "
                     f"{l_bar} | {stated} |")
    return "\n".join(lines) + "\n"


def reference_text(rows: list[dict]) -> list[str]:
    """Return the table as plain lines for a terminal."""
    out = []
    for r in rows:
        name = r["name"] if r["kind"] != "shipped" else f"shipped {r['name']}"
        l_bar = "" if r["L_bar"] is None else f"  L_bar {r['L_bar']:.3f}"
        out.append(f"  {r['model']:<12} {name:<58} M_bar {r['M_bar']:.3f} "
                   f"({r['percent']:5.1f} % of 7){l_bar}")
    return out


REFERENCE_COLUMNS = ("model", "kind", "name", "M_bar", "L_bar", "percent", "stated_M_bar",
                     "stated_run_seed")


def reference_csv_rows(rows: list[dict]) -> list[list]:
    return [[r.get(c, "") if r.get(c) is not None else "" for c in REFERENCE_COLUMNS]
            for r in rows]

