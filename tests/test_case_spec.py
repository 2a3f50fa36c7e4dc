"""One case specification, one function, one typed result (refactor issue, section 2).

The API (``rb.compare_loads``), the CLI (``rotorbearing run load-comparison --quick``) and a
multibody sweep naming the quick preset build the same :class:`~rotorbearing.case.CaseSpec` and
run it through :func:`~rotorbearing.case.run_case`, so they must reach the same verdicts, bit
for bit. Before, ``compare_loads`` judged the quick record with the default 0.05 s Welch segment
(the whole record) and returned ``detected = None`` where the CLI judged it; the exudyn test
below fails on that.
"""

from __future__ import annotations

import json

import numpy as np
import pytest

from rotorbearing import ParameterError
from rotorbearing.analysis.settings import AnalysisSettings
from rotorbearing.case import CaseResult, CaseSpec, ReplaySettings, run_case
from rotorbearing.presets import load_case_path

SPEED_RPM, LOAD_CASE = 87.0, "0.2mpa"


def _sweep_spec_dict(speeds=(SPEED_RPM,)):
    return {"base_model": "multibody", "name": "agreement", "preset": "quick",
            "base_files": [str(load_case_path(LOAD_CASE))], "grid": {"operating.speed_rpm": list(speeds)}}


def test_spec_round_trips_through_json():
    spec = CaseSpec.from_preset("quick", LOAD_CASE, SPEED_RPM, {"stave": {"damping_ratio": 0.05}})
    back = CaseSpec.from_dict(json.loads(json.dumps(spec.to_dict())))
    assert back == spec and back.params.stave.damping_ratio == 0.05
    with pytest.raises(ParameterError, match="unknown key"):
        CaseSpec.from_dict({**spec.to_dict(), "detection": {}})


def test_spec_is_validated():
    with pytest.raises(ParameterError, match="MultibodyParams"):
        CaseSpec(params={"shaft": {}})
    with pytest.raises(ParameterError, match="replay.rtol"):
        ReplaySettings(rtol=1.0)
    with pytest.raises(ParameterError, match="preset"):
        CaseSpec.from_preset("quik", LOAD_CASE, SPEED_RPM)


def test_api_campaign_and_sweep_build_the_same_spec():
    """The three doors' specs, compared before anything runs (the exudyn test below runs them). The
    campaign runs each case as an ensemble: its record without the realization is the case's spec, and a
    realization's spec differs from it only in the start-up ramp and the settling time."""
    import dataclasses

    from rotorbearing.campaign.load_comparison import campaign_records, record_spec
    from rotorbearing.case.ensemble import EnsembleSettings
    from rotorbearing.sweep.cases import multibody_spec
    from rotorbearing.sweep.spec import parse_spec

    api = CaseSpec.from_preset("quick", LOAD_CASE, SPEED_RPM)  # what compare_loads runs
    (rec,) = campaign_records("quick", (SPEED_RPM,), (LOAD_CASE,), ensemble=EnsembleSettings(realizations=1))
    campaign = record_spec({k: v for k, v in rec.items() if k != "realization"})
    drawn = record_spec(rec)
    op = dataclasses.replace(drawn.params.operating, ramp_s=api.params.operating.ramp_s,
                             settle_s=api.params.operating.settle_s)
    assert drawn != api and drawn.replace(params=dataclasses.replace(drawn.params, operating=op)) == api
    (srec,) = parse_spec(_sweep_spec_dict()).records
    sweep = multibody_spec(srec)
    assert api == campaign == sweep
    assert api.analysis.detection.segment_s == 0.025  # the quick record's two-segment rule
    # the settings are in the records, so in the fingerprints and the case files
    assert rec["analysis"] == srec["options"]["case"]["analysis"] == api.analysis.to_dict()


def test_preset_overrides_merge_fields_and_a_record_of_another_kind_replaces():
    """Overrides on a preset merge into its tables field by field (a Stribeck coefficient keeps the other
    coefficients), but a record table of another kind replaces the preset's record instead of being merged
    into it (a table law over the calibrated Stribeck law: merged, its fields would be refused as unknown to
    the other kind, the failure the calibration scenario met). Over a mean-speed law (calibrated_film's) a
    kind-less table of base-law fields goes into its base law, and a table of its own fields into it.
    Expected values: the preset files'."""
    law = CaseSpec.from_preset("calibrated", "0.2mpa", 87.0).params.friction_law
    assert (law.kind, law.mu0, law.mu1) == ("stribeck", 0.804, 0.010)
    one = CaseSpec.from_preset("calibrated", "0.2mpa", 87.0, {"friction_law": {"mu0": 0.7}}).params.friction_law
    assert (one.kind, one.mu0, one.mu1, one.a_s_m) == ("stribeck", 0.7, law.mu1, law.a_s_m)
    same = CaseSpec.from_preset("calibrated", "0.2mpa", 87.0,
                                {"friction_law": {"kind": "stribeck", "mu1": 0.02}}).params.friction_law
    assert (same.mu0, same.mu1) == (0.804, 0.02)
    table = {"kind": "pchip", "v_nodes_m_s": [0.0, 1.0, 4.7], "mu_nodes": [0.7, 0.2, 0.11]}
    for preset in ("calibrated", "calibrated_film"):
        other = CaseSpec.from_preset(preset, "0.2mpa", 87.0, {"friction_law": table}).params.friction_law
        assert (other.kind, other.v_nodes_m_s, other.mu_nodes) == ("pchip", (0.0, 1.0, 4.7), (0.7, 0.2, 0.11))
    film = CaseSpec.from_preset("calibrated_film", "0.2mpa", 87.0).params.friction_law
    assert (film.kind, film.base.kind, film.base.mu0, film.mu_nodes[-1]) == ("mean_speed", "stribeck", 0.765, 0.1010)
    mu0 = CaseSpec.from_preset("calibrated_film", "0.2mpa", 87.0, {"friction_law": {"mu0": 0.7}}).params.friction_law
    assert (mu0.kind, mu0.base.mu0, mu0.base.a_s_m, mu0.mu_nodes) == ("mean_speed", 0.7, film.base.a_s_m, film.mu_nodes)
    term = CaseSpec.from_preset("calibrated_film", "0.2mpa", 87.0,
                                {"friction_law": {"mu_nodes": [0.0, 0.0, 0.05, 0.06]}}).params.friction_law
    assert (term.base, term.v_nodes_m_s, term.mu_nodes) == (film.base, film.v_nodes_m_s, (0.0, 0.0, 0.05, 0.06))
    sb = CaseSpec.from_preset("calibrated_film", "0.2mpa", 87.0, {"stern_bearing": {"clearance_m": 1e-4}}).params
    assert sb.stern_bearing.clearance_m == 1e-4 and sb.stern_bearing.water_viscosity_pa_s == 1.0e-3


def test_a_law_coefficient_over_a_mean_speed_law_goes_into_its_base_on_both_override_paths():
    """One rule for a kind-less law override (``multibody.friction_law.merge_law_fields``): a dotted
    ``friction_law.mu0`` given to ``multibody_params_from_dict`` over the main job's mean-speed law (preset
    calibrated_film) changes its base law's mu0 and keeps the term, as the same override given to a preset
    case does; before, that path refused mu0 as unknown to the mean-speed record. A field of the record itself (``mu_nodes``) still goes into it.
    Expected values: the preset file's (base mu0 0.765, term nodes up to 0.1010)."""
    from rotorbearing.multibody.params import multibody_params_from_dict
    from rotorbearing.sweep.cases import unflatten

    film = CaseSpec.from_preset("calibrated_film", "0.2mpa", 87.0).params
    case = CaseSpec.from_preset("calibrated_film", "0.2mpa", 87.0, {"friction_law": {"mu0": 0.7}}).params
    swept = multibody_params_from_dict(unflatten({"friction_law.mu0": 0.7}), base=film).friction_law
    assert swept == case.friction_law
    assert (swept.kind, swept.base.mu0, swept.base.mu1, swept.mu_nodes) == ("mean_speed", 0.7, 0.010, film.friction_law.mu_nodes)
    nodes = multibody_params_from_dict(unflatten({"friction_law.mu_nodes": [0.0, 0.0, 0.05, 0.06]}), base=film).friction_law
    assert (nodes.base, nodes.mu_nodes) == (film.friction_law.base, (0.0, 0.0, 0.05, 0.06))


def test_sweep_preset_only_for_multibody_and_spec_values_win():
    from rotorbearing.sweep.spec import parse_spec

    with pytest.raises(ParameterError, match="presets are for base_model"):
        parse_spec({"base_model": "reduced", "preset": "quick", "grid": {"amplitude": [1.0]}})
    d = _sweep_spec_dict()
    d["base"] = {"operating.record_s": 0.06}
    (srec,) = parse_spec(d).records
    assert srec["params"]["operating.record_s"] == 0.06 and srec["params"]["shaft.n_elements"] == 10


def test_result_to_dict_frame_save_load(tmp_path):
    from rotorbearing.fiv.summary import FIVCaseSummary

    spec = CaseSpec.from_preset("quick", LOAD_CASE, SPEED_RPM)
    summary = FIVCaseSummary(load_case=LOAD_CASE, speed_rpm=SPEED_RPM, status="success", fiv_present=True,
                             detected=False, band_peak_m_s2=12.5, preset="quick")
    res = CaseResult(spec=spec, summary=summary, signals={"t": np.arange(3.0)})
    assert res.detected is False and res.band_peak_m_s2 == 12.5  # the summary's fields, units in the names
    with pytest.raises(AttributeError):
        res.no_such_field
    assert res.to_dict()["spec"] == spec.to_dict()
    frame = res.to_frame(backend="numpy")
    assert frame["band_peak_m_s2"][0] == 12.5 and frame["fiv_present"][0] is True
    back = CaseResult.load(res.save(tmp_path / "case"))
    assert back == res and np.array_equal(back.signals["t"], res.signals["t"])


def test_result_plot_forwards_to_the_spectrum_plot():
    import rotorbearing.plotting  # noqa: F401  (Agg)
    from rotorbearing.fiv.summary import FIVCaseSummary

    t = np.arange(2000) / 20000.0
    res = CaseResult(spec=CaseSpec.from_preset("quick", LOAD_CASE, SPEED_RPM),
                     summary=FIVCaseSummary(load_case=LOAD_CASE, speed_rpm=SPEED_RPM, status="success"),
                     signals={"t": t, "bearing_acceleration": np.sin(2 * np.pi * 1350.0 * t)})
    fig = res.plot()
    assert fig.axes[0].get_ylabel() == "bearing_acceleration [m/s^2]"
    with pytest.raises(ParameterError, match="no signal"):
        res.plot("measured_acceleration")


def test_run_case_takes_only_a_spec():
    with pytest.raises(ParameterError, match="CaseSpec"):
        run_case({"preset": "quick"})


@pytest.mark.exudyn
def test_api_cli_and_sweep_give_the_same_verdicts(tmp_path):
    """0.2 MPa at 87 rpm, quick preset, through the three doors: identical verdicts and numbers. The
    campaign's case is an ensemble; its realization 0 (one realization asked for) is compared with the API
    run of the same realization's spec (rotorbearing.run_case), the sweep with compare_loads."""
    import rotorbearing as rb
    from rotorbearing.cli import main

    api = rb.compare_loads(SPEED_RPM, tmp_path / "api", load_cases=(LOAD_CASE,))[LOAD_CASE]
    assert isinstance(api, CaseResult) and api.success
    assert api.detected is not None  # the measured bug: the quick record was not judged by compare_loads

    out = tmp_path / "cli"
    assert main(["run", "load-comparison", "--quick", "--speeds", f"{SPEED_RPM:g}", "--load-cases", LOAD_CASE,
                 "--executor", "serial", "--no-progress", "--out", str(out), "--realizations", "1"]) == 0
    (cli,) = json.loads((out / "summary.json").read_text())["realization_cases"].values()
    from rotorbearing.case import run_case

    drawn = run_case(CaseSpec.from_dict(cli["spec"]))

    sweep = rb.run_sweep(_sweep_spec_dict(), tmp_path / "sweep")
    (sw,) = [o.summary for o in sweep.outcomes]

    verdicts = {"fiv_present": api.fiv_present, "detected": api.detected,
                "detection_prominence_db": api.detection_prominence_db, "band_peak": api.band_peak_m_s2}
    assert {k: sw[k] for k in verdicts} == verdicts
    mine = {"fiv_present": drawn.fiv_present, "detected": drawn.detected,
            "detection_prominence_db": drawn.detection_prominence_db, "band_peak": drawn.band_peak_m_s2}
    assert {k: cli[k] for k in verdicts} == mine
    assert cli["spec"] == drawn.spec.to_dict() != api.spec.to_dict()


def test_outputs_are_validated_and_stored_only_when_not_default():
    """``CaseSpec.outputs`` (the reference run, the kept runs) is a validated option; a default spec's
    ``to_dict`` has no ``outputs`` key, so stored specs and cache fingerprints of the reference-run
    cases are those written before the option existed."""
    from rotorbearing.case import CaseOutputs

    with pytest.raises(ParameterError, match="outputs.reference"):
        CaseOutputs(reference="no")
    spec = CaseSpec.from_preset("quick", LOAD_CASE, SPEED_RPM)
    assert "outputs" not in spec.to_dict() and spec.replay.enabled
    with pytest.raises(ParameterError, match="outputs.reference = true"):
        spec.replace(outputs=CaseOutputs(reference=False))
    single = CaseSpec.from_preset("quick", LOAD_CASE, SPEED_RPM, outputs=CaseOutputs(reference=False, keep_runs=True))
    assert not single.replay.enabled  # from_preset drops the replays with the reference
    d = json.loads(json.dumps(single.to_dict()))
    assert d["outputs"] == {"reference": False, "keep_runs": True} and CaseSpec.from_dict(d) == single
    with pytest.raises(ParameterError, match="outputs"):
        CaseSpec.from_dict({**d, "outputs": {"refrence": False}})


@pytest.mark.exudyn
def test_single_run_case_matches_the_model_run_of_the_full_case():
    """0.2 MPa at 87 rpm, quick preset, housing on: the case without the reference run (what
    ``rotorbearing simulate`` and rig-signal's sensitivity runs use) has the same model-run numbers as
    the full case, bit for bit (the model run does not depend on its reference); its stave-level
    verdict is not judged. The kept run's largest stave amplitude equals an independent numpy
    ``max(0.5 ptp)`` over all staves, and the measured record is the housing's ``housing_a_y`` through
    the sensor (:func:`rotorbearing.analysis.sensor.measure`, called here directly)."""
    from rotorbearing.analysis.sensor import measure
    from rotorbearing.case import CaseOutputs

    over = {"housing": {"enabled": True}}
    full = run_case(CaseSpec.from_preset("quick", LOAD_CASE, SPEED_RPM, over).replace(
        replay=ReplaySettings(enabled=False), outputs=CaseOutputs(keep_runs=True)))
    single = run_case(CaseSpec.from_preset("quick", LOAD_CASE, SPEED_RPM, over,
                                           outputs=CaseOutputs(reference=False, keep_runs=True)))
    assert full.success and single.success
    for name in ("band_peak_m_s2", "stave_amplitude_m", "detected", "detection_prominence_db",
                 "orbit_amplitude_y_m", "friction_torque_mean_n_m"):
        assert getattr(single, name) == getattr(full, name), name
    assert single.fiv_present is None and single.reference_status == "not run" and single.reference_run is None
    assert single.reference_detected is None and "reference_measured_t" not in single.signals
    x = np.asarray(single.run["stave_x"])
    assert single.largest_stave_amplitude_m() == pytest.approx(float(np.max(0.5 * (x.max(0) - x.min(0)))), rel=1e-15)
    assert full.largest_stave_amplitude_m(reference=True) < full.largest_stave_amplitude_m()
    t_daq, a_daq = measure(single.run.t, single.run["housing_a_y"])
    np.testing.assert_array_equal(single.signals["measured_t"], t_daq)
    np.testing.assert_array_equal(single.signals["measured_acceleration"], a_daq)
    with pytest.raises(ParameterError, match="keep_runs"):
        CaseResult(spec=full.spec.replace(outputs=CaseOutputs()), summary=full.summary).largest_stave_amplitude_m()
