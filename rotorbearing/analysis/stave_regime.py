"""The regime of a sampled stave record: Poincare section, 0-1 test, Rosenstein's exponent.

A pure function of arrays, used by the multibody FIV case and its reduced replays
(:func:`rotorbearing.fiv.replay.stave_regime`, which wraps the result in a
:class:`~rotorbearing.fiv.summary.StaveRegime`) and by the modulation map of the reduced
stave (:func:`rotorbearing.reduced.modulation.map_point`).
"""

from __future__ import annotations

import numpy as np

from rotorbearing.analysis.chaos01 import zero_one_test
from rotorbearing.analysis.classify import classify_regime

__all__ = ["STAVE_SECTION_REL_TOL", "STEADY_SLIDING_REL", "steady_sliding", "stave_regime_record"]

#: Poincare coincidence tolerance for sampled stave records: at 20 kHz a 0.4-1.3 kHz stick-slip
#: cycle has 15-50 samples, and the section states are interpolated to about 1 % (a 2-D
#: autonomous replay, which must be periodic, shows a spread of 1e-4 to 7e-3).
STAVE_SECTION_REL_TOL = 3e-3

#: A stave record whose peak-to-peak displacement is at most this fraction of its mean deflection is steady
#: sliding: no vibration (the stave-level calibration's criterion, rotorbearing.calibration.stave_mean).
STEADY_SLIDING_REL = 1e-3


def steady_sliding(x) -> bool:
    """Whether a stave displacement record ``x`` [m] is steady sliding: peak-to-peak at most
    :data:`STEADY_SLIDING_REL` of its mean deflection (a record at rest at zero counts too).

    Examples
    --------
    >>> steady_sliding([1.0e-4, 1.00004e-4, 0.99997e-4]), steady_sliding([1.0e-4, 1.2e-4, 0.8e-4])
    (True, False)
    """
    x = np.asarray(x, dtype=float)
    return bool(np.ptp(x) <= STEADY_SLIDING_REL * abs(float(np.mean(x))))


def _section_points(t, x, v, aux):
    """Upward crossings of ``x`` through its mean: times and (v, aux) there.

    The crossing lies in the smooth slip phase of a stick-slip cycle, where interpolation
    between samples is accurate (unlike the maxima, which sit at the sharp stick-slip corners).
    """
    from rotorbearing.analysis.poincare import section_crossings

    tc, states = section_crossings(t, np.c_[x - np.mean(x), v, aux], index=0, value=0.0, direction=1)
    return np.asarray(tc), np.asarray(states)[:, 1:] if len(tc) else np.empty((0, 2))


def stave_regime_record(t, x, v, aux, *, rosenstein=True) -> dict:
    """Regime of a stave record from its Poincare section, Lyapunov exponent and 0-1 test.

    The section points are ``(v, aux)`` at each upward crossing of ``x`` through its mean
    (``aux`` is the segment's normal force, so a normal-force modulation shows as a curve),
    each column relative to its mean magnitude; points coincide within
    :data:`STAVE_SECTION_REL_TOL`. The 0-1 test runs on the section values of ``v``.
    Rosenstein's exponent from ``x`` is reported but does not vote: on sampled stick-slip
    records it came out at 0.4-1.1 per cycle for sine-modulated replays whose Benettin
    exponent (from the equations) equals that of the constant-force replay, about 0.013 per
    cycle over 0.2 s -- the finite-time value of an exponent that is exactly 0 for a 2-D
    autonomous system. See :func:`rotorbearing.fiv.replay.replay_reduced` for the Benettin exponents.

    Parameters
    ----------
    t : ndarray
        Uniform sample times [s].
    x, v : ndarray
        Stave displacement [m] and velocity [m/s].
    aux : ndarray
        Normal force of the segment [N].
    rosenstein : bool
        Also estimate Rosenstein's exponent (reported only; the regime does not depend on
        it). The replays leave it out: only their regime label is kept.

    A record in steady sliding (:func:`steady_sliding`; its mean crossings, if any, are noise's) or without
    an oscillation cycle (fewer than 2 mean crossings: a deflection that follows a slowly varying load) has
    no vibration to section: its regime is ``"decaying"`` (the motion has settled), with that reason.

    Returns
    -------
    dict
        ``regime``, ``period``, ``reasons`` and the evidence ``k01``, ``n_points``,
        ``time_scale_s``, ``rosenstein_lyapunov_1_s``, ``rosenstein_lyapunov_per_cycle``,
        ``section_spread`` (the fields of :class:`rotorbearing.fiv.summary.StaveRegime`,
        which :func:`rotorbearing.fiv.replay.stave_regime` makes of it).
    """
    from rotorbearing.analysis.classify import RegimeThresholds
    from rotorbearing.analysis.lyapunov import largest_lyapunov_series

    t = np.asarray(t, dtype=float)
    x = np.asarray(x, dtype=float)
    tc, pts = _section_points(t, x, np.asarray(v, dtype=float), np.asarray(aux, dtype=float))
    steady = steady_sliding(x)
    if steady or len(tc) < 2:  # no vibration to section: the stave slides steadily
        why = (f"steady sliding: peak-to-peak {float(np.ptp(x)):.3g} m is at most {STEADY_SLIDING_REL:g} of the mean "
               f"deflection {abs(float(np.mean(x))):.3g} m" if steady else
               f"no oscillation cycle: {len(tc)} upward mean crossing(s) in the {float(t[-1] - t[0]):.3g} s record "
               "(the deflection follows the load quasi-statically)")
        return {"regime": "decaying", "period": None, "n_points": int(len(tc)),
                "reasons": [why + "; no vibration (settled)"]}
    lam = None
    k01 = None
    if len(tc) >= 30:  # the 0-1 test needs at least 30 samples
        k01 = float(zero_one_test(pts[:, 0]))
        try:
            lam = float(largest_lyapunov_series(x, float(t[1] - t[0]))[0]) if rosenstein else None
        except Exception:  # noqa: BLE001 - too short or degenerate record: no exponent
            lam = None
    # each column relative to its mean magnitude (v in m/s and N in newtons are O(1) then), so
    # the coincidence tolerance is a relative one in both
    P = pts / np.maximum(np.mean(np.abs(pts), axis=0), 1e-300) if len(pts) else pts
    res = classify_regime(points=P if len(P) else None, t=t, x=x, lyapunov=None, k01=k01,
                          section_times=tc if len(tc) >= 2 else None,
                          thresholds=RegimeThresholds(rel_tol=STAVE_SECTION_REL_TOL))
    ev = {k: v for k, v in res.evidence.items() if k in ("k01", "n_points", "time_scale_s")}
    if lam is not None and len(tc) >= 2:
        ev["rosenstein_lyapunov_1_s"] = lam
        ev["rosenstein_lyapunov_per_cycle"] = lam * float(np.mean(np.diff(tc)))
    if len(pts):
        ev["section_spread"] = float(np.ptp(pts[:, 0]) / max(np.mean(np.abs(pts[:, 0])), 1e-300))
    return {"regime": res.regime, "period": res.period, "reasons": list(res.reasons), **ev}
