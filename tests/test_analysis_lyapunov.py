"""Largest Lyapunov exponents (Benettin for ODEs, Rosenstein for series) and the 0-1 test.

Expected values: Lorenz (10, 28, 8/3) lambda_max = 0.9056 (Sprott, "Chaos and Time-Series
Analysis", 2003); for a linear or stable periodic response with complex Floquet multipliers
of a 2-D system with damping c, both exponents equal -c/2 (their sum is the trace -c); the
0-1 test gives K ~ 1 for the chaotic logistic map (r = 4) and K ~ 0 for its period-4 orbit
(r = 3.5) (Gottwald & Melbourne, SIAM J. Appl. Dyn. Syst. 8 (2009) 129).
"""

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from rotorbearing import ParameterError
from rotorbearing.analysis.chaos01 import zero_one_k_values, zero_one_test
from rotorbearing.analysis.lyapunov import delay_embedding, largest_lyapunov_ode, largest_lyapunov_series

try:
    from tests.systems import LORENZ_LAMBDA_MAX, duffing, forced_linear, logistic, lorenz, lorenz_jac
except ImportError:  # tests/ is not a package: pytest puts tests/ itself on sys.path
    from systems import LORENZ_LAMBDA_MAX, duffing, forced_linear, logistic, lorenz, lorenz_jac

DUFFING_T = 2 * np.pi / 1.2


def test_lorenz_benettin_two_trajectory():
    """Lorenz over 500 time units after a 50-unit transient: 0.9056 +- 0.05. Measured on 8 random
    initial conditions: mean 0.904, std 0.008 (range 0.893-0.920), so 0.05 is ~6 sigma; ~2 s."""
    lam, hist = largest_lyapunov_ode(lorenz, [1.0, 1.0, 1.0], 50.0, 500.0, 1.0)
    assert lam == pytest.approx(LORENZ_LAMBDA_MAX, abs=0.05)
    assert hist["n_renorm"] == 500 and hist["method"] == "two-trajectory"
    assert hist["lambda_running"][-1] == lam
    assert hist["spread_last_half"] < 0.1


def test_lorenz_benettin_variational():
    """Variational equation with the exact Jacobian, 200 time units: 0.9056 +- 0.05 (finite-time
    std ~0.008 sqrt(500/200) = 0.013, so ~4 sigma)."""
    lam, hist = largest_lyapunov_ode(lorenz, [1.0, 1.0, 1.0], 50.0, 200.0, 1.0, jac=lorenz_jac)
    assert hist["method"] == "variational"
    assert lam == pytest.approx(LORENZ_LAMBDA_MAX, abs=0.05)


def test_forced_linear_exponent_is_minus_half_damping():
    """x'' + 0.2 x' + x = cos(1.3 t): the perturbation obeys the homogeneous equation, eigenvalues
    -0.1 +- i 0.995, so lambda = -0.1 exactly; over 100 forcing periods the estimate is within 1e-3."""
    rhs, jac = forced_linear(0.2, 1.3)
    T = 2 * np.pi / 1.3
    lam, _ = largest_lyapunov_ode(rhs, [0.0, 0.0], 0.0, 100 * T, T)
    assert lam == pytest.approx(-0.1, abs=1e-3)


def test_duffing_chaotic_positive_periodic_negative():
    """Duffing x'' + 0.3 x' - x + x^3 = g cos(1.2 t). g = 0.5 (chaotic): measured 0.104 over 300 periods
    (0.10-0.11 over 1000 periods from three initial conditions); asserted > 0.05. g = 0.25: a stable
    period-1 orbit with complex multipliers, lambda = -0.3/2 = -0.15 (asserted +- 0.01)."""
    rhs, jac = duffing(0.5)
    lam, _ = largest_lyapunov_ode(rhs, [0.5, 0.0], 100 * DUFFING_T, 300 * DUFFING_T, DUFFING_T, jac=jac)
    assert 0.05 < lam < 0.2
    rhs, jac = duffing(0.25)
    lam, _ = largest_lyapunov_ode(rhs, [0.5, 0.0], 100 * DUFFING_T, 100 * DUFFING_T, DUFFING_T)
    assert lam == pytest.approx(-0.15, abs=0.01)


def test_rosenstein_lorenz_series():
    """Rosenstein's method on x(t) of Lorenz (dt = 0.01, 200 time units, emb_dim 5): measured 0.907;
    the method is known to read within ~10-15 % of the true value, asserted 0.9056 +- 0.15."""
    sol = solve_ivp(lorenz, (0, 250), [1, 1, 1], method="DOP853", rtol=1e-10, atol=1e-12, dense_output=True)
    t = np.arange(50, 250, 0.01)
    lam, info = largest_lyapunov_series(sol.sol(t)[0], 0.01, emb_dim=5)
    assert lam == pytest.approx(LORENZ_LAMBDA_MAX, abs=0.15)
    assert info["fit_range_s"][1] > info["fit_range_s"][0]


def test_rosenstein_quasi_periodic_near_zero():
    """cos t + 0.5 cos(sqrt2 t): no exponential divergence; the estimator reads 0.03 (bounded wobble
    of neighbour distances), asserted |lambda| < 0.05, i.e. < 6 % of the Lorenz value."""
    t = np.arange(0, 400, 0.05)
    lam, _ = largest_lyapunov_series(np.cos(t) + 0.5 * np.cos(np.sqrt(2) * t), 0.05)
    assert abs(lam) < 0.05


def test_delay_embedding_shape_and_errors():
    """Delay vectors of 0..9 with emb_dim 3, lag 2: first row (0, 2, 4), 6 rows."""
    X = delay_embedding(np.arange(10.0), 3, 2)
    assert X.shape == (6, 3) and X[0].tolist() == [0.0, 2.0, 4.0]
    with pytest.raises(ParameterError):
        delay_embedding(np.arange(3.0), 3, 2)
    with pytest.raises(ParameterError, match="dt_renorm_s"):
        largest_lyapunov_ode(lorenz, [1, 1, 1], 0.0, 1.0, 2.0)


def test_zero_one_logistic():
    """Logistic map: r = 4 is chaotic (K > 0.9), r = 3.5 is period 4 (K < 0.1; the few c near the
    resonance pi/2 give K_c ~ 1 and are discarded by the median)."""
    assert zero_one_test(logistic(4.0, 2000)) > 0.9
    x4 = logistic(3.5, 2000)
    assert np.max(np.abs(x4[4:] - x4[:-4])) < 1e-9  # really period 4
    assert zero_one_test(x4) < 0.1
    c, kc = zero_one_k_values(x4)
    assert np.max(kc) > 0.5  # resonant c exist, so the median matters


def test_zero_one_reproducible_and_constant():
    """Fixed default seed: identical K on repeated calls; a constant sequence (fixed point) gives 0."""
    x = logistic(4.0, 1000)
    assert zero_one_test(x) == zero_one_test(x)
    assert zero_one_test(x, seed=1) == pytest.approx(zero_one_test(x), abs=0.05)
    assert zero_one_test(np.full(500, 0.7)) == 0.0
    with pytest.raises(ParameterError):
        zero_one_test(np.arange(10.0))
