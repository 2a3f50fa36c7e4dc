"""Amplitude spectra, peak and band read-outs, and the spectrum plot.

Expected values are closed forms: a sine of amplitude A on a frequency bin shows a peak
of height A after the coherent-gain correction, its RMS is A / sqrt(2), and the steady
amplitude of x'' + c x' + x = cos(w t) is 1 / sqrt((1 - w^2)^2 + (c w)^2).
"""

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from rotorbearing import ParameterError
from rotorbearing.analysis.spectrum import (
    amplitude_spectrum,
    band_peak,
    band_rms,
    dominant_frequencies,
    equivalent_noise_bandwidth_bins,
)

try:
    from tests.systems import forced_linear, forced_linear_amplitude
except ImportError:  # tests/ is not a package: pytest puts tests/ itself on sys.path
    from systems import forced_linear, forced_linear_amplitude

FS = 1000.0


def _sine(f_hz=50.0, amp=1.0, n=1000, fs=FS, phase=0.3):
    t = np.arange(n) / fs
    return t, amp * np.sin(2.0 * np.pi * f_hz * t + phase)


@pytest.mark.parametrize("window", ["hann", "boxcar", "flattop", "hamming"])
def test_unit_sine_peak_is_one(window):
    """Unit sine at 50 Hz, 1 kHz sampling, 1 s record (50 Hz on a bin): peak 1 +- 0.01 at 50 Hz +- 1 bin."""
    t, x = _sine()
    f, a = amplitude_spectrum(t, x, window=window)
    i = int(np.argmax(a))
    assert abs(f[i] - 50.0) <= (f[1] - f[0])
    assert a[i] == pytest.approx(1.0, abs=0.01)


def test_flattop_off_bin_amplitude():
    """Off-bin tone (50.5 Hz, half a bin off): the flat-top window's scalloping loss is < 0.2 %
    (its passband is flat to ~0.01 dB), while Hann loses ~15 % (1.42 dB, Harris 1978)."""
    t, x = _sine(50.5, 2.0)
    _, a_ft = amplitude_spectrum(t, x, window="flattop")
    _, a_hann = amplitude_spectrum(t, x, window="hann")
    assert a_ft.max() == pytest.approx(2.0, rel=2e-3)
    assert a_hann.max() / 2.0 == pytest.approx(10 ** (-1.42 / 20), abs=0.01)


def test_band_peak_and_dominant_frequencies():
    """Tones of 1.0 at 50 Hz, 0.3 at 120 Hz, 0.1 at 310 Hz (all on bins): found in amplitude order."""
    t = np.arange(2000) / FS
    x = np.sin(2 * np.pi * 50 * t) + 0.3 * np.sin(2 * np.pi * 120 * t + 1.0) + 0.1 * np.cos(2 * np.pi * 310 * t)
    f, a = amplitude_spectrum(t, x)
    peaks = dominant_frequencies(f, a, n=3)
    assert [p[0] for p in peaks] == pytest.approx([50.0, 120.0, 310.0], abs=0.5)
    assert [p[1] for p in peaks] == pytest.approx([1.0, 0.3, 0.1], abs=0.005)
    fp, ap = band_peak(f, a, 100.0, 400.0)
    assert fp == pytest.approx(120.0, abs=0.5) and ap == pytest.approx(0.3, abs=0.003)
    only = dominant_frequencies(f, a, n=5, fmin=200.0, fmax=400.0)
    assert only[0][0] == pytest.approx(310.0, abs=0.5)
    assert all(200.0 <= p[0] <= 400.0 for p in only)


@pytest.mark.parametrize("window", ["hann", "boxcar", "flattop"])
def test_band_rms_of_sine(window):
    """RMS of a sine of amplitude 2 is sqrt(2) = 1.41421; the window's ENBW corrects the leakage."""
    t, x = _sine(80.0, 2.0, n=4000)
    f, a = amplitude_spectrum(t, x, window=window)
    assert band_rms(f, a, 60.0, 100.0, window=window) == pytest.approx(np.sqrt(2.0), rel=2e-3)
    assert band_rms(f, a, 200.0, 400.0, window=window) < 1e-3


def test_enbw_values():
    """Equivalent noise bandwidth: 1 (rectangular), 1.5 (Hann), 3.77 (flat-top), Harris (1978)."""
    assert equivalent_noise_bandwidth_bins("boxcar") == pytest.approx(1.0)
    assert equivalent_noise_bandwidth_bins("hann") == pytest.approx(1.5, rel=1e-3)
    assert equivalent_noise_bandwidth_bins("flattop") == pytest.approx(3.77, rel=0.01)


def test_nonuniform_sampling_raises():
    """A jittered time vector is not a uniform grid: ParameterError, not a silent wrong spectrum."""
    t, x = _sine()
    t_bad = t.copy()
    t_bad[500] += 0.3 / FS
    with pytest.raises(ParameterError, match="not uniformly sampled"):
        amplitude_spectrum(t_bad, x)
    with pytest.raises(ParameterError, match="strictly increasing"):
        amplitude_spectrum(t[::-1], x)
    with pytest.raises(ParameterError, match="shape"):
        amplitude_spectrum(t, x[:-1])
    with pytest.raises(ParameterError, match="no frequency bin"):
        band_peak(*amplitude_spectrum(t, x), 600.0, 700.0)


def test_detrend_removes_ramp():
    """A ramp of slope 5 [U/s] under a unit sine: with linear detrending the 50 Hz peak is still 1 +- 0.01
    and the low-frequency leakage of the ramp is gone (below 1e-3 away from DC)."""
    t, x = _sine()
    f, a = amplitude_spectrum(t, x + 5.0 * t)
    assert a.max() == pytest.approx(1.0, abs=0.01)
    assert np.max(a[(f > 5) & (f < 40)]) < 1e-3


def test_forced_oscillator_steady_amplitude():
    """x'' + 0.2 x' + x = cos(1.3 t): steady amplitude 1 / sqrt((1 - 1.3^2)^2 + (0.2*1.3)^2) = 1.3572.
    The record (64 forcing periods after a 50-period transient, decay e^{-24}) puts the forcing on a bin."""
    rhs, _ = forced_linear(0.2, 1.3, 1.0)
    period = 2 * np.pi / 1.3
    t_start = 50 * period
    n_per, spp = 64, 64
    sol = solve_ivp(rhs, (0, t_start + n_per * period), [0.0, 0.0], method="DOP853", rtol=1e-10, atol=1e-12,
                    dense_output=True)
    t = t_start + np.arange(n_per * spp) * (period / spp)
    x = sol.sol(t)[0]
    f, a = amplitude_spectrum(t, x)
    fp, ap = band_peak(f, a, 0.1, 0.3)
    assert fp == pytest.approx(1.3 / (2 * np.pi), rel=1e-9)
    assert ap == pytest.approx(forced_linear_amplitude(0.2, 1.3), rel=1e-4)


def test_plot_spectrum_returns_figure_with_units():
    """The plot carries the caller's labels; a label without a unit is refused."""
    from rotorbearing.analysis.plot import plot_spectrum, plot_time_history

    t, x = _sine()
    f, a = amplitude_spectrum(t, x)
    fig = plot_spectrum(f, a, marks=[50.0, (50.0, 1.0)], band=(40.0, 60.0), ylabel="a [m/s^2]")
    ax = fig.axes[0]
    assert ax.get_xlabel() == "f [Hz]" and ax.get_ylabel() == "a [m/s^2]"
    assert ax.get_yscale() == "log"
    fig2 = plot_time_history(t, x)
    assert fig2.axes[0].get_xlabel() == "t [s]"
    with pytest.raises(ParameterError, match="unit"):
        plot_spectrum(f, a, ylabel="amplitude")
    import matplotlib.pyplot as plt

    plt.close(fig)
    plt.close(fig2)
