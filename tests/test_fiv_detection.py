"""The detection fields of an FIV case (rotorbearing.fiv.case): the measured signal and its verdict.

Expected values: the prominence of a tone of amplitude A in white noise of one-sided density
n0, ``10 log10(A^2 T_seg / (3 n0^2))`` (rotorbearing.analysis.detection, module docstring; the
median background estimate lies a few tenths of a dB below the mean, hence 1 dB tolerance).
The tones sit on a bin of the Welch estimate (1360 Hz = 68 cycles in 0.05 s), so there is no
scalloping loss; the sensor's anti-alias filter (4 kHz corner) passes 1.36 kHz with a gain of
1 - 2e-4. The multibody runs are replaced by synthetic results (monkeypatched simulator), so
that which signal is judged -- the housing's when ``housing.enabled``, else the stave's -- is
checked without the housing component.
"""

import math

import numpy as np
import pytest

from rotorbearing.analysis.detection import expected_tone_prominence_db
from rotorbearing.analysis.sensor import SensorSettings
from rotorbearing.fiv.case import fiv_case, measured_detection, measured_signal
from rotorbearing.fiv.summary import SUMMARY_COLUMNS, FIVCaseSummary
from rotorbearing.results import SimulationResult

FS_HZ = 20000.0
TONE_HZ = 1360.0
N0 = SensorSettings().noise_density  # 1.5e-5 m/s^2/sqrt(Hz)
T_SEG = 0.05  # default Welch segment [s]


def _t(duration_s=0.2):
    return np.arange(int(round(duration_s * FS_HZ))) / FS_HZ


def _tone(amplitude, t):
    return amplitude * np.sin(2 * np.pi * TONE_HZ * t)


def test_measured_tone_prominence_matches_closed_form():
    """A 1e-3 m/s^2 tone through the default sensor: prominence 10 log10(A^2 T / (3 n0^2)) = 18.7 dB
    within 1 dB, detected, at 1360 Hz; the record's band peak is the tone amplitude within 10 %
    (the amplitude spectrum of a bin-centred tone, plus noise of about 2 sigma / sqrt(N) = 4e-5 m/s^2
    per bin: sigma = n0 sqrt(4 kHz) after the anti-alias filter, N = 2000 acquisition samples)."""
    t = _t()
    m = measured_detection(t, _tone(1e-3, t))
    expected = expected_tone_prominence_db(1e-3, N0, T_SEG)
    assert expected == pytest.approx(18.7, abs=0.05)
    assert m.detection.prominence_db == pytest.approx(expected, abs=1.0)
    assert m.detection.detected is True
    assert m.detection.peak_hz == pytest.approx(TONE_HZ, abs=1e-6)
    assert m.band_peak_m_s2 == pytest.approx(1e-3, rel=0.10)
    assert m.t_s.size == t.size // 2  # 20 kHz simulated -> 10 kHz acquisition
    assert m.message == ""


def test_weak_tone_is_not_detected():
    """A tone 20 dB weaker than the 10 dB margin needs (expected prominence -10 dB: in the noise)
    gives a prominence below 10 dB, not detected."""
    t = _t()
    a = math.sqrt(3 * N0**2 / T_SEG) * 10 ** (-10.0 / 20)  # expected prominence -10 dB
    m = measured_detection(t, _tone(a, t))
    assert expected_tone_prominence_db(a, N0, T_SEG) == pytest.approx(-10.0, abs=1e-9)
    assert m.detection.prominence_db < 10.0
    assert m.detection.detected is False


def test_short_record_is_reported_not_raised():
    """0.05 s cannot hold two 0.05 s Welch segments: no detection, the reason in the message."""
    t = _t(0.05)
    m = measured_detection(t, _tone(1.0, t))
    assert m.detection is None and m.t_s is None
    assert "detection.segment_s" in m.message


def _fake_result(t, *, stave_amplitude, housing_amplitude=None):
    """A SimulationResult with the signals fiv_case reads: two segments, segment 1 the most loaded."""
    n = t.size
    seg = np.column_stack([np.full(n, 1000.0), np.full(n, 5000.0)])
    stave_a = np.column_stack([_tone(1e3 * stave_amplitude, t), _tone(stave_amplitude, t)])
    stave_x = -stave_a / (2 * np.pi * TONE_HZ) ** 2
    signals = {
        "normal_force": seg, "normal_force_total": seg.sum(axis=1), "stave_a": stave_a, "stave_x": stave_x,
        "stave_v": np.gradient(stave_x, t, axis=0), "journal_y_mid": 1e-5 * np.sin(2 * np.pi * 20 * t),
        "journal_z_mid": 1e-5 * np.cos(2 * np.pi * 20 * t), "friction_torque": np.full(n, 100.0),
        "drive_torque": np.full(n, 100.0),
    }
    if housing_amplitude is not None:
        signals["housing_a_y"] = _tone(housing_amplitude, t)
    return SimulationResult(t=t, signals=signals, units={}, info={"static": {"stern_bearing_force_n": 6000.0}})


def _run_case(monkeypatch, tmp_path, *, housing, record_housing):
    import rotorbearing.multibody.simulate as sim
    from rotorbearing.multibody.params import HousingParams, MultibodyParams

    t = _t()
    calls = []

    def fake_simulate(params, law=None, progress=False, initial_state=None):
        # first the run (a 1e-2 m/s^2 housing tone, 1e-1 on the analysed stave), then the reference (1e-4, 1e-3)
        scale = 1.0 if not calls else 1e-2
        calls.append(law)
        return _fake_result(t, stave_amplitude=1e-1 * scale,
                            housing_amplitude=1e-2 * scale if record_housing else None)

    monkeypatch.setattr(sim, "simulate_multibody", fake_simulate)
    params = MultibodyParams(housing=HousingParams(enabled=housing))
    return fiv_case(params, tmp_path, replay=False)


def test_fiv_case_judges_the_housing_signal_when_enabled(monkeypatch, tmp_path):
    """housing.enabled with a recorded housing_a_y: the 1e-2 m/s^2 housing tone is judged (38.7 dB
    expected, within 1 dB), not the stave's 1e-1 m/s^2 (58.7 dB); the reference's 1e-4 m/s^2 housing
    tone (expected -1.3 dB, in the noise) stays below the 10 dB margin. The measured records are in
    signals.npz."""
    s = _run_case(monkeypatch, tmp_path, housing=True, record_housing=True)
    assert s.detection_signal == "housing_a_y"
    assert s.detection_prominence_db == pytest.approx(expected_tone_prominence_db(1e-2, N0, T_SEG), abs=1.0)
    assert s.detected is True
    assert s.detection_peak_hz == pytest.approx(TONE_HZ, abs=1e-6)
    assert s.measured_band_peak_m_s2 == pytest.approx(1e-2, rel=0.02)  # noise 0.4 %
    assert s.reference_detection_prominence_db < 10.0
    assert s.reference_detected is False
    with np.load(tmp_path / "signals.npz") as d:
        assert {"measured_t", "measured_acceleration", "reference_measured_t",
                "reference_measured_acceleration"} <= set(d.files)
        assert d["measured_t"].size == 2000
    row = s.to_row()
    assert list(row) == list(SUMMARY_COLUMNS)
    assert row["detection_signal"] == "housing_a_y" and row["detected"] is True
    assert FIVCaseSummary.from_dict(s.to_dict()) == s


def test_fiv_case_judges_the_stave_without_housing(monkeypatch, tmp_path):
    """No housing: the analysed stave (segment 1, the most loaded, tone 1e-1 m/s^2: 58.7 dB) is judged."""
    s = _run_case(monkeypatch, tmp_path, housing=False, record_housing=True)
    assert s.segment_index == 1
    assert s.detection_signal == "stave_a"
    assert s.detection_prominence_db == pytest.approx(expected_tone_prominence_db(1e-1, N0, T_SEG), abs=1.0)
    assert "housing" not in s.detection_rule


def test_fiv_case_without_recorded_housing_falls_back_and_says_so(monkeypatch, tmp_path):
    """housing.enabled but no housing_a_y (the model before the housing component): the stave is judged
    (58.7 dB expected) and the rule says why."""
    s = _run_case(monkeypatch, tmp_path, housing=True, record_housing=False)
    assert s.detection_signal == "stave_a"
    assert s.detection_prominence_db == pytest.approx(expected_tone_prominence_db(1e-1, N0, T_SEG), abs=1.0)
    assert "no housing_a_y" in s.detection_rule


def test_measured_signal_picks_the_column():
    """A single-stave result gives its only column; a housing result its housing_a_y."""
    from rotorbearing.multibody.params import HousingParams, MultibodyParams

    t = _t(0.01)
    res = _fake_result(t, stave_amplitude=1.0, housing_amplitude=2.0)
    name, sig, note = measured_signal(MultibodyParams(), res, 0)
    assert name == "stave_a" and np.array_equal(sig, res["stave_a"][:, 0]) and note == ""
    name, sig, _ = measured_signal(MultibodyParams(housing=HousingParams(enabled=True)), res, 0)
    assert name == "housing_a_y" and np.array_equal(sig, res["housing_a_y"])
