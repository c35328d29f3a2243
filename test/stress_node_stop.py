"""Stress: Ctrl-C five controller nodes at random moments of their start; every one must stop.

    python test/stress_node_stop.py [--iterations 45] [--earliest 0.8] [--latest 2.2]

Not collected by pytest (a measurement, a few minutes). Each iteration starts five
rule_based_controller processes, sends each SIGINT after a random delay in
[earliest, latest] s (the window of their imports and rclpy start on 2 cores), and waits 15 s
for them; one still running is sent SIGABRT (faulthandler prints its stack on stderr) and
counted as deaf; one whose stderr says it needed graph.stop_grace_s's last resort (or its
backstop, graph.stop_backstop_s) is counted apart. It found the Ctrl-C an extension module
swallows during a node's imports (taskalloc_ros.graph.stop_signal).
"""
import argparse
import random
import signal
import subprocess
import sys
import tempfile
import time

from taskalloc_ros.graph.stop_signal import needed_last_resort


def one_iteration(delay, log_dir, iteration):
    procs = [subprocess.Popen(
        [sys.executable, "-m", "taskalloc_ros.nodes.rule_based_controller",
         "--ros-args", "-r", f"__ns:=/robot_{r}"], stdout=subprocess.DEVNULL,
        stderr=open(f"{log_dir}/iteration{iteration}_robot{r}.txt", "w")) for r in range(5)]
    time.sleep(delay)
    for p in procs:
        p.send_signal(signal.SIGINT)
    deaf = 0
    for p in procs:
        try:
            p.wait(15)
        except subprocess.TimeoutExpired:
            deaf += 1
            p.send_signal(signal.SIGABRT)
            p.wait()
    graced = sum(needed_last_resort(open(f"{log_dir}/iteration{iteration}_robot{r}.txt").read())
                 for r in range(5))
    return deaf, graced


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--iterations", type=int, default=45)
    parser.add_argument("--earliest", type=float, default=0.8)
    parser.add_argument("--latest", type=float, default=2.2)
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args()
    rng = random.Random(args.seed)
    log_dir = tempfile.mkdtemp(prefix="stress_node_stop_")
    deaf = graced = 0
    for i in range(args.iterations):
        n, g = one_iteration(rng.uniform(args.earliest, args.latest), log_dir, i)
        deaf, graced = deaf + n, graced + g
        if n or g:
            print(f"iteration {i}: {n} node(s) still running 15 s after Ctrl-C, {g} stopped by "
                  f"the stop grace (stacks in {log_dir}/iteration{i}_robot*.txt)", flush=True)
    print(f"{deaf} of {5 * args.iterations} nodes deaf to Ctrl-C, {graced} stopped only by "
          f"graph.stop_grace_s; logs in {log_dir}")
    return 1 if deaf or graced else 0


if __name__ == "__main__":
    raise SystemExit(main())
