"""Dynamical systems with known answers, used by the analysis tests.

Plain functions ``rhs(t, y)`` (and Jacobians) so that the tests read like the
equations they cite.
"""

from __future__ import annotations

import numpy as np

#: Lorenz (1963) classic parameters.
LORENZ_SIGMA, LORENZ_RHO, LORENZ_BETA = 10.0, 28.0, 8.0 / 3.0
#: Largest Lyapunov exponent of the classic Lorenz system, Sprott, "Chaos and
#: Time-Series Analysis" (Oxford 2003), table of exponents: 0.9056.
LORENZ_LAMBDA_MAX = 0.9056


def lorenz(t, y, sigma=LORENZ_SIGMA, rho=LORENZ_RHO, beta=LORENZ_BETA):
    """x' = sigma (y - x), y' = x (rho - z) - y, z' = x y - beta z."""
    x, yy, z = y
    return np.array([sigma * (yy - x), x * (rho - z) - yy, x * yy - beta * z])


def lorenz_jac(t, y, sigma=LORENZ_SIGMA, rho=LORENZ_RHO, beta=LORENZ_BETA):
    """Jacobian of :func:`lorenz`."""
    x, yy, z = y
    return np.array([[-sigma, sigma, 0.0], [rho - z, -1.0, -x], [yy, x, -beta]])


def duffing(gamma, delta=0.3, omega=1.2):
    """Two-well Duffing oscillator x'' + delta x' - x + x^3 = gamma cos(omega t), state (x, x')."""

    def rhs(t, y):
        return np.array([y[1], -delta * y[1] + y[0] - y[0] ** 3 + gamma * np.cos(omega * t)])

    def jac(t, y):
        return np.array([[0.0, 1.0], [1.0 - 3.0 * y[0] ** 2, -delta]])

    return rhs, jac


def forced_linear(zeta2=0.2, omega=1.3, force=1.0):
    """x'' + zeta2 x' + x = force cos(omega t), state (x, x')."""

    def rhs(t, y):
        return np.array([y[1], -zeta2 * y[1] - y[0] + force * np.cos(omega * t)])

    def jac(t, y):
        return np.array([[0.0, 1.0], [-1.0, -zeta2]])

    return rhs, jac


def forced_linear_amplitude(zeta2=0.2, omega=1.3, force=1.0):
    """Steady amplitude of :func:`forced_linear`: F / sqrt((1 - w^2)^2 + (c w)^2)."""
    return force / np.sqrt((1.0 - omega**2) ** 2 + (zeta2 * omega) ** 2)


def damped_free(c):
    """x'' + c x' + x = 0 (c < 0: negative damping, growing), state (x, x')."""

    def rhs(t, y):
        return np.array([y[1], -c * y[1] - y[0]])

    return rhs


def two_frequency(omega2=np.sqrt(2.0)):
    """Two uncoupled undamped oscillators, state (x1, x1', x2, x2'), frequencies 1 and omega2."""

    def rhs(t, y):
        return np.array([y[1], -y[0], y[3], -(omega2**2) * y[2]])

    def jac(t, y):
        return np.array([[0, 1, 0, 0], [-1, 0, 0, 0], [0, 0, 0, 1], [0, 0, -(omega2**2), 0]], dtype=float)

    return rhs, jac


def monodromy(rhs_lin, period, m, rtol=1e-11, atol=1e-13):
    """Monodromy matrix of the linear homogeneous system ``y' = rhs_lin(t, y)`` over one period."""
    from scipy.integrate import solve_ivp

    cols = []
    for j in range(m):
        e = np.zeros(m)
        e[j] = 1.0
        sol = solve_ivp(rhs_lin, (0.0, period), e, method="DOP853", rtol=rtol, atol=atol)
        cols.append(sol.y[:, -1])
    return np.column_stack(cols)


def logistic(r, n, x0=0.3, n_skip=500):
    """Orbit of the logistic map x -> r x (1 - x) after ``n_skip`` transient iterates."""
    x = x0
    for _ in range(n_skip):
        x = r * x * (1.0 - x)
    out = np.empty(n)
    for i in range(n):
        x = r * x * (1.0 - x)
        out[i] = x
    return out
