"""The drive: the shaft speed imposed at the forward end through a flexible coupling.

A hub body at x = 0 whose spin angle is prescribed by an ``ObjectConnectorCoordinate`` with
``offsetUserFunction = phi(t)`` (all other hub coordinates fixed) drives segment 0 through
a torsional spring ``2 G J / l`` (the half segment between the face x = 0 and the centre of
segment 0; bending, shear and axial are free: a flexible coupling), damped with
``shaft.damping_s``, so the speed is imposed at x = 0 through the torsional flexibility of
the whole shaft. The reaction of that constraint is the drive torque.

Sensors: ``"drive_torque"``, the raw ``Force`` output of the drive constraint [N m] (1
column). Its sign is Exudyn's: it is MINUS the torque the drive delivers to the shaft about
+x (measured: -1295 N m at t = 25 ms of an 87 rpm, 50 ms ramp, against J_p alpha = +1292 N m):
:func:`drive_torque_n_m` and the signal ``drive_torque`` have the physical sign.
``"drive_coupling_torque"``: ``TorqueLocal`` of the coupling [N m] (3 columns, x first; same
sign as ``"drive_torque"``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from rotorbearing._validation import ParameterError, check_real
from rotorbearing.multibody.component import Component, stored
from rotorbearing.multibody.shaft import SpeedProfile

__all__ = ["DRIVE_SENSOR_SIGN", "ContinuedProfile", "DriveSystem", "ImposedSpeedDrive", "add_imposed_angle", "add_spin_hub",
           "continued_profile", "drive_torque_n_m", "reference_profile"]

#: Sign of the "drive_torque" sensor relative to the torque the drive delivers to the shaft
#: about +x: measured -1 with exudyn 1.13.6 (during the start-up ramp without friction the
#: sensor reads -J alpha).
DRIVE_SENSOR_SIGN = -1.0


@dataclass(frozen=True)
class DriveSystem:
    """Handles of :class:`ImposedSpeedDrive`.

    Attributes
    ----------
    drive_object : int
        The drive constraint (ObjectConnectorCoordinate on the hub spin angle).
    coupling_object : int
        The torsional coupling connector.
    hub_node : int
        The hub node whose spin angle is prescribed.
    speed : SpeedProfile
        The imposed speed.
    sensors : dict
        name -> sensor number.
    """

    drive_object: int
    coupling_object: int
    hub_node: int
    speed: object
    sensors: dict


@dataclass(frozen=True)
class ContinuedProfile(SpeedProfile):
    """A speed profile that continues a previous run: from ``start_speed_rad_s`` and ``start_angle_rad``
    at t = 0, the cosine transition over ``ramp_s`` to ``speed_rad_s``, then constant.

    ``omega(t) = W0 + s r(t)``, ``angle(t) = phi0 + W0 t + s int_0^t r``, ``alpha = s r'``, with ``r``
    the start-up ramp of :class:`~rotorbearing.multibody.shaft.SpeedProfile` to ``|W - W0|`` over
    ``T`` (the one cosine formula) and ``s`` the sign of ``W - W0`` (negative in a run-down). A
    SpeedProfile, so every drive accepts it.

    Parameters
    ----------
    speed_rad_s : float
        Final speed W [rad/s].
    ramp_s : float
        Transition time T [s] (0: the speed W from t = 0).
    start_speed_rad_s : float
        W0 [rad/s]: the speed reference at the end of the previous run.
    start_angle_rad : float
        phi0 [rad]: the reference angle at the end of the previous run, so that the drive
        constraint, the controller's integral and the unbalance phase continue without a jump.

    Examples
    --------
    >>> p = ContinuedProfile(2.0, 0.5, start_speed_rad_s=10.0, start_angle_rad=3.0)
    >>> p.omega(0.0), p.omega(1.0), p.angle(0.0), round(p.angle(1.0), 12)
    (10.0, 2.0, 3.0, 7.0)
    """

    start_speed_rad_s: float = 0.0
    start_angle_rad: float = 0.0

    def __post_init__(self):
        super().__post_init__()
        check_real("start_speed_rad_s", self.start_speed_rad_s, 0.0, 1e4)
        check_real("start_angle_rad", self.start_angle_rad, -1e12, 1e12)

    @property
    def _step(self):
        return SpeedProfile(abs(self.speed_rad_s - self.start_speed_rad_s), self.ramp_s)

    @property
    def _sign(self):
        return 1.0 if self.speed_rad_s >= self.start_speed_rad_s else -1.0

    def omega(self, t):
        """Angular speed [rad/s] at time ``t`` [s]."""
        return self.start_speed_rad_s + self._sign * self._step.omega(t)

    def angle(self, t):
        """Reference angle [rad] at time ``t`` [s] (``start_angle_rad`` at t = 0)."""
        return self.start_angle_rad + self.start_speed_rad_s * t + self._sign * self._step.angle(t)

    def alpha(self, t):
        """Angular acceleration [rad/s^2] at time ``t`` [s]."""
        return self._sign * self._step.alpha(t)


def continued_profile(operating, start_speed_rad_s, start_angle_rad):
    """The :class:`ContinuedProfile` of ``operating`` (OperatingParams): from the previous run's reference
    speed and angle to ``operating.speed_rpm`` over ``operating.ramp_s``."""
    from rotorbearing.units import rpm_to_rad_s

    return ContinuedProfile(float(rpm_to_rad_s(operating.speed_rpm)), operating.ramp_s, start_speed_rad_s,
                            start_angle_rad)


def reference_profile(params, speed_profile=None):
    """The speed reference of a drive: ``speed_profile``, or the cosine ramp of ``params.operating``."""
    from rotorbearing.multibody.shaft import speed_profile as default_profile

    prof = default_profile(params.operating) if speed_profile is None else speed_profile
    if not isinstance(prof, SpeedProfile):
        raise ParameterError(f"speed_profile must be a SpeedProfile, got {type(prof).__name__}")
    return prof


def add_spin_hub(mbs, mass_kg, spin_inertia_kg_m2, omega0_rad_s):
    """A rigid body at x = 0 free only to spin about x (its other coordinates tied to ground).

    Returns ``(hub_node, hub_body, ground_marker, spin_marker)``: the ground coordinate marker
    and the hub's spin-angle marker are what a drive constraint or controller connects.
    """
    import exudyn.itemInterface as eii

    j = spin_inertia_kg_m2
    hub_node = int(mbs.AddNode(eii.NodeRigidBodyRxyz(referenceCoordinates=[0.0] * 6,
                                                     initialVelocities=[0.0, 0.0, 0.0, omega0_rad_s, 0.0, 0.0])))
    hub = int(mbs.AddObject(eii.ObjectRigidBody(mass=mass_kg, inertia=[j, j, j, 0, 0, 0], nodeNumber=hub_node)))
    gnode = mbs.AddNode(eii.NodePointGround(referenceCoordinates=[0.0, 0.0, 0.0]))
    mgc = mbs.AddMarker(eii.MarkerNodeCoordinate(nodeNumber=gnode, coordinate=0))
    for c in (0, 1, 2, 4, 5):  # fixed except the spin angle
        mc = mbs.AddMarker(eii.MarkerNodeCoordinate(nodeNumber=hub_node, coordinate=c))
        mbs.AddObject(eii.ObjectConnectorCoordinate(markerNumbers=[mgc, mc]))
    mspin = mbs.AddMarker(eii.MarkerNodeCoordinate(nodeNumber=hub_node, coordinate=3))
    return hub_node, hub, mgc, mspin


def add_imposed_angle(mbs, ground_marker, spin_marker, profile):
    """The constraint that imposes ``profile``'s angle phi(t) (and its rate) on a spin coordinate.

    Returns ``(constraint, torque_sensor)``: an ``ObjectConnectorCoordinate`` from the ground
    coordinate marker to the spin-angle marker with ``offsetUserFunction = phi(t)``, and the
    sensor of its reaction (the drive torque, sign :data:`DRIVE_SENSOR_SIGN`). Used by the chain's
    hub drive and the FE shaft's drive at x = 0.
    """
    import exudyn as exu
    import exudyn.itemInterface as eii

    def _angle(mbs_, t, item, off, _p=profile):
        return _p.angle(t)

    def _omega(mbs_, t, item, off, _p=profile):
        return _p.omega(t)

    obj = int(mbs.AddObject(eii.ObjectConnectorCoordinate(
        markerNumbers=[ground_marker, spin_marker], offsetUserFunction=_angle, offsetUserFunction_t=_omega)))
    sensor = int(mbs.AddSensor(eii.SensorObject(objectNumber=obj, outputVariableType=exu.OutputVariableType.Force,
                                                storeInternal=True, writeToFile=False)))
    return obj, sensor


class ImposedSpeedDrive(Component):
    """Speed imposed at the forward end (see the module docstring).

    Parameters
    ----------
    params : MultibodyParams
    speed_profile : SpeedProfile or None
        None: ``speed_profile(params.operating)`` (cosine ramp to the operating speed).
    """

    name = "drive"

    def __init__(self, params, speed_profile=None):
        self.params, self.speed = params, reference_profile(params, speed_profile)

    def add(self, mbs, built):
        import exudyn as exu
        import exudyn.itemInterface as eii

        from rotorbearing.multibody.shaft import segment_inertia

        chain = built.handles["shaft"]
        shaft, l, prof = self.params.shaft, chain.element_length_m, self.speed
        hub_m, (hj, _, _) = segment_inertia(shaft, 0.01 * l)
        hub_node, hub, mgc, mspin = add_spin_hub(mbs, hub_m, hj, float(prof.omega(0.0)))

        drive_obj, torque_sensor = add_imposed_angle(mbs, mgc, mspin, prof)
        kt = 2.0 * shaft.shear_modulus_pa * shaft.polar_moment_m4 / l
        mh = mbs.AddMarker(eii.MarkerBodyRigid(bodyNumber=hub, localPosition=[0.0, 0.0, 0.0]))
        m0 = mbs.AddMarker(eii.MarkerBodyRigid(bodyNumber=chain.body_numbers[0], localPosition=[-0.5 * l, 0.0, 0.0]))
        coupling = int(mbs.AddObject(eii.ObjectConnectorRigidBodySpringDamper(
            markerNumbers=[mh, m0],
            stiffness=np.diag([0.0, 0.0, 0.0, kt, 0.0, 0.0]),
            damping=np.diag([0.0, 0.0, 0.0, shaft.damping_s * kt, 0.0, 0.0]),
        )))
        ovt = exu.OutputVariableType
        sensors = {
            "drive_torque": torque_sensor,
            "drive_coupling_torque": int(mbs.AddSensor(eii.SensorObject(
                objectNumber=coupling, outputVariableType=ovt.TorqueLocal, storeInternal=True, writeToFile=False))),
        }
        return DriveSystem(drive_object=drive_obj, coupling_object=coupling, hub_node=hub_node, speed=prof,
                           sensors=sensors)

    def signals(self, built, t, keep, ts):
        h = built.handles[self.name]
        torque = DRIVE_SENSOR_SIGN * stored(built.mbs, h.sensors["drive_torque"], keep)[:, 1]
        return {"drive_torque": (np.interp(ts, t, torque), "N m")}


def drive_torque_n_m(mbs, system):
    """Stored drive torque with the physical sign (positive = driving about +x).

    Parameters
    ----------
    mbs : exudyn.MainSystem
    system : ShaftSystem or DriveSystem
        With the ``"drive_torque"`` sensor.

    Returns
    -------
    t_s : ndarray
        Sensor times [s].
    torque_n_m : ndarray
        Torque delivered by the drive to the shaft [N m].
    """
    if "drive_torque" not in system.sensors:
        raise ParameterError("this shaft system has no drive (built with drive=False)")
    data = stored(mbs, system.sensors["drive_torque"])
    return data[:, 0].copy(), DRIVE_SENSOR_SIGN * data[:, 1]


def start_spin_rad_s(built) -> float:
    """The drive's speed at t = 0 of the assembled model ``built`` [rad/s]: 0 for a start from rest,
    the operating speed's for a start at speed (``operating.ramp_s = 0``); 0 without a drive."""
    drive = built.handles.get("drive")
    return float(drive.speed.omega(0.0)) if drive is not None else 0.0
