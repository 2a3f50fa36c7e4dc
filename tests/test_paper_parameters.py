"""The paper's reduced-model parameter set is declared once (rotorbearing.reduced.params.PAPER_PARAMETERS).

``models/paper_reduced.toml`` writes the paper's four cases out as data, one table per case; this
test shows that every value they share with the named set equals it, and that the defaults of
the paper system, the CLI and ``paper_case`` are the named set's (exact equality: the same
decimal literals, section 3.2 of the paper).
"""

from __future__ import annotations

import tomllib

import pytest

from rotorbearing.presets import model_path
from rotorbearing.reduced.params import PAPER_PARAMETERS as P


def _cases():
    with open(model_path("paper_reduced.toml"), "rb") as fh:
        return tomllib.load(fh)["cases"]


@pytest.mark.parametrize("name", sorted(_cases()))
def test_paper_cases_file_equals_the_named_set(name):
    c = _cases()[name]
    got = {"speed_m_s": c["operating_point"]["speed_m_s"], "q_s": c["friction"]["q_s"], "c0": c["friction"]["c0"],
           "mass_kg": c["oscillator"]["mass_kg"], "stiffness_n_m": c["oscillator"]["stiffness_n_m"],
           "damping_n_s_m": c["oscillator"]["damping_n_s_m"], "x0": tuple(c["x0"]), "t_end_s": c["t_end_s"]}
    diff = {k: (v, P[k]) for k, v in got.items() if v != P[k]}
    assert not diff, f"models/paper_reduced.toml [cases.{name}] differs from PAPER_PARAMETERS: {diff}"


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
