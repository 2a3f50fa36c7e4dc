"""Supports of the shaft chain: the forward (oil-lubricated) bearing, or the validation supports.

By ``params.forward_support.arrangement``:

- ``"service"``: the forward support, a linear isotropic spring-damper to ground
  (``ObjectConnectorCartesianSpringDamper``) at ``forward_support.position_m`` with the
  support stiffness/damping in y and z; the same connector locates the shaft axially with
  ``forward_support.axial_stiffness_n_m`` (thrust bearing), damped with ``shaft.damping_s``
  times that stiffness. The stern bearing is a component of its own;
- ``"pinned-pinned"``: ``ObjectJointSpherical`` at x = 0 (y, z and axial x fixed) and at
  x = L (y, z fixed): simply supported, for validation;
- ``"free-free"``: nothing.

Sensor ``"forward_bearing_force"``: Exudyn's ``Force`` output of the forward support
connector (global x, y, z) [N]: the spring-damper force ``k (u_shaft - u_ground) + c v``,
i.e. MINUS the force the support exerts on the shaft (service; measured z = -4575.5 N
under self weight for a reaction of +4575.5 N); for pinned-pinned the ``Force`` of the
joint at x = 0, which has the opposite sign (measured z = +5175 N = half the weight).
The signal ``forward_bearing_force`` is the force of the support on the shaft (y, z).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from rotorbearing.multibody.component import Component, interp_columns, stored

__all__ = ["SupportSystem", "Supports", "ServiceSupports", "PinnedPinnedSupports", "FreeFreeSupports"]


@dataclass(frozen=True)
class SupportSystem:
    """Handles of :class:`Supports`: arrangement, support objects, sensors (name -> number)."""

    arrangement: str
    objects: tuple
    sensors: dict


class Supports(Component):
    """The shaft's supports: the base of the family of support sets (see the module docstring).

    The set is a class picked by ``forward_support.arrangement`` (PyBaMM's option that picks
    a class of one family): :class:`ServiceSupports`, :class:`PinnedPinnedSupports`,
    :class:`FreeFreeSupports`, registered by their arrangement name under the role
    ``"supports"``; :func:`rotorbearing.multibody.registry.supports_component` builds the one
    of ``params`` (or of another arrangement: the modes of the validation supports).

    Parameters
    ----------
    params : MultibodyParams

    Attributes
    ----------
    arrangement : str
        The arrangement name of the class.
    carries_bearings : bool
        True for the service supports: the bearings, the housing and the drive are part of
        the linear model of the modes only on them (the validation supports hold the
        shaft alone).
    force_sign : float
        Sign that turns Exudyn's ``Force`` output of the first support object into the
        force of the support on the shaft (the connector's is minus it, the joint's is it).
    """

    name = "supports"
    arrangement = None
    carries_bearings = False
    force_sign = 1.0

    def __init__(self, params):
        self.params = params

    def add(self, mbs, built):
        import exudyn as exu
        import exudyn.itemInterface as eii

        objects = self.add_objects(mbs, built.handles["shaft"])
        sensors = {}
        if objects:
            sensors["forward_bearing_force"] = int(mbs.AddSensor(eii.SensorObject(
                objectNumber=objects[0], outputVariableType=exu.OutputVariableType.Force, storeInternal=True,
                writeToFile=False)))
        return SupportSystem(arrangement=self.arrangement, objects=tuple(objects), sensors=sensors)

    def add_objects(self, mbs, chain):
        """Add the support objects to the shaft chain's handle ``chain``; returns their numbers
        (the first one's force is the signal ``forward_bearing_force``)."""
        return []

    def static_force_yz_n(self, built):
        import exudyn as exu

        h = built.handles[self.name]
        if not h.objects:
            return np.zeros(2)
        force = np.zeros(2)
        for obj in h.objects:
            f = np.asarray(built.mbs.GetObjectOutput(obj, exu.OutputVariableType.Force), dtype=float)
            force += self.force_sign * f[1:3]
        return force

    def static_summary(self, built):
        h = built.handles[self.name]
        if not h.objects:
            return {"forward_bearing_force_n": np.zeros(2)}
        import exudyn as exu

        f = np.asarray(built.mbs.GetObjectOutput(h.objects[0], exu.OutputVariableType.Force), dtype=float)
        return {"forward_bearing_force_n": self.force_sign * f[1:3]}

    def signals(self, built, t, keep, ts):
        h = built.handles[self.name]
        if "forward_bearing_force" not in h.sensors:
            return {}
        f = self.force_sign * stored(built.mbs, h.sensors["forward_bearing_force"], keep)[:, 2:4]
        return {"forward_bearing_force": (interp_columns(ts, t, f), "N")}


class ServiceSupports(Supports):
    """The forward support as a spring-damper to ground (with the thrust bearing's axial stiffness)."""

    arrangement = "service"
    carries_bearings = True
    force_sign = -1.0

    def add_objects(self, mbs, chain):
        import exudyn.itemInterface as eii

        from rotorbearing.multibody.shaft import ground_marker, shaft_marker_at

        params = self.params
        fs = params.forward_support
        k_ax = fs.axial_stiffness_n_m
        obj = mbs.AddObject(
            eii.ObjectConnectorCartesianSpringDamper(
                markerNumbers=[ground_marker(mbs, chain.ground_object, fs.position_m),
                               shaft_marker_at(mbs, chain, fs.position_m)],
                stiffness=[k_ax, fs.stiffness_n_m, fs.stiffness_n_m],
                damping=[params.shaft.damping_s * k_ax, fs.damping_n_s_m, fs.damping_n_s_m],
            )
        )
        return [int(obj)]


class PinnedPinnedSupports(Supports):
    """Spherical joints at both ends (axial motion fixed at x = 0): simply supported, for validation."""

    arrangement = "pinned-pinned"

    def add_objects(self, mbs, chain):
        import exudyn.itemInterface as eii

        from rotorbearing.multibody.shaft import ground_marker, shaft_marker_at

        objects = []
        for x, axes in ((0.0, [1, 1, 1]), (chain.length_m, [0, 1, 1])):
            markers = [ground_marker(mbs, chain.ground_object, x), shaft_marker_at(mbs, chain, x)]
            objects.append(int(mbs.AddObject(eii.ObjectJointSpherical(markerNumbers=markers, constrainedAxes=axes))))
        return objects


class FreeFreeSupports(Supports):
    """No supports (free-free modes, for validation)."""

    arrangement = "free-free"
