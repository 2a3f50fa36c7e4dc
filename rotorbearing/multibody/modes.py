"""Natural frequencies, mode classification and Campbell diagram of the Exudyn shaft model.

The linear model is taken from Exudyn itself: the model's own component list, each component
as its linear stand-in (:func:`linear_components`: the shaft, the supports, the drive, every
bearing as springs of its segment stiffness, a tuned mass damper as itself; no loads) is
assembled and
``mbs.ComputeLinearizedSystem(projectIntoConstraintNullspace=True)`` gives the mass
and stiffness matrices projected into the null space N of the constraints (pins,
drive): ``M_r = N M N^T``, ``q = N^T q_r``. The undamped modes solve
``K_r v = w^2 M_r v`` (``scipy.linalg.eigh``).

Gyroscopic matrix
-----------------
Exudyn's own linearisation at a spinning state is not usable for a Campbell
diagram: the segment nodes use Tait-Bryan angles whose tilt angles are measured in
the spinning frame, and the velocity Jacobian at spin Omega couples the tilts with
``Omega (2 J_d - J_p)`` (measured: 6868.8 = 100 rad/s * (2 * 34.908 - 1.128) kg m^2
for a 1.25 m segment), i.e. rotating-frame Coriolis terms of a time-varying
linearisation. The Campbell diagram therefore uses the inertial-frame gyroscopic
matrix of each rigid segment (tilt angles theta_y, theta_z about the fixed y, z axes,
which equal the Tait-Bryan angles at the reference state):

    J_d theta_y'' + J_p Omega theta_z' = M_y,   J_d theta_z'' - J_p Omega theta_y' = M_z,

so ``G`` has ``+J_p`` at (theta_y, theta_z) and ``-J_p`` at (theta_z, theta_y)
(Friswell, Penny, Garvey, Lees, Dynamics of Rotating Machines, CUP 2010, ch. 3,
rigid rotor). The quadratic eigenproblem ``(s^2 M + s Omega G + K) v = 0`` is solved in
state space. It is checked against the closed-form spinning Rayleigh beam
(:func:`rayleigh_spinning_pinned_pinned_hz`).

Classification
--------------
Every mode's kinetic energy ``v_i (M v)_i`` is split over the coordinate groups of
the segment nodes (and the hub): axial (x), lateral (y, z, theta_y, theta_z) and
torsion (theta_x). The mode takes the dominant group ("bending", "torsion",
"axial"); modes below ``rigid_tol_hz`` are "rigid". The two bending modes of each
pair (the y-z and x-z planes; degenerate for the isotropic supports) are merged
into one entry of ``bending_frequencies_hz`` when they agree within
``pair_rel_tol``. At speed, each pair splits into backward and forward whirl,
identified by the orbit sense ``sum Im(v_y conj(v_z))`` of the translations
(positive = forward, the sense of the spin about +x); then
``bending_frequencies_hz`` lists the mean of each pair.

Convergence of the rigid-body chain
-----------------------------------
Measured with :func:`compute_modes` (Exudyn 1.13.6): error of the first three
pinned-pinned bending frequencies against Timoshenko (15.005 / 59.727 / 133.305 Hz):

====  ==========================  ========================
n     error [%]                   free-free error [%]
====  ==========================  ========================
5     +0.036 / -0.066 / -1.421    -0.105 / -1.132 / -5.966
10    +0.024 / +0.081 / +0.127    -0.006 / -0.047 / -0.191
20    +0.012 / +0.047 / +0.097    -0.001 / -0.005 / -0.019
40    +0.006 / +0.024 / +0.052    -0.000 / -0.001 / -0.004
====  ==========================  ========================

(The 20-segment model is 0.15 / 0.61 / 1.36 % below Euler-Bernoulli, 15.030 /
60.121 / 135.272 Hz, which neglects shear deformation and rotary inertia: the
Timoshenko values are 0.17 / 0.65 / 1.45 % lower than EB.) n = 20 is the default: static segment reactions in the stern
bearing agree with the exact beam solution within 1 % (0.2 MPa load), the
self-weight sag of the simply supported shaft within 0.18 %.

Build + linearisation + eigenanalysis takes 1 / 2 / 4 / 18 ms for n = 5 / 10 / 20 / 40
with one BLAS thread (``OPENBLAS_NUM_THREADS=1``); with the default multi-threaded
OpenBLAS on the shared 2-core machine the same calls took 0.02-1 s.

Gyroscopic split (measured, 20 segments)
----------------------------------------
Forward minus backward whirl, first four bending pairs: "service" 0.0061 / 0.0215 /
0.0367 / 0.0327 Hz at 141 rpm and 0.0211 / 0.0745 / 0.127 / 0.113 Hz at 489 rpm
(first pair 23.305 Hz: 0.026 % and 0.09 %); "pinned-pinned" 0.0137 / 0.0544 Hz at
489 rpm against 0.0138 / 0.0549 Hz of the spinning Rayleigh beam. In the paper's
range (22-141 rpm) the split is below 0.04 Hz for every mode below 250 Hz, i.e.
negligible; the 1x line meets the first service bending mode only at 1398 rpm.

"service" supports: the forward support plus every bearing of the component list
linearised as one isotropic lateral spring per contact segment at its centre, stiffness ``liner_stiffness_n_m2 * segment_length`` (all segments in
contact; a first approximation - the static contact may lift some segments off,
pass ``segment_stiffness_n_m`` from the static solution then). The drive
constraint fixes the spin angle at x = 0, so torsion is fixed-free (with
``drive.model = "train"`` the motor inertia, coupling and the controller's integral
gain take its place: :mod:`rotorbearing.multibody.drive_train`; the proportional gain
is damping and does not enter the undamped modes); for "pinned-pinned" and
"free-free" the drive is left out (torsion free-free).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np
import scipy.linalg as sla

from rotorbearing._validation import ParameterError, check_int, check_real
from rotorbearing.multibody import closed_form as cf
from rotorbearing.multibody.shaft import check_supports
from rotorbearing.units import rpm_to_rad_s

__all__ = [
    "LinearShaftModel",
    "ModesResult",
    "CampbellResult",
    "linear_components",
    "linear_shaft_model",
    "compute_modes",
    "campbell",
    "closed_form_reference",
    "rayleigh_spinning_pinned_pinned_hz",
]

_GROUPS = ("axial", "bending", "torsion")
#: group of each of the 6 Rxyz node coordinates (x, y, z, theta_x, theta_y, theta_z)
_COORD_GROUP = (0, 1, 1, 2, 1, 1)


@dataclass(frozen=True)
class LinearShaftModel:
    """Linear model of the shaft in the constraint null space.

    Attributes
    ----------
    mass, stiffness, gyroscopic : ndarray
        Reduced matrices ``M_r``, ``K_r`` and ``G_r`` (gyroscopic per unit spin speed,
        multiply by Omega [rad/s]).
    nullspace : ndarray
        N with ``q_full = N^T q_r``.
    mass_full : ndarray
        Unreduced mass matrix (for energy shares).
    coord_group : ndarray of int
        Group of each full coordinate (0 axial, 1 lateral, 2 torsion, -1 other).
    y_index, z_index : ndarray of int
        Full indices of the lateral translations of the shaft nodes.
    supports : str
    n_elements : int
    build_time_s : float
        Wall time to build, assemble and linearise [s].
    """

    mass: np.ndarray
    stiffness: np.ndarray
    gyroscopic: np.ndarray
    nullspace: np.ndarray
    mass_full: np.ndarray
    coord_group: np.ndarray
    y_index: np.ndarray
    z_index: np.ndarray
    supports: str
    n_elements: int
    build_time_s: float = 0.0


def _check_segment_stiffness(params, segment_stiffness_n_m):
    n = params.stern_bearing.n_segments
    if segment_stiffness_n_m is None:
        return [params.segment_stiffness_n_m] * n
    k = list(np.atleast_1d(np.asarray(segment_stiffness_n_m, dtype=float)))
    if len(k) != n:
        raise ParameterError(f"segment_stiffness_n_m needs {n} values (one per segment), got {len(k)}")
    for v in k:
        check_real("segment_stiffness_n_m", v, 0.0, 1e14)
    return k


class _LinearBuild:
    """The ``built`` argument of the components added to the linear model (handles so far)."""

    def __init__(self, params):
        self.params, self.handles, self.components = params, {}, []


def linear_components(params, supports, *, n_elements=None, segment_stiffness_n_m=None):
    """The components of the linear model of the modes: the model's own list, each as its
    :meth:`~rotorbearing.multibody.component.Component.modal_component`.

    The shaft (``n_elements`` segments), the support set ``supports``, the drive (service
    supports only: torsion fixed-free; else torsion free-free), no loads; the bearing housing
    (service supports, ``housing.enabled``) as a point mass on its mount, carrying the stern
    bearing's springs; then every instance of ``params.component_records``: a bearing as
    undamped springs of its segment stiffness (service supports only; ``segment_stiffness_n_m``
    for the stern bearing), a tuned mass damper as itself.
    """
    from rotorbearing.multibody.build import model_components
    from rotorbearing.multibody.registry import drive_component, shaft_component, supports_component

    sup = supports_component(params, supports)
    drive = drive_component(params, None) if sup.carries_bearings else None
    fixed = [shaft_component(params, n_elements=n_elements,
                             omega0_rad_s=float(drive.speed.omega(0.0)) if drive else 0.0), sup]
    fixed += [drive] if drive else []
    instances = model_components(params, None, friction=False)[4:]  # after shaft, supports, drive, loads
    out = []
    for c in instances:
        m = c.modal_component(sup)
        if m is not None and c.name == "stern_bearing" and segment_stiffness_n_m is not None:
            m.stiffness_n_m = _check_segment_stiffness(params, segment_stiffness_n_m)
        if m is not None:
            out.append(m)
    return fixed + out


def linear_shaft_model(params, supports="pinned-pinned", *, n_elements=None, segment_stiffness_n_m=None):
    """Build the Exudyn shaft (no loads) and return its :class:`LinearShaftModel`.

    Parameters
    ----------
    params : MultibodyParams
    supports : {"service", "pinned-pinned", "free-free"}
    n_elements : int or None
        Number of shaft segments (None: ``params.shaft.n_elements``).
    segment_stiffness_n_m : sequence of float or None
        "service" only: lateral stiffness of each stern-bearing segment [N/m]
        (default ``liner_stiffness_n_m2 * segment_length``).
    """
    import exudyn as exu

    check_supports(supports)
    # its gyroscopic matrix and groups are of rigid-body nodes (the FE shaft's own: rotorbearing.fe.modal)
    params.check_rigid_chain("the modes of the component list")
    t0 = time.perf_counter()
    n = params.shaft.n_elements if n_elements is None else check_int("n_elements", n_elements, 2, 400)
    if supports != "service" and segment_stiffness_n_m is not None:
        raise ParameterError("segment_stiffness_n_m applies to supports='service' only")
    sc = exu.SystemContainer()
    mbs = sc.AddSystem()
    built = _LinearBuild(params)
    for c in linear_components(params, supports, n_elements=n, segment_stiffness_n_m=segment_stiffness_n_m):
        built.handles[c.name] = c.add(mbs, built)
        built.components.append(c)
    system = built.handles["shaft"]
    mbs.Assemble()
    M_full, K_full, _ = mbs.ComputeLinearizedSystem()
    out = mbs.ComputeLinearizedSystem(projectIntoConstraintNullspace=True, returnConstraintNullspace=True)
    Mr, Kr, N = np.asarray(out[0]), np.asarray(out[1]), np.asarray(out[-1])
    nfull = M_full.shape[0]
    if N.size == 0:
        N = np.eye(nfull)
    group = -np.ones(nfull, dtype=int)
    G_full = np.zeros((nfull, nfull))
    yi, zi = [], []
    for nd, jp in zip(system.node_numbers, system.polar_inertia_kg_m2):
        i0 = mbs.GetNodeODE2Index(nd)
        group[i0 : i0 + 6] = _COORD_GROUP
        G_full[i0 + 4, i0 + 5] += jp
        G_full[i0 + 5, i0 + 4] -= jp
        yi.append(i0 + 1)
        zi.append(i0 + 2)
    drive = built.handles.get("drive")
    if drive is not None:
        i0 = mbs.GetNodeODE2Index(drive.hub_node)
        group[i0 : i0 + 6] = _COORD_GROUP
    for c in built.components:
        for node, groups in c.coordinate_groups(built):
            i0 = mbs.GetNodeODE2Index(node)
            group[i0 : i0 + len(groups)] = groups
    Gr = N @ G_full @ N.T
    return LinearShaftModel(
        mass=0.5 * (Mr + Mr.T),
        stiffness=0.5 * (Kr + Kr.T),
        gyroscopic=Gr,
        nullspace=N,
        mass_full=np.asarray(M_full),
        coord_group=group,
        y_index=np.array(yi),
        z_index=np.array(zi),
        supports=supports,
        n_elements=n,
        build_time_s=time.perf_counter() - t0,
    )


def _shares(model, v_full):
    """Kinetic-energy shares (axial, lateral, torsion) of full-coordinate vectors (columns)."""
    Mv = model.mass_full @ v_full
    e = np.real(np.conj(v_full) * Mv)
    tot = np.sum(e, axis=0)
    tot = np.where(tot > 0, tot, 1.0)
    return np.stack([np.sum(e[model.coord_group == g], axis=0) / tot for g in range(3)], axis=1)


def _merge_pairs(freqs, rel_tol):
    out = []
    for f in freqs:
        if out and abs(f - out[-1]) <= rel_tol * max(abs(f), 1e-30):
            continue
        out.append(f)
    return out


@dataclass(frozen=True)
class ModesResult:
    """Natural frequencies of the shaft model.

    Attributes
    ----------
    supports : str
    speed_rpm : float
        Shaft speed of the gyroscopic matrix [rpm] (0: non-rotating).
    n_elements : int
    bending_frequencies_hz : tuple of float
        Distinct bending frequencies, ascending, each pair of lateral planes merged
        (at speed: the mean of backward and forward whirl) [Hz].
    torsional_frequencies_hz, axial_frequencies_hz : tuple of float
        Elastic torsional / axial frequencies [Hz].
    forward_whirl_hz, backward_whirl_hz : tuple of float
        At speed > 0: forward / backward whirl frequency of each bending pair [Hz]
        (at 0 rpm both equal the bending frequencies).
    raw_frequencies_hz : tuple of float
        All eigenfrequencies ascending, including rigid-body zeros [Hz].
    mode_kinds : tuple of str
        "rigid", "bending", "torsion" or "axial" for each raw frequency.
    energy_shares : tuple of (float, float, float)
        Kinetic-energy share (axial, lateral, torsion) of each raw mode.
    n_rigid : int
        Number of rigid-body modes (below ``rigid_tol_hz``).
    timing_s : dict
        "build" (Exudyn build + linearisation) and "eigen" wall times [s].
    """

    supports: str
    speed_rpm: float
    n_elements: int
    bending_frequencies_hz: tuple
    torsional_frequencies_hz: tuple
    axial_frequencies_hz: tuple
    forward_whirl_hz: tuple
    backward_whirl_hz: tuple
    raw_frequencies_hz: tuple
    mode_kinds: tuple
    energy_shares: tuple
    n_rigid: int
    timing_s: dict = field(default_factory=dict)


def _kind(shares, f, rigid_tol_hz):
    if f < rigid_tol_hz:
        return "rigid"
    return _GROUPS[int(np.argmax(shares))]


def _undamped(model):
    """Undamped modes: frequencies [Hz] ascending, mass-normalised reduced eigenvectors, energy shares."""
    w2, V = sla.eigh(model.stiffness, model.mass)
    f = np.sqrt(np.abs(w2)) / (2 * math.pi)
    return f, V, _shares(model, model.nullspace.T @ V)


def _whirl_modes(model, omega_rad_s, undamped, n_basis):
    """Gyroscopic modes in the basis of the lowest ``n_basis`` undamped modes.

    With mass-normalised modes Phi, ``(s^2 I + s Omega Phi^T G Phi + diag(w^2)) eta = 0``
    is solved as a standard eigenproblem of size 2 n_basis. Returns frequencies [Hz]
    (ascending, Im(s) > 0), energy shares and the orbit sense of each mode.
    """
    f, V, _ = undamped
    m = min(n_basis, len(f))
    Phi = V[:, :m]
    W2 = np.diag((2 * math.pi * f[:m]) ** 2)
    Gm = omega_rad_s * (Phi.T @ model.gyroscopic @ Phi)
    A = np.block([[np.zeros((m, m)), np.eye(m)], [-W2, -Gm]])
    s, X = np.linalg.eig(A)
    keep = s.imag > 1e-9
    s, X = s[keep], X[:m, keep]
    order = np.argsort(s.imag)
    s, X = s[order], X[:, order]
    vf = model.nullspace.T @ (Phi @ X)
    sh = _shares(model, vf)
    ay, az = vf[model.y_index], vf[model.z_index]
    sense = np.sum(np.imag(ay * np.conj(az)), axis=0)
    return s.imag / (2 * math.pi), sh, sense


def compute_modes(
    params,
    supports="pinned-pinned",
    speed_rpm=0.0,
    n_modes=6,
    *,
    n_elements=None,
    segment_stiffness_n_m=None,
    rigid_tol_hz=0.5,
    pair_rel_tol=1e-5,
    model=None,
    n_basis=60,
    _undamped_modes=None,
) -> ModesResult:
    """Natural frequencies and mode kinds of the shaft model.

    Parameters
    ----------
    params : MultibodyParams
    supports : {"pinned-pinned", "free-free", "service"}
    speed_rpm : float
        Spin speed for the gyroscopic matrix [rpm] (>= 0).
    n_modes : int
        Number of distinct bending frequencies to report (torsion and axial: up to
        the same number).
    n_elements : int or None
        Number of shaft segments (None: ``params.shaft.n_elements``).
    segment_stiffness_n_m : sequence of float or None
        "service": per-segment stern-bearing stiffness [N/m] (default: liner
        stiffness times segment length, all segments in contact).
    rigid_tol_hz : float
        Frequencies below this are rigid-body modes [Hz].
    pair_rel_tol : float
        Relative tolerance for merging the two lateral planes of a bending pair.
    model : LinearShaftModel or None
        Re-use a model built by :func:`linear_shaft_model`.
    n_basis : int
        At speed > 0: number of lowest undamped modes used as the basis of the
        gyroscopic eigenproblem (modal truncation; 60 of the ~120 modes of the
        20-segment model change the first four whirl frequencies by < 2e-8
        relative at 489 rpm, < 3e-7 at 2000 rpm, against the full basis).
    """
    check_supports(supports)
    speed_rpm = check_real("speed_rpm", speed_rpm, 0.0, 1e5)
    n_modes = check_int("n_modes", n_modes, 1, 200)
    if model is None:
        model = linear_shaft_model(
            params, supports, n_elements=n_elements, segment_stiffness_n_m=segment_stiffness_n_m
        )
    t0 = time.perf_counter()
    und = _undamped(model) if _undamped_modes is None else _undamped_modes
    f, V, shares = und
    kinds = [_kind(shares[i], f[i], rigid_tol_hz) for i in range(len(f))]
    bend = _merge_pairs([f[i] for i in range(len(f)) if kinds[i] == "bending"], pair_rel_tol)
    tors = [f[i] for i in range(len(f)) if kinds[i] == "torsion"]
    axial = [f[i] for i in range(len(f)) if kinds[i] == "axial"]
    fw = bw = tuple(bend[:n_modes])
    if speed_rpm > 0.0:
        fs, sh, sense = _whirl_modes(model, float(rpm_to_rad_s(speed_rpm)), und, n_basis)
        fw, bw = _whirl_pairs(fs, sh, sense, rigid_tol_hz, n_modes)
        bend = [0.5 * (a + b) for a, b in zip(fw, bw)]
    return ModesResult(
        supports=supports,
        speed_rpm=speed_rpm,
        n_elements=model.n_elements,
        bending_frequencies_hz=tuple(float(x) for x in bend[:n_modes]),
        torsional_frequencies_hz=tuple(float(x) for x in tors[:n_modes]),
        axial_frequencies_hz=tuple(float(x) for x in axial[:n_modes]),
        forward_whirl_hz=tuple(float(x) for x in fw),
        backward_whirl_hz=tuple(float(x) for x in bw),
        raw_frequencies_hz=tuple(float(x) for x in f),
        mode_kinds=tuple(kinds),
        energy_shares=tuple(tuple(float(v) for v in row) for row in shares),
        n_rigid=int(sum(k == "rigid" for k in kinds)),
        timing_s={"build": model.build_time_s, "eigen": time.perf_counter() - t0},
    )


def _whirl_pairs(fs, shares, sense, rigid_tol_hz, n_modes):
    """(forward, backward) whirl frequencies [Hz] of the first ``n_modes`` bending pairs of
    :func:`_whirl_modes`' output: consecutive lateral (bending-dominated) modes above ``rigid_tol_hz``
    taken two by two, the higher of a pair forward unless its whirl sense says otherwise."""
    lat = [i for i in range(len(fs)) if fs[i] >= rigid_tol_hz and int(np.argmax(shares[i])) == 1]
    fwl, bwl = [], []
    for j in range(0, min(2 * n_modes, len(lat) - len(lat) % 2), 2):
        a, b = lat[j], lat[j + 1]
        lo, hi = (a, b) if fs[a] <= fs[b] else (b, a)
        if sense[lo] > 0 and sense[hi] < 0:  # forward below backward (not expected)
            lo, hi = hi, lo
        bwl.append(fs[lo])
        fwl.append(fs[hi])
    return tuple(fwl), tuple(bwl)


@dataclass(frozen=True)
class CampbellResult:
    """Whirl frequencies versus shaft speed.

    Attributes
    ----------
    speeds_rpm : ndarray, shape (n_speeds,)
    forward_hz, backward_hz : ndarray, shape (n_speeds, n_modes)
        Forward / backward whirl frequency of bending pair k at each speed [Hz].
    torsional_hz : ndarray, shape (n_modes_t,)
        Torsional frequencies (speed-independent in the linear model) [Hz].
    supports : str
    n_elements : int
    """

    speeds_rpm: np.ndarray
    forward_hz: np.ndarray
    backward_hz: np.ndarray
    torsional_hz: np.ndarray
    supports: str
    n_elements: int

    @property
    def max_split_hz(self):
        """Largest forward-backward split over all speeds and modes [Hz]."""
        return float(np.max(self.forward_hz - self.backward_hz))


def campbell(params, speeds_rpm, *, supports="service", n_modes=4, n_elements=None, segment_stiffness_n_m=None):
    """Campbell diagram: forward and backward whirl frequencies at each speed.

    Parameters
    ----------
    params : MultibodyParams
    speeds_rpm : array_like
        Shaft speeds [rpm] (>= 0), e.g. 22-141 rpm (the paper's test points) and up to 489.
    supports, n_modes, n_elements, segment_stiffness_n_m
        As in :func:`compute_modes`.
    """
    speeds = np.atleast_1d(np.asarray(speeds_rpm, dtype=float))
    for v in speeds:
        check_real("speeds_rpm", v, 0.0, 1e5)
    model = linear_shaft_model(params, supports, n_elements=n_elements, segment_stiffness_n_m=segment_stiffness_n_m)
    fw = np.full((len(speeds), n_modes), np.nan)
    bw = np.full((len(speeds), n_modes), np.nan)
    tors = ()
    und = _undamped(model)
    for i, n in enumerate(speeds):
        r = compute_modes(params, supports, float(n), n_modes, model=model, _undamped_modes=und)
        k = min(n_modes, len(r.forward_whirl_hz))
        fw[i, :k] = r.forward_whirl_hz[:k]
        bw[i, :k] = r.backward_whirl_hz[:k]
        tors = r.torsional_frequencies_hz
    return CampbellResult(
        speeds_rpm=speeds,
        forward_hz=fw,
        backward_hz=bw,
        torsional_hz=np.array(tors),
        supports=supports,
        n_elements=model.n_elements,
    )


def rayleigh_spinning_pinned_pinned_hz(shaft, speed_rad_s, n_modes=3):
    """Backward and forward whirl of a spinning pinned-pinned Rayleigh shaft [Hz].

    Notes
    -----
    With rotary inertia ``rho I`` and the gyroscopic moment ``rho I_p Omega``
    (``I_p = 2 I``) per unit length, mode ``k = n pi / L`` gives
    ``(rho A + rho I k^2) w^2 -/+ 2 rho I Omega k^2 w - E I k^4 = 0`` (e.g. Friswell et
    al. 2010, ch. 5, spinning Rayleigh beam); '+' root of the upper sign = forward.
    Shear is not included; the split ``(w_f - w_b)`` is insensitive to it.

    Returns
    -------
    backward_hz, forward_hz : ndarray
    """
    E, rho, A, I, L = shaft.youngs_modulus_pa, shaft.density_kg_m3, shaft.area_m2, shaft.second_moment_m4, shaft.length_m
    k = np.arange(1, n_modes + 1) * math.pi / L
    a = rho * A + rho * I * k**2
    b = 2.0 * rho * I * speed_rad_s * k**2
    c = E * I * k**4
    root = np.sqrt(b * b + 4 * a * c)
    return (root - b) / (2 * a) / (2 * math.pi), (root + b) / (2 * a) / (2 * math.pi)


def closed_form_reference(params, supports, n_modes=3):
    """Closed-form frequencies that the model of ``supports`` should reproduce.

    Returns
    -------
    dict
        "bending_timoshenko_hz", "bending_euler_bernoulli_hz" and "torsional_hz"
        (lists) where a closed form exists ("service": torsion only, the bending has no
        closed form; fixed-free with the imposed drive, the frequency equation of the
        motor, coupling and controller integral gain on the free shaft with
        ``drive.model = "train"``, :func:`~rotorbearing.multibody.closed_form.torsion_drive_train_hz`).
    """
    check_supports(supports)
    s = params.shaft
    if supports == "pinned-pinned":
        return {
            "bending_timoshenko_hz": list(cf.timoshenko_pinned_pinned_hz(s, n_modes)),
            "bending_euler_bernoulli_hz": list(cf.eb_pinned_pinned_hz(s, n_modes)),
            "torsional_hz": list(cf.torsion_free_free_hz(s, n_modes)),
        }
    if supports == "free-free":
        return {
            "bending_timoshenko_hz": list(cf.timoshenko_free_free_hz(s, n_modes)),
            "bending_euler_bernoulli_hz": list(cf.eb_free_free_hz(s, n_modes)),
            "torsional_hz": list(cf.torsion_free_free_hz(s, n_modes)),
        }
    if params.drive.model == "train":
        from rotorbearing.multibody.drive_train import reflected

        j, kg, _ = reflected(params.drive)
        # the half segment 2GJ/l is part of the continuous shaft: the closed form has the coupling alone
        return {"torsional_hz": list(cf.torsion_drive_train_hz(s, j, params.drive.coupling_stiffness_n_m_rad, kg,
                                                               n_modes))}
    return {"torsional_hz": list(cf.torsion_fixed_free_hz(s, n_modes))}
