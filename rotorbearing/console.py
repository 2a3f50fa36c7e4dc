"""Keep what compiled code prints out of the terminal: fd-level capture of Exudyn's console output.

Exudyn prints from C++ (solver banners, "memory allocations" warnings) straight to the
process's stdout file descriptor, past ``sys.stdout``. :func:`capture_console` points file
descriptors 1 and 2 (or the ones asked for) at a temporary file for the duration of a block
(``os.dup2``), flushes Python's and C's buffers at both ends, and restores them. Every
multibody run captures descriptor 1 (:func:`rotorbearing.multibody.simulate.simulate_multibody`,
so the API too: the text is in ``result.info["console"]``), and the sweep engine captures 1 and 2
around each case into ``cases/<id>.log``. Captures nest: an inner block reads its part of the
outer block's file, so the outer one still gets everything. :func:`warning_lines` picks the
lines that are warnings, and :func:`warning_summary` makes the one line shown at the end of a run.
"""

from __future__ import annotations

import ctypes
import io
import os
import re
import sys
import tempfile
from collections import Counter
from contextlib import contextmanager

__all__ = ["capture_console", "warning_lines", "warning_summary", "report_run_warnings"]

_WARNING = re.compile(r"warn", re.IGNORECASE)
_DIGITS = re.compile(r"\d+")

try:
    _LIBC = ctypes.CDLL(None)
except OSError:  # pragma: no cover - no C library to flush
    _LIBC = None


def _flush_all():
    for stream in (sys.stdout, sys.stderr, sys.__stdout__, sys.__stderr__):
        try:
            if stream is not None:
                stream.flush()
        except (OSError, ValueError):  # pragma: no cover - closed stream
            pass
    if _LIBC is not None:
        _LIBC.fflush(None)


class _Captured:
    text = ""


_STREAMS = {1: "stdout", 2: "stderr"}

#: Files of the captures in progress, outermost first (a nested capture reads its part of the outermost).
_ACTIVE = []


@contextmanager
def capture_console(fds=(1, 2)):
    """Capture everything written to file descriptors ``fds`` (default 1 and 2) inside the block.

    Yields an object whose ``text`` attribute holds the captured output after the block.
    ``sys.stdout`` / ``sys.stderr`` are pointed at the same file for the block (Exudyn's
    ``exudyn.Print`` writes through ``sys.stdout``, which a notebook redirects).
    Inside another capture, the block's text is read from the outer capture's file (which
    keeps it too). Falls back to no capture when the descriptors cannot be duplicated.
    """
    result = _Captured()
    if _ACTIVE:
        fd = _ACTIVE[0].fileno()
        _flush_all()
        start = os.lseek(fd, 0, os.SEEK_END)
        try:
            yield result
        finally:
            _flush_all()
            end = os.lseek(fd, 0, os.SEEK_END)
            result.text = os.pread(fd, end - start, start).decode("utf-8", errors="replace")
        return
    try:
        saved = [os.dup(fd) for fd in fds]
    except OSError:  # pragma: no cover - no fds 1/2 (e.g. a daemon)
        yield result
        return
    names = [_STREAMS[fd] for fd in fds if fd in _STREAMS]
    with tempfile.TemporaryFile() as tmp:
        _flush_all()
        for fd in fds:
            os.dup2(tmp.fileno(), fd)
        # Python-level writers too: exudyn.Print goes through sys.stdout, which a notebook or
        # pytest points elsewhere than file descriptor 1
        stream = io.TextIOWrapper(open(tmp.fileno(), "wb", buffering=0, closefd=False), encoding="utf-8",
                                  errors="replace", write_through=True)
        replaced = {name: getattr(sys, name) for name in names}
        for name in names:
            setattr(sys, name, stream)
        _ACTIVE.append(tmp)
        try:
            yield result
        finally:
            _ACTIVE.pop()
            _flush_all()
            for name, previous in replaced.items():
                setattr(sys, name, previous)
            stream.flush()
            stream.detach()
            for fd, copy in zip(fds, saved):
                os.dup2(copy, fd)
                os.close(copy)
            tmp.seek(0)
            result.text = tmp.read().decode("utf-8", errors="replace")


def warning_lines(text: str) -> list:
    """The non-empty lines of ``text`` that contain "warn" (any case), stripped."""
    return [line.strip() for line in (text or "").splitlines() if line.strip() and _WARNING.search(line)]


def warning_summary(warnings_by_case: dict, where: str = "cases/<id>.log") -> str | None:
    """One line: how many warning lines from how many cases, and the most frequent kind
    (lines that differ only in their numbers are one kind).

    Parameters
    ----------
    warnings_by_case : dict of str -> list of str
        Warning lines of each case (cases without warnings may be left out).
    where : str
        Where the full console output is, for the message.
    """
    lines = [line for case_lines in warnings_by_case.values() for line in case_lines]
    if not lines:
        return None
    kinds = Counter(_DIGITS.sub("#", line) for line in lines)  # "(175044) allocations" ~ "(98) allocations"
    example = {}
    for line in lines:
        example.setdefault(_DIGITS.sub("#", line), line)
    n_cases = sum(1 for case_lines in warnings_by_case.values() if case_lines)
    kind, n_top = kinds.most_common(1)[0]
    top = example[kind] if len(example[kind]) <= 100 else example[kind][:97] + "..."
    others = len(kinds) - 1
    rest = f"; {others} other kind(s)" if others else ""
    return (f"{len(lines)} console warning line(s) from {n_cases} case(s): {n_top}x like {top!r}{rest}; "
            f"full console output in {where}")


def report_run_warnings(result, label: str = "simulate") -> None:
    """Print the one-line :func:`warning_summary` of a single run's captured console
    (``result.info["console"]``) to stderr, prefixed by ``label``; nothing when it holds no warning."""
    import sys

    line = warning_summary({"run": warning_lines(result.info.get("console", ""))}, where='result.info["console"]')
    if line:
        print(f"{label}: {line}", file=sys.stderr)
