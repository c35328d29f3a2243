# paper: the settings of Tuci & Raberin, stated explicitly (Sections 3-7). They equal the
# defaults of default.yaml; this file pins them so a run records exactly what the paper used
# even if a default changes.
trial:
  robots: 5
  steps: 900
  phase1_steps: 120
  phase2_steps_range: [475, 525]
  visit_steps: 100
  max_collisions: 10
  collision_penalty_per_collision: 0.06
  nest_sectors: 6
evaluation:
  sequences: [ABA, BAB, ABA, BAB]
evolution:
  generations: 2500
  genes: 103
  groups_clonal: 100
  groups_single: 100
  groups_multi: 60
  elites: 1
  truncation: 60
  selection: rank_proportional     # "an evolutionary algorithm using linear ranking" (6.1, 6.2)
  crossover_probability: 0.3
  mutation_probability: 0.04
  mutation_sigma: 0.1
  mutation_unit: gene              # each gene with p (6.1); 6.2's 'the new genotype is mutated with probability 0.04' is the other reading
  archive_last_generations: 1000
  archive_best_groups: 5
study:
  conditions: [clonal, single, multi]
  seeds: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20]
