"""The paper's reduced-model parameter set is declared once (rotorbearing.reduced.params.PAPER_PARAMETERS).

``models/paper_reduced.toml`` holds the paper's four cases, each naming the set (``parameters =
"paper"``) and stating only its normal force; this test shows that every value they share with the
named set equals it (read through the loader), that the file repeats none of the set's values, and
that the defaults of the paper system, the CLI, ``paper_case`` and the regime-map and sweep records
are the named set's (exact equality: the same decimal literals, section 3.2 of the paper). The
allowed range of each quantity is one entry of ``rotorbearing.ranges.REDUCED_RANGES``, shared by the
parameter records, the command line and sweeps.
"""

from __future__ import annotations

import tomllib

import pytest

from rotorbearing.presets import model_path
from rotorbearing.reduced.normal_force import PaperNormal
from rotorbearing.reduced.params import PAPER_PARAMETERS as P
from rotorbearing.reduced.params import LinearizedFriction, ReducedOperatingPoint, ReducedSolverSettings
from rotorbearing.reduced.regime_map import RegimeMapParams


def _raw_cases():
    with open(model_path("paper_reduced.toml"), "rb") as fh:
        return tomllib.load(fh)["cases"]


def _cases():
    from rotorbearing.reduced.params import load_cases_toml

    return load_cases_toml(model_path("paper_reduced.toml"))


@pytest.mark.parametrize("name", sorted(_raw_cases()))
def test_paper_cases_file_equals_the_named_set(name):
    c = _cases()[name]
    got = {"speed_m_s": c.operating_point.speed_m_s, "q_s": c.friction.q_s, "c0": c.friction.c0,
           "mass_kg": c.oscillator.mass_kg, "stiffness_n_m": c.oscillator.stiffness_n_m,
           "damping_n_s_m": c.oscillator.damping_n_s_m, "x0": tuple(c.x0), "t_end_s": c.t_end_s}
    diff = {k: (v, P[k]) for k, v in got.items() if v != P[k]}
    assert not diff, f"models/paper_reduced.toml [cases.{name}] differs from PAPER_PARAMETERS: {diff}"
    raw = _raw_cases()[name]
    assert raw["parameters"] == "paper"
    assert set(raw) <= {"description", "source", "parameters", "unit_system", "normal"}  # no repeated set values


def test_paper_cases_normal_forces_are_the_papers():
    """Figs 6-9 (section 3.2): y_j = 1; A = 1, w = 10; A = 10, w = 10; A = 10, w = 100 (w in rad/s), K_b = 1."""
    c = _cases()
    assert c["fig6"].normal.kind == "constant" and c["fig6"].normal.n0_n == 1.0
    got = {n: (c[n].normal.k_b, c[n].normal.amplitude, c[n].normal.omega_rad_s) for n in ("fig7", "fig8", "fig9")}
    assert got == {"fig7": (1.0, 1.0, 10.0), "fig8": (1.0, 10.0, 10.0), "fig9": (1.0, 10.0, 100.0)}


def test_a_case_names_a_known_set(tmp_path):
    from rotorbearing import ParameterError
    from rotorbearing.reduced.params import load_cases_toml

    f = tmp_path / "c.toml"
    f.write_text('[cases.a]\nparameters = "papr"\n[cases.a.normal]\nkind = "paper"\n')
    with pytest.raises(ParameterError, match="papr"):
        load_cases_toml(f)
    f.write_text('[cases.a]\nparameters = "paper"\n[cases.a.normal]\nkind = "paper"\n[cases.a.friction]\nq_s = -0.5\n')
    (a,) = load_cases_toml(f).values()
    assert (a.friction.q_s, a.friction.c0, a.normal.amplitude) == (-0.5, P["c0"], P["amplitude"])


@pytest.mark.parametrize("field, bad, build", [
    ("q_s", 20.0, lambda v: LinearizedFriction(0.4, v)),
    ("q_s", 20.0, lambda v: RegimeMapParams(q_s=v)),
    ("speed_m_s", 2e3, lambda v: ReducedOperatingPoint(v)),
    ("amplitude", -1.0, lambda v: PaperNormal(1.0, v, 10.0)),
    ("t_end_s", 2e4, lambda v: ReducedSolverSettings(t_end_s=v)),
])
def test_one_range_per_quantity(field, bad, build):
    """The records refuse what ``rotorbearing reduced`` and sweeps refuse, with the same range in the message
    (:data:`rotorbearing.ranges.REDUCED_RANGES`)."""
    from rotorbearing import ParameterError
    from rotorbearing.ranges import REDUCED_RANGES, check_reduced

    with pytest.raises(ParameterError) as rec:
        build(bad)
    with pytest.raises(ParameterError) as cli:
        check_reduced(field, bad)
    assert str(rec.value) == str(cli.value) and field in str(rec.value)
    lo, hi, _ = REDUCED_RANGES[field]
    assert build(hi if hi is not None else lo + 1.0) is not None


def test_defaults_read_the_named_set():
    from rotorbearing.commands.reduced import add_parser
    from rotorbearing.reduced.model import PAPER_C0, PAPER_Q_S, PAPER_SPEED_M_S, paper_system
    from rotorbearing.reduced.study import paper_case
    import argparse

    assert (PAPER_SPEED_M_S, PAPER_Q_S, PAPER_C0) == (P["speed_m_s"], P["q_s"], P["c0"])
    s = paper_system()
    assert (s.speed_m_s, s.friction.q_s, s.friction.c0) == (P["speed_m_s"], P["q_s"], P["c0"])
    case = paper_case()
    assert (case.friction.q_s, case.friction.c0, case.operating_point.speed_m_s) == (P["q_s"], P["c0"], P["speed_m_s"])
    assert tuple(case.x0) == P["x0"] and case.t_end_s == P["t_end_s"]
    parser = argparse.ArgumentParser()
    add_parser(parser.add_subparsers())
    args = parser.parse_args(["reduced"])
    assert (args.speed, args.slope, args.c0, tuple(args.x0), args.t_end) == (
        P["speed_m_s"], P["q_s"], P["c0"], P["x0"], P["t_end_s"])
    from rotorbearing.sweep.cases import ReducedSweepParams

    for rec in (RegimeMapParams(), ReducedSweepParams()):
        assert (rec.k_b, rec.mass_kg, rec.stiffness_n_m, rec.damping_n_s_m) == (
            P["k_b"], P["mass_kg"], P["stiffness_n_m"], P["damping_n_s_m"])
