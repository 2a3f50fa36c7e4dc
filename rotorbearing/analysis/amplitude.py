"""Amplitude measures of a displacement record (pure numpy), each written once and named for what it means.

* :func:`half_peak_to_peak` -- ``(max - min) / 2`` over the whole window given [unit of x]:
  the basic measure the others are built from (orbit amplitudes, the modulation map's stave
  amplitude over its analysed window);
* :func:`settled_amplitude` -- the half peak-to-peak of the *second half* of a record, after the
  start-up transient: the stave amplitude of an FIV case summary and of its reduced replays
  (``stave_amplitude_m``, ``ReplaySummary.amplitude_m``);
* :func:`largest_stave_amplitude` -- the largest whole-record half peak-to-peak over several
  staves (columns): the rig-signal study's and the simulate command's ``stave_amplitude_m``.

The last two are different quantities (a settled window of one stave against the whole record
of the largest stave) and keep different names; a number from one is not comparable with the
other.
"""

from __future__ import annotations

import numpy as np

__all__ = ["half_peak_to_peak", "settled_amplitude", "largest_stave_amplitude"]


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
