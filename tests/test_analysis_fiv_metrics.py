"""FIV metrics on synthetic signals whose spectra and sine parameters are known exactly."""

import numpy as np
import pytest

from rotorbearing import ParameterError
from rotorbearing.analysis.fiv_metrics import FIVSettings, band_metrics, fit_sine, fiv_present, normal_force_metrics

T = np.arange(0.0, 0.2, 1.0 / 20000.0)


def test_band_metrics_separates_friction_band_and_lateral_region():
    """A 1350 Hz tone of amplitude 3 and a 100 Hz tone of 0.5 (both on-bin at 5 Hz resolution):
    the band peak is 3 at 1350 Hz, band RMS 3/sqrt(2), lateral RMS 0.5/sqrt(2) (Parseval)."""
    x = 3.0 * np.sin(2 * np.pi * 1350 * T) + 0.5 * np.sin(2 * np.pi * 100 * T)
    m = band_metrics(T, x)
    assert m["band_peak_hz"] == pytest.approx(1350.0)
    assert m["band_peak"] == pytest.approx(3.0, rel=1e-6)
    assert m["band_rms"] == pytest.approx(3.0 / np.sqrt(2), rel=1e-3)
    assert m["lateral_rms"] == pytest.approx(0.5 / np.sqrt(2), rel=2e-3)
    assert m["lateral_peaks"][0][0] == pytest.approx(100.0)


def test_band_metrics_rejects_low_sampling():
    """A 2 kHz sampling rate cannot resolve the band up to 1.6 kHz: a clear error."""
    t = np.arange(0, 0.2, 1 / 2000.0)
    with pytest.raises(ParameterError, match="sampling rate"):
        band_metrics(t, np.sin(t))


@pytest.mark.parametrize("phase", [-2.5, 0.4, 3.0])
def test_fit_sine_recovers_parameters(phase):
    """mean + A sin(w t + phi) with 1.94 periods in the window (off-bin): recovered to 1e-8."""
    y = 5000.0 + 300.0 * np.sin(2 * np.pi * 9.7 * T + phase)
    fit = fit_sine(T, y)
    assert fit["mean"] == pytest.approx(5000.0, rel=1e-9)
    assert fit["amplitude"] == pytest.approx(300.0, rel=1e-8)
    assert fit["frequency_hz"] == pytest.approx(9.7, rel=1e-8)
    assert np.angle(np.exp(1j * (fit["phase_rad"] - phase))) == pytest.approx(0.0, abs=1e-8)
    assert fit["r2"] == pytest.approx(1.0, abs=1e-12)


def test_fit_sine_r2_measures_non_sinusoidal_fluctuation():
    """Two equal tones: a single sine explains about half the fluctuation power (r2 ~ 0.5)."""
    y = np.sin(2 * np.pi * 50 * T) + np.sin(2 * np.pi * 130 * T)
    assert fit_sine(T, y)["r2"] == pytest.approx(0.5, abs=0.02)


def test_normal_force_metrics():
    """Mean, RMS fluctuation (A/sqrt 2) and the dominant fluctuation frequency of a sine force."""
    n = 860.0 + 40.0 * np.sin(2 * np.pi * 25.0 * T)
    m = normal_force_metrics(T, n)
    assert m["mean_n"] == pytest.approx(860.0, rel=1e-9)
    assert m["std_n"] == pytest.approx(40.0 / np.sqrt(2), rel=1e-6)
    assert m["dominant_hz"][0][0] == pytest.approx(25.0)


def test_presence_rule():
    """Present only when both the 20 dB ratio and the absolute floor are exceeded."""
    s = FIVSettings()
    assert fiv_present(50.0, 1.0, s)[0]
    assert not fiv_present(5.0, 1.0, s)[0]
    assert not fiv_present(0.5, 1e-6, s)[0]


def test_presence_thresholds_are_pinned():
    """The FIV verdict's thresholds, pinned 10 % either side (source: FIVSettings' docstring and the load
    comparison report's rule: band peak at least 10x (20 dB) the constant-friction reference and at least
    1 m/s^2): ratio 11 present, 9 not (peak far above the floor); peak 1.1 present, 0.9 not (ratio 1e6)."""
    s = FIVSettings()
    assert fiv_present(110.0, 10.0, s)[0] and not fiv_present(90.0, 10.0, s)[0]
    assert fiv_present(1.1, 1.1e-6, s)[0] and not fiv_present(0.9, 0.9e-6, s)[0]


def test_friction_band_edges_are_pinned():
    """The friction band of the FIV metrics is 1100-1600 Hz (paper section 3.1; FIVSettings): with tones of
    amplitude 3 just outside (1080, 1620 Hz: 4 bins of 5 Hz away) and of 1 just inside (1110, 1590 Hz),
    the band peak is the inside tone (within 2 %: the rectangular window's leakage of the outside
    tones); lateral region below 800 Hz: a 790 Hz tone counts in the lateral RMS, an 810 Hz one does not."""
    for out_f, in_f in ((1080.0, 1110.0), (1620.0, 1590.0)):
        m = band_metrics(T, 3.0 * np.sin(2 * np.pi * out_f * T) + np.sin(2 * np.pi * in_f * T))
        assert m["band_peak_hz"] == pytest.approx(in_f) and m["band_peak"] == pytest.approx(1.0, rel=0.02)
    assert band_metrics(T, np.sin(2 * np.pi * 790.0 * T))["lateral_rms"] == pytest.approx(1 / np.sqrt(2), rel=0.01)
    assert band_metrics(T, np.sin(2 * np.pi * 810.0 * T))["lateral_rms"] < 0.01
    with pytest.raises(ParameterError, match="band_hi_hz"):
        FIVSettings(band_lo_hz=1600.0, band_hi_hz=1100.0)
