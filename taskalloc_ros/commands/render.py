"""`taskalloc render`: an animated GIF of a recorded (MCAP) or evaluated trial."""
from __future__ import annotations

import argparse
import sys

from ..core.config import ConfigError, load_config
from ..core.randomness import STREAM_DEMO

NAME = "render"
HELP = ("render trials as an animated GIF (arena, nest, lights, robots, trails, phase) from an "
        "MCAP recording (--mcap) or by evaluating a group (--group)")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--out", required=True, help="the GIF to write")
    source = parser.add_mutually_exclusive_group(required=True)
    source.add_argument("--mcap", help="a recording made by `taskalloc record` (or replay_group)")
    source.add_argument("--group", help="evaluate this group (.npy (R, 103) or (103,)) here")
    parser.add_argument("--sequence", default="ABA", help="with --group: the t-sequence")
    parser.add_argument("--seed", type=int, default=0, help="with --group: run seed")
    parser.add_argument("--trial", type=int, default=None,
                        help="only this trial of the sequence (0-based; default: all)")
    parser.add_argument("--every", type=int, default=2,
                        help="draw every this many pictures (default 2)")
    parser.add_argument("--fps", type=int, default=15, help="frames per second (default 15)")
    parser.add_argument("--config", action="append", default=[],
                        help="config overlay (repeatable)")


def main(args: argparse.Namespace) -> int:
    from ..graph import render

    try:
        if args.every < 1 or args.fps < 1:
            raise ValueError("--every and --fps must be at least 1")
        cfg = load_config(*args.config)
        if args.mcap:
            try:
                frames = render.frames_from_mcap(args.mcap)
            except FileNotFoundError:
                raise ValueError(f"--mcap {args.mcap}: no such file") from None
            except Exception as error:  # not an MCAP file, or a broken one
                raise ValueError(f"--mcap {args.mcap}: cannot read it ({error})") from None
        else:
            from ..core.evaluate import check_sequences
            from ..graph.groups import load_group

            sequence = check_sequences([args.sequence])[0]
            group = load_group(args.group, int(cfg["trial"]["robots"]))
            frames = render.frames_from_evaluation(group, cfg, run_seed=args.seed,
                                                   stream=STREAM_DEMO, sequence=sequence)
        if args.trial is not None:
            frames = [f for f in frames if f.trial[2] == args.trial]
        if not frames:
            raise ValueError("nothing to render (no /world/markers pictures of that trial)")
        path = render.render_gif(frames, args.out, fps=args.fps, every=args.every,
                                 body_radius_cm=float(cfg["robot"]["body_radius_cm"]))
    except (ConfigError, ValueError) as error:
        print(f"taskalloc render: {error}", file=sys.stderr)
        return 2
    print(f"{path}: {len(frames[::args.every])} frames")
    return 0
