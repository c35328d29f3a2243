# The evolvability experiment (`taskalloc evolvability config/evolvability.yaml --out DIR`):
# each variant is one reading of the model's silent choices (README, "Choices where the paper is
# silent"), as a config overlay on `base`; every variant runs every one of its conditions with
# every seed, at paper settings. Per run: first generation at which the running median of the
# best group's in-run M_bar reaches each threshold, and the final best group post-evaluated on
# the held-out stream (E = 2 x sequences_per_type). `--generations`, `--seeds`, `--variants`,
# `--conditions` narrow it from the command line.
base: [paper.yaml]
conditions: [single, clonal, multi]
seeds: [1, 2]
generations: 500
thresholds: [3.5, 4.5, 5.5]
running_median: 25
sequences_per_type: 40
variants:
  published:
    description: the model as first built (fitness-proportional selection, frozen robots score nothing, whole move undone, start facing the nest light)
    config: {}
  rank:
    description: linear-ranking (rank-proportional) selection among the best 60 (open point 11)
    config: {evolution: {selection: rank_proportional}}
    conditions: [single, clonal]
  rank_until_frozen:
    description: rank + frozen robots keep what they earned before freezing (open point 12)
    config:
      evolution: {selection: rank_proportional}
      trial: {frozen_robot_scores: until_frozen}
  rank_until_frozen_turn:
    description: rank_until_frozen + a blocked move still turns on the spot (open point 5)
    config:
      evolution: {selection: rank_proportional}
      trial: {frozen_robot_scores: until_frozen}
      robot: {collision_rule: undo_translation}
    conditions: [single]
  rank_until_frozen_red:
    description: rank_until_frozen + robots start facing the foraging (red) light (open point 8)
    config:
      evolution: {selection: rank_proportional}
      trial: {frozen_robot_scores: until_frozen, start_heading_towards: foraging_light}
    conditions: [single]
  rank_until_frozen_ir_linear:
    description: rank_until_frozen + IR readings fall linearly with the gap (open point 3)
    config:
      evolution: {selection: rank_proportional}
      trial: {frozen_robot_scores: until_frozen}
      sensors: {ir_falloff: linear}
    conditions: [single]
  until_frozen_reevaluate:
    description: NSGA-II re-evaluates its parents each generation + frozen robots keep what they earned
    config:
      evolution: {multi_parent_scores: reevaluate}
      trial: {frozen_robot_scores: until_frozen}
    conditions: [multi]
  rank_until_frozen_bias8:
    description: rank_until_frozen + biases (beta_I among them) in [-8, 8] instead of [-4, 4], so a high sensor gain can still be centred on the floor's two greys (open point 2)
    config:
      evolution: {selection: rank_proportional}
      trial: {frozen_robot_scores: until_frozen}
      ctrnn: {bias_range: [-8.0, 8.0]}
    conditions: [single]
  rank_until_frozen_gain5:
    description: rank_until_frozen + sensor gain in [1, 5] instead of [1, 13] (open point 2)
    config:
      evolution: {selection: rank_proportional}
      trial: {frozen_robot_scores: until_frozen}
      ctrnn: {gain_range: [1.0, 5.0]}
    conditions: [single]
