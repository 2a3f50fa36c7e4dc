"""The package's one write probe (rotorbearing.kernels.probe_writable) and its two callers.

The numba cache folder (rotorbearing.kernels.cache_dir through _writable) and every ``--out`` folder
(rotorbearing.argparsing.check_out_dir) are tested by writing a probe file; the expected values are the
file system's own: the probe leaves nothing behind, and an error the probe meets (a read-only file system,
errno EROFS, or a full disk, ENOSPC) reaches both callers as that error.
"""

from __future__ import annotations

import errno
import os

import pytest

import rotorbearing.kernels as kernels
from rotorbearing._validation import ParameterError
from rotorbearing.argparsing import check_out_dir
from rotorbearing.faults import ResourceError


def test_probe_creates_the_folder_and_leaves_no_file(tmp_path):
    """A new nested folder is created and is empty after the probe (the probe file is removed)."""
    folder = tmp_path / "a" / "b"
    kernels.probe_writable(folder)
    assert folder.is_dir() and os.listdir(folder) == []
    assert check_out_dir(tmp_path / "c") == tmp_path / "c" and os.listdir(tmp_path / "c") == []


@pytest.mark.parametrize("code, strerror", [(errno.EROFS, "Read-only file system"), (errno.ENOSPC, "No space left on device")])
def test_both_callers_use_the_one_probe(tmp_path, monkeypatch, code, strerror):
    """With the probe failing as the file system would, the cache check gives its reason and ``--out``
    refuses the folder (bad input for a read-only file system, an environment error for a full disk)."""
    def failing(folder):
        raise OSError(code, strerror)

    monkeypatch.setattr(kernels, "probe_writable", failing)
    assert kernels._writable(tmp_path / "cache") == strerror
    expected = ResourceError if code == errno.ENOSPC else ParameterError
    with pytest.raises(expected) as err:
        check_out_dir(tmp_path / "out")
    assert "--out" in str(err.value) and str(tmp_path / "out") in str(err.value)
    if expected is ParameterError:
        assert strerror in str(err.value)
