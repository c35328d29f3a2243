# A shipped group: written by `taskalloc ship`; see taskalloc_ros/postevaluation/shipped.py
name: evo-aclonal-single_ir_peak2_noise10_seed1_gen2331
provisional: false
note: 'the best group of evo-aclonal-single seed 1 under the paper''s best-group test (last 1000 generations;
  eighteenth screen): a floor reader (robot 2) beside two foragers and two patrollers'
condition: single
condition_label: evo-aclonal-single
seed: 1
generation: 2331
kind: best
cloned_robot: null
robots: 5
source_run: runs/full/rank_until_frozen_gain8_ir_peak2_noise10/single/seed_1
genotype_file: evo-aclonal-single_ir_peak2_noise10_seed1_gen2331.npy
genotype_sha256: dbd8aaae91687eb98c1d0d80ee23960365aa755c8fe02e11c38f6398e899c401
config_hash: 402c77eb6e374c3898bbec5b1fe29f1f473f09147cdb0fe48a798bfe792a06af
postevaluation:
  stream: 1
  run_seed: 1
  draw_generation: 0
  sequences_per_type: 40
  trials: 240
  engine: batch
  common_random_numbers: true
  M_bar: 4.674468165270101
  L_bar: 0.02635787037037037
  F_bar: 4.700826035640471
non_default:
  engine.threads: 1
  evolution.condition: single
  evolution.seed: 1
# the run's resolved config: re-evaluation overlays it on config/default.yaml
config:
  world:
    nest_radius_range_cm: [20.0, 30.0]
    foraging_light_distance_range_cm: [100.0, 110.0]
    foraging_light_bearing: random
    foraging_site_radius_cm: 45.0
    arena_limit_radius_cm: 120.0
    camera_range_cm: 150.0
    nest_floor_env_a: 1.0
    nest_floor_env_b: 0.5
    floor_outside_nest: 0.0
  robot: {body_radius_cm: 3.5, wheelbase_cm: 5.3, max_speed_cm_s: 8.0, motor_noise: 0.1, collision_rule: undo_move}
  sensors:
    ir_angles_deg: [17.0, 50.0, 90.0, 150.0, 210.0, 270.0, 310.0, 343.0]
    ir_range_cm: 5.0
    ir_falloff: quadratic
    ir_peak: 2.0
    ir_aperture_deg: 60.0
    ir_table_file: ''
    ir_noise: 0.1
    camera_field_deg: 30.0
    sensor_neurons:
    - [ir7, ir0]
    - [ir1, ir2]
    - [ir3, ir4]
    - [ir5, ir6]
    - [floor]
    - [cam1_green]
    - [cam2_green]
    - [cam3_green]
    - [cam1_red]
    - [cam2_red]
    - [cam3_red]
  ctrnn:
    n_inter: 5
    dt: 0.1
    weight_range: [-4.0, 4.0]
    bias_range: [-4.0, 4.0]
    tau_exponent_range: [-1.0, 1.3]
    gain_range: [1.0, 8.0]
  trial:
    cycle_s: 0.1
    steps: 900
    phase1_steps: 120
    phase2_steps_range: [475, 525]
    visit_steps: 100
    max_collisions: 10
    collision_penalty_per_collision: 0.06
    collision_penalty_floor: 0.4
    nest_sectors: 6
    start_heading_half_range_deg: 36.0
    start_heading_towards: nest_light
    start_radius_fraction: [0.2, 0.8]
    allocation_rule: majority_with_minority
    frozen_robot_scores: until_frozen
    forager_phase3: counted
    robots: 5
  evaluation:
    sequences: [ABA, BAB, ABA, BAB]
    common_random_numbers: true
  evolution: {condition: single, seed: 1, generations: 2500, genes: 103, groups_clonal: 100, groups_single: 100,
    groups_multi: 60, elites: 1, truncation: 60, selection: rank_proportional, team_formation: recomposed,
    single_fitness: M_bar_plus_L_bar, multi_parent_scores: reevaluate, crossover_probability: 0.3, mutation_probability: 0.04,
    mutation_sigma: 0.1, checkpoint_every: 10, archive_last_generations: 1000, archive_best_groups: 5,
    evaluator: batch}
  engine: {threads: 1, slots: 8}
  postevaluation: {sequences_per_type: 40, last_generations: 1000, homogeneous_threshold: 0.75, most_plastic_rule: homogeneous_m_bar,
    max_group_size: 11, trajectory_sequences_per_type: 40, trajectory_every: 1, showcase_threshold: 0.8,
    reference_seed: 1, homogeneous_best_shown: 2000, histogram_bin_percent: 5}
  graph: {step_timeout_s: 2.0, fault_policy: retry, max_retries: 2, replay_every: 10, respawn: true, respawn_delay_s: 1.0,
    discovery_timeout_s: 30.0, markers_every: 5, max_stalled_steps: 5, resend_after_s: 0.25, compiled: true,
    stop_grace_s: 5.0, executor: events}
  study:
    conditions: [clonal, single, multi]
    seeds: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20]
