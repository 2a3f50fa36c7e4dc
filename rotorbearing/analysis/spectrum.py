"""Single-sided amplitude spectra of uniformly sampled signals, and peak/band read-outs.

The amplitude scale is chosen so that a pure sine of amplitude ``A`` whose
frequency falls on a frequency bin shows a peak of height ``A`` whatever the
window: the windowed DFT is divided by the window's coherent gain ``sum(w)``
(not by ``n``) and doubled for every bin except DC and Nyquist.

Off-bin tones lose up to 15 % of their height with the Hann window (scalloping
loss, 1.42 dB) and less than 0.1 % with ``window="flattop"``; choose a record
length that is an integer number of periods, or the flat-top window, when the
peak height matters.
"""

from __future__ import annotations

import numpy as np
from scipy import signal as _signal

from rotorbearing._validation import ParameterError, check_array, check_int, check_real

__all__ = [
    "check_uniform_sampling",
    "amplitude_spectrum",
    "dominant_frequencies",
    "dominant_frequency",
    "band_peak",
    "band_rms",
    "equivalent_noise_bandwidth_bins",
]

#: Largest relative deviation of a time step from the mean step accepted as "uniform".
UNIFORM_RTOL = 1e-6


def check_uniform_sampling(t, *, rtol=UNIFORM_RTOL):
    """Return the sampling interval [s] of the strictly increasing, uniform time vector ``t``.

    Parameters
    ----------
    t : array_like, shape (n,)
        Sample times [s], ``n >= 2``.
    rtol : float
        Accepted relative deviation ``max|diff(t) - dt| / dt`` (default 1e-6,
        which tolerates the round-off of ``t = k * dt`` up to ~1e9 samples).

    Returns
    -------
    float
        Mean sampling interval ``dt`` [s].

    Raises
    ------
    ParameterError
        If ``t`` is not increasing or not uniformly sampled.
    """
    t = check_array("t", t, min_len=2)
    dts = np.diff(t)
    if np.any(dts <= 0.0):
        raise ParameterError("t must be strictly increasing")
    dt = (t[-1] - t[0]) / (t.size - 1)
    dev = float(np.max(np.abs(dts - dt)) / dt)
    if dev > rtol:
        raise ParameterError(
            f"t is not uniformly sampled: max |diff(t) - dt| / dt = {dev:.3g} > {rtol:g}; "
            "resample onto a uniform grid first (e.g. with numpy.interp or the solver's dense output)"
        )
    return float(dt)


def _window(window, n):
    try:
        return _signal.get_window(window, n, fftbins=True)
    except (ValueError, TypeError) as exc:
        raise ParameterError(f"window = {window!r} is not a window scipy.signal.get_window knows: {exc}") from exc


def equivalent_noise_bandwidth_bins(window="hann", n=4096):
    """Equivalent noise bandwidth of ``window`` in frequency bins, ``n sum(w^2) / sum(w)^2``.

    1.0 for the rectangular window, 1.5 for Hann, ~3.77 for the flat-top window.
    """
    w = _window(window, check_int("n", n, lo=2))
    return float(n * np.sum(w**2) / np.sum(w) ** 2)


def amplitude_spectrum(t, x, window="hann", detrend=True, sampling_rtol=UNIFORM_RTOL):
    """Single-sided amplitude spectrum of a uniformly sampled signal.

    Parameters
    ----------
    t : array_like, shape (n,)
        Uniform sample times [s].
    x : array_like, shape (n,)
        Signal samples [any unit U].
    window : str or tuple
        Any window :func:`scipy.signal.get_window` accepts (``"hann"``,
        ``"boxcar"``, ``"flattop"``, ``("kaiser", 8.0)`` ...).
    detrend : bool or {"linear", "constant"}
        Remove a linear trend (``True`` or ``"linear"``), the mean
        (``"constant"``) or nothing (``False``) before windowing.
    sampling_rtol : float
        Accepted relative jitter of the time step (see
        :func:`check_uniform_sampling`).

    Returns
    -------
    f_hz : ndarray, shape (n // 2 + 1,)
        Frequencies [Hz], bin width ``1 / (n dt)``.
    amplitude : ndarray, shape (n // 2 + 1,)
        Peak amplitude [U] per bin.

    Raises
    ------
    ParameterError
        If the sampling is not uniform, the arrays differ in length, contain
        NaN/inf, or the window/detrend option is unknown.

    Notes
    -----
    ``a_k = c_k |sum_j w_j x_j exp(-2 pi i j k / n)| / sum_j w_j`` with
    ``c_k = 2`` except ``c_0 = 1`` and, for even ``n``, ``c_{n/2} = 1``. A sine
    ``A sin(2 pi f0 t)`` with ``f0`` on a bin gives ``a_k = A`` at ``f_k = f0``
    for every window (coherent-gain correction).

    Examples
    --------
    >>> t = np.arange(1000) / 1000.0
    >>> f, a = amplitude_spectrum(t, np.sin(2 * np.pi * 50 * t))
    >>> round(float(f[np.argmax(a)]), 6), round(float(a.max()), 6)
    (50.0, 1.0)
    """
    dt = check_uniform_sampling(t, rtol=sampling_rtol)
    x = check_array("x", x, min_len=2)
    if x.shape != np.shape(t):
        raise ParameterError(f"x has shape {x.shape} but t has shape {np.shape(t)}")
    if detrend is True or detrend == "linear":
        x = _signal.detrend(x, type="linear")
    elif detrend == "constant":
        x = x - x.mean()
    elif detrend is not False:
        raise ParameterError(f"detrend = {detrend!r} is not one of [True, False, 'linear', 'constant']")
    n = x.size
    w = _window(window, n)
    spec = np.abs(np.fft.rfft(x * w)) / np.sum(w)
    spec[1:] *= 2.0
    if n % 2 == 0:
        spec[-1] /= 2.0
    f = np.fft.rfftfreq(n, d=dt)
    return f, spec


def _band_mask(f, f_lo, f_hi):
    f_lo = check_real("f_lo_hz", f_lo)
    f_hi = check_real("f_hi_hz", f_hi)
    if f_hi < f_lo:
        raise ParameterError(f"f_hi_hz = {f_hi:g} is below f_lo_hz = {f_lo:g}")
    mask = (f >= f_lo) & (f <= f_hi)
    if not np.any(mask):
        raise ParameterError(
            f"no frequency bin in [{f_lo:g}, {f_hi:g}] Hz (spectrum covers {f[0]:g}..{f[-1]:g} Hz)"
        )
    return mask


def _check_fa(f, a):
    f = check_array("f_hz", f, min_len=2)
    a = check_array("amplitude", a, min_len=2)
    if f.shape != a.shape:
        raise ParameterError(f"amplitude has shape {a.shape} but f_hz has shape {f.shape}")
    return f, a


def dominant_frequencies(f, a, n=3, fmin=None, fmax=None, min_separation_hz=None):
    """The ``n`` largest distinct peaks of a spectrum, largest first.

    Parameters
    ----------
    f : array_like
        Frequencies [Hz] (increasing).
    a : array_like
        Amplitudes [U].
    n : int
        Number of peaks wanted (fewer are returned if the band holds fewer).
    fmin, fmax : float or None
        Search band [Hz]; ``None`` = the whole spectrum.
    min_separation_hz : float or None
        Peaks closer than this [Hz] count as one (the higher wins); default
        two bins, which merges the two halves of a window's main lobe.

    Returns
    -------
    list of (float, float)
        ``(f_peak_hz, amplitude)`` pairs, sorted by decreasing amplitude.

    Notes
    -----
    Peaks are local maxima found by :func:`scipy.signal.find_peaks`; a maximum
    sitting on the first or last bin of the band is not a peak.
    """
    f, a = _check_fa(f, a)
    n = check_int("n", n, lo=1)
    lo = f[0] if fmin is None else fmin
    hi = f[-1] if fmax is None else fmax
    mask = _band_mask(f, lo, hi)
    fb, ab = f[mask], a[mask]
    df = float(np.median(np.diff(f)))
    sep = 2.0 * df if min_separation_hz is None else check_real("min_separation_hz", min_separation_hz, lo=0.0)
    distance = max(1, int(round(sep / df)))
    idx, _ = _signal.find_peaks(ab, distance=distance)
    idx = idx[np.argsort(ab[idx])[::-1]][:n]
    return [(float(fb[i]), float(ab[i])) for i in idx]


def dominant_frequency(t, x, *, detrend=True):
    """Frequency [Hz] of the largest spectral peak of a sampled signal above DC, or None.

    Parameters
    ----------
    t, x : array_like
        Uniform sample times [s] and signal.
    detrend : bool or {"linear", "constant"}
        As in :func:`amplitude_spectrum`.
    """
    f, a = amplitude_spectrum(t, x, detrend=detrend)
    peaks = dominant_frequencies(f, a, n=1, fmin=f[1])
    return float(peaks[0][0]) if peaks else None


def band_peak(f, a, f_lo, f_hi):
    """Largest amplitude in the closed band ``[f_lo, f_hi]`` [Hz] and its frequency.

    Returns
    -------
    (float, float)
        ``(f_peak_hz, a_peak)``.
    """
    f, a = _check_fa(f, a)
    mask = _band_mask(f, f_lo, f_hi)
    i = int(np.argmax(np.where(mask, a, -np.inf)))
    return float(f[i]), float(a[i])


def band_rms(f, a, f_lo, f_hi, window="hann"):
    """RMS [U] of the signal content in the band ``[f_lo, f_hi]`` [Hz].

    Parameters
    ----------
    f, a : array_like
        A spectrum from :func:`amplitude_spectrum`.
    f_lo, f_hi : float
        Band edges [Hz], inclusive.
    window : str or tuple
        The window that produced ``a``; its equivalent noise bandwidth (in
        bins) corrects for the leakage of each tone into neighbouring bins.

    Returns
    -------
    float

    Notes
    -----
    ``rms^2 = (sum_k a_k^2 / 2) / ENBW`` over the band, with ``a_k^2`` instead of
    ``a_k^2 / 2`` for the DC bin (Parseval for a windowed DFT; the Nyquist bin,
    which cannot be told from ``f`` alone, is treated like the others).
    A sine of amplitude ``A`` well inside the band gives ``A / sqrt(2)``; a tone
    within a main-lobe half-width of a band edge is partly counted.
    """
    f, a = _check_fa(f, a)
    mask = _band_mask(f, f_lo, f_hi)
    enbw = equivalent_noise_bandwidth_bins(window, max(2, 2 * (f.size - 1)))
    power = a**2 / 2.0
    if f[0] == 0.0:
        power[0] = a[0] ** 2
    return float(np.sqrt(np.sum(power[mask]) / enbw))
