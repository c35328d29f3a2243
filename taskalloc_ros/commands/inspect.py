"""`taskalloc inspect list|echo TOPIC|hz TOPIC`: look at the live graph (like `ros2 topic`)."""
from __future__ import annotations

import argparse
import json
import sys

NAME = "inspect"
HELP = "list the graph's topics, echo a topic's messages, or measure its rate (ros2 topic)"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("action", choices=("list", "echo", "hz"), help="what to do")
    parser.add_argument("topic", nargs="?", default=None, help="echo/hz: the topic, e.g. /fitness")
    parser.add_argument("--count", type=int, default=1, help="echo: messages to print (default 1)")
    parser.add_argument("--timeout", type=float, default=10.0,
                        help="give up after this many seconds (default 10)")
    parser.add_argument("--duration", type=float, default=2.0, help="hz: listening time (s)")
    parser.add_argument("--wait", type=float, default=1.0, help="list: discovery time (s)")
    parser.add_argument("--json", action="store_true", help="one JSON line per item")


def main(args: argparse.Namespace) -> int:
    if args.action != "list" and not args.topic:
        print(f"taskalloc inspect {args.action}: needs a TOPIC (e.g. /fitness)", file=sys.stderr)
        return 2
    if args.topic and not args.topic.startswith("/"):
        args.topic = "/" + args.topic
    if args.count < 1 or args.timeout <= 0 or args.duration <= 0:
        print("taskalloc inspect: --count, --timeout and --duration must be positive",
              file=sys.stderr)
        return 2
    from ..graph import inspect as tools
    from ..graph import runtime
    import rclpy

    rclpy.init()
    node = rclpy.create_node("taskalloc_inspect", start_parameter_services=False)
    executor = runtime.make_executor("events")
    executor.add_node(node)
    try:
        if args.action == "list":
            for topic, types, pubs, subs in tools.list_topics(node, executor, wait_s=args.wait):
                if args.json:
                    print(json.dumps({"topic": topic, "types": types, "publishers": pubs,
                                      "subscribers": subs}))
                else:
                    print(f"{topic} [{', '.join(types)}] ({pubs} publishers, {subs} subscribers)")
        elif args.action == "echo":
            messages = tools.echo(node, executor, args.topic, count=args.count,
                                  timeout_s=args.timeout)
            for m in messages:
                print(json.dumps(m) if args.json else tools.format_message(m) + "\n---",
                      flush=True)
            if len(messages) < args.count:
                print(f"taskalloc inspect echo: {len(messages)} of {args.count} messages on "
                      f"{args.topic} within {args.timeout:g} s", file=sys.stderr)
                return 1
        else:
            stats = tools.hz(node, executor, args.topic, duration_s=args.duration,
                             timeout_s=args.timeout)
            print(json.dumps({"topic": args.topic, **stats}) if args.json else
                  f"average rate: {stats['rate']:.3f}\n  min: {stats['min']:.4f}s "
                  f"max: {stats['max']:.4f}s std dev: {stats['std_dev']:.5f}s "
                  f"window: {stats['window']}")
    except LookupError as error:
        print(f"taskalloc inspect {args.action}: {error}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        return 130
    finally:
        executor.shutdown()
        node.destroy_node()
        rclpy.try_shutdown()
    return 0
