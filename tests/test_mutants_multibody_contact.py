"""Tests that kill the surviving mutants of rotorbearing/multibody/contact_law.py (benchmarks/mutation/).

The suite called the array API with the documented keyword arguments, scalars or 2-D state arrays, and
valid constants away from the ends of their ranges. Expected values here are the documented rules of
ContactLawParams (ranges with their exact ends: k > 0, R in (0, 10] m; frozen; the kernels' constant
vector in CPAR_FIELDS order with 1 / v_reg and the regularising stiffness 0 by default), the plain
linear law ``F_n = k d`` (onset smoothing off, no damping) written out in numpy, and the keyword-only
``area_m2`` of contact_state.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from rotorbearing._validation import ParameterError
from rotorbearing.kernels.contact import CPAR_FIELDS
from rotorbearing.kernels.friction import NO_FRICTION
from rotorbearing.multibody.contact_law import ContactLawParams, contact_state, normal_force

K_N_M = 2.0e8


def _cp(**kw):
    base = dict(clearance_m=1e-4, stiffness_n_m=K_N_M, onset_m=0.0)
    base.update(kw)
    return ContactLawParams(**base)


def test_contact_law_params_are_frozen():
    """ContactLawParams is a frozen dataclass: assigning a field raises FrozenInstanceError."""
    cp = _cp()
    with pytest.raises(dataclasses.FrozenInstanceError):
        cp.stiffness_n_m = 1.0


@pytest.mark.parametrize("kw, name", [({"stiffness_n_m": 0.0}, "stiffness_n_m"), ({"radius_m": 0.0}, "radius_m")])
def test_zero_stiffness_and_zero_radius_are_refused(kw, name):
    """k > 0 and R in (0, 10] m are open at 0: both zeros are refused naming the parameter."""
    with pytest.raises(ParameterError, match=name):
        _cp(**kw)


def test_small_positive_stiffness_is_accepted_and_used():
    """k = 0.5 N/m lies in (0, inf): accepted, and 10 um of penetration gives k d = 5e-6 N."""
    cp = _cp(stiffness_n_m=0.5)
    assert normal_force(1e-5, 0.0, cp) == pytest.approx(0.5 * 1e-5, rel=1e-12)


def test_constant_vector_in_kernel_order():
    """as_array() lists the constants in CPAR_FIELDS order, v_reg as its inverse, with the regularising
    stiffness 0 N/m and the area 1 m^2 by default (the values given otherwise), and no water film
    (coefficient 0, the record's default 12 lands and 5 um taper gap)."""
    cp = _cp(exponent=1.5, damping_n_s_m=3.0e4, radius_m=0.1, v_reg_m_s=0.02, onset_m=2e-6)
    expect = {"clearance_m": 1e-4, "stiffness_n_m": K_N_M, "exponent": 1.5, "damping_n_s_m": 3.0e4,
              "onset_m": 2e-6, "radius_m": 0.1, "inv_v_reg_s_m": 50.0, "k_reg_n_m": 0.0, "area_m2": 1.0,
              "film_n_s_m2": 0.0, "film_lands": 12.0, "film_min_gap_m": 5e-6}
    np.testing.assert_allclose(cp.as_array(), [expect[k] for k in CPAR_FIELDS], rtol=1e-15, atol=0.0)
    given = cp.as_array(k_reg_n_m=7.0, area_m2=0.02)
    assert given[CPAR_FIELDS.index("k_reg_n_m")] == 7.0
    assert given[CPAR_FIELDS.index("area_m2")] == 0.02


def test_normal_force_of_a_scalar_is_a_float_and_of_a_vector_is_the_vector():
    """normal_force keeps the input's shape: a scalar gives a float (k d), a 1-D array of three
    penetrations gives the three forces k max(d, 0) (numpy)."""
    cp = _cp()
    f = normal_force(3e-6, 0.0, cp)
    assert isinstance(f, float)
    assert f == pytest.approx(K_N_M * 3e-6, rel=1e-12)
    d = np.array([-1e-6, 2e-6, 5e-6])
    fv = normal_force(d, np.zeros(3), cp)
    assert fv.shape == (3,)
    np.testing.assert_allclose(fv, K_N_M * np.maximum(d, 0.0), rtol=1e-12, atol=0.0)


def test_contact_state_area_is_keyword_only():
    """contact_state(..., cp, *, area_m2): the area passed by position is a TypeError; by keyword the
    frictionless force is k (|e| - c) along -n (here e = (0, -1.5e-4) m: 1e4 N upward)."""
    cp = _cp()
    with pytest.raises(TypeError):
        contact_state([[0.0, -1.5e-4]], [[0.0, 0.0]], 0.0, 0.0, NO_FRICTION, cp, 0.01)
    st = contact_state([[0.0, -1.5e-4]], [[0.0, 0.0]], 0.0, 0.0, NO_FRICTION, cp, area_m2=0.01)
    np.testing.assert_allclose(st.shaft_force_n[0], [0.0, K_N_M * 0.5e-4], rtol=1e-12, atol=1e-9)


def test_defaults_no_damping_and_a_one_micrometre_onset():
    """Defaults: c_d = 0 (a penetration rate adds nothing: F = k d at 10 um and 1 m/s) and the onset depth
    delta = 1e-6 m: at d = 0.5 um the smoothing s(x) = x^2 (3 - 2 x) is s(0.5) = 0.5, F = 0.5 k d; at
    d = 2 um (>= delta) F = k d."""
    cp = ContactLawParams(clearance_m=1e-4, stiffness_n_m=K_N_M)
    assert cp.damping_n_s_m == 0.0 and cp.onset_m == 1e-6
    assert normal_force(1e-5, 1.0, cp) == pytest.approx(K_N_M * 1e-5, rel=1e-12)
    assert normal_force(0.5e-6, 0.0, cp) == pytest.approx(0.5 * K_N_M * 0.5e-6, rel=1e-12)
    assert normal_force(2e-6, 0.0, cp) == pytest.approx(K_N_M * 2e-6, rel=1e-12)
