"""How many robots see the red light the moment it comes on, if they have not moved since the start.

    python docs/evolvability/start_cue.py [TRIALS] > docs/evolvability/start_cue.csv

A cue that could make clones differ (evo-clonal): a robot whose start heading puts the red
light inside its camera's field (±15°) sees it at once. Per start-heading reading
(`trial.start_heading_towards`), the share of trials in which 0, 1, ... 5 robots do.
"""

import csv
import math
import sys

import numpy as np

from taskalloc_ros.core.config import load_config
from taskalloc_ros.core.randomness import draw_trial

trials = int(sys.argv[1]) if len(sys.argv) > 1 else 2000
cfg = load_config("config/paper.yaml")
half_field = math.radians(cfg["sensors"]["camera_field_deg"] / 2.0)
robots = int(cfg["trial"]["robots"])
out = csv.writer(sys.stdout, lineterminator="\n")
out.writerow(["start_heading_towards", "mean_robots_seeing_red"]
             + [f"trials_with_{n}" for n in range(robots + 1)])
for towards in ("nest_light", "foraging_light"):
    cfg["trial"]["start_heading_towards"] = towards
    rng = np.random.default_rng(5)
    counts = []
    for _ in range(trials):
        draws = draw_trial(rng, cfg, robots)
        bearings = [math.atan2(draws.light_y - y, draws.light_x - x) - heading
                    for x, y, heading in draws.start_poses]
        counts.append(sum(abs((b + math.pi) % (2 * math.pi) - math.pi) <= half_field for b in bearings))
    shares = np.bincount(counts, minlength=robots + 1) / trials
    out.writerow([towards, round(float(np.mean(counts)), 3)] + [round(float(s), 3) for s in shares])
