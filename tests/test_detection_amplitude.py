"""The amplitude rule (band amplitude over the rig's noise floor), the verdict rule and their settings.

Expected values from closed forms, not from the code under test: the periodic Hann window of N
samples has sum(w^2) = 3N/8 and sum(w) = N/2, so its noise-equivalent bandwidth is
fs (3N/8) / (N/2)^2 = 1.5 fs / N (30 Hz for 0.05 s segments). A sine of amplitude A on a frequency
bin puts A^2 / 2 of power into a Welch peak of A^2 / (2 B_enbw) (+ the noise density n0^2), so the
band amplitude sqrt(2 P_band B_enbw) is sqrt(A^2 + 2 n0^2 B_enbw) in expectation, and its level over
the floor F is 20 log10(A / F) when the noise is far below the tone. The tones are placed at the
declared margin +- 2 dB; the Welch estimate's spread from the noise is ~2 sqrt(2 n0^2 B_enbw) / A in
power (about 0.5 % here, 0.02 dB), well inside the 2 dB.
"""

import math
import tomllib
from pathlib import Path

import numpy as np
import pytest

import rotorbearing
from rotorbearing._validation import ParameterError
from rotorbearing.analysis.detection import DetectionSettings, detect, noise_equivalent_bandwidth_hz
from rotorbearing.analysis.settings import AnalysisSettings

FS = 10000.0
T = np.arange(int(FS)) / FS  # 1 s: 39 half-overlapping 0.05 s segments


def _record(amplitude, n0, seed, f_hz=1360.0):
    rng = np.random.default_rng(seed)
    phase = rng.uniform(0.0, 2.0 * math.pi)
    return amplitude * np.sin(2 * np.pi * f_hz * T + phase) + n0 * math.sqrt(FS / 2) * rng.standard_normal(T.size)


def test_hann_noise_equivalent_bandwidth_is_one_and_a_half_bins():
    """1.5 fs / N from the window's sums (module docstring): 30 Hz for N = 500 at 10 kHz, 60 Hz for N = 250."""
    assert noise_equivalent_bandwidth_hz(FS, 500) == pytest.approx(30.0, rel=1e-12)
    assert noise_equivalent_bandwidth_hz(FS, 250) == pytest.approx(60.0, rel=1e-12)


@pytest.mark.parametrize("seed", [1, 2, 3, 4, 5])
@pytest.mark.parametrize("offset_db, fires", [(2.0, True), (-2.0, False)])
def test_tone_at_the_margin_plus_minus_two_db(seed, offset_db, fires):
    """Floor 0.1 m/s^2, margin 10 dB: a 1360 Hz tone at 10 +- 2 dB over the floor (A = 0.398 or 0.251 m/s^2)
    in noise n0 = 1e-4 m/s^2/sqrt(Hz) (noise line 7.7e-4 m/s^2, 50 dB below the tone): the band amplitude is
    A within 0.1 dB, its level 20 log10(A / 0.1) within 0.1 dB, and the rule fires only above the margin."""
    s = DetectionSettings(noise_floor_m_s2=0.1, amplitude_margin_db=10.0, verdict_rule="amplitude")
    a = 0.1 * 10 ** ((10.0 + offset_db) / 20.0)
    d = detect(T, _record(a, 1e-4, seed), s)
    expected = math.sqrt(a**2 + 2 * 1e-8 * 30.0)
    assert 20 * math.log10(d.band_amplitude_m_s2 / expected) == pytest.approx(0.0, abs=0.1)
    assert d.amplitude_db == pytest.approx(10.0 + offset_db, abs=0.1)
    assert d.amplitude_fired is fires
    assert d.detected is fires
    assert d.peak_hz == pytest.approx(1360.0)


@pytest.mark.parametrize("seed", [7, 8, 9])
def test_tone_with_comparable_noise_adds_the_noise_power(seed):
    """A = 0.1 m/s^2 in noise n0 = 0.01 m/s^2/sqrt(Hz) (noise line sqrt(2 n0^2 30 Hz) = 0.077 m/s^2): the
    expected band amplitude is sqrt(A^2 + 2 n0^2 B_enbw) = 0.126 m/s^2; the peak of 39 averages over 26 band
    bins scatters by about +-1 dB (chi-square with 78 degrees of freedom at the tone bin), so within 1.5 dB."""
    d = detect(T, _record(0.1, 0.01, seed), DetectionSettings())
    expected = math.sqrt(0.1**2 + 2 * 0.01**2 * 30.0)
    assert 20 * math.log10(d.band_amplitude_m_s2 / expected) == pytest.approx(0.0, abs=1.5)


def test_the_verdict_follows_the_declared_rule_and_records_both():
    """Loud broadband noise (n0 = 0.05: noise line 0.39 m/s^2, 11.7 dB over the 0.1 m/s^2 floor, flat so
    prominence ~5 dB) fires the amplitude rule only; a weak tone in weak noise (A = 0.01 m/s^2, -20 dB re
    the floor; prominence 10 log10(A^2 T / (3 n0^2)) = 42 dB at n0 = 1e-5) fires the prominence rule only.
    Each verdict rule gives its own reading of the two flags."""
    rng = np.random.default_rng(3)
    loud_noise = 0.05 * math.sqrt(FS / 2) * rng.standard_normal(T.size)
    weak_tone = _record(0.01, 1e-5, 4)
    expect = {"prominence": (False, True), "amplitude": (True, False), "either": (True, True), "both": (False, False)}
    for rule, (on_noise, on_tone) in expect.items():
        s = DetectionSettings(verdict_rule=rule)
        a, b = detect(T, loud_noise, s), detect(T, weak_tone, s)
        assert (a.detected, b.detected) == (on_noise, on_tone), rule
        assert a.rules_fired == ("amplitude",) and b.rules_fired == ("prominence",)
        assert a.verdict_rule == rule
    a = detect(T, loud_noise)
    assert a.amplitude_db == pytest.approx(20 * math.log10(math.sqrt(2 * 0.05**2 * 30.0) / 0.1), abs=2.5)
    assert a.prominence_db < 8.0


def test_threshold_and_description():
    """Threshold = floor 10^(margin / 20): 0.1 m/s^2 at 10 dB -> 0.31623 m/s^2; 0.05 at 6 dB -> 0.09976."""
    assert DetectionSettings().amplitude_threshold_m_s2 == pytest.approx(0.316228, rel=1e-5)
    s = DetectionSettings(noise_floor_m_s2=0.05, amplitude_margin_db=6.0)
    assert s.amplitude_threshold_m_s2 == pytest.approx(0.0997631, rel=1e-5)
    assert "6 dB over the 0.05 m/s^2 floor" in s.describe("amplitude")
    assert s.describe() == "band prominence >= 10 dB"


_MARGIN = r"detection\.amplitude_margin_db = "


@pytest.mark.parametrize("kw, text", [
    ({"noise_floor_m_s2": 0.0}, r"detection\.noise_floor_m_s2 = 0(\.0)? is outside the allowed range \(0, 1e\+06\]"),
    ({"noise_floor_m_s2": -0.1}, r"detection\.noise_floor_m_s2 = -0\.1 is outside the allowed range \(0, 1e\+06\]"),
    ({"noise_floor_m_s2": math.inf}, r"detection\.noise_floor_m_s2"),
    ({"amplitude_margin_db": -0.5}, _MARGIN + r"-0\.5 is outside the allowed range \[0, 100\]"),
    ({"amplitude_margin_db": 100.5}, _MARGIN + r"100\.5 is outside the allowed range \[0, 100\]"),
    ({"verdict_rule": "all"}, r"detection\.verdict_rule = 'all' is not one of "
                              r"\['amplitude', 'both', 'either', 'prominence'\]"),
])
def test_settings_refuse_bad_values_naming_field_value_and_range(kw, text):
    """Each new field names itself, the value and the allowed range (or choices) in the error."""
    with pytest.raises(ParameterError, match=text):
        DetectionSettings(**kw)
    with pytest.raises(ParameterError, match=text):
        AnalysisSettings.from_dict({"detection": kw}, where="test.toml")


def test_settings_range_ends_and_file_round_trip():
    """Margin 0 and 100 dB accepted; a floor just above 0 accepted; a table with the fields round-trips;
    an unknown key (a floor in dB) is refused naming it."""
    DetectionSettings(amplitude_margin_db=0.0)
    DetectionSettings(amplitude_margin_db=100.0, noise_floor_m_s2=1e6)
    DetectionSettings(noise_floor_m_s2=1e-12)
    s = AnalysisSettings.from_dict({"detection": {"noise_floor_m_s2": 0.02, "amplitude_margin_db": 6.0,
                                                  "verdict_rule": "either"}})
    assert AnalysisSettings.from_dict(s.to_dict()) == s
    assert s.to_dict()["detection"]["noise_floor_m_s2"] == 0.02
    with pytest.raises(ParameterError, match=r"test\.toml.*noise_floor_db"):
        AnalysisSettings.from_dict({"detection": {"noise_floor_db": -20.0}}, where="test.toml")


@pytest.mark.parametrize("preset", ["quick", "default"])
def test_presets_declare_both_rules(preset):
    """Both preset files write out both rules and the verdict rule in [analysis.detection] (the declaration
    before any study runs), with the values of the module docstring: 10 dB, 0.1 m/s^2, 10 dB, prominence."""
    path = Path(rotorbearing.__file__).parent / "models" / "presets" / f"{preset}.toml"
    det = tomllib.loads(path.read_text())["analysis"]["detection"]
    assert {k: det[k] for k in ("margin_db", "noise_floor_m_s2", "amplitude_margin_db", "verdict_rule")} == \
        {"margin_db": 10.0, "noise_floor_m_s2": 0.1, "amplitude_margin_db": 10.0, "verdict_rule": "prominence"}
