"""The modes are built from the model's component list: the bearing housing and a second bearing in them.

Expected values: the housing on its mount alone, ``sqrt(k / m) / 2 pi`` per direction (closed form,
written here), when the liner that couples it to the shaft is made negligibly soft; a stiff housing
mount (10^4 x) gives back the modes without housing (the fixed bore); a second bearing is a support of
its own, so the first service bending frequency rises.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import rotorbearing as rb
from rotorbearing.multibody.modes import compute_modes

pytestmark = pytest.mark.exudyn


def _housing(**changes):
    return rb.override(rb.load_params(), {"housing.enabled": True, **changes})


def test_decoupled_housing_mode_is_its_own_closed_form():
    """A liner of 1 N/m per m: the housing's y and z modes are sqrt(k/m)/2 pi (1e-6)."""
    p = _housing(**{"stern_bearing.liner_stiffness_n_m2": 1.0, "housing.stiffness_z_n_m": 8e8})
    hp = p.housing
    expected = [math.sqrt(k / hp.mass_kg) / (2 * math.pi) for k in hp.stiffness_yz_n_m]
    raw = np.asarray(compute_modes(p, "service", 0.0, 4).raw_frequencies_hz)
    for f in expected:
        assert np.min(np.abs(raw / f - 1.0)) < 1e-6, (f, raw[np.argmin(np.abs(raw - f))])


def test_stiff_housing_mount_gives_the_fixed_bore_modes():
    """Mount stiffness 5e12 N/m: the first four service bending frequencies of the fixed bore (1e-3)."""
    fixed = compute_modes(rb.load_params(), "service", 0.0, 4).bending_frequencies_hz
    stiff = compute_modes(_housing(**{"housing.stiffness_y_n_m": 5e12, "housing.stiffness_z_n_m": 5e12}),
                          "service", 0.0, 4).bending_frequencies_hz
    np.testing.assert_allclose(stiff, fixed, rtol=1e-3)
    soft = compute_modes(_housing(), "service", 0.0, 4).bending_frequencies_hz
    assert soft[0] < fixed[0]  # the 5e8 N/m mount in series with the liner softens the stern support


def test_second_bearing_stiffens_the_service_modes():
    """A second bearing at 2.5-2.8 m (mid-span) is one more support in the modes: the first bending
    frequency rises well above the two-support value."""
    base = rb.load_params()
    two = rb.override(base, {"mid": {"kind": "contact_bearing", "bearing": {"aft_end_m": 2.8, "length_m": 0.3,
                                                                           "n_segments": 2}}})
    f1 = compute_modes(base, "service", 0.0, 2).bending_frequencies_hz[0]
    f2 = compute_modes(two, "service", 0.0, 2).bending_frequencies_hz[0]
    assert f2 > 1.5 * f1
