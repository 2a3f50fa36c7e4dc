"""Parameters of the multibody model (SI units), with the reasoning behind each default.

The paper gives the shaft (5 m, 185 mm), the bearing length (608 mm), the load
(0.2 MPa) and the friction curve (Table 1). Everything else is an assumption,
documented here and in ``models/README.md``, and studied for sensitivity.

Axial coordinate x [m] runs from the forward (drive) end x = 0 to the aft end
x = L. Lateral axes: y horizontal, z vertical (up); gravity acts along -z.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from rotorbearing._validation import ParameterError, check_choice, check_int, check_real
from rotorbearing.multibody.params_bearing import ContactBearingParams, HousingParams, SternBearingParams, StaveParams
from rotorbearing.multibody.params_run import DriveParams, MultibodySolverSettings, OperatingParams
from rotorbearing.units import projected_bearing_load_n
from rotorbearing.fe.section import SolidCircularShaft, cowper_shear_coefficient

__all__ = [
    "ShaftParams",
    "SupportParams",
    "SternBearingParams",
    "StaveParams",
    "HousingParams",
    "ContactBearingParams",
    "LoadCase",
    "OperatingParams",
    "DriveParams",
    "MultibodySolverSettings",
    "MultibodyParams",
    "LATER_FIELDS",
    "omit_unused_later_fields",
    "unused_later_fields",
    "multibody_params_from_dict",
    "load_multibody_params",
    "read_load_case",
]


@dataclass(frozen=True)
class ShaftParams(SolidCircularShaft):
    """Solid steel stern shaft.

    Parameters
    ----------
    length_m : float
        Shaft length [m]; 5 m (paper, section 2.2).
    diameter_m : float
        Shaft (journal) diameter [m]; 185 mm (paper, section 2.2).
    youngs_modulus_pa : float
        Young's modulus [Pa]; 210 GPa, structural steel.
    density_kg_m3 : float
        Density [kg/m^3]; 7850, structural steel.
    poisson_ratio : float
        Poisson's ratio [-]; 0.3, steel.
    n_elements : int
        Number of shaft elements along the length (representation chosen by
        measurement, see ``rotorbearing.multibody.shaft``).
    damping_s : float
        Stiffness-proportional (Rayleigh beta) damping of the section springs and the
        drive coupling [s]; 1e-5 s, a loss factor of about 0.5 % at the 87 rpm
        torsional mode (~80 Hz) and 0.1 % at the first bending mode: steel with
        little joint damping.
    kind : str
        The shaft's representation, a registered shaft kind
        (:mod:`rotorbearing.multibody.registry`): ``"rigid_body_chain"`` (default,
        :mod:`rotorbearing.multibody.shaft`) or ``"fe"`` (Timoshenko finite elements in one
        constant-matrix element, :mod:`rotorbearing.multibody.fe_shaft`).
    fe_n_elements : int
        ``kind = "fe"``: target number of finite elements, [2, 400] (the stations are added
        as nodes); 40 (docs/fe_shaft.md: bending within 4e-4 of Timoshenko up to the fifth
        pinned-pinned mode).
    fe_modes : int
        ``kind = "fe"``: fixed-interface modes of the Craig-Bampton reduction, [0, 400];
        0 keeps the full mesh.
    """

    length_m: float = 5.0
    diameter_m: float = 0.185
    youngs_modulus_pa: float = 210e9
    density_kg_m3: float = 7850.0
    poisson_ratio: float = 0.3
    n_elements: int = 20
    damping_s: float = 1e-5
    kind: str = "rigid_body_chain"
    fe_n_elements: int = 40
    fe_modes: int = 0

    def __post_init__(self):
        from rotorbearing.multibody.registry import KINDS

        check_choice("shaft.kind", self.kind, tuple(k for k, e in KINDS.items() if e.role == "shaft"))
        check_int("shaft.fe_n_elements", self.fe_n_elements, 2, 400)
        check_int("shaft.fe_modes", self.fe_modes, 0, 400)
        check_real("shaft.damping_s", self.damping_s, 0.0, 1.0)
        check_real("shaft.length_m", self.length_m, 0.0, 100.0, lo_open=True)
        check_real("shaft.diameter_m", self.diameter_m, 0.0, 2.0, lo_open=True)
        check_real("shaft.youngs_modulus_pa", self.youngs_modulus_pa, 0.0, 1e13, lo_open=True)
        check_real("shaft.density_kg_m3", self.density_kg_m3, 0.0, 1e5, lo_open=True)
        check_real("shaft.poisson_ratio", self.poisson_ratio, -1.0, 0.5, lo_open=True, hi_open=True)
        check_int("shaft.n_elements", self.n_elements, 2, 400)

    @property
    def radius_m(self) -> float:
        """Journal radius R [m]."""
        return 0.5 * self.diameter_m

    @property
    def shear_coefficient(self) -> float:
        """Timoshenko shear coefficient of a solid circle, 6(1+nu)/(7+6nu) (Cowper 1966) [-]."""
        return cowper_shear_coefficient(self.poisson_ratio)


@dataclass(frozen=True)
class SupportParams:
    """Forward (oil-lubricated) support bearing: linear, isotropic spring-damper.

    Parameters
    ----------
    position_m : float
        Axial position of the bearing centre [m]; 0.3 m (reference layout).
    stiffness_n_m : float
        Radial stiffness [N/m]; 5e8. An oil-film journal bearing of this size
        under a few kN has a film stiffness of order 1e8-1e9 N/m.
    damping_n_s_m : float
        Radial damping [N s/m]; 5e4 (c/k = 1e-4 s, order of oil-film damping).
    axial_stiffness_n_m : float
        Axial stiffness of the forward support [N/m]; 1e9 (a thrust bearing of this size
        is of order 1e9 N/m; the axial mode does not interact with the bearing).
    arrangement : {"service", "pinned-pinned", "free-free"}
        ``"service"``: this forward support plus the stern bearing; ``"pinned-pinned"``
        and ``"free-free"``: the validation supports of the shaft alone.
    """

    position_m: float = 0.3
    stiffness_n_m: float = 5e8
    damping_n_s_m: float = 5e4
    axial_stiffness_n_m: float = 1e9
    arrangement: str = "service"

    def __post_init__(self):
        check_real("forward_support.position_m", self.position_m, 0.0, 100.0)
        check_real("forward_support.stiffness_n_m", self.stiffness_n_m, 0.0, 1e13, lo_open=True)
        check_real("forward_support.damping_n_s_m", self.damping_n_s_m, 0.0, 1e10)
        check_real("forward_support.axial_stiffness_n_m", self.axial_stiffness_n_m, 0.0, 1e14, lo_open=True)
        check_choice("forward_support.arrangement", self.arrangement, ("service", "pinned-pinned", "free-free"))


@dataclass(frozen=True)
class LoadCase:
    """Static and rotating loads.

    Parameters
    ----------
    name : str
        ``"zero-load"`` (self weight only) or ``"0.2mpa"`` etc.
    bearing_pressure_pa : float
        Specific bearing pressure of the extra radial load [Pa]; the load is
        p * D * L (0.2 MPa * 0.185 m * 0.608 m = 22.5 kN), acting downwards on
        the shaft, distributed uniformly over the bearing length (the rig's
        hydraulic loading stands in for the propeller weight).
    gravity : bool
        Include self weight (g = 9.81 m/s^2, along -z).
    unbalance_kg_m : float
        Unbalance m*e [kg m] at the aft end (rotates with the shaft).
    unbalance_phase_rad : float
        Angular position of the unbalance at t = 0 [rad].
    balance_grade_mm_s : float
        Balance quality grade G of ISO 21940-11 [mm/s], in [0, 4000]; 0 (default): none. With a
        grade the unbalance is the grade's permissible residual unbalance
        ``U = G m / Omega_max`` (:func:`rotorbearing.multibody.loads.grade_unbalance_kg_m`, shaft mass
        m, ``balance_speed_rpm``) and ``unbalance_kg_m`` must stay 0 (one of the two). Which grade
        fits a stern shaft: docs/rig_protocol.md.
    balance_speed_rpm : float
        Maximum service speed the grade refers to [rpm], in (0, 2000]; 489, the top speed of the
        paper's Table 1 (ISO 21940-11 states the permissible unbalance at the maximum service
        speed: the rotor's unbalance is a property of the rotor and does not change with the
        speed it is run at).
    """

    name: str = "zero-load"
    bearing_pressure_pa: float = 0.0
    gravity: bool = True
    unbalance_kg_m: float = 0.0
    unbalance_phase_rad: float = 0.0
    balance_grade_mm_s: float = 0.0
    balance_speed_rpm: float = 489.0

    def __post_init__(self):
        if not isinstance(self.name, str) or not self.name:
            raise ParameterError(f"load_case.name must be a non-empty string, got {self.name!r}")
        check_real("load_case.bearing_pressure_pa", self.bearing_pressure_pa, 0.0, 50e6)
        check_real("load_case.unbalance_kg_m", self.unbalance_kg_m, 0.0, 100.0)
        check_real("load_case.unbalance_phase_rad", self.unbalance_phase_rad, -10.0, 10.0)
        check_real("load_case.balance_grade_mm_s", self.balance_grade_mm_s, 0.0, 4000.0)
        check_real("load_case.balance_speed_rpm", self.balance_speed_rpm, 0.0, 2000.0, lo_open=True)
        if self.balance_grade_mm_s > 0.0 and self.unbalance_kg_m > 0.0:
            raise ParameterError(f"load_case: give either unbalance_kg_m ({self.unbalance_kg_m!r}) or "
                                 f"balance_grade_mm_s ({self.balance_grade_mm_s!r}), not both")


#: Fields added after results were first stored, by section: a group is written by
#: :meth:`MultibodyParams.to_dict` only when one of its fields differs from its default, so the
#: stored specs and the case fingerprints of the records that do not use it are unchanged.
LATER_FIELDS = {
    "shaft": ("kind", "fe_n_elements", "fe_modes"),
    "load_case": ("balance_grade_mm_s", "balance_speed_rpm"),
    "operating": ("start",),
}
#: The record type of each section of :data:`LATER_FIELDS` (its defaults are the reference).
_SECTION_TYPES = {"shaft": ShaftParams, "load_case": LoadCase, "operating": OperatingParams}


def unused_later_fields(value_of):
    """The ``(section, name)`` of every group of :data:`LATER_FIELDS` whose fields all keep their
    defaults; ``value_of(section, name)`` gives a field's value, KeyError for a field a record
    does not hold (its group is then kept as it is)."""
    out = []
    for section, names in LATER_FIELDS.items():
        default = _SECTION_TYPES[section]()
        try:
            unused = all(value_of(section, n) == getattr(default, n) for n in names)
        except KeyError:
            continue
        if unused:
            out += [(section, n) for n in names]
    return out


def omit_unused_later_fields(params, tables: dict) -> dict:
    """``tables`` (``dataclasses.asdict`` of ``params``) without each group of :data:`LATER_FIELDS`
    whose fields all keep their defaults: the stored specs and fingerprints of cases that do not
    use a field added later stay those written before it existed (the readers fill the defaults)."""
    for section, name in unused_later_fields(lambda sec, n: getattr(getattr(params, sec), n)):
        tables[section].pop(name)
    return tables


@dataclass(frozen=True)
class MultibodyParams:
    """All parameters of one multibody case, with cross-component checks.

    The model is the shaft (``shaft``), its supports (``forward_support``), the drive
    (``drive``), the loads (``load_case``) and a list of component instances,
    :attr:`component_records`: the stern bearing (named ``"stern_bearing"``, declared by the
    ``stern_bearing``, ``stave`` and ``housing`` tables and ``friction_law`` /
    ``friction_table``), then ``components``, the further instances (``[[components]]`` in a
    TOML file; kinds in :mod:`rotorbearing.multibody.registry`), e.g. a tuned mass damper
    or a second bearing. Instance names are unique (a duplicate is an error).

    ``friction_law`` is the stern bearing's law: a name (``"best"``, the fit to Table 1) or a
    record with its kind and coefficients (a TOML table ``{kind = "stribeck", mu0 = ...}``,
    :mod:`rotorbearing.multibody.friction_law`); ``friction_table`` the CSV file of ``"table"``.
    """

    shaft: ShaftParams = field(default_factory=ShaftParams)
    forward_support: SupportParams = field(default_factory=SupportParams)
    stern_bearing: SternBearingParams = field(default_factory=SternBearingParams)
    stave: StaveParams = field(default_factory=StaveParams)
    housing: HousingParams = field(default_factory=HousingParams)
    load_case: LoadCase = field(default_factory=LoadCase)
    operating: OperatingParams = field(default_factory=OperatingParams)
    drive: DriveParams = field(default_factory=DriveParams)
    solver: MultibodySolverSettings = field(default_factory=MultibodySolverSettings)
    friction_law: object = "best"
    friction_table: str = ""
    components: tuple = ()

    def __post_init__(self):
        L = self.shaft.length_m
        sb = self.stern_bearing
        if sb.length_m >= L:
            raise ParameterError(
                f"stern_bearing.length_m = {sb.length_m:g} must be shorter than shaft.length_m = {L:g}"
            )
        aft = self.bearing_aft_end_m
        if aft > L:
            raise ParameterError(f"stern_bearing.aft_end_m = {aft:g} lies beyond the shaft end {L:g} m")
        beta = self.stave.stiffness_pressure_exponent
        if beta != 0.0 and self.solver.stave_coupling != "partitioned":
            raise ParameterError(
                f"stave.stiffness_pressure_exponent = {beta:g} needs solver.stave_coupling = \"partitioned\" "
                f"(the monolithic coupling has constant stave stiffness and damping matrices); "
                f"got solver.stave_coupling = {self.solver.stave_coupling!r}"
            )
        self.housing.check_in(self)
        lands = sb.film_lands * sb.film_land_width_m
        if lands > math.pi * self.shaft.diameter_m:
            raise ParameterError(
                f"stern_bearing.film_lands x film_land_width_m = {sb.film_lands} x {sb.film_land_width_m:g} m = "
                f"{lands:g} m must not exceed the journal's circumference pi D = {math.pi * self.shaft.diameter_m:g} m")
        fwd = self.forward_support.position_m
        if not 0.0 <= fwd < aft - sb.length_m:
            raise ParameterError(
                f"forward_support.position_m = {fwd:g} must lie in [0, {aft - sb.length_m:g}) m, "
                "forward of the stern bearing"
            )
        from rotorbearing.multibody.friction_law import check_friction_law

        object.__setattr__(self, "friction_law", check_friction_law(self.friction_law, self.friction_table))
        self._check_components()
        for rec in self.components:
            if rec.kind == "tuned_mass_damper":
                self.check_rigid_chain(f"components: {rec.name!r} (a tuned mass damper attaches to a shaft body)")

    def check_rigid_chain(self, what):
        """ParameterError unless the shaft is the rigid-body chain: for the parts of the model that
        read or attach to the chain's rigid bodies (the tuned mass damper, the modes
        of the component list, the Exudyn linearisation, the viewer), which the FE shaft kind does
        not have yet. ``what`` names the part in the message."""
        if self.shaft.kind != "rigid_body_chain":
            raise ParameterError(f"{what} needs shaft.kind = 'rigid_body_chain'; got shaft.kind = "
                                 f"{self.shaft.kind!r}")

    def _check_components(self):
        """The further instances: registered records, unique names, each placed on this model."""
        from rotorbearing.multibody.registry import KINDS, RESERVED_NAMES

        if not isinstance(self.components, tuple):
            object.__setattr__(self, "components", tuple(self.components))
        seen = {"stern_bearing"}
        for rec in self.components:
            entry = KINDS.get(getattr(rec, "kind", None))
            if entry is None or entry.role != "component" or not isinstance(rec, entry.record):
                raise ParameterError(f"components: {rec!r} is not a record of a registered component kind")
            if not isinstance(rec.name, str) or not rec.name or "." in rec.name:
                raise ParameterError(f"components: name = {rec.name!r} must be a non-empty name without '.'")
            if rec.name in RESERVED_NAMES:
                raise ParameterError(f"components: name = {rec.name!r} is reserved; reserved: {list(RESERVED_NAMES)}")
            if rec.name in seen:
                raise ParameterError(f"components: two instances are named {rec.name!r}; every name must be unique")
            seen.add(rec.name)
            if hasattr(rec, "check_in"):
                rec.check_in(self)
            if isinstance(rec, ContactBearingParams):
                self._check_bearing(rec)

    def _check_bearing(self, rec):
        """A further bearing: a station of its own, off the stern bearing, valid as a bearing of this shaft."""
        if rec.bearing.aft_end_m is None:
            raise ParameterError(f"{rec.name}.bearing.aft_end_m must be given (its station; only the stern bearing "
                                 "may be flush with the shaft end)")
        a1, a0 = rec.bearing.aft_end_m, rec.bearing.aft_end_m - rec.bearing.length_m
        b1, b0 = self.bearing_aft_end_m, self.bearing_aft_end_m - self.stern_bearing.length_m
        if a0 < b1 and b0 < a1:
            raise ParameterError(f"{rec.name}: the bearing [{a0:g}, {a1:g}] m overlaps the stern bearing "
                                 f"[{b0:g}, {b1:g}] m")
        try:
            self.bearing_view(rec)
        except ParameterError as exc:
            raise ParameterError(f"{rec.name}: {exc}") from None

    @property
    def stern_bearing_record(self) -> ContactBearingParams:
        """The stern bearing as a component record (instance ``"stern_bearing"``)."""
        return ContactBearingParams(name="stern_bearing", bearing=self.stern_bearing, stave=self.stave,
                                    friction_law=self.friction_law, friction_table=self.friction_table)

    @property
    def component_records(self) -> tuple:
        """The model's component instances, in build order: the stern bearing, then ``components``."""
        return (self.stern_bearing_record, *self.components)

    def component(self, name):
        """The record of the instance ``name`` (ParameterError if there is none)."""
        for rec in self.component_records:
            if rec.name == name:
                return rec
        raise ParameterError(f"no component named {name!r}; the model has {[r.name for r in self.component_records]}")

    def bearing_view(self, record):
        """These parameters with ``record`` (a ContactBearingParams) in the stern bearing's place.

        The per-bearing quantities (segment centres, areas and stiffness, stave modal values,
        contact law) are properties of a parameter record with one stern bearing; a further
        bearing is built from this view (no housing, no further components; the loads stay
        those of the real record, they are not read from the view).
        """
        import dataclasses

        if record.name == "stern_bearing":
            return self
        return dataclasses.replace(self, stern_bearing=record.bearing, stave=record.stave, housing=HousingParams(),
                                   friction_law=record.friction_law, friction_table=record.friction_table,
                                   components=())

    def to_dict(self) -> dict:
        """Every parameter as nested tables (``dataclasses.asdict``); ``components`` (a list of
        tables, each with its ``kind`` and ``name``) only when there are any; each group of
        :data:`LATER_FIELDS` only when one of its fields differs from its default."""
        import dataclasses

        out = omit_unused_later_fields(self, dataclasses.asdict(self))
        if self.components:
            out["components"] = list(out["components"])
        else:
            out.pop("components")
        return out

    @property
    def bearing_aft_end_m(self) -> float:
        """Aft end of the stern bearing [m]."""
        sb = self.stern_bearing
        return self.shaft.length_m if sb.aft_end_m is None else sb.aft_end_m

    @property
    def bearing_centre_m(self) -> float:
        """Axial position of the stern bearing's mid-length [m]."""
        return self.bearing_aft_end_m - 0.5 * self.stern_bearing.length_m

    def segment_centres_m(self):
        """Axial centres of the contact segments [m] (equal lengths)."""
        sb = self.stern_bearing
        n = sb.n_segments
        start = self.bearing_aft_end_m - sb.length_m
        seg = sb.length_m / n
        return [start + (i + 0.5) * seg for i in range(n)]

    @property
    def segment_length_m(self) -> float:
        """Axial length of one contact segment [m]."""
        return self.stern_bearing.length_m / self.stern_bearing.n_segments

    @property
    def segment_stiffness_n_m(self) -> float:
        """Liner stiffness of one contact segment ``k = liner_stiffness_n_m2 * segment_length`` [N/m]
        (the coefficient of the plain contact law ``F = k d^p``; the onset smoothing of
        :mod:`rotorbearing.multibody.contact_law` is applied on top of it)."""
        return self.stern_bearing.liner_stiffness_n_m2 * self.segment_length_m

    @property
    def segment_area_m2(self) -> float:
        """Projected area of one contact segment ``segment_length * D`` [m^2]: its contact pressure is
        ``F_n / segment_area_m2``."""
        return self.segment_length_m * self.shaft.diameter_m

    @property
    def bearing_area_m2(self) -> float:
        """Projected area of the stern bearing ``L D`` [m^2] (0.608 m * 0.185 m): the specific bearing
        pressure is a load over it."""
        return self.stern_bearing.length_m * self.shaft.diameter_m

    def stave_modal(self):
        """(m [kg], k [N/m], c [N s/m]) of one modelled stave: one segment's, or the whole
        bearing's when ``stave.lumped``."""
        length = self.stern_bearing.length_m if self.stave.lumped else self.segment_length_m
        return self.stave.modal(length)

    @property
    def extra_load_n(self) -> float:
        """Extra radial load p D L [N] (22.5 kN at 0.2 MPa)."""
        return projected_bearing_load_n(self.load_case.bearing_pressure_pa, self.shaft.diameter_m,
                                        self.stern_bearing.length_m)


_SECTIONS = {
    "shaft": ShaftParams,
    "forward_support": SupportParams,
    "stern_bearing": SternBearingParams,
    "stave": StaveParams,
    "housing": HousingParams,
    "load_case": LoadCase,
    "operating": OperatingParams,
    "drive": DriveParams,
    "solver": MultibodySolverSettings,
}


def multibody_params_from_dict(data: dict, *, where: str = "multibody parameters", base=None):
    """Build :class:`MultibodyParams` from nested tables, overriding ``base`` (default: defaults).

    Tables: the sections of :data:`_SECTIONS`, ``friction_law``, ``friction_table``,
    ``components`` (a list of tables: ``[[components]]`` in TOML; an entry whose ``name`` is
    already an instance overrides its fields, else it adds an instance of its ``kind``), and
    tables keyed by an instance name (``{"tmd": {"mass_kg": 30.0}}``, the form of dotted
    overrides ``"tmd.mass_kg"``; with a ``kind`` it adds that instance). Unknown tables or
    keys raise ParameterError naming them and ``where``.
    """
    import dataclasses

    from rotorbearing.io import dataclass_from_dict

    base = MultibodyParams() if base is None else base
    allowed = set(_SECTIONS) | {"friction_law", "friction_table", "components"}
    names = {r.name for r in base.components}
    unknown = sorted(k for k in set(data) - allowed - names
                     if not (isinstance(data[k], dict) and "kind" in data[k]))
    if unknown:
        raise ParameterError(f"{where}: unknown table(s) {unknown}; allowed: {sorted(allowed | names)} "
                             "(or a new component: a table with a kind)")
    kwargs = {}
    for name, cls in _SECTIONS.items():
        if name not in data:
            continue
        table = data[name]
        if not isinstance(table, dict):
            raise ParameterError(f"{where}: [{name}] must be a table, got {type(table).__name__}")
        allowed_keys = {f.name for f in dataclasses.fields(cls)}
        bad = sorted(set(table) - allowed_keys)
        if bad:
            raise ParameterError(
                f"{where} [{name}]: unknown parameter(s) {bad}; allowed: {sorted(allowed_keys)}"
            )
        merged = {**dataclasses.asdict(getattr(base, name)), **table}
        kwargs[name] = dataclass_from_dict(cls, merged, where=f"{where} [{name}]")
    for key in ("friction_law", "friction_table"):
        if key in data:
            kwargs[key] = data[key]
    law = kwargs.get("friction_law")
    if isinstance(law, dict) and "kind" not in law and dataclasses.is_dataclass(base.friction_law):
        from rotorbearing.multibody.friction_law import merge_law_fields

        kwargs["friction_law"] = merge_law_fields(base.friction_law, law)  # a coefficient of the record
    entries = _component_entries(data, allowed, where)
    stern = [e for e in entries if e[0] == STERN_BEARING]
    entries = [e for e in entries if e[0] != STERN_BEARING]
    if stern:
        kwargs.update(_stern_bearing_fields(base, kwargs, stern))
    if entries:
        kwargs["components"] = _merge_components(base.components, entries)
    return dataclasses.replace(base, **kwargs)


#: The instance name of the stern bearing (its record is spread over the tables of :func:`_stern_bearing_fields`).
STERN_BEARING = "stern_bearing"


def _stern_bearing_fields(base, kwargs, entries):
    """The fields ``stern_bearing``, ``stave``, ``friction_law``, ``friction_table`` of the stern bearing after its
    ``[[components]]`` entries (``name = "stern_bearing"``, kind ``contact_bearing``) are applied, in order, over
    the tables already read (``kwargs``) and ``base``: the two spellings of the stern bearing give one record."""
    from rotorbearing.multibody.registry import record_from_table

    current = ContactBearingParams(name=STERN_BEARING,
                                   bearing=kwargs.get("stern_bearing", base.stern_bearing),
                                   stave=kwargs.get("stave", base.stave),
                                   friction_law=kwargs.get("friction_law", base.friction_law),
                                   friction_table=kwargs.get("friction_table", base.friction_table))
    for name, table, here in entries:
        current = record_from_table(table, where=here, current=current, name=name)
    return dict(stern_bearing=current.bearing, stave=current.stave, friction_law=current.friction_law,
                friction_table=current.friction_table)


def _component_entries(data, sections, where):
    """``[(name or None, table, where)]`` of the ``components`` list and the name-keyed tables."""
    out = []
    listed = data.get("components", [])
    if not isinstance(listed, (list, tuple)):
        raise ParameterError(f"{where}: components must be a list of tables ([[components]]), "
                             f"got {type(listed).__name__}")
    for i, table in enumerate(listed):
        name = table.get("name") if isinstance(table, dict) else None
        out.append((name, table, f"{where} [[components]] #{i}" + (f" ({name})" if name else "")))
    for key, table in data.items():
        if key not in sections:
            out.append((key, table, f"{where} [{key}]"))
    return out


def _merge_components(current, entries):
    """``current`` (a tuple of records) with ``entries`` applied in order (override by name, or add)."""
    from rotorbearing.multibody.registry import record_from_table

    records = list(current)
    for name, table, here in entries:
        index = next((i for i, r in enumerate(records) if name is not None and r.name == name), None)
        if index is None:
            records.append(record_from_table(table, where=here, name=name))
        else:
            records[index] = record_from_table(table, where=here, current=records[index], name=name)
    return tuple(records)


def load_multibody_params(*paths, base=None):
    """Read one or more TOML files (later files override earlier ones) into MultibodyParams."""
    from rotorbearing.io import read_toml

    params = MultibodyParams() if base is None else base
    for path in paths:
        params = multibody_params_from_dict(read_toml(path), where=str(path), base=params)
    return params


def read_load_case(path):
    """The :class:`LoadCase` of a load-case file: exactly one ``[load_case]`` table (e.g.
    ``rotorbearing.presets.load_case_path("0.2mpa")``); unknown keys raise ParameterError naming the file."""
    from rotorbearing.io import read_toml

    data = read_toml(path)
    if set(data) != {"load_case"}:
        raise ParameterError(f"{path}: a load-case file holds exactly one [load_case] table, got {sorted(data)}")
    return multibody_params_from_dict(data, where=str(path), base=MultibodyParams()).load_case
