"""Would the experimenter see friction-induced vibration? Two detection rules on a measured signal.

The paper identifies FIV from "small-peak groups in the range from 1.1 kHz to 1.6 kHz"
standing out in the horizontal vibration spectrum of the bearing (section 3.1, Fig. 3). The
rule here reads a measured record (:func:`rotorbearing.analysis.sensor.measure`) the same
way, so that "not detected" is a possible outcome. Two rules read one spectral estimate, both
declared before any study runs (:class:`DetectionSettings`, table ``[analysis.detection]`` of the
preset files):

- **band prominence**: the band against the signal's own background around it (steps 1-4);
- **band amplitude over the rig's noise floor**: the band's peak acceleration, the quantity the
  paper's Fig. 11 plots ("the peak value of the friction region", section 3.2), against a stated
  background level of the rig (steps 5-6).

``verdict_rule`` says which of them makes ``Detection.detected`` (the verdict the studies use):
``"prominence"`` (default), ``"amplitude"``, ``"both"`` or ``"either"``; the result records
whether each rule fired.

Statistic (:func:`detect`):

1. the one-sided power spectral density by Welch's method (Hann window, segments of
   ``segment_s``, half overlap, mean detrended) [(m/s^2)^2/Hz];
2. ``P_band``: its largest value in the friction band ``[band_lo_hz, band_hi_hz]``;
3. ``P_bg``: its median over the flanks ``[band_lo_hz - flank_hz, band_lo_hz)`` and
   ``(band_hi_hz, band_hi_hz + flank_hz]`` (the background around the band; the median
   ignores isolated harmonics there);
4. prominence ``10 log10(P_band / P_bg)`` [dB]; the prominence rule fires when it reaches ``margin_db``;
5. band amplitude ``A_band = sqrt(2 P_band B_enbw)`` [m/s^2], with ``B_enbw = fs sum(w^2) / (sum w)^2``
   the noise-equivalent bandwidth of the Hann segment window ``w`` (1.5 / ``segment_s`` [Hz]):
   the amplitude of the sine whose Welch peak is ``P_band`` (a sine ``A sin(2 pi f t)`` on a
   frequency bin gives ``P = A^2 / (2 B_enbw)``, so ``A_band = A``; white noise of one-sided
   density n0 alone gives ``sqrt(2 n0^2 B_enbw)``);
6. its level ``20 log10(A_band / noise_floor_m_s2)`` [dB re the floor]; the amplitude rule fires
   when it reaches ``amplitude_margin_db``.

False alarms (:func:`false_alarm_rate`): the rule applied to records that hold no FIV by
construction -- the measured records of constant-friction references, which have the same
loads and mean friction but no negative slope -- fires with the rule's false-alarm rate; k
firings in n records estimate it, with the Wilson interval
(:func:`rotorbearing.analysis.stats.wilson_interval`).

For a tone of amplitude A in white noise of one-sided density n0 (variance n0^2 fs / 2 per
sample), the Hann-window Welch estimate puts the tone at ``A^2 / 2 / (1.5 / T_seg)`` and the
noise at ``n0^2``, so the expected prominence is ``10 log10(A^2 T_seg / (3 n0^2))`` (the
median of the noise estimate sits slightly below its mean: a few tenths of a dB).

The rig's noise floor (``noise_floor_m_s2``, default 0.1 m/s^2) is an **assumption**, not a
sourced number: the paper states no background level, and none was found for a stern-tube rig.
It stands for what a housing accelerometer of such a rig records in the 1.1-1.6 kHz band
without friction vibration, as the amplitude of one spectral line at the rule's resolution. The
drive motor and its converter, the gearbox or belt, the hydraulic loading and the water-supply
pump all put structure-borne vibration on the frame; the value taken, 0.1 m/s^2 (about 0.01 g),
is an order-of-magnitude judgement of such lines (taken as 0.01-1 m/s^2, its geometric middle),
far above the accelerometer's own noise (the model's sensor, 1.5e-5 m/s^2/sqrt(Hz), gives
1.2e-4 m/s^2 at 0.05 s segments). The sensitivity to it is explicit: a record is detected when
``A_band >= noise_floor_m_s2 * 10^(amplitude_margin_db / 20)`` (0.32 m/s^2 at the defaults), so
every floor whose threshold lies between the largest band amplitude of the references and the
smallest of the FIV records gives the same verdicts; :mod:`rotorbearing.case.false_alarm` reports
both. The model has no background vibration but the sensor noise: the floor is not added to the
signal, it is the level a band must exceed to be told from the rig's background. When the
measured signal is the stave's own acceleration (``stave_a``, a model without the housing), the
floor is compared with a signal larger than a housing would see; the threshold window above is
then the honest statement.

Defaults and why: 10 dB margin (a peak group an experimenter would call clearly visible:
ten times the background power); segments of 0.05 s (20 Hz resolution, several averages
in a 0.2 s record, peaks of a 1.1-1.6 kHz group still resolved); flanks of 400 Hz each side
(0.7-1.1 and 1.6-2.0 kHz, inside the 2 kHz the paper's spectra show); the amplitude rule's
10 dB over the floor, the same "ten times the background power" as the prominence margin.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from rotorbearing._validation import ParameterError, check_choice, check_real
from rotorbearing.analysis.bands import FRICTION_BAND_HZ

__all__ = ["DetectionSettings", "Detection", "detect", "expected_tone_prominence_db", "welch_psd", "FalseAlarmRate",
           "false_alarm_rate", "VERDICT_RULES", "RULES", "noise_equivalent_bandwidth_hz"]

#: The two rules (names used in ``Detection.rules_fired`` and by the false-alarm study).
RULES = ("prominence", "amplitude")

#: Allowed ``DetectionSettings.verdict_rule``: one of the rules, both, or either.
VERDICT_RULES = ("prominence", "amplitude", "both", "either")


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
        Prominence the prominence rule needs [dB], in [0, 100]; 10.
    noise_floor_m_s2 : float
        The rig's background in the band, as a spectral line's amplitude [m/s^2], in (0, 1e6];
        0.1 (an assumption, module docstring).
    amplitude_margin_db : float
        Level over ``noise_floor_m_s2`` the amplitude rule needs [dB], in [0, 100]; 10.
    verdict_rule : str
        Which rule makes ``Detection.detected``: one of :data:`VERDICT_RULES`; ``"prominence"``.
    """

    band_lo_hz: float = FRICTION_BAND_HZ[0]
    band_hi_hz: float = FRICTION_BAND_HZ[1]
    flank_hz: float = 400.0
    segment_s: float = 0.05
    margin_db: float = 10.0
    noise_floor_m_s2: float = 0.1
    amplitude_margin_db: float = 10.0
    verdict_rule: str = "prominence"

    def __post_init__(self):
        check_real("detection.band_lo_hz", self.band_lo_hz, 0.0, 1e6, lo_open=True)
        check_real("detection.band_hi_hz", self.band_hi_hz, self.band_lo_hz, 1e6, lo_open=True)
        check_real("detection.flank_hz", self.flank_hz, 0.0, self.band_lo_hz, lo_open=True)
        check_real("detection.segment_s", self.segment_s, 0.0, 100.0, lo_open=True)
        check_real("detection.margin_db", self.margin_db, 0.0, 100.0)
        check_real("detection.noise_floor_m_s2", self.noise_floor_m_s2, 0.0, 1e6, lo_open=True)
        check_real("detection.amplitude_margin_db", self.amplitude_margin_db, 0.0, 100.0)
        check_choice("detection.verdict_rule", self.verdict_rule, VERDICT_RULES)

    @property
    def amplitude_threshold_m_s2(self) -> float:
        """Band amplitude at which the amplitude rule fires [m/s^2]:
        ``noise_floor_m_s2 * 10^(amplitude_margin_db / 20)``."""
        return self.noise_floor_m_s2 * 10.0 ** (self.amplitude_margin_db / 20.0)

    def amplitude_db(self, band_amplitude_m_s2) -> float:
        """Level of a band amplitude over the rig's floor [dB]: ``20 log10(A_band / noise_floor_m_s2)``
        (-inf for a zero amplitude)."""
        amp = float(band_amplitude_m_s2)
        return 20.0 * math.log10(amp / self.noise_floor_m_s2) if amp > 0.0 else -math.inf

    def fires(self, rule, prominence_db, band_amplitude_m_s2) -> bool:
        """Verdict of ``rule`` (one of :data:`VERDICT_RULES`) on a record with these statistics: the
        prominence rule fires at ``prominence_db >= margin_db``, the amplitude rule at
        ``amplitude_db(band_amplitude_m_s2) >= amplitude_margin_db``. :func:`detect` decides with this
        method, so a verdict recomputed from a record's stored statistics (e.g. a campaign's case
        files, :func:`rotorbearing.case.false_alarm.rates_from_statistics`) is the same.

        Examples
        --------
        >>> s = DetectionSettings()
        >>> s.fires("amplitude", 3.0, 0.32), s.fires("amplitude", 3.0, 0.31), s.fires("either", 10.0, 0.0)
        (True, False, True)
        """
        return _verdict(rule, float(prominence_db) >= self.margin_db,
                        self.amplitude_db(band_amplitude_m_s2) >= self.amplitude_margin_db)

    def describe(self, rule=None) -> str:
        """Text of ``rule`` (one of :data:`VERDICT_RULES`; default ``verdict_rule``) at its declared margin."""
        rule = self.verdict_rule if rule is None else check_choice("rule", rule, VERDICT_RULES)
        prom = f"band prominence >= {self.margin_db:g} dB"
        amp = (f"band amplitude >= {self.amplitude_margin_db:g} dB over the {self.noise_floor_m_s2:g} m/s^2 floor "
               f"({self.amplitude_threshold_m_s2:.3g} m/s^2)")
        return {"prominence": prom, "amplitude": amp, "both": f"{prom} and {amp}", "either": f"{prom} or {amp}"}[rule]


@dataclass(frozen=True)
class Detection:
    """Outcome of :func:`detect`.

    Attributes
    ----------
    detected : bool
        The verdict of ``verdict_rule`` (:class:`DetectionSettings`).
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
    band_amplitude_m_s2 : float
        ``A_band = sqrt(2 P_band B_enbw)`` [unit, m/s^2 for an acceleration].
    amplitude_db : float
        ``20 log10(A_band / noise_floor_m_s2)`` [dB re the floor].
    prominence_fired, amplitude_fired : bool
        Whether each rule reached its declared margin.
    verdict_rule : str
        The rule that made ``detected``.
    """

    detected: bool
    prominence_db: float
    peak_hz: float
    band_psd: float
    background_psd: float
    resolution_hz: float
    band_amplitude_m_s2: float = math.nan
    amplitude_db: float = math.nan
    prominence_fired: bool = False
    amplitude_fired: bool = False
    verdict_rule: str = "prominence"

    @property
    def rules_fired(self) -> tuple:
        """Names of the rules (:data:`RULES`) that fired, e.g. ``("prominence", "amplitude")``."""
        return tuple(r for r, f in zip(RULES, (self.prominence_fired, self.amplitude_fired)) if f)

    def fired(self, rule) -> bool:
        """Verdict of ``rule`` (one of :data:`VERDICT_RULES`) on this record."""
        return _verdict(rule, self.prominence_fired, self.amplitude_fired)


def _verdict(rule, prominence_fired, amplitude_fired) -> bool:
    """Verdict of ``rule`` (one of :data:`VERDICT_RULES`) from the two rules' own verdicts."""
    check_choice("rule", rule, VERDICT_RULES)
    flags = {"prominence": bool(prominence_fired), "amplitude": bool(amplitude_fired)}
    if rule in flags:
        return flags[rule]
    return all(flags.values()) if rule == "both" else any(flags.values())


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


def noise_equivalent_bandwidth_hz(fs_hz, nseg) -> float:
    """``fs sum(w^2) / (sum w)^2`` of the rule's Hann window of ``nseg`` samples at ``fs_hz`` [Hz]
    (1.5 fs / nseg for scipy's periodic Hann window)."""
    from scipy.signal import get_window

    w = get_window("hann", int(nseg))
    return float(fs_hz * np.sum(w**2) / np.sum(w) ** 2)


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
    """Apply the detection rules to a uniformly sampled record.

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
        Both rules' statistics and verdicts, ``detected`` by ``settings.verdict_rule``.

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
    amp = math.sqrt(2.0 * peak * noise_equivalent_bandwidth_hz(fs, min(nseg, x.size)))
    det = Detection(detected=False, prominence_db=float(prom), peak_hz=float(f[i]), band_psd=peak, background_psd=bg,
                    resolution_hz=float(f[1] - f[0]), band_amplitude_m_s2=float(amp),
                    amplitude_db=float(s.amplitude_db(amp)), prominence_fired=s.fires("prominence", prom, amp),
                    amplitude_fired=s.fires("amplitude", prom, amp), verdict_rule=s.verdict_rule)
    return dataclasses.replace(det, detected=det.fired(s.verdict_rule))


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
        return self.rate.at_most(max_rate)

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
        The declared rule: DetectionSettings for the verdict of :func:`detect` (its
        ``verdict_rule``; default :class:`DetectionSettings`), or a callable
        ``rule(t_s, signal) -> bool``.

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
    from rotorbearing.analysis.stats import detection_probability

    if rule is None or isinstance(rule, DetectionSettings):
        settings = DetectionSettings() if rule is None else rule
        name = f"{settings.describe()} ({settings})"

        def fires(t, x):
            return detect(t, x, settings).detected
    elif callable(rule):
        fires, name = rule, getattr(rule, "__name__", repr(rule))
    else:
        raise ParameterError(f"rule must be a DetectionSettings or a callable (t_s, signal) -> bool, got {rule!r}")
    flags = [bool(fires(np.asarray(t, dtype=float), np.asarray(x, dtype=float))) for t, x in records]
    if not flags:
        raise ParameterError("records: no reference record given")
    return FalseAlarmRate(rate=detection_probability(flags), rule=name)
