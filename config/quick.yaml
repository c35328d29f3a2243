# quick: a small evolution for demos and smoke tests (about 1 s per generation on 2 cores with
# the batch engine). Only population sizes, generations and bookkeeping shrink; the model, the
# trial length and the evaluation (E = 4 t-sequences of V = 3 trials) are the paper's.
evolution:
  generations: 30
  groups_clonal: 20
  groups_single: 20
  groups_multi: 12
  truncation: 12            # best 60 % of the population, as 60 of 100 in the paper
  checkpoint_every: 5
  archive_last_generations: 10
study:
  conditions: [clonal, single, multi]
  seeds: [1, 2]
