"""Animated GIFs of trials: arena limit, nest, lights, robots, their trails, the phase.

Frames come from a recorded MCAP file (its /world/markers pictures) or from a trial
evaluated here with the core (`frames_from_evaluation`); both give the same `Frame`s.
"""
from __future__ import annotations

import math
import re
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .markers import (CM, GREEN_ID, LABEL_ID, LIMIT_ID, NEST_ID, RED_ID, nest_grey_of,
                      poses_from_markers, roles_so_far, status_label)

LABEL_RE = re.compile(
    r"group (\d+) sequence (\d+) trial (\d+) \| Env (\w) \| phase (\d) \| step (\d+)"
    r"(?: \| F ([\d,-]+) \| P ([\d,-]+))?")


def _ids(text: str | None) -> tuple:
    return () if not text or text == "-" else tuple(int(r) for r in text.split(","))


@dataclass
class Frame:
    """One picture: where everything is at one step of one trial."""

    trial: tuple            # (group, sequence, trial)
    environment: str
    phase: int
    step: int
    nest_radius: float      # cm
    light: tuple            # red light (x, y), cm; the green one is at the nest centre
    green_on: bool
    red_on: bool
    limit: tuple            # arena limit circle: centre (x, y) and radius, cm
    poses: np.ndarray       # (R, 3): x, y (cm), heading
    nest_grey: float        # grey level of the nest floor as its model reads it (markers.nest_grey)
    frozen: np.ndarray = field(default=None)  # (R,) bool
    roles: tuple | None = None  # (foragers, patrollers) so far (markers.roles_so_far), or None


def frames_from_mcap(path: str | Path) -> list[Frame]:
    """Return the frames of every trial recorded on /world/markers in an MCAP file."""
    from .record import read_bag

    frames = []
    for _topic, msg, _t in read_bag(path, topics=["/world/markers"]):
        by_id = {m.id: m for m in msg.markers}
        label = LABEL_RE.search(by_id[LABEL_ID].text) if LABEL_ID in by_id else None
        if label is None or NEST_ID not in by_id:
            continue
        group, seq, trial, env, phase, step, foragers, patrollers = label.groups()
        roles = None if foragers is None else (_ids(foragers), _ids(patrollers))
        limit = by_id[LIMIT_ID].points
        xs, ys = [p.x / CM for p in limit], [p.y / CM for p in limit]
        centre = (float(np.mean(xs[:-1])), float(np.mean(ys[:-1])))
        robots = poses_from_markers(msg.markers)
        red = by_id[RED_ID]
        frames.append(Frame(
            (int(group), int(seq), int(trial)), env, int(phase), int(step),
            by_id[NEST_ID].scale.x / 2 / CM, (red.pose.position.x / CM, red.pose.position.y / CM),
            by_id[GREEN_ID].color.a > 0.5, red.color.a > 0.5,
            (centre[0], centre[1], math.hypot(xs[0] - centre[0], ys[0] - centre[1])),
            np.array([robots[r][:3] for r in sorted(robots)]), float(by_id[NEST_ID].color.r),
            np.array([robots[r][3] for r in sorted(robots)]), roles))
    return frames


def frames_from_evaluation(group, cfg, *, run_seed: int, stream: int, sequence: str = "ABA",
                           sequence_index: int = 0, generation: int = 0,
                           every: int = 5) -> list[Frame]:
    """Run a t-sequence of a CTRNN group with the core here; return a frame every `every` steps."""
    from ..core.ctrnn import CTRNNController
    from ..core.model import Model
    from ..core.randomness import sequence_draws
    from ..core.trial import Trial, needs_repositioning

    model = Model.from_config(cfg)
    group = np.asarray(group, dtype=np.float64)
    controllers = [CTRNNController(g, cfg) for g in group]
    draws = sequence_draws(cfg, len(group), run_seed, stream, generation, sequence_index,
                           len(sequence))
    limit_r = float(cfg["world"]["arena_limit_radius_cm"])
    frames, previous, poses = [], None, None
    for v, env in enumerate(sequence):  # the reference loop (core.trial.run_sequence)
        if needs_repositioning(previous):
            poses = draws[v].start_poses
        trial = Trial(model, draws[v], env, poses)
        d = draws[v]
        while True:
            if trial.step % every == 0 or trial.done:
                green, red = trial.lights
                frames.append(Frame((0, sequence_index, v), env, trial.phase, trial.step,
                                    d.nest_radius, (d.light_x, d.light_y), green, red,
                                    (d.light_x / 2, d.light_y / 2, limit_r), trial.poses.copy(),
                                    nest_grey_of(model.params, env), trial.frozen.copy(),
                                    tuple(roles_so_far(trial)[:2])))
            if trial.done:
                break
            raw = trial.read_sensors()
            trial.advance([c.act(raw[r]) for r, c in enumerate(controllers)])
        previous, poses = trial.record(sequence_index, v), trial.poses.copy()
    return frames


ENV_TASKS = {"A": "majority should forage", "B": "minority should forage"}


def roles_line(f: Frame) -> str:
    """Return the title's second line: who counts as forager / patroller so far."""
    if f.roles is None:
        return ""
    foragers, patrollers = (", ".join(map(str, ids)) or "none" for ids in f.roles)
    if f.phase == 1:
        return "Phase 1: no roles yet (they are decided in Phase 2)"
    if f.phase == 2:
        return f"foragers so far: {foragers} | still patrolling: {patrollers}"
    return f"foragers: {foragers} | patrollers: {patrollers}"


def frame_title(f: Frame) -> str:
    """Return a frame's title: environment, phase, step, and the roles so far."""
    g, s, v = f.trial
    first = (f"Env {f.environment} ({ENV_TASKS.get(f.environment, '')}) | phase {f.phase} | "
             f"step {f.step} | seq {s} trial {v}")
    second = roles_line(f)
    return f"{first}\n{second}" if second else first


def render_gif(frames: list[Frame], out: str | Path, *, fps: int = 15, every: int = 1,
               trail: int = 60, body_radius_cm: float = 3.5, size_px: int = 480) -> Path:
    """Draw the frames (every `every`-th) into an animated GIF at `out`; return its path."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import Circle
    from PIL import Image

    if not frames:
        raise ValueError("no frames to render (was /world/markers recorded?)")
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig = plt.figure(figsize=(size_px / 100, size_px / 100), dpi=100)
    ax = fig.add_axes([0.02, 0.02, 0.96, 0.87])
    images, history = [], {}
    shown = frames[::every]
    if frames[-1] is not shown[-1]:
        shown.append(frames[-1])
    for f in shown:
        history.setdefault(f.trial, []).append(f.poses[:, :2])
        ax.cla()
        cx, cy, lr = f.limit
        ax.set_xlim(cx - lr - 10, cx + lr + 10)
        ax.set_ylim(cy - lr - 10, cy + lr + 10)
        ax.set_aspect("equal")
        ax.set_xticks([])
        ax.set_yticks([])
        ax.add_patch(Circle((cx, cy), lr, fill=False, ls="--", color="0.6"))
        ax.add_patch(Circle((0, 0), f.nest_radius, color=str(f.nest_grey), alpha=0.8))
        ax.add_patch(Circle((0, 0), 4, color="lime" if f.green_on else "#cfe8cf", zorder=3))
        ax.add_patch(Circle(f.light, 4, color="red" if f.red_on else "#f0cccc", zorder=3))
        ax.add_patch(Circle(f.light, 45, fill=False, ls=":", color="red", alpha=0.5))
        past = np.array(history[f.trial][-trail:])  # (T, R, 2)
        for r in range(f.poses.shape[0]):
            ax.plot(past[:, r, 0], past[:, r, 1], "-", lw=1, color=f"C{r}", alpha=0.7)
            x, y, h = f.poses[r]
            frozen = f.frozen is not None and bool(f.frozen[r])
            ax.add_patch(Circle((x, y), body_radius_cm, color="0.5" if frozen else f"C{r}",
                                zorder=4))
            ax.plot([x, x + 2 * body_radius_cm * math.cos(h)],
                    [y, y + 2 * body_radius_cm * math.sin(h)], "k-", lw=1, zorder=5)
            ax.text(x, y, str(r), fontsize=6, color="white", zorder=6, fontweight="bold",
                    ha="center", va="center")
        ax.set_title(frame_title(f), fontsize=8)
        fig.canvas.draw()
        images.append(Image.fromarray(np.asarray(fig.canvas.buffer_rgba())[..., :3]).convert(
            "P", palette=Image.ADAPTIVE, colors=64))
    plt.close(fig)
    images[0].save(out, save_all=True, append_images=images[1:], duration=int(1000 / fps),
                   loop=0, optimize=False)
    return out


__all__ = ["Frame", "frames_from_mcap", "frames_from_evaluation", "frame_title", "render_gif",
           "status_label"]
