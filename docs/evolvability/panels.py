"""The two panels of a screen's figure: in-run series on the left, held-out tests on the right.

Used by screen_11/figure.py, screen_12/figure.py and screen_13/figure.py.
"""

import json
import sys
from pathlib import Path

from taskalloc_ros.postevaluation.evolvability import best_M_bar_per_generation, running_median
from taskalloc_ros.storage import read_csv

DOCS = Path(__file__).resolve().parent
DEFAULTS = "rank_until_frozen_gain8"
DEFAULTS_MULTI = "rank_until_frozen_gain8_reevaluate"   # the defaults' multi runs (eleventh screen)


def trajectory_series(variant: str, condition: str, seed: int) -> tuple[list[int], list[float]]:
    """A committed run's in-run series from trajectories.csv (every 5th generation), as
    (generations, running median of 5 points: 25 generations)."""
    rows = [r for r in read_csv(DOCS / "trajectories.csv") if r["variant"] == variant
            and r["condition"] == condition and int(r["seed"]) == seed]
    return ([int(r["generation"]) for r in rows],
            list(running_median([float(r["best_M_bar"]) for r in rows], 5)))


def run_series(run: Path) -> tuple[list[int], list[float]]:
    """A run folder's in-run series (generations.csv): (generations, running median of 25)."""
    values = running_median(best_M_bar_per_generation(run), 25)
    return list(range(len(values))), list(values)


def run_test(run: Path) -> float:
    """A run folder's best-group test (its post-evaluation's summary.json, held out)."""
    return json.loads((run / "postevaluation" / "summary.json").read_text())["best_group"]["M_bar"]


def defaults_series(root: Path, condition: str, seed: int) -> tuple[list[int], list[float]]:
    """The defaults' in-run series of one seed (generations, running median of 25 generations):
    evo-aclonal-multi from the eleventh screen's run folders under root, evo-aclonal-single
    from trajectories.csv."""
    if condition == "multi":
        return run_series(root / DEFAULTS_MULTI / "multi" / f"seed_{seed}")
    return trajectory_series(DEFAULTS, "single", seed)


def defaults_test(condition: str, seed: int) -> float:
    """The defaults' best-group test of one seed (held out, E = 80): screen_11/runs.csv
    (multi) or table1/runs.csv (single)."""
    if condition == "multi":
        return next(float(r["best_group_M_bar"]) for r in read_csv(DOCS / "screen_11" / "runs.csv")
                    if r["variant"] == DEFAULTS_MULTI and int(r["seed"]) == seed)
    return next(float(r["best_M_bar"]) for r in read_csv(DOCS / "table1" / "runs.csv")
                if r["condition"] == "single" and int(r["seed"]) == seed)


def label_panels(fig, left, right, title: str, ticks: list[str], out: Path,
                 levels=(3.0,)) -> None:
    """Draw the reference levels, label both panels and save the figure."""
    for ax in (left, right):
        for i, level in enumerate(levels):
            ax.axhline(level, color="grey", lw=0.8, ls=":" if i == 0 else "--")
    left.set_xlabel("generation")
    left.set_ylabel("in-run best group's M_bar (running median)")
    left.set_title(title)
    left.legend(fontsize=7, ncol=2)
    right.set_xticks(list(range(len(ticks))), ticks)
    right.set_xlim(-0.4, len(ticks) - 0.6)
    right.set_ylabel("best-group test, held out (E = 80)")
    right.set_title("held out")
    fig.tight_layout()
    fig.savefig(out, dpi=110)


def script_main(main, usage: str) -> None:
    """Run main(RUNS_ROOT, OUT.png) from the command line."""
    if len(sys.argv) != 3:
        raise SystemExit(f"usage: {usage} RUNS_ROOT OUT.png")
    main(Path(sys.argv[1]), Path(sys.argv[2]))
