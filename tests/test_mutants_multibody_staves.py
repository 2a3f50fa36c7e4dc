"""Tests that kill the surviving mutants of rotorbearing/multibody/stave_stepper.py (benchmarks/mutation/).

The suite's sub-steppers always had staves, valid options away from the ends of their ranges, keyword
options and a first sample after the start. Expected values here are StaveSubstepper's documented rules:
the option ranges with their exact ends (tol_v > 0, p_ref > 0), keyword-only options, no staves for no
segments, a sample at the start time recorded by ``start`` with the state's acceleration written out by
hand (m a = F_n mu - k x - c v, mu constant and sliding), and the load-dependent stiffness factor
(p / p_ref)^beta at a small p_ref computed in numpy.
"""

from __future__ import annotations

import numpy as np
import pytest

from rotorbearing._validation import ParameterError
from rotorbearing.friction.laws import Quadratic
from rotorbearing.multibody.stave_stepper import StaveSubstepper

#: mu = 0.15 at every speed (sliding at 3 m/s, tanh(3 / 0.01) = 1 to 1e-260).
CONSTANT_MU = Quadratic(c0=0.15, c1=0.0, c2=0.0, variable="m_s", name="constant-test")
M_KG, K_N_M, C_N_S_M = 0.5, 2.0e6, 40.0


def test_zero_tolerance_is_refused():
    """tol_v_m_s lies in (0, 1] m/s: 0 is refused naming the parameter."""
    with pytest.raises(ParameterError, match="tol_v_m_s"):
        StaveSubstepper([0], M_KG, K_N_M, C_N_S_M, CONSTANT_MU, 1e-2, tol_v_m_s=0.0)


def test_options_are_keyword_only():
    """Everything after v_reg_m_s is keyword-only: ``friction`` passed by position is a TypeError."""
    with pytest.raises(TypeError):
        StaveSubstepper([0], M_KG, K_N_M, C_N_S_M, CONSTANT_MU, 1e-2, True)


def test_no_segments_no_staves():
    """An empty segment list gives 0 staves and empty state vectors."""
    st = StaveSubstepper([], M_KG, K_N_M, C_N_S_M, CONSTANT_MU, 1e-2)
    assert st.n_staves == 0 and st.n_segments == 0
    assert st.x.shape == (0,) and st.v.shape == (0,)


def test_a_sample_at_the_start_time_is_recorded_by_start():
    """set_samples(t0 = 0.1 s) then start(0.1 s): the first sample is the start state, x = v = 0 and
    a = F_n mu / m = 2000 N * 0.15 / 0.5 kg = 600 m/s^2 (two segments of 1000 N on the stave, surface
    speed 3 m/s, mu constant), before any step."""
    st = StaveSubstepper([0, 0], M_KG, K_N_M, C_N_S_M, CONSTANT_MU, 1e-2)
    st.set_samples(0.1, 1000.0, 3)
    st.start(0.1, [1000.0, 1000.0], [3.0, 3.0])
    t, x, v, a = st.history()
    assert t.shape == (1,) and t[0] == pytest.approx(0.1, abs=1e-15)
    assert x[0, 0] == 0.0 and v[0, 0] == 0.0
    assert a[0, 0] == pytest.approx(2000.0 * 0.15 / M_KG, rel=1e-12)


def test_stiffness_factor_at_a_small_reference_pressure():
    """p_ref = 0.5 Pa lies in (0, 1e9] Pa: accepted, and the factor (p / p_ref)^beta at beta = 0.5 for one
    segment of 10 N on 0.02 m^2 (p = 500 Pa) is sqrt(1000)."""
    st = StaveSubstepper([0], M_KG, K_N_M, C_N_S_M, CONSTANT_MU, 1e-2, segment_area_m2=0.02,
                         stiffness_pressure_exponent=0.5, reference_pressure_pa=0.5)
    np.testing.assert_allclose(st.stiffness_factors(np.array([10.0])), [np.sqrt(500.0 / 0.5)], rtol=1e-12)
