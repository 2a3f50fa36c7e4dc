"""Tests of rotorbearing.kernels.oscillator written for mutants that the suite let survive.

Expected values are independent of the kernel: the tangent flow of a linear oscillator is the matrix
exponential of its constant state matrix (scipy.linalg.expm), and a recorded initial state is the
state given.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.linalg import expm

from rotorbearing.reduced.compiled import benettin_compiled
from rotorbearing.reduced.model import build_reduced
from rotorbearing.reduced.params import ConstantNormal, LinearizedFriction, OscillatorParams

C = 0.1  # damping coefficient of OscillatorParams(m=1, k=1, c=0.1) [N s/m]: x'' + 0.1 x' + x = const


def _linear():
    # constant N and friction of zero slope: x'' + c x' + x = const, tangent flow exp(A t)
    return build_reduced(OscillatorParams(1.0, 1.0, C), LinearizedFriction(0.4, 0.0), ConstantNormal(1.0), 0.83)


def test_benettin_log_stretches_of_a_linear_oscillator_from_a_non_unit_seed():
    """Each interval's log stretch is ln |exp(A dt) u_k| with u_0 = w0 / |w0| (w0 the seeded direction,
    numpy's default_rng(seed).standard_normal(2), as documented) and u_{k+1} the normalised image:
    the kernel normalises the seed by its full Euclidean norm. rtol 1e-10 supports 1e-8."""
    s = _linear()
    A = np.array([[0.0, 1.0], [-1.0, -C]])
    dt, n = 0.5, 4
    _, hist = benettin_compiled(s, [0.1, 0.0], t_transient=0.0, t_total=dt * n, dt_renorm=dt, rtol=1e-10,
                                atol=1e-13, seed=3)
    u = np.random.default_rng(3).standard_normal(2)
    u = u / np.hypot(*u)
    ref = []
    for _ in range(n):
        u = expm(A * dt) @ u
        ref.append(np.log(np.hypot(*u)))
        u = u / np.hypot(*u)
    np.testing.assert_allclose(hist["log_stretch"], ref, rtol=0, atol=1e-8)


def test_benettin_replay_starts_with_the_given_state():
    """With t_eval the Benettin run records its state; the first sample (t_eval[0] = t0) is the initial state
    given, displacement and velocity (a velocity different from zero, so a dropped column shows), and the
    later samples follow the state's own equation from that state."""
    s = _linear()
    tt = np.linspace(0.0, 2.0, 21)
    _, hist = benettin_compiled(s, [0.1, -0.3], t_transient=0.0, t_total=2.0, dt_renorm=0.5, t_eval=tt)
    run = hist["run"]
    assert run.x[0] == 0.1 and run.xdot[0] == -0.3
    # and the recorded run is the state's: x'' + c x' + x = N mu0 / m = 0.4 (Radau, rtol 1e-10; the kernel's
    # default replay tolerance supports 1e-6 m here)
    ref = solve_ivp(lambda t, y: [y[1], 0.4 - C * y[1] - y[0]], (0.0, 2.0), [0.1, -0.3], method="Radau",
                    rtol=1e-10, atol=1e-13, t_eval=tt)
    np.testing.assert_allclose(run.x, ref.y[0], rtol=0, atol=1e-6)
    np.testing.assert_allclose(run.xdot, ref.y[1], rtol=0, atol=1e-6)


def _scipy_first_step(s, y0, rtol, atol):
    from scipy.integrate._ivp.common import select_initial_step

    f = s.rhs_scalar()
    fun = lambda t, y: np.asarray(f(t, y), dtype=float)  # noqa: E731
    y0 = np.asarray(y0, dtype=float)
    return select_initial_step(fun, 0.0, y0, np.inf, np.inf, fun(0.0, y0), 1, 4, rtol, atol)


@pytest.mark.parametrize("case", ["generic", "equilibrium", "equilibrium, slowly forced"])
def test_initial_step_is_scipys_for_order_4(case):
    """The kernel's first step is documented as scipy's ``select_initial_step`` for order 4 (Hairer, Norsett,
    Wanner I, II.4): compared with scipy itself (rtol 1e-12: the same arithmetic up to rounding) at a generic
    state and at rest at the static equilibrium x = N mu0 / k = 0.4 m (f0 = 0, the branch
    ``h1 = max(1e-6, h0 1e-3)``), the latter also under a normal force that moves by 1e-7 N/s there
    (d2 between 1e-15 and 1: the branch is taken only when both d1 and d2 are below 1e-15)."""
    from rotorbearing.kernels import oscillator as ko
    from rotorbearing.reduced.normal_force import SineNormal

    rtol, atol = 1e-6, 1e-6
    if case == "generic":
        s, y0 = _linear(), [0.1, -0.3]
    elif case == "equilibrium":
        s, y0 = _linear(), [0.4, 0.0]
    else:
        s = build_reduced(OscillatorParams(1.0, 1.0, C), LinearizedFriction(0.4, 0.0),
                          SineNormal(1.0, 1e-7, 1.0, 0.0), 0.83)
        y0 = [0.4, 0.0]
    y = np.array(y0, dtype=float)
    k = s.kernel()
    f0 = np.empty(2)
    ko._deriv(*k, 0.0, y, f0)
    if case != "generic":
        assert np.all(np.abs(f0) <= 1e-15)
    h = ko._initial_step(*k, 0.0, y, f0, rtol, atol, np.inf)
    assert h == pytest.approx(_scipy_first_step(s, y0, rtol, atol), rel=1e-12)


def test_overflowing_trial_steps_are_rejected_and_count_against_the_budget():
    """A trial step whose error norm is not finite (the acceleration overflows) is rejected: it counts in
    ``stats[2]`` (rejected), not ``stats[1]`` (accepted), and against ``max_steps`` ("step budget (accepted
    + rejected)", integrate's docstring), and shrinks the step by 0.2. Here N = 1.7e308 N on a 1 g mass:
    N mu / m = 6.8e310 overflows float64 at every stage time, whatever the step, so no step can be
    accepted: with a budget of 10 the kernel must stop at t = 1 s with STATUS_MAX_STEPS after 10
    rejections, 60 evaluations (6 per trial step) and h = 1e-3 * 0.2^10. Without the budget count the step
    would shrink on to below 10 eps t (STATUS_STEP_TOO_SMALL after 17 rejections)."""
    from rotorbearing.kernels import oscillator as ko

    s = build_reduced(OscillatorParams(1e-3, 1.0, 0.0), LinearizedFriction(0.4, 0.0), ConstantNormal(1.7e308), 0.83)
    y, f = np.zeros(2), np.zeros(2)  # the state and a finite FSAL derivative there
    t_out = np.array([0.0, 2.0])
    y_out = np.full((2, 2), np.nan)
    stats = np.zeros(3, dtype=np.int64)
    with np.errstate(over="ignore", invalid="ignore"):  # NUMBA_DISABLE_JIT=1: the kernel runs as numpy
        t, h, j, status, _ = ko._advance(*s.kernel(), y, f, 1.0, 2.0, 1e-3, 1e-6, 1e-9, np.inf, 1e6, 10,
                                         t_out, y_out, 1, stats)
    assert status == ko.STATUS_MAX_STEPS
    assert (t, j) == (1.0, 1)
    assert stats.tolist() == [60, 0, 10]
    assert h == pytest.approx(1e-3 * 0.2 ** 10, rel=1e-12)
