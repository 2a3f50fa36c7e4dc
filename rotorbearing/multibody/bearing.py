"""The stern bearing in Exudyn: contact segments, friction and staves in one element.

All segments are evaluated together by one ``ObjectGenericODE2`` whose nodes are the
shaft's rigid-body nodes that carry the segment centres plus one ``NodeGenericODE2``
(1 coordinate) per stave. The stave mass, stiffness and damping are the element's
constant matrices; the contact and friction law
(:func:`rotorbearing.multibody.contact.contact_forces`) is its force user function,
evaluated over the few segments in plain Python floats (faster than numpy for six
segments). Its Jacobian is supplied by a user function with the exact derivatives of
the segment law with respect to the segment inputs (e, e_dot, Omega, v_stave), mapped to
the node coordinates with the kinematic Jacobians (the rotation-dependence of the lever
arms times the force, a small geometric term, is left out: the residual is exact, only
Newton's convergence rate depends on the Jacobian). Exudyn's own numerical Jacobian of
the same element was 10x slower (see benchmarks/README.md).

Kinematics. A segment centre sits on the shaft axis at local offset ``a`` from the
body reference point of node j: ``p = p_j + R_j a``, ``v = v_j + omega_j x (R_j a)``.
The spin rate used in the sliding speed is the body's actual angular velocity about
+x (``omega_j . e_x``), so the torsional vibration of the shaft enters the sliding
speed. Generalised forces of a force F at p and a torque T about x:
``Q_pos = F``, ``Q_rot = G_j^T (R_j a x F + T e_x)`` with ``omega = G theta_dot``.

Node types: the kernels need ``RigidBodyRxyz`` (Tait-Bryan xyz) nodes, which the shaft of
:mod:`rotorbearing.multibody.shaft` uses; :func:`node_kinematics` also covers Euler
parameters (``"ep"``) for post-processing.
"""

from __future__ import annotations

from dataclasses import dataclass

from math import cos, exp, sin, sqrt, tanh

import numpy as np

from rotorbearing.friction.base import signed_coefficient, signed_coefficient_slope
from rotorbearing.multibody.contact import DEFAULT_ONSET_M, contact_forces, contact_law_params

__all__ = [
    "SternBearingSystem",
    "add_stern_bearing",
    "add_stern_bearing_at",
    "bore_centres_m",
    "node_kinematics",
    "evaluate_bearing",
]

_NODE_KINDS = {"RigidBodyRxyz": ("rxyz", 6), "RigidBodyEP": ("ep", 7)}


def bore_centres_m(params):
    """Bore centre (y, z) at every segment centre [m], shape (n_seg, 2).

    ``offset + slope * (x_i - x_mid)`` with the offsets and slopes of
    ``params.stern_bearing`` and x_mid the bearing's mid-length.
    """
    sb = params.stern_bearing
    dx = np.asarray(params.segment_centres_m()) - params.bearing_centre_m
    return np.stack([sb.bore_offset_y_m + sb.bore_slope_y * dx, sb.bore_offset_z_m + sb.bore_slope_z * dx], axis=-1)


def node_kinematics(kind, qn, qn_t):
    """Rotation matrix, angular velocity and G matrix of rigid-body nodes (vectorised).

    Parameters
    ----------
    kind : {"rxyz", "ep"}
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
    elif kind == "ep":
        p0, p1, p2, p3 = (qn[..., 3 + i] for i in range(4))
        R = np.stack(
            [
                np.stack([1 - 2 * (p2**2 + p3**2), 2 * (p1 * p2 - p0 * p3), 2 * (p1 * p3 + p0 * p2)], axis=-1),
                np.stack([2 * (p1 * p2 + p0 * p3), 1 - 2 * (p1**2 + p3**2), 2 * (p2 * p3 - p0 * p1)], axis=-1),
                np.stack([2 * (p1 * p3 - p0 * p2), 2 * (p2 * p3 + p0 * p1), 1 - 2 * (p1**2 + p2**2)], axis=-1),
            ],
            axis=-2,
        )
        G = 2.0 * np.stack(
            [
                np.stack([-p1, p0, -p3, p2], axis=-1),
                np.stack([-p2, p3, p0, -p1], axis=-1),
                np.stack([-p3, -p2, p1, p0], axis=-1),
            ],
            axis=-2,
        )
        th_t = qn_t[..., 3:7]
    else:  # pragma: no cover - guarded by _NODE_KINDS
        raise ValueError(f"unsupported node kind {kind!r}")
    omega = np.einsum("...ij,...j->...i", G, th_t)
    return R, omega, G


@dataclass(frozen=True)
class SternBearingSystem:
    """What :func:`add_stern_bearing` added (numbers are Exudyn item indices).

    Attributes
    ----------
    object_number : int
        The ObjectGenericODE2 carrying contact, friction and staves.
    shaft_nodes : tuple of int
        Shaft nodes of the element, in element order.
    stave_nodes : tuple of int
        Stave nodes (1 ODE2 coordinate each), in element order.
    segment_x_m : ndarray (n_seg,)
        Segment centres [m].
    segment_node_index : ndarray (n_seg,)
        Index into ``shaft_nodes`` of the node carrying each segment.
    segment_offsets_m : ndarray (n_seg, 3)
        Local offset of each segment centre from its node's reference point [m].
    segment_stave_index : ndarray (n_seg,)
        Index into ``stave_nodes`` of the stave under each segment.
    bore_m : ndarray (n_seg, 2)
        Bore centre (y, z) at each segment [m].
    node_kind : str
        ``"rxyz"`` or ``"ep"``.
    node_reference : ndarray (n_nodes, nc)
        Reference coordinates of the shaft nodes.
    contact : ContactLawParams
    law : FrictionLaw or None
    friction : bool
    stave_sensors : dict
        ``"x"``, ``"v"``, ``"a"`` -> list of sensor numbers (one per stave).
    node_sensors : dict
        ``"q"``, ``"q_t"`` -> list of sensor numbers (coordinates, velocities per shaft node).
    user_function : object
        The force/Jacobian evaluator (counts its calls in ``.calls``).
    stave_stepper : StaveSubstepper or None
        ``stave_coupling="partitioned"``: the staves' sub-stepper
        (:mod:`rotorbearing.multibody.staves`); the staves are then not Exudyn
        coordinates (``stave_nodes`` and the stave sensors are empty).
    """

    object_number: int
    shaft_nodes: tuple
    stave_nodes: tuple
    segment_x_m: np.ndarray
    segment_node_index: np.ndarray
    segment_offsets_m: np.ndarray
    segment_stave_index: np.ndarray
    bore_m: np.ndarray
    node_kind: str
    node_reference: np.ndarray
    contact: object
    law: object
    friction: bool
    stave_sensors: dict
    node_sensors: dict
    user_function: object
    stave_stepper: object = None

    @property
    def n_segments(self) -> int:
        return len(self.segment_x_m)

    @property
    def n_staves(self) -> int:
        if self.stave_stepper is not None:
            return self.stave_stepper.n_staves
        return len(self.stave_nodes)


def _scalar_friction_kernel(law, v_reg_m_s):
    """Plain-math signed friction coefficient and slope for a list of sliding speeds, or None.

    Returns ``f(vs, slope) -> (mu, dmu)`` (lists of floats) that evaluates exactly
    :func:`rotorbearing.friction.base.signed_coefficient` (and its slope) for laws with a
    known closed form (:class:`rotorbearing.friction.laws.Stribeck` with
    ``outside="extrapolate"``), without numpy (a few microseconds for six segments
    instead of about 20). None for any other law: the caller uses the numpy path.
    """
    from rotorbearing.friction.laws import Stribeck

    if type(law) is not Stribeck or law.outside != "extrapolate":
        return None
    mu1, dm, a, b = float(law.mu1), float(law.mu0 - law.mu1), float(law.a), float(law.b)
    inv = 1.0 / float(v_reg_m_s)

    def kernel(vs, slope):
        mus, dmus = [], []
        for v in vs:
            av = v if v >= 0.0 else -v
            ex = dm * exp(-a * av)
            m = mu1 + ex + b * av
            th = tanh(v * inv)
            mus.append(m * th)
            if slope:
                sg = 1.0 if v > 0.0 else (-1.0 if v < 0.0 else 0.0)
                dmus.append((b - a * ex) * sg * th + m * (1.0 - th * th) * inv)
        return mus, (dmus if slope else mus)

    return kernel


class _BearingEvaluator:
    """Force and Jacobian of the bearing element from its coordinate vector.

    ``force``/``jacobian`` are the per-step kernels (plain Python floats over the few
    segments: about 10x faster than numpy for six segments); ``state`` evaluates the
    same law with :func:`rotorbearing.multibody.contact.contact_forces` (vectorised
    numpy, any leading dimensions) for post-processing. Tests check that both agree.
    Node kinematics of the kernels: Tait-Bryan xyz (``RigidBodyRxyz``) nodes.
    """

    def __init__(self, kind, nc, n_nodes, n_staves, node_ref, seg_node, seg_off, seg_stave, bore, cp, law, friction):
        self.kind, self.nc = kind, nc
        self.n_nodes, self.n_staves = n_nodes, n_staves
        self.n_shaft = n_nodes * nc
        self.n = self.n_shaft + n_staves
        self.node_ref = np.asarray(node_ref, dtype=float)
        self.seg_node = np.asarray(seg_node, dtype=int)
        self.seg_off = np.asarray(seg_off, dtype=float)
        self.seg_stave = np.asarray(seg_stave, dtype=int)
        self.bore = np.asarray(bore, dtype=float)
        self.cp, self.law, self.friction = cp, law, friction
        #: regularising lateral stiffness to the bore centre per segment [N/m] (static solves only)
        self.k_reg_n_m = 0.0
        self.calls = 0
        self.jac_calls = 0
        if kind != "rxyz" or np.any(np.abs(self.seg_off[:, 1:]) > 0.0):
            raise ValueError("the bearing kernels need RigidBodyRxyz nodes and axial segment offsets")
        self._seg = [
            (int(j), float(a), float(by), float(bz), int(self.n_shaft + k))
            for j, a, (by, bz), k in zip(self.seg_node, self.seg_off[:, 0], self.bore, self.seg_stave)
        ]
        self._ref = [tuple(float(v) for v in row) for row in self.node_ref]
        self._mu_kernel = _scalar_friction_kernel(law, cp.v_reg_m_s) if law is not None else None
        # segments grouped by node for the fused force kernel: (node index, [(a, by, bz, stave coordinate)])
        groups = {}
        for j, a, by, bz, ks in self._seg:
            groups.setdefault(j, []).append((a, by, bz, ks))
        self._groups = [(j, self._ref[j], tuple(g)) for j, g in sorted(groups.items())]
        idx = np.array([[j * nc + 1, j * nc + 2, j * nc + 3, j * nc + 4, j * nc + 5, self.n_shaft + k]
                        for j, k in zip(self.seg_node, self.seg_stave)])
        self._jidx = (idx[:, :, None], idx[:, None, :])

    # -- numpy reference path (post-processing) -----------------------------------------------
    def segment_inputs(self, q, q_t):
        """Segment eccentricity, its rate, spin rate and stave velocity (any leading dims)."""
        qs = np.asarray(q, dtype=float)
        qts = np.asarray(q_t, dtype=float)
        qn = qs[..., : self.n_shaft].reshape(qs.shape[:-1] + (self.n_nodes, self.nc)) + self.node_ref
        qn_t = qts[..., : self.n_shaft].reshape(qts.shape[:-1] + (self.n_nodes, self.nc))
        R, omega, _ = node_kinematics(self.kind, qn, qn_t)
        r = np.einsum("...ij,...j->...i", R[..., self.seg_node, :, :], self.seg_off)
        om = omega[..., self.seg_node, :]
        p = qn[..., self.seg_node, 0:3] + r
        v = qn_t[..., self.seg_node, 0:3] + np.cross(om, r)
        e = p[..., 1:3] - self.bore
        return e, v[..., 1:3], om[..., 0], qts[..., self.n_shaft:][..., self.seg_stave]

    def state(self, q, q_t):
        """ContactState for coordinates q, q_t (any leading dims)."""
        e, ed, om, vst = self.segment_inputs(q, q_t)
        return contact_forces(e, ed, om, vst, self.law, self.cp, friction=self.friction)

    # -- per-step kernels --------------------------------------------------------------------------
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
        if not self.friction or self.law is None:
            z = [0.0] * len(vs_list)
            return z, z
        if self._mu_kernel is not None:
            return self._mu_kernel(vs_list, slope)
        v = np.array(vs_list)
        mu = signed_coefficient(self.law, v, self.cp.v_reg_m_s)
        dmu = signed_coefficient_slope(self.law, v, self.cp.v_reg_m_s) if slope else mu
        return np.asarray(mu, dtype=float).tolist(), np.asarray(dmu, dtype=float).tolist()

    def force(self, q, q_t):
        """Generalised force vector of the element (RHS) for coordinates q, q_t (ndarray)."""
        return np.array(self.force_list(q, q_t))

    def force_list(self, q, q_t):
        """:meth:`force` as a list of floats (the per-step kernel, fused; no numpy).

        Same arithmetic as :meth:`_segments` + :meth:`force`, evaluated node by node
        (the trigonometry of each node once) and with the friction law evaluated only
        for the segments in contact.
        """
        cp = self.cp
        clr, k, p, cd, dl, R = cp.clearance_m, cp.stiffness_n_m, cp.exponent, cp.damping_n_s_m, cp.onset_m, cp.radius_m
        kreg = self.k_reg_n_m
        lin = p == 1.0
        Q = [0.0] * self.n
        acc = []  # (b, ks, rx, ry, rz, ny, nz, fn, c0, s0, c1, s1) of segments in contact
        vsl = []
        for j, ref, segs in self._groups:
            b = 6 * j
            y, z = ref[1] + q[b + 1], ref[2] + q[b + 2]
            t0, t1, t2 = ref[3] + q[b + 3], ref[4] + q[b + 4], ref[5] + q[b + 5]
            c0, s0, c1, s1, c2, s2 = cos(t0), sin(t0), cos(t1), sin(t1), cos(t2), sin(t2)
            w0, w1, w2 = q_t[b + 3], q_t[b + 4], q_t[b + 5]
            vy, vz = q_t[b + 1], q_t[b + 2]
            ox, oy, oz = w0 + s1 * w2, c0 * w1 - c1 * s0 * w2, s0 * w1 + c0 * c1 * w2
            ux, uy, uz = c1 * c2, s0 * s1 * c2 + c0 * s2, -c0 * s1 * c2 + s0 * s2
            for a, by, bz, ks in segs:
                rx, ry, rz = a * ux, a * uy, a * uz
                ey, ez = y + ry - by, z + rz - bz
                em = sqrt(ey * ey + ez * ez)
                d = em - clr
                fn = 0.0
                if d > 0.0:
                    ny, nz = ey / em, ez / em
                    edy, edz = vy + oz * rx - ox * rz, vz + ox * ry - oy * rx
                    raw = (k * d if lin else k * d**p) + cd * (edy * ny + edz * nz)
                    if raw > 0.0:
                        if dl > 0.0 and d < dl:
                            x = d / dl
                            raw *= x * x * (3.0 - 2.0 * x)
                        fn = raw
                        acc.append((b, ks, rx, ry, rz, ny, nz, fn, c0, s0, c1, s1))
                        vsl.append(ox * R - edy * nz + edz * ny - q_t[ks])
                if kreg != 0.0:
                    fy, fz = -kreg * ey, -kreg * ez
                    mx, my, mz = ry * fz - rz * fy, -rx * fz, rx * fy
                    Q[b + 1] += fy
                    Q[b + 2] += fz
                    Q[b + 3] += mx
                    Q[b + 4] += c0 * my + s0 * mz
                    Q[b + 5] += s1 * mx - c1 * s0 * my + c0 * c1 * mz
        if not acc:
            return Q
        mu = self._mu(vsl, False)[0]
        for (b, ks, rx, ry, rz, ny, nz, fn, c0, s0, c1, s1), m in zip(acc, mu):
            ff = m * fn
            fy = -fn * ny + ff * nz  # t = (-nz, ny)
            fz = -fn * nz - ff * ny
            mx = ry * fz - rz * fy - ff * R
            my, mz = -rx * fz, rx * fy
            Q[b + 1] += fy
            Q[b + 2] += fz
            Q[b + 3] += mx
            Q[b + 4] += c0 * my + s0 * mz
            Q[b + 5] += s1 * mx - c1 * s0 * my + c0 * c1 * mz
            Q[ks] += ff
        return Q

    def __call__(self, mbs, t, itemNumber, q, q_t):
        self.calls += 1
        return self.force_list(q, q_t)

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

    def jacobian(self, q, q_t, f_q, f_v):
        """LHS Jacobian ``-(f_q dQ/dq + f_v dQ/dq_t)`` (Exudyn adds the constant matrices).

        Exact derivatives of the segment law; kinematics linearised about the current
        state (the lever-arm rotation times the force and the derivative of G are left
        out: they change Newton's convergence rate, not the solution). The products
        ``W D B`` of :meth:`jacobian_reference` written out with the sparsity of W and B
        (plain floats; segments out of contact without regularisation contribute nothing).
        """
        segs = self._segments(q, q_t)
        mu, dmu = self._mu([s[15] for s in segs], True)
        R, kreg = self.cp.radius_m, self.k_reg_n_m
        n = self.n_shaft + self.n_staves
        J = [[0.0] * n for _ in range(n)]
        for (j, ks, rx, ry, rz, ey, ez, edy, edz, em, ny, nz, fn, fdd, fdv, vs, nd, a), m, dm in zip(segs, mu, dmu):
            if fn == 0.0 and fdd == 0.0 and kreg == 0.0:
                continue
            c0, s0, c1, s1, c2, s2, ox = nd[4], nd[5], nd[6], nd[7], nd[8], nd[9], nd[10]
            inv = 1.0 / em if em > 0.0 else 0.0
            dny0, dny1 = (1.0 - ny * ny) * inv, -ny * nz * inv
            dnz0, dnz1 = dny1, (1.0 - nz * nz) * inv
            # segment law over the inputs (ey, ez, edy, edz, Om, vst)
            dfn = (fdd * ny + fdv * (edy * dny0 + edz * dnz0), fdd * nz + fdv * (edy * dny1 + edz * dnz1),
                   fdv * ny, fdv * nz, 0.0, 0.0)
            fdm = fn * dm
            dvs = (-edy * dnz0 + edz * dny0, -edy * dnz1 + edz * dny1, -nz, ny, R, -1.0)
            dff = [m * dfn[i] + fdm * dvs[i] for i in range(6)]
            ff = m * fn
            dfy = [-dfn[i] * ny + dff[i] * nz for i in range(6)]
            dfz = [-dfn[i] * nz - dff[i] * ny for i in range(6)]
            dfy[0] += -fn * dny0 + ff * dnz0 - kreg
            dfy[1] += -fn * dny1 + ff * dnz1
            dfz[0] += -fn * dnz0 - ff * dny0
            dfz[1] += -fn * dnz1 - ff * dny1 - kreg
            # input rows of B = f_q Bq + f_v Bv over the angle columns (th0, th1, th2)
            duy = (-nd[15], s0 * c1 * c2, -s0 * s1 * s2 + c0 * c2)
            duz = (nd[14], -c0 * c1 * c2, c0 * s1 * s2 + s0 * c2)
            g0, g1, g2 = (1.0, 0.0, s1), (0.0, c0, -c1 * s0), (0.0, s0, c0 * c1)
            fa = f_q * a
            b0 = [fa * duy[c] for c in range(3)]
            b1 = [fa * duz[c] for c in range(3)]
            b2 = [-ox * fa * duz[c] + f_v * (g2[c] * rx - g0[c] * rz) for c in range(3)]
            b3 = [ox * fa * duy[c] + f_v * (g0[c] * ry - g1[c] * rx) for c in range(3)]
            b4 = [f_v * g0[c] for c in range(3)]
            rows = []
            for D in (dfy, dfz, dff):
                d0, d1, d2, d3, d4, d5 = D
                rows.append((d0 * f_q + d2 * f_v, d1 * f_q + d3 * f_v,
                             d0 * b0[0] + d1 * b1[0] + d2 * b2[0] + d3 * b3[0] + d4 * b4[0],
                             d0 * b0[1] + d1 * b1[1] + d2 * b2[1] + d3 * b3[1] + d4 * b4[1],
                             d0 * b0[2] + d1 * b1[2] + d2 * b2[2] + d3 * b3[2] + d4 * b4[2],
                             d5 * f_v))
            Ry, Rz, Rf = rows  # d(fy, fz, ff) over the coordinates (y, z, th0, th1, th2, stave); tx = -R ff
            b = j * 6
            cols = (b + 1, b + 2, b + 3, b + 4, b + 5, ks)
            w40, w41 = s0 * rx, -c0 * rx
            w50, w51 = -s1 * rz + c0 * c1 * rx, s1 * ry + c1 * s0 * rx
            J1, J2, J3, J4, J5, Js = J[b + 1], J[b + 2], J[b + 3], J[b + 4], J[b + 5], J[ks]
            for c, col in enumerate(cols):
                y_, z_, f_ = Ry[c], Rz[c], Rf[c]
                t_ = -R * f_
                J1[col] -= y_
                J2[col] -= z_
                J3[col] -= -rz * y_ + ry * z_ + t_
                J4[col] -= w40 * y_ + w41 * z_
                J5[col] -= w50 * y_ + w51 * z_ + s1 * t_
                Js[col] -= f_
        return np.array(J)

    def jacobian_uf(self, mbs, t, itemNumber, q, q_t, fODE2, fODE2_t):
        self.jac_calls += 1
        return self.jacobian(q, q_t, fODE2, fODE2_t)


class _PartitionedBearingEvaluator(_BearingEvaluator):
    """Bearing element of ``stave_coupling="partitioned"``: shaft coordinates only.

    The staves live in a :class:`rotorbearing.multibody.staves.StaveSubstepper`; the
    segment friction coefficients ``mu_seg`` are given for the step (set by the
    sub-stepper after each accepted step), so the friction force ``mu_i F_n,i(q)`` keeps
    the normal force implicit and has no derivative with respect to the sliding speed.
    ``stave_v`` holds the current stave velocities (post-processing of the static state).
    """

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self.n = self.n_shaft
        self.mu_seg = [0.0] * len(self._seg)
        self.stave_v = [0.0] * self.n_staves
        groups = {}
        for i, (j, a, by, bz, _ks) in enumerate(self._seg):
            groups.setdefault(j, []).append((a, by, bz, i))
        self._pgroups = [(j, self._ref[j], tuple(g)) for j, g in sorted(groups.items())]

    def _mu(self, vs_list, slope):
        if not self.friction or self.law is None:
            z = [0.0] * len(vs_list)
            return z, z
        return list(self.mu_seg), [0.0] * len(vs_list)

    def stave_inputs(self, q, q_t):
        """Segment normal force F_n [N] and journal surface speed along t, Omega R + e_dot . t [m/s]."""
        cp = self.cp
        clr, k, p, cd, dl, R = cp.clearance_m, cp.stiffness_n_m, cp.exponent, cp.damping_n_s_m, cp.onset_m, cp.radius_m
        lin = p == 1.0
        ns = len(self._seg)
        fns, ws = [0.0] * ns, [0.0] * ns
        for j, ref, segs in self._pgroups:
            b = 6 * j
            y, z = ref[1] + q[b + 1], ref[2] + q[b + 2]
            t0, t1, t2 = ref[3] + q[b + 3], ref[4] + q[b + 4], ref[5] + q[b + 5]
            c0, s0, c1, s1, c2, s2 = cos(t0), sin(t0), cos(t1), sin(t1), cos(t2), sin(t2)
            w0, w1, w2 = q_t[b + 3], q_t[b + 4], q_t[b + 5]
            vy, vz = q_t[b + 1], q_t[b + 2]
            ox, oy, oz = w0 + s1 * w2, c0 * w1 - c1 * s0 * w2, s0 * w1 + c0 * c1 * w2
            ux, uy, uz = c1 * c2, s0 * s1 * c2 + c0 * s2, -c0 * s1 * c2 + s0 * s2
            for a, by, bz, i in segs:
                rx, ry, rz = a * ux, a * uy, a * uz
                ey, ez = y + ry - by, z + rz - bz
                em = sqrt(ey * ey + ez * ez)
                ny, nz = (ey / em, ez / em) if em > 0.0 else (0.0, -1.0)
                edy, edz = vy + oz * rx - ox * rz, vz + ox * ry - oy * rx
                ws[i] = ox * R - edy * nz + edz * ny
                d = em - clr
                if d > 0.0:
                    raw = (k * d if lin else k * d**p) + cd * (edy * ny + edz * nz)
                    if raw > 0.0:
                        if dl > 0.0 and d < dl:
                            x = d / dl
                            raw *= x * x * (3.0 - 2.0 * x)
                        fns[i] = raw
        return fns, ws

    def force_list(self, q, q_t):
        """Generalised force on the shaft coordinates (list): contact, given-mu friction, k_reg."""
        cp = self.cp
        clr, k, p, cd, dl, R = cp.clearance_m, cp.stiffness_n_m, cp.exponent, cp.damping_n_s_m, cp.onset_m, cp.radius_m
        kreg = self.k_reg_n_m
        lin = p == 1.0
        fric = self.friction and self.law is not None
        mus = self.mu_seg
        Q = [0.0] * self.n
        for j, ref, segs in self._pgroups:
            b = 6 * j
            y, z = ref[1] + q[b + 1], ref[2] + q[b + 2]
            t0, t1, t2 = ref[3] + q[b + 3], ref[4] + q[b + 4], ref[5] + q[b + 5]
            c0, s0, c1, s1, c2, s2 = cos(t0), sin(t0), cos(t1), sin(t1), cos(t2), sin(t2)
            w0, w1, w2 = q_t[b + 3], q_t[b + 4], q_t[b + 5]
            vy, vz = q_t[b + 1], q_t[b + 2]
            ox, oy, oz = w0 + s1 * w2, c0 * w1 - c1 * s0 * w2, s0 * w1 + c0 * c1 * w2
            ux, uy, uz = c1 * c2, s0 * s1 * c2 + c0 * s2, -c0 * s1 * c2 + s0 * s2
            for a, by, bz, i in segs:
                rx, ry, rz = a * ux, a * uy, a * uz
                ey, ez = y + ry - by, z + rz - bz
                em = sqrt(ey * ey + ez * ez)
                d = em - clr
                fy = fz = mxf = 0.0
                if d > 0.0:
                    ny, nz = ey / em, ez / em
                    edy, edz = vy + oz * rx - ox * rz, vz + ox * ry - oy * rx
                    raw = (k * d if lin else k * d**p) + cd * (edy * ny + edz * nz)
                    if raw > 0.0:
                        if dl > 0.0 and d < dl:
                            x = d / dl
                            raw *= x * x * (3.0 - 2.0 * x)
                        ff = mus[i] * raw if fric else 0.0
                        fy = -raw * ny + ff * nz
                        fz = -raw * nz - ff * ny
                        mxf = -ff * R
                if kreg != 0.0:
                    fy -= kreg * ey
                    fz -= kreg * ez
                if fy != 0.0 or fz != 0.0 or mxf != 0.0:
                    mx = ry * fz - rz * fy + mxf
                    my, mz = -rx * fz, rx * fy
                    Q[b + 1] += fy
                    Q[b + 2] += fz
                    Q[b + 3] += mx
                    Q[b + 4] += c0 * my + s0 * mz
                    Q[b + 5] += s1 * mx - c1 * s0 * my + c0 * c1 * mz
        return Q

    def _extend(self, q, q_t):
        return list(q) + [0.0] * self.n_staves, list(q_t) + list(self.stave_v)

    def jacobian(self, q, q_t, f_q, f_v):
        """LHS Jacobian over the shaft coordinates (mu given: no sliding-speed derivative)."""
        qe, qte = self._extend(q, q_t)
        ns = self.n_shaft
        return super().jacobian(qe, qte, f_q, f_v)[:ns, :ns]

    def jacobian_reference(self, q, q_t, f_q, f_v):
        qe, qte = self._extend(q, q_t)
        ns = self.n_shaft
        return super().jacobian_reference(qe, qte, f_q, f_v)[:ns, :ns]


#: ``"monolithic"``: staves are Exudyn coordinates of the bearing element (one implicit
#: Newton iteration for shaft and staves); ``"partitioned"``: staves integrated by
#: :class:`rotorbearing.multibody.staves.StaveSubstepper` between accepted shaft steps.
STAVE_COUPLINGS = ("monolithic", "partitioned")


def add_stern_bearing_at(
    mbs,
    params,
    segment_nodes,
    segment_offsets_m,
    law,
    *,
    onset_m=DEFAULT_ONSET_M,
    friction=True,
    hold_staves=False,
    analytic_jacobian=True,
    ground_marker=None,
    stave_coupling="monolithic",
    stave_tol_v_m_s=None,
):
    """Add the stern-bearing element for given shaft nodes at the segment centres.

    Parameters
    ----------
    mbs : exudyn.MainSystem
    params : MultibodyParams
    segment_nodes : sequence of int
        Shaft node carrying each segment centre.
    segment_offsets_m : array_like (n_seg, 3)
        Local offset of each segment centre from the node's reference point [m].
    law : FrictionLaw or None
    onset_m : float
        Contact onset smoothing depth [m] (see :mod:`rotorbearing.multibody.contact`).
    friction : bool
        False: frictionless contact (static equilibrium).
    hold_staves : bool
        Constrain the stave coordinates to zero (staves held).
    analytic_jacobian : bool
        Supply the segment-space Jacobian user function (else Exudyn differentiates
        the force user function numerically).
    ground_marker : int, optional
        Ground coordinate marker for held staves (default: a new ground node).
    stave_coupling : {"monolithic", "partitioned"}
        Staves as coordinates of the element, or integrated outside Exudyn's Newton
        iteration (:mod:`rotorbearing.multibody.staves`; needs
        :func:`rotorbearing.multibody.simulate.run_dynamic`, which installs the step hook).
    stave_tol_v_m_s : float, optional
        ``"partitioned"``: local velocity error tolerance of the stave sub-steps [m/s]
        (default :data:`rotorbearing.multibody.staves.DEFAULT_TOL_V_M_S`).

    Returns
    -------
    SternBearingSystem
    """
    import exudyn as exu
    import exudyn.itemInterface as ei

    from rotorbearing._validation import check_choice

    check_choice("stave_coupling", stave_coupling, STAVE_COUPLINGS)
    partitioned = stave_coupling == "partitioned"
    seg_nodes = [int(n) for n in segment_nodes]
    n_seg = len(seg_nodes)
    offs = np.asarray(segment_offsets_m, dtype=float).reshape(n_seg, 3)
    shaft_nodes = sorted(set(seg_nodes))
    kinds = {mbs.GetNode(n)["nodeType"] for n in shaft_nodes}
    if len(kinds) != 1 or next(iter(kinds)) not in _NODE_KINDS:
        raise ValueError(f"stern bearing needs shaft nodes of one type in {sorted(_NODE_KINDS)}, got {sorted(kinds)}")
    kind, nc = _NODE_KINDS[next(iter(kinds))]
    node_ref = np.array([mbs.GetNodeParameter(n, "referenceCoordinates") for n in shaft_nodes], dtype=float)
    seg_node_index = np.array([shaft_nodes.index(n) for n in seg_nodes])

    st = params.stave
    n_staves = 1 if st.lumped else n_seg
    seg_stave = np.zeros(n_seg, dtype=int) if st.lumped else np.arange(n_seg)
    stave_mass, stave_k, stave_c = params.stave_modal()
    cp = contact_law_params(params, onset_m=onset_m)
    bore = bore_centres_m(params)
    OVT = exu.OutputVariableType
    stepper = None
    if partitioned:
        from rotorbearing.multibody.staves import DEFAULT_TOL_V_M_S, StaveSubstepper

        stave_nodes = []
        ev = _PartitionedBearingEvaluator(kind, nc, len(shaft_nodes), n_staves, node_ref, seg_node_index, offs,
                                          seg_stave, bore, cp, law, friction)
        stepper = StaveSubstepper(seg_stave, stave_mass, stave_k, stave_c, law, cp.v_reg_m_s, friction=friction,
                                  held=hold_staves,
                                  tol_v_m_s=DEFAULT_TOL_V_M_S if stave_tol_v_m_s is None else stave_tol_v_m_s)
        ev.mu_seg = stepper.mu_seg  # shared list: the sub-stepper updates it in place
        ev.stave_v = stepper.v
        kwargs = {"jacobianUserFunction": ev.jacobian_uf} if analytic_jacobian else {}
        obj = mbs.AddObject(ei.ObjectGenericODE2(
            nodeNumbers=list(shaft_nodes),
            forceUserFunction=ev,
            visualization={"show": False, "color": [-1.0, -1.0, -1.0, -1.0], "triangleMesh": [],
                           "showNodes": False, "graphicsDataUserFunction": 0},
            **kwargs,
        ))
        stave_sensors = {"x": [], "v": [], "a": []}
    else:
        stave_nodes = [
            mbs.AddNode(ei.NodeGenericODE2(referenceCoordinates=[0.0], initialCoordinates=[0.0],
                                           initialCoordinates_t=[0.0], numberOfODE2Coordinates=1))
            for _ in range(n_staves)
        ]
        ev = _BearingEvaluator(kind, nc, len(shaft_nodes), n_staves, node_ref, seg_node_index, offs, seg_stave,
                               bore, cp, law, friction)
        n = ev.n
        M = np.zeros((n, n))
        K = np.zeros((n, n))
        D = np.zeros((n, n))
        for i in range(n_staves):
            k = ev.n_shaft + i
            M[k, k], K[k, k], D[k, k] = stave_mass, stave_k, stave_c
        kwargs = {}
        if analytic_jacobian:
            kwargs["jacobianUserFunction"] = ev.jacobian_uf
        obj = mbs.AddObject(ei.ObjectGenericODE2(
            nodeNumbers=list(shaft_nodes) + stave_nodes,
            massMatrix=exu.MatrixContainer(M),
            stiffnessMatrix=exu.MatrixContainer(K),
            dampingMatrix=exu.MatrixContainer(D),
            forceUserFunction=ev,
            visualization={"show": False, "color": [-1.0, -1.0, -1.0, -1.0], "triangleMesh": [],
                           "showNodes": False, "graphicsDataUserFunction": 0},
            **kwargs,
        ))
        if hold_staves:
            if ground_marker is None:
                gnode = mbs.AddNode(ei.NodePointGround(referenceCoordinates=[0.0, 0.0, 0.0]))
                ground_marker = mbs.AddMarker(ei.MarkerNodeCoordinate(nodeNumber=gnode, coordinate=0))
            for sn in stave_nodes:
                m = mbs.AddMarker(ei.MarkerNodeCoordinate(nodeNumber=sn, coordinate=0))
                mbs.AddObject(ei.ObjectConnectorCoordinate(markerNumbers=[ground_marker, m]))
        stave_sensors = {
            key: [mbs.AddSensor(ei.SensorNode(nodeNumber=sn, outputVariableType=ovt, storeInternal=True,
                                              writeToFile=False)) for sn in stave_nodes]
            for key, ovt in (("x", OVT.Coordinates), ("v", OVT.Coordinates_t), ("a", OVT.Coordinates_tt))
        }
    node_sensors = {
        key: [mbs.AddSensor(ei.SensorNode(nodeNumber=nn, outputVariableType=ovt, storeInternal=True,
                                          writeToFile=False)) for nn in shaft_nodes]
        for key, ovt in (("q", OVT.Coordinates), ("q_t", OVT.Coordinates_t))
    }
    return SternBearingSystem(
        object_number=obj,
        shaft_nodes=tuple(shaft_nodes),
        stave_nodes=tuple(stave_nodes),
        segment_x_m=np.asarray(params.segment_centres_m()),
        segment_node_index=seg_node_index,
        segment_offsets_m=offs,
        segment_stave_index=seg_stave,
        bore_m=bore,
        node_kind=kind,
        node_reference=node_ref,
        contact=cp,
        law=law,
        friction=friction,
        stave_sensors=stave_sensors,
        node_sensors=node_sensors,
        user_function=ev,
        stave_stepper=stepper,
    )


def add_stern_bearing(mbs, system, params, law, **kwargs):
    """Add the stern bearing to a shaft built by :func:`rotorbearing.multibody.shaft.add_shaft_system`.

    The segment centres come from ``params.segment_centres_m()``; the carrying nodes and
    offsets from :func:`rotorbearing.multibody.shaft.shaft_node_at`. Keyword arguments go
    to :func:`add_stern_bearing_at`.
    """
    from rotorbearing.multibody.shaft import shaft_node_at

    nodes, offs = [], []
    for x in params.segment_centres_m():
        node, off = shaft_node_at(system, x)
        nodes.append(node)
        offs.append(np.broadcast_to(np.asarray(off, dtype=float), (3,)) if np.ndim(off) else [float(off), 0.0, 0.0])
    return add_stern_bearing_at(mbs, params, nodes, offs, law, **kwargs)


def evaluate_bearing(bearing: SternBearingSystem, q_nodes, q_t_nodes, stave_v):
    """Contact state from recorded node coordinates (vectorised over time).

    Parameters
    ----------
    bearing : SternBearingSystem
    q_nodes, q_t_nodes : ndarray (n_t, n_nodes, nc)
        Displacement coordinates (without reference) and velocities of the shaft nodes.
    stave_v : ndarray (n_t, n_staves)
        Stave velocities [m/s].

    Returns
    -------
    ContactState
        With leading time axis, e.g. ``normal_force_n`` of shape (n_t, n_seg).
    """
    ev = bearing.user_function
    n_t = np.shape(q_nodes)[0]
    if bearing.stave_stepper is not None and np.size(stave_v) == 0:
        # partitioned staves have no Exudyn nodes: the current sub-stepper velocities
        stave_v = np.tile(np.asarray(bearing.stave_stepper.v, dtype=float), (n_t, 1))
    q = np.concatenate([np.reshape(q_nodes, (n_t, -1)), np.zeros((n_t, ev.n_staves))], axis=1)
    q_t = np.concatenate([np.reshape(q_t_nodes, (n_t, -1)), np.reshape(stave_v, (n_t, ev.n_staves))], axis=1)
    return ev.state(q, q_t)
