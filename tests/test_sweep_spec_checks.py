"""Sweep specs are checked completely, quickly and like the command line.

Expected values: a spec error is a ParameterError naming the entry; the reduced model's
inputs in a spec obey the ranges of ``rotorbearing reduced`` (one table,
rotorbearing.ranges), so a value the CLI rejects is rejected in a spec with the same range
text; the expansion is linear, so 10^5 cases validate in seconds.
"""

from __future__ import annotations

import textwrap

import pytest

from rotorbearing import ParameterError
from rotorbearing.cli import main as cli_main
from rotorbearing.sweep.cases import BASE_MODELS, unflatten
from rotorbearing.sweep.spec import load_spec, parse_spec


def _write(tmp_path, text, name="spec.toml"):
    path = tmp_path / name
    path.write_text(textwrap.dedent(text))
    return path


# ---------------------------------------------------------------- class 5: scale
def test_expansion_is_linear_and_fast(tmp_path, capsys):
    """A 100 x 300 reduced grid (the issue's 30 000 cases) expands and validates (each record is built
    into ReducedSweepParams; measured ~1.5 s, i.e. 10^5 in ~5 s; before: 5 s of expansion and 12 s of a
    quadratic id check); the dry run lists the first 50 cases and the count of the rest. No wall-clock
    assert (was < 10 s: flaky on a loaded machine; the quadratic id check is caught by
    test_sweep_reliability.test_duplicate_id_check_is_linear at 10^6 ids)."""
    amps = ", ".join(f"{0.01 * i:.2f}" for i in range(300))
    omegas = ", ".join(f"{1 + 0.1 * j:.1f}" for j in range(100))
    spec = _write(tmp_path, f'base_model = "reduced"\n[base]\nt_end_s = 12.0\n[grid]\n'
                            f'amplitude = [{amps}]\nomega_rad_s = [{omegas}]\n')
    assert cli_main(["sweep", str(spec), "--dry-run"]) == 0
    out = capsys.readouterr().out
    assert "30000 case(s)" in out and "... and 29950 more" in out


def test_large_multibody_sweep_needs_yes(tmp_path, capsys):
    """More than 2000 multibody cases: the run is refused (exit 2, nothing written) with the
    CPU-time estimate until --yes is given; the dry run shows the estimate."""
    speeds = ", ".join(f"{20 + 0.01 * i:.2f}" for i in range(2001))
    spec = _write(tmp_path, f'base_model = "multibody"\n[grid]\n"operating.speed_rpm" = [{speeds}]\n')
    out = tmp_path / "out"
    assert cli_main(["sweep", str(spec), "--out", str(out), "--no-progress"]) == 2
    err = capsys.readouterr().err
    assert "2001 multibody cases, estimated" in err and "CPU" in err and "--yes" in err
    assert not out.exists()
    assert cli_main(["sweep", str(spec), "--dry-run"]) == 0
    assert "needs --yes" in capsys.readouterr().out


def test_multibody_validation_matches_multibody_params_from_dict():
    """The memoised section building of the sweep gives exactly the parameters of
    multibody_params_from_dict (the steps are the same; this guards against divergence)."""
    from rotorbearing.multibody.params import multibody_params_from_dict
    from rotorbearing.sweep.cases import _flat_params, _omit_unused_later_fields

    model = BASE_MODELS["multibody"]
    for speed in (22.0, 87.0, 141.0):
        for zeta in (0.01, 0.3):
            ov = {"operating.speed_rpm": speed, "stave.damping_ratio": zeta, "shaft.n_elements": 10,
                  "friction_law": "pchip"}
            direct = _omit_unused_later_fields(_flat_params(multibody_params_from_dict(unflatten(ov))))
            assert model.validate(ov, where="t") == direct


# ---------------------------------------------------------------- class 6: named choices
def test_unknown_friction_law_is_rejected_at_expansion(tmp_path):
    """friction_law = "coulomb" is not a law name: the spec is rejected when it is expanded,
    naming the case, the parameter and the allowed names (before: accepted, failed in the worker)."""
    spec = _write(tmp_path, """
        base_model = "multibody"
        [grid]
        friction_law = ["best", "coulomb"]
    """)
    with pytest.raises(ParameterError, match=r"case 1 \(friction_law=\"coulomb\"\).*friction_law = 'coulomb' "
                                             r"is not one of .*'pchip'"):
        load_spec(spec)


# ---------------------------------------------------------------- class 12: given twice
def test_parameter_given_twice_in_one_table(tmp_path):
    """"operating.speed_rpm" and [grid.operating] speed_rpm name one parameter: an error naming
    both forms (before: one silently replaced the other)."""
    spec = _write(tmp_path, """
        base_model = "multibody"
        [grid]
        "operating.speed_rpm" = [30.0, 40.0]
        [grid.operating]
        speed_rpm = [50.0]
    """)
    with pytest.raises(ParameterError, match=r"parameter 'operating\.speed_rpm' is given twice in \[grid\]: "
                                             r"as \[grid\] \"operating\.speed_rpm\" and as \[grid\.operating\] "
                                             r"\"speed_rpm\""):
        load_spec(spec)
    with pytest.raises(ParameterError, match="given twice in \\[base\\]"):
        parse_spec({"base_model": "multibody", "base": {"stave.damping_ratio": 0.1, "stave": {"damping_ratio": 0.2}},
                    "grid": {"operating.speed_rpm": [30.0]}})


# ---------------------------------------------------------------- class 13: CLI ranges
CLI_AND_SPEC = [
    # (reduced option, value, spec parameter, range text)
    ("--amplitude", "2e4", "amplitude", r"\[0, 10000\]"),
    ("--amplitude", "-1", "amplitude", r"\[0, 10000\]"),
    ("--speed", "2000", "speed_m_s", r"\(0, 1000\]"),
    ("--slope", "20", "q_s", r"\[-10, 10\]"),
    ("--c0", "-11", "c0", r"\[-10, 10\]"),
    ("--t-end", "2e4", "t_end_s", r"\(0, 10000\]"),
    ("--omega", "2e4", "omega_rad_s", r"\(0, 10000\]"),
]


@pytest.mark.parametrize("option,value,param,rng", CLI_AND_SPEC)
def test_spec_obeys_the_cli_ranges(tmp_path, capsys, option, value, param, rng):
    """A value that `rotorbearing reduced` rejects (exit 2, the range in the message) is rejected
    in a sweep spec too, with the same range (before: the spec accepted any finite value)."""
    assert cli_main(["reduced", option, value]) == 2
    assert ("allowed range " + rng.replace("\\", "")) in capsys.readouterr().err
    spec = _write(tmp_path, f'base_model = "reduced"\n[grid]\n{param} = [{float(value)!r}]\n')
    with pytest.raises(ParameterError, match=f"{param} = .* is outside the allowed range {rng}"):
        load_spec(spec)


def test_spec_obeys_the_cli_types(tmp_path):
    """Types as on the command line: x0 entries must be numbers in [-1e3, 1e3] (a boolean or a
    string is rejected; before: true was read as 1.0), a string amplitude is not a number."""
    for text, pattern in (('x0 = [[true, 0.1]]', r"x0\[0\] must be a real number"),
                          ('x0 = [[2000.0, 0.1]]', r"x0\[0\] = 2000 is outside the allowed range \[-1000, 1000\]"),
                          ('x0 = [[0.1]]', r"x0 must be a list of 2 numbers"),
                          ('amplitude = ["1.0"]', r"amplitude must be a real number")):
        spec = _write(tmp_path, f'base_model = "reduced"\n[grid]\n{text}\n')
        with pytest.raises(ParameterError, match=pattern):
            load_spec(spec)


def test_reduced_case_ids_are_stable():
    """Golden regression (labelled as such): the case ids of models/sweeps/reduced_example.toml are those
    main gave at f1240f0, before the sweep record extended ReducedParams; the ids hash the parameter names in
    record order, so the validated record keeps the old order and an existing sweep folder resumes its cases."""
    from rotorbearing.sweep.reduced_cases import _REDUCED_FIELDS, _reduced_validate
    from rotorbearing.presets import model_path

    assert tuple(_reduced_validate({}, where="t")) == _REDUCED_FIELDS
    ids = [r["case_id"] for r in load_spec(model_path("sweeps", "reduced_example.toml")).records]
    assert ids == ["c0000-4b8f6282", "c0001-8742dfc7", "c0002-72ecb981", "c0003-f6f57d0c", "c0004-cf51efb9",
                   "c0005-8a75523a"]


def test_fields_added_later_enter_a_record_only_when_used():
    """A group of LATER_FIELDS (the FE shaft's kind and mesh, the balance grade, the run's start)
    is left out of a sweep record and of MultibodyParams.to_dict while all its fields keep their
    defaults, so case ids and stored specs written before the fields existed stay the same;
    a record that sets one keeps the whole group, and the worker rebuilds the same parameters."""
    from rotorbearing.multibody.params import LATER_FIELDS, MultibodyParams, multibody_params_from_dict

    model = BASE_MODELS["multibody"]
    plain = model.validate({"operating.speed_rpm": 87.0}, where="t")
    for section, names in LATER_FIELDS.items():
        assert not any(f"{section}.{n}" in plain for n in names)
        assert not any(n in MultibodyParams().to_dict()[section] for n in names)
    used = model.validate({"operating.speed_rpm": 87.0, "shaft.fe_modes": 20}, where="t")
    assert used["shaft.fe_modes"] == 20 and used["shaft.kind"] == "rigid_body_chain" and "shaft.fe_n_elements" in used
    assert "load_case.balance_grade_mm_s" not in used
    rebuilt = multibody_params_from_dict(unflatten(plain))
    assert rebuilt == multibody_params_from_dict(unflatten({"operating.speed_rpm": 87.0}))
    assert multibody_params_from_dict(MultibodyParams().to_dict()) == MultibodyParams()
