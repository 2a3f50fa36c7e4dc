"""The friction-law record ``kind = "mean_speed"`` (rotorbearing.multibody.friction_law.MeanSpeedLaw).

``mu(v_rel; V) = mu_base(v_rel) + g(V)``: the base law of the stave's instantaneous sliding speed plus a
term of the journal's surface speed ``V = pi D n / 60`` at the operating speed, ``g`` the PCHIP through the
term's nodes, held beyond them. Expected values are the closed forms of the base laws written out here, the
identity where ``g = 0`` and the parameter rules of the record's docstring.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from rotorbearing import ParameterError
from rotorbearing.multibody.friction_law import MeanSpeedLaw, friction_law_record, resolve_friction_law
from rotorbearing.units import rpm_to_surface_speed

STRIBECK = {"kind": "stribeck", "mu0": 0.765, "mu1": 0.010, "a_s_m": 1.108}
#: The term of the calibrated_film preset's law: 0 up to 222 rpm, Table 1 less the base law at 423 and 489 rpm.
V_NODES = [0.0, 2.150421, 4.09742, 4.73674]  # 222 rpm rounded up, 423, 489 rpm [m/s]
G_NODES = [0.0, 0.0, 0.0949, 0.1010]


def _record(base=STRIBECK, v=V_NODES, g=G_NODES):
    return friction_law_record({"kind": "mean_speed", "base": base, "v_nodes_m_s": v, "mu_nodes": g})


def test_where_the_term_is_zero_the_law_is_the_base_record_itself():
    """PCHIP through equal nodes is flat (Fritsch-Carlson sets the slope 0 where a side is flat), so at
    22-222 rpm ``g`` is exactly 0 and the law is the base record: the same kernel, bit for bit, as the base
    law's (so the campaign's 22-141 rpm cases are unchanged by the term)."""
    rec = _record()
    base = friction_law_record(STRIBECK)
    for n in (22.0, 87.0, 141.0, 196.0, 222.0):
        v = float(rpm_to_surface_speed(n))
        assert rec.term(v) == 0.0
        assert rec.at_speed(v) == base
        code, coef = resolve_friction_law(rec, speed_m_s=v).kernel()
        code0, coef0 = base.law().kernel()
        assert code == code0 and np.array_equal(coef, coef0)


@pytest.mark.parametrize("base, closed", [
    (STRIBECK, lambda v: 0.010 + 0.755 * math.exp(-1.108 * v)),
    ({"kind": "quadratic", "c0": 0.3, "c1": -0.05, "c2": 0.004, "variable": "m_s"}, lambda v: 0.3 - 0.05 * v + 0.004 * v * v),
    ({"kind": "pchip", "v_nodes_m_s": [0.0, 1.0, 3.0], "mu_nodes": [0.5, 0.2, 0.05]}, None),
])
def test_the_law_at_a_speed_is_the_base_law_shifted_by_the_term(base, closed):
    """At the nodes of 423 and 489 rpm the term is its node value (0.0949, 0.1010), and the
    law of every sliding speed is the base law plus it (the base's closed form; for the table law the base
    record's own law), 1e-12; its slope dmu/dv is the base law's (the term is constant in the sliding speed)."""
    rec = _record(base)
    plain = friction_law_record(base).law()
    for V, g in ((4.09742, 0.0949), (4.73674, 0.1010)):
        assert rec.term(V) == pytest.approx(g, abs=1e-12)
        law = rec.law(V)
        for v in (0.05, 0.5, 1.5, 2.5):
            want = (closed(v) if closed is not None else float(plain.mu(v))) + g
            assert float(law.mu(v)) == pytest.approx(want, abs=1e-12)
            assert float(law.dmu_dv(v)) == pytest.approx(float(plain.dmu_dv(v)), abs=1e-12)


def test_the_term_is_held_beyond_its_end_nodes_and_monotone_between():
    """``g`` is clipped to its end nodes (1.0 m/s over the last: the 489 rpm value) and, a shape-preserving
    cubic through rising nodes, rises monotonically from 222 to 489 rpm without overshoot."""
    rec = _record()
    assert rec.term(6.0) == pytest.approx(0.1010, abs=1e-12)
    v = np.linspace(2.150421, 4.73674, 200)
    g = np.array([rec.term(x) for x in v])
    assert np.all(np.diff(g) >= -1e-15) and g.min() >= 0.0 and g.max() <= 0.1010 + 1e-12


@pytest.mark.parametrize("speed", [None, -1.0, float("nan")])
def test_the_law_without_an_operating_speed_is_a_parameter_error(speed):
    """The shift needs the journal speed: asked without one (or a negative or NaN one) the record refuses,
    naming its kind, rather than return the base law silently."""
    with pytest.raises(ParameterError, match="mean_speed.*operating surface speed"):
        resolve_friction_law(_record(), speed_m_s=speed)


@pytest.mark.parametrize("table, message", [
    ({"base": STRIBECK, "v_nodes_m_s": [0.0], "mu_nodes": [0.0]}, "at least 2 nodes"),
    ({"base": STRIBECK, "v_nodes_m_s": [0.0, 1.0], "mu_nodes": [0.0]}, "as many values"),
    ({"base": STRIBECK, "v_nodes_m_s": [1.0, 1.0], "mu_nodes": [0.0, 0.1]}, "strictly increasing"),
    ({"base": STRIBECK, "v_nodes_m_s": [-1.0, 1.0], "mu_nodes": [0.0, 0.1]}, ">= 0"),
    ({"base": STRIBECK, "v_nodes_m_s": [0.0, 1.0], "mu_nodes": [0.0, -0.1]}, r"in \[0, 1\]"),
    ({"base": STRIBECK, "v_nodes_m_s": "0 1", "mu_nodes": [0.0, 0.1]}, "list of numbers"),
    ({"base": {"kind": "stribeck", "mu0": -1.0, "mu1": 0.01, "a_s_m": 1.0}, "v_nodes_m_s": [0.0, 1.0],
      "mu_nodes": [0.0, 0.1]}, "mu0"),
    ({"base": {"kind": "mean_speed"}, "v_nodes_m_s": [0.0, 1.0], "mu_nodes": [0.0, 0.1]}, "cannot be the base"),
    ({"base": "best", "v_nodes_m_s": [0.0, 1.0], "mu_nodes": [0.0, 0.1]}, "friction_law.base"),
    ({"base": STRIBECK, "v_nodes_m_s": [0.0, 1.0], "mu_nodes": [0.0, 0.1], "scale": 2.0}, "unknown parameter"),
])
def test_a_bad_mean_speed_record_names_its_field(table, message):
    """Each rule of MeanSpeedLaw's docstring, and its base law's own checks, refused with the field named."""
    with pytest.raises(ParameterError, match=message):
        friction_law_record({"kind": "mean_speed", **table})


def test_the_record_round_trips_through_its_dict_and_is_hashable():
    """A preset's TOML table -> record -> ``dataclasses.asdict`` (what a summary stores) -> record is the
    same record, and it is hashable (the steady-sliding solver caches kernels by record)."""
    import dataclasses

    rec = _record()
    assert friction_law_record(dataclasses.asdict(rec)) == rec
    assert isinstance(rec, MeanSpeedLaw) and hash(rec) == hash(_record())


def test_the_steady_sliding_solver_reads_the_term_at_the_speed_it_analyses():
    """rotorbearing.stability.steady.steady_sliding(params, speed) takes the speed apart from the parameters'
    operating speed: with calibrated_film's law (imposed spin, the solver's model) built at 87 rpm and solved at
    489 rpm, every segment's mu is the base law at 489 rpm's belt speed plus the term there, 0.013969 + 0.1010
    (closed form, 1e-5: the regularised sign at a sliding speed far above v_reg); solved at 87 rpm it is the
    base law alone, 0.010 + 0.755 exp(-1.108 x 0.8427)."""
    from rotorbearing.case import CaseSpec
    from rotorbearing.stability.steady import steady_sliding

    params = CaseSpec.from_preset("calibrated_film", "0.2mpa", 87.0, {"drive": {"model": "imposed"}}).params
    for n, term in ((489.0, 0.1010), (87.0, 0.0)):
        v = float(rpm_to_surface_speed(n))
        mu = steady_sliding(params, n).friction_coefficient
        assert np.allclose(mu, 0.010 + 0.755 * math.exp(-1.108 * v) + term, atol=1e-5), (n, mu)


def test_the_campaign_summary_names_the_mean_speed_term_in_its_calibration_entry():
    """summary.json's ``calibration`` entry (rotorbearing.studies.load_comparison._calibration_entry) carries, beside
    the joint calibration record (identified parameters with ranges and sources, Table 1 residuals), the preset's
    mean-speed term with its nodes (calibrated_film's 0.0949, 0.1010 and the main job calibrated_film_tight's
    0.0945, 0.1008 at 423 / 489 rpm's belt speeds; full carries the main job's) and the method; the default model
    has none (None). And the committed summaries of both campaigns have it."""
    import json
    from pathlib import Path

    from rotorbearing.studies.load_comparison import _calibration_entry

    film, default = _calibration_entry("calibrated_film"), _calibration_entry("default")
    tight, full = _calibration_entry("calibrated_film_tight"), _calibration_entry("full")
    assert film["mean_speed_term"]["v_nodes_m_s"] == V_NODES and film["mean_speed_term"]["mu_nodes"] == G_NODES
    assert tight["mean_speed_term"]["v_nodes_m_s"] == V_NODES
    assert tight["mean_speed_term"]["mu_nodes"] == [0.0, 0.0, 0.0945, 0.1008] and full == tight
    assert "closed form" in film["mean_speed_term"]["method"] and default["mean_speed_term"] is None
    assert film["model_differs"] == {"mu0": 0.765} and tight["model_differs"] == {"mu0": 0.810}
    assert set(film["parameters"]) >= {"mu0", "mu1", "a_s_m"}
    assert all("range" in p and "source" in p for p in film["parameters"].values()) and film["table1_residuals"]
    root = Path(__file__).resolve().parents[1] / "results"
    for name, entry in (("load_comparison_calibrated_film", film), ("load_comparison_calibrated_film_tight", tight)):
        committed = json.loads((root / name / "summary.json").read_text())["calibration"]
        assert committed["mean_speed_term"] == entry["mean_speed_term"], name
