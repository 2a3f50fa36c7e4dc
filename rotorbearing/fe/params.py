"""Parameters of the finite-element shaft: section, material, mesh, supports (frozen, validated, SI).

Coordinates (as the rigid chain, :mod:`rotorbearing.multibody.shaft`): shaft axis along global
x (x = 0 forward/drive end, x = L aft end), y horizontal, z vertical up; the shaft spins in the
positive sense about +x. Each node carries six degrees of freedom, in this order
(:data:`DOF_NAMES`):

==========  =====================================================  =======
index       coordinate                                             unit
==========  =====================================================  =======
0 ``ux``    axial displacement                                     m
1 ``uy``    lateral displacement, horizontal                       m
2 ``uz``    lateral displacement, vertical                         m
3 ``rx``    torsion angle about x (on top of the spin angle)       rad
4 ``ry``    small rotation about y (``ry ~ -d uz / dx``)           rad
5 ``rz``    small rotation about z (``rz ~ +d uy / dx``)           rad
==========  =====================================================  =======
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from rotorbearing._validation import ParameterError, check_int, check_real
from rotorbearing.fe.section import SolidCircularShaft, cowper_shear_coefficient

__all__ = ["DOF_NAMES", "FeShaftParams", "PointSupport", "pinned_pinned", "dof_index"]

#: Degrees of freedom of a node, in storage order.
DOF_NAMES = ("ux", "uy", "uz", "rx", "ry", "rz")


def dof_index(name):
    """Index 0..5 of a node DOF name (see :data:`DOF_NAMES`)."""
    if name not in DOF_NAMES:
        raise ParameterError(f"dof = {name!r} is not one of {list(DOF_NAMES)}")
    return DOF_NAMES.index(name)


@dataclass(frozen=True)
class FeShaftParams(SolidCircularShaft):
    """Uniform solid shaft, meshed into Timoshenko beam elements.

    Parameters
    ----------
    length_m : float
        Shaft length L [m], (0, 100]; 5 m (paper, section 2.2; as
        :class:`rotorbearing.multibody.params.ShaftParams`).
    diameter_m : float
        Diameter D [m], (0, 2]; 185 mm (paper, section 2.2).
    youngs_modulus_pa : float
        E [Pa], (0, 1e13]; 210 GPa, structural steel.
    density_kg_m3 : float
        rho [kg/m^3], (0, 1e5]; 7850, structural steel.
    poisson_ratio : float
        nu [-], (-1, 0.5); 0.3. Sets G = E / (2 (1 + nu)) and, when ``shear_coefficient`` is
        None, the Cowper (1966) coefficient of a solid circle 6 (1 + nu) / (7 + 6 nu) (the
        chain's value).
    n_elements : int
        Target number of elements along the length, [1, 2000]; the mesh has this many
        equal elements when no station falls between their nodes, otherwise each interval
        between stations is split into ``ceil(interval / (L / n_elements))`` equal elements.
    station_positions_m : tuple of float
        Axial positions [m] in [0, L] that must be nodes (support, bearing and contact
        segment centres); the ends are always nodes.
    shear_coefficient : float or None
        k_s [-], (0, 2]; None: Cowper's value from ``poisson_ratio``.
    shear : bool
        Shear deformation (Timoshenko). False: Euler-Bernoulli bending (phi = 0).
    rotary_inertia : bool
        Rotary inertia rho I of the cross-section (False: no rotary inertia; the gyroscopic
        matrix stays).

    Examples
    --------
    >>> p = FeShaftParams(n_elements=20, station_positions_m=(0.3, 4.696))
    >>> round(p.mass_kg, 1)
    1055.0
    """

    length_m: float = 5.0
    diameter_m: float = 0.185
    youngs_modulus_pa: float = 210e9
    density_kg_m3: float = 7850.0
    poisson_ratio: float = 0.3
    n_elements: int = 40
    station_positions_m: tuple = ()
    shear_coefficient: float | None = None
    shear: bool = True
    rotary_inertia: bool = True

    def __post_init__(self):
        L = check_real("fe_shaft.length_m", self.length_m, 0.0, 100.0, lo_open=True)
        check_real("fe_shaft.diameter_m", self.diameter_m, 0.0, 2.0, lo_open=True)
        check_real("fe_shaft.youngs_modulus_pa", self.youngs_modulus_pa, 0.0, 1e13, lo_open=True)
        check_real("fe_shaft.density_kg_m3", self.density_kg_m3, 0.0, 1e5, lo_open=True)
        check_real("fe_shaft.poisson_ratio", self.poisson_ratio, -1.0, 0.5, lo_open=True, hi_open=True)
        check_int("fe_shaft.n_elements", self.n_elements, 1, 2000)
        if self.shear_coefficient is not None:
            check_real("fe_shaft.shear_coefficient", self.shear_coefficient, 0.0, 2.0, lo_open=True)
        for name in ("shear", "rotary_inertia"):
            if not isinstance(getattr(self, name), bool):
                raise ParameterError(f"fe_shaft.{name} must be True or False, got {getattr(self, name)!r}")
        st = tuple(float(check_real("fe_shaft.station_positions_m", x, 0.0, L)) for x in self.station_positions_m)
        object.__setattr__(self, "station_positions_m", st)

    @classmethod
    def from_shaft(cls, shaft, **kw):
        """The FE parameters of a shaft record with the fields of ``multibody.params.ShaftParams``.

        ``shaft`` needs ``length_m, diameter_m, youngs_modulus_pa, density_kg_m3, poisson_ratio``;
        ``kw`` sets the mesh fields (``n_elements``, ``station_positions_m``, ...).
        """
        names = ("length_m", "diameter_m", "youngs_modulus_pa", "density_kg_m3", "poisson_ratio")
        return cls(**{n: getattr(shaft, n) for n in names}, **kw)

    @property
    def effective_shear_coefficient(self) -> float:
        """k_s [-]: the given one, else Cowper's 6 (1 + nu) / (7 + 6 nu)."""
        if self.shear_coefficient is not None:
            return float(self.shear_coefficient)
        return cowper_shear_coefficient(self.poisson_ratio)

    def node_positions_m(self):
        """Axial node positions [m], ascending: the ends, the stations, equal elements between them."""
        L = self.length_m
        h = L / self.n_elements
        tol = 1e-9 * L
        cuts = sorted({0.0, L, *self.station_positions_m})
        merged = [cuts[0]]
        for x in cuts[1:]:
            if x - merged[-1] > tol:
                merged.append(x)
        merged[-1] = L
        xs = [0.0]
        for a, b in zip(merged[:-1], merged[1:]):
            n = max(1, math.ceil((b - a) / h - 1e-9))
            xs.extend(a + (b - a) * np.arange(1, n + 1) / n)
        return np.array(xs)


@dataclass(frozen=True)
class PointSupport:
    """A support at one station: fixed DOFs and/or springs and dampers to ground.

    Parameters
    ----------
    position_m : float
        Axial position [m] (must be a node of the mesh: put it in ``station_positions_m``).
    fixed : tuple of str
        DOF names (see :data:`DOF_NAMES`) held at zero (eliminated from the model).
    stiffness : tuple of 6 float
        Spring to ground per DOF: [N/m] for ux, uy, uz; [N m/rad] for rx, ry, rz; each
        in [0, 1e14].
    damping : tuple of 6 float
        Damper to ground per DOF: [N s/m], [N m s/rad]; each in [0, 1e12].
    name : str
        Label for reports.

    Examples
    --------
    >>> s = PointSupport(0.3, stiffness=(1e9, 5e8, 5e8, 0, 0, 0), name="forward")
    >>> s.fixed
    ()
    """

    position_m: float
    fixed: tuple = ()
    stiffness: tuple = (0.0,) * 6
    damping: tuple = (0.0,) * 6
    name: str = ""

    def __post_init__(self):
        check_real("support.position_m", self.position_m, 0.0, 100.0)
        fixed = tuple(self.fixed)
        for d in fixed:
            dof_index(d)
        if len(set(fixed)) != len(fixed):
            raise ParameterError(f"support.fixed = {fixed!r} names a DOF twice")
        object.__setattr__(self, "fixed", fixed)
        for field, hi in (("stiffness", 1e14), ("damping", 1e12)):
            vals = tuple(getattr(self, field))
            if len(vals) != 6:
                raise ParameterError(f"support.{field} needs 6 values (ux, uy, uz, rx, ry, rz), got {len(vals)}")
            vals = tuple(check_real(f"support.{field}[{DOF_NAMES[i]}]", v, 0.0, hi) for i, v in enumerate(vals))
            object.__setattr__(self, field, vals)


def pinned_pinned(length_m):
    """Simply supported ends as the rigid chain's ``"pinned-pinned"`` supports.

    x = 0: ux, uy, uz fixed (a spherical joint); x = L: uy, uz fixed. Torsion is free at
    both ends, the axial motion fixed-free.
    """
    L = check_real("length_m", length_m, 0.0, 100.0, lo_open=True)
    return (PointSupport(0.0, fixed=("ux", "uy", "uz"), name="pin_forward"),
            PointSupport(L, fixed=("uy", "uz"), name="pin_aft"))
