# study_smoke: every condition and every post-evaluation test at toy sizes, for the end-to-end
# test (study -> postevaluate -> report) and a first look; about a minute on 2 cores.
# The model and the trial length are the paper's; populations, generations, t-sequences and
# the post-evaluation's E shrink, and the thresholds drop to 0 so that every test has groups.
evolution:
  generations: 4
  groups_clonal: 4
  groups_single: 4
  groups_multi: 4
  truncation: 3
  archive_best_groups: 2
  archive_last_generations: 3
  checkpoint_every: 2
evaluation:
  sequences: [ABA, BAB]
postevaluation:
  sequences_per_type: 2          # E = 4 held-out t-sequences (12 trials) instead of 80
  last_generations: 2
  homogeneous_threshold: 0.0     # every post-evaluated group qualifies for the homogeneous test
  trajectory_sequences_per_type: 1
  trajectory_every: 2
  showcase_threshold: 0.0
  homogeneous_best_shown: 50
study:
  conditions: [clonal, single, multi]
  seeds: [1, 2]
