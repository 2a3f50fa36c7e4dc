"""Flexible stern shaft as an Exudyn rigid-body chain, with forward support, loads and drive.

Representation (chosen by measurement, see ``models/stern_shaft.toml`` and the
report of :mod:`rotorbearing.multibody.modes`): the shaft of length L is cut into
``n = params.shaft.n_elements`` equal segments of length ``l = L / n``. Each
segment is an ``ObjectRigidBody`` on a ``NodeRigidBodyRxyz`` node (Tait-Bryan
angles; the first angle is the spin about the global x axis, so the shaft can turn
any number of revolutions without reaching the singularity at a second angle of
90 degrees). Neighbouring segments are joined at their common face by an
``ObjectConnectorRigidBodySpringDamper`` whose stiffness is the section stiffness
over the segment length,

    K = diag(E A, k_s G A, k_s G A, G J, E I, E I) / l,

(axial, shear y, shear z, torsion, bending about y, bending about z), with
stiffness-proportional damping ``D = beta K`` (``shaft.damping_s`` = beta). The
segments carry the exact mass and inertia of a solid cylinder of length l
(``J_xx = m R^2 / 2``, ``J_yy = J_zz = m (R^2/4 + l^2/12)``), so rotary inertia and,
when spinning, the gyroscopic moments of the shaft are in the model. With shear
springs the chain converges to Timoshenko beam theory; the measured convergence
(n = 5 ... 40) is tabulated in :mod:`rotorbearing.multibody.modes`. n = 20 (the
default) is within 0.1 % of Timoshenko for the first three pinned-pinned bending
frequencies, within 1 % of the exact static segment reactions in the stern bearing
(0.2 MPa load) and within 0.18 % of the self-weight sag of the simply supported shaft.

Coordinates: shaft axis along global x (x = 0 forward/drive end, x = L aft end),
y horizontal, z vertical up, gravity along -z. Body i (0-based) has its centre at
``x_i = (i + 1/2) l``. The shaft spins in the positive sense about +x (from +y
towards +z).

The model's other parts are components of their own (:mod:`rotorbearing.multibody.component`):
the supports (:mod:`~rotorbearing.multibody.supports`), the drive
(:mod:`~rotorbearing.multibody.drive`), the loads (:mod:`~rotorbearing.multibody.loads`) and
the stern bearing (:mod:`~rotorbearing.multibody.bearing_object`,
:mod:`~rotorbearing.multibody.linear_bearing`). :class:`ShaftChain` is the chain above;
:func:`~rotorbearing.multibody.shaft_system.add_shaft_system` adds the chain with its supports, drive and loads for the studies of
the shaft alone (modes, validation) and returns one :class:`ShaftSystem` handle.

Sensors of the chain (all ``storeInternal=True``, no file), in ``ShaftSystem.sensors``:
``"aft_angular_velocity"`` (angular velocity of the aft segment, global [rad/s]),
``"aft_end_displacement"`` and ``"forward_end_displacement"`` (the shaft axis at x = L and
x = 0 [m]) and ``"mid_bearing_displacement"`` (the shaft axis at the stern bearing's
mid-length [m]); with :func:`~rotorbearing.multibody.shaft_system.add_shaft_system` also those of the supports and the drive.

Solver notes (measured, Exudyn 1.13.6, 20 segments, service supports with six
linear stern springs, 87 rpm constant, step 2e-5 s, EigenSparse):

* generalized-alpha with Exudyn's default modified Newton: 2.9 iterations a step,
  4.8 s wall per simulated second; full Newton (``useModifiedNewton=False``)
  converges in 1 iteration but costs 15 s per simulated second (a Jacobian a step);
* a static solve needs the spin angle fixed: build with ``drive=True`` and
  ``speed_profile=SpeedProfile(0.0, 0.0)`` (with ``drive=False`` the torsional rigid
  mode makes the Jacobian singular); a static Newton relative tolerance of 1e-10
  stalls at about 8e-9, 1e-7 converges (40 and 50 segments too, 60 did not);
* the drive ramp excites the 160 Hz fixed-free torsional mode; with the default
  beta = 1e-5 s it decays slowly (aft-end speed 0.2 % above Omega 0.15 s after a
  50 ms ramp).

Interface used by the other components: :class:`ShaftSystem`, :func:`shaft_marker_at`,
:func:`shaft_node_at`, :func:`ground_marker`, :func:`speed_profile`, :func:`body_index_at`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from rotorbearing._validation import ParameterError, check_real
from rotorbearing.multibody.component import Component, interp_columns, stored
from rotorbearing.units import rpm_to_rad_s

__all__ = [
    "SUPPORTS",
    "SpeedProfile",
    "ShaftSystem",
    "ShaftChain",
    "ground_marker",
    "speed_profile",
    "section_stiffness",
    "segment_inertia",
    "body_index_at",
    "shaft_node_at",
    "shaft_marker_at",
    "check_supports",
]

#: Allowed values of the ``supports`` argument.
SUPPORTS = ("service", "pinned-pinned", "free-free")

def check_supports(supports):
    """Return ``supports`` if it is one of :data:`SUPPORTS`, else raise ParameterError."""
    if supports not in SUPPORTS:
        raise ParameterError(f"supports = {supports!r} is not one of {list(SUPPORTS)}")
    return supports


# --------------------------------------------------------------------------- speed


@dataclass(frozen=True)
class SpeedProfile:
    """Imposed shaft speed: cosine start-up ramp from rest, then constant.

    ``omega(t) = Omega (1 - cos(pi t / T)) / 2`` for ``0 <= t < T`` and ``Omega``
    afterwards. The acceleration ``alpha = Omega pi / (2 T) sin(pi t / T)`` is
    continuous and zero at t = 0 and t = T (only the jerk jumps there). With
    ``T = 0`` the speed is Omega from t = 0 (the shaft then starts with that speed
    as initial condition).

    Iterating gives ``(omega, angle)`` so that ``omega, angle = speed_profile(op)``
    works.

    Parameters
    ----------
    speed_rad_s : float
        Final speed Omega [rad/s].
    ramp_s : float
        Ramp duration T [s] (>= 0).
    """

    speed_rad_s: float
    ramp_s: float

    def __post_init__(self):
        check_real("speed_rad_s", self.speed_rad_s, 0.0, 1e4)
        check_real("ramp_s", self.ramp_s, 0.0, 1e3)

    def omega(self, t):
        """Angular speed [rad/s] at time ``t`` [s] (scalar or array)."""
        W, T = self.speed_rad_s, self.ramp_s
        if type(t) is float or type(t) is int:  # scalar fast path (Exudyn user functions), plain math
            if T <= 0.0:
                return float(W)
            if t < 0.0:
                return 0.0
            return 0.5 * W * (1.0 - math.cos(math.pi * t / T)) if t < T else float(W)
        t = np.asarray(t, dtype=float)
        if T <= 0.0:
            out = np.full_like(t, W)
        else:
            tt = np.clip(t, 0.0, T)
            out = np.where(t < T, 0.5 * W * (1.0 - np.cos(np.pi * tt / T)), W)
            out = np.where(t < 0.0, 0.0, out)
        return float(out) if out.ndim == 0 else out

    def angle(self, t):
        """Drive angle [rad] at time ``t`` [s] (integral of :meth:`omega`, zero at t = 0)."""
        W, T = self.speed_rad_s, self.ramp_s
        if type(t) is float or type(t) is int:  # scalar fast path, plain math
            if T <= 0.0:
                return W * float(t)
            if t < 0.0:
                return 0.0
            if t < T:
                return 0.5 * W * (t - T / math.pi * math.sin(math.pi * t / T))
            return 0.5 * W * T + W * (t - T)
        t = np.asarray(t, dtype=float)
        if T <= 0.0:
            out = W * t
        else:
            tt = np.clip(t, 0.0, T)
            ramp = 0.5 * W * (tt - T / np.pi * np.sin(np.pi * tt / T))
            out = np.where(t < T, ramp, 0.5 * W * T + W * (t - T))
            out = np.where(t < 0.0, 0.0, out)
        return float(out) if out.ndim == 0 else out

    def alpha(self, t):
        """Angular acceleration [rad/s^2] at time ``t`` [s]."""
        W, T = self.speed_rad_s, self.ramp_s
        if type(t) is float or type(t) is int:  # scalar fast path, plain math
            if T <= 0.0 or t < 0.0 or t >= T:
                return 0.0
            return 0.5 * W * math.pi / T * math.sin(math.pi * t / T)
        t = np.asarray(t, dtype=float)
        if T <= 0.0:
            out = np.zeros_like(t)
        else:
            inside = (t >= 0.0) & (t < T)
            out = np.where(inside, 0.5 * W * np.pi / T * np.sin(np.pi * np.clip(t, 0, T) / T), 0.0)
        return float(out) if out.ndim == 0 else out

    def __iter__(self):
        yield self.omega
        yield self.angle


def speed_profile(operating) -> SpeedProfile:
    """Start-up profile of ``operating`` (OperatingParams): cosine ramp over ``ramp_s`` to ``speed_rpm``.

    Returns
    -------
    SpeedProfile
        With methods ``omega(t)`` [rad/s], ``angle(t)`` [rad], ``alpha(t)`` [rad/s^2];
        unpacks as ``omega, angle = speed_profile(op)``.
    """
    return SpeedProfile(speed_rad_s=float(rpm_to_rad_s(operating.speed_rpm)), ramp_s=operating.ramp_s)


# --------------------------------------------------------------------------- system handle


@dataclass(frozen=True)
class ShaftSystem:
    """Handles into an Exudyn MainSystem for the shaft (returned by :func:`~rotorbearing.multibody.shaft_system.add_shaft_system`).

    Attributes
    ----------
    body_numbers : tuple of int
        Object numbers of the shaft segments, forward to aft.
    node_numbers : tuple of int
        Their NodeRigidBodyRxyz node numbers (6 ODE2 coordinates each:
        displacement x, y, z [m], Tait-Bryan angles about x (spin), y, z [rad]).
    x_nodes_m : tuple of float
        Axial positions of the segment centres [m].
    element_length_m : float
        Segment length l [m].
    drive_object : int or None
        The drive constraint (ObjectConnectorCoordinate on the hub spin angle); its
        reaction is the drive torque.
    sensors : dict
        name -> sensor number (see module docstring).
    length_m : float
        Shaft length L [m].
    supports : str
        One of :data:`SUPPORTS`.
    ground_object : int
        The ObjectGround used for supports.
    support_objects : tuple of int
        Support connectors/joints (forward support, or the two pin joints).
    coupling_object : int or None
        The torsional drive coupling connector.
    hub_node : int or None
        The hub node whose spin angle is prescribed.
    polar_inertia_kg_m2 : tuple of float
        Polar inertia J_xx of each segment [kg m^2] (for the gyroscopic matrix).
    mass_kg : tuple of float
        Mass of each segment [kg].
    speed : SpeedProfile or None
        The imposed speed (None without drive).
    loads : dict
        name -> tuple of load numbers ("gravity", "extra_load", "unbalance").
    """

    body_numbers: tuple
    node_numbers: tuple
    x_nodes_m: tuple
    element_length_m: float
    drive_object: int | None
    sensors: dict
    length_m: float = 0.0
    supports: str = "service"
    ground_object: int = -1
    support_objects: tuple = ()
    coupling_object: int | None = None
    hub_node: int | None = None
    polar_inertia_kg_m2: tuple = ()
    mass_kg: tuple = ()
    speed: SpeedProfile | None = None
    loads: dict = field(default_factory=dict)

    @property
    def n_bodies(self) -> int:
        """Number of shaft segments."""
        return len(self.body_numbers)


# --------------------------------------------------------------------------- section properties


def section_stiffness(shaft, element_length_m):
    """Diagonal 6x6 connector stiffness of one segment joint.

    ``diag(E A, k_s G A, k_s G A, G J, E I, E I) / l`` with the units N/m (first
    three) and N m/rad (last three); ``k_s`` is ShaftParams.shear_coefficient.
    """
    l = float(element_length_m)
    E, G = shaft.youngs_modulus_pa, shaft.shear_modulus_pa
    A, I, J = shaft.area_m2, shaft.second_moment_m4, shaft.polar_moment_m4
    ks = shaft.shear_coefficient
    return np.diag([E * A, ks * G * A, ks * G * A, G * J, E * I, E * I]) / l


def segment_inertia(shaft, element_length_m):
    """Mass [kg] and principal inertias ``[J_xx, J_yy, J_zz]`` [kg m^2] of a solid cylinder segment."""
    l = float(element_length_m)
    R = shaft.radius_m
    m = shaft.density_kg_m3 * shaft.area_m2 * l
    jxx = 0.5 * m * R**2
    jd = m * (R**2 / 4.0 + l**2 / 12.0)
    return m, (jxx, jd, jd)


# --------------------------------------------------------------------------- locating points


def body_index_at(system: ShaftSystem, x_m) -> int:
    """Index (0-based, forward to aft) of the segment containing axial position ``x_m`` [m].

    A point on a segment face belongs to the aft segment, except x = L.
    """
    x = check_real("x_m", x_m, 0.0, system.length_m)
    i = int(math.floor(x / system.element_length_m + 1e-12))
    return min(max(i, 0), system.n_bodies - 1)


def shaft_node_at(system: ShaftSystem, x_m):
    """Node of the segment containing ``x_m`` and the local axial offset of that point.

    Returns
    -------
    node_number : int
        NodeRigidBodyRxyz of the segment.
    local_offset_m : float
        Position of the point along the segment's body-fixed x axis, relative to
        the node (segment centre) [m]; the point is ``[local_offset_m, 0, 0]`` in
        body coordinates (it stays on the shaft axis as the shaft spins).
    """
    i = body_index_at(system, x_m)
    return system.node_numbers[i], float(x_m) - system.x_nodes_m[i]


def shaft_marker_at(mbs, system: ShaftSystem, x_m, *, rigid=False) -> int:
    """Add a marker on the shaft axis at ``x_m`` [m] and return its number.

    The marker is a ``MarkerBodyPosition`` (``rigid=False``) or ``MarkerBodyRigid``
    (``rigid=True``) on the segment containing x, at local position
    ``[x - x_centre, 0, 0]``.
    """
    import exudyn.itemInterface as eii

    i = body_index_at(system, x_m)
    local = [float(x_m) - system.x_nodes_m[i], 0.0, 0.0]
    body = system.body_numbers[i]
    if rigid:
        return int(mbs.AddMarker(eii.MarkerBodyRigid(bodyNumber=body, localPosition=local)))
    return int(mbs.AddMarker(eii.MarkerBodyPosition(bodyNumber=body, localPosition=local)))


def ground_marker(mbs, ground, x_m, *, rigid=False):
    """Add a marker on the ground body ``ground`` at ``(x_m, 0, 0)`` [m] and return its number."""
    import exudyn.itemInterface as eii

    pos = [float(x_m), 0.0, 0.0]
    if rigid:
        return int(mbs.AddMarker(eii.MarkerBodyRigid(bodyNumber=ground, localPosition=pos)))
    return int(mbs.AddMarker(eii.MarkerBodyPosition(bodyNumber=ground, localPosition=pos)))


# --------------------------------------------------------------------------- the chain


class ShaftChain(Component):
    """The shaft chain: rigid bodies on Rxyz nodes joined by section springs (module docstring).

    Parameters
    ----------
    params : MultibodyParams
    n_elements : int or None
        Number of segments; None: ``params.shaft.n_elements``.
    omega0_rad_s : float
        Initial spin rate of every segment [rad/s] (the drive's speed at t = 0).

    The handle is a :class:`ShaftSystem` with the chain's fields (no supports, no drive).
    """

    name = "shaft"

    def __init__(self, params, n_elements=None, omega0_rad_s=0.0):
        n = params.shaft.n_elements if n_elements is None else int(n_elements)
        if n < 2 or n > 400:
            raise ParameterError(f"n_elements = {n} is outside the allowed range [2, 400]")
        self.params, self.n, self.omega0 = params, n, float(omega0_rad_s)

    def add(self, mbs, built):
        import exudyn as exu
        import exudyn.itemInterface as eii

        shaft = self.params.shaft
        n, L = self.n, shaft.length_m
        l = L / n
        ground = int(mbs.AddObject(eii.ObjectGround(referencePosition=[0.0, 0.0, 0.0])))
        m_seg, (jxx, jyy, jzz) = segment_inertia(shaft, l)
        K = section_stiffness(shaft, l)
        D = shaft.damping_s * K
        bodies, nodes, xs = [], [], []
        for i in range(n):
            xc = (i + 0.5) * l
            nd = mbs.AddNode(eii.NodeRigidBodyRxyz(referenceCoordinates=[xc, 0.0, 0.0, 0.0, 0.0, 0.0],
                                                   initialVelocities=[0.0, 0.0, 0.0, self.omega0, 0.0, 0.0]))
            bd = mbs.AddObject(eii.ObjectRigidBody(mass=m_seg, inertia=[jxx, jyy, jzz, 0.0, 0.0, 0.0], nodeNumber=nd))
            nodes.append(int(nd))
            bodies.append(int(bd))
            xs.append(xc)
        for i in range(n - 1):
            m0 = mbs.AddMarker(eii.MarkerBodyRigid(bodyNumber=bodies[i], localPosition=[0.5 * l, 0.0, 0.0]))
            m1 = mbs.AddMarker(eii.MarkerBodyRigid(bodyNumber=bodies[i + 1], localPosition=[-0.5 * l, 0.0, 0.0]))
            mbs.AddObject(eii.ObjectConnectorRigidBodySpringDamper(markerNumbers=[m0, m1], stiffness=K, damping=D))
        system = ShaftSystem(body_numbers=tuple(bodies), node_numbers=tuple(nodes), x_nodes_m=tuple(xs),
                             element_length_m=l, drive_object=None, sensors={}, length_m=L, ground_object=ground,
                             polar_inertia_kg_m2=tuple([jxx] * n), mass_kg=tuple([m_seg] * n))
        ovt = exu.OutputVariableType
        xm = min(max(self.params.bearing_centre_m, 0.0), L)
        im = body_index_at(system, xm)
        for name, body, variable, local in (
            ("aft_angular_velocity", bodies[-1], ovt.AngularVelocity, (0.0, 0.0, 0.0)),
            ("aft_end_displacement", bodies[-1], ovt.Displacement, (0.5 * l, 0.0, 0.0)),
            ("forward_end_displacement", bodies[0], ovt.Displacement, (-0.5 * l, 0.0, 0.0)),
            ("mid_bearing_displacement", bodies[im], ovt.Displacement, (xm - xs[im], 0.0, 0.0)),
        ):
            system.sensors[name] = int(mbs.AddSensor(eii.SensorBody(
                bodyNumber=body, localPosition=list(local), outputVariableType=variable, storeInternal=True,
                writeToFile=False)))
        return system

    def signals(self, built, t, keep, ts):
        h, mbs = built.handles[self.name], built.mbs
        sb = self.params.stern_bearing
        mid = interp_columns(ts, t, stored(mbs, h.sensors["mid_bearing_displacement"], keep)[:, 1:])
        spin = np.interp(ts, t, stored(mbs, h.sensors["aft_angular_velocity"], keep)[:, 1])
        return {"journal_y_mid": (mid[:, 1] - sb.bore_offset_y_m, "m"),
                "journal_z_mid": (mid[:, 2] - sb.bore_offset_z_m, "m"),
                "spin_rate": (spin, "rad/s")}
