"""Classify a response as decaying, periodic (period k), quasi-periodic, chaotic or divergent.

:func:`classify_regime` combines the evidence a caller already has (Poincare
points, the time series, Floquet multipliers, a largest Lyapunov exponent, the
0-1 test K); :func:`classify_ode` produces that evidence for ``y' = rhs(t, y)``
and classifies it.

Rules of :func:`classify_regime`, applied in this order (thresholds are
:class:`RegimeThresholds` fields, defaults in brackets; rules 1-6 are the
numbers the helpers below refer to):

1. **divergent** if ``x`` or the points hold NaN/inf; or a Floquet
   multiplier has ``|mu| > 1 + mu_tol`` [1e-6] (the homogeneous solution
   grows like ``|mu|^n``); or the envelope grew by more than
   ``growth_factor`` [10] from the first to the last of ``n_windows`` [8]
   windows and grew in every window of the second half.
2. **decaying** if the last-window envelope is below ``rest_rel`` [1e-6] of
   the largest one (the motion died out), or it fell below
   ``decay_factor`` [1e-2] of the first and still shrinks in every window
   of the second half; also when an autonomous run has no section
   crossings and the envelope shrinks.
3. **periodic, k = 1** if all Floquet multipliers have
   ``|mu| < 1 - mu_tol``: the homogeneous part decays, so the response
   settles onto the forced response, which has the forcing period.
4. **periodic, k** if the Poincare points recur after ``k <= max_period``
   [16] returns to within ``rel_tol`` [1e-3] of the set's scale (see
   :func:`~rotorbearing.analysis.poincare.poincare_structure`).
5. Chaos votes: ``lyapunov * time_scale > lyap_tol`` [0.05] votes chaotic,
   otherwise regular; ``K > k_chaotic`` [0.7] votes chaotic,
   ``K < k_regular`` [0.3] regular. **chaotic** if there are chaotic votes
   and no regular vote; **quasi-periodic** if there are regular votes and
   no chaotic vote (regular but not periodic within the tolerance).
6. Conflicting or no votes: the geometry decides: **quasi-periodic** if the
   points lie on a closed curve, else **chaotic**.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np
from scipy.integrate import solve_ivp

from rotorbearing._validation import ParameterError, check_array, check_choice, check_int, check_real
from rotorbearing.analysis.amplitude import amplitude_trend
from rotorbearing.analysis.chaos01 import zero_one_test
from rotorbearing.analysis.lyapunov import largest_lyapunov_ode
from rotorbearing.analysis.poincare import poincare_structure, section_crossings, stroboscopic

__all__ = ["REGIMES", "RegimeResult", "RegimeThresholds", "amplitude_trend", "classify_regime", "classify_ode"]

REGIMES = ("decaying", "periodic", "quasi-periodic", "chaotic", "divergent")


@dataclass(frozen=True)
class RegimeResult:
    """Outcome of a classification.

    Attributes
    ----------
    regime : str
        One of :data:`REGIMES`.
    period : int or None
        k for a period-k response (in forcing periods, or in section returns
        for an autonomous system); None otherwise.
    evidence : dict
        The numbers the decision used (plain data).
    reasons : list of str
        The rules that fired, in order.
    """

    regime: str
    period: int | None
    evidence: dict = field(default_factory=dict)
    reasons: list = field(default_factory=list)

    def __post_init__(self):
        check_choice("regime", self.regime, REGIMES)
        if self.period is not None:
            check_int("period", self.period, lo=1)
        if (self.regime == "periodic") != (self.period is not None):
            raise ParameterError(f"period = {self.period!r} must be set exactly when regime is 'periodic'")


@dataclass(frozen=True)
class RegimeThresholds:
    """Thresholds of :func:`classify_regime` (the module docstring gives the rules).

    Attributes
    ----------
    mu_tol : float
        Floquet multipliers with ``| |mu| - 1 | <= mu_tol`` are on the unit circle.
    growth_factor : float
        Envelope growth (last window / first window) that, with growth in every
        window of the second half, means divergence.
    decay_factor : float
        Envelope ratio (last / first) below which a still-shrinking envelope
        means decay.
    rest_rel : float
        Last-window envelope relative to the largest envelope below which the
        motion has died out.
    n_windows : int
        Number of windows the series is cut into for the envelope.
    lyap_tol : float
        Largest exponent times the time scale (forcing period or mean return
        time) above which the exponent votes "chaotic"; at or below it votes
        "regular".
    k_chaotic, k_regular : float
        0-1 test: K above ``k_chaotic`` votes chaotic, below ``k_regular`` votes
        regular, in between no vote.
    rel_tol : float
        Poincare point-coincidence tolerance relative to the set's scale.
    max_period : int
        Largest period k looked for.
    """

    mu_tol: float = 1e-6
    growth_factor: float = 10.0
    decay_factor: float = 1e-2
    rest_rel: float = 1e-6
    n_windows: int = 8
    lyap_tol: float = 0.05
    k_chaotic: float = 0.7
    k_regular: float = 0.3
    rel_tol: float = 1e-3
    max_period: int = 16

    def __post_init__(self):
        check_real("mu_tol", self.mu_tol, lo=0.0)
        check_real("growth_factor", self.growth_factor, lo=1.0, lo_open=True)
        check_real("decay_factor", self.decay_factor, lo=0.0, hi=1.0, lo_open=True, hi_open=True)
        check_real("rest_rel", self.rest_rel, lo=0.0, hi=1.0, hi_open=True)
        check_int("n_windows", self.n_windows, lo=3)
        check_real("lyap_tol", self.lyap_tol, lo=0.0)
        check_real("k_regular", self.k_regular, lo=0.0, hi=1.0)
        check_real("k_chaotic", self.k_chaotic, lo=self.k_regular, hi=1.0)
        check_real("rel_tol", self.rel_tol, lo=0.0, lo_open=True)
        check_int("max_period", self.max_period, lo=1)


def classify_regime(
    points=None, t=None, x=None, *, period=None, floquet_multipliers=None, lyapunov=None, k01=None,
    section_times=None, time_scale_s=None, thresholds=None,
):
    """Classify a response from its Poincare set, time series and chaos indicators.

    Parameters
    ----------
    points : array_like, shape (n,) or (n, d), or None
        Successive stroboscopic points (forced system, one per forcing period)
        or section points (autonomous system).
    t, x : array_like or None
        The time series [s] and the signal (scalar or state), preferably the
        whole integration including the transient (so that decay or growth
        shows).
    period : float or None
        Forcing period [s] (None for an autonomous system).
    floquet_multipliers : array_like or None
        Multipliers of the homogeneous part of a linear periodically forced
        system (eigenvalues of its monodromy matrix).
    lyapunov : float or None
        Largest Lyapunov exponent [1/s].
    k01 : float or None
        0-1 test K.
    section_times : array_like or None
        Crossing times [s] of an autonomous section (their mean spacing is the
        time scale of the exponent).
    time_scale_s : float or None
        Time scale that makes the exponent dimensionless; default ``period``,
        else the mean return time from ``section_times``, else 1.
    thresholds : RegimeThresholds or None
        Decision thresholds; None = the defaults.

    Returns
    -------
    RegimeResult

    Notes
    -----
    The rules, applied in order, are listed in the module docstring.
    """
    th = RegimeThresholds() if thresholds is None else thresholds
    if not isinstance(th, RegimeThresholds):
        raise ParameterError(f"thresholds must be a RegimeThresholds, got {type(th).__name__}")
    if period is not None:
        period = check_real("period_s", period, lo=0.0, lo_open=True)
    # ---------- evidence ----------
    ev, reasons, P, trend, mu_abs = _evidence(points, t, x, period, floquet_multipliers, lyapunov, k01,
                                              section_times, time_scale_s, th)

    def result(regime, k=None):
        return RegimeResult(regime=regime, period=k, evidence=ev, reasons=reasons)

    # ---------- 1. divergent, 2. decaying ----------
    regime = _divergent_or_decaying(P, trend, mu_abs, period, th, reasons)
    if regime is not None:
        return result(regime)

    # ---------- 3. Floquet: forced response ----------
    if mu_abs is not None and _floquet_settles(mu_abs, P, ev, th, reasons):
        return result("periodic", 1)

    if P is None or P.shape[0] < 2:
        raise ParameterError(
            "cannot classify: fewer than 2 Poincare points and the series neither decays nor grows"
        )

    # ---------- 4. period-k ----------
    st = poincare_structure(P, rel_tol=th.rel_tol, max_period=th.max_period)
    ev["structure"] = st
    if st["period"] is not None:
        reasons.append(f"Poincare points recur after {st['period']} return(s) within tol = {st['tol']:.3g}")
        votes = _votes(ev, th)
        if votes["chaotic"]:
            reasons.append(f"note: {', '.join(votes['chaotic'])} vote(s) chaotic; the recurrence wins")
        return result("periodic", int(st["period"]))

    # ---------- 5./6. chaos votes, then geometry ----------
    return result(_chaos_votes_then_geometry(ev, st, th, reasons))


def _floquet_settles(mu_abs, P, ev, th, reasons):
    """Rule 3: True if every Floquet multiplier ``|mu| < 1 - mu_tol`` (the forced response, period 1).

    Appends the reason (and, when the Poincare points are given, their
    structure to ``ev`` with a note if they have not collapsed yet).
    """
    if mu_abs.max() < 1.0 - th.mu_tol:
        reasons.append(
            f"all Floquet multipliers inside the unit circle (max |mu| = {mu_abs.max():.6g}): "
            "the response settles onto the forced response, period 1"
        )
        if P is not None and P.shape[0] >= 2:
            st = poincare_structure(P, rel_tol=th.rel_tol, max_period=th.max_period)
            ev["structure"] = st
            if st["period"] != 1:
                reasons.append("the Poincare points have not collapsed yet (transient not over?)")
        return True
    reasons.append(f"Floquet multipliers on the unit circle (max |mu| = {mu_abs.max():.6g}): free oscillation persists")
    return False


def _evidence(points, t, x, period, floquet_multipliers, lyapunov, k01, section_times, time_scale_s, th):
    """The evidence dict, the reasons so far, and the parsed inputs of :func:`classify_regime`.

    ``period`` [s] is already checked; ``P`` are the points as an (n, d) array (or None),
    ``trend`` the :func:`amplitude_trend` of ``(t, x)`` (or None), ``mu_abs`` the moduli of the
    Floquet multipliers (or None).
    """
    reasons = []
    ev = {"thresholds": {k: getattr(th, k) for k in th.__dataclass_fields__}, "period_s": period}
    P = None
    if points is not None:
        P = np.asarray(points, dtype=float)
        if P.ndim == 1:
            P = P[:, None]
        ev["n_points"] = int(P.shape[0])
    trend = None
    if t is not None and x is not None:
        trend = amplitude_trend(t, x, th.n_windows)
        ev["trend"] = trend
    elif (t is None) != (x is None):
        raise ParameterError("give both t and x, or neither")
    mu_abs = None
    if floquet_multipliers is not None:
        mu_abs = np.abs(np.asarray(floquet_multipliers, dtype=complex)).ravel()
        ev["floquet_abs"] = mu_abs.tolist()
        ev["floquet_max_abs"] = float(mu_abs.max())
    if time_scale_s is None:
        if period is not None:
            time_scale_s = period
        elif section_times is not None and np.size(section_times) >= 2:
            time_scale_s = float(np.mean(np.diff(np.asarray(section_times, dtype=float))))
        else:
            time_scale_s = 1.0
            if lyapunov is not None:
                reasons.append("no period or section times: exponent compared per unit time")
    time_scale_s = check_real("time_scale_s", time_scale_s, lo=0.0, lo_open=True)
    ev["time_scale_s"] = time_scale_s
    if lyapunov is not None:
        ev["lyapunov"] = float(lyapunov)
        ev["lyapunov_per_time_scale"] = float(lyapunov) * time_scale_s
    if k01 is not None:
        ev["k01"] = float(k01)
    return ev, reasons, P, trend, mu_abs


def _divergent_or_decaying(P, trend, mu_abs, period, th, reasons):
    """Rules 1 and 2 of :func:`classify_regime`: ``"divergent"``, ``"decaying"`` or None (neither)."""
    # ---------- 1. divergent ----------
    if P is not None and P.size and not np.all(np.isfinite(P)):
        reasons.append("Poincare points contain NaN/inf")
        return "divergent"
    if trend is not None and not trend["finite"]:
        reasons.append("time series contains NaN/inf")
        return "divergent"
    if mu_abs is not None and mu_abs.max() > 1.0 + th.mu_tol:
        reasons.append(f"Floquet multiplier |mu| = {mu_abs.max():.6g} > 1 + {th.mu_tol:g}: the homogeneous part grows")
        return "divergent"
    if trend is not None and trend["ratio_last_first"] > th.growth_factor and trend["growing_second_half"]:
        reasons.append(
            f"envelope grew {trend['ratio_last_first']:.3g}x (> {th.growth_factor:g}) and still grows in every window"
        )
        return "divergent"

    # ---------- 2. decaying ----------
    if trend is not None:
        if trend["rest_ratio"] < th.rest_rel:
            reasons.append(f"last-window envelope is {trend['rest_ratio']:.3g} of the largest (< {th.rest_rel:g})")
            return "decaying"
        if trend["ratio_last_first"] < th.decay_factor and trend["shrinking_second_half"]:
            reasons.append(
                f"envelope fell to {trend['ratio_last_first']:.3g} of its start (< {th.decay_factor:g}) and still shrinks"
            )
            return "decaying"
        if period is None and P is not None and P.shape[0] == 0 and trend["shrinking_second_half"]:
            reasons.append("no section crossings and a shrinking envelope")
            return "decaying"
    return None


def _chaos_votes_then_geometry(ev, st, th, reasons):
    """Rules 5 and 6 of :func:`classify_regime` for a set without a period: the chaos votes, then geometry."""
    # ---------- 5./6. chaos votes, then geometry ----------
    votes = _votes(ev, th)
    ev["votes"] = votes
    geometry = "closed curve" if st["closed_curve"] else "not a closed curve"
    if votes["chaotic"] and not votes["regular"]:
        reasons.append(f"{' and '.join(votes['chaotic'])} indicate chaos; points: {geometry}")
        return "chaotic"
    if votes["regular"] and not votes["chaotic"]:
        reasons.append(
            f"{' and '.join(votes['regular'])} indicate regular motion, no period <= {th.max_period}; points: {geometry}"
        )
        return "quasi-periodic"
    if votes["regular"] and votes["chaotic"]:
        reasons.append(f"indicators conflict ({votes}); geometry decides")
    else:
        reasons.append("no Lyapunov exponent or K given; geometry decides")
    if st["closed_curve"]:
        reasons.append(f"points lie on a closed curve (roughness {st['curve_roughness']:.3g})")
        return "quasi-periodic"
    reasons.append(f"points do not lie on a closed curve (correlation dimension {st['correlation_dimension']:.3g})")
    return "chaotic"


def _votes(ev, th):
    chaotic, regular = [], []
    if "lyapunov_per_time_scale" in ev:
        (chaotic if ev["lyapunov_per_time_scale"] > th.lyap_tol else regular).append(
            f"lambda*T = {ev['lyapunov_per_time_scale']:.3g}"
        )
    if "k01" in ev:
        if ev["k01"] > th.k_chaotic:
            chaotic.append(f"K = {ev['k01']:.3g}")
        elif ev["k01"] < th.k_regular:
            regular.append(f"K = {ev['k01']:.3g}")
    return {"chaotic": chaotic, "regular": regular}


def _record_window(period, t_transient, t0, n_periods, t_record, samples_per_period, n_samples):
    """The recorded window of :func:`classify_ode` (``t0`` [s] already checked).

    Returns the checked ``period``, the window's start and length [s], the number of whole
    periods in it (forced systems) and the sampling step [s].
    """
    t_transient = check_real("t_transient_s", t_transient, lo=0.0)
    if period is not None:
        period = check_real("period_s", period, lo=0.0, lo_open=True)
        n_periods = check_int("n_periods", n_periods, lo=2)
        n_tr = int(np.ceil(t_transient / period - 1e-12))
        t_start = t0 + n_tr * period
        t_rec = n_periods * period if t_record is None else check_real("t_record_s", t_record, lo=period)
        n_periods = int(np.floor(t_rec / period + 1e-9))
        dt_s = period / check_int("samples_per_period", samples_per_period, lo=4)
    else:
        if t_record is None:
            raise ParameterError("t_record (recording time [s]) is required for an autonomous system (period=None)")
        t_start = t0 + t_transient
        t_rec = check_real("t_record_s", t_record, lo=0.0, lo_open=True)
        dt_s = t_rec / check_int("n_samples", n_samples, lo=100)
    return period, t_start, t_rec, n_periods, dt_s


def _poincare_set(sol, tg, Yg, xg, period, t_start, t_rec, n_periods, observable, section, ev_extra):
    """The Poincare set of :func:`classify_ode`'s run.

    Returns the points, the scalar signal on them for the 0-1 test, the section times
    (autonomous systems; None when forced) and the renormalisation interval [s] of the
    exponent; records the section's index and crossing count in ``ev_extra``.
    """
    m = Yg.shape[1]
    rec = tg >= t_start - 1e-12 * max(1.0, abs(t_start))
    if period is not None:
        t_pts, pts = stroboscopic(sol, t_start, period, n_periods)
        phi = pts[:, observable]
        dt_renorm = period
        section_times = None
    else:
        if section is not None:
            t_pts = sol.t_events[1]
            pts = sol.y_events[1]
            keep = t_pts >= t_start
            t_pts, pts = t_pts[keep], pts[keep]
            s_idx = section[0]
        else:
            s_idx = observable
            s_val = float(np.mean(xg[rec]))
            t_pts, pts = section_crossings(tg[rec], Yg[rec], observable, s_val, +1)
        ev_extra["section"] = {"index": int(s_idx), "n_crossings": int(t_pts.size)}
        other = [j for j in range(m) if j != s_idx]
        phi = pts[:, other[0] if observable == s_idx and other else observable] if pts.size else np.empty(0)
        section_times = t_pts
        dt_renorm = float(np.mean(np.diff(t_pts))) if t_pts.size >= 3 else t_rec / 500.0
    return pts, phi, section_times, dt_renorm


def classify_ode(
    rhs, y0, period=None, t_transient=100.0, n_periods=200, *, t_record=None, t0=0.0, observable=0, section=None,
    jac=None, compute_lyapunov=True, compute_k01=True, lyap_time=None, samples_per_period=32, n_samples=20000,
    floquet_multipliers=None, rtol=1e-10, atol=1e-12, blowup=1e8, thresholds=None,
):
    """Integrate ``y' = rhs(t, y)``, build the evidence and classify the response.

    Parameters
    ----------
    rhs, y0 : callable, array_like of shape (m,)
        ``rhs(t, y)`` and the initial state at ``t0``.
    period : float or None
        Forcing period [s]; None for an autonomous system (then ``t_record`` is required
        and a Poincare section is used).
    t_transient : float
        Time [s] discarded before the Poincare set (rounded up to whole periods for a
        forced system, so the section phase is ``t0``).
    n_periods : int
        Forcing periods recorded after the transient (forced systems).
    t_record : float or None
        Recording time [s] after the transient (autonomous systems; for forced ones it
        defaults to ``n_periods * period``).
    t0 : float
        Initial time [s].
    observable : int
        State component used as the scalar signal (envelope, 0-1 test).
    section : (int, float, int) or None
        ``(index, value, direction)`` of the autonomous section, located exactly by a
        solve_ivp event; None = the observable crossing its record mean upwards
        (located on the sampled record by cubic interpolation).
    jac : callable or None
        Jacobian for the variational Lyapunov computation.
    compute_lyapunov, compute_k01 : bool
        Whether to compute the exponent and K.
    lyap_time : float or None
        Averaging time [s] of the exponent; default the record length. The
        renormalisation interval is one period (or the mean return time), multiplied by
        ``max(1, int(lyap_time / interval / 1000))``: at most ~1000 renormalisations.
    samples_per_period, n_samples : int
        Sampling of the recorded series: per forcing period (forced), or in total
        (autonomous).
    floquet_multipliers, thresholds : array_like or None, RegimeThresholds or None
        Passed to :func:`classify_regime`.
    rtol, atol : float
        Tolerances of solve_ivp (DOP853) for the trajectory; the exponent is integrated
        with ``max(rtol, 1e-9)`` and ``atol``.
    blowup : float
        The run is divergent if ``max |y|`` exceeds ``blowup * (1 + max|y0|)``.

    Returns
    -------
    RegimeResult
        ``evidence`` also holds ``lyapunov_history`` summary, ``nfev``, ``wall_time_s``.
    """
    wall0 = time.perf_counter()
    y0 = check_array("y0", y0)
    t0 = check_real("t0_s", t0)
    observable = check_int("observable", observable, lo=0, hi=y0.size - 1)
    period, t_start, t_rec, n_periods, dt_s = _record_window(period, t_transient, t0, n_periods, t_record,
                                                             samples_per_period, n_samples)
    limit = blowup * (1.0 + float(np.max(np.abs(y0))))
    events = _blowup_and_section_events(limit, None if period is not None else section, y0.size)
    sol, tg, Yg = _sampled_run(rhs, (t0, t_start + t_rec), y0, rtol, atol, events, dt_s)
    xg = Yg[:, observable]
    ev_extra = {"nfev": int(sol.nfev), "t_start_s": float(t_start), "t_end_s": float(t_start + t_rec)}
    if sol.status == 1 and sol.t_events[0].size:
        return _blown_up(sol.t_events[0][0], limit, ev_extra, wall0)
    if sol.status != 0:
        raise RuntimeError(f"solve_ivp failed at t = {tg[-1]:g} s: {sol.message}")

    pts, phi, section_times, dt_renorm = _poincare_set(sol, tg, Yg, xg, period, t_start, t_rec, n_periods,
                                                       observable, section, ev_extra)
    lam = (_record_exponent(rhs, sol.sol(t_start), t_start, t_rec, lyap_time, dt_renorm, jac, rtol, atol, ev_extra)
           if compute_lyapunov else None)
    k = _record_k01(phi, ev_extra) if compute_k01 else None
    res = classify_regime(pts, tg, xg, period=period, floquet_multipliers=floquet_multipliers, lyapunov=lam,
                          k01=k, section_times=section_times, thresholds=thresholds)
    res.evidence.update(ev_extra)
    res.evidence["wall_time_s"] = time.perf_counter() - wall0
    return res


def _sampled_run(rhs, t_span, y0, rtol, atol, events, dt_s):
    """DOP853 run of :func:`classify_ode` with dense output, and its samples every ~``dt_s`` [s] to its end.

    Returns the solve_ivp result, the sample times [s] (at least 2, ending where the run
    ended) and the states there, shape (n, m).
    """

    def f(tt, yy):
        return np.asarray(rhs(tt, yy), dtype=float)

    sol = solve_ivp(f, t_span, y0, method="DOP853", rtol=rtol, atol=atol, dense_output=True, events=events)
    t_last = float(sol.t[-1])
    n_grid = max(int(round((t_last - t_span[0]) / dt_s)) + 1, 2)
    tg = np.linspace(t_span[0], t_last, n_grid)
    return sol, tg, sol.sol(tg).T


def _blown_up(t_blowup, limit, ev_extra, wall0):
    """The divergent result of a :func:`classify_ode` run stopped where ``max |y| = limit`` (at ``t_blowup`` [s])."""
    ev_extra["t_blowup_s"] = float(t_blowup)
    ev_extra["wall_time_s"] = time.perf_counter() - wall0
    return RegimeResult("divergent", None, {**ev_extra, "limit": limit},
                        [f"|y| exceeded {limit:.3g} at t = {t_blowup:.6g} s"])


def _record_k01(phi, ev_extra):
    """0-1 test K of the Poincare samples ``phi``; None (noted in ``ev_extra``) below 30 samples."""
    if phi.size >= 30:
        return zero_one_test(phi)
    ev_extra["k01_skipped"] = f"only {phi.size} Poincare samples (< 30)"
    return None


def _blowup_and_section_events(limit, section, m):
    """solve_ivp events of :func:`classify_ode`: a terminal ``max |y| = limit``, then the section if given."""

    def blow(tt, yy):
        return limit - np.max(np.abs(yy))

    blow.terminal = True
    events = [blow]
    if section is not None:
        s_idx, s_val, s_dir = section
        s_idx = check_int("section index", s_idx, lo=0, hi=m - 1)
        s_val = check_real("section value", s_val)
        check_choice("section direction", s_dir, (-1, 0, 1))

        def sec(tt, yy):
            return yy[s_idx] - s_val

        sec.direction = float(s_dir)
        events.append(sec)
    return events


def _record_exponent(rhs, y_start, t_start, t_rec, lyap_time, dt_renorm, jac, rtol, atol, ev_extra):
    """Largest Lyapunov exponent [1/s] over the record (None if not finite); its summary goes to ``ev_extra``."""
    lt = t_rec if lyap_time is None else check_real("lyap_time_s", lyap_time, lo=dt_renorm)
    # at most ~1000 renormalisations (whole periods for a forced system): each is a solve_ivp call
    dt_renorm *= max(1, int(lt / dt_renorm / 1000.0))
    lam, hist = largest_lyapunov_ode(rhs, y_start, 0.0, lt, dt_renorm, jac=jac, t0=t_start,
                                     rtol=max(rtol, 1e-9), atol=atol)
    ev_extra["lyapunov_history"] = {"n_renorm": hist["n_renorm"], "spread_last_half": hist["spread_last_half"],
                                    "method": hist["method"], "message": hist["message"],
                                    "dt_renorm_s": dt_renorm, "t_total_s": lt}
    return lam if np.isfinite(lam) else None
