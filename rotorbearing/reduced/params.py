"""Parameters of the reduced 1-DOF model, its solver settings and named cases.

The reduced model is the paper's eq (7), generalised::

    m x'' + c x' + k x = N(t) * mu(v - x')

with the bearing-slat mass ``m``, damping ``c`` and stiffness ``k`` (:class:`OscillatorParams`), the
journal surface speed ``v``, a normal-force history ``N(t)`` (:mod:`rotorbearing.reduced.normal_force`)
and a friction coefficient ``mu`` -- either the paper's linearised law :class:`LinearizedFriction` or any
:class:`rotorbearing.friction.base.FrictionLaw`.

:class:`ReducedParams` is the model's one parameter record (it extends :class:`OscillatorParams`; the
sweep record extends it, the regime map holds one); :data:`PAPER_PARAMETERS` is the paper's set, read
from its one declaration in ``models/paper_reduced.toml``. The same file holds the named cases (the
paper's Figs 6-9), read by :func:`load_cases_toml` into :class:`ReducedCase` (the file's tables:
``oscillator``, ``operating_point`` (:class:`ReducedOperatingPoint`), ``friction`` (:class:`FrictionSpec`),
``normal`` (:class:`NormalSpec`)).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from types import MappingProxyType

import numpy as np

from rotorbearing._validation import ParameterError, check_choice, check_real
from rotorbearing.io import dataclass_from_dict, read_toml
from rotorbearing.ranges import check_reduced
from rotorbearing.reduced.normal_force import ConstantNormal, PaperNormal, SineNormal
from rotorbearing.reduced.paper_set import PAPER_CASES_FILE, PAPER_TABLE, paper_default, parameter_tables
from rotorbearing.reduced.settings import ReducedSolverSettings
from rotorbearing.units import hz_to_rad_s

__all__ = [
    "OscillatorParams",
    "ReducedParams",
    "ReducedOperatingPoint",
    "LinearizedFriction",
    "ReducedSolverSettings",
    "FrictionSpec",
    "NormalSpec",
    "ReducedCase",
    "load_cases_toml",
    "UNIT_SYSTEMS",
    "OMEGA_UNITS",
    "PAPER_PARAMETERS",
    "PARAMETER_SETS",
    "PAPER_CASES_FILE",
]

#: ``"SI"``: x [m], N [N]; ``"paper"``: the paper's unit system m = k = K_b = 1, dimensionless.
UNIT_SYSTEMS = ("SI", "paper")
#: Units accepted for an input angular frequency; Hz is converted with ``hz_to_rad_s``.
OMEGA_UNITS = ("rad/s", "Hz")

def _set(obj, name, value):
    object.__setattr__(obj, name, value)


def _check_x0(value, label="x0") -> tuple:
    """``value`` as the initial state ``(x [m], x' [m/s])``, each a real number inside the range of ``x0``."""
    x0 = value.tolist() if isinstance(value, np.ndarray) else value
    if not isinstance(x0, (list, tuple)) or len(x0) != 2:
        raise ParameterError(f"{label} must be a list of 2 numbers (x, x'), got {value!r}")
    return tuple(check_reduced("x0", v, f"{label}[{i}]") for i, v in enumerate(x0))


@dataclass(frozen=True)
class OscillatorParams:
    """Mass, damping and stiffness of the bearing slat (paper eq 1): the mechanical part of every reduced model.

    :class:`ReducedParams` (the reduced model's one parameter record) extends it; a system built
    from other data (the multibody stave of the FIV replays) takes just this part.

    Parameters
    ----------
    mass_kg : float
        Mass ``m`` [kg], > 0 (paper: 1).
    stiffness_n_m : float
        Stiffness ``k`` [N/m], >= 0 (paper: 1).
    damping_n_s_m : float
        Viscous damping ``c`` [N s/m], >= 0 (paper: 0, "very small ... ignored").
    """

    mass_kg: float = paper_default("mass_kg")
    stiffness_n_m: float = paper_default("stiffness_n_m")
    damping_n_s_m: float = paper_default("damping_n_s_m")

    def __post_init__(self):
        for name in ("mass_kg", "stiffness_n_m", "damping_n_s_m"):  # rotorbearing.ranges.REDUCED_RANGES
            _set(self, name, check_reduced(name, getattr(self, name)))

    @property
    def oscillator(self) -> "OscillatorParams":
        """The mechanical part alone (``m``, ``k``, ``c``), what a built system keeps."""
        return OscillatorParams(self.mass_kg, self.stiffness_n_m, self.damping_n_s_m)


@dataclass(frozen=True)
class ReducedParams(OscillatorParams):
    """The reduced model's parameters, one record: ``m x'' + c x' + k x = N(t) [C0 + q_s (v - x')]``.

    ``N = K_b (N0 + A sin(w t))``; with ``N0 = 0``, ``c = 0``, ``m = k = K_b = 1`` this is the paper's
    eq (10). The defaults are the paper's set, declared once in ``models/paper_reduced.toml``
    (``[parameters.paper]``, :data:`PAPER_PARAMETERS`). Every range is that of
    :data:`rotorbearing.ranges.REDUCED_RANGES` (the ranges of ``rotorbearing reduced`` and of sweeps).
    The sweep record (:class:`rotorbearing.sweep.reduced_cases.ReducedSweepParams`) adds the run
    settings to it; the regime map (:class:`rotorbearing.reduced.regime_map.RegimeMapParams`) holds
    one as its ``model``. :meth:`rotorbearing.reduced.model.ReducedSystem.from_params` builds its system.

    Parameters
    ----------
    mass_kg, stiffness_n_m, damping_n_s_m : float
        ``m`` [kg] (> 0), ``k`` [N/m] (>= 0), ``c`` [N s/m] (>= 0), see :class:`OscillatorParams`.
    amplitude : float
        ``A`` [m] of the normal motion, in [0, 1e4] (paper: 1, Fig 7; 10, Figs 8-9).
    omega_rad_s : float
        ``w`` [rad/s] of ``sin(w t)``, in (0, 1e4] (paper: 10; 100 in Fig 9).
    speed_m_s : float
        Journal surface speed ``v`` [m/s], in (0, 1e3] (paper: 0.83 m/s at 87 rpm).
    q_s, c0 : float
        Friction slope [s/m] and intercept [-] of ``mu = C0 + q_s v_rel`` (eq 6), each in [-10, 10]
        (paper: -0.000722545, 0.409).
    n0 : float
        Mean normal displacement ``N0`` [m] (paper eq 10: 0; 1 is its ``y_j = 1``).
    k_b : float
        ``K_b`` [N/m], > 0 (paper: 1).
    unilateral : bool
        Clamp ``N >= 0`` (the paper does not).
    x0 : tuple of float
        Initial ``(x, x')`` [m, m/s], each in [-1e3, 1e3] (paper: (0.1, 0.1)).
    t_end_s : float
        End time [s], in (0, 1e4] (paper: 100).

    Examples
    --------
    >>> p = ReducedParams(amplitude=10.0)
    >>> round(p.c_mean, 9), p.period_s == 2 * math.pi / 10.0
    (0.0, True)
    """

    amplitude: float = paper_default("amplitude")
    omega_rad_s: float = paper_default("omega_rad_s")
    speed_m_s: float = paper_default("speed_m_s")
    q_s: float = paper_default("q_s")
    c0: float = paper_default("c0")
    n0: float = paper_default("n0")
    k_b: float = paper_default("k_b")
    unilateral: bool = paper_default("unilateral")
    x0: tuple = tuple(paper_default("x0"))
    t_end_s: float = paper_default("t_end_s")

    def __post_init__(self):
        super().__post_init__()
        for name in ("amplitude", "omega_rad_s", "speed_m_s", "q_s", "c0", "n0", "k_b", "t_end_s"):
            _set(self, name, check_reduced(name, getattr(self, name)))  # rotorbearing.ranges.REDUCED_RANGES
        if not isinstance(self.unilateral, bool):
            raise ParameterError(f"unilateral must be true or false, got {self.unilateral!r}")
        _set(self, "x0", _check_x0(self.x0))

    @property
    def period_s(self) -> float:
        """Forcing period ``2 pi / w`` [s]."""
        return 2.0 * math.pi / self.omega_rad_s

    @property
    def natural_frequency_rad_s(self) -> float:
        """``w_n = sqrt(k/m)`` [rad/s]."""
        return math.sqrt(self.stiffness_n_m / self.mass_kg)

    @property
    def c_mean(self) -> float:
        """Mean damping ``c + q_s K_b N0`` [N s/m] over a period (negative: friction pumps energy in)."""
        from rotorbearing.kernels.oscillator import linearised_damping

        return linearised_damping(self.damping_n_s_m, self.k_b * self.n0, self.q_s)  # at the mean N = K_b N0

    def friction_model(self) -> "LinearizedFriction":
        """The linearised friction ``C0 + q_s v_rel`` (eq 6)."""
        return LinearizedFriction(self.c0, self.q_s)

    def normal_force(self, amplitude=None, omega_rad_s=None):
        """``N(t) = K_b (N0 + A sin(w t))`` [N]: the paper's ``K_b A sin(w t)`` when ``N0 = 0``.

        ``amplitude`` [m] and ``omega_rad_s`` [rad/s] replace the record's (a regime map's grid point).
        """
        a = self.amplitude if amplitude is None else float(amplitude)
        w = self.omega_rad_s if omega_rad_s is None else float(omega_rad_s)
        if self.n0 == 0.0:
            return PaperNormal(self.k_b, a, w, unilateral=self.unilateral)
        return SineNormal(self.k_b * self.n0, self.k_b * a, w, unilateral=self.unilateral)


#: The paper's parameter set of the reduced model (a named set, like pvlib's ``TEMPERATURE_MODEL_PARAMETERS``),
#: read from its one declaration, ``[parameters.paper]`` of ``models/paper_reduced.toml`` (eq 10 with the
#: values of sections 2.2 and 3.2, C0 from eq 8; the file says where each comes from). The defaults of
#: :class:`ReducedParams` (and so of the sweep and regime-map records), of :class:`FrictionSpec`,
#: :func:`rotorbearing.reduced.model.paper_system`, :func:`rotorbearing.reduced.study.paper_case` and
#: ``rotorbearing reduced`` are its values.
PAPER_PARAMETERS = dataclass_from_dict(ReducedParams, dict(PAPER_TABLE), where=f"{PAPER_CASES_FILE} [parameters.paper]")


@dataclass(frozen=True)
class ReducedOperatingPoint:
    """Journal surface speed.

    Parameters
    ----------
    speed_m_s : float
        Journal surface speed ``v = x_j'`` [m/s], in (0, 1e3] (paper: 0.83 m/s at 87 rpm;
        :data:`rotorbearing.ranges.REDUCED_RANGES`).
    """

    speed_m_s: float

    def __post_init__(self):
        _set(self, "speed_m_s", check_reduced("speed_m_s", self.speed_m_s))


@dataclass(frozen=True)
class LinearizedFriction:
    """The paper's linearised friction coefficient ``mu = C0 + q_s (v - x')`` (eq 6).

    Used exactly as published: no sign function, no regularisation, so ``mu`` is
    affine in the sliding speed and the reduced model is linear in the state.

    Parameters
    ----------
    c0 : float
        Constant term ``C0`` [-] (paper: 0.409, the intercept of the fit eq 8).
    q_s : float
        Slope ``q_s`` [s/m] of friction coefficient versus speed (paper Table 1:
        -0.000722545 at 0.83 m/s), in [-10, 10]. The ranges of both are those of
        :data:`rotorbearing.ranges.REDUCED_RANGES` (``c0`` in [-10, 10]), as for the command line.

    Examples
    --------
    >>> round(float(LinearizedFriction(0.409, -0.000722545).mu_relative(0.83)), 6)
    0.4084
    """

    c0: float
    q_s: float
    name = "linearized"

    def __post_init__(self):
        _set(self, "c0", check_reduced("c0", self.c0))
        _set(self, "q_s", check_reduced("q_s", self.q_s))

    def mu_relative(self, v_rel_m_s):
        """``C0 + q_s * v_rel`` [-] for the signed relative speed ``v_rel = v - x'`` [m/s]."""
        return self.c0 + self.q_s * np.asarray(v_rel_m_s, dtype=float)

    def slope_relative(self, v_rel_m_s):
        """``d mu / d v_rel = q_s`` [s/m]."""
        return np.full(np.shape(v_rel_m_s), self.q_s)


@dataclass(frozen=True)
class FrictionSpec:
    """Friction entry of a case file.

    Parameters
    ----------
    kind : {"linearized"}
        Only the paper's linearised law (eq 6) is available from files for now.
    c0 : float
        ``C0`` [-].
    q_s : float
        Slope ``q_s`` [s/m].
    """

    kind: str = "linearized"
    c0: float = PAPER_PARAMETERS.c0
    q_s: float = PAPER_PARAMETERS.q_s

    def __post_init__(self):
        check_choice("friction.kind", self.kind, ("linearized",))
        LinearizedFriction(self.c0, self.q_s)  # validates

    def build(self) -> LinearizedFriction:
        """The friction object."""
        return LinearizedFriction(self.c0, self.q_s)


_NORMAL_FIELDS = {
    "constant": ("n0_n",),
    "sine": ("mean_n", "amplitude_n", "omega"),
    "paper": ("k_b", "amplitude", "omega"),
}
_NORMAL_OPTIONAL = {
    "constant": ("unilateral",),
    "sine": ("omega_unit", "phase_rad", "unilateral"),
    "paper": ("omega_unit", "unilateral"),
}


@dataclass(frozen=True)
class NormalSpec:
    """Normal-force entry of a case file.

    Parameters
    ----------
    kind : {"constant", "sine", "paper"}
        ``"constant"`` needs ``n0_n``; ``"sine"`` needs ``mean_n``, ``amplitude_n``,
        ``omega``; ``"paper"`` (``K_b A sin(w t)``) needs ``k_b``, ``amplitude``,
        ``omega``. Fields that the kind does not use must be left out.
    omega : float
        Angular frequency in ``omega_unit``.
    omega_unit : {"rad/s", "Hz"}
        Unit of ``omega``. Default rad/s: the paper writes ``sin(wt)`` with ``w = 10``
        but calls it "10 Hz"; ``"Hz"`` converts with ``hz_to_rad_s``.
    n0_n, mean_n, amplitude_n : float
        Forces [N].
    k_b : float
        ``K_b`` [N/m].
    amplitude : float
        ``A`` [m].
    phase_rad : float
        Phase of a sine [rad].
    unilateral : bool
        Clamp ``N >= 0``.
    """

    kind: str
    n0_n: float | None = None
    mean_n: float | None = None
    amplitude_n: float | None = None
    k_b: float | None = None
    amplitude: float | None = None
    omega: float | None = None
    omega_unit: str | None = None
    phase_rad: float | None = None
    unilateral: bool | None = None

    def __post_init__(self):
        check_choice("normal.kind", self.kind, tuple(_NORMAL_FIELDS))
        needed = _NORMAL_FIELDS[self.kind]
        allowed = set(needed) | set(_NORMAL_OPTIONAL[self.kind])
        for name in needed:
            if getattr(self, name) is None:
                raise ParameterError(f"normal.kind = {self.kind!r} needs normal.{name}")
        for name in ("n0_n", "mean_n", "amplitude_n", "k_b", "amplitude", "omega",
                     "omega_unit", "phase_rad", "unilateral"):
            if getattr(self, name) is not None and name not in allowed:
                raise ParameterError(
                    f"normal.{name} is not used by normal.kind = {self.kind!r}; "
                    f"allowed: {sorted(allowed)}"
                )
        if self.omega_unit is not None:
            check_choice("normal.omega_unit", self.omega_unit, OMEGA_UNITS)
        self.build()  # validates the values

    @property
    def omega_rad_s(self):
        """``omega`` converted to [rad/s] (None for a constant force)."""
        if self.omega is None:
            return None
        w = check_real("normal.omega", self.omega, lo=0.0, lo_open=True)
        return float(hz_to_rad_s(w)) if self.omega_unit == "Hz" else w

    def build(self):
        """The normal-force object of :mod:`rotorbearing.reduced.normal_force`."""
        uni = bool(self.unilateral) if self.unilateral is not None else False
        if self.kind == "constant":
            return ConstantNormal(self.n0_n, unilateral=uni)
        if self.kind == "sine":
            return SineNormal(self.mean_n, self.amplitude_n, self.omega_rad_s,
                              phase_rad=self.phase_rad or 0.0, unilateral=uni)
        return PaperNormal(self.k_b, self.amplitude, self.omega_rad_s, unilateral=uni)


@dataclass(frozen=True)
class ReducedCase:
    """A named reduced-model case: everything needed to reproduce one run.

    Parameters
    ----------
    name : str
        Identifier (``"fig7"``).
    oscillator : OscillatorParams
    operating_point : ReducedOperatingPoint
    friction : FrictionSpec
    normal : NormalSpec
    x0 : tuple of float
        Initial state ``(x, x')`` [m, m/s], each in [-1e3, 1e3] (paper: (0.1, 0.1)).
    t_end_s : float
        End time [s], in (0, 1e4] (paper: 100).
    unit_system : {"SI", "paper"}
        ``"paper"``: m = k = K_b = 1, results are dimensionless.
    description, source : str
        What the case is and where its values come from.
    """

    name: str
    oscillator: OscillatorParams
    operating_point: ReducedOperatingPoint
    friction: FrictionSpec
    normal: NormalSpec
    x0: tuple = PAPER_PARAMETERS.x0
    t_end_s: float = PAPER_PARAMETERS.t_end_s
    unit_system: str = "SI"
    description: str = ""
    source: str = ""

    def __post_init__(self):
        for name in ("name", "description", "source"):
            if not isinstance(getattr(self, name), str):
                raise ParameterError(f"{name} must be a string, got {getattr(self, name)!r}")
        if not self.name:
            raise ParameterError("name must not be empty")
        _set(self, "x0", _check_x0(self.x0))
        _set(self, "t_end_s", check_reduced("t_end_s", self.t_end_s))
        check_choice("unit_system", self.unit_system, UNIT_SYSTEMS)
        for name, cls in (("oscillator", OscillatorParams), ("operating_point", ReducedOperatingPoint),
                          ("friction", FrictionSpec), ("normal", NormalSpec)):
            if not isinstance(getattr(self, name), cls):
                raise ParameterError(f"{name} must be a {cls.__name__}")

    def friction_model(self) -> LinearizedFriction:
        """The friction object."""
        return self.friction.build()

    def normal_force(self):
        """The normal-force object."""
        return self.normal.build()

    def solver_settings(self, method="ode45", **overrides) -> ReducedSolverSettings:
        """Solver settings for this case's end time."""
        return ReducedSolverSettings(t_end_s=self.t_end_s, method=method, **overrides)

    def to_dict(self) -> dict:
        """Plain-data form, with the angular frequency both as given and in rad/s."""
        from rotorbearing.io import to_jsonable

        d = to_jsonable(self)
        d["normal"] = {k: v for k, v in d["normal"].items() if v is not None}
        if self.normal.omega is not None:
            d["normal"]["omega_unit"] = self.normal.omega_unit or "rad/s"
            d["normal"]["omega_rad_s"] = self.normal.omega_rad_s
        return d


#: Named parameter sets a case file may refer to (``parameters = "paper"`` in a ``[cases.<name>]`` table);
#: a file may declare more in its own ``[parameters.<name>]`` tables.
PARAMETER_SETS = MappingProxyType({"paper": PAPER_PARAMETERS})


def _case_defaults(ps, normal_kind) -> dict:
    """The tables of a case that the named set ``ps`` (a :class:`ReducedParams`) fills (the case's own entries
    win): the initial state, the end time, the oscillator, the speed, the linearised friction, and ``K_b``,
    ``A``, ``w`` of a ``"paper"`` normal force."""
    normal = {"k_b": ps.k_b, "amplitude": ps.amplitude, "omega": ps.omega_rad_s, "omega_unit": "rad/s"} \
        if normal_kind == "paper" else {}
    return {"x0": list(ps.x0), "t_end_s": ps.t_end_s,
            "oscillator": {k: getattr(ps, k) for k in ("mass_kg", "stiffness_n_m", "damping_n_s_m")},
            "operating_point": {"speed_m_s": ps.speed_m_s},
            "friction": {"kind": "linearized", "c0": ps.c0, "q_s": ps.q_s},
            "normal": normal}


def _with_parameter_set(table, where, sets) -> dict:
    """``table`` with the entries of its named set (``parameters = "<set>"``, one of ``sets``) filled in."""
    name = table.pop("parameters", None)
    if name is None:
        return table
    check_choice(f"{where} parameters", name, tuple(sets))
    normal = table.get("normal", {})
    defaults = _case_defaults(sets[name], normal.get("kind") if isinstance(normal, dict) else None)
    out = {**defaults, **table}
    for sub, values in defaults.items():
        if isinstance(values, dict) and isinstance(table.get(sub, {}), dict):
            out[sub] = {**values, **table.get(sub, {})}
    return out


def _parameter_sets(path, data) -> dict:
    """:data:`PARAMETER_SETS` and the ``[parameters.<name>]`` sets the file declares, as :class:`ReducedParams`."""
    own = {name: dataclass_from_dict(ReducedParams, table, where=f"{path} [parameters.{name}]")
           for name, table in parameter_tables(path, data).items()}
    return {**PARAMETER_SETS, **own}


_CASE_TABLES = {
    "oscillator": OscillatorParams,
    "operating_point": ReducedOperatingPoint,
    "friction": FrictionSpec,
    "normal": NormalSpec,
}


def load_cases_toml(path) -> dict:
    """Read named reduced-model cases from a TOML file.

    Parameters
    ----------
    path : str or Path
        File with an optional ``[source]`` table and one ``[cases.<name>]`` table per
        case, each with sub-tables ``oscillator``, ``operating_point``, ``friction`` and
        ``normal`` (see ``models/paper_reduced.toml``). A case with ``parameters = "paper"``
        takes every value it does not set from the named set (:data:`PARAMETER_SETS`,
        :data:`PAPER_PARAMETERS`), so the file states only what differs between its cases.

    Returns
    -------
    dict of str -> ReducedCase
        In file order.

    Raises
    ------
    ParameterError
        Unknown keys or tables (naming the file and table), missing tables, or values
        out of range.
    """
    path = Path(path)
    data = read_toml(path)
    unknown = sorted(set(data) - {"source", "parameters", "cases"})
    if unknown:
        raise ParameterError(f"{path}: unknown top-level table(s) {unknown}; allowed: ['cases', 'parameters', 'source']")
    sets = _parameter_sets(path, data)
    cases_raw = data.get("cases")
    if not isinstance(cases_raw, dict) or not cases_raw:
        raise ParameterError(f"{path}: no [cases.<name>] tables")
    out = {}
    for name, table in cases_raw.items():
        where = f"{path} [cases.{name}]"
        if not isinstance(table, dict):
            raise ParameterError(f"{where}: expected a table")
        table = _with_parameter_set(dict(table), where, sets)
        kwargs = {"name": name}
        for sub, cls in _CASE_TABLES.items():
            if sub not in table:
                raise ParameterError(f"{where}: missing table [cases.{name}.{sub}]")
            try:
                kwargs[sub] = dataclass_from_dict(cls, table.pop(sub), where=f"{path} [cases.{name}.{sub}]")
            except ParameterError as exc:
                msg = str(exc)
                if not msg.startswith(str(path)):
                    msg = f"{path} [cases.{name}.{sub}]: {msg}"
                raise ParameterError(msg) from None
        if "name" in table:
            raise ParameterError(f"{where}: 'name' is taken from the table name, do not set it")
        table.update(kwargs)
        try:
            out[name] = dataclass_from_dict(ReducedCase, table, where=where)
        except ParameterError as exc:
            msg = str(exc)
            if not msg.startswith(str(path)):
                msg = f"{where}: {msg}"
            raise ParameterError(msg) from None
        except TypeError as exc:  # pragma: no cover - defensive
            raise ParameterError(f"{where}: {exc}") from None
    return out
