"""Ctrl-C that reaches Python even through compiled code, and worker processes that leave it to their parent.

Exudyn calls the model's Python user functions from C++; a ``KeyboardInterrupt`` raised in
one is caught there and turned into "DYNAMIC SOLVER FAILED", so without help a Ctrl-C would
be recorded as a failed model run. :func:`interrupt_guard` notes every SIGINT that arrives
inside its block and raises ``KeyboardInterrupt`` at the end of the block if one did,
whatever the compiled code made of it; code that turns exceptions into failed results asks
:func:`interrupt_requested` first.

:func:`enable_ctrl_c` makes SIGINT raise ``KeyboardInterrupt`` in a process that inherited
it ignored (a shell starts background jobs so), and :func:`ignore_in_worker` is the
initializer of worker processes: a Ctrl-C from a terminal goes to the whole process group,
and the parent, not each worker, decides how the run stops.
"""

from __future__ import annotations

import _thread
import signal
import threading
from contextlib import contextmanager

__all__ = ["interrupt_guard", "interrupt_requested", "enable_ctrl_c", "ignore_in_worker"]

_state = {"depth": 0, "requested": False}

#: Delay before a SIGINT that arrived inside a finalizer is delivered again [s].
FINALIZER_RETRY_S = 0.05


def _in_finalizer(frame) -> bool:
    """True when ``frame`` runs inside an object's ``__del__`` (where an exception would be ignored)."""
    while frame is not None:
        if frame.f_code.co_name == "__del__":
            return True
        frame = frame.f_back
    return False


def interrupt_requested() -> bool:
    """True when a SIGINT arrived inside the current :func:`interrupt_guard` block."""
    return _state["requested"]


def enable_ctrl_c() -> None:
    """Let SIGINT raise KeyboardInterrupt (Python's default), also where it was inherited ignored."""
    if threading.current_thread() is threading.main_thread():
        signal.signal(signal.SIGINT, signal.default_int_handler)


def ignore_in_worker() -> None:
    """Initializer of worker processes: ignore SIGINT (the parent stops the workers)."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)


@contextmanager
def interrupt_guard():
    """Re-raise at the end of the block a SIGINT that arrived inside it, even if compiled code swallowed it.

    Does nothing outside the main thread or where SIGINT is ignored (worker processes) or
    not handled by Python. Nested blocks share the outer block's note.

    Examples
    --------
    >>> with interrupt_guard():
    ...     pass
    """
    if _state["depth"] > 0:  # nested: the outer block notes and re-raises
        _state["depth"] += 1
        try:
            yield
        finally:
            _state["depth"] -= 1
        return
    previous = signal.getsignal(signal.SIGINT)
    if threading.current_thread() is not threading.main_thread() or not callable(previous):
        yield
        return

    def on_sigint(signum, frame):
        _state["requested"] = True
        if _in_finalizer(frame):
            # an exception raised inside a finalizer (a garbage-collected numba/llvmlite object, say)
            # is printed as "Exception ignored" and lost: deliver the signal again once it has returned
            threading.Timer(FINALIZER_RETRY_S, _thread.interrupt_main).start()
            return
        previous(signum, frame)

    _state["depth"], _state["requested"] = 1, False
    signal.signal(signal.SIGINT, on_sigint)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)
        _state["depth"] = 0
        requested, _state["requested"] = _state["requested"], False
        if requested:
            raise KeyboardInterrupt
