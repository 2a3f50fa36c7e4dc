"""Poincare sets: stroboscopic samples, section crossings, and a description of a point set.

Two kinds of input are supported:

* a solution with dense output (``solve_ivp(..., dense_output=True)``, its
  ``.sol``, or any callable ``y(t)``): :func:`stroboscopic`, and
  :func:`section_event` for exact crossings found by the integrator;
* sampled arrays ``(t, Y)`` (e.g. a multibody signal): :func:`stroboscopic_sampled`
  and :func:`section_crossings`, which interpolate between samples.

:func:`poincare_structure` then tells how many distinct points a set has
(period-k), whether it lies on a closed curve (quasi-periodic), its correlation
dimension and its spread.
"""

from __future__ import annotations

import numpy as np
from scipy.interpolate import CubicSpline
from scipy.spatial import ConvexHull, QhullError, cKDTree
from scipy.spatial.distance import pdist

from rotorbearing._validation import ParameterError, check_array, check_choice, check_int, check_real

__all__ = [
    "stroboscopic",
    "stroboscopic_sampled",
    "section_crossings",
    "section_event",
    "correlation_dimension",
    "poincare_structure",
]


def _as_2d(name, Y, n_t=None):
    Y = np.asarray(Y, dtype=float)
    if Y.ndim == 1:
        Y = Y[:, None]
    if Y.ndim != 2:
        raise ParameterError(f"{name} must be 1-D or 2-D (time along the first axis), got shape {Y.shape}")
    if n_t is not None and Y.shape[0] != n_t:
        raise ParameterError(f"{name} has {Y.shape[0]} rows but t has {n_t} samples")
    if not np.all(np.isfinite(Y)):
        raise ParameterError(f"{name} contains NaN or infinite values")
    return Y


def _check_time(t):
    t = check_array("t", t, min_len=2)
    if np.any(np.diff(t) <= 0.0):
        raise ParameterError("t must be strictly increasing")
    return t


def stroboscopic(sol_or_callable, t0, period, n, skip=0):
    """Sample a continuous solution at ``t_k = t0 + (skip + k) * period``, ``k = 0..n-1``.

    Parameters
    ----------
    sol_or_callable : OdeResult, OdeSolution or callable
        A ``solve_ivp`` result computed with ``dense_output=True``, its ``.sol``,
        or any ``y(t)`` accepting an array of times and returning shape
        ``(m, len(t))`` (the OdeSolution convention) or ``(len(t),)`` for a
        scalar signal.
    t0 : float
        Phase of the section [s] (e.g. 0 for the phase of the forcing).
    period : float
        Sampling period [s] (the forcing period), > 0.
    n : int
        Number of points, >= 1.
    skip : int
        Number of initial periods to drop (transient).

    Returns
    -------
    t_k : ndarray, shape (n,)
        Sampling times [s].
    points : ndarray, shape (n, m)
        State at the sampling times (one row per point).

    Raises
    ------
    ParameterError
        If a sampling time lies outside the solution's time span (when known).
    """
    t0 = check_real("t0_s", t0)
    period = check_real("period_s", period, lo=0.0, lo_open=True)
    n = check_int("n", n, lo=1)
    skip = check_int("skip", skip, lo=0)
    tk = t0 + (skip + np.arange(n)) * period
    fun = sol_or_callable
    if hasattr(fun, "sol"):
        if fun.sol is None:
            raise ParameterError("the solve_ivp result has no dense output; call solve_ivp(..., dense_output=True)")
        fun = fun.sol
    if hasattr(fun, "t_min") and hasattr(fun, "t_max"):
        lo, hi = min(fun.t_min, fun.t_max), max(fun.t_min, fun.t_max)
        slack = 1e-9 * max(abs(lo), abs(hi), period)
        if tk[0] < lo - slack or tk[-1] > hi + slack:
            raise ParameterError(
                f"sampling times {tk[0]:g}..{tk[-1]:g} s lie outside the solution span {lo:g}..{hi:g} s"
            )
        tk_eval = np.clip(tk, lo, hi)
    else:
        tk_eval = tk
    if not callable(fun):
        raise ParameterError(f"sol_or_callable must be a solve_ivp result or a callable, got {type(fun).__name__}")
    y = np.asarray(fun(tk_eval), dtype=float)
    if y.ndim == 1 and y.size == n:
        points = y[:, None]
    elif y.ndim == 2 and y.shape[1] == n:
        points = y.T
    else:
        raise ParameterError(
            f"y(t) for {n} times returned shape {y.shape}; expected (m, {n}) (OdeSolution convention) or ({n},)"
        )
    return tk, np.ascontiguousarray(points)


def stroboscopic_sampled(t, Y, t0, period, n=None, skip=0, kind="cubic"):
    """Stroboscopic samples of a sampled signal, by interpolation between samples.

    Parameters
    ----------
    t : array_like, shape (N,)
        Increasing sample times [s] (need not be uniform).
    Y : array_like, shape (N,) or (N, m)
        Samples (time along the first axis).
    t0, period : float
        Section phase [s] and period [s].
    n : int or None
        Number of points; ``None`` = every sampling time inside ``[t[0], t[-1]]``.
    skip : int
        Periods to drop at the start.
    kind : {"cubic", "linear"}
        ``"cubic"``: not-a-knot cubic spline through the samples (error
        ``O(h^4)`` for a step ``h``); ``"linear"``: straight lines (``O(h^2)``).

    Returns
    -------
    t_k : ndarray, shape (n,)
    points : ndarray, shape (n, m)
    """
    t = _check_time(t)
    Y = _as_2d("Y", Y, t.size)
    t0 = check_real("t0_s", t0)
    period = check_real("period_s", period, lo=0.0, lo_open=True)
    skip = check_int("skip", skip, lo=0)
    check_choice("kind", kind, ("cubic", "linear"))
    # first section time at or after t[0] with phase t0, then skip periods
    k_first = int(np.ceil((t[0] - t0) / period - 1e-9)) + skip
    k_last = int(np.floor((t[-1] - t0) / period + 1e-9))
    n_avail = k_last - k_first + 1
    if n is None:
        n = n_avail
    n = check_int("n", n, lo=1)
    if n > n_avail:
        raise ParameterError(f"n = {n} stroboscopic points requested but only {max(n_avail, 0)} fit in the record")
    tk = t0 + (k_first + np.arange(n)) * period
    tk = np.clip(tk, t[0], t[-1])
    if kind == "cubic":
        points = CubicSpline(t, Y, axis=0)(tk)
    else:
        points = np.column_stack([np.interp(tk, t, Y[:, j]) for j in range(Y.shape[1])])
    return tk, points


def section_crossings(t, Y, index, value=0.0, direction=+1, kind="cubic"):
    """Times and states where component ``index`` of sampled data crosses ``value``.

    Parameters
    ----------
    t : array_like, shape (N,)
        Increasing sample times [s].
    Y : array_like, shape (N,) or (N, m)
        Samples.
    index : int
        Column of ``Y`` that defines the section ``Y[:, index] = value``.
    value : float
        Section level.
    direction : {+1, -1, 0}
        +1: upward crossings only; -1: downward only; 0: both.
    kind : {"cubic", "linear"}
        ``"cubic"`` (default): the crossing is the exact root of a not-a-knot
        cubic spline through all samples of the section component, and the
        state is the spline of every column there (error ``O(h^4)``).
        ``"linear"``: the root of the straight line between the two bracketing
        samples, and the state linearly interpolated (error ``O(h^2)``:
        crossing time error <= ``h^2 max|g''| / (8 |g'|)``).

    Returns
    -------
    t_cross : ndarray, shape (k,)
        Crossing times [s], increasing.
    Y_cross : ndarray, shape (k, m)
        Interpolated states at the crossings.
    """
    t = _check_time(t)
    Y = _as_2d("Y", Y, t.size)
    index = check_int("index", index, lo=-Y.shape[1], hi=Y.shape[1] - 1)
    value = check_real("value", value)
    check_choice("direction", direction, (-1, 0, 1))
    check_choice("kind", kind, ("cubic", "linear"))
    g = Y[:, index] - value
    if kind == "linear":
        s0, s1 = g[:-1], g[1:]
        if direction > 0:
            hit = (s0 < 0.0) & (s1 >= 0.0)
        elif direction < 0:
            hit = (s0 > 0.0) & (s1 <= 0.0)
        else:
            hit = ((s0 < 0.0) & (s1 >= 0.0)) | ((s0 > 0.0) & (s1 <= 0.0))
        i = np.flatnonzero(hit)
        frac = s0[i] / (s0[i] - s1[i])
        tc = t[i] + frac * (t[i + 1] - t[i])
        Yc = Y[i] + frac[:, None] * (Y[i + 1] - Y[i])
        return tc, Yc
    spline = CubicSpline(t, g)
    roots = np.asarray(spline.roots(extrapolate=False), dtype=float)
    roots = roots[np.isfinite(roots)]
    if roots.size:
        roots = np.unique(roots)
        # drop duplicates returned at knots shared by two pieces
        keep = np.concatenate(([True], np.diff(roots) > 1e-12 * max(1.0, abs(t[-1]))))
        roots = roots[keep]
    roots = roots[roots > t[0]]  # a zero on the first sample cannot be told to be a crossing
    slope = spline(roots, 1)
    if direction > 0:
        roots = roots[slope > 0.0]
    elif direction < 0:
        roots = roots[slope < 0.0]
    else:
        roots = roots[slope != 0.0]
    if roots.size == 0:
        return roots, np.empty((0, Y.shape[1]))
    Yc = CubicSpline(t, Y, axis=0)(roots)
    Yc[:, index] = value
    return roots, Yc


def section_event(index, value=0.0, direction=+1, terminal=False):
    """Event function for ``solve_ivp(events=...)`` marking ``y[index] = value`` crossings.

    Parameters
    ----------
    index : int
        State component that defines the section.
    value : float
        Section level.
    direction : {+1, -1, 0}
        +1 upward, -1 downward, 0 both (scipy's convention).
    terminal : bool or int
        Passed to scipy (stop after this many crossings if an int).

    Returns
    -------
    callable
        ``event(t, y) = y[index] - value`` with ``.direction`` and ``.terminal``
        set; ``solve_ivp`` then locates crossings to the solver's dense-output
        accuracy and returns them in ``sol.t_events`` / ``sol.y_events``.
    """
    index = check_int("index", index)
    value = check_real("value", value)
    check_choice("direction", direction, (-1, 0, 1))

    def event(t, y):
        return y[index] - value

    event.direction = float(direction)
    event.terminal = terminal
    return event


def correlation_dimension(points, max_points=1500, c_range=None, seed=0):
    """Grassberger-Procaccia correlation dimension of a point set (simple estimate).

    Parameters
    ----------
    points : array_like, shape (n,) or (n, d)
        The point set.
    max_points : int
        At most this many points (a seeded random subset) enter the pair count.
    c_range : (float, float) or None
        Range of the correlation sum ``C(r)`` over which the slope of
        ``log C`` versus ``log r`` is fitted; default ``(max(10/n_pairs, 2/n), 0.1)``
        -- above the scale of the nearest-neighbour spacing and below the
        size of the set.
    seed : int
        Seed of the subset choice.

    Returns
    -------
    float
        Fitted slope ``d log C / d log r``; ``0.0`` when all pairs are (nearly)
        coincident at the fit scale, NaN when the set has too few points for the
        default scaling range (fewer than about 21).

    Notes
    -----
    ``C(r) = 2 / (n (n - 1)) #{i < j : |x_i - x_j| < r}`` (Grassberger &
    Procaccia, Physica D 9 (1983) 189). A finite set of ~10^3 points gives the
    dimension to about +-0.1 for a smooth curve (1) or a surface (2).
    """
    P = _as_2d("points", points)
    n = P.shape[0]
    if n < 10:
        return float("nan")
    if n > max_points:
        rng = np.random.default_rng(seed)
        P = P[rng.choice(n, max_points, replace=False)]
        n = max_points
    d = np.sort(pdist(P))
    n_pairs = d.size
    c_lo, c_hi = (max(10.0 / n_pairs, 2.0 / n), 0.1) if c_range is None else c_range
    if c_range is None and c_lo >= c_hi:
        return float("nan")  # too few points (n <= 20) for a scaling range below 10 % of the pairs
    if not 0.0 < c_lo < c_hi <= 1.0:
        raise ParameterError(f"c_range = ({c_lo:g}, {c_hi:g}) must satisfy 0 < lo < hi <= 1")
    scale = d[-1]
    r_lo = d[min(n_pairs - 1, int(np.ceil(c_lo * n_pairs)))]
    r_hi = d[min(n_pairs - 1, int(np.ceil(c_hi * n_pairs)))]
    if scale == 0.0 or r_hi <= 1e-9 * scale:
        return 0.0
    if r_lo <= 1e-12 * scale:
        r_lo = d[np.searchsorted(d, 1e-12 * scale, side="right")]
    if r_hi / r_lo < 1.5:
        return 0.0
    r = np.geomspace(r_lo, r_hi, 12)
    c = np.searchsorted(d, r, side="left") / n_pairs
    ok = c > 0
    slope = np.polyfit(np.log(r[ok]), np.log(c[ok]), 1)[0]
    return float(slope)


def _clusters(P, tol):
    """Leader clustering: each still-unassigned point in order takes all unassigned points within ``tol``.

    Unlike single linkage this does not chain a dense curve into one cluster, so the
    count is the number of distinct points at resolution ``tol``.
    """
    tree = cKDTree(P)
    n = P.shape[0]
    labels = np.full(n, -1)
    n_comp = 0
    for i in range(n):
        if labels[i] >= 0:
            continue
        near = np.asarray(tree.query_ball_point(P[i], tol), dtype=int)
        near = near[labels[near] < 0]
        labels[near] = n_comp
        labels[i] = n_comp
        n_comp += 1
    return n_comp, labels


def _recurrence_period(P, tol, max_period):
    n = P.shape[0]
    for p in range(1, min(max_period, n - 1) + 1):
        if n < 2 * p:
            break
        if np.max(np.linalg.norm(P[p:] - P[:-p], axis=1)) <= tol:
            return p
    return None


def _closed_curve_metrics(P, scale):
    """Roughness of the angle-sorted polygon and local straightness of a 2-D projection."""
    Q = P - P.mean(axis=0)
    if Q.shape[1] > 2:
        _, _, vt = np.linalg.svd(Q, full_matrices=False)
        Q = Q @ vt[:2].T
    elif Q.shape[1] == 1:
        return float("inf"), float("nan")
    n = Q.shape[0]
    ang = np.arctan2(Q[:, 1], Q[:, 0])
    ring = Q[np.argsort(ang)]
    perim = float(np.sum(np.linalg.norm(np.diff(np.vstack([ring, ring[:1]]), axis=0), axis=1)))
    try:
        hull = ConvexHull(Q)
        hull_perim = float(np.sum(np.linalg.norm(np.diff(np.vstack([Q[hull.vertices], Q[hull.vertices[:1]]]), axis=0), axis=1)))
    except (QhullError, ValueError):
        hull_perim = 0.0
    roughness = perim / hull_perim if hull_perim > 1e-12 * scale else float("inf")
    # local straightness: ratio of the two singular values of each point's neighbourhood
    k = min(8, n - 1)
    _, nb = cKDTree(Q).query(Q, k=k + 1)
    loc = Q[nb] - Q[nb].mean(axis=1, keepdims=True)
    sv = np.linalg.svd(loc, compute_uv=False)
    thickness = float(np.median(sv[:, 1] / np.maximum(sv[:, 0], 1e-300)))
    return roughness, thickness


def _set_resolution(P, tol, rel_tol):
    """Extent, scale and point-identity distance ``tol`` of a point set (see :func:`poincare_structure`)."""
    extent = float(np.max(np.ptp(P, axis=0))) if P.shape[0] > 1 else 0.0
    rms_norm = float(np.sqrt(np.mean(np.sum(P**2, axis=1))))
    scale = max(extent, rms_norm)
    if tol is None:
        rel_tol = check_real("rel_tol", rel_tol, lo=0.0, lo_open=True)
        tol = rel_tol * scale if scale > 0.0 else 1e-300
    else:
        tol = check_real("tol", tol, lo=0.0, lo_open=True)
    return extent, scale, tol


def poincare_structure(points, tol=None, rel_tol=1e-3, max_period=16, min_points_curve=20):
    """Describe a Poincare point set: period-k, closed curve, dimension and spread.

    Parameters
    ----------
    points : array_like, shape (n,) or (n, d)
        Successive Poincare points (order matters for the period detection).
    tol : float or None
        Distance below which two points are the same; default
        ``rel_tol * scale`` with ``scale = max(extent, rms norm of the points)``,
        ``extent`` the largest coordinate range of the set (so a set collapsed
        onto one point away from the origin is measured against its position).
    rel_tol : float
        Relative tolerance used when ``tol`` is None.
    max_period : int
        Largest period looked for.
    min_points_curve : int
        Fewest points for the closed-curve test.

    Returns
    -------
    dict
        ``n_points``; ``scale``; ``tol``; ``n_clusters`` (number of distinct
        points at resolution ``tol``, leader clustering in sequence order); ``period`` (smallest ``p <=
        max_period`` with ``|P[k+p] - P[k]| <= tol`` for all ``k``, else None);
        ``closed_curve`` (bool) with ``curve_roughness`` (perimeter of the
        polygon through the points sorted by angle around the centroid in the
        plane of the two main principal axes, divided by the convex-hull
        perimeter: ~1 for a convex closed curve, >> 1 for a cloud) and
        ``curve_thickness`` (median ratio of the 2nd to 1st singular value of
        each point's 8 nearest neighbours: ~0 on a curve, ~1 in a 2-D cloud);
        ``correlation_dimension``; ``spread`` (rms distance from the centroid);
        ``extent``; ``centroid``.

    Notes
    -----
    ``closed_curve`` is True when the set has at least ``min_points_curve``
    distinct clusters and either ``curve_roughness < 1.5`` (a star-shaped
    curve, as for an invariant circle of a quasi-periodic response) or
    ``curve_thickness < 0.1`` and the correlation dimension lies within
    [0.8, 1.25] (a curve that is not star-shaped around its centroid). A chaotic
    set can also be nearly one-dimensional (a Lorenz section has dimension
    ~1.05), so use a Lyapunov exponent or the 0-1 test to separate chaos from
    quasi-periodicity; this dict only describes the geometry.
    """
    P = _as_2d("points", points)
    n, d = P.shape
    centroid = P.mean(axis=0)
    extent, scale, tol = _set_resolution(P, tol, rel_tol)
    max_period = check_int("max_period", max_period, lo=1)
    n_clusters, _ = _clusters(P, tol)
    period = _recurrence_period(P, tol, max_period) if n >= 2 else None
    spread = float(np.sqrt(np.mean(np.sum((P - centroid) ** 2, axis=1))))
    out = {
        "n_points": int(n),
        "scale": float(scale),
        "tol": float(tol),
        "n_clusters": int(n_clusters),
        "period": period,
        "spread": spread,
        "extent": extent,
        "centroid": centroid.tolist(),
        "correlation_dimension": float("nan"),
        "curve_roughness": float("nan"),
        "curve_thickness": float("nan"),
        "closed_curve": False,
    }
    if n_clusters >= min_points_curve and n >= min_points_curve:
        cd = correlation_dimension(P)
        rough, thick = _closed_curve_metrics(P, scale) if d >= 2 else (float("inf"), float("nan"))
        out["correlation_dimension"] = cd
        out["curve_roughness"] = float(rough)
        out["curve_thickness"] = thick
        star = rough < 1.5
        thin = bool(np.isfinite(thick) and thick < 0.1 and 0.8 <= cd <= 1.25)
        out["closed_curve"] = bool(star or thin)
    return out
