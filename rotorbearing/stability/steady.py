"""Steady sliding of the assembled linear model: the static equilibrium of the reduced shaft on its segments.

Part of :mod:`rotorbearing.stability.assembly` (which re-exports these names): damped Newton on
``K q - f - Q_contact(q) = 0`` with the segments' normal and friction forces at the sliding speed
``Omega R`` (staves at rest) from the compiled kernels, and their exact derivatives as the Jacobian.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from rotorbearing._validation import check_real
from rotorbearing.stability.shaft_basis import AssemblySettings, reduced_shaft
from rotorbearing.units import rpm_to_rad_s

__all__ = ["SteadySliding", "steady_sliding"]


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
