# taskalloc_ros: every parameter of the system, with its default and a one-line description.
#
# This file is the one source of truth. Each leaf is a mapping with `default` and `description`,
# and optionally `min`/`max` (numbers, inclusive), `choices` (allowed values) and `length`
# (exact length of a list). Other config files (quick.yaml, paper.yaml, study_*.yaml, user
# files) are partial overlays: plain nested values, e.g. `evolution: {generations: 10}`.
# Loading validates every overlay value against this schema: an unknown key, a wrong type or
# an out-of-range value is an error naming the key and the file.
#
# Keys marked [open point N] are the points where the paper is silent (PAPER_NOTES numbering);
# the README's Model section lists each choice.

world:
  nest_radius_range_cm:
    default: [20.0, 30.0]
    description: Nest radius is drawn uniformly in this interval at the start of every trial.
    length: 2
    min: 1.0
  foraging_light_distance_range_cm:
    default: [100.0, 110.0]
    description: Distance of the red (foraging) light from the nest centre, drawn per trial.
    length: 2
    min: 0.0
  foraging_light_bearing:
    default: random
    description: "[open point] Direction of the red light from the nest centre: random (uniform per trial) or fixed (+x axis)."
    choices: [random, fixed]
  foraging_site_radius_cm:
    default: 45.0
    description: A robot is at the foraging site when closer than this to the red light.
    min: 0.0
  arena_limit_radius_cm:
    default: 120.0
    description: Robots beyond this circle, centred midway between nest and red light, are frozen.
    min: 1.0
  camera_range_cm:
    default: 150.0
    description: Lights farther than this are not seen by the camera.
    min: 0.0
  nest_floor_env_a:
    default: 1.0
    description: Floor sensor reading inside the nest in Env A (dark grey).
    min: 0.0
    max: 1.0
  nest_floor_env_b:
    default: 0.5
    description: Floor sensor reading inside the nest in Env B (light grey).
    min: 0.0
    max: 1.0
  floor_outside_nest:
    default: 0.0
    description: Floor sensor reading outside the nest (white).
    min: 0.0
    max: 1.0

robot:
  body_radius_cm:
    default: 3.5
    description: Radius of the e-puck's circular body.
    min: 0.1
  wheelbase_cm:
    default: 5.3
    description: Distance between the e-puck's wheels (differential-drive kinematics).
    min: 0.1
  max_speed_cm_s:
    default: 8.0
    description: Wheel speed for a command of 1.0.
    min: 0.0
  motor_noise:
    default: 0.1
    description: "[open point 4] Each wheel speed is multiplied by (1 + u), u uniform in [-motor_noise, motor_noise]."
    min: 0.0
    max: 1.0
  collision_rule:
    default: undo_move
    description: "[open point 5] A move that would make two bodies overlap is undone: whole (undo_move) or its translation only, the robot still turns on the spot (undo_translation); one collision per new contact of a pair."
    choices: [undo_move, undo_translation]

sensors:
  ir_angles_deg:
    default: [17.0, 50.0, 90.0, 150.0, 210.0, 270.0, 310.0, 343.0]
    description: "[open point 3] Angles of IR0..IR7, counter-clockwise from the front (ARGoS e-puck)."
    length: 8
  ir_range_cm:
    default: 5.0
    description: "[open point 3] Gap between bodies at which an IR reading falls to zero."
    min: 0.1
  ir_falloff:
    default: quadratic
    description: "[open point 3] How an IR reading falls with the gap d between bodies: (1 - d/ir_range)^2 (quadratic) or (1 - d/ir_range) (linear, stronger at mid range)."
    choices: [quadratic, linear]
  ir_peak:
    default: 2.0
    description: "[open point 3] Reading of a robot on a sensor's axis at contact, before the sum is clipped to 1: above 1 the response saturates close up and is stronger over the whole range (2.0: 1.0 up to a 1.5 cm gap on the axis, 0.72 at 2 cm; 1.0: 0.64 at 1 cm, 0.36 at 2 cm), as Evorobot's sampled e-puck/Khepera tables do. 2.0 with ir_noise 0.10 since the fifteenth screen (docs/evolvability): the only reading of the paper's floor coding whose runs evolved floor readers; 1.0 was the first reading."
    min: 0.1
  ir_aperture_deg:
    default: 60.0
    description: "[open point 3] Half-angle of an IR sensor's cone; an obstacle outside it is not seen."
    min: 1.0
    max: 180.0
  ir_table_file:
    default: ""
    description: "[open point 3] Evorobot-format IR sample table (robot obstacle; header `nsensors nangles ndistances initdist interval`, its blocks optionally opened by `TURN k` and the file closed by `END`, as Evorobot's and FARSA's .sam files are); empty = use the parametric model."
  ir_noise:
    default: 0.10
    description: "[open point 4] Uniform noise in [-ir_noise, ir_noise] (fraction of full scale) added to each IR reading. 0.10 with ir_peak 2 since the fifteenth screen (docs/evolvability); 0.05 was the first reading."
    min: 0.0
    max: 1.0
  camera_field_deg:
    default: 30.0
    description: Camera receptive field, split into three equal sectors (sector 1 leftmost).
    min: 3.0
    max: 360.0
  sensor_neurons:
    default:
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
    description: "[open point 1] Input of each of the 11 sensor neurons: the mean of these raw channels (ir0..ir7, floor, camK_blue|green|red)."
    length: 11

ctrnn:
  n_inter:
    default: 5
    description: Number of inter-neurons.
    min: 5
    max: 5
  dt:
    default: 0.1
    description: Forward-Euler integration step of equation (2), in seconds.
    min: 0.001
  weight_range:
    default: [-4.0, 4.0]
    description: "[open point 2] Genes in [0,1] map linearly to connection weights in this range."
    length: 2
  bias_range:
    default: [-4.0, 4.0]
    description: "[open point 2] Genes in [0,1] map linearly to bias terms in this range."
    length: 2
  tau_exponent_range:
    default: [-1.0, 1.3]
    description: "[open point 2] tau = 10^(a + (b-a)*gene): from 0.1 s to about 20 s."
    length: 2
  gain_range:
    default: [1.0, 8.0]
    description: "[open point 2] Gene in [0,1] maps linearly to the sensor gain g. With beta_I >= -4, a gain of 8 at most keeps the floor's three readings apart (0.02, 0.5, 0.98) where evolution drives g and beta_I (docs/evolvability); [1, 13] was the first reading."
    length: 2

trial:
  cycle_s:
    default: 0.1
    description: Duration of one simulation cycle in seconds (robots move for this long each step).
    min: 0.001
  steps:
    default: 900
    description: Length T of a trial in simulation cycles of 0.1 s.
    min: 10
  phase1_steps:
    default: 120
    description: Phase 1 length (green light on, red off).
    min: 1
  phase2_steps_range:
    default: [475, 525]
    description: Phase 2 length is drawn uniformly (integers, inclusive) in this interval; Phase 3 is the rest.
    length: 2
    min: 1
  visit_steps:
    default: 100
    description: A visit of the foraging site needs MORE than this many consecutive Phase-2 steps at the site.
    min: 0
  max_collisions:
    default: 10
    description: The trial ends early when the group exceeds this many collisions.
    min: 0
  collision_penalty_per_collision:
    default: 0.06
    description: P = 1 - this * collisions (P = 0.4 with 10 collisions).
    min: 0.0
  collision_penalty_floor:
    default: 0.4
    description: "[open point 7] P never falls below this value."
    min: 0.0
    max: 1.0
  nest_sectors:
    default: 6
    description: The nest is cut into this many sectors; each robot starts in its own random sector.
    min: 1
  start_heading_half_range_deg:
    default: 36.0
    description: "[open point 8] Start heading within +/- this angle of the direction to the light named by start_heading_towards."
    min: 0.0
    max: 180.0
  start_heading_towards:
    default: nest_light
    description: "[open point 8] The light a robot's start heading points at (within +/- start_heading_half_range_deg): the nest (green) light, lit in Phase 1, or the foraging (red) light, as Fig. 1's caption calls it."
    choices: [nest_light, foraging_light]
  start_radius_fraction:
    default: [0.2, 0.8]
    description: "[open point] Start positions are drawn at these fractions of the nest radius from its centre."
    length: 2
    min: 0.0
    max: 1.0
  allocation_rule:
    default: majority_with_minority
    description: "[open point 6] Correct allocation: majority_with_minority = every robot does one task, a majority on the priority task and at least one on the other; majority_only = every robot does one task, a majority on the priority task; majority_with_minority_rest_free = a majority on the priority task and at least one robot on the other, the rest may do neither; diagnostic_all_by_floor = not the paper's task, a diagnostic: every robot forages in Env A and patrols in Env B (U = 2 x robots on the right task / R otherwise), so that each robot is scored on reading the floor alone."
    choices: [majority_with_minority, majority_only, majority_with_minority_rest_free, diagnostic_all_by_floor]
  frozen_robot_scores:
    default: until_frozen
    description: "[open point 12] nothing = a robot frozen at any time in a trial does no task and counts no nest steps in that trial; until_frozen = it stops contributing when it freezes (its nest steps so far and a Phase-2 task completed before freezing stand)."
    choices: [nothing, until_frozen]
  forager_phase3:
    default: counted
    description: "counted = eq. 5 as written: a robot's Phase-3 nest steps count wherever it spent Phase 2; diagnostic_excused = not the paper, a diagnostic: a robot on task F counts as in the nest for all of Phase 3, so that foraging costs no way back (the eighth screen asks whether the cost of a forager's return is what keeps evolution from teams with two foragers and a floor reader)."
    choices: [counted, diagnostic_excused]
  robots:
    default: 5
    description: Robots per group R.
    min: 1
    max: 11

evaluation:
  sequences:
    default: [ABA, BAB, ABA, BAB]
    description: The E t-sequences every group undergoes during evolution (each letter is one trial's environment).
  common_random_numbers:
    default: true
    description: "[open point 9] All groups of a generation meet the same trial seeds; new seeds each generation."

evolution:
  condition:
    default: clonal
    description: Evolutionary condition (Section 6).
    choices: [clonal, single, multi]
  seed:
    default: 0
    description: Seed of the run; the algorithm's generator is seeded from (seed, condition) and the evaluation's trial seeds from seed.
    min: 0
  generations:
    default: 2500
    description: Number of generations of a run.
    min: 1
  genes:
    default: 103
    description: Genotype length (90 weights, 5 tau, 7 biases, 1 gain).
    min: 103
    max: 103
  groups_clonal:
    default: 100
    description: Population size (groups) in evo-clonal.
    min: 2
  groups_single:
    default: 100
    description: Population size (groups) in evo-aclonal-single.
    min: 2
  groups_multi:
    default: 60
    description: Population size (groups) in evo-aclonal-multi (NSGA-II).
    min: 2
  elites:
    default: 1
    description: Elite genotypes (clonal) or groups (single) kept unchanged each generation.
    min: 0
  truncation:
    default: 60
    description: Parents are chosen among the best this many (genotypes or groups).
    min: 1
  selection:
    default: rank_proportional
    description: "[open point 11] Selection among the best `truncation`: proportional to linear rank (the paper's 'linear ranking') or to fitness."
    choices: [fitness_proportional, rank_proportional]
  team_formation:
    default: recomposed
    description: "[open point] evo-aclonal-single and evo-aclonal-multi (Sections 6.2, 6.3): how a new group's genotypes are bred from the selected old groups (roulette wheel among the best 60 in single, binary tournaments in multi). recomposed = as written, each new genotype from groups selected for it alone (a random member of one, crossed with probability 0.3 with a random member of another); per_group = two groups selected once per new group ('this process is repeated to form the new groups', Section 6.2), each of its genotypes from a random member of the first (crossed with a random member of the second); kept_teams = a diagnostic, not the paper: member r of the new group from member r of the first group (crossed with member r of the second), so teams are inherited whole."
    choices: [recomposed, per_group, kept_teams]
  single_fitness:
    default: M_bar_plus_L_bar
    description: "evo-aclonal-single's fitness: F_bar = M_bar + L_bar (eq. 7, the paper's), or M_bar alone (a diagnostic, not the paper: selection without the plasticity index, as evo-clonal's; sixteenth screen, docs/evolvability)."
    choices: [M_bar_plus_L_bar, M_bar]
  multi_parent_scores:
    default: reevaluate
    description: "[open point 13] evo-aclonal-multi: parents are re-evaluated with the offspring every generation on the same trial seeds (reevaluate: twice the evaluations; a group scored high by one lucky evaluation does not stay on the front) or keep the scores they were told (keep, Deb et al.'s NSGA-II for noise-free scores; the paper does not say which). Eleventh screen (docs/evolvability): reevaluate scores higher on each of three seeds."
    choices: [keep, reevaluate]
  crossover_probability:
    default: 0.3
    description: Probability that a new genotype comes from one-point crossover of two parents.
    min: 0.0
    max: 1.0
  mutation_probability:
    default: 0.04
    description: Per-gene probability of a Gaussian offset.
    min: 0.0
    max: 1.0
  mutation_unit:
    default: gene
    description: "[open point] What `mutation_probability` is the probability of. gene = each gene, with that probability, gets an N(0, mutation_sigma) offset (Section 6.1: 'a random Gaussian offset is applied to each real-valued vector component ..., with a probability of 0.04'); genotype = the new genotype, with that probability, gets an offset on every gene (Section 6.2: 'the resulting new genotype is mutated with probability 0.04'), so most children are exact copies or crossovers of their parents. Applies to all three conditions."
    choices: [gene, genotype]
  mutation_sigma:
    default: 0.1
    description: Standard deviation of the Gaussian mutation offset; genes are clipped to [0, 1].
    min: 0.0
  checkpoint_every:
    default: 10
    description: Write a checkpoint every this many generations (and at the end).
    min: 1
  population_every:
    default: 0
    description: Keep the whole population (groups and scores; evo-aclonal-multi its survivors) of every this many generations in the run folder's populations/ (0 = none); about 0.4 MB each at paper settings. Not a result file.
    min: 0
  archive_last_generations:
    default: 1000
    description: Keep the best 5 groups (clonal, single) or all Pareto-optimal groups (multi) of each of the last N generations.
    min: 0
  archive_best_groups:
    default: 5
    description: How many best groups per generation the archive keeps in clonal and single.
    min: 1
  evaluator:
    default: batch
    description: Evaluate groups with the fast batch engine or through the live ROS 2 graph.
    choices: [batch, graph]

engine:
  threads:
    default: 0
    description: Threads of the batch engine (0 = all cores).
    min: 0
  slots:
    default: 24
    description: (group, t-sequence) jobs each engine thread runs side by side; their robots' networks are stepped in one vectorised call. Results do not depend on it.
    min: 1
    max: 256

postevaluation:
  sequences_per_type:
    default: 40
    description: Post-evaluation t-sequences of each type (40 ABA + 40 BAB = 240 trials).
    min: 1
  last_generations:
    default: 1000
    description: Best-group test re-evaluates the archived groups of this many last generations.
    min: 1
  homogeneous_threshold:
    default: 0.75
    description: Homogeneous test clones every agent of groups whose post-evaluated M_bar exceeds this fraction of 7.
    min: 0.0
    max: 1.0
  most_plastic_rule:
    default: homogeneous_m_bar
    description: "[open point] The most plastic agent of a group is the one whose clonal group of 5 scores the highest M_bar."
    choices: [homogeneous_m_bar]
  max_group_size:
    default: 11
    description: Scalability test adds clones of the most plastic agent up to this group size.
    min: 5
    max: 11
  trajectory_sequences_per_type:
    default: 40
    description: "Figure 5 re-evaluates every generation's best group(s) on this many ABA + as many BAB held-out t-sequences (0 = plot the scores evolution gave them)."
    min: 0
  trajectory_every:
    default: 1
    description: Figure 5 re-evaluates the best group(s) of every this many generations (and the last one).
    min: 1
  showcase_threshold:
    default: 0.8
    description: "[open point] Figures 6-7 show, per condition, the run whose best group scores M_bar above this fraction of 7 and whose most plastic agent is the most plastic (else the best group)."
    min: 0.0
    max: 1.0
  reference_seed:
    default: 1
    description: "Run seed of the held-out trials (post-evaluation stream, draw generation 0) on which the report's reference points (stay-home, rule-based controller, shipped groups) are all evaluated."
    min: 0
  homogeneous_best_shown:
    default: 2000
    description: Figure 4 shows the best this many homogeneous groups of each condition (all runs pooled), as the paper's best 2000.
    min: 1
  histogram_bin_percent:
    default: 5
    description: "[open point] Width of the bins (percent of M_bar = 7) of the histograms of Figures 3 and 4."
    min: 1
    max: 50

graph:
  step_timeout_s:
    default: 2.0
    description: Simulator waits this long for a controller's wheel command before counting the robot as stalled.
    min: 0.001
  fault_policy:
    default: retry
    description: What the manager does with a faulted trial (a controller died or stalled).
    choices: [retry, stop]
  max_retries:
    default: 2
    description: Retries of a faulted trial before the manager stops with a report.
    min: 0
  replay_every:
    default: 10
    description: With the batch evaluator, replay the best group through the live graph every this many generations (0 = never).
    min: 0
  respawn:
    default: true
    description: "`taskalloc launch` (and the graph evaluate_groups_graph starts) starts a node again when its process dies (controller, simulator; the manager when killed by a signal, resuming its run)."
  respawn_delay_s:
    default: 1.0
    description: Wait this long after a node's process died before starting it again.
    min: 0.0
  discovery_timeout_s:
    default: 30.0
    description: How long nodes wait for their peers (controllers, simulator) to appear.
    min: 0.1
  markers_every:
    default: 5
    description: Publish /world/markers every this many steps.
    min: 1
  max_stalled_steps:
    default: 5
    description: A trial is faulted when one robot stalls (no answer within step_timeout_s) this many steps in a row.
    min: 1
  resend_after_s:
    default: 0.25
    description: The simulator re-publishes a step's sensor message to robots that have not answered it after this long (lost first messages).
    min: 0.001
  compiled:
    default: true
    description: Nodes run the core's per-step functions compiled with numba (same numbers as the plain core, about 15x faster).
  stop_grace_s:
    default: 5.0
    description: "A node process still running this long after Ctrl-C or SIGTERM (a node that finishes its own work first, the manager: after its clean-up began) prints every thread's stack on stderr and exits (graph/stop_signal.py; the default applies until the node has read its own config, overlays included)."
    min: 0.1
  stop_backstop_s:
    default: 1.0
    description: "When the stop watch's own thread cannot run at the end of graph.stop_grace_s (the main thread holds Python's GIL inside rclpy's C++; seen once, in destroy_node under Fast DDS), faulthandler's watchdog, a thread that needs no GIL, prints every thread's stack and exits with code 1 this long after the grace (graph/stop_signal.py)."
    min: 0.1
  executor:
    default: events
    description: rclpy executor of the graph's nodes (events = rclpy.experimental.EventsExecutor, the fast one).
    choices: [events, single_threaded]

study:
  conditions:
    default: [clonal, single, multi]
    description: Conditions a study runs (each with every seed).
    choices: [clonal, single, multi]
  seeds:
    default: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20]
    description: Seeds a study runs for each condition (the paper ran 20 per condition).
    min: 0
