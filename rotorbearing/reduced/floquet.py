"""Floquet analysis of the linear, periodically modulated reduced model.

With the linearised friction and a periodic normal force the reduced model is the
linear periodic system ``y' = J(t) y + f(t)``,
``J(t) = [[0, 1], [-k/m, -d(t)]]``, ``d(t) = (c + q_s N(t)) / m``. Its homogeneous
part is characterised by the monodromy matrix ``Phi(T)`` (``Phi' = J Phi``,
``Phi(0) = I``, over one period ``T``): the free motion is asymptotically stable
when every Floquet multiplier (eigenvalue of ``Phi(T)``) has modulus < 1, grows
when one has modulus > 1. Liouville's formula fixes the product of the multipliers:
``det Phi(T) = exp(int_0^T tr J dt) = exp(-int_0^T d(t) dt)``. For the paper's
zero-mean ``N = K_b A sin(w t)`` with ``c = 0`` the integral vanishes and
``det Phi(T) = 1``: the multipliers are either a complex pair on the unit circle
(bounded, quasi-periodic free motion) or a real reciprocal pair (parametric
resonance, one multiplier outside the unit circle).

:func:`monodromy` integrates one system with scipy's DOP853;
:func:`monodromy_batch` integrates many (``q_s K_b A``, ``w``) pairs at once with a
fixed-step fourth-order Magnus method on the normalised period ``tau = w t`` in
``[0, 2 pi]``, which keeps ``det`` equal to the exact Liouville value up to
round-off for a sinusoidal modulation.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.integrate import solve_ivp

from rotorbearing._validation import ParameterError, check_int, check_real
from rotorbearing.kernels.oscillator import linearised_damping
from rotorbearing.reduced.normal_force import SampledNormal

__all__ = [
    "FloquetResult",
    "PeriodicOrbit",
    "monodromy",
    "floquet_multipliers",
    "floquet_analysis",
    "forced_periodic_orbit",
    "monodromy_batch",
    "batch_steps_required",
    "multipliers_from_monodromy",
]


@dataclass(frozen=True, eq=False)
class FloquetResult:
    """Floquet multipliers of a linear periodic reduced model.

    Attributes
    ----------
    multipliers : ndarray, complex, shape (2,)
        Eigenvalues of the monodromy matrix, largest modulus first.
    moduli : ndarray, shape (2,)
        Their moduli.
    largest_modulus : float
        ``max |mu|``; > 1 means the free motion grows.
    floquet_exponents : ndarray, complex, shape (2,)
        ``log(mu) / T`` [1/s] (principal branch of the logarithm).
    rotation_number : float
        ``|arg mu_1| / (2 pi)`` in [0, 0.5]: the fraction of a turn the free motion
        advances per period (0 or 0.5 for real multipliers).
    det : float
        ``det Phi(T)`` as integrated.
    expected_det : float
        ``exp(-int_t0^{t0+T} d(t) dt)`` (Liouville) from the damping coefficient.
    period_s : float
        ``T`` [s].
    monodromy : ndarray, shape (2, 2)
    """

    multipliers: np.ndarray
    moduli: np.ndarray
    largest_modulus: float
    floquet_exponents: np.ndarray
    rotation_number: float
    det: float
    expected_det: float
    period_s: float
    monodromy: np.ndarray

    def to_dict(self) -> dict:
        """Plain data (complex numbers as [re, im])."""
        from rotorbearing.io import to_jsonable

        return {k: to_jsonable(getattr(self, k)) for k in self.__dataclass_fields__}


@dataclass(frozen=True, eq=False)
class PeriodicOrbit:
    """The T-periodic forced response of the linear model.

    Attributes
    ----------
    y0 : ndarray, shape (2,)
        State ``(x, x')`` at ``t0`` on the periodic orbit.
    t0_s, period_s : float
        Start time and period [s].
    monodromy : ndarray, shape (2, 2)
    particular_end : ndarray, shape (2,)
        State at ``t0 + T`` of the forced solution started from 0 at ``t0``.
    min_distance_to_one : float
        ``min |1 - mu|`` over the multipliers (how well posed ``(I - Phi) y0 = y_p`` is).
    """

    y0: np.ndarray
    t0_s: float
    period_s: float
    monodromy: np.ndarray
    particular_end: np.ndarray
    min_distance_to_one: float


def _period_of(system, period_s):
    if not system.is_linear:
        raise ParameterError(
            "Floquet analysis needs a linear system (LinearizedFriction): with a nonlinear "
            f"friction law ({type(system.friction).__name__}) the variational equation depends "
            "on the orbit; linearise about a periodic orbit instead"
        )
    if period_s is None:
        if system.period is None:
            raise ParameterError(
                f"the normal force {type(system.normal).__name__} is not periodic; a monodromy "
                "matrix needs a period (pass period_s for a constant or recorded force)"
            )
        return float(system.period)
    period_s = check_real("period_s", period_s, lo=0.0, lo_open=True)
    if system.period is not None:
        ratio = period_s / system.period
        if abs(ratio - round(ratio)) > 1e-9 * max(1.0, ratio) or round(ratio) < 1:
            raise ParameterError(
                f"period_s = {period_s:g} s is not a multiple of the system period "
                f"{system.period:g} s"
            )
    return period_s


def _variational_rhs(system, with_forcing):
    o = system.oscillator
    a21 = -o.stiffness_n_m / o.mass_kg
    c, m, q = o.damping_n_s_m, o.mass_kg, system.friction.q_s
    f0 = float(system.friction.mu_relative(system.speed_m_s)) / m
    normal = system.normal

    def rhs(t, z):
        n = float(normal.scalar(t))
        a22 = -linearised_damping(c, n, q) / m
        out = np.empty_like(z)
        # z = [P00, P01, P10, P11, (yp0, yp1)]
        out[0], out[1] = z[2], z[3]
        out[2] = a21 * z[0] + a22 * z[2]
        out[3] = a21 * z[1] + a22 * z[3]
        if with_forcing:
            out[4] = z[5]
            out[5] = a21 * z[4] + a22 * z[5] + n * f0
        return out

    return rhs


def _integrate(system, t0, period, rtol, atol, with_forcing):
    system.normal.check_time_range(t0, t0 + period)
    z0 = np.concatenate([np.eye(2).ravel(), np.zeros(2)]) if with_forcing else np.eye(2).ravel()
    sol = solve_ivp(_variational_rhs(system, with_forcing), (t0, t0 + period), z0,
                    method="DOP853", rtol=rtol, atol=atol)
    if sol.status != 0:
        raise ParameterError(f"monodromy integration failed: {sol.message}")
    z = sol.y[:, -1]
    return z[:4].reshape(2, 2), (z[4:] if with_forcing else None)


def monodromy(system, t0=0.0, rtol=1e-11, atol=1e-12, *, period_s=None) -> np.ndarray:
    """Monodromy matrix ``Phi(t0 + T, t0)`` of the homogeneous variational equation.

    Parameters
    ----------
    system : ReducedSystem
        Linear (LinearizedFriction) with a periodic normal force.
    t0 : float
        Start of the period [s].
    rtol, atol : float
        DOP853 tolerances.
    period_s : float or None
        Override the period [s]: needed for a constant or recorded normal force; for a
        periodic one it must be a multiple of the period.

    Returns
    -------
    ndarray, shape (2, 2)

    Raises
    ------
    ParameterError
        Nonlinear friction law, or no period.
    """
    period = _period_of(system, period_s)
    t0 = check_real("t0", t0)
    phi, _ = _integrate(system, t0, period, rtol, atol, with_forcing=False)
    return phi


def multipliers_from_monodromy(phi) -> np.ndarray:
    """Eigenvalues of (stacked) 2x2 monodromy matrices, largest modulus first (complex)."""
    mu = np.linalg.eigvals(np.asarray(phi, dtype=float)).astype(complex)
    order = np.argsort(-np.abs(mu), axis=-1, kind="stable")
    return np.take_along_axis(mu, order, axis=-1)


def floquet_multipliers(system, **kwargs) -> np.ndarray:
    """Floquet multipliers (complex, shape (2,), largest modulus first); kwargs go to :func:`monodromy`."""
    return multipliers_from_monodromy(monodromy(system, **kwargs))


def _damping_integral(system, t0, period):
    """``int_t0^{t0+T} d(t) dt`` [-]: exact for analytic forces, trapezoidal on a record."""
    o = system.oscillator
    if isinstance(system.normal, SampledNormal):
        ts = system.normal.t_s
        inner = ts[(ts > t0) & (ts < t0 + period)]
        grid = np.concatenate([[t0], inner, [t0 + period]])
        if system.normal.interpolation == "cubic" or system.normal.unilateral:
            grid = np.union1d(grid, np.linspace(t0, t0 + period, 20001))
        n_int = float(np.trapezoid(system.normal(grid), grid))
    else:
        n_int = period * system.normal.mean()
    return (o.damping_n_s_m * period + system.friction.q_s * n_int) / o.mass_kg


def floquet_analysis(system, t0=0.0, rtol=1e-11, atol=1e-12, *, period_s=None) -> FloquetResult:
    """Monodromy, multipliers, exponents, rotation number and the Liouville check.

    Parameters are those of :func:`monodromy`.

    Examples
    --------
    >>> from rotorbearing.reduced.model import paper_system
    >>> r = floquet_analysis(paper_system(10.0, 10.0))
    >>> round(r.expected_det, 12), abs(r.det - 1.0) < 1e-9
    (1.0, True)
    """
    period = _period_of(system, period_s)
    phi = monodromy(system, t0, rtol, atol, period_s=period_s)
    mu = multipliers_from_monodromy(phi)
    mod = np.abs(mu)
    with np.errstate(divide="ignore"):
        expo = np.log(mu.astype(complex)) / period
    return FloquetResult(
        multipliers=mu,
        moduli=mod,
        largest_modulus=float(mod[0]),
        floquet_exponents=expo,
        rotation_number=float(abs(np.angle(mu[0])) / (2.0 * math.pi)),
        det=float(np.linalg.det(phi)),
        expected_det=float(math.exp(-_damping_integral(system, t0, period))),
        period_s=period,
        monodromy=phi,
    )


def forced_periodic_orbit(system, t0=0.0, rtol=1e-11, atol=1e-12, *, period_s=None,
                          min_distance=1e-10) -> PeriodicOrbit:
    """The periodic solution of the forced linear model.

    Solves ``(I - Phi) y0 = y_p(T)`` where ``y_p`` is the forced solution started from
    zero at ``t0``; ``y(t0) = y0`` then returns to itself after one period.

    Parameters
    ----------
    system, t0, rtol, atol, period_s
        As for :func:`monodromy`.
    min_distance : float
        Refuse when some multiplier is closer than this to 1 (the orbit is not unique,
        or resonant).

    Returns
    -------
    PeriodicOrbit

    Raises
    ------
    ParameterError
        Nonlinear system, no period, or 1 (nearly) a multiplier.
    """
    period = _period_of(system, period_s)
    t0 = check_real("t0", t0)
    phi, yp = _integrate(system, t0, period, rtol, atol, with_forcing=True)
    mu = multipliers_from_monodromy(phi)
    dist = float(np.min(np.abs(1.0 - mu)))
    if dist < min_distance:
        raise ParameterError(
            f"a Floquet multiplier is within {dist:.3g} of 1: the periodic orbit is not "
            "unique (resonance); no forced periodic solution is returned"
        )
    y0 = np.linalg.solve(np.eye(2) - phi, yp)
    return PeriodicOrbit(y0=y0, t0_s=t0, period_s=period, monodromy=phi,
                         particular_end=yp, min_distance_to_one=dist)


# --------------------------------------------------------------------------
# Batched monodromy: fourth-order Magnus on tau = w t in [0, 2 pi]
# --------------------------------------------------------------------------

#: Default Magnus step bound ``eta`` on ``h_tau * max(1, rate / w)``: measured relative
#: error of the largest multiplier about 4e-3 * eta**4 (about 3e-9 at eta = 0.03).
BATCH_ETA = 0.03


def batch_steps_required(q_s_times_a, omega_rad_s, c=0.0, k=1.0, m=1.0, eta=BATCH_ETA):
    """Steps per period each point needs in :func:`monodromy_batch` (array of int).

    ``n = ceil(2 pi max(1, rate / w) / eta)`` with
    ``rate = max(sqrt(k/m), (|c| + |q_s K_b A|) / m)`` [1/s]: the step in real time,
    ``2 pi / (w n)``, is at most ``eta / rate`` and the step in ``tau`` at most ``eta``.
    """
    qa = np.abs(np.asarray(q_s_times_a, dtype=float))
    w = np.asarray(omega_rad_s, dtype=float)
    rate = np.maximum(math.sqrt(k / m), (abs(c) + qa) / m)
    return np.ceil(2.0 * math.pi * np.maximum(1.0, rate / w) / eta).astype(np.int64)


def _magnus4_block(qa, w, c, k, m, n):
    """Monodromy entries for 1-D arrays ``qa``, ``w`` with ``n`` Magnus-4 steps."""
    h = 2.0 * math.pi / n
    u = 1.0 / w                      # tau-scaled (1,2) entry of J
    a = -(k / m) * u                 # tau-scaled (2,1) entry
    g = math.sqrt(3.0) / 6.0
    fac = math.sqrt(3.0) / 12.0 * h * h
    p00 = np.ones_like(qa)
    p01 = np.zeros_like(qa)
    p10 = np.zeros_like(qa)
    p11 = np.ones_like(qa)
    o01_base = h * u
    o10_base = h * a
    cm = c / m
    qm = qa / m
    for i in range(n):
        tau = i * h
        s1 = math.sin(tau + (0.5 - g) * h)
        s2 = math.sin(tau + (0.5 + g) * h)
        b1 = -(cm + qm * s1) * u     # (2,2) entry of J at the two Gauss nodes, tau-scaled
        b2 = -(cm + qm * s2) * u
        d = b1 - b2
        # Omega = h/2 (A1 + A2) + sqrt(3)/12 h^2 [A2, A1];  [A2, A1] = [[0, u d], [-a d, 0]]
        o01 = o01_base + fac * u * d
        o10 = o10_base - fac * a * d
        o11 = 0.5 * h * (b1 + b2)
        half_tr = 0.5 * o11
        n00 = -half_tr               # traceless part: [[n00, o01], [o10, -n00]]
        d2 = n00 * n00 + o01 * o10
        s = np.sqrt(np.abs(d2))
        pos = d2 >= 0.0
        cosx = np.where(pos, np.cosh(s), np.cos(s))
        small = s < 1e-6
        s_safe = np.where(small, 1.0, s)
        sinc = np.where(small, 1.0 + d2 / 6.0, np.where(pos, np.sinh(s_safe), np.sin(s_safe)) / s_safe)
        e = np.exp(half_tr)
        e00 = e * (cosx + sinc * n00)
        e11 = e * (cosx - sinc * n00)
        e01 = e * sinc * o01
        e10 = e * sinc * o10
        p00, p01, p10, p11 = (e00 * p00 + e01 * p10, e00 * p01 + e01 * p11,
                              e10 * p00 + e11 * p10, e10 * p01 + e11 * p11)
    return p00, p01, p10, p11


def monodromy_batch(q_s_times_A_array, omega_array, c=0.0, k=1.0, m=1.0, n_steps=None, *,
                    eta=BATCH_ETA, max_steps=2_000_000):
    """Monodromy matrices of many modulated oscillators at once.

    For every pair (``q_s K_b A``, ``w``) the homogeneous equation
    ``m x'' + [c + q_s K_b A sin(w t)] x' + k x = 0`` is integrated over one period
    ``T = 2 pi / w``, in the normalised time ``tau = w t`` in ``[0, 2 pi]`` so that all
    points share one step grid, with the fourth-order Magnus method (two Gauss
    points; the 2x2 exponential in closed form). The paper's eq (10) is
    ``q_s_times_A = q_s * A`` (``K_b = 1``), ``c = 0``, ``k = m = 1``. A sine normal force
    with mean ``N0`` is covered by passing ``c + q_s N0`` as ``c``.

    Parameters
    ----------
    q_s_times_A_array : array_like
        ``q_s K_b A`` [N s/m] (broadcast with ``omega_array``).
    omega_array : array_like
        ``w`` [rad/s], > 0.
    c, k, m : float
        Damping [N s/m] (any sign here), stiffness [N/m] (>= 0), mass [kg] (> 0).
    n_steps : int or None
        Steps per period for every point. None: per point from
        :func:`batch_steps_required` (points are grouped by powers of two of that
        number and each group uses its largest requirement).
    eta : float
        Step bound of the automatic choice (see :func:`batch_steps_required`).
    max_steps : int
        Refuse (ParameterError) when a point would need more steps than this.

    Returns
    -------
    ndarray, shape broadcast_shape + (2, 2)

    Notes
    -----
    The Magnus step is ``exp(Omega)`` with ``tr Omega`` the two-point Gauss rule of
    ``tr J``; over a full period of a sine that rule is exact, so
    ``det Phi = exp(-c T / m)`` to round-off and for the paper's case ``det = 1``. Measured
    against DOP853 at rtol 1e-12 (tests/test_reduced_floquet.py) the relative error of
    the largest multiplier is below 1e-8 with the default ``eta``.

    References
    ----------
    S. Blanes, F. Casas, J. A. Oteo, J. Ros, "The Magnus expansion and some of its
    applications", Physics Reports 470 (2009) 151-238: the fourth-order Magnus
    integrator with two Gauss-Legendre nodes,
    ``Omega = h/2 (A1 + A2) + sqrt(3)/12 h^2 [A2, A1]``.
    """
    qa, w = np.broadcast_arrays(np.asarray(q_s_times_A_array, dtype=float),
                                np.asarray(omega_array, dtype=float))
    shape = qa.shape
    qa = np.ascontiguousarray(qa).ravel()
    w = np.ascontiguousarray(w).ravel()
    if not (np.all(np.isfinite(qa)) and np.all(np.isfinite(w))):
        raise ParameterError("q_s_times_A_array and omega_array must be finite")
    if np.any(w <= 0):
        raise ParameterError(f"omega_array must be > 0, got min {w.min():g}")
    c = check_real("c", c)
    k = check_real("k", k, lo=0.0)
    m = check_real("m", m, lo=0.0, lo_open=True)
    eta = check_real("eta", eta, lo=0.0, hi=1.0, lo_open=True)
    out = np.empty((qa.size, 2, 2))
    if qa.size == 0:
        return out.reshape(shape + (2, 2))
    if n_steps is not None:
        n_steps = check_int("n_steps", n_steps, lo=1, hi=max_steps)
        groups = [(np.arange(qa.size), n_steps)]
    else:
        need = batch_steps_required(qa, w, c, k, m, eta)
        if need.max() > max_steps:
            i = int(need.argmax())
            raise ParameterError(
                f"point q_s*A = {qa[i]:g}, omega = {w[i]:g} rad/s needs {need[i]} steps per "
                f"period > max_steps = {max_steps}"
            )
        level = np.ceil(np.log2(need)).astype(int)
        groups = []
        for lv in np.unique(level):
            idx = np.nonzero(level == lv)[0]
            groups.append((idx, int(need[idx].max())))
    for idx, n in groups:
        p00, p01, p10, p11 = _magnus4_block(qa[idx], w[idx], c, k, m, n)
        out[idx, 0, 0], out[idx, 0, 1], out[idx, 1, 0], out[idx, 1, 1] = p00, p01, p10, p11
    return out.reshape(shape + (2, 2))
