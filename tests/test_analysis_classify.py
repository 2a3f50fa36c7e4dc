"""Regime classification on systems whose regime is known.

Expected regimes: a damped linear oscillator under harmonic forcing settles on the forced
response (period 1; its Floquet multipliers have |mu| = exp(-c T / 2) < 1); two uncoupled
undamped oscillators with frequency ratio sqrt(2) are quasi-periodic; Lorenz (10, 28, 8/3)
is chaotic (lambda_max = 0.9056, Sprott 2003); the Duffing oscillator
x'' + 0.3 x' - x + x^3 = g cos(1.2 t) is chaotic at g = 0.5 (the classic strange attractor,
e.g. Guckenheimer & Holmes 1983, sec. 2.2) and has a stable period-1 orbit at g = 0.25;
x'' - 0.1 x' + x = 0 grows like e^{0.05 t}; x'' + 0.5 x' + x = 0 decays like e^{-0.25 t}.
"""

import numpy as np
import pytest

from rotorbearing import ParameterError
from rotorbearing.analysis.chaos01 import zero_one_test
from rotorbearing.analysis.classify import RegimeResult, RegimeThresholds, classify_ode, classify_regime
from rotorbearing.analysis.poincare import stroboscopic_sampled

try:
    from tests.systems import damped_free, duffing, forced_linear, lorenz, lorenz_jac, monodromy, two_frequency
except ImportError:  # tests/ is not a package: pytest puts tests/ itself on sys.path
    from systems import damped_free, duffing, forced_linear, lorenz, lorenz_jac, monodromy, two_frequency

W = 1.3
T_LIN = 2 * np.pi / W
T_DUF = 2 * np.pi / 1.2


def test_forced_linear_oscillator_periodic():
    """x'' + 0.2 x' + x = cos(1.3 t): periodic, period 1; the stroboscopic points collapse (spread
    < 1e-6 after a 200 s transient, decay e^{-20}); Benettin gives -c/2 = -0.1; K = 0."""
    rhs, jac = forced_linear(0.2, W)
    res = classify_ode(rhs, [0.0, 0.0], period=T_LIN, t_transient=200.0, n_periods=100)
    assert res.regime == "periodic" and res.period == 1
    assert res.evidence["structure"]["spread"] < 1e-6
    assert res.evidence["lyapunov"] == pytest.approx(-0.1, abs=2e-3)
    assert res.evidence["k01"] < 0.1


def test_floquet_inside_unit_circle_gives_period_one():
    """Monodromy of x'' + 0.2 x' + x = 0 over T = 2 pi / 1.3: |mu| = exp(-0.1 T) = 0.617 (closed form)
    < 1, so the forced response has period 1."""
    hom = damped_free(0.2)
    mu = np.linalg.eigvals(monodromy(hom, T_LIN, 2))
    assert np.abs(mu) == pytest.approx(np.full(2, np.exp(-0.1 * T_LIN)), rel=1e-8)
    t = np.linspace(0, 100 * T_LIN, 100 * 32 + 1)
    x = np.cos(W * t)  # any non-decaying record: the multipliers decide
    res = classify_regime(t=t, x=x, period=T_LIN, floquet_multipliers=mu)
    assert res.regime == "periodic" and res.period == 1
    assert res.evidence["floquet_max_abs"] == pytest.approx(0.617, abs=1e-3)
    assert any("Floquet" in r for r in res.reasons)


def test_growing_solution_divergent():
    """x'' - 0.1 x' + x = 0: |mu| = exp(0.05 T) > 1 -> divergent from the multipliers; from the time
    series alone the envelope grows e^{0.05 * 100} = 148x over 100 s -> divergent too."""
    rhs = damped_free(-0.1)
    mu = np.linalg.eigvals(monodromy(rhs, 2 * np.pi, 2))
    assert np.max(np.abs(mu)) == pytest.approx(np.exp(0.05 * 2 * np.pi), rel=1e-8)
    res = classify_regime(floquet_multipliers=mu, period=2 * np.pi)
    assert res.regime == "divergent" and res.period is None
    res = classify_ode(rhs, [1.0, 0.0], t_transient=0.0, t_record=100.0, compute_k01=False)
    assert res.regime == "divergent"
    assert res.evidence["trend"]["ratio_last_first"] > 10.0
    assert res.evidence["lyapunov"] == pytest.approx(0.05, abs=5e-3)


def test_blow_up_is_divergent():
    """x' = x^2, x(0) = 1 blows up at t = 1 (x = 1 / (1 - t)); the blow-up event stops the run at
    |x| = 1e8 * 2, i.e. at t = 1 - 1/(2e8)."""
    res = classify_ode(lambda t, y: [y[0] ** 2], [1.0], t_transient=0.0, t_record=2.0)
    assert res.regime == "divergent"
    assert res.evidence["t_blowup_s"] == pytest.approx(1.0, abs=1e-6)


def test_decaying_unforced():
    """x'' + 0.5 x' + x = 0 from (1, 0): amplitude e^{-0.25 t}, 1e-11 after 100 s -> decaying."""
    res = classify_ode(damped_free(0.5), [1.0, 0.0], t_transient=0.0, t_record=100.0)
    assert res.regime == "decaying" and res.period is None
    assert res.evidence["trend"]["rest_ratio"] < 1e-6
    assert res.evidence["lyapunov"] == pytest.approx(-0.25, abs=5e-3)


def test_quasi_periodic_two_frequencies():
    """Oscillators at 1 and sqrt(2) rad/s, strobed every 2 pi: (x2, x2') rotate by 2 pi sqrt2 per
    sample on a circle -> quasi-periodic: closed curve, K < 0.1 (measured 0.03), |lambda| < 1e-3
    (undamped linear: separations stay bounded, lambda = 0)."""
    rhs, jac = two_frequency()
    res = classify_ode(rhs, [1.0, 0.0, 0.5, 0.0], period=2 * np.pi, t_transient=0.0, n_periods=300, jac=jac)
    assert res.regime == "quasi-periodic" and res.period is None
    st = res.evidence["structure"]
    assert st["closed_curve"] and st["period"] is None
    assert res.evidence["k01"] < 0.1
    assert abs(res.evidence["lyapunov"]) < 1e-3


def test_quasi_periodic_sampled_signal_and_unit_circle_multipliers():
    """x = cos t + 0.5 cos(sqrt2 t) sampled at 20 Hz, strobed every 2 pi by spline: quasi-periodic from
    the points and K; with multipliers on the unit circle (e^{+-2 pi i sqrt2}, |mu| = 1) the free
    oscillation persists and the geometry still says quasi-periodic."""
    t = np.arange(0.0, 600 * 2 * np.pi, 0.05)
    s2 = np.sqrt(2.0)
    x = np.cos(t) + 0.5 * np.cos(s2 * t)
    v = -np.sin(t) - 0.5 * s2 * np.sin(s2 * t)
    _, P = stroboscopic_sampled(t, np.column_stack([x, v]), 0.0, 2 * np.pi)
    k = zero_one_test(P[:, 0])
    assert k < 0.1
    res = classify_regime(P, t, x, period=2 * np.pi, k01=k)
    assert res.regime == "quasi-periodic"
    mu = np.exp(np.array([2j, -2j]) * np.pi * s2)
    res = classify_regime(P, t, x, period=2 * np.pi, floquet_multipliers=mu)
    assert res.regime == "quasi-periodic"
    assert any("unit circle" in r for r in res.reasons) and any("closed curve" in r for r in res.reasons)


def test_lorenz_chaotic():
    """Lorenz, section z = 27 upwards, 500 time units (~670 crossings): chaotic; K > 0.8 (measured
    0.997); lambda over 200 units within 0.9056 +- 0.06."""
    res = classify_ode(lorenz, [1.0, 1.0, 1.0], t_transient=50.0, t_record=500.0, section=(2, 27.0, 1),
                       jac=lorenz_jac, lyap_time=200.0)
    assert res.regime == "chaotic"
    assert res.evidence["k01"] > 0.8
    assert res.evidence["lyapunov"] == pytest.approx(0.9056, abs=0.06)
    assert res.evidence["section"]["n_crossings"] > 500


def test_duffing_chaotic():
    """Duffing g = 0.5: chaotic; K > 0.8 (measured 0.99); lambda > 0.05 (measured ~0.10)."""
    rhs, jac = duffing(0.5)
    res = classify_ode(rhs, [0.5, 0.0], period=T_DUF, t_transient=100 * T_DUF, n_periods=300, jac=jac)
    assert res.regime == "chaotic"
    assert res.evidence["k01"] > 0.8
    assert res.evidence["lyapunov"] > 0.05
    assert res.evidence["structure"]["period"] is None


def _stroboscopic_period(rhs, y0, t_transient, n_max=8, rtol=1e-11):
    """Smallest k <= n_max with |P^k(y) - y| < 1e-6 |y| for the stroboscopic map P over the forcing period,
    after the transient (scipy DOP853 at rtol 1e-11, independent of rotorbearing); None if none."""
    from scipy.integrate import solve_ivp

    n0 = int(round(t_transient / T_DUF))
    ts = T_DUF * np.arange(n0, n0 + n_max + 1)
    sol = solve_ivp(rhs, (0.0, ts[-1]), y0, method="DOP853", rtol=rtol, atol=1e-13, t_eval=ts)
    y = sol.y.T
    for k in range(1, n_max + 1):
        if np.linalg.norm(y[k] - y[0]) < 1e-6 * np.linalg.norm(y[0]):
            return k
    return None


@pytest.mark.parametrize("gamma, k", [(0.25, 1), (0.28, 2)])
def test_duffing_periodic(gamma, k):
    """Duffing from (0.5, 0): g = 0.25 gives a period-1 orbit and g = 0.28 a period-2 orbit; both have
    lambda = -delta/2 = -0.15 (complex multipliers: the two exponents sum to -delta), checked by exact
    recurrence. The period is not taken from the classifier: the stroboscopic map of scipy's DOP853
    solution (rtol 1e-11, after the same 300 s) returns to its start after k forcing periods and not
    fewer (1e-6 relative)."""
    rhs, jac = duffing(gamma)
    assert _stroboscopic_period(rhs, [0.5, 0.0], 300.0) == k
    res = classify_ode(rhs, [0.5, 0.0], period=T_DUF, t_transient=300.0, n_periods=100, jac=jac)
    assert res.regime == "periodic" and res.period == k
    assert res.evidence["lyapunov"] == pytest.approx(-0.15, abs=0.01)
    assert res.evidence["k01"] < 0.1


def test_regime_result_validation():
    """RegimeResult refuses unknown regimes and a period on a non-periodic regime; thresholds validate."""
    with pytest.raises(ParameterError):
        RegimeResult("chaos", None)
    with pytest.raises(ParameterError):
        RegimeResult("periodic", None)
    with pytest.raises(ParameterError):
        RegimeResult("chaotic", 2)
    with pytest.raises(ParameterError):
        RegimeThresholds(k_chaotic=0.2, k_regular=0.3)
    with pytest.raises(ParameterError, match="t_record"):
        classify_ode(lorenz, [1.0, 1.0, 1.0])
    assert RegimeResult("periodic", 3).period == 3


def test_stave_record_in_steady_sliding_is_settled_not_an_error():
    """A stave that slides steadily (its displacement constant at the friction deflection N mu / k up to
    noise of 1e-6 of it) has no vibration to section: classify_regime alone refuses a record without section
    points ("fewer than 2 Poincare points", met at 489 rpm started in steady sliding with a 0.05 s record), and
    the mean crossings of noise would make a spurious section (periodic). The stave record's
    classification calls it settled ("decaying", reason steady sliding) by the steady-sliding criterion
    shared with the stave-level calibration (peak-to-peak <= 1e-3 of the mean deflection), and so is a
    record without an oscillation cycle (a deflection following a slow load, fewer than 2 mean crossings). A
    stick-slip-like record of the same mean still gets the section analysis (periodic, a 1 kHz sawtooth)."""
    from rotorbearing.analysis.stave_regime import STEADY_SLIDING_REL, stave_regime_record, steady_sliding

    t = np.arange(0.0, 0.05, 5e-5)
    rng = np.random.default_rng(0)
    x = 5.0e-5 * (1.0 + 1e-6 * rng.standard_normal(t.size))  # 50 um deflection, steady
    aux = np.full_like(t, 3749.0)
    with pytest.raises(ParameterError, match="fewer than 2 Poincare points"):
        classify_regime(points=None, t=t, x=x)
    r = stave_regime_record(t, x, np.zeros_like(t), aux)
    assert r["regime"] == "decaying" and r["period"] is None and "steady sliding" in r["reasons"][0]
    assert steady_sliding(x) and STEADY_SLIDING_REL == 1e-3
    saw = 5.0e-5 * (1.0 + 0.5 * ((t * 1000.0) % 1.0 - 0.5))
    assert not steady_sliding(saw)
    assert stave_regime_record(t, saw, np.gradient(saw, t), aux)["regime"] == "periodic"
    # a deflection that follows an 8 Hz load (the 1x of 489 rpm) for 0.05 s: 3 % peak-to-peak, one crossing
    slow = 5.0e-5 * (1.0 + 0.015 * np.sin(2.0 * np.pi * 8.15 * t))
    assert not steady_sliding(slow)
    q = stave_regime_record(t, slow, np.gradient(slow, t), aux)
    assert q["regime"] == "decaying" and "no oscillation cycle" in q["reasons"][0] and q["n_points"] < 2
