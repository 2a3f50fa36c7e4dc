"""False-alarm rate and detection power of both rules (rotorbearing.case.false_alarm).

Rates known by construction: 2 s records at 10 kHz (99 Welch averages of 0.05 s) of three kinds,
- quiet: white noise n0 = 1e-3 m/s^2/sqrt(Hz): prominence below 8 dB (tests/test_false_alarm.py) and
  band amplitude about sqrt(2 n0^2 30 Hz) = 7.7e-3 m/s^2, 32 dB below the 0.316 m/s^2 threshold:
  neither rule fires;
- loud: white noise n0 = 0.05 (band amplitude 0.39 m/s^2 expected, about 2 dB over the threshold
  and its largest-of-26-bins estimate higher still; prominence below 8 dB): the amplitude rule only;
- toned: quiet noise plus a 5 m/s^2 tone at 1360 Hz (prominence 56 dB, amplitude 34 dB over the
  floor): both rules;
so each rate is k / n exactly, and its interval is the Wilson interval written out here:
centre (p + z^2/2n) / (1 + z^2/n), half-width z / (1 + z^2/n) sqrt(p (1 - p) / n + z^2 / 4n^2).
"""

import math
from types import SimpleNamespace

import numpy as np
import pytest

from rotorbearing._validation import ParameterError
from rotorbearing.analysis.detection import DetectionSettings
from rotorbearing.case.false_alarm import case_records, rule_rates

FS = 10000.0
T = np.arange(int(2.0 * FS)) / FS
Z = 1.959963984540054


def _wilson(k, n):
    p = k / n
    d = 1 + Z**2 / n
    c = (p + Z**2 / (2 * n)) / d
    h = Z / d * math.sqrt(p * (1 - p) / n + Z**2 / (4 * n * n))
    return (0.0 if k == 0 else c - h, 1.0 if k == n else c + h)


def _records(kinds, seed):
    rng = np.random.default_rng(seed)
    out = []
    for kind in kinds:
        n0 = 0.05 if kind == "loud" else 1e-3
        x = n0 * math.sqrt(FS / 2) * rng.standard_normal(T.size)
        if kind == "toned":
            x = x + 5.0 * np.sin(2 * np.pi * 1360.0 * T + rng.uniform(0, 2 * np.pi))
        out.append((T, x))
    return out


def _check(p, k, n):
    assert (p.successes, p.trials) == (k, n)
    assert p.estimate == pytest.approx(k / n, abs=1e-15)
    assert p.ci95 == pytest.approx(_wilson(k, n), abs=1e-12)


def test_rates_known_by_construction():
    """References: 3 toned, 4 loud, 13 quiet -> false alarms 3/20 (prominence) and 7/20 (amplitude).
    FIV records: 7 toned + 1 quiet with FIV present, 2 quiet without -> power 7/8, firing 7/10 for both
    rules. Each with the closed-form Wilson interval; 3/20 has the interval 0.052-0.36 and 7/20
    0.18-0.57, both wholly above 5 %: "no"."""
    refs = _records(["toned"] * 3 + ["loud"] * 4 + ["quiet"] * 13, seed=1)
    fivs = _records(["toned"] * 7 + ["quiet"] * 3, seed=2)
    present = [True] * 8 + [False, None]
    study = rule_rates(refs, fivs, DetectionSettings(), fiv_present=present)
    prom, amp = study.rule("prominence"), study.rule("amplitude")
    _check(prom.false_alarm, 3, 20)
    _check(amp.false_alarm, 7, 20)
    for r in (prom, amp):
        _check(r.power, 7, 8)
        _check(r.firing, 7, 10)
    assert _wilson(3, 20)[0] == pytest.approx(0.0524, abs=1e-4)
    assert prom.meets_requirement == amp.meets_requirement == "no"
    assert len(amp.reference_values) == 20 and len(amp.fiv_values) == 8
    # toned references stand ~34 dB over the floor: amplitude 5 m/s^2 within 0.1 dB
    assert max(amp.reference_values) == pytest.approx(5.0, rel=0.012)
    d = study.to_dict()
    assert d["rules"]["amplitude"]["false_alarm"]["successes"] == 7
    assert d["rules"]["prominence"]["reference_max"] == pytest.approx(max(prom.reference_values))


@pytest.mark.parametrize("n, verdict", [(80, "yes"), (20, "undecided")])
def test_requirement_needs_enough_references(n, verdict):
    """0 false alarms of n: Wilson upper end z^2 / (n + z^2) = 0.0458 for n = 80 (meets 5 %: "yes") and
    0.161 for n = 20 ("undecided"); 0 firings, so the interval is [0, z^2 / (n + z^2)]."""
    study = rule_rates(_records(["quiet"] * n, seed=n), [], DetectionSettings())
    for r in study.rules:
        assert r.false_alarm.successes == 0
        assert r.false_alarm.ci95[1] == pytest.approx(Z**2 / (n + Z**2), rel=1e-12)
        assert r.meets_requirement == verdict
        assert r.power is None and r.firing is None


def test_declared_margins_are_used():
    """The same loud records (amplitude ~12-14 dB over 0.1 m/s^2) fire at the declared 10 dB margin and
    not at a declared 20 dB: the rates follow the settings, not a fixed threshold."""
    refs = _records(["loud"] * 5, seed=4)
    assert rule_rates(refs, [], DetectionSettings()).rule("amplitude").false_alarm.successes == 5
    strict = DetectionSettings(amplitude_margin_db=20.0)
    assert rule_rates(refs, [], strict).rule("amplitude").false_alarm.successes == 0


def test_bad_input_is_refused():
    """No reference record, fiv_present of the wrong length, settings of the wrong type, a requirement
    outside [0, 1], an unknown rule name: each a ParameterError naming the parameter."""
    refs = _records(["quiet"], seed=5)
    with pytest.raises(ParameterError, match="reference_records"):
        rule_rates([], refs)
    with pytest.raises(ParameterError, match="fiv_present has 2 entries for 1"):
        rule_rates(refs, refs, fiv_present=[True, False])
    with pytest.raises(ParameterError, match="settings must be a DetectionSettings"):
        rule_rates(refs, refs, {"margin_db": 10.0})
    with pytest.raises(ParameterError, match=r"max_false_alarm = 1\.5"):
        rule_rates(refs, refs, max_false_alarm=1.5)
    with pytest.raises(ParameterError, match="rule must be one of"):
        rule_rates(refs, []).rule("loudness")


def test_case_records_take_the_measured_records_and_presence():
    """Two results with both records, one failed run (no signals): 2 references, 2 FIV records, their
    fiv_present flags in order."""
    refs = _records(["quiet", "toned"], seed=6)
    ok = [SimpleNamespace(signals={"reference_measured_t": t, "reference_measured_acceleration": x,
                                   "measured_t": t, "measured_acceleration": x},
                          summary=SimpleNamespace(fiv_present=p)) for (t, x), p in zip(refs, (True, False))]
    failed = SimpleNamespace(signals=None, summary=SimpleNamespace(fiv_present=None))
    r, f, present = case_records(ok + [failed])
    assert len(r) == len(f) == 2 and present == [True, False]
    assert r[1][1] is refs[1][1]


@pytest.mark.exudyn
def test_measure_false_alarms_on_a_quick_ensemble():
    """Quick preset, 0.2 MPa, 141 rpm, 2 realizations: every realization gives a reference and an FIV
    record (2 trials each), the pooled counts are the case's, and the two kinds of record sit where the
    physics puts them. Stave stick-slip of ~0.1 mm at ~1.2 kHz is (2 pi f)^2 x ~ 5e3 m/s^2 (the committed
    campaign: 1.2e4 m/s^2 at this case), so the FIV band amplitude exceeds 100 m/s^2; the constant-friction
    reference slides steadily (no negative slope) and only rings from the start-up, far below 1 m/s^2.
    So the amplitude rule at its declared 0.316 m/s^2 fires on both FIV records and on neither reference."""
    from rotorbearing.case.ensemble import EnsembleSettings
    from rotorbearing.case.false_alarm import measure_false_alarms

    study = measure_false_alarms("quick", [("0.2mpa", 141.0)], EnsembleSettings(realizations=2, base_seed=3))
    (case,) = study.cases
    assert (case["load_case"], case["speed_rpm"], case["realizations"]) == ("0.2mpa", 141.0, 2)
    amp = study.rule("amplitude")
    assert amp.false_alarm.trials == 2 and amp.power.trials == 2
    for rule in ("prominence", "amplitude"):
        r = study.rule(rule)
        assert case[rule]["false_alarms"] == [r.false_alarm.successes, r.false_alarm.trials]
        assert case[rule]["fired_with_fiv"] == [r.power.successes, r.power.trials]
    assert max(amp.reference_values) < 1.0
    assert min(amp.fiv_values) > 100.0
    assert (amp.false_alarm.successes, amp.power.successes) == (0, 2)
    assert study.settings.segment_s == 0.025  # the quick preset's declared rule


def test_rates_from_stored_statistics_equal_the_rates_from_the_records():
    """The records of test_rates_known_by_construction, reduced to the statistics a campaign's case files keep
    (prominence [dB], band amplitude [m/s^2] of each record, as detect() measured them): every rate, interval,
    requirement verdict and value list equals rule_rates on the records themselves (same decision,
    DetectionSettings.fires). Also at a margin moved onto a record's own value (the >= boundary)."""
    from rotorbearing.analysis.detection import detect
    from rotorbearing.case.false_alarm import rates_from_statistics

    refs = _records(["toned"] * 3 + ["loud"] * 4 + ["quiet"] * 13, seed=1)
    fivs = _records(["toned"] * 7 + ["quiet"] * 3, seed=2)
    present = [True] * 8 + [False, None]
    stats = lambda recs: [(d.prominence_db, d.band_amplitude_m_s2) for d in (detect(t, x) for t, x in recs)]
    edge = DetectionSettings().amplitude_db(stats(refs)[5][1])  # a loud reference's own level: fires at >=
    for settings in (DetectionSettings(), DetectionSettings(amplitude_margin_db=edge)):
        a = rule_rates(refs, fivs, settings, fiv_present=present).to_dict()
        b = rates_from_statistics(stats(refs), stats(fivs), settings, fiv_present=present).to_dict()
        assert a == b
    assert rates_from_statistics(stats(refs), [], DetectionSettings(amplitude_margin_db=edge)).rule(
        "amplitude").false_alarm.successes >= 1
    with pytest.raises(ParameterError, match="reference_stats"):
        rates_from_statistics([], stats(fivs))
    with pytest.raises(ParameterError, match="max_false_alarm"):
        rates_from_statistics(stats(refs), [], max_false_alarm=1.5)


def test_detection_settings_fires_is_detects_decision():
    """DetectionSettings.fires on a record's statistics gives detect()'s own verdicts for every rule, on quiet,
    loud and toned records and at margins set exactly onto a record's statistics (>=: fires)."""
    from rotorbearing.analysis.detection import VERDICT_RULES, detect

    for t, x in _records(["quiet", "loud", "toned"], seed=3):
        d0 = detect(t, x)
        for s in (DetectionSettings(), DetectionSettings(margin_db=max(d0.prominence_db, 0.0)),
                  DetectionSettings(amplitude_margin_db=min(max(d0.amplitude_db, 0.0), 100.0))):
            d = detect(t, x, s)
            for rule in VERDICT_RULES:
                assert s.fires(rule, d.prominence_db, d.band_amplitude_m_s2) is d.fired(rule)
    with pytest.raises(ParameterError, match="rule"):
        DetectionSettings().fires("loudest", 20.0, 1.0)


def _fake_result(load, ref_prom, ref_amp, prom, amp, present, detection=None):
    summary = SimpleNamespace(reference_detection_prominence_db=ref_prom, reference_detection_band_amplitude_m_s2=ref_amp,
                              detection_prominence_db=prom, detection_band_amplitude_m_s2=amp, fiv_present=present,
                              detection_rules_fired=None if prom is None else tuple(
                                  r for r in ("prominence", "amplitude")
                                  if (detection or DetectionSettings()).fires(r, prom, amp)))
    spec = SimpleNamespace(analysis=SimpleNamespace(detection=detection or DetectionSettings()))
    return SimpleNamespace(summary=summary, spec=spec)


def test_campaign_detection_rule_rates_count_the_campaigns_own_records():
    """rotorbearing.campaign.ensembles.detection_rule_rates on fake realizations (default rules: 10 dB
    prominence, 0.316 m/s^2 amplitude). Zero load: references (12 dB, 0.1), (3 dB, 0.5), (2 dB, 0.01), one
    failed (None); models (30 dB, 50), FIV present, and (5 dB, 0.2), FIV absent. 0.2 MPa: reference
    (1 dB, 0.02); model (8 dB, 40), present. Counted by hand: prominence false alarms 1/3 at zero load,
    0/1 under load, 1/4 pooled, power 1/2 pooled (the 30 dB one); amplitude false alarms 1/3, 0/1, 1/4,
    power 2/2. Wilson intervals by the closed form; per-load entries without the value lists; realizations
    judged with two rule sets refused; no judged reference: None. Each rule as the verdict rule counts the
    realizations it fired on."""
    from rotorbearing.campaign.ensembles import detection_rule_rates

    groups = {"zero-load_33rpm": {"load_case": "zero-load", "speed_rpm": 33.0, "results": [
        _fake_result("zero-load", 12.0, 0.1, 30.0, 50.0, True), _fake_result("zero-load", 3.0, 0.5, 5.0, 0.2, False),
        _fake_result("zero-load", 2.0, 0.01, None, None, None), _fake_result("zero-load", None, None, None, None, None)]},
        "0.2mpa_33rpm": {"load_case": "0.2mpa", "speed_rpm": 33.0, "results": [_fake_result("0.2mpa", 1.0, 0.02, 8.0, 40.0, True)]}}
    r = detection_rule_rates(groups)
    assert list(r["per_load"]) == ["zero-load", "0.2mpa"] and r["max_false_alarm"] == 0.05
    for rule in ("prominence", "amplitude"):
        fa = r["all"][rule]["false_alarm"]
        assert (fa["successes"], fa["trials"]) == (1, 4) and fa["ci95"] == pytest.approx(_wilson(1, 4), abs=1e-12)
        assert (r["per_load"]["zero-load"][rule]["false_alarm"]["successes"], r["per_load"]["zero-load"][rule][
            "false_alarm"]["trials"]) == (1, 3)
        assert r["per_load"]["0.2mpa"][rule]["false_alarm"]["successes"] == 0
        assert "reference_values" not in r["per_load"]["0.2mpa"][rule]
    assert (r["all"]["prominence"]["power"]["successes"], r["all"]["prominence"]["power"]["trials"]) == (1, 2)
    assert (r["all"]["amplitude"]["power"]["successes"], r["all"]["amplitude"]["power"]["trials"]) == (2, 2)
    assert r["all"]["amplitude"]["reference_max"] == 0.5 and r["all"]["prominence"]["fiv_min"] == 8.0
    # each rule as the verdict rule: zero load 1 of 2 judged realizations (prominence), 2 of 2 (amplitude)
    v = r["verdicts"]
    assert [(x["successes"], x["trials"]) for x in v["prominence"]["detected_speeds"]["zero-load"]] == [(1, 2)]
    assert [(x["successes"], x["trials"]) for x in v["amplitude"]["detected_speeds"]["0.2mpa"]] == [(1, 1)]
    assert v["amplitude"]["range_verdict"]["verdict"] in ("yes", "no", "undecided")
    groups["0.2mpa_33rpm"]["results"].append(_fake_result("0.2mpa", 1.0, 0.02, 8.0, 40.0, True,
                                                          DetectionSettings(margin_db=6.0)))
    with pytest.raises(ParameterError, match="detection settings"):
        detection_rule_rates(groups)
    assert detection_rule_rates({"a": {"load_case": "0.2mpa", "speed_rpm": 33.0, "results": [
        _fake_result("0.2mpa", None, None, 8.0, 40.0, True)]}}) is None
