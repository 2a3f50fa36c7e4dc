"""Statistics of ensemble verdicts: detection probabilities, means with intervals, range comparisons.

A verdict drawn from a chaotic response is a random variable over the realizations of a case
(initial state, start time, shaft phase): one record gives one draw. This module turns an
ensemble's draws into estimates with 95 % intervals and decides comparisons only when the
intervals allow it.

- :func:`wilson_interval`, :func:`detection_probability`: the probability that the rule fires,
  k detections in n realizations, with the Wilson score interval (Wilson 1927), which keeps its
  coverage near the nominal level for small n and for k = 0 or k = n, where the Wald interval
  ``p +- z sqrt(p (1 - p) / n)`` collapses to a point (Brown, Cai & DasGupta 2001);
- :func:`mean_interval`: the mean of a per-realization quantity (band peak, prominence,
  friction coefficient) with its Student-t interval;
- :func:`compare_probabilities`: two detection probabilities, ``"lower"``, ``"higher"`` or
  ``"overlap"`` (their intervals overlap: undecided);
- :func:`interval_verdict`: "A is larger than B" as ``"yes"``, ``"no"`` or ``"undecided"`` from
  the two 95 % intervals (of means or of probabilities), the one comparison the others use;
- :func:`range_verdict`: "A compresses the FIV speed range of B" as ``"yes"``, ``"no"`` or
  ``"undecided"`` from per-speed detection probabilities, given the set rule
  (:func:`rotorbearing.campaign.mechanisms.compresses_range`) that decides it on detected sets.

Pure functions, no I/O.

References
----------
E. B. Wilson, Probable inference, the law of succession, and statistical inference,
J. Am. Stat. Assoc. 22 (1927) 209-212.
R. G. Newcombe, Two-sided confidence intervals for the single proportion: comparison of seven
methods, Stat. Med. 17 (1998) 857-872.
L. D. Brown, T. T. Cai, A. DasGupta, Interval estimation for a binomial proportion,
Statist. Sci. 16 (2001) 101-133.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy import stats as _sps

from rotorbearing._validation import ParameterError, check_real

__all__ = [
    "CONFIDENCE",
    "Proportion",
    "MeanInterval",
    "RangeVerdict",
    "wilson_interval",
    "detection_probability",
    "mean_interval",
    "compare_probabilities",
    "interval_verdict",
    "range_verdict",
]

#: Confidence level of every interval here (95 %).
CONFIDENCE = 0.95


def _z(confidence):
    """Two-sided standard normal quantile of ``confidence`` (1.959964 for 0.95)."""
    check_real("confidence", confidence, 0.0, 1.0, lo_open=True, hi_open=True)
    return float(_sps.norm.ppf(0.5 + 0.5 * confidence))


def _count(name, value):
    if isinstance(value, bool) or not float(value).is_integer() or value < 0:
        raise ParameterError(f"{name} must be a whole number >= 0, got {value!r}")
    return int(value)


def wilson_interval(successes, trials, confidence=CONFIDENCE) -> tuple[float, float]:
    """Wilson score interval of a binomial proportion k / n.

    Parameters
    ----------
    successes : int
        k, the number of realizations in which the event occurred, 0 <= k <= n.
    trials : int
        n, the number of realizations, >= 1.
    confidence : float
        Two-sided confidence level in (0, 1) (default 0.95).

    Returns
    -------
    (lo, hi) : tuple of float
        The interval [-], within [0, 1].

    Notes
    -----
    With ``p = k / n`` and ``z`` the two-sided normal quantile (Wilson 1927; Newcombe 1998, method 3)::

        centre = (p + z^2 / (2 n)) / (1 + z^2 / n)
        half   = z / (1 + z^2 / n) * sqrt(p (1 - p) / n + z^2 / (4 n^2))

    the interval is ``centre -+ half``: the set of proportions whose score test does not
    reject k at the level 1 - confidence. For k = 0 the lower end is 0, for k = n the upper is 1.

    Examples
    --------
    >>> [round(x, 4) for x in wilson_interval(81, 263)]   # Newcombe (1998), example (a)
    [0.2553, 0.3662]
    """
    k, n = _count("successes", successes), _count("trials", trials)
    if n < 1:
        raise ParameterError(f"trials must be >= 1, got {n}")
    if k > n:
        raise ParameterError(f"successes = {k} must be <= trials = {n}")
    z = _z(confidence)
    p = k / n
    denom = 1.0 + z * z / n
    centre = (p + z * z / (2 * n)) / denom
    half = z / denom * math.sqrt(p * (1.0 - p) / n + z * z / (4.0 * n * n))
    lo = 0.0 if k == 0 else max(0.0, centre - half)
    hi = 1.0 if k == n else min(1.0, centre + half)
    return lo, hi


@dataclass(frozen=True)
class Proportion:
    """A detection probability: k of n realizations, its estimate and Wilson interval.

    Attributes
    ----------
    successes, trials : int
        k and n.
    estimate : float
        k / n [-].
    ci95 : tuple of float
        Wilson interval at :data:`CONFIDENCE` [-].
    """

    successes: int
    trials: int
    estimate: float
    ci95: tuple

    def at_most(self, max_rate: float) -> str:
        """``"yes"`` when the whole interval is at most ``max_rate`` [-] (e.g. a declared 5 %
        false-alarm rate), ``"no"`` when it lies wholly above, else ``"undecided"``."""
        lo, hi = self.ci95
        return "yes" if hi <= max_rate else ("no" if lo > max_rate else "undecided")

    def to_dict(self) -> dict:
        """JSON-ready: ``{"successes", "trials", "estimate", "ci95"}``."""
        return {"successes": self.successes, "trials": self.trials, "estimate": self.estimate,
                "ci95": list(self.ci95)}


def detection_probability(flags) -> Proportion:
    """Detection probability of an ensemble: the share of realizations whose rule fired, with its interval.

    Parameters
    ----------
    flags : iterable of bool or None
        One verdict per realization; None (a record that could not be judged) is left out
        of both k and n.

    Raises
    ------
    ParameterError
        When no realization was judged.

    Examples
    --------
    >>> detection_probability([True, False, None, True]).estimate
    0.6666666666666666
    """
    judged = [bool(f) for f in flags if f is not None]
    if not judged:
        raise ParameterError("flags: no realization was judged (all None or empty)")
    k, n = sum(judged), len(judged)
    return Proportion(k, n, k / n, wilson_interval(k, n))


@dataclass(frozen=True)
class MeanInterval:
    """Mean of a per-realization quantity with its Student-t interval.

    Attributes
    ----------
    mean : float
        Sample mean (the quantity's unit).
    ci95 : tuple of float or None
        ``mean -+ t_(n-1) s / sqrt(n)`` at :data:`CONFIDENCE`; None for n < 2 (no spread to
        estimate it from).
    std : float or None
        Sample standard deviation (ddof = 1); None for n < 2.
    n : int
        Number of finite values used.
    """

    mean: float
    ci95: tuple | None
    std: float | None
    n: int

    def to_dict(self) -> dict:
        """JSON-ready: ``{"mean", "ci95", "std", "n"}``."""
        return {"mean": self.mean, "ci95": None if self.ci95 is None else list(self.ci95), "std": self.std,
                "n": self.n}


def mean_interval(values, confidence=CONFIDENCE) -> MeanInterval:
    """Mean of ``values`` with the two-sided Student-t interval.

    Parameters
    ----------
    values : array_like
        One value per realization; NaN and None (not evaluated) are left out.
    confidence : float
        In (0, 1) (default 0.95).

    Returns
    -------
    MeanInterval

    Notes
    -----
    ``mean -+ t_{(1 + c) / 2, n - 1} s / sqrt(n)`` with ``s`` the sample standard deviation
    (ddof = 1) and ``t`` the Student quantile (``scipy.stats.t.ppf``): exact for normal draws,
    and by the central limit theorem approximately right for the ensemble means here.

    Examples
    --------
    >>> m = mean_interval([1.0, 2.0, 3.0, 4.0, 5.0])
    >>> m.mean, [round(x, 4) for x in m.ci95]
    (3.0, [1.0368, 4.9632])
    """
    check_real("confidence", confidence, 0.0, 1.0, lo_open=True, hi_open=True)
    x = np.array([np.nan if v is None else float(v) for v in np.ravel(np.asarray(values, dtype=object))])
    x = x[np.isfinite(x)]
    if x.size == 0:
        raise ParameterError("values: no finite value to average")
    mean = float(np.mean(x))
    if x.size < 2:
        return MeanInterval(mean, None, None, 1)
    s = float(np.std(x, ddof=1))
    half = float(_sps.t.ppf(0.5 + 0.5 * confidence, x.size - 1)) * s / math.sqrt(x.size)
    return MeanInterval(mean, (mean - half, mean + half), s, int(x.size))


def compare_probabilities(a: Proportion, b: Proportion) -> str:
    """``"lower"`` if a's interval lies wholly below b's, ``"higher"`` if wholly above, else ``"overlap"``.

    Overlapping 95 % intervals are read as "undecided", the conservative reading (two
    proportions whose intervals just touch differ at a level stricter than 5 %).
    """
    return {"yes": "higher", "no": "lower", "undecided": "overlap"}[interval_verdict(a.ci95, b.ci95)]


def interval_verdict(a_ci, b_ci) -> str:
    """Is A larger than B, judged on their intervals: ``"yes"``, ``"no"`` or ``"undecided"``.

    Parameters
    ----------
    a_ci, b_ci : (float, float) or None
        The 95 % intervals (lo, hi) of A and B, in the same unit (``MeanInterval.ci95``,
        ``Proportion.ci95`` or their JSON lists); None where there is no interval (a single
        realization: no spread to estimate it from).

    Returns
    -------
    str
        ``"yes"`` when A's interval lies wholly above B's (``a_lo > b_hi``), ``"no"`` when wholly
        below (``a_hi < b_lo``), ``"undecided"`` when they overlap or touch, or either is None.

    Notes
    -----
    Non-overlapping 95 % intervals of two independent estimates differ at a level stricter than
    5 %; overlap is read as undecided, the conservative reading.

    Examples
    --------
    >>> interval_verdict((2.0, 3.0), (0.5, 1.5)), interval_verdict((0.0, 1.0), (2.0, 3.0))
    ('yes', 'no')
    >>> interval_verdict((1.0, 2.5), (2.0, 3.0)), interval_verdict(None, (2.0, 3.0))
    ('undecided', 'undecided')
    """
    if a_ci is None or b_ci is None:
        return "undecided"
    (a_lo, a_hi), (b_lo, b_hi) = (tuple(float(x) for x in c) for c in (a_ci, b_ci))
    if a_lo > b_hi:
        return "yes"
    if a_hi < b_lo:
        return "no"
    return "undecided"


@dataclass(frozen=True)
class RangeVerdict:
    """Whether load A compresses B's FIV speed range, decided with the detection intervals.

    Attributes
    ----------
    verdict : {"yes", "no", "undecided"}
    sure_a, possible_a, sure_b, possible_b : tuple of float
        Speeds [rpm] detected for sure (interval wholly above the threshold) and possibly
        (interval not wholly below it) per load.
    per_speed : tuple of (float, str)
        :func:`compare_probabilities` of A against B at each speed.
    """

    verdict: str
    sure_a: tuple
    possible_a: tuple
    sure_b: tuple
    possible_b: tuple
    per_speed: tuple

    def to_dict(self) -> dict:
        """JSON-ready."""
        return {"verdict": self.verdict, "sure_a": list(self.sure_a), "possible_a": list(self.possible_a),
                "sure_b": list(self.sure_b), "possible_b": list(self.possible_b),
                "per_speed": [list(x) for x in self.per_speed]}


def _membership(speeds, probs, threshold):
    sure = tuple(s for s, p in zip(speeds, probs) if p.ci95[0] > threshold)
    possible = tuple(s for s, p in zip(speeds, probs) if p.ci95[1] >= threshold)
    return sure, possible


def range_verdict(speeds_rpm, loaded, reference, compresses, *, threshold=0.5) -> RangeVerdict:
    """Does ``loaded`` compress the FIV speed range of ``reference``: yes, no or undecided.

    Parameters
    ----------
    speeds_rpm : sequence of float
        The speeds [rpm], one per entry of ``loaded`` and ``reference``.
    loaded, reference : sequence of Proportion
        Detection probabilities per speed of load A (e.g. 0.2 MPa) and B (zero load).
    compresses : callable
        The set rule ``compresses(reference_speeds, loaded_speeds) -> bool`` on detected sets:
        :func:`rotorbearing.campaign.mechanisms.compresses_range` (strict subset). It must be
        monotone: adding a speed to the reference set or removing one from the loaded set
        never turns True into False (a strict-subset rule is).
    threshold : float
        A speed is "detected" when its detection probability exceeds ``threshold`` (default
        0.5: detected in most realizations, the ensemble form of a single record's yes/no).

    Returns
    -------
    RangeVerdict
        ``"yes"`` when the rule holds however the undecided speeds (interval containing the
        threshold) fall: ``compresses(sure_B, possible_A)``; ``"no"`` when it fails however
        they fall: not ``compresses(possible_B, sure_A)``; else ``"undecided"``.

    Notes
    -----
    By monotonicity the two extreme resolutions bound every other: the reference set is
    smallest at its sure speeds and the loaded set largest at its possible ones, and
    vice versa. When every interval is decided the verdict is the set rule on the detected
    sets, "yes" or "no".
    """
    speeds = [float(s) for s in speeds_rpm]
    if not (len(speeds) == len(loaded) == len(reference)):
        raise ParameterError(f"speeds_rpm ({len(speeds)}), loaded ({len(loaded)}) and reference "
                             f"({len(reference)}) must have one entry per speed")
    check_real("threshold", threshold, 0.0, 1.0, lo_open=True, hi_open=True)
    sure_a, poss_a = _membership(speeds, loaded, threshold)
    sure_b, poss_b = _membership(speeds, reference, threshold)
    if compresses(sure_b, poss_a):
        verdict = "yes"
    elif not compresses(poss_b, sure_a):
        verdict = "no"
    else:
        verdict = "undecided"
    per_speed = tuple((s, compare_probabilities(a, b)) for s, a, b in zip(speeds, loaded, reference))
    return RangeVerdict(verdict, sure_a, poss_a, sure_b, poss_b, per_speed)
