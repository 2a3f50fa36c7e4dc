"""Reference formulas of the stern-bearing element in plain numpy (test oracle, not library code).

The library evaluates the bearing with the compiled kernels of rotorbearing.kernels; these
are the same equations written independently (the segment table, the per-segment W D B
Jacobian products and the rotation-matrix kinematics of the earlier numpy implementation),
so that a test can check that the compiled kernels equal the formulas to round-off.

The friction law is written out here too (:func:`reference_signed_coefficient`, from the
formulas of rotorbearing.friction.laws: the law object supplies only its coefficients), not
taken from rotorbearing.friction.base.signed_coefficient, which runs the compiled friction
kernel under test: a sign error in a kernel's slope would otherwise be in both sides.
"""

import numpy as np
from math import cos, sin, sqrt

from rotorbearing.friction.laws import Quadratic, Stribeck


def reference_mu(law, v):
    """(mu, dmu/dv) of a Quadratic or Stribeck law at speed magnitudes ``v`` [m/s], written out in numpy.

    Quadratic: ``mu = c0 + c1 x + c2 x^2``, ``x = k v`` (k = 60 / (pi D) for "rpm", 1 for "m_s");
    Stribeck: ``mu = mu1 + (mu0 - mu1) exp(-a v) + b v`` (rotorbearing.friction.laws). Policies
    "extrapolate" (the formula everywhere) and "clip" (``mu(clip(v, lo, hi))``, slope 0 outside).
    """
    v = np.asarray(v, dtype=float)
    outside = getattr(law, "outside", "extrapolate")
    if outside not in ("extrapolate", "clip"):
        raise NotImplementedError(f"reference_mu has no policy {outside!r}")
    inside = np.ones(v.shape, dtype=bool)
    if outside == "clip":
        lo, hi = law.valid_range_m_s
        inside = (v >= lo) & (v <= hi)
        v = np.clip(v, lo, hi)
    if isinstance(law, Quadratic):
        k = 60.0 / (np.pi * law.diameter_m) if law.variable == "rpm" else 1.0
        x = k * v
        mu, dmu = law.c0 + law.c1 * x + law.c2 * x * x, k * (law.c1 + 2.0 * law.c2 * x)
    elif isinstance(law, Stribeck):
        ex = np.exp(-law.a * v)
        mu, dmu = law.mu1 + (law.mu0 - law.mu1) * ex + law.b * v, -law.a * (law.mu0 - law.mu1) * ex + law.b
    else:
        raise NotImplementedError(f"no reference formula for {type(law).__name__}")
    return mu, np.where(inside, dmu, 0.0)


def reference_signed_coefficient(law, v_slide, v_reg):
    """Signed regularised coefficient ``mu(|v|) tanh(v / v_reg)`` and its derivative in v [s/m] (numpy)::

        d/dv [mu(|v|) tanh(v / v_reg)] = mu'(|v|) sign(v) tanh(v / v_reg) + mu(|v|) (1 - tanh^2) / v_reg
    """
    v = np.asarray(v_slide, dtype=float)
    mu, dmu = reference_mu(law, np.abs(v))
    th = np.tanh(v / v_reg)
    return mu * th, dmu * np.sign(v) * th + mu * (1.0 - th * th) / v_reg


def node_kinematics(kind, qn, qn_t):
    """Rotation matrix, angular velocity and G matrix of rigid-body nodes (vectorised).

    Parameters
    ----------
    kind : {"rxyz"}
    qn, qn_t : ndarray, shape (..., nc)
        Total node coordinates (reference + displacement) and velocities.

    Returns
    -------
    R : ndarray (..., 3, 3)
        Rotation matrix (body to global).
    omega : ndarray (..., 3)
        Global angular velocity [rad/s].
    G : ndarray (..., 3, nr)
        ``omega = G theta_dot`` (global frame).
    """
    qn = np.asarray(qn, dtype=float)
    qn_t = np.asarray(qn_t, dtype=float)
    if kind == "rxyz":
        c0, s0 = np.cos(qn[..., 3]), np.sin(qn[..., 3])
        c1, s1 = np.cos(qn[..., 4]), np.sin(qn[..., 4])
        c2, s2 = np.cos(qn[..., 5]), np.sin(qn[..., 5])
        R = np.stack(
            [
                np.stack([c1 * c2, -c1 * s2, s1], axis=-1),
                np.stack([s0 * s1 * c2 + c0 * s2, -s0 * s1 * s2 + c0 * c2, -s0 * c1], axis=-1),
                np.stack([-c0 * s1 * c2 + s0 * s2, c0 * s1 * s2 + s0 * c2, c0 * c1], axis=-1),
            ],
            axis=-2,
        )
        one, zero = np.ones_like(c0), np.zeros_like(c0)
        G = np.stack(
            [
                np.stack([one, zero, s1], axis=-1),
                np.stack([zero, c0, -c1 * s0], axis=-1),
                np.stack([zero, s0, c0 * c1], axis=-1),
            ],
            axis=-2,
        )
        th_t = qn_t[..., 3:6]
    else:
        raise ValueError(f"unsupported node kind {kind!r}")
    omega = np.einsum("...ij,...j->...i", G, th_t)
    return R, omega, G




class ReferenceBearing:
    """Segment table, force assembly and W D B Jacobian of a monolithic bearing element (numpy).

    Same constructor data as rotorbearing.multibody.bearing_object.BearingKernel (monolithic).
    """

    def __init__(self, n_nodes, n_staves, node_ref, seg_node, seg_off, seg_stave, bore, cp, law, k_reg_n_m=0.0):
        self.nc, self.n_nodes, self.n_staves = 6, n_nodes, n_staves
        self.n_shaft = 6 * n_nodes
        self.n = self.n_shaft + n_staves
        self.cp, self.law, self.k_reg_n_m = cp, law, k_reg_n_m
        self._seg = [(int(j), float(a), float(by), float(bz), int(self.n_shaft + k))
                     for j, a, (by, bz), k in zip(seg_node, np.asarray(seg_off)[:, 0], bore, seg_stave)]
        self._ref = [tuple(float(v) for v in row) for row in np.asarray(node_ref)]
        idx = np.array([[j * 6 + 1, j * 6 + 2, j * 6 + 3, j * 6 + 4, j * 6 + 5, self.n_shaft + k]
                        for j, k in zip(seg_node, seg_stave)])
        self._jidx = (idx[:, :, None], idx[:, None, :])

    def _nodes(self, q, q_t):
        out = []
        nc = self.nc
        for j, ref in enumerate(self._ref):
            b = j * nc
            y, z = ref[1] + q[b + 1], ref[2] + q[b + 2]
            t0, t1, t2 = ref[3] + q[b + 3], ref[4] + q[b + 4], ref[5] + q[b + 5]
            c0, s0, c1, s1, c2, s2 = cos(t0), sin(t0), cos(t1), sin(t1), cos(t2), sin(t2)
            w0, w1, w2 = q_t[b + 3], q_t[b + 4], q_t[b + 5]
            out.append((
                y, z, q_t[b + 1], q_t[b + 2], c0, s0, c1, s1, c2, s2,
                w0 + s1 * w2, c0 * w1 - c1 * s0 * w2, s0 * w1 + c0 * c1 * w2,  # omega (global)
                c1 * c2, s0 * s1 * c2 + c0 * s2, -c0 * s1 * c2 + s0 * s2,  # body x axis u
            ))
        return out

    def _segments(self, q, q_t):
        """Per-segment kinematics and normal force (plain floats)."""
        nodes = self._nodes(q, q_t)
        cp = self.cp
        clr, k, p, cd, dl = cp.clearance_m, cp.stiffness_n_m, cp.exponent, cp.damping_n_s_m, cp.onset_m
        segs = []
        for j, a, by, bz, ks in self._seg:
            y, z, vy, vz, c0, s0, c1, s1, c2, s2, ox, oy, oz, ux, uy, uz = nodes[j]
            rx, ry, rz = a * ux, a * uy, a * uz
            ey, ez = y + ry - by, z + rz - bz
            edy, edz = vy + oz * rx - ox * rz, vz + ox * ry - oy * rx
            em = sqrt(ey * ey + ez * ez)
            if em > 0.0:
                ny, nz = ey / em, ez / em
            else:
                ny, nz = 0.0, -1.0
            d = em - clr
            ddot = edy * ny + edz * nz
            fn = dfn_dd = dfn_dddot = 0.0
            if d > 0.0:
                el = k * d if p == 1.0 else k * d**p
                del_dd = k if p == 1.0 else k * p * d ** (p - 1.0)
                raw = el + cd * ddot
                if dl > 0.0 and d < dl:
                    x = d / dl
                    s, ds = x * x * (3.0 - 2.0 * x), 6.0 * x * (1.0 - x) / dl
                else:
                    s, ds = 1.0, 0.0
                if raw > 0.0:
                    fn = s * raw
                    dfn_dd = ds * raw + s * del_dd
                    dfn_dddot = s * cd
            vs = ox * cp.radius_m - edy * nz + edz * ny - q_t[ks]
            segs.append((j, ks, rx, ry, rz, ey, ez, edy, edz, em, ny, nz, fn, dfn_dd, dfn_dddot, vs, nodes[j], a))
        return segs

    def _mu(self, vs_list, slope):
        v = np.array(vs_list)
        return reference_signed_coefficient(self.law, v, self.cp.v_reg_m_s)

    def force(self, q, q_t, mu_given=None):
        """Generalised force from the segment table (friction coefficients of the law, or given)."""
        segs = self._segments(q, q_t)
        mu = self._mu([s[15] for s in segs], False)[0] if mu_given is None else mu_given
        kreg, R = self.k_reg_n_m, self.cp.radius_m
        Q = np.zeros(self.n)
        for (j, ks, rx, ry, rz, ey, ez, edy, edz, em, ny, nz, fn, _, _, _, nd, _), m in zip(segs, mu):
            c0, s0, c1, s1 = nd[4], nd[5], nd[6], nd[7]
            ff = m * fn
            fy = -fn * ny + ff * nz - kreg * ey
            fz = -fn * nz - ff * ny - kreg * ez
            mx, my, mz = ry * fz - rz * fy - ff * R, -rx * fz, rx * fy
            b = 6 * j
            Q[b + 1: b + 6] += [fy, fz, mx, c0 * my + s0 * mz, s1 * mx - c1 * s0 * my + c0 * c1 * mz]
            Q[ks] += ff
        return Q

    def jacobian_reference(self, q, q_t, f_q, f_v):
        """LHS Jacobian ``-(f_q dQ/dq + f_v dQ/dq_t)`` (Exudyn adds the constant matrices).

        Reference form of :meth:`jacobian` (per-segment matrices W D B multiplied with
        numpy); the same numbers, about 5x slower.

        Exact derivatives of the segment law; kinematics linearised about the current
        state (the lever-arm rotation times the force and the derivative of G are left
        out: they change Newton's convergence rate, not the solution).
        """
        segs = self._segments(q, q_t)
        mu, dmu = self._mu([s[15] for s in segs], True)
        R, kreg = self.cp.radius_m, self.k_reg_n_m
        Ws, Ds, Bs = [], [], []
        for (j, ks, rx, ry, rz, ey, ez, edy, edz, em, ny, nz, fn, fdd, fdv, vs, nd, a), m, dm in zip(segs, mu, dmu):
            c0, s0, c1, s1, c2, s2, ox = nd[4], nd[5], nd[6], nd[7], nd[8], nd[9], nd[10]
            # segment law: outputs (fy, fz, tx, ff) over inputs (ey, ez, edy, edz, Om, vst)
            inv = 1.0 / em if em > 0.0 else 0.0
            dny = ((1.0 - ny * ny) * inv, -ny * nz * inv)  # d ny / d(ey, ez)
            dnz = (-ny * nz * inv, (1.0 - nz * nz) * inv)
            dfn = [fdd * ny + fdv * (edy * dny[0] + edz * dnz[0]),
                   fdd * nz + fdv * (edy * dny[1] + edz * dnz[1]),
                   fdv * ny, fdv * nz, 0.0, 0.0]
            dvs = [-edy * dnz[0] + edz * dny[0], -edy * dnz[1] + edz * dny[1], -nz, ny, R, -1.0]
            dff = [m * dfn[i] + fn * dm * dvs[i] for i in range(6)]
            dnyv = (dny[0], dny[1], 0.0, 0.0, 0.0, 0.0)
            dnzv = (dnz[0], dnz[1], 0.0, 0.0, 0.0, 0.0)
            ff = m * fn
            dfy = [-dfn[i] * ny - fn * dnyv[i] + dff[i] * nz + ff * dnzv[i] for i in range(6)]
            dfz = [-dfn[i] * nz - fn * dnzv[i] - dff[i] * ny - ff * dnyv[i] for i in range(6)]
            dfy[0] -= kreg
            dfz[1] -= kreg
            # generalised-force rows (y, z, th0, th1, th2 of node j, stave): Q = W (fy, fz, tx, ff)
            Ws.append(((1.0, 0.0, 0.0, 0.0), (0.0, 1.0, 0.0, 0.0), (-rz, ry, 1.0, 0.0),
                       (s0 * rx, -c0 * rx, 0.0, 0.0),
                       (-s1 * rz + c0 * c1 * rx, s1 * ry + c1 * s0 * rx, s1, 0.0), (0.0, 0.0, 0.0, 1.0)))
            Ds.append((dfy, dfz, [-R * v for v in dff], dff))
            # inputs (ey, ez, edy, edz, Om, vst) over coordinates (y, z, th0, th1, th2 of node j, stave)
            duy = (-nd[15], s0 * c1 * c2, -s0 * s1 * s2 + c0 * c2)
            duz = (nd[14], -c0 * c1 * c2, c0 * s1 * s2 + s0 * c2)
            G = ((1.0, 0.0, s1), (0.0, c0, -c1 * s0), (0.0, s0, c0 * c1))
            Bq = [[1.0, 0.0] + [a * duy[c] for c in range(3)] + [0.0],
                  [0.0, 1.0] + [a * duz[c] for c in range(3)] + [0.0],
                  [0.0, 0.0] + [-ox * a * duz[c] for c in range(3)] + [0.0],
                  [0.0, 0.0] + [ox * a * duy[c] for c in range(3)] + [0.0],
                  [0.0] * 6, [0.0] * 6]
            Bv = [[0.0] * 6, [0.0] * 6,
                  [1.0, 0.0] + [G[2][c] * rx - G[0][c] * rz for c in range(3)] + [0.0],
                  [0.0, 1.0] + [G[0][c] * ry - G[1][c] * rx for c in range(3)] + [0.0],
                  [0.0, 0.0] + [G[0][c] for c in range(3)] + [0.0],
                  [0.0] * 5 + [1.0]]
            Bs.append([[f_q * x + f_v * y for x, y in zip(rq, rv)] for rq, rv in zip(Bq, Bv)])
        blocks = np.asarray(Ws) @ np.asarray(Ds) @ np.asarray(Bs)  # (n_seg, 6, 6)
        n = self.n_shaft + self.n_staves
        J = np.zeros((n, n))
        np.add.at(J, self._jidx, -blocks)
        return J

