# study_paper: the paper's study (Section 7): 3 conditions x 20 seeds x 2500 generations, the
# paper's populations and operators, and its post-evaluation (E = 80 held-out t-sequences, the
# archive of the last 1000 generations, homogeneous test above 75 % of 7, groups up to 11).
# Budget on one core of this machine: about 1.4 s per clonal/single generation and 0.85 s per
# multi generation, i.e. about 50 core-hours of evolution, and very roughly as much again for
# the post-evaluation (up to 5000 archived groups and their agents per run, 240 trials each).
# On 2 cores that is days; use more cores or a Ray cluster (`taskalloc study --ray ADDRESS`).
trial:
  robots: 5
  steps: 900
evaluation:
  sequences: [ABA, BAB, ABA, BAB]
evolution:
  generations: 2500
  groups_clonal: 100
  groups_single: 100
  groups_multi: 60
  elites: 1
  truncation: 60
  archive_last_generations: 1000
  archive_best_groups: 5
  checkpoint_every: 10
postevaluation:
  sequences_per_type: 40
  last_generations: 1000
  homogeneous_threshold: 0.75
  max_group_size: 11
  trajectory_sequences_per_type: 40
  trajectory_every: 1
  showcase_threshold: 0.8
  homogeneous_best_shown: 2000
study:
  conditions: [clonal, single, multi]
  seeds: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20]
