"""Validation of :mod:`rotorbearing.analysis.complex_modes` against closed forms and time integration.

1. Mode coupling: the two-degree-of-freedom model of Hoffmann, Fischer, Allert & Gaul (2002),
   a point mass on a moving belt held by two springs k1 (along x, the belt direction) and k2
   (along y, normal) and a third spring k3 inclined at alpha, pressed onto the belt through a
   contact spring kH; friction ``F_R = mu kH y`` couples the normal displacement into the
   tangential equation::

       m x'' + (k1 + k3 cos^2 a) x + (k3 sin a cos a - mu kH) y = 0
       m y'' +  k3 sin a cos a  x + (k2 + k3 sin^2 a + kH) y = 0

   With ``K = [[K11, K12 - mu kH], [K12, K22]]`` the characteristic polynomial is
   ``m^2 w^4 - m (K11 + K22) w^2 + det K = 0`` (lambda = i w); its roots in w^2 are real
   while the discriminant ``(K11 - K22)^2 + 4 K12 (K12 - mu kH)`` is >= 0 and a complex pair
   (flutter: one root with a positive growth rate) once it is negative::

       mu_crit = (K12 + (K11 - K22)^2 / (4 K12)) / kH                          (closed form)

   and at the boundary the two frequencies merge at ``w^2 = (K11 + K22) / (2 m)``.
2. Negative damping: a 1-DOF stave ``m x'' + c x' + k x = N mu(v - x')`` on the Table 1 fit
   (the Stribeck form ``mu = mu1 + (mu0 - mu1) exp(-a v) + b v``, its derivative written out
   here by hand): steady sliding is unstable exactly where ``c + N dmu/dv = 0``. The linear
   damping is taken by a central finite difference of the nonlinear friction force (not from
   the project's formula), and the boundary found from the complex eigenvalues is compared
   with the hand-written derivative and the project's ``linearised_damping``.
3. Growth rates: the eigenvalue's real part against the envelope growth of a direct
   integration of the same linear system (scipy ``solve_ivp``, DOP853, rtol 1e-11), 1 %.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

from rotorbearing._validation import ParameterError
from rotorbearing.analysis.complex_modes import complex_modes, stability_boundary, state_matrix
from rotorbearing.friction.fit import best_law
from rotorbearing.kernels.oscillator import linearised_damping

# Hoffmann et al. (2002) parameter values (their section 3: m = 1, k1 = 1, k2 = 0.5, k3 = 1,
# alpha = 30 deg, kH = 1 in consistent units); here in SI with a 1 kg mass and 1 kN/m springs.
M_KG, K1, K2, K3, KH, ALPHA = 1.0, 1e3, 0.5e3, 1e3, 1e3, math.radians(30.0)


def hoffmann_matrices(mu, c=0.0):
    """M, C, K of the two-degree-of-freedom model above (C = c I)."""
    k11 = K1 + K3 * math.cos(ALPHA) ** 2
    k12 = K3 * math.sin(ALPHA) * math.cos(ALPHA)
    k22 = K2 + K3 * math.sin(ALPHA) ** 2 + KH
    K = np.array([[k11, k12 - mu * KH], [k12, k22]])
    return M_KG * np.eye(2), c * np.eye(2), K


def hoffmann_mu_crit():
    """The closed-form flutter boundary (module docstring, item 1)."""
    _, _, K = hoffmann_matrices(0.0)
    k11, k12, k22 = K[0, 0], K[0, 1], K[1, 1]
    return (k12 + (k11 - k22) ** 2 / (4.0 * k12)) / KH


def max_growth(M, C, K):
    return float(complex_modes(M, C, K, classify=False).growth_rate_1_s[0])


def test_flutter_boundary_equals_closed_form():
    """The mu at which the 2-DOF belt model first has an unstable mode equals the discriminant's
    root (module docstring, item 1) to 1e-6 relative; the undamped model is marginal (|sigma| < 1e-9
    |lambda|) below it."""
    mu_c = hoffmann_mu_crit()
    scale = math.sqrt(K1 / M_KG)
    found = stability_boundary(lambda mu: max_growth(*hoffmann_matrices(mu)) - 1e-9 * scale, 0.5 * mu_c, 2.0 * mu_c)
    assert found == pytest.approx(mu_c, rel=1e-6)
    assert abs(max_growth(*hoffmann_matrices(0.99 * mu_c))) < 1e-9 * scale


def test_flutter_frequencies_merge_at_the_boundary():
    """Just above mu_crit the unstable mode and its partner have one frequency,
    sqrt((K11 + K22) / (2 m)) / 2 pi (closed form, module docstring); the mode is "mode coupling"
    (stable with the skew part of K removed) and its energy is shared by both coordinates."""
    mu = hoffmann_mu_crit() * (1.0 + 1e-10)
    M, C, K = hoffmann_matrices(mu)
    r = complex_modes(M, C, K, groups={"tangential": [0], "normal": [1]}, unstable_tol_1_s=1e-6)
    f_merge = math.sqrt((K[0, 0] + K[1, 1]) / (2.0 * M_KG)) / (2.0 * math.pi)
    assert r.frequency_hz[0] == pytest.approx(f_merge, rel=1e-4)
    mu2 = 1.2 * hoffmann_mu_crit()
    r2 = complex_modes(*hoffmann_matrices(mu2), groups={"tangential": [0], "normal": [1]})
    assert r2.mechanism[0] == "mode coupling"
    assert r2.growth_rate_symmetric_1_s[0] == pytest.approx(0.0, abs=1e-9 * f_merge)
    assert r2.mechanism[1] == "stable"
    assert r2.partner[0] == 1
    assert 0.1 < r2.energy_share[0, 0] < 0.9
    assert r2.energy_share[0].sum() == pytest.approx(1.0, rel=1e-12)


def stribeck_slope_by_hand(law, v):
    """dmu/dv of the Stribeck form mu1 + (mu0 - mu1) exp(-a v) + b v, differentiated by hand [s/m]."""
    return -law.a * (law.mu0 - law.mu1) * math.exp(-law.a * v) + law.b


STAVE_M_KG, STAVE_K_N_M, STAVE_N_N = 0.25, 1.8e7, 5000.0


def stave_matrices(v_m_s, c_n_s_m, law, h=1e-6):
    """1-DOF stave linearised about steady sliding: the friction force N mu(v - x') differentiated in
    x' by a central difference of the law's own mu (x' = 0 in steady sliding)."""
    dF = STAVE_N_N * (float(law.mu(v_m_s - h)) - float(law.mu(v_m_s + h))) / (2.0 * h)
    return np.array([[STAVE_M_KG]]), np.array([[c_n_s_m - dF]]), np.array([[STAVE_K_N_M]])


@pytest.mark.parametrize("speed_rpm", [22.0, 54.0, 87.0, 141.0])
def test_stave_onset_damping_equals_c_plus_n_slope(speed_rpm):
    """With no coupling the onset damping of the stave is -N dmu/dv (hand-differentiated Table 1 fit)
    to 1e-6 relative, and the project's linearised_damping is zero there (to 1e-6 of c)."""
    law = best_law()
    v = math.pi * 0.185 * speed_rpm / 60.0
    c_expected = -STAVE_N_N * stribeck_slope_by_hand(law, v)
    assert c_expected > 0.0  # falling branch at every test speed (Table 1: mu falls up to ~200 rpm)
    c_crit = stability_boundary(lambda c: max_growth(*stave_matrices(v, c, law)), 0.0, 3.0 * c_expected)
    assert c_crit == pytest.approx(c_expected, rel=1e-6)
    assert abs(linearised_damping(c_crit, STAVE_N_N, float(law.dmu_dv(v)))) < 1e-6 * c_crit
    r = complex_modes(*stave_matrices(v, 0.5 * c_expected, law))
    assert r.mechanism[0] == "negative damping"
    assert r.growth_rate_1_s[0] == pytest.approx(0.5 * c_expected / (2.0 * STAVE_M_KG), rel=1e-6)


def test_stave_onset_speed_equals_root_of_c_plus_n_slope():
    """For a fixed damping the onset speed from the eigenvalues equals the root of
    c + N dmu/dv(v) = 0 with the hand-written derivative (brentq), to 1e-6 relative."""
    law = best_law()
    c = 50.0
    v_expected = brentq(lambda v: c + STAVE_N_N * stribeck_slope_by_hand(law, v), 0.05, 5.0, xtol=1e-14)
    v_found = stability_boundary(lambda v: max_growth(*stave_matrices(v, c, law)), 0.05, 5.0)
    assert v_found == pytest.approx(v_expected, rel=1e-6)


def envelope_growth(M, C, K, t_end_s, t_skip_s, seed=1):
    """Growth rate of a direct integration of z' = A z: the slope of log of the state's peak norm
    per half period, fitted over [t_skip_s, t_end_s] [1/s]."""
    A = state_matrix(M, C, K)
    z0 = np.random.default_rng(seed).standard_normal(A.shape[0])
    t = np.linspace(0.0, t_end_s, 40_001)
    sol = solve_ivp(lambda _t, z: A @ z, (0.0, t_end_s), z0, method="DOP853", rtol=1e-11, atol=1e-14, t_eval=t)
    x = np.abs(sol.y[0])
    pk = np.flatnonzero((x[1:-1] > x[:-2]) & (x[1:-1] >= x[2:])) + 1
    pk = pk[t[pk] > t_skip_s]
    return float(np.polyfit(t[pk], np.log(x[pk]), 1)[0])


@pytest.mark.parametrize("case", ["negative damping", "mode coupling"])
def test_growth_rate_matches_time_integration(case):
    """sigma of the least stable mode equals the envelope growth of the integrated linear system
    within 1 % (scipy solve_ivp reference), for the 1-DOF stave and the damped 2-DOF flutter."""
    if case == "negative damping":
        M, C, K = np.array([[STAVE_M_KG]]), np.array([[-50.0]]), np.array([[STAVE_K_N_M]])
        t_end, t_skip = 0.05, 0.0
    else:
        M, C, K = hoffmann_matrices(1.3 * hoffmann_mu_crit(), c=1.0)
        t_end, t_skip = 4.0, 1.0
    r = complex_modes(M, C, K)
    assert r.mechanism[0] == case
    assert envelope_growth(M, C, K, t_end, t_skip) == pytest.approx(r.growth_rate_1_s[0], rel=0.01)


def test_bad_input_names_the_matrix():
    """A non-square or mismatched matrix is a ParameterError naming it."""
    with pytest.raises(ParameterError, match="C must be"):
        complex_modes(np.eye(2), np.eye(3), np.eye(2))
    with pytest.raises(ParameterError, match="M is singular"):
        complex_modes(np.zeros((2, 2)), np.eye(2), np.eye(2))
    with pytest.raises(ParameterError, match="does not bracket"):
        stability_boundary(lambda p: -1.0, 0.0, 1.0)
