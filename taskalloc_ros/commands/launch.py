"""`taskalloc launch`: run the node graph (simulator, controllers, evolution_manager)."""
from __future__ import annotations

import argparse
import sys
import tempfile

from ..core.config import ConfigError, load_config
from ..core.evaluate import check_sequences

NAME = "launch"
HELP = ("start the ROS 2 node graph as separate processes (or one, --single-process) and run "
        "the manager's mode; Ctrl-C stops every node")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--robots", type=int, default=None,
                        help="robots R (default: trial.robots)")
    parser.add_argument("--controllers", choices=("ctrnn", "rule_based", "external"),
                        default="ctrnn",
                        help="ctrnn: one CTRNN controller node per robot; rule_based: the "
                             "hand-written forager/patroller; external: start none, wait for "
                             "yours on /robot_<i>/wheels")
    parser.add_argument("--mode", choices=("evaluate", "evolve"), default="evaluate",
                        help="evaluate the attached controllers (no genotype swaps) or evolve")
    parser.add_argument("--sequences", default=None,
                        help="evaluate: comma-separated t-sequences, e.g. ABA,BAB "
                             "(default: config's)")
    parser.add_argument("--seed", type=int, default=None,
                        help="run seed of the trials' random streams (default: evolution.seed)")
    parser.add_argument("--group", default=None,
                        help="ctrnn controllers' genotypes: .npy of shape (R, 103) or (103,)")
    parser.add_argument("--config", action="append", default=[],
                        help="config overlay (repeatable; applied in order over default.yaml)")
    parser.add_argument("--out", default=None, help="evolve: the run folder")
    parser.add_argument("--evaluator", choices=("graph", "batch"), default=None,
                        help="evolve: every group through the graph, or the batch engine with "
                             "replays (default: evolution.evaluator)")
    parser.add_argument("--single-process", action="store_true",
                        help="compose every node in this process, in one executor")
    parser.add_argument("--log-dir", default=None,
                        help="write each node's output to LOG_DIR/<node>.log (processes only)")
    parser.add_argument("--no-respawn", action="store_true",
                        help="do not start a node again when its process dies (default: "
                             "graph.respawn, after graph.respawn_delay_s; the manager only when "
                             "killed by a signal, resuming its run)")
    parser.add_argument("--resume", action="store_true",
                        help="evolve: continue the run in --out from its last checkpoint")
    parser.add_argument("--result-file", default=None,
                        help="evaluate: write M_bar, L_bar, every trial and every fault as JSON")


def plan(args: argparse.Namespace):
    """Return (cfg, robots, group, manager parameters), or raise ValueError/ConfigError."""
    from ..graph.groups import load_group

    cfg = load_config(*args.config)
    robots = int(args.robots if args.robots is not None else cfg["trial"]["robots"])
    if not 1 <= robots <= 11:
        raise ValueError(f"--robots must be in 1..11, got {robots}")
    cfg = cfg.with_overrides({"trial": {"robots": robots}}, source="--robots")
    seed = int(args.seed if args.seed is not None else cfg["evolution"]["seed"])
    if seed < 0:
        raise ValueError(f"--seed must be >= 0, got {seed}")
    manager = {"mode": args.mode, "seed": seed}
    if args.sequences:
        manager["sequences"] = check_sequences(args.sequences.split(","))
    group = None
    if args.mode == "evaluate":
        if args.controllers == "ctrnn":
            if not args.group:
                raise ValueError("--controllers ctrnn --mode evaluate needs --group FILE.npy")
            group = load_group(args.group, robots)
        if args.resume:
            raise ValueError("--resume continues an evolutionary run: it needs --mode evolve")
        if args.result_file:
            manager["result_file"] = str(args.result_file)
    else:
        if args.controllers != "ctrnn":
            raise ValueError("--mode evolve swaps genotypes: it needs --controllers ctrnn")
        if not args.out:
            raise ValueError("--mode evolve needs --out FOLDER (the run folder)")
        manager["out"] = args.out
        manager["evaluator"] = args.evaluator or cfg["evolution"]["evaluator"]
        manager["resume"] = bool(args.resume)
    return cfg, robots, group, manager


def main(args: argparse.Namespace) -> int:
    try:
        cfg, robots, group, manager = plan(args)
    except (ConfigError, ValueError) as error:
        print(f"taskalloc launch: {error}", file=sys.stderr)
        return 2
    from ..graph import launcher

    if args.single_process:
        return launcher.run_single_process(cfg, robots=robots, controllers=args.controllers,
                                           manager=manager, group=group)
    with tempfile.TemporaryDirectory(prefix="taskalloc-launch-") as folder:
        group_file = ""
        if group is not None:
            import numpy as np

            group_file = f"{folder}/group.npy"
            np.save(group_file, group)
        specs = launcher.graph_specs(robots=robots, config_file=launcher.write_config(cfg, folder),
                                     controllers=args.controllers, manager=manager,
                                     group_file=group_file)
        if args.controllers == "external":
            print(f"taskalloc launch: waiting for a controller on each of /robot_0/wheels .. "
                  f"/robot_{robots - 1}/wheels", file=sys.stderr, flush=True)
        return launcher.run_launch(specs, folder=folder, log_dir=args.log_dir,
                                   respawn=bool(cfg["graph"]["respawn"]) and not args.no_respawn,
                                   respawn_delay_s=float(cfg["graph"]["respawn_delay_s"]))
