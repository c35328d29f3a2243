# postevaluation_light: the post-evaluation of 2500-generation runs cut to fit a 2-core machine
# (about 2 minutes per run instead of an hour): the best-group test re-evaluates the archive of
# the last 100 generations (paper: 1000), Figure 5 re-evaluates the best group of every 25th
# generation (paper: every one). Held-out trials, E = 80, and every other test as the paper's.
postevaluation:
  last_generations: 100
  trajectory_every: 25
