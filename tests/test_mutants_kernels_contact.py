"""Tests of rotorbearing.kernels.contact written for mutants that the suite let survive.

Expected values: the normal law as its docstring writes it,
``F_n = max(0, s(d/delta) (k d^p + c_d d_dot))`` with ``s(x) = x^2 (3 - 2x)`` below the onset
depth, evaluated here in plain numpy, and its partial derivatives by central differences
(relative step 1e-6: truncation and rounding both ~1e-10 relative here; tolerance 1e-6).
"""

from __future__ import annotations

import numpy as np
import pytest

from rotorbearing.kernels.contact import normal_law

K, CD, DL = 1e8, 1e4, 2e-6


def _reference(d, ddot, k, p, cd, dl):
    if not d > 0.0:
        return 0.0
    raw = k * d**p + cd * ddot
    if raw <= 0.0:
        return 0.0
    x = d / dl if dl > 0.0 else 1.0
    s = x * x * (3.0 - 2.0 * x) if x < 1.0 else 1.0
    return s * raw


@pytest.mark.parametrize("p", [1.0, 1.5, 2.0])
@pytest.mark.parametrize("d", [5e-7, 1.5e-6, 8e-6])
@pytest.mark.parametrize("ddot", [0.0, 2e-4, -1e-4])
def test_normal_law_and_its_slopes_for_any_exponent(p, d, ddot):
    """Below and above the onset depth, approaching and separating, linear and Hertz-like (p = 1.5)
    and quadratic laws: the force equals the docstring formula, the slopes its central differences."""
    k = K * (1e-6) ** (1.0 - p)  # same force scale k d^p at d = 1 um for every p
    fn, dfd, dfv = normal_law(d, ddot, k, p, CD, DL)
    assert fn == pytest.approx(_reference(d, ddot, k, p, CD, DL), rel=1e-12, abs=1e-12)
    if fn > 0.0:
        hd, hv = 1e-6 * d, 1e-6 * max(abs(ddot), 1e-4)
        fd_d = (_reference(d + hd, ddot, k, p, CD, DL) - _reference(d - hd, ddot, k, p, CD, DL)) / (2 * hd)
        fd_v = (_reference(d, ddot + hv, k, p, CD, DL) - _reference(d, ddot - hv, k, p, CD, DL)) / (2 * hv)
        assert dfd == pytest.approx(fd_d, rel=1e-6)
        assert dfv == pytest.approx(fd_v, rel=1e-6)


def test_contact_array_gives_a_pressure_law_the_segment_pressure():
    """contact_array evaluates the friction law at the segment's contact pressure p = F_n / A
    (A: the projected area in cpar): with a Hersey law, column mu equals
    ``mu(|v_s|, F_n / A) tanh(v_s / v_reg)`` from the library's signed_coefficient (1e-12), and a
    sliding speed ``v_s = omega R + e_dot . t - v_stave`` (docstring), for states in contact."""
    from rotorbearing.friction import Stribeck, signed_coefficient
    from rotorbearing.friction.pressure import HerseyScaled
    from rotorbearing.kernels.contact import contact_array
    from rotorbearing.multibody.contact_law import ContactLawParams

    law = HerseyScaled(Stribeck(mu0=0.6, mu1=0.11, a=3.0))
    cp = ContactLawParams(clearance_m=2.5e-4, stiffness_n_m=5e7, damping_n_s_m=5e3, radius_m=0.0925,
                          v_reg_m_s=1e-2, onset_m=1e-6)
    area = 0.0185 * 0.101
    rng = np.random.default_rng(8)
    n = 12
    ang = rng.uniform(-np.pi, np.pi, n)
    mag = 2.5e-4 + rng.uniform(2e-6, 2e-5, n)  # in contact, past the onset
    ey, ez = mag * np.cos(ang), mag * np.sin(ang)
    edy, edz = rng.normal(0.0, 1e-3, n), rng.normal(0.0, 1e-3, n)
    om, vst = rng.uniform(1.0, 50.0, n), rng.normal(0.0, 0.1, n)
    code, coef = law.kernel()
    out = contact_array(ey, ez, edy, edz, om, vst, cp.as_array(area_m2=area), code, coef)
    fn, vs, mu = out[:, 4], out[:, 5], out[:, 6]
    ny, nz = ey / mag, ez / mag
    np.testing.assert_allclose(vs, om * 0.0925 + (-edy * nz + edz * ny) - vst, rtol=1e-12)
    assert np.all(fn > 0.0)
    expected = np.array([signed_coefficient(law, v, 1e-2, f / area) for v, f in zip(vs, fn)])
    np.testing.assert_allclose(mu, expected, rtol=1e-12)
    np.testing.assert_allclose(out[:, 7], mu * fn, rtol=1e-12)


@pytest.mark.parametrize("d, ddot", [(1e-6, -0.1), (5e-6, -1.0), (-1e-6, 0.0), (0.0, 1.0)])
def test_no_force_and_no_slopes_when_out_of_contact_or_pulling(d, ddot):
    """Separating fast enough that k d + c_d d_dot < 0 (the law would pull), or d <= 0: F_n and both
    partial derivatives are exactly 0 (docstring: "all 0 where there is no contact or the law would pull")."""
    assert normal_law(d, ddot, K, 1.0, CD, DL) == (0.0, 0.0, 0.0)
    assert normal_law(d, ddot, K, 1.5, CD, 0.0) == (0.0, 0.0, 0.0)
