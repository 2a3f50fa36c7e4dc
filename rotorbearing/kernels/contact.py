"""Compiled segment contact law and node kinematics (numba, ``cache=True``).

The equations are those of :mod:`rotorbearing.multibody.contact_law` (normal force, onset
smoothing, sliding speed) and :mod:`rotorbearing.multibody.bearing_object` (kinematics of a
segment centre on a Tait-Bryan xyz rigid-body node); this module is their only
implementation. The contact constants travel as one float64 vector ``cpar``
(:data:`CPAR_FIELDS`, built by ``ContactLawParams.as_array``).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from rotorbearing.kernels.friction import contact_pressure, signed_mu, sliding_speed

__all__ = [
    "CPAR_FIELDS",
    "surface_speed",
    "normal_law",
    "contact_point",
    "node_frame",
    "segment_point",
    "contact_array",
    "normal_law_array",
    "film_land_coefficient",
    "film_force",
    "film_force_array",
]

#: Layout of the contact constants vector: clearance [m], stiffness [N/m^p], exponent [-],
#: damping [N s/m], onset depth [m], journal radius [m], 1 / v_reg [s/m], regularising
#: lateral stiffness [N/m] (static solves only), segment projected area [m^2], and the water
#: film of the segment's lands (:func:`film_force`): its coefficient ``mu_w L w^3`` [N s m^2]
#: (0: no film), the number of lands [-] and the gap below which a land is taken as in contact [m].
CPAR_FIELDS = ("clearance_m", "stiffness_n_m", "exponent", "damping_n_s_m", "onset_m", "radius_m",
               "inv_v_reg_s_m", "k_reg_n_m", "area_m2", "film_n_s_m2", "film_lands", "film_min_gap_m")


@njit(cache=True)
def surface_speed(omega, radius, et):
    """Journal surface speed along the sliding direction t, ``Omega R + e_dot . t`` [m/s].

    ``omega`` the spin rate [rad/s], ``radius`` the journal radius R [m], ``et`` the rate of the
    eccentricity along t [m/s] (0 for a journal spinning about the bore axis)."""
    return omega * radius + et


@njit(cache=True)
def normal_law(d, ddot, k, p, cd, dl):
    """Segment normal force and its partial derivatives.

    ``F_n = max(0, s(d/delta) (k d^p + c_d d_dot))`` for ``d > 0``, else 0, with the onset
    smoothing ``s(x) = x^2 (3 - 2x)`` on ``0 <= x < 1`` (``delta = dl``; ``dl = 0``: none).

    Returns
    -------
    (fn, dfn_dd, dfn_dddot) : tuple of float
        [N], [N/m], [N s/m]; all 0 where there is no contact or the law would pull.
    """
    if not d > 0.0:  # also NaN: no force
        return 0.0, 0.0, 0.0
    if p == 1.0:
        el, del_dd = k * d, k
    else:
        el, del_dd = k * d**p, k * p * d ** (p - 1.0)
    raw = el + cd * ddot
    if not raw > 0.0:
        return 0.0, 0.0, 0.0
    if dl > 0.0 and d < dl:
        x = d / dl
        s, ds = x * x * (3.0 - 2.0 * x), 6.0 * x * (1.0 - x) / dl
    else:
        s, ds = 1.0, 0.0
    return s * raw, ds * raw + s * del_dd, s * cd


@njit(cache=True)
def contact_point(ey, ez, edy, edz, cpar):
    """Contact geometry and normal force of one segment from its eccentricity and its rate.

    Returns
    -------
    (em, ny, nz, d, fn, dfn_dd, dfn_dddot, et) : tuple of float
        ``|e|`` [m], the normal n (y, z), the penetration ``|e| - c`` [m], F_n [N] and its
        derivatives, and ``e_dot . t`` [m/s] with ``t = (-n_z, n_y)``. For ``e = 0``,
        ``n = (0, -1)``.
    """
    em = math.sqrt(ey * ey + ez * ez)
    if em > 0.0:
        ny, nz = ey / em, ez / em
    else:
        ny, nz = 0.0, -1.0
    d = em - cpar[0]
    fn, fdd, fdv = normal_law(d, edy * ny + edz * nz, cpar[1], cpar[2], cpar[3], cpar[4])
    return em, ny, nz, d, fn, fdd, fdv, -edy * nz + edz * ny


@njit(cache=True)
def film_land_coefficient(h, c0, hmin):
    """Squeeze-film damping coefficient of one land at gap ``h`` and its derivative ``(c, dc/dh)``.

    ``c = c0 / h^3`` for ``h >= hmin`` (the parallel strip of :func:`film_force`), tapered to 0 below
    ``hmin`` by ``s(h / hmin) c0 / hmin^3`` with ``s(x) = x^2 (3 - 2 x)`` (a land whose gap closes is
    carried by the liner contact, whose damping is the contact law's), 0 for ``h <= 0``.
    [N s/m], [N s/m^2].
    """
    if not h > 0.0:
        return 0.0, 0.0
    if h >= hmin:
        inv = 1.0 / h
        c = c0 * inv * inv * inv
        return c, -3.0 * c * inv
    x = h / hmin
    base = c0 / (hmin * hmin * hmin)
    return base * x * x * (3.0 - 2.0 * x), base * 6.0 * x * (1.0 - x) / hmin


@njit(cache=True)
def film_force(ey, ez, edy, edz, cpar):
    """Squeeze-film force of the water between the journal and the lands of one segment, on the journal.

    The bore has ``N = cpar[10]`` equal lands (the staves' faces) between axial water grooves, land
    ``l`` centred at ``theta_l = -pi/2 + 2 pi l / N`` (the first at the bottom) with the unit vector
    ``u_l = (cos theta_l, sin theta_l)``. Its gap is ``h_l = c - e . u_l`` and its approach speed
    ``e_dot . u_l``. The water between the land and the journal is the squeeze film of a parallel
    strip of width w and length L whose edges at the grooves are at ambient pressure: Reynolds'
    equation ``d/dx (h^3 dp/dx) = 12 mu_w h_dot`` gives ``p = 6 mu_w (-h_dot) (w^2 / 4 - x^2) / h^3``
    and the load ``mu_w L w^3 (-h_dot) / h^3`` (the parallel-surface squeeze film of an infinitely
    long plate: Hamrock, Schmid and Jacobson, *Fundamentals of Fluid Film Lubrication*, 2nd ed.,
    2004, ch. 10), which resists the approach, so the journal receives::

        F = - sum_l c(h_l) (e_dot . u_l) u_l,    c(h) = c0 / h^3,   c0 = mu_w L w^3 = cpar[9]

    (:func:`film_land_coefficient`, tapered to 0 below the gap ``cpar[11]``). The film carries no
    load at rest (no static effect) and no shear torque is added (the Couette torque
    ``mu_w A Omega R^2 / h`` is of order 0.1 N m, against about 100 N m of friction).

    Returns
    -------
    tuple of 10 floats
        ``fy, fz`` [N], ``dfy/dey, dfy/dez, dfz/dey, dfz/dez`` [N/m] and ``dfy/dedy, dfy/dedz,
        dfz/dedy, dfz/dedz`` [N s/m]. All 0 when ``cpar[9] == 0`` (no film).
    """
    c0 = cpar[9]
    fy = fz = qyy = qyz = qzy = qzz = vyy = vyz = vzz = 0.0
    if c0 > 0.0:
        n = int(cpar[10])
        clr, hmin = cpar[0], cpar[11]
        for k in range(n):
            th = -0.5 * math.pi + 2.0 * math.pi * k / n
            uy, uz = math.cos(th), math.sin(th)
            cl, dcl = film_land_coefficient(clr - (ey * uy + ez * uz), c0, hmin)
            if cl == 0.0 and dcl == 0.0:
                continue
            vn = edy * uy + edz * uz
            fy -= cl * vn * uy
            fz -= cl * vn * uz
            g = dcl * vn  # d(-c vn)/de = -dc/dh (dh/de) vn = dc/dh vn u
            qyy += g * uy * uy
            qyz += g * uy * uz
            qzy += g * uz * uy
            qzz += g * uz * uz
            vyy -= cl * uy * uy
            vyz -= cl * uy * uz
            vzz -= cl * uz * uz
    return fy, fz, qyy, qyz, qzy, qzz, vyy, vyz, vyz, vzz


@njit(cache=True)
def node_frame(ref, q, qt, j):
    """Kinematics of Tait-Bryan xyz rigid-body node ``j`` (6 coordinates per node).

    Parameters
    ----------
    ref : ndarray (n_nodes, 6)
        Reference coordinates.
    q, qt : ndarray
        Displacement coordinates and velocities, node j at ``6 j ... 6 j + 5``.

    Returns
    -------
    tuple of 16 floats
        ``y, z, vy, vz`` (position and velocity of the reference point, lateral), the
        cosines and sines ``c0, s0, c1, s1, c2, s2`` of the three angles, the global angular
        velocity ``ox, oy, oz`` (``omega = G theta_dot``) and the body x axis ``ux, uy, uz``
        (first column of ``R = Rx Ry Rz``).
    """
    b = 6 * j
    t0, t1, t2 = ref[j, 3] + q[b + 3], ref[j, 4] + q[b + 4], ref[j, 5] + q[b + 5]
    c0, s0, c1, s1, c2, s2 = math.cos(t0), math.sin(t0), math.cos(t1), math.sin(t1), math.cos(t2), math.sin(t2)
    w0, w1, w2 = qt[b + 3], qt[b + 4], qt[b + 5]
    return (ref[j, 1] + q[b + 1], ref[j, 2] + q[b + 2], qt[b + 1], qt[b + 2], c0, s0, c1, s1, c2, s2,
            w0 + s1 * w2, c0 * w1 - c1 * s0 * w2, s0 * w1 + c0 * c1 * w2,
            c1 * c2, s0 * s1 * c2 + c0 * s2, -c0 * s1 * c2 + s0 * s2)


@njit(cache=True)
def segment_point(fr, a, by, bz):
    """Lever arm ``r = R (a, 0, 0)``, eccentricity ``p - bore`` and its rate of a segment centre.

    ``fr`` is :func:`node_frame` of the carrying node, ``a`` the axial offset [m], ``(by, bz)``
    the bore centre [m]. Returns ``(rx, ry, rz, ey, ez, edy, edz)``.
    """
    rx, ry, rz = a * fr[13], a * fr[14], a * fr[15]
    ox, oy, oz = fr[10], fr[11], fr[12]
    return rx, ry, rz, fr[0] + ry - by, fr[1] + rz - bz, fr[2] + oz * rx - ox * rz, fr[3] + ox * ry - oy * rx


@njit(cache=True)
def contact_array(ey, ez, edy, edz, om, vst, cpar, code, coef):
    """Contact law over 1-D arrays of segment states (post-processing and the public numpy API).

    Parameters
    ----------
    ey, ez, edy, edz : ndarray (n,)
        Eccentricity [m] and its rate [m/s].
    om : ndarray (n,)
        Spin rate [rad/s].
    vst : ndarray (n,)
        Stave velocity [m/s].
    cpar : ndarray
        Contact constants (:data:`CPAR_FIELDS`).
    code, coef
        Friction kernel spec (``FAMILY_NONE`` for frictionless contact).

    Returns
    -------
    out : ndarray (n, 8)
        Columns ``|e|, n_y, n_z, d, F_n, v_s, mu, F_f``.
    """
    n = ey.shape[0]
    out = np.empty((n, 8))
    R, inv, area = cpar[5], cpar[6], cpar[8]
    for i in range(n):
        em, ny, nz, d, fn, _, _, et = contact_point(ey[i], ez[i], edy[i], edz[i], cpar)
        vs = sliding_speed(surface_speed(om[i], R, et), vst[i])
        if math.isnan(vs):
            mu = math.nan
        else:
            mu = signed_mu(code, coef, vs, contact_pressure(fn, area), inv)[0]
        out[i, 0], out[i, 1], out[i, 2], out[i, 3] = em, ny, nz, d
        out[i, 4], out[i, 5], out[i, 6], out[i, 7] = fn, vs, mu, mu * fn
    return out


@njit(cache=True)
def film_force_array(ey, ez, edy, edz, cpar):
    """:func:`film_force` over 1-D arrays of segment states: (n, 10) array of its outputs."""
    out = np.empty((ey.shape[0], 10))
    for i in range(ey.shape[0]):
        out[i, :] = film_force(ey[i], ez[i], edy[i], edz[i], cpar)
    return out


@njit(cache=True)
def normal_law_array(d, ddot, k, p, cd, dl):
    """:func:`normal_law` over 1-D arrays of penetration [m] and its rate [m/s]: F_n [N]."""
    out = np.empty(d.shape[0])
    for i in range(d.shape[0]):
        out[i] = normal_law(d[i], ddot[i], k, p, cd, dl)[0]
    return out
