"""Tests of rotorbearing.kernels.staves written for mutants that the suite let survive.

The suite checks the sub-stepper's states on the shaft-step grid; these tests sample it between
the shaft steps (4 samples a step), where the recorded values come from the cubic Hermite
interpolation inside a sub-step (``_record``). Expected values: the stave's equation of motion
``m a = F_n mu_s(w - v) - c v - k x`` closed on the recorded (x, v, a), with the surface speed w
linear between shaft steps as fed (friction by the library's signed_coefficient; 1e-9 of the
force scale, rounding only), and a Radau solution (rtol 1e-10) of the same equation, within 4 % of
the amplitude (the tolerance the suite's sub-stepper test supports at the default tol_v).
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from rotorbearing.friction import signed_coefficient
from rotorbearing.friction.fit import best_law
from rotorbearing.multibody.stave_stepper import StaveSubstepper

M, F0, ZETA, FN, V_REG = 0.25, 1350.0, 0.001, 3.8e3, 1e-2
KS = M * (2 * np.pi * F0) ** 2
CS = 2 * ZETA * np.sqrt(KS * M)
H, T_END, PER_STEP = 2e-5, 2e-3, 4


@lru_cache(maxsize=1)
def _run():
    """One run of one stave over 2 ms (100 shaft steps), recorded 4 times a step (shared by the tests)."""
    law = best_law()
    tg = np.arange(0.0, T_END + 0.5 * H, H)
    wg = 0.84 + 0.2 * np.sin(2 * np.pi * 150.0 * tg)
    st = StaveSubstepper([0], M, KS, CS, law, V_REG)
    n = PER_STEP * (len(tg) - 1) + 1
    st.set_samples(0.0, PER_STEP / H, n)
    st.start(0.0, [FN], [wg[0]])
    for i in range(1, len(tg)):
        st.advance(tg[i], [FN], [wg[i]])
    t, x, v, a = st.history()
    return law, tg, wg, t, x[:, 0], v[:, 0], a[:, 0]


def test_recorded_samples_between_shaft_steps_satisfy_the_equation_of_motion():
    law, tg, wg, t, x, v, a = _run()
    assert len(t) == PER_STEP * (len(tg) - 1) + 1
    w = np.interp(t, tg, wg)
    f = FN * signed_coefficient(law, w - v, V_REG)
    np.testing.assert_allclose(M * a, f - CS * v - KS * x, rtol=0, atol=1e-9 * FN)


def test_recorded_samples_between_shaft_steps_follow_the_ode():
    from scipy.integrate import solve_ivp

    law, tg, wg, t, x, v, a = _run()

    def rhs(s, y):
        fr = FN * float(signed_coefficient(law, np.interp(s, tg, wg) - y[1], V_REG))
        return [y[1], (fr - CS * y[1] - KS * y[0]) / M]

    ref = solve_ivp(rhs, (0.0, T_END), [0.0, 0.0], method="Radau", rtol=1e-10, atol=1e-13, dense_output=True)
    xr, vr = ref.sol(t)
    assert np.abs(x - xr).max() < 0.04 * np.abs(xr).max()
    assert np.abs(v - vr).max() < 0.06 * np.abs(vr).max()


# --- the three survivors left open by the first tranche (kernels.staves:163, :177, :83) -------------------------


def test_bracketed_newton_solves_a_sharp_stick_slip_step_in_one_substep():
    """A 1e-4 s sub-step across the v_reg band (surface speed 0.001 -> 0.3 m/s from rest, v_reg = 1e-2 m/s):
    the trapezoidal rule's scalar equation in the end velocity, ``m v1 = m v0 + h (f0 + f1)``,
    ``f1 = F(w1 - v1) - c v1 - k x1``, ``x1 = x0 + h (v0 + v1)``, ``h = dt / 2`` (multibody.stave_stepper'
    docstring), solved independently with scipy's brentq (one sign change on [-1, 1] m/s). Newton alone
    leaves its bracket here (the tanh band), so the bisection fallback must act: the kernel then converges
    quadratically (1e-9 m/s off brentq's root measured; Newton without the fallback wanders, 22 evaluations
    and 2.4e-7 m/s off). tol_v = 1 m/s and a min sub-step of H/3 so that the step is one sub-step."""
    from scipy.optimize import brentq

    law, vreg, H, w0, w1 = best_law(), 1e-2, 1e-4, 0.001, 0.3
    st = StaveSubstepper([0], M, KS, CS, law, vreg, tol_v_m_s=1.0, min_substep_s=H / 3)
    st.start(0.0, [FN], [w0])
    st.advance(H, [FN], [w1])

    def fric(s):
        return FN * float(signed_coefficient(law, s, vreg))

    h, a0 = H / 2, fric(w0) / M

    def res(v1):
        return M * v1 - h * (M * a0 + fric(w1 - v1) - CS * v1 - KS * h * v1)

    v_ref = brentq(res, -1.0, 1.0, xtol=1e-15)
    assert st.stats["substeps"] == 1 and st.stats["rejected"] == 0
    assert abs(st.v[0] - v_ref) < 1e-8
    assert st.stats["newton_evaluations"] <= 10


def test_substep_count_follows_the_documented_error_estimate():
    """The error control of multibody.stave_stepper' docstring: a sub-step is accepted when
    ``dt^3 / 12 |v'''| <= tol_v``, i.e. dt ~ (12 tol / |a''|)^(1/3) (capped by the shaft step H). The
    count predicted from that rule, ``integral max(1/H, (|a''| / (12 tol))^(1/3)) dt`` with a'' by finite
    differences of a Radau solution (rtol 1e-10) of the stave's equation, is 664 over 2 ms at tol 1e-6 m/s
    for a stave started from rest against a surface at 0.84 m/s; the kernel takes 784 (ratio 1.18: the 0.9
    safety factor and the growth limit). The window [0.8, 2] admits that and refuses an estimate off by a
    constant factor of 12^2 (ratio 5.8, i.e. 144^(1/3) more sub-steps) or 1/12^2."""
    from scipy.integrate import solve_ivp

    tol, W = 1e-6, 0.84
    tg = np.arange(0.0, T_END + 0.5 * H, H)
    st = StaveSubstepper([0], M, KS, CS, best_law(), V_REG, tol_v_m_s=tol)
    st.start(0.0, [FN], [W])
    for t in tg[1:]:
        st.advance(t, [FN], [W])
    law = best_law()

    def rhs(s, y):
        return [y[1], (FN * float(signed_coefficient(law, W - y[1], V_REG)) - CS * y[1] - KS * y[0]) / M]

    ref = solve_ivp(rhs, (0.0, T_END), [0.0, 0.0], method="Radau", rtol=1e-10, atol=1e-13, dense_output=True)
    tt = np.linspace(0.0, T_END, 20001)
    y = ref.sol(tt)
    a = np.array([rhs(s, yy)[1] for s, yy in zip(tt, y.T)])
    a2 = np.gradient(np.gradient(a, tt), tt)
    dt_rule = np.minimum(H, (12.0 * tol / np.maximum(np.abs(a2), 1e-30)) ** (1.0 / 3.0))
    n_pred = np.trapezoid(1.0 / dt_rule, tt)
    assert 0.8 < st.stats["substeps"] / n_pred < 2.0


def test_samples_set_mid_run_from_the_current_time_late_in_a_run():
    """At t = 1000 s a recording restarted at 'now' whose first sample time comes out 4 ulps (4.5e-13 s)
    below the current time (rounding of the caller's arithmetic) records the current state there: the
    sub-stepper's sample-time tolerance is relative, 1e-12 max(1, |t|) (the one start() uses), and 4.5e-13 s
    is within it. Expected: the stave's x, v at that time, read from the sub-stepper before the step, and the
    later samples equal (to the 4.5e-13 s shift of their times) to those of an identical run recorded from the exact time."""
    law, t0, h = best_law(), 1000.0, H

    def run(t_first):
        st = StaveSubstepper([0], M, KS, CS, law, V_REG)
        st.start(t0, [FN], [0.84])
        for i in range(1, 6):
            st.advance(t0 + i * h, [FN], [0.84])
        x_now, v_now, t_now = st.x[0], st.v[0], st.t
        st.set_samples(t_first(t_now), 2.0 / h, 9)
        for i in range(6, 11):
            st.advance(t0 + i * h, [FN], [0.84])
        return x_now, v_now, t_now, st.history()

    def below(t):
        for _ in range(4):
            t = np.nextafter(t, 0.0)
        return t

    x_now, v_now, t_now, (t, x, v, a) = run(below)
    assert 0.0 < t_now - t[0] < 1e-12 * t_now
    assert x[0, 0] == x_now and v[0, 0] == v_now and x_now != 0.0
    _, _, _, (_, xe, ve, _) = run(lambda tn: tn)
    np.testing.assert_allclose(x[1:, 0], xe[1:, 0], rtol=1e-6)  # the 4.5e-13 s shift times v / x ~ 2e4 /s: 1e-8
