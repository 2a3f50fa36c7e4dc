"""Tests of rotorbearing.friction.base written for mutants that the suite let survive.

The Python-only path of ``signed_coefficient`` (a law with ``mu`` and ``dmu_dv`` but no compiled
kernel) is checked against the compiled path of the same law, an independent implementation of
``mu(|v|) tanh(v / v_reg)``, and its slope against central finite differences (step 1e-7 m/s:
truncation ~ h^2 f''' ~ 1e-9 relative for v_reg = 1e-2 m/s, rounding ~ 1e-16 / h ~ 1e-9; tolerance 1e-6).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pytest

from rotorbearing.friction import Stribeck, signed_coefficient, signed_coefficient_slope
from rotorbearing.friction.base import FrictionLaw

STRIBECK = Stribeck(mu0=0.6, mu1=0.11, a=3.0, b=0.01)


@dataclass(frozen=True)
class PythonStribeck(FrictionLaw):
    """The same Stribeck curve in plain Python (no kernel): mu1 + (mu0 - mu1) exp(-a v) + b v."""

    name = "python_stribeck"

    def mu(self, v_m_s):
        v = np.asarray(v_m_s, dtype=float)
        return 0.11 + 0.49 * np.exp(-3.0 * v) + 0.01 * v

    def dmu_dv(self, v_m_s):
        v = np.asarray(v_m_s, dtype=float)
        return -3.0 * 0.49 * np.exp(-3.0 * v) + 0.01


V = np.array([-3.0, -0.8, -0.02, -0.004, 0.0, 0.003, 0.01, 0.05, 0.9, 2.5])
V_REG = 1e-2


def test_python_only_law_signed_coefficient_equals_the_compiled_path():
    """Both signs, speeds below, at and above v_reg: equal to the kernel of the same curve (1e-13)."""
    law = PythonStribeck()
    np.testing.assert_allclose(signed_coefficient(law, V, V_REG), signed_coefficient(STRIBECK, V, V_REG),
                               rtol=1e-13, atol=1e-15)
    np.testing.assert_allclose(signed_coefficient_slope(law, V, V_REG), signed_coefficient_slope(STRIBECK, V, V_REG),
                               rtol=1e-13, atol=1e-13)


def test_python_only_law_slope_is_the_derivative():
    """signed_coefficient_slope = d/dv signed_coefficient (central differences, h = 1e-7 m/s), v != 0."""
    law, h = PythonStribeck(), 1e-7
    v = V[V != 0.0]
    fd = (signed_coefficient(law, v + h, V_REG) - signed_coefficient(law, v - h, V_REG)) / (2 * h)
    np.testing.assert_allclose(signed_coefficient_slope(law, v, V_REG), fd, rtol=1e-6, atol=1e-6)


def test_default_dmu_dp_of_a_speed_law_is_zero_with_the_broadcast_shape():
    """A law of the speed alone has dmu/dp = 0: a float for scalars, zeros of the broadcast
    shape of (v, p) for arrays."""
    law = PythonStribeck()
    out = law.dmu_dp(1.0)
    assert isinstance(out, float) and out == 0.0
    arr = law.dmu_dp(1.0, np.array([1e5, 2e5, 3e5]))
    assert isinstance(arr, np.ndarray) and arr.shape == (3,) and not arr.any()
    assert law.dmu_dp(np.array([0.5, 1.0])).shape == (2,)


@pytest.mark.parametrize("missing", ["mu", "dmu_dv"])
def test_a_law_must_define_mu_and_dmu_dv(missing):
    """mu and dmu_dv are abstract: a subclass without one of them cannot be instantiated."""
    body = {"mu": lambda self, v: v, "dmu_dv": lambda self, v: v}
    del body[missing]
    cls = type("Incomplete", (FrictionLaw,), body)
    with pytest.raises(TypeError, match=missing):
        cls()


def test_compiled_signed_coefficient_of_a_scalar_is_a_float():
    """A scalar velocity gives Python floats (coefficient and slope), as for the Python-only path."""
    assert isinstance(signed_coefficient(STRIBECK, 0.5, V_REG), float)
    assert isinstance(signed_coefficient_slope(STRIBECK, -0.5, V_REG), float)


def test_pressure_law_without_pressure_is_its_base_law_at_p_ref():
    """``p_pa=None`` means the law's reference pressure (signed_coefficient docstring), and the
    plain Hersey law at p_ref is its base law exactly: mu(v, p_ref) = mu_base(v) (1e-14)."""
    from rotorbearing.friction.pressure import HerseyScaled

    law = HerseyScaled(STRIBECK, bearing_pressures_pa=())
    np.testing.assert_allclose(signed_coefficient(law, V, V_REG), signed_coefficient(STRIBECK, V, V_REG),
                               rtol=1e-14, atol=1e-16)
    np.testing.assert_allclose(signed_coefficient(law, V, V_REG, law.p_ref_pa),
                               signed_coefficient(STRIBECK, V, V_REG), rtol=1e-14, atol=1e-16)
