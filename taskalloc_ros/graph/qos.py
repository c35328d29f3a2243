"""Every QoS profile of the node graph, in one place."""
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy


def _reliable(depth, durability=DurabilityPolicy.VOLATILE):
    return QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=depth,
                      reliability=ReliabilityPolicy.RELIABLE, durability=durability)


# /robot_<i>/sensors and /robot_<i>/wheels: the lockstep contract (reliable, keep-last 10).
SENSORS = _reliable(10)
WHEELS = _reliable(10)
# /fitness: one message per finished trial, kept for late subscribers (a manager whose reader
# matched late still gets its result; it picks its trial by request_id).
FITNESS = _reliable(100, DurabilityPolicy.TRANSIENT_LOCAL)
# /trial/phase: latched, so a late subscriber learns the current phase.
PHASE = _reliable(1, DurabilityPolicy.TRANSIENT_LOCAL)
# /clock: reliable keep-last 1 matches both reliable and best-effort clock subscribers.
CLOCK = _reliable(1)
# /world/markers: a picture every graph.markers_every steps (deep enough for a recorder).
MARKERS = _reliable(10)
# /evolution/progress: one message per generation.
PROGRESS = _reliable(10)
# Recorder / inspect subscriptions: reliable and deep, to keep what the graph publishes.
RECORD = _reliable(1000)


def by_topic(topic: str) -> QoSProfile:
    """Return the profile a subscriber of `topic` (absolute name) should use."""
    if topic.endswith("/sensors") or topic.endswith("/wheels"):
        return SENSORS
    return {"/fitness": FITNESS, "/trial/phase": PHASE, "/clock": CLOCK,
            "/world/markers": MARKERS, "/evolution/progress": PROGRESS}.get(topic, RECORD)
