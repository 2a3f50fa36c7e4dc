"""Floquet analysis of the linear periodic reduced model (rotorbearing.reduced.floquet).

Expected values come from:

* Liouville's formula ``det Phi(T) = exp(int_0^T tr J dt) = exp(-int_0^T d(t) dt)`` with
  ``d = (c + q_s N(t))/m``; for the paper's zero-mean ``N = K_b A sin(w t)`` and ``c = 0`` the
  integral vanishes, so ``det = 1`` exactly;
* the matrix exponential ``expm(J T)`` for a constant normal force;
* first-order averaging for the principal parametric resonance of
  ``x'' + eps sin(2 t) x' + x = 0``: ``ln|mu| = pi eps / 4 + O(eps^2)``;
* the unperturbed rotation ``exp(+-i 2 pi / w)`` of the oscillator over a forcing period;
* the closed-form forced response ``a C0 sin(w t)/(1 - w^2)`` when ``q_s = 0``;
* DOP853 at rtol 1e-12 for the batched Magnus monodromy.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.linalg import expm

from rotorbearing import ParameterError
from rotorbearing.reduced import (
    LinearizedFriction,
    OscillatorParams,
    PaperNormal,
    SineNormal,
    build_reduced,
    floquet_analysis,
    floquet_multipliers,
    forced_periodic_orbit,
    monodromy,
    monodromy_batch,
    multipliers_from_monodromy,
    paper_system,
)
from rotorbearing.reduced.floquet import batch_steps_required
from rotorbearing.friction.base import FrictionLaw

Q_S = -0.000722545
C0 = 0.409
V = 0.83


def _ref_monodromy(qa, w, c=0.0, k=1.0, m=1.0):
    """Per-point DOP853 monodromy at rtol 1e-12 (independent of the package code)."""
    def f(t, z):
        p = z.reshape(2, 2)
        j = np.array([[0.0, 1.0], [-k / m, -(c + qa * math.sin(w * t)) / m]])
        return (j @ p).ravel()

    sol = solve_ivp(f, (0.0, 2 * math.pi / w), np.eye(2).ravel(), method="DOP853",
                    rtol=1e-12, atol=1e-13)
    return sol.y[:, -1].reshape(2, 2)


def test_liouville_det_general_sine():
    """det Phi(T) = exp(-T (c + q_s N0)/m) for N = N0 + a sin(w t + phi), to 1e-9 (relative).

    m = 2, q_s = -0.05, N0 = 2, a = 1.5, w = 3, phi = 0.7: the sine part integrates to zero
    over a period, so only the mean survives. c = 0.1 gives c + q_s N0 = 0 (det = 1);
    c = 0.3 gives det = exp(-(2 pi/3)(0.2)/2) = 0.811.
    """
    for c in (0.1, 0.3):
        sysm = build_reduced(OscillatorParams(2.0, 3.0, c), LinearizedFriction(C0, -0.05),
                             SineNormal(2.0, 1.5, 3.0, phase_rad=0.7), V)
        r = floquet_analysis(sysm)
        t = 2 * math.pi / 3.0
        expected = math.exp(-t * (c - 0.05 * 2.0) / 2.0)
        assert r.expected_det == pytest.approx(expected, rel=1e-14)
        assert r.det == pytest.approx(expected, rel=1e-9)
        assert np.prod(r.multipliers).real == pytest.approx(expected, rel=1e-9)


def test_liouville_det_paper_zero_mean_and_unilateral():
    """Paper's zero-mean sine: det = 1 (int of q_s A sin over a period is 0), to 1e-9.

    With unilateral=True the force is max(A sin, 0) with mean A/pi, so det =
    exp(-T q_s A / pi) > 1 for q_s < 0; the kinks of the clamp limit the check to 1e-8.
    """
    for a, w in ((1.0, 10.0), (10.0, 10.0), (10.0, 100.0), (500.0, 3.0)):
        r = floquet_analysis(paper_system(a, w))
        assert r.expected_det == 1.0
        assert abs(r.det - 1.0) < 1e-9
    qs = -0.01
    sysm = build_reduced(OscillatorParams(), LinearizedFriction(C0, qs),
                         PaperNormal(1.0, 20.0, 2.5, unilateral=True), V)
    r = floquet_analysis(sysm)
    expected = math.exp(-(2 * math.pi / 2.5) * qs * 20.0 / math.pi)
    assert r.expected_det == pytest.approx(expected, rel=1e-14)
    assert r.det == pytest.approx(expected, rel=1e-8)


def test_paper_cases_on_unit_circle_with_rotation_one_over_w():
    """Figs 7-9: complex pair on the unit circle, rotation number ~ 1/w.

    det = 1 and complex multipliers imply |mu| = 1 (to 1e-9). Without modulation the
    multipliers are exp(+-i 2 pi / w) (natural frequency 1 rad/s, period 2 pi/w), i.e.
    rotation number 1/w; the modulation q_s A = -7.2e-3 shifts it by O((q_s A)^2) < 1e-6.
    """
    for a, w in ((1.0, 10.0), (10.0, 10.0), (10.0, 100.0)):
        r = floquet_analysis(paper_system(a, w))
        assert np.all(np.abs(r.multipliers.imag) > 0)
        assert np.max(np.abs(r.moduli - 1.0)) < 1e-9
        assert r.rotation_number == pytest.approx(1.0 / w, abs=1e-6)
        assert r.floquet_exponents[0].real == pytest.approx(0.0, abs=1e-8)


def test_principal_parametric_resonance_growth():
    """x'' + eps sin(2t) x' + x = 0: multipliers real negative, ln|mu| = pi eps/4 + O(eps^2).

    First-order averaging of the damping modulation at twice the natural frequency gives
    the growth rate eps/4 over the period pi. Tolerance eps^2 on ln|mu|/(pi eps) (the
    second-order term; measured deviation 1.2e-6 at eps = 0.05).
    """
    eps = 0.05
    sysm = build_reduced(OscillatorParams(), LinearizedFriction(C0, eps),
                         PaperNormal(1.0, 1.0, 2.0), V)
    mu = floquet_multipliers(sysm)
    assert np.all(np.abs(mu.imag) < 1e-12) and np.all(mu.real < 0)
    assert math.log(abs(mu[0])) / (math.pi * eps) == pytest.approx(0.25, abs=eps**2)
    assert abs(mu[0] * mu[1]) == pytest.approx(1.0, abs=1e-9)


def test_constant_normal_needs_period_and_matches_expm():
    """Constant N: no period (ParameterError); with period_s, Phi = expm(J T) to 1e-10."""
    sysm = paper_system(q_s=-0.3)
    with pytest.raises(ParameterError, match="not periodic"):
        monodromy(sysm)
    t = 1.7
    phi = monodromy(sysm, period_s=t)
    assert np.max(np.abs(phi - expm(sysm.jacobian(0.0) * t))) < 1e-10


def test_monodromy_refuses_nonlinear_law_and_bad_period():
    """A FrictionLaw makes the system nonlinear: monodromy raises ParameterError saying why."""

    class Mu(FrictionLaw):
        def mu(self, v):
            return 0.3 + 0 * np.asarray(v)

        def dmu_dv(self, v):
            return 0 * np.asarray(v)

    sysm = build_reduced(OscillatorParams(), Mu(), PaperNormal(1.0, 1.0, 10.0), V)
    with pytest.raises(ParameterError, match="linear system"):
        monodromy(sysm)
    with pytest.raises(ParameterError, match="not a multiple"):
        monodromy(paper_system(1.0, 10.0), period_s=1.0)
    phi2 = monodromy(paper_system(1.0, 10.0), period_s=2 * (2 * math.pi / 10.0))
    phi1 = monodromy(paper_system(1.0, 10.0))
    assert np.max(np.abs(phi2 - phi1 @ phi1)) < 1e-10


def test_forced_periodic_orbit_closed_form_and_return():
    """q_s = 0, N = a sin(w t): periodic orbit x = a C0 sin(w t)/(1 - w^2), so
    y0 = (0, a C0 w/(1 - w^2)) to 1e-9. For the paper's Fig. 8 system the orbit, integrated
    over one period at rtol 1e-12, returns to its start to 1e-9.
    """
    a, w = 3.0, 2.5
    sysm = build_reduced(OscillatorParams(), LinearizedFriction(C0, 0.0), PaperNormal(1.0, a, w), V)
    orb = forced_periodic_orbit(sysm)
    assert orb.y0 == pytest.approx([0.0, a * C0 * w / (1 - w * w)], abs=1e-9)
    psys = paper_system(10.0, 10.0)
    orb = forced_periodic_orbit(psys)
    sol = solve_ivp(psys.rhs_scalar(), (0.0, orb.period_s), orb.y0, method="DOP853",
                    rtol=1e-12, atol=1e-13)
    assert np.max(np.abs(sol.y[:, -1] - orb.y0)) < 1e-9
    # near-resonant first-order estimate (q_s A small): xdot(0) = A (C0 + q_s v) w/(1 - w^2)
    assert orb.y0[1] == pytest.approx(10 * (C0 + Q_S * V) * 10 / (1 - 100), rel=1e-3)


@pytest.mark.validation
def test_monodromy_batch_matches_solve_ivp():
    """Batched Magnus-4 vs per-point DOP853 (rtol 1e-12) on 40 seeded random points and the
    paper's three modulated cases: largest multiplier agrees to 1e-6 relative to max(1, |mu|)
    (measured < 1e-8); det = exp(-c T/m) to 1e-12 |Phi|_F^2 (the Gauss rule of the trace is
    exact for a sine over a full period, so only round-off remains).
    """
    rng = np.random.default_rng(20240601)
    qa = np.concatenate([rng.uniform(-3, 3, 40), Q_S * np.array([1.0, 10.0, 10.0])])
    w = np.concatenate([10 ** rng.uniform(-0.5, 2.5, 40), [10.0, 10.0, 100.0]])
    for c in (0.0, 0.2):
        phis = monodromy_batch(qa, w, c=c)
        assert phis.shape == (qa.size, 2, 2)
        lm_b = np.abs(multipliers_from_monodromy(phis)[:, 0])
        lm_r = np.array([np.abs(multipliers_from_monodromy(_ref_monodromy(a, b, c=c))[0])
                         for a, b in zip(qa, w)])
        rel = np.abs(lm_b - lm_r) / np.maximum(1.0, lm_r)
        assert rel.max() < 1e-6
        # det by p00 p11 - p01 p10 cancels when |mu_1| >> 1: round-off ~ eps |Phi|^2 per step
        dets = np.linalg.det(phis)
        scale = np.maximum(1.0, np.sum(phis**2, axis=(1, 2)))
        err = np.abs(dets / np.exp(-c * 2 * np.pi / w) - 1.0)
        assert np.max(err / scale) < 1e-12


def test_monodromy_batch_whole_matrix_matches_solve_ivp_both_branches():
    """The one batched monodromy (rotorbearing.reduced.magnus) entry by entry against per-point DOP853
    of the variational equation (rtol 1e-12, independent of the package): both of its branches (c = 0:
    half a period and the reversibility R P^-1 R P; c != 0: the whole period with the trace factor),
    k = 0 (no restoring force) and m != 1, at the map's eta 0.07 and the default 0.03. The bound
    2e-6 max(1, |Phi|) is the Magnus-4 error at eta 0.07 (measured 4e-7 on the regime map's grid);
    the default eta gives about 1e-8."""
    rng = np.random.default_rng(7)
    qa, w = rng.uniform(-2.0, 2.0, 12), 10 ** rng.uniform(-0.3, 1.5, 12)
    for c, k, m in ((0.0, 1.0, 1.0), (0.3, 2.0, 1.5), (-0.1, 0.0, 1.0), (0.0, 0.0, 2.0)):
        ref = np.array([_ref_monodromy(a, b, c=c, k=k, m=m) for a, b in zip(qa, w)])
        scale = np.maximum(1.0, np.abs(ref).max(axis=(1, 2)))[:, None, None]
        for eta, tol in ((0.07, 2e-6), (0.03, 1e-7)):
            err = np.abs(monodromy_batch(qa, w, c=c, k=k, m=m, eta=eta) - ref) / scale
            assert err.max() < tol, (c, k, m, eta, err.max())


def test_monodromy_batch_fourth_order_and_shapes():
    """Magnus-4 convergence: halving the step divides the error by ~16 (log2 ratio > 3.8).

    Point q_s A = -2.2, w = 0.7 (strong modulation, several natural periods per forcing
    period); errors against DOP853 at rtol 1e-12. Also: broadcasting keeps the grid shape.
    """
    ref = _ref_monodromy(-2.2, 0.7)
    e1 = np.max(np.abs(monodromy_batch(-2.2, 0.7, n_steps=200) - ref))
    e2 = np.max(np.abs(monodromy_batch(-2.2, 0.7, n_steps=400) - ref))
    assert math.log2(e1 / e2) > 3.8
    grid = monodromy_batch(Q_S * np.linspace(0, 20, 5)[:, None], np.linspace(5, 50, 3)[None, :])
    assert grid.shape == (5, 3, 2, 2)
    # the A = 0 row is the plain rotation by 2 pi / w
    w = np.linspace(5, 50, 3)
    assert np.max(np.abs(grid[0, :, 0, 0] - np.cos(2 * np.pi / w))) < 1e-9
    assert batch_steps_required(0.0, 100.0) == math.ceil(2 * math.pi / 0.03)
