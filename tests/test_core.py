"""Core infrastructure: input validation, unit conversions, atomic I/O, result round trip.

Expected values are closed forms (v = pi D n / 60, p D L) or exact properties of the
code under test (a saved result loads back bit-identical).
"""

import math
import os

import numpy as np
import pytest

from rotorbearing import ParameterError
from rotorbearing._validation import check_int, check_real
from rotorbearing.io import atomic_write_text, dataclass_from_dict, read_toml
from rotorbearing.multibody.params import (
    LoadCase,
    MultibodyParams,
    ShaftParams,
    SternBearingParams,
    multibody_params_from_dict,
)
from rotorbearing.results import SimulationResult
from rotorbearing.units import projected_bearing_load_n, rpm_to_surface_speed, surface_speed_to_rpm


def test_surface_speed_closed_form():
    """v = pi D n / 60: 87 rpm on a 185 mm journal is 0.8427 m/s (the paper rounds to 0.83)."""
    assert rpm_to_surface_speed(87) == pytest.approx(math.pi * 0.185 * 87 / 60, rel=1e-12)
    assert surface_speed_to_rpm(rpm_to_surface_speed(33.0)) == pytest.approx(33.0, rel=1e-12)


def test_projected_load_is_22_5_kn():
    """0.2 MPa on the projected area 0.185 m x 0.608 m is 22 496 N (issue text: 22.5 kN)."""
    assert projected_bearing_load_n(0.2e6, 0.185, 0.608) == pytest.approx(22496.0, rel=1e-12)
    p = MultibodyParams(load_case=LoadCase(name="0.2mpa", bearing_pressure_pa=0.2e6))
    assert p.extra_load_n == pytest.approx(22496.0, rel=1e-12)


@pytest.mark.parametrize("value", [float("nan"), float("inf"), -float("inf")])
def test_non_finite_rejected(value):
    """NaN and infinity are never accepted, and the message names the parameter."""
    with pytest.raises(ParameterError, match="clearance_m"):
        check_real("clearance_m", value, 0.0, 1.0)


def test_range_message_names_value_and_range():
    """The error names the parameter, its value and the allowed range."""
    with pytest.raises(ParameterError, match=r"n_segments = 0 is outside the allowed range \[1, 200\]"):
        check_int("n_segments", 0, 1, 200)
    with pytest.raises(ParameterError, match="speed_rpm"):
        check_real("speed_rpm", "fast", 0.0)


@pytest.mark.parametrize(
    "table, field",
    [
        ({"stern_bearing": {"clearance_m": 0.0}}, "clearance_m"),
        ({"stern_bearing": {"n_segments": 0}}, "n_segments"),
        ({"stern_bearing": {"liner_stiffness_n_m2": -1.0}}, "liner_stiffness_n_m2"),
        ({"operating": {"speed_rpm": 0.0}}, "speed_rpm"),
        ({"stern_bearing": {"length_m": 6.0}}, "length_m"),
        ({"shaft": {"diameter_mm": 185}}, "diameter_mm"),
        ({"bearing": {}}, "bearing"),
    ],
)
def test_multibody_bad_input(table, field):
    """Non-physical values and unknown keys are rejected, naming the offending entry."""
    with pytest.raises(ParameterError, match=field):
        multibody_params_from_dict(table, where="test.toml")


def test_bearing_longer_than_shaft():
    """A bearing longer than the shaft is a cross-component error naming both lengths."""
    with pytest.raises(ParameterError, match="shorter than shaft.length_m"):
        MultibodyParams(shaft=ShaftParams(length_m=0.5), stern_bearing=SternBearingParams(length_m=0.608))


def test_segment_geometry():
    """Six equal segments tile the aft 608 mm exactly (4.392 m to 5.0 m)."""
    p = MultibodyParams()
    c = np.array(p.segment_centres_m())
    assert c[0] - p.segment_length_m / 2 == pytest.approx(4.392, abs=1e-12)
    assert c[-1] + p.segment_length_m / 2 == pytest.approx(5.0, abs=1e-12)
    assert np.allclose(np.diff(c), 0.608 / 6)


def test_toml_unknown_key(tmp_path):
    """Unknown keys in a parameter file are an error, not ignored."""
    f = tmp_path / "p.toml"
    f.write_text("[load_case]\nname='x'\npressure=1\n")
    with pytest.raises(ParameterError, match="pressure"):
        dataclass_from_dict(LoadCase, read_toml(f)["load_case"], where=str(f))
    bad = tmp_path / "bad.toml"
    bad.write_text("[x\n")
    with pytest.raises(ParameterError, match="not valid TOML"):
        read_toml(bad)


def test_atomic_write_leaves_no_temp(tmp_path):
    """An atomic write replaces the target and leaves no temporary file behind."""
    target = tmp_path / "a" / "out.txt"
    atomic_write_text(target, "one")
    atomic_write_text(target, "two")
    assert target.read_text() == "two"
    assert os.listdir(target.parent) == ["out.txt"]


def test_result_round_trip(tmp_path):
    """A saved result loads back with identical arrays and metadata."""
    t = np.linspace(0, 1, 11)
    res = SimulationResult(
        t=t,
        signals={"x": np.sin(t), "f": np.c_[t, 2 * t]},
        units={"x": "m", "f": "N"},
        status="divergent",
        message="test",
        t_fail=0.5,
        info={"floquet": [1 + 2j]},
    )
    res.save(tmp_path / "r")
    back = SimulationResult.load(tmp_path / "r")
    assert np.array_equal(back.t, t)
    assert np.array_equal(back["f"], res["f"])
    assert back.status == "divergent" and not back.success
    assert back.t_fail == 0.5
    assert back.info["floquet"] == [[1.0, 2.0]]


def test_cli_unknown_study(capsys):
    """`rotorbearing run` with an unknown study exits 2 with a message listing the studies."""
    from rotorbearing.cli import main

    assert main(["run", "no-such-study"]) == 2
    assert "paper-reduced" in capsys.readouterr().err


def test_stave_scales_with_segment_length():
    """The stave mass, stiffness and damping are per bearing length: 12 segments carry half the
    6-segment stave each (same frequency and damping ratio), a lumped stave carries all of it."""
    from rotorbearing.multibody.params import StaveParams

    m6, k6, c6 = MultibodyParams().stave_modal()
    assert (m6, k6) == pytest.approx((0.25, 0.25 * (2 * math.pi * 1350.0) ** 2), rel=1e-12)
    m12, k12, c12 = MultibodyParams(stern_bearing=SternBearingParams(n_segments=12)).stave_modal()
    assert (m12, k12, c12) == pytest.approx((m6 / 2, k6 / 2, c6 / 2), rel=1e-12)
    assert math.sqrt(k12 / m12) / (2 * math.pi) == pytest.approx(1350.0, rel=1e-12)
    ml, _, _ = MultibodyParams(stave=StaveParams(lumped=True)).stave_modal()
    assert ml == pytest.approx(6 * 0.25, rel=1e-12)
