"""Validation of the reduced 1-DOF model (rotorbearing.reduced) against closed forms.

Expected values come from:

* the harmonic oscillator about a static offset (constant mu, constant N): with
  ``m x'' + k x = N mu`` the solution is ``x* + (x0 - x*) cos(wn t) + v0/wn sin(wn t)``,
  ``x* = N mu / k``, ``wn = sqrt(k/m)``;
* the paper's y_j = 1 case (eq 10 with y_j = 1): ``x'' + q_s x' + x = C0 + q_s v`` is a
  constant-coefficient ODE; ``e = x - x*`` is ``exp(sigma t)(A cos(wd t) + B sin(wd t))``
  with ``sigma = -q_s/2``, ``wd = sqrt(1 - q_s^2/4)``;
* the local-error control of RK45 for the ode45-vs-reference bound (see the test);
* the interpolation error of a linear interpolant of a sine for the SampledNormal replay.

The reference integrator (DOP853, rtol 1e-10, atol 1e-12) reproduces the closed forms to
1e-8 over the runs used here (10^2 natural periods at most), which is what the 1e-8
tolerances below rely on.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest

from rotorbearing.friction.base import FrictionLaw
from rotorbearing.reduced import (
    ConstantNormal,
    LinearizedFriction,
    OscillatorParams,
    PaperNormal,
    SampledNormal,
    SineNormal,
    ReducedSolverSettings,
    build_reduced,
    compare_ode45_reference,
    load_cases_toml,
    paper_system,
    simulate_reduced,
)
from rotorbearing.reduced.model import build_case
from rotorbearing.reduced.normal_force import clamped_sine_mean

CASES_TOML = Path(__file__).resolve().parents[1] / "models" / "paper_reduced.toml"
Q_S = -0.000722545
C0 = 0.409
V = 0.83


@dataclass(frozen=True)
class ConstantMu(FrictionLaw):
    """Test law: speed-independent coefficient (Coulomb)."""

    mu0: float = 0.3
    name = "test_constant"

    def mu(self, v_m_s):
        return np.full(np.shape(v_m_s), self.mu0)

    def dmu_dv(self, v_m_s):
        return np.zeros(np.shape(v_m_s))


@dataclass(frozen=True)
class LinearDecreasingMu(FrictionLaw):
    """Test law: mu = a - b |v| (negative slope)."""

    a: float = 0.4
    b: float = 0.05
    name = "test_linear_decreasing"

    def mu(self, v_m_s):
        return self.a - self.b * np.asarray(v_m_s, dtype=float)

    def dmu_dv(self, v_m_s):
        return np.full(np.shape(v_m_s), -self.b)


def _ref(t_end_s, n=2001, **kw):
    return ReducedSolverSettings(t_end_s=t_end_s, method="reference", n_samples=n, **kw)


def test_constant_mu_linearized_is_harmonic_about_offset():
    """q_s = 0, N = 2, C0 = 0.3, m = k = 1: x = x* + (x0 - x*) cos t + v0 sin t, x* = 0.6.

    Closed form of the undamped oscillator with a constant force; reference run to 1e-8.
    """
    sysm = build_reduced(OscillatorParams(1.0, 1.0, 0.0), LinearizedFriction(0.3, 0.0),
                         ConstantNormal(2.0), V)
    assert sysm.static_equilibrium() == pytest.approx(0.6, abs=1e-15)
    x0, v0 = 0.1, 0.1
    res = simulate_reduced(sysm, [x0, v0], _ref(30.0))
    assert res.status == "success"
    t = res.t
    exact = 0.6 + (x0 - 0.6) * np.cos(t) + v0 * np.sin(t)
    assert np.max(np.abs(res["x"] - exact)) < 1e-8
    assert np.max(np.abs(res["xdot"] - (-(x0 - 0.6) * np.sin(t) + v0 * np.cos(t)))) < 1e-8
    assert np.allclose(res["mu"], 0.3, atol=0, rtol=0)
    assert np.allclose(res["normal_force"], 2.0, atol=0, rtol=0)


def test_constant_mu_friction_law_si_units():
    """Coulomb law through FrictionLaw/signed_coefficient, m = 2 kg, k = 8 N/m (wn = 2 rad/s).

    Sliding never reverses (v - x' > 0.5 m/s, tanh((v - x')/1e-3) = 1 in double precision),
    so x = x* + (x0 - x*) cos(2t) + v0/2 sin(2t) with x* = N mu / k = 10 * 0.3 / 8 = 0.375 m.
    """
    sysm = build_reduced(OscillatorParams(2.0, 8.0, 0.0), ConstantMu(0.3), ConstantNormal(10.0), V)
    assert not sysm.is_linear
    xs = sysm.static_equilibrium()
    assert xs == pytest.approx(0.375, abs=1e-15)
    res = simulate_reduced(sysm, [0.3, 0.1], _ref(20.0))
    t = res.t
    exact = xs + (0.3 - xs) * np.cos(2 * t) + 0.05 * np.sin(2 * t)
    assert np.max(np.abs(res["x"] - exact)) < 1e-8
    assert res.units == {"x": "m", "xdot": "m/s", "normal_force": "N", "mu": "dimensionless"}


def test_paper_constant_normal_equilibrium_and_growth_rate():
    """y_j = 1 (Fig. 6): x* = C0 + q_s v; envelope of x - x* grows as exp(sigma t), sigma = -q_s/2.

    With q_s < 0 the coefficient of x' in eq (10) is q_s y_j = q_s < 0: negative damping.
    The closed form of the constant-coefficient ODE is compared with the reference run
    over the paper's 100 s to 1e-8; the growth rate measured from the exact amplitude
    invariant r = sqrt(e^2 + ((e' - sigma e)/wd)^2) = r0 exp(sigma t) agrees to 1e-6 relative.
    """
    sysm = paper_system()
    xs = C0 + Q_S * V
    assert sysm.static_equilibrium() == pytest.approx(xs, abs=1e-15)
    assert sysm.damping_coefficient(0.0) == pytest.approx(Q_S, abs=1e-18)
    res = simulate_reduced(sysm, [0.1, 0.1], _ref(100.0, n=5001))
    assert res.units["x"] == "dimensionless"
    sigma = -Q_S / 2
    wd = math.sqrt(1 - Q_S**2 / 4)
    e0, ed0 = 0.1 - xs, 0.1
    a, b = e0, (ed0 - sigma * e0) / wd
    t = res.t
    e_exact = np.exp(sigma * t) * (a * np.cos(wd * t) + b * np.sin(wd * t))
    assert np.max(np.abs(res["x"] - xs - e_exact)) < 1e-8
    e = res["x"] - xs
    r = np.hypot(e, (res["xdot"] - sigma * e) / wd)
    sigma_meas = math.log(r[-1] / r[0]) / t[-1]
    assert sigma_meas == pytest.approx(sigma, rel=1e-6)
    assert sigma == pytest.approx(3.612725e-4, rel=1e-12)


def test_rhs_vectorised_scalar_and_jacobian_consistent():
    """rhs (vectorised), rhs_scalar and the Jacobian agree; the Jacobian of eq (10) is exact.

    For the linearised law the rhs is affine in y, so central differences equal the
    Jacobian to round-off (1e-9 here); for a nonlinear law to O(h^2) (1e-6 at h = 1e-5).
    """
    rng = np.random.default_rng(7)
    for sysm in (paper_system(10.0, 10.0),
                 build_reduced(OscillatorParams(2.0, 3.0, 0.1), LinearDecreasingMu(),
                               SineNormal(5.0, 2.0, 3.0), V)):
        f = sysm.rhs_scalar()
        ys = rng.normal(size=(2, 5)) * 0.2
        ts = rng.uniform(0, 5, size=5)
        vec = sysm.rhs(ts, ys)
        for j in range(5):
            assert np.allclose(vec[:, j], f(ts[j], ys[:, j]), rtol=1e-14, atol=1e-14)
            jac = sysm.jacobian(ts[j], ys[:, j])
            h = 1e-5
            fd = np.column_stack([(f(ts[j], ys[:, j] + h * e) - f(ts[j], ys[:, j] - h * e)) / (2 * h)
                                  for e in np.eye(2)])
            tol = 1e-9 if sysm.is_linear else 1e-6
            assert np.max(np.abs(jac - fd)) < tol
    psys = paper_system(10.0, 10.0)
    t = 0.3
    assert psys.jacobian(t)[1, 1] == pytest.approx(-Q_S * 10.0 * math.sin(10 * t), rel=1e-14)
    assert psys.damping_coefficient(t) == pytest.approx(-psys.jacobian(t)[1, 1], rel=1e-14)


@pytest.mark.validation
def test_ode45_against_reference_paper_cases():
    """ode45 preset (RK45, rtol 1e-3, atol 1e-6) vs reference for the paper's Figs 6-9.

    Bound: RK45 keeps each step's estimated local error below atol + rtol |y| (RMS norm,
    so <= sqrt(2)(atol + rtol max|y|) in the Euclidean norm). Eq (10) is a nearly
    conservative oscillator: with E = (x^2 + x'^2)/2, dE/dt = -d x'^2, so its
    state-transition matrix has norm <= G = exp(int |d| dt) <= exp(|q_s| |A| T) (2.06 for
    A = 10, T = 100 s). Local errors are therefore not damped and add up at most linearly:
    |y45 - yref| <= G * n_steps * sqrt(2) * (atol + rtol max|y|), with n_steps <= nfev/6.
    That bound is rigorous but loose (0.28 to 14 here). The practical criterion is the
    paper's use of ode45 for Figs 6-9: the curves must be indistinguishable at plot scale,
    taken as within 5% of the response amplitude (floor 0.2, the order of x0 and x*). The
    difference must also be clearly larger than the reference's own error (> 1e-5),
    showing the loose MATLAB tolerance is really in effect. Measured max|x45 - xref| is
    1.1e-2, 2.2e-3, 8.6e-3, 2.7e-3 for Figs 6-9.
    """
    cases = load_cases_toml(CASES_TOML)
    for name in ("fig6", "fig7", "fig8", "fig9"):
        case = cases[name]
        sysm = build_case(case)
        cmp = compare_ode45_reference(sysm, case.x0, case.t_end_s)
        assert cmp["status_ode45"] == cmp["status_reference"] == "success"
        assert cmp["t_end_ode45"] == cmp["t_end_reference"] == 100.0
        amp = abs(case.normal.amplitude or case.normal.n0_n)
        growth = math.exp(abs(Q_S) * amp * case.t_end_s)
        ymax = math.sqrt(2) * max(cmp["max_abs_x_reference"], 1.0)
        bound = growth * (cmp["nfev_ode45"] / 6) * math.sqrt(2) * (1e-6 + 1e-3 * ymax)
        assert 1e-5 < cmp["max_abs_diff_x"] < bound, (name, cmp["max_abs_diff_x"], bound)
        assert cmp["max_abs_diff_x"] < 0.05 * max(cmp["max_abs_x_reference"], 0.2)


def test_sampled_normal_replay_reproduces_sine_run():
    """A SineNormal sampled every h = 0.01 s and replayed reproduces the sine run.

    Linear interpolation: the interpolant of ``mean + a sin(w t)`` equals, on average over a
    sample interval, ``mean + (1 - eps) a sin(w t)`` with ``eps = h^2 w^2 / 12`` (the mean of
    ``-N''(t) (t - t_i)(t_{i+1} - t)/2``), plus a ripple at the sampling rate that the
    oscillator filters out. So the replay must (i) differ from the sine run by at most the
    crude bound ``exp(max|d| T) T max|dN| max|mu| / m`` with ``max|dN| = h^2 w^2 a / 8``, and
    (ii) agree with a sine run of amplitude ``(1 - eps) a`` far better (<5% of (i)'s
    difference). Cubic spline: error O(h^4 w^4 a), replay within 1e-6.
    """
    osc, fr = OscillatorParams(), LinearizedFriction(C0, -0.05)
    mean, a, w, t_end_s, h = 1.0, 0.8, 10.0, 10.0, 0.01
    sine = SineNormal(mean, a, w)
    st = _ref(t_end_s, n=101)

    def end_state(normal):
        r = simulate_reduced(build_reduced(osc, fr, normal, V), [0.1, 0.1], st)
        assert r.status == "success"
        return np.array([r["x"][-1], r["xdot"][-1]])

    ts = np.arange(0.0, t_end_s + h / 2, h)
    lin = SampledNormal(ts, sine(ts), interpolation="linear")
    cub = SampledNormal(ts, sine(ts), interpolation="cubic")
    tq = np.linspace(0, t_end_s, 777)
    assert np.allclose([lin.scalar(t) for t in tq], lin(tq), rtol=0, atol=1e-14)
    y_sine = end_state(sine)
    y_lin = end_state(lin)
    y_cub = end_state(cub)
    eps = h * h * w * w / 12
    y_bias = end_state(SineNormal(mean, a * (1 - eps), w))
    d_lin = np.max(np.abs(y_lin - y_sine))
    max_d = 0.05 * (mean + a)
    bound = math.exp(max_d * t_end_s) * t_end_s * (h * h * w * w * a / 8) * (C0 + 0.05 * (V + 1.0))
    assert d_lin < bound
    assert np.max(np.abs(y_lin - y_bias)) < 0.05 * d_lin
    assert np.max(np.abs(y_cub - y_sine)) < 1e-6


def test_unilateral_clamp_and_means():
    """Unilateral sine: mean of max(N, 0) matches the closed form (checked on 2e5 samples).

    ``<max(a sin, 0)> = a/pi`` (half-wave rectified sine); offset case from
    ``clamped_sine_mean``. Sample mean over one period converges as O(1/n^2) -> 1e-9.
    """
    pn = PaperNormal(1.0, 10.0, 10.0, unilateral=True)
    assert pn.mean() == pytest.approx(10.0 / math.pi, rel=1e-14)
    t = np.linspace(0, pn.period, 200001)
    assert np.trapezoid(pn(t), t) / pn.period == pytest.approx(pn.mean(), rel=1e-8)
    sn = SineNormal(0.3, 1.0, 2.0, phase_rad=0.4, unilateral=True)
    t = np.linspace(0, sn.period, 200001)
    assert np.trapezoid(sn(t), t) / sn.period == pytest.approx(sn.mean(), rel=1e-8)
    assert float(np.min(sn(t))) == 0.0
    assert clamped_sine_mean(2.0, 1.0) == 2.0 and clamped_sine_mean(-2.0, 1.0) == 0.0
    assert float(ConstantNormal(-1.0, unilateral=True)(0.0)) == 0.0


def test_paper_case_result_metadata_and_omega_unit():
    """Results say which angular-frequency unit was used; Hz input is converted to 2 pi f rad/s."""
    s_rad = paper_system(1.0, 10.0)
    s_hz = paper_system(1.0, omega_hz=10.0)
    assert s_hz.normal.omega_rad_s == pytest.approx(2 * math.pi * 10.0, rel=1e-15)
    res = simulate_reduced(s_hz, [0.1, 0.1], ReducedSolverSettings(t_end_s=1.0, n_samples=11))
    notes = res.params["system"]["notes"]
    assert notes["omega_unit"] == "Hz" and notes["omega_input"] == 10.0
    assert notes["omega_rad_s"] == pytest.approx(62.83185307179586, rel=1e-15)
    assert s_rad.notes["omega_unit"] == "rad/s"
    assert res.settings["resolved"]["method"] == "RK45"
    assert res.settings["resolved"]["rtol"] == 1e-3 and res.settings["resolved"]["atol"] == 1e-6
    assert res.settings["resolved"]["max_step"] == pytest.approx(0.1)  # MATLAB MaxStep |tspan|/10
    assert res.t.size == 11 and res.t[-1] == 1.0
    assert res.wall_time_s > 0
    assert set(res.signals) == {"x", "xdot", "normal_force", "mu"}
    n = res["normal_force"]
    assert np.allclose(n, np.sin(62.83185307179586 * res.t), atol=1e-14)
    assert np.allclose(res["mu"], C0 + Q_S * (V - res["xdot"]), atol=1e-15)
