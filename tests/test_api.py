"""The public API exported from ``rotorbearing``: parameters, overrides, results, reduced runs, sweeps.

Expected values: the 0.2 MPa load is p D L = 0.2e6 * 0.185 * 0.608 = 22 496 N (models/load_cases);
the rest checks that the API passes values through unchanged and rejects bad ones by name.
"""

from __future__ import annotations

import numpy as np
import pytest

import rotorbearing as rb
from rotorbearing.results import SimulationResult


def test_public_names_are_exported_and_documented():
    """Every name in rotorbearing.__all__ exists and has a numpydoc-style docstring (callables: a Parameters
    or Returns section, or no arguments)."""
    import inspect

    for name in rb.__all__:
        obj = getattr(rb, name)
        if callable(obj) and not isinstance(obj, type):
            doc = inspect.getdoc(obj) or ""
            assert doc, name
            has_args = bool(inspect.signature(obj).parameters)
            assert not has_args or "Parameters" in doc or "Returns" in doc, name


def test_load_params_load_case_speed_and_override():
    """load_params applies the load case and the speed; override returns a validated copy and keeps the original."""
    p = rb.load_params(load_case="0.2mpa", speed_rpm=54.0)
    assert p.load_case.bearing_pressure_pa == 0.2e6
    assert round(p.extra_load_n) == 22496
    assert p.operating.speed_rpm == 54.0
    q = rb.override(p, {"stave.damping_ratio": 0.05}, operating__record_s=0.1)
    assert (q.stave.damping_ratio, q.operating.record_s) == (0.05, 0.1)
    assert p.stave.damping_ratio == 0.02
    assert rb.override(p, {"stave": {"mass_kg": 0.3}}).stave.mass_kg == 0.3
    assert rb.load_case("zero-load").bearing_pressure_pa == 0.0


@pytest.mark.parametrize("changes, words", [
    ({"stave.damping": 0.1}, ["damping", "allowed", "damping_ratio"]),
    ({"operating.speed_rpm": -5.0}, ["operating.speed_rpm", "-5", "(0, 2000]"]),
    ({"no_such_table.x": 1}, ["no_such_table", "allowed"]),
    ({"a.b.c": 1}, ["a.b.c"]),
])
def test_override_errors_name_parameter_value_and_range(changes, words):
    """A bad override raises ParameterError whose message names the parameter, the value and what is allowed."""
    with pytest.raises(rb.ParameterError) as exc:
        rb.override(rb.load_params(), changes)
    for w in words:
        assert w in str(exc.value)


def test_load_case_rejects_unknown_name():
    """An unknown load-case name is an error naming the known ones."""
    with pytest.raises(rb.ParameterError, match="zero-load"):
        rb.load_case("heavy")


def test_load_comparison_params_quick_preset_with_overrides():
    """The quick preset's coarse model and a dotted override both reach the parameters."""
    p = rb.load_comparison_params("0.2mpa", 87.0, "quick", {"stave.damping_ratio": 0.03})
    assert (p.shaft.n_elements, p.stern_bearing.n_segments, p.stave.damping_ratio) == (10, 4, 0.03)
    assert p.operating.speed_rpm == 87.0


def _result():
    t = np.linspace(0.0, 1.0, 5)
    return SimulationResult(t=t, signals={"x": t**2, "f": np.c_[t, 2 * t]}, units={"x": "m", "f": "N"})


def test_columns_and_to_frame_numpy():
    """columns() flattens multi-component signals with units in the names; to_frame('numpy') holds the same values."""
    res = _result()
    cols = res.columns()
    assert list(cols) == ["t [s]", "x [m]", "f[0] [N]", "f[1] [N]"]
    np.testing.assert_array_equal(cols["f[1] [N]"], 2 * res.t)
    frame = res.to_frame(backend="numpy")
    assert frame.dtype.names == tuple(cols)
    for name, col in cols.items():
        np.testing.assert_array_equal(frame[name], col)


def test_to_frame_auto_matches_columns_whichever_backend():
    """to_frame() (pandas when importable, else numpy) has the columns of columns(), in order and value."""
    res = _result()
    frame = res.to_frame()
    names = list(frame.dtype.names) if isinstance(frame, np.ndarray) else list(frame.columns)
    assert names == list(res.columns())
    np.testing.assert_array_equal(np.asarray(frame["x [m]"]), res.t**2)
    with pytest.raises(rb.ParameterError, match="backend"):
        res.to_frame(backend="excel")


def test_plot_returns_figure_and_rejects_unknown_signal():
    """plot() draws one axes per signal (all components of a 2-D signal) and names unknown signals."""
    res = _result()
    fig = res.plot(["x", "f"])
    assert len(fig.axes) == 2 and len(fig.axes[1].lines) == 2
    with pytest.raises(rb.ParameterError, match="available"):
        res.plot("nope")


def test_run_reduced_matches_direct_call():
    """run_reduced('fig7') is the case of models/paper_reduced.toml integrated by simulate_reduced."""
    from rotorbearing.reduced.model import build_case
    from rotorbearing.reduced.params import ReducedSolverSettings
    from rotorbearing.reduced.solve import simulate_reduced

    res = rb.run_reduced("fig7", t_end_s=5.0, n_samples=101)
    case = rb.reduced_cases()["fig7"]
    direct = simulate_reduced(build_case(case), case.x0, ReducedSolverSettings(t_end_s=5.0, method="reference",
                                                                        n_samples=101))
    assert res.success
    np.testing.assert_array_equal(res["x"], direct["x"])
    with pytest.raises(rb.ParameterError, match="fig6"):
        rb.run_reduced("fig99")


def test_run_sweep_from_dict_table_and_resume(tmp_path):
    """A dict spec runs serially; the table has one row per case; a rerun takes every case from the cache."""
    spec = {"base_model": "reduced", "base": {"t_end_s": 4.0},
            "grid": {"amplitude": [1.0, 10.0], "omega_rad_s": [10.0]}}
    sw = rb.run_sweep(spec, tmp_path)
    assert sw.n_ok == 2
    cols = sw.to_frame(backend="dict")
    assert cols["amplitude [m]"] == [1.0, 10.0]
    # eq. (10) at w = 10 rad/s: A = 1 and A = 10 are the paper's Figs 7 and 8, both periodic (Floquet moduli 1,
    # rotation number 1/10: results/paper_reduced/summary.json); was "is not None"
    assert cols["regime [-]"] == ["periodic", "periodic"]
    again = rb.run_sweep(spec, tmp_path)
    assert [o.status for o in again.outcomes] == ["cached", "cached"]
    assert len(sw.plot("amplitude", "max_abs_x_last_half").axes[0].lines[0].get_xdata()) == 2


def test_run_sweep_bad_spec_names_parameter(tmp_path):
    """A bad value in a dict spec is rejected before anything runs, naming the parameter."""
    with pytest.raises(rb.ParameterError, match="speed_m_s"):
        rb.run_sweep({"base_model": "reduced", "grid": {"speed_m_s": [-1.0]}}, tmp_path)
    assert not (tmp_path / "cases").exists()


def test_run_study_unknown_name():
    """run_study rejects a study that is not in scenarios/, naming the known ones."""
    with pytest.raises(rb.ParameterError, match="load-comparison"):
        rb.run_study("no-such-study")


def test_parse_set_values_are_toml():
    """`--set NAME=VALUE` parses numbers and booleans as TOML, bare words as strings, and rejects a missing '='."""
    from rotorbearing.commands.simulate import parse_set

    assert parse_set(["stave.damping_ratio=0.05", "stave.lumped=true", "friction_law=best"]) == {
        "stave.damping_ratio": 0.05, "stave.lumped": True, "friction_law": "best"}
    with pytest.raises(rb.ParameterError, match="NAME=VALUE"):
        parse_set(["stave.damping_ratio"])
