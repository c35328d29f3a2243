"""Helper process for test_foundation's cross-process DDS test (not a test module).

  python dds_peer.py talker TOPIC   publishes RobotSensors on TOPIC until the listener
                                    acknowledges on TOPIC_ack (handshake: matching is
                                    one-sided at first, so keep publishing until heard).
  python dds_peer.py listener TOPIC waits for one RobotSensors, checks it, prints
                                    RECEIVED ..., then acknowledges for a while, then
                                    prints the addresses its UDP sockets are bound to.
Both give up after TIMEOUT seconds (exit code 2).
"""
import os
import socket
import struct
import sys
import time

from taskalloc_ros import ros_env

ros_env.apply_defaults()

import rclpy  # noqa: E402
from rclpy.qos import QoSProfile, ReliabilityPolicy  # noqa: E402
from std_msgs.msg import String  # noqa: E402
from taskalloc_msgs.msg import RobotSensors  # noqa: E402

TIMEOUT = 20.0
IR = [0.1 + 0.2, 1.0 / 3.0, 0.0, 1e-300, 0.5, 0.25, 0.125, 1.0]  # float64 must survive exactly
CAMERA = [1, 0, 0, 0, 1, 0, 0, 0, 1]


def talker(topic):
    node = rclpy.create_node("foundation_talker")
    qos = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE)
    pub = node.create_publisher(RobotSensors, topic, qos)
    acked = []
    node.create_subscription(String, topic + "_ack", lambda m: acked.append(m.data), qos)
    deadline = time.monotonic() + TIMEOUT
    step = 0
    while not acked and time.monotonic() < deadline:
        msg = RobotSensors()
        msg.header.frame_id = "robot_3"
        msg.header.stamp.sec = 12
        msg.header.stamp.nanosec = 500_000_000
        msg.robot_id = 3
        msg.step = step
        msg.ir = IR
        msg.floor = 0.5
        msg.camera = CAMERA
        msg.frozen = True
        pub.publish(msg)
        step += 1
        rclpy.spin_once(node, timeout_sec=0.05)
    print(f"TALKER acked={bool(acked)} published={step}", flush=True)
    return 0 if acked else 2


def listener(topic):
    node = rclpy.create_node("foundation_listener")
    qos = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE)
    got = []
    node.create_subscription(RobotSensors, topic, got.append, qos)
    ack = node.create_publisher(String, topic + "_ack", qos)
    deadline = time.monotonic() + TIMEOUT
    while not got and time.monotonic() < deadline:
        rclpy.spin_once(node, timeout_sec=0.05)
    if not got:
        print("LISTENER timed out", flush=True)
        return 2
    m = got[0]
    ok = (m.robot_id == 3 and m.header.frame_id == "robot_3" and m.header.stamp.sec == 12
          and m.header.stamp.nanosec == 500_000_000 and list(m.ir) == IR and m.floor == 0.5
          and list(m.camera) == CAMERA and m.frozen is True)
    print(f"RECEIVED step={m.step} fields_ok={ok}", flush=True)
    # acknowledge until the talker has surely heard it (it exits on the first ack)
    end = time.monotonic() + 1.5
    while time.monotonic() < end:
        ack.publish(String(data="ok"))
        rclpy.spin_once(node, timeout_sec=0.05)
    print(f"UDP_ADDRESSES={','.join(udp_addresses())}", flush=True)
    return 0 if ok else 1


def udp_addresses():
    """Return the IPv4 addresses this process's UDP sockets are bound to (/proc, Linux)."""
    inodes = set()
    for fd in os.listdir("/proc/self/fd"):
        try:
            target = os.readlink(f"/proc/self/fd/{fd}")
        except OSError:
            continue
        if target.startswith("socket:["):
            inodes.add(target[8:-1])
    addresses = set()
    with open("/proc/self/net/udp") as table:
        for line in list(table)[1:]:
            fields = line.split()
            if fields[9] in inodes:
                address = int(fields[1].split(":")[0], 16)
                addresses.add(socket.inet_ntoa(struct.pack("<I", address)))
    return sorted(addresses)


def main():
    role, topic = sys.argv[1], sys.argv[2]
    rclpy.init()
    try:
        return {"talker": talker, "listener": listener}[role](topic)
    finally:
        rclpy.try_shutdown()


if __name__ == "__main__":
    sys.exit(main())
