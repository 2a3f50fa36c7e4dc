"""GOLDEN REGRESSION TESTS of the main result: the committed load-comparison campaign's verdicts.

A separate, labelled category (STYLE.md habit 8): the expected values in
tests/golden/load_comparison_verdicts.json are what the model computed (results/load_comparison/
summary.json as committed, made by the README's main command `rotorbearing run load-comparison`), not a
closed form or a published number. What each test protects:

- ``test_committed_verdicts_match_the_golden_file``: the committed summary against unexplained change.
  Rerunning the campaign rewrites results/load_comparison/; if a verdict (FIV speed set, detected speed
  set) changes, this fails until the golden file is updated on purpose. It cannot catch a code bug by
  itself (it reads a file written earlier).
- ``test_committed_verdicts_follow_the_current_rules``: the rule constants of the code now against the
  committed numbers: the presence rule (rotorbearing.analysis.fiv_metrics.fiv_present, FIVSettings) and the
  detection margin (rotorbearing.analysis.detection.DetectionSettings) applied to the committed band peaks
  and prominences must give the committed verdicts. A margin moved from 10 to 14 dB flips zero load at
  22 rpm (10.34 dB) and fails here.
- ``test_rerun_of_one_case_reproduces_its_golden_verdicts``: one default-preset case (0.2 MPa, 87 rpm,
  about 13 s) recomputed from its record by the campaign's own case function: FIV present (band peak
  ~9e8 x its reference) but not detected (0.03 dB against 10 dB) -- both verdicts far from their
  thresholds, so they hold on any machine; the static reaction (deterministic) to 1e-6 and the mean
  normal force to 0.5 % (across machines the chaotic window statistics differ by up to 6 % and the mean
  forces by < 0.05 %, results/README.md). Window statistics are not compared bit for bit.
"""

import csv
import json
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
GOLDEN = json.loads((Path(__file__).parent / "golden" / "load_comparison_verdicts.json").read_text())
COMMITTED = ROOT / "results" / "load_comparison"


def _committed():
    return json.loads((COMMITTED / "summary.json").read_text())


def _speeds(cases, load, key):
    return sorted(c["speed_rpm"] for c in cases.values() if c["load_case"] == load and c[key])


def test_golden_file_is_labelled():
    """The golden file says what it is, where its numbers come from and what it protects."""
    assert GOLDEN["label"].startswith("GOLDEN REGRESSION FILE")
    assert "rotorbearing run load-comparison" in GOLDEN["source"]
    assert GOLDEN["what_it_protects"] and GOLDEN["tolerances"]


def test_committed_verdicts_match_the_golden_file():
    """The committed campaign (14 cases, all successful): its FIV speed sets (summary.json's
    fiv_speeds_rpm and each case's fiv_present) and detected speed sets equal the golden ones, and
    summary.csv says the same as summary.json, case by case; prominences to 0.01 dB as committed."""
    s = _committed()
    cases = s["cases"]
    assert len(cases) == 14 and not s["errors"]
    assert all(c["status"] == "success" for c in cases.values())
    assert s["fiv_speeds_rpm"] == GOLDEN["fiv_speeds_rpm"]
    for load in ("zero-load", "0.2mpa"):
        assert _speeds(cases, load, "fiv_present") == GOLDEN["fiv_speeds_rpm"][load]
        assert _speeds(cases, load, "detected") == GOLDEN["detected_speeds_rpm"][load], load
        for c in (c for c in cases.values() if c["load_case"] == load):
            assert c["detection_prominence_db"] == pytest.approx(
                GOLDEN["detection_prominence_db"][load][f"{c['speed_rpm']:g}"], abs=0.006)
    with open(COMMITTED / "summary.csv") as fh:
        rows = list(csv.DictReader(fh))
    assert len(rows) == 14
    for r in rows:
        c = cases[f"{r['load_case']}_{float(r['speed_rpm']):g}rpm"]
        assert (r["fiv_present"] == "yes") == c["fiv_present"]
        assert (r["detected"] == "yes") == c["detected"]


def test_committed_verdicts_follow_the_current_rules():
    """Each committed verdict is what the code's rules give now from the committed numbers: fiv_present
    from the band peak and its constant-friction reference (fiv_present with the default FIVSettings),
    detected from the prominence at the default DetectionSettings margin. The closest call is zero load at
    22 rpm, 0.34 dB above the 10 dB margin (golden detection_margin_db)."""
    from rotorbearing.analysis.detection import DetectionSettings
    from rotorbearing.analysis.fiv_metrics import FIVSettings, fiv_present

    margin = DetectionSettings().margin_db
    cases = _committed()["cases"]
    for cid, c in cases.items():
        assert fiv_present(c["band_peak"], c["reference_band_peak"], FIVSettings())[0] == c["fiv_present"], cid
        assert (c["detection_prominence_db"] >= margin) == c["detected"], (cid, c["detection_prominence_db"], margin)
    # the closest call, with the margin of the code now against the golden file's
    closest = min(cases.values(), key=lambda c: abs(c["detection_prominence_db"] - margin))
    assert (closest["load_case"], closest["speed_rpm"]) == ("zero-load", 22.0)
    assert closest["detection_prominence_db"] - margin == pytest.approx(
        GOLDEN["detection_prominence_db"]["zero-load"]["22"] - GOLDEN["detection_margin_db"], abs=0.006)


@pytest.mark.exudyn
def test_rerun_of_one_case_reproduces_its_golden_verdicts(tmp_path):
    """0.2 MPa, 87 rpm, default preset, recomputed (see the module docstring): FIV present, not detected,
    as in the golden file; static stern-bearing reaction to 1e-6, mean normal force within 0.5 %; the
    verdicts' distances from their thresholds: band peak over its reference above 1e6 (rule: 10) and
    prominence below 5 dB (margin 10 dB)."""
    from rotorbearing.campaign.load_comparison import campaign_records, load_comparison_case

    g = GOLDEN["recomputed_case"]
    (rec,) = campaign_records("default", speeds_rpm=(g["speed_rpm"],), load_cases=(g["load_case"],))
    out = load_comparison_case(rec, tmp_path)
    assert out["status"] == "success"
    assert out["fiv_present"] is g["fiv_present"] and out["detected"] is g["detected"]
    assert out["band_peak"] / out["reference_band_peak"] > 1e6
    assert out["detection_prominence_db"] < 5.0
    assert out["static_stern_bearing_force_n"] == pytest.approx(g["static_stern_bearing_force_n"], rel=1e-6)
    assert out["normal_force_total"]["mean_n"] == pytest.approx(g["normal_force_mean_n"], rel=5e-3)
