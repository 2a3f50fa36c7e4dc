"""One run per output folder: a lock file holding the owner's pid.

:func:`out_dir_lock` creates ``<out>/.rotorbearing.lock`` exclusively (``O_CREAT | O_EXCL``)
with the owner's pid, host and start time, and removes it when the run ends. A second
run on the same folder is refused with :class:`OutDirBusy` (a ParameterError, so the CLI
exits 2) naming the owner. A lock whose pid no longer runs on this host is stale: it is
replaced, and a note says so. A lock file that holds no owner (empty or damaged, as a
crash between creating and writing it, or a disk error, leaves it) and is older than
:data:`WRITING_GRACE_S` is set aside (renamed ``.rotorbearing.lock.invalid-<time>``) with a
note and replaced. The lock is re-entrant within one process (a campaign that wraps the
engine holds it once). A lock that cannot be written for want of space raises
:class:`~rotorbearing.faults.ResourceError` and leaves no lock file behind.
"""

from __future__ import annotations

import json
import os
import socket
import sys
import time
from contextlib import contextmanager
from pathlib import Path

from rotorbearing._validation import ParameterError
from rotorbearing.faults import is_resource_error, make_folder, resource_error

__all__ = ["LOCK_NAME", "OutDirBusy", "out_dir_lock"]

LOCK_NAME = ".rotorbearing.lock"

#: An owner writes its pid right after creating the lock file; a lock file without one older
#: than this [s] is damaged, not being written.
WRITING_GRACE_S = 5.0


class OutDirBusy(ParameterError):
    """Another live run holds the output folder's lock."""


def _pid_alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # pragma: no cover - exists, owned by someone else
        return True
    return True


def _read_owner(path: Path) -> dict:
    try:
        owner = json.loads(path.read_text(encoding="utf-8"))
        return owner if isinstance(owner, dict) else {}
    except (OSError, ValueError):
        return {}


def _try_create(path: Path) -> bool:
    """Create the lock file exclusively with this process as its owner; False if it exists.

    A failure to write it (disk full, quota, read-only) removes the partial file and raises
    ResourceError.
    """
    try:
        fd = os.open(path, os.O_CREAT | os.O_EXCL | os.O_WRONLY, 0o644)
    except FileExistsError:
        return False
    except OSError as exc:
        if is_resource_error(exc):
            raise resource_error(exc, path, f"the lock file {path.name}") from None
        raise
    owner = json.dumps({"pid": os.getpid(), "host": socket.gethostname(),
                        "started_utc": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime())}).encode()
    try:
        try:
            _write_owner(fd, owner)
        finally:
            os.close(fd)
    except BaseException as exc:
        try:
            path.unlink()
        except FileNotFoundError:  # pragma: no cover
            pass
        if is_resource_error(exc) and isinstance(exc, OSError):
            raise resource_error(exc, path, f"the lock file {path.name}") from None
        raise
    return True


def _write_owner(fd: int, data: bytes) -> None:
    """Write the owner record (the one place the lock file gets its bytes; tests wrap it)."""
    while data:
        n = os.write(fd, data)
        data = data[n:]
    os.fsync(fd)


def _set_aside_damaged(path: Path) -> None:
    from rotorbearing.sweep.casefile import set_aside

    try:
        moved = set_aside(path, "invalid")
    except FileNotFoundError:  # another run took it meanwhile
        return
    print(f"note: the lock file {path} held no owner (damaged or left half-written); moved to {moved.name} "
          "and replaced", file=sys.stderr)


@contextmanager
def out_dir_lock(out_dir):
    """Hold the lock of ``out_dir`` (created if missing) for the duration of the block.

    Raises
    ------
    OutDirBusy
        When a live process (this host) or a process on another host holds the lock.
    """
    out = Path(out_dir)
    path = out / LOCK_NAME
    make_folder(out, path, "the output folder")
    host = socket.gethostname()
    for _ in range(3):
        if _try_create(path):
            break
        owner = _read_owner(path)
        pid, owner_host = owner.get("pid"), owner.get("host")
        if pid == os.getpid() and owner_host == host:
            yield path  # re-entrant: the outer block releases it
            return
        if isinstance(pid, int) and owner_host == host and not _pid_alive(pid):
            print(f"note: removed the stale lock {path} of pid {pid} (no longer running)", file=sys.stderr)
            try:
                path.unlink()
            except FileNotFoundError:
                pass
            continue
        if not owner:
            try:
                age = time.time() - path.stat().st_mtime
            except FileNotFoundError:
                continue
            if age < WRITING_GRACE_S:
                time.sleep(0.2)  # the owner is writing its pid right now
            else:
                _set_aside_damaged(path)
            continue
        since = owner.get("started_utc", "?")
        raise OutDirBusy(
            f"output folder {out} is in use by another run (pid {pid} on {owner_host}, since {since}); "
            f"wait for it to finish or choose another --out (if no such run exists, delete {path})"
        )
    else:
        raise OutDirBusy(f"output folder {out}: could not take the lock {path}")
    try:
        yield path
    finally:
        if _read_owner(path).get("pid") == os.getpid():
            try:
                path.unlink()
            except FileNotFoundError:  # pragma: no cover
                pass
