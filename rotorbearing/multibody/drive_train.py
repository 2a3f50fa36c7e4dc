"""A drive train at the forward end: motor rotor, gear, flexible coupling and a PI speed controller.

The alternative to the imposed spin of :mod:`rotorbearing.multibody.drive`, chosen by
``drive.model = "train"`` (:class:`rotorbearing.multibody.params.DriveParams`).

Model (all on the shaft side of the gear)
-----------------------------------------
The gear is rigid and lossless, so the motor turning at ``i`` times the shaft side
(``i = gear_ratio``) is one body on the shaft side with the reflected inertia
``i^2 J_m`` (:func:`reflected`): a hub node at x = 0 (``NodeRigidBodyRxyz``, all
coordinates but the spin fixed, as the imposed drive's hub), whose spin angle ``psi``
is the motor angle over ``i``. The motor speed is ``i psi'``.

The controller is PI on the motor speed with the reference ``i omega_ref(t)``, the same
cosine start-up ramp as the imposed drive (:func:`rotorbearing.multibody.shaft.speed_profile`):
``T_m = k_p (i omega_ref - i psi') + k_i int (i omega_ref - i psi') dt``. Both speeds start
at the same value, so the integral is ``i (phi_ref(t) - psi)`` exactly: the controller is a
spring-damper from the reference angle to the hub, with the reflected gains ``i^2 k_i`` and
``i^2 k_p`` and the torque ``i T_m`` on the hub (an ``ObjectConnectorCoordinateSpringDamper``
from ground to the hub spin with a force user function, no integrator state). There is no
torque limit (the recorded motor torque is a signal).

The coupling joins the hub to the centre of segment 0: the coupling stiffness ``k_c`` in
series with the half segment ``2 G J / l`` between x = 0 and that centre, as one torsional
spring ``k = (1/k_c + l/(2 G J))^-1`` (bending, shear and axial free, as the imposed drive),
with the damping of the two Kelvin-Voigt elements in series at small loss,
``c = c_c (k/k_c)^2 + beta k_h (k/k_h)^2`` (``k_h = 2 G J / l``, ``beta = shaft.damping_s``;
each element's damping weighted by the square of its share of the twist):
:func:`coupling_stiffness_damping`.

The handle's ``speed`` is the reference profile: the unbalance of
:mod:`rotorbearing.multibody.loads` rotates with it, so with the train its phase neglects
the controller's angle error as well as the twist (at 87 rpm and 0.2 MPa the shaft speed
settles to within 0.1 % of the reference; the angle error is what the integral gain
removes).

Static solve: at rest the reference angle is 0 (the quasi-time of the static solve is
1e-9 s) and the integral gain holds the hub spin, so the static problem is regular and
the controller torque is zero there.

Signals: ``drive_torque`` (n,): torque the coupling delivers to the shaft about +x [N m]
(same name and meaning as the imposed drive's); ``motor_speed`` (n,): motor speed
``i psi'`` [rad/s]; ``motor_torque`` (n,): controller torque at the motor shaft [N m].

Linear torsion (controller proportional part and damping aside): the reflected motor
inertia on the spring ``i^2 k_i`` to ground, the coupling spring, the shaft:
:func:`rotorbearing.multibody.closed_form.torsion_drive_train_hz` is its frequency equation.
"""

from __future__ import annotations

import numpy as np

from rotorbearing.multibody.component import Component, stored
from rotorbearing.multibody.drive import DRIVE_SENSOR_SIGN, DriveSystem, add_spin_hub, reference_profile

__all__ = ["DRIVE_TRAIN_SIGNAL_UNITS", "DriveTrain", "reflected", "coupling_stiffness_damping"]

#: Units of the drive train's signals (the imposed drive gives ``drive_torque`` only).
DRIVE_TRAIN_SIGNAL_UNITS = {"drive_torque": "N m", "motor_speed": "rad/s", "motor_torque": "N m"}


def reflected(drive):
    """Motor quantities on the shaft side of the rigid gear.

    Parameters
    ----------
    drive : DriveParams

    Returns
    -------
    inertia_kg_m2 : float
        ``i^2 J_m`` [kg m^2].
    stiffness_n_m_rad : float
        Integral gain ``i^2 k_i`` [N m/rad] (the controller's spring to the reference angle).
    damping_n_m_s_rad : float
        Proportional gain ``i^2 k_p`` [N m s/rad].
    """
    i2 = drive.gear_ratio**2
    return i2 * drive.motor_inertia_kg_m2, i2 * drive.integral_gain_n_m_rad, i2 * drive.speed_gain_n_m_s_rad


def coupling_stiffness_damping(params, element_length_m):
    """Torsional spring and damper between the hub and the centre of segment 0 (module docstring).

    Parameters
    ----------
    params : MultibodyParams
    element_length_m : float
        Shaft segment length l [m].

    Returns
    -------
    k_n_m_rad : float
        ``(1/k_c + l/(2 G J))^-1`` [N m/rad].
    c_n_m_s_rad : float
        ``c_c (k/k_c)^2 + beta k_h (k/k_h)^2`` [N m s/rad].
    """
    shaft, d = params.shaft, params.drive
    kh = 2.0 * shaft.shear_modulus_pa * shaft.polar_moment_m4 / element_length_m
    kc = d.coupling_stiffness_n_m_rad
    k = 1.0 / (1.0 / kc + 1.0 / kh)
    c = d.coupling_damping_n_m_s_rad * (k / kc) ** 2 + shaft.damping_s * kh * (k / kh) ** 2
    return k, c


class DriveTrain(Component):
    """Motor, gear, coupling and PI speed controller (see the module docstring).

    Parameters
    ----------
    params : MultibodyParams
        ``params.drive`` holds the train's parameters.
    speed_profile : SpeedProfile or None
        Speed reference of the shaft side; None: ``speed_profile(params.operating)``.

    The handle is a :class:`~rotorbearing.multibody.drive.DriveSystem`: ``drive_object`` is
    the controller connector, ``hub_node`` the motor's node, ``speed`` the reference.
    """

    name = "drive"

    def __init__(self, params, speed_profile=None):
        self.params, self.speed = params, reference_profile(params, speed_profile)

    def add(self, mbs, built):
        import exudyn as exu
        import exudyn.itemInterface as eii

        prof = self.speed
        jm, kg, dg = reflected(self.params.drive)
        # the motor: lateral inertias are irrelevant (those coordinates are fixed); spin inertia i^2 J_m
        hub_node, hub, mgc, mspin = add_spin_hub(mbs, 1.0, jm, float(prof.omega(0.0)))

        def _controller(mbs_, t, item, u, v, k, d, offset, _p=prof):
            # u, v: hub spin angle and rate (ground marker first); force = k (u - phi_ref) + d (v - omega_ref)
            return k * (u - _p.angle(t)) + d * (v - _p.omega(t))

        controller = int(mbs.AddObject(eii.ObjectConnectorCoordinateSpringDamper(
            markerNumbers=[mgc, mspin], stiffness=kg, damping=dg, springForceUserFunction=_controller)))
        coupling, coupling_sensor = self.add_coupling(mbs, built, hub, mspin)
        ovt = exu.OutputVariableType
        sensors = {
            "drive_coupling_torque": coupling_sensor,
            "motor_controller_force": int(mbs.AddSensor(eii.SensorObject(
                objectNumber=controller, outputVariableType=ovt.Force, storeInternal=True, writeToFile=False))),
            "motor_angular_velocity": int(mbs.AddSensor(eii.SensorNode(
                nodeNumber=hub_node, outputVariableType=ovt.AngularVelocity, storeInternal=True, writeToFile=False))),
        }
        return DriveSystem(drive_object=controller, coupling_object=coupling, hub_node=hub_node, speed=prof,
                           sensors=sensors)

    def add_coupling(self, mbs, built, hub, hub_spin_marker):
        """The torsional coupling from the motor's hub to the shaft: a rigid-body spring-damper to the
        chain's first body, whose centre lies half an element inboard, so the coupling's stiffness is
        in series with that half element's (:func:`coupling_stiffness_damping`). Returns the connector
        and the sensor of its torque about x (column 1 of its stored data)."""
        import exudyn as exu
        import exudyn.itemInterface as eii

        chain = built.handles["shaft"]
        l = chain.element_length_m
        kc, cc = coupling_stiffness_damping(self.params, l)
        mh = mbs.AddMarker(eii.MarkerBodyRigid(bodyNumber=hub, localPosition=[0.0, 0.0, 0.0]))
        m0 = mbs.AddMarker(eii.MarkerBodyRigid(bodyNumber=chain.body_numbers[0], localPosition=[-0.5 * l, 0.0, 0.0]))
        coupling = int(mbs.AddObject(eii.ObjectConnectorRigidBodySpringDamper(
            markerNumbers=[mh, m0],
            stiffness=np.diag([0.0, 0.0, 0.0, kc, 0.0, 0.0]),
            damping=np.diag([0.0, 0.0, 0.0, cc, 0.0, 0.0]),
        )))
        sensor = int(mbs.AddSensor(eii.SensorObject(objectNumber=coupling, outputVariableType=exu.OutputVariableType.TorqueLocal,
                                                    storeInternal=True, writeToFile=False)))
        return coupling, sensor

    def signals(self, built, t, keep, ts):
        h, mbs, i = built.handles[self.name], built.mbs, self.params.drive.gear_ratio
        torque = DRIVE_SENSOR_SIGN * stored(mbs, h.sensors["drive_coupling_torque"], keep)[:, 1]
        speed = i * stored(mbs, h.sensors["motor_angular_velocity"], keep)[:, 1]
        # the connector force k (u - phi_ref) + ... acts against u: the torque on the hub is its negative
        motor = -stored(mbs, h.sensors["motor_controller_force"], keep)[:, 1] / i
        u = DRIVE_TRAIN_SIGNAL_UNITS
        return {"drive_torque": (np.interp(ts, t, torque), u["drive_torque"]),
                "motor_speed": (np.interp(ts, t, speed), u["motor_speed"]),
                "motor_torque": (np.interp(ts, t, motor), u["motor_torque"])}
