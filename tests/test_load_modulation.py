"""Normal-load modulation of the nonlinear stave: rotorbearing.reduced.modulation.

Expected values come from the equations, not from earlier runs: with eps = 0 the sine normal
force is the constant force term by term; the fast-modulation limit is compared with the
averaging prediction derived in the module docstring (eq 4 with the fast motion of eq 2).
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from rotorbearing._validation import ParameterError
from rotorbearing.campaign.load_comparison import campaign_params
from rotorbearing.multibody.build import resolve_friction_law
from rotorbearing.reduced import modulation as mo
from rotorbearing.studies.load_modulation_map import quick_modulation_settings

#: Mean normal force of the most loaded segment, results/load_comparison/summary.csv
#: (segment_force_mean_n): zero load 22 rpm and 87 rpm, 0.2 MPa 87 rpm [N].
N0_ZERO_22 = 3635.74
N0_ZERO_87 = 3737.42
N0_LOAD_87 = 7948.68


@pytest.fixture(scope="module")
def law():
    return resolve_friction_law(campaign_params("zero-load", 22.0).friction_law)


def test_eps_zero_is_the_constant_force_stave(law):
    """eps = 0: N0 (1 + 0 sin(w t)) is N0 exactly, so the compiled run equals that of the
    ConstantNormal stave sample by sample (same integrator, same steps) for any w."""
    from rotorbearing.reduced.compiled import integrate_compiled
    from rotorbearing.reduced.model import ReducedSystem
    from rotorbearing.reduced.normal_force import ConstantNormal

    p = campaign_params("zero-load", 22.0)
    m, k, _ = p.stave_modal()
    t = np.arange(0.0, 0.03, 5e-5)
    const = ReducedSystem.from_multibody_stave(p, law, ConstantNormal(N0_ZERO_22))
    x0 = (N0_ZERO_22 * float(const.mu(const.speed_m_s)) / k, 1e-3)
    rc = integrate_compiled(const, x0, t, rtol=mo.MAP_RTOL)
    for ratio in (0.01, 1.0, 10.0):
        rs = integrate_compiled(mo.stave_system(p, law, N0_ZERO_22, 0.0, ratio * math.sqrt(k / m)), x0, t,
                                rtol=mo.MAP_RTOL)
        assert rs.status == rc.status == "success"
        np.testing.assert_array_equal(rs.x, rc.x)
        np.testing.assert_array_equal(rs.xdot, rc.xdot)
    # and the map's eps = 0 point is the stick-slip of the constant-force stave (sliding is unstable)
    pt = mo.map_point(p, law, N0_ZERO_22, 0.0, 1.0, quick_modulation_settings())
    assert pt["stick_fraction"] > 0.1 and pt["fiv_present"] and pt["contact"] == "stick-slip"
    assert mo.constant_force_growth_rate(p, law, N0_ZERO_22) > 0.0


@pytest.mark.parametrize("load_case,speed,n0", [("zero-load", 22.0, N0_ZERO_22), ("zero-load", 87.0, N0_ZERO_87),
                                                ("0.2mpa", 87.0, N0_LOAD_87)])
@pytest.mark.parametrize("eps", [0.1, 0.5])
def test_fast_modulation_limit_against_averaging(law, load_case, speed, n0, eps):
    """w = 10 w_stave: the Floquet growth rate of the simulated sliding orbit against averaging.

    First order (module docstring): fast modulation does nothing, so the growth rate is the
    constant-force -(c + N0 mu'(v)) / (2 m) to within the second-order term, stated here as
    0.2 % of it (V = eps N0 mu / (m w) <= 0.03 m/s against the Stribeck scale 1/a = 0.32 m/s:
    (V a)^2 / 4 ~ 2e-3). Second order: eq (4) with the fast motion of eq (2) predicts the change
    itself; tolerance 1 % of the change plus 1e-7 of the rate (measured: at most 0.3 % and 3e-9).
    The Floquet pair must be complex (eq 4 is then exact) and the orbit must never stick.
    """
    p = campaign_params(load_case, speed)
    m, k, _ = p.stave_modal()
    w = 10.0 * math.sqrt(k / m)
    s0 = mo.constant_force_growth_rate(p, law, n0)
    fl = mo.floquet_growth_rate(p, law, n0, eps, w)
    av = mo.averaged_growth_rate(p, law, n0, eps, w)
    assert fl["complex_pair"] and fl["slips"] and fl["residual"] < 1e-9
    sig = fl["growth_rate_1_s"]
    assert abs(sig - s0) <= 2e-3 * abs(s0)
    assert abs(sig - av) <= 0.01 * abs(sig - s0) + 1e-7 * abs(s0)
    # Liouville on the computed orbit is the same number (complex pair)
    assert fl["liouville_growth_rate_1_s"] == pytest.approx(sig, rel=1e-6)


def test_fast_modulation_limit_with_real_multipliers(law):
    """0.2 MPa, 22 rpm: damping ratio of steady sliding below -1, so the multipliers are real and the
    growth rate is the larger root of m s^2 + d s + k (22834 1/s at eps = 0). w = 10 w_stave,
    eps = 0.1: first order, the simulated rate is the constant-force one within 1e-3 of it (measured
    3e-4); averaging (the averaged oscillator) gets the direction and size of the second-order change
    only to 30 % of it (measured 22 %): eq (4) fixes the product of real multipliers, not their split.
    """
    p = campaign_params("0.2mpa", 22.0)
    m, k, c = p.stave_modal()
    n0 = 7879.01  # summary.csv segment_force_mean_n, 0.2mpa 22 rpm
    s0 = mo.constant_force_growth_rate(p, law, n0)
    system = mo.stave_system(p, law, n0)
    d0 = c + n0 * float(system.dmu(system.speed_m_s, n0))
    assert s0 == pytest.approx(mo.growth_rate_from_damping(m, k, d0), rel=1e-12) and d0**2 > 4 * k * m
    fl = mo.floquet_growth_rate(p, law, n0, 0.1, 10.0 * math.sqrt(k / m))
    av = mo.averaged_growth_rate(p, law, n0, 0.1, 10.0 * math.sqrt(k / m))
    assert not fl["complex_pair"]
    sig = fl["growth_rate_1_s"]
    assert abs(sig - s0) <= 1e-3 * s0
    assert abs(sig - av) <= 0.3 * abs(sig - s0)


def test_averaging_at_eps_zero_is_the_constant_force_rate(law):
    """eps = 0: V = 0 and eq (4) is -(c + N0 mu'(v)) / (2 m) exactly."""
    p = campaign_params("zero-load", 43.0)
    assert mo.fast_velocity_amplitude(p, law, 3700.0, 0.0, 1e5)[0] == 0.0
    assert mo.averaged_growth_rate(p, law, 3700.0, 0.0, 1e5) == pytest.approx(
        mo.constant_force_growth_rate(p, law, 3700.0), rel=1e-14)


def test_settings_are_validated():
    """Bad grids and run settings name the parameter."""
    with pytest.raises(ParameterError, match="eps_values"):
        mo.ModulationMapSettings(eps_values=(0.0, 1.5))
    with pytest.raises(ParameterError, match="ratio_values"):
        mo.ModulationMapSettings(ratio_values=(1.0, 0.5))
    with pytest.raises(ParameterError, match="load_cases"):
        mo.ModulationMapSettings(load_cases=("heavy",))
    with pytest.raises(ParameterError, match="record_s"):
        mo.ModulationMapSettings(record_s=0.01)


def test_quick_scenario_writes_its_files(tmp_path):
    """``rotorbearing run load-modulation-map --quick``: summary, figure and report; the quick grid's
    eps = 0 points are stick-slip and FIV (steady sliding is unstable at 87 rpm), and the campaign
    case of that load and speed is on the map at eps = A / N0 from summary.csv."""
    from rotorbearing.commands.run import load_scenario

    assert load_scenario("load-modulation-map").main(["--quick", "--out", str(tmp_path)]) == 0
    for name in ("summary.json", "report.md", "map_zero-load_87rpm.png"):
        assert (tmp_path / name).stat().st_size > 0
    s = json.loads((tmp_path / "summary.json").read_text())
    pts = s["maps"]["zero-load 87 rpm"]["points"]
    assert len(pts) == 4
    assert all(q["fiv_present"] and q["stick_fraction"] > 0 for q in pts if q["eps"] == 0.0)
    (c,) = s["campaign_points"]
    import csv

    from rotorbearing.studies.load_modulation_map import DEFAULT_CAMPAIGN

    with open(DEFAULT_CAMPAIGN, newline="", encoding="utf-8") as fh:  # the committed campaign, realization 0
        (row,) = [r for r in csv.DictReader(fh) if r["load_case"] == "zero-load" and float(r["speed_rpm"]) == 87.0
                  and r.get("realization", "0") in ("", "0")]
    n0 = float(row["segment_force_mean_n"])
    assert c["eps"] == pytest.approx(abs(float(row["segment_sine_fit_amplitude_n"])) / n0, rel=1e-6)
    assert c["ratio"] == pytest.approx(2.0 * math.pi * float(row["segment_sine_fit_hz"]) / (2.0 * math.pi * 1350.0), rel=1e-6)


def test_read_campaign_takes_one_row_per_case(tmp_path):
    """An ensemble campaign's summary.csv has a row per realization: each case is read once, from
    its realization 0 (eps = |sine-fit amplitude| / N0 by hand: 50 / 1000 = 0.05); a campaign of single
    records (no realization column) is read row by row."""
    from rotorbearing.studies.load_modulation_map import read_campaign

    head = "load_case,speed_rpm,segment_force_mean_n,segment_sine_fit_amplitude_n,segment_sine_fit_hz,fiv_present,regime"
    rows = ["0.2mpa,87,1000,-50,1.5,yes,chaotic", "0.2mpa,87,1200,60,1.4,yes,chaotic"]
    ens = tmp_path / "ens.csv"
    ens.write_text(head + ",realization\n" + rows[0] + ",0\n" + rows[1] + ",1\n", encoding="utf-8")
    got = read_campaign(ens)
    assert len(got) == 1 and got[0]["n0_n"] == 1000.0 and abs(got[0]["eps"] - 0.05) < 1e-15
    single = tmp_path / "single.csv"
    single.write_text(head + "\n" + "\n".join(rows) + "\n", encoding="utf-8")
    assert [r["n0_n"] for r in read_campaign(single)] == [1000.0, 1200.0]
