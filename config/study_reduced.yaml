# study_reduced: the paper's study cut down to fit in about an hour on a 2-core machine.
# The model, the populations (100 / 100 / 60 groups of 5), the operators and the evaluation
# (E = 4 t-sequences of 3 trials) are the paper's; only the number of seeds (5 instead of 20),
# the generations (150 instead of 2500) and the post-evaluated window shrink.
evolution:
  generations: 150
  checkpoint_every: 10
  archive_last_generations: 50
postevaluation:
  last_generations: 50
study:
  conditions: [clonal, single, multi]
  seeds: [1, 2, 3, 4, 5]
