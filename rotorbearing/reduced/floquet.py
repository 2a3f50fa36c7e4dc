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
:func:`monodromy_batch` (from :mod:`rotorbearing.reduced.magnus`, the one implementation,
re-exported here) integrates many (``q_s K_b A``, ``w``) pairs at once with a fixed-step
fourth-order Magnus method on the normalised period ``tau = w t``, which keeps ``det``
equal to the exact Liouville value up to round-off for a sinusoidal modulation.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.integrate import solve_ivp

from rotorbearing._validation import ParameterError, check_real
from rotorbearing.kernels.oscillator import linearised_damping
from rotorbearing.reduced.magnus import batch_steps_required, monodromy_batch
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
