"""GOLDEN REGRESSION TESTS of the main result: the committed load-comparison campaign's ensemble verdicts.

A separate, labelled category (STYLE.md habit 8): the expected values in
tests/golden/load_comparison_verdicts.json are what the model computed (results/load_comparison/
summary.json as committed, made by `rotorbearing run load-comparison`, the default preset's campaign: 14
cases, each an ensemble of seeded realizations), not a closed form or a published number. The file is
regenerated on purpose by tests/golden/update_load_comparison_golden.py. What each test protects:

- ``test_committed_verdicts_match_the_golden_file``: the committed summary against unexplained change.
  Per case the number of realizations detected and with stave-level FIV, and both range verdicts
  (yes / no / undecided); summary.csv says the same as the realizations' case files, row by row. It
  cannot catch a code bug by itself (it reads a file written earlier).
- ``test_committed_verdicts_follow_the_current_rules``: the rule constants and the statistics of the
  code now against the committed numbers: every realization's presence verdict from its band peaks
  (fiv_present, FIVSettings) and detection verdict from its prominence (the DetectionSettings margin),
  each case's k of n and Wilson interval from its realizations (wilson_interval, checked against
  Newcombe 1998 in tests/test_analysis_stats.py), and the range verdicts from those intervals
  (range_verdict with the strict-subset rule). A moved margin or threshold fails here.
- ``test_rerun_of_one_case_reproduces_its_golden_verdicts``: one default-preset realization (0.2 MPa, 87
  rpm, r0) recomputed from its record by the campaign's own case function: FIV present (band peak
  ~1e8 x its reference) but not detected (prominence a few dB against 10 dB) -- both verdicts far from
  their thresholds, so they hold on any machine; the static reaction (deterministic) to 1e-6 and the
  mean normal force to 0.5 % (across machines the chaotic window statistics differ by up to 6 % and the
  mean forces by < 0.05 %, results/README.md). Window statistics are not compared bit for bit.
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


def test_golden_file_is_labelled():
    """The golden file says what it is, where its numbers come from and what it protects."""
    assert GOLDEN["label"].startswith("GOLDEN REGRESSION FILE")
    assert "rotorbearing run load-comparison" in GOLDEN["source"]
    assert GOLDEN["what_it_protects"] and GOLDEN["tolerances"]


def test_committed_verdicts_match_the_golden_file():
    """The committed campaign (14 cases x the golden number of realizations, all successful): per case the
    detected and FIV counts, both range verdicts, every realization's prominence to 0.01 dB; summary.csv
    holds one row per realization saying the same as its case file."""
    s = _committed()
    n = GOLDEN["realizations"]
    assert s["ensemble"]["realizations"] == n and len(s["cases"]) == 14 and not s["errors"]
    real = s["realization_cases"]
    assert len(real) == 14 * n and all(c["status"] == "success" for c in real.values())
    for c in s["cases"].values():
        key = f"{c['speed_rpm']:g}"
        assert c["realizations"] == c["completed"] == n
        assert c["detection_probability"]["successes"] == GOLDEN["detected_successes"][c["load_case"]][key]
        assert c["fiv_present_probability"]["successes"] == GOLDEN["fiv_present_successes"][c["load_case"]][key]
    assert {k: (None if v is None else v["verdict"]) for k, v in s["range_verdict"].items()} == GOLDEN["range_verdict"]
    for cid, c in real.items():
        assert c["detection_prominence_db"] == pytest.approx(GOLDEN["detection_prominence_db"][cid], abs=0.006), cid
    with open(COMMITTED / "summary.csv") as fh:
        rows = list(csv.DictReader(fh))
    assert len(rows) == 14 * n
    for r in rows:
        c = real[f"{r['ensemble_id']}_r{r['realization']}"]
        assert (r["fiv_present"] == "yes") == c["fiv_present"]
        assert (r["detected"] == "yes") == c["detected"]
        assert int(r["realization_seed"]) == c["realization"]["seed"]


def test_committed_verdicts_follow_the_current_rules():
    """Each committed realization's verdicts are what the code's rules give now from its numbers; each case's
    k of n and Wilson interval follow from its realizations; the range verdicts follow from the intervals."""
    from rotorbearing.analysis.detection import DetectionSettings
    from rotorbearing.analysis.fiv_metrics import FIVSettings, fiv_present
    from rotorbearing.analysis.stats import detection_probability
    from rotorbearing.campaign.ensembles import load_range_verdicts

    margin = DetectionSettings().margin_db
    s = _committed()
    real = s["realization_cases"]
    for cid, c in real.items():
        assert fiv_present(c["band_peak"], c["reference_band_peak"], FIVSettings())[0] == c["fiv_present"], cid
        assert (c["detection_prominence_db"] >= margin) == c["detected"], (cid, c["detection_prominence_db"], margin)
    for eid, c in s["cases"].items():
        mine = [real[k] for k in c["realization_case_ids"]]
        for flag, key in (("detected", "detection_probability"), ("fiv_present", "fiv_present_probability")):
            assert detection_probability([m[flag] for m in mine]).to_dict() == c[key], (eid, flag)
    recomputed = load_range_verdicts(s["cases"])
    assert {k: (None if v is None else v["verdict"]) for k, v in recomputed.items()} == GOLDEN["range_verdict"]


@pytest.mark.exudyn
def test_rerun_of_one_case_reproduces_its_golden_verdicts(tmp_path):
    """0.2 MPa, 87 rpm, realization 0 of the default preset, recomputed (see the module docstring) as the
    campaign ran it: its run-down chain from 141 rpm (a chain's case depends only on the cases before it, so
    the chain's first two cases are the same computation): FIV present, not detected, as in the golden file;
    static stern-bearing reaction to 1e-6, mean normal force within 0.5 %; the verdicts' distances from
    their thresholds: band peak over its reference above 1e6 (rule: 10) and prominence below 5 dB (margin
    10 dB)."""
    from rotorbearing.campaign.load_comparison import campaign_records, load_comparison_chain, rundown_chains

    g = GOLDEN["recomputed_case"]
    recs = campaign_records("default", speeds_rpm=(141.0, g["speed_rpm"]), load_cases=(g["load_case"],))
    chain = next(c for c in rundown_chains(recs) if any(r["case_id"] == g["case_id"] for r in c["chain"]))
    out = next(c for c in load_comparison_chain(chain, tmp_path)["chain"] if c["case_id"] == g["case_id"])
    assert out["protocol"]["started_from"] == "previous"
    assert out["status"] == "success"
    assert out["fiv_present"] is g["fiv_present"] and out["detected"] is g["detected"]
    assert out["band_peak"] / out["reference_band_peak"] > 1e6
    assert out["detection_prominence_db"] < 5.0
    assert out["static_stern_bearing_force_n"] == pytest.approx(g["static_stern_bearing_force_n"], rel=1e-6)
    assert out["normal_force_total"]["mean_n"] == pytest.approx(g["normal_force_mean_n"], rel=5e-3)
