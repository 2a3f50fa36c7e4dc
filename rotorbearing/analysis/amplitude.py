"""Amplitude measures of a displacement record (pure numpy), each written once and named for what it means.

* :func:`half_peak_to_peak` -- ``(max - min) / 2`` over the whole window given [unit of x]:
  the basic measure the others are built from (orbit amplitudes, the modulation map's stave
  amplitude over its analysed window);
* :func:`settled_amplitude` -- the half peak-to-peak of the *second half* of a record, after the
  start-up transient: the stave amplitude of an FIV case summary and of its reduced replays
  (``stave_amplitude_m``, ``ReplaySummary.amplitude_m``);
* :func:`largest_stave_amplitude` -- the largest whole-record half peak-to-peak over several
  staves (columns): the rig-signal study's and the simulate command's ``stave_amplitude_m``;
* :func:`amplitude_trend` -- the oscillation envelope in equal windows and how it grows or
  shrinks: the decay and growth evidence of :func:`rotorbearing.analysis.classify.classify_regime`.

The second and third are different quantities (a settled window of one stave against the whole record
of the largest stave) and keep different names; a number from one is not comparable with the
other.
"""

from __future__ import annotations

import numpy as np

from rotorbearing._validation import ParameterError, check_int

__all__ = ["half_peak_to_peak", "settled_amplitude", "largest_stave_amplitude", "amplitude_trend"]


def half_peak_to_peak(x, axis=None):
    """``(max(x) - min(x)) / 2`` [unit of x] (along ``axis``; None: all of x).

    Examples
    --------
    >>> float(half_peak_to_peak([0.0, 3.0, -1.0]))
    2.0
    """
    return 0.5 * np.ptp(np.asarray(x, dtype=float), axis=axis)


def settled_amplitude(x):
    """Half the peak-to-peak of the second half of a record [unit of x] (NaN for an empty record).

    Examples
    --------
    >>> settled_amplitude([5.0, -5.0, 1.0, -1.0])
    1.0
    """
    x = np.asarray(x, dtype=float)
    return float(half_peak_to_peak(x[x.size // 2:])) if x.size else float("nan")


def largest_stave_amplitude(x_staves):
    """Largest whole-record half peak-to-peak over the staves [unit of x].

    Parameters
    ----------
    x_staves : array_like, shape (n_samples, n_staves)
        Displacement of each stave (one column per stave).

    Examples
    --------
    >>> largest_stave_amplitude([[0.0, 0.0], [1.0, 4.0]])
    2.0
    """
    return float(half_peak_to_peak(np.asarray(x_staves, dtype=float), axis=0).max())


def amplitude_trend(t, x, n_windows=8):
    """Oscillation envelope of a series in ``n_windows`` equal windows.

    Parameters
    ----------
    t : array_like, shape (n,)
        Times [s] (increasing).
    x : array_like, shape (n,) or (n, m)
        Series (a scalar or a state).
    n_windows : int
        Number of windows.

    Returns
    -------
    dict
        ``envelope`` (max distance of ``x`` from the median of the last window,
        per window), ``ratio_last_first``, ``ratio_last_prev``,
        ``growing_second_half`` / ``shrinking_second_half`` (envelope strictly
        up / down from window to window over the second half),
        ``rest_ratio`` (last envelope / largest envelope), ``finite``.
    """
    t = np.asarray(t, dtype=float)
    x = np.asarray(x, dtype=float)
    if x.ndim == 1:
        x = x[:, None]
    if x.shape[0] != t.size:
        raise ParameterError(f"x has {x.shape[0]} samples but t has {t.size}")
    n_windows = check_int("n_windows", n_windows, lo=3)
    if t.size < 2 * n_windows:
        raise ParameterError(f"series of {t.size} samples too short for {n_windows} windows")
    finite = bool(np.all(np.isfinite(x)))
    if not finite:
        return {"finite": False, "envelope": [], "ratio_last_first": float("inf"), "ratio_last_prev": float("inf"),
                "growing_second_half": True, "shrinking_second_half": False, "rest_ratio": float("nan")}
    edges = np.linspace(t[0], t[-1], n_windows + 1)
    win = np.clip(np.searchsorted(edges, t, side="right") - 1, 0, n_windows - 1)
    centre = np.median(x[win == n_windows - 1], axis=0)
    dev = np.linalg.norm(x - centre, axis=1)
    env = np.zeros(n_windows)
    np.maximum.at(env, win, dev)
    tiny = 1e-300
    half = env[n_windows // 2 - 1 :]
    steps = half[1:] / np.maximum(half[:-1], tiny)
    return {
        "finite": True,
        "envelope": env.tolist(),
        "ratio_last_first": float(env[-1] / max(env[0], tiny)),
        "ratio_last_prev": float(env[-1] / max(env[-2], tiny)),
        "growing_second_half": bool(np.all(steps > 1.0)),
        "shrinking_second_half": bool(np.all(steps < 1.0)),
        "rest_ratio": float(env[-1] / max(env.max(), tiny)),
    }
