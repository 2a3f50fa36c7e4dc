"""Tests of rotorbearing.friction.laws written for mutants that the suite let survive.

Each test names the behaviour it pins; the expected values are closed forms written out here
(the paper's eq. (5) for the Stribeck law), a scalar-by-scalar evaluation of the same law, or
the parameter rules stated in the laws' docstrings. The mutation report
(benchmarks/mutation/report.md) lists which surviving mutant each test kills.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from rotorbearing import ParameterError
from rotorbearing.friction import MonotoneInterpolation, Stribeck
from rotorbearing.friction.pressure import HerseyScaled


def test_stribeck_default_is_eq5_without_viscous_term():
    """``b`` defaults to 0, so ``Stribeck(mu0, mu1, a)`` is the paper's eq. (5),
    ``mu = mu1 + (mu0 - mu1) exp(-a v)``, written out here; exact up to rounding (1e-14)."""
    law = Stribeck(mu0=0.6, mu1=0.11, a=3.0)
    for v in (0.5, 1.0, 4.0):
        assert law.mu(v) == pytest.approx(0.11 + 0.49 * math.exp(-3.0 * v), rel=1e-14, abs=1e-15)
        assert law.dmu_dv(v) == pytest.approx(-3.0 * 0.49 * math.exp(-3.0 * v), rel=1e-14, abs=1e-15)


@pytest.mark.parametrize("rng", [5.0, (1.0, 2.0, 3.0), (1.0,)])
def test_valid_range_that_is_not_a_pair_is_a_parameter_error(rng):
    """A range that does not unpack into (lo, hi) (TypeError: a number; ValueError: 1 or 3 entries)
    is refused with a ParameterError naming ``valid_range_m_s`` (laws.py ``_check_range``)."""
    with pytest.raises(ParameterError, match="valid_range_m_s"):
        Stribeck(mu0=0.6, mu1=0.11, a=3.0, valid_range_m_s=rng)


@pytest.mark.parametrize("field", ["mu0", "mu1", "a"])
@pytest.mark.parametrize("value", [0.0, -0.1])
def test_stribeck_positive_parameters_refuse_zero_and_negative(field, value):
    """mu0, mu1 and a must be > 0 (docstring of Stribeck): 0 and a negative value are refused, naming the field."""
    kw = {"mu0": 0.6, "mu1": 0.11, "a": 3.0, field: value}
    with pytest.raises(ParameterError, match=field):
        Stribeck(**kw)


def test_stribeck_viscous_slope_may_be_zero_not_negative():
    """b >= 0 (docstring): 0 is eq. (5) itself, a negative b is refused naming it."""
    Stribeck(mu0=0.6, mu1=0.11, a=3.0, b=0.0)
    with pytest.raises(ParameterError, match="b"):
        Stribeck(mu0=0.6, mu1=0.11, a=3.0, b=-1e-3)


@pytest.mark.parametrize("n_v, n_mu", [(3, 2), (2, 3)])
def test_pchip_node_count_mismatch_refused_either_way(n_v, n_mu):
    """v_nodes_m_s and mu_nodes must have the same length, whichever is longer."""
    with pytest.raises(ParameterError, match="mu_nodes"):
        MonotoneInterpolation(v_nodes_m_s=tuple(np.linspace(0.2, 4.0, n_v)), mu_nodes=tuple(np.linspace(0.3, 0.1, n_mu)))


def test_slopes_broadcast_a_scalar_speed_against_pressures():
    """``dmu_dv`` and ``dmu_dp`` of a pressure law with a scalar speed and an array of pressures
    return the broadcast array, equal entry by entry to scalar calls (the same kernel, 1e-15)."""
    law = HerseyScaled(Stribeck(mu0=0.6, mu1=0.11, a=3.0))
    p = np.array([1e5, 2e5, 4e5])
    for method in (law.mu, law.dmu_dv, law.dmu_dp):
        out = method(1.0, p)
        assert isinstance(out, np.ndarray) and out.shape == (3,)
        np.testing.assert_allclose(out, [method(1.0, float(x)) for x in p], rtol=1e-15, atol=0.0)


def test_pchip_through_two_nodes_is_the_straight_line():
    """Two nodes are enough (min_len 2): PCHIP through two points is the chord
    ``mu = m0 + (m1 - m0) (v - v0) / (v1 - v0)``, slope constant (written out here, 1e-14)."""
    law = MonotoneInterpolation(v_nodes_m_s=(0.5, 2.5), mu_nodes=(0.3, 0.1))
    for v in (0.5, 1.0, 2.0, 2.5):
        assert law.mu(v) == pytest.approx(0.3 - 0.2 * (v - 0.5) / 2.0, rel=1e-14)
        assert law.dmu_dv(v) == pytest.approx(-0.1, rel=1e-14)
    with pytest.raises(ParameterError, match="v_nodes_m_s needs at least 2"):  # the speeds are checked first
        MonotoneInterpolation(v_nodes_m_s=(0.5,), mu_nodes=(0.3, 0.2))


@pytest.mark.parametrize("rng", [(-0.1, 1.0), (1.0, 1.0), (2.0, 1.0)])
def test_valid_range_needs_non_negative_lo_below_hi(rng):
    """valid_range_m_s = (lo, hi) with 0 <= lo < hi [m/s] (``_check_range``): a negative lo,
    an empty range and a reversed range are refused."""
    with pytest.raises(ParameterError, match=r"valid_range_m_s\[[01]\]"):
        Stribeck(mu0=0.6, mu1=0.11, a=3.0, valid_range_m_s=rng)
    Stribeck(mu0=0.6, mu1=0.11, a=3.0, valid_range_m_s=(0.0, 1.0))  # lo = 0 is allowed


def test_out_of_range_warning_points_at_the_caller():
    """The "warn" policy's RuntimeWarning is attributed to the line that called mu / dmu_dv /
    signed_coefficient (stacklevel), so a user sees their own call, not the library's internals."""
    from rotorbearing.friction import signed_coefficient

    law = Stribeck(mu0=0.6, mu1=0.11, a=3.0, valid_range_m_s=(0.2, 4.0), outside="warn")
    with pytest.warns(RuntimeWarning, match="outside its valid range") as rec:
        law.mu(5.0)
        law.dmu_dv(5.0)
        signed_coefficient(law, 5.0, 1e-3)
    assert len(rec) == 3
    for w in rec:  # called directly from this function, so one frame further up is pytest's
        assert w.filename == __file__, w.filename


def test_load_independent_law_broadcasts_and_checks_a_given_pressure():
    """A load-independent law ignores the pressure's value but not its shape or sign: a scalar speed
    against n pressures gives n equal values mu(v) (eq. (5) written out, 1e-14), a negative pressure
    is refused (``check_pressures``: p >= 0)."""
    law = Stribeck(mu0=0.6, mu1=0.11, a=3.0)
    out = law.mu(1.0, np.array([1e5, 2e5]))
    assert isinstance(out, np.ndarray) and out.shape == (2,)
    np.testing.assert_allclose(out, 0.11 + 0.49 * math.exp(-3.0), rtol=1e-14)
    with pytest.raises(ParameterError, match="p_pa"):
        law.mu(1.0, -1.0)


@pytest.mark.parametrize("make", [
    lambda: Stribeck(mu0=0.6, mu1=0.11, a=3.0),
    lambda: MonotoneInterpolation(v_nodes_m_s=(0.5, 2.5), mu_nodes=(0.3, 0.1)),
])
def test_laws_are_frozen(make):
    """A law's kernel coefficients are computed once in __post_init__, so a law must be immutable:
    assigning a field afterwards would leave mu computed from the old numbers (frozen dataclass)."""
    import dataclasses

    law = make()
    name = dataclasses.fields(law)[0].name
    with pytest.raises(dataclasses.FrozenInstanceError):
        setattr(law, name, 1.0)


def test_kernel_spec_is_derived_not_an_argument():
    """``_spec`` (the kernel coefficients) is computed from the law's parameters and is not a
    constructor argument (field(init=False)), so it cannot be passed in disagreeing with them."""
    import inspect

    from rotorbearing.friction import PaperEq8, Quadratic

    for cls in (Quadratic, PaperEq8, Stribeck, MonotoneInterpolation, HerseyScaled):
        assert "_spec" not in inspect.signature(cls).parameters, cls.__name__


@pytest.mark.parametrize("variable", ["m_s", "xyz"])
def test_paper_eq8_refuses_any_variable_but_rpm(variable):
    """Eq. (8) is a polynomial in rpm (PaperEq8 docstring): any other variable, valid for Quadratic
    ("m_s") or not, is refused with the reason."""
    from rotorbearing.friction import PaperEq8

    with pytest.raises(ParameterError, match="rpm only"):
        PaperEq8(variable=variable)


def test_stribeck_coefficients_are_a_dict_with_units_in_the_keys():
    """``coefficients`` is a property giving the parameters by name, the units in the keys
    (``a_s_m``, ``b_s_m`` [s/m]), as the fit tables and the CLI print them."""
    law = Stribeck(mu0=0.6, mu1=0.11, a=3.0, b=0.01)
    assert law.coefficients == {"mu0": 0.6, "mu1": 0.11, "a_s_m": 3.0, "b_s_m": 0.01}
