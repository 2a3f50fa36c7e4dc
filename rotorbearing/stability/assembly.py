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
  (``stave.held``: staves removed, i.e. held at rest);
* **housing** (``housing.enabled``, :mod:`rotorbearing.multibody.housing`): a mass on springs and
  dampers in y and z carrying the bore; the eccentricities are relative to it, it is solved for in
  the static state, and it receives every segment's ``F_n n + g t`` (the kernel's housing rows)
  with ``g = k x + c x'`` of the stave (``mu F_n`` for held staves).

``M q'' + C q' + K q = 0`` in the coordinates ``[shaft (reduced), staves, housing]``; the complex
modes are those of :func:`rotorbearing.analysis.complex_modes.complex_modes`.

Bore offsets and slopes (misalignment) enter through every segment's bore centre. A
pressure-dependent stave stiffness (``stave.stiffness_pressure_exponent`` beta > 0, the
partitioned staves' ``k(p) = k_ref (p / p_ref)^beta``, damping ratio held) is taken at each
stave's static pressure, with the term ``x0 dk/dp dp/dq`` of its sliding deflection ``x0``
(which the Exudyn linearisation cannot carry: its monolithic staves refuse beta, and the housing).
Not covered (ParameterError): the drive train (``drive.model = "train"``), the validation supports,
further components.

Validation (tests/test_stability_assembly.py): against the Exudyn linearisation at 87 rpm, zero
load and 0.2 MPa, the stave modes within 7.7e-4 of |lambda| (growth rates within 0.9 %), the
bending and torsion modes below 200 Hz within 3.5e-4 (rigid chain against Timoshenko elements);
the segment normal forces within 0.72 %; the basis converged (every underdamped eigenvalue below 1.6 kHz within
8.5e-3 of 80 elements and 60 modes).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from rotorbearing.stability.linear_model import LinearModel
from rotorbearing.stability.shaft_basis import GRAVITY_M_S2, AssemblySettings, ShaftBasis, reduced_shaft
from rotorbearing.stability.steady import SteadySliding, steady_sliding
from rotorbearing.units import rpm_to_rad_s

__all__ = ["AssemblySettings", "ShaftBasis", "SteadySliding", "AssembledModel", "reduced_shaft",
           "steady_sliding", "assemble_linear_model", "GRAVITY_M_S2"]


@dataclass(frozen=True, eq=False)
class AssembledModel(LinearModel):
    """``M q'' + C q' + K q = 0`` of the assembled model about steady sliding (module docstring).

    The fields, eigenvalues, modes, decoupled staves and stave-only criterion of
    :class:`~rotorbearing.stability.linear_model.LinearModel`, with:

    Attributes
    ----------
    mass, damping, stiffness : ndarray (n, n)
        SI; coordinates ``[reduced shaft, staves, housing (y, z) if enabled]``; damping and
        stiffness non-symmetric.
    basis : ndarray (n_full, n)
        Shape coordinates ``[mesh DOFs (6 per node), staves, housing] = basis @ q``.
    groups : dict of str -> ndarray
        Shape-coordinate indices of "stave", "shaft bending", "torsion", "axial" (and "housing").
    stave_index : ndarray of int
        Index in ``q`` of every stave.
    stave_mass_kg : float
    stave_stiffness_n_m, stave_damping_n_s_m : ndarray (n_staves,)
        k(p) [N/m] and c(p) [N s/m] of every stave at its static pressure (k_ref, c_ref for beta = 0).
    state : SteadySliding
    segment_stave : ndarray of int
        Stave under every segment.
    """

    stave_index: np.ndarray
    stave_mass_kg: float
    stave_stiffness_n_m: np.ndarray
    stave_damping_n_s_m: np.ndarray
    state: SteadySliding
    segment_stave: np.ndarray

    @property
    def static_converged(self) -> bool:
        """The static Newton iteration converged."""
        return self.state.converged

    def _stave_coordinates(self):
        return self.stave_index

    def _segment_contact(self):
        return self.segment_stave, self.state.normal_force_n, self.state.friction_slope_s_m

    def _stave_damping(self):
        return self.stave_damping_n_s_m


def _segment_io(basis, i, stave_col, hcol):
    """Inputs and outputs of segment ``i``: ``outs`` (row, weight, derivative row), ``ins_q`` / ``ins_v``
    (column, derivative column, sign) of ``(ey, ez)`` / ``(edy, edz, Omega, v_stave)``."""
    uy, uz, rx = basis.seg_uy[i], basis.seg_uz[i], basis.seg_rx[i]
    outs = [(uy, 1.0, 0), (uz, 1.0, 1), (rx, None, 2), (stave_col[i], 1.0, 2)]
    # e = p - bore - h: ey, ez <- uy, uz (and -h); rates likewise; Omega <- Omega + rx'; v_stave <- the stave
    ins_q = [(uy, 0, 1.0), (uz, 1, 1.0)]
    ins_v = [(uy, 2, 1.0), (uz, 3, 1.0), (rx, 4, 1.0), (stave_col[i], 5, 1.0)]
    if hcol is not None:
        outs += [(hcol[0], 1.0, 3), (hcol[1], 1.0, 4)]
        ins_q += [(hcol[0], 0, -1.0), (hcol[1], 1, -1.0)]
        ins_v += [(hcol[0], 2, -1.0), (hcol[1], 3, -1.0)]
    return outs, ins_q, ins_v


def _contact_matrices(basis, state, stave_col, R, n, hcol=None):
    """``-dQ/dq`` and ``-dQ/dq'`` of the segments (module docstring), (n, n) each; ``hcol``: the housing's
    two coordinates (its rows are the segments' force on the bore, the stave reaction held)."""
    Kc, Cc = np.zeros((n, n)), np.zeros((n, n))
    D = state.derivatives
    for i in range(D.shape[0]):
        outs, ins_q, ins_v = _segment_io(basis, i, stave_col, hcol)
        for row, w, r in outs:
            w = -R if w is None else w  # the friction torque about x, -R ff
            for col, c, sign in ins_q:
                Kc[row, col] -= w * sign * D[i, r, c]
            for col, c, sign in ins_v:
                Cc[row, col] -= w * sign * D[i, r, c]
    return Kc, Cc


def _stave_reaction_terms(K, C, basis, state, stave_col, gain, k_st, c_st, hcol, seg_stave):
    """Rows of ``k(p) x0`` moving with F_n (beta > 0), and the housing's ``g t`` with g = k x + c v (in place)."""
    dfn = state.normal_derivatives
    for i in range(dfn.shape[0]):
        _, ins_q, ins_v = _segment_io(basis, i, stave_col, hcol)
        rows = [(stave_col[i], 1.0)]
        if hcol is not None:  # the stave's reaction on the bore along t = (-n_z, n_y), on the right-hand side
            ny, nz = state.normal_yz[i]
            k, j = seg_stave[i], stave_col[i]
            for hc, t in zip(hcol, (-nz, ny)):
                K[hc, j] -= t * k_st[k]
                C[hc, j] -= t * c_st[k]
                rows.append((hc, -t))
        g = gain[seg_stave[i]]
        if g == 0.0:
            continue
        for row, w in rows:
            for col, c, sign in ins_q:
                K[row, col] += w * g * sign * dfn[i, c]
            for col, c, sign in ins_v:
                if c < 4:
                    C[row, col] += w * g * sign * dfn[i, c]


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
        The model (contact stern bearing, imposed drive, service supports, no further components).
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
    red, hs = basis.model, params.housing.enabled
    ns = red.n_coordinates
    n_seg = state.normal_force_n.size
    seg_stave = np.zeros(n_seg, dtype=int) if params.stave.lumped else np.arange(n_seg)
    n_st = int(seg_stave.max()) + 1
    n = ns + n_st + (2 if hs else 0)
    hcol = (ns + n_st, ns + n_st + 1) if hs else None
    m_st = params.stave_modal()[0]
    k_st, c_st, gain = _stave_terms(params, state, seg_stave, n_st)
    M, C, K = np.zeros((n, n)), np.zeros((n, n)), np.zeros((n, n))
    M[:ns, :ns], C[:ns, :ns], K[:ns, :ns] = red.mass, red.damping + omega * red.gyroscopic, red.stiffness
    st = ns + np.arange(n_st)
    M[st, st], C[st, st], K[st, st] = m_st, c_st, k_st
    if hs:
        hc = np.array(hcol)
        M[hc, hc], C[hc, hc], K[hc, hc] = params.housing.mass_kg, params.housing.damping_yz_n_s_m, \
            params.housing.stiffness_yz_n_m
    Kc, Cc = _contact_matrices(basis, state, ns + seg_stave, params.shaft.radius_m, n, hcol)
    K += Kc
    C += Cc
    if not params.stave.held:
        _stave_reaction_terms(K, C, basis, state, ns + seg_stave, gain, k_st, c_st, hcol, seg_stave)
    keep = np.arange(n) if not params.stave.held else np.setdiff1d(np.arange(n), st)
    M, C, K = M[np.ix_(keep, keep)], C[np.ix_(keep, keep)], K[np.ix_(keep, keep)]
    n_st_kept = n_st if not params.stave.held else 0
    st = st if not params.stave.held else np.zeros(0, dtype=int)
    nd = red.basis.shape[0]
    n_keep = M.shape[0]
    shape_basis = np.zeros((nd + n_keep - ns, n_keep))
    shape_basis[:nd, :ns] = red.basis
    shape_basis[nd:, ns:] = np.eye(n_keep - ns)
    mass_full = np.zeros((shape_basis.shape[0],) * 2)
    mass_full[:nd, :nd] = red.mesh_mass
    mass_full[nd:, nd:] = np.diag(np.diag(M)[ns:])
    groups = dict(basis.groups)
    groups["stave"] = nd + np.arange(n_st_kept)
    if hs:
        groups["housing"] = nd + n_st_kept + np.arange(2)
    return AssembledModel(
        speed_rpm=float(speed_rpm), spin_rad_s=omega, mass=M, damping=C, stiffness=K, basis=shape_basis,
        mass_full=mass_full, groups=groups, stave_index=st, stave_mass_kg=float(m_st),
        stave_stiffness_n_m=k_st, stave_damping_n_s_m=c_st, state=state, segment_stave=seg_stave)
