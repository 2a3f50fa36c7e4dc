"""The paper's statements about its measured horizontal spectra, judged on a measured record.

The paper describes its horizontal-acceleration spectra at 87 rpm in words (section 3.1,
Fig. 3; section 3.3, Fig. 10). :func:`judge_statements` turns each sentence into a number
and a verdict, computed the same way for any pair of records (zero load, 0.2 MPa):

S1 (Fig. 3) "small-peak groups in the range from 1.1 kHz to 1.6 kHz": the detection rule
   (:func:`rotorbearing.analysis.detection.detect`) on the record; "yes" if detected.
S2 (Fig. 3) "apparent harmonic amplitude in the range lower than 800 Hz" -- harmonics of the shaft
   speed, from which the paper infers unbalance and misalignment (section 3.1). A harmonic k of
   the shaft frequency f_r (1.45 Hz at 87 rpm) is told from a neighbouring peak only when the
   spectral resolution is a fraction of f_r, i.e. with a record of several revolutions.
   :func:`shaft_harmonic_peaks`: the spectrum of the largest whole number M of revolutions in the
   record (one Hann segment of M / f_r, so that every harmonic k f_r sits on bin k M, resolution
   f_r / M); M below ``harmonic_min_revolutions`` (3: 0.48 Hz at 87 rpm, a record of 2.07 s) is
   "not judgeable", with the record length it would need. Otherwise the prominent peaks below
   ``lateral_hi_hz`` (:func:`prominent_peaks`) are counted at a harmonic when they lie in the
   harmonic's bin (within half a bin of k f_r, k >= 1), and their share k_h / m with its Wilson
   interval is set against the share a peak placed at random would have, one bin in M
   (``chance = resolution / f_r``): "yes" when the interval lies wholly above that chance
   (the peaks sit at harmonics more often than chance), "no" when there are no prominent peaks or
   when the interval lies wholly below 1/2 (:data:`HARMONIC_SHARE_NO`: at most a minority of the
   peaks can be harmonics), "undecided" otherwise.
S3 (Fig. 10) "Fig. 10(b) [0.2 MPa] has more higher-frequency components and the bigger
   amplitude in the response region of the lateral vibration": in ``[0, lateral_hi_hz]``, over
   an ensemble of realizations per load (:func:`judge_s3`), the RMS (from the PSD) and the
   spectral centroid as means with 95 % Student-t intervals; each part "yes" when the loaded
   interval lies wholly above the zero-load one, "no" when wholly below, "undecided" when they
   overlap (:func:`rotorbearing.analysis.stats.interval_verdict`); S3 is "yes" when both parts
   are, "no" when either is, else "undecided". The RMS ratio of realizations with the same index
   (the same draw of start-up and record start under both loads) is reported as a mean with its
   interval. One record per load gives no interval: "undecided".
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from rotorbearing._validation import ParameterError, check_int, check_real
from rotorbearing.analysis.bands import LATERAL_MAX_HZ
from rotorbearing.analysis.detection import welch_psd
from rotorbearing.analysis.stats import interval_verdict, mean_interval, wilson_interval

__all__ = ["SpectrumSettings", "welch_psd", "prominent_peaks", "band_rms", "spectral_centroid_hz",
           "record_numbers", "shaft_harmonic_peaks", "judge_s3", "judge_statements", "HARMONIC_SHARE_NO",
           "mean_ci_text"]

#: S2 is "no" when the Wilson interval of the share of prominent peaks at shaft-speed harmonics lies
#: wholly below this [-]: at most a minority of the peaks below 800 Hz can be harmonics.
HARMONIC_SHARE_NO = 0.5

#: A record counts as M revolutions when it is at most this fraction short of them [-] (the sampled
#: record of M / f_r s is up to a sample shorter than M revolutions).
_REVOLUTION_SLACK = 1e-3


@dataclass(frozen=True)
class SpectrumSettings:
    """Settings of the spectral statements.

    Parameters
    ----------
    segment_s : float
        Welch segment [s]; 0.05 (20 Hz resolution, as the detection rule).
    lateral_hi_hz : float
        Upper end of the lateral-vibration region [Hz]; 800 (paper, section 3.1).
    peak_margin_db : float
        A peak is prominent at this height over the region's median PSD [dB]; 10.
    harmonic_min_revolutions : int
        S2 needs a record of at least this many shaft revolutions, in [2, 1000]; 3 (a resolution of
        a third of the shaft frequency, 0.48 Hz at 87 rpm: a harmonic and the bins either side of it
        are told apart).
    """

    segment_s: float = 0.05
    lateral_hi_hz: float = LATERAL_MAX_HZ
    peak_margin_db: float = 10.0
    harmonic_min_revolutions: int = 3

    def __post_init__(self):
        check_real("spectrum.segment_s", self.segment_s, 0.0, 100.0, lo_open=True)
        check_real("spectrum.lateral_hi_hz", self.lateral_hi_hz, 0.0, 1e6, lo_open=True)
        check_real("spectrum.peak_margin_db", self.peak_margin_db, 0.0, 100.0)
        check_int("spectrum.harmonic_min_revolutions", self.harmonic_min_revolutions, 2, 1000)


def prominent_peaks(f, p, lo_hz, hi_hz, margin_db):
    """Local maxima of ``p`` in ``[lo_hz, hi_hz]`` at least ``margin_db`` above the median of ``p`` there.

    Returns a list of (frequency [Hz], PSD) sorted by frequency.
    """
    f, p = np.asarray(f, dtype=float), np.asarray(p, dtype=float)
    sel = np.nonzero((f >= lo_hz) & (f <= hi_hz))[0]
    if sel.size < 3:
        return []
    floor = float(np.median(p[sel])) * 10.0 ** (margin_db / 10.0)
    out = []
    for i in sel:
        if 0 < i < len(p) - 1 and p[i] >= p[i - 1] and p[i] > p[i + 1] and p[i] >= floor:
            out.append((float(f[i]), float(p[i])))
    return out


def band_rms(f, p, lo_hz, hi_hz):
    """RMS in ``[lo_hz, hi_hz]`` from the PSD: sqrt(sum p df) [unit]."""
    f, p = np.asarray(f, dtype=float), np.asarray(p, dtype=float)
    sel = (f >= lo_hz) & (f <= hi_hz)
    return math.sqrt(float(np.sum(p[sel])) * float(f[1] - f[0]))


def spectral_centroid_hz(f, p, lo_hz, hi_hz):
    """Power-weighted mean frequency in ``[lo_hz, hi_hz]`` [Hz]."""
    f, p = np.asarray(f, dtype=float), np.asarray(p, dtype=float)
    sel = (f >= lo_hz) & (f <= hi_hz)
    return float(np.sum(f[sel] * p[sel]) / np.sum(p[sel])) if np.sum(p[sel]) > 0.0 else math.nan


def record_numbers(t_s, a, settings=None, detection_settings=None) -> dict:
    """The spectral numbers of one measured record (S1's detection, the lateral region's peaks, RMS, centroid).

    Parameters
    ----------
    t_s, a : array_like
        Uniform sample times [s] and the measured acceleration [m/s^2].
    settings : SpectrumSettings or None
    detection_settings : DetectionSettings or None

    Returns
    -------
    dict
        ``detected``, ``prominence_db`` [dB], ``band_peak_hz`` [Hz] (the detection rule);
        ``lateral_peaks_hz`` (prominent peaks below ``lateral_hi_hz`` in the ``segment_s`` Welch
        spectrum) [Hz], ``lateral_rms_m_s2`` [m/s^2], ``lateral_centroid_hz`` [Hz] and the
        ``resolution_hz`` of that spectrum [Hz].
    """
    from rotorbearing.analysis.detection import detect

    s = SpectrumSettings() if settings is None else settings
    det = detect(t_s, a, detection_settings)
    f, p = welch_psd(t_s, a, s.segment_s)
    peaks = prominent_peaks(f, p, f[1], s.lateral_hi_hz, s.peak_margin_db)
    return {"detected": det.detected, "prominence_db": det.prominence_db, "band_peak_hz": det.peak_hz,
            "lateral_peaks_hz": [pk[0] for pk in peaks],
            "lateral_rms_m_s2": band_rms(f, p, 0.0, s.lateral_hi_hz),
            "lateral_centroid_hz": spectral_centroid_hz(f, p, f[1], s.lateral_hi_hz),
            "resolution_hz": float(f[1] - f[0])}


def _harmonic_verdict(k, m, chance):
    """S2's verdict from k of m peaks at harmonics against the chance share (module docstring)."""
    if m == 0:
        return "no", None
    lo, hi = wilson_interval(k, m)
    if lo > chance:
        return "yes", (lo, hi)
    return ("no" if hi < HARMONIC_SHARE_NO else "undecided"), (lo, hi)


def shaft_harmonic_peaks(t_s, a, shaft_hz, settings=None) -> dict:
    """S2 on one measured record: are the prominent peaks below ``lateral_hi_hz`` shaft-speed harmonics?

    Parameters
    ----------
    t_s, a : array_like
        Uniform sample times [s] and the measured acceleration [m/s^2].
    shaft_hz : float
        Shaft rotation frequency f_r [Hz] (n / 60; 1.45 Hz at 87 rpm).
    settings : SpectrumSettings or None

    Returns
    -------
    dict
        ``shaft_hz``, ``record_s`` [s], ``revolutions`` (record_s f_r), ``required_record_s``
        (``harmonic_min_revolutions`` / f_r [s]), ``segment_revolutions`` (M), ``verdict`` ("yes",
        "no", "undecided" or "not judgeable"); when judgeable also ``resolution_hz`` (f_r / M [Hz]),
        ``peaks_hz`` (the prominent peaks [Hz]), ``harmonic_peaks`` ([order k, frequency [Hz]] of those
        at a harmonic), ``share`` (k_h / m), ``share_ci95`` (Wilson; None without peaks) and
        ``chance_share`` (resolution / f_r).

    Notes
    -----
    With one Hann segment of exactly M revolutions, the bins are ``j f_r / M``: harmonic k is bin
    ``k M``, and a spectral line there has its local maximum in that bin. A peak at frequency f
    counts as harmonic ``k = round(f / f_r) >= 1`` when ``|f - k f_r| <= df / 2``; a peak placed
    at random lands in a harmonic's bin with probability ``df / f_r = 1 / M``.
    """
    s = SpectrumSettings() if settings is None else settings
    check_real("shaft_hz", shaft_hz, 0.0, 1e3, lo_open=True)
    t = np.asarray(t_s, dtype=float)
    if t.ndim != 1 or t.size < 4:
        raise ParameterError(f"t_s must be a 1-D record of at least 4 samples, got shape {t.shape}")
    dt = float(t[1] - t[0])
    record_s = t.size * dt
    revs = record_s * shaft_hz
    m_rev = int(math.floor(revs * (1.0 + _REVOLUTION_SLACK)))
    out = {"shaft_hz": float(shaft_hz), "record_s": record_s, "revolutions": revs,
           "required_record_s": s.harmonic_min_revolutions / shaft_hz, "segment_revolutions": m_rev}
    if m_rev < s.harmonic_min_revolutions:
        return {**out, "verdict": "not judgeable"}
    f, p = welch_psd(t, a, m_rev / shaft_hz)
    df = float(f[1] - f[0])
    peaks = [fp for fp, _ in prominent_peaks(f, p, f[1], s.lateral_hi_hz, s.peak_margin_db)]
    harmonic = [[int(round(fp / shaft_hz)), fp] for fp in peaks
                if round(fp / shaft_hz) >= 1 and abs(fp - round(fp / shaft_hz) * shaft_hz) <= 0.5 * df]
    chance = min(1.0, df / shaft_hz)
    verdict, ci = _harmonic_verdict(len(harmonic), len(peaks), chance)
    return {**out, "verdict": verdict, "resolution_hz": df, "peaks_hz": peaks, "harmonic_peaks": harmonic,
            "share": len(harmonic) / len(peaks) if peaks else None, "share_ci95": None if ci is None else list(ci),
            "chance_share": chance}


def judge_s3(numbers, light="zero-load", loaded="0.2mpa") -> dict:
    """S3 over ensembles: more higher-frequency content and a bigger amplitude below 800 Hz under load?

    Parameters
    ----------
    numbers : dict
        Load case -> list of :func:`record_numbers` dicts, one per realization (realization i of each
        load the same draw, for the paired RMS ratio).
    light, loaded : str
        The two load cases compared.

    Returns
    -------
    dict
        ``per_load`` -> load -> ``{"lateral_rms_m_s2", "lateral_centroid_hz"}`` (each
        :meth:`MeanInterval.to_dict <rotorbearing.analysis.stats.MeanInterval.to_dict>`: ``mean``,
        ``ci95``, ``std``, ``n``); ``rms_ratio`` (the loaded / light RMS of realizations with the
        same index, mean and interval); ``parts`` -> ``{"amplitude", "frequency"}`` verdicts
        (:func:`~rotorbearing.analysis.stats.interval_verdict`); ``verdict``: "yes" when both parts
        are, "no" when either is, else "undecided".
    """
    for load in (light, loaded):
        if not numbers.get(load):
            raise ParameterError(f"judge_s3: no realization of load case {load!r} (got {sorted(numbers)})")
    per_load = {load: {k: mean_interval([d[k] for d in numbers[load]]).to_dict()
                       for k in ("lateral_rms_m_s2", "lateral_centroid_hz")} for load in (light, loaded)}
    pairs = [(a["lateral_rms_m_s2"], b["lateral_rms_m_s2"]) for a, b in zip(numbers[loaded], numbers[light])]
    ratio = mean_interval([x / y if y > 0.0 else math.nan for x, y in pairs]).to_dict()
    parts = {part: interval_verdict(per_load[loaded][key]["ci95"], per_load[light][key]["ci95"])
             for part, key in (("amplitude", "lateral_rms_m_s2"), ("frequency", "lateral_centroid_hz"))}
    v = set(parts.values())
    verdict = "no" if "no" in v else ("yes" if v == {"yes"} else "undecided")
    return {"per_load": per_load, "rms_ratio": ratio, "parts": parts, "verdict": verdict}


#: The paper's words of each statement (sections 3.1 and 3.3).
PAPER = {"S1": "small-peak groups in 1.1-1.6 kHz at 87 rpm (Fig. 3)",
         "S2": "apparent harmonics (of the shaft speed) below 800 Hz (Fig. 3)",
         "S3": "0.2 MPa: more higher-frequency components and bigger amplitude below 800 Hz (Fig. 10(b) vs 10(a))"}

#: How each statement is decided (module docstring).
CRITERION = {
    "S1": "yes if the detection rule fires on the record",
    "S2": ("yes if the share of prominent peaks below 800 Hz that sit in a shaft-harmonic bin has a Wilson "
           "interval wholly above the chance share 1/M (M revolutions in the record); no if there is no "
           "prominent peak or the interval lies wholly below 1/2; not judgeable below 3 revolutions"),
    "S3": ("yes if the 0.2 MPa interval of the RMS below 800 Hz and that of its spectral centroid both lie "
           "wholly above the zero-load ones (ensemble means, 95 % intervals); no if either lies wholly below"),
}


def _s2_measure(h) -> str:
    if h["verdict"] == "not judgeable":
        return (f"record {h['record_s']:.2f} s = {h['revolutions']:.2f} revolutions at {h['shaft_hz']:.3g} Hz: "
                f"shaft-speed harmonics need {h['required_record_s']:.2f} s (3 revolutions, resolution f_r / 3)")
    orders = ", ".join(str(k) for k, _ in h["harmonic_peaks"]) or "none"
    share = "-" if h["share"] is None else (f"{h['share']:.2f} [{h['share_ci95'][0]:.2f}, "
                                            f"{h['share_ci95'][1]:.2f}]")
    return (f"{len(h['peaks_hz'])} prominent peaks below 800 Hz in {h['revolutions']:.2f} revolutions "
            f"(resolution {h['resolution_hz']:.3f} Hz = f_r / {h['segment_revolutions']}); "
            f"{len(h['harmonic_peaks'])} in a harmonic's bin (orders {orders}): share {share} against chance "
            f"{h['chance_share']:.2f}")


def mean_ci_text(d, fmt="{:.3g}", scale=1.0) -> str:
    """``"mean [lo, hi]"`` of a :meth:`MeanInterval.to_dict <rotorbearing.analysis.stats.MeanInterval.to_dict>`
    entry (the mean alone without an interval), each number times ``scale`` (a unit change) through ``fmt``."""
    ci = d.get("ci95")
    return fmt.format(scale * d["mean"]) + ("" if ci is None else " [" + ", ".join(fmt.format(scale * x) for x in ci) + "]")


def _s3_measure(j, light, loaded) -> str:
    z, lo = j["per_load"][light], j["per_load"][loaded]
    ci = mean_ci_text
    return (f"{lo['lateral_rms_m_s2']['n']} / {z['lateral_rms_m_s2']['n']} realizations; RMS below 800 Hz "
            f"{ci(lo['lateral_rms_m_s2'], '{:.3g}')} vs {ci(z['lateral_rms_m_s2'], '{:.3g}')} m/s^2 "
            f"({j['parts']['amplitude']}), ratio {ci(j['rms_ratio'], '{:.2f}')}; centroid "
            f"{ci(lo['lateral_centroid_hz'], '{:.0f}')} vs {ci(z['lateral_centroid_hz'], '{:.0f}')} Hz "
            f"({j['parts']['frequency']})")


def judge_statements(records, *, shaft_hz, harmonic_records=None, ensembles=None, settings=None,
                     detection_settings=None):
    """S1-S3 (module docstring) for measured records.

    Parameters
    ----------
    records : dict
        Load case (``"zero-load"``, ``"0.2mpa"``) -> (t [s], measured acceleration [m/s^2]): the
        records S1 is judged on (and S2 and S3 when nothing else is given).
    shaft_hz : float
        Shaft rotation frequency [Hz] (S2).
    harmonic_records : dict or None
        Name -> (t, a): the records S2 is judged on, one statement each (e.g. long records of
        several revolutions, ``"zero-load"``, ``"0.2mpa, G 6.3"``); default ``records``.
    ensembles : dict or None
        Load case -> list of (t, a), the realizations S3 is judged on; default one realization
        per load (``records``), which gives no interval.
    settings : SpectrumSettings or None
    detection_settings : DetectionSettings or None

    Returns
    -------
    dict
        ``per_load`` -> load -> :func:`record_numbers` of ``records``; ``harmonics`` -> name ->
        :func:`shaft_harmonic_peaks`; ``s3`` -> :func:`judge_s3` (None unless both loads are there);
        ``statements`` -> list of ``{"id", "paper", "criterion", "measure", "verdict"}`` (S1 per
        load, S2 per harmonic record, S3 once).
    """
    s = SpectrumSettings() if settings is None else settings
    per_load = {load: record_numbers(t, a, s, detection_settings) for load, (t, a) in records.items()}
    statements = [{"id": f"S1 {load}", "paper": PAPER["S1"], "criterion": CRITERION["S1"],
                   "measure": f"band prominence {d['prominence_db']:.1f} dB at {d['band_peak_hz']:.0f} Hz",
                   "verdict": "yes" if d["detected"] else "no"} for load, d in per_load.items()]
    harmonics = {name: shaft_harmonic_peaks(t, a, shaft_hz, s)
                 for name, (t, a) in (records if harmonic_records is None else harmonic_records).items()}
    statements += [{"id": f"S2 {name}", "paper": PAPER["S2"], "criterion": CRITERION["S2"], "measure": _s2_measure(h),
                    "verdict": h["verdict"]} for name, h in harmonics.items()]
    light, loaded = "zero-load", "0.2mpa"
    ens = {load: [records[load]] for load in records} if ensembles is None else ensembles
    s3 = None
    if ens.get(light) and ens.get(loaded):
        nums = {load: [record_numbers(t, a, s, detection_settings) for t, a in ens[load]] for load in (light, loaded)}
        s3 = judge_s3(nums, light, loaded)
        statements.append({"id": "S3", "paper": PAPER["S3"], "criterion": CRITERION["S3"],
                           "measure": _s3_measure(s3, light, loaded), "verdict": s3["verdict"]})
    return {"per_load": per_load, "harmonics": harmonics, "s3": s3, "statements": statements}
