"""Friction-induced-vibration (FIV) metrics of a recorded bearing response (pure functions).

The paper reads FIV from the horizontal vibration spectrum of the bearing: peak groups
in 1.1-1.6 kHz are friction vibration, harmonics below 800 Hz are the shaft's lateral
vibration (section 3.1, Figs 3 and 10). The functions here compute the same
quantities from simulated signals:

* :func:`band_metrics` -- the friction-band peak and the lateral-region content of a
  vibration signal;
* :func:`fit_sine` -- the best fit ``mean + A sin(w t + phi)`` of a signal (the paper's
  assumption about the normal motion, fitted to what the model actually does);
* :func:`normal_force_metrics` -- mean, fluctuation and dominant frequency of a
  normal-force history;
* :func:`fiv_present` -- the presence rule (band peak against a constant-friction
  reference of the same case).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import least_squares

from rotorbearing._validation import ParameterError, check_real
from rotorbearing.analysis.bands import FRICTION_BAND_HZ, LATERAL_MAX_HZ
from rotorbearing.analysis.spectrum import amplitude_spectrum, band_peak, band_rms, dominant_frequencies

__all__ = ["FIVSettings", "band_metrics", "fit_sine", "normal_force_metrics", "fiv_present"]


@dataclass(frozen=True)
class FIVSettings:
    """Frequency bands and the presence rule.

    Parameters
    ----------
    band_lo_hz, band_hi_hz : float
        Friction band [Hz]; :data:`~rotorbearing.analysis.bands.FRICTION_BAND_HZ`, 1.1-1.6 kHz (paper, section 3.1).
    lateral_max_hz : float
        Upper edge of the lateral-vibration region [Hz]; :data:`~rotorbearing.analysis.bands.LATERAL_MAX_HZ`, 800 Hz (paper, section 3.1).
    presence_ratio : float
        FIV is present when the friction-band peak exceeds this multiple of the peak of
        the same case run with a speed-independent friction coefficient (no negative
        slope, so no friction-induced instability); 10 = 20 dB.
    presence_floor : float
        ... and exceeds this absolute floor [unit of the signal, m/s^2 for
        acceleration], so that numerical noise on two quiet runs does not count.
    """

    band_lo_hz: float = FRICTION_BAND_HZ[0]
    band_hi_hz: float = FRICTION_BAND_HZ[1]
    lateral_max_hz: float = LATERAL_MAX_HZ
    presence_ratio: float = 10.0
    presence_floor: float = 1.0

    def __post_init__(self):
        check_real("band_lo_hz", self.band_lo_hz, 0.0, lo_open=True)
        check_real("band_hi_hz", self.band_hi_hz, self.band_lo_hz, lo_open=True)
        check_real("lateral_max_hz", self.lateral_max_hz, 0.0, lo_open=True)
        check_real("presence_ratio", self.presence_ratio, 1.0)
        check_real("presence_floor", self.presence_floor, 0.0)


def band_metrics(t, x, settings=None):
    """Friction-band peak and lateral-region content of a vibration signal.

    Parameters
    ----------
    t : array_like
        Uniform sample times [s].
    x : array_like
        Vibration signal [U] (e.g. bearing acceleration [m/s^2]).
    settings : FIVSettings or None

    Returns
    -------
    dict
        ``band_peak_hz``, ``band_peak`` [U] (largest amplitude-spectrum value in the
        friction band), ``band_rms`` [U], ``lateral_rms`` [U] (content below
        ``lateral_max_hz``), ``lateral_peaks`` (three largest (f [Hz], amplitude [U])),
        ``resolution_hz``.
    """
    s = FIVSettings() if settings is None else settings
    f, a = amplitude_spectrum(t, x)
    if f[-1] < s.band_hi_hz:
        raise ParameterError(
            f"sampling rate {2 * f[-1]:g} Hz too low for the friction band up to {s.band_hi_hz:g} Hz"
        )
    fp, ap = band_peak(f, a, s.band_lo_hz, s.band_hi_hz)
    return {
        "band_peak_hz": fp,
        "band_peak": ap,
        "band_rms": band_rms(f, a, s.band_lo_hz, s.band_hi_hz),
        "lateral_rms": band_rms(f, a, 0.0, s.lateral_max_hz),
        "lateral_peaks": dominant_frequencies(f, a, n=3, fmin=0.0, fmax=s.lateral_max_hz),
        "resolution_hz": float(f[1] - f[0]),
    }


def _start_sine(t, y):
    """Start of :func:`fit_sine`: ``(w0 [rad/s], (mean, b_sin, b_cos))``.

    The window spreads a tone over the bins next to its own, so the amplitude spectrum places it
    within one bin of its largest bin above 0 Hz; of that bin and its neighbours (0 Hz left out),
    the one whose linear least-squares fit ``mean + b_sin sin(w t) + b_cos cos(w t)`` leaves the
    smallest residual is the start. The largest bin, not the largest local maximum
    (:func:`~rotorbearing.analysis.spectrum.dominant_frequencies`): a fluctuation on the first
    nonzero bin (one period in the record) or on the Nyquist bin has one neighbour only and is no
    local maximum; and a Nyquist tone shows on the last two bins with the same amplitude.
    """
    f, a = amplitude_spectrum(t, y, detrend="constant")
    k = 1 + int(np.argmax(a[1:]))
    best = None
    for j in range(max(k - 1, 1), min(k + 2, f.size)):
        w = 2.0 * np.pi * f[j]
        basis = np.c_[np.ones_like(t), np.sin(w * t), np.cos(w * t)]
        c, *_ = np.linalg.lstsq(basis, y, rcond=None)
        ss = float(np.sum((basis @ c - y) ** 2))
        if best is None or ss < best[0]:
            best = (ss, w, c)
    return best[1], best[2]


def fit_sine(t, y):
    """Least-squares fit ``y ~ mean + A sin(w t + phi)``.

    The start value of ``w`` is at the largest bin above 0 Hz of the amplitude spectrum of
    ``y`` minus its mean, or a neighbour of it (see :func:`_start_sine`; an end bin too: the
    first nonzero one or the Nyquist one); then mean, A, w and phi are refined together.

    Parameters
    ----------
    t : array_like
        Uniform sample times [s].
    y : array_like
        Signal [U].

    Returns
    -------
    dict
        ``mean`` [U], ``amplitude`` [U] (>= 0), ``omega_rad_s``, ``frequency_hz``,
        ``phase_rad``, ``r2`` (coefficient of determination: how much of the
        fluctuation the sine explains), ``rms_fluctuation`` [U].
    """
    t = np.asarray(t, dtype=float)
    y = np.asarray(y, dtype=float)
    mean0 = float(np.mean(y))
    fluct = y - mean0
    rms = float(np.sqrt(np.mean(fluct**2)))
    if rms == 0.0 or t.size < 8:
        return {"mean": mean0, "amplitude": 0.0, "omega_rad_s": 0.0, "frequency_hz": 0.0,
                "phase_rad": 0.0, "r2": 1.0, "rms_fluctuation": rms}
    w0, c = _start_sine(t, y)
    p0 = [c[0], np.hypot(c[1], c[2]), w0, np.arctan2(c[2], c[1])]

    def resid(p):
        return p[0] + p[1] * np.sin(p[2] * t + p[3]) - y

    sol = least_squares(resid, p0, x_scale=[rms, rms, max(w0, 1.0), 1.0])
    mean, amp, w, ph = sol.x
    if w < 0:  # sin(-|w| t + ph) = sin(|w| t + pi - ph)
        w, ph = -w, np.pi - ph
    if amp < 0:
        amp, ph = -amp, ph + np.pi
    ss_res = float(np.sum(resid(sol.x) ** 2))
    ss_tot = float(np.sum(fluct**2))
    return {
        "mean": float(mean),
        "amplitude": float(amp),
        "omega_rad_s": float(w),
        "frequency_hz": float(w / (2 * np.pi)),
        "phase_rad": float(np.angle(np.exp(1j * ph))),
        "r2": 1.0 - ss_res / ss_tot,
        "rms_fluctuation": rms,
    }


def normal_force_metrics(t, n):
    """Mean, fluctuation and dominant frequencies of a normal-force history.

    Parameters
    ----------
    t : array_like
        Uniform sample times [s].
    n : array_like
        Normal force [N].

    Returns
    -------
    dict
        ``mean_n``, ``std_n`` (fluctuation RMS), ``min_n``, ``max_n``,
        ``dominant_hz`` (three largest spectral peaks of the fluctuation,
        (f [Hz], amplitude [N])), ``sine_fit`` (see :func:`fit_sine`).
    """
    t = np.asarray(t, dtype=float)
    n = np.asarray(n, dtype=float)
    f, a = amplitude_spectrum(t, n, detrend="constant")
    return {
        "mean_n": float(np.mean(n)),
        "std_n": float(np.std(n)),
        "min_n": float(np.min(n)),
        "max_n": float(np.max(n)),
        "dominant_hz": dominant_frequencies(f, a, n=3, fmin=f[1]),
        "sine_fit": fit_sine(t, n),
    }


def fiv_present(band_peak_value, reference_band_peak, settings=None):
    """Presence rule: the friction-band peak against the constant-friction reference.

    Parameters
    ----------
    band_peak_value : float
        Friction-band peak of the case [U].
    reference_band_peak : float
        Friction-band peak of the same case with a speed-independent friction
        coefficient [U].
    settings : FIVSettings or None

    Returns
    -------
    (bool, str)
        Whether FIV is present, and the rule with the numbers.
    """
    s = FIVSettings() if settings is None else settings
    ref = max(float(reference_band_peak), 1e-300)
    ratio = float(band_peak_value) / ref
    present = ratio >= s.presence_ratio and band_peak_value >= s.presence_floor
    text = (f"band peak {band_peak_value:.4g} vs constant-friction reference {reference_band_peak:.4g} "
            f"(ratio {ratio:.3g}; rule: ratio >= {s.presence_ratio:g} and peak >= {s.presence_floor:g})")
    return present, text
