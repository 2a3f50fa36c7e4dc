"""The load-mechanisms study: hypotheses, the compression rule, summary.json, the CLI.

Expected values: hand-made speed sets whose subset relations are known by construction (the
paper's pattern -- FIV at every speed at zero load, none at <= 43 rpm under 0.2 MPa -- is a strict
subset; equal, wider and crossing sets are not); synthetic case summaries whose verdicts are set
by hand, so that the judged sets, and hence compresses_range, follow from the definition in
rotorbearing.campaign.mechanisms_report.RANGE_DEFINITION. One tiny real run (quick preset, one
speed, two hypotheses) checks that the override sets build valid models and that each case gets
the verdicts of its own hypothesis.
"""

import json

import pytest

from rotorbearing._validation import ParameterError
from rotorbearing.campaign.mechanisms import (
    HYPOTHESES,
    check_hypotheses,
    compresses_range,
    loses_low_speeds,
    mechanism_records,
    speed_sets,
)
from rotorbearing.studies.load_mechanisms import QUICK_HYPOTHESES
from rotorbearing.campaign.mechanisms_report import hypothesis_result
from rotorbearing.cli import main as cli_main
from rotorbearing.commands.run import load_scenario
from rotorbearing.fiv.summary import FIVCaseSummary

ALL = [22.0, 27.0, 33.0, 43.0, 54.0, 87.0, 141.0]


@pytest.mark.parametrize("zero,loaded,expected", [
    (ALL, [54.0, 87.0, 141.0], True),           # the paper: lost at <= 43 rpm under load
    (ALL, [22.0, 27.0], True),                  # compressed at the other end
    (ALL, [], True),                            # none under load, some at zero load
    (ALL, ALL, False),                          # equal
    ([54.0, 87.0], ALL, False),                 # wider under load
    ([22.0, 27.0], [27.0, 33.0], False),        # crossing
    ([], [], False),                            # nothing anywhere: equal
    ([22, 43], [22.0], True),                   # int and float speeds are the same speeds
])
def test_compresses_range_is_the_strict_subset(zero, loaded, expected):
    """compresses_range(z, p) is p a strict subset of z, on sets built by hand."""
    assert compresses_range(zero, loaded) is expected


def test_loses_low_speeds_is_the_papers_pattern():
    """Compressed with no loaded FIV at <= 43 rpm (and zero-load FIV there): true only for the low-end loss."""
    assert loses_low_speeds(ALL, [54.0, 87.0, 141.0]) is True
    assert loses_low_speeds(ALL, [43.0, 54.0]) is False          # 43 rpm is still present under load
    assert loses_low_speeds(ALL, [22.0, 27.0]) is False          # the high end lost
    assert loses_low_speeds([54.0, 87.0], [87.0]) is False       # nothing at <= 43 rpm to lose


def test_hypotheses_are_documented_override_sets():
    """Every hypothesis builds a valid model at one campaign point; H3 and the combinations with it are
    judged by detection; the combinations hold their parts' overrides; the quick set is a subset."""
    from rotorbearing.campaign.load_comparison import campaign_params

    for name, h in HYPOTHESES.items():
        assert h.description and h.title, name
        p = campaign_params("0.2mpa", 33.0, "quick", h.overrides_copy() or None)
        assert p.housing.enabled is h.uses_housing
    assert HYPOTHESES["H0"].overrides == {}
    assert [n for n, h in HYPOTHESES.items() if h.judged_by == "detected_speeds_rpm"] == [
        "H3", "H3-soft-mount", "H3-stiff-mount", "H1+H2+H3", "all"]
    combo = HYPOTHESES["all"].overrides
    assert combo["friction_law"] == "best_hersey" and combo["drive"]["model"] == "train"
    assert combo["stave"]["stiffness_pressure_exponent"] == 1.0 and combo["housing"]["enabled"] is True
    assert set(QUICK_HYPOTHESES) <= set(HYPOTHESES)


def test_records_are_prefixed_and_validated():
    """Two hypotheses x 2 loads x 1 speed x 1 realization: 4 records with distinct ids carrying their
    overrides; with 2 realizations 8, each case's two sharing its prefixed ensemble id."""
    from rotorbearing.case.ensemble import EnsembleSettings

    recs = mechanism_records(["H0", "H2"], "quick", [33.0], ensemble=EnsembleSettings(realizations=1))
    assert [r["case_id"] for r in recs] == ["H0_zero-load_33rpm_r0", "H0_0.2mpa_33rpm_r0", "H2_zero-load_33rpm_r0",
                                            "H2_0.2mpa_33rpm_r0"]
    two = mechanism_records(["H0", "H2"], "quick", [33.0], ensemble=EnsembleSettings(realizations=2))
    assert [r["ensemble_id"] for r in two[:2]] == ["H0_zero-load_33rpm"] * 2 and len(two) == 8
    assert "overrides" not in recs[0]
    assert recs[2]["overrides"] == {"stave": {"stiffness_pressure_exponent": 1.0}}
    assert recs[2]["params"]["stave"]["stiffness_pressure_exponent"] == 1.0
    with pytest.raises(ParameterError, match="hypotheses = 'H9'"):
        check_hypotheses(["H0", "H9"])
    with pytest.raises(ParameterError, match="more than once"):
        check_hypotheses(["H0", "H0"])


def test_hypothesis_overrides_on_the_default_are_the_hypotheses_own():
    """On the default preset (friction_law 'best', imposed spin) every hypothesis's overrides are its own,
    so the default study's records, and their fingerprints (the committed results/load_mechanisms), are
    those of before the preset-relative reading; every hypothesis is a model of its own there."""
    from rotorbearing.campaign.mechanisms import distinct_hypotheses, hypothesis_overrides

    for name, h in HYPOTHESES.items():
        assert hypothesis_overrides(h, "default") == h.overrides_copy(), name
    assert distinct_hypotheses(tuple(HYPOTHESES), "default") == tuple(HYPOTHESES)


def test_h1_on_a_mean_speed_law_hersey_scales_its_base():
    """On the main job's preset (calibrated_film: a Stribeck law plus a mean-speed term, kind "mean_speed") H1's
    law is the preset's record with its *base* Hersey-scaled and the term kept, so at 87 rpm (term 0) the case
    resolves to HerseyScaled of the preset's Stribeck law, as H1 did on that law before the term; at 489 rpm
    the same plus the term (0.1010 at the reference pressure, where the Hersey law is the base law)."""
    from rotorbearing.campaign.load_comparison import campaign_params
    from rotorbearing.campaign.mechanisms import hypothesis_overrides
    from rotorbearing.friction.laws import Stribeck
    from rotorbearing.friction.pressure import HerseyScaled
    from rotorbearing.multibody.friction_law import params_friction_law
    from rotorbearing.presets import read_preset

    table = read_preset("calibrated_film")["params"]["friction_law"]
    h1 = hypothesis_overrides(HYPOTHESES["H1"], "calibrated_film")
    assert h1 == {"friction_law": {**table, "base": {**table["base"], "hersey": True}}}
    law = params_friction_law(campaign_params("0.2mpa", 87.0, "calibrated_film", h1))
    assert isinstance(law, HerseyScaled) and isinstance(law.base, Stribeck)
    assert (law.base.mu0, law.base.mu1, law.base.a) == (table["base"]["mu0"], table["base"]["mu1"], table["base"]["a_s_m"])
    fast = params_friction_law(campaign_params("0.2mpa", 489.0, "calibrated_film", h1))
    assert (fast.base.mu0, fast.base.mu1) == pytest.approx((table["base"]["mu0"] + 0.1010, table["base"]["mu1"] + 0.1010))


def test_hypothesis_overrides_on_the_calibrated_preset():
    """On the calibrated preset (models/presets/calibrated.toml: local Stribeck law, drive train):
    H1's law is the preset's own record with hersey = true, so the case resolves to HerseyScaled of the
    calibrated Stribeck law (its coefficients from the preset file), normalised at the bearing level (its
    force-weighted mean over the 0.2 MPa static pressures equals the base law to 1e-12, the construction
    of HerseyScaled); H4 adds nothing (the preset has the train), so H4 is H0 and 'all' is H1+H2+H3: they
    are left out of the default set and refused when named, with a message naming both."""
    from rotorbearing.campaign.load_comparison import campaign_params
    from rotorbearing.campaign.mechanisms import check_distinct, distinct_hypotheses, hypothesis_overrides
    from rotorbearing.friction.laws import Stribeck
    from rotorbearing.friction.pressure import HerseyScaled
    from rotorbearing.multibody.friction_law import resolve_friction_law
    from rotorbearing.presets import read_preset

    law_table = read_preset("calibrated")["params"]["friction_law"]
    h1 = hypothesis_overrides(HYPOTHESES["H1"], "calibrated")
    assert h1 == {"friction_law": {**law_table, "hersey": True}}
    law = resolve_friction_law(campaign_params("0.2mpa", 87.0, "calibrated", h1).friction_law)
    assert isinstance(law, HerseyScaled) and isinstance(law.base, Stribeck)
    assert (law.base.mu0, law.base.mu1, law.base.a) == (law_table["mu0"], law_table["mu1"], law_table["a_s_m"])
    import numpy as np

    w = np.asarray(law.bearing_pressures_pa) / np.sum(law.bearing_pressures_pa)
    for v in (0.213, 0.842, 1.37):
        mean = sum(wi * float(law.mu(v, p)) for wi, p in zip(w, law.bearing_pressures_pa))
        assert mean == pytest.approx(float(law.base.mu(v)), abs=1e-12)
    assert hypothesis_overrides(HYPOTHESES["H4"], "calibrated") == {}
    assert hypothesis_overrides(HYPOTHESES["H2"], "calibrated") == HYPOTHESES["H2"].overrides
    names = distinct_hypotheses(tuple(HYPOTHESES), "calibrated")
    assert "H4" not in names and "all" not in names and len(names) == len(HYPOTHESES) - 2
    with pytest.raises(ParameterError, match="H4 is the same model as H0 on preset 'calibrated'"):
        check_distinct(["H0", "H4"], "calibrated")
    with pytest.raises(ParameterError, match=r"all is the same model as H1\+H2\+H3"):
        mechanism_records(["H1+H2+H3", "all"], "calibrated", [87.0])


def test_hersey_hypothesis_on_a_law_without_hersey_scaling_is_refused(monkeypatch):
    """A preset whose law is a named table (friction_law = 'table') has no Hersey scaling of its own law:
    H1 on it is a ParameterError naming the hypothesis, the preset and the law (before anything runs)."""
    from rotorbearing.campaign import mechanisms
    from rotorbearing.case import spec

    class _Preset:
        def params_table(self):
            return {"friction_law": "table"}

    monkeypatch.setattr(spec, "read_case_preset", lambda name: _Preset())
    with pytest.raises(ParameterError, match="hypothesis H1: preset 'x' has friction_law = 'table'"):
        mechanisms.hypothesis_overrides(HYPOTHESES["H1"], "x")
    assert mechanisms.hypothesis_overrides(HYPOTHESES["H2"], "x") == HYPOTHESES["H2"].overrides


def test_load_mechanisms_preset_option_and_folders():
    """--preset offers every preset file and each non-default preset writes beside results/load_mechanisms
    (results/load_mechanisms_<preset>, quick's as before); --quick with another preset is refused (exit 2
    through the CLI's ParameterError path, message naming both)."""
    from rotorbearing.presets import preset_names
    from rotorbearing.studies import load_mechanisms as study
    from rotorbearing.studies.preset_option import chosen_preset, preset_out_dir

    for n in preset_names():
        args = study.parse_args(["--preset", n])
        assert chosen_preset(args) == n
        out = preset_out_dir(study.DEFAULT_OUT, n)
        assert out == (study.DEFAULT_OUT if n == "default" else study.DEFAULT_OUT.parent / f"load_mechanisms_{n}")
    assert chosen_preset(study.parse_args(["--quick"])) == "quick"
    with pytest.raises(ParameterError, match="--quick runs the quick preset; got --preset calibrated"):
        chosen_preset(study.parse_args(["--quick", "--preset", "calibrated"]))


def test_a_study_without_preset_runs_the_calibrated_model_and_an_uncalibrated_preset_says_so(capsys):
    """Without --preset (and without --quick) a campaign study runs the main job's preset, calibrated_film_tight,
    the model calibrated to Table 1 and the Fig 3 band, silently. A preset outside CALIBRATED_PRESETS (the defaults, whose friction is
    flat against Table 1, issue 15's measurement; quick, its coarse version) says so on stderr, naming itself
    and the calibrated preset; the calibrated presets print nothing. Every calibrated preset is a shipped one,
    and each is covered by a Table 1 test: calibrated_film and calibrated_film_tight by the run-down test of
    test_calibration_joint, full by being the main job's model (test_presets)."""
    from pathlib import Path

    from rotorbearing.presets import preset_names
    from rotorbearing.studies import load_mechanisms as study
    from rotorbearing.studies.preset_option import CALIBRATED_PRESETS, CAMPAIGN_PRESET, chosen_preset

    assert CAMPAIGN_PRESET == "calibrated_film_tight" and set(CALIBRATED_PRESETS) <= set(preset_names())
    tested = Path(__file__).with_name("test_calibration_joint.py").read_text()
    assert all(f'"{n}"' in tested for n in CALIBRATED_PRESETS if n != "full")
    assert chosen_preset(study.parse_args([])) == "calibrated_film_tight"
    assert capsys.readouterr().err == ""
    for argv in (["--preset", "calibrated_film"], ["--preset", "full"], ["--preset", "calibrated_film_tight"]):
        chosen_preset(study.parse_args(argv))
        assert capsys.readouterr().err == ""
    for argv, name in ((["--preset", "default"], "default"), (["--quick"], "quick"),
                       (["--preset", "calibrated"], "calibrated")):
        chosen_preset(study.parse_args(argv))
        err = capsys.readouterr().err
        assert f"preset `{name}` is not calibrated to Table 1" in err and "calibrated_film_tight" in err


def _summary(load, n, fiv, detected, signal="stave_a"):
    return FIVCaseSummary(load_case=load, speed_rpm=n, status="success", reference_status="success",
                          fiv_present=fiv, band_peak_m_s2=1.0, detection_signal=signal, detected=detected,
                          measured_band_peak_m_s2=10.0 if detected else 1.0, detection_prominence_db=20.0)


def _paper_like(n_real=4, mixed=()):
    """FIV everywhere at stave level; detected everywhere at zero load but only above 43 rpm under load,
    ``n_real`` identical realizations per case; at the loaded speeds in ``mixed`` half of them detected."""
    out = [_summary("zero-load", n, True, True, "housing_a_y") for n in ALL for _ in range(n_real)]
    out += [_summary("0.2mpa", n, True, n > 43.0 or (n in mixed and i % 2 == 0), "housing_a_y")
            for n in ALL for i in range(n_real)]
    return out


def test_hypothesis_result_judges_by_the_hypothesis():
    """Ensembles of 4 identical realizations (Wilson: 4/4 -> [0.51, 1], wholly above 1/2; 0/4 -> [0, 0.49]):
    H0 (stave level: equal sets) does not compress ("no"), H3 (detected: the paper's pattern) does
    ("yes"), with the low-speed pattern. With 8 realizations and half of them detected under load at 22
    rpm (4/8 -> [0.22, 0.78]) the loaded set may hold 22 rpm or not: still a strict subset either way
    ("yes"), but the low-speed pattern is undecided. A single record per case decides nothing."""
    cases = _paper_like()
    r0 = hypothesis_result(HYPOTHESES["H0"], cases)
    r3 = hypothesis_result(HYPOTHESES["H3"], cases)
    assert r0["zero-load"]["fiv_speeds_rpm"] == ALL and r0["0.2mpa"]["fiv_speeds_rpm"] == ALL
    assert r0["compresses_range"] == "no" and r0["realizations"] == 4
    assert r3["0.2mpa"]["detected_speeds_rpm"] == [54.0, 87.0, 141.0]
    assert r3["compresses_range"] == "yes" and r3["loses_low_speeds"] == "yes"
    assert r3["detection_signals"] == ["housing_a_y"]
    assert r3["probabilities"]["0.2mpa"]["22"]["detected"]["ci95"][1] == pytest.approx(0.4899, abs=1e-4)
    mixed = hypothesis_result(HYPOTHESES["H3"], _paper_like(8, mixed=(22.0,)))
    assert mixed["0.2mpa"]["detected_possible_rpm"] == [22.0, 54.0, 87.0, 141.0]
    assert mixed["compresses_range"] == "yes" and mixed["loses_low_speeds"] == "undecided"
    single = hypothesis_result(HYPOTHESES["H3"], _paper_like(1))
    assert single["compresses_range"] == "undecided" and single["0.2mpa"]["detected_speeds_rpm"] == []
    # a failed case (verdicts None) counts as not present
    sets = speed_sets(cases + [FIVCaseSummary(load_case="0.2mpa", speed_rpm=200.0, status="failed")])
    assert 200.0 not in sets["0.2mpa"]["fiv_speeds_rpm"] + sets["0.2mpa"]["fiv_possible_rpm"]


def fake_chain(record, case_dir):
    """Stand-in for load_comparison_chain (the quick preset's protocol is the run-down): :func:`fake_case` for
    each case of the chain."""
    return {"chain": [fake_case(r, case_dir / r["case_id"]) for r in record["chain"]]}


def fake_case(record, case_dir):
    """Stand-in for load_comparison_case: the paper-like verdicts for every hypothesis, with the case's spec
    as the real case file has it."""
    from rotorbearing.campaign.load_comparison import record_spec

    n, lc = record["speed_rpm"], record["load_case"]
    housing = bool((record.get("overrides") or {}).get("housing", {}).get("enabled"))
    s = _summary(lc, n, True, lc == "zero-load" or n > 43.0, "housing_a_y" if housing else "stave_a")
    return {**s.to_dict(), "spec": record_spec(record).to_dict()}


def test_summary_json_structure_and_report(tmp_path, monkeypatch):
    """The scenario on synthetic cases (serial executor, no onset maps): summary.json has exactly the
    required per-hypothesis keys, compresses_range "yes" only where the hypothesis is judged by detection
    ("no" elsewhere; the quick preset's 4 realizations per case, all alike), and the report holds the
    verdict table."""
    mod = load_scenario("load-mechanisms")
    monkeypatch.setattr("rotorbearing.campaign.load_comparison.load_comparison_chain", fake_chain)
    rc = mod.main(["--quick", "--out", str(tmp_path), "--executor", "serial", "--no-onset-maps", "--no-progress",
                   "--hypotheses", "H0", "H3", "H1+H2+H3"])
    assert rc == 0
    data = json.loads((tmp_path / "summary.json").read_text())
    assert list(data["hypotheses"]) == ["H0", "H3", "H1+H2+H3"]
    for name, h in data["hypotheses"].items():
        assert {"zero-load", "0.2mpa", "compresses_range", "description", "overrides"} <= set(h), name
        for lc in ("zero-load", "0.2mpa"):
            assert set(h[lc]) == {"fiv_speeds_rpm", "detected_speeds_rpm", "fiv_possible_rpm",
                                  "detected_possible_rpm"}
        assert h["zero-load"]["fiv_speeds_rpm"] == ALL
    assert {n: h["compresses_range"] for n, h in data["hypotheses"].items()} == {
        "H0": "no", "H3": "yes", "H1+H2+H3": "yes"}
    assert data["hypotheses"]["H3"]["overrides"] == {"housing": {"enabled": True}}
    report = (tmp_path / "report.md").read_text()
    assert "| H3 | detected | 22, 27, 33, 43, 54, 87, 141 | 22, 27, 33, 43, 54, 87, 141 | " \
           "22, 27, 33, 43, 54, 87, 141 | 54, 87, 141 | **yes** | **yes** |" in report
    assert "the measured signal is the stave's own acceleration" in report
    assert (tmp_path / "figures" / "fig11_per_hypothesis.png").stat().st_size > 0


@pytest.mark.parametrize("argv,needle", [
    (["--hypotheses", "H9"], "hypotheses = 'H9'"),
    (["--workers", "0"], "--workers = 0"),
    (["--speeds", "-10"], "operating.speed_rpm"),
])
def test_bad_input_is_exit_2_naming_the_parameter(tmp_path, capsys, argv, needle):
    """An unknown hypothesis, a zero worker count or a negative speed: exit 2, the parameter named,
    no traceback, nothing written."""
    out = tmp_path / "out"
    assert cli_main(["run", "load-mechanisms", "--quick", "--out", str(out)] + argv) == 2
    err = capsys.readouterr().err
    assert needle in err and "Traceback" not in err
    assert not out.exists()


def test_onset_map_load_case_is_a_parameter():
    """with_load_case swaps the spec's load-case file and suffixes the name; an unknown load case is refused."""
    onset = load_scenario("fiv-onset-map")
    data = {"name": "fiv_onset", "base_files": ["../load_cases/0.2mpa.toml", "other.toml"]}
    got = onset.with_load_case(data, "zero-load")
    assert got["name"] == "fiv_onset_zero-load"
    assert got["base_files"][0] == "other.toml" and got["base_files"][1].endswith("load_cases/zero-load.toml")
    with pytest.raises(ParameterError, match="--load-case"):
        onset.with_load_case(data, "1mpa")


@pytest.mark.exudyn
def test_tiny_real_run(tmp_path):
    """Quick preset, 33 rpm, H0 and H2 (4 real cases x 2 realizations, about 20 s of CPU): every case
    succeeds and is judged, the stave signal is measured (no housing), and each hypothesis's stave carries
    its own beta (its FIV verdict at stave level agrees with the load comparison's at 33 rpm for H0:
    present under both loads, results/load_comparison/report.md; two realizations decide nothing against
    1/2 -- Wilson 2/2 is [0.34, 1] -- so 33 rpm is a possible speed under both loads and the verdict
    "undecided")."""
    mod = load_scenario("load-mechanisms")
    rc = mod.main(["--quick", "--out", str(tmp_path), "--no-onset-maps", "--no-progress", "--workers", "2",
                   "--hypotheses", "H0", "H2", "--speeds", "33", "--realizations", "2"])
    assert rc == 0
    data = json.loads((tmp_path / "summary.json").read_text())
    h0 = data["hypotheses"]["H0"]
    assert h0["zero-load"]["fiv_possible_rpm"] == [33.0] and h0["0.2mpa"]["fiv_possible_rpm"] == [33.0]
    assert h0["probabilities"]["zero-load"]["33"]["fiv_present"]["successes"] == 2
    assert h0["probabilities"]["0.2mpa"]["33"]["fiv_present"]["successes"] == 2
    assert h0["compresses_range"] == "undecided"
    for cid in ("H0_zero-load_33rpm_r0", "H2_0.2mpa_33rpm_r1"):
        # the quick preset's run-down: one chain per hypothesis, load and realization (here of one speed)
        chain = json.loads((tmp_path / "cases" / f"{cid.replace('_33rpm_', '_rundown_')}.json").read_text())
        case = next(c for c in chain["summary"]["chain"] if c["case_id"] == cid)
        assert case["protocol"]["started_from"] == "rest"
        assert case["detection_signal"] == "stave_a"
        # the verdict is the documented rule at its 10 dB margin (rotorbearing.analysis.detection), for the
        # case and its constant-friction reference (was: a type check and a peak inside the band detect()
        # searches, which could not fail)
        assert case["detected"] == (case["detection_prominence_db"] >= 10.0)
        assert case["reference_detected"] == (case["reference_detection_prominence_db"] >= 10.0)


def test_margin_sensitivity_recomputes_the_detected_sets_from_prominences():
    """margin_sensitivity on hand-made prominences: zero load 30 dB at every speed, 0.2 MPa 5 dB at <= 43 rpm
    and 20 dB above; references at 12 dB at one case. Margins 6-20 dB: the loaded set is the three speeds
    above 43 rpm, a strict subset with the low-speed pattern; <= 5 dB: equal sets (no compression); 21-30 dB:
    the loaded set is empty, a strict subset but with no loaded FIV left, which still 'compresses' and loses
    the low speeds by the definitions; above 30 dB: both empty (no). The reference count at a margin is the
    number of references at or above it (the 12 dB one up to 12 dB, the 2 dB ones never in 3-32 dB).
    Every case is an ensemble of 4 identical realizations (4/4 and 0/4 are decided against 1/2); the failed
    200 rpm case has no zero-load counterpart and is not compared."""
    from rotorbearing.campaign.mechanisms_report import margin_sensitivity

    cases = []
    for n in [v for v in ALL for _ in range(4)]:
        cases.append(FIVCaseSummary(load_case="zero-load", speed_rpm=n, status="success", detection_prominence_db=30.0,
                                    reference_detection_prominence_db=12.0 if n == 22.0 else 2.0))
        cases.append(FIVCaseSummary(load_case="0.2mpa", speed_rpm=n, status="success",
                                    detection_prominence_db=5.0 if n <= 43.0 else 20.0,
                                    reference_detection_prominence_db=2.0))
    cases.append(FIVCaseSummary(load_case="0.2mpa", speed_rpm=200.0, status="failed"))  # never detected
    ms = margin_sensitivity(cases, margins_db=[float(m) for m in range(3, 33)])
    assert ms["compresses_range_at_db"] == [float(m) for m in range(6, 31)]
    assert ms["loses_low_speeds_at_db"] == [float(m) for m in range(6, 31)]
    assert ms["reference_detected_at_db"]["12"] == 4 and ms["reference_detected_at_db"]["13"] == 0
    assert ms["reference_detected_at_db"]["3"] == 4


def test_report_reads_light_and_loaded_cases_from_the_load_case_files():
    """The report's light and loaded cases are the lightest and heaviest ``bearing_pressure_pa`` of
    ``models/load_cases/*.toml`` (read here with tomllib: 0 Pa self weight and 0.2 MPa), and its
    verdict table is headed with their labels (the committed report's header)."""
    import tomllib

    from rotorbearing.campaign import mechanisms_report as mr
    from rotorbearing.presets import LOAD_CASE_DIR

    p = {f.stem: tomllib.loads(f.read_text())["load_case"]["bearing_pressure_pa"] for f in LOAD_CASE_DIR.glob("*.toml")}
    assert (mr.LIGHT, mr.LOADED) == (min(p, key=p.get), max(p, key=p.get)) == ("zero-load", "0.2mpa")
    md = mr.report_markdown({}, {}, preset="quick", figures={"fig11_grid": "f.png"}, onset={}, timing={})
    assert ("| hypothesis | judged by | FIV zero load [rpm] | FIV 0.2 MPa [rpm] | detected zero load [rpm] | "
            "detected 0.2 MPa [rpm] | compresses_range | paper's low-speed pattern |") in md
