"""`taskalloc record`: write the graph's topics to an MCAP file (ros2 bag's format)."""
from __future__ import annotations

import argparse
import json
import sys
import time

from ..core.config import ConfigError, load_config
from ..core.evaluate import check_sequences

NAME = "record"
HELP = ("record the graph's topics to MCAP: from a running graph (until --trials trials end), "
        "or run --group through a graph started for it")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--out", required=True, help="the MCAP file to write")
    parser.add_argument("--robots", type=int, default=None,
                        help="robots R (default: trial.robots)")
    parser.add_argument("--topics", default=None,
                        help="comma-separated topics (default: the whole contract)")
    parser.add_argument("--trials", type=int, default=1,
                        help="running graph: stop after this many /fitness messages (default 1)")
    parser.add_argument("--duration", type=float, default=None,
                        help="running graph: stop after this many seconds")
    parser.add_argument("--group", default=None,
                        help="start a graph, run this group (.npy (R, 103)) and record it")
    parser.add_argument("--sequences", default="ABA",
                        help="with --group: t-sequences (default ABA)")
    parser.add_argument("--seed", type=int, default=0, help="with --group: run seed")
    parser.add_argument("--single-process", action="store_true",
                        help="with --group: run the graph's nodes in this process")
    parser.add_argument("--config", action="append", default=[],
                        help="config overlay (repeatable)")


def record_live(args, robots: int) -> int:
    from ..graph import contract, runtime
    from ..graph.record import BagWriter, Recorder, default_topics
    import rclpy

    topics = default_topics(robots)
    if args.topics:
        wanted = [t if t.startswith("/") else "/" + t for t in args.topics.split(",")]
        unknown = [t for t in wanted if t not in topics]
        if unknown:
            print(f"taskalloc record: not a topic of the contract: {', '.join(unknown)}",
                  file=sys.stderr)
            return 2
        topics = {t: topics[t] for t in wanted}
    rclpy.init()
    node = rclpy.create_node("taskalloc_record", start_parameter_services=False)
    executor = runtime.make_executor("events")
    executor.add_node(node)
    bag = BagWriter(args.out)
    recorder = Recorder(node, bag, topics)
    began = time.monotonic()
    try:
        counting = f"/{contract.FITNESS}" in topics
        while rclpy.ok():
            executor.spin_once(timeout_sec=0.05)
            if counting and recorder.fitness >= args.trials:
                break
            if args.duration is not None and time.monotonic() - began >= args.duration:
                break
        runtime.spin_until(executor, lambda: False, 0.2)
    except KeyboardInterrupt:
        pass
    finally:
        bag.close()
        executor.shutdown()
        node.destroy_node()
        rclpy.try_shutdown()
    print(json.dumps({"mcap": args.out, "messages": bag.counts}))
    return 0


def main(args: argparse.Namespace) -> int:
    try:
        cfg = load_config(*args.config)
        robots = int(args.robots or cfg["trial"]["robots"])
        if args.trials < 1:
            raise ValueError("--trials must be at least 1")
        if args.group:
            from ..graph.groups import load_group
            from ..graph.replay import replay_group

            group = load_group(args.group, robots)
            sequences = check_sequences(args.sequences.split(","))
    except (ConfigError, ValueError) as error:
        print(f"taskalloc record: {error}", file=sys.stderr)
        return 2
    if not args.group:
        return record_live(args, robots)
    from pathlib import Path

    out = Path(args.out)
    result = replay_group(group, cfg, run_seed=args.seed, sequences=sequences,
                          out_dir=out.parent, name=out.stem, processes=not args.single_process,
                          gif=False)
    if out.suffix != ".mcap":
        Path(result["mcap"]).rename(out)
        result["mcap"] = str(out)
    print(json.dumps({k: result[k] for k in ("mcap", "M_bar", "L_bar", "messages")}))
    return 0
