"""Sweep one robot's shared sensor bias beta_I in a run's final best group; write a CSV.

    python docs/evolvability/beta_sweep.py RUN_DIR ROBOT [--per-type N] > beta_sweep.csv

Every other gene stays as evolved. Per value of beta_I: the floor neuron's rate off the nest,
on light grey (Env B) and on dark grey (Env A); the group's M_bar and per-environment correct
allocations, and how often the robot forages in A and in B, on N ABA + N BAB held-out
t-sequences (stream 1, the run's seed). It shows what eq. (1)'s one bias for all eleven sensor
neurons costs: the camera's and the floor's readings move together.
"""

import argparse
import csv
import sys

import numpy as np

import taskalloc_ros  # noqa: F401  (registers the engines)
from taskalloc_ros.core.config import load_config
from taskalloc_ros.core.ctrnn import BETA_I, GAIN, decode_genotype
from taskalloc_ros.core.evaluate import evaluate_groups
from taskalloc_ros.core.logistic import sigmoid
from taskalloc_ros.core.params import TASK_F
from taskalloc_ros.core.randomness import STREAM_POSTEVALUATION
from taskalloc_ros.evolution.run import load_results

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("run_dir")
parser.add_argument("robot", type=int)
parser.add_argument("--per-type", type=int, default=20)
parser.add_argument("--values", type=int, default=11, help="beta_I genes from 0 to 1")
args = parser.parse_args()

cfg = load_config(f"{args.run_dir}/config.yaml")
best = load_results(args.run_dir)["best_groups"][-1]
genes = np.linspace(0.0, 1.0, args.values)
groups = np.repeat(best[None], len(genes), axis=0)
groups[:, args.robot, BETA_I] = genes
sequences = ["ABA"] * args.per_type + ["BAB"] * args.per_type
ev = evaluate_groups(groups, cfg, run_seed=int(cfg["evolution"]["seed"]), generation=0,
                     stream=STREAM_POSTEVALUATION, sequences=sequences, engine="batch")
envs = ev.environments
out = csv.writer(sys.stdout)
out.writerow(["robot", "evolved_beta_I", "beta_I", "gain", "floor_rate_outside", "floor_rate_B",
              "floor_rate_A", "M_bar", "M_ev_A", "M_ev_B", "correct_A", "correct_B",
              "robot_forages_A", "robot_forages_B"])
evolved = decode_genotype(best[args.robot], cfg)[BETA_I]
for i in range(len(genes)):
    phys = decode_genotype(groups[i, args.robot], cfg)
    g, beta = float(phys[GAIN]), float(phys[BETA_I])
    m_ev, u = ev.m_ev[i].reshape(-1), ev.u[i].reshape(-1)
    forages = ev.tasks[i].reshape(len(u), -1)[:, args.robot] == TASK_F
    out.writerow([args.robot, round(evolved, 3), round(beta, 3), round(g, 3)]
                 + [round(float(sigmoid(g * x + beta)), 3) for x in (0.0, 0.5, 1.0)]
                 + [round(float(v), 3) for v in (
                     ev.M_bar[i], m_ev[envs == 0].mean(), m_ev[envs == 1].mean(),
                     np.mean(u[envs == 0] == 5.0), np.mean(u[envs == 1] == 5.0),
                     forages[envs == 0].mean(), forages[envs == 1].mean())])
