"""Tests of rotorbearing.analysis.fiv_metrics written for mutants that the suite let survive.

Expected values: the presence rule as documented (FIVSettings: ratio at least 10 = 20 dB, any
presence_ratio >= 1 allowed, the ratio a real quotient), the settings' documented ranges (band edges
> 0), the sampling theorem (a record sampled at 3200 Hz resolves up to its 1600 Hz Nyquist frequency,
the band's upper edge), Parseval for tones (the lateral RMS of a tone of amplitude A is A / sqrt(2)
wherever it lies in 0-800 Hz, the lateral region starting at 0 Hz) and a constant signal having no
fluctuation.
"""

from __future__ import annotations

import numpy as np
import pytest

from rotorbearing._validation import ParameterError
from rotorbearing.analysis.fiv_metrics import FIVSettings, band_metrics, fit_sine, fiv_present, normal_force_metrics


def test_presence_ratio_just_above_and_below_20_db():
    s = FIVSettings()
    assert fiv_present(105.0, 10.0, s)[0]  # ratio 10.5: 20.4 dB
    assert not fiv_present(95.0, 10.0, s)[0]  # ratio 9.5: 19.6 dB


def test_presence_ratio_is_a_real_quotient():
    """With presence_ratio 2.5 a peak 2.7 times the reference is present (a floor division would give 2)."""
    s = FIVSettings(presence_ratio=2.5)
    present, text = fiv_present(27.0, 10.0, s)
    assert present and "ratio 2.7;" in text
    assert not fiv_present(23.0, 10.0, s)[0]


def test_band_lower_edge_range():
    assert FIVSettings(band_lo_hz=0.5).band_lo_hz == 0.5
    for bad in (0.0, -0.5):
        with pytest.raises(ParameterError, match="band_lo_hz"):
            FIVSettings(band_lo_hz=bad)
    with pytest.raises(ParameterError, match="band_hi_hz"):  # an empty band (hi = lo)
        FIVSettings(band_lo_hz=1100.0, band_hi_hz=1100.0)
    assert FIVSettings(presence_floor=0.0).presence_floor == 0.0
    with pytest.raises(ParameterError, match="presence_floor"):
        FIVSettings(presence_floor=-0.5)


def test_nyquist_at_the_band_edge_is_enough():
    """fs = 3200 Hz, an even number of samples: the spectrum's last bin is 1600 Hz = band_hi_hz, so the band
    is resolved (a 1500 Hz tone of amplitude 2 found, within 2 %: the Hann window on an exact bin); 3190 Hz
    (Nyquist 1595 Hz) is refused."""
    t = np.arange(6400) / 3200.0
    m = band_metrics(t, 2.0 * np.sin(2 * np.pi * 1500.0 * t))
    assert m["band_peak_hz"] == pytest.approx(1500.0) and m["band_peak"] == pytest.approx(2.0, rel=0.02)
    t2 = np.arange(6380) / 3190.0
    with pytest.raises(ParameterError, match="sampling rate 3190 Hz too low"):
        band_metrics(t2, np.sin(2 * np.pi * 1500.0 * t2))


def test_lateral_region_starts_at_zero_hz():
    """A 0.5 Hz tone (5 periods in 10 s) counts in the lateral RMS like a 300 Hz tone: A / sqrt(2) (2 %)."""
    t = np.arange(32000) / 3200.0
    for f0 in (0.5, 300.0):
        m = band_metrics(t, 2.0 * np.sin(2 * np.pi * f0 * t))
        assert m["lateral_rms"] == pytest.approx(np.sqrt(2.0), rel=0.02)


def test_constant_normal_force_has_no_fluctuation():
    """A steady normal force: its mean, no sine (amplitude 0), nothing to explain (r2 = 1), no fluctuation."""
    t = np.arange(200) / 1000.0
    fit = fit_sine(t, np.full(200, 5000.0))
    assert fit["mean"] == 5000.0 and fit["amplitude"] == 0.0 and fit["rms_fluctuation"] == 0.0
    assert fit["r2"] == 1.0  # the mean describes it completely: nothing is left unexplained
    m = normal_force_metrics(t, np.full(200, 5000.0))
    assert m["mean_n"] == 5000.0 and m["std_n"] == 0.0 and m["sine_fit"]["amplitude"] == 0.0


def test_normal_force_fluctuation_on_the_second_bin_is_found():
    """A normal force 5000 + 100 sin(2 pi 2 t + 0.3) N over 1 s at 1 kHz: the fluctuation lies on the second
    nonzero bin (2 Hz; 1 Hz resolution); its dominant frequency is 2 Hz with amplitude 100 N (the Hann
    amplitude spectrum of a tone on a bin, 1e-6) and the sine fit recovers it."""
    t = np.arange(1000) / 1000.0
    m = normal_force_metrics(t, 5000.0 + 100.0 * np.sin(2 * np.pi * 2.0 * t + 0.3))
    (f0, a0), *_ = m["dominant_hz"]
    assert f0 == pytest.approx(2.0) and a0 == pytest.approx(100.0, rel=1e-6)
    assert m["sine_fit"]["frequency_hz"] == pytest.approx(2.0, rel=1e-9)
    assert m["sine_fit"]["amplitude"] == pytest.approx(100.0, rel=1e-9)


@pytest.mark.parametrize("flip_a, flip_w", [(True, False), (False, True), (True, True)])
def test_sine_fit_normalises_signs_without_changing_the_curve(monkeypatch, flip_a, flip_w):
    """fit_sine documents amplitude >= 0 (and reports a frequency >= 0). Least squares may end at a negative
    amplitude or frequency; here it is made to (the optimum rewritten as the same curve with -A and/or -w: -A sin(x) =
    A sin(x + pi), sin(-w t + p) = sin(w t + pi - p)), the reported parameters must still give the data's
    curve m + A sin(2 pi f t + phi) (1e-9 of the amplitude) with A, f > 0."""
    import rotorbearing.analysis.fiv_metrics as fiv

    real = fiv.least_squares

    def flipped(fun, x0, **kw):
        sol = real(fun, x0, **kw)
        m, a, w, p = sol.x
        if flip_w:  # sin(w t + p) = sin(-w t + pi - p)
            w, p = -w, np.pi - p
        if flip_a:  # A sin(x) = -A sin(x + pi)
            a, p = -a, p + np.pi
        sol.x = np.array([m, a, w, p])
        return sol

    monkeypatch.setattr(fiv, "least_squares", flipped)
    t = np.arange(500) / 1000.0
    y = 3.0 + 0.5 * np.sin(2 * np.pi * 37.0 * t - 1.1)  # |A| < 1: the sign test is amp < 0, not amp < -1
    fit = fit_sine(t, y)
    assert fit["amplitude"] > 0 and fit["frequency_hz"] > 0
    curve = fit["mean"] + fit["amplitude"] * np.sin(2 * np.pi * fit["frequency_hz"] * t + fit["phase_rad"])
    np.testing.assert_allclose(curve, y, rtol=0, atol=2e-9)


def test_normal_force_dominant_frequencies_are_the_three_largest():
    """normal_force_metrics documents the three largest spectral peaks of the fluctuation: with four tones of
    100, 80, 60 and 40 N (at 20, 50, 120 and 200 Hz, 1 s at 1 kHz, on bins) they are the first three, in order."""
    t = np.arange(1000) / 1000.0
    n = 5000.0 + sum(a * np.sin(2 * np.pi * f * t) for a, f in ((100.0, 20.0), (80.0, 50.0), (60.0, 120.0),
                                                                 (40.0, 200.0)))
    dom = normal_force_metrics(t, n)["dominant_hz"]
    assert [round(f) for f, _ in dom] == [20, 50, 120]
    np.testing.assert_allclose([a for _, a in dom], [100.0, 80.0, 60.0], rtol=1e-6)


def test_lateral_peaks_are_the_three_largest():
    """band_metrics documents the three largest lateral peaks: four tones of 4, 3, 2, 1 at 100, 250, 400 and
    600 Hz (on bins) give the first three, in order (2 %: the Hann window on a bin)."""
    t = np.arange(6400) / 3200.0
    x = sum(a * np.sin(2 * np.pi * f * t) for a, f in ((4.0, 100.0), (3.0, 250.0), (2.0, 400.0), (1.0, 600.0)))
    peaks = band_metrics(t, x)["lateral_peaks"]
    assert [round(f) for f, _ in peaks] == [100, 250, 400]
    np.testing.assert_allclose([a for _, a in peaks], [4.0, 3.0, 2.0], rtol=0.02)


def test_sine_fit_of_a_ramp_starts_from_the_lowest_bin():
    """A load ramp has no spectral peak (its spectrum falls from the lowest bin): the fit then starts from
    the largest bin, here the lowest one, and least squares can only improve on that start, so its r2 is at
    least that of the linear least-squares sine at 1 / T (computed here with numpy)."""
    t = np.arange(1000) / 1000.0
    y = 5000.0 + 100.0 * t
    w = 2 * np.pi / 1.0
    basis = np.c_[np.ones_like(t), np.sin(w * t), np.cos(w * t)]
    c, *_ = np.linalg.lstsq(basis, y, rcond=None)
    r2_start = 1.0 - np.sum((basis @ c - y) ** 2) / np.sum((y - y.mean()) ** 2)
    fit = fit_sine(t, y)
    assert np.isfinite(fit["r2"]) and fit["r2"] >= r2_start - 1e-12


@pytest.mark.parametrize("f_hz, phase_rad", [(1.0, 0.3), (500.0, np.pi / 2)])
def test_sine_fit_of_a_fluctuation_on_an_end_bin(f_hz, phase_rad):
    """A fluctuation on the first nonzero bin (exactly one period in the record: 1 Hz over 1 s) or on the
    last one (500 Hz, the Nyquist frequency of 1 kHz sampling) is the record's largest spectral component,
    though no local maximum (one neighbour only): the fit must start from it. Expected values are the
    record's own: 5000 + 100 sin(2 pi f t + phi) N gives mean 5000 N, frequency f, amplitude 100 N (at
    Nyquist only 100 |sin phi| is observable; phi = pi / 2 makes it 100) and r2 = 1. Before the fix the
    start was a round-off peak elsewhere (423 Hz for the 1 Hz record) and the fit returned amplitude ~1e-13,
    r2 = 0."""
    t = np.arange(1000) / 1000.0
    fit = fit_sine(t, 5000.0 + 100.0 * np.sin(2 * np.pi * f_hz * t + phase_rad))
    assert fit["frequency_hz"] == pytest.approx(f_hz, rel=1e-9)
    # the observable amplitude: A |sin phi| at Nyquist (sin(pi n + phi) = (-1)^n sin phi), A elsewhere
    observable = abs(np.sin(fit["phase_rad"])) if f_hz == 500.0 else 1.0
    assert fit["amplitude"] * observable == pytest.approx(100.0, rel=1e-9)
    assert fit["mean"] == pytest.approx(5000.0, rel=1e-12)
    assert fit["r2"] == pytest.approx(1.0, abs=1e-12)


def test_fiv_settings_are_frozen():
    """FIVSettings is a frozen parameter record (the project's rule for parameters): assigning a field
    after construction raises dataclasses.FrozenInstanceError and leaves the 10 (20 dB) ratio."""
    import dataclasses

    s = FIVSettings()
    with pytest.raises(dataclasses.FrozenInstanceError):
        s.presence_ratio = 5.0
    assert s.presence_ratio == 10.0


def test_sine_fit_of_a_slow_fluctuation_reports_a_positive_frequency():
    """A fluctuation slower than 1 rad/s, 2 + 0.5 sin(2 pi 0.1 t + 0.4) over 20 s at 50 Hz (0.628 rad/s, on
    the second bin): the fit reports the record's own frequency 0.1 Hz (> 0, as documented), amplitude 0.5
    and phase 0.4 rad."""
    t = np.arange(1000) / 50.0
    fit = fit_sine(t, 2.0 + 0.5 * np.sin(2 * np.pi * 0.1 * t + 0.4))
    assert fit["frequency_hz"] == pytest.approx(0.1, rel=1e-9)
    assert fit["amplitude"] == pytest.approx(0.5, rel=1e-9)
    assert fit["phase_rad"] == pytest.approx(0.4, abs=1e-8)


@pytest.mark.parametrize("rewrite", ["negative_slow_w", "phase_plus_256_pi"])
def test_sine_fit_reports_the_same_curve_from_an_equivalent_optimum(monkeypatch, rewrite):
    """Least squares may end at any of the equivalent parameter sets of one curve; here it is made to (the
    optimum of 2 + 0.5 sin(2 pi 0.1 t + 0.4) rewritten as sin(-w t + pi - p) with |w| = 0.628 < 1 rad/s, or
    with p + 256 pi). fit_sine must still report f = 0.1 Hz > 0, A = 0.5, the phase wrapped to (-pi, pi]
    (0.4 rad) and so the record's curve (1e-9)."""
    import rotorbearing.analysis.fiv_metrics as fiv

    real = fiv.least_squares

    def rewritten(fun, x0, **kw):
        sol = real(fun, x0, **kw)
        m, a, w, p = sol.x
        if rewrite == "negative_slow_w":
            w, p = -w, np.pi - p
        else:
            p = p + 256 * np.pi
        sol.x = np.array([m, a, w, p])
        return sol

    monkeypatch.setattr(fiv, "least_squares", rewritten)
    t = np.arange(1000) / 50.0
    y = 2.0 + 0.5 * np.sin(2 * np.pi * 0.1 * t + 0.4)
    fit = fit_sine(t, y)
    assert fit["frequency_hz"] == pytest.approx(0.1, rel=1e-9)
    assert fit["amplitude"] == pytest.approx(0.5, rel=1e-9)
    assert fit["phase_rad"] == pytest.approx(0.4, abs=1e-8)
    curve = fit["mean"] + fit["amplitude"] * np.sin(2 * np.pi * fit["frequency_hz"] * t + fit["phase_rad"])
    np.testing.assert_allclose(curve, y, rtol=0, atol=1e-9)
