"""Adding a contact bearing's element to an Exudyn system (part of :mod:`rotorbearing.multibody.bearing_object`).

:func:`add_stern_bearing_at` adds the ``ObjectGenericODE2`` of one contact bearing (its
segments, friction and staves, monolithic or partitioned) for given shaft nodes and returns
its :class:`SternBearingSystem` handle; :func:`add_stern_bearing` finds the nodes and offsets
of the bearing's segment centres on the shaft. The component that uses them, and the
post-processing of recorded states, are in :mod:`rotorbearing.multibody.bearing_object`, which
re-exports these names.

The two stave couplings, and why the monolithic one stays
----------------------------------------------------------
``solver.stave_coupling = "partitioned"`` (the default) integrates the staves outside Exudyn
(:mod:`rotorbearing.multibody.stave_stepper`), about 4x faster. ``"monolithic"`` makes every stave an
ODE2 coordinate of the element, in its constant mass, stiffness and damping matrices, so shaft
and staves are one implicit system. It is kept for two jobs, and only for them:

1. the reference the partitioned scheme is validated against: the partitioned staves hold the
   friction coefficient over a shaft step; the monolithic run has no such lag, and the two
   agree within 1 % on stave amplitude, band peak and mean forces at 87 rpm
   (``benchmarks/README.md``; ``tests/test_multibody_dynamics.py`` and
   ``tests/test_multibody_contact.py`` run both);
2. the linearisation basis of the whole model: with the staves as Exudyn coordinates,
   ``mbs.ComputeLinearizedSystem`` (and the analytic Jacobian of the element,
   :mod:`rotorbearing.kernels.bearing`) gives the mass, stiffness and damping matrices of
   shaft *and* staves about a sliding state, including the friction slope ``N dmu/dv`` that
   makes a stave unstable, which the complex-eigenvalue analysis needs
   (:mod:`rotorbearing.stability.linearise` builds its model with this coupling); the
   partitioned staves are not in Exudyn's system, so a linearisation of it would miss them.

What it does not do: follow the pressure-dependent stave stiffness
(``stave.stiffness_pressure_exponent`` must be 0) or carry a bearing housing; both are refused
with a ParameterError.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from rotorbearing.multibody.bearing_element import BearingKernel
from rotorbearing.multibody.contact_law import contact_law_params

__all__ = ["STAVE_COUPLINGS", "BearingKernel", "SternBearingSystem", "add_stern_bearing_at", "add_stern_bearing",
           "bore_centres_m"]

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
        (:mod:`rotorbearing.multibody.stave_stepper`); the staves are then not Exudyn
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
#: :class:`rotorbearing.multibody.stave_stepper.StaveSubstepper` between accepted shaft steps.
STAVE_COUPLINGS = ("monolithic", "partitioned")


def add_stern_bearing_at(mbs, params, segment_nodes, segment_offsets_m, law, *, friction=True, ground_marker=None,
                         housing_node=None, kernel_class=None):
    """Add the stern-bearing element for given shaft nodes at the segment centres.

    Everything that changes a result comes from ``params``: the contact law
    (``stern_bearing``, including ``onset_m``), the staves (``stave``, ``stave.held``),
    the coupling (``solver.stave_coupling``: ``"monolithic"``, the staves are coordinates
    of the element; ``"partitioned"``, they are integrated between accepted shaft steps by
    :mod:`rotorbearing.multibody.stave_stepper` with ``solver.stave_tol_v_m_s``, which needs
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
    kernel_class : type, optional
        The element's kernel class (default :class:`BearingKernel`, for Tait-Bryan rigid-body
        nodes); a shaft kind with other nodes gives its own subclass, whose ``node_types``
        names the Exudyn node types it accepts (the FE shaft's station nodes).

    Returns
    -------
    SternBearingSystem
    """
    from rotorbearing._validation import check_choice

    stave_coupling = params.solver.stave_coupling
    check_choice("solver.stave_coupling", stave_coupling, STAVE_COUPLINGS)
    partitioned = stave_coupling == "partitioned"
    kernel_class = BearingKernel if kernel_class is None else kernel_class
    offs, shaft_nodes, kind, node_ref, seg_node_index = _segment_node_layout(mbs, segment_nodes, segment_offsets_m,
                                                                             kernel_class)
    n_seg = len(seg_node_index)
    area = params.segment_area_m2
    st = params.stave
    n_staves = 1 if st.lumped else n_seg
    seg_stave = np.zeros(n_seg, dtype=int) if st.lumped else np.arange(n_seg)
    cp = contact_law_params(params)
    bore = bore_centres_m(params)
    if housing_node is not None and (not partitioned or st.lumped):
        raise ValueError("a bearing housing needs the partitioned stave coupling and distributed staves")
    kernel_args = (len(shaft_nodes), n_staves, node_ref, seg_node_index, offs, seg_stave, bore, cp, law, friction)
    if partitioned:
        obj, ev, stepper = _add_partitioned_element(mbs, params, kernel_args, shaft_nodes, housing_node, area, law,
                                                    friction, cp, kernel_class)
        stave_nodes, stave_sensors = [], {"x": [], "v": [], "a": []}
    else:
        obj, ev, stave_nodes, stave_sensors = _add_monolithic_element(mbs, params, kernel_args, shaft_nodes, n_staves,
                                                                      area, ground_marker, kernel_class)
        stepper = None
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
        node_sensors=_shaft_node_sensors(mbs, shaft_nodes),
        user_function=ev,
        stave_stepper=stepper,
        housing_node=None if housing_node is None else int(housing_node),
    )


def _segment_node_layout(mbs, segment_nodes, segment_offsets_m, kernel_class=BearingKernel):
    """The shaft nodes under the segments of :func:`add_stern_bearing_at`.

    Returns
    -------
    offsets_m : ndarray (n_seg, 3)
        Each segment centre's local offset from its node [m].
    shaft_nodes : list of int
        The distinct carrying nodes, sorted.
    node_kind : str
        Their kernel node kind (:data:`_NODE_KINDS`; all nodes must be of one type).
    node_reference : ndarray (n_nodes, nc)
        Their reference coordinates.
    segment_node_index : ndarray of int (n_seg,)
        Index into ``shaft_nodes`` of each segment's node.
    """
    seg_nodes = [int(n) for n in segment_nodes]
    offs = np.asarray(segment_offsets_m, dtype=float).reshape(len(seg_nodes), 3)
    shaft_nodes = sorted(set(seg_nodes))
    node_kinds = getattr(kernel_class, "node_types", _NODE_KINDS)
    kinds = {mbs.GetNode(n)["nodeType"] for n in shaft_nodes}
    if len(kinds) != 1 or next(iter(kinds)) not in node_kinds:
        raise ValueError(f"the stern bearing kernels need shaft nodes of one type in {sorted(node_kinds)}, "
                         f"got {sorted(kinds)}")
    kind = node_kinds[next(iter(kinds))][0]
    node_ref = np.array([mbs.GetNodeParameter(n, "referenceCoordinates") for n in shaft_nodes], dtype=float)
    seg_node_index = np.array([shaft_nodes.index(n) for n in seg_nodes])
    return offs, shaft_nodes, kind, node_ref, seg_node_index


def _shaft_node_sensors(mbs, shaft_nodes):
    """Coordinate and velocity sensors of the bearing's shaft nodes: ``{"q": [...], "q_t": [...]}``."""
    import exudyn as exu
    import exudyn.itemInterface as ei

    OVT = exu.OutputVariableType
    return {
        key: [mbs.AddSensor(ei.SensorNode(nodeNumber=nn, outputVariableType=ovt, storeInternal=True,
                                          writeToFile=False)) for nn in shaft_nodes]
        for key, ovt in (("q", OVT.Coordinates), ("q_t", OVT.Coordinates_t))
    }


def _add_partitioned_element(mbs, params, kernel_args, shaft_nodes, housing_node, area, law, friction, cp,
                             kernel_class=BearingKernel):
    """:func:`add_stern_bearing_at`'s element, partitioned: a StaveSubstepper, not Exudyn, integrates the
    staves and shares its friction coefficients, velocities and reactions. -> (object, kernel, stepper)"""
    import exudyn.itemInterface as ei

    from rotorbearing.multibody.stave_stepper import StaveSubstepper

    st = params.stave
    hold_staves = st.held
    analytic_jacobian = params.solver.analytic_jacobian
    seg_stave = kernel_args[5]
    stave_mass, stave_k, stave_c = params.stave_modal()
    ev = kernel_class(*kernel_args, monolithic=False, segment_area_m2=area, housing=housing_node is not None,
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


def _add_monolithic_element(mbs, params, kernel_args, shaft_nodes, n_staves, area, ground_marker,
                            kernel_class=BearingKernel):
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
    ev = kernel_class(*kernel_args, monolithic=True, segment_area_m2=area)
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
    to :func:`add_stern_bearing_at`. A shaft whose handle has ``bearing_layout(x_m) -> (nodes,
    offsets, kernel_class)`` (the FE shaft: one station node per segment centre) gives them itself.
    """
    from rotorbearing.multibody.shaft import shaft_node_at

    layout = getattr(system, "bearing_layout", None)
    if layout is not None:
        nodes, offs, kernel_class = layout(params.segment_centres_m())
        return add_stern_bearing_at(mbs, params, nodes, offs, law, kernel_class=kernel_class, **kwargs)

    nodes, offs = [], []
    for x in params.segment_centres_m():
        node, off = shaft_node_at(system, x)
        nodes.append(node)
        offs.append(np.broadcast_to(np.asarray(off, dtype=float), (3,)) if np.ndim(off) else [float(off), 0.0, 0.0])
    return add_stern_bearing_at(mbs, params, nodes, offs, law, **kwargs)
