# The evolvability experiment (`taskalloc evolvability config/evolvability.yaml --out DIR`):
# each variant is one reading of the model's silent choices (README, "Choices where the paper is
# silent"), as a config overlay on `base` that names every reading it depends on, so the
# variants keep their meaning when a default changes. Every variant runs each of its
# conditions with every seed, at paper settings. Per run: the first generation at which the
# running median of the best group's in-run M_bar reaches each threshold, and the final best
# group post-evaluated on the held-out stream (E = 2 x sequences_per_type). `--generations`,
# `--seeds`, `--variants`, `--conditions` narrow it from the command line; runs grow when
# asked for more generations (the screen in docs/evolvability ran 300, the long runs 2500).
base: [paper.yaml]
conditions: [single, clonal, multi]
seeds: [1, 2]
generations: 300
thresholds: [3.5, 4.5, 5.5]
running_median: 25
sequences_per_type: 40
variants:
  published:
    description: the model as first built (fitness-proportional selection, frozen robots score nothing, gain in [1, 13])
    config:
      evolution: {selection: fitness_proportional}
      trial: {frozen_robot_scores: nothing}
      ctrnn: {gain_range: [1.0, 13.0]}
  rank:
    description: linear-ranking (rank-proportional) selection among the best 60 (open point 11)
    config:
      evolution: {selection: rank_proportional}
      trial: {frozen_robot_scores: nothing}
      ctrnn: {gain_range: [1.0, 13.0]}
    conditions: [single, clonal]
  rank_until_frozen:
    description: rank + frozen robots keep what they earned before freezing (open point 12)
    config:
      evolution: {selection: rank_proportional}
      trial: {frozen_robot_scores: until_frozen}
      ctrnn: {gain_range: [1.0, 13.0]}
  rank_until_frozen_gain8:
    description: rank_until_frozen + sensor gain in [1, 8] instead of [1, 13]; with beta_I >= -4 the corner that evolution drives the sensor neurons to (highest gain, lowest bias) then still separates the floor's three readings (white 0.02, light grey 0.5, dark grey 0.98) (open point 2). These are the new defaults.
    config:
      evolution: {selection: rank_proportional}
      trial: {frozen_robot_scores: until_frozen}
      ctrnn: {gain_range: [1.0, 8.0]}
  rank_until_frozen_gain8_reevaluate:
    description: the new defaults + NSGA-II re-evaluates its parents every generation (open point 13)
    config:
      evolution: {selection: rank_proportional, multi_parent_scores: reevaluate}
      trial: {frozen_robot_scores: until_frozen}
      ctrnn: {gain_range: [1.0, 8.0]}
    conditions: [multi]
  rank_until_frozen_turn:
    description: rank_until_frozen + a blocked move still turns on the spot (open point 5)
    config:
      evolution: {selection: rank_proportional}
      trial: {frozen_robot_scores: until_frozen}
      robot: {collision_rule: undo_translation}
      ctrnn: {gain_range: [1.0, 13.0]}
    conditions: [single]
  rank_until_frozen_red:
    description: rank_until_frozen + robots start facing the foraging (red) light (open point 8)
    config:
      evolution: {selection: rank_proportional}
      trial: {frozen_robot_scores: until_frozen, start_heading_towards: foraging_light}
      ctrnn: {gain_range: [1.0, 13.0]}
    conditions: [single]
  rank_until_frozen_ir_linear:
    description: rank_until_frozen + IR readings fall linearly with the gap (open point 3)
    config:
      evolution: {selection: rank_proportional}
      trial: {frozen_robot_scores: until_frozen}
      sensors: {ir_falloff: linear}
      ctrnn: {gain_range: [1.0, 13.0]}
    conditions: [single]
  rank_until_frozen_bias8:
    description: rank_until_frozen + biases (beta_I among them) in [-8, 8] instead of [-4, 4] (open point 2)
    config:
      evolution: {selection: rank_proportional}
      trial: {frozen_robot_scores: until_frozen}
      ctrnn: {bias_range: [-8.0, 8.0], gain_range: [1.0, 13.0]}
    conditions: [single]
  rank_until_frozen_weights8:
    description: rank_until_frozen + connection weights in [-8, 8] instead of [-4, 4] (a neuron can then be bistable, w > 4) (open point 2)
    config:
      evolution: {selection: rank_proportional}
      trial: {frozen_robot_scores: until_frozen}
      ctrnn: {weight_range: [-8.0, 8.0], gain_range: [1.0, 13.0]}
    conditions: [single]
  rank_until_frozen_gain8_wide8:
    description: the new defaults + connection weights and biases in [-8, 8] instead of [-4, 4]. With weights of at most 4 a neuron's slope (at most w/4) caps every layer's gain at 1, so a small floor contrast cannot be amplified into a choice of task and no neuron can be bistable; biases of 8 keep the wider sums in the sigmoid's sensitive range (open point 2)
    config:
      evolution: {selection: rank_proportional}
      trial: {frozen_robot_scores: until_frozen}
      ctrnn: {gain_range: [1.0, 8.0], weight_range: [-8.0, 8.0], bias_range: [-8.0, 8.0]}
    conditions: [single, multi]
