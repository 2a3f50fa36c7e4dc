"""A folder on a file system that fills up: a real tmpfs where the machine lets us mount one, else a write wrapper.

``SmallDisk(root, size_bytes)`` gives ``root`` a capacity. As root with mount allowed it is a
tmpfs of that size (``mount -t tmpfs -o size=...``), and :meth:`SmallDisk.resize` remounts it
(what "freeing space" is for a test). Elsewhere the package's two low-level writers
(``rotorbearing.io._write_all`` and ``rotorbearing.sweep.lock._write_owner``) are wrapped
so that a write under ``root`` raises ``OSError(ENOSPC)`` when the bytes already under
``root`` plus the new ones exceed the capacity, and ``shutil.disk_usage`` reports that
capacity; the test then runs and asserts the same things. The wrapper counts the files on disk, so worker processes forked after it was
installed see the same "disk" as the parent. ``ROTORBEARING_TEST_NO_TMPFS=1`` forces the wrapper
(to check that path on a machine that could mount).
"""

from __future__ import annotations

import errno
import os
import shutil
import subprocess
from pathlib import Path


def _used_bytes(root: Path) -> int:
    total = 0
    for dirpath, _, files in os.walk(root):
        for name in files:
            try:
                total += os.lstat(os.path.join(dirpath, name)).st_size
            except FileNotFoundError:
                pass
    return total


def _try_mount(root: Path, size: int) -> bool:
    if os.environ.get("ROTORBEARING_TEST_NO_TMPFS") or os.geteuid() != 0:
        return False
    res = subprocess.run(["mount", "-t", "tmpfs", "-o", f"size={size}", "tmpfs", str(root)],
                         capture_output=True, text=True)
    return res.returncode == 0


class SmallDisk:
    """A folder of limited capacity (see the module docstring); use as a context manager."""

    def __init__(self, root, size_bytes: int, monkeypatch):
        self.root = Path(root)
        self.root.mkdir(parents=True, exist_ok=True)
        self.size = int(size_bytes)
        self.mounted = _try_mount(self.root, self.size)
        if not self.mounted:
            self._wrap(monkeypatch)

    @property
    def kind(self) -> str:
        return "tmpfs" if self.mounted else "write wrapper"

    def _full(self, path, n_new: int) -> bool:
        try:
            Path(path).resolve().relative_to(self.root.resolve())
        except ValueError:
            return False
        return _used_bytes(self.root) + n_new > self.size

    def _wrap(self, monkeypatch):
        import rotorbearing.io as rio
        import rotorbearing.sweep.lock as rlock

        write_all, write_owner = rio._write_all, rlock._write_owner
        disk = self

        def limited_write_all(fh, data, path=None):
            if path is not None and disk._full(path, len(data)):
                fh.write(data[: max(0, disk.size - _used_bytes(disk.root))])  # a partial write, as a disk does
                raise OSError(errno.ENOSPC, "No space left on device", str(path))
            write_all(fh, data, path)

        def limited_write_owner(fd, data):
            path = os.readlink(f"/proc/self/fd/{fd}") if os.path.exists(f"/proc/self/fd/{fd}") else None
            if path is not None and disk._full(path, len(data)):
                raise OSError(errno.ENOSPC, "No space left on device", path)
            write_owner(fd, data)

        real_disk_usage = shutil.disk_usage

        def disk_usage(path):
            try:
                Path(path).resolve().relative_to(disk.root.resolve())
            except ValueError:
                return real_disk_usage(path)
            used = _used_bytes(disk.root)
            return type(real_disk_usage(path))(disk.size, used, max(0, disk.size - used))

        monkeypatch.setattr(shutil, "disk_usage", disk_usage)
        monkeypatch.setattr(rio, "_write_all", limited_write_all)
        monkeypatch.setattr(rlock, "_write_owner", limited_write_owner)

    def resize(self, size_bytes: int) -> None:
        """Change the capacity (free space, for the rerun) keeping the files."""
        self.size = int(size_bytes)
        if self.mounted:
            subprocess.run(["mount", "-o", f"remount,size={self.size}", str(self.root)], check=True)

    def close(self) -> None:
        if self.mounted:
            subprocess.run(["umount", "-l", str(self.root)], check=False)
            self.mounted = False

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
