"""Compiled friction-law kernel: every law of :mod:`rotorbearing.friction` evaluated in one place.

A law is reduced to a *kernel spec* ``(code, coef)``: an integer family code and a float64
coefficient vector. :func:`law_mu` evaluates ``mu(v, p)``, ``dmu/dv`` and ``dmu/dp`` of any
family from that spec; :func:`signed_mu` adds the regularised sign through zero. Both are
numba-compiled (``cache=True``) and are what the multibody bearing, the stave sub-stepper,
the reduced model and the post-processing call, so each formula is written once.

Coefficient layout (``coef``), common header then the family's own numbers:

``coef[0], coef[1]``
    valid speed range lo, hi [m/s];
``coef[2]``
    1.0: clip to the range (``mu(clip(v))``, slope 0 outside), 0.0: extrapolate;
``FAMILY_POLY2`` (1)
    ``coef[3:7] = c0, c1, c2, k``: ``mu = c0 + c1 x + c2 x^2`` with ``x = k v``;
``FAMILY_STRIBECK`` (2)
    ``coef[3:7] = mu0, mu1, a, b``: ``mu = mu1 + (mu0 - mu1) exp(-a v) + b v``;
``FAMILY_PIECEWISE_CUBIC`` (3)
    ``coef[3] = n`` breakpoints, then the n breakpoints, then the ``4 (n - 1)`` cubic
    coefficients (row-major, scipy's ``PPoly.c`` layout: highest power first), so that
    ``mu = sum_m c[m, i] (v - x_i)^(3 - m)`` on piece i (end pieces extended);
``FAMILY_NONE`` (0)
    no friction (``mu = 0``);
``FAMILY_HERSEY`` (4)
    Hersey-number scaling of a load-independent base law: ``coef[3] = p_ref`` [Pa],
    ``coef[4] = p_floor`` [Pa], ``coef[5]`` = the base family's code (1, 2 or 3), then the
    base law's complete coefficient vector (its own header first) from ``coef[6]``;
    ``mu(v, p) = mu_base(v p_ref / max(p, p_floor))``, so ``mu(v, p_ref) = mu_base(v)``.
    The header's clip flag is unused (the base law's own range policy applies to the
    scaled argument);
``FAMILY_TABLE_VP`` (5)
    a table mu(v, p) at ``n_p = coef[3]`` pressures: ``coef[4]`` = 1.0 to extrapolate
    linearly in p beyond the end pressures (0.0: hold the end curves, slope 0), then the
    ``n_p`` pressures (ascending) [Pa], then the ``n_p`` offsets into ``coef`` of the
    pressure curves, each a complete ``FAMILY_PIECEWISE_CUBIC`` vector (header first);
    ``mu`` is linear in p between adjacent curves;
``FAMILY_HERSEY_BEARING`` (6)
    the Hersey law normalised to a bearing-level law: ``coef[3:6]`` as ``FAMILY_HERSEY``,
    ``coef[6] = n`` segments, ``coef[7:7 + n]`` their weights ``w_i`` (sum 1),
    ``coef[7 + n:7 + 2 n]`` their Hersey factors ``s_i = p_ref / max(p_i, p_floor)``, then the
    base law's complete vector from ``coef[7 + 2 n]``;
    ``mu(v, p) = C(v) mu_base(v p_ref / max(p, p_floor))`` with
    ``C(v) = mu_base(v) / sum_i w_i mu_base(v s_i)``, so that ``sum_i w_i mu(v, p_i) = mu_base(v)``
    (:class:`rotorbearing.friction.pressure.HerseyScaled`).

The pressure argument ``p`` [Pa] is the contact pressure of the segment (its normal
force over its projected area); families 1-3 do not depend on it (``dmu/dp = 0``).

Zero pressure. A segment out of contact has ``F_n = 0`` and so ``p = 0``. The Hersey
argument ``v p_ref / p`` is then infinite; below ``p_floor`` (:data:`HERSEY_P_FLOOR_FRACTION`
of ``p_ref`` by default) the law is held at its ``p_floor`` value (``dmu/dp = 0``). Physically
the Hersey scaling describes a loaded lubricated contact and means nothing for a segment
that barely touches; numerically mu stays finite, so the friction force ``F_n mu`` goes to
zero with ``F_n`` (no ``inf * 0 = NaN``). The table law at ``p = 0`` is held at (or
extrapolated from) its lowest pressure, also finite.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

__all__ = [
    "FAMILY_NONE",
    "FAMILY_POLY2",
    "FAMILY_STRIBECK",
    "FAMILY_PIECEWISE_CUBIC",
    "FAMILY_HERSEY",
    "FAMILY_TABLE_VP",
    "FAMILY_HERSEY_BEARING",
    "LOAD_INDEPENDENT_FAMILIES",
    "HERSEY_P_FLOOR_FRACTION",
    "NO_FRICTION",
    "interval_index",
    "contact_pressure",
    "sliding_speed",
    "law_mu",
    "signed_mu",
    "stribeck",
    "stribeck_array",
    "regularised_sign",
    "regularised_sign_array",
    "law_mu_array",
    "signed_mu_array",
]

FAMILY_NONE = 0
FAMILY_POLY2 = 1
FAMILY_STRIBECK = 2
FAMILY_PIECEWISE_CUBIC = 3
FAMILY_HERSEY = 4
FAMILY_TABLE_VP = 5
FAMILY_HERSEY_BEARING = 6

#: Families whose mu does not depend on the pressure (the base laws of FAMILY_HERSEY).
LOAD_INDEPENDENT_FAMILIES = (FAMILY_POLY2, FAMILY_STRIBECK, FAMILY_PIECEWISE_CUBIC)

#: Default ``p_floor / p_ref`` of the Hersey law (module docstring, "Zero pressure").
HERSEY_P_FLOOR_FRACTION = 0.01

#: Kernel spec of "no friction".
NO_FRICTION = (FAMILY_NONE, np.zeros(3))


@njit(cache=True)
def interval_index(coef, start, n, x):
    """Index of the last of the ``n`` increasing breakpoints ``coef[start:start + n]`` that is <= x,
    within [0, n - 2] (so that the end intervals extend beyond the breakpoints): bisection.

    The one piece search of the kernels: the friction laws' breakpoints and pressures here, the
    recorded normal force's sample times in :func:`rotorbearing.kernels.oscillator.normal_force`."""
    lo, hi = 0, n - 1
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if coef[start + mid] <= x:
            lo = mid
        else:
            hi = mid
    return lo


@njit(cache=True)
def _piece(coef, o, v):
    """Piecewise cubic whose coefficient vector (header first) starts at ``coef[o]``."""
    n = int(coef[o + 3])
    x0 = o + 4
    c0 = o + 4 + n
    npc = n - 1
    i = interval_index(coef, x0, n, v)
    s = v - coef[x0 + i]
    a3, a2, a1, a0 = coef[c0 + i], coef[c0 + npc + i], coef[c0 + 2 * npc + i], coef[c0 + 3 * npc + i]
    mu = ((a3 * s + a2) * s + a1) * s + a0
    dmu = (3.0 * a3 * s + 2.0 * a2) * s + a1
    return mu, dmu


@njit(cache=True)
def stribeck(mu0, mu1, a, b, v):
    """Stribeck law ``mu = mu1 + (mu0 - mu1) exp(-a v) + b v`` (eq. (5) of the paper plus ``b v``).

    Parameters
    ----------
    mu0, mu1 : float
        Limits at v -> 0 and the asymptotic dynamic coefficient [-].
    a : float
        Inverse velocity constant [s/m].
    b : float
        Viscous slope [s/m].
    v : float
        Sliding-speed magnitude [m/s].

    Returns
    -------
    (mu, dmu_dv) : tuple of float
        [-], [s/m].
    """
    ex = (mu0 - mu1) * math.exp(-a * v)
    return mu1 + ex + b * v, b - a * ex


@njit(cache=True)
def stribeck_array(mu0, mu1, a, b, v):
    """:func:`stribeck`'s mu over a 1-D array ``v`` [m/s] (the least-squares fit's model)."""
    out = np.empty(v.shape[0])
    for i in range(v.shape[0]):
        out[i] = stribeck(mu0, mu1, a, b, v[i])[0]
    return out


@njit(cache=True)
def _family_mu(code, coef, o, v):
    """(mu, dmu/dv) of a load-independent family whose vector (header first) starts at ``coef[o]``."""
    lo, hi = coef[o], coef[o + 1]
    outside = False
    if coef[o + 2] != 0.0:
        if v < lo:
            v, outside = lo, True
        elif v > hi:
            v, outside = hi, True
    if code == FAMILY_POLY2:
        k = coef[o + 6]
        x = k * v
        mu = coef[o + 3] + x * (coef[o + 4] + x * coef[o + 5])
        dmu = k * (coef[o + 4] + 2.0 * coef[o + 5] * x)
    elif code == FAMILY_STRIBECK:
        mu, dmu = stribeck(coef[o + 3], coef[o + 4], coef[o + 5], coef[o + 6], v)
    else:
        mu, dmu = _piece(coef, o, v)
    if outside:
        dmu = 0.0
    return mu, dmu


@njit(cache=True)
def _hersey_at(coef, o, v, p):
    """Hersey scaling of the base law whose vector (header first) starts at ``coef[o]``;
    ``coef[3:6]`` = p_ref, p_floor, base code."""
    p_ref, p_floor = coef[3], coef[4]
    floored = p < p_floor
    pe = p_floor if floored else p
    s = p_ref / pe
    mu, dm = _family_mu(int(coef[5]), coef, o, v * s)
    dp = 0.0 if floored else -dm * v * s / pe
    return mu, dm * s, dp


@njit(cache=True)
def _hersey_mu(coef, v, p):
    return _hersey_at(coef, 6, v, p)


@njit(cache=True)
def _hersey_bearing_mu(coef, v, p):
    """FAMILY_HERSEY_BEARING: the Hersey law times ``C(v) = mu_base(v) / sum_i w_i mu_base(v s_i)``."""
    code = int(coef[5])
    n = int(coef[6])
    o = 7 + 2 * n
    mu_h, dmu_h, dp_h = _hersey_at(coef, o, v, p)
    g, dg = _family_mu(code, coef, o, v)
    d, dd = 0.0, 0.0
    for i in range(n):
        w, s = coef[7 + i], coef[7 + n + i]
        gi, dgi = _family_mu(code, coef, o, v * s)
        d += w * gi
        dd += w * dgi * s
    c = g / d
    dc = (dg * d - g * dd) / (d * d)
    return c * mu_h, dc * mu_h + c * dmu_h, c * dp_h


@njit(cache=True)
def _table_mu(coef, v, p):
    n_p = int(coef[3])
    ext = coef[4] != 0.0
    p0 = 5
    off = 5 + n_p
    lo = interval_index(coef, p0, n_p, p)
    pa, pb = coef[p0 + lo], coef[p0 + lo + 1]
    ma, da = _family_mu(FAMILY_PIECEWISE_CUBIC, coef, int(coef[off + lo]), v)
    mb, db = _family_mu(FAMILY_PIECEWISE_CUBIC, coef, int(coef[off + lo + 1]), v)
    if not ext and p <= pa:
        return ma, da, 0.0
    if not ext and p >= pb:
        return mb, db, 0.0
    w = (p - pa) / (pb - pa)
    return ma + w * (mb - ma), da + w * (db - da), (mb - ma) / (pb - pa)


@njit(cache=True)
def sliding_speed(w, v_stave):
    """Signed sliding velocity ``v_s = w - v_stave`` [m/s] that a law's ``mu(v_s, p)`` is evaluated at:
    the journal's surface speed along the sliding direction ``w`` [m/s] (:func:`rotorbearing.kernels.contact.surface_speed`,
    or the reduced model's belt speed ``v``) less the stave (slat) velocity [m/s]."""
    return w - v_stave


@njit(cache=True)
def contact_pressure(fn, area):
    """Contact pressure ``p = F_n / area`` [Pa] that a law's ``mu(v, p)`` is evaluated at.

    The one place the pressure argument is formed: the bearing element, the contact arrays and
    the stave sub-stepper pass a segment's normal force and projected area, the reduced model
    ``max(N, 0)`` and its contact area (``inf`` when it has none: ``p = 0``).
    """
    return fn / area


@njit(cache=True)
def law_mu(code, coef, v, p):
    """Friction coefficient of a law at sliding-speed magnitude ``v`` >= 0 [m/s], pressure ``p`` [Pa].

    Returns
    -------
    (mu, dmu_dv, dmu_dp) : tuple of float
        [-], [s/m], [1/Pa].
    """
    if code == FAMILY_NONE:
        return 0.0, 0.0, 0.0
    if code == FAMILY_HERSEY:
        return _hersey_mu(coef, v, p)
    if code == FAMILY_TABLE_VP:
        return _table_mu(coef, v, p)
    if code == FAMILY_HERSEY_BEARING:
        return _hersey_bearing_mu(coef, v, p)
    mu, dmu = _family_mu(code, coef, 0, v)
    return mu, dmu, 0.0


@njit(cache=True)
def regularised_sign(m, dm, dp, v, inv_v_reg):
    """The regularised sign through zero applied to a magnitude law: ``m tanh(v / v_reg)`` and its slopes.

    Parameters
    ----------
    m, dm, dp : float
        ``mu(|v|, p)`` [-], ``dmu/dv`` [s/m] and ``dmu/dp`` [1/Pa] of the law at the speed magnitude.
    v : float
        Signed sliding velocity [m/s].
    inv_v_reg : float
        ``1 / v_reg`` [s/m].

    Returns
    -------
    (mu_s, dmu_s_dv, dmu_s_dp) : tuple of float
        ``m tanh(v / v_reg)``, ``dm sign(v) tanh(v / v_reg) + m (1 - tanh^2) / v_reg`` and
        ``dp tanh(v / v_reg)``.
    """
    th = math.tanh(v * inv_v_reg)
    sg = 1.0 if v > 0.0 else (-1.0 if v < 0.0 else 0.0)
    return m * th, dm * sg * th + m * (1.0 - th * th) * inv_v_reg, dp * th


@njit(cache=True)
def regularised_sign_array(m, dm, v, inv_v_reg):
    """:func:`regularised_sign` over 1-D arrays ``m``, ``dm``, ``v`` (same length, no pressure
    slope): (mu_s, dmu_s_dv)."""
    n = v.shape[0]
    mu, dmu = np.empty(n), np.empty(n)
    for i in range(n):
        mu[i], dmu[i], _ = regularised_sign(m[i], dm[i], 0.0, v[i], inv_v_reg)
    return mu, dmu


@njit(cache=True)
def signed_mu(code, coef, v, p, inv_v_reg):
    """Signed regularised coefficient ``mu(|v|, p) tanh(v / v_reg)`` and its derivatives.

    Parameters
    ----------
    code, coef
        Kernel spec of the law.
    v : float
        Signed sliding velocity [m/s].
    p : float
        Contact pressure [Pa].
    inv_v_reg : float
        ``1 / v_reg`` [s/m].

    Returns
    -------
    (mu_s, dmu_s_dv, dmu_s_dp) : tuple of float
    """
    av = v if v >= 0.0 else -v
    m, dm, dp = law_mu(code, coef, av, p)
    return regularised_sign(m, dm, dp, v, inv_v_reg)


@njit(cache=True)
def _mu_array(code, coef, v, p, inv_v_reg, signed):
    n = v.shape[0]
    mu, dmu, dp = np.empty(n), np.empty(n), np.empty(n)
    for i in range(n):
        if math.isnan(v[i]):
            mu[i] = dmu[i] = dp[i] = math.nan
        elif signed:
            mu[i], dmu[i], dp[i] = signed_mu(code, coef, v[i], p[i], inv_v_reg)
        else:
            mu[i], dmu[i], dp[i] = law_mu(code, coef, v[i], p[i])
    return mu, dmu, dp


@njit(cache=True)
def law_mu_array(code, coef, v, p):
    """:func:`law_mu` over 1-D arrays ``v`` [m/s] and ``p`` [Pa] (same length): (mu, dmu_dv, dmu_dp)."""
    return _mu_array(code, coef, v, p, 0.0, False)


@njit(cache=True)
def signed_mu_array(code, coef, v, p, inv_v_reg):
    """:func:`signed_mu` over 1-D arrays ``v`` [m/s] and ``p`` [Pa]: (mu_s, dmu_s_dv, dmu_s_dp)."""
    return _mu_array(code, coef, v, p, inv_v_reg, True)
