"""The twenty-sixth screen's figure: who of five clones goes, from this folder's CSVs.

    python docs/evolvability/screen_26/figure.py docs/evolvability/screen_26 [--clones 528 517 484]

(a) forage rate by place in the queue towards the red light when Phase 2 begins (groups of 5,
crowd_scan_clone*.csv); (b) foragers per trial by group size; (c) a lone clone's forage rate
with a still nest-mate set beside it at Phase 2 (push_test_clone*.csv); (d) the front and the
back robot's forage rates, as they are and with their places swapped at Phase 2
(swap_test_clone*.csv). Writes who_goes.png into the folder.
"""

import argparse
import csv
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

ENV_STYLE = {"A": ("-", "Env A (dark nest)"), "B": ("--", "Env B (light nest)")}


def rows(path: Path) -> list[dict]:
    with open(path, newline="") as handle:
        return list(csv.DictReader(handle))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("folder", type=Path)
    parser.add_argument("--clones", nargs="+", default=["528", "517", "484"])
    args = parser.parse_args()
    fig, ax = plt.subplots(1, 4, figsize=(17, 4))
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for i, name in enumerate(args.clones):
        c = colours[i]
        scan = rows(args.folder / f"crowd_scan_clone{name}.csv")
        for env, (style, _) in ENV_STYLE.items():
            five = next(r for r in scan if r["robots"] == "5" and r["environment"] == env)
            ax[0].plot(range(5), [float(five[f"rank_{k}"]) for k in range(5)], style, color=c,
                       marker="o", label=f"clone {name[0]}.{name[1:]}, {env}")
            sizes = [r for r in scan if r["environment"] == env]
            ax[1].plot([int(r["robots"]) for r in sizes],
                       [float(r["foragers_per_trial"]) for r in sizes], style, color=c, marker="o")
        push = rows(args.folder / f"push_test_clone{name}.csv")
        places = list(dict.fromkeys(r["place"] for r in push))
        for j, env in enumerate("AB"):
            x = np.arange(len(places)) + (i * 2 + j - len(args.clones) + 0.5) * 0.13
            ax[2].bar(x, [float(next(r["forage_rate"] for r in push
                                     if r["place"] == p and r["environment"] == env))
                          for p in places], 0.12, color=c, alpha=1.0 if env == "A" else 0.45)
        swap = rows(args.folder / f"swap_test_clone{name}.csv")
        for j, env in enumerate("AB"):
            for k, kind in enumerate(("none", "swapped")):
                r = next(r for r in swap if r["environment"] == env and r["swap"] == kind)
                x = k * 2.5 + j * 1.0 + (i - 1) * 0.25
                ax[3].bar([x], [float(r["forage_rate_was_front"])], 0.22, color=c,
                          alpha=1.0 if env == "A" else 0.45)
                ax[3].bar([x], [-float(r["forage_rate_was_back"])], 0.22, color=c,
                          alpha=1.0 if env == "A" else 0.45, hatch="//")
    ax[0].set(xlabel="place in the queue towards the red light (0: nearest)",
              ylabel="forage rate", title="(a) who goes, groups of 5", xticks=range(5))
    ax[0].legend(fontsize=7)
    ax[1].set(xlabel="robots in the group (clones)", ylabel="foragers per trial",
              title="(b) foragers by group size")
    ax[2].set(xticks=range(len(places)), xticklabels=places, ylabel="forage rate (dark: A, pale: B)",
              title="(c) lone clone, a still mate set by it")
    ax[3].axhline(0, color="k", lw=0.5)
    ax[3].set(xticks=[0.5, 3.0], xticklabels=["as they are", "places swapped"],
              ylabel="forage rate: front robot up, back robot down",
              title="(d) front and back swapped at Phase 2")
    fig.tight_layout()
    fig.savefig(args.folder / "who_goes.png", dpi=110)


if __name__ == "__main__":
    main()
