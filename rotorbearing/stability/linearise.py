"""The multibody model linearised about steady sliding: M, C, K of the whole model at a speed and load.

Steady sliding at a speed: the model is built with the monolithic stave coupling (the
staves are Exudyn ODE2 coordinates, so their equations are part of the linearised system)
and the imposed speed from t = 0 (no ramp); it is brought to its frictionless static
equilibrium (:func:`rotorbearing.multibody.static.equilibrate`), the staves are set to their
sliding deflection ``sum F_n mu(Omega R) / k``, and a second static solve with friction on
and every shaft body spinning at Omega finds the state where contact, friction, stave,
shaft and support forces balance at the sliding speeds (the staves then sit exactly at
``sum F_n mu / k`` of the final normal forces, the shaft twisted by the friction torque).

Linearisation: ``mbs.ComputeLinearizedSystem`` (Exudyn 1.13.6) differentiates the whole
ODE2 residual numerically about that state (``solver.analytic_jacobian = False``, so the
bearing element is differentiated like everything else, including the lever-arm terms its
analytic Jacobian leaves out), giving ``M q'' + D q' + K q = 0`` with the friction slope
``N dmu/dv`` in D, the circulatory friction coupling ``mu dN/dq`` in K and the rigid bodies'
velocity terms in D.

Rotating tilt coordinates. The shaft nodes are Tait-Bryan xyz rigid bodies whose first angle
is the spin, so their tilt angles (theta_y, theta_z) are measured in axes that turn with the
shaft while the translations are inertial: the frozen linearisation at t = 0 is a snapshot of
a periodic system. For the axisymmetric shaft the inertial tilts ``phi = R(Omega t) u``
(``u = (theta_y, theta_z)``) give a time-invariant system; at t = 0, ``u = phi``,
``u' = phi' - Omega J phi``, ``u'' = phi'' - 2 Omega J phi' - Omega^2 phi`` with
``J = [[0, -1], [1, 0]]``, so (:func:`to_inertial_tilts`)::

    M p'' + (D - 2 Omega M J^) p' + (K - Omega D J^ + Omega^2 M J^2) p = 0

(``J^`` = J on every spinning node's tilt pair). Check: the skew part of a shaft body's tilt
block of the transformed damping is ``J_p Omega``, the gyroscopic term of a spinning disc
(tests/test_stability.py). For the same reason the steady state of the bent (sagging) shaft has
non-zero rates of the rotating tilts, ``u' = -Omega J u``; they are set before and after the
static solves, so that a time integration started there stays there
(:func:`rotorbearing.multibody.steady_sliding.bring_to_steady_sliding`, which a run started at speed
shares).

Constraints: the coordinates that a constraint touches (the drive hub's fixed coordinates
and its prescribed spin) are replaced by the null space of the constraint Jacobian there;
every other coordinate stays itself, so the stave and shaft coordinates keep their meaning
(``basis`` maps the reduced coordinates to the full ones).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from rotorbearing._validation import ParameterError, check_real
from rotorbearing.stability.linear_model import LinearModel
from rotorbearing.units import rpm_to_rad_s

__all__ = ["LinearisedModel", "steady_sliding_params", "to_inertial_tilts", "constraint_basis",
           "steady_sliding_model", "linearise_built", "linearise_steady_sliding", "mode_perturbation"]


def steady_sliding_params(params, speed_rpm):
    """``params`` for the linearisation at ``speed_rpm``: monolithic staves, no ramp, numerical Jacobian.

    Raises
    ------
    ParameterError
        For a model the monolithic coupling cannot carry (bearing housing, pressure-dependent stave
        stiffness) or another bearing model than the contact one.
    """
    speed = check_real("speed_rpm", speed_rpm, 0.0, 2000.0, lo_open=True)
    if params.stern_bearing.model != "contact":
        raise ParameterError(f"stern_bearing.model = {params.stern_bearing.model!r}: the stability analysis "
                             "needs the contact bearing (\"contact\")")
    if params.housing.enabled:
        raise ParameterError("housing.enabled = true: the linearisation puts the staves into Exudyn's coordinates "
                             "(monolithic coupling), which carries no bearing housing; set housing.enabled = false")
    if params.stave.stiffness_pressure_exponent != 0.0:
        raise ParameterError(f"stave.stiffness_pressure_exponent = {params.stave.stiffness_pressure_exponent:g}: "
                             "the linearisation (monolithic staves) needs 0")
    return dataclasses.replace(
        params,
        solver=dataclasses.replace(params.solver, stave_coupling="monolithic", analytic_jacobian=False),
        operating=dataclasses.replace(params.operating, speed_rpm=speed, ramp_s=0.0))


def to_inertial_tilts(M, D, K, tilt_pairs, spin_rad_s):
    """Transform the frozen linearisation from rotating to inertial tilt coordinates (module docstring).

    Parameters
    ----------
    M, D, K : ndarray (n, n)
    tilt_pairs : sequence of (int, int)
        Coordinate indices (theta_y, theta_z) of every spinning node.
    spin_rad_s : sequence of float
        Spin rate of each of those nodes [rad/s].

    Returns
    -------
    (M, D, K) : ndarray
    """
    n = M.shape[0]
    WJ = np.zeros((n, n))
    for (iy, iz), om in zip(tilt_pairs, spin_rad_s):
        WJ[iz, iy], WJ[iy, iz] = om, -om  # Omega J on the pair
    return M, D - 2.0 * M @ WJ, K - D @ WJ + M @ WJ @ WJ


def constraint_basis(C, n):
    """Basis of the coordinates a linear(ised) constraint set leaves free, keeping untouched ones.

    Parameters
    ----------
    C : ndarray (n_c, n) or (n, n_c)
        Constraint Jacobian (either orientation, as Exudyn returns it).
    n : int
        Number of coordinates.

    Returns
    -------
    ndarray (n, n_free)
        Identity columns for every coordinate no constraint touches, then an orthonormal basis of
        the null space of the constraints on the touched ones.
    """
    from scipy.linalg import null_space

    C = np.atleast_2d(np.asarray(C, dtype=float)) if np.size(C) else np.zeros((0, n))
    if C.shape[1] != n and C.shape[0] == n:
        C = C.T
    if C.shape[1] != n:
        raise ParameterError(f"constraint Jacobian of shape {C.shape} does not match {n} coordinates")
    touched = np.flatnonzero(np.any(C != 0.0, axis=0))
    free = np.setdiff1d(np.arange(n), touched)
    cols = [np.eye(n)[:, free]]
    if touched.size:
        ns = null_space(C[:, touched])
        block = np.zeros((n, ns.shape[1]))
        block[touched] = ns
        cols.append(block)
    return np.hstack(cols)


@dataclass(frozen=True, eq=False)
class LinearisedModel(LinearModel):
    """``M p'' + C p' + K p = 0`` of the whole model about steady sliding (reduced coordinates).

    Its matrices and analyses are those of :class:`~rotorbearing.stability.linear_model.LinearModel`;
    the staves are Exudyn coordinates, the spinning tilts inertial (module docstring).

    Attributes
    ----------
    basis : ndarray (n_full, n)
        Full coordinates = basis @ reduced.
    groups : dict of str -> ndarray
        Full-coordinate indices of "stave", "shaft bending", "torsion", "axial", "drive".
    tilt_pairs : ndarray (n_spinning, 2)
        Full-coordinate indices (theta_y, theta_z) of the spinning nodes (rotating in Exudyn's
        coordinates, inertial in these matrices).
    stave_index : ndarray
        Reduced-coordinate index of each stave (empty for held staves, which are constrained).
    stave_mass_kg, stave_stiffness_n_m, stave_damping_n_s_m : float
        m [kg], k [N/m], c [N s/m] of every stave.
    segment_normal_force_n, segment_sliding_speed_m_s : ndarray
        Steady-sliding state of every segment [N], [m/s].
    segment_friction_slope_s_m : ndarray
        dmu/dv of the friction law at every segment's sliding speed (and pressure) [s/m].
    segment_stave : ndarray
        Stave under every segment.
    static_converged : bool
        Both static solves converged.
    """

    tilt_pairs: np.ndarray
    stave_index: np.ndarray
    stave_mass_kg: float
    stave_stiffness_n_m: float
    stave_damping_n_s_m: float
    segment_normal_force_n: np.ndarray
    segment_sliding_speed_m_s: np.ndarray
    segment_friction_slope_s_m: np.ndarray
    segment_stave: np.ndarray
    static_converged: bool

    def _stave_coordinates(self):
        return self.stave_index

    def _segment_contact(self):
        return self.segment_stave, self.segment_normal_force_n, self.segment_friction_slope_s_m

    def _stave_damping(self):
        return self.stave_damping_n_s_m


def _coordinate_groups(built, n_full):
    """Full-coordinate indices per named group; the spinning nodes' tilt pairs
    (:func:`rotorbearing.multibody.steady_sliding.spinning_tilt_pairs`)."""
    from rotorbearing.multibody.steady_sliding import spinning_tilt_pairs

    sd = built.mbs.systemData
    groups = {"stave": [], "shaft bending": [], "torsion": [], "axial": [], "drive": []}
    for nd in built.shaft.node_numbers:
        ltg = list(sd.GetNodeLTGODE2(nd))
        groups["axial"].append(ltg[0])
        groups["shaft bending"] += [ltg[1], ltg[2], ltg[4], ltg[5]]
        groups["torsion"].append(ltg[3])
    for nd in built.bearing.stave_nodes:
        groups["stave"] += list(sd.GetNodeLTGODE2(nd))
    used = {i for v in groups.values() for i in v}
    groups["drive"] = [i for i in range(n_full) if i not in used]  # hub (and drive train, if any)
    return {k: np.asarray(v, dtype=int) for k, v in groups.items()}, spinning_tilt_pairs(built)


def _friction_slope(law, v_m_s, p_pa):
    """dmu/dv [s/m] of ``law`` at the sliding speeds and pressures, through its compiled kernel."""
    from rotorbearing.kernels.friction import law_mu_array

    _, dmu, _ = law_mu_array(*law.kernel(), np.ascontiguousarray(np.abs(v_m_s)), np.ascontiguousarray(p_pa))
    return np.asarray(dmu, dtype=float)


def _steady_state(built, omega):
    """Frictionless equilibrium at rest (:func:`rotorbearing.multibody.simulate.static_from`: the model is
    assembled spinning, and a static solve at those velocities would feel the sagging journal whirl), then
    steady sliding at the spin (:func:`rotorbearing.multibody.steady_sliding.bring_to_steady_sliding`).
    -> converged"""
    from rotorbearing.multibody.simulate import static_from
    from rotorbearing.multibody.steady_sliding import bring_to_steady_sliding

    ok = static_from(built).converged
    return bring_to_steady_sliding(built, omega)["converged"] and ok


def steady_sliding_model(params, speed_rpm):
    """Build the model of :func:`steady_sliding_params` and bring it to steady sliding (module docstring).

    What Exudyn prints from C++ during the static solves (a failed Newton stage of the continuation prints
    "STATIC SOLVER FAILED") is kept off the terminal (:func:`rotorbearing.console.capture_console`; it would
    corrupt ``rotorbearing stability --json``); the outcome is ``converged``.

    Returns
    -------
    built : BuiltModel
        Assembled, its initial and current state the sliding equilibrium.
    converged : bool
        Both static solves converged.
    """
    from rotorbearing.console import capture_console
    from rotorbearing.multibody.build import build_multibody

    p = steady_sliding_params(params, speed_rpm)
    built = build_multibody(p)
    if built.bearing is None:
        raise ParameterError("the stability analysis needs the contact stern bearing component")
    built.mbs.Assemble()
    with capture_console(fds=(1,)):
        converged = _steady_state(built, float(rpm_to_rad_s(p.operating.speed_rpm)))
    return built, converged


def linearise_built(built, converged=True) -> LinearisedModel:
    """Linearise a model at its current state (from :func:`steady_sliding_model`; module docstring)."""
    from rotorbearing.multibody.bearing_object import bearing_state_now
    from rotorbearing.multibody.build import solver_settings

    p = built.params
    M, K, D, Cq, _ = built.mbs.ComputeLinearizedSystem(solver_settings(p, 1.0), returnConstraintJacobian=True,
                                                      returnConstraintNullspace=True)
    M, K, D = (np.asarray(a, dtype=float) for a in (M, K, D))
    n_full = M.shape[0]
    groups, tilts = _coordinate_groups(built, n_full)
    qt = np.asarray(built.mbs.systemData.GetODE2Coordinates_t())
    spins = [qt[iy - 1] for iy, _ in tilts]  # theta_x rate of each spinning node (the coordinate before theta_y)
    M, D, K = to_inertial_tilts(M, D, K, tilts, spins)
    T = constraint_basis(Cq, n_full)
    st = bearing_state_now(built)
    w, fn = np.asarray(st.sliding_speed_m_s[0], dtype=float), np.asarray(st.normal_force_n[0], dtype=float)
    slope = _friction_slope(built.law, w, fn / p.segment_area_m2)
    free = {int(i): int(np.flatnonzero(T[i] == 1.0)[0]) for i in range(n_full) if np.count_nonzero(T[i]) == 1
            and np.any(T[i] == 1.0)}
    stave_red = np.array([free[i] for i in groups["stave"] if i in free], dtype=int)  # held staves: none
    m_st, k_st, c_st = p.stave_modal()
    return LinearisedModel(
        speed_rpm=float(p.operating.speed_rpm), spin_rad_s=float(rpm_to_rad_s(p.operating.speed_rpm)),
        mass=T.T @ M @ T, damping=T.T @ D @ T, stiffness=T.T @ K @ T, basis=T, mass_full=M, groups=groups,
        tilt_pairs=np.asarray(tilts, dtype=int), stave_index=stave_red,
        stave_mass_kg=float(m_st), stave_stiffness_n_m=float(k_st), stave_damping_n_s_m=float(c_st),
        segment_normal_force_n=fn,
        segment_sliding_speed_m_s=w, segment_friction_slope_s_m=slope,
        segment_stave=np.asarray(built.bearing.segment_stave_index, dtype=int), static_converged=bool(converged))


def linearise_steady_sliding(params, speed_rpm) -> LinearisedModel:
    """Linearise the multibody model of ``params`` about steady sliding at ``speed_rpm`` (module docstring).

    Parameters
    ----------
    params : MultibodyParams
        The model (load case, friction law, staves, shaft, supports, drive).
    speed_rpm : float
        Shaft speed [rpm], in (0, 2000].

    Returns
    -------
    LinearisedModel
    """
    params.check_rigid_chain("the Exudyn linearisation")  # it transforms the chain's body tilts
    built, converged = steady_sliding_model(params, speed_rpm)
    return linearise_built(built, converged)


def mode_perturbation(lin, shape, eigenvalue_1_s, omega_rad_s=None):
    """Exudyn coordinate and velocity perturbation of the real part of a complex mode at t = 0.

    Parameters
    ----------
    lin : LinearisedModel
    shape : ndarray (complex, n_full)
        Mode shape in full coordinates (``ComplexModes.shape[:, j]``), inertial tilts.
    eigenvalue_1_s : complex
        Its eigenvalue [1/s].
    omega_rad_s : float, optional
        Spin [rad/s] (default ``lin.spin_rad_s``).

    Returns
    -------
    dq, dqt : ndarray
        ``Re(shape)`` and ``Re(lambda shape)`` with the tilt rates turned into Exudyn's rotating tilt
        coordinates, ``u' = phi' - Omega J phi`` (module docstring).
    """
    om = lin.spin_rad_s if omega_rad_s is None else float(omega_rad_s)
    dq, dqt = np.real(shape).copy(), np.real(eigenvalue_1_s * shape).copy()
    for iy, iz in lin.tilt_pairs:
        dqt[iy], dqt[iz] = dqt[iy] + om * dq[iz], dqt[iz] - om * dq[iy]
    return dq, dqt
