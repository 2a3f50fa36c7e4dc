"""The stern-bearing element's numbers: force, Jacobian, stave inputs and recorded states.

:class:`BearingKernel` holds the element's tables (nodes, segments, bore, contact
constants, friction kernel spec) and calls the compiled kernels of
:mod:`rotorbearing.kernels.bearing`; :mod:`rotorbearing.multibody.bearing_object` puts it into
Exudyn as the user functions of an ``ObjectGenericODE2``.
"""

from __future__ import annotations

import numpy as np

from rotorbearing.kernels.bearing import bearing_force, bearing_jacobian, segment_series, stave_inputs
from rotorbearing.kernels.contact import CPAR_FIELDS
from rotorbearing.kernels.friction import NO_FRICTION

__all__ = ["BearingKernel"]


class BearingKernel:
    """Force, Jacobian, stave inputs and recorded states of the bearing element (compiled).

    Parameters
    ----------
    n_nodes : int
        Shaft nodes of the element (Tait-Bryan xyz rigid-body nodes, 6 coordinates each).
    n_staves : int
        Staves.
    node_ref : array_like (n_nodes, 6)
        Reference coordinates of the nodes.
    seg_node, seg_stave : array_like of int (n_seg,)
        Node (index into the element's nodes) and stave of every segment.
    seg_off : array_like (n_seg, 3)
        Local offset of each segment centre from its node [m] (axial only).
    bore : array_like (n_seg, 2)
        Bore centre (y, z) at each segment [m].
    cp : ContactLawParams
    law : FrictionLaw or None
        Any law with a compiled kernel (every law of :mod:`rotorbearing.friction`).
    friction : bool
        False: frictionless contact.
    monolithic : bool
        True: the stave velocities are element coordinates (after the 6 n_nodes shaft
        coordinates) and the friction coefficient follows the law at the sliding speed;
        False (partitioned): the element has the shaft coordinates only and the segment
        friction coefficients ``mu_seg`` are given (set by the stave sub-stepper).
    segment_area_m2 : float
        Projected segment area [m^2] (contact pressure ``F_n / area`` for the friction law).
    housing : bool
        True: the bore moves with a housing whose (y, z) displacement are the element's
        last two coordinates (:mod:`rotorbearing.multibody.housing`); the housing receives
        the segments' normal forces and the staves' reactions (``stave_reaction``, or the
        friction forces when ``held_staves``).
    held_staves : bool
        The staves are held (their reaction is the friction force itself).

    Attributes
    ----------
    k_reg_n_m : float
        Regularising lateral stiffness to the bore centre per segment [N/m] (static solves only).
    mu_seg : ndarray (n_seg,)
        Partitioned coupling: the friction coefficients held over the step.
    stave_v : ndarray (n_staves,)
        Partitioned coupling: current stave velocities (post-processing of the static state).
    stave_reaction : ndarray (n_staves,)
        With a housing: each stave's spring and damper force on it along the sliding
        direction [N], held over the step (set by the stave sub-stepper).
    """

    def __init__(self, n_nodes, n_staves, node_ref, seg_node, seg_off, seg_stave, bore, cp, law, friction, *,
                 monolithic=True, segment_area_m2=1.0, housing=False, held_staves=False):
        self.nc = 6
        self.n_nodes, self.n_staves = int(n_nodes), int(n_staves)
        self.n_shaft = 6 * self.n_nodes
        self.monolithic = bool(monolithic)
        self.housing = bool(housing)
        self.n = self.n_shaft + (self.n_staves if self.monolithic else 0) + (2 if self.housing else 0)
        self.hb = self.n - 2 if self.housing else -1
        self.stave_reaction = np.zeros(self.n_staves)
        self._react_on = self.housing and not bool(held_staves)
        self.node_ref = np.ascontiguousarray(node_ref, dtype=float).reshape(self.n_nodes, 6)
        self.seg_node = np.asarray(seg_node, dtype=np.int64)
        self.seg_off = np.asarray(seg_off, dtype=float)
        self.seg_stave = np.asarray(seg_stave, dtype=np.int64)
        self.bore = np.asarray(bore, dtype=float)
        if np.any(np.abs(self.seg_off[:, 1:]) > 0.0):
            raise ValueError("the bearing kernels need axial segment offsets")
        self.cp, self.law = cp, law
        self.area = float(segment_area_m2)
        self.friction = friction
        self._film = True
        self.k_reg_n_m = 0.0  # also sets the kernels' constants vector
        self.calls = 0
        self.jac_calls = 0
        ks = self.seg_stave + (self.n_shaft if self.monolithic else 0)
        self._seg_idx = np.ascontiguousarray(np.stack([self.seg_node, ks], axis=1), dtype=np.int64)
        self._seg_geo = np.ascontiguousarray(np.column_stack([self.seg_off[:, 0], self.bore]), dtype=float)
        self.mu_seg = np.zeros(len(self.seg_node))
        self.stave_v = np.zeros(self.n_staves)
        self._fn = np.zeros(len(self.seg_node))
        self._w = np.zeros(len(self.seg_node))

    @property
    def friction(self):
        return self._friction

    @friction.setter
    def friction(self, on):
        self._friction = bool(on)
        self._spec = self.law.kernel() if (self._friction and self.law is not None) else NO_FRICTION

    @property
    def k_reg_n_m(self):
        return self._k_reg

    @k_reg_n_m.setter
    def k_reg_n_m(self, value):
        self._k_reg = float(value)
        self._cpar_arr = self.cp.as_array(k_reg_n_m=self._k_reg, area_m2=self.area)
        if not self._film:
            self._cpar_arr[CPAR_FIELDS.index("film_n_s_m2")] = 0.0

    @property
    def film(self):
        """Whether the water film of the lands acts (False: its coefficient is 0 in the kernels' constants; the
        steady-sliding solve, :mod:`rotorbearing.multibody.steady_sliding`)."""
        return self._film

    @film.setter
    def film(self, on):
        self._film = bool(on)
        self.k_reg_n_m = self._k_reg  # rebuilds the constants vector

    def _cpar(self):
        return self._cpar_arr

    # -- per-step kernels (Exudyn user functions) -------------------------------------------
    def force(self, q, q_t):
        """Generalised force vector of the element (RHS) for coordinates q, q_t [ndarray (n,)]."""
        code, coef = self._spec
        return bearing_force(np.asarray(q, dtype=float), np.asarray(q_t, dtype=float), self.node_ref,
                             self._seg_idx, self._seg_geo, self._cpar(), code, coef, self.mu_seg,
                             self.monolithic, self.n, self.hb, self.stave_reaction, self._react_on)

    def __call__(self, mbs, t, itemNumber, q, q_t):
        self.calls += 1
        return self.force(q, q_t)

    def jacobian(self, q, q_t, f_q, f_v):
        """LHS Jacobian ``-(f_q dQ/dq + f_v dQ/dq_t)`` (Exudyn adds the constant matrices)."""
        code, coef = self._spec
        return bearing_jacobian(np.asarray(q, dtype=float), np.asarray(q_t, dtype=float), float(f_q), float(f_v),
                                self.node_ref, self._seg_idx, self._seg_geo, self._cpar(), code, coef, self.mu_seg,
                                self.monolithic, self.n, self.hb, self.stave_reaction, self._react_on)

    def jacobian_uf(self, mbs, t, itemNumber, q, q_t, fODE2, fODE2_t):
        self.jac_calls += 1
        return self.jacobian(q, q_t, fODE2, fODE2_t)

    def stave_inputs(self, q, q_t):
        """Segment normal force F_n [N] and journal surface speed along t, Omega R + e_dot . t [m/s]."""
        stave_inputs(np.asarray(q, dtype=float), np.asarray(q_t, dtype=float), self.node_ref, self._seg_idx,
                     self._seg_geo, self._cpar(), self._fn, self._w, self.hb)
        return self._fn, self._w

    # -- recorded states (post-processing) -----------------------------------------------------
    def segment_inputs(self, q, q_t, housing=None):
        """Segment eccentricity (..., n_seg, 2), its rate, spin rate and stave velocity (any leading dims).

        ``q``, ``q_t``: element coordinates (..., n_shaft [+ n_staves]); for the partitioned
        coupling the stave velocities are taken from the trailing ``n_staves`` entries of
        ``q_t`` when present, else from ``stave_v``. ``housing``: (displacement, velocity)
        of the housing, arrays (..., 2) [m], [m/s] (None: fixed bore).
        """
        qs = np.asarray(q, dtype=float)
        qts = np.asarray(q_t, dtype=float)
        lead = qs.shape[:-1]
        Q = np.ascontiguousarray(qs[..., : self.n_shaft].reshape(-1, self.n_shaft))
        QT = np.ascontiguousarray(qts[..., : self.n_shaft].reshape(-1, self.n_shaft))
        if housing is None:
            hq = hqt = np.zeros((Q.shape[0], 2))
        else:
            hq, hqt = (np.ascontiguousarray(np.broadcast_to(h, lead + (2,)), dtype=float).reshape(-1, 2)
                       for h in housing)
        ey, ez, edy, edz, om = segment_series(Q, QT, self.node_ref, self._seg_idx, self._seg_geo, hq, hqt)
        if qts.shape[-1] > self.n_shaft:
            vst = qts[..., self.n_shaft:].reshape(-1, self.n_staves)[:, self.seg_stave]
        else:
            vst = np.broadcast_to(self.stave_v[self.seg_stave], ey.shape)
        shp = lead + (len(self.seg_node),)
        return (np.stack([ey, ez], axis=-1).reshape(shp + (2,)), np.stack([edy, edz], axis=-1).reshape(shp + (2,)),
                om.reshape(shp), np.asarray(vst).reshape(shp))

    def state(self, q, q_t, housing=None):
        """ContactState for element coordinates q, q_t (any leading dims); ``housing`` as in
        :meth:`segment_inputs`."""
        e, ed, om, vst = self.segment_inputs(q, q_t, housing)
        from rotorbearing.multibody.contact_law import contact_state

        return contact_state(e, ed, om, vst, self._spec, self.cp, area_m2=self.area)
