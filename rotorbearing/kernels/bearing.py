"""Compiled stern-bearing element: generalised force, its Jacobian, stave inputs, recorded states.

One implementation of the bearing of :mod:`rotorbearing.multibody.bearing_object`, built from the
segment kinematics and contact law of :mod:`rotorbearing.kernels.contact` and the friction
kernel of :mod:`rotorbearing.kernels.friction`. Segment tables:

``seg_idx`` : int64 (n_seg, 2)
    carrying node j (index into the element's shaft nodes) and stave coordinate: for the
    monolithic coupling the element coordinate of the stave (``6 n_nodes + k``), for the
    partitioned coupling the stave index k (not a coordinate of the element);
``seg_geo`` : float64 (n_seg, 3)
    axial offset a [m] of the segment centre from its node, bore centre (y, z) [m].

``monolithic``: the friction coefficient is the law at the sliding speed
``w - v_stave`` (stave velocity an element coordinate) and the stave rows are part of
the element; otherwise the coefficient of every segment is given (``mu_given``, held over
the step by the partitioned stave sub-stepper) and the element has the shaft coordinates
only.

Generalised forces of a lateral force (fy, fz) at the segment centre and a torque ``mxf``
about x: ``Q_pos = F``, ``Q_rot = G^T (r x F + mxf e_x)``. The Jacobian has the exact
derivatives of the segment law; the kinematics are linearised about the current state
(the lever-arm rotation times the force and the derivative of G are left out: they
change Newton's convergence rate, not the solution). With a pressure-dependent law the
friction force ``F_n mu(v, F_n / area)`` has ``d/dF_n = mu + F_n (dmu/dp) / area``.

Housing (``hb >= 0``): the bore is carried by a housing whose lateral displacement and
velocity are the element coordinates ``hb, hb + 1`` (y, z); the eccentricity and its rate
are then relative to the moving bore (``e = p - bore - h``, ``e_dot = v - h_dot``). The
housing receives the reactions of the segments: ``F_n n + g t`` with ``g`` the force the
stave transmits along the sliding direction, the friction force ``mu F_n`` itself for
held staves (``react_on = False``), else the stave's spring and damper force
``react[k] = k_k x_k + c_k v_k`` (given, from the stave sub-stepper, held over the step like
the friction coefficients), plus the static regularising force ``k_reg e``. The Jacobian
has the housing rows and columns of the same segment law (the ``g`` of a given stave
reaction is constant over the step).
"""

from __future__ import annotations

import numpy as np
from numba import njit

from rotorbearing.kernels.contact import contact_point, film_force, node_frame, segment_point, surface_speed
from rotorbearing.kernels.friction import contact_pressure, signed_mu, sliding_speed

__all__ = ["bearing_force", "bearing_jacobian", "stave_inputs", "segment_series"]


@njit(cache=True)
def _segment(fr, geo, q, qt, hb):
    """:func:`segment_point` of one segment, relative to the housing at coordinates ``hb`` (none if < 0)."""
    if hb < 0:
        return segment_point(fr, geo[0], geo[1], geo[2])
    rx, ry, rz, ey, ez, edy, edz = segment_point(fr, geo[0], geo[1] + q[hb], geo[2] + q[hb + 1])
    return rx, ry, rz, ey, ez, edy - qt[hb], edz - qt[hb + 1]


@njit(cache=True)
def _add_generalised(Q, b, fr, rx, ry, rz, fy, fz, mxf):
    c0, s0, c1, s1 = fr[4], fr[5], fr[6], fr[7]
    mx = ry * fz - rz * fy + mxf
    my, mz = -rx * fz, rx * fy
    Q[b + 1] += fy
    Q[b + 2] += fz
    Q[b + 3] += mx
    Q[b + 4] += c0 * my + s0 * mz
    Q[b + 5] += s1 * mx - c1 * s0 * my + c0 * c1 * mz


@njit(cache=True)
def bearing_force(q, qt, ref, seg_idx, seg_geo, cpar, code, coef, mu_given, monolithic, n_out, hb, react,
                  react_on):
    """Generalised force vector of the bearing element (contact, friction, regularisation).

    Parameters
    ----------
    q, qt : ndarray
        Element coordinates and velocities.
    ref : ndarray (n_nodes, 6)
        Reference coordinates of the shaft nodes.
    seg_idx, seg_geo : ndarray
        Segment tables (module docstring).
    cpar : ndarray
        Contact constants (:data:`rotorbearing.kernels.contact.CPAR_FIELDS`).
    code, coef
        Friction kernel spec.
    mu_given : ndarray (n_seg,)
        Segment friction coefficients (partitioned coupling; unused when monolithic).
    monolithic : bool
    n_out : int
        Length of the element's coordinate vector.
    hb : int
        First of the housing's two coordinates (y, z) in the element; -1: the bore is fixed.
    react : ndarray (n_staves,)
        Stave reactions along the sliding direction [N] (used when ``react_on``).
    react_on : bool
        True: the housing receives ``react``; False: the friction force (held staves).
    """
    Q = np.zeros(n_out)
    R, inv, kreg, area = cpar[5], cpar[6], cpar[7], cpar[8]
    for i in range(seg_idx.shape[0]):
        j, ks = seg_idx[i, 0], seg_idx[i, 1]
        fr = node_frame(ref, q, qt, j)
        rx, ry, rz, ey, ez, edy, edz = _segment(fr, seg_geo[i], q, qt, hb)
        em, ny, nz, d, fn, _, _, et = contact_point(ey, ez, edy, edz, cpar)
        fy = fz = mxf = ff = 0.0
        if fn > 0.0:
            if monolithic:
                m = signed_mu(code, coef, sliding_speed(surface_speed(fr[10], R, et), qt[ks]),
                              contact_pressure(fn, area), inv)[0]
            else:
                m = mu_given[i]
            ff = m * fn
            fy = -fn * ny + ff * nz  # t = (-nz, ny)
            fz = -fn * nz - ff * ny
            mxf = -ff * R
            if monolithic:
                Q[ks] += ff
        if kreg != 0.0:
            fy -= kreg * ey
            fz -= kreg * ez
        py = pz = 0.0
        if cpar[9] > 0.0:  # the water film of the segment's lands (kernels.contact.film_force)
            film = film_force(ey, ez, edy, edz, cpar)
            py, pz = film[0], film[1]
            fy += py
            fz += pz
        if hb >= 0:  # the segment's reaction on the housing: F_n n + g t + k_reg e (and the film's)
            g = react[ks] if react_on else ff
            Q[hb] += fn * ny - g * nz + kreg * ey - py
            Q[hb + 1] += fn * nz + g * ny + kreg * ez - pz
        if fy != 0.0 or fz != 0.0 or mxf != 0.0:
            _add_generalised(Q, 6 * j, fr, rx, ry, rz, fy, fz, mxf)
    return Q


@njit(cache=True)
def bearing_jacobian(q, qt, f_q, f_v, ref, seg_idx, seg_geo, cpar, code, coef, mu_given, monolithic, n_out, hb,
                     react, react_on):
    """LHS Jacobian ``-(f_q dQ/dq + f_v dQ/dq_t)`` of :func:`bearing_force` (n_out x n_out).

    Partitioned coupling: the friction coefficients are given, so there is no sliding-speed
    derivative and no stave row or column.
    """
    J = np.zeros((n_out, n_out))
    R, inv, kreg, area = cpar[5], cpar[6], cpar[7], cpar[8]
    for i in range(seg_idx.shape[0]):
        j, ks = seg_idx[i, 0], seg_idx[i, 1]
        fr = node_frame(ref, q, qt, j)
        rx, ry, rz, ey, ez, edy, edz = _segment(fr, seg_geo[i], q, qt, hb)
        em, ny, nz, d, fn, fdd, fdv, et = contact_point(ey, ez, edy, edz, cpar)
        if fn == 0.0 and fdd == 0.0 and kreg == 0.0 and cpar[9] == 0.0:
            continue
        if monolithic:
            mu = signed_mu(code, coef, sliding_speed(surface_speed(fr[10], R, et), qt[ks]),
                           contact_pressure(fn, area), inv)
        else:
            mu = (mu_given[i], 0.0, 0.0)
        D = _segment_force_derivatives(em, ny, nz, fn, fdd, fdv, edy, edz, mu, cpar, hb >= 0, react_on,
                                       react[ks] if react_on and hb >= 0 else 0.0)
        if cpar[9] > 0.0:
            _add_film_derivatives(D, film_force(ey, ez, edy, edz, cpar), hb >= 0)
        B = _segment_input_rows(fr, rx, ry, rz, seg_geo[i, 0], f_q, f_v)
        rows = _chain_rows(D, B, 5 if hb >= 0 else 3, f_q, f_v)
        _scatter_segment(J, rows, fr, rx, ry, rz, R, 6 * j, ks, hb, monolithic)
    return J


@njit(cache=True)
def _segment_force_derivatives(em, ny, nz, fn, fdd, fdv, edy, edz, mu, cpar, housing, react_on, react_g):
    """Derivatives of one segment's ``(fy, fz, ff[, hy, hz])`` over its inputs ``(ey, ez, edy, edz, Om, vst)``.

    ``mu = (mu, dmu/dv, dmu/dp)``; the housing rows (3, 4: its force ``F_n n + g t + k_reg e``)
    are filled only when ``housing``, with ``g = react_g`` (a given stave reaction) if
    ``react_on``, else ``g = ff``. Returns an array of shape (5, 6).
    """
    R, kreg, area = cpar[5], cpar[7], cpar[8]
    m, dm, dmp = mu
    einv = 1.0 / em if em > 0.0 else 0.0
    dny0, dny1 = (1.0 - ny * ny) * einv, -ny * nz * einv
    dnz0, dnz1 = dny1, (1.0 - nz * nz) * einv
    # segment law over the inputs (ey, ez, edy, edz, Om, vst)
    dfn = (fdd * ny + fdv * (edy * dny0 + edz * dnz0), fdd * nz + fdv * (edy * dny1 + edz * dnz1),
           fdv * ny, fdv * nz, 0.0, 0.0)
    fdm = fn * dm
    dvs = (-edy * dnz0 + edz * dny0, -edy * dnz1 + edz * dny1, -nz, ny, R, -1.0)
    ff = m * fn
    D = np.empty((5, 6))
    # pressure-dependent law: mu also moves with p = F_n / area, d mu = dmu/dp dF_n / area
    mp = m + fn * dmp / area if dmp != 0.0 else m
    for c in range(6):
        D[2, c] = mp * dfn[c] + fdm * dvs[c]
        D[0, c] = -dfn[c] * ny + D[2, c] * nz
        D[1, c] = -dfn[c] * nz - D[2, c] * ny
    D[0, 0] += -fn * dny0 + ff * dnz0 - kreg
    D[0, 1] += -fn * dny1 + ff * dnz1
    D[1, 0] += -fn * dnz0 - ff * dny0
    D[1, 1] += -fn * dnz1 - ff * dny1 - kreg
    if housing:  # its force F_n n + g t + k_reg e over the inputs (g = ff, or a given stave reaction)
        g = react_g if react_on else ff
        for c in range(6):
            dg = 0.0 if react_on else D[2, c]
            D[3, c] = dfn[c] * ny - dg * nz
            D[4, c] = dfn[c] * nz + dg * ny
        D[3, 0] += fn * dny0 - g * dnz0 + kreg
        D[3, 1] += fn * dny1 - g * dnz1
        D[4, 0] += fn * dnz0 + g * dny0
        D[4, 1] += fn * dnz1 + g * dny1 + kreg
    return D


@njit(cache=True)
def _add_film_derivatives(D, film, housing):
    """Add the film force's derivatives over ``(ey, ez, edy, edz)`` to the rows (fy, fz) of ``D``
    (:func:`_segment_force_derivatives`) and, opposite, to the housing's rows."""
    for r in range(2):
        for c in range(2):
            dq, dv = film[2 + 2 * r + c], film[6 + 2 * r + c]
            D[r, c] += dq
            D[r, 2 + c] += dv
            if housing:
                D[3 + r, c] -= dq
                D[3 + r, 2 + c] -= dv


@njit(cache=True)
def _segment_input_rows(fr, rx, ry, rz, a, f_q, f_v):
    """Rows of ``B = f_q Bq + f_v Bv``: the inputs ``(ey, ez, edy, edz, Om)`` over the node's angles (5 x 3)."""
    c0, s0, c1, s1, c2, s2, ox = fr[4], fr[5], fr[6], fr[7], fr[8], fr[9], fr[10]
    duy = (-fr[15], s0 * c1 * c2, -s0 * s1 * s2 + c0 * c2)
    duz = (fr[14], -c0 * c1 * c2, c0 * s1 * s2 + s0 * c2)
    g0, g1, g2 = (1.0, 0.0, s1), (0.0, c0, -c1 * s0), (0.0, s0, c0 * c1)
    fa = f_q * a
    B = np.empty((5, 3))
    for c in range(3):
        B[0, c] = fa * duy[c]
        B[1, c] = fa * duz[c]
        B[2, c] = -ox * fa * duz[c] + f_v * (g2[c] * rx - g0[c] * rz)
        B[3, c] = ox * fa * duy[c] + f_v * (g0[c] * ry - g1[c] * rx)
        B[4, c] = f_v * g0[c]
    return B


@njit(cache=True)
def _chain_rows(D, B, n_rows, f_q, f_v):
    """d(fy, fz, ff[, hy, hz]) over (y, z, th0, th1, th2, stave, housing y, housing z), shape (n_rows, 8)."""
    rows = np.empty((n_rows, 8))
    for r in range(n_rows):
        rows[r, 0] = D[r, 0] * f_q + D[r, 2] * f_v
        rows[r, 1] = D[r, 1] * f_q + D[r, 3] * f_v
        for c in range(3):
            rows[r, 2 + c] = (D[r, 0] * B[0, c] + D[r, 1] * B[1, c] + D[r, 2] * B[2, c] + D[r, 3] * B[3, c]
                              + D[r, 4] * B[4, c])
        rows[r, 5] = D[r, 5] * f_v
        rows[r, 6] = -rows[r, 0]  # e = p - bore - h: the housing enters with the opposite sign
        rows[r, 7] = -rows[r, 1]
    return rows


@njit(cache=True)
def _scatter_segment(J, rows, fr, rx, ry, rz, R, b, ks, hb, monolithic):
    """Subtract one segment's rows from ``J``: node ``b`` (its generalised forces, tx = -R ff), stave, housing."""
    c0, s0, c1, s1 = fr[4], fr[5], fr[6], fr[7]
    w40, w41 = s0 * rx, -c0 * rx
    w50, w51 = -s1 * rz + c0 * c1 * rx, s1 * ry + c1 * s0 * rx
    for c in range(8):
        if c < 5:
            col = b + 1 + c
        elif c == 5:
            if not monolithic:
                continue
            col = ks
        else:
            if hb < 0:
                break
            col = hb + c - 6
        if hb >= 0:
            J[hb, col] -= rows[3, c]
            J[hb + 1, col] -= rows[4, c]
        y_, z_, f_ = rows[0, c], rows[1, c], rows[2, c]
        t_ = -R * f_
        J[b + 1, col] -= y_
        J[b + 2, col] -= z_
        J[b + 3, col] -= -rz * y_ + ry * z_ + t_
        J[b + 4, col] -= w40 * y_ + w41 * z_
        J[b + 5, col] -= w50 * y_ + w51 * z_ + s1 * t_
        if monolithic:
            J[ks, col] -= f_


@njit(cache=True)
def stave_inputs(q, qt, ref, seg_idx, seg_geo, cpar, fn_out, w_out, hb):
    """Segment normal force F_n [N] and journal surface speed along t, ``Omega R + e_dot . t`` [m/s].

    Written into ``fn_out`` and ``w_out`` (n_seg,); ``e_dot`` relative to the housing at ``hb`` (if >= 0).
    """
    R = cpar[5]
    for i in range(seg_idx.shape[0]):
        fr = node_frame(ref, q, qt, seg_idx[i, 0])
        rx, ry, rz, ey, ez, edy, edz = _segment(fr, seg_geo[i], q, qt, hb)
        em, ny, nz, d, fn, _, _, et = contact_point(ey, ez, edy, edz, cpar)
        fn_out[i] = fn
        w_out[i] = surface_speed(fr[10], R, et)


@njit(cache=True)
def segment_series(qs, qts, ref, seg_idx, seg_geo, hq, hqt):
    """Segment inputs over recorded states: (n_t, n_seg) arrays ey, ez, edy, edz, spin rate.

    Parameters
    ----------
    qs, qts : ndarray (n_t, 6 n_nodes)
        Recorded displacement coordinates and velocities of the element's shaft nodes.
    hq, hqt : ndarray (n_t, 2)
        Housing displacement [m] and velocity [m/s] (y, z); zeros for a fixed bore.
    """
    n_t, n_seg = qs.shape[0], seg_idx.shape[0]
    out = np.empty((5, n_t, n_seg))
    for k in range(n_t):
        q, qt = qs[k], qts[k]
        for i in range(n_seg):
            fr = node_frame(ref, q, qt, seg_idx[i, 0])
            rx, ry, rz, ey, ez, edy, edz = segment_point(fr, seg_geo[i, 0], seg_geo[i, 1] + hq[k, 0],
                                                         seg_geo[i, 2] + hq[k, 1])
            edy -= hqt[k, 0]
            edz -= hqt[k, 1]
            out[0, k, i], out[1, k, i], out[2, k, i], out[3, k, i], out[4, k, i] = ey, ez, edy, edz, fr[10]
    return out
