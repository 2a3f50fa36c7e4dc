"""The paper's reduced-model parameter set is declared once, as data, and read into one record.

``[parameters.paper]`` of ``models/paper_reduced.toml`` declares the set; the code reads it as
``rotorbearing.reduced.params.PAPER_PARAMETERS``, a ``ReducedParams`` (the reduced model's one parameter
record, which the sweep record extends and the regime map holds). The file's four cases name the set
(``parameters = "paper"``) and state only their normal force. These tests show that the record equals the
table of the file, read independently with ``tomllib`` (and the intercept of eq 8 for C0); that every value
the cases share with the set equals it (read through the loader) and that the cases repeat none of its
values; and that the defaults of the paper system, the CLI, ``paper_case`` and the regime-map and sweep
records are the set's (exact equality: the same decimal literals, section 3.2 of the paper). The allowed
range of each quantity is one entry of ``rotorbearing.ranges.REDUCED_RANGES``, shared by the parameter
records, the command line and sweeps.
"""

from __future__ import annotations

import tomllib

import pytest

from rotorbearing.presets import model_path
from rotorbearing.reduced.normal_force import PaperNormal
from rotorbearing.reduced.params import PAPER_PARAMETERS as P
from rotorbearing.reduced.params import LinearizedFriction, ReducedOperatingPoint, ReducedParams, ReducedSolverSettings
from rotorbearing.reduced.regime_map import RegimeMapParams


def _raw():
    with open(model_path("paper_reduced.toml"), "rb") as fh:
        return tomllib.load(fh)


def _raw_cases():
    return _raw()["cases"]


def test_the_record_is_the_files_table():
    """PAPER_PARAMETERS field by field against [parameters.paper] read with tomllib; C0 is eq (8)'s 0.409."""
    from dataclasses import fields

    table = _raw()["parameters"]["paper"]
    assert "c0" not in table and P.c0 == 0.409
    for f in fields(ReducedParams):
        if f.name != "c0":
            want = tuple(table[f.name]) if f.name == "x0" else table[f.name]
            assert getattr(P, f.name) == want, f.name
    assert ReducedParams() == P   # the record's defaults are the set


def _cases():
    from rotorbearing.reduced.params import load_cases_toml

    return load_cases_toml(model_path("paper_reduced.toml"))


@pytest.mark.parametrize("name", sorted(_raw_cases()))
def test_paper_cases_file_equals_the_named_set(name):
    c = _cases()[name]
    got = {"speed_m_s": c.operating_point.speed_m_s, "q_s": c.friction.q_s, "c0": c.friction.c0,
           "mass_kg": c.oscillator.mass_kg, "stiffness_n_m": c.oscillator.stiffness_n_m,
           "damping_n_s_m": c.oscillator.damping_n_s_m, "x0": tuple(c.x0), "t_end_s": c.t_end_s}
    diff = {k: (v, getattr(P, k)) for k, v in got.items() if v != getattr(P, k)}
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
    assert (a.friction.q_s, a.friction.c0, a.normal.amplitude) == (-0.5, P.c0, P.amplitude)


@pytest.mark.parametrize("field, bad, build", [
    ("q_s", 20.0, lambda v: LinearizedFriction(0.4, v)),
    ("q_s", 20.0, lambda v: ReducedParams(q_s=v)),
    ("n0", float("nan"), lambda v: ReducedParams(n0=v)),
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
    assert build(hi if hi is not None else (lo or 0.0) + 1.0) is not None


def test_defaults_read_the_named_set():
    from rotorbearing.commands.reduced import add_parser
    from rotorbearing.reduced.model import paper_system
    from rotorbearing.reduced.study import paper_case
    import argparse

    s = paper_system()
    assert (s.speed_m_s, s.friction.q_s, s.friction.c0) == (P.speed_m_s, P.q_s, P.c0)
    assert s.oscillator == P.oscillator
    case = paper_case()
    assert (case.friction.q_s, case.friction.c0, case.operating_point.speed_m_s) == (P.q_s, P.c0, P.speed_m_s)
    assert tuple(case.x0) == P.x0 and case.t_end_s == P.t_end_s
    parser = argparse.ArgumentParser()
    add_parser(parser.add_subparsers())
    args = parser.parse_args(["reduced"])
    assert (args.speed, args.slope, args.c0, tuple(args.x0), args.t_end) == (
        P.speed_m_s, P.q_s, P.c0, P.x0, P.t_end_s)
    from rotorbearing.sweep.cases import ReducedSweepParams

    assert RegimeMapParams().model is P
    sweep = ReducedSweepParams()
    assert isinstance(sweep, ReducedParams)
    assert {f: getattr(sweep, f) for f in P.__dataclass_fields__ if f != "amplitude"} == {
        f: getattr(P, f) for f in P.__dataclass_fields__ if f != "amplitude"}
    assert sweep.amplitude == _raw_cases()["fig8"]["normal"]["amplitude"]  # the sweep's default is Fig 8


def test_a_file_may_declare_its_own_set(tmp_path):
    """A [parameters.<name>] table of a case file is a named set for its cases; unknown keys are an error."""
    from rotorbearing import ParameterError
    from rotorbearing.reduced.params import load_cases_toml

    f = tmp_path / "c.toml"
    f.write_text('[parameters.slow]\nspeed_m_s = 0.2\n[cases.a]\nparameters = "slow"\n[cases.a.normal]\nkind = "paper"\n')
    (a,) = load_cases_toml(f).values()
    assert (a.operating_point.speed_m_s, a.friction.c0, a.normal.amplitude) == (0.2, P.c0, P.amplitude)
    f.write_text('[parameters.slow]\nspeed = 0.2\n[cases.a]\nparameters = "slow"\n[cases.a.normal]\nkind = "paper"\n')
    with pytest.raises(ParameterError, match=r"\[parameters.slow\].*speed"):
        load_cases_toml(f)
