"""Record the graph's topics to MCAP (the file format of `ros2 bag` and Foxglove).

Messages are stored as the CDR bytes DDS carried (raw subscriptions, as rosbag2 does), each
channel with its `ros2msg` schema: the .msg text of the type followed by the definitions of
every type it uses, which is what the mcap-ros2 reader and Foxglove need to decode them.
"""
from __future__ import annotations

import importlib
import re
import time
from pathlib import Path

from mcap.writer import CompressionType, Writer

from . import contract
from .contract import contract_topics

PRIMITIVES = {"bool", "byte", "char", "float32", "float64", "int8", "uint8", "int16", "uint16",
              "int32", "uint32", "int64", "uint64", "string", "wstring"}
SEPARATOR = "=" * 80


def _share_dirs(package: str) -> list[Path]:
    import os

    dirs = []
    try:
        from ament_index_python.packages import get_package_share_directory

        dirs.append(Path(get_package_share_directory(package)))
    except Exception:  # not in the ament index
        pass
    for prefix in os.environ.get("AMENT_PREFIX_PATH", "").split(os.pathsep):
        if prefix:
            dirs.append(Path(prefix) / "share" / package)
    import sys

    dirs.append(Path(sys.prefix) / "share" / package)
    return dirs


def msg_text(type_name: str) -> str:
    """Return the .msg text of 'pkg/msg/Type' (or 'pkg/Type'), or raise LookupError."""
    package, _, name = type_name.replace("/msg/", "/").partition("/")
    for folder in _share_dirs(package):
        path = folder / "msg" / f"{name}.msg"
        if path.is_file():
            return path.read_text(encoding="utf-8")
    raise LookupError(f"no .msg file for {type_name}")


def _field_types(text: str, package: str) -> list[str]:
    """Return the non-primitive types a .msg text uses, as 'pkg/Type'."""
    out = []
    for line in text.splitlines():
        line = line.split("#", 1)[0].strip()
        if not line:
            continue
        kind = re.split(r"[\[<\s]", line, maxsplit=1)[0]
        if kind in PRIMITIVES:  # (constants, `TYPE NAME=VALUE`, are always primitive)
            continue
        if kind == "Header":
            kind = "std_msgs/Header"
        out.append(kind if "/" in kind else f"{package}/{kind}")
    return out


def message_definition(type_name: str) -> str:
    """Return the ros2msg schema text of a type: its .msg, then each dependency's (once)."""
    main = type_name.replace("/msg/", "/")
    parts, seen, queue = [msg_text(main)], {main}, []
    queue.extend(_field_types(parts[0], main.split("/")[0]))
    while queue:
        dep = queue.pop(0).replace("/msg/", "/")
        if dep in seen:
            continue
        seen.add(dep)
        text = msg_text(dep)
        parts.append(f"{SEPARATOR}\nMSG: {dep}\n{text}")
        queue.extend(_field_types(text, dep.split("/")[0]))
    return "\n".join(p.rstrip("\n") for p in parts) + "\n"


def message_class(type_name: str):
    """Return the Python class of 'pkg/msg/Type'."""
    package, _, name = type_name.replace("/msg/", "/").partition("/")
    return getattr(importlib.import_module(f"{package}.msg"), name)


class BagWriter:
    """An MCAP file of ROS 2 messages (CDR bytes), one channel per topic."""

    def __init__(self, path: str | Path):
        self.path = Path(path)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self._file = open(self.path, "wb")
        self._writer = Writer(self._file, compression=CompressionType.ZSTD)
        self._writer.start(profile="ros2", library="taskalloc_ros")
        self._schemas: dict[str, int] = {}
        self._channels: dict[str, int] = {}
        self.counts: dict[str, int] = {}

    def channel(self, topic: str, type_name: str) -> int:
        """Register a topic (and its type's schema) once; return its channel id."""
        if topic not in self._channels:
            if type_name not in self._schemas:
                self._schemas[type_name] = self._writer.register_schema(
                    name=type_name, encoding="ros2msg",
                    data=message_definition(type_name).encode())
            self._channels[topic] = self._writer.register_channel(
                topic=topic, message_encoding="cdr", schema_id=self._schemas[type_name])
            self.counts[topic] = 0
        return self._channels[topic]

    def write(self, topic: str, type_name: str, data: bytes, log_time_ns: int | None = None):
        now = time.time_ns() if log_time_ns is None else int(log_time_ns)
        channel = self.channel(topic, type_name)
        self._writer.add_message(channel_id=channel, log_time=now, data=bytes(data),
                                 publish_time=now, sequence=self.counts[topic])
        self.counts[topic] += 1

    def close(self) -> None:
        if self._file is not None:
            self._writer.finish()
            self._file.close()
            self._file = None


class Recorder:
    """Subscribe (raw) to topics on a node and write every message to a BagWriter."""

    def __init__(self, node, bag: BagWriter, topics: dict):
        from . import qos

        self.bag, self.fitness = bag, 0
        for topic, type_name in topics.items():
            bag.channel(topic, type_name)
            profile = qos.PHASE if topic == f"/{contract.PHASE}" else qos.RECORD
            node.create_subscription(message_class(type_name), topic,
                                     self._writer(topic, type_name), profile, raw=True)

    def _writer(self, topic, type_name):
        is_fitness = topic == f"/{contract.FITNESS}"

        def write(data):
            self.bag.write(topic, type_name, data)
            if is_fitness:
                self.fitness += 1
        return write


def default_topics(robots: int) -> dict:
    """Return the topics `taskalloc record` writes: the contract's, plus /evolution/progress."""
    topics = contract_topics(robots)
    topics[f"/{contract.PROGRESS}"] = "taskalloc_msgs/msg/EvolutionProgress"
    return topics


def read_bag(path: str | Path, topics=None):
    """Yield (topic, decoded message, log_time_ns) from an MCAP file, in log-time order."""
    from mcap.reader import make_reader
    from mcap_ros2.decoder import DecoderFactory

    with open(path, "rb") as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        for _schema, channel, message, decoded in reader.iter_decoded_messages(topics=topics):
            yield channel.topic, decoded, message.log_time
