"""Ctrl-C that reaches Python even through compiled code, and worker processes that leave it to their parent.

Exudyn calls the model's Python user functions from C++; a ``KeyboardInterrupt`` raised in
one is caught there and turned into "DYNAMIC SOLVER FAILED", so without help a Ctrl-C would
be recorded as a failed model run. :func:`interrupt_guard` notes every SIGINT that arrives
inside its block and raises ``KeyboardInterrupt`` at the end of the block if one did,
whatever the compiled code made of it; code that turns exceptions into failed results asks
:func:`interrupt_requested` first.

Two places must not see the exception at all, and there the guard only notes the SIGINT and
delivers it again once they have returned: an object's ``__del__`` (Python prints "Exception
ignored" and drops it) and llvmlite, numba's binding to LLVM, whose ctypes callbacks (the
object cache that saves and loads compiled kernels) return garbage to C when interrupted and
the process dies of a segmentation fault (seen once in ``simulate``, on a cold numba cache).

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

#: Delay before a SIGINT that arrived where it must not raise is delivered again [s].
FINALIZER_RETRY_S = 0.05

#: Packages whose code calls back into Python from C through ctypes, where an exception
#: raised by the SIGINT handler corrupts the C caller (llvmlite: a segmentation fault).
NO_RAISE_PACKAGES = ("llvmlite",)


def _must_not_raise(frame) -> bool:
    """True when ``frame`` or a caller runs in a ``__del__`` or in a :data:`NO_RAISE_PACKAGES` module."""
    while frame is not None:
        if frame.f_code.co_name == "__del__":
            return True
        module = frame.f_globals.get("__name__") or ""
        if module.split(".", 1)[0] in NO_RAISE_PACKAGES:
            return True
        frame = frame.f_back
    return False


def _deliver_again() -> None:
    """Deliver a deferred SIGINT to the main thread, unless its guard has ended (and raised) meanwhile."""
    if _state["depth"] > 0:
        _thread.interrupt_main()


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
        if _must_not_raise(frame):
            # in a finalizer the exception would be printed as "Exception ignored" and lost, in an
            # llvmlite callback it would crash the process: deliver the signal again once out of it
            threading.Timer(FINALIZER_RETRY_S, _deliver_again).start()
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
