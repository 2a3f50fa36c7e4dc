"""A model with two contact bearings: the stern bearing and a second one at x = 2.5-2.8 m.

Expected values: the force balance of the shaft (the supports and both bearings carry the shaft's
weight rho A L g and the extra load p D L; a closed form), the sag of the 4.4 m span under its weight
(5 w L^4 / (384 E I) = 0.84 mm, more than the 0.25 mm clearance, so the second bearing carries load),
and the rules of the component list: every instance reports under its own name, both in the static
summaries and in the signals, and a name given twice is an error, never an overwrite.
"""

from __future__ import annotations

import numpy as np
import pytest

import rotorbearing as rb
from rotorbearing.multibody.build import build_multibody
from rotorbearing.multibody.component import Component
from rotorbearing.multibody.simulate import simulate_multibody
from rotorbearing.multibody.static import equilibrate

pytestmark = pytest.mark.exudyn

MID = {"kind": "contact_bearing", "name": "mid_bearing", "bearing": {"aft_end_m": 2.8, "length_m": 0.3,
                                                                      "n_segments": 2}}


def _params(**changes):
    p = rb.CaseSpec.from_preset("quick", "0.2mpa", 87.0).params
    return rb.override(p, {"components": [MID], **changes})


def _weight_and_load(p):
    s = p.shaft
    return s.density_kg_m3 * s.area_m2 * s.length_m * 9.81 + 0.2e6 * s.diameter_m * p.stern_bearing.length_m


def test_two_bearings_static_summaries_under_both_names():
    """Static: each bearing's summary under its name; the second carries load (the span sags more than
    the clearance); the supports and both bearings carry weight + load (1e-6); the hook of each bearing
    checks its own journal."""
    p = _params()
    built = build_multibody(p, friction=False)
    built.mbs.Assemble()
    r = equilibrate(built)
    assert r.converged
    stern, mid = r.components["stern_bearing"], r.components["mid_bearing"]
    assert len(stern["segment_forces_n"]) == 4 and len(mid["segment_forces_n"]) == 2
    assert mid["force_n"] > 100.0
    assert mid["segment_x_m"] == pytest.approx([2.575, 2.725], rel=1e-12)
    carried = stern["force_yz_n"][1] + mid["force_yz_n"][1] + r.forward_bearing_force_n[1]
    assert carried == pytest.approx(_weight_and_load(p), rel=1e-6)
    assert r.stern_bearing_force_n == pytest.approx(stern["force_n"], rel=1e-15)  # the legacy field is the stern's
    hooks = {c.name: c.divergence_check(built, 1e-3) for c in built.components}
    assert hooks["mid_bearing"](built.mbs, 0.0).startswith("mid_bearing: journal displacement")
    assert hooks["stern_bearing"](built.mbs, 0.0).startswith("journal displacement")
    assert hooks["shaft"] is None


def test_two_bearings_run_and_report_both():
    """A short run: both bearings' signals, the second's under its name (its staves, friction and normal
    forces); the second's mean normal force stays within 20 % of its static force, its mean friction torque brakes."""
    p = _params(**{"operating.record_s": 0.01, "operating.settle_s": 0.0})
    res = simulate_multibody(p)
    assert res.status == "success", res.message
    for key in ("normal_force", "normal_force_total", "friction_torque", "stave_x", "sliding_speed"):
        assert key in res.signals and f"mid_bearing.{key}" in res.signals
    assert res.signals["mid_bearing.normal_force"].shape[1] == 2
    assert res.signals["normal_force"].shape[1] == 4
    static_mid = res.info["static"]["components"]["mid_bearing"]["force_n"]
    assert np.mean(res.signals["mid_bearing.normal_force_total"]) == pytest.approx(static_mid, rel=0.2)
    assert np.mean(res.signals["mid_bearing.friction_torque"]) > 0.0  # it brakes the shaft too (on average)


class _Clash(Component):
    """A probe giving a signal named like the stern bearing's."""

    name = "clash"

    def add(self, mbs, built):
        return None

    def signals(self, built, t, keep, ts):
        return {"normal_force_total": (np.zeros(len(ts)), "N")}


def test_a_signal_name_given_twice_is_an_error_not_an_overwrite():
    """Two components giving one signal name: the run reports the clash instead of keeping one of them."""
    p = rb.override(rb.CaseSpec.from_preset("quick", "zero-load", 87.0).params,
                    {"operating.record_s": 0.002, "operating.settle_s": 0.0, "operating.ramp_s": 0.002})
    res = simulate_multibody(p, extra_components=(_Clash(),))
    assert res.status == "failed"
    assert "two components give the signal 'normal_force_total'" in res.message


def test_cli_simulate_reports_every_instance(tmp_path, capsys):
    """`rotorbearing simulate --params FILE --json` with a second bearing and a damper: the summary has
    both instances under their names (their one-dimensional signals' means), the second bearing's mean
    normal force within 20 % of its static force, the damper's mean stretch within 20 % of -m g / k."""
    import json

    from rotorbearing.cli import main

    f = tmp_path / "two.toml"
    f.write_text('[shaft]\nn_elements = 10\n[stern_bearing]\nn_segments = 4\n'
                 '[operating]\nramp_s = 0.02\nsettle_s = 0.0\nrecord_s = 0.01\n'
                 '[[components]]\nkind = "contact_bearing"\nname = "mid_bearing"\n'
                 'bearing = {aft_end_m = 2.8, length_m = 0.3, n_segments = 2}\n'
                 '[[components]]\nkind = "tuned_mass_damper"\nname = "tmd"\nposition_m = 1.5\nmass_kg = 20.0\n'
                 'stiffness_n_m = 2e6\ndamping_n_s_m = 2000.0\n')
    assert main(["simulate", "--params", str(f), "--load-case", "0.2mpa", "--json", "--no-progress"]) == 0
    out = json.loads(capsys.readouterr().out)
    parts = out["components"]
    assert set(parts) == {"mid_bearing", "tmd"}
    static = rb.load_params(f, load_case="0.2mpa")
    from rotorbearing.multibody.static import solve_static

    st = solve_static(static)
    assert parts["mid_bearing"]["normal_force_total"]["mean"] == pytest.approx(
        st.components["mid_bearing"]["force_n"], rel=0.2)
    assert parts["tmd"]["relative_z"]["mean"] == pytest.approx(-20.0 * 9.81 / 2e6, rel=0.2)
    assert parts["tmd"]["relative_z"]["unit"] == "m"
