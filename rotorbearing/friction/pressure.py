"""Friction laws that depend on the contact pressure as well as the sliding speed: mu(v, p).

The contact pressure of a segment is its normal force over its projected area,
``p = F_n / (l_seg D)`` [Pa]; every segment of the multibody bearing, the stave sub-stepper
and the reduced model (with a contact area) pass their instantaneous pressure to the law,
so a fluctuating normal force modulates mu as well as scaling the friction force.

- :class:`HerseyScaled`: a load-independent law ``mu_0(v)`` measured at ``p_ref`` read as a
  function of the Hersey number ``eta v / p``: ``mu(v, p) = mu_0(v p_ref / p)``;
- :class:`PressureTable`: a user table mu(v, p) at several pressures (PCHIP in v, linear
  in p), read from CSV by :func:`load_pressure_table`.

Both evaluate the compiled kernel (:mod:`rotorbearing.kernels.friction`,
``FAMILY_HERSEY`` and ``FAMILY_TABLE_VP``), the code the simulations run. The default law
of the simulations stays load-independent (``friction_law = "best"``).

Reference pressure of Table 1. The paper gives Table 1 with "the pressure is 0.2 MPa"
among the test parameters (section 2.2) and runs its tests at "the bearing pressure
0.20 MPa" (section 2.3), so :data:`TABLE1_PRESSURE_PA` = 0.2 MPa: the rig's nominal
specific bearing pressure W / (L D). The paper does not say whether the shaft's own weight
is in W; the model's 0.2 MPa load case adds self weight (static stern force 28 196 N, mean
pressure 0.251 MPa; at zero load 5455 N, 48.5 kPa: :data:`LOAD_CASE_PRESSURES_PA`). Table 1
is a bearing-level coefficient (torque over R W), so :class:`HerseyScaled` is normalised by
default so that its force-weighted mean over the 0.2 MPa load case's static segment pressures
(:data:`TABLE1_SEGMENT_PRESSURES_PA`) is Table 1's fit at every speed (its Notes say why).
"""

from __future__ import annotations

import csv
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from scipy.interpolate import PchipInterpolator

from rotorbearing._validation import ParameterError, check_choice, check_real
from rotorbearing.friction.base import FrictionLaw
from rotorbearing.friction.laws import _RangePolicyMixin
from rotorbearing.kernels.friction import (
    FAMILY_HERSEY,
    FAMILY_HERSEY_BEARING,
    FAMILY_TABLE_VP,
    HERSEY_P_FLOOR_FRACTION,
    LOAD_INDEPENDENT_FAMILIES,
)
from rotorbearing.units import SHAFT_DIAMETER_M

__all__ = [
    "TABLE1_PRESSURE_PA",
    "BEARING_AREA_M2",
    "LOAD_CASE_STERN_FORCE_N",
    "LOAD_CASE_PRESSURES_PA",
    "TABLE1_SEGMENT_FORCES_N",
    "TABLE1_SEGMENT_PRESSURES_PA",
    "TABLE_OUTSIDE_POLICIES",
    "PRESSURE_TABLE_COLUMNS",
    "HerseyScaled",
    "PressureTable",
    "load_pressure_table",
]

#: Pressure at which Table 1 was measured [Pa]: the paper's "pressure is 0.2 MPa" (module docstring).
TABLE1_PRESSURE_PA = 0.2e6

#: Projected area of the stern bearing, L D = 0.608 m x 0.185 m [m^2].
BEARING_AREA_M2 = 0.608 * SHAFT_DIAMETER_M

#: Static stern-bearing force of the two load cases [N] (``rotorbearing static``, default
#: model; results/load_comparison/report.md): self weight only, and self weight + 22.5 kN.
LOAD_CASE_STERN_FORCE_N = {"zero-load": 5455.0, "0.2mpa": 28196.0}

#: Mean contact pressure of each load case, static stern force over L D [Pa] (48.5 kPa, 250.6 kPa).
LOAD_CASE_PRESSURES_PA = {k: f / BEARING_AREA_M2 for k, f in LOAD_CASE_STERN_FORCE_N.items()}

#: Static normal force of each of the six stern-bearing segments under the 0.2 MPa load case
#: [N], aft to forward (``rotorbearing static``, default model; static_segment_forces_n of
#: results/load_comparison/summary.json; tests/test_friction_pressure.py checks them against
#: the static solver).
TABLE1_SEGMENT_FORCES_N = (7994.04, 6607.56, 5296.69, 3985.83, 2776.97, 1534.45)

#: Their contact pressures, force over the segment's projected area (L / 6) D [Pa]
#: (426, 352, 283, 213, 148, 82 kPa): the distribution under which Table 1 is the bearing-level
#: coefficient (:class:`HerseyScaled`, "Bearing-level normalisation").
TABLE1_SEGMENT_PRESSURES_PA = tuple(f / (BEARING_AREA_M2 / len(TABLE1_SEGMENT_FORCES_N))
                                    for f in TABLE1_SEGMENT_FORCES_N)

#: ``outside`` of :class:`PressureTable`.
TABLE_OUTSIDE_POLICIES = ("error", "clip", "extrapolate")

#: Columns of a pressure-table CSV file.
PRESSURE_TABLE_COLUMNS = ("pressure_pa", "v_m_s", "mu")


@dataclass(frozen=True)
class HerseyScaled(_RangePolicyMixin, FrictionLaw):
    """Hersey scaling of a load-independent law, normalised to the bearing level: ``C(v) mu_base(v p_ref / p)``.

    Parameters
    ----------
    base : FrictionLaw
        Load-independent law with a compiled kernel (Quadratic, PaperEq8, Stribeck,
        MonotoneInterpolation), measured at ``p_ref_pa``.
    p_ref_pa : float
        Pressure at which ``base`` was measured [Pa], > 0 (default: Table 1's 0.2 MPa).
    p_floor_fraction : float
        ``p_floor / p_ref`` in (0, 1]: below ``p_floor`` the law is held at its value there
        (default 0.01, i.e. 2 kPa for Table 1; see :mod:`rotorbearing.kernels.friction`).
    name : str
        Default ``base.name + "_hersey"``.
    bearing_pressures_pa : tuple of float
        Static contact pressures of the bearing's segments [Pa], each >= 0 (equal segment
        areas, so the segment normal forces are proportional to them), of the load case at
        which ``base`` was measured *at the bearing level*. Default
        :data:`TABLE1_SEGMENT_PRESSURES_PA`, the model's static distribution under the
        0.2 MPa load case. ``()``: no normalisation (the plain Hersey law, ``mu(v, p_ref) =
        mu_base(v)`` locally).

    Notes
    -----
    In the Stribeck curve mu depends on the speed and the load through the Hersey number
    ``eta v / p`` (viscosity eta, speed v, specific pressure p). A law measured at ``p_ref``
    is ``mu = g(eta v / p_ref)``; at another pressure it is
    ``g(eta v / p) = mu_base(v p_ref / p)``. Slopes by the chain rule:
    ``dmu/dv = mu_base'(x) p_ref / p`` and ``dmu/dp = -mu_base'(x) x / p`` with
    ``x = v p_ref / p``. The base law's range policy (clip or extrapolate) applies to the
    scaled speed ``x``; a base with ``outside="warn"`` warns about the unscaled speed v.
    Calls without a pressure take ``p_ref``.

    Bearing-level normalisation. Table 1 is a *bearing-level* coefficient: the rig measured
    the friction torque over (R W), i.e. ``sum_i mu_i N_i / sum_i N_i``, the force-weighted
    mean of the local coefficients of a bearing whose pressure is far from uniform (under the
    0.2 MPa load case the model's segments carry 82-426 kPa). Reading ``mu_base`` at
    ``p_ref`` *locally* at every segment (the plain law) therefore does not reproduce Table 1
    at the very condition it was measured at: the bearing mean becomes
    ``sum_i w_i mu_base(v p_ref / p_i)`` with ``w_i = N_i / sum N``. The local law that keeps
    the Hersey number's pressure dependence *and* reproduces the measurement is

    ``mu(v, p) = C(v) mu_base(v p_ref / p)``,  ``C(v) = mu_base(v) / sum_i w_i mu_base(v p_ref / p_i)``

    with ``p_i`` the static segment pressures of that load case (``bearing_pressures_pa``,
    ``w_i = p_i / sum p``). Then ``sum_i w_i mu(v, p_i) = mu_base(v)`` exactly at every speed
    (the identity the rig's measurement imposes), and the ratio of two segments'
    coefficients ``mu(v, p_a) / mu(v, p_b)`` is the Hersey ratio, unchanged. ``C`` is a
    function of the speed only (a level correction of the measured curve), so the law stays
    a Hersey law in its pressure dependence. For the best fit, ``C`` is 1.00 at 4.7 m/s, where
    the curve is flat, and 0.73-0.88 over 22-141 rpm, where Table 1 is steep: there the plain
    law read locally overestimates the bearing mean (the loaded segments' low Hersey numbers sit
    on the steep part). The static distribution is used (not the dynamic one) because Table 1
    is a steady mean and the static pressures are what the load case defines; the most loaded
    segment's dynamic mean normal force differs from its static one by 1.4 % under 0.2 MPa and
    by up to 3.8 % at zero load (results/load_comparison). With ``bearing_pressures_pa = ()``
    the law is the plain Hersey law (``C = 1``, ``mu(v, p_ref) = mu_base(v)``).
    The kernel family is ``FAMILY_HERSEY_BEARING`` (``FAMILY_HERSEY`` for the plain law).
    """

    base: FrictionLaw
    p_ref_pa: float = TABLE1_PRESSURE_PA
    p_floor_fraction: float = HERSEY_P_FLOOR_FRACTION
    name: str = ""
    bearing_pressures_pa: tuple = None
    valid_range_m_s: tuple = field(init=False, default=None)
    outside: str = field(init=False, default=None)
    _spec: object = field(init=False, repr=False, compare=False, default=None)

    pressure_dependent = True

    def __post_init__(self):
        try:
            code, coef = self.base.kernel()
        except (TypeError, AttributeError):
            code, coef = None, None
        if code not in LOAD_INDEPENDENT_FAMILIES or getattr(self.base, "pressure_dependent", False):
            raise ParameterError(
                f"base = {getattr(self.base, 'name', self.base)!r}: the Hersey law needs a load-independent law "
                "with a compiled kernel (Quadratic, PaperEq8, Stribeck or MonotoneInterpolation)"
            )
        object.__setattr__(self, "p_ref_pa", check_real("p_ref_pa", self.p_ref_pa, lo=0.0, lo_open=True))
        object.__setattr__(self, "p_floor_fraction",
                           check_real("p_floor_fraction", self.p_floor_fraction, 0.0, 1.0, lo_open=True))
        if not self.name:
            object.__setattr__(self, "name", f"{self.base.name}_hersey")
        object.__setattr__(self, "valid_range_m_s", tuple(self.base.valid_range_m_s))
        object.__setattr__(self, "outside", self.base.outside)
        self._validate_common()
        head = [self.p_ref_pa, self.p_floor_fraction * self.p_ref_pa, float(code)]
        p_i = _check_bearing_pressures(
            TABLE1_SEGMENT_PRESSURES_PA if self.bearing_pressures_pa is None else self.bearing_pressures_pa)
        object.__setattr__(self, "bearing_pressures_pa", tuple(float(x) for x in p_i))
        if p_i.size == 0:
            self._set_kernel(FAMILY_HERSEY, np.concatenate([head, np.asarray(coef, float)]))
            return
        w = p_i / p_i.sum()
        s = self.p_ref_pa / np.maximum(p_i, self.p_floor_pa)
        self._set_kernel(FAMILY_HERSEY_BEARING,
                         np.concatenate([head, [float(p_i.size)], w, s, np.asarray(coef, float)]))

    def bearing_mean_mu(self, v_m_s, pressures_pa=None):
        """Force-weighted bearing-level coefficient ``sum_i mu(v, p_i) p_i / sum_i p_i`` [-].

        Parameters
        ----------
        v_m_s : array_like
            Sliding-speed magnitudes [m/s].
        pressures_pa : array_like or None
            Segment pressures [Pa] (equal areas); default ``bearing_pressures_pa``.
        """
        p = np.asarray(self.bearing_pressures_pa if pressures_pa is None else pressures_pa, dtype=float)
        v = np.asarray(v_m_s, dtype=float)
        num = sum(pi * np.asarray(self.mu(v, np.full(v.shape, pi))) for pi in p)
        return num / p.sum()

    def default_pressure_pa(self):
        """``p_ref_pa``: a call without a pressure evaluates the base law."""
        return self.p_ref_pa

    @property
    def p_floor_pa(self) -> float:
        """Pressure below which the law is held [Pa]."""
        return self.p_floor_fraction * self.p_ref_pa

    @property
    def coefficients(self) -> dict:
        """``{"base", "p_ref_pa", "p_floor_pa", "bearing_pressures_pa", "base_coefficients"}``."""
        return {"base": self.base.name, "p_ref_pa": self.p_ref_pa, "p_floor_pa": self.p_floor_pa,
                "bearing_pressures_pa": list(self.bearing_pressures_pa),
                "base_coefficients": dict(self.base.coefficients)}


def _check_bearing_pressures(p):
    try:
        p = np.asarray(p, dtype=float).ravel()
    except (TypeError, ValueError):
        raise ParameterError(f"bearing_pressures_pa must be numbers [Pa], got {p!r}") from None
    if p.size and (not np.all(np.isfinite(p)) or np.any(p < 0) or not p.sum() > 0):
        raise ParameterError(f"bearing_pressures_pa must be finite, >= 0 [Pa] and not all 0, got {list(map(float, p))}")
    return p


def _check_curve(j, p, v, m):
    where = f"pressure {p:g} Pa"
    v = np.asarray(v, dtype=float)
    m = np.asarray(m, dtype=float)
    if v.ndim != 1 or v.size < 2:
        raise ParameterError(f"v_nodes_m_s[{j}] ({where}): needs at least two speeds, got {v.size}")
    if v.shape != m.shape:
        raise ParameterError(f"mu_nodes[{j}] ({where}) has {m.size} entries but v_nodes_m_s[{j}] has {v.size}")
    if not (np.all(np.isfinite(v)) and np.all(np.isfinite(m))):
        raise ParameterError(f"v_nodes_m_s[{j}] / mu_nodes[{j}] ({where}): values must be finite")
    if v[0] < 0:
        raise ParameterError(f"v_nodes_m_s[{j}] ({where}): speeds must be >= 0, got {v[0]:g} m/s")
    bad = np.nonzero(np.diff(v) <= 0)[0]
    if bad.size:
        k = int(bad[0])
        raise ParameterError(
            f"v_nodes_m_s[{j}] ({where}): speeds must increase strictly, got {v[k]:g} then {v[k + 1]:g} m/s"
        )
    if np.any(m < 0):
        raise ParameterError(f"mu_nodes[{j}] ({where}): friction coefficients must be >= 0, got {m.min():g}")
    return v, m


@dataclass(frozen=True)
class PressureTable(_RangePolicyMixin, FrictionLaw):
    """Tabulated friction coefficient mu(v, p): PCHIP in v at each pressure, linear in p.

    Parameters
    ----------
    pressures_pa : tuple of float
        At least two distinct pressures [Pa], each > 0 (any order; sorted with their curves).
    v_nodes_m_s : tuple of tuple of float
        Per pressure, the sliding speeds [m/s], >= 0, strictly increasing, at least two.
    mu_nodes : tuple of tuple of float
        Per pressure, the friction coefficients at those speeds [-], >= 0.
    outside : {"error", "clip", "extrapolate"}
        Outside the table (speed outside a curve's nodes, or pressure outside
        ``pressures_pa``): ``"error"`` (default): :meth:`mu`, :meth:`dmu_dv`,
        :meth:`dmu_dp` raise ParameterError naming the point; ``"clip"``: hold the end
        values (slopes 0); ``"extrapolate"``: the end cubics in v and the end segments in p.
        A simulation cannot stop at every stick (where the speed passes below the table),
        so with ``"error"`` the compiled kernel (and
        :func:`~rotorbearing.friction.base.signed_coefficient`) hold the end values, as
        ``"clip"`` does.
    name : str
    source : str
        Where the table came from (file path), for the record.

    Notes
    -----
    Between the pressures p_j <= p <= p_j+1 of the table
    ``mu = (1 - w) mu_j(v) + w mu_j+1(v)``, ``w = (p - p_j) / (p_j+1 - p_j)``, where mu_j is
    the PCHIP interpolant (``scipy.interpolate.PchipInterpolator``) of curve j; so
    ``dmu/dp = (mu_j+1(v) - mu_j(v)) / (p_j+1 - p_j)``. At a node the law returns the node.
    """

    pressures_pa: tuple
    v_nodes_m_s: tuple
    mu_nodes: tuple
    outside: str = "error"
    name: str = "table"
    source: str = ""
    valid_range_m_s: tuple = field(init=False, default=None)
    _spec: object = field(init=False, repr=False, compare=False, default=None)

    pressure_dependent = True

    def __post_init__(self):
        check_choice("outside", self.outside, TABLE_OUTSIDE_POLICIES)
        if not isinstance(self.name, str) or not self.name:
            raise ParameterError(f"name must be a non-empty string, got {self.name!r}")
        try:
            p = np.asarray(self.pressures_pa, dtype=float).ravel()
        except (TypeError, ValueError):
            raise ParameterError(f"pressures_pa must be numbers [Pa], got {self.pressures_pa!r}") from None
        if p.size < 2:
            raise ParameterError(f"pressures_pa: a pressure table needs at least two pressures, got {p.size}")
        if not np.all(np.isfinite(p)) or np.any(p <= 0):
            raise ParameterError(f"pressures_pa must be finite and > 0 [Pa], got {list(map(float, p))}")
        if len(np.unique(p)) != p.size:
            raise ParameterError(f"pressures_pa contains repeated pressures: {list(map(float, p))}")
        if len(self.v_nodes_m_s) != p.size or len(self.mu_nodes) != p.size:
            raise ParameterError(
                f"pressures_pa has {p.size} entries but v_nodes_m_s has {len(self.v_nodes_m_s)} curves and "
                f"mu_nodes {len(self.mu_nodes)}"
            )
        curves = [_check_curve(j, p[j], self.v_nodes_m_s[j], self.mu_nodes[j]) for j in range(p.size)]
        order = np.argsort(p)
        p = p[order]
        curves = [curves[j] for j in order]
        object.__setattr__(self, "pressures_pa", tuple(float(x) for x in p))
        object.__setattr__(self, "v_nodes_m_s", tuple(tuple(float(x) for x in c[0]) for c in curves))
        object.__setattr__(self, "mu_nodes", tuple(tuple(float(x) for x in c[1]) for c in curves))
        object.__setattr__(self, "valid_range_m_s", (max(c[0][0] for c in curves), min(c[0][-1] for c in curves)))
        if self.valid_range_m_s[0] >= self.valid_range_m_s[1]:
            raise ParameterError(
                f"v_nodes_m_s: the speed ranges of the pressures do not overlap (common range "
                f"[{self.valid_range_m_s[0]:g}, {self.valid_range_m_s[1]:g}] m/s)"
            )
        ext = self.outside == "extrapolate"
        blocks, offsets = [], []
        start = 3 + 2 + 2 * p.size  # header, n_p and flag, pressures, offsets
        for v, m in curves:
            interp = PchipInterpolator(v, m, extrapolate=True)
            blk = np.concatenate([[v[0], v[-1], 0.0 if ext else 1.0, len(v)], interp.x, np.ravel(interp.c)])
            offsets.append(start + sum(b.size for b in blocks))
            blocks.append(blk)
        family = np.concatenate([[p.size, 1.0 if ext else 0.0], p, offsets, *blocks])
        lo, hi = self.valid_range_m_s
        coef = np.concatenate([[lo, hi, 0.0], family])
        coef.setflags(write=False)
        object.__setattr__(self, "_spec", (FAMILY_TABLE_VP, coef))

    def default_pressure_pa(self):
        raise ParameterError(f"{self.name}: a pressure table needs the contact pressure p_pa [Pa]")

    def _check_inside(self, v, p):
        if self.outside != "error":
            return
        P = np.asarray(self.pressures_pa)
        ok_v = np.isnan(v) | np.isnan(p)
        bad_p = ~ok_v & ((p < P[0]) | (p > P[-1]))
        if np.any(bad_p):
            raise ParameterError(
                f"{self.name}: p_pa = {float(p[bad_p].flat[0]):g} Pa is outside the table's pressures "
                f"[{P[0]:g}, {P[-1]:g}] Pa (outside='extrapolate' or 'clip' to allow it)"
            )
        j = np.clip(np.searchsorted(P, p, side="right") - 1, 0, len(P) - 2)
        vlo = np.array([c[0] for c in self.v_nodes_m_s])
        vhi = np.array([c[-1] for c in self.v_nodes_m_s])
        lo, hi = np.maximum(vlo[j], vlo[j + 1]), np.minimum(vhi[j], vhi[j + 1])
        at_a, at_b = p == P[j], p == P[j + 1]  # at a tabulated pressure only its own curve counts
        lo = np.where(at_a, vlo[j], np.where(at_b, vlo[j + 1], lo))
        hi = np.where(at_a, vhi[j], np.where(at_b, vhi[j + 1], hi))
        bad_v = ~ok_v & ((v < lo) | (v > hi))
        if np.any(bad_v):
            k = np.argmax(bad_v.ravel())
            raise ParameterError(
                f"{self.name}: v_m_s = {float(v.ravel()[k]):g} m/s at p = {float(p.ravel()[k]):g} Pa is outside "
                f"the table's speeds [{float(lo.ravel()[k]):g}, {float(hi.ravel()[k]):g}] m/s "
                "(outside='extrapolate' or 'clip' to allow it)"
            )

    @property
    def coefficients(self) -> dict:
        """``{"pressures_pa", "v_nodes_m_s", "mu_nodes"}`` (lists)."""
        return {"pressures_pa": list(self.pressures_pa), "v_nodes_m_s": [list(c) for c in self.v_nodes_m_s],
                "mu_nodes": [list(c) for c in self.mu_nodes]}


def load_pressure_table(path, *, outside="error", name=None) -> PressureTable:
    """Read a friction table mu(v, p) from CSV.

    The file has the header ``pressure_pa,v_m_s,mu`` (:data:`PRESSURE_TABLE_COLUMNS`), one node
    per line; lines starting with ``#`` are comments. The rows of one pressure give its
    curve, in strictly increasing speed; at least two pressures.

    Parameters
    ----------
    path : str or Path
    outside : {"error", "clip", "extrapolate"}
        See :class:`PressureTable`.
    name : str, optional
        Default ``"table"``.

    Raises
    ------
    ParameterError
        Missing file or columns, a value that is not a number (naming the line), fewer than
        two pressures, pressures <= 0, speeds not increasing within a pressure.
    """
    path = Path(path)
    if path.is_dir():
        raise ParameterError(f"friction_table {path} is a folder, not a CSV file")
    try:
        text = path.read_text()
    except FileNotFoundError:
        raise ParameterError(f"friction_table {path} does not exist") from None
    lines = [(i + 1, ln) for i, ln in enumerate(text.splitlines()) if ln.strip() and not ln.lstrip().startswith("#")]
    if not lines:
        raise ParameterError(f"friction_table {path} has no header line")
    header = [h.strip() for h in next(csv.reader([lines[0][1]]))]
    missing = [c for c in PRESSURE_TABLE_COLUMNS if c not in header]
    if missing:
        raise ParameterError(f"friction_table {path}: missing column(s) {missing}; header {header}, "
                             f"expected {list(PRESSURE_TABLE_COLUMNS)}")
    cols = [header.index(c) for c in PRESSURE_TABLE_COLUMNS]
    curves: dict = {}
    for lineno, ln in lines[1:]:
        row = next(csv.reader([ln]))
        try:
            pv, vv, mv = (float(row[c]) for c in cols)
        except (IndexError, ValueError):
            raise ParameterError(f"friction_table {path}, line {lineno}: expected numbers in columns "
                                 f"{list(PRESSURE_TABLE_COLUMNS)}, got {ln.strip()!r}") from None
        if not pv > 0:
            raise ParameterError(f"friction_table {path}, line {lineno}: pressure_pa must be > 0, got {pv:g}")
        curves.setdefault(pv, ([], []))
        curves[pv][0].append(vv)
        curves[pv][1].append(mv)
    try:
        return PressureTable(
            pressures_pa=tuple(curves),
            v_nodes_m_s=tuple(tuple(c[0]) for c in curves.values()),
            mu_nodes=tuple(tuple(c[1]) for c in curves.values()),
            outside=outside,
            name=name or "table",
            source=str(path),
        )
    except ParameterError as exc:
        raise ParameterError(f"friction_table {path}: {exc}") from None
