"""The rig's sensor model and the FIV detection rule on synthetic signals with known answers.

Expected values: the Welch estimate of a tone of amplitude A on a frequency bin in white noise of
one-sided density n0 has the prominence 10 log10(A^2 T_seg / (3 n0^2)) (Hann window: noise-equivalent
bandwidth 1.5 / T_seg), see rotorbearing.analysis.detection; the digital (bilinear) 4th-order
Butterworth low-pass has |H(f)| = 1 / sqrt(1 + (tan(pi f / fs) / tan(pi f_c / fs))^8).
"""

import math

import numpy as np
import pytest

from rotorbearing._validation import ParameterError
from rotorbearing.analysis.detection import DetectionSettings, detect, expected_tone_prominence_db
from rotorbearing.analysis.sensor import SensorSettings, measure

FS = 10000.0
T = np.arange(int(FS)) / FS  # 1 s


def _tone_in_noise(amplitude, n0, seed, f_hz=1360.0):
    rng = np.random.default_rng(seed)
    return amplitude * np.sin(2 * np.pi * f_hz * T) + n0 * math.sqrt(FS / 2) * rng.standard_normal(T.size)


def _butterworth_gain(f_hz, fc_hz, fs_hz, order=4):
    return 1.0 / math.sqrt(1.0 + (math.tan(math.pi * f_hz / fs_hz) / math.tan(math.pi * fc_hz / fs_hz)) ** (2 * order))


def _tone_amplitude(t, x, f_hz):
    """Least-squares amplitude of the f_hz component of x (sine and cosine projection)."""
    M = np.column_stack([np.sin(2 * np.pi * f_hz * t), np.cos(2 * np.pi * f_hz * t)])
    c = np.linalg.lstsq(M, x, rcond=None)[0]
    return float(np.hypot(*c))


def _amplitude_for(prominence_db, n0, segment_s=0.05):
    return math.sqrt(10 ** (prominence_db / 10) * 3 * n0**2 / segment_s)


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_prominence_of_a_tone_in_white_noise_matches_the_closed_form(seed):
    """A 1360 Hz tone (on a bin of the 20 Hz resolution) of amplitude chosen for 20 dB in noise n0 = 1e-3:
    the measured prominence is within 1 dB of 20 dB (the median background of ~100 averages sits a few
    tenths of a dB below the mean) and the peak is found at 1360 Hz."""
    n0 = 1e-3
    a = _amplitude_for(20.0, n0)
    assert expected_tone_prominence_db(a, n0, 0.05) == pytest.approx(20.0, abs=1e-12)
    d = detect(T, _tone_in_noise(a, n0, seed))
    assert d.prominence_db == pytest.approx(20.0, abs=1.0)
    assert d.peak_hz == pytest.approx(1360.0, abs=1e-9)
    assert d.resolution_hz == pytest.approx(20.0)
    assert d.background_psd == pytest.approx(n0**2, rel=0.15)


def test_detected_above_the_margin_not_below():
    """With the 10 dB margin: a tone at an expected 16 dB is detected, one at 4 dB is not, and pure noise
    is not (its largest band value over a median background stays below 10 dB: about 5-7 dB for 26
    band bins of a 99-average estimate)."""
    n0 = 1e-3
    assert detect(T, _tone_in_noise(_amplitude_for(16.0, n0), n0, 4)).detected
    weak = detect(T, _tone_in_noise(_amplitude_for(4.0, n0), n0, 5))
    assert not weak.detected and weak.prominence_db < 10.0
    noise = detect(T, _tone_in_noise(0.0, n0, 6))
    assert not noise.detected and noise.prominence_db < 8.0


#: The verdict thresholds pinned below, with their source: rotorbearing.analysis.detection (module
#: docstring "Defaults and why" and DetectionSettings): 10 dB margin, 1100-1600 Hz friction band (paper
#: section 3.1), 400 Hz flanks, 0.05 s segments. Changing one of these changes the committed campaign's
#: verdicts (zero load at 22 rpm is detected at 10.36 dB: tests/golden/load_comparison_verdicts.json).
PINNED_MARGIN_DB = 10.0
PINNED_BAND_HZ = (1100.0, 1600.0)


@pytest.mark.parametrize("seed", range(10, 20))
def test_margin_is_pinned_by_tones_two_db_either_side(seed):
    """The verdict flips at the 10 dB margin: a tone at an expected prominence of margin - 2 dB is not
    detected and one at margin + 2 dB is, for ten noise seeds. Measured over these seeds: 7.96-9.60 dB
    and 11.79-12.99 dB (the noise in the tone's bin adds +0.5 dB at 8 dB, the median background a few
    tenths), so any margin outside (9.6, 11.8) dB fails one of them."""
    n0 = 1e-3
    below = detect(T, _tone_in_noise(_amplitude_for(PINNED_MARGIN_DB - 2.0, n0), n0, seed))
    above = detect(T, _tone_in_noise(_amplitude_for(PINNED_MARGIN_DB + 2.0, n0), n0, seed))
    assert not below.detected and below.prominence_db == pytest.approx(PINNED_MARGIN_DB - 2.0 + 0.6, abs=1.2)
    assert above.detected and above.prominence_db == pytest.approx(PINNED_MARGIN_DB + 2.0 + 0.4, abs=0.8)


def test_band_edges_are_pinned():
    """A 20 dB tone on the band's edge bins (1100, 1600 Hz) is detected near 20 dB; the same tone three bins
    (60 Hz) outside either edge (1040, 1660 Hz: in the flanks, where the median ignores it, and 31 dB down
    in the band through the Hann sidelobes) is not, and the peak found is the band's noise."""
    n0 = 1e-3
    a = _amplitude_for(20.0, n0)
    for f in PINNED_BAND_HZ:
        d = detect(T, _tone_in_noise(a, n0, 21, f_hz=f))
        assert d.detected and d.peak_hz == pytest.approx(f) and d.prominence_db == pytest.approx(20.0, abs=1.0)
    for f in (PINNED_BAND_HZ[0] - 60.0, PINNED_BAND_HZ[1] + 60.0):
        d = detect(T, _tone_in_noise(a, n0, 22, f_hz=f))
        assert not d.detected and d.prominence_db < 8.0, f


def test_sensor_noise_floor_and_passband():
    """measure() of a zero signal has the stated noise density in the band (Welch median within 10 % of
    n0^2 = 2.25e-10 (m/s^2)^2/Hz), and a 1350 Hz tone passes the 4 kHz anti-alias filter with the
    Butterworth gain (0.99994 at 20 kHz input) within 0.5 % (the Chebyshev II default: at most its
    designed 0.5 dB passband loss)."""
    from scipy.signal import welch

    t = np.arange(40000) / 20000.0  # 2 s at the simulation's 20 kHz
    s = SensorSettings(seed=3)
    td, ad = measure(t, np.zeros_like(t), s)
    assert td.size == 20000 and td[1] - td[0] == pytest.approx(1e-4)
    f, p = welch(ad, fs=1e4, nperseg=500)
    band = (f > 1000) & (f < 2000)
    assert np.median(p[band]) == pytest.approx(s.noise_density**2, rel=0.10)
    td, tone = measure(t, np.sin(2 * np.pi * 1350.0 * t), SensorSettings(noise_density=0.0, filter_kind="butterworth"))
    amp = _tone_amplitude(td[5000:], tone[5000:], 1350.0)
    assert amp == pytest.approx(_butterworth_gain(1350.0, 4000.0, 20000.0), rel=5e-3)
    td, tone = measure(t, np.sin(2 * np.pi * 1350.0 * t), SensorSettings(noise_density=0.0))
    amp = _tone_amplitude(td[5000:], tone[5000:], 1350.0)
    assert 10 ** (-0.5 / 20) <= amp <= 1.0 + 1e-9


def test_anti_alias_filter_attenuates_an_aliasing_tone_as_the_closed_form():
    """An 8 kHz tone (above the acquisition's 5 kHz Nyquist) folds to 2 kHz, attenuated by the 4th-order
    Butterworth at 4 kHz (40 kHz input: gain 0.0399) within 1 %."""
    t = np.arange(80000) / 40000.0
    td, ad = measure(t, np.sin(2 * np.pi * 8000.0 * t), SensorSettings(noise_density=0.0, filter_kind="butterworth"))
    amp = _tone_amplitude(td[5000:], ad[5000:], 2000.0)
    assert _butterworth_gain(8000.0, 4000.0, 40000.0) == pytest.approx(0.0399, abs=5e-4)
    assert amp == pytest.approx(_butterworth_gain(8000.0, 4000.0, 40000.0), rel=0.01)


def test_bad_input_names_the_parameter():
    """Rates that are not integer multiples, too-short records, and out-of-range settings are errors
    naming the parameter."""
    t = np.arange(1000) / 15000.0
    with pytest.raises(ParameterError, match="sample_rate_hz"):
        measure(t, np.zeros_like(t))
    with pytest.raises(ParameterError, match="segment_s"):
        detect(T[:600], np.zeros(600))
    with pytest.raises(ParameterError, match="sensor.cutoff_fraction"):
        SensorSettings(cutoff_fraction=0.6)
    with pytest.raises(ParameterError, match="detection.band_hi_hz"):
        DetectionSettings(band_lo_hz=1600.0, band_hi_hz=1100.0)
    with pytest.raises(ParameterError, match="Nyquist"):
        detect(np.arange(2000) / 3000.0, np.zeros(2000))


def _rejection_db(f_hz, settings, fs_in=20000.0):
    """Alias rejection measured with a tone: unit sine at f_hz through measure(), amplitude at its folded
    frequency |f - 10 kHz| in the steady part (after 0.05 s), in dB below the input."""
    t = np.arange(int(0.5 * fs_in)) / fs_in
    td, ad = measure(t, np.sin(2 * np.pi * f_hz * t), settings)
    keep = td >= 0.05
    return -20.0 * math.log10(_tone_amplitude(td[keep], ad[keep], abs(f_hz - 10000.0)))


@pytest.mark.parametrize("f_hz", [8000.0, 8400.0, 8650.0, 8900.0, 9300.0])
def test_anti_alias_filter_rejects_the_folding_band_by_its_design(f_hz):
    """Tones at 8.0-9.3 kHz (20 kHz simulation) fold onto the friction band 1.1-1.6 kHz and its 400 Hz
    flanks at the 10 kHz acquisition. The default Chebyshev II filter is designed for at least 80 dB from
    5 kHz on: measured with the tone, >= 80 dB - 0.05 dB (>= 60 dB asked for). The former 4th-order
    Butterworth at 4 kHz rejects them by its bilinear closed form 1 / sqrt(1 + (tan(pi f / fs) /
    tan(pi fc / fs))^8) (58.3 dB at 8.4 kHz), measured within 0.05 dB; alias_rejection_db states the same
    for the band."""
    from rotorbearing.analysis.sensor import alias_rejection_db

    cheb = _rejection_db(f_hz, SensorSettings(noise_density=0.0))
    assert cheb >= 80.0 - 0.05
    bw = _rejection_db(f_hz, SensorSettings(noise_density=0.0, filter_kind="butterworth"))
    assert bw == pytest.approx(-20 * math.log10(_butterworth_gain(f_hz, 4000.0, 20000.0)), abs=0.05)
    assert alias_rejection_db(SensorSettings(filter_kind="butterworth")) == pytest.approx(
        -20 * math.log10(_butterworth_gain(8400.0, 4000.0, 20000.0)), abs=0.01)
    assert alias_rejection_db() >= 80.0 - 1e-6
