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
from rotorbearing.multibody.friction_law import journal_speed_m_s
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
    derivatives : ndarray (n_seg, 5, 6)
        d(fy, fz, ff, hy, hz) / d(ey, ez, edy, edz, Omega, v_stave) of every segment (kernel); the
        housing rows (hy, hz: the segment's force on the bore, ``F_n n + g t``) with the stave's
        reaction g held at its static value ``mu F_n`` (free staves: its own rate terms are added
        by the assembly) or ``g = mu F_n`` itself (held staves); zero without a housing.
    normal_derivatives : ndarray (n_seg, 4)
        d F_n / d(ey, ez, edy, edz) at rest, ``(dF/dd n, dF/dd_dot n)`` of the kernel's normal law.
    friction_force_n : ndarray (n_seg,)
        ``mu F_n`` [N].
    normal_yz : ndarray (n_seg, 2)
        Contact normal ``n = e / |e|`` of every segment.
    housing_m : ndarray (2,)
        Static housing displacement (y, z) [m] (zeros without a housing).
    x : ndarray
        The Newton unknowns, ``[q]`` or ``[q, h]``: the warm start ``q0`` of a neighbouring speed.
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
    normal_yz: np.ndarray
    housing_m: np.ndarray
    x: np.ndarray
    converged: bool
    iterations: int


def _segments(q, h, basis, bore, cpar, spec, omega, friction, housing=None):
    """Forces (n_seg, 3) = (fy, fz, ff), derivatives (n_seg, 5, 6), F_n, mu, dmu/dv, dF_n rows, normals.

    ``h``: housing displacement (y, z) [m], the bore moving with it; ``housing``: None (rows hy, hz
    left zero), ``"given"`` (g held at ``mu F_n``) or ``"friction"`` (g = ``mu F_n``, held staves)."""
    from rotorbearing.kernels.bearing import _add_film_derivatives, _segment_force_derivatives
    from rotorbearing.kernels.contact import contact_point, film_force, surface_speed
    from rotorbearing.kernels.friction import contact_pressure, signed_mu, sliding_speed

    n = bore.shape[0]
    forces, der, nrm = np.zeros((n, 3)), np.zeros((n, 5, 6)), np.zeros((n, 2))
    fn_all, mu_all, dmu_all, dfn = np.zeros(n), np.zeros(n), np.zeros(n), np.zeros((n, 4))
    ey_all = q[basis.seg_uy] - bore[:, 0] - h[0]
    ez_all = q[basis.seg_uz] - bore[:, 1] - h[1]
    v = sliding_speed(surface_speed(omega, cpar[5], 0.0), 0.0)
    for i in range(n):
        em, ny, nz, _, fn, fdd, fdv, _ = contact_point(ey_all[i], ez_all[i], 0.0, 0.0, cpar)
        mu = signed_mu(spec[0], spec[1], v, contact_pressure(fn, cpar[8]), cpar[6]) if friction else (0.0, 0.0, 0.0)
        ff = mu[0] * fn
        forces[i] = (-fn * ny + ff * nz, -fn * nz - ff * ny, ff)
        if fn > 0.0 or fdd > 0.0 or cpar[9] > 0.0:
            der[i] = _segment_force_derivatives(em, ny, nz, fn, fdd, fdv, 0.0, 0.0, mu, cpar, housing is not None,
                                                housing == "given", ff)
            if cpar[9] > 0.0:  # the water film: damping only (no force at rest), the bearing element's own rows
                _add_film_derivatives(der[i], film_force(ey_all[i], ez_all[i], 0.0, 0.0, cpar), housing is not None)
            if housing is None:
                der[i, 3:] = 0.0
        fn_all[i], mu_all[i], dmu_all[i] = fn, mu[0], mu[1]
        dfn[i] = (fdd * ny, fdd * nz, fdv * ny, fdv * nz)  # the normal law along n = e / |e| (rates 0)
        nrm[i] = (ny, nz)
    return forces, der, fn_all, mu_all, dmu_all, dfn, nrm


@lru_cache(maxsize=16)
def _law_kernel(friction_law, friction_table, speed_m_s):
    """Kernel spec of a friction law record at the journal surface speed ``speed_m_s`` [m/s] (None for a law
    that does not depend on it; cached: resolving ``"best"`` fits Table 1, ~25 ms)."""
    from rotorbearing.multibody.friction_law import resolve_friction_law

    return resolve_friction_law(friction_law, friction_table, speed_m_s).kernel()


def _contact_tables(params, speed_rpm):
    from rotorbearing.multibody.bearing_build import bore_centres_m
    from rotorbearing.multibody.contact_law import contact_law_params

    cpar = contact_law_params(params).as_array(area_m2=params.segment_area_m2)
    # the law at the speed analysed; a speed in the cache key only where the law depends on it
    v = journal_speed_m_s(params, speed_rpm) if getattr(params.friction_law, "kind", None) == "mean_speed" else None
    return np.ascontiguousarray(bore_centres_m(params)), cpar, _law_kernel(params.friction_law, params.friction_table, v)


def steady_sliding(params, speed_rpm, settings=None, *, basis=None, friction=True, q0=None) -> SteadySliding:
    """Static equilibrium of the reduced shaft on its contact segments while sliding at ``speed_rpm``.

    Damped Newton on ``K q - f - Q_contact(q) = 0`` from the shaft resting on every segment (the
    bottom of the bore, one segment's share of the load), with the kernels' exact Jacobian and
    step halving until the residual falls. With ``housing.enabled`` the housing's displacement h
    is solved for too, ``K_h h = sum (F_n n + mu F_n t)`` (the bore moves with it).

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
        Start of the Newton iteration (e.g. the state at a neighbouring speed: ``[q]``, or ``[q, h]``
        with a housing); default the shaft resting on every segment.

    Returns
    -------
    SteadySliding
    """
    settings = AssemblySettings() if settings is None else settings
    speed = check_real("speed_rpm", speed_rpm, 0.0, 2000.0, lo_open=True)
    basis = reduced_shaft(params, settings) if basis is None else basis
    bore, cpar, spec = _contact_tables(params, speed_rpm)
    omega = float(rpm_to_rad_s(speed))
    hs = params.housing.enabled
    ns = basis.model.n_coordinates
    K = np.zeros((ns + 2, ns + 2)) if hs else basis.model.stiffness
    f = np.concatenate([basis.load_n, np.zeros(2)]) if hs else basis.load_n
    if hs:  # unknowns [q, h]: the housing on its mount (no gravity on it: carried by the mount)
        K[:ns, :ns] = basis.model.stiffness
        K[ns, ns], K[ns + 1, ns + 1] = params.housing.stiffness_yz_n_m
    x = _start(K, f, basis, bore, cpar, ns, hs) if q0 is None else np.array(q0, dtype=float)
    R, uy, uz, rx = cpar[5], basis.seg_uy, basis.seg_uz, basis.seg_rx

    def residual(z):
        forces, der, *_ = _segments(z, z[ns:] if hs else (0.0, 0.0), basis, bore, cpar, spec, omega, friction)
        r = K @ z - f
        r[uy] -= forces[:, 0]
        r[uz] -= forces[:, 1]
        r[rx] -= -R * forces[:, 2]
        if hs:  # the segments' force on the housing is -(fy, fz) (g = mu F_n at rest)
            r[ns] += forces[:, 0].sum()
            r[ns + 1] += forces[:, 1].sum()
        return r, der

    r, der = residual(x)
    it, ok = 0, False
    for it in range(1, settings.max_newton + 1):
        dx = np.linalg.solve(_jacobian(K, der, uy, uz, rx, R, ns, hs), -r)
        norm0, step = np.linalg.norm(r), 1.0
        while True:
            r_new, der_new = residual(x + step * dx)
            if np.linalg.norm(r_new) < norm0 or step < 1e-4:
                break
            step *= 0.5
        x, r, der = x + step * dx, r_new, der_new
        if np.max(np.abs(r)) < settings.newton_tol_n:
            ok = True
            break
    h = x[ns:] if hs else np.zeros(2)
    kind = ("friction" if params.stave.held else "given") if hs else None
    forces, der, fn, mu, dmu, dfn, nrm = _segments(x, h, basis, bore, cpar, spec, omega, friction, kind)
    return SteadySliding(q=x[:ns], normal_force_n=fn, friction_coefficient=mu, friction_slope_s_m=dmu,
                         derivatives=der, normal_derivatives=dfn, friction_force_n=forces[:, 2], normal_yz=nrm,
                         housing_m=np.array(h, dtype=float), x=x, converged=ok, iterations=it)


def _start(K, f, basis, bore, cpar, ns, hs):
    """Newton start: the shaft (and housing) on linear springs at the bore bottom, every segment pressed in."""
    n_seg = bore.shape[0]
    share = max(-float(np.sum(f[basis.seg_uz])), 0.0) / n_seg
    pen = (share / cpar[1]) ** (1.0 / cpar[2]) + cpar[4]
    k_start = np.zeros_like(K)
    target = np.zeros(K.shape[0])
    k_start[basis.seg_uz, basis.seg_uz] = cpar[1]
    target[basis.seg_uz] = cpar[1] * (bore[:, 1] - cpar[0])
    if hs:  # the segment springs pull the housing the other way
        k_start[ns + 1, ns + 1] = n_seg * cpar[1]
        k_start[basis.seg_uz, ns + 1] = k_start[ns + 1, basis.seg_uz] = -cpar[1]
        target[ns + 1] = -target[basis.seg_uz].sum()
    x = np.linalg.solve(K + k_start, f + target)
    h_z = x[ns + 1] if hs else 0.0
    x[basis.seg_uz] = np.minimum(x[basis.seg_uz], bore[:, 1] + h_z - cpar[0] - pen)
    return x


def _jacobian(K, der, uy, uz, rx, R, ns, hs):
    """``K - dQ/dx`` of the static residual (x = [q] or [q, h]; e = q - bore - h)."""
    J = K.copy()
    for a, ia in enumerate((uy, uz)):
        for b, ib in enumerate((uy, uz)):
            J[ia, ib] -= der[:, a, b]
        J[rx, ia] -= -R * der[:, 2, a]
    if hs:
        for a, ia in enumerate((uy, uz)):
            for b in range(2):
                J[ia, ns + b] += der[:, a, b]  # d/dh = -d/de
                J[ns + a, (uy, uz)[b]] += der[:, a, b]
                J[ns + a, ns + b] -= der[:, a, b].sum()
            J[rx, ns + a] += -R * der[:, 2, a]
    return J
