"""The load-comparison campaign: files, consistency with statics, replay, resume.

The quick preset runs all 14 cases (7 speeds x 2 load cases, here 2 realizations each) on a coarse model; the
expected values are the static reactions of each load case (the time-mean normal force
of a stationary run must equal the static bearing reaction) and the reduced model's own
direct solution (a replayed signal must reproduce it).
"""

import csv
import json

import numpy as np
import pytest

from rotorbearing.campaign.load_comparison import LOAD_CASES, SPEEDS_RPM, campaign_params
from rotorbearing.fiv.replay import replay_reduced
from rotorbearing.commands.run import load_scenario

pytestmark = pytest.mark.exudyn


def _scenario():
    return load_scenario("load-comparison")


@pytest.fixture(scope="module")
def quick_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("load_comparison_quick")
    rc = _scenario().main(["--quick", "--out", str(out), "--no-progress", "--workers", "2", "--realizations", "2"])
    return out, rc


def test_quick_campaign_writes_every_file(quick_run):
    """Summary table, JSON, report and the key figures all exist after the quick campaign."""
    out, rc = quick_run
    assert rc == 0
    for name in ("summary.csv", "summary.json", "report.md", "figures/fig11_band_peak_vs_speed.png",
                 "figures/reduced_vs_multibody.png"):
        assert (out / name).stat().st_size > 0, name
    for lc in LOAD_CASES:
        for kind in ("spectrum", "time", "orbit"):
            assert (out / "figures" / f"{kind}_{lc}_87rpm.png").exists()
    report = (out / "report.md").read_text()
    assert "Verdict" in report and "Fig 11" in report


def test_summary_has_all_cases_and_static_mean_force(quick_run):
    """Both load cases at all seven speeds, two realizations each (one row per realization, indices 0 and 1);
    the time-mean total normal force of every realization equals the
    static stern-bearing reaction of its load case within 3 % (the friction forces' vertical components
    and the stick-slip asymmetry shift the dynamic mean slightly; measured below 1 %)."""
    out, _ = quick_run
    with open(out / "summary.csv") as fh:
        rows = list(csv.DictReader(fh))
    got = sorted((r["load_case"], float(r["speed_rpm"]), r["realization"]) for r in rows)
    assert got == sorted((lc, n, i) for lc in LOAD_CASES for n in SPEEDS_RPM for i in ("0", "1"))
    for r in rows:
        assert r["status"] == "success", r
        assert float(r["normal_force_mean_n"]) == pytest.approx(float(r["static_stern_bearing_force_n"]), rel=0.03)
    static = {r["load_case"]: float(r["static_stern_bearing_force_n"]) for r in rows}
    # 0.2 MPa adds 22.5 kN, most of it to the stern bearing (lever rule: 22.5 kN * 4.396/... about 22.7 kN)
    assert static["0.2mpa"] - static["zero-load"] == pytest.approx(22496.0, rel=0.05)


def test_resume_recomputes_only_missing(quick_run, tmp_path):
    """Removing one finished run-down chain (the quick preset's protocol: realization 1 of zero load, its seven
    speeds) and re-running recomputes that chain alone: 7 realizations run now, the other 21 cached."""
    out, _ = quick_run
    (out / "cases" / "zero-load_rundown_r1.json").unlink()
    mod = _scenario()
    rc = mod.main(["--quick", "--out", str(out), "--no-progress", "--workers", "1", "--realizations", "2"])
    assert rc == 0
    summary = json.loads((out / "summary.json").read_text())
    assert set(summary["cases"]) == {f"{lc}_{n:g}rpm" for lc in LOAD_CASES for n in SPEEDS_RPM}
    report = (out / "report.md").read_text()
    assert "realizations run now / found from earlier runs: 7 / 21" in report
    assert summary["cases"]["zero-load_141rpm"]["completed"] == 2


def test_replay_of_synthetic_signal_matches_direct_run():
    """A sampled sine normal force replayed through the reduced model reproduces the reduced model
    driven directly by the same sine (cubic-spline interpolation error at 20 kHz sampling of a
    25 Hz signal is ~1e-9 relative, so 1e-4 on amplitudes is loose)."""
    from rotorbearing.friction import law_by_name
    from rotorbearing.reduced.model import build_reduced
    from rotorbearing.reduced.normal_force import SineNormal
    from rotorbearing.reduced.params import OscillatorParams, ReducedSolverSettings
    from rotorbearing.reduced.solve import simulate_reduced
    from rotorbearing.units import rpm_to_rad_s

    params = campaign_params("zero-load", 87.0, "quick")
    law = law_by_name("stribeck_viscous")
    t = np.arange(0, 0.02, 1 / 20000.0)
    mean, amp, w = 3000.0, 150.0, 2 * np.pi * 25.0
    n = mean + amp * np.sin(w * t)
    rep = replay_reduced(t, n, (0.0, 0.0), params, law, rtol=1e-8)
    m, k, c = params.stave_modal()  # the quick preset's segment stave
    osc = OscillatorParams(mass_kg=m, stiffness_n_m=k, damping_n_s_m=c)
    v = float(rpm_to_rad_s(87.0)) * params.shaft.radius_m
    direct = simulate_reduced(
        build_reduced(osc, law, SineNormal(mean, amp, w), v, v_reg_m_s=params.solver.friction_v_reg_m_s),
        (0.0, 0.0), ReducedSolverSettings(t_end_s=float(t[-1]), method="reference", rtol=1e-8, n_samples=t.size))
    amp_direct = 0.5 * np.ptp(direct["x"][t.size // 2:])
    assert rep.recorded.status == "success"
    assert rep.recorded.amplitude_m == pytest.approx(amp_direct, rel=1e-4)
    # the sine fit of a pure sine is the sine itself
    assert rep.fitted_normal_force.amplitude_n == pytest.approx(amp, rel=1e-6)
    assert rep.fitted_normal_force.frequency_hz == pytest.approx(25.0, rel=1e-6)
    assert rep.sine_fit.amplitude_m == pytest.approx(amp_direct, rel=1e-4)
