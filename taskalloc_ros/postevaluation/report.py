"""The report of a post-evaluated study: Table 1, Wilcoxon tests, Figures 3-7 and report.md.

    table1.csv, table1.md     median, mean, s.d. of the best group's M_bar per condition (ours
                              and the paper's)
    wilcoxon.csv              rank-sum tests between conditions (scipy.stats.ranksums, and the
                              exact Mann-Whitney U p-value where the samples allow it)
    runs.csv                  one row per run: its best group, most plastic agent, times
    fig3_best_groups.png      runs per % of the optimum, per condition
    fig4_homogeneous.png      homogeneous groups per % of the optimum, single vs multi
    fig5_trajectories.png     M_bar and L_bar of the best group(s) of each generation
    fig6_replacement.png      replacement test box plots (Env A white, Env B grey)
    fig7_scalability.png      scalability test box plots, group sizes 5..11
    reference_points.csv/.md  stay-home, the rule-based controller, the shipped groups
                              (examples/groups/) and the optimum on the same held-out trials
    report.md                 all of the above with the study's settings and run times
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Iterable, Mapping

import numpy as np

from taskalloc_ros.core.config import Config, ConfigError, load_config
from taskalloc_ros.postevaluation import paper
from taskalloc_ros.postevaluation.pipeline import (FOLDER, PostevaluationError, read_summary,
                                                   study_run_folders)
from taskalloc_ros.postevaluation.selection import M_OPTIMUM, percent_of_optimum
from taskalloc_ros.storage import (csv_bytes, json_bytes, read_csv, records_csv_bytes,
                                   write_atomic)

FIGURES = ("fig3_best_groups.png", "fig4_homogeneous.png", "fig5_trajectories.png",
           "fig6_replacement.png", "fig7_scalability.png")
BAR_COLOURS = {"clonal": "white", "single": "0.6", "multi": "black"}
ENV_COLOURS = {"A": "white", "B": "0.65"}


@dataclass
class RunResult:
    """One post-evaluated run of a study."""

    condition: str
    seed: int
    folder: Path
    summary: dict
    evolution_seconds: float
    postevaluation_seconds: float

    @property
    def best_M_bar(self) -> float:
        return float(self.summary["best_group"]["M_bar"])

    @property
    def plastic_M_bar(self) -> float:
        return float(self.summary["most_plastic"]["homogeneous_M_bar"])

    def table(self, name: str) -> list[dict]:
        path = self.folder / FOLDER / name
        return read_csv(path) if path.exists() else []


@dataclass
class Study:
    """A post-evaluated study: its config and its runs (missing ones listed)."""

    folder: Path
    cfg: Config
    runs: list[RunResult]
    missing: list[str] = field(default_factory=list)

    def of(self, condition: str) -> list[RunResult]:
        return [r for r in self.runs if r.condition == condition]

    @property
    def conditions(self) -> list[str]:
        return [c for c in paper.CONDITIONS if self.of(c)]


def run_seconds(folder: Path) -> float:
    """Return the wall-clock seconds the run's generations took (timings.log, resumes summed)."""
    path = folder / "timings.log"
    if not path.exists():
        return float("nan")
    total = 0.0
    for line in path.read_text(encoding="utf-8").splitlines():
        parts = line.split()
        if parts and parts[0] == "generation" and "total_s" in parts:
            total += float(parts[parts.index("total_s") + 1])
    return total


def load_study(study_dir: str | Path) -> Study:
    """Read a study folder and every run's post-evaluation summary."""
    study_dir = Path(study_dir).resolve()
    from taskalloc_ros.evolution.study import STUDY_CONFIG

    if not (study_dir / STUDY_CONFIG).is_file():
        raise PostevaluationError(f"{study_dir} is not a study folder ({STUDY_CONFIG} missing)")
    try:
        cfg = load_config(study_dir / STUDY_CONFIG)
    except ConfigError as error:
        raise PostevaluationError(f"{study_dir}: cannot read its study config: {error}") from None
    runs, missing = [], []
    for condition, seed, folder in study_run_folders(study_dir):
        summary = read_summary(folder)
        if summary is None:
            missing.append(f"{condition}/seed_{seed}")
            continue
        seconds = sum(float(v) for v in summary.get("seconds", {}).values())
        runs.append(RunResult(condition, seed, folder, summary, run_seconds(folder), seconds))
    if not runs:
        raise PostevaluationError(
            f"{study_dir}: no post-evaluated run (run `taskalloc postevaluate {study_dir}` first)")
    try:  # the post-evaluation's own settings (study.yaml plus any --config overlay it had)
        cfg = load_config(runs[0].folder / FOLDER / "config.yaml")
    except ConfigError:
        pass
    return Study(study_dir, cfg, runs, missing)


# --- numbers ----------------------------------------------------------------------------------


def describe(values: Iterable[float]) -> dict:
    """Return n, median, mean and sample s.d. (ddof = 1; 0 for one value)."""
    values = np.asarray(list(values), dtype=np.float64)
    if values.size == 0:
        return {"n": 0, "median": float("nan"), "mean": float("nan"), "sd": float("nan")}
    sd = float(values.std(ddof=1)) if values.size > 1 else 0.0
    return {"n": int(values.size), "median": float(np.median(values)),
            "mean": float(values.mean()), "sd": sd}


def table1(study: Study) -> list[dict]:
    """Return Table 1's rows: ours and the paper's median, mean, s.d. per condition."""
    rows = []
    for condition in paper.CONDITIONS:
        ours = describe(r.best_M_bar for r in study.of(condition))
        theirs = paper.TABLE1[condition]
        rows.append({"condition": condition, "label": paper.LABELS[condition], "runs": ours["n"],
                     "median": ours["median"], "mean": ours["mean"], "sd": ours["sd"],
                     "paper_median": theirs["median"], "paper_mean": theirs["mean"],
                     "paper_sd": theirs["sd"], "paper_runs": paper.RUNS_PER_CONDITION})
    return rows


def wilcoxon(study: Study) -> list[dict]:
    """Return the rank-sum tests between every pair of conditions with runs."""
    from scipy import stats

    rows = []
    for a, b in (("clonal", "single"), ("clonal", "multi"), ("single", "multi")):
        x = [r.best_M_bar for r in study.of(a)]
        y = [r.best_M_bar for r in study.of(b)]
        row = {"a": a, "b": b, "n_a": len(x), "n_b": len(y), "statistic": float("nan"),
               "p_ranksums": float("nan"), "p_mannwhitney_exact": float("nan"),
               "median_a": describe(x)["median"], "median_b": describe(y)["median"],
               "paper": paper.WILCOXON[(a, b)]}
        if x and y:
            test = stats.ranksums(x, y)
            row["statistic"], row["p_ranksums"] = float(test.statistic), float(test.pvalue)
            try:
                row["p_mannwhitney_exact"] = float(
                    stats.mannwhitneyu(x, y, alternative="two-sided", method="exact").pvalue)
            except ValueError:
                pass
        rows.append(row)
    return rows


def showcase(study: Study, condition: str) -> RunResult | None:
    """Return the run Figures 5-7 show: best group above the threshold, most plastic agent.

    Among runs whose best group scores M_bar > showcase_threshold x 7, the one whose most
    plastic agent's clonal group scores highest (the paper: "a very successful group (M_bar >
    80 %) with at least one very plastic individual"); without such a run, the best group.
    """
    runs = study.of(condition)
    if not runs:
        return None
    limit = float(study.cfg["postevaluation"]["showcase_threshold"]) * M_OPTIMUM
    good = [r for r in runs if r.best_M_bar > limit]
    if good:
        return max(good, key=lambda r: (r.plastic_M_bar, r.best_M_bar, -r.seed))
    return max(runs, key=lambda r: (r.best_M_bar, r.plastic_M_bar, -r.seed))


def homogeneous_values(study: Study, condition: str, *, fallback: bool = False) -> np.ndarray:
    """Return the best N homogeneous-group M_bar of the qualifying agents of a condition.

    With `fallback`, a condition without any qualifying agent gives its best groups' agents
    instead (evaluated for the most-plastic rule), which Figure 4 then labels as such.
    """
    rows = [row for r in study.of(condition) for row in r.table("homogeneous.csv")]
    values = [float(row["M_bar"]) for row in rows if int(row["qualifies"])]
    if not values and fallback:
        values = [float(row["M_bar"]) for row in rows if row["best_group_robots"]]
    shown = int(study.cfg["postevaluation"]["homogeneous_best_shown"])
    return np.sort(np.array(values))[::-1][:shown]


def trial_values(rows: list[dict], column: str) -> dict:
    """Return {(x, environment): per-trial % of M_ev = 7} of a replacement/scalability table."""
    out: dict = {}
    for row in rows:
        out.setdefault((int(row[column]), row["environment"]), []).append(float(row["m_ev"]))
    return {k: percent_of_optimum(v) for k, v in out.items()}


# --- figures ----------------------------------------------------------------------------------


def _pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _bins(values: list[np.ndarray], width: int) -> np.ndarray:
    """Return bin edges (percent) from the lowest occupied bin to 100."""
    low = min((float(v.min()) for v in values if v.size), default=0.0)
    start = max(0, int(math.floor(low / width)) * width)
    return np.arange(start, 100 + width, width, dtype=np.float64)


def _histogram(ax, series: list[tuple[str, np.ndarray, str]], width: int, ylabel: str) -> None:
    edges = _bins([v for _, v, _ in series], width)
    n = len(series)
    centres = np.arange(len(edges) - 1)
    bar = 0.8 / max(n, 1)
    for k, (label, values, colour) in enumerate(series):
        clipped = np.clip(values, edges[0], 100.0 - 1e-9)
        counts, _ = np.histogram(clipped, bins=edges)
        ax.bar(centres + (k - (n - 1) / 2) * bar, counts, width=bar, color=colour,
               edgecolor="black", linewidth=0.8, label=label)
    ax.set_xticks(centres)
    ax.set_xticklabels([f"{int(a)}–{int(b)}" for a, b in zip(edges[:-1], edges[1:])],
                       rotation=45, ha="right", fontsize=8)
    ax.set_xlabel("% of the optimal score M̄ = 7")
    ax.set_ylabel(ylabel)
    ax.yaxis.get_major_locator().set_params(integer=True)
    ax.set_ylim(bottom=0)
    ax.legend(frameon=True, framealpha=0.9, fontsize=8, loc="best")


def figure3(study: Study, path: Path) -> None:
    """Runs per % of optimum of their best group, white clonal / grey single / black multi."""
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(8, 4.2), dpi=110)
    series = [(paper.LABELS[c], percent_of_optimum([r.best_M_bar for r in study.of(c)]),
               BAR_COLOURS[c]) for c in paper.CONDITIONS]
    _histogram(ax, series, int(study.cfg["postevaluation"]["histogram_bin_percent"]),
               "number of runs")
    ax.set_title("Fig. 3: post-evaluated M̄ of the best group of each run")
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def figure4(study: Study, path: Path) -> None:
    """Homogeneous groups per % of optimum: single white, multi grey."""
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(8, 4.2), dpi=110)
    series = []
    for c, colour in (("single", "white"), ("multi", "0.6")):
        values = homogeneous_values(study, c)
        label = f"{paper.LABELS[c]} ({len(values)} groups)"
        if not len(values):
            values = homogeneous_values(study, c, fallback=True)
            label = (f"{paper.LABELS[c]}: no group above the threshold; the {len(values)} "
                     "agents of its runs' best groups instead")
        series.append((label, percent_of_optimum(values), colour))
    _histogram(ax, series, int(study.cfg["postevaluation"]["histogram_bin_percent"]),
               "number of homogeneous groups")
    shown = int(study.cfg["postevaluation"]["homogeneous_best_shown"])
    threshold = float(study.cfg["postevaluation"]["homogeneous_threshold"])
    ax.set_title(f"Fig. 4: best {shown} homogeneous groups (clones of agents of groups with "
                 f"M̄ > {threshold:.0%} of 7)", fontsize=10)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def figure5(study: Study, path: Path) -> dict:
    """M_bar (solid) and L_bar (dashed) of the best group(s) per generation."""
    plt = _pyplot()
    panels = [("single", "best_M", "a) evo-aclonal-single\nbest group"),
              ("multi", "best_L", "b) evo-aclonal-multi\nnon-dominated group of highest L̄"),
              ("multi", "best_M", "c) evo-aclonal-multi\nnon-dominated group of highest M̄")]
    fig, axes = plt.subplots(1, 3, figsize=(13, 4), dpi=110, sharey=True)
    sources = {}
    for ax, (condition, kind, title) in zip(axes, panels):
        run = showcase(study, condition)
        rows = [row for row in (run.table("trajectory.csv") if run else []) if row["kind"] == kind]
        if not rows:
            ax.text(0.5, 0.5, "no data", ha="center", va="center", transform=ax.transAxes)
        else:
            reevaluated = rows[0]["M_bar"] != ""
            m_col, l_col = ("M_bar", "L_bar") if reevaluated else ("evo_M_bar", "evo_L_bar")
            g = [int(row["generation"]) for row in rows]
            ax.plot(g, [float(row[m_col]) for row in rows], "k-", linewidth=1.2, label="M̄")
            ax.plot(g, [float(row[l_col]) for row in rows], "k--", linewidth=1.2, label="L̄")
            sources[f"{condition}/{kind}"] = {
                "run": f"{run.condition}/seed_{run.seed}",
                "scores": "re-evaluated on held-out t-sequences" if reevaluated
                else "evolution's scores"}
            title += f" (seed {run.seed})"
        ax.set_title(title, fontsize=9)
        ax.set_xlabel("generation")
        ax.xaxis.get_major_locator().set_params(integer=True)
        ax.set_ylim(0, M_OPTIMUM)
        ax.legend(frameon=False, loc="upper left")
    axes[0].set_ylabel("M̄ (of 7), L̄ (of R)")
    fig.suptitle("Fig. 5: group performance M̄ (solid) and plasticity L̄ (dashed) of the best "
                 "groups of each generation", fontsize=10)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
    return sources


def _boxes(ax, values: Mapping, xs: list[int], xlabel: str) -> None:
    """Draw paired box plots (Env A white, Env B grey) at each x, in the paper's style."""
    positions, data, colours = [], [], []
    for i, x in enumerate(xs):
        for k, env in enumerate(("A", "B")):
            v = values.get((x, env))
            if v is None or len(v) == 0:
                continue
            positions.append(i + (k - 0.5) * 0.36)
            data.append(v)
            colours.append(ENV_COLOURS[env])
    if data:
        parts = ax.boxplot(
            data, positions=positions, widths=0.32, whis=1.5, patch_artist=True,
            medianprops={"color": "black", "linestyle": "--", "linewidth": 1.2},
            flierprops={"marker": "o", "markerfacecolor": "none", "markeredgecolor": "black",
                        "markersize": 4},
            boxprops={"edgecolor": "black"}, whiskerprops={"color": "black"},
            capprops={"color": "black"})
        for patch, colour in zip(parts["boxes"], colours):
            patch.set_facecolor(colour)
    else:
        ax.text(0.5, 0.5, "no data", ha="center", va="center", transform=ax.transAxes)
    ax.set_xticks(range(len(xs)))
    ax.set_xticklabels([str(x) for x in xs])
    ax.set_xlim(-0.6, len(xs) - 0.4)
    ax.set_ylim(-3, 103)
    ax.set_xlabel(xlabel)


def _env_legend(fig) -> None:
    from matplotlib.patches import Patch

    fig.legend(handles=[Patch(facecolor="white", edgecolor="black", label="Env. A"),
                        Patch(facecolor="0.65", edgecolor="black", label="Env. B")],
               loc="upper right", ncol=2, frameon=False, fontsize=9)


def figure6(study: Study, path: Path) -> dict:
    """Replacement test of the showcase group of single (a) and multi (b)."""
    plt = _pyplot()
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2), dpi=110, sharey=True)
    shown = {}
    robots = int(study.cfg["trial"]["robots"])
    for ax, (letter, condition) in zip(axes, (("a", "single"), ("b", "multi"))):
        run = showcase(study, condition)
        values = trial_values(run.table("replacement.csv"), "replaced_count") if run else {}
        _boxes(ax, values, list(range(robots)), "agents replaced by the most plastic agent")
        title = f"{letter}) {paper.LABELS[condition]}"
        if run:
            title += (f", seed {run.seed}: M̄ {run.best_M_bar:.2f}, most plastic robot "
                      f"{run.summary['most_plastic']['robot']}")
            shown[condition] = f"{condition}/seed_{run.seed}"
        ax.set_title(title, fontsize=9)
    axes[0].set_ylabel("% of M_ev = 7 (one point per trial)")
    fig.suptitle("Fig. 6: replacement test", fontsize=10)
    _env_legend(fig)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
    return shown


def figure7(study: Study, path: Path) -> dict:
    """Scalability test of the showcase group of clonal (a), single (b) and multi (c)."""
    plt = _pyplot()
    fig, axes = plt.subplots(1, 3, figsize=(15, 4.2), dpi=110, sharey=True)
    robots = int(study.cfg["trial"]["robots"])
    sizes = list(range(robots, int(study.cfg["postevaluation"]["max_group_size"]) + 1))
    shown = {}
    for ax, (letter, condition) in zip(axes, zip("abc", paper.CONDITIONS)):
        run = showcase(study, condition)
        rows = run.table("scalability.csv") if run else []
        values = trial_values(rows, "size")
        run_sizes = sorted({x for x, _ in values}) or sizes
        _boxes(ax, values, run_sizes, "agents in the group")
        title = f"{letter}) {paper.LABELS[condition]}"
        if run:
            title += f", seed {run.seed}: M̄ {run.best_M_bar:.2f}"
            shown[condition] = f"{condition}/seed_{run.seed}"
        ax.set_title(title, fontsize=9)
    axes[0].set_ylabel("% of M_ev = 7 (one point per trial)")
    fig.suptitle("Fig. 7: scalability test (extra agents are clones of the most plastic agent)",
                 fontsize=10)
    _env_legend(fig)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
    return shown


# --- report.md --------------------------------------------------------------------------------


def _f(value, digits: int = 2) -> str:
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return "–"
    return f"{value:.{digits}f}"


def _p(value) -> str:
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return "–"
    return f"{value:.3g}"


def table1_markdown(rows: list[dict]) -> str:
    lines = ["| condition | runs | median | mean | s.d. | paper median | paper mean | "
             "paper s.d. |",
             "| --- | --- | --- | --- | --- | --- | --- | --- |"]
    for r in rows:
        lines.append(f"| {r['label']} | {r['runs']} | {_f(r['median'])} | {_f(r['mean'])} | "
                     f"{_f(r['sd'])} | {r['paper_median']:.2f} | {r['paper_mean']:.2f} | "
                     f"{r['paper_sd']:.2f} |")
    return "\n".join(lines) + "\n"


def wilcoxon_markdown(rows: list[dict]) -> str:
    lines = ["| test | n | medians | rank-sum z | p (ranksums) | p (exact Mann–Whitney U) | "
             "paper |", "| --- | --- | --- | --- | --- | --- | --- |"]
    for r in rows:
        lines.append(
            f"| {paper.LABELS[r['a']]} vs {paper.LABELS[r['b']]} | {r['n_a']}, {r['n_b']} | "
            f"{_f(r['median_a'])}, {_f(r['median_b'])} | {_f(r['statistic'])} | "
            f"{_p(r['p_ranksums'])} | {_p(r['p_mannwhitney_exact'])} | {r['paper']} |")
    return "\n".join(lines) + "\n"


def _duration(seconds: float) -> str:
    if seconds is None or math.isnan(seconds):
        return "–"
    if seconds < 120:
        return f"{seconds:.0f} s"
    if seconds < 7200:
        return f"{seconds / 60:.1f} min"
    return f"{seconds / 3600:.1f} h"


def settings_markdown(study: Study) -> str:
    cfg = study.cfg
    evo, post, study_section = cfg["evolution"], cfg["postevaluation"], cfg["study"]
    seq = cfg["evaluation"]["sequences"]
    rows = [
        ("study folder", f"`{study.folder}`"),
        ("conditions × seeds", f"{', '.join(study_section['conditions'])} × "
                               f"{len(study_section['seeds'])} seeds ({study_section['seeds']})"),
        ("generations", f"{evo['generations']} (paper: {paper.GENERATIONS})"),
        ("populations (groups of R)", f"clonal {evo['groups_clonal']}, single "
                                      f"{evo['groups_single']}, multi {evo['groups_multi']}; R = "
                                      f"{cfg['trial']['robots']}"),
        ("evaluation during evolution", f"E = {len(seq)} t-sequences ({', '.join(seq)}), "
                                        f"{cfg['trial']['steps']} steps per trial"),
        ("post-evaluation", f"E = {2 * post['sequences_per_type']} held-out t-sequences "
                            f"({post['sequences_per_type']} ABA + {post['sequences_per_type']} "
                            f"BAB = {6 * post['sequences_per_type']} trials per group)"),
        ("best-group test", f"archive of the last {post['last_generations']} generations "
                            f"(archived: {evo['archive_last_generations']}; best "
                            f"{evo['archive_best_groups']} per generation, or the Pareto front)"),
        ("homogeneous test", f"agents of groups with M̄ > {post['homogeneous_threshold']:.0%} of "
                             f"7, cloned × {cfg['trial']['robots']}"),
        ("most plastic agent", "the robot whose clonal group of R scores the highest M̄ "
                               f"(`{post['most_plastic_rule']}`)"),
        ("scalability", f"group sizes {cfg['trial']['robots']}..{post['max_group_size']}"),
        ("Fig. 5 re-evaluation", f"E = {2 * post['trajectory_sequences_per_type']} held-out "
                                 f"t-sequences, every {post['trajectory_every']} generation(s)"
         if post["trajectory_sequences_per_type"] else "evolution's own scores"),
    ]
    lines = ["| setting | value |", "| --- | --- |"] + [f"| {a} | {b} |" for a, b in rows]
    return "\n".join(lines) + "\n"


def runs_rows(study: Study) -> list[list]:
    rows = []
    for r in study.runs:
        b, m = r.summary["best_group"], r.summary["most_plastic"]
        rows.append([r.condition, r.seed, b["M_bar"], b["L_bar"], b["generation"],
                     b["distinct"], m["robot"], m["homogeneous_M_bar"],
                     m.get("qualifying_agents", 0),
                     round(r.evolution_seconds, 1), round(r.postevaluation_seconds, 1)])
    return rows


RUN_COLUMNS = ("condition", "seed", "best_M_bar", "best_L_bar", "best_generation",
               "distinct_groups", "most_plastic_robot", "most_plastic_M_bar",
               "homogeneous_agents", "evolution_s", "postevaluation_s")


def runs_markdown(study: Study) -> str:
    lines = ["| run | best M̄ (% of 7) | its L̄ | found in generation | distinct groups tested | "
             "most plastic robot: clonal M̄ | homogeneous agents | evolution | post-evaluation |",
             "| --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    for row in runs_rows(study):
        (c, s, m, l_bar, g, d, robot, pm, agents, evo_s, post_s) = row
        lines.append(f"| {c}/seed_{s} | {m:.3f} ({100 * m / M_OPTIMUM:.1f} %) | {l_bar:.2f} | {g} | "
                     f"{d} | {robot}: {pm:.3f} | {agents} | {_duration(evo_s)} | "
                     f"{_duration(post_s)} |")
    return "\n".join(lines) + "\n"


def reference_section(study: Study, out: Path, shipped_folder, say) -> tuple[list, str, str]:
    """Evaluate the reference points (cached in out); return (rows, Markdown, trials text)."""
    from taskalloc_ros.postevaluation.reference import (REFERENCE_COLUMNS, Trials,
                                                        reference_csv_rows, reference_markdown,
                                                        reference_points)
    from taskalloc_ros.postevaluation.shipped import ShipError, load_shipped

    post = study.cfg["postevaluation"]
    trials = Trials(run_seed=int(post["reference_seed"]),
                    sequences_per_type=int(post["sequences_per_type"]))
    problem = ""
    try:
        shipped = load_shipped(shipped_folder)
    except ShipError as error:
        shipped, problem = [], f"\nShipped groups left out: {error}\n"
        say(f"reference points: shipped groups left out: {error}")
    rows = reference_points(shipped, trials, models=[("the study's model", study.cfg)],
                            cache=out / "reference_cache.json", log=say)
    write_atomic(out / "reference_points.csv",
                 csv_bytes(REFERENCE_COLUMNS, reference_csv_rows(rows)))
    text = reference_markdown(rows, trials) + problem
    write_atomic(out / "reference_points.md", text.encode("utf-8"))
    return rows, text, trials.describe()


def write_report(study_dir: str | Path, out: str | Path | None = None, *,
                 extra_sections: Iterable[tuple[str, str]] = (), log=None,
                 reference: bool = True, shipped_folder: str | Path | None = None) -> dict:
    """Write the report of a post-evaluated study into `out` (default: <study>/report).

    reference: also evaluate the reference points (stay-home, rule-based controller, the
    shipped groups of `shipped_folder`, default examples/groups/, and the optimum).
    """
    began = time.perf_counter()
    study = load_study(study_dir)
    out = Path(out) if out is not None else study.folder / "report"
    out.mkdir(parents=True, exist_ok=True)
    say = log or (lambda message: None)

    t1 = table1(study)
    write_atomic(out / "table1.csv", records_csv_bytes(t1))
    write_atomic(out / "table1.md", table1_markdown(t1).encode("utf-8"))
    tests = wilcoxon(study)
    write_atomic(out / "wilcoxon.csv", records_csv_bytes(tests))
    write_atomic(out / "runs.csv", csv_bytes(RUN_COLUMNS, runs_rows(study)))

    figure3(study, out / FIGURES[0])
    figure4(study, out / FIGURES[1])
    fig5 = figure5(study, out / FIGURES[2])
    fig6 = figure6(study, out / FIGURES[3])
    fig7 = figure7(study, out / FIGURES[4])
    say(f"figures: {', '.join(FIGURES)}")
    ref_rows, ref_text, ref_trials = ([], "", "")
    if reference:
        ref_rows, ref_text, ref_trials = reference_section(study, out, shipped_folder, say)

    fig4_parts = []
    for c in ("single", "multi"):
        v = homogeneous_values(study, c)
        if len(v):
            fig4_parts.append(f"{c}: {len(v)} groups, {int((v > 0.7 * M_OPTIMUM).sum())} above "
                              f"70 %, {int((v > 0.5 * M_OPTIMUM).sum())} above 50 %")
        else:
            v = homogeneous_values(study, c, fallback=True)
            fig4_parts.append(f"{c}: no tested group above the threshold, so the figure shows the "
                              f"{len(v)} agents of its runs' best groups instead (best "
                              f"{100 * v.max() / M_OPTIMUM if len(v) else float('nan'):.0f} "
                              "% of 7)")
    fig4_text = "; ".join(fig4_parts)
    evo_total = sum(r.evolution_seconds for r in study.runs if not math.isnan(r.evolution_seconds))
    post_total = sum(r.postevaluation_seconds for r in study.runs)
    md = [
        f"# Post-evaluation report: `{study.folder.name}`\n\n",
        "Tuci & Rabérin, Section 7, reproduced on this study. All numbers are post-evaluated "
        "on held-out t-sequences (a random stream evolution never draws from) with the batch "
        "engine; the paper's values are copied from its Table 1 and text.\n",
        "\n## Settings\n\n", settings_markdown(study),
    ]
    if study.missing:
        md.append(f"\nRuns without post-evaluation (left out): {', '.join(study.missing)}\n")
    md += [
        "\n## Table 1: M̄ of the best group of each run\n\n",
        "Median, mean and sample standard deviation (ddof = 1) of the post-evaluated M̄ of each "
        "run's best group (the archived group with the highest post-evaluated M̄).\n\n",
        table1_markdown(t1),
    ]
    if reference:
        md += ["\n## Reference points\n\n",
               "Where evolved groups stand: a group that stays in the nest (wheels always 0), "
               "the hand-written rule-based controller (`graph/rules.py`, role auto), the "
               "shipped groups (`examples/groups/`) and the optimum.\n\n", ref_text]
    md += [
        "\n## Wilcoxon rank-sum tests\n\n",
        "Two-sided, on the best groups' M̄: `scipy.stats.ranksums` (normal approximation, the "
        "test the paper names) and the exact Mann–Whitney U p-value "
        "(`scipy.stats.mannwhitneyu(method='exact')`), which is the more accurate one for few "
        "runs.\n\n",
        wilcoxon_markdown(tests),
        "\n## Figure 3: best group of each run\n\n",
        f"![Figure 3]({FIGURES[0]})\n\nBars: number of runs whose best group falls in each "
        "interval of % of M̄ = 7; white evo-clonal, grey evo-aclonal-single, black "
        "evo-aclonal-multi.\n",
        "\n## Figure 4: agents cloned into homogeneous groups\n\n",
        f"![Figure 4]({FIGURES[1]})\n\nOurs: {fig4_text}. Paper: {paper.FIGURE4}.\n",
        "\n## Figure 5: evolutionary trajectories\n\n",
        f"![Figure 5]({FIGURES[2]})\n\n"
        + "; ".join(f"{k}: {v['run']}, {v['scores']}" for k, v in fig5.items())
        + f". Paper: {paper.FIGURE5}.\n",
        "\n## Figure 6: replacement test\n\n",
        f"![Figure 6]({FIGURES[3]})\n\nGroups: {', '.join(fig6.values()) or 'none'} (each "
        "condition's showcase run: best group above "
        f"{study.cfg['postevaluation']['showcase_threshold']:.0%} of 7 with the most plastic "
        "agent, else the best group). x: agents replaced by clones of the most plastic agent, "
        "all combinations pooled (0: the original group, 4: its homogeneous group); one point "
        f"per trial. Paper: {paper.FIGURE6}.\n",
        "\n## Figure 7: scalability test\n\n",
        f"![Figure 7]({FIGURES[4]})\n\nGroups: {', '.join(fig7.values()) or 'none'}. Extra "
        "agents are clones of the most plastic agent; one point per trial. Paper: "
        f"{paper.FIGURE7}.\n",
        "\n## Runs\n\n", runs_markdown(study),
        f"\nRun times (wall clock, from each run's timings.log and the post-evaluation's "
        f"state.json): evolution {_duration(evo_total)} summed over runs, post-evaluation "
        f"{_duration(post_total)} summed over runs.\n",
    ]
    for title, text in extra_sections:
        md += [f"\n## {title}\n\n", text.rstrip() + "\n"]
    write_atomic(out / "report.md", "".join(md).encode("utf-8"))
    info = {"out": str(out), "table1": t1, "wilcoxon": tests, "figures": list(FIGURES),
            "reference_points": ref_rows, "reference_trials": ref_trials,
            "seconds": round(time.perf_counter() - began, 2), "runs": len(study.runs),
            "missing": study.missing}
    write_atomic(out / "report.json", json_bytes(info, sort_keys=False, default=str))
    return info
