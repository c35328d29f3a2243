"""The process's stop flag: set by Ctrl-C (SIGINT) and SIGTERM, read by every spin loop.

Plain Python (no rclpy), so that a node process can start recording Ctrl-C before its heavy
imports: an extension module that is being imported (numpy's, rclpy's) can swallow the
KeyboardInterrupt a Ctrl-C raises there, and the node would then start and spin on, deaf to
the Ctrl-C it was sent. `record_early()` (called by `taskalloc_ros.nodes` on import) keeps
Python's behaviour, a KeyboardInterrupt, and also sets the flag; `runtime.run_node` then
swaps in `on_signal`, which only sets it, and stops at once if it is set already.
"""
import signal
import threading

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
