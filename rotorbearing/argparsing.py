"""Command-line parsing shared by every command and study: negative numbers, counts, output folders.

* :class:`ArgumentParser` takes ``--slope -7.2e-4`` (and ``-1e3``, ``-.5``, ``-inf``) as a
  value; plain argparse only recognises ``-7`` and ``-7.2`` and reads ``-7.2e-4`` as an
  unknown option.
* :func:`check_count` rejects 0 and negatives for options that count something (no silent
  replacement of 0 by a default).
* :func:`check_out_dir` checks an output folder before anything is computed: not a file,
  creatable, and writable (a probe file is created and removed by
  :func:`rotorbearing.kernels.probe_writable`, which also catches a read-only file system for root,
  who passes every permission check).
"""

from __future__ import annotations

import argparse
import errno
import os
import re
from pathlib import Path

from rotorbearing._validation import ParameterError, check_int
from rotorbearing.faults import resource_error

__all__ = ["ArgumentParser", "check_count", "check_out_dir", "NEGATIVE_NUMBER"]

#: A negative number as an option value: -7, -7.2, -.5, -7.2e-4, -1E3, -inf, -nan.
NEGATIVE_NUMBER = re.compile(r"^-(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?$|^-(?:inf|infinity|nan)$", re.IGNORECASE)


class ArgumentParser(argparse.ArgumentParser):
    """argparse.ArgumentParser that reads any negative number (``-7.2e-4``) as a value, not an option.

    Sub-parsers made with ``add_subparsers().add_parser`` are of the same class.
    """

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self._negative_number_matcher = NEGATIVE_NUMBER


def check_count(option: str, value, *, lo: int = 1, hi: int | None = None):
    """``value`` (None passes through: "use the default") as an int >= ``lo``; 0 is not a default."""
    if value is None:
        return None
    return check_int(option, value, lo=lo, hi=hi)


def check_out_dir(path, option: str = "--out") -> Path:
    """Make sure ``path`` is, or can become, a writable folder; create it.

    Parameters
    ----------
    path : path-like
        The output folder.
    option : str
        Name used in the message.

    Returns
    -------
    Path

    Raises
    ------
    ParameterError
        When ``path`` is a file, lies under a file, cannot be created, or a probe file
        cannot be written into it. Folders created by the check are removed again on failure.
    ResourceError
        When the folder cannot be created for want of space or quota (an environment failure,
        not bad input; a read-only file system stays a ParameterError: the folder was chosen).
    """
    out = Path(path)
    if out.exists() and not out.is_dir():
        raise ParameterError(f"{option} {out} is a file, not a folder")
    missing = []
    anc = out
    while not anc.exists():
        missing.append(anc)
        if anc.parent == anc:
            break
        anc = anc.parent
    if anc.exists() and not anc.is_dir():
        raise ParameterError(f"{option} {out} cannot be created: {anc} is a file, not a folder")
    if anc.exists() and not os.access(anc, os.W_OK | os.X_OK):
        raise ParameterError(f"{option} {out} cannot be written: {anc} is not writable")
    from rotorbearing.kernels import probe_writable  # the package's one write probe (also the numba cache's)

    try:
        probe_writable(out)
    except OSError as exc:
        for d in missing:  # innermost first
            try:
                d.rmdir()
            except OSError:
                pass
        if exc.errno in (errno.ENOSPC, getattr(errno, "EDQUOT", errno.ENOSPC)):  # the machine, not the input
            raise resource_error(exc, out / ".write-probe", f"{option} folder {out}") from None
        reason = exc.strerror or str(exc)
        raise ParameterError(f"{option} {out} cannot be created or written ({reason})") from None
    return out
