"""The sweep engine: same summaries on every executor, resume, fault isolation.

The case is the closed-form peak amplification 1/(2 zeta sqrt(1-zeta^2)) of a
damped oscillator, so every summary value is known exactly.
"""

import math

import pytest

from rotorbearing import ParameterError
from rotorbearing.sweep import run_cases
from rotorbearing.sweep.demo import damped_oscillator_case

RECORDS = [{"case_id": f"z{z}", "zeta": z} for z in (0.05, 0.1, 0.2, 0.3)]


def _summaries(outcomes):
    return {o.case_id: o.summary for o in outcomes}


def test_serial_closed_form(tmp_path):
    """Serial run: every summary equals the closed form, and is saved as a file."""
    out = run_cases(damped_oscillator_case, RECORDS, tmp_path, executor="serial", progress=False)
    for o, r in zip(out, RECORDS):
        z = r["zeta"]
        assert o.status == "done"
        assert o.summary["peak_amplification"] == pytest.approx(1 / (2 * z * math.sqrt(1 - z * z)), rel=1e-14)
        assert (tmp_path / "cases" / f"{o.case_id}.json").exists()


def test_processes_match_serial(tmp_path):
    """Local worker processes give summaries identical to the serial run."""
    a = run_cases(damped_oscillator_case, RECORDS, tmp_path / "a", executor="serial", progress=False)
    b = run_cases(damped_oscillator_case, RECORDS, tmp_path / "b", executor="processes", workers=2, progress=False)
    assert _summaries(a) == _summaries(b)


def test_dask_local_cluster_matches_serial(tmp_path):
    """A Dask LocalCluster gives summaries identical to the serial run."""
    a = run_cases(damped_oscillator_case, RECORDS, tmp_path / "a", executor="serial", progress=False)
    c = run_cases(damped_oscillator_case, RECORDS, tmp_path / "c", executor="dask", workers=2, progress=False)
    assert _summaries(a) == _summaries(c)


def test_resume_skips_finished(tmp_path):
    """A second run finds every finished case and recomputes none (status 'cached')."""
    run_cases(damped_oscillator_case, RECORDS[:2], tmp_path, executor="serial", progress=False)
    out = run_cases(damped_oscillator_case, RECORDS, tmp_path, executor="serial", progress=False)
    assert [o.status for o in out] == ["cached", "cached", "done", "done"]


def test_failure_is_isolated(tmp_path):
    """A failing case is recorded with its error; the others finish; a later run retries it."""
    recs = RECORDS[:2] + [{"case_id": "bad", "zeta": 0.1, "fail": True}]
    out = run_cases(damped_oscillator_case, recs, tmp_path, executor="processes", workers=2, progress=False)
    assert [o.status for o in out] == ["done", "done", "error"]
    assert "fails on purpose" in out[2].error
    assert (tmp_path / "cases" / "bad.error.json").exists()
    out2 = run_cases(damped_oscillator_case, recs, tmp_path, executor="serial", progress=False)
    assert [o.status for o in out2] == ["cached", "cached", "error"]


def test_bad_engine_arguments(tmp_path):
    """Unknown executor, a scheduler without dask, duplicate ids: clear errors before anything runs."""
    with pytest.raises(ParameterError, match="executor"):
        run_cases(damped_oscillator_case, RECORDS, tmp_path, executor="mpi")
    with pytest.raises(ParameterError, match="scheduler"):
        run_cases(damped_oscillator_case, RECORDS, tmp_path, executor="serial", scheduler="tcp://x:1")
    with pytest.raises(ParameterError, match="duplicate"):
        run_cases(damped_oscillator_case, RECORDS + RECORDS[:1], tmp_path, executor="serial")
    assert not (tmp_path / "cases").exists() or not list((tmp_path / "cases").glob("*.json"))


def test_worker_crash_is_recorded_not_fatal(tmp_path):
    """A worker process that dies (as with a segfault) becomes an error record instead of aborting the run."""
    recs = [{"case_id": "crash", "zeta": 0.1, "crash": True}]
    out = run_cases(damped_oscillator_case, recs, tmp_path, executor="processes", workers=1, progress=False)
    assert out[0].status == "error"
    assert "worker failed" in out[0].error
