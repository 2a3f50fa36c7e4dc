"""What a rig's accelerometer and data-acquisition system make of a simulated acceleration.

The paper reads friction-induced vibration from accelerometers on the bearing housing
(section 2.3, Fig. 2), through a data-acquisition system. :func:`measure` turns a simulated
acceleration [m/s^2] into such a record: the sensor's own noise is added, the signal passes
the acquisition's anti-alias low-pass, and it is sampled at the acquisition rate.

Model (:class:`SensorSettings`):

1. accelerometer noise: white, one-sided density ``noise_density`` [m/s^2/sqrt(Hz)] over
   the simulation's Nyquist band, i.e. standard deviation
   ``noise_density * sqrt(fs_in / 2)`` per input sample, from a seeded generator;
2. anti-alias filter, applied causally (as an acquisition card's filter, not zero-phase):
   ``filter_kind = "chebyshev2"`` (default): a Chebyshev type II low-pass, flat up to its
   passband edge ``cutoff_fraction * fs_daq`` (at most 0.5 dB down there) and at least
   ``stopband_db`` down from ``stopband_fraction * fs_daq`` on, of the least order that
   meets both (``scipy.signal.cheb2ord``; 14 at the default 20 kHz simulation rate);
   ``"butterworth"``: the Butterworth low-pass of ``filter_order`` with its -3 dB corner at
   ``cutoff_fraction * fs_daq`` (the filter of earlier versions);
3. sampling: every ``fs_in / fs_daq``-th sample of the filtered signal (the input rate must
   be an integer multiple of the acquisition rate). At ``fs_in = fs_daq`` nothing folds and
   the Chebyshev filter is not applied.

Alias rejection (:func:`alias_rejection_db`). Sampling at fs_daq folds a component at f onto
``|f - k fs_daq|``: the friction band 1.1-1.6 kHz receives what the simulation holds at
8.4-8.9 kHz (and its 400 Hz flanks 8.0-8.4 and 8.9-9.3 kHz). The 4th-order Butterworth at 4 kHz
rejected that by 58.3-71.7 dB at the 20 kHz simulation rate (the bilinear transform puts its
zeros at the 10 kHz Nyquist frequency; the analogue prototype the digital filter approaches
at higher simulation rates gives only 25.8 dB at 8.4 kHz: 30.2 dB for a 40 kHz and 26.4 dB for
a 100 kHz simulation rate), and only 11 dB at 5 kHz, which folds onto 5 kHz. The Chebyshev II default
rejects everything that folds below fs_daq / 2 by at least ``stopband_db`` = 80 dB, at any
simulation rate.

Defaults and why: a general-purpose IEPE accelerometer of 100 mV/g has a broadband
resolution of the order of 1e-4 g rms over 1 Hz-10 kHz, i.e. a noise density of about
1.5e-5 m/s^2/sqrt(Hz) (order of magnitude of catalogue values; the paper names no sensor).
The acquisition samples at 10 kHz (the paper shows spectra up to about 2 kHz; the friction
band 1.1-1.6 kHz needs more than 3.2 kHz) with the corner at 0.4 fs_daq = 4 kHz, below the
10 kHz / 2 Nyquist limit as an acquisition card's filter is.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from rotorbearing._validation import ParameterError, check_choice, check_int, check_real

__all__ = ["SensorSettings", "FILTER_KINDS", "anti_alias_sos", "alias_rejection_db", "folded_hz", "measure"]

#: Allowed ``SensorSettings.filter_kind``.
FILTER_KINDS = ("chebyshev2", "butterworth")

#: Largest loss of the Chebyshev II filter at its passband edge [dB].
PASSBAND_LOSS_DB = 0.5


@dataclass(frozen=True)
class SensorSettings:
    """Accelerometer and acquisition (see the module docstring for the defaults' reasoning).

    Parameters
    ----------
    noise_density : float
        One-sided accelerometer noise density [m/s^2/sqrt(Hz)], >= 0; 1.5e-5.
    sample_rate_hz : float
        Acquisition rate fs_daq [Hz]; 10 kHz.
    cutoff_fraction : float
        Anti-alias passband edge (Chebyshev II) or -3 dB corner (Butterworth) as a fraction of
        fs_daq, in (0, 0.5); 0.4.
    filter_order : int
        Order of the anti-alias filter, 0-12; 4 for the Butterworth. The Chebyshev II takes the
        least order meeting its design (``cheb2ord``), or ``filter_order`` when it is larger.
        0 (Chebyshev II only): the least order.
    seed : int
        Seed of the noise generator (a measured record is a pure function of its inputs).
    filter_kind : {"chebyshev2", "butterworth"}
        Anti-alias filter (module docstring); "chebyshev2".
    stopband_db : float
        Chebyshev II: least attenuation in the stopband [dB], in [20, 200]; 80.
    stopband_fraction : float
        Chebyshev II: stopband edge as a fraction of fs_daq, in (cutoff_fraction, 1); 0.5 (the
        acquisition's Nyquist frequency: nothing folds back below it unattenuated).
    """

    noise_density: float = 1.5e-5
    sample_rate_hz: float = 10000.0
    cutoff_fraction: float = 0.4
    filter_order: int = 4
    seed: int = 0
    filter_kind: str = "chebyshev2"
    stopband_db: float = 80.0
    stopband_fraction: float = 0.5

    def __post_init__(self):
        check_real("sensor.noise_density", self.noise_density, 0.0, 10.0)
        check_real("sensor.sample_rate_hz", self.sample_rate_hz, 1.0, 1e7)
        check_real("sensor.cutoff_fraction", self.cutoff_fraction, 0.0, 0.5, lo_open=True, hi_open=True)
        check_int("sensor.filter_order", self.filter_order, 0, 12)
        check_int("sensor.seed", self.seed, 0, 2**32 - 1)
        check_choice("sensor.filter_kind", self.filter_kind, FILTER_KINDS)
        check_real("sensor.stopband_db", self.stopband_db, 20.0, 200.0)
        check_real("sensor.stopband_fraction", self.stopband_fraction, self.cutoff_fraction, 1.0,
                   lo_open=True, hi_open=True)
        if self.filter_kind == "butterworth" and self.filter_order < 1:
            raise ParameterError(f"sensor.filter_order = {self.filter_order} must be >= 1 for the butterworth filter")

    @property
    def cutoff_hz(self) -> float:
        """Anti-alias corner frequency [Hz]."""
        return self.cutoff_fraction * self.sample_rate_hz


def anti_alias_sos(settings, fs_in_hz):
    """Second-order sections of the anti-alias filter of ``settings`` at the input rate ``fs_in_hz`` [Hz].

    None when no filter is applied (Chebyshev II at ``fs_in = fs_daq``, where nothing folds).

    Raises
    ------
    ParameterError
        Chebyshev II whose stopband edge ``stopband_fraction * fs_daq`` is not below the input's
        Nyquist frequency ``fs_in / 2`` (the input rate is too low for it).
    """
    from scipy.signal import butter, cheb2ord, cheby2

    s = settings
    fs_in = float(fs_in_hz)
    if s.filter_kind == "butterworth":
        return butter(s.filter_order, s.cutoff_hz, btype="low", fs=fs_in, output="sos")
    if round(fs_in / s.sample_rate_hz) <= 1:
        return None
    f_stop = s.stopband_fraction * s.sample_rate_hz
    if not f_stop < fs_in / 2.0:
        raise ParameterError(f"sensor.stopband_fraction: the stopband edge {f_stop:g} Hz must lie below the input's "
                             f"Nyquist frequency {fs_in / 2.0:g} Hz")
    order, wn = cheb2ord(s.cutoff_hz, f_stop, PASSBAND_LOSS_DB, s.stopband_db, fs=fs_in)
    if s.filter_order > order:  # a higher order than needed: the stopband from f_stop, a flatter passband
        order, wn = s.filter_order, f_stop
    return cheby2(int(order), s.stopband_db, wn, btype="low", fs=fs_in, output="sos")


def folded_hz(f_hz, fs_daq_hz):
    """Where sampling at ``fs_daq_hz`` [Hz] puts a component at ``f_hz`` [Hz]: ``|f - k fs_daq|`` in [0, fs_daq / 2]."""
    f = np.mod(np.asarray(f_hz, dtype=float), float(fs_daq_hz))
    return np.minimum(f, float(fs_daq_hz) - f)


def alias_rejection_db(settings=None, fs_in_hz=20000.0, band_hz=(1100.0, 1600.0)):
    """Least attenuation of the anti-alias filter over the frequencies that fold onto ``band_hz`` [dB].

    The band's first image ``[fs_daq - hi, fs_daq - lo]`` (8.4-8.9 kHz for the 1.1-1.6 kHz band
    at fs_daq = 10 kHz), below the input's Nyquist frequency, evaluated on 501 frequencies of
    the filter's designed response (``scipy.signal.sosfreqz``). 0 when no filter is applied.

    Parameters
    ----------
    settings : SensorSettings or None
    fs_in_hz : float
        The simulation's sample rate [Hz] (default 20 kHz, the presets').
    band_hz : (float, float)
        The band whose aliases are measured [Hz].

    Examples
    --------
    >>> round(alias_rejection_db(SensorSettings(filter_kind="butterworth")), 1)
    58.3
    >>> alias_rejection_db() >= 80.0
    True
    """
    from scipy.signal import sosfreqz

    s = SensorSettings() if settings is None else settings
    lo, hi = s.sample_rate_hz - float(band_hz[1]), s.sample_rate_hz - float(band_hz[0])
    hi = min(hi, 0.5 * float(fs_in_hz) * (1.0 - 1e-9))
    sos = anti_alias_sos(s, fs_in_hz)
    if sos is None or not lo < hi:
        return 0.0
    _, h = sosfreqz(sos, worN=np.linspace(lo, hi, 501), fs=float(fs_in_hz))
    return float(-20.0 * np.log10(np.max(np.abs(h))))


def measure(t_s, acceleration_m_s2, settings=None):
    """The acceleration as the rig's sensor and acquisition would record it.

    Parameters
    ----------
    t_s : array_like
        Uniform sample times of the simulated signal [s].
    acceleration_m_s2 : array_like
        Simulated acceleration [m/s^2], same length.
    settings : SensorSettings or None

    Returns
    -------
    t_daq : ndarray
        Acquisition sample times [s].
    a_daq : ndarray
        Recorded acceleration [m/s^2].

    Raises
    ------
    ParameterError
        Non-uniform or too short input, or an input rate that is not an integer multiple of
        the acquisition rate.

    Examples
    --------
    >>> t = np.arange(2000) / 20000.0
    >>> td, ad = measure(t, np.sin(2 * np.pi * 1350.0 * t), SensorSettings(noise_density=0.0))
    >>> len(td), float(td[1] - td[0])
    (1000, 0.0001)
    """
    from scipy.signal import sosfilt

    s = SensorSettings() if settings is None else settings
    t = np.asarray(t_s, dtype=float)
    a = np.asarray(acceleration_m_s2, dtype=float)
    if t.ndim != 1 or t.shape != a.shape or t.size < 8:
        raise ParameterError(f"t_s and acceleration_m_s2 must be 1-D of equal length >= 8, got {t.shape}, {a.shape}")
    dt = np.diff(t)
    if not np.allclose(dt, dt[0], rtol=1e-6, atol=0.0) or dt[0] <= 0.0:
        raise ParameterError("t_s must be uniformly increasing")
    fs_in = 1.0 / float(dt[0])
    ratio = fs_in / s.sample_rate_hz
    step = int(round(ratio))
    if step < 1 or abs(ratio - step) > 1e-6 * ratio:
        raise ParameterError(f"the input rate {fs_in:g} Hz must be an integer multiple of sensor.sample_rate_hz = "
                             f"{s.sample_rate_hz:g} Hz")
    rng = np.random.default_rng(s.seed)
    noisy = a + s.noise_density * math.sqrt(fs_in / 2.0) * rng.standard_normal(a.size)
    sos = anti_alias_sos(s, fs_in)
    filtered = noisy if sos is None else sosfilt(sos, noisy)
    return t[::step].copy(), filtered[::step].copy()
