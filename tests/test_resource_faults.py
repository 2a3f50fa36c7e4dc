"""Faults of the machine: a full disk, a damaged or unwritable compile cache, a damaged lock.

Each class is tested at its mechanism and through the command line:

- a write that meets ENOSPC / EDQUOT / EROFS raises ResourceError from the io layer (the target
  untouched, no temporary file), the engine records no case as failed and stops, the CLI exits 74
  with one message naming the folder and no traceback, and the rerun reuses what was written;
- the free-space check refuses a run whose estimated output does not fit, before anything runs;
- a damaged numba cache entry is set aside and the kernel recompiled; an unwritable cache folder
  falls back to a private temporary cache; both with a one-line warning.

The full disk is a real tmpfs where the machine allows mounting one, else a write wrapper
(tests/small_disk.py) that raises ENOSPC past the capacity: the tests run and assert either way.
Sizes: a quick load-comparison case writes ~82 kB (signals.npz ~72 kB, the case file ~9 kB).
"""

from __future__ import annotations

import errno
import json
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

from rotorbearing.faults import EXIT_ENVIRONMENT, ResourceError
from rotorbearing.sweep import run_cases
from rotorbearing.sweep.demo import damped_oscillator_case
from small_disk import SmallDisk

LOCK_NAME = ".rotorbearing.lock"


def _temporaries(root):
    return [p for p in Path(root).rglob(".*.tmp")]


def _enospc_for(monkeypatch, predicate):
    """Make rotorbearing.io's writes raise ENOSPC for the paths where ``predicate(target name)`` holds."""
    import rotorbearing.io as rio

    original = rio._write_all

    def write_all(fh, data, path=None):
        name = Path(path).name if path is not None else ""
        if predicate(name):
            fh.write(data[: len(data) // 2])  # a partial write first, as a filling disk does
            raise OSError(errno.ENOSPC, "No space left on device", str(path))
        original(fh, data, path)

    monkeypatch.setattr(rio, "_write_all", write_all)


# ---------------------------------------------------------------- the io layer
def test_full_disk_write_raises_resource_error_and_keeps_the_old_file(tmp_path, monkeypatch):
    """atomic_write_bytes on a full disk: ResourceError naming the file and folder, the old content
    intact, the temporary file removed; a figure the same (save_figure), and the figure is closed."""
    import matplotlib.pyplot as plt

    from rotorbearing.io import atomic_write_text, save_figure

    target = tmp_path / "summary.csv"
    atomic_write_text(target, "old\n")
    _enospc_for(monkeypatch, lambda name: True)
    with pytest.raises(ResourceError) as info:
        atomic_write_text(target, "new\n")
    msg = str(info.value)
    assert f"cannot write summary.csv in {tmp_path}: no space left on the device" in msg
    assert info.value.errno == errno.ENOSPC and info.value.path == target
    assert target.read_text() == "old\n"
    fig, ax = plt.subplots()
    with pytest.raises(ResourceError, match=r"cannot write figure f\.png in "):
        save_figure(fig, tmp_path / "f.png")
    assert not plt.fignum_exists(fig.number)
    assert not (tmp_path / "f.png").exists()
    assert _temporaries(tmp_path) == []


def test_read_only_and_quota_are_environment_errors_too(tmp_path, monkeypatch):
    """EROFS and EDQUOT are the same class as ENOSPC; another OSError (EACCES) is not converted."""
    import rotorbearing.io as rio
    from rotorbearing.io import atomic_write_text

    for code, words in ((errno.EROFS, "read-only"), (errno.EDQUOT, "quota")):
        def fail(fh, data, path=None, code=code):
            raise OSError(code, os.strerror(code), str(path))

        monkeypatch.setattr(rio, "_write_all", fail)
        with pytest.raises(ResourceError, match=words):
            atomic_write_text(tmp_path / "a.json", "{}")

    def denied(fh, data, path=None):
        raise PermissionError(errno.EACCES, "Permission denied", str(path))

    monkeypatch.setattr(rio, "_write_all", denied)
    with pytest.raises(PermissionError):
        atomic_write_text(tmp_path / "a.json", "{}")
    assert _temporaries(tmp_path) == []


# ---------------------------------------------------------------- the engine
@pytest.mark.parametrize("executor", ["serial", "processes"])
def test_a_case_meeting_a_full_disk_is_not_a_failed_case(tmp_path, executor):
    """A case whose own write meets ENOSPC (in a worker process too) is not recorded as failed
    (no error.json): the run stops with ResourceError saying what is kept; the cases finished
    before are kept and reused by the rerun, which (space freed) completes."""
    recs = [{"case_id": f"ok{i}", "zeta": 0.1 + 0.05 * i} for i in range(3)]
    full = recs + [{"case_id": "full", "zeta": 0.1, "disk_full": True, "sleep_s": 0.3}]
    with pytest.raises(ResourceError) as info:
        run_cases(damped_oscillator_case, full, tmp_path, executor=executor, workers=2, progress=False)
    msg = str(info.value)
    assert "full" in msg and "No space left on device" in msg and "kept in" in msg and "resumes" in msg
    assert not list(tmp_path.glob("cases/*.error.json"))
    assert sorted(p.name for p in tmp_path.glob("cases/*.json")) == ["ok0.json", "ok1.json", "ok2.json"]
    assert not (tmp_path / LOCK_NAME).exists()
    out = run_cases(damped_oscillator_case, recs + [{"case_id": "full", "zeta": 0.1}], tmp_path,
                    executor=executor, workers=2, progress=False)
    assert [o.status for o in out] == ["cached"] * 3 + ["done"]


def test_engine_write_on_a_full_disk_stops_the_run_and_frees_its_workers(tmp_path, monkeypatch):
    """The engine's own write of a case file meets ENOSPC (2 workers, 6 cases): ResourceError
    naming that case's file, no error.json (a disk is not a model failure), no temporary file,
    no lock; the cases saved before are intact and cached on the rerun."""
    recs = [{"case_id": f"c{i}", "zeta": 0.05 + 0.05 * i, "sleep_s": 0.05} for i in range(6)]
    _enospc_for(monkeypatch, lambda name: name.startswith(".c3.json"))
    with pytest.raises(ResourceError, match=r"cannot write the result of case c3 in .*cases: no space left"):
        run_cases(damped_oscillator_case, recs, tmp_path, executor="processes", workers=2, progress=False)
    kept = sorted(p.stem for p in tmp_path.glob("cases/*.json"))
    assert "c3" not in kept and not list(tmp_path.glob("cases/*.error.json"))
    assert _temporaries(tmp_path) == [] and not (tmp_path / LOCK_NAME).exists()
    for name in kept:
        assert json.loads((tmp_path / "cases" / f"{name}.json").read_text())["error"] is None
    monkeypatch.undo()
    out = run_cases(damped_oscillator_case, recs, tmp_path, executor="processes", workers=2, progress=False)
    assert sorted(o.case_id for o in out if o.status == "cached") == kept
    assert all(o.ok for o in out)


def test_case_log_on_a_full_disk_keeps_the_case(tmp_path, monkeypatch):
    """The per-case console log is written after the case file: when the log meets a full disk
    the run stops (ResourceError naming the log), the case itself is saved and cached later."""
    recs = [{"case_id": "n0", "zeta": 0.1, "console": True}]
    _enospc_for(monkeypatch, lambda name: name.startswith(".n0.log"))
    with pytest.raises(ResourceError, match="cannot write the console log of case n0"):
        run_cases(damped_oscillator_case, recs, tmp_path, executor="serial", progress=False)
    assert json.loads((tmp_path / "cases" / "n0.json").read_text())["error"] is None
    assert not (tmp_path / "cases" / "n0.log").exists() and _temporaries(tmp_path) == []
    monkeypatch.undo()
    assert run_cases(damped_oscillator_case, recs, tmp_path, executor="serial", progress=False)[0].status == "cached"


def test_free_space_check_refuses_before_anything_runs(tmp_path, monkeypatch):
    """The estimated output (case_fn.output_bytes per case) above the free space: ResourceError
    naming the folder, the sizes and the option, before any case runs or any case file is
    written; check_space=False goes on."""
    import shutil
    from collections import namedtuple

    usage = namedtuple("usage", "total used free")
    monkeypatch.setattr(shutil, "disk_usage", lambda path: usage(10**6, 10**6 - 50_000, 50_000))
    with pytest.raises(ResourceError, match=r"not enough free space in .* for 4 case\(s\) of cases: about "
                                            r"264\.0 kB needed \(estimate\), 50\.0 kB free.*--ignore-free-space"):
        run_cases(damped_oscillator_case, [{"case_id": f"z{i}", "zeta": 0.1} for i in range(4)], tmp_path,
                  executor="serial", progress=False)
    assert not list(tmp_path.glob("cases/*.json")) and not (tmp_path / LOCK_NAME).exists()
    out = run_cases(damped_oscillator_case, [{"case_id": "z0", "zeta": 0.1}], tmp_path, executor="serial",
                    progress=False, check_space=False)
    assert out[0].status == "done"


# ---------------------------------------------------------------- the lock file
def test_lock_that_cannot_be_written_leaves_no_lock(tmp_path, monkeypatch, capsys):
    """A full disk while the lock's owner is written: ResourceError naming the lock file, the
    half-created lock removed (a leftover would refuse the next run), exit 74 in the CLI."""
    import rotorbearing.sweep.lock as rlock
    from rotorbearing.cli import main as cli_main

    def full(fd, data):
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(rlock, "_write_owner", full)
    with pytest.raises(ResourceError, match=r"cannot write the lock file \.rotorbearing\.lock in"):
        with rlock.out_dir_lock(tmp_path):
            pass
    assert not (tmp_path / LOCK_NAME).exists()
    spec = tmp_path / "s.toml"
    spec.write_text('base_model = "reduced"\n[base]\nt_end_s = 2.0\n[grid]\namplitude = [1.0]\n')
    assert cli_main(["sweep", str(spec), "--out", str(tmp_path / "o"), "--executor", "serial",
                     "--no-progress"]) == EXIT_ENVIRONMENT
    err = capsys.readouterr().err
    assert "environment error (exit 74)" in err and "lock file" in err and "Traceback" not in err
    assert not (tmp_path / "o" / LOCK_NAME).exists()


@pytest.mark.parametrize("content", ["", '{"pid": ', "\x00\x00\x00"])
def test_damaged_lock_file_is_set_aside(tmp_path, capsys, content):
    """A lock file without an owner (empty, truncated, garbage), older than the grace period a
    writer needs, is renamed (kept) with a note, and the run takes the folder (before: refused as
    'in use by another run (pid None ...)' until the user deleted it)."""
    from rotorbearing.sweep.lock import WRITING_GRACE_S

    lock = tmp_path / LOCK_NAME
    lock.write_text(content)
    old = lock.stat().st_mtime - WRITING_GRACE_S - 1
    os.utime(lock, (old, old))
    out = run_cases(damped_oscillator_case, [{"case_id": "a", "zeta": 0.1}], tmp_path, executor="serial",
                    progress=False)
    assert out[0].status == "done"
    assert "held no owner" in capsys.readouterr().err
    assert [p.read_text() for p in tmp_path.glob(f"{LOCK_NAME}.invalid-*")] == [content]
    assert not lock.exists()


# ---------------------------------------------------------------- the numba cache
KERNEL_SCRIPT = """
import numpy as np
from rotorbearing import kernels
from rotorbearing.kernels import contact
z = np.array([1e-6, 2e-6])
print("result", contact.normal_law_array(z, z, 1e8, 1.0, 1e4, 1e-6)[0].tolist())
print("cache", kernels.cache_dir())
"""


def _kernel_run(env):
    return subprocess.run([sys.executable, "-c", KERNEL_SCRIPT], capture_output=True, text=True, env=env,
                          timeout=240)


def _warnings(stderr):
    return [line for line in stderr.splitlines() if "warning" in line.lower()]


@pytest.mark.parametrize("damage", ["truncated", "garbage"])
def test_damaged_numba_cache_is_set_aside_and_recompiled(tmp_path, damage):
    """Truncated or garbage cache files (before: every later run failed with UnpicklingError until
    the user deleted a folder inside the package): the next process sets the entry aside (renamed,
    one warning line each), recompiles, and gives the same numbers; the process after it loads
    the fresh entry without a warning."""
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path / "numba")}
    first = _kernel_run(env)
    assert first.returncode == 0, first.stderr
    assert _warnings(first.stderr) == []
    files = sorted((tmp_path / "numba").rglob("*.nb[ic]"))
    assert any(f.suffix == ".nbi" for f in files) and any(f.suffix == ".nbc" for f in files)
    for i, f in enumerate(files):
        data = f.read_bytes()
        f.write_bytes(data[: len(data) // 3] if damage == "truncated" else bytes((7 * j + i) % 256 for j in range(64)))
    second = _kernel_run(env)
    assert second.returncode == 0, second.stderr
    assert "Traceback" not in second.stderr
    result_line = [line for line in first.stdout.splitlines() if line.startswith("result")]
    assert [line for line in second.stdout.splitlines() if line.startswith("result")] == result_line
    warns = _warnings(second.stderr)
    assert warns and all("damaged numba cache entry" in w and "set aside" in w and "compiling" in w for w in warns)
    assert len(list((tmp_path / "numba").rglob("*.damaged-*"))) == len(files)  # renamed, none deleted
    third = _kernel_run(env)
    assert third.returncode == 0 and _warnings(third.stderr) == []


def test_unwritable_numba_cache_falls_back_to_a_private_temporary_cache(tmp_path):
    """NUMBA_CACHE_DIR under a file (unwritable for root too): one warning line naming it, the
    kernels compile into <TMPDIR>/rotorbearing-numba-<uid>/ (mode 0700), the result is right."""
    blocker = tmp_path / "a-file"
    blocker.write_text("")
    tmp = tmp_path / "tmp"
    tmp.mkdir()
    env = {**os.environ, "NUMBA_CACHE_DIR": str(blocker / "cache"), "TMPDIR": str(tmp)}
    res = _kernel_run(env)
    assert res.returncode == 0, res.stderr
    warns = _warnings(res.stderr)
    assert len(warns) == 1 and str(blocker / "cache") in warns[0] and "private temporary cache" in warns[0]
    private = tmp / f"rotorbearing-numba-{os.getuid()}"
    cache = Path([line for line in res.stdout.splitlines() if line.startswith("cache")][0].split(" ", 1)[1])
    assert cache.parent == private and (private.stat().st_mode & 0o777) == 0o700
    assert list(cache.rglob("*.nbi"))
    assert re.search(r"^result \S+$", res.stdout, re.MULTILINE)


# ---------------------------------------------------------------- through the command line, on a small disk
def _case_files(out):
    return {p.name: p.read_bytes() for p in Path(out).glob("cases/*.json")}


def _assert_clean_stop(out, err):
    """One environment-error message naming the folder, no traceback, nothing half-done left behind."""
    lines = [line for line in err.splitlines() if "environment error (exit 74)" in line]
    assert len(lines) == 1 and str(out) in lines[0], err
    assert "Traceback" not in err
    assert not list(Path(out).glob("cases/*.error.json"))  # a full disk is not a model failure
    assert _temporaries(out) == []
    assert not (Path(out) / LOCK_NAME).exists()
    for text in _case_files(out).values():  # what was written is intact
        assert json.loads(text)["error"] is None


def test_campaign_on_a_disk_that_fills_up(tmp_path, monkeypatch, capsys):
    """`run load-comparison --quick --realizations 1` (2 cases of one realization, 2 workers) on a small disk.

    600 kB: the estimated output (~1.1 MB with the figures) does not fit, refused before any case
    runs (exit 74, names --ignore-free-space). 120 kB with --ignore-free-space: the disk fills
    during the cases (one signals.npz is ~72 kB): exit 74, no case recorded as failed. 400 kB:
    the rerun computes the missing cases, then the figures do not fit: exit 74 naming a figure,
    both cases kept. 16 MB: the rerun reuses both case files unchanged and writes the report."""
    from rotorbearing.cli import main as cli_main

    with SmallDisk(tmp_path / "disk", 600_000, monkeypatch) as disk:
        out = disk.root / "out"
        argv = ["run", "load-comparison", "--quick", "--speeds", "87", "141", "--load-cases", "zero-load",
                "--realizations", "1", "--workers", "2", "--no-progress", "--out", str(out),
                "--protocol", "rest"]  # independent cases (the run-down would be one chain)
        assert cli_main(argv) == EXIT_ENVIRONMENT, disk.kind
        err = capsys.readouterr().err
        assert "not enough free space in" in err and "--ignore-free-space" in err
        _assert_clean_stop(out, err)
        assert not list(out.glob("cases/*"))

        disk.resize(120_000)
        assert cli_main(argv + ["--ignore-free-space"]) == EXIT_ENVIRONMENT, disk.kind
        err = capsys.readouterr().err
        assert "no space left on the device" in err and "kept in" in err
        _assert_clean_stop(out, err)
        assert len(_case_files(out)) < 2

        disk.resize(400_000)
        assert cli_main(argv + ["--ignore-free-space"]) == EXIT_ENVIRONMENT, disk.kind
        err = capsys.readouterr().err
        assert "cannot write figure" in err
        _assert_clean_stop(out, err)
        kept = _case_files(out)
        assert sorted(kept) == ["zero-load_141rpm_r0.json", "zero-load_87rpm_r0.json"]

        disk.resize(16_000_000)
        assert cli_main(argv) == 0, disk.kind
        assert _case_files(out) == kept  # reused, not recomputed
        assert "- realizations run now / found from earlier runs: 0 / 2" in (out / "report.md").read_text()
        assert not (out / LOCK_NAME).exists() and _temporaries(out) == []


SWEEP = """
base_model = "reduced"
name = "disk"
save_signals = true
[base]
t_end_s = 12.0
[grid]
amplitude = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0]
"""


def test_sweep_on_a_disk_that_fills_up(tmp_path, monkeypatch, capsys):
    """`rotorbearing sweep` of 6 reduced cases with saved signals (~26 kB each) on 2 workers.

    200 kB: the estimate (6 x 16 kB + 200 kB headroom) does not fit: refused, exit 74. 100 kB with
    --ignore-free-space: the disk fills after two or three cases: exit 74, nothing recorded as
    failed. 2 MB: the rerun reuses the kept case files unchanged and runs the rest: 6/6, exit 0."""
    from rotorbearing.cli import main as cli_main

    spec = tmp_path / "disk.toml"
    spec.write_text(SWEEP)
    with SmallDisk(tmp_path / "disk", 200_000, monkeypatch) as disk:
        out = disk.root / "out"
        argv = ["sweep", str(spec), "--workers", "2", "--no-progress", "--out", str(out)]
        assert cli_main(argv) == EXIT_ENVIRONMENT, disk.kind
        err = capsys.readouterr().err
        assert "not enough free space in" in err and "6 case(s) of sweep disk" in err
        _assert_clean_stop(out, err)

        disk.resize(100_000)
        assert cli_main(argv + ["--ignore-free-space"]) == EXIT_ENVIRONMENT, disk.kind
        err = capsys.readouterr().err
        _assert_clean_stop(out, err)
        kept = _case_files(out)
        assert 1 <= len(kept) < 6, disk.kind

        disk.resize(2_000_000)
        assert cli_main(argv) == 0, disk.kind
        printed = capsys.readouterr().out
        assert f"6/6 ok ({len(kept)} from earlier runs)" in printed
        assert {k: v for k, v in _case_files(out).items() if k in kept} == kept
        assert not (out / LOCK_NAME).exists() and _temporaries(out) == []
