"""Compiled reduced model: the stave equation, its normal force, an adaptive integrator, Benettin.

The reduced model (paper eq 7 generalised, :mod:`rotorbearing.reduced.model`)::

    m x'' + c x' + k x = N(t) mu_s(v - x')

is evaluated here from plain arrays so that numba can compile it (``cache=True``):

``sysp``
    ``[m, c, k, v, 1 / v_reg, A]``: mass [kg], damping [N s/m], stiffness [N/m], journal
    surface speed [m/s], inverse regularisation speed of the friction sign [s/m], contact
    area [m^2] (inf: no area): the friction law gets the contact pressure
    ``p = max(N, 0) / A`` [Pa] (:func:`~rotorbearing.kernels.friction.contact_pressure`; it
    matters to the pressure-dependent laws only);
``fcode, fcoef``
    the friction law's kernel spec (:mod:`rotorbearing.kernels.friction`, through
    :func:`~rotorbearing.kernels.friction.signed_mu`), or ``fcode = FRICTION_LINEARIZED``
    with ``fcoef = [C0, q_s]`` for the paper's linearised law ``mu = C0 + q_s (v - x')``
    (eq 6, no sign function);
``ncode, npar, tk, ck``
    the normal force ``N(t)`` [N] (:func:`normal_force`): ``npar = [unilateral, mean,
    amplitude, omega, phase]``; for a sampled record ``tk`` are the sample times [s] and
    ``ck`` the interpolation coefficients, shape (1, n) (the samples, linear) or (4, n - 1)
    (the cubic spline's piecewise polynomial coefficients, scipy's ``PPoly.c`` layout:
    highest power first, in powers of ``t - tk[i]``).

:func:`integrate` is the Dormand-Prince 5(4) pair with its 4th-order dense output
(Hairer, Norsett & Wanner, *Solving ODEs I*, 2nd ed., section II.5 and II.6, the
``dopri5`` code) and scipy's ``RK45`` step-size control (the RMS error norm with scale
``atol + rtol max(|y|, |y_new|)``, safety 0.9, factor in [0.2, 10]), so ``rtol`` and
``atol`` mean what they mean for ``solve_ivp(method="RK45")``. :func:`benettin` follows the
tangent vector of the variational equation alongside the state, renormalised every
``dt_renorm``, with the same definition as
:func:`rotorbearing.analysis.lyapunov.largest_lyapunov_ode`.

numba checks a cached kernel against this file only, while the integrator has the friction
kernel (:mod:`rotorbearing.kernels.friction`) compiled in; the cache therefore lives in a
folder named by the hash of all kernel sources (:func:`rotorbearing.kernels.cache_dir`), so
a change to any kernel starts a fresh cache. ``tests/test_reduced_compiled.py::
test_compiled_rhs_equals_numpy_rhs`` also compares the compiled kernel with the numpy path.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from rotorbearing.kernels.friction import contact_pressure, interval_index, signed_mu, sliding_speed

__all__ = [
    "FRICTION_LINEARIZED",
    "NORMAL_CONSTANT",
    "NORMAL_SINE",
    "NORMAL_SAMPLED_LINEAR",
    "NORMAL_SAMPLED_CUBIC",
    "STATUS_OK",
    "STATUS_DIVERGENT",
    "STATUS_MAX_STEPS",
    "STATUS_STEP_TOO_SMALL",
    "linearised_damping",
    "reduced_acceleration",
    "normal_force",
    "normal_force_array",
    "stave_acceleration",
    "stave_signals",
    "integrate",
    "benettin",
    "warm_up",
]

#: ``fcode`` of the paper's linearised friction ``mu = C0 + q_s (v - x')``.
FRICTION_LINEARIZED = -1

NORMAL_CONSTANT = 0
NORMAL_SINE = 1
NORMAL_SAMPLED_LINEAR = 2
NORMAL_SAMPLED_CUBIC = 3

STATUS_OK = 0
STATUS_DIVERGENT = 1
STATUS_MAX_STEPS = -1
STATUS_STEP_TOO_SMALL = -2


@njit(cache=True)
def normal_force(ncode, npar, tk, ck, t):
    """Normal force [N] at time ``t`` [s] (a record is held at its end values outside its range)."""
    if ncode == NORMAL_CONSTANT:
        n = npar[1]
    elif ncode == NORMAL_SINE:
        n = npar[1] + npar[2] * math.sin(npar[3] * t + npar[4])
    else:
        nb = tk.shape[0]
        tc = min(max(t, tk[0]), tk[nb - 1])
        i = interval_index(tk, 0, nb, tc)  # piece index: last sample time <= tc, within [0, nb - 2]
        if ncode == NORMAL_SAMPLED_LINEAR:
            t0, t1 = tk[i], tk[i + 1]
            n = ck[0, i] + (ck[0, i + 1] - ck[0, i]) * (tc - t0) / (t1 - t0)
        else:
            s = tc - tk[i]
            n = ((ck[0, i] * s + ck[1, i]) * s + ck[2, i]) * s + ck[3, i]
    if npar[0] != 0.0 and n < 0.0:
        n = 0.0
    return n


@njit(cache=True)
def normal_force_array(ncode, npar, tk, ck, t):
    """:func:`normal_force` at each time of the 1-D array ``t`` [s]."""
    out = np.empty(t.shape[0])
    for i in range(t.shape[0]):
        out[i] = normal_force(ncode, npar, tk, ck, t[i])
    return out


@njit(cache=True)
def linearised_damping(c, n, dmu_dv):
    """Damping of the stave linearised about steady sliding: ``c + N dmu/dv`` [N s/m].

    Parameters
    ----------
    c : float
        Structural damping of the stave [N s/m].
    n : float
        Normal force [N].
    dmu_dv : float
        Slope of the friction coefficient with respect to the relative sliding speed [s/m]
        (``q_s`` for the paper's linearised law).

    Returns
    -------
    float
        Negative: the negative friction slope outweighs the damping and steady sliding is
        unstable (the onset criterion of the friction-induced vibration).
    """
    return c + n * dmu_dv


@njit(cache=True)
def reduced_acceleration(m, c, k, n, mu, x, xd):
    """Equation of motion of the reduced stave model: ``x'' = (N mu - c x' - k x) / m`` [m/s^2].

    Parameters
    ----------
    m, c, k : float
        Mass [kg], damping [N s/m], stiffness [N/m].
    n : float
        Normal force [N].
    mu : float
        Signed friction coefficient at the relative speed ``v - x'`` [-].
    x, xd : float
        Displacement [m] and velocity [m/s].
    """
    return (n * mu - c * xd - k * x) / m


@njit(cache=True)
def stave_acceleration(sysp, fcode, fcoef, ncode, npar, tk, ck, t, x, xd):
    """``x''`` [m/s^2] of the reduced model, with ``N`` [N], ``mu_s`` [-] and ``d mu_s / d v_rel`` [s/m].

    Returns
    -------
    (a, n, mu, dmu) : tuple of float
    """
    n = normal_force(ncode, npar, tk, ck, t)
    vr = sliding_speed(sysp[3], xd)
    if fcode == FRICTION_LINEARIZED:
        mu = fcoef[0] + fcoef[1] * vr
        dmu = fcoef[1]
    else:
        mu, dmu, _ = signed_mu(fcode, fcoef, vr, contact_pressure(max(n, 0.0), sysp[5]), sysp[4])
    a = reduced_acceleration(sysp[0], sysp[1], sysp[2], n, mu, x, xd)
    return a, n, mu, dmu


@njit(cache=True)
def stave_signals(sysp, fcode, fcoef, ncode, npar, tk, ck, t, x, xd):
    """Acceleration [m/s^2], normal force [N] and friction coefficient [-] along a sampled run."""
    k = t.shape[0]
    acc, nn, mu = np.empty(k), np.empty(k), np.empty(k)
    for i in range(k):
        acc[i], nn[i], mu[i], _ = stave_acceleration(sysp, fcode, fcoef, ncode, npar, tk, ck, t[i], x[i], xd[i])
    return acc, nn, mu


@njit(cache=True)
def _deriv(sysp, fcode, fcoef, ncode, npar, tk, ck, t, y, dy):
    """``dy/dt`` of the state ``(x, x')``, and of the tangent vector ``(dx, dx')`` when ``y`` has 4 entries."""
    a, n, mu, dmu = stave_acceleration(sysp, fcode, fcoef, ncode, npar, tk, ck, t, y[0], y[1])
    dy[0] = y[1]
    dy[1] = a
    if y.shape[0] == 4:
        # variational equation: d a / d x = -k / m, d a / d x' = -(c + N d mu_s / d v_rel) / m
        dy[2] = y[3]
        dy[3] = (-sysp[2] * y[2] - linearised_damping(sysp[1], n, dmu) * y[3]) / sysp[0]


# Dormand-Prince 5(4) tableau (Hairer, Norsett & Wanner, Table II.5.2) and the dense output of dopri5.
_C2, _C3, _C4, _C5 = 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0
_A21 = 1.0 / 5.0
_A31, _A32 = 3.0 / 40.0, 9.0 / 40.0
_A41, _A42, _A43 = 44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0
_A51, _A52, _A53, _A54 = 19372.0 / 6561.0, -25360.0 / 2187.0, 64448.0 / 6561.0, -212.0 / 729.0
_A61, _A62, _A63, _A64, _A65 = 9017.0 / 3168.0, -355.0 / 33.0, 46732.0 / 5247.0, 49.0 / 176.0, -5103.0 / 18656.0
_A71, _A73, _A74, _A75, _A76 = 35.0 / 384.0, 500.0 / 1113.0, 125.0 / 192.0, -2187.0 / 6784.0, 11.0 / 84.0
# error estimate: 5th-order minus embedded 4th-order weights
_E1, _E3, _E4, _E5, _E6, _E7 = (71.0 / 57600.0, -71.0 / 16695.0, 71.0 / 1920.0, -17253.0 / 339200.0,
                                22.0 / 525.0, -1.0 / 40.0)
_D1, _D3, _D4, _D5, _D6, _D7 = (-12715105075.0 / 11282082432.0, 87487479700.0 / 32700410799.0,
                                -10690763975.0 / 1880347072.0, 701980252875.0 / 199316789632.0,
                                -1453857185.0 / 822651844.0, 69997945.0 / 29380423.0)


@njit(cache=True)
def _initial_step(sysp, fcode, fcoef, ncode, npar, tk, ck, t0, y0, f0, rtol, atol, h_max):
    """First step size (Hairer's heuristic, as scipy's ``select_initial_step`` for order 4)."""
    d = y0.shape[0]
    d0 = 0.0
    d1 = 0.0
    for i in range(d):
        sc = atol + abs(y0[i]) * rtol
        d0 += (y0[i] / sc) ** 2
        d1 += (f0[i] / sc) ** 2
    d0 = math.sqrt(d0 / d)
    d1 = math.sqrt(d1 / d)
    h0 = 1e-6 if (d0 < 1e-5 or d1 < 1e-5) else 0.01 * d0 / d1
    h0 = min(h0, h_max)
    y1 = y0 + h0 * f0
    f1 = np.empty(d)
    _deriv(sysp, fcode, fcoef, ncode, npar, tk, ck, t0 + h0, y1, f1)
    d2 = 0.0
    for i in range(d):
        sc = atol + abs(y0[i]) * rtol
        d2 += ((f1[i] - f0[i]) / sc) ** 2
    d2 = math.sqrt(d2 / d) / h0
    if d1 <= 1e-15 and d2 <= 1e-15:
        h1 = max(1e-6, h0 * 1e-3)
    else:
        h1 = (0.01 / max(d1, d2)) ** (1.0 / 5.0)
    return min(100.0 * h0, h1, h_max)


@njit(cache=True)
def _dopri_stages(sysp, fcode, fcoef, ncode, npar, tk, ck, y, f, t, h, t_new, yt, k2, k3, k4, k5, k6, yn, k7):
    """One Dormand-Prince 5(4) step of size ``h`` [s] from ``(t, y)`` with ``f = dy/dt`` there (FSAL).

    Writes the stages ``k2 .. k7`` and the 5th-order solution ``yn`` at ``t_new`` (``t + h``,
    or the end time exactly on the last step); six evaluations of the right-hand side.
    """
    d = y.shape[0]
    for i in range(d):
        yt[i] = y[i] + h * _A21 * f[i]
    _deriv(sysp, fcode, fcoef, ncode, npar, tk, ck, t + _C2 * h, yt, k2)
    for i in range(d):
        yt[i] = y[i] + h * (_A31 * f[i] + _A32 * k2[i])
    _deriv(sysp, fcode, fcoef, ncode, npar, tk, ck, t + _C3 * h, yt, k3)
    for i in range(d):
        yt[i] = y[i] + h * (_A41 * f[i] + _A42 * k2[i] + _A43 * k3[i])
    _deriv(sysp, fcode, fcoef, ncode, npar, tk, ck, t + _C4 * h, yt, k4)
    for i in range(d):
        yt[i] = y[i] + h * (_A51 * f[i] + _A52 * k2[i] + _A53 * k3[i] + _A54 * k4[i])
    _deriv(sysp, fcode, fcoef, ncode, npar, tk, ck, t + _C5 * h, yt, k5)
    for i in range(d):
        yt[i] = y[i] + h * (_A61 * f[i] + _A62 * k2[i] + _A63 * k3[i] + _A64 * k4[i] + _A65 * k5[i])
    _deriv(sysp, fcode, fcoef, ncode, npar, tk, ck, t_new, yt, k6)
    for i in range(d):
        yn[i] = y[i] + h * (_A71 * f[i] + _A73 * k3[i] + _A74 * k4[i] + _A75 * k5[i] + _A76 * k6[i])
    _deriv(sysp, fcode, fcoef, ncode, npar, tk, ck, t_new, yn, k7)


@njit(cache=True)
def _error_norm(h, y, yn, f, k3, k4, k5, k6, k7, rtol, atol):
    """RMS of the embedded error estimate over ``atol + rtol max(|y|, |yn|)`` (scipy RK45's norm)."""
    d = y.shape[0]
    err = 0.0
    for i in range(d):
        e = h * (_E1 * f[i] + _E3 * k3[i] + _E4 * k4[i] + _E5 * k5[i] + _E6 * k6[i] + _E7 * k7[i])
        sc = atol + rtol * max(abs(y[i]), abs(yn[i]))
        err += (e / sc) ** 2
    return math.sqrt(err / d)


@njit(cache=True)
def _dense_coefficients(h, y, yn, f, k3, k4, k5, k6, k7, r1, r2, r3, r4, r5):
    """Coefficients ``r1 .. r5`` of the step's 4th-order dense output (:func:`_dense_value`)."""
    for i in range(y.shape[0]):
        r1[i] = y[i]
        r2[i] = yn[i] - y[i]
        r3[i] = h * f[i] - r2[i]
        r4[i] = r2[i] - h * k7[i] - r3[i]
        r5[i] = h * (_D1 * f[i] + _D3 * k3[i] + _D4 * k4[i] + _D5 * k5[i] + _D6 * k6[i] + _D7 * k7[i])


@njit(cache=True)
def _dense_value(r1, r2, r3, r4, r5, i, th):
    """Component ``i`` of the dense output at the step fraction ``th`` in [0, 1]."""
    th1 = 1.0 - th
    return r1[i] + th * (r2[i] + th1 * (r3[i] + th * (r4[i] + th1 * r5[i])))


@njit(cache=True)
def _divergence_fraction(r1, r2, r3, r4, r5, x_max):
    """Step fraction where ``max(|x|, |x'|)`` of the dense output first exceeds ``x_max`` (60 bisections)."""
    a, b = 0.0, 1.0
    for _ in range(60):
        th = 0.5 * (a + b)
        big = False
        for i in range(2):
            if abs(_dense_value(r1, r2, r3, r4, r5, i, th)) > x_max:
                big = True
        if big:
            b = th
        else:
            a = th
    return b


@njit(cache=True)
def _write_dense_output(t, h, t_stop, eps_t, r1, r2, r3, r4, r5, t_out, y_out, j_out):
    """Dense output at the times ``t_out[j_out:]`` up to ``t_stop`` [s] into ``y_out``; the next index."""
    n_out = t_out.shape[0]
    while j_out < n_out and t_out[j_out] <= t_stop + eps_t:
        if t_out[j_out] > t_stop:  # within eps_t of the stop: the stop time's value
            th = (t_stop - t) / h
        else:
            th = (t_out[j_out] - t) / h
        for i in range(r1.shape[0]):  # the state's columns (y_out may be wider: Benettin's transient)
            y_out[j_out, i] = _dense_value(r1, r2, r3, r4, r5, i, th)
        j_out += 1
    return j_out


@njit(cache=True)
def _advance(sysp, fcode, fcoef, ncode, npar, tk, ck, y, f, t, t_end_s, h, rtol, atol, h_max, x_max,
             max_steps, t_out, y_out, j_out, stats):
    """Advance ``y`` (with ``f = dy/dt`` there, FSAL) from ``t`` to ``t_end_s`` in place.

    Writes the dense output at the times ``t_out[j_out:]`` that fall in ``(t, t_end_s]`` into
    ``y_out``; ``stats`` counts ``[nfev, accepted, rejected]``.

    Returns
    -------
    (t, h, j_out, status, t_stop)
        Reached time, next step size, next output index, status code, stop time
        (divergence time when ``status == STATUS_DIVERGENT``).
    """
    d = y.shape[0]
    k2, k3, k4, k5, k6, k7 = (np.empty(d), np.empty(d), np.empty(d), np.empty(d), np.empty(d),
                              np.empty(d))
    yt = np.empty(d)
    yn = np.empty(d)
    r1, r2, r3, r4, r5 = np.empty(d), np.empty(d), np.empty(d), np.empty(d), np.empty(d)
    rejected = False
    steps = 0
    # tolerance of "t reached t_end_s" [s]
    eps_t = 1e-13 * max(abs(t_end_s), 1.0)
    while t_end_s - t > eps_t:
        if steps >= max_steps:
            return t, h, j_out, STATUS_MAX_STEPS, t
        h = min(h, h_max)
        last = False
        if t + h >= t_end_s - eps_t:
            h = t_end_s - t
            last = True
        if h < 10.0 * np.finfo(np.float64).eps * abs(t):
            return t, h, j_out, STATUS_STEP_TOO_SMALL, t
        t_new = t_end_s if last else t + h
        _dopri_stages(sysp, fcode, fcoef, ncode, npar, tk, ck, y, f, t, h, t_new, yt, k2, k3, k4, k5, k6, yn, k7)
        stats[0] += 6
        err = _error_norm(h, y, yn, f, k3, k4, k5, k6, k7, rtol, atol)
        if not math.isfinite(err) or err > 1.0:
            h *= 0.2 if not math.isfinite(err) else max(0.2, 0.9 * err ** -0.2)
            rejected = True
            stats[2] += 1
            steps += 1
            continue
        # accepted: dense output of the step [t, t_new], cut where it first leaves |x|, |x'| <= x_max
        _dense_coefficients(h, y, yn, f, k3, k4, k5, k6, k7, r1, r2, r3, r4, r5)
        t_stop = t_new
        status = STATUS_OK
        if max(abs(yn[0]), abs(yn[1])) > x_max:
            t_stop = t + _divergence_fraction(r1, r2, r3, r4, r5, x_max) * h
            status = STATUS_DIVERGENT
        j_out = _write_dense_output(t, h, t_stop, eps_t, r1, r2, r3, r4, r5, t_out, y_out, j_out)
        for i in range(d):
            y[i] = yn[i]
        if status == STATUS_DIVERGENT:
            return t_new, h, j_out, status, t_stop
        for i in range(d):
            f[i] = k7[i]
        t = t_new
        stats[1] += 1
        steps += 1
        fac = 10.0 if err == 0.0 else min(10.0, 0.9 * err ** -0.2)
        if rejected:
            fac = min(1.0, fac)
        h *= fac
        rejected = False
    return t, h, j_out, STATUS_OK, t


@njit(cache=True)
def integrate(sysp, fcode, fcoef, ncode, npar, tk, ck, y0, t_out, rtol, atol, h_max, x_max, max_steps):
    """Integrate from ``(t_out[0], y0)`` to ``t_out[-1]``; the state at every time of ``t_out``.

    Parameters
    ----------
    sysp, fcode, fcoef, ncode, npar, tk, ck
        The system (module docstring).
    y0 : ndarray, shape (2,)
        ``(x, x')`` [m, m/s] at ``t_out[0]``.
    t_out : ndarray
        Increasing output times [s], at least 2.
    rtol, atol : float
        Error tolerances (scipy RK45 meaning).
    h_max : float
        Largest step [s].
    x_max : float
        Divergence threshold on ``max(|x|, |x'|)``.
    max_steps : int
        Step budget (accepted + rejected).

    Returns
    -------
    (y_out, n_done, status, t_stop, stats)
        ``y_out`` (len(t_out), 2): states at the output times, the first ``n_done`` rows
        valid; ``status`` (``STATUS_*``); ``t_stop`` [s] where the run stopped (the
        divergence time for ``STATUS_DIVERGENT``); ``stats = [nfev, accepted, rejected]``.
    """
    d = y0.shape[0]
    y = y0.copy()
    f = np.empty(d)
    stats = np.zeros(3, dtype=np.int64)
    y_out = np.full((t_out.shape[0], d), np.nan)
    t = t_out[0]
    _deriv(sysp, fcode, fcoef, ncode, npar, tk, ck, t, y, f)
    stats[0] += 1
    y_out[0, :] = y
    if max(abs(y[0]), abs(y[1])) > x_max:
        return y_out, 1, STATUS_DIVERGENT, t, stats
    h = _initial_step(sysp, fcode, fcoef, ncode, npar, tk, ck, t, y, f, rtol, atol, h_max)
    stats[0] += 1
    t, h, j, status, t_stop = _advance(sysp, fcode, fcoef, ncode, npar, tk, ck, y, f, t, t_out[-1], h, rtol,
                                       atol, h_max, x_max, max_steps, t_out, y_out, 1, stats)
    if status == STATUS_OK:
        t_stop = t
    return y_out, j, status, t_stop, stats


@njit(cache=True)
def benettin(sysp, fcode, fcoef, ncode, npar, tk, ck, y0, w0, t0, t_transient, dt_renorm, n_renorm, rtol,
             atol, max_steps, t_out, y_out):
    """Largest Lyapunov exponent [1/s] by Benettin's method on the variational equation.

    The state is integrated over ``t_transient`` from ``(t0, y0)``; then state and tangent
    vector (initial direction ``w0``, normalised) over ``n_renorm`` intervals of
    ``dt_renorm``, the tangent renormalised to 1 after each. The tangent vector enters the
    error control at unit scale (``atol`` absolute on it). The state is also written at the
    increasing times ``t_out`` (starting at ``t0``; rows of ``y_out``, shape (n, 4), first two
    columns), so that the run is the replay too; give empty arrays for none.

    Returns
    -------
    (log_stretch, status, stats, n_out)
        ``log_stretch[k] = ln |w(t_k)|`` of each interval (the exponent is their sum over
        ``n_renorm dt_renorm``; NaN from the first failed interval on); ``n_out`` rows of
        ``y_out`` written.
    """
    logs = np.full(n_renorm, np.nan)
    stats = np.zeros(3, dtype=np.int64)
    j = 0
    if t_out.shape[0] > 0:
        y_out[0, 0], y_out[0, 1] = y0[0], y0[1]
        j = 1
    y = y0.copy()
    f = np.empty(2)
    t = t0
    _deriv(sysp, fcode, fcoef, ncode, npar, tk, ck, t, y, f)
    h = _initial_step(sysp, fcode, fcoef, ncode, npar, tk, ck, t, y, f, rtol, atol, math.inf)
    stats[0] += 2
    x_max = math.inf
    if t_transient > 0.0:
        t, h, j, status, _ = _advance(sysp, fcode, fcoef, ncode, npar, tk, ck, y, f, t, t0 + t_transient, h,
                                      rtol, atol, math.inf, x_max, max_steps, t_out, y_out, j, stats)
        if status != STATUS_OK:
            return logs, status, stats, j
    z = np.empty(4)
    z[0], z[1] = y[0], y[1]
    nw = math.sqrt(w0[0] ** 2 + w0[1] ** 2)
    z[2], z[3] = w0[0] / nw, w0[1] / nw
    fz = np.empty(4)
    _deriv(sysp, fcode, fcoef, ncode, npar, tk, ck, t, z, fz)
    stats[0] += 1
    t_start = t
    for kk in range(n_renorm):
        t_next = t_start + (kk + 1) * dt_renorm
        t, h, j, status, _ = _advance(sysp, fcode, fcoef, ncode, npar, tk, ck, z, fz, t, t_next, h, rtol,
                                      atol, math.inf, x_max, max_steps, t_out, y_out, j, stats)
        if status != STATUS_OK:
            return logs, status, stats, j
        dn = math.sqrt(z[2] ** 2 + z[3] ** 2)
        if dn == 0.0 or not math.isfinite(dn):
            return logs, STATUS_STEP_TOO_SMALL, stats, j
        logs[kk] = math.log(dn)
        z[2] /= dn
        z[3] /= dn
        # the tangent part of f is linear in the tangent vector
        fz[2] /= dn
        fz[3] /= dn
    return logs, STATUS_OK, stats, j


def warm_up():
    """Compile (or load from numba's cache) the kernels of this module once; returns the wall time [s]."""
    import time

    from rotorbearing.kernels.friction import FAMILY_STRIBECK

    t0 = time.perf_counter()
    sysp = np.array([1.0, 0.1, 1.0, 0.5, 100.0, math.inf])
    fcoef = np.array([0.0, 10.0, 0.0, 0.3, 0.1, 2.0, 0.0])
    npar = np.array([1.0, 1.0, 0.1, 1.0, 0.0])
    tk = np.linspace(0.0, 1.0, 5)
    ck = np.ones((4, 4))
    t = np.linspace(0.0, 0.5, 3)
    integrate(sysp, FAMILY_STRIBECK, fcoef, NORMAL_SAMPLED_CUBIC, npar, tk, ck, np.zeros(2), t, 1e-6, 1e-9,
              math.inf, 1e6, 10000)
    benettin(sysp, FAMILY_STRIBECK, fcoef, NORMAL_SINE, npar, tk, ck, np.zeros(2), np.ones(2), 0.0, 0.1, 0.1, 2,
             1e-6, 1e-9, 10000, t, np.zeros((t.size, 4)))
    stave_signals(sysp, FAMILY_STRIBECK, fcoef, NORMAL_CONSTANT, npar, tk, ck, t, t, t)
    stave_acceleration(sysp, FAMILY_STRIBECK, fcoef, NORMAL_CONSTANT, npar, tk, ck, 0.0, 0.0, 0.0)
    normal_force(NORMAL_SAMPLED_LINEAR, npar, tk, ck, 0.0)
    normal_force_array(NORMAL_SAMPLED_LINEAR, npar, tk, ck, t)
    return time.perf_counter() - t0
