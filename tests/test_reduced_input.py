"""Input validation, case files and failure handling of rotorbearing.reduced.

Every out-of-range, NaN or infinite field must raise ParameterError naming the field;
case files are strict (unknown keys name the key, the file and the table); a recorded
normal force shorter than the run is refused before integrating; a strongly
negative-damped case ends as "divergent" at the time predicted by its closed form.
"""

from __future__ import annotations

import math
import shutil
from pathlib import Path

import numpy as np
import pytest
from scipy.optimize import brentq

from rotorbearing import ParameterError
from rotorbearing.reduced import (
    ConstantNormal,
    LinearizedFriction,
    OscillatorParams,
    PaperNormal,
    ReducedOperatingPoint,
    ReducedSolverSettings,
    SampledNormal,
    SineNormal,
    build_reduced,
    load_cases_toml,
    paper_system,
    simulate_reduced,
)
from rotorbearing.reduced.model import build_case
from rotorbearing.reduced.params import NormalSpec

CASES_TOML = Path(__file__).resolve().parents[1] / "models" / "paper_reduced.toml"
BAD = (float("nan"), float("inf"), -float("inf"))


@pytest.mark.parametrize(
    "cls, kwargs, field, bad_values",
    [
        (OscillatorParams, {}, "mass_kg", (0.0, -1.0) + BAD),
        (OscillatorParams, {}, "stiffness_n_m", (-1e-9,) + BAD),
        (OscillatorParams, {}, "damping_n_s_m", (-0.1,) + BAD),
        (ReducedOperatingPoint, {"speed_m_s": 1.0}, "speed_m_s", (0.0, -0.83) + BAD),
        (LinearizedFriction, {"c0": 0.4, "q_s": -1e-3}, "c0", BAD),
        (LinearizedFriction, {"c0": 0.4, "q_s": -1e-3}, "q_s", BAD),
        (ReducedSolverSettings, {}, "t_end_s", (0.0, -1.0) + BAD),
        (ReducedSolverSettings, {}, "rtol", (0.0, 1e-16, 0.5) + BAD),
        (ReducedSolverSettings, {}, "atol", (0.0, -1e-6, 2.0) + BAD),
        (ReducedSolverSettings, {}, "max_step", (0.0, -1.0) + BAD),
        (ReducedSolverSettings, {}, "n_samples", (1, 0, 2.5, float("nan"))),
        (ReducedSolverSettings, {}, "sample_dt_s", (0.0, -0.1, 1e3) + BAD),
        (ReducedSolverSettings, {}, "x_max", (0.0, -1.0) + BAD),
        (ReducedSolverSettings, {}, "max_wall_time_s", (0.0,) + BAD),
        (ConstantNormal, {"n0_n": 1.0}, "n0_n", BAD),
        (SineNormal, {"mean_n": 1.0, "amplitude_n": 1.0, "omega_rad_s": 1.0}, "omega_rad_s",
         (0.0, -1.0) + BAD),
        (SineNormal, {"mean_n": 1.0, "amplitude_n": 1.0, "omega_rad_s": 1.0}, "amplitude_n", BAD),
        (SineNormal, {"mean_n": 1.0, "amplitude_n": 1.0, "omega_rad_s": 1.0}, "phase_rad", BAD),
        (PaperNormal, {"k_b": 1.0, "amplitude": 1.0, "omega_rad_s": 10.0}, "k_b", (0.0, -1.0) + BAD),
        (PaperNormal, {"k_b": 1.0, "amplitude": 1.0, "omega_rad_s": 10.0}, "amplitude", BAD),
        (PaperNormal, {"k_b": 1.0, "amplitude": 1.0, "omega_rad_s": 10.0}, "omega_rad_s",
         (0.0,) + BAD),
    ],
)
def test_field_out_of_range_names_field(cls, kwargs, field, bad_values):
    """Each bad value raises ParameterError whose message names the field (and the value)."""
    for bad in bad_values:
        with pytest.raises(ParameterError, match=field):
            cls(**{**kwargs, field: bad})


def test_other_bad_inputs():
    """Wrong choices, conflicting options, malformed records and states are refused."""
    with pytest.raises(ParameterError, match="method"):
        ReducedSolverSettings(method="ode23")
    with pytest.raises(ParameterError, match="either n_samples or sample_dt_s"):
        ReducedSolverSettings(n_samples=11, sample_dt_s=0.1)
    with pytest.raises(ParameterError, match="unilateral"):
        ConstantNormal(1.0, unilateral="yes")
    t = np.linspace(0, 1, 11)
    with pytest.raises(ParameterError, match="strictly increasing"):
        SampledNormal(t[::-1], t)
    with pytest.raises(ParameterError, match="same length"):
        SampledNormal(t, t[:-1])
    with pytest.raises(ParameterError, match="n_n"):
        SampledNormal(t, np.where(t > 0.5, np.nan, 1.0))
    with pytest.raises(ParameterError, match="interpolation"):
        SampledNormal(t, t, interpolation="quadratic")
    with pytest.raises(ParameterError, match="at least 4"):
        SampledNormal(t[:3], t[:3], interpolation="cubic")
    with pytest.raises(ParameterError, match="x0"):
        simulate_reduced(paper_system(), [0.1, float("nan")])
    with pytest.raises(ParameterError, match="x0"):
        simulate_reduced(paper_system(), [0.1, 0.1, 0.1])
    with pytest.raises(ParameterError, match="speed_m_s"):
        build_reduced(OscillatorParams(), LinearizedFriction(0.4, 0.0), ConstantNormal(1.0), 0.0)
    with pytest.raises(ParameterError, match="friction"):
        build_reduced(OscillatorParams(), 0.4, ConstantNormal(1.0), 1.0)
    with pytest.raises(ParameterError, match="omega"):
        paper_system(1.0)  # amplitude without omega
    with pytest.raises(ParameterError, match="exactly one"):
        paper_system(1.0, 10.0, omega_hz=10.0)
    with pytest.raises(ParameterError, match="static_equilibrium"):
        paper_system(1.0, 10.0).static_equilibrium()
    with pytest.raises(ParameterError, match="omega_unit"):
        NormalSpec(kind="paper", k_b=1.0, amplitude=1.0, omega=10.0, omega_unit="rpm")
    with pytest.raises(ParameterError, match="needs normal.omega"):
        NormalSpec(kind="paper", k_b=1.0, amplitude=1.0)
    with pytest.raises(ParameterError, match="normal.phase_rad is not used"):
        NormalSpec(kind="constant", n0_n=1.0, phase_rad=0.3)


def test_cases_toml_loads_the_paper_cases():
    """models/paper_reduced.toml holds Figs 6-9 with the paper's values (section 3.2)."""
    cases = load_cases_toml(CASES_TOML)
    assert list(cases) == ["fig6", "fig7", "fig8", "fig9"]
    for c in cases.values():
        assert c.x0 == (0.1, 0.1) and c.t_end_s == 100.0 and c.unit_system == "paper"
        assert c.friction.q_s == -0.000722545 and c.friction.c0 == 0.409
        assert c.operating_point.speed_m_s == 0.83
    amp_w = [(c.normal.amplitude, c.normal.omega_rad_s) for c in cases.values()]
    assert amp_w == [(None, None), (1.0, 10.0), (10.0, 10.0), (10.0, 100.0)]
    assert build_case(cases["fig6"]).static_equilibrium() == pytest.approx(0.409 - 0.000722545 * 0.83)


def _edited_copy(tmp_path, old, new):
    text = CASES_TOML.read_text(encoding="utf-8")
    assert old in text
    path = tmp_path / "cases.toml"
    path.write_text(text.replace(old, new, 1), encoding="utf-8")
    return path


@pytest.mark.parametrize(
    "old, new, expected",
    [
        ("[cases.fig7.normal]\n", "[cases.fig7.normal]\nomgea = 3.0\n", r"cases\.fig7\.normal.*omgea"),
        ("[cases.fig6.normal]\n", "[cases.fig6.oscillator]\nmass = 1.0\n[cases.fig6.normal]\n",
         r"cases\.fig6\.oscillator.*mass'"),
        ('unit_system = "paper"\n', 'unit_system = "paper"\ntend = 5.0\n', r"cases\.fig6\].*tend"),
        ("[source]\n", "[sources]\n", r"unknown top-level.*sources"),
        ("[cases.fig6.normal]\n", "[cases.fig6.oscillator]\nmass_kg = -1.0\n[cases.fig6.normal]\n",
         r"cases\.fig6\.oscillator.*mass_kg"),
        ("[cases.fig7.normal]\n", '[cases.fig7.normal]\nomega_unit = "rpm"\n', r"cases\.fig7\.normal.*omega_unit"),
        ("[cases.fig9.normal]\n", "[cases.fig9.frictoin]\nq_s = 1.0\n[cases.fig9.normal]\n", r"cases\.fig9"),
        ('parameters = "paper"\n', 'parameters = "papers"\n', r"cases\.fig6\].*parameters.*papers"),
    ],
)
def test_cases_toml_is_strict(tmp_path, old, new, expected):
    """An unknown key / table or a bad value raises ParameterError naming it, the file and table."""
    path = _edited_copy(tmp_path, old, new)
    with pytest.raises(ParameterError, match=expected) as info:
        load_cases_toml(path)
    assert str(path) in str(info.value)


def test_cases_toml_hz_option(tmp_path):
    """omega_unit = "Hz" converts the paper's "10 Hz" to 2 pi 10 rad/s and records it."""
    path = _edited_copy(tmp_path, "[cases.fig7.normal]\n", '[cases.fig7.normal]\nomega_unit = "Hz"\n')  # w = 10 of the set
    case = load_cases_toml(path)["fig7"]
    assert case.normal.omega_rad_s == pytest.approx(20 * math.pi, rel=1e-15)
    sysm = build_case(case)
    assert sysm.notes["omega_unit"] == "Hz" and sysm.notes["omega_input"] == 10.0
    assert case.to_dict()["normal"]["omega_unit"] == "Hz"


def test_missing_file_is_parameter_error(tmp_path):
    """A missing case file raises ParameterError naming it."""
    with pytest.raises(ParameterError, match="does not exist"):
        load_cases_toml(tmp_path / "nope.toml")
    shutil.copy(CASES_TOML, tmp_path / "ok.toml")
    assert len(load_cases_toml(tmp_path / "ok.toml")) == 4


def test_sampled_normal_shorter_than_run_is_refused():
    """A record covering [0, 10] s cannot drive a 20 s run: refused before integrating;
    evaluating it outside its range raises too."""
    t = np.linspace(0.0, 10.0, 101)
    rec = SampledNormal(t, 1.0 + 0.1 * np.sin(t))
    sysm = build_reduced(OscillatorParams(), LinearizedFriction(0.4, -0.01), rec, 0.83)
    with pytest.raises(ParameterError, match="outside the recorded range"):
        simulate_reduced(sysm, [0.1, 0.1], ReducedSolverSettings(t_end_s=20.0))
    with pytest.raises(ParameterError, match="outside the recorded range"):
        rec(10.5)
    with pytest.raises(ParameterError, match="outside the recorded range"):
        rec.scalar(-0.1)
    res = simulate_reduced(sysm, [0.1, 0.1], ReducedSolverSettings(t_end_s=10.0, n_samples=11))
    assert res.status == "success" and res.t[-1] == 10.0


def test_divergent_case_reports_status_and_time_quickly():
    """q_s = -5, y_j = 1: x'' - 5 x' + x = x*, x* = C0 - 5 v; roots r = (5 +- sqrt 21)/2.

    Closed form e = alpha e^{r1 t} + beta e^{r2 t} (e = x - x*) gives the first time
    max(|x|, |x'|) reaches 1e6; the terminal event must find it to 1e-6 relative. "Quickly" is the
    event stopping the run there (t_fail ~ 3 s of the 100 s asked, checked against the closed form),
    not a wall-clock bound (was < 2 s: flaky on a loaded machine; timings belong in benchmarks/).
    """
    qs, c0, v = -5.0, 0.409, 0.83
    sysm = paper_system(q_s=qs)
    res = simulate_reduced(sysm, [0.1, 0.1], ReducedSolverSettings(t_end_s=100.0, method="ode45"))
    assert res.status == "divergent" and not res.success
    assert "divergent" in res.message and "x_max" in res.message
    xs = c0 + qs * v
    r1, r2 = (5 + math.sqrt(21)) / 2, (5 - math.sqrt(21)) / 2
    e0, ed0 = 0.1 - xs, 0.1
    alpha = (ed0 - r2 * e0) / (r1 - r2)
    beta = e0 - alpha

    def g(t):
        x = xs + alpha * math.exp(r1 * t) + beta * math.exp(r2 * t)
        xd = alpha * r1 * math.exp(r1 * t) + beta * r2 * math.exp(r2 * t)
        return max(abs(x), abs(xd)) - 1e6

    t_exact = brentq(g, 0.1, 10.0, xtol=1e-14)
    # ode45 tolerance (rtol 1e-3) limits the event time: relative error of y ~1e-3 shifts
    # the crossing by ~1e-3 / r1 s; the reference run pins it to 1e-6 relative.
    assert res.t_fail == pytest.approx(t_exact, abs=2e-3)
    ref = simulate_reduced(sysm, [0.1, 0.1], ReducedSolverSettings(t_end_s=100.0, method="reference"))
    assert ref.status == "divergent"
    assert ref.t_fail == pytest.approx(t_exact, rel=1e-6)
    assert res.t[-1] <= res.t_fail and np.all(np.isfinite(res["x"]))
    assert max(abs(v) for v in ref.info["state_at_t_fail"]) == pytest.approx(1e6, rel=1e-6)


def test_wall_time_budget_gives_failed_status():
    """A tiny wall-clock budget stops the run with status "failed" and says why (never hangs)."""
    res = simulate_reduced(paper_system(10.0, 100.0), [0.1, 0.1],
                           ReducedSolverSettings(t_end_s=100.0, method="reference", max_wall_time_s=0.01))
    assert res.status == "failed"
    assert "max_wall_time_s" in res.message
    assert res.t_fail is not None and 0.0 <= res.t_fail < 100.0
