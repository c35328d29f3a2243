"""The process's stop flag: set by Ctrl-C (SIGINT) and SIGTERM, read by every spin loop.

Plain Python (no rclpy), so that a node process can start recording Ctrl-C before its heavy
imports: an extension module that is being imported (numpy's, rclpy's) can swallow the
KeyboardInterrupt a Ctrl-C raises there, and the node would then start and spin on, deaf to
the Ctrl-C it was sent. `record_early()` (called by `taskalloc_ros.nodes` on import) keeps
Python's behaviour, a KeyboardInterrupt, and also sets the flag; `runtime.run_node` then
swaps in `on_signal`, which only sets it, and stops at once if it is set already.

`watch(grace_s)` (run_node) is the last resort: a thread woken by the signal itself (through
`signal.set_wakeup_fd`, so even while the main thread is blocked in rclpy's C++) that, if the
process has not ended `grace_s` after the signal (or after its clean-up began, for nodes that
finish their own work first), prints every thread's stack and exits. A node that reads its
own config (overlays) sets its grace with `set_grace` (runtime.declare_config).

That thread is Python, so it needs the GIL to wake from its sleep; a main thread blocked in C++
that holds the GIL (seen once: rclpy's destroy_node under Fast DDS) would keep it asleep. So
the watch also arms faulthandler's watchdog (`faulthandler.dump_traceback_later`, a C thread
that needs no GIL) for graph.stop_backstop_s after the grace: it prints the stacks under
"Timeout (h:mm:ss)!" and exits with code 1.
"""
import faulthandler
import os
import signal
import sys
import threading
import time

_stop = threading.Event()


def stopping() -> bool:
    """Return whether this process was asked to stop (Ctrl-C or SIGTERM)."""
    return _stop.is_set()


def on_signal(_sig, _frame):
    """Set the flag only: the spin loops end at their next turn, no callback is cut off."""
    _stop.set()


def _record_and_interrupt(sig, frame):
    _stop.set()
    signal.default_int_handler(sig, frame)


def record_early() -> None:
    """Where Ctrl-C has Python's default handler (in the main thread), also set the flag."""
    if (threading.current_thread() is threading.main_thread()
            and signal.getsignal(signal.SIGINT) is signal.default_int_handler):
        signal.signal(signal.SIGINT, _record_and_interrupt)


# What a node's stderr says when a last resort ended it: the watch's own line, or faulthandler's.
LAST_RESORT_MARKS = ("after the stop signal", "Timeout (")


def needed_last_resort(stderr_text: str) -> bool:
    """Return whether a node's stderr shows that the watch or its backstop ended it."""
    return any(mark in stderr_text for mark in LAST_RESORT_MARKS)


_cleanup = threading.Event()
_watching = False
_grace_s = None     # watch() sets them (graph.stop_grace_s, graph.stop_backstop_s)
_backstop_s = None


def set_grace(grace_s: float, backstop_s: float) -> None:
    """Set how long the watch waits, and its backstop after that (the node's own config)."""
    global _grace_s, _backstop_s
    _grace_s, _backstop_s = float(grace_s), float(backstop_s)


def _arm_backstop() -> None:
    """Arm faulthandler's watchdog (needs no GIL): stacks and exit code 1 after grace + backstop."""
    faulthandler.dump_traceback_later(_grace_s + _backstop_s, exit=True)


def cleanup_started() -> None:
    """Tell the watch (see `watch`) that the node's clean-up has begun."""
    _cleanup.set()
    if _watching and stopping():
        _arm_backstop()  # here, in the main thread: the clean-up is what may hold the GIL


def watch(grace_s: float, backstop_s: float, *, from_signal: bool) -> None:
    """Exit the process (code 0, stacks on stderr) if it outlives a stop signal by grace_s.

    from_signal: count from the signal (nodes that only spin), else from the clean-up's start
    (nodes such as the manager, which end their own work first). Main thread only. If the
    watch's thread cannot run then, faulthandler's watchdog ends it backstop_s later (code 1).
    """
    global _watching
    if _watching:
        return
    _watching = True
    set_grace(grace_s, backstop_s)
    read_fd, write_fd = os.pipe()
    os.set_blocking(write_fd, False)
    signal.set_wakeup_fd(write_fd, warn_on_full_buffer=False)

    def countdown():
        os.read(read_fd, 1)               # a signal with a Python handler arrived
        _stop.set()
        if not from_signal:
            _cleanup.wait()
        _arm_backstop()
        grace = _grace_s
        time.sleep(grace)
        sys.stderr.write(f"[{os.getpid()}] still running {grace:g} s after the stop signal"
                         f"{'' if from_signal else ' and the start of its clean-up'} "
                         "(graph.stop_grace_s); every thread's stack, then exit:\n")
        sys.stderr.flush()
        faulthandler.dump_traceback(all_threads=True)
        os._exit(0)

    threading.Thread(target=countdown, name="stop-watch", daemon=True).start()
