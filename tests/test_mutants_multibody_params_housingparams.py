"""Tests of HousingParams' derived quantities and checks, written for mutants the suite let survive.

The existing housing tests compare Exudyn with ``housing_frf``, and both read ``damping_yz_n_s_m``
and ``natural_frequency_yz_hz`` from the record, so a wrong formula there cancels out. Here the
record's numbers are checked against the definitions, computed independently in numpy: the
eigenvalues of ``m x'' + c x' + k x = 0`` (state matrix ``[[0, 1], [-k/m, -c/m]]``) are
``lambda = -zeta w_n +- i w_n sqrt(1 - zeta^2)``, so ``|lambda| = w_n = 2 pi f_n`` and
``-Re(lambda) / |lambda| = zeta``; eigenvalues to 1e-10 relative (double-precision eigensolver on a
2 x 2 matrix). The parameter ranges are those of the HousingParams docstring.
"""

from __future__ import annotations

import numpy as np
import pytest

from rotorbearing._validation import ParameterError
from rotorbearing.multibody.params import HousingParams


@pytest.mark.parametrize("zeta", [0.0, 0.05, 0.3])
def test_damping_and_natural_frequency_are_those_of_the_modal_definition(zeta):
    """Different y and z stiffnesses, a non-default mass: per axis, the 1-DOF system built from the
    record's (m, c, k) has |lambda| = 2 pi f_n (the record's f_n) and damping ratio zeta."""
    hp = HousingParams(mass_kg=180.0, stiffness_y_n_m=2e8, stiffness_z_n_m=8e8, damping_ratio=zeta)
    k_yz = (2e8, 8e8)
    assert hp.stiffness_yz_n_m == k_yz
    for k, c, f_n in zip(k_yz, hp.damping_yz_n_s_m, hp.natural_frequency_yz_hz):
        lam = np.linalg.eigvals(np.array([[0.0, 1.0], [-k / 180.0, -c / 180.0]]))
        w_n = np.abs(lam[0])
        assert w_n == pytest.approx(2.0 * np.pi * f_n, rel=1e-10)
        assert w_n == pytest.approx(np.sqrt(k / 180.0), rel=1e-10)
        assert -lam[0].real / w_n == pytest.approx(zeta, rel=1e-10, abs=1e-12)


@pytest.mark.parametrize("field, bad", [("mass_kg", -1.0), ("mass_kg", 2e5), ("stiffness_z_n_m", 0.0),
                                        ("stiffness_y_n_m", 0.0), ("stiffness_z_n_m", 2e14),
                                        ("damping_ratio", -0.01), ("damping_ratio", 2.01)])
def test_out_of_range_values_are_refused_naming_the_field(field, bad):
    """mass in (0, 1e5] kg, stiffnesses in (0, 1e14] N/m, damping ratio in [0, 2]."""
    with pytest.raises(ParameterError, match=rf"housing\.{field}"):
        HousingParams(**{field: bad})


def test_range_ends_that_are_allowed():
    """The closed ends of the ranges are accepted: damping ratio 0 and 2, mass 1e5 kg, stiffness 1e14 N/m."""
    HousingParams(damping_ratio=0.0)
    HousingParams(damping_ratio=2.0)
    HousingParams(mass_kg=1e5, stiffness_y_n_m=1e14, stiffness_z_n_m=1e14)


@pytest.mark.parametrize("value", [1, "true", None])
def test_enabled_must_be_a_bool(value):
    """``enabled`` is true or false; 1, "true" or None are refused naming it (no truthiness guess)."""
    with pytest.raises(ParameterError, match=r"housing\.enabled"):
        HousingParams(enabled=value)


def test_default_housing_is_lightly_damped_as_documented():
    """The default mount damping is zeta = 0.05 ("the few per cent of a bolted steel structure",
    HousingParams docstring): at resonance the closed-form receptance 1 / (k - m w^2 + i c w) is
    amplified 1 / (2 zeta) = 10 times over the static 1 / k (1e-9)."""
    from rotorbearing.multibody.housing import housing_frf

    hp = HousingParams(enabled=True)
    for j, (k, f_n) in enumerate(zip(hp.stiffness_yz_n_m, hp.natural_frequency_yz_hz)):
        assert abs(housing_frf(f_n, hp)[j]) * k == pytest.approx(10.0, rel=1e-9)


@pytest.mark.parametrize("field, end", [("mass_kg", 1e5), ("stiffness_y_n_m", 1e14), ("stiffness_z_n_m", 1e14),
                                        ("damping_ratio", 2.0)])
def test_first_value_above_a_closed_range_end_is_refused(field, end):
    """The closed upper ends are exact: the next double above each is refused (the error message states
    the range, e.g. (0, 100000] kg)."""
    HousingParams(**{field: end})
    with pytest.raises(ParameterError, match=rf"housing\.{field}"):
        HousingParams(**{field: float(np.nextafter(end, np.inf))})


@pytest.mark.parametrize("field", ["mass_kg", "stiffness_y_n_m", "stiffness_z_n_m"])
def test_smallest_positive_values_accepted(field):
    """Mass and stiffnesses are only required to be > 0: 0.5 (below any integer bound) is accepted."""
    HousingParams(**{field: 0.5})
