"""Tests that kill the surviving mutants of rotorbearing/friction/pressure.py (benchmarks/mutation/).

The suite's pressure tables had curves that all end at the same top speed and start above 0, and never
asked for a point above a curve's speeds or for a NaN. Expected values here are PressureTable's
documented rules worked out by hand on two-pressure tables: the speed range between two pressures is the
overlap of their curves ([max of the lowest speeds, min of the highest]), speeds >= 0 (0 allowed),
NaN propagates without an error, and the values named in the errors are the offending inputs; the
interpolated value is checked against scipy's PchipInterpolator and linear interpolation in p.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.interpolate import PchipInterpolator

from rotorbearing._validation import ParameterError
from rotorbearing.friction.pressure import PressureTable, load_pressure_table

P2 = (1e5, 2e5)
#: The higher pressure's curve ends lower (2 m/s) than the lower pressure's (4 m/s).
V2 = ((0.1, 1.0, 4.0), (0.1, 1.0, 2.0))
M2 = ((0.30, 0.20, 0.10), (0.40, 0.25, 0.12))


def _table():
    return PressureTable(P2, V2, M2)


def test_speed_range_between_pressures_is_the_overlap_of_the_two_curves():
    """At 150 kPa (between the curves) the speeds run to min(4, 2) = 2 m/s: 3 m/s and 5 m/s are refused
    with that range in the message; 1.5 m/s is the linear blend of the two PCHIP curves (w = 0.5)."""
    t = _table()
    for v in (3.0, 5.0):
        with pytest.raises(ParameterError, match=r"v_m_s = %g m/s at p = 150000 Pa .*\[0\.1, 2\] m/s" % v):
            t.mu(v, 1.5e5)
    ref = 0.5 * PchipInterpolator(V2[0], M2[0])(1.5) + 0.5 * PchipInterpolator(V2[1], M2[1])(1.5)
    assert float(t.mu(1.5, 1.5e5)) == pytest.approx(float(ref), rel=1e-12)
    # at the lower pressure itself only its own curve counts: 3 m/s is inside [0.1, 4]
    assert float(t.mu(3.0, 1e5)) == pytest.approx(float(PchipInterpolator(V2[0], M2[0])(3.0)), rel=1e-12)


def test_nan_propagates_without_an_error():
    """A NaN speed or pressure gives NaN (no range error), even when the other input is outside the
    table: NaN at 1 MPa (above 200 kPa) and 3 m/s (above 2 m/s) at a NaN pressure."""
    t = _table()
    assert np.isnan(t.mu(np.nan, 1e6))
    assert np.isnan(t.mu(3.0, np.nan))
    assert np.isnan(t.mu(np.nan, np.nan))


def test_a_curve_may_start_at_zero_speed_and_a_negative_speed_is_named():
    """Speeds must be >= 0: a curve from 0 m/s is accepted (common range [0, 1]); -0.5 m/s is refused with
    that value in the message."""
    t = PressureTable(P2, ((0.0, 1.0), (0.0, 1.0)), ((0.3, 0.2), (0.4, 0.25)))
    assert t.valid_range_m_s == (0.0, 1.0)
    assert float(t.mu(0.0, 1e5)) == pytest.approx(0.3, abs=1e-15)
    with pytest.raises(ParameterError, match=r"got -0\.5 m/s"):
        PressureTable(P2, ((-0.5, 1.0), (0.0, 1.0)), ((0.3, 0.2), (0.4, 0.25)))


def test_load_pressure_table_options_are_keyword_only(tmp_path):
    """``outside`` and ``name`` are keyword-only (signature ``(path, *, outside, name)``): passing
    ``outside`` by position is a TypeError; by keyword it is used."""
    f = tmp_path / "t.csv"
    f.write_text("pressure_pa,v_m_s,mu\n1e5,0.1,0.3\n1e5,1.0,0.2\n2e5,0.1,0.4\n2e5,1.0,0.25\n")
    with pytest.raises(TypeError):
        load_pressure_table(f, "clip")
    t = load_pressure_table(f, outside="clip")
    assert t.outside == "clip"
    assert float(t.mu(5.0, 1e5)) == pytest.approx(0.2, abs=1e-15)  # held at the end node
