"""How the paper's Poincare map of Fig 9 can look "fractal": ode45's tolerance versus sampling.

Eq (10) is linear, so its stroboscopic map is an exact linear map whose points lie on
one invariant ellipse; this module builds the point sets the paper's MATLAB run may have
plotted (ode45 output points, samples not synchronous with the forcing) and measures how
far each departs from that ellipse.
"""

from __future__ import annotations

import math
import time

import numpy as np
from scipy.integrate import solve_ivp

from rotorbearing._validation import ParameterError, check_int
from rotorbearing.analysis.chaos01 import zero_one_test
from rotorbearing.analysis.poincare import poincare_structure, stroboscopic_sampled
from rotorbearing.reduced.params import ReducedSolverSettings
from rotorbearing.reduced.study import (
    MIN_POINTS_01,
    CaseAnalysis,
    _state,
    invariant_amplitude,
    relative_spread,
)

__all__ = ["ode45_native_output", "ode45_artefact_study"]


def ode45_native_output(system, x0, t_end_s, refine=4):
    """The output MATLAB's ``ode45(f, [0 t_end], x0)`` gives: step points plus ``refine - 1`` in between.

    Parameters
    ----------
    system : ReducedSystem
    x0 : (float, float)
    t_end_s : float
        End time [s].
    refine : int
        MATLAB's ``Refine`` option (default 4: three interpolated points inside every step).

    Returns
    -------
    t_out : ndarray
        Output times [s] (not uniform: they follow the step sizes).
    Y_out : ndarray, shape (n, 2)
        ``(x, x')`` there.
    sol : OdeResult
        The scipy run (RK45 at ode45's defaults rtol 1e-3, atol 1e-6, MaxStep ``t_end / 10``),
        with dense output.
    """
    refine = check_int("refine", refine, lo=1, hi=100)
    opts = ReducedSolverSettings(t_end_s=t_end_s, method="ode45").resolved()
    sol = solve_ivp(system.rhs_scalar(), (0.0, t_end_s), np.asarray(x0, dtype=float), dense_output=True, **opts)
    ts = sol.t
    frac = np.arange(1, refine + 1) / refine
    inner = (ts[:-1, None] + np.diff(ts)[:, None] * frac[None, :]).ravel()
    t_out = np.concatenate([ts[:1], inner])
    return t_out, sol.sol(t_out).T, sol


def _set_metrics(P, centre=None, S=None, n_c=100):
    st = poincare_structure(P, rel_tol=1e-3, max_period=128)
    out = {
        "n_points": int(P.shape[0]),
        "n_clusters": st["n_clusters"],
        "period": st["period"],
        "closed_curve": st["closed_curve"],
        "correlation_dimension": st["correlation_dimension"],
        "curve_thickness": st["curve_thickness"],
        "k01": zero_one_test(P[:, 0], n_c=n_c) if P.shape[0] >= MIN_POINTS_01 else None,
    }
    if S is not None and centre is not None:
        out["invariant_spread"] = relative_spread(invariant_amplitude(P, centre, S))
    return out


def ode45_artefact_study(analysis: CaseAnalysis, refine=4) -> dict:
    """How the paper's Poincare map could look "fractal": ode45 tolerance versus sampling.

    Six point sets of the same case (a periodic normal force) are compared:

    ``reference_t=nT`` / ``ode45_t=nT``
        Stroboscopic at the forcing period ``T = 2 pi / w`` (the correct Poincare map), from
        the reference and from the ode45 run.
    ``ode45_nearest_output``
        The ode45 output point (steps with ``refine``) nearest to each ``n T``: what picking
        samples from ``[t, y] = ode45(...)`` gives.
    ``ode45_every_output``
        ``(x, x')`` at every ode45 output point: the phase trajectory drawn as dots.
    ``reference_t=n/w`` / ``ode45_t=n/w``
        Sampled every ``1 / w`` seconds (``w`` read as a frequency in Hz for the sampling while
        the equation has ``sin(w t)``): not synchronous with the forcing.

    Parameters
    ----------
    analysis : CaseAnalysis
        From :func:`analyze_case` with a periodic normal force.
    refine : int
        MATLAB's ``Refine`` for the native output.

    Returns
    -------
    dict
        ``sets`` (name -> (n, 2) array), ``metrics`` (name -> dict: n_points, n_clusters, period,
        closed_curve, correlation_dimension, curve_thickness, k01, invariant_spread -- the
        relative spread of the invariant amplitude of the exact stroboscopic map, 0 on one
        invariant ellipse), ``ode45_steps``, ``mean_output_spacing_s``, ``forcing_phase_per_output_rad``,
        ``alt_period_s``, ``wall_time_s``.
    """
    if analysis.period_s is None:
        raise ParameterError("ode45_artefact_study needs a periodic normal force")
    t_start = time.perf_counter()
    sysm, case = analysis.system, analysis.case
    T = analysis.period_s
    w = 2.0 * math.pi / T
    t_end_s = float(analysis.reference.t[-1])
    t_out, Y_out, sol = ode45_native_output(sysm, case.x0, t_end_s, refine)
    n = int(math.floor(t_end_s / T + 1e-9)) + 1
    tk = np.arange(n) * T
    nearest = np.clip(np.searchsorted(t_out, tk), 1, t_out.size - 1)
    nearest = np.where(np.abs(t_out[nearest - 1] - tk) <= np.abs(t_out[nearest] - tk), nearest - 1, nearest)
    alt = 1.0 / w
    n_alt = int(math.floor(t_end_s / alt + 1e-9)) + 1
    t_alt = np.arange(n_alt) * alt
    _, P_alt_ref = stroboscopic_sampled(analysis.reference.t, _state(analysis.reference), 0.0, alt)
    sets = {
        "reference_t=nT": analysis.poincare_reference,
        "ode45_t=nT": analysis.poincare_ode45,
        "ode45_nearest_output": Y_out[nearest],
        "ode45_every_output": Y_out,
        "reference_t=n/w": P_alt_ref,
        "ode45_t=n/w": sol.sol(t_alt).T,
    }
    y_star = analysis.linear.get("periodic_orbit_y0")
    S = analysis.linear.get("invariant_form")
    S = None if S is None else np.asarray(S)
    metrics = {name: _set_metrics(P, y_star, S, analysis.settings.n_c) for name, P in sets.items()}
    spacing = float(np.mean(np.diff(t_out)))
    return {
        "case": case.name,
        "sets": sets,
        "metrics": metrics,
        "ode45_steps": int(sol.t.size - 1),
        "ode45_nfev": int(sol.nfev),
        "refine": refine,
        "mean_output_spacing_s": spacing,
        "forcing_phase_per_output_rad": w * spacing,
        "max_nearest_time_error_s": float(np.max(np.abs(t_out[nearest] - tk))),
        "period_s": T,
        "alt_period_s": alt,
        "wall_time_s": time.perf_counter() - t_start,
    }
