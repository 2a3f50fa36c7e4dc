"""Largest Lyapunov exponent of an ODE (Benettin) and of a sampled scalar series (Rosenstein).

Both return the exponent in [1/s] (1 / unit of the time variable) and a
history dict that shows how the estimate converged, so that a caller can judge
the accuracy (the running estimate of Benettin's method settles like
``O(1 / t)`` plus a fluctuation of the local stretching rates).
"""

from __future__ import annotations

import numpy as np
from scipy.integrate import solve_ivp
from scipy.spatial import cKDTree

from rotorbearing._validation import ParameterError, check_array, check_int, check_real

__all__ = ["largest_lyapunov_ode", "largest_lyapunov_series", "delay_embedding"]


def _integrate(fun, t0, t1, z0, rtol, atol, method):
    sol = solve_ivp(fun, (t0, t1), z0, method=method, rtol=rtol, atol=atol)
    if sol.status != 0 or not np.all(np.isfinite(sol.y[:, -1])):
        return None, sol.message
    return sol.y[:, -1], sol.message


def largest_lyapunov_ode(
    rhs, y0, t_transient, t_total, dt_renorm, jac=None, d0=1e-8, rtol=1e-9, atol=1e-12, t0=0.0, method="DOP853", seed=0
):
    """Largest Lyapunov exponent of ``y' = rhs(t, y)`` by Benettin's renormalisation method.

    Parameters
    ----------
    rhs : callable
        ``rhs(t, y) -> dy/dt`` (array of shape (m,)).
    y0 : array_like, shape (m,)
        Initial state.
    t_transient : float
        Time [s] integrated first and discarded (to reach the attractor).
    t_total : float
        Averaging time [s] after the transient (> 0).
    dt_renorm : float
        Renormalisation interval [s]; one forcing period, or ~1/lambda, is a good choice.
        The perturbation must stay small over it: ``d0 exp(lambda dt_renorm) << 1``.
    jac : callable or None
        ``jac(t, y) -> (m, m)`` Jacobian. Given: the tangent vector follows the variational
        equation ``v' = J v`` (exact linearisation). None: a second trajectory at distance
        ``d0`` is followed, with the separation integrated as its own state, ``delta' =
        rhs(t, y + delta) - rhs(t, y)``, so the error control sees it at its own scale.
    d0 : float
        Initial and renormalised separation (two-trajectory method only).
    rtol, atol, method : float, float, str
        solve_ivp tolerances and method.
    t0 : float
        Initial time [s] (matters for forced systems: phase of the forcing).
    seed : int
        Seed of the random initial perturbation direction.

    Returns
    -------
    lambda_max : float
        Largest exponent [1/s]; NaN if the integration failed or diverged.
    history : dict
        ``t`` [s] (time since the end of the transient at each renormalisation),
        ``lambda_running`` [1/s] (running estimate at those times), ``log_stretch``
        [-] (log growth in each interval), ``n_renorm``, ``method``
        (``"variational"`` or ``"two-trajectory"``), ``message`` (``"ok"``, a failure,
        or a warning that the separation exceeded 1e-3 within one interval),
        ``spread_last_half`` [1/s] (max - min of the running estimate over the second
        half: a convergence indicator).

    Notes
    -----
    ``lambda = (1 / (N dt)) sum_k ln(|d_k| / d0)`` with the separation (or
    tangent vector) rescaled to ``d0`` after each interval ``dt`` (Benettin,
    Galgani, Giorgilli & Strelcyn, Meccanica 15 (1980) 9).

    Examples
    --------
    >>> lam, _ = largest_lyapunov_ode(lambda t, y: [-y[0]], [1.0], 0.0, 5.0, 1.0)
    >>> round(lam, 6)
    -1.0
    """
    y = check_array("y0", y0)
    t_transient = check_real("t_transient_s", t_transient, lo=0.0)
    t_total = check_real("t_total_s", t_total, lo=0.0, lo_open=True)
    dt_renorm = check_real("dt_renorm_s", dt_renorm, lo=0.0, lo_open=True, hi=t_total)
    d0 = check_real("d0", d0, lo=0.0, lo_open=True)
    t = check_real("t0_s", t0)
    n_renorm = max(1, int(round(t_total / dt_renorm)))
    hist = _empty_history("variational" if jac is not None else "two-trajectory")

    def f(tt, yy):
        return np.asarray(rhs(tt, yy), dtype=float)

    ivp = (rtol, atol, method)
    if t_transient > 0.0:
        y, msg = _integrate(f, t, t + t_transient, y, *ivp)
        if y is None:
            hist["message"] = f"transient integration failed: {msg}"
            return float("nan"), hist
        t += t_transient
    aug, scale = _tangent_system(f, jac, y.size, d0)
    z = np.concatenate((y, scale * _unit_direction(seed, y.size)))
    logs, hist["message"] = _renormalised_stretches(aug, t, z, y.size, scale, dt_renorm, n_renorm, ivp)
    return _benettin_estimate(hist, logs, dt_renorm, n_renorm, jac is None, d0)


def _empty_history(method):
    """History of a Benettin run before any interval (see `largest_lyapunov_ode`)."""
    return {
        "t": np.empty(0),
        "lambda_running": np.empty(0),
        "log_stretch": np.empty(0),
        "n_renorm": 0,
        "method": method,
        "message": "",
        "spread_last_half": float("nan"),
    }


def _unit_direction(seed, m):
    """Random unit vector of length ``m`` from ``numpy.random.default_rng(seed)``."""
    v = np.random.default_rng(seed).standard_normal(m)
    v /= np.linalg.norm(v)
    return v


def _tangent_system(f, jac, m, d0):
    """Right-hand side of the state augmented by its tangent vector or separation, and its scale.

    With ``jac``: ``v' = J(t, y) v`` and scale 1; without: ``delta' = f(t, y +
    delta) - f(t, y)`` and scale ``d0`` [state units].
    """
    if jac is not None:
        def aug(tt, z):
            yy = z[:m]
            vv = z[m:]
            return np.concatenate((f(tt, yy), np.asarray(jac(tt, yy), dtype=float) @ vv))

        return aug, 1.0

    def aug(tt, z):
        yy = z[:m]
        fy = f(tt, yy)
        return np.concatenate((fy, f(tt, yy + z[m:]) - fy))

    return aug, d0


def _renormalised_stretches(aug, t, z, m, scale, dt_renorm, n_renorm, ivp):
    """Log growth of the tangent part over each of ``n_renorm`` intervals ``dt_renorm`` [s].

    The tangent part is rescaled to ``scale`` after each interval. Returns the
    logs of the intervals done (fewer than ``n_renorm`` on a failure) and a
    message ("" when all were done).
    """
    rtol, atol, method = ivp
    logs = np.empty(n_renorm)
    for k in range(n_renorm):
        z_new, msg = _integrate(aug, t, t + dt_renorm, z, rtol, atol, method)
        if z_new is None:
            return logs[:k], f"integration failed or diverged at t = {t:g} s: {msg}"
        t += dt_renorm
        dn = float(np.linalg.norm(z_new[m:]))
        if dn == 0.0 or not np.isfinite(dn):
            return logs[:k], f"separation became {dn} at t = {t:g} s"
        logs[k] = np.log(dn / scale)
        z = np.concatenate((z_new[:m], z_new[m:] * (scale / dn)))
    return logs, ""


def _benettin_estimate(hist, logs, dt_renorm, n_renorm, two_trajectory, d0):
    """Running estimate ``cumsum(logs) / t`` [1/s], its last value and the filled history."""
    n_done = logs.size
    times = dt_renorm * np.arange(1, n_done + 1)
    running = np.cumsum(logs) / times if n_done else np.empty(0)
    hist.update(t=times, lambda_running=running, log_stretch=logs, n_renorm=n_done)
    if n_done < n_renorm:
        return float("nan"), hist
    if two_trajectory and n_done and np.max(logs) > np.log(1e-3 / d0):
        hist["message"] = (
            f"separation grew to {d0 * np.exp(np.max(logs)):.3g} within one interval: "
            "the linear regime may be left; reduce dt_renorm or d0"
        )
    half = running[n_done // 2 :]
    hist["spread_last_half"] = float(np.ptp(half)) if half.size else float("nan")
    hist["message"] = hist["message"] or "ok"
    return float(running[-1]), hist


def delay_embedding(x, emb_dim, lag):
    """Delay vectors ``[x_i, x_{i+lag}, ..., x_{i+(emb_dim-1) lag}]``, shape (n - (emb_dim-1) lag, emb_dim)."""
    x = check_array("x", x, min_len=2)
    emb_dim = check_int("emb_dim", emb_dim, lo=1)
    lag = check_int("lag", lag, lo=1)
    n = x.size - (emb_dim - 1) * lag
    if n < 2:
        raise ParameterError(f"series of {x.size} samples too short for emb_dim = {emb_dim}, lag = {lag}")
    idx = np.arange(n)[:, None] + lag * np.arange(emb_dim)[None, :]
    return x[idx]


def _default_lag(x):
    xc = x - x.mean()
    nfft = 1 << int(np.ceil(np.log2(2 * x.size)))
    spec = np.fft.rfft(xc, nfft)
    acf = np.fft.irfft(np.abs(spec) ** 2, nfft)[: x.size]
    if acf[0] <= 0.0:
        return 1
    acf /= acf[0]
    below = np.flatnonzero(acf < 1.0 - 1.0 / np.e)
    return int(below[0]) if below.size else 1


def _mean_period_samples(x):
    xc = x - x.mean()
    p = np.abs(np.fft.rfft(xc)) ** 2
    f = np.fft.rfftfreq(x.size)
    if p[1:].sum() <= 0.0:
        return x.size
    f_mean = float(np.sum(f[1:] * p[1:]) / np.sum(p[1:]))
    return int(np.ceil(1.0 / f_mean))


def largest_lyapunov_series(
    x, dt, emb_dim=5, lag=None, min_tsep=None, traj_len=None, fit_range_s=None, max_points=6000
):
    """Largest Lyapunov exponent [1/s] of a scalar series by Rosenstein's method.

    Parameters
    ----------
    x : array_like, shape (n,)
        Uniformly sampled scalar observable.
    dt : float
        Sampling interval [s].
    emb_dim : int
        Embedding dimension (``> 2 D`` of the attractor; 5 suits Lorenz).
    lag : int or None
        Delay in samples; default: the first lag at which the autocorrelation
        falls below ``1 - 1/e`` (Rosenstein et al. 1993).
    min_tsep : int or None
        Temporal separation [samples] below which points are not accepted as
        neighbours; default one mean period (``1 / mean spectral frequency``).
    traj_len : int or None
        Number of steps the neighbour pairs are followed; default
        ``4 * min_tsep`` (capped at a quarter of the series).
    fit_range_s : (float, float) or None
        Time range [s] of the straight-line fit of the mean log divergence;
        default: from where the curve has risen by 10 % to where it has risen by
        60 % of its total rise (the linear stretch before saturation).
    max_points : int
        At most this many reference points (evenly spaced) are used.

    Returns
    -------
    lambda_max : float
        Slope of the fit [1/s].
    info : dict
        ``t`` [s] and ``mean_log_divergence`` [-] (the Rosenstein curve),
        ``fit_range_s``, ``lag``, ``emb_dim``, ``min_tsep``, ``traj_len``.

    Notes
    -----
    ``y(k) = < ln |X_{i+k} - X_{j(i)+k}| >_i`` with ``j(i)`` the nearest
    neighbour of ``X_i`` outside ``|i - j| <= min_tsep``; ``lambda = dy / (k dt)``
    (Rosenstein, Collins & De Luca, Physica D 65 (1993) 117). The method
    needs a long, densely sampled record (many mean periods) and tends to
    read 5-15 % below Benettin's value.
    """
    x = check_array("x", x, min_len=50)
    dt = check_real("dt_s", dt, lo=0.0, lo_open=True)
    lag = _default_lag(x) if lag is None else check_int("lag", lag, lo=1)
    min_tsep = _mean_period_samples(x) if min_tsep is None else check_int("min_tsep", min_tsep, lo=0)
    X = delay_embedding(x, emb_dim, lag)
    n_vec = X.shape[0]
    if traj_len is None:
        traj_len = min(4 * max(min_tsep, 1), n_vec // 4)
    traj_len = check_int("traj_len", traj_len, lo=2, hi=max(2, n_vec // 2))
    n_ref = n_vec - traj_len
    if n_ref <= 2 * min_tsep + 2:
        raise ParameterError(
            f"series too short: {n_vec} embedded points for traj_len = {traj_len}, min_tsep = {min_tsep}"
        )
    ref, j = _nearest_far_neighbours(X[:n_ref], min_tsep, check_int("max_points", max_points, lo=10))
    mean_log = _mean_log_divergence(X, ref, j, traj_len)
    tt = np.arange(traj_len) * dt
    if fit_range_s is None:
        fit = _default_fit_range(tt, mean_log)
    else:
        fit = (check_real("fit_range_s[0]", fit_range_s[0], lo=0.0), check_real("fit_range_s[1]", fit_range_s[1]))
    sel = (tt >= fit[0]) & (tt <= fit[1]) & np.isfinite(mean_log)
    if sel.sum() < 2:
        raise ParameterError(f"fit_range_s = {fit} holds fewer than 2 points of the divergence curve")
    lam = float(np.polyfit(tt[sel], mean_log[sel], 1)[0])
    info = {
        "t": tt,
        "mean_log_divergence": mean_log,
        "fit_range_s": (float(fit[0]), float(fit[1])),
        "lag": int(lag),
        "emb_dim": int(emb_dim),
        "min_tsep": int(min_tsep),
        "traj_len": int(traj_len),
    }
    return lam, info


def _nearest_far_neighbours(base, min_tsep, max_points):
    """Reference indices and, for each, its nearest neighbour farther than ``min_tsep`` samples in time.

    At most about ``max_points`` evenly spaced reference points; those without
    such a neighbour among the ``2 min_tsep + 2`` nearest are dropped.
    """
    n_ref = base.shape[0]
    tree = cKDTree(base)
    step = max(1, n_ref // max_points)
    ref = np.arange(0, n_ref, step)
    k = min(n_ref, 2 * min_tsep + 2)
    dist, nb = tree.query(base[ref], k=k)
    if nb.ndim == 1:
        nb, dist = nb[:, None], dist[:, None]
    far = np.abs(nb - ref[:, None]) > min_tsep
    far &= dist > 0.0
    has = far.any(axis=1)
    first = np.argmax(far, axis=1)
    return ref[has], nb[has, first[has]]


def _mean_log_divergence(X, ref, j, traj_len):
    """``y(k) = < ln |X_{ref+k} - X_{j+k}| >`` [-] for ``k < traj_len`` (NaN where no pair is finite)."""
    steps = np.arange(traj_len)
    mean_log = np.empty(traj_len)
    for s0 in range(0, traj_len, 64):
        ss = steps[s0 : s0 + 64]
        d = np.linalg.norm(X[ref[:, None] + ss[None, :]] - X[j[:, None] + ss[None, :]], axis=2)
        with np.errstate(divide="ignore"):
            ld = np.log(d)
        ok = np.isfinite(ld)
        cnt = ok.sum(axis=0)
        tot = np.where(ok, ld, 0.0).sum(axis=0)
        mean_log[s0 : s0 + 64] = np.where(cnt > 0, tot / np.maximum(cnt, 1), np.nan)
    return mean_log


def _default_fit_range(tt, mean_log):
    """Times [s] where the divergence curve has risen by 10 % and by 60 % of its total rise."""
    y0 = mean_log[0]
    rise = np.nanmax(mean_log) - y0
    i_max = int(np.nanargmax(mean_log))
    seg = mean_log[: i_max + 1]
    i0 = int(np.argmax(seg >= y0 + 0.1 * rise))
    i1 = int(np.argmax(seg >= y0 + 0.6 * rise))
    if i1 - i0 < 3:
        i0, i1 = 0, max(3, i_max)
    return (tt[i0], tt[i1])
