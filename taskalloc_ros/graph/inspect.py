"""`taskalloc inspect`: list, echo and hz on the rclpy graph API (what `ros2 topic` does).

Pure helpers (`message_to_dict`, `format_message`, `rate_stats`) take plain values; the rest
take a node and the executor that spins it.
"""
from __future__ import annotations

import importlib
import time

import numpy as np

from .runtime import spin_until


def message_class(type_name: str):
    """Return the class of 'pkg/msg/Type'."""
    package, kind, name = type_name.split("/")
    return getattr(importlib.import_module(f"{package}.{kind}"), name)


def message_to_dict(msg):
    """Return a message as nested plain values (lists for arrays)."""
    if hasattr(msg, "get_fields_and_field_types"):
        return {k: message_to_dict(getattr(msg, k)) for k in msg.get_fields_and_field_types()}
    if isinstance(msg, np.ndarray):
        return msg.tolist()
    if isinstance(msg, (list, tuple)):
        return [message_to_dict(v) for v in msg]
    if isinstance(msg, (bytes, bytearray)):
        return list(msg)
    return msg


def format_message(value, indent: int = 0) -> str:
    """Return a message dict as YAML-like text (the look of `ros2 topic echo`)."""
    pad, lines = "  " * indent, []
    for key, item in value.items():
        if isinstance(item, dict):
            lines.append(f"{pad}{key}:")
            lines.append(format_message(item, indent + 1))
        elif isinstance(item, list) and item and isinstance(item[0], dict):
            lines.append(f"{pad}{key}:")
            for element in item:
                body = format_message(element, indent + 2).lstrip()
                lines.append(f"{pad}- {body}")
        else:
            shown = repr(item) if isinstance(item, str) else item
            lines.append(f"{pad}{key}: {shown}")
    return "\n".join(lines)


def rate_stats(stamps) -> dict:
    """Return {rate, min, max, std_dev, window} of arrival times (seconds), as `ros2 topic hz`."""
    stamps = np.asarray(stamps, dtype=np.float64)
    if len(stamps) < 2:
        return {"rate": 0.0, "min": 0.0, "max": 0.0, "std_dev": 0.0, "window": int(len(stamps))}
    gaps = np.diff(stamps)
    mean = gaps.mean()
    return {"rate": float(1.0 / mean) if mean > 0 else float("inf"), "min": float(gaps.min()),
            "max": float(gaps.max()), "std_dev": float(gaps.std()), "window": int(len(stamps))}


def list_topics(node, executor, *, wait_s: float = 1.0) -> list[tuple]:
    """Return [(topic, types, publishers, subscribers)] after `wait_s` of discovery."""
    spin_until(executor, lambda: False, wait_s)
    own = {node.resolve_topic_name("/rosout"), "/parameter_events"}
    out = []
    for topic, types in sorted(node.get_topic_names_and_types()):
        if topic in own:
            continue
        out.append((topic, list(types), node.count_publishers(topic),
                    node.count_subscribers(topic)))
    return out


def topic_type(node, executor, topic: str, timeout_s: float) -> str:
    """Wait until `topic` appears on the graph; return its type, or raise LookupError."""
    found = {}

    def seen():
        for name, types in node.get_topic_names_and_types():
            if name == topic and types:
                found["type"] = types[0]
                return True
        return False

    if not spin_until(executor, seen, timeout_s, step_s=0.1):
        raise LookupError(f"topic {topic} not found on the graph within {timeout_s:g} s")
    return found["type"]


def subscribe(node, executor, topic: str, callback, *, timeout_s: float):
    """Subscribe to `topic` with the graph's QoS for it; return its type name."""
    from . import qos

    type_name = topic_type(node, executor, topic, timeout_s)
    profile = qos.by_topic(topic)
    node.create_subscription(message_class(type_name), topic, callback, profile)
    return type_name


def echo(node, executor, topic: str, *, count: int = 1, timeout_s: float = 10.0) -> list:
    """Return up to `count` messages of `topic` as dicts (fewer if `timeout_s` passes)."""
    got = []
    subscribe(node, executor, topic, lambda m: got.append(message_to_dict(m)), timeout_s=timeout_s)
    spin_until(executor, lambda: len(got) >= count, timeout_s, step_s=0.02)
    return got[:count]


def hz(node, executor, topic: str, *, duration_s: float = 2.0, timeout_s: float = 10.0) -> dict:
    """Return the rate statistics of `topic` over `duration_s` of listening.

    Listening starts at the first message (waited for up to `timeout_s`), as `ros2 topic hz`
    reports nothing before one arrives: a topic seen in the graph can take a moment more to
    match this subscriber with its publisher.
    """
    stamps = []
    subscribe(node, executor, topic, lambda _m: stamps.append(time.monotonic()),
              timeout_s=timeout_s)
    if spin_until(executor, lambda: bool(stamps), timeout_s, step_s=0.02):
        spin_until(executor, lambda: False, duration_s, step_s=0.02)
    return rate_stats(stamps)
