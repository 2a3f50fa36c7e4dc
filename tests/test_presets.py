"""The presets are data (models/presets/*.toml), read by one loader, and equal the dicts they replaced.

The expected values below are the ``PRESETS`` dict that rotorbearing/campaign/load_comparison.py
held before the presets became files (and its ``LOAD_CASES`` dict), copied here literally so that
a changed file fails: the physics of a preset cannot move unnoticed.
"""

import pytest

from rotorbearing import ParameterError
from rotorbearing import presets as presets_mod
from rotorbearing.campaign import load_comparison as lc_mod

#: The dicts as they were in the code (REPLAY_RTOL = 1e-8 written out).
OLD_PRESETS = {
    "quick": {
        "params": {
            "shaft": {"n_elements": 10},
            "stern_bearing": {"n_segments": 4},
            "operating": {"ramp_s": 0.02, "settle_s": 0.02, "record_s": 0.05, "sample_rate_hz": 20000.0},
        },
        "replay_rtol": 1e-8,
        "replay_lyapunov": False,
        "detection": {"segment_s": 0.025},
    },
    "default": {
        "params": {
            "operating": {"ramp_s": 0.05, "settle_s": 0.05, "record_s": 0.2, "sample_rate_hz": 20000.0},
        },
        "replay_rtol": 1e-8,
        "replay_lyapunov": True,
    },
}
OLD_LOAD_CASES = {"zero-load": 0.0, "0.2mpa": 0.2e6}


def _same(a, b, where=""):
    """Equal value by value, types included (an int 10 is not a float 10.0 here)."""
    assert type(a) is type(b), f"{where}: {type(a).__name__} != {type(b).__name__}"
    if isinstance(a, dict):
        assert set(a) == set(b), f"{where}: keys {sorted(a)} != {sorted(b)}"
        for k in a:
            _same(a[k], b[k], f"{where}.{k}")
    else:
        assert a == b, f"{where}: {a!r} != {b!r}"


def test_preset_files_are_the_old_dicts_value_by_value():
    from rotorbearing.analysis.detection import DetectionSettings
    from rotorbearing.analysis.settings import AnalysisSettings

    assert presets_mod.preset_names() == ("calibrated", "calibrated_film", "calibrated_film_tight", "calibrated_tight",
                                          "default", "fe", "full", "held", "quick")
    for name, old in OLD_PRESETS.items():
        got = lc_mod.campaign_preset(name)
        _same(got["params"], old["params"], f"{name}.params")
        _same(got["replay"], {"rtol": old["replay_rtol"], "lyapunov": old["replay_lyapunov"]}, f"{name}.replay")
        # the analysis settings: the old code's DetectionSettings(**preset.get("detection", {})) and
        # default FIV and sensor settings, compared field by field
        assert got["analysis"] == AnalysisSettings(detection=DetectionSettings(**old.get("detection", {})))


def test_replay_rtol_of_the_files_is_the_compiled_default():
    from rotorbearing.reduced.compiled import REPLAY_RTOL

    assert all(lc_mod.campaign_preset(n)["replay"]["rtol"] == REPLAY_RTOL for n in presets_mod.preset_names())


def test_load_cases_come_from_their_files_lightest_first():
    import rotorbearing as rb

    assert lc_mod.LOAD_CASES == tuple(OLD_LOAD_CASES) == rb.LOAD_CASE_NAMES
    for name, p_pa in OLD_LOAD_CASES.items():
        got = lc_mod.campaign_params(name, 87.0, "quick").load_case
        assert (got.name, got.bearing_pressure_pa, got.gravity) == (name, p_pa, True)


@pytest.fixture
def preset_dir(tmp_path, monkeypatch):
    from rotorbearing.case.spec import read_case_preset

    monkeypatch.setattr(presets_mod, "PRESET_DIR", tmp_path)
    read_case_preset.cache_clear()
    yield tmp_path
    read_case_preset.cache_clear()


@pytest.mark.parametrize("text, key", [
    ("bogus = 1\n", "bogus"),
    ("[replay]\nrtol = 1e-8\nlyapnuov = true\n", "lyapnuov"),
    ("[params.operating]\nrecord_z = 0.1\n", "record_z"),
    ("[params.shaftt]\nn_elements = 4\n", "shaftt"),
    ("[analysis.detection]\nsegment = 0.1\n", "segment"),
    ("[analysis]\nband = [1000.0, 1500.0]\n", "band"),
    ("[analysis.fiv]\nband_lo_hz = 1000.0\n", "band_lo_hz"),
    ("[analysis.sensr]\nseed = 1\n", "sensr"),
    ("[ensemble]\nrealisations = 4\n", "realisations"),
])
def test_unknown_key_is_an_error_naming_key_and_file(preset_dir, text, key):
    (preset_dir / "mine.toml").write_text(text)
    with pytest.raises(ParameterError, match=key) as info:
        lc_mod.campaign_preset("mine")
    assert "mine.toml" in str(info.value)


def test_unknown_preset_names_the_choices(preset_dir):
    with pytest.raises(ParameterError, match="not one of"):
        presets_mod.read_preset("nope")


def test_analysis_settings_round_trip_and_one_band():
    from rotorbearing.analysis.bands import FRICTION_BAND_HZ
    from rotorbearing.analysis.detection import DetectionSettings
    from rotorbearing.analysis.settings import AnalysisSettings

    s = AnalysisSettings.from_dict({"band_hz": [1000.0, 1500.0], "detection": {"margin_db": 6.0}})
    assert s.fiv.band_lo_hz == s.detection.band_lo_hz == 1000.0 and s.detection.margin_db == 6.0
    assert AnalysisSettings.from_dict(s.to_dict()) == s
    assert AnalysisSettings().band_hz == FRICTION_BAND_HZ
    with pytest.raises(ParameterError, match="friction band is one setting"):
        AnalysisSettings(detection=DetectionSettings(band_lo_hz=1000.0))


def test_campaign_records_carry_the_analysis_settings():
    rec = lc_mod.campaign_records("quick", (87.0,), ("zero-load",))[0]
    assert rec["analysis"]["detection"]["segment_s"] == 0.025
    assert rec["analysis"]["band_hz"] == [1100.0, 1600.0]
    assert rec["replay"] == {"rtol": 1e-8, "lyapunov": False}


def test_quick_settings_file_is_complete_and_strict(tmp_path):
    """models/studies/quick.toml holds a table for every study that has a --quick size and nothing else;
    the values the studies read are the smoke-test sizes stated in the file (t_end 20 s instead of the
    paper's 100 s, a 60 x 60 regime map); an unknown key is an error naming the file, table and key."""
    import pytest

    from rotorbearing._validation import ParameterError
    from rotorbearing.io import read_toml
    from rotorbearing.studies import quick
    from rotorbearing.studies.load_modulation_map import quick_modulation_settings

    assert set(read_toml(quick.QUICK_FILE)) == set(quick.QUICK_KEYS)
    assert quick.quick_settings("paper_reduced") == {"t_end_s": 20.0}
    assert quick.quick_settings("regime_map")["n_grid"] == 60
    s = quick_modulation_settings()
    assert s.speeds_rpm == (87.0,) and s.load_cases == ("zero-load",) and s.record_s == 0.1
    bad = tmp_path / "quick.toml"
    bad.write_text("[regime_map]\nn_gird = 60\n")
    with pytest.raises(ParameterError, match=r"\[regime_map\] unknown key\(s\) \['n_gird'\]"):
        quick._read(str(bad))
    with pytest.raises(ParameterError, match="study = 'nope'"):
        quick.quick_settings("nope")


def test_full_preset_is_the_main_job_with_a_larger_ensemble():
    """models/presets/full.toml repeats the main job's model, replay and analysis tables (a preset file is read
    alone; the main job is CAMPAIGN_PRESET, calibrated_film_tight, the model calibrated to Table 1 and the Fig 3
    band): they must be equal value by value, so that `full` differs only in its ensemble size (the 16 of
    benchmarks/ensemble_convergence.md), its seeds, variations and protocol the same."""
    from rotorbearing.case.ensemble import preset_ensemble
    from rotorbearing.studies.preset_option import CAMPAIGN_PRESET

    assert CAMPAIGN_PRESET == "calibrated_film_tight"
    d, f = presets_mod.read_preset(CAMPAIGN_PRESET), presets_mod.read_preset("full")
    for table in ("params", "replay", "analysis"):
        _same(f[table], d[table], f"full.{table}")
    a, b = preset_ensemble(CAMPAIGN_PRESET), preset_ensemble("full")
    assert (a.base_seed, a.ramp_jitter, a.start_offset_max_s, a.protocol) == (b.base_seed, b.ramp_jitter,
                                                                             b.start_offset_max_s, b.protocol)
    assert (a.realizations, b.realizations) == (4, 16)

def test_held_preset_is_the_default_held_longer_at_each_speed():
    """models/presets/held.toml is the default campaign with one change, the settling before each record:
    1.45 s, the largest converged record offset of benchmarks/rundown_dwell_convergence.md (1.4 s) plus the
    default's 0.05 s. Every other value equal to default.toml's, the ensemble too."""
    from rotorbearing.case.ensemble import preset_ensemble

    d, h = presets_mod.read_preset("default"), presets_mod.read_preset("held")
    assert h["params"]["operating"].pop("settle_s") == 1.45 and d["params"]["operating"].pop("settle_s") == 0.05
    for table in ("params", "replay", "analysis"):
        _same(h[table], d[table], f"held.{table}")
    assert preset_ensemble("held") == preset_ensemble("default")


def test_calibrated_tight_preset_is_the_calibrated_one_with_a_0_1_mm_clearance():
    """models/presets/calibrated_tight.toml is the calibrated preset with one change, the stern bearing's
    radial clearance 0.1 mm (the low end of models/sweeps/sensitivity.toml's 0.1-0.5 mm; the assumed default
    0.25 mm): every other table value by value equal to calibrated.toml's, the ensemble too, and the built
    parameters carry it."""
    from rotorbearing.case.ensemble import preset_ensemble
    from rotorbearing.case.spec import CaseSpec

    c, t = presets_mod.read_preset("calibrated"), presets_mod.read_preset("calibrated_tight")
    assert t["params"].pop("stern_bearing") == {"clearance_m": 1.0e-4}
    for table in ("params", "replay", "analysis"):
        _same(t[table], c[table], f"calibrated_tight.{table}")
    assert preset_ensemble("calibrated_tight") == preset_ensemble("calibrated")
    p = CaseSpec.from_preset("calibrated_tight", "0.2mpa", 22.0).params
    assert p.stern_bearing.clearance_m == 1.0e-4
    assert p.stern_bearing.clearance_m < CaseSpec.from_preset("calibrated", "0.2mpa", 22.0).params.stern_bearing.clearance_m


def _same_apart_from_mu0(a, b, name, base, mu0_a, mu0_b):
    """Presets ``name`` (tables ``a``) and ``base`` (``b``), each already without the tables they differ in:
    the local laws equal but for mu0 (``mu0_a``, ``mu0_b``), every other table value by value, the ensembles."""
    from rotorbearing.case.ensemble import preset_ensemble

    law_a, law_b = a["params"].pop("friction_law"), b["params"].pop("friction_law")
    law_a = law_a["base"] if law_a["kind"] == "mean_speed" else law_a  # its term: test_calibrated_film_preset_...
    law_b = law_b["base"] if law_b["kind"] == "mean_speed" else law_b
    assert law_a.pop("mu0") == mu0_a and law_b.pop("mu0") == mu0_b and law_a == law_b
    for table in ("params", "replay", "analysis"):
        _same(a[table], b[table], f"{name}.{table}")
    assert preset_ensemble(name) == preset_ensemble(base)


def test_calibrated_film_preset_is_the_calibrated_one_with_water():
    """models/presets/calibrated_film.toml is the calibrated preset with two changes: the water in the bearing,
    stern_bearing.water_viscosity_pa_s = 1.0e-3 Pa s (fresh water at 20 C; land geometry the model's
    defaults), and the local law's mu0 = 0.765, a scanned point within 0.02 of Table 1 at all 7 speeds in
    both scans of benchmarks/calibration_film_mu0*.json (from rest and in the run-down); every other table value by
    value equal to calibrated.toml's, the ensemble too. The built parameters carry both, the kernels' film
    coefficient is mu_w L_seg w^3, and record_use names mu0 as the one identified parameter that differs from
    models/calibration.toml (calibrated_tight carries the record's set unchanged). The law is that Stribeck law
    plus the mean-speed term of benchmarks/calibration_mean_speed_law.toml (written by that script from Table 1;
    0 up to 222 rpm, so the law at the campaign's speeds is the base law)."""
    import json
    from pathlib import Path

    from rotorbearing.calibration.record import record_use
    from rotorbearing.case.spec import CaseSpec
    from rotorbearing.multibody.contact_law import contact_law_params

    import tomllib

    c, f = presets_mod.read_preset("calibrated"), presets_mod.read_preset("calibrated_film")
    bench = Path(__file__).resolve().parents[1] / "benchmarks" / "calibration_mean_speed_law.toml"
    term = {k: v for k, v in f["params"]["friction_law"].items() if k != "base"}
    want = tomllib.loads(bench.read_text())["friction_law"]
    assert term == {k: v for k, v in want.items() if k != "base"} and f["params"]["friction_law"]["base"] == want["base"]
    assert f["params"].pop("stern_bearing") == {"water_viscosity_pa_s": 1.0e-3}
    _same_apart_from_mu0(f, c, "calibrated_film", "calibrated", 0.765, 0.804)
    p = CaseSpec.from_preset("calibrated_film", "0.2mpa", 22.0).params
    assert p.stern_bearing.water_viscosity_pa_s == 1.0e-3
    assert contact_law_params(p).film_n_s_m2 == pytest.approx(1.0e-3 * (0.608 / 6) * 0.040**3, rel=1e-12)
    assert CaseSpec.from_preset("calibrated", "0.2mpa", 22.0).params.stern_bearing.water_viscosity_pa_s == 0.0
    assert record_use(p) == {"used": False, "differs": {"mu0": 0.765}}
    assert record_use(CaseSpec.from_preset("calibrated_tight", "0.2mpa", 22.0).params)["used"]
    for stem in ("calibration_film_mu0", "calibration_film_mu0_rundown"):
        path = Path(__file__).resolve().parents[1] / "benchmarks" / f"{stem}.json"
        assert p.friction_law.base.mu0 in json.loads(path.read_text())["consistent"]["within"], stem


def test_calibrated_film_tight_preset_is_calibrated_film_at_0_1_mm_with_mu0_identified_there():
    """models/presets/calibrated_film_tight.toml is calibrated_film with two changes: the radial clearance
    0.1 mm (stern_bearing.clearance_m, the low end of the 0.1-0.5 mm range) and mu0 = 0.810, a scanned point of
    benchmarks/calibration_film_mu0_rundown_clearance_0.1mm.json within 0.02 of Table 1 at all 7 speeds whose
    analysed stave at 87 rpm rings inside the Fig 3 band (<= 1600 Hz). Every other table value by value
    equal to calibrated_film.toml's, the ensemble too; the built parameters carry both. Its law carries its
    own mean-speed term, the one benchmarks/calibration_mean_speed.py --preset calibrated_film_tight writes from
    Table 1 and this base law (calibration_mean_speed_calibrated_film_tight_law.toml), at the same nodes as
    calibrated_film's."""
    import json
    from pathlib import Path

    import tomllib

    from rotorbearing.case.spec import CaseSpec

    f, t = presets_mod.read_preset("calibrated_film"), presets_mod.read_preset("calibrated_film_tight")
    bench = Path(__file__).resolve().parents[1] / "benchmarks" / "calibration_mean_speed_calibrated_film_tight_law.toml"
    want = tomllib.loads(bench.read_text())["friction_law"]
    law_t = t["params"]["friction_law"]
    assert {k: v for k, v in law_t.items() if k != "mu_nodes"} == {k: v for k, v in want.items() if k != "mu_nodes"}
    assert law_t["mu_nodes"] == want["mu_nodes"] == [0.0, 0.0, 0.0945, 0.1008]
    assert law_t["v_nodes_m_s"] == f["params"]["friction_law"]["v_nodes_m_s"]
    assert t["params"]["stern_bearing"].pop("clearance_m") == 1.0e-4
    _same_apart_from_mu0(t, f, "calibrated_film_tight", "calibrated_film", 0.810, 0.765)
    p = CaseSpec.from_preset("calibrated_film_tight", "0.2mpa", 22.0).params
    assert p.stern_bearing.clearance_m == 1.0e-4 and p.stern_bearing.water_viscosity_pa_s == 1.0e-3
    scan = json.loads((Path(__file__).resolve().parents[1] / "benchmarks"
                       / "calibration_film_mu0_rundown_clearance_0.1mm.json").read_text())
    assert scan["clearance_m"] == p.stern_bearing.clearance_m
    assert p.friction_law.base.mu0 in scan["consistent"]["within"]
    row = next(r for r in scan["rows"] if r["mu0"] == p.friction_law.base.mu0)
    assert 1100.0 <= row["stave_dominant_hz_87rpm"] <= 1600.0


def test_fe_preset_is_the_default_on_the_fe_shaft():
    """models/presets/fe.toml is the default campaign with one change, the shaft (docs/fe_shaft.md): every
    other table equal value by value to default.toml's, so that a comparison of the two presets' campaigns
    isolates the shaft's formulation; the shaft is the validated Craig-Bampton basis of 40 modes on the
    40-element mesh, and the built parameters say so."""
    from rotorbearing.case.ensemble import preset_ensemble
    from rotorbearing.case.spec import CaseSpec

    d, f = presets_mod.read_preset("default"), presets_mod.read_preset("fe")
    shaft = f["params"].pop("shaft")
    assert shaft == {"kind": "fe", "fe_n_elements": 40, "fe_modes": 40}
    for table in ("params", "replay", "analysis"):
        _same(f[table], d[table], f"fe.{table}")
    assert preset_ensemble("fe") == preset_ensemble("default")
    params = CaseSpec.from_preset("fe", "0.2mpa", 87.0).params
    assert (params.shaft.kind, params.shaft.fe_n_elements, params.shaft.fe_modes) == ("fe", 40, 40)


@pytest.mark.parametrize("text, match", [
    ("[ensemble]\nrealizations = 0\n", "ensemble.realizations"),
    ("[ensemble]\nrealizations = 2.5\n", "ensemble.realizations"),
    ("[ensemble]\nramp_jitter = 0.9\n", "ensemble.ramp_jitter"),
    ("[ensemble]\nbase_seed = -3\n", "ensemble.base_seed"),
])
def test_bad_ensemble_value_names_the_field(preset_dir, text, match):
    from rotorbearing.case.ensemble import preset_ensemble

    (preset_dir / "mine.toml").write_text(text)
    with pytest.raises(ParameterError, match=match):
        preset_ensemble("mine")
