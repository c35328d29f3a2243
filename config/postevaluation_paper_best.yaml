# postevaluation_paper_best: the paper's best-group test in full (Section 7: the best 5 groups of
# each of the last 1000 generations for evo-clonal and evo-aclonal-single, all Pareto-optimal
# groups of each of the last 1000 for evo-aclonal-multi, each on E = 80 held-out t-sequences),
# with Figure 5 cut as in postevaluation_light.yaml (every 25th generation's best group). About
# 25 minutes per 2500-generation run on 2 cores (postevaluation_light.yaml: about 2.5).
postevaluation:
  last_generations: 1000
  trajectory_every: 25
