"""Parameters of the reduced 1-DOF model, its solver settings and named cases.

The reduced model is the paper's eq (7), generalised::

    m x'' + c x' + k x = N(t) * mu(v - x')

with the bearing-slat mass ``m``, damping ``c`` and stiffness ``k`` in
:class:`OscillatorParams`, the journal surface speed ``v`` in
:class:`ReducedOperatingPoint`, a normal-force history ``N(t)``
(:mod:`rotorbearing.reduced.normal_force`) and a friction coefficient ``mu`` --
either the paper's linearised law :class:`LinearizedFriction` or any
:class:`rotorbearing.friction.base.FrictionLaw`.

Named cases (the paper's Figs 6-9) live in ``models/paper_reduced.toml`` and are
read by :func:`load_cases_toml`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from types import MappingProxyType

import numpy as np

from rotorbearing._validation import ParameterError, check_choice, check_int, check_real
from rotorbearing.friction.laws import PAPER_EQ8_COEFFICIENTS
from rotorbearing.io import dataclass_from_dict, read_toml
from rotorbearing.ranges import check_reduced
from rotorbearing.reduced.normal_force import ConstantNormal, PaperNormal, SineNormal
from rotorbearing.units import hz_to_rad_s

__all__ = [
    "OscillatorParams",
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
]

#: The paper's parameter set of the reduced model, declared once (a named set as data, like pvlib's
#: ``TEMPERATURE_MODEL_PARAMETERS``): eq (10) with m = k = K_b = 1, c = 0 (section 2.2), the
#: linearised friction C0 + q_s v_rel with q_s = -0.000722545 s/m as quoted in section 3.2 (Table 1
#: prints -0.0007225) and C0 = 0.409 (eq 8), v = 0.83 m/s, x(0) = (0.1, 0.1), 100 s, and the Fig 7
#: modulation A = 1, w = 10. The defaults of :class:`FrictionSpec`, :func:`rotorbearing.reduced.model.paper_system`,
#: :func:`rotorbearing.reduced.study.paper_case`, the oscillator, solver, regime-map and sweep records
#: and ``rotorbearing reduced`` read it; the cases of ``models/paper_reduced.toml`` refer to it
#: (``parameters = "paper"``) and state only their normal force.
PAPER_PARAMETERS = MappingProxyType({
    "speed_m_s": 0.83,
    "q_s": -0.000722545,
    "c0": PAPER_EQ8_COEFFICIENTS["c0"],  # the intercept of eq (8), declared in rotorbearing.friction.laws
    "mass_kg": 1.0,
    "stiffness_n_m": 1.0,
    "damping_n_s_m": 0.0,
    "k_b": 1.0,
    "x0": (0.1, 0.1),
    "t_end_s": 100.0,
    "amplitude": 1.0,
    "omega_rad_s": 10.0,
})

#: ``"SI"``: x [m], N [N]; ``"paper"``: the paper's unit system m = k = K_b = 1, dimensionless.
UNIT_SYSTEMS = ("SI", "paper")
#: Units accepted for an input angular frequency; Hz is converted with ``hz_to_rad_s``.
OMEGA_UNITS = ("rad/s", "Hz")


def _set(obj, name, value):
    object.__setattr__(obj, name, value)


@dataclass(frozen=True)
class OscillatorParams:
    """Mass, damping and stiffness of the bearing slat (paper eq 1).

    Parameters
    ----------
    mass_kg : float
        Mass ``m`` [kg], > 0 (paper: 1).
    stiffness_n_m : float
        Stiffness ``k`` [N/m], >= 0 (paper: 1).
    damping_n_s_m : float
        Viscous damping ``c`` [N s/m], >= 0 (paper: 0, "very small ... ignored").
    """

    mass_kg: float = PAPER_PARAMETERS["mass_kg"]
    stiffness_n_m: float = PAPER_PARAMETERS["stiffness_n_m"]
    damping_n_s_m: float = PAPER_PARAMETERS["damping_n_s_m"]

    def __post_init__(self):
        for name in ("mass_kg", "stiffness_n_m", "damping_n_s_m"):  # rotorbearing.ranges.REDUCED_RANGES
            _set(self, name, check_reduced(name, getattr(self, name)))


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


# Presets: "ode45" mirrors MATLAB's ode45 defaults (Dormand-Prince 5(4), RelTol 1e-3,
# AbsTol 1e-6, MaxStep = |tspan|/10); "reference" is a tight DOP853 run.
_PRESETS = {
    "ode45": {"solver": "RK45", "rtol": 1e-3, "atol": 1e-6},
    "reference": {"solver": "DOP853", "rtol": 1e-10, "atol": 1e-12},
}


@dataclass(frozen=True)
class ReducedSolverSettings:
    """Time integration settings of :func:`rotorbearing.reduced.solve.simulate_reduced`.

    Parameters
    ----------
    t_end_s : float
        End time [s] (start is 0), in (0, 1e4] (paper: 100 s; :data:`rotorbearing.ranges.REDUCED_RANGES`).
    method : {"ode45", "reference"}
        ``"ode45"``: scipy ``RK45`` (Dormand-Prince 5(4), the pair MATLAB's ode45 uses)
        with MATLAB's default tolerances rtol 1e-3, atol 1e-6 and MaxStep
        ``t_end/10``. ``"reference"``: ``DOP853`` with rtol 1e-10, atol 1e-12.
    rtol, atol : float or None
        Override the preset tolerances. rtol in [1e-13, 0.1], atol in (0, 1].
    max_step : float or None
        Largest step [s], > 0. None: ``t_end/10`` for ode45 (MATLAB's default),
        unbounded for reference.
    n_samples : int or None
        Number of uniformly spaced output samples on ``[0, t_end]`` (>= 2).
    sample_dt_s : float or None
        Output sample spacing [s] (> 0, <= t_end); samples at ``k * sample_dt_s <= t_end``.
        Give either this or ``n_samples``. When both are None, 10001 samples are used.
    x_max : float
        Divergence threshold: the run stops as "divergent" when ``|x|`` or ``|x'|``
        exceeds it (> 0, default 1e6).
    max_wall_time_s : float
        Wall-clock budget [s] (> 0, default 300); past it the run stops as "failed".

    Notes
    -----
    MATLAB measures the error in the max norm, scipy in the RMS norm, so the step
    sequence of the ode45 preset is close to, not identical with, MATLAB's.
    """

    t_end_s: float = PAPER_PARAMETERS["t_end_s"]
    method: str = "ode45"
    rtol: float | None = None
    atol: float | None = None
    max_step: float | None = None
    n_samples: int | None = None
    sample_dt_s: float | None = None
    x_max: float = 1e6
    max_wall_time_s: float = 300.0

    def __post_init__(self):
        _set(self, "t_end_s", check_reduced("t_end_s", self.t_end_s))
        check_choice("method", self.method, tuple(_PRESETS))
        if self.rtol is not None:
            _set(self, "rtol", check_real("rtol", self.rtol, lo=1e-13, hi=0.1))
        if self.atol is not None:
            _set(self, "atol", check_real("atol", self.atol, lo=0.0, hi=1.0, lo_open=True))
        if self.max_step is not None:
            _set(self, "max_step", check_real("max_step", self.max_step, lo=0.0, lo_open=True))
        if self.n_samples is not None and self.sample_dt_s is not None:
            raise ParameterError("give either n_samples or sample_dt_s, not both")
        if self.n_samples is not None:
            _set(self, "n_samples", check_int("n_samples", self.n_samples, lo=2, hi=100_000_000))
        if self.sample_dt_s is not None:
            _set(
                self,
                "sample_dt_s",
                check_real("sample_dt_s", self.sample_dt_s, lo=0.0, hi=self.t_end_s, lo_open=True),
            )
        _set(self, "x_max", check_real("x_max", self.x_max, lo=0.0, lo_open=True))
        _set(
            self,
            "max_wall_time_s",
            check_real("max_wall_time_s", self.max_wall_time_s, lo=0.0, lo_open=True),
        )

    @property
    def solver(self) -> str:
        """The scipy ``solve_ivp`` method name (``"RK45"`` or ``"DOP853"``)."""
        return _PRESETS[self.method]["solver"]

    def resolved(self) -> dict:
        """The effective ``solve_ivp`` options (preset values filled in)."""
        p = _PRESETS[self.method]
        if self.max_step is not None:
            max_step = self.max_step
        elif self.method == "ode45":
            max_step = 0.1 * self.t_end_s
        else:
            max_step = math.inf
        return {
            "method": p["solver"],
            "rtol": p["rtol"] if self.rtol is None else self.rtol,
            "atol": p["atol"] if self.atol is None else self.atol,
            "max_step": max_step,
        }

    def sample_times(self) -> np.ndarray:
        """Uniform output times [s] on ``[0, t_end_s]``."""
        if self.sample_dt_s is not None:
            n = int(math.floor(self.t_end_s / self.sample_dt_s + 1e-9)) + 1
            return np.arange(n) * self.sample_dt_s
        return np.linspace(0.0, self.t_end_s, self.n_samples or 10001)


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
    c0: float = PAPER_PARAMETERS["c0"]
    q_s: float = PAPER_PARAMETERS["q_s"]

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
    x0: tuple = PAPER_PARAMETERS["x0"]
    t_end_s: float = PAPER_PARAMETERS["t_end_s"]
    unit_system: str = "SI"
    description: str = ""
    source: str = ""

    def __post_init__(self):
        for name in ("name", "description", "source"):
            if not isinstance(getattr(self, name), str):
                raise ParameterError(f"{name} must be a string, got {getattr(self, name)!r}")
        if not self.name:
            raise ParameterError("name must not be empty")
        try:
            x0 = np.asarray(self.x0, dtype=float) if not isinstance(self.x0, str) else None
        except (TypeError, ValueError):
            x0 = None
        if x0 is None or x0.shape != (2,) or not np.all(np.isfinite(x0)):
            raise ParameterError(f"x0 must be two finite numbers (x, x'), got {self.x0!r}")
        _set(self, "x0", tuple(check_reduced("x0", v, f"x0[{i}]") for i, v in enumerate(x0.tolist())))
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


#: Named parameter sets a case file may refer to (``parameters = "paper"`` in a ``[cases.<name>]`` table).
PARAMETER_SETS = MappingProxyType({"paper": PAPER_PARAMETERS})


def _case_defaults(ps, normal_kind) -> dict:
    """The tables of a case that the named set ``ps`` fills (the case's own entries win): the initial
    state, the end time, the oscillator, the speed, the linearised friction, and ``K_b``, ``A``, ``w`` of a
    ``"paper"`` normal force."""
    normal = {"k_b": ps["k_b"], "amplitude": ps["amplitude"], "omega": ps["omega_rad_s"], "omega_unit": "rad/s"} \
        if normal_kind == "paper" else {}
    return {"x0": list(ps["x0"]), "t_end_s": ps["t_end_s"],
            "oscillator": {k: ps[k] for k in ("mass_kg", "stiffness_n_m", "damping_n_s_m")},
            "operating_point": {"speed_m_s": ps["speed_m_s"]},
            "friction": {"kind": "linearized", "c0": ps["c0"], "q_s": ps["q_s"]},
            "normal": normal}


def _with_parameter_set(table, where) -> dict:
    """``table`` with the entries of its named set (``parameters = "<set>"``, :data:`PARAMETER_SETS`) filled in."""
    name = table.pop("parameters", None)
    if name is None:
        return table
    check_choice(f"{where} parameters", name, tuple(PARAMETER_SETS))
    normal = table.get("normal", {})
    defaults = _case_defaults(PARAMETER_SETS[name], normal.get("kind") if isinstance(normal, dict) else None)
    out = {**defaults, **table}
    for sub, values in defaults.items():
        if isinstance(values, dict) and isinstance(table.get(sub, {}), dict):
            out[sub] = {**values, **table.get(sub, {})}
    return out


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
    unknown = sorted(set(data) - {"source", "cases"})
    if unknown:
        raise ParameterError(f"{path}: unknown top-level table(s) {unknown}; allowed: ['cases', 'source']")
    cases_raw = data.get("cases")
    if not isinstance(cases_raw, dict) or not cases_raw:
        raise ParameterError(f"{path}: no [cases.<name>] tables")
    out = {}
    for name, table in cases_raw.items():
        where = f"{path} [cases.{name}]"
        if not isinstance(table, dict):
            raise ParameterError(f"{where}: expected a table")
        table = _with_parameter_set(dict(table), where)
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
