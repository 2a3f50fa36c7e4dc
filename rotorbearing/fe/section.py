"""Properties of a solid circular shaft section and its material, written once.

Used by the finite-element shaft (:class:`rotorbearing.fe.params.FeShaftParams`) and the
rigid-body chain (:class:`rotorbearing.multibody.params.ShaftParams`).
"""
from __future__ import annotations

import math


def circle_area_m2(diameter_m: float) -> float:
    """Cross-section area A = pi D^2 / 4 [m^2] of a solid circle of diameter ``diameter_m`` [m]."""
    return math.pi * diameter_m**2 / 4.0


def circle_second_moment_m4(diameter_m: float) -> float:
    """Second moment of area I = pi D^4 / 64 [m^4] of a solid circle [m]."""
    return math.pi * diameter_m**4 / 64.0


def circle_polar_moment_m4(diameter_m: float) -> float:
    """Polar moment J = pi D^4 / 32 = 2 I [m^4] of a solid circle [m]."""
    return math.pi * diameter_m**4 / 32.0


def shear_modulus_pa(youngs_modulus_pa: float, poisson_ratio: float) -> float:
    """Shear modulus G = E / (2 (1 + nu)) [Pa] of an isotropic material."""
    return youngs_modulus_pa / (2.0 * (1.0 + poisson_ratio))


def cowper_shear_coefficient(poisson_ratio: float) -> float:
    """Timoshenko shear coefficient of a solid circle, 6 (1 + nu) / (7 + 6 nu) (Cowper 1966) [-]."""
    nu = poisson_ratio
    return 6.0 * (1.0 + nu) / (7.0 + 6.0 * nu)


class SolidCircularShaft:
    """Derived properties of a uniform solid circular shaft, for parameter records that have
    ``length_m``, ``diameter_m`` [m], ``youngs_modulus_pa`` [Pa], ``poisson_ratio`` [-] and
    ``density_kg_m3`` [kg/m^3] fields (a mixin without fields of its own)."""

    @property
    def area_m2(self) -> float:
        """Cross-section area A = pi D^2 / 4 [m^2]."""
        return circle_area_m2(self.diameter_m)

    @property
    def second_moment_m4(self) -> float:
        """Second moment of area I = pi D^4 / 64 [m^4]."""
        return circle_second_moment_m4(self.diameter_m)

    @property
    def polar_moment_m4(self) -> float:
        """Polar moment J = pi D^4 / 32 [m^4]."""
        return circle_polar_moment_m4(self.diameter_m)

    @property
    def shear_modulus_pa(self) -> float:
        """G = E / (2 (1 + nu)) [Pa]."""
        return shear_modulus_pa(self.youngs_modulus_pa, self.poisson_ratio)

    @property
    def mass_kg(self) -> float:
        """Shaft mass rho A L [kg]."""
        return self.density_kg_m3 * self.area_m2 * self.length_m
