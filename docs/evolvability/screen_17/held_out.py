"""What the seventeenth screen's scripts share: groups and controllers on the held-out trials.

Every script of this folder tests on the post-evaluation's own trials (the held-out stream,
`per_type` ABA + `per_type` BAB t-sequences, run seed from the config unless given) and
reports a group's scores and behaviour with the same columns and rounding.
"""

from pathlib import Path

import numpy as np

import taskalloc_ros  # noqa: F401  (registers the engines)
from taskalloc_ros.core.evaluate import evaluate_controllers, evaluate_groups
from taskalloc_ros.core.randomness import STREAM_POSTEVALUATION
from taskalloc_ros.evolution.run import load_results
from taskalloc_ros.graph.compiled import CompiledTrial
from taskalloc_ros.postevaluation.evolvability import behaviour
from taskalloc_ros.postevaluation.selection import postevaluation_sequences


def run_seed_of(cfg, run_seed: int | None) -> int:
    return int(cfg["evolution"]["seed"]) if run_seed is None else int(run_seed)


def held_out(groups: np.ndarray, cfg, per_type: int, run_seed: int | None = None,
             generation: int = 0):
    """Every CTRNN group (G, R, genes) on the same held-out trials (batch engine); `generation`
    is the post-evaluation stream's draw (0: the post-evaluation's own trials)."""
    return evaluate_groups(groups, cfg, run_seed=run_seed_of(cfg, run_seed),
                           generation=generation,
                           stream=STREAM_POSTEVALUATION,
                           sequences=postevaluation_sequences(per_type), engine="batch")


def held_out_controllers(controllers: list, cfg, per_type: int, run_seed: int | None = None,
                         trial_class: type = CompiledTrial):
    """One group of controller objects on the held-out trials (the core's loop, compiled)."""
    return evaluate_controllers([controllers], cfg, run_seed=run_seed_of(cfg, run_seed),
                                stream=STREAM_POSTEVALUATION,
                                sequences=postevaluation_sequences(per_type),
                                trial_class=trial_class)


def best_group(run: Path) -> np.ndarray:
    """A run's tested best group (R, genes): the post-evaluation's `best_group.npy`, the group
    of Table 1, where the run has been post-evaluated; else its final in-run best group."""
    tested = run / "postevaluation" / "best_group.npy"
    return np.load(tested) if tested.exists() else load_results(run)["best_groups"][-1]


def scores(evaluation, group: int = 0) -> dict:
    """One evaluated group's M_bar, right allocations, foragers and collisions per trial."""
    b = behaviour(evaluation, group)
    return {"M_bar": round(float(evaluation.M_bar[group]), 4),
            "correct_A": round(b["correct_A"], 3), "correct_B": round(b["correct_B"], 3),
            "foragers_A": round(b["foragers_A"], 2), "foragers_B": round(b["foragers_B"], 2),
            "collisions": round(b["collisions_per_trial"], 2)}
