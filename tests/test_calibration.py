"""Stave-level calibration (rotorbearing.calibration): the stave mean friction, liners, the inverse problem.

Where each expected value comes from:

- steady sliding: a stave whose steady sliding is stable (``c + N dmu/dv > 0``, the linearised
  damping) comes to rest at ``x = N mu(v) / k``, so its mean coefficient is the local law at the
  belt speed, ``mu(v)``, in closed form;
- stick-slip: an independent reference, scipy's implicit Radau integrator on the same equation
  with the friction force's time integral carried as a third state, averaged over the same
  whole cycles (the mean is a different computation: the friction force itself, not eq. (3));
- record length: the mean over whole cycles of a limit cycle does not depend on the number of
  cycles (a convergence check, 4x the record);
- the inverse problem: synthetic data generated with known parameters must give them back;
- the liner stiffness: the shear of a thin layer ``G w l / t`` (bending negligible), and the
  default stave 0.25 kg / 1.8e7 N/m ringing at 1350 Hz.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from rotorbearing._validation import ParameterError
from rotorbearing.calibration import (
    RecordSettings,
    StaveGeometry,
    StaveMaterialPoint,
    StaveOscillator,
    critical_damping_ratio,
    load_liners,
    mean_friction,
    segment_normal_force_n,
    stave_frequency_hz,
    stave_stiffness_n_m,
)
from rotorbearing.calibration.inverse import (
    CalibrationBounds,
    fit_table1,
    stave_residuals,
    table1_targets,
)
from rotorbearing.calibration.study import calibration_study
from rotorbearing.friction import Stribeck, load_table1
from rotorbearing.friction.fit import fit_stribeck
from rotorbearing.friction.base import signed_coefficient, signed_coefficient_slope

#: The Table 1 Stribeck fit (models/README.md): a falling law, stick-slip on the default stave.
TABLE1_LAW = Stribeck(mu0=0.633, mu1=0.112, a=3.18)


@pytest.fixture
def speeds_m_s():
    return table1_targets()[0]


def test_segment_normal_force_at_table1_pressure():
    """0.2 MPa on one segment, p (0.608 / 6) D with D = 0.185 m: 3749.3 N (hand computation)."""
    assert segment_normal_force_n() == pytest.approx(0.2e6 * 0.608 / 6 * 0.185, rel=1e-12)
    assert segment_normal_force_n() == pytest.approx(3749.3, abs=0.1)


@pytest.mark.parametrize("start", ["sliding", "rest"])
def test_stiff_damped_stave_mean_equals_local_law(start, speeds_m_s):
    """Closed form: a stave with c + N mu'(v) > 0 at every speed slides steadily, mu_mean = mu(v) (1e-6)."""
    stave = StaveOscillator(mass_kg=0.25, stiffness_n_m=1e9, damping_ratio=1.0)
    slopes = TABLE1_LAW.dmu_dv(speeds_m_s)
    assert np.all(stave.damping_n_s_m + stave.normal_force_n * slopes > 0)  # linearly stable sliding
    for v in speeds_m_s:
        r = mean_friction(TABLE1_LAW, v, stave, RecordSettings(start=start))
        assert r.mu_mean == pytest.approx(float(TABLE1_LAW.mu(v)), abs=1e-6)
        assert r.stick_fraction == 0.0


def test_critical_damping_ratio_separates_sliding_from_stick_slip():
    """Closed form zeta_c = -N mu'(v) / (2 sqrt(k m)) at 22 rpm (Table 1 law, default stave: 0.74); at
    1.2 zeta_c the stave slides steadily (mean = law, 1e-6), at 0.5 zeta_c it stick-slips (mean off by > 0.01)."""
    v = float(table1_targets()[0][0])
    st = StaveOscillator()
    zc = -st.normal_force_n * float(TABLE1_LAW.dmu_dv(v)) / (2.0 * math.sqrt(st.stiffness_n_m * st.mass_kg))
    assert critical_damping_ratio(TABLE1_LAW, v, st) == pytest.approx(zc, rel=1e-12)
    assert zc == pytest.approx(0.74, abs=0.01)
    above = mean_friction(TABLE1_LAW, v, StaveOscillator(damping_ratio=1.2 * zc))
    below = mean_friction(TABLE1_LAW, v, StaveOscillator(damping_ratio=0.5 * zc))
    assert above.mu_mean == pytest.approx(float(TABLE1_LAW.mu(v)), abs=1e-6)
    assert below.stick_fraction > 0.1 and abs(below.mu_mean - float(TABLE1_LAW.mu(v))) > 0.01
    assert critical_damping_ratio(Stribeck(mu0=0.1, mu1=0.2, a=2.0), v, st) == 0.0


def test_sliding_without_stick_on_a_rising_law_equals_the_law():
    """Closed form: a rising law (mu0 < mu1) on the weakly damped default stave slides steadily: mu(v)."""
    law = Stribeck(mu0=0.1, mu1=0.2, a=2.0)
    for v in (0.2, 0.8, 1.4):
        r = mean_friction(law, v)
        assert r.mu_mean == pytest.approx(float(law.mu(v)), abs=1e-6)
        assert r.amplitude_m < 1e-9


def _reference_mean(law, v, stave, t_end_s, t_tr_s, v_reg_m_s):
    """Radau on (x, x', integral of the friction force); the time-mean friction coefficient over the
    whole cycles (upward crossings of the mean displacement) after the transient."""
    m, c, k, n = stave.mass_kg, stave.damping_n_s_m, stave.stiffness_n_m, stave.normal_force_n

    def rhs(_t, y):
        f = n * signed_coefficient(law, v - y[1], v_reg_m_s)
        return [y[1], (f - c * y[1] - k * y[0]) / m, f]

    def jac(_t, y):
        dfdv = -n * signed_coefficient_slope(law, v - y[1], v_reg_m_s)  # d F / d x'
        return [[0.0, 1.0, 0.0], [-k / m, (dfdv - c) / m, 0.0], [0.0, dfdv, 0.0]]

    x0 = n * float(law.mu(v)) / k
    sol = solve_ivp(rhs, (0.0, t_end_s), [x0, 0.01 * v, 0.0], method="Radau", jac=jac, rtol=1e-8,
                    atol=[1e-12, 1e-8, 1e-8], dense_output=True)
    assert sol.success
    t = np.linspace(t_tr_s, t_end_s, 400001)
    y = sol.sol(t)
    xm = y[0].mean()
    i = np.nonzero((y[0, :-1] < xm) & (y[0, 1:] >= xm))[0]
    tc = t[i] + (xm - y[0, i]) / (y[0, i + 1] - y[0, i]) * (t[i + 1] - t[i])
    ia, ib = sol.sol(tc[0])[2], sol.sol(tc[-1])[2]
    return (ib - ia) / (tc[-1] - tc[0]) / n


def test_stick_slip_mean_matches_independent_radau_reference():
    """Independent reference (scipy Radau, the friction force integrated directly): within 5e-4 at 22 rpm."""
    v = float(table1_targets()[0][0])
    stave = StaveOscillator()
    settings = RecordSettings(transient_s=0.02, record_s=0.03)
    r = mean_friction(TABLE1_LAW, v, stave, settings)
    assert r.n_cycles >= 10 and r.stick_fraction > 0.3  # a stick-slip cycle, not steady sliding
    ref = _reference_mean(TABLE1_LAW, v, stave, 0.05, 0.02, settings.v_reg_m_s)
    assert r.mu_mean == pytest.approx(ref, abs=5e-4)
    assert abs(r.mu_mean - float(TABLE1_LAW.mu(v))) > 0.1  # and far from the law itself


@pytest.mark.parametrize("stave", [StaveOscillator(), StaveOscillator(mass_kg=0.05, stiffness_n_m=5e5,
                                                                      damping_ratio=0.1)])
def test_record_length_convergence(stave, speeds_m_s):
    """Convergence: the whole-cycle mean over 0.05 s and over 0.2 s agree within 5e-4 (1350 and 503 Hz staves)."""
    for v in speeds_m_s[[0, 3, 6]]:
        short = mean_friction(TABLE1_LAW, v, stave, RecordSettings(transient_s=0.03, record_s=0.05))
        long = mean_friction(TABLE1_LAW, v, stave, RecordSettings(transient_s=0.05, record_s=0.2))
        assert short.mu_mean == pytest.approx(long.mu_mean, abs=5e-4)
        assert long.half_difference_mu < 5e-4


def test_inverse_problem_recovers_known_parameters(speeds_m_s):
    """Identifiability: data made with mu0 0.70, mu1 0.05, a 1.5 s/m on a stick-slipping 2.2 kHz stave
    (zeta 0.03, k 4e7 N/m, m 0.2 kg, the region of the polymer fit) give them back from a start 15-30 % off."""
    truth = np.array([0.70, 0.05, 1.5, 0.03, 4e7, 0.2])
    data = stave_residuals(truth, speeds_m_s, np.zeros(len(speeds_m_s)))[0]
    assert np.ptp(data) > 0.15  # the synthetic curve falls: information on the law
    bounds = CalibrationBounds(mu0=(0.5, 0.9), mu1=(0.01, 0.2), a_s_m=(0.5, 5.0), damping_ratio=(0.03, 0.03),
                               stiffness_n_m=(4e7, 4e7), mass_kg=(0.2, 0.2))
    start = [0.6, 0.065, 1.8, 0.03, 4e7, 0.2]
    fit = fit_table1(bounds, n_starts=1, speeds_m_s=speeds_m_s, targets=data, max_nfev=40, x0=start)
    assert fit.max_abs_residual < 1e-3
    assert fit.theta["mu0"] == pytest.approx(0.70, abs=0.005)
    assert fit.theta["mu1"] == pytest.approx(0.05, abs=0.005)
    assert fit.theta["a_s_m"] == pytest.approx(1.5, rel=0.02)


def test_thin_layer_stiffness_is_pure_shear_and_default_frequency():
    """Closed forms: k -> G w l / t for a thin layer (bending 4 t^2 G / (E w^2) of it); 0.25 kg at
    1.8e7 N/m -> sqrt(k/m)/(2 pi) = 1350 Hz (the model's default)."""
    mat = StaveMaterialPoint(youngs_modulus_pa=2.2e8, poisson_ratio=0.5, density_kg_m3=1200.0, loss_factor=0.1)
    thin = StaveGeometry(thickness_m=1e-4)
    g = 2.2e8 / 3.0
    assert stave_stiffness_n_m(mat, thin) == pytest.approx(g * 0.048 * thin.length_m / 1e-4, rel=1e-4)
    k = 0.25 * (2.0 * math.pi * 1350.0) ** 2
    assert stave_frequency_hz(k, 0.25) == pytest.approx(1350.0, rel=1e-12)


def test_liner_presets_load_and_order():
    """The presets' stiffness ranges are ordered rubber < polymer < composite and polymer holds the
    default's k = 1.8e7 N/m (G = 74 MPa, issue 15)."""
    geometry, presets = load_liners()
    k = {n: p.ranges(geometry)["stiffness_n_m"] for n, p in presets.items()}
    assert set(presets) == {"rubber", "polymer", "composite"}
    assert k["rubber"][1] < k["polymer"][0] and k["polymer"][1] < k["composite"][0]
    assert k["polymer"][0] < 1.8e7 < k["polymer"][1]


def test_study_smoke_baseline_at_141_rpm_is_the_law():
    """Study (one preset, one short start): 7 residuals, 4 predictions above 141 rpm; the baseline's
    141 rpm mean is the Table 1 Stribeck law there (steady sliding is stable: c + N mu' > 0), 1e-4."""
    study = calibration_study(["composite"], n_starts=1, n_consistent=1, max_nfev=1)
    p = study.presets["composite"]
    assert p.fit.residuals.shape == (7,) and p.prediction_speeds_m_s.shape == (4,)
    v = float(study.baseline_speeds_m_s[-1])
    stave = StaveOscillator()
    assert stave.damping_n_s_m + stave.normal_force_n * float(TABLE1_LAW.dmu_dv(v)) > 0
    assert study.baseline_mu_mean[-1] == pytest.approx(float(fit_stribeck(load_table1()).mu(v)), abs=1e-4)
    d = study.to_dict()
    assert d["presets"]["composite"]["band_hz"] == [1100.0, 1600.0]
    with pytest.raises(ParameterError, match=r"unknown liner preset\(s\) \['wood'\]"):
        calibration_study(["wood"])


def test_bad_input_errors(tmp_path):
    """Bad input: ParameterError naming the parameter and its allowed range or choices."""
    with pytest.raises(ParameterError, match="speed_m_s = 0 is outside"):
        mean_friction(TABLE1_LAW, 0.0)
    with pytest.raises(ParameterError, match="start = 'run-down'"):
        RecordSettings(start="run-down")
    with pytest.raises(ParameterError, match="damping_ratio = -0.1"):
        StaveOscillator(damping_ratio=-0.1)
    with pytest.raises(ParameterError, match=r"bounds.mu0\[1\]"):
        CalibrationBounds(mu0=(0.5, 0.4))
    with pytest.raises(ParameterError, match="speeds_m_s and targets"):
        fit_table1(speeds_m_s=[0.5])
    with pytest.raises(ParameterError, match="x0 must have 6 entries"):
        fit_table1(x0=[0.5, 0.1])
    bad = tmp_path / "liners.toml"
    bad.write_text('[rubber]\ndescription = "x"\nyoungs_modulus_pa = [3e6, 1e6]\npoisson_ratio = [0.49, 0.5]\n'
                   'density_kg_m3 = [1200.0, 1400.0]\nloss_factor = [0.1, 0.3]\n')
    with pytest.raises(ParameterError, match="rubber.youngs_modulus_pa = \\[3e\\+06, 1e\\+06\\]"):
        load_liners(bad)
    bad.write_text('[rubber]\ncolour = "black"\n')
    with pytest.raises(ParameterError, match=r"unknown key\(s\) \['colour'\]"):
        load_liners(bad)
