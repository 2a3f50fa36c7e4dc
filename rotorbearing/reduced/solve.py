"""Time integration of the reduced model.

:func:`simulate_reduced` integrates a :class:`~rotorbearing.reduced.model.ReducedSystem`
with scipy's ``solve_ivp`` and returns a :class:`rotorbearing.results.SimulationResult`
with uniformly spaced samples (dense output at ``t_eval``). A terminal event stops a
run whose ``|x|`` or ``|x'|`` exceeds ``settings.x_max`` (status ``"divergent"``); a
solver failure or an exhausted wall-clock budget gives status ``"failed"``. Nothing
raises from inside the integration: only invalid input raises ParameterError.

:func:`compare_ode45_reference` quantifies how far the paper's integrator (MATLAB
ode45 defaults, rtol 1e-3) is from a tight reference run.
"""

from __future__ import annotations

import dataclasses
import math
import time

import numpy as np
from scipy.integrate import solve_ivp

from rotorbearing._validation import ParameterError, check_array, check_real
from rotorbearing.io import to_jsonable
from rotorbearing.kernels.friction import sliding_speed
from rotorbearing.reduced.params import ReducedSolverSettings
from rotorbearing.results import STATUS_DIVERGENT, STATUS_FAILED, STATUS_SUCCESS, SimulationResult

__all__ = ["simulate_reduced", "compare_ode45_reference", "compare_runs"]


class _WallTimeExceeded(RuntimeError):
    pass


def _check_x0(x0):
    x0 = check_array("x0", x0, ndim=1, min_len=2)
    if x0.shape != (2,):
        raise ParameterError(f"x0 must have 2 entries (x, x'), got {x0.shape[0]}")
    return x0


def simulate_reduced(system, x0, settings=None) -> SimulationResult:
    """Integrate the reduced model from ``x0`` over ``[0, settings.t_end_s]``.

    Parameters
    ----------
    system : ReducedSystem
        From :func:`~rotorbearing.reduced.model.build_reduced` or ``paper_system``.
    x0 : array_like, shape (2,)
        Initial displacement [m] and velocity [m/s] (paper: (0.1, 0.1)).
    settings : ReducedSolverSettings or None
        Default: ``ReducedSolverSettings()`` (ode45 preset, 100 s).

    Returns
    -------
    SimulationResult
        Signals ``"x"``, ``"xdot"``, ``"normal_force"``, ``"mu"`` at the uniform sample
        times up to the end (or up to the divergence time); ``units`` says
        ``"dimensionless"`` for the paper's unit system. ``info`` holds ``nfev``, the
        effective solver options and, for a divergent run, the state at ``t_fail``.

    Raises
    ------
    ParameterError
        Bad ``x0`` or settings, or a recorded normal force that does not cover
        ``[0, t_end_s]`` (checked before integrating).

    Examples
    --------
    >>> from rotorbearing.reduced.model import paper_system
    >>> res = simulate_reduced(paper_system(), [0.1, 0.1], ReducedSolverSettings(t_end_s=1.0))
    >>> res.status
    'success'
    """
    settings = ReducedSolverSettings() if settings is None else settings
    if not isinstance(settings, ReducedSolverSettings):
        raise ParameterError(f"settings must be a ReducedSolverSettings, got {type(settings).__name__}")
    x0 = _check_x0(x0)
    system.normal.check_time_range(0.0, settings.t_end_s)
    opts = settings.resolved()
    params = {"system": system.describe(), "x0": x0.tolist()}
    settings_d = to_jsonable(dataclasses.asdict(settings))
    settings_d["resolved"] = to_jsonable(opts)
    units = system.units()

    t0 = time.perf_counter()
    t_out, y_out, status, message, t_fail, info = _integrate(system, x0, settings, opts)
    wall = time.perf_counter() - t0

    xd = y_out[1]
    normal = np.asarray(system.normal(t_out), dtype=float)
    signals = {
        "x": np.asarray(y_out[0], dtype=float),
        "xdot": np.asarray(xd, dtype=float),
        "normal_force": normal,
        "mu": np.asarray(system.mu(sliding_speed(system.speed_m_s, xd), normal), dtype=float),
    }
    info["wall_time_s"] = wall
    return SimulationResult(
        t=np.asarray(t_out, dtype=float), signals=signals, units=units, status=status,
        message=message, t_fail=t_fail, params=params, settings=settings_d, info=info,
        wall_time_s=wall,
    )


def _integrate(system, x0, settings, opts):
    """solve_ivp run of :func:`simulate_reduced` with the divergence event and the wall-clock budget.

    Returns ``(t, y, status, message, t_fail, info)``: the samples (y of shape (2, n)), the
    status and its message, the failure or divergence time [s] (None on success) and
    ``info`` (solver, nfev, the state at a divergence).
    """
    t_end_s, x_max = settings.t_end_s, settings.x_max
    info = {"solver": opts["method"]}
    if max(abs(x0[0]), abs(x0[1])) > x_max:
        return (np.array([0.0]), x0[:, None], STATUS_DIVERGENT,
                f"initial state exceeds the divergence threshold x_max = {x_max:g}", 0.0, info)
    deadline = time.perf_counter() + settings.max_wall_time_s
    f = system.rhs_scalar()
    clock = time.perf_counter
    last_t = [0.0]

    def rhs(t, y):
        if clock() > deadline:
            raise _WallTimeExceeded
        last_t[0] = t
        return f(t, y)

    def escape(t, y):
        return x_max - max(abs(y[0]), abs(y[1]))

    escape.terminal = True
    escape.direction = -1
    try:
        sol = solve_ivp(rhs, (0.0, t_end_s), x0, t_eval=settings.sample_times(), events=escape, **opts)
    except _WallTimeExceeded:
        return (np.empty(0), np.empty((2, 0)), STATUS_FAILED,
                f"wall-clock budget max_wall_time_s = {settings.max_wall_time_s:g} s exhausted "
                f"at t = {last_t[0]:.6g} s (no samples kept)", float(last_t[0]), info)
    except (ParameterError, FloatingPointError, ValueError) as exc:
        return (np.empty(0), np.empty((2, 0)), STATUS_FAILED, f"integration raised {type(exc).__name__}: {exc}",
                float(last_t[0]), info)
    info["nfev"] = int(sol.nfev)
    if sol.status == 1:
        t_fail = float(sol.t_events[0][0])
        info["state_at_t_fail"] = sol.y_events[0][0].tolist()
        return (sol.t, sol.y, STATUS_DIVERGENT,
                f"divergent: max(|x|, |x'|) exceeded x_max = {x_max:g} at t = {t_fail:.6g} s", t_fail, info)
    if sol.status < 0:
        return (sol.t, sol.y, STATUS_FAILED, f"solver failed: {sol.message}",
                float(sol.t[-1]) if sol.t.size else 0.0, info)
    return sol.t, sol.y, STATUS_SUCCESS, f"reached t_end = {t_end_s:g} s: {sol.message}", None, info


def compare_ode45_reference(system, x0, t_end_s, *, sample_dt_s=None) -> dict:
    """Run the ode45 preset and the reference preset and compare them.

    Parameters
    ----------
    system : ReducedSystem
    x0 : array_like, shape (2,)
    t_end_s : float
        End time [s].
    sample_dt_s : float or None
        Largest comparison grid spacing [s]; default ``min(0.01, period/20)``. The grid
        is uniform and ends exactly at ``t_end_s``.

    Returns
    -------
    dict
        ``max_abs_diff_x`` (over the common grid), ``max_abs_x_reference``,
        ``state_end_ode45``, ``state_end_reference``, ``rel_error_end``
        (``|y45 - yref| / |yref|`` at ``t_end_s``, Euclidean norms), ``nfev_ode45``,
        ``nfev_reference``, ``wall_time_ode45_s``, ``wall_time_reference_s``, and the
        two statuses.
    """
    t_end_s = check_real("t_end_s", t_end_s, lo=0.0, lo_open=True)
    if sample_dt_s is None:
        sample_dt_s = 0.01 if system.period is None else min(0.01, system.period / 20.0)
    sample_dt_s = check_real("sample_dt_s", sample_dt_s, lo=0.0, lo_open=True)
    n_samples = max(2, int(math.ceil(t_end_s / sample_dt_s)) + 1)  # grid ends exactly at t_end_s
    runs = {}
    for method in ("ode45", "reference"):
        runs[method] = simulate_reduced(
            system, x0, ReducedSolverSettings(t_end_s=t_end_s, method=method, n_samples=n_samples)
        )
    a, b = runs["ode45"], runs["reference"]
    if a.t.size == 0 or b.t.size == 0:
        return compare_runs(a, b)
    return compare_runs(a, b, [a["x"][-1], a["xdot"][-1]], [b["x"][-1], b["xdot"][-1]])


def compare_runs(a, b, ya=None, yb=None) -> dict:
    """Run ``a`` (ode45) against run ``b`` (reference) on their common uniform grid.

    Parameters
    ----------
    a, b : SimulationResult
        Runs of the same system on the same uniform sample grid.
    ya, yb : array_like or None
        End states ``[x, x']`` to compare; default the last common sample of each.

    Returns
    -------
    dict
        ``max_abs_diff_x``, ``max_abs_x_reference``, ``max_abs_diff_x_relative`` (to the
        reference peak-to-peak), ``t_end_compared_s``, ``state_end_ode45``,
        ``state_end_reference``, ``rel_error_end`` (``|ya - yb| / |yb|``), ``nfev_*``,
        ``wall_time_*_s`` and the two statuses; the differences are None when a run
        has no samples.
    """
    n = min(a.t.size, b.t.size)
    common = {
        "nfev_ode45": a.info.get("nfev"),
        "nfev_reference": b.info.get("nfev"),
        "wall_time_ode45_s": a.wall_time_s,
        "wall_time_reference_s": b.wall_time_s,
        "status_ode45": a.status,
        "status_reference": b.status,
    }
    if n == 0:
        return {"max_abs_diff_x": None, "rel_error_end": None, **common}
    diff = np.abs(a["x"][:n] - b["x"][:n])
    if ya is None or yb is None:
        ya = [a["x"][n - 1], a["xdot"][n - 1]]
        yb = [b["x"][n - 1], b["xdot"][n - 1]]
        t_cmp = float(b.t[n - 1])
    else:
        t_cmp = float(b.settings.get("t_end_s", b.t[-1]))
    ya, yb = np.asarray(ya, dtype=float), np.asarray(yb, dtype=float)
    return {
        "max_abs_diff_x": float(diff.max()),
        "max_abs_x_reference": float(np.abs(b["x"][:n]).max()),
        "max_abs_diff_x_relative": float(diff.max() / max(np.ptp(b["x"][:n]), 1e-300)),
        "t_end_compared_s": t_cmp,
        "state_end_ode45": ya.tolist(),
        "state_end_reference": yb.tolist(),
        "t_end_ode45": float(a.t[-1]),
        "t_end_reference": float(b.t[-1]),
        "rel_error_end": float(np.linalg.norm(ya - yb) / max(np.linalg.norm(yb), 1e-300)),
        **common,
    }
