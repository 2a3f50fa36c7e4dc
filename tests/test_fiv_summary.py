"""Typed FIV case summaries (rotorbearing.fiv.summary) against the committed load-comparison results.

Expected values: results/load_comparison/summary.json (the case files of the committed default
campaign) and results/load_comparison/summary.csv (the table written from them by the earlier,
dict-based code): reading a case back and writing it again must reproduce both exactly.
"""

import json
from pathlib import Path

import pytest

from rotorbearing.campaign.report import summary_csv, summary_rows
from rotorbearing.case.result import CaseResult
from rotorbearing.fiv.summary import SUMMARY_COLUMNS, FIVCaseSummary, ReplaySummary
from rotorbearing.sweep.engine import CaseOutcome

RESULTS = Path(__file__).resolve().parents[1] / "results" / "load_comparison"


def _cases():
    """The committed case files: summary.json's ``realization_cases`` (every realization of the ensemble
    campaign), or its ``cases`` in a file written before ensembles."""
    data = json.loads((RESULTS / "summary.json").read_text())
    return data.get("realization_cases", data["cases"])


def test_case_files_round_trip():
    """from_dict then to_dict gives back every committed case file unchanged (resume reads these).

    A case file is a CaseResult's (the summary's fields and, under ``"spec"``, the case specification
    it was run from); the summary alone must give back every field but the spec."""
    for cid, d in _cases().items():
        assert "spec" in d, cid
        # what the campaign keeps beside the CaseResult: a realization's draws, and a run-down case's id and chain
        d = {k: v for k, v in d.items() if k not in ("realization", "case_id", "protocol")}
        assert CaseResult.from_dict(d).to_dict() == d, cid
        assert FIVCaseSummary.from_dict(d).to_dict() == {k: v for k, v in d.items() if k != "spec"}, cid


def test_rows_reproduce_committed_summary_csv():
    """The rows of the typed summaries give the committed summary.csv byte for byte (same columns, values)."""
    outcomes = [CaseOutcome(cid, "cached", d, None, 0.0) for cid, d in _cases().items()]
    text = summary_csv(summary_rows(outcomes))
    assert text == (RESULTS / "summary.csv").read_text()
    assert text.splitlines()[0].split(",")[:len(SUMMARY_COLUMNS)] == list(SUMMARY_COLUMNS)


def test_typed_fields_carry_units():
    """The typed view of the 87 rpm zero-load case: the numbers of its case file under unit-named fields."""
    cases = _cases()
    d = cases.get("zero-load_87rpm_r0", cases.get("zero-load_87rpm"))
    s = FIVCaseSummary.from_dict(d)
    assert s.band_peak_m_s2 == d["band_peak"]
    assert s.normal_force_segment.sine_fit.amplitude_n == d["normal_force_segment"]["sine_fit"]["amplitude"]
    assert s.reduced.drive("constant").benettin_lyapunov_1_s == d["reduced"]["constant"]["benettin_lyapunov_1_s"]
    assert s.regime.regime == d["regime"]["regime"]
    row = s.to_row()
    assert row["benettin_sine_per_cycle"] == pytest.approx(
        d["reduced"]["sine_fit"]["benettin_lyapunov_1_s"] / d["reduced"]["sine_fit"]["dominant_hz"], rel=1e-15)
    assert row["stave_amplitude_um"] == pytest.approx(1e6 * d["stave_amplitude_m"], rel=1e-15)


def test_failed_case_keeps_header_only():
    """A case whose runs failed is written with its header fields and fiv_present None, nothing else."""
    s = FIVCaseSummary(load_case="zero-load", speed_rpm=87.0, status="failed", reference_status="success")
    d = s.to_dict()
    assert d["fiv_present"] is None and "band_peak" not in d and "reduced" not in d
    assert FIVCaseSummary.from_dict(d) == s
    assert s.to_row()["band_peak_m_s2"] is None
    assert ReplaySummary(status="failed").benettin_per_cycle is None


@pytest.mark.exudyn
def test_case_summary_reports_both_declared_detection_rules():
    """The case summary carries the second declared rule (band amplitude over the rig's noise floor):
    its amplitude in dB is 20 log10(band amplitude / noise_floor_m_s2) (the rule's definition, written out
    here), the rules that fired are the ones whose declared margin the record reaches, and ``detected``
    follows the declared verdict rule (prominence in the presets). Quick preset, 0.2 MPa, 87 rpm."""
    import math

    import rotorbearing as rb

    spec = rb.CaseSpec.from_preset("quick", "0.2mpa", 87.0)
    s = rb.run_case(spec).summary
    det = spec.analysis.detection
    assert s.detection_band_amplitude_m_s2 > 0.0
    assert s.detection_amplitude_db == pytest.approx(
        20.0 * math.log10(s.detection_band_amplitude_m_s2 / det.noise_floor_m_s2), abs=1e-9)
    fired = {"prominence": s.detection_prominence_db >= det.margin_db,
             "amplitude": s.detection_amplitude_db >= det.amplitude_margin_db}
    assert set(s.detection_rules_fired) == {r for r, f in fired.items() if f}
    assert s.detected == fired[det.verdict_rule]
    assert s.reference_detection_band_amplitude_m_s2 is not None
    row = s.to_row()
    assert row["detection_band_amplitude_m_s2"] == s.detection_band_amplitude_m_s2
    assert type(s).from_dict(s.to_dict()) == s
