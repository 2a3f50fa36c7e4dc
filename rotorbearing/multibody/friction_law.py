"""The friction law of a bearing, from its parameter record: a name, or a record with its coefficients.

A bearing's ``friction_law`` (``MultibodyParams.friction_law`` for the stern bearing, the field
of the same name of a :class:`~rotorbearing.multibody.params_bearing.ContactBearingParams`) is

- a name of :func:`rotorbearing.friction.fit.friction_law_choices` (``"best"``, a fit to Table 1,
  ``"table"`` with ``friction_table``), or
- a record with its ``kind`` and coefficients, from a TOML table::

      friction_law = {kind = "stribeck", mu0 = 0.63, mu1 = 0.11, a_s_m = 3.15, b_s_m = 5.0e-4}

  or a table law through nodes, ``{kind = "pchip", v_nodes_m_s = [...], mu_nodes = [...]}``
  (:class:`StribeckLaw`, :class:`QuadraticLaw`, :class:`PchipLaw`; :data:`FRICTION_LAW_KINDS`), or one of these
  plus a term of the journal's mean sliding speed, ``{kind = "mean_speed", base = {...}, v_nodes_m_s = [...],
  mu_nodes = [...]}`` (:class:`MeanSpeedLaw`: the law at an operating speed is the base law shifted by the
  term's value there, so it needs the speed, ``resolve_friction_law(..., speed_m_s=...)``). Its :meth:`law`
  is the law object of :mod:`rotorbearing.friction.laws`, whose class owns the compiled kernel
  family the bearing element and the stave sub-stepper evaluate
  (:mod:`rotorbearing.kernels.friction`: ``Stribeck`` -> ``FAMILY_STRIBECK``, ``Quadratic`` ->
  ``FAMILY_POLY2``, ``MonotoneInterpolation`` -> ``FAMILY_PIECEWISE_CUBIC``).

:func:`resolve_friction_law` turns either into the law object.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from rotorbearing._validation import ParameterError, check_choice

__all__ = ["resolve_friction_law", "journal_speed_m_s", "params_friction_law", "StribeckLaw", "QuadraticLaw", "PchipLaw", "MeanSpeedLaw", "FRICTION_LAW_KINDS", "merge_law_fields", "describe_law",
           "friction_law_record", "check_friction_law"]


def resolve_friction_law(name, table="", speed_m_s=None):
    """Friction law for ``params.friction_law`` (and ``params.friction_table``); a law record
    (:class:`StribeckLaw`, :class:`QuadraticLaw`, :class:`PchipLaw`) gives its :meth:`law`, a
    :class:`MeanSpeedLaw` its law at the journal surface speed ``speed_m_s`` [m/s] (the operating
    speed's ``Omega R``; required for it, ignored by the others).

    ``"best"`` = the best smooth fit to Table 1 (load-independent, the default);
    ``"best_hersey"`` = its Hersey scaling (Table 1 at 0.2 MPa); ``"table"`` = the CSV table
    mu(v, p) at the path ``table``; else by name (:func:`rotorbearing.friction.fit.law_by_name`).
    """
    from rotorbearing.friction import fit

    if isinstance(name, MeanSpeedLaw):
        return name.law(speed_m_s)
    if hasattr(name, "law"):
        return name.law()
    if name == "best":
        return fit.best_law()
    if name == "best_hersey":
        return fit.hersey_law(fit.best_law())
    if name == "table":
        from rotorbearing.friction.pressure import load_pressure_table

        return load_pressure_table(table)
    return fit.law_by_name(name)


def journal_speed_m_s(params, speed_rpm=None) -> float:
    """The journal surface speed ``Omega R`` of ``params`` (a MultibodyParams) at ``speed_rpm`` [rpm]
    (default its operating speed) [m/s] (:func:`rotorbearing.kernels.contact.surface_speed`)."""
    from rotorbearing.kernels.contact import surface_speed
    from rotorbearing.units import rpm_to_rad_s

    n = params.operating.speed_rpm if speed_rpm is None else speed_rpm
    return float(surface_speed(float(rpm_to_rad_s(n)), params.shaft.radius_m, 0.0))


def params_friction_law(params, record=None):
    """The friction law of ``params`` (or of its bearing record ``record``, a ContactBearingParams) at
    its operating speed (:func:`resolve_friction_law` with :func:`journal_speed_m_s`)."""
    rec = params if record is None else record
    return resolve_friction_law(rec.friction_law, rec.friction_table, journal_speed_m_s(params))


def describe_law(params, coefficients=True) -> str:
    """The friction law of ``params`` in words: its name (with ``coefficients``, ``name: mu0 = ..., ...``); a
    ``mean_speed`` law is its base law's followed by ``+ g(V)`` (with ``coefficients``, the term's nodes), since
    from speed to speed it differs only by the term. The reports' one wording of a law."""
    rec = params.friction_law
    mean = isinstance(rec, MeanSpeedLaw)
    law = rec.base.law() if mean else params_friction_law(params)
    text = law.name
    if coefficients:
        text += ": " + ", ".join(f"{k} = {v:.4g}" for k, v in law.coefficients.items())
    if mean:
        text += " + g(V)"
        if coefficients:
            text += " of the journal speed, nodes " + ", ".join(
                f"{v:g} m/s: {g:g}" for v, g in zip(rec.v_nodes_m_s, rec.mu_nodes))
    return text


# --------------------------------------------------------------------------- law records


@dataclass(frozen=True)
class StribeckLaw:
    """A Stribeck law given by its coefficients (kind ``"stribeck"``):
    ``mu = mu1 + (mu0 - mu1) exp(-a v) + b v`` (:class:`rotorbearing.friction.laws.Stribeck`).

    Parameters
    ----------
    mu0, mu1 : float
        Limit at v -> 0 and asymptotic coefficient [-], > 0.
    a_s_m : float
        Inverse velocity constant a [s/m], > 0.
    b_s_m : float
        Viscous slope b [s/m], >= 0.
    outside : {"extrapolate", "clip", "warn"}
        Out-of-range policy outside Table 1's speeds.
    hersey : bool
        Scale by the Hersey number, ``mu(v, p) = mu(v p_ref / p)`` with p_ref = 0.2 MPa
        (:func:`rotorbearing.friction.fit.hersey_law`).
    kind : str
        ``"stribeck"``.
    """

    mu0: float = 0.0
    mu1: float = 0.0
    a_s_m: float = 0.0
    b_s_m: float = 0.0
    outside: str = "extrapolate"
    hersey: bool = False
    kind: str = "stribeck"

    def __post_init__(self):
        check_choice("friction_law.kind", self.kind, ("stribeck",))
        self.law()  # the law's own checks (mu0, mu1, a > 0, b >= 0, outside), with its messages

    def law(self):
        """The FrictionLaw object (its class owns the kernel family, FAMILY_STRIBECK)."""
        from rotorbearing.friction.laws import Stribeck

        base = _law_or_error(Stribeck, mu0=self.mu0, mu1=self.mu1, a=self.a_s_m, b=self.b_s_m, outside=self.outside,
                             name="stribeck")
        return _maybe_hersey(base, self.hersey)


@dataclass(frozen=True)
class QuadraticLaw:
    """A quadratic law given by its coefficients (kind ``"quadratic"``): ``mu = c0 + c1 x + c2 x^2``
    with x = n [rpm] or v [m/s] (:class:`rotorbearing.friction.laws.Quadratic`).

    Parameters
    ----------
    c0, c1, c2 : float
        Coefficients [-], [1/rpm or s/m], [1/rpm^2 or s^2/m^2].
    variable : {"rpm", "m_s"}
        The polynomial's variable.
    outside : {"extrapolate", "clip", "warn"}
    hersey : bool
        As :class:`StribeckLaw`.
    kind : str
        ``"quadratic"``.
    """

    c0: float = 0.0
    c1: float = 0.0
    c2: float = 0.0
    variable: str = "rpm"
    outside: str = "extrapolate"
    hersey: bool = False
    kind: str = "quadratic"

    def __post_init__(self):
        check_choice("friction_law.kind", self.kind, ("quadratic",))
        self.law()

    def law(self):
        """The FrictionLaw object (its class owns the kernel family, FAMILY_POLY2)."""
        from rotorbearing.friction.laws import Quadratic

        base = _law_or_error(Quadratic, c0=self.c0, c1=self.c1, c2=self.c2, variable=self.variable,
                             outside=self.outside, name="quadratic")
        return _maybe_hersey(base, self.hersey)


@dataclass(frozen=True)
class PchipLaw:
    """A law through tabulated nodes (kind ``"pchip"``): the shape-preserving cubic through
    ``(v_i, mu_i)`` (:class:`rotorbearing.friction.laws.MonotoneInterpolation`, Fritsch-Carlson),
    e.g. a local contact law identified node by node (benchmarks/calibration_local_table.py).

    Parameters
    ----------
    v_nodes_m_s : sequence of float
        Sliding speeds of the nodes [m/s], distinct, >= 0, at least 2.
    mu_nodes : sequence of float
        Friction coefficients at the nodes [-], as many as speeds.
    outside : {"clip", "extrapolate", "warn"}
        Beyond the nodes; default ``"clip"`` (the law is held at its end values).
    hersey : bool
        As :class:`StribeckLaw`.
    kind : str
        ``"pchip"``.
    """

    v_nodes_m_s: tuple = ()
    mu_nodes: tuple = ()
    outside: str = "clip"
    hersey: bool = False
    kind: str = "pchip"

    def __post_init__(self):
        check_choice("friction_law.kind", self.kind, ("pchip",))
        for name in ("v_nodes_m_s", "mu_nodes"):
            value = getattr(self, name)
            if isinstance(value, (str, bytes)) or not hasattr(value, "__len__"):
                raise ParameterError(f"friction_law.{name} must be a list of numbers, got {value!r}")
            object.__setattr__(self, name, tuple(value))
        self.law()

    def law(self):
        """The FrictionLaw object (its class owns the kernel family, FAMILY_PIECEWISE_CUBIC)."""
        from rotorbearing.friction.laws import MonotoneInterpolation

        base = _law_or_error(MonotoneInterpolation, v_nodes_m_s=self.v_nodes_m_s, mu_nodes=self.mu_nodes,
                             outside=self.outside, name="pchip")
        return _maybe_hersey(base, self.hersey)


@dataclass(frozen=True)
class MeanSpeedLaw:
    """A law plus a term of the journal's mean sliding speed (kind ``"mean_speed"``):
    ``mu(v_rel; V) = mu_base(v_rel) + g(V)``, with ``v_rel`` the instantaneous sliding speed of a stave
    (what ``base`` reads) and ``V = Omega R`` the journal's surface speed at the operating speed, the
    stave's mean sliding speed; ``g`` the shape-preserving cubic (PCHIP) through ``(v_nodes_m_s,
    mu_nodes)``, held beyond the end nodes.

    Why two speeds: the base law describes the asperity (boundary and mixed) contact, which follows the
    stave's kHz stick-slip; ``g`` a friction that builds up with the mean entrainment speed (a
    hydrodynamic or viscoelastic share of the load and the shear), which does not: the water in a
    stave's contact is renewed in its transit time ``L / V`` (20-100 ms across a 48 mm wide stave at
    0.5-2 m/s), much longer than a stick-slip period (0.5-1.2 ms at the model's 800-1900 Hz), so such a share sees the mean speed, not the
    instantaneous one (cf. Hess & Soom, J. Tribol. 112 (1990) 147-152, on the lag of a lubricated
    contact's friction behind an oscillating speed). A rising branch put into the instantaneous law
    instead is sampled by the stick-slip of the lower speeds, whose slip phases reach about twice the
    journal speed (docs/calibration.md). At a given operating speed the law is the base law shifted by
    the constant ``g(V)`` (:meth:`at_speed`); where ``g(V) = 0`` it is the base law itself.

    Parameters
    ----------
    base : dict or record
        The instantaneous law: a :class:`StribeckLaw`, :class:`QuadraticLaw` or :class:`PchipLaw` record
        (or its table).
    v_nodes_m_s : sequence of float
        Journal surface speeds of the term's nodes [m/s], strictly increasing, >= 0, at least 2.
    mu_nodes : sequence of float
        The term's values there [-], >= 0.
    kind : str
        ``"mean_speed"``.
    """

    base: object = None
    v_nodes_m_s: tuple = ()
    mu_nodes: tuple = ()
    kind: str = "mean_speed"

    def __post_init__(self):
        check_choice("friction_law.kind", self.kind, ("mean_speed",))
        base = self.base
        if isinstance(base, dict) and base.get("kind") == "mean_speed" or isinstance(base, MeanSpeedLaw):
            raise ParameterError("friction_law.base: a mean_speed law cannot be the base of another")
        object.__setattr__(self, "base", friction_law_record(base, where="friction_law.base"))
        for name in ("v_nodes_m_s", "mu_nodes"):
            value = getattr(self, name)
            if isinstance(value, (str, bytes)) or not hasattr(value, "__len__"):
                raise ParameterError(f"friction_law.{name} must be a list of numbers, got {value!r}")
            object.__setattr__(self, name, tuple(float(x) for x in value))
        v, g = self.v_nodes_m_s, self.mu_nodes
        if len(v) < 2 or len(v) != len(g):
            raise ParameterError(f"friction_law.v_nodes_m_s and mu_nodes: at least 2 nodes and as many values as "
                                 f"speeds, got {len(v)} speeds and {len(g)} values")
        if v[0] < 0.0 or any(b <= a for a, b in zip(v, v[1:])) or not all(map(math.isfinite, v)):
            raise ParameterError(f"friction_law.v_nodes_m_s must be finite, >= 0 and strictly increasing, got {list(v)}")
        if any(not math.isfinite(x) or x < 0.0 or x > 1.0 for x in g):
            raise ParameterError(f"friction_law.mu_nodes (the mean-speed term) must lie in [0, 1], got {list(g)}")

    def term(self, speed_m_s) -> float:
        """``g(V)`` at the journal surface speed ``speed_m_s`` [m/s] (held beyond the end nodes) [-]."""
        from scipy.interpolate import PchipInterpolator

        v = min(max(float(speed_m_s), self.v_nodes_m_s[0]), self.v_nodes_m_s[-1])
        return float(PchipInterpolator(self.v_nodes_m_s, self.mu_nodes)(v))

    def at_speed(self, speed_m_s):
        """The base record shifted by ``g(speed_m_s)`` (the base record itself where the term is 0)."""
        import dataclasses

        if speed_m_s is None or not math.isfinite(float(speed_m_s)) or float(speed_m_s) < 0.0:
            raise ParameterError(f"friction_law kind 'mean_speed' needs the operating surface speed [m/s] >= 0, "
                                 f"got {speed_m_s!r}")
        c, b = self.term(speed_m_s), self.base
        if c == 0.0:
            return b
        if b.kind == "stribeck":
            return dataclasses.replace(b, mu0=b.mu0 + c, mu1=b.mu1 + c)
        if b.kind == "quadratic":
            return dataclasses.replace(b, c0=b.c0 + c)
        return dataclasses.replace(b, mu_nodes=tuple(m + c for m in b.mu_nodes))

    def law(self, speed_m_s=None):
        """The FrictionLaw object at the journal surface speed ``speed_m_s`` [m/s] (required)."""
        return self.at_speed(speed_m_s).law()


def _law_or_error(cls, **kwargs):
    try:
        return cls(**kwargs)
    except ParameterError as exc:
        raise ParameterError(f"friction_law ({cls.__name__}): {exc}") from None


def _maybe_hersey(base, hersey):
    if not isinstance(hersey, bool):
        raise ParameterError(f"friction_law.hersey must be true or false, got {hersey!r}")
    if not hersey:
        return base
    from rotorbearing.friction.fit import hersey_law

    return hersey_law(base)


#: kind -> record class of a friction law given by its coefficients.
FRICTION_LAW_KINDS = {"stribeck": StribeckLaw, "quadratic": QuadraticLaw, "pchip": PchipLaw, "mean_speed": MeanSpeedLaw}


def friction_law_record(table, *, where="friction_law"):
    """The record of a friction-law table ``{kind = "stribeck", mu0 = ..., ...}``; unknown kinds or
    fields raise ParameterError listing the allowed ones."""
    from rotorbearing.io import dataclass_from_dict

    if isinstance(table, tuple(FRICTION_LAW_KINDS.values())):
        return table
    if not isinstance(table, dict):
        raise ParameterError(f"{where}: a friction law is a name or a table with a kind, got {table!r}")
    kind = table.get("kind")
    if kind not in FRICTION_LAW_KINDS:
        raise ParameterError(f"{where}: kind = {kind!r} is not one of {sorted(FRICTION_LAW_KINDS)}")
    return dataclass_from_dict(FRICTION_LAW_KINDS[kind], dict(table), where=where)


def merge_law_fields(current, fields) -> dict:
    """The table of the law ``current`` (a record or its table) with the kind-less ``fields`` over it (pure).

    The one rule for a coefficient override such as ``{"mu0": 0.76}`` (a preset case's overrides, a sweep's
    dotted ``friction_law.mu0``): fields of the record itself replace its own; over a ``mean_speed`` law,
    fields that are not its own (none of ``base``, ``v_nodes_m_s``, ``mu_nodes``) go into its base law.
    """
    import dataclasses

    cur = dataclasses.asdict(current) if dataclasses.is_dataclass(current) else dict(current)
    own = {f.name for f in dataclasses.fields(MeanSpeedLaw)}
    if cur.get("kind") == "mean_speed" and not set(fields) & own:
        return {**cur, "base": {**cur["base"], **fields}}
    return {**cur, **fields}


def check_friction_law(value, table, *, where=""):
    """``value`` (a law name or a law record; a table becomes a record) checked with ``friction_table``.

    Returns the value to store (a name, or a record)."""
    from rotorbearing.friction.fit import friction_law_choices

    if isinstance(value, (dict, *FRICTION_LAW_KINDS.values())):
        if table:
            raise ParameterError(f"{where}friction_table = {table!r} is used only with friction_law = 'table'")
        return friction_law_record(value, where=f"{where}friction_law")
    check_choice(f"{where}friction_law", value, friction_law_choices())
    if not isinstance(table, str):
        raise ParameterError(f"{where}friction_table must be a CSV file path (string), got {table!r}")
    if value == "table":
        if not table:
            raise ParameterError(
                f"{where}friction_law = 'table' needs friction_table = the path of a CSV table mu(v, p) "
                "(columns pressure_pa, v_m_s, mu; see models/README.md)"
            )
        from rotorbearing.friction.pressure import load_pressure_table

        load_pressure_table(table)  # a bad table is reported here, with its line
    elif table:
        raise ParameterError(
            f"{where}friction_table = {table!r} is used only with friction_law = 'table', got friction_law = {value!r}"
        )
    return value
