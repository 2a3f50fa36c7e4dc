"""The paper's lateral premise ("the load enlarges the journal's lateral response") judged with intervals.

Expected values: the interval comparison from its definition (A above B when A's lower end exceeds B's
upper end) on intervals written by hand; the per-speed, per-quantity and overall verdicts of
rotorbearing.campaign.ensembles.lateral_premise derived below from hand-built case entries; the
modulation depth from a hand-made sine fit (amplitude / mean); the ensemble means and Student-t
intervals of the lateral quantities against scipy.stats.t (an independent implementation), through
the load-comparison study run on fake cases (no physics).
"""

import json

import pytest
from scipy import stats as sps

from rotorbearing.analysis.stats import compare_probabilities, interval_verdict, wilson_interval, Proportion
from rotorbearing.campaign import ensembles as ce
from rotorbearing.fiv.summary import FIVCaseSummary, NormalForceStats, SineFit


def test_interval_verdict_from_its_definition():
    """[2, 3] above [0.5, 1.5]: yes; [0, 1] below [2, 3]: no; [1, 2.5] and [2, 3] overlap: undecided;
    touching ends [1, 2] and [2, 3]: undecided (not wholly above or below); no interval (None): undecided.
    compare_probabilities, which now delegates to it, keeps its words: 0/20 vs 18/20 lower (Wilson
    [0, 0.161] vs [0.699, 0.972]), the reverse higher."""
    assert interval_verdict((2.0, 3.0), (0.5, 1.5)) == "yes"
    assert interval_verdict([0.0, 1.0], [2.0, 3.0]) == "no"
    assert interval_verdict((1.0, 2.5), (2.0, 3.0)) == "undecided"
    assert interval_verdict((1.0, 2.0), (2.0, 3.0)) == interval_verdict((2.0, 3.0), (1.0, 2.0)) == "undecided"
    assert interval_verdict(None, (2.0, 3.0)) == interval_verdict((2.0, 3.0), None) == "undecided"

    def p(k, n):
        return Proportion(k, n, k / n, wilson_interval(k, n))

    assert compare_probabilities(p(0, 20), p(18, 20)) == "lower"
    assert compare_probabilities(p(18, 20), p(0, 20)) == "higher"


def test_modulation_depth_is_sine_fit_amplitude_over_mean():
    """Segment sine fit 7500 N + 150 N sin(...): depth 150 / 7500 = 0.02; a negative fitted amplitude
    (the phase absorbs the sign) gives the same depth; no fit or a zero mean: None."""
    def summary(amp, mean):
        return FIVCaseSummary(normal_force_segment=NormalForceStats(sine_fit=SineFit(mean_n=mean, amplitude_n=amp)),
                              orbit_amplitude_y_m=5e-5, orbit_amplitude_z_m=2e-5)

    assert ce.normal_force_modulation_depth(summary(150.0, 7500.0)) == pytest.approx(0.02, rel=1e-12)
    assert ce.normal_force_modulation_depth(summary(-150.0, 7500.0)) == pytest.approx(0.02, rel=1e-12)
    assert ce.normal_force_modulation_depth(summary(150.0, 0.0)) is None
    assert ce.normal_force_modulation_depth(FIVCaseSummary()) is None
    q = ce.lateral_quantities(summary(150.0, 7500.0))
    assert q == {"orbit_amplitude_y_m": 5e-5, "orbit_amplitude_z_m": 2e-5,
                 "normal_force_modulation_depth": pytest.approx(0.02)}


def _m(lo, hi, n=4):
    """A mean / ci95 entry with the interval [lo, hi] (None: a single realization, no interval)."""
    if hi is None:
        return {"mean": lo, "ci95": None, "std": None, "n": 1}
    return {"mean": 0.5 * (lo + hi), "ci95": [lo, hi], "std": 1.0, "n": n}


def _entries():
    """Hand-built cases at 22, 87 and 141 rpm (and a zero-load-only 54 rpm case, which is left out):

    ============  ====================  ====================  ====================
    quantity      22 rpm (0.2 / zero)   87 rpm                141 rpm
    ============  ====================  ====================  ====================
    orbit y       [50, 60] / [100, 120]  [100, 130] / [110, 120]  [200, 210] / [100, 110]
                  -> no                 -> undecided (overlap)     -> yes
    orbit z       [1, 2] / [3, 4] no    [1, 2] / [3, 4] no    [1, 2] / [3, 4] no
    depth         0.05 (n = 1) / [0.01, 0.02] undecided   [0.05, 0.06] / [0.01, 0.02] yes  (same) yes
    ============  ====================  ====================  ====================

    Per quantity: orbit y has yes and no -> mixed; orbit z no everywhere -> no; depth yes and
    undecided -> undecided (the 22 rpm case could fall either way). Overall: a mixed part -> mixed.
    """
    rows = {22.0: ((50, 60), (100, 120), (0.05, None)), 87.0: ((100, 130), (110, 120), (0.05, 0.06)),
            141.0: ((200, 210), (100, 110), (0.05, 0.06))}
    out = {}
    for n, (y_loaded, y_light, d_loaded) in rows.items():
        out[f"0.2mpa_{n:g}rpm"] = {"load_case": "0.2mpa", "speed_rpm": n, "orbit_amplitude_y_m": _m(*y_loaded),
                                   "orbit_amplitude_z_m": _m(1, 2), "normal_force_modulation_depth": _m(*d_loaded)}
        out[f"zero-load_{n:g}rpm"] = {"load_case": "zero-load", "speed_rpm": n, "orbit_amplitude_y_m": _m(*y_light),
                                      "orbit_amplitude_z_m": _m(3, 4),
                                      "normal_force_modulation_depth": _m(0.01, 0.02)}
    out["zero-load_54rpm"] = {"load_case": "zero-load", "speed_rpm": 54.0, "orbit_amplitude_y_m": _m(1, 2)}
    return out


def test_lateral_premise_verdicts_from_hand_built_intervals():
    """The verdicts derived in :func:`_entries`' docstring, per speed, per quantity and overall; the
    ratio of the means (orbit y at 22 rpm: 55 / 110 = 0.5); with only the orbit z compared the
    overall verdict is no (the model's case: smaller under load everywhere)."""
    p = ce.lateral_premise(_entries(), light="zero-load", loaded="0.2mpa")
    assert [r["speed_rpm"] for r in p["per_speed"]] == [22.0, 87.0, 141.0]
    verdicts = {(r["speed_rpm"], k): r[k]["verdict"] for r in p["per_speed"] for k in ce.LATERAL_KEYS}
    assert verdicts == {
        (22.0, "orbit_amplitude_y_m"): "no", (87.0, "orbit_amplitude_y_m"): "undecided",
        (141.0, "orbit_amplitude_y_m"): "yes",
        (22.0, "orbit_amplitude_z_m"): "no", (87.0, "orbit_amplitude_z_m"): "no", (141.0, "orbit_amplitude_z_m"): "no",
        (22.0, "normal_force_modulation_depth"): "undecided", (87.0, "normal_force_modulation_depth"): "yes",
        (141.0, "normal_force_modulation_depth"): "yes"}
    assert p["per_speed"][0]["orbit_amplitude_y_m"]["ratio"] == pytest.approx(0.5)
    q = p["per_quantity"]
    assert q["orbit_amplitude_y_m"] == {"verdict": "mixed", "yes_rpm": [141.0], "no_rpm": [22.0],
                                        "undecided_rpm": [87.0]}
    assert q["orbit_amplitude_z_m"]["verdict"] == "no" and q["orbit_amplitude_z_m"]["no_rpm"] == [22.0, 87.0, 141.0]
    assert q["normal_force_modulation_depth"]["verdict"] == "undecided"
    assert p["overall"]["verdict"] == "mixed"
    only_z = ce.lateral_premise(_entries(), light="zero-load", loaded="0.2mpa", keys=("orbit_amplitude_z_m",))
    assert only_z["overall"]["verdict"] == "no"
    depth_only = ce.lateral_premise(_entries(), light="zero-load", loaded="0.2mpa",
                                    keys=("normal_force_modulation_depth",))
    assert depth_only["overall"]["verdict"] == "undecided"


def _fake_lateral_case(record, case_dir):
    """A case file without physics: realization i has orbit y = (100 + i) um under zero load and (10 + i) um
    under 0.2 MPa, orbit z a tenth of that, and a segment sine fit 100 (1 + i) N on 5000 N under both."""
    from rotorbearing.campaign.load_comparison import record_spec

    i = record["realization"]["index"]
    y_um = (100.0 if record["load_case"] == "zero-load" else 10.0) + i
    s = FIVCaseSummary(load_case=record["load_case"], speed_rpm=record["speed_rpm"], status="success",
                       reference_status="success", fiv_present=True, detected=True, band_peak_m_s2=1.0,
                       detection_prominence_db=20.0, orbit_amplitude_y_m=y_um * 1e-6,
                       orbit_amplitude_z_m=0.1 * y_um * 1e-6,
                       normal_force_segment=NormalForceStats(
                           mean_n=5000.0, sine_fit=SineFit(mean_n=5000.0, amplitude_n=100.0 * (1 + i))))
    return {**s.to_dict(), "spec": record_spec(record).to_dict(), "realization": record["realization"]}


def test_study_writes_lateral_entries_and_the_premise(tmp_path, monkeypatch):
    """The load-comparison study on fake cases (3 realizations at 87 rpm, :func:`_fake_lateral_case`).

    Zero-load orbit y 100, 101, 102 um: mean 101 um, Student-t half-width h = t(0.975, 2) * 1 / sqrt(3)
    = 2.48 um; 0.2 MPa 10, 11, 12 um: [8.5, 13.5] um, wholly below [98.5, 103.5]: "no", ratio of the means
    11 / 101. Orbit z a tenth: "no". Depth 0.02, 0.04, 0.06 under both loads (mean 0.04, half-width
    0.02 h): the same interval, "undecided". Overall: no and undecided -> "undecided". The report has the
    section."""
    from rotorbearing.commands.run import load_scenario

    mod = load_scenario("load-comparison")
    monkeypatch.setattr("rotorbearing.campaign.load_comparison.load_comparison_case", _fake_lateral_case)
    rc = mod.main(["--quick", "--out", str(tmp_path), "--executor", "serial", "--no-progress", "--speeds", "87",
                   "--realizations", "3", "--protocol", "rest"])  # one engine case per fake realization
    assert rc == 0
    data = json.loads((tmp_path / "summary.json").read_text())
    h = sps.t.ppf(0.975, 2) / 3 ** 0.5
    z = data["cases"]["zero-load_87rpm"]
    assert z["orbit_amplitude_y_m"]["mean"] == pytest.approx(101e-6, rel=1e-12)
    assert z["orbit_amplitude_y_m"]["ci95"] == pytest.approx([101e-6 - 1e-6 * h, 101e-6 + 1e-6 * h], rel=1e-9)
    assert z["orbit_amplitude_z_m"]["mean"] == pytest.approx(10.1e-6, rel=1e-12)
    assert z["normal_force_modulation_depth"]["mean"] == pytest.approx(0.04, rel=1e-12)
    assert z["normal_force_modulation_depth"]["ci95"] == pytest.approx([0.04 - 0.02 * h, 0.04 + 0.02 * h], rel=1e-9)
    lp = data["lateral_premise"]
    assert (lp["light"], lp["loaded"]) == ("zero-load", "0.2mpa")
    (row,) = lp["per_speed"]
    assert row["orbit_amplitude_y_m"]["verdict"] == row["orbit_amplitude_z_m"]["verdict"] == "no"
    assert row["orbit_amplitude_y_m"]["ratio"] == pytest.approx(11.0 / 101.0, rel=1e-12)
    assert row["normal_force_modulation_depth"]["verdict"] == "undecided"
    assert lp["overall"]["verdict"] == "undecided"
    assert "The lateral premise" in (tmp_path / "report.md").read_text()
