"""The reduced model integrated by the compiled Dormand-Prince integrator, and its Benettin exponent.

The same equation as :meth:`rotorbearing.reduced.model.ReducedSystem.rhs`, evaluated by
:mod:`rotorbearing.kernels.oscillator` (friction through
:func:`rotorbearing.kernels.friction.signed_mu`, the normal force by its compiled
evaluator), so that a replay of a 0.2 s window costs milliseconds instead of seconds.

Accuracy at the default :data:`REPLAY_RTOL` = 1e-8, against scipy DOP853 at rtol 1e-11,
atol 1e-15 (converged: on the 12 ms test window DOP853 at rtol 1e-10 is 2e-9 of the
peak-to-peak from it):

- the full 0.2 s window of the default campaign's zero-load 87 rpm case, driven by the
  recorded normal force (stick-slip at 1.2 kHz): displacement within 3.5e-7 of its
  peak-to-peak, amplitude 3e-9 relative (scipy DOP853 at rtol 1e-6, the earlier replays:
  1.3e-4 and 2e-6); 3.3e5 evaluations, 0.1-0.3 s;
- ``tests/test_reduced_compiled.py`` (a 12 ms window of the same stave) measures 2e-8 and
  1e-9 and asserts 1e-6 and 5e-8.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np

from rotorbearing._validation import ParameterError, check_real
from rotorbearing.results import STATUS_DIVERGENT, STATUS_FAILED, STATUS_SUCCESS

__all__ = ["REPLAY_RTOL", "REPLAY_ATOL", "CompiledRun", "integrate_compiled", "benettin_compiled"]

#: Default relative tolerance of the compiled replays (accuracy: module docstring).
REPLAY_RTOL = 1e-8
#: Default absolute tolerance [m, m/s] (stave displacements are micrometres).
REPLAY_ATOL = 1e-12


@dataclass(frozen=True, eq=False)
class CompiledRun:
    """A compiled run of the reduced model at the requested sample times.

    Attributes
    ----------
    t : ndarray
        Sample times reached [s].
    x, xdot : ndarray
        Displacement [m] and velocity [m/s] of the stave.
    acceleration : ndarray
        ``x''`` [m/s^2] from the equation at the samples.
    normal_force : ndarray
        ``N(t)`` [N].
    mu : ndarray
        Signed friction coefficient ``mu_s(v - x')`` [-].
    status : str
        ``"success"``, ``"divergent"`` or ``"failed"``.
    message : str
    t_stop_s : float
        Time where the run stopped [s] (the divergence time of a divergent run).
    nfev, n_accepted, n_rejected : int
        Right-hand-side evaluations, accepted and rejected steps.
    wall_time_s : float
    """

    t: np.ndarray
    x: np.ndarray
    xdot: np.ndarray
    acceleration: np.ndarray
    normal_force: np.ndarray
    mu: np.ndarray
    status: str
    message: str
    t_stop_s: float
    nfev: int
    n_accepted: int
    n_rejected: int
    wall_time_s: float


def _message(status, t_stop, x_max, max_steps):
    from rotorbearing.kernels import oscillator as ko

    if status == ko.STATUS_OK:
        return STATUS_SUCCESS, f"reached t_end = {t_stop:g} s"
    if status == ko.STATUS_DIVERGENT:
        return STATUS_DIVERGENT, f"divergent: max(|x|, |x'|) exceeded x_max = {x_max:g} at t = {t_stop:.6g} s"
    if status == ko.STATUS_MAX_STEPS:
        return STATUS_FAILED, f"step budget max_steps = {max_steps} exhausted at t = {t_stop:.6g} s"
    return STATUS_FAILED, f"step size too small at t = {t_stop:.6g} s"


def integrate_compiled(system, x0, t_eval, *, rtol=REPLAY_RTOL, atol=REPLAY_ATOL, x_max=1e6, h_max=math.inf,
                       max_steps=20_000_000) -> CompiledRun:
    """Integrate a :class:`~rotorbearing.reduced.model.ReducedSystem` with the compiled integrator.

    Parameters
    ----------
    system : ReducedSystem
        Its friction and normal force need compiled forms (every law of
        :mod:`rotorbearing.friction`, the linearised law, every normal force).
    x0 : array_like, shape (2,)
        ``(x, x')`` [m, m/s] at ``t_eval[0]``.
    t_eval : array_like
        Increasing sample times [s] (at least 2); the run covers ``[t_eval[0], t_eval[-1]]``.
    rtol, atol : float
        Tolerances (scipy ``RK45`` meaning: RMS norm of the error over
        ``atol + rtol max(|y|, |y_new|)``).
    x_max : float
        Divergence threshold on ``max(|x|, |x'|)``.
    h_max : float
        Largest step [s].
    max_steps : int
        Step budget; past it the run stops as ``"failed"``.

    Returns
    -------
    CompiledRun
    """
    from rotorbearing.kernels.oscillator import integrate, stave_signals

    t_eval = np.ascontiguousarray(t_eval, dtype=float)
    if t_eval.ndim != 1 or t_eval.size < 2 or not np.all(np.diff(t_eval) > 0):
        raise ParameterError("t_eval must be at least 2 strictly increasing times")
    y0 = np.asarray(x0, dtype=float).reshape(-1)
    if y0.shape != (2,) or not np.all(np.isfinite(y0)):
        raise ParameterError(f"x0 must be two finite numbers (x, x'), got {x0!r}")
    rtol = check_real("rtol", rtol, lo=1e-14, hi=0.1)
    atol = check_real("atol", atol, lo=0.0, lo_open=True)
    system.normal.check_time_range(float(t_eval[0]), float(t_eval[-1]))
    k = system.kernel()
    t0 = time.perf_counter()
    y_out, n_done, status, t_stop, stats = integrate(*k, y0.copy(), t_eval, rtol, atol, float(h_max),
                                                      float(x_max), int(max_steps))
    t = t_eval[:n_done]
    x, xd = y_out[:n_done, 0].copy(), y_out[:n_done, 1].copy()
    acc, nn, mu = stave_signals(*k, t, x, xd)
    wall = time.perf_counter() - t0
    st, msg = _message(status, float(t_stop), x_max, max_steps)
    return CompiledRun(t=t, x=x, xdot=xd, acceleration=acc, normal_force=nn, mu=mu, status=st, message=msg,
                       t_stop_s=float(t_stop), nfev=int(stats[0]), n_accepted=int(stats[1]),
                       n_rejected=int(stats[2]), wall_time_s=wall)


def _benettin_run(k, t_out, y_out, n_out, stats, message, t0, max_steps, wall):
    """The replay recorded along a compiled Benettin run (its first ``n_out`` samples) as a CompiledRun."""
    from rotorbearing.kernels import oscillator as ko

    t, x, xd = t_out[:n_out], y_out[:n_out, 0].copy(), y_out[:n_out, 1].copy()
    acc, nn, mu = ko.stave_signals(*k, t, x, xd)
    if n_out == t_out.size:
        st, msg = _message(ko.STATUS_OK, float(t_out[-1]), math.inf, max_steps)
    else:
        st, msg = STATUS_FAILED, message
    return CompiledRun(t=t, x=x, xdot=xd, acceleration=acc, normal_force=nn, mu=mu, status=st, message=msg,
                       t_stop_s=float(t[-1]) if n_out else t0, nfev=int(stats[0]), n_accepted=int(stats[1]),
                       n_rejected=int(stats[2]), wall_time_s=wall)


def benettin_compiled(system, x0, *, t_transient, t_total, dt_renorm, rtol=REPLAY_RTOL, atol=REPLAY_ATOL,
                      t0=0.0, seed=0, max_steps=20_000_000, t_eval=None):
    """Largest Lyapunov exponent [1/s] of the reduced model (Benettin, variational equation).

    Same definition as :func:`rotorbearing.analysis.lyapunov.largest_lyapunov_ode`:
    ``lambda = (1 / (n dt)) sum_k ln(|w_k| / |w_{k-1}|)`` over ``n = round(t_total / dt)``
    intervals after a transient of ``t_transient``, the tangent vector ``w`` renormalised
    after each interval, its initial direction drawn from ``numpy.random.default_rng(seed)``
    as there. The tangent follows the exact variational equation (the two-trajectory
    method with ``d0 = 1e-9`` of the earlier replays approximates it).

    Parameters
    ----------
    system : ReducedSystem
    x0 : array_like, shape (2,)
        State at ``t0`` [m, m/s].
    t_transient, t_total, dt_renorm : float
        Discarded transient, averaging time and renormalisation interval [s].
    rtol, atol : float
        Tolerances of the integration (state and tangent vector).
    t0 : float
        Start time [s].
    seed : int
    t_eval : array_like or None
        Increasing sample times from ``t0`` on [s]: the run's state is also recorded there
        and returned as ``history["run"]`` (a :class:`CompiledRun`), so that one integration
        serves as the replay and its exponent.

    Returns
    -------
    lambda_max : float
        [1/s]; NaN when the integration failed.
    history : dict
        ``t`` [s], ``lambda_running`` [1/s], ``log_stretch`` [-], ``n_renorm``, ``method``
        (``"variational"``), ``message``, ``nfev``, ``wall_time_s`` (and ``run``).
    """
    from rotorbearing.kernels import oscillator as ko

    t_transient = check_real("t_transient_s", t_transient, lo=0.0)
    t_total = check_real("t_total_s", t_total, lo=0.0, lo_open=True)
    dt_renorm = check_real("dt_renorm_s", dt_renorm, lo=0.0, lo_open=True, hi=t_total)
    n_renorm = max(1, int(round(t_total / dt_renorm)))
    y0 = np.asarray(x0, dtype=float).reshape(-1)
    if y0.shape != (2,):
        raise ParameterError(f"x0 must have 2 entries (x, x'), got {y0.shape}")
    system.normal.check_time_range(t0, t0 + t_transient + n_renorm * dt_renorm)
    w0 = np.random.default_rng(seed).standard_normal(2)
    t_out = np.empty(0) if t_eval is None else np.ascontiguousarray(t_eval, dtype=float)
    if t_out.size and (t_out.ndim != 1 or t_out[0] != t0 or np.any(np.diff(t_out) <= 0)):
        raise ParameterError("t_eval must be strictly increasing times starting at t0")
    y_out = np.full((t_out.size, 4), np.nan)
    k = system.kernel()
    tw = time.perf_counter()
    logs, status, stats, n_out = ko.benettin(*k, y0.copy(), w0, float(t0), t_transient, dt_renorm, n_renorm, rtol,
                                             atol, int(max_steps), t_out, y_out)
    wall = time.perf_counter() - tw
    ok = np.isfinite(logs)
    n_done = int(np.argmin(ok)) if not ok.all() else n_renorm
    times = dt_renorm * np.arange(1, n_done + 1)
    running = np.cumsum(logs[:n_done]) / times if n_done else np.empty(0)
    half = running[n_done // 2:]
    hist = {
        "t": times, "lambda_running": running, "log_stretch": logs[:n_done], "n_renorm": n_done,
        "method": "variational",
        "message": "ok" if status == ko.STATUS_OK else _message(status, float("nan"), math.inf, max_steps)[1],
        "spread_last_half": float(np.ptp(half)) if half.size else float("nan"),
        "nfev": int(stats[0]), "wall_time_s": wall,
    }
    if t_out.size:
        hist["run"] = _benettin_run(k, t_out, y_out, n_out, stats, hist["message"], t0, max_steps, wall)
    if status != ko.STATUS_OK or n_done < n_renorm:
        return float("nan"), hist
    return float(running[-1]), hist
