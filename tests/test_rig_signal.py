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


def test_statements_s1_s3_as_constructed_and_s3_needs_an_ensemble():
    """S1-S3 on synthetic records: the 'loaded' records have a 1300 Hz tone 40 dB over the noise and larger,
    higher lateral tones (200, 400 Hz at 0.5 m/s^2 against 60, 150 Hz at 0.1 m/s^2); the 'zero-load' ones
    have no band tone. S1: yes for the loaded record only (prominence 40 dB within 2 dB: the expected
    prominence of the tone). S2: 0.4 s = 0.58 revolutions at 87 rpm, not judgeable, needing 3 / 1.45 Hz =
    2.069 s. S3 over 4 seeds per load: yes (RMS sqrt(2 * 0.5^2 / 2) = 0.5 against 0.1 m/s^2, centroid near
    300 against (60 + 150) / 2 = 105 Hz, the seeds' scatter far smaller); roles swapped: no; one record
    per load: undecided (no interval)."""
    n0 = 1e-4
    band = np.sqrt(3 * n0**2 * 1e4 / 0.05)

    def zero(seed):
        return _record([(60.0, 0.1), (150.0, 0.1)], noise=n0, seed=seed)

    def loaded(seed):
        return _record([(200.0, 0.5), (400.0, 0.5), (1300.0, band)], noise=n0, seed=seed)

    f_r = 87.0 / 60.0
    ens = {"zero-load": [zero(s) for s in range(2, 6)], "0.2mpa": [loaded(s) for s in range(12, 16)]}
    j = judge_statements({"zero-load": zero(2), "0.2mpa": loaded(12)}, shaft_hz=f_r, ensembles=ens)
    verdict = {s["id"]: s["verdict"] for s in j["statements"]}
    assert verdict == {"S1 zero-load": "no", "S1 0.2mpa": "yes", "S2 zero-load": "not judgeable",
                       "S2 0.2mpa": "not judgeable", "S3": "yes"}
    assert j["per_load"]["0.2mpa"]["prominence_db"] == pytest.approx(40.0, abs=2.0)
    assert j["harmonics"]["zero-load"]["required_record_s"] == pytest.approx(3.0 / f_r, rel=1e-12)
    s3 = j["s3"]
    assert s3["per_load"]["0.2mpa"]["lateral_rms_m_s2"]["mean"] == pytest.approx(0.5, rel=0.03)
    assert s3["per_load"]["zero-load"]["lateral_rms_m_s2"]["mean"] == pytest.approx(0.1, rel=0.03)
    assert s3["rms_ratio"]["mean"] == pytest.approx(5.0, rel=0.05)
    swapped = judge_statements({"zero-load": loaded(12), "0.2mpa": zero(2)}, shaft_hz=f_r,
                               ensembles={"zero-load": ens["0.2mpa"], "0.2mpa": ens["zero-load"]})
    assert swapped["s3"]["verdict"] == "no" and swapped["s3"]["parts"] == {"amplitude": "no", "frequency": "no"}
    single = judge_statements({"zero-load": zero(2), "0.2mpa": loaded(12)}, shaft_hz=f_r)
    assert single["s3"]["verdict"] == "undecided"
    assert single["s3"]["per_load"]["0.2mpa"]["lateral_rms_m_s2"]["ci95"] is None


def test_judge_s3_means_intervals_and_parts():
    """Hand-made numbers of 4 realizations: RMS zero load 1.0, 1.1, 0.9, 1.0 and 0.2 MPa 2.0, 2.1, 1.9, 2.0
    m/s^2 (means 1.0 and 2.0, half-width t(0.975, 3) * 0.0816 / 2 = 0.130: [0.87, 1.13] and [1.87, 2.13],
    amplitude yes); centroids 100, 102, 98, 100 against 80, 82, 78, 80 Hz ([97.4, 102.6] and [77.4, 82.6]:
    the loaded one wholly below, frequency no), so S3 no; paired ratios 2, 21/11, 19/9, 2. The same centroids
    under both loads: frequency undecided, S3 undecided."""
    from rotorbearing.analysis.rig_spectrum import judge_s3
    from scipy import stats as sps

    def nums(rms, cen):
        return [{"lateral_rms_m_s2": r, "lateral_centroid_hz": c} for r, c in zip(rms, cen)]

    z_rms, l_rms = [1.0, 1.1, 0.9, 1.0], [2.0, 2.1, 1.9, 2.0]
    j = judge_s3({"zero-load": nums(z_rms, [100, 102, 98, 100]), "0.2mpa": nums(l_rms, [80, 82, 78, 80])})
    half = sps.t.ppf(0.975, 3) * np.std(z_rms, ddof=1) / 2.0
    assert j["per_load"]["zero-load"]["lateral_rms_m_s2"]["ci95"] == pytest.approx([1.0 - half, 1.0 + half], rel=1e-9)
    assert j["parts"] == {"amplitude": "yes", "frequency": "no"} and j["verdict"] == "no"
    ratios = [2.0, 2.1 / 1.1, 1.9 / 0.9, 2.0]
    assert j["rms_ratio"]["mean"] == pytest.approx(np.mean(ratios), rel=1e-12)
    j = judge_s3({"zero-load": nums(z_rms, [100, 102, 98, 100]), "0.2mpa": nums(l_rms, [100, 102, 98, 100])})
    assert j["parts"] == {"amplitude": "yes", "frequency": "undecided"} and j["verdict"] == "undecided"


F_R = 87.0 / 60.0  # shaft frequency at 87 rpm [Hz]


def _revolutions_record(tones, revolutions=4, noise=1e-3, seed=1):
    """A record of exactly ``revolutions`` shaft revolutions at 87 rpm, sampled at 10 kHz: tones
    (frequency [Hz], amplitude [m/s^2]) with random phases in white noise of density ``noise``."""
    t = np.arange(int(round(revolutions / F_R * FS))) / FS
    rng = np.random.default_rng(seed)
    x = noise * np.sqrt(FS / 2.0) * rng.standard_normal(t.size)
    for f, a in tones:
        x += a * np.sin(2 * np.pi * f * t + 2 * np.pi * rng.random())
    return t, x


def test_s2_finds_shaft_harmonics_and_rejects_other_peaks():
    """S2 (shaft_harmonic_peaks) on 4-revolution records at 87 rpm (resolution f_r / 4 = 0.3625 Hz, chance
    share 1/4): tones at the harmonics k = 1, 3, 17, 50, 120, 300 (0.05 m/s^2, about 30 dB over the noise
    line) are all found in their bins with their orders, and the share's Wilson interval lies above 1/4:
    yes. Twelve tones at (k + 1/2) f_r, half-way between harmonics: none of them in a harmonic's bin;
    besides them a few noise bins pass the margin (one periodogram: each of the ~2200 bins below 800 Hz
    exceeds 10 x its median with probability 2^-10, exponential law: about 2), so that even if those fell
    on harmonic bins, 2 of 14 has a Wilson upper end of 0.40 < 1/2: no. A record of 2 revolutions
    (< 3): not judgeable."""
    from rotorbearing.analysis.rig_spectrum import shaft_harmonic_peaks

    orders = (1, 3, 17, 50, 120, 300)
    h = shaft_harmonic_peaks(*_revolutions_record([(k * F_R, 0.05) for k in orders]), F_R)
    assert h["segment_revolutions"] == 4 and h["resolution_hz"] == pytest.approx(F_R / 4, rel=1e-4)
    assert h["chance_share"] == pytest.approx(0.25, rel=1e-4)
    assert set(orders) <= {k for k, _ in h["harmonic_peaks"]}
    assert h["share_ci95"][0] > 0.25 and h["verdict"] == "yes"
    between = (1, 3, 7, 17, 30, 50, 80, 120, 200, 300, 400, 500)
    off = shaft_harmonic_peaks(*_revolutions_record([((k + 0.5) * F_R, 0.05) for k in between]), F_R)
    tones_at_harmonics = [f for _, f in off["harmonic_peaks"]
                          if any(abs(f - (k + 0.5) * F_R) < F_R / 4 for k in between)]
    assert len(off["peaks_hz"]) >= 12 and tones_at_harmonics == [] and off["verdict"] == "no"
    assert off["share_ci95"][1] < 0.45
    short = shaft_harmonic_peaks(*_revolutions_record([(F_R, 0.05)], revolutions=2), F_R)
    assert short["verdict"] == "not judgeable" and short["required_record_s"] == pytest.approx(3 / F_R)


@pytest.mark.parametrize("seed", range(3))
def test_s2_share_of_random_peaks_is_the_chance_share(seed):
    """Band-limited noise (a 150-260 Hz resonance-like hump, no line at all) over 4 revolutions: its
    prominent peaks fall on a harmonic's bin as often as chance, one bin in four: the Wilson interval of the
    share contains 1/4 (measured over seeds 0-2: 0.22-0.30 of about 200 peaks) and lies below 1/2: no."""
    from scipy.signal import butter, lfilter

    from rotorbearing.analysis.rig_spectrum import shaft_harmonic_peaks

    t, _ = _revolutions_record([])
    b, a = butter(2, [150.0 / (FS / 2), 260.0 / (FS / 2)], btype="band")
    x = lfilter(b, a, np.random.default_rng(seed).standard_normal(t.size))
    h = shaft_harmonic_peaks(t, x, F_R)
    assert len(h["peaks_hz"]) > 100
    assert h["share_ci95"][0] <= 0.25 <= h["share_ci95"][1]
    assert h["verdict"] == "no"


@pytest.mark.parametrize("seed", range(30, 36))
def test_lateral_peak_thresholds_are_pinned(seed):
    """The prominent-peak thresholds with their source (rotorbearing.analysis.rig_spectrum: SpectrumSettings'
    peak_margin_db = 10 dB over the median PSD below lateral_hi_hz = 800 Hz): two lateral tones (200, 400 Hz)
    at an expected margin + 2 dB are found, at margin - 2 dB they are not (measured over these seeds, 4 s
    records: 11.9-12.4 and 8.2-8.9 dB: a margin below 8.2 or above 11.9 dB fails); two tones 12 dB over it
    at 700 and 780 Hz are, at 820 and 900 Hz (above the 800 Hz limit; on bins, so the Hann window leaks
    nothing into the 800 Hz bin) they are not."""
    from rotorbearing.analysis.rig_spectrum import record_numbers

    n0, margin = 1e-3, 10.0

    def amp(db):
        return np.sqrt(3 * n0**2 * 10 ** (db / 10) / 0.05)

    def found(tones):
        peaks = record_numbers(*_record(tones, noise=n0, t_end_s=4.0, seed=seed))["lateral_peaks_hz"]
        return [f for f, _ in tones if any(abs(p - f) <= 20.0 for p in peaks)]

    assert found([(200.0, amp(margin + 2.0)), (400.0, amp(margin + 2.0))]) == [200.0, 400.0]
    assert found([(200.0, amp(margin - 2.0)), (400.0, amp(margin - 2.0))]) == []
    assert found([(700.0, amp(margin + 12.0)), (780.0, amp(margin + 12.0))]) == [700.0, 780.0]
    assert found([(820.0, amp(margin + 12.0)), (900.0, amp(margin + 12.0))]) == []


def test_spectrum_settings_refuse_bad_values():
    """A non-positive segment or lateral limit: ParameterError naming the field."""
    from rotorbearing._validation import ParameterError

    with pytest.raises(ParameterError, match="spectrum.segment_s"):
        SpectrumSettings(segment_s=0.0)
    with pytest.raises(ParameterError, match="spectrum.lateral_hi_hz"):
        SpectrumSettings(lateral_hi_hz=-1.0)
    with pytest.raises(ParameterError, match="spectrum.harmonic_min_revolutions"):
        SpectrumSettings(harmonic_min_revolutions=1)


def test_rig_signal_quick_run_detects_model_not_reference(tmp_path):
    """`rotorbearing run rig-signal --quick` (housing on, 87 rpm, both loads, 0.1 s records): every model
    run is detected (stick-slip: the band stands > 20 dB over its flanks) and every constant-friction
    reference is not (< 10 dB: no negative slope, no friction vibration) -- a detected and a not-detected
    case from the same rule. S2 is not judgeable (0.1 s is 0.145 of a revolution; it needs 3 / 1.45 Hz =
    2.07 s). S3 over the quick preset's 4 realizations per load: yes (measured: RMS below 800 Hz 2.99
    [2.84, 3.14] against 0.147 [0.135, 0.159] m/s^2, centroid 112 [111, 114] against 84 [79, 89] Hz, the
    intervals far apart)."""
    from rotorbearing.commands.run import load_scenario

    assert load_scenario("rig-signal").main(["--quick", "--out", str(tmp_path)]) == 0
    s = json.loads((tmp_path / "summary.json").read_text())
    for load in ("zero-load", "0.2mpa"):
        assert s["runs"][load]["model"]["detected"] is True
        assert s["runs"][load]["model"]["prominence_db"] > 20.0
        assert s["runs"][load]["reference"]["detected"] is False
        assert s["runs"][load]["reference"]["prominence_db"] < 10.0
    verdicts = {st["id"]: st["verdict"] for st in s["statements"]}
    assert verdicts == {"S1 zero-load": "yes", "S1 0.2mpa": "yes", "S2 zero-load": "not judgeable",
                        "S2 0.2mpa": "not judgeable", "S3": "yes"}
    assert s["s2"]["required_record_s"] == pytest.approx(3 * 60.0 / 87.0, rel=1e-12)
    assert s["s3"]["realizations_judged"] == 4 and len(s["s3"]["draws"]) == 4
    assert s["s3"]["rms_ratio"]["ci95"][0] > 1.0
    for name in ("report.md", "fig3_analog.png", "fig10_analog.png"):
        assert (tmp_path / name).stat().st_size > 0


def test_rig_signal_bad_speed_is_exit_2_before_computing(tmp_path, capsys):
    """--speed outside the allowed shaft speeds: exit 2 with the parameter named, nothing written."""
    from rotorbearing.cli import main as cli_main

    out = tmp_path / "o"
    assert cli_main(["run", "rig-signal", "--speed", "-5", "--out", str(out)]) == 2
    assert "speed" in capsys.readouterr().err
    assert not out.exists()


@pytest.mark.parametrize("option", (["--realizations", "0"], ["--s2-revolutions", "-1"]))
def test_rig_signal_bad_counts_are_exit_2_before_computing(tmp_path, capsys, option):
    """--realizations below 1 or --s2-revolutions below 0: exit 2 naming the option, nothing written."""
    from rotorbearing.cli import main as cli_main

    out = tmp_path / "o"
    assert cli_main(["run", "rig-signal", *option, "--out", str(out)]) == 2
    assert option[0] in capsys.readouterr().err
    assert not out.exists()


def test_s2_specs_record_whole_revolutions_with_and_without_the_rig_unbalance():
    """S2's long runs at 87 rpm: 4 revolutions = 4 * 60 / 87 = 2.7586 s of record, no reference, both loads;
    the G 6.3 variant's unbalance is ISO 21940-11's U = G m / Omega_max = 6.3e-3 m/s * m_shaft /
    (2 pi 489 / 60 rad/s) (m_shaft the model's shaft mass), the study's model none."""
    import math

    from rotorbearing.multibody.loads import unbalance_kg_m
    from rotorbearing.studies.rig_signal import harmonic_specs

    specs = harmonic_specs(87.0, 4)
    assert set(specs) == {"zero-load", "0.2mpa", "zero-load, G 6.3", "0.2mpa, G 6.3"}
    for name, sp in specs.items():
        assert sp.params.operating.record_s == pytest.approx(4 * 60.0 / 87.0, rel=1e-12)
        assert not sp.outputs.reference and sp.params.housing.enabled
        expected = 6.3e-3 * sp.params.shaft.mass_kg / (2 * math.pi * 489.0 / 60.0) if "G 6.3" in name else 0.0
        assert unbalance_kg_m(sp.params) == pytest.approx(expected, rel=1e-12)
    assert specs["0.2mpa, G 6.3"].params.load_case.bearing_pressure_pa == 0.2e6


def test_rig_signal_sensitivity_run_is_one_run_through_run_case():
    """A housing-sensitivity run of the study (no constant-friction reference) goes through
    ``rotorbearing.case.run_case`` with ``CaseSpec.outputs``: one run, no replays, its measured housing
    record (10 kHz acquisition, the sensor model's default: the 0.1 s quick record gives about 1000
    samples) and the largest amplitude over all staves."""
    from rotorbearing.studies.rig_signal import case_spec, run_case

    spec = case_spec("zero-load", 87.0, "quick", {"mass_kg": 150.0}, reference=False)
    assert spec.params.housing.mass_kg == 150.0 and not spec.replay.enabled and not spec.outputs.reference
    out = run_case(spec)
    assert out["status"] == "success" and out["reference_status"] is None and "reference" not in out
    t_daq, a_daq = out["model"]
    assert abs(t_daq.size - 1000) <= 2 and np.all(np.isfinite(a_daq))
    assert np.median(np.diff(t_daq)) == pytest.approx(1e-4, rel=1e-9)
    assert out["model_stave_amplitude_m"] > 0.0


def test_rig_signal_preset_is_that_presets_model_with_the_housing():
    """``--preset NAME`` runs NAME's model (models/presets/calibrated_film.toml: water 1.0e-3 Pa s, the drive
    train, the re-identified mu0 0.765) with the housing added, for the model runs, S2's long records and
    the sensitivity runs alike, and writes beside the default's folder (results/rig_signal_calibrated_film)."""
    from rotorbearing.case import CaseSpec
    from rotorbearing.studies.rig_signal import DEFAULT_OUT, case_spec, harmonic_specs
    from rotorbearing.studies.preset_option import preset_out_dir

    bare = CaseSpec.from_preset("calibrated_film", "0.2mpa", 87.0).params
    specs = [case_spec("0.2mpa", 87.0, "calibrated_film"), *harmonic_specs(87.0, 4, "calibrated_film").values(),
             case_spec("0.2mpa", 87.0, "calibrated_film", {"mass_kg": 150.0}, reference=False)]
    for sp in specs:
        p = sp.params
        assert p.housing.enabled and not bare.housing.enabled
        assert p.stern_bearing.water_viscosity_pa_s == 1.0e-3 and p.drive.model == "train"
        assert p.friction_law == bare.friction_law and p.friction_law.base.mu0 == 0.765
        assert p.stave == bare.stave
    assert case_spec("0.2mpa", 87.0).params.stern_bearing.water_viscosity_pa_s == 0.0
    assert preset_out_dir(DEFAULT_OUT, "calibrated_film") == DEFAULT_OUT.parent / "rig_signal_calibrated_film"


def test_rig_signal_quick_with_another_preset_is_exit_2_before_computing(tmp_path, capsys):
    """--quick is the quick preset: with --preset calibrated_film it is refused (exit 2, both named), nothing
    written."""
    from rotorbearing.cli import main as cli_main

    out = tmp_path / "o"
    assert cli_main(["run", "rig-signal", "--quick", "--preset", "calibrated_film", "--out", str(out)]) == 2
    assert "--preset calibrated_film" in capsys.readouterr().err
    assert not out.exists()
