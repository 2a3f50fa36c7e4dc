"""Stave liner presets: material ranges as data, and the stave mass, stiffness and frequency they give.

The presets live in ``rotorbearing/models/liners.toml`` (rubber, polymer, composite), each a
range of Young's modulus, Poisson ratio, density and loss factor with its source (all from
memory, as the file says). This module turns a material point and the stave geometry
(48 x 101 x 20 mm liner on a 3 mm steel strip) into the 1-DOF stave of the sliding direction.

Stiffness. The tangential stiffness of the stave surface is the liner layer bonded at its base
and loaded in shear at its face, a short cantilever of height t (thickness), section w x l
(width along the sliding direction, axial length): shear and bending in series (Timoshenko),

    1 / k = t / (G w l) + t^3 / (3 E I),   I = l w^3 / 12,   G = E / (2 (1 + nu)).   (1)

For the default geometry the shear term dominates (k = 0.82 G w l / t at nu = 0.5).

Mass. Two bounds of the modal mass: the liner's own first shear mode with its base held, whose
quarter-wave frequency ``c_s / (4 t)`` the static k of pure shear reproduces with
``m = 4 / pi^2 rho w l t`` (lower bound); the whole liner plus its steel strip moving as one
body on a compliant bond (upper bound; the reading behind the model's default 0.25 kg).

Damping. ``zeta = eta / 2`` from the material loss factor (at resonance).
"""

from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass

from rotorbearing._validation import ParameterError, check_real
from rotorbearing.presets import model_path

__all__ = ["StaveGeometry", "LinerPreset", "StaveMaterialPoint", "load_liners", "stave_stiffness_n_m",
           "stave_mass_bounds_kg", "stave_frequency_hz"]

_GEOMETRY_KEYS = ("width_m", "length_m", "thickness_m", "backing_thickness_m", "backing_density_kg_m3")
_PRESET_KEYS = ("description", "youngs_modulus_pa", "poisson_ratio", "density_kg_m3", "loss_factor")


@dataclass(frozen=True)
class StaveGeometry:
    """The liner block of one stave over one contact segment [m], and its steel backing strip.

    Parameters
    ----------
    width_m : float
        Circumferential width (along the sliding direction) [m].
    length_m : float
        Axial length [m].
    thickness_m : float
        Liner thickness [m].
    backing_thickness_m : float
        Steel backing strip thickness [m] (0: none).
    backing_density_kg_m3 : float
        Density of the strip [kg/m^3].
    """

    width_m: float = 0.048
    length_m: float = 0.608 / 6.0
    thickness_m: float = 0.020
    backing_thickness_m: float = 0.003
    backing_density_kg_m3: float = 7850.0

    def __post_init__(self):
        for name in ("width_m", "length_m", "thickness_m"):
            check_real(f"geometry.{name}", getattr(self, name), 0.0, 10.0, lo_open=True)
        check_real("geometry.backing_thickness_m", self.backing_thickness_m, 0.0, 1.0)
        check_real("geometry.backing_density_kg_m3", self.backing_density_kg_m3, 0.0, 1e5)

    @property
    def liner_volume_m3(self) -> float:
        """w l t [m^3]."""
        return self.width_m * self.length_m * self.thickness_m

    @property
    def backing_mass_kg(self) -> float:
        """Mass of the steel strip [kg]."""
        return self.width_m * self.length_m * self.backing_thickness_m * self.backing_density_kg_m3


@dataclass(frozen=True)
class StaveMaterialPoint:
    """One material point: Young's modulus [Pa], Poisson ratio [-], density [kg/m^3], loss factor [-]."""

    youngs_modulus_pa: float
    poisson_ratio: float
    density_kg_m3: float
    loss_factor: float

    def __post_init__(self):
        check_real("youngs_modulus_pa", self.youngs_modulus_pa, 0.0, 1e12, lo_open=True)
        check_real("poisson_ratio", self.poisson_ratio, -1.0, 0.5, lo_open=True)
        check_real("density_kg_m3", self.density_kg_m3, 0.0, 1e5, lo_open=True)
        check_real("loss_factor", self.loss_factor, 0.0, 4.0)

    @property
    def shear_modulus_pa(self) -> float:
        """G = E / (2 (1 + nu)) [Pa]."""
        return self.youngs_modulus_pa / (2.0 * (1.0 + self.poisson_ratio))

    @property
    def damping_ratio(self) -> float:
        """zeta = eta / 2 [-]."""
        return 0.5 * self.loss_factor


def _range(name, value, lo, hi):
    if not (isinstance(value, (list, tuple)) and len(value) == 2):
        raise ParameterError(f"{name} must be a range [lo, hi], got {value!r}")
    a = check_real(f"{name}[0]", value[0], lo, hi)
    b = check_real(f"{name}[1]", value[1], lo, hi)
    if b < a:
        raise ParameterError(f"{name} = [{a:g}, {b:g}]: lo must not exceed hi")
    return (a, b)


@dataclass(frozen=True)
class LinerPreset:
    """A liner material class: ranges [lo, hi] of E [Pa], nu [-], rho [kg/m^3], eta [-]."""

    name: str
    description: str
    youngs_modulus_pa: tuple
    poisson_ratio: tuple
    density_kg_m3: tuple
    loss_factor: tuple

    def __post_init__(self):
        p = f"{self.name}."
        e = _range(p + "youngs_modulus_pa", self.youngs_modulus_pa, 1.0, 1e12)
        object.__setattr__(self, "youngs_modulus_pa", e)
        object.__setattr__(self, "poisson_ratio", _range(p + "poisson_ratio", self.poisson_ratio, -0.99, 0.5))
        object.__setattr__(self, "density_kg_m3", _range(p + "density_kg_m3", self.density_kg_m3, 1.0, 1e5))
        object.__setattr__(self, "loss_factor", _range(p + "loss_factor", self.loss_factor, 0.0, 4.0))

    def point(self, s_e=0.5, s_nu=0.5, s_rho=0.5, s_eta=0.5) -> StaveMaterialPoint:
        """The material at fractions ``s`` in [0, 1] of each range (E geometric, the rest linear)."""
        for n, s in (("s_e", s_e), ("s_nu", s_nu), ("s_rho", s_rho), ("s_eta", s_eta)):
            check_real(n, s, 0.0, 1.0)
        e0, e1 = self.youngs_modulus_pa
        lin = lambda r, s: r[0] + s * (r[1] - r[0])  # noqa: E731
        return StaveMaterialPoint(e0 * (e1 / e0) ** s_e, lin(self.poisson_ratio, s_nu),
                                  lin(self.density_kg_m3, s_rho), lin(self.loss_factor, s_eta))

    def ranges(self, geometry: StaveGeometry) -> dict:
        """Ranges of G [Pa], k [N/m], the modal mass bounds [kg], zeta [-] and f_n [Hz] (lowest, highest)."""
        corners = [StaveMaterialPoint(e, nu, rho, 0.0) for e in self.youngs_modulus_pa
                   for nu in self.poisson_ratio for rho in self.density_kg_m3]
        g = [c.shear_modulus_pa for c in corners]
        k = [stave_stiffness_n_m(c, geometry) for c in corners]
        m = [b for c in corners for b in stave_mass_bounds_kg(c, geometry)]
        f = [stave_frequency_hz(stave_stiffness_n_m(c, geometry), b) for c in corners
             for b in stave_mass_bounds_kg(c, geometry)]
        return {"shear_modulus_pa": (min(g), max(g)), "stiffness_n_m": (min(k), max(k)), "mass_kg": (min(m), max(m)),
                "damping_ratio": (0.5 * self.loss_factor[0], 0.5 * self.loss_factor[1]),
                "natural_frequency_hz": (min(f), max(f))}


def stave_stiffness_n_m(material: StaveMaterialPoint, geometry: StaveGeometry) -> float:
    """Tangential stiffness of the stave face, shear and bending of the liner in series, eq. (1) [N/m]."""
    w, l, t = geometry.width_m, geometry.length_m, geometry.thickness_m
    inertia_m4 = l * w ** 3 / 12.0
    compliance = t / (material.shear_modulus_pa * w * l) + t ** 3 / (3.0 * material.youngs_modulus_pa * inertia_m4)
    return 1.0 / compliance


def stave_mass_bounds_kg(material: StaveMaterialPoint, geometry: StaveGeometry) -> tuple:
    """(lower, upper) modal mass [kg]: ``4 / pi^2`` of the liner; the liner plus its steel strip."""
    liner = material.density_kg_m3 * geometry.liner_volume_m3
    return 4.0 / math.pi ** 2 * liner, liner + geometry.backing_mass_kg


def stave_frequency_hz(stiffness_n_m: float, mass_kg: float) -> float:
    """Undamped natural frequency ``sqrt(k / m) / (2 pi)`` [Hz]."""
    check_real("stiffness_n_m", stiffness_n_m, 0.0, lo_open=True)
    check_real("mass_kg", mass_kg, 0.0, lo_open=True)
    return math.sqrt(stiffness_n_m / mass_kg) / (2.0 * math.pi)


def load_liners(path=None) -> tuple:
    """Read the liner presets and geometry (default ``rotorbearing/models/liners.toml``).

    Returns
    -------
    (geometry, presets) : (StaveGeometry, dict of str -> LinerPreset)

    Raises
    ------
    ParameterError
        Unreadable file, an unknown table or key, or a value out of range (naming it).
    """
    path = model_path("liners.toml") if path is None else path
    try:
        with open(path, "rb") as f:
            data = tomllib.load(f)
    except (OSError, tomllib.TOMLDecodeError) as exc:
        raise ParameterError(f"{path}: cannot read the liner presets ({exc})") from exc
    geo = data.pop("geometry", {})
    bad = sorted(set(geo) - set(_GEOMETRY_KEYS))
    if bad:
        raise ParameterError(f"{path}: [geometry] unknown key(s) {bad}; allowed: {list(_GEOMETRY_KEYS)}")
    presets = {}
    for name, table in data.items():
        if not isinstance(table, dict):
            raise ParameterError(f"{path}: top-level key {name!r} must be a table")
        bad = sorted(set(table) - set(_PRESET_KEYS))
        missing = sorted(set(_PRESET_KEYS) - set(table))
        if bad or missing:
            raise ParameterError(f"{path}: [{name}] unknown key(s) {bad}, missing {missing}; allowed: "
                                 f"{list(_PRESET_KEYS)}")
        presets[name] = LinerPreset(name=name, **table)
    if not presets:
        raise ParameterError(f"{path}: no liner preset")
    return StaveGeometry(**geo), presets
