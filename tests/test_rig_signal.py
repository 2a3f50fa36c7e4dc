"""The paper's spectral statements judged on measured records, and the rig-signal study."""

from __future__ import annotations

import json

import numpy as np
import pytest

from rotorbearing.analysis.rig_spectrum import (SpectrumSettings, band_rms, judge_statements, prominent_peaks,
                                                spectral_centroid_hz, welch_psd)

FS = 10000.0


def _record(tones, noise=1e-3, t_end_s=0.4, seed=1):
    """Sum of tones (frequency [Hz], amplitude [m/s^2]) in white noise of density ``noise`` [m/s^2/sqrt(Hz)]."""
    t = np.arange(int(t_end_s * FS)) / FS
    rng = np.random.default_rng(seed)
    x = noise * np.sqrt(FS / 2.0) * rng.standard_normal(t.size)
    for f, a in tones:
        x += a * np.sin(2 * np.pi * f * t)
    return t, x


def test_band_rms_and_centroid_of_tones():
    """RMS below 800 Hz of two tones (1 and 0.5 m/s^2 at 100 and 500 Hz) is sqrt(1/2 + 1/8) = 0.79 within
    3 % (Hann leakage stays inside the band, the noise adds ~1e-3); the power-weighted centroid is
    (100 * 1/2 + 500 * 1/8) / (5/8) = 180 Hz within 3 %."""
    t, x = _record([(100.0, 1.0), (500.0, 0.5)], noise=1e-5)
    f, p = welch_psd(t, x, 0.05)
    assert band_rms(f, p, 0.0, 800.0) == pytest.approx(np.sqrt(0.5 + 0.125), rel=0.03)
    assert spectral_centroid_hz(f, p, f[1], 800.0) == pytest.approx(180.0, rel=0.03)


def test_prominent_peaks_finds_tones_above_margin_only():
    """Tones 30 dB over the noise at 100, 300 and 600 Hz are found (within one 20 Hz bin); a tone at 450 Hz
    whose expected prominence is 3 dB (below the 10 dB margin) is not."""
    from rotorbearing.analysis.detection import expected_tone_prominence_db

    n0 = 1e-3
    a30 = np.sqrt(3 * n0**2 * 10**3.0 / 0.05)  # expected prominence 30 dB for 0.05 s segments
    a3 = np.sqrt(3 * n0**2 * 10**0.3 / 0.05)
    assert expected_tone_prominence_db(a3, n0, 0.05) == pytest.approx(3.0)
    t, x = _record([(100.0, a30), (300.0, a30), (600.0, a30), (450.0, a3)], noise=n0)
    f, p = welch_psd(t, x, 0.05)
    peaks = [fp for fp, _ in prominent_peaks(f, p, f[1], 800.0, 10.0)]
    assert len(peaks) == 3
    assert np.allclose(peaks, [100.0, 300.0, 600.0], atol=20.0)


def test_statements_hold_and_fail_as_constructed():
    """S1-S3 on synthetic records: the 'loaded' record has a 1300 Hz tone 40 dB over the noise and larger,
    higher lateral tones; the 'zero-load' one has no band tone. S1 holds for the loaded record only, S2 for
    both (two lateral tones each), S3 holds; with the roles swapped S3 fails."""
    n0 = 1e-4
    band = np.sqrt(3 * n0**2 * 1e4 / 0.05)
    zero = _record([(60.0, 0.1), (150.0, 0.1)], noise=n0, seed=2)
    loaded = _record([(200.0, 0.5), (400.0, 0.5), (1300.0, band)], noise=n0, seed=3)
    j = judge_statements({"zero-load": zero, "0.2mpa": loaded})
    verdict = {s["id"]: s["holds"] for s in j["statements"]}
    assert verdict == {"S1 zero-load": False, "S2 zero-load": True, "S1 0.2mpa": True, "S2 0.2mpa": True,
                       "S3": True}
    assert j["per_load"]["0.2mpa"]["prominence_db"] == pytest.approx(40.0, abs=2.0)
    swapped = judge_statements({"zero-load": loaded, "0.2mpa": zero})
    assert [s["holds"] for s in swapped["statements"] if s["id"] == "S3"] == [False]


@pytest.mark.parametrize("seed", range(30, 36))
def test_lateral_peak_thresholds_are_pinned(seed):
    """S2's thresholds with their source (rotorbearing.analysis.rig_spectrum: SpectrumSettings'
    peak_margin_db = 10 dB over the median PSD below lateral_hi_hz = 800 Hz, and at least two peaks):
    two lateral tones (200, 400 Hz) at an expected margin + 2 dB hold S2, at margin - 2 dB they do not
    (measured over these seeds, 4 s records: 11.9-12.4 and 8.2-8.9 dB: a margin below 8.2 or above
    11.9 dB fails); one tone 20 dB over the margin does not (one peak); two tones 12 dB over it
    at 700 and 780 Hz do, at 820 and 900 Hz (above the 800 Hz limit; on bins, so the Hann window leaks
    nothing into the 800 Hz bin) they do not."""
    n0, margin = 1e-3, 10.0

    def amp(db):
        return np.sqrt(3 * n0**2 * 10 ** (db / 10) / 0.05)

    def s2(tones):
        j = judge_statements({"zero-load": _record(tones, noise=n0, t_end_s=4.0, seed=seed)})
        return {st["id"]: st["holds"] for st in j["statements"]}["S2 zero-load"]

    assert s2([(200.0, amp(margin + 2.0)), (400.0, amp(margin + 2.0))]) is True
    assert s2([(200.0, amp(margin - 2.0)), (400.0, amp(margin - 2.0))]) is False
    assert s2([(200.0, amp(margin + 20.0))]) is False
    assert s2([(700.0, amp(margin + 12.0)), (780.0, amp(margin + 12.0))]) is True
    assert s2([(820.0, amp(margin + 12.0)), (900.0, amp(margin + 12.0))]) is False


def test_spectrum_settings_refuse_bad_values():
    """A non-positive segment or lateral limit: ParameterError naming the field."""
    from rotorbearing._validation import ParameterError

    with pytest.raises(ParameterError, match="spectrum.segment_s"):
        SpectrumSettings(segment_s=0.0)
    with pytest.raises(ParameterError, match="spectrum.lateral_hi_hz"):
        SpectrumSettings(lateral_hi_hz=-1.0)


def test_rig_signal_quick_run_detects_model_not_reference(tmp_path):
    """`rotorbearing run rig-signal --quick` (housing on, 87 rpm, both loads, 0.1 s records): every model
    run is detected (stick-slip: the band stands > 20 dB over its flanks) and every constant-friction
    reference is not (< 10 dB: no negative slope, no friction vibration) -- a detected and a not-detected
    case from the same rule; the outputs exist, and the paper's statements S1-S3 all hold, as in the
    committed results/rig_signal/summary.json (default preset). Measured on the quick run: S1 at 77 / 30
    dB against the 10 dB margin, S2 with 4 / 3 lateral peaks (2 needed), S3 with the lateral RMS ratio
    20 (> 1 needed) and centroids 112 vs 87 Hz, so the verdicts are far from their thresholds."""
    from rotorbearing.commands.run import load_scenario

    assert load_scenario("rig-signal").main(["--quick", "--out", str(tmp_path)]) == 0
    s = json.loads((tmp_path / "summary.json").read_text())
    for load in ("zero-load", "0.2mpa"):
        assert s["runs"][load]["model"]["detected"] is True
        assert s["runs"][load]["model"]["prominence_db"] > 20.0
        assert s["runs"][load]["reference"]["detected"] is False
        assert s["runs"][load]["reference"]["prominence_db"] < 10.0
    verdicts = {st["id"]: st["holds"] for st in s["statements"]}
    assert verdicts == {"S1 zero-load": True, "S2 zero-load": True, "S1 0.2mpa": True, "S2 0.2mpa": True,
                        "S3": True}
    for name in ("report.md", "fig3_analog.png", "fig10_analog.png"):
        assert (tmp_path / name).stat().st_size > 0


def test_rig_signal_bad_speed_is_exit_2_before_computing(tmp_path, capsys):
    """--speed outside the allowed shaft speeds: exit 2 with the parameter named, nothing written."""
    from rotorbearing.cli import main as cli_main

    out = tmp_path / "o"
    assert cli_main(["run", "rig-signal", "--speed", "-5", "--out", str(out)]) == 2
    assert "speed" in capsys.readouterr().err
    assert not out.exists()


def test_rig_signal_sensitivity_run_is_one_run_through_run_case():
    """A housing-sensitivity run of the study (no constant-friction reference) goes through
    ``rotorbearing.case.run_case`` with ``CaseSpec.outputs``: one run, no replays, its measured housing
    record (10 kHz acquisition, the sensor model's default: the 0.1 s quick record gives about 1000
    samples) and the largest amplitude over all staves."""
    from rotorbearing.studies.rig_signal import case_spec, run_case

    spec = case_spec("zero-load", 87.0, True, {"mass_kg": 150.0}, reference=False)
    assert spec.params.housing.mass_kg == 150.0 and not spec.replay.enabled and not spec.outputs.reference
    out = run_case(spec)
    assert out["status"] == "success" and out["reference_status"] is None and "reference" not in out
    t_daq, a_daq = out["model"]
    assert abs(t_daq.size - 1000) <= 2 and np.all(np.isfinite(a_daq))
    assert np.median(np.diff(t_daq)) == pytest.approx(1e-4, rel=1e-9)
    assert out["model_stave_amplitude_m"] > 0.0
