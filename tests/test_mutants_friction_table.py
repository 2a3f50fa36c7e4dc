"""Tests that kill the surviving mutants of rotorbearing/friction/table.py (benchmarks/mutation/).

The suite read the committed Table 1 and one malformed file. Expected values here are the documented
rules of Table1 and load_table1 (ranges of each column with the exact ends, read-only arrays, comment and
blank lines, columns found by header name, an empty slope cell is NaN and only that one) on small
files written by the test, and the velocity check's numbers recomputed in numpy from pi D n / 60.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from rotorbearing._validation import ParameterError
from rotorbearing.friction.table import TABLE1_COLUMNS, Table1, load_table1, velocity_check, velocity_check_summary

HEADER = "speed_rpm,friction_coefficient,slope_per_rpm,velocity_m_s"


def _table(**kw):
    cols = {"speed_rpm": [20.0, 10.0], "mu": [0.2, 0.3], "slope_per_rpm": [math.nan, -0.01],
            "velocity_m_s": [0.19, 0.1]}
    cols.update(kw)
    return Table1(**cols)


@pytest.mark.parametrize("kw, match", [
    ({"mu": [0.2, 0.3, 0.4]}, "equal lengths"),
    ({"speed_rpm": [20.0, 0.0]}, "speed_rpm must be > 0"),
    ({"speed_rpm": [20.0, -5.0]}, "speed_rpm must be > 0"),
    ({"speed_rpm": [20.0, 20.0]}, "repeated"),
    ({"mu": [0.2, 0.0]}, "friction_coefficient"),
    ({"mu": [0.2, 2.0000001]}, "friction_coefficient"),
    ({"slope_per_rpm": [math.inf, 0.0]}, "infinite"),
    ({"diameter_m": 0.0}, "diameter_m"),
])
def test_table_columns_are_checked(kw, match):
    """Table1 refuses unequal columns, n <= 0, repeated speeds, mu outside (0, 2], an infinite slope and a
    diameter <= 0, each with its own message (class docstring and __post_init__'s rules)."""
    with pytest.raises(ParameterError, match=match):
        _table(**kw)


def test_table_range_ends_and_read_only_arrays():
    """mu = 2 exactly and a NaN slope are allowed (the ends of the documented ranges); the arrays are
    read-only copies; n_rows and range_m_s follow from pi D n / 60 (numpy)."""
    src = np.array([20.0, 10.0, 5.0])
    t = Table1(speed_rpm=src, mu=[2.0, 0.3, 0.1], slope_per_rpm=[math.nan, 0.0, -0.01],
               velocity_m_s=[0.19, 0.1, 0.05], diameter_m=0.2)
    src[0] = 99.0
    assert t.speed_rpm[0] == 20.0 and t.n_rows == 3
    with pytest.raises(ValueError):
        t.mu[0] = 1.0
    assert t.range_m_s == pytest.approx((np.pi * 0.2 * 5.0 / 60.0, np.pi * 0.2 * 20.0 / 60.0), rel=1e-15)
    assert isinstance(t.diameter_m, float)


def test_load_table1_parses_comments_blank_lines_and_columns_by_name(tmp_path):
    """Comment lines (any indentation, '#' stripped) form the source, blank lines are skipped, columns are
    found by their header name in any order with extra columns ignored, an empty slope cell is NaN."""
    f = tmp_path / "t.csv"
    f.write_text("  # Paper, Table 1\n\n#  second line\n"
                 "velocity_m_s,note,speed_rpm,slope_per_rpm,friction_coefficient\n"
                 "0.19,a,20,,0.2\n\n0.1,b,10,-0.01,0.3\n")
    t = load_table1(f)
    assert t.source == "Paper, Table 1\nsecond line" and t.path == str(f)
    np.testing.assert_array_equal(t.speed_rpm, [20.0, 10.0])
    np.testing.assert_array_equal(t.mu, [0.2, 0.3])
    np.testing.assert_array_equal(t.velocity_m_s, [0.19, 0.1])
    assert math.isnan(t.slope_per_rpm[0]) and t.slope_per_rpm[1] == -0.01


@pytest.mark.parametrize("text, match", [
    ("# only a comment\n", "no header"),
    ("speed_rpm,friction_coefficient,velocity_m_s\n10,0.2,0.1\n20,0.3,0.2\n", r"missing column\(s\) \['slope_per_rpm'\]"),
    (HEADER + "\n10,0.2,,0.1\n20,0.3,0.2\n", "line 3: expected 4 fields, got 3"),
    (HEADER + "\n10,0.2,,\n20,0.3,-0.01,0.2\n", "velocity_m_s = '' is not a number"),
])
def test_load_table1_errors_name_the_line_and_column(tmp_path, text, match):
    """A file without a header, without a column, with a short row or with an empty cell other than the
    slope is refused, the message naming what and where (line numbers count from 1, comments included)."""
    f = tmp_path / "bad.csv"
    f.write_text(text)
    with pytest.raises(ParameterError, match=match):
        load_table1(f)


def test_velocity_check_summary_numbers():
    """velocity_check_summary's fields against pi D n / 60 in numpy for a table with D = 0.2 m: the
    absolute and relative deviations per row, the worst row, the 0.005 m/s rounding and the rows beyond
    it; a diameter <= 0 is refused by velocity_check."""
    t = Table1(speed_rpm=[30.0, 20.0, 10.0], mu=[0.2, 0.25, 0.3], slope_per_rpm=[math.nan, -0.005, -0.005],
               velocity_m_s=[0.31, 0.21, 0.11], diameter_m=0.2)
    v = np.pi * 0.2 * np.array([30.0, 20.0, 10.0]) / 60.0
    s = velocity_check_summary(t, 0.2)
    np.testing.assert_allclose(s["abs_deviation_m_s"], t.velocity_m_s - v, rtol=1e-12)
    np.testing.assert_allclose(s["relative_deviation"], (t.velocity_m_s - v) / v, rtol=1e-12)
    rel = (t.velocity_m_s - v) / v
    k = int(np.argmax(np.abs(rel)))
    assert s["max_abs_rel_deviation"] == pytest.approx(abs(rel[k]), rel=1e-12)
    assert s["speed_at_max_rpm"] == [30.0, 20.0, 10.0][k]
    assert s["diameter_m"] == 0.2 and s["rounding_m_s"] == 0.005
    assert s["rows_beyond_rounding_rpm"] == [float(n) for n, d in zip([30.0, 20.0, 10.0], t.velocity_m_s - v)
                                             if abs(d) > 0.005]
    with pytest.raises(ParameterError, match="diameter_m"):
        velocity_check(t, 0.0)


@pytest.mark.parametrize("kw", [
    {"speed_rpm": [20.0, 10.0], "mu": [0.2, 0.3, 0.4], "slope_per_rpm": [math.nan, -0.01, -0.01],
     "velocity_m_s": [0.19, 0.1, 0.05]},
    {"velocity_m_s": [0.19, 0.1, 0.05]},
    {"speed_rpm": [30.0, 20.0, 10.0], "mu": [0.1, 0.2, 0.3], "slope_per_rpm": [math.nan, -0.01, -0.01]},
], ids=["speed_shorter", "velocity_longer", "velocity_shorter"])
def test_every_column_length_must_match(kw):
    """Equal lengths are required of all four columns (Table1's rule), whichever column differs."""
    with pytest.raises(ParameterError, match="equal lengths"):
        _table(**kw)


@pytest.mark.parametrize("column, kw", [
    ("speed_rpm", {"speed_rpm": [20.0], "mu": [0.2], "slope_per_rpm": [math.nan], "velocity_m_s": [0.19]}),
    ("friction_coefficient", {"mu": [0.2]}),
    ("velocity_m_s", {"velocity_m_s": [0.19]}),
])
def test_every_column_needs_two_rows(column, kw):
    """A table needs at least two rows (check_array's min_len = 2 on each column): one row is refused by the
    column's own check, naming it."""
    with pytest.raises(ParameterError, match=f"{column} needs at least 2 entries, got 1"):
        _table(**kw)


def test_tables_are_frozen_and_equal_only_to_themselves():
    """Table1 is frozen and its equality is identity (class Notes: arrays have no single truth value): two
    tables read from the same file are different, without an error, and a table equals itself."""
    import dataclasses

    a, b = load_table1(), load_table1()
    assert a != b and a == a
    with pytest.raises(dataclasses.FrozenInstanceError):
        a.diameter_m = 0.2


def test_a_wide_file_and_an_empty_friction_cell(tmp_path):
    """A file of 300 columns (the four of Table 1 and 296 others) is read like any other; an empty
    friction-coefficient cell is refused as not a number (only the slope may be empty)."""
    wide = tmp_path / "wide.csv"
    extra = [f"x{i}" for i in range(296)]
    wide.write_text(",".join([*TABLE1_COLUMNS, *extra]) + "\n"
                    + "\n".join(",".join(["%g" % n, "0.2", "", "0.1", *["0"] * 296]) for n in (10.0, 20.0)) + "\n")
    t = load_table1(wide)
    np.testing.assert_array_equal(t.speed_rpm, [10.0, 20.0])
    bad = tmp_path / "bad.csv"
    bad.write_text(HEADER + "\n10,,,0.1\n20,0.3,-0.01,0.2\n")
    with pytest.raises(ParameterError, match="friction_coefficient = '' is not a number"):
        load_table1(bad)
