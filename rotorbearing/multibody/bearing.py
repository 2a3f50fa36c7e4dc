"""The stern bearing in Exudyn: contact segments, friction and staves in one element.

All segments are evaluated together by one ``ObjectGenericODE2`` whose nodes are the
shaft's rigid-body nodes that carry the segment centres plus one ``NodeGenericODE2``
(1 coordinate) per stave. The stave mass, stiffness and damping are the element's
constant matrices; the contact and friction law is its force user function. Force,
Jacobian, stave inputs and the post-processing of recorded states are the compiled
kernels of :mod:`rotorbearing.kernels.bearing` (numba), built from the one segment
kinematics and contact law of :mod:`rotorbearing.kernels.contact` and the friction kernel
of the law. The Jacobian has the exact derivatives of the segment law with respect to
the segment inputs (e, e_dot, Omega, v_stave), mapped to the node coordinates with the
kinematic Jacobians (the rotation-dependence of the lever arms times the force, a small
geometric term, is left out: the residual is exact, only Newton's convergence rate
depends on the Jacobian). Exudyn's own numerical Jacobian of the same element was 10x
slower (see benchmarks/README.md).

Kinematics. A segment centre sits on the shaft axis at local offset ``a`` from the
body reference point of node j: ``p = p_j + R_j a``, ``v = v_j + omega_j x (R_j a)``.
The spin rate used in the sliding speed is the body's actual angular velocity about
+x (``omega_j . e_x``), so the torsional vibration of the shaft enters the sliding
speed. Generalised forces of a force F at p and a torque T about x:
``Q_pos = F``, ``Q_rot = G_j^T (R_j a x F + T e_x)`` with ``omega = G theta_dot``.

Node types: the kernels need ``RigidBodyRxyz`` (Tait-Bryan xyz) nodes, which the shaft of
:mod:`rotorbearing.multibody.shaft` uses.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from rotorbearing.multibody.bearing_element import BearingKernel
from rotorbearing.multibody.component import Component, interp_columns, stored
from rotorbearing.multibody.contact import contact_law_params

__all__ = [
    "K_REG_SEQUENCE",
    "SternBearing",
    "SternBearingSystem",
    "BearingKernel",
    "bearing_state_now",
    "add_stern_bearing",
    "add_stern_bearing_at",
    "bore_centres_m",
    "evaluate_bearing",
]

_NODE_KINDS = {"RigidBodyRxyz": ("rxyz", 6)}


def bore_centres_m(params):
    """Bore centre (y, z) at every segment centre [m], shape (n_seg, 2).

    ``offset + slope * (x_i - x_mid)`` with the offsets and slopes of
    ``params.stern_bearing`` and x_mid the bearing's mid-length.
    """
    sb = params.stern_bearing
    dx = np.asarray(params.segment_centres_m()) - params.bearing_centre_m
    return np.stack([sb.bore_offset_y_m + sb.bore_slope_y * dx, sb.bore_offset_z_m + sb.bore_slope_z * dx], axis=-1)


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
        ``"rxyz"`` (the only node type the kernels take).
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
    housing_node : int or None
        The housing's node, the element's last (None: the bore is fixed).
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
    housing_node: int | None = None

    @property
    def n_segments(self) -> int:
        return len(self.segment_x_m)

    @property
    def n_staves(self) -> int:
        if self.stave_stepper is not None:
            return self.stave_stepper.n_staves
        return len(self.stave_nodes)


#: ``"monolithic"``: staves are Exudyn coordinates of the bearing element (one implicit
#: Newton iteration for shaft and staves); ``"partitioned"``: staves integrated by
#: :class:`rotorbearing.multibody.staves.StaveSubstepper` between accepted shaft steps.
STAVE_COUPLINGS = ("monolithic", "partitioned")


def add_stern_bearing_at(mbs, params, segment_nodes, segment_offsets_m, law, *, friction=True, ground_marker=None,
                         housing_node=None):
    """Add the stern-bearing element for given shaft nodes at the segment centres.

    Everything that changes a result comes from ``params``: the contact law
    (``stern_bearing``, including ``onset_m``), the staves (``stave``, ``stave.held``),
    the coupling (``solver.stave_coupling``: ``"monolithic"``, the staves are coordinates
    of the element; ``"partitioned"``, they are integrated between accepted shaft steps by
    :mod:`rotorbearing.multibody.staves` with ``solver.stave_tol_v_m_s``, which needs
    :func:`rotorbearing.multibody.simulate.run_dynamic` to install the step hook) and
    ``solver.analytic_jacobian``.

    Parameters
    ----------
    mbs : exudyn.MainSystem
    params : MultibodyParams
    segment_nodes : sequence of int
        Shaft node carrying each segment centre.
    segment_offsets_m : array_like (n_seg, 3)
        Local offset of each segment centre from the node's reference point [m].
    law : FrictionLaw or None
    friction : bool
        False: frictionless contact (static equilibrium).
    ground_marker : int, optional
        Ground coordinate marker for held staves (default: a new ground node).
    housing_node : int, optional
        The housing's node (:mod:`rotorbearing.multibody.housing`): the bore moves with it
        and the segment and stave reactions act on it (partitioned coupling only). None:
        the bore is fixed to ground.

    Returns
    -------
    SternBearingSystem
    """
    import exudyn as exu
    import exudyn.itemInterface as ei

    from rotorbearing._validation import check_choice

    stave_coupling = params.solver.stave_coupling
    check_choice("solver.stave_coupling", stave_coupling, STAVE_COUPLINGS)
    partitioned = stave_coupling == "partitioned"
    seg_nodes = [int(n) for n in segment_nodes]
    n_seg = len(seg_nodes)
    offs = np.asarray(segment_offsets_m, dtype=float).reshape(n_seg, 3)
    shaft_nodes = sorted(set(seg_nodes))
    kinds = {mbs.GetNode(n)["nodeType"] for n in shaft_nodes}
    if len(kinds) != 1 or next(iter(kinds)) not in _NODE_KINDS:
        raise ValueError(f"the stern bearing kernels need shaft nodes of one type in {sorted(_NODE_KINDS)}, "
                         f"got {sorted(kinds)}")
    kind, nc = _NODE_KINDS[next(iter(kinds))]
    area = params.segment_area_m2
    node_ref = np.array([mbs.GetNodeParameter(n, "referenceCoordinates") for n in shaft_nodes], dtype=float)
    seg_node_index = np.array([shaft_nodes.index(n) for n in seg_nodes])

    st = params.stave
    n_staves = 1 if st.lumped else n_seg
    seg_stave = np.zeros(n_seg, dtype=int) if st.lumped else np.arange(n_seg)
    cp = contact_law_params(params)
    bore = bore_centres_m(params)
    OVT = exu.OutputVariableType
    stepper = None
    if housing_node is not None and (not partitioned or st.lumped):
        raise ValueError("a bearing housing needs the partitioned stave coupling and distributed staves")
    kernel_args = (len(shaft_nodes), n_staves, node_ref, seg_node_index, offs, seg_stave, bore, cp, law, friction)
    if partitioned:
        obj, ev, stepper = _add_partitioned_element(mbs, params, kernel_args, shaft_nodes, housing_node, area, law,
                                                    friction, cp)
        stave_nodes, stave_sensors = [], {"x": [], "v": [], "a": []}
    else:
        obj, ev, stave_nodes, stave_sensors = _add_monolithic_element(mbs, params, kernel_args, shaft_nodes, n_staves,
                                                                      area, ground_marker)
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
        housing_node=None if housing_node is None else int(housing_node),
    )


def _add_partitioned_element(mbs, params, kernel_args, shaft_nodes, housing_node, area, law, friction, cp):
    """:func:`add_stern_bearing_at`'s element, partitioned: a StaveSubstepper, not Exudyn, integrates the
    staves and shares its friction coefficients, velocities and reactions. -> (object, kernel, stepper)"""
    import exudyn.itemInterface as ei

    from rotorbearing.multibody.staves import StaveSubstepper

    st = params.stave
    hold_staves = st.held
    analytic_jacobian = params.solver.analytic_jacobian
    seg_stave = kernel_args[5]
    stave_mass, stave_k, stave_c = params.stave_modal()
    ev = BearingKernel(*kernel_args, monolithic=False, segment_area_m2=area, housing=housing_node is not None,
                       held_staves=hold_staves)
    stepper = StaveSubstepper(seg_stave, stave_mass, stave_k, stave_c, law, cp.v_reg_m_s, friction=friction,
                              held=hold_staves, segment_area_m2=area, tol_v_m_s=params.solver.stave_tol_v_m_s,
                              stiffness_pressure_exponent=st.stiffness_pressure_exponent,
                              reference_pressure_pa=st.reference_pressure_pa)
    ev.mu_seg = stepper.mu_seg  # shared arrays: the sub-stepper updates them in place
    ev.stave_v = stepper.v
    ev.stave_reaction = stepper.reaction
    stepper.track_reaction = housing_node is not None and not hold_staves
    kwargs = {"jacobianUserFunction": ev.jacobian_uf} if analytic_jacobian else {}
    obj = mbs.AddObject(ei.ObjectGenericODE2(
        nodeNumbers=list(shaft_nodes) + ([int(housing_node)] if housing_node is not None else []),
        forceUserFunction=ev,
        visualization={"show": False, "color": [-1.0, -1.0, -1.0, -1.0], "triangleMesh": [],
                       "showNodes": False, "graphicsDataUserFunction": 0},
        **kwargs,
    ))
    return obj, ev, stepper


def _add_monolithic_element(mbs, params, kernel_args, shaft_nodes, n_staves, area, ground_marker):
    """:func:`add_stern_bearing_at`'s element, monolithic: one ODE2 node per stave in the element's matrices,
    held staves tied to ground, stave sensors. -> (object, kernel, stave nodes, stave sensors)"""
    import exudyn as exu
    import exudyn.itemInterface as ei

    OVT = exu.OutputVariableType
    hold_staves = params.stave.held
    analytic_jacobian = params.solver.analytic_jacobian
    stave_mass, stave_k, stave_c = params.stave_modal()
    stave_nodes = [
        mbs.AddNode(ei.NodeGenericODE2(referenceCoordinates=[0.0], initialCoordinates=[0.0],
                                       initialCoordinates_t=[0.0], numberOfODE2Coordinates=1))
        for _ in range(n_staves)
    ]
    ev = BearingKernel(*kernel_args, monolithic=True, segment_area_m2=area)
    n = ev.n
    M, K, D = np.zeros((n, n)), np.zeros((n, n)), np.zeros((n, n))
    for i in range(n_staves):
        k = ev.n_shaft + i
        M[k, k], K[k, k], D[k, k] = stave_mass, stave_k, stave_c
    kwargs = {"jacobianUserFunction": ev.jacobian_uf} if analytic_jacobian else {}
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
    return obj, ev, stave_nodes, stave_sensors


def add_stern_bearing(mbs, system, params, law, **kwargs):
    """Add the stern bearing to a shaft built by :func:`rotorbearing.multibody.shaft_system.add_shaft_system`.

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


def evaluate_bearing(bearing: SternBearingSystem, q_nodes, q_t_nodes, stave_v, housing=None):
    """Contact state from recorded node coordinates (vectorised over time).

    Parameters
    ----------
    bearing : SternBearingSystem
    q_nodes, q_t_nodes : ndarray (n_t, n_nodes, nc)
        Displacement coordinates (without reference) and velocities of the shaft nodes.
    stave_v : ndarray (n_t, n_staves)
        Stave velocities [m/s].
    housing : (ndarray (n_t, 2), ndarray (n_t, 2)) or None
        Housing displacement [m] and velocity [m/s] (None: fixed bore).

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
    return ev.state(q, q_t, housing)


def bearing_state_now(built, configuration="Current"):
    """ContactState of the stern bearing at the current (or initial) state of ``built``."""
    import exudyn as exu

    cfg = getattr(exu.ConfigurationType, configuration)
    mbs, br = built.mbs, built.bearing
    OVT = exu.OutputVariableType
    q = np.array([mbs.GetNodeOutput(n, OVT.Coordinates, configuration=cfg) for n in br.shaft_nodes])
    qt = np.array([mbs.GetNodeOutput(n, OVT.Coordinates_t, configuration=cfg) for n in br.shaft_nodes])
    sv = np.array([np.ravel(mbs.GetNodeOutput(n, OVT.Coordinates_t, configuration=cfg))[0] for n in br.stave_nodes])
    housing = None
    if br.housing_node is not None:
        housing = tuple(np.asarray(mbs.GetNodeOutput(br.housing_node, ovt, configuration=cfg), dtype=float)[None]
                        for ovt in (OVT.Coordinates, OVT.Coordinates_t))
    return evaluate_bearing(br, q[None], qt[None], sv[None], housing)


#: Regularising stiffness sequence of the static solve, as fractions of the segment liner stiffness.
K_REG_SEQUENCE = (1.0, 1e-2, 1e-4, 0.0)

#: Units of the stern bearing's signals.
SIGNAL_UNITS = {
    "journal_y": "m", "journal_z": "m", "eccentricity": "m", "normal_force": "N", "normal_force_total": "N",
    "sliding_speed": "m/s", "friction_coefficient": "dimensionless", "friction_force": "N",
    "friction_torque": "N m", "stave_x": "m", "stave_v": "m/s", "stave_a": "m/s^2",
}


class SternBearing(Component):
    """The stern bearing: distributed compliant contact, friction and staves (component).

    Parameters
    ----------
    params : MultibodyParams
    law : FrictionLaw or None
    friction : bool
        False: frictionless contact.

    Notes
    -----
    Static problem: without contact the journal is free in the clearance, so the static
    stiffness matrix is singular; the equilibrium is found by continuation in a
    regularising stiffness ``k_reg`` pulling every segment to the bore centre, solved for
    ``k_reg / k_seg`` = :data:`K_REG_SEQUENCE` in turn, each from the previous solution;
    the last stage has none, so the state is the equilibrium of the unmodified model.
    Friction is off during the static solve.

    Signals: journal eccentricity vector at the segments (``journal_y``, ``journal_z``),
    ``eccentricity``, ``normal_force`` (and ``normal_force_total``), ``sliding_speed``,
    ``friction_coefficient`` (signed), ``friction_force`` (on the stave along t),
    ``friction_torque`` (the braking torque ``sum F_f R``), ``stave_x``, ``stave_v``,
    ``stave_a``. The contact quantities are evaluated at the solver's steps (the shaft and
    stave states it had there) and interpolated to the sample times; the staves are the
    sub-stepper's own samples at the sample times (partitioned coupling, see
    :mod:`rotorbearing.multibody.staves`) or the Exudyn stave coordinates interpolated
    (monolithic).
    """

    name = "stern_bearing"

    def __init__(self, params, law, friction=True):
        self.params, self.law, self.friction = params, law, bool(friction)

    def add(self, mbs, built):
        housing = built.handles.get("housing")
        return add_stern_bearing(mbs, built.handles["shaft"], self.params, self.law, friction=self.friction,
                                 housing_node=None if housing is None else housing.node)

    # -- static problem ------------------------------------------------------------------------
    def static_mode(self, built):
        import contextlib

        ev = built.handles[self.name].user_function

        @contextlib.contextmanager
        def frictionless():
            on = ev.friction
            ev.friction = False
            try:
                yield
            finally:
                ev.k_reg_n_m = 0.0
                ev.friction = on

        return frictionless()

    def static_stages(self, built):
        ev = built.handles[self.name].user_function

        def stage(frac):
            def set_stage():
                ev.k_reg_n_m = float(frac) * ev.cp.stiffness_n_m
                return {"k_reg_fraction": float(frac)}
            return set_stage

        return tuple(stage(f) for f in K_REG_SEQUENCE)

    def static_force_yz_n(self, built):
        return bearing_state_now(built).shaft_force_n[0].sum(axis=0)

    def static_summary(self, built):
        st = bearing_state_now(built)
        fn = st.normal_force_n[0]
        ecc = st.eccentricity_m[0]
        return {"stern_bearing_force_n": float(fn.sum()), "stern_bearing_force_yz_n": st.shaft_force_n[0].sum(axis=0),
                "segment_forces_n": fn, "segment_x_m": np.asarray(built.handles[self.name].segment_x_m),
                "eccentricity_m": ecc, "eccentricity_yz_m": st.normal[0] * ecc[:, None]}

    # -- dynamic run ---------------------------------------------------------------------------
    def before_run(self, built, *, preload=True):
        drive = built.handles.get("drive")
        omega0 = float(drive.speed.omega(0.0)) if drive is not None else 0.0
        if preload and omega0 > 0.0:
            return {"stave_preload_m": self.preload_staves(built, omega0).tolist()}
        return {}

    def preload_staves(self, built, omega_rad_s):
        """Set the initial stave displacements to their static friction deflection ``F_f / k_stave``
        (``k(p)`` at the stave's static pressure when ``stave.stiffness_pressure_exponent != 0``).

        For a run that starts at speed (``ramp_s = 0``), the friction force on the staves
        steps from 0 to mu(Omega R) F_n at t = 0; starting the staves at the deflection of
        that force removes the step response. ``F_f`` is evaluated with the static normal
        forces, the journal at rest and the stave at rest. Returns the displacements [m].
        """
        import exudyn as exu

        from rotorbearing.friction.base import signed_coefficient
        from rotorbearing.kernels.contact import surface_speed

        mbs, br = built.mbs, built.handles[self.name]
        fn = bearing_state_now(built, configuration="Initial").normal_force_n[0]
        if not br.friction or br.law is None or omega_rad_s == 0.0:
            return np.zeros(br.n_staves)
        w = surface_speed(float(omega_rad_s), br.contact.radius_m, 0.0)  # journal at rest in the bore, stave at rest
        mu = signed_coefficient(br.law, np.full(fn.shape, w), br.contact.v_reg_m_s)
        x0 = np.bincount(br.segment_stave_index, weights=mu * fn, minlength=br.n_staves) / self.params.stave_modal()[1]
        if br.stave_stepper is not None:  # k(p) at each stave's static pressure (ones for beta = 0; the
            x0 = x0 / br.stave_stepper.stiffness_factors(fn)  # monolithic coupling refuses beta != 0)
            br.stave_stepper.x[:] = x0
            return x0
        cfg = exu.ConfigurationType.Initial
        q = np.array(mbs.systemData.GetODE2Coordinates(configuration=cfg))
        ltg = mbs.systemData.GetObjectLTGODE2(br.object_number)
        for i, x in enumerate(x0):
            q[ltg[len(ltg) - br.n_staves + i]] = x
        mbs.systemData.SetODE2Coordinates(q, configuration=cfg)
        return x0

    def _slice(self, built):
        br = built.handles[self.name]
        ltg = list(built.mbs.systemData.GetObjectLTGODE2(br.object_number))
        return slice(ltg[0], ltg[0] + len(ltg)) if ltg == list(range(ltg[0], ltg[0] + len(ltg))) else ltg

    def start(self, built, t_start_s):
        import exudyn as exu

        br = built.handles[self.name]
        if br.stave_stepper is None:
            return
        sd, sl = built.mbs.systemData, self._slice(built)
        cfg = exu.ConfigurationType.Initial
        q0 = np.asarray(sd.GetODE2Coordinates(configuration=cfg))[sl]
        qt0 = np.asarray(sd.GetODE2Coordinates_t(configuration=cfg))[sl]
        br.stave_stepper.start(t_start_s, *br.user_function.stave_inputs(q0, qt0))

    def post_step(self, built):
        br = built.handles[self.name]
        if br.stave_stepper is None:
            return None
        # partitioned staves: advanced over every accepted step (the state is the converged one
        # at t); the segment friction coefficients they leave are the shaft's for its next step
        sd, sl = built.mbs.systemData, self._slice(built)
        get_q, get_qt, inputs, advance = (sd.GetODE2Coordinates, sd.GetODE2Coordinates_t,
                                          br.user_function.stave_inputs, br.stave_stepper.advance)

        def hook(mbs_, t):
            advance(t, *inputs(get_q()[sl], get_qt()[sl]))
            return True

        return hook

    def run_info(self, built):
        br = built.handles[self.name]
        info = {"user_function_calls": int(br.user_function.calls),
                "jacobian_user_function_calls": int(br.user_function.jac_calls)}
        if br.stave_stepper is not None:
            info["stave_substeps"] = dict(br.stave_stepper.stats)
        return info

    # -- signals -------------------------------------------------------------------------------
    def set_samples(self, built, t0_s, rate_hz, n_samples):
        """Let the partitioned staves record at ``t0_s + i / rate_hz`` (i < n_samples)."""
        stepper = built.handles[self.name].stave_stepper
        if stepper is not None:
            stepper.set_samples(t0_s, rate_hz, n_samples)

    def _staves(self, built, t, keep, ts):
        br = built.handles[self.name]
        if br.stave_stepper is None:
            rec = [np.stack([stored(built.mbs, s, keep)[:, 1] for s in br.stave_sensors[k]], axis=1)
                   for k in ("x", "v", "a")]
            return rec[1], tuple(interp_columns(ts, t, r) for r in rec)
        tr, xr, vr, ar = br.stave_stepper.history()
        ts_, vs_ = br.stave_stepper.step_velocities()
        v_steps = interp_columns(t, ts_, vs_)
        if len(tr) >= len(ts) and np.allclose(tr[: len(ts)], ts, rtol=0.0, atol=1e-12):
            return v_steps, (xr[: len(ts)], vr[: len(ts)], ar[: len(ts)])
        if len(tr) == 0:
            raise ValueError("the stave sub-stepper recorded no samples (set_samples before the run)")
        return v_steps, tuple(interp_columns(ts, tr, r) for r in (xr, vr, ar))

    def signals(self, built, t, keep, ts):
        br, mbs = built.handles[self.name], built.mbs
        q = np.stack([stored(mbs, s, keep)[:, 1:] for s in br.node_sensors["q"]], axis=1)
        qt = np.stack([stored(mbs, s, keep)[:, 1:] for s in br.node_sensors["q_t"]], axis=1)
        v_steps, (sx, sv, sa) = self._staves(built, t, keep, ts)
        housing = None
        if br.housing_node is not None:
            hs = built.handles["housing"].sensors
            housing = tuple(stored(mbs, hs[k], keep)[:, 1:3] for k in ("q", "q_t"))
        st = evaluate_bearing(br, q, qt, v_steps, housing)
        e = st.normal * st.eccentricity_m[..., None]
        at_steps = {
            "journal_y": e[..., 0], "journal_z": e[..., 1], "eccentricity": st.eccentricity_m,
            "normal_force": st.normal_force_n, "normal_force_total": st.normal_force_n.sum(axis=-1),
            "sliding_speed": st.sliding_speed_m_s, "friction_coefficient": st.mu, "friction_force": st.friction_force_n,
            "friction_torque": -st.shaft_torque_n_m.sum(axis=-1),
        }
        out = {k: (interp_columns(ts, t, v), SIGNAL_UNITS[k]) for k, v in at_steps.items()}
        out.update(stave_x=(sx, "m"), stave_v=(sv, "m/s"), stave_a=(sa, "m/s^2"))
        return out
