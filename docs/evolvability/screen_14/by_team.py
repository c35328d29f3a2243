"""The fourteenth screen's summary and figure: sensor thresholds by role, floor gaps by team.

    python docs/evolvability/screen_14/by_team.py THRESHOLDS.csv OUT.png > by_team.csv

THRESHOLDS.csv is threshold.py's output. A robot is a forager when it forages in at least 20 %
of the held-out trials of either environment (else it stays home). Per group: its chance
foragers k, their thresholds (-beta_I / g) and floor gaps (share of Env A trials foraged minus
share of Env B trials); then the mean floor gap of the foragers of all groups with each k (a
group whose name holds a key of APART is left out of the means: "swapped", the diagnostic of
the greys swapped, and "noise10", the fourteenth screen's own group), and a one-sided
Mann-Whitney U test of the foragers' gaps in teams with k >= 3 against k <= 2 (robots of one
team are not independent: a first look, not a verdict). The figure: left, every robot's
threshold by role; right, each forager's floor gap against its team's k.
"""

import csv
import sys
from collections import defaultdict
from statistics import mean

import matplotlib
from scipy.stats import mannwhitneyu

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

FORAGER_SHARE = 0.2
APART = {"swapped": ("greys swapped (diagnostic)", "tab:purple"),   # name part: (legend, colour)
         "noise10": ("this screen: IR noise +/-0.10", "tab:green")}


def groups(path: str) -> dict:
    """group -> list of (threshold, forages_A, forages_B) per robot."""
    out = defaultdict(list)
    for row in csv.DictReader(open(path)):
        out[row["group"]].append((float(row["threshold"]), float(row["forages_A"]),
                                  float(row["forages_B"])))
    return out


def main(path: str, figure: str) -> None:
    table, gaps_by_k = csv.writer(sys.stdout), defaultdict(list)
    table.writerow(["group", "chance_foragers", "forager_thresholds", "forager_floor_gaps",
                    "home_thresholds"])
    fig, (left, right) = plt.subplots(1, 2, figsize=(11, 4))
    for name, robots in groups(path).items():
        foragers = [r for r in robots if max(r[1], r[2]) >= FORAGER_SHARE]
        home = [r for r in robots if max(r[1], r[2]) < FORAGER_SHARE]
        gaps = [round(a - b, 2) for _, a, b in foragers]
        apart = next((key for key in APART if key in name), None)
        table.writerow([name, len(foragers), " ".join(f"{t:.2f}" for t, _, _ in foragers),
                        " ".join(f"{g:+.2f}" for g in gaps),
                        " ".join(f"{t:.2f}" for t, _, _ in home)])
        colour = APART[apart][1] if apart else "tab:blue"
        left.plot([0] * len(foragers), [t for t, _, _ in foragers], "o", color=colour, alpha=.6)
        left.plot([1] * len(home), [t for t, _, _ in home], "o", color=colour, alpha=.6)
        right.plot([len(foragers) + (0.15 if apart else 0)] * len(gaps), gaps, "o",
                   color=colour, alpha=.6)
        if not apart:
            gaps_by_k[len(foragers)].extend(gaps)
    table.writerow([])
    table.writerow(["chance_foragers", "foragers", "mean_floor_gap"])
    for k in sorted(gaps_by_k):
        table.writerow([k, len(gaps_by_k[k]), round(mean(gaps_by_k[k]), 3)])
        right.plot([k], [mean(gaps_by_k[k])], "_", color="black", ms=30, mew=2)
    few = [g for k in gaps_by_k if k <= 2 for g in gaps_by_k[k]]
    more = [g for k in gaps_by_k if k >= 3 for g in gaps_by_k[k]]
    if few and more:
        test = mannwhitneyu(more, few, alternative="greater")
        table.writerow([])
        table.writerow(["test", "foragers_k_ge_3", "foragers_k_le_2", "p_one_sided"])
        table.writerow(["Mann-Whitney U, gaps k >= 3 greater than k <= 2", len(more), len(few),
                        round(float(test.pvalue), 5)])
    for y, label in ((0.25, "white | light grey"), (0.5, "light grey (0.5)"),
                     (0.75, "light | dark grey")):
        left.axhline(y, color="grey", lw=.6, ls=":")
        left.text(1.45, y, label, va="center", fontsize=7)
    left.set(xticks=[0, 1], xticklabels=["foragers", "robots that stay home"], xlim=(-.5, 2.2),
             ylabel="sensor threshold  -beta_I / g",
             title="a) where each robot's sensor neurons fire half way")
    right.axhline(0, color="grey", lw=.6)
    right.set(xlabel="chance foragers in the team (k)", xticks=range(1, 6),
              ylabel="floor gap (forages in A - in B)",
              title="b) which way each forager reads the floor")
    right.plot([], [], "o", color="tab:blue", label="paper's coding")
    for legend, colour in APART.values():
        right.plot([], [], "o", color=colour, label=legend)
    right.plot([], [], "_", color="black", ms=12, mew=2, label="mean, paper's coding")
    right.legend(fontsize=7, loc="upper left")
    fig.tight_layout()
    fig.savefig(figure, dpi=110)


if __name__ == "__main__":
    main(*sys.argv[1:3])
