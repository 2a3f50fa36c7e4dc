"""The finite-element shaft as a shaft kind of the multibody model (``[shaft] kind = "fe"``).

The shaft is one ``ObjectGenericODE2`` with the constant matrices of the Timoshenko FE shaft of
:mod:`rotorbearing.fe` (shear, rotary inertia, torsion, axial; optionally Craig-Bampton reduced,
``shaft.fe_modes``), in the coordinate groups of :mod:`rotorbearing.multibody.fe_layout`, each
group one ``NodeGenericODE2``: one node of six per contact-segment centre (``ux, uy, uz, rx, ry,
rz``, reference ``(x, 0, 0, 0, 0, 0)``), one node of the signal stations, one of the rest.

Equation (stationary frame)::

    M q'' + (C + Omega_m G) q' + K q = f + f_bearing + f_drive

- ``rx`` is the total spin angle of a station (the linear torsion elements are exact for any
  rigid rotation, which stores no energy), so the drive imposes ``phi(t)`` on ``rx`` at x = 0
  and the bearing kernels read the spin rate ``rx'`` at each segment;
- the gyroscopic matrix is taken at the mean spin ``Omega_m`` (the operating speed): a constant
  matrix keeps the element linear, and ``Omega G`` changes the whirl frequencies only by about
  ``Omega J_p / (2 J_d)`` (0.0024 Hz at 87 rpm for the first bending pair, docs/fe_shaft.md), so
  torsional speed ripple of tens of percent, or the start-up ramp, moves them by less than
  1e-4 of the frequency;
- the support set is in ``K`` and ``C`` (:func:`~rotorbearing.multibody.fe_layout.fe_supports`),
  damping ``C = shaft.damping_s K_struct + C_supports``.

Why ObjectGenericODE2 and not Exudyn's reduced-order flexible body: the FFRF body is formulated
for large rigid-body motion of a floating frame; here the spin is a coordinate of a linear
model (torsion), the whirl is small, and the matrices are constant, which is what
ObjectGenericODE2 integrates (one constant Jacobian part for the whole run; docs/fe_shaft.md).

The contact bearings use the station nodes through the handle's :meth:`FeShaftSystem.bearing_layout`
(:class:`~rotorbearing.multibody.fe_parts.FeStationKernel`: the compiled kernels, one call per
force evaluation for all segments); supports, drive and loads are the variants of
:mod:`rotorbearing.multibody.fe_parts` (:meth:`FeShaft.fixed_parts`): the imposed drive and the
drive train (its coupling on ``rx`` at x = 0: :class:`~rotorbearing.multibody.fe_parts.FeDriveTrain`).

Sensors (``storeInternal``): ``"stations_q"`` and ``"stations_q_t"`` (the signal-station node's
coordinates and velocities; ``"aft_angular_velocity"`` is the latter, its first column the time
the simulation reads), and ``"node<i>_q"``, ``"node<i>_q_t"`` of the segment node that holds the
mid-bearing position when that is a segment centre (an odd number of segments). Signals as the chain's: ``journal_y_mid``, ``journal_z_mid`` (at the
bearing's mid-length, relative to the bore offset [m]) and ``spin_rate`` (``rx'`` at x = L [rad/s]).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from rotorbearing._validation import ParameterError
from rotorbearing.multibody.component import Component, stored
from rotorbearing.multibody.shaft import ShaftSystem

__all__ = ["FeShaft", "FeShaftSystem", "matrix_container"]


def matrix_container(a):
    """An Exudyn MatrixContainer of the sparse triplets of ``a`` (entries below 1e-14 of its largest
    magnitude dropped): ObjectGenericODE2 with EigenSparse is 1.2-8.6x faster with sparse input than
    with dense numpy input (benchmarks/fe_shaft.md)."""
    import exudyn as exu
    import scipy.sparse as sp

    a = np.asarray(a, dtype=float)
    top = np.max(np.abs(a)) if a.size else 0.0
    mc = exu.MatrixContainer()
    mc.SetWithSparseMatrix(sp.csr_matrix(np.where(np.abs(a) > 1e-14 * top, a, 0.0)))
    return mc


@dataclass(frozen=True)
class FeShaftSystem(ShaftSystem):
    """Handle of the FE shaft: :class:`~rotorbearing.multibody.shaft.ShaftSystem` plus its layout.

    ``body_numbers`` is empty (no rigid bodies); ``node_numbers`` are the Exudyn nodes in
    coordinate order (segment stations, signal stations, rest).

    Attributes
    ----------
    layout : FeLayout
    object_number : int
        The shaft's ObjectGenericODE2.
    segment_nodes : tuple of int
        The station node of each contact-segment centre (``layout.segment_x_m``).
    station_node : int
        The signal stations' node.
    spin_rad_s : float
        The mean spin Omega_m of the gyroscopic term [rad/s].
    """

    layout: object = None
    object_number: int = -1
    segment_nodes: tuple = ()
    station_node: int = -1
    spin_rad_s: float = 0.0

    def bearing_layout(self, x_m):
        """Segment nodes, offsets (zero) and kernel class for segment centres ``x_m`` [m] (the
        stern bearing's hook, :func:`~rotorbearing.multibody.bearing_build.add_stern_bearing`)."""
        from rotorbearing.multibody.fe_parts import FeStationKernel

        nodes = []
        for x in x_m:
            hit = [n for n, xs in zip(self.segment_nodes, self.layout.segment_x_m) if abs(xs - float(x)) <= 1e-9]
            if not hit:
                raise ParameterError(f"a bearing segment at x = {float(x):g} m is not a station of the FE shaft "
                                     f"(stations: {list(self.layout.segment_x_m)})")
            nodes.append(hit[0])
        return nodes, np.zeros((len(nodes), 3)), FeStationKernel

    def _locate(self, position_m, dof):
        """(node, local coordinate) of ``dof`` at ``position_m``."""
        i = self.layout.index(position_m, dof)
        bounds = np.cumsum((0,) + tuple(self.layout.group_sizes))
        g = int(np.searchsorted(bounds, i, side="right") - 1)
        return self.node_numbers[g], i - int(bounds[g])

    def station_column(self, position_m, dof):
        """Column of ``dof`` at ``position_m`` in the ``stations_q`` sensor's data (after the time)."""
        node, k = self._locate(position_m, dof)
        if node != self.station_node:
            raise ParameterError(f"dof {dof!r} at {position_m:g} m is not a signal-station coordinate")
        return k

    def signal_source(self, position_m, dof):
        """``(sensor key, column)`` of ``dof`` at ``position_m``: the station node's ``"stations"`` sensors,
        or a segment node's (``"node<i>"``, when the station is a segment centre), ``key + "_q"`` /
        ``key + "_q_t"`` in ``sensors``."""
        node, k = self._locate(position_m, dof)
        return ("stations" if node == self.station_node else f"node{node}"), k

    def coordinate_marker(self, mbs, position_m, dof):
        """A MarkerNodeCoordinate on ``dof`` at ``position_m`` [m] (a coordinate of the layout)."""
        import exudyn.itemInterface as eii

        node, k = self._locate(position_m, dof)
        return int(mbs.AddMarker(eii.MarkerNodeCoordinate(nodeNumber=node, coordinate=int(k))))

    def coordinates(self, mbs, configuration="Current"):
        """The shaft's coordinate vector (Exudyn order) of the system's current (or given) state."""
        import exudyn as exu

        cfg = getattr(exu.ConfigurationType, configuration)
        return np.concatenate([np.ravel(mbs.GetNodeOutput(n, exu.OutputVariableType.Coordinates, configuration=cfg))
                               for n in self.node_numbers])


class FeShaft(Component):
    """The FE shaft component (module docstring).

    Parameters
    ----------
    params : MultibodyParams
    n_elements : int or None
        Target number of elements; None: ``params.shaft.fe_n_elements``.
    omega0_rad_s : float
        Initial spin rate of every station [rad/s] (the drive's speed at t = 0).
    """

    name = "shaft"

    def __init__(self, params, n_elements=None, omega0_rad_s=0.0):
        from rotorbearing.multibody.drive import reference_profile

        self.params, self.omega0 = params, float(omega0_rad_s)
        self.n_elements = None if n_elements is None else int(n_elements)
        self.arrangement = params.forward_support.arrangement
        self.spin_rad_s = float(reference_profile(params).speed_rad_s)

    def fixed_parts(self, parts):
        """The FE variants of ``(supports, drive, loads)`` (None entries stay None)."""
        from rotorbearing.multibody.drive_train import DriveTrain
        from rotorbearing.multibody.fe_parts import FeDriveTrain, FeImposedDrive, FeLoads, FeSupports

        sup, drv, loads = parts
        self.arrangement = sup.arrangement
        if drv is not None:
            drv = (FeDriveTrain if isinstance(drv, DriveTrain) else FeImposedDrive)(self.params, drv.speed)
        return FeSupports(self.params, sup.arrangement), drv, None if loads is None else FeLoads(self.params)

    def layout(self):
        """The :class:`~rotorbearing.multibody.fe_layout.FeLayout` this component builds."""
        from rotorbearing.multibody.fe_layout import fe_shaft_layout

        return fe_shaft_layout(self.params, self.arrangement, n_elements=self.n_elements)

    def add(self, mbs, built):
        import exudyn as exu
        import exudyn.itemInterface as eii

        lay = self.layout()
        ground = int(mbs.AddObject(eii.ObjectGround(referencePosition=[0.0, 0.0, 0.0])))
        v0 = np.array([self.omega0 if lab.endswith(".rx") else 0.0 for lab in lay.labels])
        nodes, start = [], 0
        for g, size in enumerate(lay.group_sizes):
            ref = [lay.segment_x_m[g], 0.0, 0.0, 0.0, 0.0, 0.0] if g < len(lay.segment_x_m) else [0.0] * size
            nodes.append(int(mbs.AddNode(eii.NodeGenericODE2(
                referenceCoordinates=ref, initialCoordinates=[0.0] * size,
                initialCoordinates_t=[float(v) for v in v0[start:start + size]], numberOfODE2Coordinates=size))))
            start += size
        obj = int(mbs.AddObject(eii.ObjectGenericODE2(
            nodeNumbers=nodes, massMatrix=matrix_container(lay.mass), stiffnessMatrix=matrix_container(lay.stiffness),
            dampingMatrix=matrix_container(lay.damping + self.spin_rad_s * lay.gyroscopic),
            visualization={"show": False, "color": [-1.0, -1.0, -1.0, -1.0], "triangleMesh": [], "showNodes": False,
                           "graphicsDataUserFunction": 0})))
        n_seg = len(lay.segment_x_m)
        station = nodes[n_seg]
        ovt = exu.OutputVariableType
        L = self.params.shaft.length_m
        h = FeShaftSystem(body_numbers=(), node_numbers=tuple(nodes), x_nodes_m=tuple(lay.model.node_x_m.tolist()),
                          element_length_m=L / (self.n_elements or self.params.shaft.fe_n_elements),
                          drive_object=None, sensors={}, length_m=L, ground_object=ground, layout=lay,
                          object_number=obj, segment_nodes=tuple(nodes[:n_seg]), station_node=station,
                          spin_rad_s=self.spin_rad_s)
        # sensors of the nodes that hold the signals (the station node; a segment node when the
        # bearing's mid-length is a segment centre)
        sources = {"stations": station}
        for dof in ("uy", "uz"):
            key, _ = h.signal_source(self.params.bearing_centre_m, dof)
            sources[key] = station if key == "stations" else int(key[4:])
        for key, node in sources.items():
            for suffix, v in (("_q", ovt.Coordinates), ("_q_t", ovt.Coordinates_t)):
                h.sensors[key + suffix] = int(mbs.AddSensor(eii.SensorNode(
                    nodeNumber=node, outputVariableType=v, storeInternal=True, writeToFile=False)))
        h.sensors["aft_angular_velocity"] = h.sensors["stations_q_t"]
        return h

    def signals(self, built, t, keep, ts):
        h, mbs = built.handles[self.name], built.mbs
        sb, xm, L = self.params.stern_bearing, self.params.bearing_centre_m, self.params.shaft.length_m
        mid = []
        for dof in ("uy", "uz"):
            key, col = h.signal_source(xm, dof)
            mid.append(np.interp(ts, t, stored(mbs, h.sensors[key + "_q"], keep)[:, 1 + col]))
        mid = np.stack(mid, axis=1)
        spin = np.interp(ts, t, stored(mbs, h.sensors["stations_q_t"], keep)[:, 1 + h.station_column(L, "rx")])
        return {"journal_y_mid": (mid[:, 0] - sb.bore_offset_y_m, "m"),
                "journal_z_mid": (mid[:, 1] - sb.bore_offset_z_m, "m"),
                "spin_rate": (spin, "rad/s")}
