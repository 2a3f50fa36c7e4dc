"""The paper's statements about its measured horizontal spectra, judged on a measured record.

The paper describes its horizontal-acceleration spectra at 87 rpm in words (section 3.1,
Fig. 3; section 3.3, Fig. 10). :func:`judge_statements` turns each sentence into a number
and a verdict, computed the same way for any pair of records (zero load, 0.2 MPa):

S1 (Fig. 3) "small-peak groups in the range from 1.1 kHz to 1.6 kHz": the detection rule
   (:func:`rotorbearing.analysis.detection.detect`) on the record; holds if detected.
S2 (Fig. 3) "apparent harmonic amplitude in the range lower than 800 Hz": the prominent
   peaks below ``lateral_hi_hz`` (:func:`prominent_peaks`: local maxima of the Welch PSD at
   least ``peak_margin_db`` above the median PSD of that region); holds if there are at
   least two. Whether they are harmonics of the shaft speed cannot be told from a record of
   a fraction of a second: its resolution (``resolution_hz``) is coarser than the rotation
   frequency (1.45 Hz at 87 rpm), so the verdict is about peaks, and says so.
S3 (Fig. 10) "Fig. 10(b) [0.2 MPa] has more higher-frequency components and the bigger
   amplitude in the response region of the lateral vibration": in ``[0, lateral_hi_hz]`` the
   loaded record's RMS (from the PSD) is larger than the zero-load one's *and* its spectral
   centroid lies higher; both numbers are reported.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from rotorbearing._validation import check_real
from rotorbearing.analysis.bands import LATERAL_MAX_HZ
from rotorbearing.analysis.detection import welch_psd

__all__ = ["SpectrumSettings", "welch_psd", "prominent_peaks", "band_rms", "spectral_centroid_hz",
           "judge_statements"]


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
    """

    segment_s: float = 0.05
    lateral_hi_hz: float = LATERAL_MAX_HZ
    peak_margin_db: float = 10.0

    def __post_init__(self):
        check_real("spectrum.segment_s", self.segment_s, 0.0, 100.0, lo_open=True)
        check_real("spectrum.lateral_hi_hz", self.lateral_hi_hz, 0.0, 1e6, lo_open=True)
        check_real("spectrum.peak_margin_db", self.peak_margin_db, 0.0, 100.0)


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


def judge_statements(records, *, settings=None, detection_settings=None):
    """S1-S3 (module docstring) for measured records.

    Parameters
    ----------
    records : dict
        ``"zero-load"`` and ``"0.2mpa"`` -> (t [s], measured acceleration [m/s^2]).
    settings : SpectrumSettings or None
    detection_settings : DetectionSettings or None

    Returns
    -------
    dict
        ``per_load`` -> load -> numbers (detection, peaks, RMS, centroid) and ``statements`` ->
        list of {"id", "paper", "measure", "holds"} (S1 and S2 per load, S3 once).
    """
    from rotorbearing.analysis.detection import detect

    s = SpectrumSettings() if settings is None else settings
    per_load, statements = {}, []
    for load, (t, a) in records.items():
        det = detect(t, a, detection_settings)
        f, p = welch_psd(t, a, s.segment_s)
        peaks = prominent_peaks(f, p, f[1], s.lateral_hi_hz, s.peak_margin_db)
        per_load[load] = {
            "detected": det.detected, "prominence_db": det.prominence_db, "band_peak_hz": det.peak_hz,
            "lateral_peaks_hz": [pk[0] for pk in peaks],
            "lateral_rms_m_s2": band_rms(f, p, 0.0, s.lateral_hi_hz),
            "lateral_centroid_hz": spectral_centroid_hz(f, p, f[1], s.lateral_hi_hz),
            "resolution_hz": float(f[1] - f[0]),
        }
        d = per_load[load]
        statements.append({"id": f"S1 {load}", "paper": "small-peak groups in 1.1-1.6 kHz at 87 rpm (Fig. 3)",
                           "measure": f"band prominence {d['prominence_db']:.1f} dB at {d['band_peak_hz']:.0f} Hz",
                           "holds": bool(d["detected"])})
        statements.append({"id": f"S2 {load}", "paper": "apparent harmonics below 800 Hz (Fig. 3)",
                           "measure": (f"{len(peaks)} prominent peaks below {s.lateral_hi_hz:g} Hz at "
                                       f"{', '.join(f'{x:.0f}' for x in d['lateral_peaks_hz']) or '-'} Hz "
                                       f"(resolution {d['resolution_hz']:.0f} Hz: shaft-speed harmonics not "
                                       "resolvable)"),
                           "holds": len(peaks) >= 2})
    if "zero-load" in per_load and "0.2mpa" in per_load:
        z, l = per_load["zero-load"], per_load["0.2mpa"]
        ratio = l["lateral_rms_m_s2"] / z["lateral_rms_m_s2"] if z["lateral_rms_m_s2"] > 0 else math.inf
        statements.append({
            "id": "S3", "paper": "0.2 MPa: more higher-frequency components and bigger amplitude below 800 Hz "
                                 "(Fig. 10(b) vs 10(a))",
            "measure": (f"RMS below {s.lateral_hi_hz:g} Hz: 0.2 MPa / zero load = {ratio:.2f}; centroid "
                        f"{l['lateral_centroid_hz']:.0f} Hz vs {z['lateral_centroid_hz']:.0f} Hz"),
            "holds": bool(ratio > 1.0 and l["lateral_centroid_hz"] > z["lateral_centroid_hz"]),
        })
    return {"per_load": per_load, "statements": statements}
