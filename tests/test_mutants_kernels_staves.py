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
from rotorbearing.multibody.staves import StaveSubstepper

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
