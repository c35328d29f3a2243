"""The paper's published results (Tuci & Raberin, Section 7), shown beside ours in the report."""

from __future__ import annotations

CONDITIONS = ("clonal", "single", "multi")
LABELS = {"clonal": "evo-clonal", "single": "evo-aclonal-single", "multi": "evo-aclonal-multi"}

# Table 1: median, mean and s.d. of the post-evaluated M_bar of the best group of each of the
# 20 runs per condition (2500 generations, E = 80 held-out t-sequences).
TABLE1 = {
    "clonal": {"median": 5.26, "mean": 5.02, "sd": 1.21},
    "single": {"median": 6.81, "mean": 6.58, "sd": 0.50},
    "multi": {"median": 6.45, "mean": 6.12, "sd": 0.72},
}
RUNS_PER_CONDITION = 20
GENERATIONS = 2500

# Wilcoxon rank-sum tests the paper reports (Section 7); single vs multi is not reported.
WILCOXON = {
    ("clonal", "single"): "p < 0.001",
    ("clonal", "multi"): "p < 0.01",
    ("single", "multi"): "not reported",
}

# Figure 4 (Section 7.1), the best 2000 homogeneous groups of each aclonal condition.
FIGURE4 = ("multi: all 2000 homogeneous groups score more than 70 % of 7; single: 193 of 2000 "
           "score more than 50 %, 20 (all from one run) more than 70 %")

# What Figures 5-7 show in the paper, for the report's captions.
FIGURE5 = ("single: L_bar of the best group drops to 0 from about generation 900; multi: both "
           "ends of the Pareto front keep some plasticity (L_bar > 0) throughout")
FIGURE6 = ("performance stays relatively good for most replacements and decreases moderately "
           "towards the fully homogeneous group (x = 4); the multi group does better; single "
           "struggles in Env B at x = 3-4, multi in Env B at x = 4")
FIGURE7 = ("performance does not decrease steadily with group size; each group has specific "
           "sizes where it struggles, for the aclonal groups in one environment only")
