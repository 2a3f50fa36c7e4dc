"""The joint calibration (rotorbearing.calibration.joint, .record, models/calibration.toml, the calibrated preset).

Where each expected value comes from:

- steady sliding: a stave whose steady sliding is stable comes to rest at ``x = N mu(v) / k``, so
  every stave mean, and their force-weighted mean eq. (1), is the local law ``mu(v)`` (closed form),
  and its band frequency falls back to ``sqrt(k / m) / (2 pi)`` (closed form);
- the force weighting: eq. (1) by hand from the single-stave means of
  :func:`~rotorbearing.calibration.stave_mean.mean_friction` (tested in test_calibration.py);
- the band residual: its definition, 0 inside 1.1-1.6 kHz and 0.02 per 250 Hz outside (closed form);
- the calibrated set against Table 1, the published values (models/table1_friction.csv), at the
  tolerance the issue sets (0.02); the stave-level miss at 22 rpm is the documented finding
  (docs/calibration.md: -0.027), checked to lie between -0.035 and -0.02;
- the preset against the record: the two files are written separately and must agree, k = m (2 pi f)^2.
"""

from __future__ import annotations

import math
import tomllib

import numpy as np
import pytest

from rotorbearing._validation import ParameterError
from rotorbearing.calibration import RecordSettings, StaveOscillator, mean_friction
from rotorbearing.calibration.inverse import TABLE1_TOLERANCE, table1_targets
from rotorbearing.calibration.joint import (
    BAND_SCALE_HZ,
    _band_residual,
    band_frequency_hz,
    bearing_mean,
    joint_residuals,
)
from rotorbearing.calibration.record import calibration_summary, load_calibration, record_theta
from rotorbearing.friction import Stribeck
from rotorbearing.presets import model_path, preset_path

pytestmark = pytest.mark.validation


def test_bearing_mean_in_steady_sliding_is_the_law():
    """Stable steady sliding (damping ratio 2): eq. (1) over unequal forces = mu(v), and f = f_n (closed forms)."""
    theta = [0.3, 0.1, 1.0, 2.0, 1.8e7, 0.25]
    law = Stribeck(mu0=0.3, mu1=0.1, a=1.0)
    for v in (0.3, 1.2):
        b = bearing_mean(theta, v, forces_n=(1000.0, 3000.0, 8000.0))
        assert b.mu_b == pytest.approx(float(law.mu(v)), abs=1e-6)
        assert b.stick_fraction == 0.0
        f = band_frequency_hz(theta, b.staves[2], 8000.0)
        assert f == pytest.approx(math.sqrt(1.8e7 / 0.25) / (2.0 * math.pi), rel=1e-12)


def test_bearing_mean_with_a_given_law_uses_it():
    """bearing_mean(..., law=L): the local law L instead of theta's Stribeck law, the stave theta's. In stable
    steady sliding (damping ratio 2) eq. (1) is L itself (closed form), here a law with a viscous term b v
    that theta cannot express; with law = theta's own law the result equals the default call exactly."""
    theta = [0.3, 0.1, 1.0, 2.0, 1.8e7, 0.25]
    viscous = Stribeck(mu0=0.3, mu1=0.1, a=1.0, b=0.02)
    for v in (0.3, 2.0):
        b = bearing_mean(theta, v, forces_n=(1000.0, 8000.0), law=viscous)
        assert b.mu_b == pytest.approx(float(viscous.mu(v)), abs=1e-6)
    assert float(viscous.mu(2.0)) - float(Stribeck(mu0=0.3, mu1=0.1, a=1.0).mu(2.0)) == pytest.approx(0.04)
    own = bearing_mean(theta, 0.3, forces_n=(1000.0,), law=Stribeck(mu0=0.3, mu1=0.1, a=1.0, name="local"))
    assert own.mu_b == bearing_mean(theta, 0.3, forces_n=(1000.0,)).mu_b


def test_bearing_mean_is_the_force_weighted_stave_mean():
    """Eq. (1) by hand from two single-stave means (stick-slip, Table 1 Stribeck law, default stave)."""
    theta = [0.633, 0.112, 3.18, 0.02, 0.25 * (2 * math.pi * 1350.0) ** 2, 0.25]
    law = Stribeck(mu0=0.633, mu1=0.112, a=3.18)
    forces = (2000.0, 6000.0)
    b = bearing_mean(theta, 0.4, forces_n=forces)
    single = [mean_friction(law, 0.4, StaveOscillator(mass_kg=0.25, stiffness_n_m=theta[4], damping_ratio=0.02,
                                                      normal_force_n=n), RecordSettings(transient_s=0.03,
                                                                                        record_s=0.05)).mu_mean
              for n in forces]
    assert b.mu_b == pytest.approx((2000.0 * single[0] + 6000.0 * single[1]) / 8000.0, abs=1e-12)
    assert abs(single[0] - single[1]) > 1e-3  # the force matters in stick-slip: one stave is not the bearing


def test_band_residual_zero_inside_and_linear_outside():
    """0 inside the band; TABLE1_TOLERANCE at BAND_SCALE_HZ = 250 Hz outside on either side (definition)."""
    band = (1100.0, 1600.0)
    assert BAND_SCALE_HZ == 250.0
    assert _band_residual(1350.0, band) == 0.0 and _band_residual(1600.0, band) == 0.0
    assert _band_residual(1850.0, band) == pytest.approx(TABLE1_TOLERANCE)
    assert _band_residual(975.0, band) == pytest.approx(TABLE1_TOLERANCE / 2.0)


def test_calibrated_set_against_table1_at_stave_level():
    """The record's set, eq. (1) at the multibody segment forces: within 0.02 of Table 1 (published) at
    27-141 rpm; at 22 rpm the documented miss (-0.027, between -0.035 and -0.02); the band frequency
    within 100 Hz of the band's top (documented 1617 Hz); and the residuals the record states (to 2e-3)."""
    rec = load_calibration()
    v, mu = table1_targets()
    res, means, f_hz = joint_residuals(record_theta(rec), v, mu)
    table = res[:-1]
    assert np.all(np.abs(table[1:]) <= TABLE1_TOLERANCE), table
    assert -0.035 < table[0] < -TABLE1_TOLERANCE
    assert 1100.0 <= f_hz <= 1700.0
    np.testing.assert_allclose(table, rec.residuals["stave_level"], atol=2e-3)
    assert all(m.stick_fraction > 0.1 for m in means)  # stick-slip at every speed, staves free


def _toml(path):
    with open(path, "rb") as f:
        return tomllib.load(f)


def test_preset_carries_the_record():
    """models/presets/calibrated.toml against models/calibration.toml: law, stave (k = m (2 pi f)^2),
    drive train, the calibration's sub-step tolerance (RecordSettings().tol_v_m_s)."""
    rec = load_calibration()
    p = _toml(preset_path(rec.preset))["params"]
    v = {n: q.value for n, q in rec.parameters.items()}
    law = p["friction_law"]
    assert (law["kind"], law["mu0"], law["mu1"], law["a_s_m"]) == ("stribeck", v["mu0"], v["mu1"], v["a_s_m"])
    st = p["stave"]
    assert st["mass_kg"] == v["mass_kg"] and st["damping_ratio"] == v["damping_ratio"]
    assert st["mass_kg"] * (2.0 * math.pi * st["natural_frequency_hz"]) ** 2 == pytest.approx(v["stiffness_n_m"],
                                                                                             rel=1e-12)
    assert p["drive"]["model"] == "train"
    assert p["solver"]["stave_tol_v_m_s"] == RecordSettings().tol_v_m_s
    assert rec.residuals["table1"] == pytest.approx(list(table1_targets()[1]), abs=1e-12)


def test_calibration_summary_entry():
    """The summary entry: every identified parameter with value inside its range and a source; the residuals."""
    e = calibration_summary()
    assert set(e["parameters"]) == {"mu0", "mu1", "a_s_m", "damping_ratio", "stiffness_n_m", "mass_kg"}
    for q in e["parameters"].values():
        assert q["range"][0] <= q["value"] <= q["range"][1] and q["source"]
    r = e["table1_residuals"]
    assert len(r["stave_level"]) == len(r["speeds_rpm"]) == 7
    assert all(abs(x) <= TABLE1_TOLERANCE for x in r["multibody"])


def _write(tmp_path, text):
    path = tmp_path / "c.toml"
    path.write_text(text, encoding="utf-8")
    return path


def test_record_bad_input_names_the_key(tmp_path):
    """Unknown key, value outside its range, residual lengths: ParameterError naming them."""
    base = model_path("calibration.toml").read_text(encoding="utf-8")
    with pytest.raises(ParameterError, match="unknown key"):
        load_calibration(_write(tmp_path, base + "\nextra = 1\n"))
    with pytest.raises(ParameterError, match="mu1: value 0.01 outside"):
        load_calibration(_write(tmp_path, base.replace("range = [0.01, 0.5]", "range = [0.02, 0.5]")))
    with pytest.raises(ParameterError, match="stave_level has 6 entries"):
        load_calibration(_write(tmp_path, base.replace("stave_level = [-0.0273, ", "stave_level = [")))
    with pytest.raises(ParameterError, match="band speed"):
        joint_residuals(record_theta(load_calibration()), [0.2, 0.3], [0.4, 0.3])
    with pytest.raises(ParameterError, match="forces_n"):
        bearing_mean(record_theta(load_calibration()), 0.5, forces_n=(100.0, -1.0))


@pytest.mark.exudyn
def test_calibrated_multibody_mu_b_against_table1_at_every_speed(tmp_path):
    """scenarios/calibration_multibody.py at Table 1's 7 speeds, one realization each (7 multibody cases,
    0.2 s record from rest, about 45 s of CPU): the calibrated preset's bearing-level mu_b (staves free,
    drive train, 0.2 MPa) within 0.02 of Table 1 (published, models/table1_friction.csv; the issue's
    tolerance) at each speed. The committed run (results/calibration_multibody, 4 realizations) has its
    worst residual +0.017 at 43 rpm; realization 0 there is 0.2653 (+0.0173), so this test fails if the
    calibrated model's friction moves by more than 0.003 toward the edge. At 87 rpm, where the record is
    stationary (its quarters within 0.01; at 22 rpm it is not, docs/calibration.md), the staves stick-slip
    (stick fraction between 0.1 and 0.9) and the analysed stave vibrates at 1100-1700 Hz (the documented
    1625 Hz); the summary and the figure are written. The protocol is the calibration's (from rest), not
    the campaign's run-down, under which 22 rpm reaches a low-friction state (0.27, README)."""
    import importlib.util
    import json
    from pathlib import Path

    path = Path(__file__).resolve().parents[1] / "scenarios" / "calibration_multibody.py"
    spec = importlib.util.spec_from_file_location("calibration_multibody", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    v, mu_table = table1_targets()
    speeds = [22.0, 27.0, 33.0, 43.0, 54.0, 87.0, 141.0]
    argv = ["--speeds", *[f"{n:g}" for n in speeds], "--realizations", "1", "--out", str(tmp_path)]
    assert mod.main(argv) == 0
    s = json.loads((tmp_path / "summary.json").read_text())
    points = {p["speed_rpm"]: p for p in s["points"]}
    assert sorted(points) == speeds and len(mu_table) == len(speeds)
    residuals = {n: points[n]["multibody_mu_b"] - m for n, m in zip(speeds, mu_table)}
    assert all(abs(r) <= TABLE1_TOLERANCE for r in residuals.values()), residuals
    p = points[87.0]
    assert p["completed"] == 1 and p["stave_tol_v_m_s"] == RecordSettings().tol_v_m_s
    assert 0.1 < p["stick_fraction"] < 0.9
    assert 1100.0 <= p["stave_dominant_hz"] <= 1700.0
    q = p["per_realization"][0]["mu_b_quarters"]
    assert max(q) - min(q) < 0.01  # stationary over the record at 87 rpm
    assert (tmp_path / "mu_b_vs_table1.png").stat().st_size > 10000


def _calibration_scenario():
    import importlib.util
    from pathlib import Path

    path = Path(__file__).resolve().parents[1] / "scenarios" / "calibration_multibody.py"
    spec = importlib.util.spec_from_file_location("calibration_multibody", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


@pytest.mark.exudyn
@pytest.mark.parametrize("preset,law,term", [
    ("calibrated_film", {"mu0": 0.765, "mu1": 0.010, "a": 1.108}, {489.0: 0.1010, 423.0: 0.0949}),
    ("calibrated_film_tight", {"mu0": 0.810, "mu1": 0.010, "a": 1.108}, {489.0: 0.1008, 423.0: 0.0945}),
])
def test_steady_sliding_at_the_top_speeds_is_the_local_law_and_coexists_with_stick_slip(tmp_path, preset, law, term):
    """The rising-branch measurement's two states (benchmarks/calibration_mean_speed*.md), one realization,
    0.05 s records. Started in steady sliding at 489 rpm and run down to 423 rpm (--protocol rundown_sliding)
    the staves keep sliding (stick fraction 0), so the bearing-level mu_b is the local law at the belt speed,
    mu1 + (mu0 - mu1) exp(-a pi D n / 60) plus the preset's mean-speed term there (closed form from the preset
    file's values: calibrated_film 0.013969 + 0.1010 at 489 rpm, 0.018062 + 0.0949 at 423 rpm, Table 1's 0.115
    and 0.113 to 1e-4), to 1e-4 (the film's and the journal's small motion): the term is applied by the bearing
    element the simulation runs. The start is the model's steady sliding
    (rotorbearing.multibody.steady_sliding); for calibrated_film_tight, whose 0.1 mm clearance made the old
    start's static solve fail, it needs the solver's continuation. From rest (0.05 s ramp) the same speed holds
    a stick-slip instead (stick fraction 0.05-0.07 over the committed 4 realizations, mu_b about 0.16): two
    states at one speed, the start decides."""
    import json
    import math

    mod = _calibration_scenario()

    def stribeck(n):
        return (law["mu1"] + (law["mu0"] - law["mu1"]) * math.exp(-law["a"] * math.pi * 0.185 * n / 60.0)
                + term[float(n)])

    common = ["--preset", preset, "--realizations", "1", "--record-s", "0.05"]
    slide, rest = tmp_path / "slide", tmp_path / "rest"
    assert mod.main([*common, "--protocol", "rundown_sliding", "--speeds", "489", "423", "--out", str(slide)]) == 0
    assert mod.main([*common, "--protocol", "rest", "--speeds", "489", "--out", str(rest)]) == 0
    s = json.loads((slide / "summary.json").read_text())
    assert s["protocol"] == "rundown_sliding"
    for p in s["points"]:
        assert p["completed"] == 1, p["speed_rpm"]
        assert p["stick_fraction"] == 0.0, p["speed_rpm"]
        assert p["multibody_mu_b"] == pytest.approx(stribeck(p["speed_rpm"]), abs=1e-4), p["speed_rpm"]
    r = json.loads((rest / "summary.json").read_text())["points"][0]
    assert r["stick_fraction"] > 0.01 and r["multibody_mu_b"] > stribeck(489.0) + 0.02


def test_calibration_scenario_refuses_a_bad_law_file_before_running(tmp_path, capsys):
    """scenarios/calibration_multibody.py --friction-law: a missing file, a file without a friction_law table
    and a law with bad nodes each exit 2 with the file or the field named, and nothing is written (the model is
    built, and so checked, before any case runs)."""
    mod = _calibration_scenario()
    empty, bad = tmp_path / "empty.toml", tmp_path / "bad.toml"
    empty.write_text("x = 1\n")
    bad.write_text('friction_law = {kind = "pchip", v_nodes_m_s = [0.0, 1.0], mu_nodes = [0.5]}\n')
    out = tmp_path / "out"
    for law, message in ((tmp_path / "missing.toml", "missing.toml"), (empty, "no friction_law table"),
                         (bad, "mu_nodes needs at least 2 entries")):
        assert mod.main(["--preset", "calibrated_film", "--friction-law", str(law), "--out", str(out)]) == 2
        assert message in capsys.readouterr().err
    assert not out.exists()


@pytest.mark.exudyn
@pytest.mark.parametrize("preset", ["calibrated_film", "calibrated_film_tight"])
def test_calibrated_film_rundown_mu_b_against_table1_at_every_speed(preset):
    """The presets calibrated_film (water in the bearing, mu0 re-identified) and calibrated_film_tight (the
    same at a 0.1 mm clearance, mu0 0.810 identified there) through the campaign's protocol:
    realization 0 of its ensemble, one run-down 141 -> 22 rpm under 0.2 MPa (staves free, drive train, each
    speed from the previous one's final state; about 30 s of CPU). Its bearing-level mu_b is within 0.02 of
    Table 1 (published, models/table1_friction.csv; the issue's tolerance) at each of the 7 speeds.
    benchmarks/calibration_film_mu0_rundown.md measured the 4-realization mean at worst -0.017 (22 rpm) at
    mu0 0.765, and +0.021 (27 rpm) with the joint fit's 0.804, so the test fails if the film, the law or the
    hand-over moves mu_b by about 0.003 toward the edge (calibrated_film_tight: worst +0.016 at 27 rpm in
    benchmarks/calibration_film_mu0_rundown_clearance_0.1mm.md and in its campaign). Every case completes and
    none whirls (orbit below 0.1 mm peak to peak: the calibrated preset without water whirled at 22 rpm with
    0.9-1.1 mm). calibrated_film_tight also meets the second calibration target, the Fig 3 band: its analysed
    stave at 87 rpm rings within 1.1-1.6 kHz (1595 Hz in its campaign; calibrated_film's 1640-1660 Hz does
    not)."""
    from rotorbearing.case.ensemble import bearing_friction_coefficient, preset_ensemble, realization_spec
    from rotorbearing.case.rundown import RUNDOWN_SPEEDS_RPM, run_rundown, rundown_specs
    from rotorbearing.case.spec import CaseOutputs

    settings = preset_ensemble(preset)
    specs = rundown_specs(preset, "0.2mpa", RUNDOWN_SPEEDS_RPM, outputs=CaseOutputs(reference=False))
    chain = run_rundown([realization_spec(s, settings, 0)[0] for s in specs])
    assert chain.started_from == ("rest",) + ("previous",) * 6
    v, mu_table = table1_targets()
    table = dict(zip((22.0, 27.0, 33.0, 43.0, 54.0, 87.0, 141.0), mu_table))
    residuals = {r.spec.speed_rpm: bearing_friction_coefficient(r) - table[r.spec.speed_rpm] for r in chain.results}
    assert all(r.success for r in chain.results)
    assert all(abs(x) <= TABLE1_TOLERANCE for x in residuals.values()), residuals
    assert all(2e6 * max(r.summary.orbit_amplitude_y_m, r.summary.orbit_amplitude_z_m) < 100.0 for r in chain.results)
    f87 = next(r.summary.stave_dominant_hz for r in chain.results if r.spec.speed_rpm == 87.0)
    assert (1100.0 <= f87 <= 1600.0) == (preset == "calibrated_film_tight"), f87


def test_fit_joint_bad_input_and_fixed_point():
    """fit_joint: bad starts and band raise ParameterError naming them; with every parameter fixed (degenerate
    bounds) it returns that point, whose residuals are joint_residuals' own at it (no optimisation)."""
    from rotorbearing.calibration.inverse import PARAMETER_NAMES, CalibrationBounds
    from rotorbearing.calibration.joint import fit_joint

    theta = record_theta(load_calibration())
    fixed = CalibrationBounds(**{n: (x, x) for n, x in zip(PARAMETER_NAMES, theta)})
    with pytest.raises(ParameterError, match="starts"):
        fit_joint(fixed, [theta[:3]])
    with pytest.raises(ParameterError, match="band_hz"):
        fit_joint(fixed, [theta], band_hz=(1600.0, 1100.0))
    fit = fit_joint(fixed, [theta])
    v, mu = table1_targets()
    res, _, f_hz = joint_residuals(theta, v, mu)
    np.testing.assert_allclose(fit.residuals, res[:-1], atol=1e-12)
    assert fit.band_frequency_hz == pytest.approx(f_hz) and not fit.meets_targets and not fit.in_band
