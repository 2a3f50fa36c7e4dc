"""Would the experimenter see friction-induced vibration? A detection rule on a measured signal.

The paper identifies FIV from "small-peak groups in the range from 1.1 kHz to 1.6 kHz"
standing out in the horizontal vibration spectrum of the bearing (section 3.1, Fig. 3). The
rule here reads a measured record (:func:`rotorbearing.analysis.sensor.measure`) the same
way, against the signal's own background, so that "not detected" is a possible outcome.

Statistic (:func:`detect`):

1. the one-sided power spectral density by Welch's method (Hann window, segments of
   ``segment_s``, half overlap, mean detrended) [(m/s^2)^2/Hz];
2. ``P_band``: its largest value in the friction band ``[band_lo_hz, band_hi_hz]``;
3. ``P_bg``: its median over the flanks ``[band_lo_hz - flank_hz, band_lo_hz)`` and
   ``(band_hi_hz, band_hi_hz + flank_hz]`` (the background around the band; the median
   ignores isolated harmonics there);
4. prominence ``10 log10(P_band / P_bg)`` [dB]; detected when it reaches ``margin_db``.

False alarms (:func:`false_alarm_rate`): the rule applied to records that hold no FIV by
construction -- the measured records of constant-friction references, which have the same
loads and mean friction but no negative slope -- fires with the rule's false-alarm rate; k
firings in n records estimate it, with the Wilson interval
(:func:`rotorbearing.analysis.stats.wilson_interval`).

For a tone of amplitude A in white noise of one-sided density n0 (variance n0^2 fs / 2 per
sample), the Hann-window Welch estimate puts the tone at ``A^2 / 2 / (1.5 / T_seg)`` and the
noise at ``n0^2``, so the expected prominence is ``10 log10(A^2 T_seg / (3 n0^2))`` (the
median of the noise estimate sits slightly below its mean: a few tenths of a dB).

Defaults and why: 10 dB margin (a peak group an experimenter would call clearly visible:
ten times the background power); segments of 0.05 s (20 Hz resolution, several averages
in a 0.2 s record, peaks of a 1.1-1.6 kHz group still resolved); flanks of 400 Hz each side
(0.7-1.1 and 1.6-2.0 kHz, inside the 2 kHz the paper's spectra show).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from rotorbearing._validation import ParameterError, check_real
from rotorbearing.analysis.bands import FRICTION_BAND_HZ

__all__ = ["DetectionSettings", "Detection", "detect", "expected_tone_prominence_db", "welch_psd", "FalseAlarmRate",
           "false_alarm_rate"]


@dataclass(frozen=True)
class DetectionSettings:
    """The detection rule (see the module docstring).

    Parameters
    ----------
    band_lo_hz, band_hi_hz : float
        Friction band [Hz]; :data:`~rotorbearing.analysis.bands.FRICTION_BAND_HZ`, 1100-1600 (paper, section 3.1).
    flank_hz : float
        Width of the background windows on each side of the band [Hz]; 400.
    segment_s : float
        Welch segment length [s]; 0.05.
    margin_db : float
        Prominence needed for "detected" [dB]; 10.
    """

    band_lo_hz: float = FRICTION_BAND_HZ[0]
    band_hi_hz: float = FRICTION_BAND_HZ[1]
    flank_hz: float = 400.0
    segment_s: float = 0.05
    margin_db: float = 10.0

    def __post_init__(self):
        check_real("detection.band_lo_hz", self.band_lo_hz, 0.0, 1e6, lo_open=True)
        check_real("detection.band_hi_hz", self.band_hi_hz, self.band_lo_hz, 1e6, lo_open=True)
        check_real("detection.flank_hz", self.flank_hz, 0.0, self.band_lo_hz, lo_open=True)
        check_real("detection.segment_s", self.segment_s, 0.0, 100.0, lo_open=True)
        check_real("detection.margin_db", self.margin_db, 0.0, 100.0)


@dataclass(frozen=True)
class Detection:
    """Outcome of :func:`detect`.

    Attributes
    ----------
    detected : bool
    prominence_db : float
        ``10 log10(P_band / P_bg)`` [dB].
    peak_hz : float
        Frequency of ``P_band`` [Hz].
    band_psd : float
        ``P_band`` [(unit)^2/Hz].
    background_psd : float
        ``P_bg`` [(unit)^2/Hz].
    resolution_hz : float
        Frequency resolution of the estimate [Hz].
    """

    detected: bool
    prominence_db: float
    peak_hz: float
    band_psd: float
    background_psd: float
    resolution_hz: float


def expected_tone_prominence_db(amplitude, noise_density, segment_s):
    """``10 log10(A^2 T_seg / (3 n0^2))``: the prominence of a tone in white noise (module docstring).

    Parameters
    ----------
    amplitude : float
        Tone amplitude A [unit].
    noise_density : float
        One-sided white-noise density n0 [unit/sqrt(Hz)].
    segment_s : float
        Welch segment length T_seg [s].
    """
    return 10.0 * math.log10(amplitude**2 * segment_s / (3.0 * noise_density**2))


def welch_psd(t_s, x, segment_s):
    """The rule's spectral estimate (step 1 of the module docstring): one-sided Welch PSD, Hann window,
    segments of ``segment_s`` [s] (at most the record), half overlap, mean removed.

    Returns frequencies [Hz] and the PSD [unit^2/Hz].
    """
    from scipy.signal import welch

    t = np.asarray(t_s, dtype=float)
    fs = 1.0 / float(t[1] - t[0])
    nseg = min(int(round(segment_s * fs)), len(t))
    return welch(np.asarray(x, dtype=float), fs=fs, window="hann", nperseg=nseg, noverlap=nseg // 2,
                 detrend="constant", scaling="density")


def detect(t_s, signal, settings=None) -> Detection:
    """Apply the detection rule to a uniformly sampled record.

    Parameters
    ----------
    t_s : array_like
        Uniform sample times [s].
    signal : array_like
        The measured signal [unit], e.g. housing acceleration [m/s^2].
    settings : DetectionSettings or None

    Returns
    -------
    Detection

    Raises
    ------
    ParameterError
        Record shorter than two segments, or a sampling rate whose Nyquist frequency lies
        below the upper flank.
    """
    s = DetectionSettings() if settings is None else settings
    t = np.asarray(t_s, dtype=float)
    x = np.asarray(signal, dtype=float)
    if t.ndim != 1 or t.shape != x.shape or t.size < 4:
        raise ParameterError(f"t_s and signal must be 1-D of equal length, got {t.shape}, {x.shape}")
    fs = 1.0 / float(t[1] - t[0])
    nseg = int(round(s.segment_s * fs))
    if x.size < 2 * nseg:
        raise ParameterError(f"the record ({x.size / fs:g} s) must hold at least two segments of "
                             f"detection.segment_s = {s.segment_s:g} s")
    if fs / 2.0 < s.band_hi_hz + s.flank_hz:
        raise ParameterError(f"sampling rate {fs:g} Hz too low: its Nyquist frequency must exceed "
                             f"{s.band_hi_hz + s.flank_hz:g} Hz (band and upper flank)")
    f, p = welch_psd(t, x, s.segment_s)
    band = (f >= s.band_lo_hz) & (f <= s.band_hi_hz)
    flank = ((f >= s.band_lo_hz - s.flank_hz) & (f < s.band_lo_hz)) | \
            ((f > s.band_hi_hz) & (f <= s.band_hi_hz + s.flank_hz))
    i = int(np.argmax(np.where(band, p, -np.inf)))
    bg = float(np.median(p[flank]))
    peak = float(p[i])
    prom = 10.0 * math.log10(peak / bg) if bg > 0.0 and peak > 0.0 else (math.inf if peak > 0.0 else -math.inf)
    return Detection(detected=bool(prom >= s.margin_db), prominence_db=float(prom), peak_hz=float(f[i]),
                     band_psd=peak, background_psd=bg, resolution_hz=float(f[1] - f[0]))


@dataclass(frozen=True)
class FalseAlarmRate:
    """The detection rule's false-alarm rate on records without FIV.

    Attributes
    ----------
    rate : Proportion
        k firings of n records, ``estimate`` k / n, ``ci95`` the Wilson interval
        (:class:`rotorbearing.analysis.stats.Proportion`).
    rule : str
        The rule that was applied (its settings, or the callable's name).
    """

    rate: object
    rule: str

    def within(self, max_rate) -> str:
        """``"yes"`` when the whole interval is at most ``max_rate`` (e.g. the declared 0.05), ``"no"``
        when it lies wholly above, else ``"undecided"``."""
        check_real("max_rate", max_rate, 0.0, 1.0)
        lo, hi = self.rate.ci95
        return "yes" if hi <= max_rate else ("no" if lo > max_rate else "undecided")

    def to_dict(self) -> dict:
        """JSON-ready: the rate's ``successes`` (false alarms), ``trials``, ``estimate``, ``ci95`` and the rule."""
        return {**self.rate.to_dict(), "rule": self.rule}


def false_alarm_rate(records, rule=None) -> FalseAlarmRate:
    """False-alarm rate of a detection rule on reference records (no FIV by construction), with its interval.

    Parameters
    ----------
    records : iterable of (t_s, signal)
        Measured records without FIV [s], [unit]: e.g. the measured records of an ensemble of
        constant-friction references (``reference_measured_t``, ``reference_measured_acceleration``
        of the cases' signals).
    rule : DetectionSettings, callable or None
        The declared rule: DetectionSettings for :func:`detect` (default
        :class:`DetectionSettings`), or a callable ``rule(t_s, signal) -> bool`` (e.g. an
        amplitude-over-noise-floor rule).

    Returns
    -------
    FalseAlarmRate

    Raises
    ------
    ParameterError
        No record, or a record the rule cannot judge (too short, sampled too slowly): a
        false-alarm rate over a silently thinned set would not be the declared one.

    Examples
    --------
    >>> rng = np.random.default_rng(0)
    >>> t = np.arange(2000) / 1e4
    >>> far = false_alarm_rate([(t, rng.standard_normal(t.size)) for _ in range(20)])
    >>> far.rate.successes, far.rate.trials, far.within(0.05)
    (0, 20, 'undecided')
    """
    from rotorbearing.analysis.stats import Proportion, wilson_interval

    if rule is None or isinstance(rule, DetectionSettings):
        settings = DetectionSettings() if rule is None else rule
        name = f"band prominence >= {settings.margin_db:g} dB ({settings})"

        def fires(t, x):
            return detect(t, x, settings).detected
    elif callable(rule):
        fires, name = rule, getattr(rule, "__name__", repr(rule))
    else:
        raise ParameterError(f"rule must be a DetectionSettings or a callable (t_s, signal) -> bool, got {rule!r}")
    flags = [bool(fires(np.asarray(t, dtype=float), np.asarray(x, dtype=float))) for t, x in records]
    if not flags:
        raise ParameterError("records: no reference record given")
    k, n = sum(flags), len(flags)
    return FalseAlarmRate(rate=Proportion(k, n, k / n, wilson_interval(k, n)), rule=name)
