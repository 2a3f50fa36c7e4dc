"""The fiv-onset-map study through the sweep engine, quick 2 x 2 grid.

Expected values: the linear-stability boundary zeta_crit = -N mu'(v) / (2 sqrt(k m)) in closed
form, and the FIV verdicts that it predicts for points far from the boundary (zeta = 0.02 at
33 rpm is far below zeta_crit ~ 1.6; zeta = 1 at 141 rpm is far above zeta_crit ~ 0.06).
"""

import json
import math

import pytest

from rotorbearing.commands.run import load_scenario

pytestmark = pytest.mark.exudyn


def _scenario():
    return load_scenario("fiv-onset-map")


def test_critical_damping_ratio_closed_form():
    """zeta_crit for N = 1e4 N at 87 rpm equals -N mu'(v)/(2 sqrt(k m)) computed by hand, with the
    segment's stave scaled by its length."""
    from rotorbearing.friction import law_by_name
    from rotorbearing.multibody.params import MultibodyParams, SternBearingParams

    mod = _scenario()
    law = law_by_name("stribeck_viscous")
    v = math.pi * 0.185 * 87 / 60
    m = 0.25  # default stave: 0.25 kg over one of six segments, 1350 Hz
    k = m * (2 * math.pi * 1350.0) ** 2
    expected = -1e4 * law.dmu_dv(v) / (2 * math.sqrt(k * m))
    assert mod.critical_damping_ratio(1e4, 87.0, law, MultibodyParams()) == pytest.approx(expected, rel=1e-12)
    # four segments: each stave is 1.5x longer, so the same segment force needs 1/1.5 the damping ratio
    p4 = MultibodyParams(stern_bearing=SternBearingParams(n_segments=4))
    assert mod.critical_damping_ratio(1e4, 87.0, law, p4) == pytest.approx(expected / 1.5, rel=1e-12)


def test_critical_damping_ratio_reads_a_mean_speed_law_at_the_map_speed():
    """With ``law=None`` the map reads ``params``' own law at the speed of the point. A ``mean_speed`` law
    (the main job's, preset calibrated_film) is its base Stribeck law plus a constant g(V) at each speed, so
    its slope, and with it zeta_crit, is the base law's: -N (mu1 - mu0) a exp(-a v) / (2 sqrt(k m)) by hand
    at 87 rpm (g = 0) and at 489 rpm (g = 0.1010, where a law read without the speed would refuse).
    The law's name carries the term."""
    from rotorbearing.case import CaseSpec

    mod = _scenario()
    p = CaseSpec.from_preset("calibrated_film", "0.2mpa", 87.0).params
    b = p.friction_law.base
    m, k, _ = p.stave_modal()
    for n in (87.0, 489.0):
        v = math.pi * 0.185 * n / 60
        slope = -(b.mu0 - b.mu1) * b.a_s_m * math.exp(-b.a_s_m * v)
        expected = -1e4 * slope / (2 * math.sqrt(k * m))
        assert mod.critical_damping_ratio(1e4, n, None, p) == pytest.approx(expected, rel=1e-9)
    from rotorbearing.multibody.friction_law import describe_law

    assert describe_law(p, coefficients=False) == "stribeck + g(V)"
    assert describe_law(CaseSpec.from_preset("default", "0.2mpa", 87.0).params, coefficients=False) == "stribeck_viscous"


def test_quick_map_agrees_with_linear_stability_far_from_the_boundary(tmp_path):
    """The quick map writes its files; FIV is present at (33 rpm, zeta 0.02) and absent at (141 rpm, zeta 1)."""
    rc = _scenario().main(["--quick", "--out", str(tmp_path), "--no-progress", "--workers", "2"])
    assert rc == 0
    for name in ("summary.csv", "summary.json", "fiv_onset_map.png", "fiv_onset.json", "report.md"):
        assert (tmp_path / name).exists(), name
    cases = json.loads((tmp_path / "summary.json").read_text())["cases"]
    verdict = {(c["swept"]["operating.speed_rpm"], c["swept"]["stave.damping_ratio"]): c["result"]["fiv_present"]
               for c in cases}
    assert verdict[(33.0, 0.02)] is True
    assert verdict[(141.0, 1.0)] is False
    res = json.loads((tmp_path / "fiv_onset.json").read_text())
    assert res["critical_damping_ratio"]["33"] > 1.0 > res["critical_damping_ratio"]["141"]
