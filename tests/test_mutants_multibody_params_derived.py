"""Tests that kill the surviving mutants of the derived quantities in rotorbearing/multibody/params.py
(ShaftParams' section properties and MultibodyParams' bearing geometry; benchmarks/mutation/).

The suite read the segment geometry and stiffness but never the bearing's centre or its projected area.
Expected values are hand calculations from the documented definitions and the paper's dimensions
(shaft 5 m x 185 mm, bearing L = 0.608 m at the aft end), for the default record and for a record with
other dimensions (so that no two of L, D, shaft length agree by accident).
"""

from __future__ import annotations

import dataclasses

import pytest

from rotorbearing.multibody.params import MultibodyParams


def _other():
    """Shaft 4 m x 0.2 m, bearing 0.5 m with its aft end at 3.9 m."""
    p = MultibodyParams()
    return dataclasses.replace(
        p, shaft=dataclasses.replace(p.shaft, length_m=4.0, diameter_m=0.2),
        stern_bearing=dataclasses.replace(p.stern_bearing, length_m=0.5, aft_end_m=3.9))


def test_bearing_centre_is_half_a_length_forward_of_the_aft_end():
    """Default: aft end at the shaft end, 5 m; centre 5 - 0.608 / 2 = 4.696 m. Other record: 3.9 - 0.25 =
    3.65 m."""
    assert MultibodyParams().bearing_centre_m == pytest.approx(4.696, abs=1e-12)
    assert _other().bearing_centre_m == pytest.approx(3.65, abs=1e-12)


def test_bearing_area_is_length_times_diameter():
    """Projected area L D: 0.608 m x 0.185 m = 0.11248 m^2 (default); 0.5 m x 0.2 m = 0.1 m^2."""
    assert MultibodyParams().bearing_area_m2 == pytest.approx(0.11248, rel=1e-12)
    assert _other().bearing_area_m2 == pytest.approx(0.1, rel=1e-12)
