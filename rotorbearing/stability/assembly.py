"""A fast linear model of the whole machine about steady sliding, assembled in numpy (no Exudyn).

The same physics as :mod:`rotorbearing.stability.linearise` (shaft, forward support, drive
torsion, contact segments with friction, staves), but with the finite-element shaft of
:mod:`rotorbearing.fe` reduced by Craig-Bampton to the contact-segment stations, so that one
parameter point costs milliseconds instead of seconds:

* **shaft**: rotating Timoshenko elements (:func:`rotorbearing.fe.build_fe_shaft`), stations at
  the forward support, the segment centres and the bearing's ends; stiffness-proportional
  damping ``shaft.damping_s K_mesh`` (the chain's section-spring damping); gyroscopic matrix
  ``Omega G``; reduced (:func:`rotorbearing.fe.reduction.craig_bampton`) to ``uy, uz, rx`` at
  every segment centre plus ``n_modes`` fixed-interface modes; the axial DOFs are dropped (no
  term couples them to the rest);
* **forward support**: springs and dampers ``k, c`` in y and z (as
  :mod:`rotorbearing.multibody.supports`), on boundary coordinates of the basis, so that the
  basis does not depend on them (the axial spring goes with the axial DOFs, see below);
* **drive** (imposed speed): the torsion angle held at x = 0 (the chain's hub is prescribed and
  drives segment 0 through the half segment ``2 G J / l``, the continuum's clamped end);
* **loads**: self weight and the load case's bearing load, uniform over the bearing length;
* **contact segments**: the static state is the nonlinear equilibrium of the reduced shaft
  with the segments' normal and friction forces at the sliding speed ``Omega R`` (staves at
  rest, ``v_stave = 0``; damped Newton with the kernels' exact derivatives); about it each
  segment adds ``-dQ/dq`` and ``-dQ/dq'`` from the compiled
  :func:`rotorbearing.kernels.bearing._segment_force_derivatives` (the bearing element's own
  formula: normal stiffness ``dF_n/dd``, contact damping, the non-symmetric ``mu dN/dq`` and
  ``N dmu/dv`` on the journal's lateral, torsional and stave velocities);
* **staves**: one mass-spring-damper per segment (or one lumped) driven by the friction force
  (``stave.held``: staves removed, i.e. held at rest).

``M q'' + C q' + K q = 0`` in the coordinates ``[shaft (reduced), staves]``; the complex modes
are those of :func:`rotorbearing.analysis.complex_modes.complex_modes`.

Bore offsets and slopes (misalignment) enter through every segment's bore centre. A
pressure-dependent stave stiffness (``stave.stiffness_pressure_exponent`` beta > 0, the
partitioned staves' ``k(p) = k_ref (p / p_ref)^beta``, damping ratio held) is taken at each
stave's static pressure, with the term ``x0 dk/dp dp/dq`` of its sliding deflection ``x0``
(which the Exudyn linearisation cannot carry: its monolithic staves refuse beta). Not covered
(ParameterError): the bearing housing, the drive train
(``drive.model = "train"``), the validation supports, further components.

Validation (tests/test_stability_assembly.py): against the Exudyn linearisation at 87 rpm, zero
load and 0.2 MPa, the stave modes within 7.7e-4 of |lambda| (growth rates within 0.9 %), the
bending and torsion modes below 200 Hz within 3.5e-4 (rigid chain against Timoshenko elements);
the segment normal forces within 0.72 %; the basis converged (every underdamped eigenvalue below 1.6 kHz within
8.5e-3 of 80 elements and 60 modes).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from rotorbearing._validation import ParameterError, check_int, check_real
from rotorbearing.units import rpm_to_rad_s

__all__ = ["AssemblySettings", "ShaftBasis", "SteadySliding", "AssembledModel", "reduced_shaft",
           "steady_sliding", "assemble_linear_model", "GRAVITY_M_S2"]

#: Standard gravity [m/s^2] (the multibody loads' value).
GRAVITY_M_S2 = 9.81


@dataclass(frozen=True)
class AssemblySettings:
    """Discretisation of the assembled linear model.

    Parameters
    ----------
    n_elements : int
        Target number of FE elements along the shaft, [4, 400]; 40 (bending frequencies within
        4e-4 of the Timoshenko closed form for the first five modes, docs/fe_shaft.md).
    n_modes : int
        Fixed-interface modes of the Craig-Bampton basis, [0, 200]; 28: every underdamped
        eigenvalue (zeta < 0.2) below 1.6 kHz within 8.5e-3 of 80 elements and 60 modes at 87 rpm,
        both loads, the stave modes within 2.4e-3 (22 and 87 rpm); 12 modes keep the stave modes
        within 1.1e-2 at 22 rpm and 2e-4 at 87 rpm, where the onset is decided
        (tests/test_stability_assembly.py).
    newton_tol_n : float
        Absolute residual [N] of the static equilibrium, (0, 1]; 1e-6 N.
    max_newton : int
        Newton iterations of the static solve, [1, 500].
    """

    n_elements: int = 40
    n_modes: int = 28
    newton_tol_n: float = 1e-6
    max_newton: int = 100

    def __post_init__(self):
        check_int("assembly.n_elements", self.n_elements, 4, 400)
        check_int("assembly.n_modes", self.n_modes, 0, 200)
        check_real("assembly.newton_tol_n", self.newton_tol_n, 0.0, 1.0, lo_open=True)
        check_int("assembly.max_newton", self.max_newton, 1, 500)


@dataclass(frozen=True, eq=False)
class ShaftBasis:
    """The reduced FE shaft with its supports, drive and static loads (speed-independent).

    Attributes
    ----------
    model : FeShaftModel
        Craig-Bampton reduced; ``damping`` holds the support dampers and ``beta K_mesh``.
    seg_uy, seg_uz, seg_rx : ndarray of int
        Reduced-coordinate index of each segment centre's ``uy, uz, rx``.
    load_n : ndarray
        Static load (weight + bearing load) in reduced coordinates [N, N m].
    groups : dict of str -> ndarray
        Mesh-DOF indices of "shaft bending", "torsion", "axial" (the energy shares).
    """

    model: object
    seg_uy: np.ndarray
    seg_uz: np.ndarray
    seg_rx: np.ndarray
    load_n: np.ndarray
    groups: dict


def _check_supported(params):
    if params.stern_bearing.model != "contact":
        raise ParameterError(f"stern_bearing.model = {params.stern_bearing.model!r}: the assembled model needs "
                             "the contact bearing (\"contact\")")
    if params.housing.enabled:
        raise ParameterError("housing.enabled = true: the assembled linear model has no bearing housing yet; "
                             "set housing.enabled = false")
    if params.forward_support.arrangement != "service":
        raise ParameterError(f"forward_support.arrangement = {params.forward_support.arrangement!r}: the assembled "
                             "model needs \"service\"")
    if params.drive.model != "imposed":
        raise ParameterError(f"drive.model = {params.drive.model!r}: the assembled model needs \"imposed\"")
    if params.components:
        raise ParameterError(f"components = {[c.name for c in params.components]}: the assembled model has the "
                             "stern bearing only")


def reduced_shaft(params, settings=None) -> ShaftBasis:
    """The Craig-Bampton reduced FE shaft of ``params`` and its static load (the reduction cached by shaft,
    support and bearing layout).

    Parameters
    ----------
    params : MultibodyParams
    settings : AssemblySettings, optional

    Returns
    -------
    ShaftBasis
    """
    settings = AssemblySettings() if settings is None else settings
    _check_supported(params)
    fwd = params.forward_support
    key = (params.shaft, fwd.position_m, params.stern_bearing.length_m, params.bearing_aft_end_m,
           params.stern_bearing.n_segments, settings)
    red, idx, groups, f_weight, f_bearing = _reduced_shaft_cached(key)
    # the forward support's springs and dampers act on its boundary coordinates (not in the cached basis)
    K, C = red.stiffness.copy(), red.damping.copy()
    for i in idx["fwd"]:
        K[i, i] += fwd.stiffness_n_m
        C[i, i] += fwd.damping_n_s_m
    red = dataclasses.replace(red, stiffness=K, damping=C)
    f = (f_weight if params.load_case.gravity else 0.0) + params.extra_load_n * f_bearing
    return ShaftBasis(model=red, seg_uy=idx["uy"], seg_uz=idx["uz"], seg_rx=idx["rx"], load_n=f, groups=groups)


@lru_cache(maxsize=8)
def _reduced_shaft_cached(key):
    """Reduced model without the forward support's lateral springs, coordinate indices, groups, and the
    reduced load vectors of the weight [N] and of a unit bearing load [N/N], for one shaft and layout.

    The forward support station's ``uy, uz`` are boundary coordinates, so the basis does not depend on
    the support's stiffness and damping (added by :func:`reduced_shaft`)."""
    from rotorbearing.fe import FeShaftParams, PointSupport, build_fe_shaft
    from rotorbearing.fe.reduction import craig_bampton

    shaft, x_fwd, b_len, b_aft, n_seg, settings = key
    seg = [float(x) for x in b_aft - b_len + (np.arange(n_seg) + 0.5) * b_len / n_seg]
    stations = tuple(sorted({x_fwd, b_aft - b_len, b_aft, *seg}))
    fp = FeShaftParams.from_shaft(shaft, n_elements=settings.n_elements, station_positions_m=stations)
    full = build_fe_shaft(fp, (PointSupport(0.0, fixed=("rx",), name="drive"),))  # axial: dropped below
    beta_k = shaft.damping_s * (full.basis.T @ full.mesh_stiffness @ full.basis)  # the section damping
    full = _without_axial(dataclasses.replace(full, damping=full.damping + beta_k))
    red = craig_bampton(full, [*seg, x_fwd], settings.n_modes, dofs=[("uy", "uz", "rx")] * n_seg + [("uy", "uz")])
    idx = {d: np.array([red.coordinate(x, d) for x in seg]) for d in ("uy", "uz", "rx")}
    idx["fwd"] = np.array([red.coordinate(x_fwd, d) for d in ("uy", "uz")])
    dof = np.arange(red.basis.shape[0]) % 6
    groups = {"axial": np.flatnonzero(dof == 0), "torsion": np.flatnonzero(dof == 3),
              "shaft bending": np.flatnonzero((dof == 1) | (dof == 2) | (dof == 4) | (dof == 5))}
    f_weight = red.basis.T @ red.line_load(q_z_n_m=-(shaft.mass_kg / shaft.length_m) * GRAVITY_M_S2)
    f_bearing = red.basis.T @ red.line_load(q_z_n_m=-1.0 / b_len, x0_m=b_aft - b_len, x1_m=b_aft)
    return red, idx, groups, f_weight, f_bearing


def _without_axial(model):
    """``model`` without its axial coordinates: exact, since no element, support or contact term couples
    ``ux`` to the other DOFs (the axial modes cannot take part in a friction instability); it spares
    the Craig-Bampton basis the axial modes."""
    keep = np.array([j for j, lab in enumerate(model.labels) if not lab.endswith(".ux")])
    sub = np.ix_(keep, keep)
    return dataclasses.replace(model, mass=model.mass[sub], stiffness=model.stiffness[sub],
                               gyroscopic=model.gyroscopic[sub], damping=model.damping[sub],
                               basis=model.basis[:, keep], labels=tuple(model.labels[j] for j in keep))


@dataclass(frozen=True, eq=False)
class SteadySliding:
    """The static state at a speed: reduced shaft coordinates and every segment's contact.

    Attributes
    ----------
    q : ndarray
        Reduced shaft coordinates [m, rad].
    normal_force_n, friction_coefficient, friction_slope_s_m : ndarray (n_seg,)
        F_n [N], the signed regularised mu [-] and its slope d mu / d v [s/m] at ``Omega R``.
    derivatives : ndarray (n_seg, 3, 6)
        d(fy, fz, ff) / d(ey, ez, edy, edz, Omega, v_stave) of every segment (kernel).
    normal_derivatives : ndarray (n_seg, 4)
        d F_n / d(ey, ez, edy, edz) at rest, ``(dF/dd n, dF/dd_dot n)`` of the kernel's normal law.
    friction_force_n : ndarray (n_seg,)
        ``mu F_n`` [N].
    converged : bool
    iterations : int
    """

    q: np.ndarray
    normal_force_n: np.ndarray
    friction_coefficient: np.ndarray
    friction_slope_s_m: np.ndarray
    derivatives: np.ndarray
    normal_derivatives: np.ndarray
    friction_force_n: np.ndarray
    converged: bool
    iterations: int


def _segments(q, basis, bore, cpar, spec, omega, friction):
    """Forces (n_seg, 3) = (fy, fz, ff), their derivatives (n_seg, 3, 6), F_n, mu, dmu/dv, dF_n rows at rest."""
    from rotorbearing.kernels.bearing import _segment_force_derivatives
    from rotorbearing.kernels.contact import contact_point, surface_speed
    from rotorbearing.kernels.friction import contact_pressure, signed_mu, sliding_speed

    n = bore.shape[0]
    forces, der = np.zeros((n, 3)), np.zeros((n, 3, 6))
    fn_all, mu_all, dmu_all, dfn = np.zeros(n), np.zeros(n), np.zeros(n), np.zeros((n, 4))
    ey_all = q[basis.seg_uy] - bore[:, 0]
    ez_all = q[basis.seg_uz] - bore[:, 1]
    v = sliding_speed(surface_speed(omega, cpar[5], 0.0), 0.0)
    for i in range(n):
        em, ny, nz, _, fn, fdd, fdv, _ = contact_point(ey_all[i], ez_all[i], 0.0, 0.0, cpar)
        mu = signed_mu(spec[0], spec[1], v, contact_pressure(fn, cpar[8]), cpar[6]) if friction else (0.0, 0.0, 0.0)
        ff = mu[0] * fn
        forces[i] = (-fn * ny + ff * nz, -fn * nz - ff * ny, ff)
        if fn > 0.0 or fdd > 0.0:
            der[i] = _segment_force_derivatives(em, ny, nz, fn, fdd, fdv, 0.0, 0.0, mu, cpar, False, False, 0.0)[:3]
        fn_all[i], mu_all[i], dmu_all[i] = fn, mu[0], mu[1]
        dfn[i] = (fdd * ny, fdd * nz, fdv * ny, fdv * nz)  # the normal law along n = e / |e| (rates 0)
    return forces, der, fn_all, mu_all, dmu_all, dfn


@lru_cache(maxsize=16)
def _law_kernel(friction_law, friction_table):
    """Kernel spec of a friction law record (cached: resolving ``"best"`` fits Table 1, ~25 ms)."""
    from rotorbearing.multibody.friction_law import resolve_friction_law

    return resolve_friction_law(friction_law, friction_table).kernel()


def _contact_tables(params):
    from rotorbearing.multibody.bearing_build import bore_centres_m
    from rotorbearing.multibody.contact import contact_law_params

    cpar = contact_law_params(params).as_array(area_m2=params.segment_area_m2)
    return np.ascontiguousarray(bore_centres_m(params)), cpar, _law_kernel(params.friction_law, params.friction_table)


def steady_sliding(params, speed_rpm, settings=None, *, basis=None, friction=True, q0=None) -> SteadySliding:
    """Static equilibrium of the reduced shaft on its contact segments while sliding at ``speed_rpm``.

    Damped Newton on ``K q - f - Q_contact(q) = 0`` from the shaft resting on every segment (the
    bottom of the bore, one segment's share of the load), with the kernels' exact Jacobian and
    step halving until the residual falls.

    Parameters
    ----------
    params : MultibodyParams
    speed_rpm : float
        Shaft speed [rpm], (0, 2000].
    settings : AssemblySettings, optional
    basis : ShaftBasis, optional
        From :func:`reduced_shaft` (computed if None).
    friction : bool
        False: frictionless contact.
    q0 : ndarray, optional
        Start of the Newton iteration (e.g. the state at a neighbouring speed); default the shaft
        resting on every segment.

    Returns
    -------
    SteadySliding
    """
    settings = AssemblySettings() if settings is None else settings
    speed = check_real("speed_rpm", speed_rpm, 0.0, 2000.0, lo_open=True)
    basis = reduced_shaft(params, settings) if basis is None else basis
    bore, cpar, spec = _contact_tables(params)
    omega = float(rpm_to_rad_s(speed))
    K, f = basis.model.stiffness, basis.load_n
    n_seg = bore.shape[0]
    share = max(-float(np.sum(f[basis.seg_uz])), 0.0) / n_seg
    pen = (share / cpar[1]) ** (1.0 / cpar[2]) + cpar[4]
    k_start = np.zeros_like(K)
    target = np.zeros(K.shape[0])
    k_start[basis.seg_uz, basis.seg_uz] = cpar[1]
    target[basis.seg_uz] = cpar[1] * (bore[:, 1] - cpar[0])
    if q0 is None:
        q = np.linalg.solve(K + k_start, f + target)  # resting on linear springs at the bore bottom
        q[basis.seg_uz] = np.minimum(q[basis.seg_uz], bore[:, 1] - cpar[0] - pen)
    else:
        q = np.array(q0, dtype=float)

    def residual(x):
        forces, der, *_ = _segments(x, basis, bore, cpar, spec, omega, friction)
        r = K @ x - f
        r[basis.seg_uy] -= forces[:, 0]
        r[basis.seg_uz] -= forces[:, 1]
        r[basis.seg_rx] -= -cpar[5] * forces[:, 2]
        return r, der

    r, der = residual(q)
    it, ok = 0, False
    for it in range(1, settings.max_newton + 1):
        J = K.copy()
        for a, ia in enumerate((basis.seg_uy, basis.seg_uz)):
            for b, ib in enumerate((basis.seg_uy, basis.seg_uz)):
                J[ia, ib] -= der[:, a, b]
            J[basis.seg_rx, ia] -= -cpar[5] * der[:, 2, a]
        dq = np.linalg.solve(J, -r)
        norm0, step = np.linalg.norm(r), 1.0
        while True:
            r_new, der_new = residual(q + step * dq)
            if np.linalg.norm(r_new) < norm0 or step < 1e-4:
                break
            step *= 0.5
        q, r, der = q + step * dq, r_new, der_new
        if np.max(np.abs(r)) < settings.newton_tol_n:
            ok = True
            break
    forces, der, fn, mu, dmu, dfn = _segments(q, basis, bore, cpar, spec, omega, friction)
    return SteadySliding(q=q, normal_force_n=fn, friction_coefficient=mu, friction_slope_s_m=dmu, derivatives=der,
                         normal_derivatives=dfn, friction_force_n=forces[:, 2],
                         converged=ok, iterations=it)


@dataclass(frozen=True, eq=False)
class AssembledModel:
    """``M q'' + C q' + K q = 0`` of the assembled model about steady sliding (module docstring).

    Attributes
    ----------
    speed_rpm, spin_rad_s : float
    mass, damping, stiffness : ndarray (n, n)
        SI; coordinates ``[reduced shaft, staves]``; damping and stiffness non-symmetric.
    basis : ndarray (n_full, n)
        Shape coordinates ``[mesh DOFs (6 per node), staves] = basis @ q``.
    mass_full : ndarray (n_full, n_full)
        Mass in the shape coordinates (energy shares).
    groups : dict of str -> ndarray
        Shape-coordinate indices of "stave", "shaft bending", "torsion", "axial".
    stave_index : ndarray of int
        Index in ``q`` of every stave.
    stave_mass_kg : float
    stave_stiffness_n_m, stave_damping_n_s_m : ndarray (n_staves,)
        k(p) and c(p) of every stave at its static pressure (k_ref, c_ref for beta = 0).
    state : SteadySliding
    segment_stave : ndarray of int
        Stave under every segment.
    """

    speed_rpm: float
    spin_rad_s: float
    mass: np.ndarray
    damping: np.ndarray
    stiffness: np.ndarray
    basis: np.ndarray
    mass_full: np.ndarray
    groups: dict
    stave_index: np.ndarray
    stave_mass_kg: float
    stave_stiffness_n_m: np.ndarray
    stave_damping_n_s_m: np.ndarray
    state: SteadySliding
    segment_stave: np.ndarray

    @property
    def static_converged(self) -> bool:
        return self.state.converged

    def eigenvalues(self):
        """Eigenvalues of the state matrix [1/s], one of each conjugate pair, least stable first
        (no eigenvectors: the fast path of the maps)."""
        from rotorbearing.analysis.complex_modes import state_matrix

        lam = np.linalg.eigvals(state_matrix(self.mass, self.damping, self.stiffness))
        lam = lam[lam.imag >= 0.0]
        return lam[np.argsort(-lam.real)]

    def modes(self, **kwargs):
        """:func:`rotorbearing.analysis.complex_modes.complex_modes` with the groups and shape basis."""
        from rotorbearing.analysis.complex_modes import complex_modes

        return complex_modes(self.mass, self.damping, self.stiffness, groups=self.groups, basis=self.basis,
                             shape_mass=self.mass_full, **kwargs)

    def stave_only_damping_n_s_m(self):
        """``c + sum N dmu/dv`` of every stave at its segments' steady state [N s/m]."""
        fn = self.state.normal_force_n
        n_st = self.stave_damping_n_s_m.size
        fs = np.bincount(self.segment_stave, weights=fn * self.state.friction_slope_s_m, minlength=n_st)
        return self.stave_damping_n_s_m + fs


def _contact_matrices(basis, state, stave_col, R, n):
    """``-dQ/dq`` and ``-dQ/dq'`` of the segments (module docstring), (n, n) each."""
    Kc, Cc = np.zeros((n, n)), np.zeros((n, n))
    D = state.derivatives
    for i in range(D.shape[0]):
        out = ((basis.seg_uy[i], 1.0, 0), (basis.seg_uz[i], 1.0, 1), (basis.seg_rx[i], -R, 2),
               (stave_col[i], 1.0, 2))
        # inputs: ey, ez <- uy, uz; edy, edz <- uy', uz'; Omega <- Omega + rx'; v_stave <- the stave's rate
        ins_q = ((basis.seg_uy[i], 0), (basis.seg_uz[i], 1))
        ins_v = ((basis.seg_uy[i], 2), (basis.seg_uz[i], 3), (basis.seg_rx[i], 4), (stave_col[i], 5))
        for row, w, r in out:
            for col, c in ins_q:
                Kc[row, col] -= w * D[i, r, c]
            for col, c in ins_v:
                Cc[row, col] -= w * D[i, r, c]
    return Kc, Cc


def _stave_terms(params, state, seg_stave, n_st):
    """Stiffness k(p) [N/m] and damping c(p) [N s/m] of every stave at its static pressure, and the
    gain d(k(p) x0)/dF_n [-] of each of its segments' normal forces (0 for beta = 0).

    ``p = sum F_n / (n_k area)`` and ``k(p) = k_ref r(p)``, ``c = c_ref sqrt(r)`` with ``r`` the kernel's
    :func:`rotorbearing.kernels.staves.stiffness_factor` (as the stave sub-stepper); ``x0 = sum mu F_n / k``
    is the stave's sliding deflection; ``dr/dp`` by a central difference of the kernel's law.
    """
    from rotorbearing.kernels.staves import stiffness_factor

    _, k_ref, c_ref = params.stave_modal()
    beta, p_ref = params.stave.stiffness_pressure_exponent, params.stave.reference_pressure_pa
    n_on = np.bincount(seg_stave, minlength=n_st)
    area = n_on * params.segment_area_m2
    p = np.bincount(seg_stave, weights=state.normal_force_n, minlength=n_st) / area
    r = np.array([stiffness_factor(float(x), beta, p_ref) for x in p])
    k, c = k_ref * r, c_ref * np.sqrt(r)
    if beta == 0.0:
        return k, c, np.zeros(n_st)
    h = 1e-6 * np.maximum(p, p_ref)
    dr = np.array([(stiffness_factor(float(x + d), beta, p_ref) - stiffness_factor(float(x - d), beta, p_ref))
                   / (2.0 * d) for x, d in zip(p, h)])
    x0 = np.bincount(seg_stave, weights=state.friction_force_n, minlength=n_st) / k
    return k, c, x0 * k_ref * dr / area


def assemble_linear_model(params, speed_rpm, settings=None, *, basis=None, q0=None) -> AssembledModel:
    """The assembled linear model of ``params`` about steady sliding at ``speed_rpm`` (module docstring).

    Parameters
    ----------
    params : MultibodyParams
        The model (contact stern bearing, no housing, constant stave stiffness, imposed drive,
        service supports).
    speed_rpm : float
        Shaft speed [rpm], (0, 2000].
    settings : AssemblySettings, optional
    basis : ShaftBasis, optional
        From :func:`reduced_shaft` (cached per shaft, support and load).
    q0 : ndarray, optional
        Start of the static Newton iteration (:func:`steady_sliding`).

    Returns
    -------
    AssembledModel

    Examples
    --------
    >>> from rotorbearing.multibody.params import MultibodyParams
    >>> m = assemble_linear_model(MultibodyParams(), 87.0)
    >>> m.static_converged, m.stave_index.size
    (True, 6)
    """
    settings = AssemblySettings() if settings is None else settings
    basis = reduced_shaft(params, settings) if basis is None else basis
    state = steady_sliding(params, speed_rpm, settings, basis=basis, q0=q0)
    omega = float(rpm_to_rad_s(speed_rpm))
    red = basis.model
    ns = red.n_coordinates
    n_seg = state.normal_force_n.size
    seg_stave = np.zeros(n_seg, dtype=int) if params.stave.lumped else np.arange(n_seg)
    n_st = int(seg_stave.max()) + 1
    n = ns + n_st
    m_st = params.stave_modal()[0]
    k_st, c_st, gain = _stave_terms(params, state, seg_stave, n_st)
    M, C, K = np.zeros((n, n)), np.zeros((n, n)), np.zeros((n, n))
    M[:ns, :ns], C[:ns, :ns], K[:ns, :ns] = red.mass, red.damping + omega * red.gyroscopic, red.stiffness
    st = ns + np.arange(n_st)
    M[st, st], C[st, st], K[st, st] = m_st, c_st, k_st
    Kc, Cc = _contact_matrices(basis, state, ns + seg_stave, params.shaft.radius_m, n)
    K += Kc
    C += Cc
    if np.any(gain != 0.0):  # k(p) x0 moves with the segments' normal forces
        g = gain[seg_stave][:, None] * state.normal_derivatives
        rows = ns + seg_stave
        np.add.at(K, (rows, basis.seg_uy), g[:, 0])
        np.add.at(K, (rows, basis.seg_uz), g[:, 1])
        np.add.at(C, (rows, basis.seg_uy), g[:, 2])
        np.add.at(C, (rows, basis.seg_uz), g[:, 3])
    if params.stave.held:
        keep = np.arange(ns)
        M, C, K = M[np.ix_(keep, keep)], C[np.ix_(keep, keep)], K[np.ix_(keep, keep)]
        st = np.zeros(0, dtype=int)
    nd = red.basis.shape[0]
    n_keep = M.shape[0]
    shape_basis = np.zeros((nd + n_keep - ns, n_keep))
    shape_basis[:nd, :ns] = red.basis
    shape_basis[nd:, ns:] = np.eye(n_keep - ns)
    mass_full = np.zeros((shape_basis.shape[0],) * 2)
    mass_full[:nd, :nd] = red.mesh_mass
    mass_full[nd:, nd:] = m_st * np.eye(n_keep - ns)
    groups = dict(basis.groups)
    groups["stave"] = nd + np.arange(n_keep - ns)
    return AssembledModel(
        speed_rpm=float(speed_rpm), spin_rad_s=omega, mass=M, damping=C, stiffness=K, basis=shape_basis,
        mass_full=mass_full, groups=groups, stave_index=st, stave_mass_kg=float(m_st),
        stave_stiffness_n_m=k_st, stave_damping_n_s_m=c_st, state=state, segment_stave=seg_stave)
