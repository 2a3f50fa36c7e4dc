"""A tuned mass damper on the shaft: a point mass on a lateral spring and damper at one station.

Equations of motion of the damper's lateral displacement ``u = (u_y, u_z)`` [m] against the
shaft's axis ``w(x_d) = (w_y, w_z)`` at its station ``x_d``::

    m u'' + c (u' - w') + k (u - w) = m g_vec          (g_vec = (0, -9.81) m/s^2 with gravity)

and the shaft carries ``k (u - w) + c (u' - w')`` at ``x_d``. The spring and damper act in
y and z with the same ``k`` and ``c`` (isotropic, so the damper does not split a bending
pair); the axial coordinate of the mass is held (an axial spring would add an axial mode
of its own). Tuned to a shaft mode of modal mass ``M`` and frequency ``f`` with the mass
ratio ``mu = m / M``, Den Hartog's optimum (Den Hartog, Mechanical Vibrations, 1956,
section 3.3) is ``f_d / f = 1 / (1 + mu)`` and ``zeta_d = sqrt(3 mu / (8 (1 + mu)^3))``.

In Exudyn: a ``NodePoint`` with an ``ObjectMassPoint``, its x coordinate tied to ground by
an ``ObjectConnectorCoordinate``, and an ``ObjectConnectorCartesianSpringDamper`` (stiffness
and damping ``[0, k, k]``, ``[0, c, c]``) from the shaft marker at ``x_d`` to the mass. Its
weight is a ``LoadMassProportional`` when ``load_case.gravity``. The same items enter the
time simulation, the static problem (the spring carries the weight: the relative static
deflection is ``-m g / k`` in z) and the linear model of the modes and the Campbell diagram
(:mod:`rotorbearing.multibody.modes`), since all three are built from the component list.

TOML (an entry of the model's component list, :mod:`rotorbearing.multibody.registry`)::

    [[components]]
    kind = "tuned_mass_damper"
    name = "tmd"
    position_m = 2.5
    mass_kg = 26.4
    stiffness_n_m = 2.0e5
    damping_n_s_m = 150.0

Signals (namespaced by the instance name, e.g. ``"tmd.displacement_z"``): ``displacement_y``,
``displacement_z`` [m] (absolute), ``relative_y``, ``relative_z`` [m] (``u - w``, the
spring's stretch) and ``force_on_shaft_y``, ``force_on_shaft_z`` [N].
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from rotorbearing._validation import ParameterError, check_choice, check_real
from rotorbearing.multibody.component import Component, interp_columns, stored
from rotorbearing.multibody.loads import GRAVITY_M_S2

__all__ = ["TunedMassDamperParams", "TunedMassDamper", "TunedMassDamperSystem", "den_hartog_optimum"]


@dataclass(frozen=True)
class TunedMassDamperParams:
    """A tuned mass damper (kind ``"tuned_mass_damper"``).

    Parameters
    ----------
    name : str
        Instance name (prefix of its signals and key of its static summary).
    position_m : float
        Station on the shaft [m], in [0, shaft.length_m]. Required.
    mass_kg : float
        Damper mass m [kg], > 0. Required.
    stiffness_n_m : float
        Lateral stiffness k of its mount (y and z) [N/m], > 0. Required.
    damping_n_s_m : float
        Lateral viscous damping c (y and z) [N s/m], >= 0; 0 by default.
    kind : str
        ``"tuned_mass_damper"`` (fixed).
    """

    name: str = "tmd"
    position_m: float | None = None
    mass_kg: float | None = None
    stiffness_n_m: float | None = None
    damping_n_s_m: float = 0.0
    kind: str = "tuned_mass_damper"

    def __post_init__(self):
        check_choice(f"{self.name}.kind", self.kind, ("tuned_mass_damper",))
        for key in ("position_m", "mass_kg", "stiffness_n_m"):
            if getattr(self, key) is None:
                raise ParameterError(f"{self.name}.{key} must be given (a tuned mass damper has no default {key})")
        check_real(f"{self.name}.position_m", self.position_m, 0.0, 100.0)
        check_real(f"{self.name}.mass_kg", self.mass_kg, 0.0, 1e5, lo_open=True)
        check_real(f"{self.name}.stiffness_n_m", self.stiffness_n_m, 0.0, 1e13, lo_open=True)
        check_real(f"{self.name}.damping_n_s_m", self.damping_n_s_m, 0.0, 1e10)

    def check_in(self, params):
        """Cross-checks against the whole model: the station lies on the shaft."""
        length = params.shaft.length_m
        if self.position_m > length:
            raise ParameterError(f"{self.name}.position_m = {self.position_m:g} lies beyond the shaft end {length:g} m")

    @property
    def natural_frequency_hz(self) -> float:
        """sqrt(k / m) / 2 pi of the damper on a fixed base [Hz]."""
        return math.sqrt(self.stiffness_n_m / self.mass_kg) / (2.0 * math.pi)


def den_hartog_optimum(modal_mass_kg, frequency_hz, mass_ratio):
    """Den Hartog's optimal damper for one mode: ``(m [kg], k [N/m], c [N s/m])``.

    ``m = mu M``, ``f_d = f / (1 + mu)``, ``zeta_d = sqrt(3 mu / (8 (1 + mu)^3))``,
    ``k = m (2 pi f_d)^2``, ``c = 2 zeta_d m 2 pi f_d`` (Den Hartog 1956, section 3.3).
    """
    mu = check_real("mass_ratio", mass_ratio, 0.0, 10.0, lo_open=True)
    m = mu * float(modal_mass_kg)
    w_d = 2.0 * math.pi * float(frequency_hz) / (1.0 + mu)
    zeta = math.sqrt(3.0 * mu / (8.0 * (1.0 + mu) ** 3))
    return m, m * w_d**2, 2.0 * zeta * m * w_d


@dataclass(frozen=True)
class TunedMassDamperSystem:
    """What :class:`TunedMassDamper` added (Exudyn item numbers)."""

    node: int
    body: int
    connector: int
    sensors: dict


class TunedMassDamper(Component):
    """The tuned mass damper (component; see the module docstring).

    Parameters
    ----------
    record : TunedMassDamperParams
    params : MultibodyParams
    """

    def __init__(self, record, params):
        self.record, self.params, self.name = record, params, record.name

    @classmethod
    def from_record(cls, record, params, *, law=None, friction=True):
        return cls(record, params)

    @property
    def signal_prefix(self):
        """Its signals are namespaced by the instance name: ``"tmd.displacement_z"``."""
        return f"{self.name}."

    def add(self, mbs, built):
        import exudyn as exu
        import exudyn.itemInterface as eii

        from rotorbearing.multibody.shaft import body_index_at, shaft_marker_at

        r, chain = self.record, built.handles["shaft"]
        x = float(r.position_m)
        node = int(mbs.AddNode(eii.NodePoint(referenceCoordinates=[x, 0.0, 0.0])))
        body = int(mbs.AddObject(eii.ObjectMassPoint(mass=r.mass_kg, nodeNumber=node)))
        gnode = mbs.AddNode(eii.NodePointGround(referenceCoordinates=[x, 0.0, 0.0]))
        mg = mbs.AddMarker(eii.MarkerNodeCoordinate(nodeNumber=gnode, coordinate=0))
        mx = mbs.AddMarker(eii.MarkerNodeCoordinate(nodeNumber=node, coordinate=0))
        mbs.AddObject(eii.ObjectConnectorCoordinate(markerNumbers=[mg, mx]))  # the axial coordinate is held
        m_shaft = shaft_marker_at(mbs, chain, x)
        i = body_index_at(chain, x)
        m_mass = mbs.AddMarker(eii.MarkerNodePosition(nodeNumber=node))
        k, c = float(r.stiffness_n_m), float(r.damping_n_s_m)
        conn = int(mbs.AddObject(eii.ObjectConnectorCartesianSpringDamper(
            markerNumbers=[m_shaft, m_mass], stiffness=[0.0, k, k], damping=[0.0, c, c])))
        if self.params.load_case.gravity:
            mm = mbs.AddMarker(eii.MarkerBodyMass(bodyNumber=body))
            mbs.AddLoad(eii.LoadMassProportional(markerNumber=mm, loadVector=[0.0, 0.0, -GRAVITY_M_S2]))
        ovt = exu.OutputVariableType
        sensors = {
            "u": int(mbs.AddSensor(eii.SensorNode(nodeNumber=node, outputVariableType=ovt.Displacement,
                                                  storeInternal=True, writeToFile=False))),
            "w": int(mbs.AddSensor(eii.SensorBody(bodyNumber=chain.body_numbers[i], localPosition=[
                x - chain.x_nodes_m[i], 0.0, 0.0], outputVariableType=ovt.Displacement, storeInternal=True,
                writeToFile=False))),
            # Force output = k (p_mass - p_shaft) + c (v_mass - v_shaft): the force on the shaft
            "force": int(mbs.AddSensor(eii.SensorObject(objectNumber=conn, outputVariableType=ovt.Force,
                                                        storeInternal=True, writeToFile=False))),
        }
        return TunedMassDamperSystem(node=node, body=body, connector=conn, sensors=sensors)

    def _force_now(self, built):
        import exudyn as exu

        h = built.handles[self.name]
        return np.asarray(built.mbs.GetObjectOutput(h.connector, exu.OutputVariableType.Force), dtype=float)[1:3]

    def static_force_yz_n(self, built):
        return self._force_now(built)

    def static_summary(self, built):
        f = self._force_now(built)
        return {"force_on_shaft_yz_n": f, "relative_displacement_yz_m": f / float(self.record.stiffness_n_m)}

    def modal_component(self, supports):
        return self

    def coordinate_groups(self, built):
        """The damper's node coordinates (x, y, z) count as (axial, lateral, lateral) in the modes."""
        return ((built.handles[self.name].node, (0, 1, 1)),)

    def signals(self, built, t, keep, ts):
        h, mbs = built.handles[self.name], built.mbs
        u = interp_columns(ts, t, stored(mbs, h.sensors["u"], keep)[:, 2:4])
        w = interp_columns(ts, t, stored(mbs, h.sensors["w"], keep)[:, 2:4])
        f = interp_columns(ts, t, stored(mbs, h.sensors["force"], keep)[:, 2:4])
        return {"displacement_y": (u[:, 0], "m"), "displacement_z": (u[:, 1], "m"),
                "relative_y": (u[:, 0] - w[:, 0], "m"), "relative_z": (u[:, 1] - w[:, 1], "m"),
                "force_on_shaft_y": (f[:, 0], "N"), "force_on_shaft_z": (f[:, 1], "N")}
