"""The reduced FE shaft of the assembled linear model: supports, drive torsion, static loads (no Exudyn).

Part of :mod:`rotorbearing.stability.assembly` (which re-exports these names; read the model there):
the Timoshenko shaft of :mod:`rotorbearing.fe` with stations at the forward support, the segment
centres and the bearing's ends, the torsion held at x = 0 (the imposed drive), the section damping
``shaft.damping_s K_mesh``, the axial DOFs dropped, Craig-Bampton reduced to ``uy, uz, rx`` at the
segment centres and ``uy, uz`` at the forward support (whose springs and dampers are added on those
coordinates, so the basis is cached per shaft and layout), and the reduced static loads.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from rotorbearing._validation import ParameterError, check_int, check_real

__all__ = ["GRAVITY_M_S2", "AssemblySettings", "ShaftBasis", "reduced_shaft"]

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
