"""Private ROS_DOMAIN_IDs for graphs that must not meet any other (evaluation, replays).

Two graphs on one domain would share the topics (two simulators answering one manager), so
`evaluate_groups_graph` and `replay_group` run their graph on a domain of its own, claimed
with a lock file for as long as the graph lives. `taskalloc launch` stays on the user's
domain, where the ROS tools look.
"""
from __future__ import annotations

import fcntl
import os
from pathlib import Path

# Valid ROS 2 domain ids are 0-101 and 215-232; 0 (everyone's default) is left out.
POOL = list(range(1, 102)) + list(range(215, 233))


class DomainClaim:
    """A claimed domain id; release() (or garbage collection) gives it back."""

    def __init__(self, domain: int, lock):
        self.domain, self._lock = domain, lock

    def release(self) -> None:
        if self._lock is not None:
            self._lock.close()
            self._lock = None


def claim_domain() -> DomainClaim:
    """Claim a domain id no other graph of this machine uses (not the current one)."""
    current = os.environ.get("ROS_DOMAIN_ID", "0")
    folder = Path(os.environ.get("TMPDIR", "/tmp"))
    start = (os.getpid() * 7) % len(POOL)
    for k in range(len(POOL)):
        domain = POOL[(start + k) % len(POOL)]
        if str(domain) == current:
            continue
        lock = open(folder / f"taskalloc_ros-graph-domain-{domain}.lock", "w")
        try:
            fcntl.flock(lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            lock.close()
            continue
        # a test run's domain (test/conftest.py) is locked under another name: skip it too
        other = folder / f"taskalloc_ros-test-domain-{domain}.lock"
        if other.exists():
            try:
                with open(other) as f:
                    fcntl.flock(f, fcntl.LOCK_EX | fcntl.LOCK_NB)
                    fcntl.flock(f, fcntl.LOCK_UN)
            except OSError:
                lock.close()
                continue
        return DomainClaim(domain, lock)
    raise RuntimeError("no free ROS_DOMAIN_ID for a private graph")
