"""One figure of held-out M_bar per generation, one line per run, from best_group_series.py CSVs.

    python docs/evolvability/series_figure.py OUT.png LABEL=SERIES.csv [LABEL=SERIES.csv ...]

Each CSV is the output of best_group_series.py for one run; LABEL names its line (runs of the
same variant share a colour, the text before the last '/').
"""

import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

out, pairs = sys.argv[1], [arg.split("=", 1) for arg in sys.argv[2:]]
variants = list(dict.fromkeys(label.rsplit("/", 1)[0] for label, _ in pairs))
colours = {v: plt.get_cmap("tab10")(i) for i, v in enumerate(variants)}
fig, ax = plt.subplots(figsize=(8, 4.5))
for label, path in pairs:
    with open(path, encoding="utf-8") as handle:
        rows = list(csv.DictReader(handle))
    variant = label.rsplit("/", 1)[0]
    ax.plot([int(r["generation"]) for r in rows], [float(r["M_bar"]) for r in rows],
            marker="o", ms=3, color=colours[variant], label=label,
            ls="-" if label.endswith("1") else "--")
ax.axhline(3.0, color="grey", lw=0.8, ls=":")
ax.set_xlabel("generation")
ax.set_ylabel("best group's M_bar, held out (120 trials)")
ax.legend(fontsize=7, ncol=2)
fig.tight_layout()
fig.savefig(out, dpi=110)
print(out)
