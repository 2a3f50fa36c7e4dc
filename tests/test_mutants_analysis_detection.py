"""Tests of rotorbearing.analysis.detection written for mutants that the suite let survive.

Expected values: the rule as the module docstring states it (Welch PSD, band 1100-1600 Hz, flanks of
400 Hz, "detected" when the prominence reaches the 10 dB margin), tones in seeded white noise with
the closed-form prominence ``10 log10(A^2 T_seg / (3 n0^2))`` (module docstring), and the
DetectionSettings ranges.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from rotorbearing._validation import ParameterError
from rotorbearing.analysis.detection import DetectionSettings, detect

FS = 10000.0
T = np.arange(int(FS)) / FS  # 1 s, 20 Hz resolution with 0.05 s segments
N0 = 1e-3


def _signal(f_hz, prominence_db, seed):
    rng = np.random.default_rng(seed)
    a = math.sqrt(10 ** (prominence_db / 10) * 3 * N0**2 / 0.05)
    return a * np.sin(2 * np.pi * f_hz * T) + N0 * math.sqrt(FS / 2) * rng.standard_normal(T.size)


def test_default_margin_is_10_db_on_measured_prominences():
    """Default settings: ``detected`` is ``prominence >= 10 dB`` (the rule's margin, README validation
    table), on tones whose measured prominences fall on both sides of 10 dB within +-1 dB."""
    got = [detect(T, _signal(1360.0, p, seed)) for p in np.linspace(8.5, 11.5, 13) for seed in (11, 12)]
    proms = np.array([d.prominence_db for d in got])
    assert np.any((proms >= 9.0) & (proms < 10.0)) and np.any((proms >= 10.0) & (proms < 11.0))
    for d in got:
        assert d.detected == (d.prominence_db >= 10.0)


def test_a_tone_outside_the_band_is_not_the_peak():
    """A strong tone at 400 Hz (below the lower flank) with noise in the band: the peak is looked for in
    the band only, so it lies in 1100-1600 Hz and nothing is detected."""
    d = detect(T, _signal(400.0, 40.0, 14))
    assert 1100.0 <= d.peak_hz <= 1600.0
    assert not d.detected


def test_low_sampling_rate_error_names_the_needed_nyquist_frequency():
    """The Nyquist frequency must exceed band_hi + flank = 1600 + 400 = 2000 Hz; the error says so."""
    with pytest.raises(ParameterError, match=r"must exceed 2000 Hz"):
        detect(np.arange(3000) / 3000.0, np.zeros(3000))


@pytest.mark.parametrize("kw", [{"margin_db": -0.5}, {"margin_db": 100.5}, {"band_lo_hz": 0.0},
                                {"segment_s": 0.0}, {"segment_s": 100.5}, {"flank_hz": 0.0},
                                {"flank_hz": 1100.5}])
def test_settings_out_of_range_are_refused(kw):
    """margin in [0, 100] dB, band_lo in (0, 1e6] Hz, segment in (0, 100] s, flank in (0, band_lo] Hz."""
    (name,) = kw
    with pytest.raises(ParameterError, match=rf"detection\.{name}"):
        DetectionSettings(**kw)


def test_settings_range_ends_accepted():
    """The closed ends: margin 0 and 100 dB, segment 100 s, flank equal to band_lo."""
    DetectionSettings(margin_db=0.0)
    DetectionSettings(margin_db=100.0)
    DetectionSettings(segment_s=100.0)
    DetectionSettings(flank_hz=1100.0)


@pytest.mark.parametrize("fs", [10000.0, 16005.0])
def test_background_is_the_median_over_both_flanks_of_a_coloured_spectrum(fs):
    """Background = median of the Welch PSD over the lower flank [700, 1100) Hz and the upper flank
    (1600, 2000] Hz, band = [1100, 1600] Hz (module docstring; band from the paper, section 3.1),
    recomputed here with scipy's welch (Hann, 0.05 s segments, half overlap, mean removed) on
    differentiated white noise, whose PSD rises as f^2 so that the two flanks differ by a factor
    2-8 and each flank alone, or a shifted edge bin, gives another median. At 10 kHz the bins
    (20 Hz) fall on the edges; at 16005 Hz (20.006 Hz bins) one falls at 1600.5 Hz, just outside
    the band. Same estimate, same bins: 1e-12."""
    from scipy.signal import welch

    t = np.arange(int(fs)) / fs
    rng = np.random.default_rng(21)
    x = np.diff(rng.standard_normal(t.size + 1)) * fs
    nseg = int(round(0.05 * fs))
    f, p = welch(x, fs=fs, window="hann", nperseg=nseg, noverlap=nseg // 2, detrend="constant", scaling="density")
    flank = ((f >= 700.0) & (f < 1100.0)) | ((f > 1600.0) & (f <= 2000.0))
    band = (f >= 1100.0) & (f <= 1600.0)
    assert flank.sum() >= 39 and band.sum() >= 25
    d = detect(t, x)
    assert d.background_psd == pytest.approx(float(np.median(p[flank])), rel=1e-12)
    assert d.band_psd == pytest.approx(float(p[band].max()), rel=1e-12)
    assert d.peak_hz == f[band][np.argmax(p[band])]
    lower, upper = np.median(p[(f >= 700.0) & (f < 1100.0)]), np.median(p[(f > 1600.0) & (f <= 2000.0)])
    assert upper > 2.0 * lower  # the test can tell one flank from both


@pytest.mark.parametrize("peak, background, expected", [(1e-6, 0.0, math.inf), (0.0, 0.0, -math.inf),
                                                       (0.0, 1e-6, -math.inf)])
def test_silent_band_or_flanks_give_an_infinite_prominence(monkeypatch, peak, background, expected):
    """Exact zeros: a band peak > 0 over silent flanks is infinitely prominent (detected); a silent
    band is -inf (not detected), whatever the flanks; no log of 0, no division by zero. The spectrum
    is given directly (a band value ``peak`` at 1360 Hz, ``background`` everywhere outside the band)."""
    import rotorbearing.analysis.detection as det

    f = np.arange(0.0, 5001.0, 20.0)
    in_band = (f >= 1100.0) & (f <= 1600.0)
    p = np.where(f == 1360.0, peak, np.where(in_band, 0.0, background))
    monkeypatch.setattr(det, "welch_psd", lambda t, x, seg: (f, p))
    d = det.detect(T, np.zeros(T.size))
    assert d.prominence_db == expected and d.detected == (expected > 0)


@pytest.mark.parametrize("n", [1, 2, 3])
def test_records_of_fewer_than_four_samples_are_refused_naming_the_inputs(n):
    """Fewer than 4 samples: ParameterError about t_s and signal (not an IndexError from the time step)."""
    with pytest.raises(ParameterError, match="t_s and signal"):
        detect(T[:n], np.zeros(n))


def test_a_record_of_exactly_two_segments_is_enough():
    """"At least two segments": 2 x 0.05 s at 10 kHz (1000 samples) is judged, 999 samples are refused."""
    rng = np.random.default_rng(5)
    x = rng.standard_normal(1000)
    assert np.isfinite(detect(T[:1000], x).prominence_db)
    with pytest.raises(ParameterError, match="two segments"):
        detect(T[:999], x[:999])


def test_small_positive_band_edge_accepted():
    """band_lo in (0, 1e6] Hz: 0.5 Hz (with a flank below it) is a valid setting."""
    DetectionSettings(band_lo_hz=0.5, band_hi_hz=1.0, flank_hz=0.4)
