"""The parts of the multibody model that attach to the finite-element shaft (:mod:`~rotorbearing.multibody.fe_shaft`).

The rigid chain's supports, drive and loads attach to its bodies; the FE shaft has none, so its
kind brings variants of them (``FeShaft.fixed_parts``), with the same names, handles and signals:

- :class:`FeSupports`: the support set is in the shaft's matrices (springs, dampers and fixed DOFs
  of :func:`~rotorbearing.multibody.fe_layout.fe_supports`), so it adds no Exudyn item; its
  reactions are computed from the shaft's state;
- :class:`FeImposedDrive`: the imposed speed as an ``ObjectConnectorCoordinate`` on the spin angle
  ``rx`` at x = 0 (``offsetUserFunction = phi(t)``). The chain's drive turns a hub that drives
  segment 0 through the half segment ``2 G J / l`` of shaft between x = 0 and that segment's
  centre; the FE mesh has a node at x = 0, so the angle is imposed there and the shaft's own
  elements are the torsional flexibility. The constraint's reaction is the drive torque;
- :class:`FeLoads`: self weight and the extra bearing load as the shaft element's constant
  ``forceVector`` (consistent nodal loads, exact statically), the unbalance as two
  ``LoadCoordinate`` on ``uy, uz`` at x = L with the chain's force law.

:class:`FeStationKernel` is the bearing element's kernel on the FE station nodes: the compiled
kernels of :mod:`rotorbearing.kernels.bearing` (the one implementation of the segment law) with
the station's bending rotations ``ry, rz`` set to zero in what they read. With the segment centre
on its node (offset 0) the kernels' rigid-node kinematics then reduce to the FE ones exactly:
journal centre ``(uy, uz)``, spin rate ``rx'``, the friction torque on ``rx`` only (with the FE
small rotations read as Tait-Bryan angles the spin rate would carry ``sin(ry) rz'`` and the torque
a share ``sin(ry)`` on ``rz``, second-order terms that do not belong to the FE model).
"""

from __future__ import annotations

import numpy as np

from rotorbearing.multibody.bearing_element import BearingKernel
from rotorbearing.multibody.component import interp_columns, stored
from rotorbearing.multibody.drive import DriveSystem, ImposedSpeedDrive, add_imposed_angle
from rotorbearing.multibody.drive_train import DriveTrain
from rotorbearing.multibody.loads import Loads, unbalance_force_yz_n, unbalance_kg_m
from rotorbearing.multibody.supports import SupportSystem, Supports

__all__ = ["FeStationKernel", "FeSupports", "FeImposedDrive", "FeLoads"]


class FeStationKernel(BearingKernel):
    """:class:`~rotorbearing.multibody.bearing_element.BearingKernel` on FE station nodes (module docstring).

    The element's shaft nodes are ``NodeGenericODE2`` with the six station DOFs
    ``ux, uy, uz, rx, ry, rz`` and reference ``(x, 0, 0, 0, 0, 0)``; segment offsets are zero.
    """

    #: Exudyn node types this kernel takes -> (kernel node kind, coordinates per node).
    node_types = {"GenericODE2": ("fe_station", 6)}

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        if np.any(self.seg_off != 0.0):
            raise ValueError("FE station kernel: the segment centres must be station nodes (offset 0)")
        self._mask = self._mask_of(self.n)

    def _mask_of(self, n):
        mask = np.ones(n)
        for j in range(self.n_nodes):
            mask[6 * j + 4: 6 * j + 6] = 0.0
        return mask

    def _view(self, q):
        """``q`` with the stations' ``ry, rz`` (entries ``6 j + 4``, ``6 j + 5``) set to zero."""
        q = np.asarray(q, dtype=float)
        mask = self._mask if q.shape[-1] == self._mask.size else self._mask_of(q.shape[-1])
        return q * mask

    def force(self, q, q_t):
        return super().force(self._view(q), self._view(q_t))

    def jacobian(self, q, q_t, f_q, f_v):
        return super().jacobian(self._view(q), self._view(q_t), f_q, f_v)

    def stave_inputs(self, q, q_t):
        return super().stave_inputs(self._view(q), self._view(q_t))

    def segment_inputs(self, q, q_t, housing=None):
        return super().segment_inputs(self._view(q), self._view(q_t), housing)


class FeSupports(Supports):
    """The support set of the FE shaft (in its matrices; module docstring).

    Signal ``forward_bearing_force`` (service arrangement): the force of the forward support on
    the shaft, ``-(k u + c u')`` in y and z [N].
    """

    def __init__(self, params, arrangement):
        super().__init__(params)
        self.arrangement = arrangement
        self.carries_bearings = arrangement == "service"

    def add(self, mbs, built):
        return SupportSystem(arrangement=self.arrangement, objects=(), sensors={})

    def _reactions(self, built):
        h = built.handles["shaft"]
        u = h.layout.mesh_displacement(h.coordinates(built.mbs))
        return h.layout.model.support_reactions(u, h.layout.mesh_load_n)

    def static_force_yz_n(self, built):
        r = self._reactions(built)
        return r[:, 1:3].sum(axis=0) if r.size else np.zeros(2)

    def static_summary(self, built):
        r = self._reactions(built)
        return {"forward_bearing_force_n": r[0, 1:3] if r.size else np.zeros(2)}

    def signals(self, built, t, keep, ts):
        if self.arrangement != "service":
            return {}
        h, fs = built.handles["shaft"], self.params.forward_support
        x = fs.position_m
        cols = [h.station_column(x, d) for d in ("uy", "uz")]
        q = stored(built.mbs, h.sensors["stations_q"], keep)[:, 1:][:, cols]
        qt = stored(built.mbs, h.sensors["stations_q_t"], keep)[:, 1:][:, cols]
        f = -(fs.stiffness_n_m * q + fs.damping_n_s_m * qt)
        return {"forward_bearing_force": (interp_columns(ts, t, f), "N")}


class FeImposedDrive(ImposedSpeedDrive):
    """The imposed speed at x = 0 of the FE shaft (module docstring); signals as the chain's drive."""

    def add(self, mbs, built):
        import exudyn.itemInterface as eii

        h, prof = built.handles["shaft"], self.speed
        gnode = mbs.AddNode(eii.NodePointGround(referenceCoordinates=[0.0, 0.0, 0.0]))
        mg = mbs.AddMarker(eii.MarkerNodeCoordinate(nodeNumber=gnode, coordinate=0))
        mspin = h.coordinate_marker(mbs, 0.0, "rx")
        drive_obj, torque_sensor = add_imposed_angle(mbs, mg, mspin, prof)
        sensors = {"drive_torque": torque_sensor}
        return DriveSystem(drive_object=drive_obj, coupling_object=None, hub_node=None, speed=prof, sensors=sensors)


class FeDriveTrain(DriveTrain):
    """The drive train (motor, gear, PI controller: :mod:`rotorbearing.multibody.drive_train`) on the FE
    shaft. Its coupling is a coordinate spring-damper from the motor hub's spin angle to the shaft's
    ``rx`` at x = 0, with the coupling's own stiffness and damping: the shaft's torsion is in its
    matrices from x = 0 on, where the chain's first body sits half an element inboard and takes that
    half element in series. The torque sensor's sign is the chain coupling's (tested)."""

    def add_coupling(self, mbs, built, hub, hub_spin_marker):
        import exudyn as exu
        import exudyn.itemInterface as eii

        d = self.params.drive
        m_rx = built.handles["shaft"].coordinate_marker(mbs, 0.0, "rx")
        coupling = int(mbs.AddObject(eii.ObjectConnectorCoordinateSpringDamper(
            markerNumbers=[hub_spin_marker, m_rx], stiffness=d.coupling_stiffness_n_m_rad,
            damping=d.coupling_damping_n_m_s_rad)))
        sensor = int(mbs.AddSensor(eii.SensorObject(objectNumber=coupling, outputVariableType=exu.OutputVariableType.Force,
                                                    storeInternal=True, writeToFile=False)))
        return coupling, sensor


class FeLoads(Loads):
    """Self weight, extra bearing load and unbalance on the FE shaft (module docstring)."""

    def add(self, mbs, built):
        import exudyn.itemInterface as eii

        h, lc = built.handles["shaft"], self.params.load_case
        mbs.SetObjectParameter(h.object_number, "forceVector", [float(v) for v in h.layout.load_n])
        loads = {"force_vector": (int(h.object_number),)}
        drive = built.handles.get("drive")
        me = unbalance_kg_m(self.params)  # the load case's, or its balance grade's
        if me > 0.0 and drive is not None:
            ph, prof = lc.unbalance_phase_rad, drive.speed

            def component(axis):
                def load(mbs_, t, value, _p=prof):
                    return unbalance_force_yz_n(me, ph, _p, t)[axis]
                return load

            nums = []
            for axis, dof in enumerate(("uy", "uz")):
                m = h.coordinate_marker(mbs, h.length_m, dof)
                nums.append(int(mbs.AddLoad(eii.LoadCoordinate(markerNumber=m, load=0.0,
                                                               loadUserFunction=component(axis)))))
            loads["unbalance"] = tuple(nums)
        return loads
