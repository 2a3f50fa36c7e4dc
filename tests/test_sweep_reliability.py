"""The sweep engine never reuses, loses or invents a result.

The case is the closed-form damped oscillator of rotorbearing.sweep.demo, so each summary
is known exactly (peak amplification 1/(2 zeta sqrt(1 - zeta^2))) and a case takes
microseconds: what is tested is the engine's bookkeeping, not physics.
"""

from __future__ import annotations

import json
import math
import os
import subprocess
import sys
import time

import pytest

from rotorbearing import ParameterError
from rotorbearing.sweep import run_cases
from rotorbearing.sweep.demo import damped_oscillator_case

LOCK_NAME = ".rotorbearing.lock"

RECORDS = [{"case_id": f"z{z}", "zeta": z} for z in (0.05, 0.1, 0.2, 0.3)]


def _peak(z):
    return 1.0 / (2.0 * z * math.sqrt(1.0 - z * z))


# ---------------------------------------------------------------- class 1: record mismatch
def test_cached_case_is_not_reused_for_another_record(tmp_path, capsys):
    """Same case id, different record (zeta 0.1 -> 0.2): the cached result belongs to another
    record, so it must be recomputed (status 'done', the 0.2 closed form), the old file set
    aside, and a note must name the difference."""
    from rotorbearing.sweep.casefile import fingerprint

    run_cases(damped_oscillator_case, [{"case_id": "a", "zeta": 0.1}], tmp_path, executor="serial", progress=False)
    capsys.readouterr()
    out = run_cases(damped_oscillator_case, [{"case_id": "a", "zeta": 0.2}], tmp_path, executor="serial",
                    progress=False)
    assert out[0].status == "done"
    assert out[0].summary["peak_amplification"] == pytest.approx(_peak(0.2), rel=1e-14)
    err = capsys.readouterr().err
    assert "another record" in err and "zeta: cached 0.1, now 0.2" in err
    assert list(tmp_path.glob("cases/a.json.stale-*"))
    saved = json.loads((tmp_path / "cases" / "a.json").read_text())
    assert saved["fingerprint"] == fingerprint({"case_id": "a", "zeta": 0.2})
    again = run_cases(damped_oscillator_case, [{"case_id": "a", "zeta": 0.2}], tmp_path, executor="serial",
                      progress=False)
    assert again[0].status == "cached"


def test_case_file_without_fingerprint_is_stale(tmp_path, capsys):
    """A case file written before fingerprints existed (the format of the committed results) is
    well formed but cannot show what it was computed for: it is set aside as stale, recomputed."""
    run_cases(damped_oscillator_case, RECORDS[:1], tmp_path, executor="serial", progress=False)
    path = tmp_path / "cases" / "z0.05.json"
    old = json.loads(path.read_text())
    path.write_text(json.dumps({k: old[k] for k in ("case_id", "record", "summary", "error", "wall_time_s")}))
    out = run_cases(damped_oscillator_case, RECORDS[:1], tmp_path, executor="serial", progress=False)
    assert out[0].status == "done"
    assert "code version: cached None" in capsys.readouterr().err
    assert list(tmp_path.glob("cases/z0.05.json.stale-*"))


def test_campaign_quick_and_default_do_not_share_cases(tmp_path):
    """campaign_records puts the preset's resolved parameters into each record, so a quick run
    and a default run into the same folder have different fingerprints: the default run
    recomputes every case instead of reporting the quick results (a fake case function
    stands in for the multibody run and returns the record's preset)."""
    from rotorbearing.campaign.load_comparison import campaign_records
    from rotorbearing.sweep.casefile import fingerprint

    quick = campaign_records("quick", [87.0], ["zero-load"])
    default = campaign_records("default", [87.0], ["zero-load"])
    assert quick[0]["case_id"] == default[0]["case_id"]
    assert quick[0]["params"]["shaft"]["n_elements"] != default[0]["params"]["shaft"]["n_elements"]
    assert fingerprint(quick[0]) != fingerprint(default[0])
    run_cases(_preset_case, quick, tmp_path, executor="serial", progress=False)
    out = run_cases(_preset_case, default, tmp_path, executor="serial", progress=False)
    assert out[0].status == "done" and out[0].summary == {"preset": "default"}


def _preset_case(record, case_dir):
    return {"preset": record["preset"]}


# ---------------------------------------------------------------- class 2: damaged files
DAMAGE = {
    "truncated": lambda text: text[: len(text) // 2],
    "empty": lambda text: "",
    "not an object": lambda text: "[1, 2, 3]\n",
    "no summary": lambda text: json.dumps({k: v for k, v in json.loads(text).items() if k != "summary"}),
    "summary a list": lambda text: json.dumps({**json.loads(text), "summary": [1]}),
    "wrong case id": lambda text: json.dumps({**json.loads(text), "case_id": "other"}),
    "bad wall time": lambda text: json.dumps({**json.loads(text), "wall_time_s": "fast"}),
    "binary": lambda text: "\udcff",
}


@pytest.mark.parametrize("kind", sorted(DAMAGE))
def test_damaged_case_file_is_set_aside_and_recomputed(tmp_path, capsys, kind):
    """A case file that does not validate is renamed (named in a warning on stderr) and the
    case recomputed; the run reports exactly the cases it has, with the closed-form values."""
    run_cases(damped_oscillator_case, RECORDS, tmp_path, executor="serial", progress=False)
    victim = tmp_path / "cases" / "z0.1.json"
    text = DAMAGE[kind](victim.read_text())
    victim.write_bytes(text.encode("utf-8", errors="surrogateescape"))
    capsys.readouterr()
    for _ in range(2):  # and again: the damage does not persist
        out = run_cases(damped_oscillator_case, RECORDS, tmp_path, executor="serial", progress=False)
        assert [o.ok for o in out] == [True] * 4
        assert out[1].summary["peak_amplification"] == pytest.approx(_peak(0.1), rel=1e-14)
    assert [o.status for o in out] == ["cached"] * 4
    err = capsys.readouterr().err
    assert str(victim) in err and "recomputing" in err
    assert len(list(tmp_path.glob("cases/z0.1.json.invalid-*"))) == 1


# ---------------------------------------------------------------- class 3: dead worker
def test_dead_worker_fails_only_its_case(tmp_path):
    """The first case kills its worker process at once (os._exit, as a segfault would) while the
    others (0.2 s each) are in flight or queued: it alone fails; the pool is rebuilt and the
    other five finish with the closed form (before: every case still waiting failed with
    BrokenProcessPool)."""
    recs = [{"case_id": f"ok{i}", "zeta": 0.05 * (i + 1), "sleep_s": 0.2} for i in range(5)]
    recs.insert(0, {"case_id": "crash", "zeta": 0.1, "crash": True})
    out = run_cases(damped_oscillator_case, recs, tmp_path, executor="processes", workers=2, progress=False)
    status = {o.case_id: o.status for o in out}
    assert status.pop("crash") == "error"
    assert set(status.values()) == {"done"}
    assert "worker failed" in out[0].error
    for o, r in zip(out, recs):
        if o.case_id != "crash":
            assert o.summary["peak_amplification"] == pytest.approx(_peak(r["zeta"]), rel=1e-14)


# ---------------------------------------------------------------- class 4: one run per folder
def test_second_run_on_the_same_folder_is_refused(tmp_path):
    """A lock file owned by a live process (a sleeping child) makes run_cases refuse with a
    message naming the pid, before computing anything; once that process is gone the lock is
    stale and the next run takes it over and removes it at the end."""
    from rotorbearing.sweep.lock import OutDirBusy

    child = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(60)"])
    try:
        tmp_path.mkdir(exist_ok=True)
        (tmp_path / LOCK_NAME).write_text(json.dumps({"pid": child.pid, "host": os.uname().nodename,
                                                      "started_utc": "now"}))
        with pytest.raises(OutDirBusy, match=f"pid {child.pid}"):
            run_cases(damped_oscillator_case, RECORDS, tmp_path, executor="serial", progress=False)
        assert not list(tmp_path.glob("cases/*.json"))
    finally:
        child.kill()
        child.wait()
    out = run_cases(damped_oscillator_case, RECORDS, tmp_path, executor="serial", progress=False)
    assert [o.status for o in out] == ["done"] * 4
    assert not (tmp_path / LOCK_NAME).exists()


def test_busy_folder_is_exit_2_in_the_cli(tmp_path, capsys):
    """The CLI turns the refusal into a message and exit status 2 (it is a ParameterError)."""
    from rotorbearing.cli import main as cli_main

    spec = tmp_path / "s.toml"
    spec.write_text('base_model = "reduced"\n[base]\nt_end_s = 2.0\n[grid]\namplitude = [1.0]\n')
    out = tmp_path / "out"
    out.mkdir()
    (out / LOCK_NAME).write_text(json.dumps({"pid": os.getppid(), "host": os.uname().nodename}))
    assert cli_main(["sweep", str(spec), "--out", str(out), "--executor", "serial", "--no-progress"]) == 2
    assert "in use by another run" in capsys.readouterr().err
    assert not (out / "cases").exists()


# ---------------------------------------------------------------- class 5: linear id check
def test_duplicate_id_check_is_linear(tmp_path):
    """20 000 records with one repeated id are refused, the repeat is named, nothing is computed; and
    10^6 ids are checked within 60 s (measured about a second). The bound is generous on purpose (a
    loaded machine): it still fails a quadratic check, which took ~5 s for 20 000 ids and so would
    take hours for 10^6. (Was also < 2 s for the 20 000: a wall-clock bound that a quadratic check
    passed on a fast machine and a linear one could fail on a loaded one.)"""
    recs = [{"case_id": f"c{i}", "zeta": 0.1} for i in range(20_000)] + [{"case_id": "c7", "zeta": 0.2}]
    with pytest.raises(ParameterError, match=r"duplicate case ids \['c7'\]"):
        run_cases(damped_oscillator_case, recs, tmp_path, executor="serial", progress=False)
    assert not (tmp_path / "cases").exists()
    from rotorbearing.sweep.engine import check_unique_ids

    ids = [f"c{i}" for i in range(1_000_000)]
    t0 = time.perf_counter()
    check_unique_ids(ids)
    assert time.perf_counter() - t0 < 60.0


# ---------------------------------------------------------------- class 14: console capture
@pytest.mark.parametrize("executor", ["serial", "processes"])
def test_console_output_goes_to_the_case_log(tmp_path, capfd, executor):
    """What a case writes to file descriptors 1 and 2 (as Exudyn's C++ code does) is not
    shown during the run: it lands in cases/<id>.log, and one summary line of the warnings is
    printed at the end."""
    recs = [{"case_id": f"n{i}", "zeta": 0.1, "console": True} for i in range(2)]
    out = run_cases(damped_oscillator_case, recs, tmp_path, executor=executor, workers=2, progress=False)
    assert [o.status for o in out] == ["done", "done"]
    captured = capfd.readouterr()
    assert "STARTED" not in captured.out + captured.err
    lines = [line for line in captured.err.splitlines() if "warning" in line.lower()]
    assert len(lines) == 1 and "2 console warning line(s) from 2 case(s)" in lines[0]
    log = (tmp_path / "cases" / "n0.log").read_text()
    assert "STARTED" in log and "memory allocations" in log
    assert out[0].console_warnings == ("WARNING: memory allocations in the solver loop",)


# ---------------------------------------------------------------- class 15: cached apart
def test_progress_bar_counts_cached_cases_apart(tmp_path, capsys):
    """On a resumed run the bar runs over the cases computed now (2/2), with the cached ones
    in its label, so its rate and ETA are those of real cases (not 4/4 with 2 done instantly)."""
    run_cases(damped_oscillator_case, RECORDS[:2], tmp_path, executor="serial", progress=False)
    capsys.readouterr()
    run_cases(damped_oscillator_case, RECORDS, tmp_path, executor="serial", progress=True, desc="demo")
    err = capsys.readouterr().err
    assert "demo (2 cached)" in err
    assert "2/2" in err and "4/4" not in err
