# The evolvability experiment (`taskalloc evolvability config/evolvability.yaml --out DIR`):
# each variant is one reading of the model's silent choices (README, "Choices where the paper is
# silent"), as a config overlay on `base` that names every reading it depends on, so the
# variants keep their meaning when a default changes. Every variant runs each of its
# conditions with every seed, at paper settings. Per run: the first generation at which the
# running median of the best group's in-run M_bar reaches each threshold, and the final best
# group post-evaluated on the held-out stream (E = 2 x sequences_per_type). `--generations`,
# `--seeds`, `--variants`, `--conditions` narrow it from the command line; runs grow when
# asked for more generations (the screen in docs/evolvability ran 300, the long runs 2500).
# "The defaults" in a description are those of its screen's time: the variants made before the
# fifteenth screen name sensors.ir_peak 1.0 and ir_noise 0.05, the defaults until then.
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
      sensors: {ir_peak: 1.0, ir_noise: 0.05}
      evolution: {selection: fitness_proportional}
      trial: {frozen_robot_scores: nothing}
      ctrnn: {gain_range: [1.0, 13.0]}
  rank:
    description: linear-ranking (rank-proportional) selection among the best 60 (open point 11)
    config:
      sensors: {ir_peak: 1.0, ir_noise: 0.05}
      evolution: {selection: rank_proportional}
      trial: {frozen_robot_scores: nothing}
      ctrnn: {gain_range: [1.0, 13.0]}
    conditions: [single, clonal]
  rank_until_frozen:
    description: rank + frozen robots keep what they earned before freezing (open point 12)
    config:
      sensors: {ir_peak: 1.0, ir_noise: 0.05}
      evolution: {selection: rank_proportional}
      trial: {frozen_robot_scores: until_frozen}
      ctrnn: {gain_range: [1.0, 13.0]}
  rank_until_frozen_gain8:
    description: rank_until_frozen + sensor gain in [1, 8] instead of [1, 13]; with beta_I >= -4 the corner that evolution drives the sensor neurons to (highest gain, lowest bias) then still separates the floor's three readings (white 0.02, light grey 0.5, dark grey 0.98) (open point 2). These were the defaults from the second to the fourteenth screen (with NSGA-II's parents re-evaluated from the eleventh).
    config:
      sensors: {ir_peak: 1.0, ir_noise: 0.05}
      evolution: {selection: rank_proportional}
      trial: {frozen_robot_scores: until_frozen}
      ctrnn: {gain_range: [1.0, 8.0]}
  rank_until_frozen_gain8_reevaluate:
    description: the new defaults + NSGA-II re-evaluates its parents every generation (open point 13)
    config:
      sensors: {ir_peak: 1.0, ir_noise: 0.05}
      evolution: {selection: rank_proportional, multi_parent_scores: reevaluate}
      trial: {frozen_robot_scores: until_frozen}
      ctrnn: {gain_range: [1.0, 8.0]}
    conditions: [multi]
  rank_until_frozen_turn:
    description: rank_until_frozen + a blocked move still turns on the spot (open point 5)
    config:
      sensors: {ir_peak: 1.0, ir_noise: 0.05}
      evolution: {selection: rank_proportional}
      trial: {frozen_robot_scores: until_frozen}
      robot: {collision_rule: undo_translation}
      ctrnn: {gain_range: [1.0, 13.0]}
    conditions: [single]
  rank_until_frozen_red:
    description: rank_until_frozen + robots start facing the foraging (red) light (open point 8)
    config:
      sensors: {ir_peak: 1.0, ir_noise: 0.05}
      evolution: {selection: rank_proportional}
      trial: {frozen_robot_scores: until_frozen, start_heading_towards: foraging_light}
      ctrnn: {gain_range: [1.0, 13.0]}
    conditions: [single]
  rank_until_frozen_ir_linear:
    description: rank_until_frozen + IR readings fall linearly with the gap (open point 3)
    config:
      evolution: {selection: rank_proportional}
      trial: {frozen_robot_scores: until_frozen}
      sensors: {ir_falloff: linear, ir_peak: 1.0, ir_noise: 0.05}
      ctrnn: {gain_range: [1.0, 13.0]}
    conditions: [single]
  rank_until_frozen_bias8:
    description: rank_until_frozen + biases (beta_I among them) in [-8, 8] instead of [-4, 4] (open point 2)
    config:
      sensors: {ir_peak: 1.0, ir_noise: 0.05}
      evolution: {selection: rank_proportional}
      trial: {frozen_robot_scores: until_frozen}
      ctrnn: {bias_range: [-8.0, 8.0], gain_range: [1.0, 13.0]}
    conditions: [single]
  rank_until_frozen_weights8:
    description: rank_until_frozen + connection weights in [-8, 8] instead of [-4, 4] (a neuron can then be bistable, w > 4) (open point 2)
    config:
      sensors: {ir_peak: 1.0, ir_noise: 0.05}
      evolution: {selection: rank_proportional}
      trial: {frozen_robot_scores: until_frozen}
      ctrnn: {weight_range: [-8.0, 8.0], gain_range: [1.0, 13.0]}
    conditions: [single]
  rank_until_frozen_gain8_wide8:
    description: the new defaults + connection weights and biases in [-8, 8] instead of [-4, 4]. With weights of at most 4 a neuron's slope (at most w/4) caps every layer's gain at 1, so a small floor contrast cannot be amplified into a choice of task and no neuron can be bistable; biases of 8 keep the wider sums in the sigmoid's sensitive range (open point 2)
    config:
      sensors: {ir_peak: 1.0, ir_noise: 0.05}
      evolution: {selection: rank_proportional}
      trial: {frozen_robot_scores: until_frozen}
      ctrnn: {gain_range: [1.0, 8.0], weight_range: [-8.0, 8.0], bias_range: [-8.0, 8.0]}
    conditions: [single, multi]
  rank_until_frozen_gain8_rest_free:
    description: the new defaults + a correct allocation needs the majority on the priority task and at least one robot on the other, the rest may do neither (open point 6)
    config:
      sensors: {ir_peak: 1.0, ir_noise: 0.05}
      evolution: {selection: rank_proportional}
      trial: {frozen_robot_scores: until_frozen, allocation_rule: majority_with_minority_rest_free}
      ctrnn: {gain_range: [1.0, 8.0]}
    conditions: [single]
  rank_until_frozen_gain5:
    description: rank_until_frozen + sensor gain in [1, 5]; at the beta_I of about -2 that evolved foragers hold (the camera needs it) the floor neuron then still separates light grey (0.62) from dark grey (0.95) (open point 2)
    config:
      sensors: {ir_peak: 1.0, ir_noise: 0.05}
      evolution: {selection: rank_proportional}
      trial: {frozen_robot_scores: until_frozen}
      ctrnn: {gain_range: [1.0, 5.0]}
    conditions: [single]
  rank_until_frozen_gain8_floor_b025:
    description: "diagnostic, not the paper: the new defaults with Env B's nest floor read as 0.25 instead of 0.5, so at the beta_I of about -2 that evolved robots hold the floor neuron separates the two greys (0.5 against 1.0); tests whether the floor's contrast at the sensor neuron is what keeps robots from reading the environment"
    config:
      sensors: {ir_peak: 1.0, ir_noise: 0.05}
      evolution: {selection: rank_proportional}
      trial: {frozen_robot_scores: until_frozen}
      ctrnn: {gain_range: [1.0, 8.0]}
      world: {nest_floor_env_b: 0.25}
    conditions: [single]
  rank_until_frozen_gain8_turn:
    description: the new defaults + a blocked move still turns on the spot (collision_rule undo_translation, open point 5)
    config:
      sensors: {ir_peak: 1.0, ir_noise: 0.05}
      evolution: {selection: rank_proportional}
      trial: {frozen_robot_scores: until_frozen}
      robot: {collision_rule: undo_translation}
      ctrnn: {gain_range: [1.0, 8.0]}
    conditions: [single, clonal]
  rank_until_frozen_gain8_ir_noise01:
    description: the new defaults + IR noise of +/- 0.01 instead of +/- 0.05, so that the IR signal outweighs the noise out to a 4.5 cm gap instead of 3.9 cm, of the 5 cm range (open point 4)
    config:
      evolution: {selection: rank_proportional}
      trial: {frozen_robot_scores: until_frozen}
      sensors: {ir_noise: 0.01, ir_peak: 1.0}
      ctrnn: {gain_range: [1.0, 8.0]}
    conditions: [single, clonal]
  rank_until_frozen_gain8_e8:
    description: "diagnostic (not the paper's E = 4): the new defaults, each group evaluated on 8 t-sequences (24 trials) instead of 4, so the in-run M_bar's noise falls by 1/sqrt(2); does selection noise lose what evolution finds? Twice the evaluations per generation."
    config:
      sensors: {ir_peak: 1.0, ir_noise: 0.05}
      evolution: {selection: rank_proportional}
      trial: {frozen_robot_scores: until_frozen}
      ctrnn: {gain_range: [1.0, 8.0]}
      evaluation: {sequences: [ABA, BAB, ABA, BAB, ABA, BAB, ABA, BAB]}
    conditions: [single]
  rank_until_frozen_gain8_floor_b025_e8:
    description: "two diagnostics together, not the paper: Env B's nest floor read as 0.25 (a floor the sensor neuron can tell apart) and 8 t-sequences per evaluation (less selection noise); if evolution then keeps a floor reader and passes the fixed division of labour's ceiling (about 4.5), contrast and noise are what the faithful runs lack"
    config:
      sensors: {ir_peak: 1.0, ir_noise: 0.05}
      evolution: {selection: rank_proportional}
      trial: {frozen_robot_scores: until_frozen}
      ctrnn: {gain_range: [1.0, 8.0]}
      world: {nest_floor_env_b: 0.25}
      evaluation: {sequences: [ABA, BAB, ABA, BAB, ABA, BAB, ABA, BAB]}
    conditions: [single]
  rank_until_frozen_gain8_elites5:
    description: "not the paper's single elite: the new defaults with the best 5 groups kept unchanged each generation (evolution.elites 5), so that a team found once survives a generation in which luck puts it below the top instead of being lost; everything else as published. Same evaluations per generation."
    config:
      sensors: {ir_peak: 1.0, ir_noise: 0.05}
      evolution: {selection: rank_proportional, elites: 5}
      trial: {frozen_robot_scores: until_frozen}
      ctrnn: {gain_range: [1.0, 8.0]}
    conditions: [single]
  rank_until_frozen_gain8_red:
    description: "the new defaults + robots start facing the foraging (red) light (open point 8); a robot that has not turned in Phase 1 then sees the red light when it comes on if its start heading is within the camera's 15 degrees (about 2 of 5 robots), a cue that can make clones differ. Measured (fourteenth screen, seed 1, stopped for time): evo-aclonal-single leaves home at generation 917 and scores 3.82 at 1470, evo-aclonal-multi 4.08 at 1330, env-blind chance foragers in both"
    config:
      sensors: {ir_peak: 1.0, ir_noise: 0.05}
      evolution: {selection: rank_proportional, multi_parent_scores: reevaluate}
      trial: {frozen_robot_scores: until_frozen, start_heading_towards: foraging_light}
      ctrnn: {gain_range: [1.0, 8.0]}
    conditions: [single, clonal, multi]
  rank_until_frozen_gain8_ir_linear:
    description: the new defaults + IR falling linearly with the gap, (1 - d/5 cm) instead of (1 - d/5 cm)^2, so an IR neuron reads 0.6 instead of 0.36 at a 2 cm gap (open point 3); tests whether the forager's need to feel nest-mates is what holds beta_I high and saturates its floor neuron
    config:
      evolution: {selection: rank_proportional}
      trial: {frozen_robot_scores: until_frozen}
      sensors: {ir_falloff: linear, ir_peak: 1.0, ir_noise: 0.05}
      ctrnn: {gain_range: [1.0, 8.0]}
    conditions: [single, clonal]
  rank_until_frozen_gain8_all_by_floor:
    description: "diagnostic, not the paper's task: the new defaults scored by allocation_rule diagnostic_all_by_floor (every robot must forage in Env A and patrol in Env B), so that no robot needs its nest-mates to do otherwise; can evolution make a robot read the floor at all in this model (sensors, gene ranges, network), with the group task out of the way?"
    config:
      sensors: {ir_peak: 1.0, ir_noise: 0.05}
      evolution: {selection: rank_proportional}
      trial: {frozen_robot_scores: until_frozen, allocation_rule: diagnostic_all_by_floor}
      ctrnn: {gain_range: [1.0, 8.0]}
    conditions: [clonal, single]
  rank_until_frozen_gain8_all_by_floor_b025:
    description: "two diagnostics together, not the paper: allocation_rule diagnostic_all_by_floor (every robot must forage in Env A and patrol in Env B) with Env B's nest floor read as 0.25, a floor the sensor neuron can tell apart; if clones then learn the floor where they do not at 0.5, the floor's contrast is what stops a robot from reading the environment"
    config:
      sensors: {ir_peak: 1.0, ir_noise: 0.05}
      evolution: {selection: rank_proportional}
      trial: {frozen_robot_scores: until_frozen, allocation_rule: diagnostic_all_by_floor}
      ctrnn: {gain_range: [1.0, 8.0]}
      world: {nest_floor_env_b: 0.25}
    conditions: [clonal]
  rank_until_frozen_gain5_ir_linear:
    description: "sensor gain in [1, 5] and IR falling linearly with the gap (open points 2 and 3 together): Eq. 1's one gain and one bias then leave all three senses a contrast at the same (g, beta_I), about (5, -2.5): the floor neuron reads 0.5 on light grey against 0.92 on dark grey, an IR neuron 0.56 against 0.08 at a 2 cm gap, the camera 0.92 against 0.08; with gain 8 and the quadratic IR no shared beta_I serves both the IR (best near -1.3) and the floor (best near -6)"
    config:
      evolution: {selection: rank_proportional}
      trial: {frozen_robot_scores: until_frozen}
      sensors: {ir_falloff: linear, ir_peak: 1.0, ir_noise: 0.05}
      ctrnn: {gain_range: [1.0, 5.0]}
    conditions: [single, clonal]
  rank_until_frozen_gain5_ir_range8:
    description: "sensor gain in [1, 5] and an IR range of 8 cm instead of 5 (open points 2 and 3 together): quadratic IR reads 0.56 instead of 0.36 at a 2 cm gap, so the IR and the floor have a contrast at the same (g, beta_I)"
    config:
      evolution: {selection: rank_proportional}
      trial: {frozen_robot_scores: until_frozen}
      sensors: {ir_range_cm: 8.0, ir_peak: 1.0, ir_noise: 0.05}
      ctrnn: {gain_range: [1.0, 5.0]}
    conditions: [single, clonal]
  rank_until_frozen_gain5_wide8:
    description: "sensor gain in [1, 5] with connection weights and biases in [-8, 8] (open point 2): a bias near -0.75 g (-3.75 at g = 5), where the floor neuron tells the greys apart best (light grey 0.22 against dark grey 0.78 at g = 5), is in range for every gain, and weights of 8 let a network amplify a small contrast (a neuron's slope reaches 2) or hold a choice (bistable neurons)"
    config:
      sensors: {ir_peak: 1.0, ir_noise: 0.05}
      evolution: {selection: rank_proportional}
      trial: {frozen_robot_scores: until_frozen}
      ctrnn: {gain_range: [1.0, 5.0], weight_range: [-8.0, 8.0], bias_range: [-8.0, 8.0]}
    conditions: [single, clonal]
  rank_until_frozen_gain8_floor_swapped:
    description: "diagnostic, not the paper: the new defaults with the two nest greys swapped (Env A light grey 0.5, Env B dark grey 1.0), so that the majority forages on the lighter floor. A robot that reads the paper's floors the right way without memory must answer the floor non-monotonically (go on white and dark, stay on light grey); the wrong way, or any reading under this swap, is monotone (a single threshold). Tests whether monotonicity is what keeps evolution from the right reading"
    config:
      sensors: {ir_peak: 1.0, ir_noise: 0.05}
      evolution: {selection: rank_proportional}
      trial: {frozen_robot_scores: until_frozen}
      ctrnn: {gain_range: [1.0, 8.0]}
      world: {nest_floor_env_a: 0.5, nest_floor_env_b: 1.0}
    conditions: [single, clonal, multi]
  rank_until_frozen_gain8_reevaluate_floor_swapped:
    description: "diagnostic, not the paper: rank_until_frozen_gain8_floor_swapped with NSGA-II re-evaluating its parents every generation (evolution.multi_parent_scores reevaluate). Under the swapped greys evo-aclonal-single finds floor readers, but evo-aclonal-multi as published keeps lucky groups on its front (tenth screen: 8 distinct groups in the last 100 generations, in-run 4.47, held-out 3.11); tests whether re-evaluated parents let multi find them too"
    config:
      sensors: {ir_peak: 1.0, ir_noise: 0.05}
      evolution: {selection: rank_proportional, multi_parent_scores: reevaluate}
      trial: {frozen_robot_scores: until_frozen}
      ctrnn: {gain_range: [1.0, 8.0]}
      world: {nest_floor_env_a: 0.5, nest_floor_env_b: 1.0}
    conditions: [multi]
  rank_until_frozen_gain5_wide8_floor_swapped:
    description: "diagnostic, not the paper: rank_until_frozen_gain5_wide8 (whose robots read the paper's floors the wrong way) with the two nest greys swapped, as rank_until_frozen_gain8_floor_swapped"
    config:
      sensors: {ir_peak: 1.0, ir_noise: 0.05}
      evolution: {selection: rank_proportional}
      trial: {frozen_robot_scores: until_frozen}
      ctrnn: {gain_range: [1.0, 5.0], weight_range: [-8.0, 8.0], bias_range: [-8.0, 8.0]}
      world: {nest_floor_env_a: 0.5, nest_floor_env_b: 1.0}
    conditions: [single, clonal]
  rank_until_frozen_gain8_no_collision_cost:
    description: "diagnostic, not the paper: the new defaults with collisions free (P stays 1, no early end for collisions). The clone climb of the sixth screen found clone groups that forage by chance (each robot in about a third of trials) but bump into each other 2.5-3.5 times a trial (P about 0.8); tests whether the cost of contacts is what keeps evo-clonal home"
    config:
      sensors: {ir_peak: 1.0, ir_noise: 0.05}
      evolution: {selection: rank_proportional}
      trial: {frozen_robot_scores: until_frozen, collision_penalty_per_collision: 0.0, max_collisions: 100000}
      ctrnn: {gain_range: [1.0, 8.0]}
    conditions: [single, clonal, multi]
  rank_until_frozen_gain8_ir_peak2:
    description: "the new defaults + an IR response twice as strong, saturating close up (sensors.ir_peak 2: 1.0 up to a 1.5 cm gap on a sensor's axis, 0.72 at 2 cm, 0.32 at 3 cm; open point 3), as Evorobot's sampled tables are. The sixth screen: with collisions free, evo-aclonal-single lowers beta_I to -3..-4 (IR no longer needed) and its robots read the floor; with the defaults' weak IR, avoiding contacts needs beta_I near -2.3, where the floor neuron reads 0.84 in Env B against 0.997 in Env A"
    config:
      evolution: {selection: rank_proportional}
      trial: {frozen_robot_scores: until_frozen}
      ctrnn: {gain_range: [1.0, 8.0]}
      sensors: {ir_peak: 2.0, ir_noise: 0.05}
    conditions: [single, clonal, multi]
  rank_until_frozen_gain8_reevaluate_ir_peak2:
    description: "the defaults (NSGA-II's parents re-evaluated, eleventh screen) + the IR response twice as strong (sensors.ir_peak 2, open point 3). Twelfth screen: taken to 2500 generations, where the sixth screen had stopped it at 600. The hypothesis: with a neighbour at a 2 cm gap reading 0.72 instead of 0.36, a robot could see it at a lower gain or sensor bias, where the floor neuron tells the greys apart. Measured: the foragers kept g 6.7-8 and beta_I -1.8 to -2.7 (floor neuron 0.71-0.90 on light grey against 0.99 on dark); best-group tests multi 4.44 / 4.22 (seeds 1, 2), single 4.09 (seed 1)"
    config:
      evolution: {selection: rank_proportional, multi_parent_scores: reevaluate}
      trial: {frozen_robot_scores: until_frozen}
      ctrnn: {gain_range: [1.0, 8.0]}
      sensors: {ir_peak: 2.0, ir_noise: 0.05}
    conditions: [single, multi]
  rank_until_frozen_gain8_start_outer:
    description: "the new defaults + robots start at 50-90 % of the nest radius in their sectors instead of 20-80 % (trial.start_radius_fraction; the paper: 'randomly placed within an area corresponding to a sector of the nest'), so that fewer start within reach of a nest-mate. The sixth screen: 2.92 of a chance-foraging clone group's 3.17 collisions per trial happen in the nest in Phase 1"
    config:
      sensors: {ir_peak: 1.0, ir_noise: 0.05}
      evolution: {selection: rank_proportional}
      trial: {frozen_robot_scores: until_frozen, start_radius_fraction: [0.5, 0.9]}
      ctrnn: {gain_range: [1.0, 8.0]}
    conditions: [single, clonal]
  rank_until_frozen_gain8_no_collision_cost_e8:
    description: "diagnostic, not the paper: rank_until_frozen_gain8_no_collision_cost with 8 t-sequences (24 trials) per evaluation instead of 4. There the robots forage by chance and start to read the floor, but the generation's best in-run M_bar (5.01 at 1500) is mostly luck (held-out 3.41); tests whether selection noise is what stops the chance route"
    config:
      sensors: {ir_peak: 1.0, ir_noise: 0.05}
      evolution: {selection: rank_proportional}
      trial: {frozen_robot_scores: until_frozen, collision_penalty_per_collision: 0.0, max_collisions: 100000}
      ctrnn: {gain_range: [1.0, 8.0]}
      evaluation: {sequences: [ABA, BAB, ABA, BAB, ABA, BAB, ABA, BAB]}
    conditions: [single]
  rank_until_frozen_gain8_half_collision_cost:
    description: "diagnostic, not the paper: the new defaults with each collision costing half (P = 1 - 0.03 c, the trial still ends after 10). Between the defaults and rank_until_frozen_gain8_no_collision_cost, whose robots read the floor: how much of the contacts' cost keeps them from it"
    config:
      sensors: {ir_peak: 1.0, ir_noise: 0.05}
      evolution: {selection: rank_proportional}
      trial: {frozen_robot_scores: until_frozen, collision_penalty_per_collision: 0.03}
      ctrnn: {gain_range: [1.0, 8.0]}
    conditions: [single]
  rank_until_frozen_gain8_per_group:
    description: "the new defaults + evo-aclonal-single and -multi breed each new group from two groups selected once for it (evolution.team_formation per_group; Section 6.2's 'this process is repeated to form the new groups' read per group), so a new team is a resample of one good team's members instead of five draws from five teams. The fifth screen: a team that reads the floor does not survive recomposition, and kept whole it reaches 5.2-5.35"
    config:
      sensors: {ir_peak: 1.0, ir_noise: 0.05}
      evolution: {selection: rank_proportional, team_formation: per_group}
      trial: {frozen_robot_scores: until_frozen}
      ctrnn: {gain_range: [1.0, 8.0]}
    conditions: [single, multi]
  rank_until_frozen_gain8_kept_teams:
    description: "diagnostic, not the paper: the new defaults with teams inherited whole in evo-aclonal-single and -multi (evolution.team_formation kept_teams: member r of a new group from member r of a chosen group, crossed with member r of a second). Seeded with a floor reader's team it kept the reader (fifth screen); tests whether, unseeded, team-level inheritance finds groups that allocate"
    config:
      sensors: {ir_peak: 1.0, ir_noise: 0.05}
      evolution: {selection: rank_proportional, team_formation: kept_teams}
      trial: {frozen_robot_scores: until_frozen}
      ctrnn: {gain_range: [1.0, 8.0]}
    conditions: [single, multi]
  rank_until_frozen_gain5_wide8_ir_peak2_turn:
    description: "eighth screen, every contact lever at once in faithful readings: sensor gain in [1, 5] with weights and biases in [-8, 8] (open point 2: beta_I near -0.75 g, where the floor neuron tells the greys apart, is in range for every gain), an IR response twice as strong (sensors.ir_peak 2, open point 3: Evorobot's sampled tables are strong close up, so IR still registers at that beta_I: 0.46 at a 2 cm gap for g = 5, beta_I = -3.75) and a blocked move that still turns (open point 5), so that avoiding nest-mates no longer needs the low sensor threshold that saturates the floor (sixth screen)"
    config:
      evolution: {selection: rank_proportional}
      trial: {frozen_robot_scores: until_frozen}
      robot: {collision_rule: undo_translation}
      sensors: {ir_peak: 2.0, ir_noise: 0.05}
      ctrnn: {gain_range: [1.0, 5.0], weight_range: [-8.0, 8.0], bias_range: [-8.0, 8.0]}
    conditions: [single, multi, clonal]
  rank_until_frozen_gain8_foragers_excused:
    description: "diagnostic, not the paper: the new defaults with a forager counted as in the nest for all of Phase 3 (trial.forager_phase3 diagnostic_excused). Evolved foragers wait at the red light until Phase 3 and are home for 45 % of it, a cost of 0.22 of M_ev each, so a second forager gains less in Env A (+0.4 of U) than it costs in both environments and evolution leaves the team in which one floor reader would make Env A right (seventh screen). Tests whether, with the way back free, evolution keeps two foragers and finds the reader"
    config:
      sensors: {ir_peak: 1.0, ir_noise: 0.05}
      evolution: {selection: rank_proportional}
      trial: {frozen_robot_scores: until_frozen, forager_phase3: diagnostic_excused}
      ctrnn: {gain_range: [1.0, 8.0]}
    conditions: [single, multi]
  rank_until_frozen_gain8_foragers_excused_kept_teams:
    description: "two diagnostics together, not the paper: a forager's way back free (trial.forager_phase3 diagnostic_excused) and teams inherited whole (evolution.team_formation kept_teams), the two obstacles the fifth to eighth screens found between the evolved one-forager team and a team that allocates (a second forager costs more than it adds; recomposition loses a reader's team). Tests whether with both out of the way evolution finds the floor reader"
    config:
      sensors: {ir_peak: 1.0, ir_noise: 0.05}
      evolution: {selection: rank_proportional, team_formation: kept_teams}
      trial: {frozen_robot_scores: until_frozen, forager_phase3: diagnostic_excused}
      ctrnn: {gain_range: [1.0, 8.0]}
    conditions: [single, multi]
  rank_until_frozen_gain8_foragers_excused_floor_swapped:
    description: "two diagnostics together, not the paper: a forager's way back free (trial.forager_phase3 diagnostic_excused) and the nest greys swapped (Env A light grey 0.5, Env B dark grey 1.0). With the way back free, evo-aclonal-single's robots read the floor, the wrong way (each forages more on light grey; eighth screen): a robot whose urge to leave falls as the floor reading rises (white outside, where a forager must keep going, reads lowest) forages more on light grey than on dark, whichever environment that is. Swapped, that reading is the right one; tests whether it then allocates"
    config:
      sensors: {ir_peak: 1.0, ir_noise: 0.05}
      evolution: {selection: rank_proportional}
      trial: {frozen_robot_scores: until_frozen, forager_phase3: diagnostic_excused}
      ctrnn: {gain_range: [1.0, 8.0]}
      world: {nest_floor_env_a: 0.5, nest_floor_env_b: 1.0}
    conditions: [single]
  rank_until_frozen_gain8_wide8_tau100:
    description: "the new defaults + a network that can remember the nest's floor after leaving it: weights and biases in [-8, 8] (a neuron with a self-weight above 4 is bistable, a latch; with [-4, 4] none can be) and time constants up to 100 s (tau = 10^(-1 + 3 gene), the longest 5x the default's 20 s), both open point 2. With such memory the right reading can be monotone (forage when the remembered floor is dark), where without it a robot must go on white and dark grey and stay on light grey (eighth screen)"
    config:
      sensors: {ir_peak: 1.0, ir_noise: 0.05}
      evolution: {selection: rank_proportional}
      trial: {frozen_robot_scores: until_frozen}
      ctrnn: {gain_range: [1.0, 8.0], weight_range: [-8.0, 8.0], bias_range: [-8.0, 8.0], tau_exponent_range: [-1.0, 2.0]}
    conditions: [single]
  rank_until_frozen_gain8_weights8:
    description: "the new defaults + connection weights in [-8, 8], biases (beta_I among them) kept in [-4, 4] (open point 2). Thirteenth screen. The hypothesis: in the paper's coding a right-way reader must go on dark grey and on white and stay on light grey, or commit once it has left; with weights of at most 4 no neuron and no pair of neurons can be bistable, so nothing can latch the nest's floor, and rank_until_frozen_gain8_wide8 widened the biases too, which moves where the floor neuron saturates. This widens the weights alone. Measured (evo-aclonal-single seed 1, 2500 generations): best-group test 4.15 against the defaults' 4.45, chance foragers; every robot evolved a latch (self-weight 7.7-8) but beta_I rose to -0.85..-1.9, so the floor neuron reads 0.89-0.96 on light grey against 1.00 on dark: no floor reader"
    config:
      sensors: {ir_peak: 1.0, ir_noise: 0.05}
      evolution: {selection: rank_proportional, multi_parent_scores: reevaluate}
      trial: {frozen_robot_scores: until_frozen}
      ctrnn: {gain_range: [1.0, 8.0], weight_range: [-8.0, 8.0]}
    conditions: [single, multi]
  rank_until_frozen_gain8_tau100:
    description: "the new defaults + time constants up to 100 s (tau = 10^(-1 + 3 gene), the longest 5x the default's 20 s; open point 2), weights and biases as the defaults. Thirteenth screen. The hypothesis: at beta_I near -2 the floor neuron's step from dark grey to white is 7.5 times its step from dark to light grey, so a leaky memory of the dark nest floor falls to the light-grey level within 0.07 tau of leaving (1.4 s at 20 s; 7 s at 100 s, enough to cross the 25-45 cm to the foraging site), while it must still settle on the nest's grey in the 12 s of Phase 1 and what a robot waits of Phase 2: longer time constants give that trade-off room. Measured (seed 1, 2500 generations): best-group tests evo-aclonal-single 4.22 against the defaults' 4.45, evo-aclonal-multi 4.00 against 3.89; the chance foragers' slow floor-fed neurons (tau 32-100 s) remember the nest, not its grey: no floor reader"
    config:
      sensors: {ir_peak: 1.0, ir_noise: 0.05}
      evolution: {selection: rank_proportional, multi_parent_scores: reevaluate}
      trial: {frozen_robot_scores: until_frozen}
      ctrnn: {gain_range: [1.0, 8.0], tau_exponent_range: [-1.0, 2.0]}
    conditions: [single, multi]
  rank_until_frozen_gain8_ir_peak2_noise10:
    description: "the defaults since the fifteenth screen; before it, the defaults + the IR response twice as strong (sensors.ir_peak 2, open point 3) and IR noise +/-0.10 instead of +/-0.05 (open point 4): strong but noisy IR, as a real e-puck's. Fourteenth screen. The hypothesis: evolved robots set their IR threshold (-beta_I / g) a few noise widths above the noise, not at a distance: with the defaults' noise it sits at readings 0.2-0.35 whatever the IR's strength (beta_I -1.8 to -2.7 at g 6.7-8, also with ir_peak 2), where one beta_I for all sensor neurons saturates the floor neuron on light grey; with twice the noise the threshold should move to about 0.5, beta_I towards -g/2, where the floor neuron reads light grey mid-range (0.5 at g 8, beta_I -4), as in the sixth screen's collision-free runs, the only unseeded runs whose robots read the floor the right way. Measured (evo-aclonal-multi seed 1, 2500 generations): best-group test 5.14 (5.10 on 1920 held-out trials it was not picked on), the first run of the paper's coding above 5.0; three robots read the floor the right way (about 70 % of Env A trials, 20 % of Env B) with thresholds 0.42"
    config:
      evolution: {selection: rank_proportional, multi_parent_scores: reevaluate}
      trial: {frozen_robot_scores: until_frozen}
      ctrnn: {gain_range: [1.0, 8.0]}
      sensors: {ir_peak: 2.0, ir_noise: 0.10}
    conditions: [single, clonal, multi]
  rank_until_frozen_gain8_ir_peak2_noise15:
    description: "as rank_until_frozen_gain8_ir_peak2_noise10 with IR noise +/-0.15 (open point 4): the same hypothesis, one dose further. Measured (evo-aclonal-multi seed 1, 2500 generations): best-group test 4.40, three chance foragers with thresholds 0.30, no floor reader"
    config:
      evolution: {selection: rank_proportional, multi_parent_scores: reevaluate}
      trial: {frozen_robot_scores: until_frozen}
      ctrnn: {gain_range: [1.0, 8.0]}
      sensors: {ir_peak: 2.0, ir_noise: 0.15}
    conditions: [single, multi]
  rank_until_frozen_gain8_ir_peak2_noise10_elites50:
    description: "diagnostic, not the paper (Section 6.2 keeps one elite group): the defaults with the best 50 of evo-aclonal-single's 100 groups kept whole each generation (and re-evaluated on the new trial seeds, as every group is), the others bred as written. Sixteenth screen. The hypothesis: what lets evo-aclonal-multi find and keep floor readers and not single is NSGA-II's survival of the best half of parents and offspring, which keeps a reader's team whole while its recomposed offspring fail (fifth screen: recomposition loses a reader within 20 generations with one or five elites). Measured: from generation 0 (seed 1) it never leaves home (best in-run M_bar 3.0 in all 1500 generations; stopped there); run on from evo-aclonal-multi seed 1's final population it keeps two or three readers in its best group, 5.56 and 5.35 held-out at generation 199 (seeds 1 and 2), where the paper's single loses them (3.34 and 3.48; screen_16/seeded_population.csv)"
    config:
      evolution: {selection: rank_proportional, multi_parent_scores: reevaluate, elites: 50}
      trial: {frozen_robot_scores: until_frozen}
      ctrnn: {gain_range: [1.0, 8.0]}
      sensors: {ir_peak: 2.0, ir_noise: 0.10}
    conditions: [single]
  rank_until_frozen_gain8_ir_peak2_noise10_M_only:
    description: "diagnostic, not the paper (eq. 7 scores evo-aclonal-single by F_bar = M_bar + L_bar): the defaults with evo-aclonal-single selecting on M_bar alone (evolution.single_fitness M_bar). Sixteenth screen. The hypothesis: the plasticity index L_bar, which a robot that forages by chance (p = 0.5 in both environments) maximises, holds single's robots environment-blind, where evo-aclonal-multi keeps groups of high M_bar on its front whatever their L_bar. Measured (seed 1, 2500 generations): leaves home at generation 968 (the defaults: 493); best-group test 4.27 (the defaults: 4.23), two env-blind chance foragers, no reader; run on from evo-aclonal-multi seed 1's readers it loses them as the paper's single does (4.16 at generation 199)"
    config:
      evolution: {selection: rank_proportional, multi_parent_scores: reevaluate, single_fitness: M_bar}
      trial: {frozen_robot_scores: until_frozen}
      ctrnn: {gain_range: [1.0, 8.0]}
      sensors: {ir_peak: 2.0, ir_noise: 0.10}
    conditions: [single]
  rank_until_frozen_gain8_ir_peak2_noise10_per_group:
    description: "the defaults + the second reading of Section 6.2's team formation (evolution.team_formation per_group: two groups selected once per new group, 'this process is repeated to form the new groups', each member from a random member of the first crossed with a random member of the second), open point 14. Sixteenth screen: whether a new team resampled from one good team keeps the readers that recomposition from five teams loses. Measured (run on from evo-aclonal-multi seed 1's final population, 200 generations): readers in the best group in 9 of 12 samples from generation 100 on, best groups' held-out medians 4.55 and 4.13 (seeds 1, 2), between the paper's first reading (3.56, 3.68) and 50 elites (5.32, 4.95); screen_16/seeded_population.csv"
    config:
      evolution: {selection: rank_proportional, multi_parent_scores: reevaluate, team_formation: per_group}
      trial: {frozen_robot_scores: until_frozen}
      ctrnn: {gain_range: [1.0, 8.0]}
      sensors: {ir_peak: 2.0, ir_noise: 0.10}
    conditions: [single]
  rank_until_frozen_gain8_ir_peak2_noise10_genotype_mutation:
    description: "the defaults + the second reading of the mutation rate (evolution.mutation_unit genotype: Section 6.2's 'the resulting new genotype is mutated with probability 0.04', a new genotype mutated on every gene with probability 0.04, where Section 6.1's per-gene reading mutates about 4 of its 103 genes every time). Twenty-first screen. The hypothesis: a floor reader's lineage dies out because too few of its children still read (54 %, twentieth screen) for its 1.25-1.41 parent draws; with most children exact copies (0.7 x 0.96 of them), a reader leaves more readers than it takes places. Twenty-fifth screen: evo-clonal by this reading (seeds 1 and 2, 1000 generations) stays home too (3.00)"
    config:
      evolution: {selection: rank_proportional, multi_parent_scores: reevaluate, mutation_unit: genotype, population_every: 100}
      trial: {frozen_robot_scores: until_frozen}
      ctrnn: {gain_range: [1.0, 8.0]}
      sensors: {ir_peak: 2.0, ir_noise: 0.10}
    conditions: [single, multi, clonal]
  rank_until_frozen_gain8_ir_peak2_noise10_red:
    description: "the defaults + robots start facing the foraging (red) light (trial.start_heading_towards foraging_light, open point 8's other reading: Fig. 1's caption calls the red light 'the light'). Twenty-sixth screen. Five clones can split the tasks only through what differs between them; a robot that stands still in Phase 1, as stay-home robots do, sees the red light the moment it comes on in 2.1 robots per trial when they start facing it (one or two in 60 % of trials, Env B's allocation) and in 0.46 when they start facing the nest light (start_cue.csv). On the first model (IR x1, noise 0.05) evo-clonal stayed home for 600 generations with either start (second screen). Measured (evo-clonal seeds 1 and 2, 1000 generations): both stay home (2.999, 3.000, never a running median of 3.5), as with the defaults' start"
    config:
      evolution: {selection: rank_proportional, multi_parent_scores: reevaluate}
      trial: {frozen_robot_scores: until_frozen, start_heading_towards: foraging_light}
      ctrnn: {gain_range: [1.0, 8.0]}
      sensors: {ir_peak: 2.0, ir_noise: 0.10}
    conditions: [clonal, single, multi]
  fitness_proportional_until_frozen_gain8_ir_peak2_noise10:
    description: "the defaults with the first reading of the selection (evolution.selection fitness_proportional: roulette on the scores among the best 60, as Section 6.1's 'fitness-proportional selection from the 60 best genotypes' and Section 6.2's 'roulette wheel selection from the 60 best groups' are worded; open point 11). Twenty-second screen. The first reading was set aside on the first model (frozen robots scoring nothing, gain in [1, 13], IR at half today's strength), where every robot stayed home for 790 generations; it was never run on today's defaults. The hypothesis: with frozen robots keeping what they earned and the stronger IR, the stay-home plateau is no longer flat, and the milder pressure keeps more lineages (and their rare floor readers) alive than linear ranking does"
    config:
      evolution: {selection: fitness_proportional, multi_parent_scores: reevaluate, population_every: 100}
      trial: {frozen_robot_scores: until_frozen}
      ctrnn: {gain_range: [1.0, 8.0]}
      sensors: {ir_peak: 2.0, ir_noise: 0.10}
    conditions: [single, clonal]
  rank_until_frozen_gain8_ir_peak2_noise10_section62_literal:
    description: "the defaults with both of Section 6.2's own wordings at once (open points 14 and 15): evolution.team_formation per_group ('first selecting two old groups ... This process is repeated to form the new groups': each new group bred from two groups selected once for it) and evolution.mutation_unit genotype ('the resulting new genotype is mutated with probability 0.04'). Twenty-fourth screen. Each alone was run from generation 0 (seventeenth screen, per_group: 4.01, 4.34, 3.98; twenty-first, genotype: leaves home after 1460-1590 generations, no reader). The hypothesis: together they make a new team a resample of one good team's members, seven in ten of them exact copies, the team-level inheritance with which evo-aclonal-single kept readers (sixteenth screen: 50 groups kept whole, 5.0-5.6) and evo-aclonal-multi keeps them (twenty-third screen), reached by the paper's own words instead of a diagnostic. Measured (seeds 1 and 2, 2500 generations): leaves home at generations 666 and 1931, paper's best-group tests 4.17 and 4.22 (the defaults 4.67 and 4.20), three and two chance foragers, no reader in either top ten; the census finds a lone right-way reader in 2 of its 50 populations"
    config:
      evolution: {selection: rank_proportional, multi_parent_scores: reevaluate, team_formation: per_group, mutation_unit: genotype, population_every: 100}
      trial: {frozen_robot_scores: until_frozen}
      ctrnn: {gain_range: [1.0, 8.0]}
      sensors: {ir_peak: 2.0, ir_noise: 0.10}
    conditions: [single]
