"""Stroboscopic samples, section crossings and the description of Poincare sets.

Expected values: zeros of sin(t) at k*pi; the closed-form steady state of a forced
linear oscillator; the quasi-periodic signal cos(t) + 0.5 cos(sqrt(2) t) sampled every
2*pi (an ellipse); the Henon attractor's correlation dimension 1.21 +- 0.01
(Grassberger & Procaccia, Physica D 9 (1983) 189).
"""

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from rotorbearing import ParameterError
from rotorbearing.analysis.poincare import (
    correlation_dimension,
    poincare_structure,
    section_crossings,
    section_event,
    stroboscopic,
    stroboscopic_sampled,
)

try:
    from tests.systems import forced_linear
except ImportError:  # tests/ is not a package: pytest puts tests/ itself on sys.path
    from systems import forced_linear

H = 0.5  # coarse sampling step [s]: about 12.6 samples per period of sin(t)


def _coarse_sine():
    t = np.arange(0.1, 60.0, H)
    return t, np.column_stack([np.sin(t), np.cos(t)])


def test_section_crossings_cubic_and_linear():
    """Upward zeros of sin(t) are t = 2 pi k. With h = 0.5 the linear root is off by up to
    h^2 max|g''| / (8 min|g'|) = 0.017 (bracket within h of the zero; measured ~2e-3); the
    not-a-knot cubic spline is O(h^4) accurate (measured ~3e-5), asserted < 1e-4."""
    t, Y = _coarse_sine()
    k = np.arange(1, 10)
    tc, Yc = section_crossings(t, Y, 0, 0.0, +1)
    assert tc.size == 9
    err_cubic = np.max(np.abs(tc - 2 * np.pi * k))
    assert err_cubic < 1e-4
    assert Yc[:, 1] == pytest.approx(np.ones(9), abs=1e-3)  # cos(2 pi k) = 1
    assert np.all(Yc[:, 0] == 0.0)
    tl, Yl = section_crossings(t, Y, 0, 0.0, +1, kind="linear")
    err_lin = np.max(np.abs(tl - 2 * np.pi * k))
    assert err_lin < H**2 * np.sin(H) / (8 * np.cos(H))
    assert err_cubic < 0.05 * err_lin
    td, _ = section_crossings(t, Y, 0, 0.0, -1)
    assert td == pytest.approx(np.pi * (2 * np.arange(9) + 1), abs=1e-4)  # (2k+1) pi < 59.6
    tb, _ = section_crossings(t, Y, 0, 0.0, 0)
    assert tb.size == 18 and np.all(np.diff(tb) > 0)  # 9 up + 9 down


def test_section_crossings_level():
    """sin(t) = 0.5 upwards at t = pi/6 + 2 pi k. Away from a zero of sin the cubic's value error
    enters directly: bound 5 h^4 max|g^(4)| / 384 (Hall & Meyer, J. Approx. Theory 16 (1976) 105)
    divided by the slope cos(pi/6) = 9.4e-4 (measured 3.6e-4 next to the record's start)."""
    t, Y = _coarse_sine()
    tc, _ = section_crossings(t, Y[:, 0], 0, 0.5, +1)
    bound = 5 * H**4 / 384 / np.cos(np.pi / 6)
    assert tc == pytest.approx(np.pi / 6 + 2 * np.pi * np.arange(10), abs=bound)


def test_section_event_exact():
    """solve_ivp with section_event on x'' + x = 0, x(0) = 0, x'(0) = 1: upward zeros of x at 2 pi k
    to the solver tolerance (rtol 1e-11 -> error < 1e-8)."""
    ev = section_event(0, 0.0, +1)
    sol = solve_ivp(lambda t, y: [y[1], -y[0]], (0.1, 40.0), [np.sin(0.1), np.cos(0.1)], events=ev,
                    method="DOP853", rtol=1e-11, atol=1e-13)
    assert sol.t_events[0] == pytest.approx(2 * np.pi * np.arange(1, 7), abs=1e-8)
    assert ev.direction == 1.0


def test_stroboscopic_forced_oscillator_collapses_to_closed_form():
    """x'' + 0.2 x' + x = cos(1.3 t): steady state x = Re(H e^{i w t}), H = 1/(1 - w^2 + 0.2 i w).
    At t = k T the points collapse onto (Re H, -w Im H); after 40 periods the transient is e^{-19}."""
    w = 1.3
    T = 2 * np.pi / w
    rhs, _ = forced_linear(0.2, w, 1.0)
    sol = solve_ivp(rhs, (0, 60 * T), [1.0, 0.0], method="DOP853", rtol=1e-11, atol=1e-13, dense_output=True)
    tk, P = stroboscopic(sol, 0.0, T, 20, skip=40)
    assert tk[0] == pytest.approx(40 * T)
    Hc = 1.0 / (1 - w**2 + 0.2j * w)
    assert P[:, 0] == pytest.approx(np.full(20, Hc.real), abs=1e-7)
    assert P[:, 1] == pytest.approx(np.full(20, -w * Hc.imag), abs=1e-7)
    st = poincare_structure(P)
    assert st["period"] == 1 and st["n_clusters"] == 1
    assert st["spread"] < 1e-7
    # the same from sampled data (64 samples per period) with the cubic spline
    t = np.linspace(0, 60 * T, 60 * 64 + 1)
    tk2, P2 = stroboscopic_sampled(t, sol.sol(t).T, 0.0, T, n=20, skip=40)
    assert tk2 == pytest.approx(tk)
    assert P2 == pytest.approx(P, abs=1e-6)
    with pytest.raises(ParameterError, match="outside the solution span"):
        stroboscopic(sol, 0.0, T, 30, skip=40)


def test_quasi_periodic_signal_on_closed_curve():
    """x = cos t + 0.5 cos(sqrt 2 t) sampled every 2 pi: x_k = 1 + 0.5 cos(2 pi sqrt2 k),
    v_k = -0.5 sqrt2 sin(2 pi sqrt2 k): an ellipse (closed curve, dimension 1, no period)."""
    t = np.arange(0.0, 400 * 2 * np.pi, 0.05)
    s2 = np.sqrt(2.0)
    Y = np.column_stack([np.cos(t) + 0.5 * np.cos(s2 * t), -np.sin(t) - 0.5 * s2 * np.sin(s2 * t)])
    tk, P = stroboscopic_sampled(t, Y, 0.0, 2 * np.pi)
    k = np.arange(tk.size)
    assert P[:, 0] == pytest.approx(1 + 0.5 * np.cos(2 * np.pi * s2 * k), abs=1e-5)
    st = poincare_structure(P)
    assert st["period"] is None
    assert st["closed_curve"] is True
    assert st["curve_roughness"] == pytest.approx(1.0, abs=0.02)
    assert st["correlation_dimension"] == pytest.approx(1.0, abs=0.2)


def test_structure_period_k_and_cloud():
    """A period-3 sequence with 1e-9 noise is period 3 with 3 clusters; a Gaussian cloud is neither
    periodic nor a curve and has correlation dimension ~2 (finite-sample estimate, +-0.25)."""
    rng = np.random.default_rng(3)
    P = np.tile([[1.0, 2.0], [3.0, 4.0], [0.0, 1.0]], (30, 1)) + 1e-9 * rng.standard_normal((90, 2))
    st = poincare_structure(P)
    assert st["period"] == 3 and st["n_clusters"] == 3
    cloud = rng.standard_normal((800, 2))
    st = poincare_structure(cloud)
    assert st["period"] is None and st["closed_curve"] is False
    assert st["correlation_dimension"] == pytest.approx(2.0, abs=0.25)
    assert st["curve_roughness"] > 5.0


def test_correlation_dimension_henon():
    """Henon map (a = 1.4, b = 0.3): D2 = 1.21 +- 0.01 (Grassberger & Procaccia 1983); this simple
    fit on 1500 points reads 1.19, asserted within +-0.1."""
    x, y = 0.1, 0.1
    pts = np.empty((3100, 2))
    for i in range(pts.shape[0]):
        x, y = 1.0 - 1.4 * x * x + y, 0.3 * x
        pts[i] = x, y
    assert correlation_dimension(pts[100:]) == pytest.approx(1.21, abs=0.1)


def test_plot_poincare_labels():
    """plot_poincare returns the figure with the caller's unit labels."""
    import matplotlib.pyplot as plt

    from rotorbearing.analysis.plot import plot_phase, plot_poincare

    P = np.column_stack([np.cos(np.arange(50.0)), np.sin(np.arange(50.0))])
    fig = plot_poincare(P, xlabel="x_b [m]", ylabel="v_b [m/s]")
    assert fig.axes[0].get_xlabel() == "x_b [m]"
    assert len(fig.axes[0].collections[0].get_offsets()) == 50
    fig2 = plot_phase(P[:, 0], P[:, 1])
    assert fig2.axes[0].get_ylabel() == "v [m/s]"
    with pytest.raises(ParameterError):
        plot_poincare(P[:, 0])
    plt.close(fig)
    plt.close(fig2)


def test_correlation_dimension_of_a_small_set_is_undetermined():
    """Twenty points leave no scaling range below 10 % of the pairs: NaN, not an error
    (regression: a 20-point stave section made the classifier raise)."""
    import numpy as np

    from rotorbearing.analysis.poincare import correlation_dimension

    assert np.isnan(correlation_dimension(np.random.default_rng(0).random((20, 2))))
