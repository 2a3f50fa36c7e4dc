"""Failures of the machine, not of the input or the model: a full disk, a quota, a read-only file system, Ctrl-C.

Three kinds of failure end a command, each with its own exit code (:data:`EXIT_CODES`):

- bad input (:class:`~rotorbearing._validation.ParameterError`, exit 2): fix the command;
- a failed model run (exit 1): the run's summary or ``cases/<id>.error.json`` says why;
- an environment failure (:class:`ResourceError`, exit 74, ``EX_IOERR`` of BSD's sysexits.h):
  a file could not be written because the disk is full (``ENOSPC``), a quota is exhausted
  (``EDQUOT``), the file system is read-only (``EROFS``) or a file would exceed the file-size
  limit (``EFBIG``). Nothing is wrong with the input or the model; free space and rerun;
- an interrupt (:class:`Interrupted`, Ctrl-C, exit 130 = 128 + SIGINT, the shell's convention).

The io layer raises :class:`ResourceError` for every write that meets one of
:data:`RESOURCE_ERRNOS` (:func:`resource_error`), the sweep engine stops the run on it instead
of recording a case as failed, and ``rotorbearing.cli`` maps it once to its exit code.
:func:`check_free_space` refuses a run whose estimated output does not fit, with the same
kind of message.
"""

from __future__ import annotations

import errno
import os
import shutil
from pathlib import Path

__all__ = [
    "make_folder",
    "ResourceError",
    "Interrupted",
    "RESOURCE_ERRNOS",
    "EXIT_OK",
    "EXIT_FAILED",
    "EXIT_BAD_INPUT",
    "EXIT_ENVIRONMENT",
    "EXIT_INTERRUPTED",
    "EXIT_CODES",
    "is_resource_error",
    "resource_error",
    "check_free_space",
    "format_bytes",
    "IGNORE_FREE_SPACE_OPTION",
]

EXIT_OK = 0
EXIT_FAILED = 1
EXIT_BAD_INPUT = 2
EXIT_ENVIRONMENT = 74
EXIT_INTERRUPTED = 130

#: Exit code -> meaning (README's table is this one).
EXIT_CODES = {
    EXIT_OK: "success (every case succeeded)",
    EXIT_FAILED: "a model run or some cases failed (listed; a rerun retries them)",
    EXIT_BAD_INPUT: "bad input: an option, file or spec value (named with its allowed range); nothing was run",
    EXIT_ENVIRONMENT: "environment failure: disk full, quota, read-only file system; finished cases are kept",
    EXIT_INTERRUPTED: "interrupted (Ctrl-C, SIGINT); finished cases are kept, rerun to resume",
}

#: errno values that mean "the machine cannot store this", not "the input or the model is wrong".
RESOURCE_ERRNOS = frozenset(
    e for e in (getattr(errno, name, None) for name in ("ENOSPC", "EDQUOT", "EROFS", "EFBIG")) if e is not None
)

#: The option of campaigns and sweeps that skips the free-space check.
IGNORE_FREE_SPACE_OPTION = "--ignore-free-space"

_ADVICE = "free space (or choose another --out) and rerun the same command: what was written is kept and reused"


class ResourceError(RuntimeError):
    """A file could not be written because of the machine (disk full, quota, read-only), not the input.

    Attributes
    ----------
    path : Path or None
        The file or folder that could not be written.
    errno : int or None
        The operating system's error number (``errno.ENOSPC``, ...).
    """

    def __init__(self, message, *, path=None, errno=None):
        super().__init__(message)
        self.path = None if path is None else Path(path)
        self.errno = errno

    def __reduce__(self):  # keep path and errno through pickling (worker processes)
        return (_rebuild_resource_error, (str(self), self.path, self.errno))


def _rebuild_resource_error(message, path, err):
    return ResourceError(message, path=path, errno=err)


class Interrupted(KeyboardInterrupt):
    """Ctrl-C (SIGINT) stopped a run; the message says what was kept and how to resume."""


def is_resource_error(exc) -> bool:
    """True for a :class:`ResourceError` or an OSError whose errno is in :data:`RESOURCE_ERRNOS`."""
    if isinstance(exc, ResourceError):
        return True
    return isinstance(exc, OSError) and exc.errno in RESOURCE_ERRNOS


def _reason(err) -> str:
    if err == errno.ENOSPC:
        return "no space left on the device"
    if err == getattr(errno, "EDQUOT", None):
        return "disk quota exceeded"
    if err == errno.EROFS:
        return "the file system is read-only"
    if err == errno.EFBIG:
        return "the file would exceed the file-size limit"
    return os.strerror(err) if err else "write failed"


def resource_error(exc: OSError, path, what: str | None = None) -> ResourceError:
    """A :class:`ResourceError` for ``exc`` (an OSError of :data:`RESOURCE_ERRNOS`) met writing ``path``.

    Parameters
    ----------
    exc : OSError
        The error of the write.
    path : path-like
        The file (or folder) being written.
    what : str, optional
        What the file is, for the message (default: its name).

    Examples
    --------
    >>> import errno
    >>> str(resource_error(OSError(errno.ENOSPC, "No space left on device"), "/data/out/summary.csv"))
    'cannot write summary.csv in /data/out: no space left on the device; free space (or choose another --out) and rerun the same command: what was written is kept and reused'
    """
    path = Path(path)
    label = what or path.name
    return ResourceError(f"cannot write {label} in {path.parent}: {_reason(exc.errno)}; {_ADVICE}",
                         path=path, errno=exc.errno)


def make_folder(folder, path=None, what: str | None = None) -> Path:
    """Create ``folder`` (and its parents); a full or read-only disk raises :class:`ResourceError`.

    Parameters
    ----------
    folder : path-like
        The folder to create (nothing happens if it exists).
    path, what : optional
        The file the message names (default ``folder``) and what it is (:func:`resource_error`).
    """
    folder = Path(folder)
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        if is_resource_error(exc):
            raise resource_error(exc, folder if path is None else path, what) from None
        raise
    return folder


def format_bytes(n: float) -> str:
    """``1536 -> '1.5 kB'`` (powers of 1000)."""
    for unit in ("B", "kB", "MB", "GB", "TB"):
        if abs(n) < 1000 or unit == "TB":
            return f"{n:.0f} {unit}" if unit == "B" else f"{n:.1f} {unit}"
        n /= 1000.0


def check_free_space(folder, need_bytes: float, what: str) -> None:
    """Raise :class:`ResourceError` when the file system of ``folder`` has less than ``need_bytes`` free.

    Parameters
    ----------
    folder : path-like
        An existing folder on the target file system.
    need_bytes : float
        Estimated size of the output [bytes].
    what : str
        What will be written (``"14 cases of load comparison"``), for the message.
    """
    free = shutil.disk_usage(folder).free
    if free < need_bytes:
        raise ResourceError(
            f"not enough free space in {folder} for {what}: about {format_bytes(need_bytes)} needed (estimate), "
            f"{format_bytes(free)} free; free space or choose another --out, or pass "
            f"{IGNORE_FREE_SPACE_OPTION} to start anyway (a run that fills the disk stops cleanly, keeping its "
            "finished cases)",
            path=Path(folder), errno=errno.ENOSPC)
