"""The registry of component kinds: ``kind`` -> (parameter record, component class).

The model is a list of component instances (ROSS's ``Rotor(..., bearing_elements=[...])``,
PyBaMM's options that pick a class of one family): the parameter record
(:class:`rotorbearing.multibody.params.MultibodyParams`) holds the shaft, the supports, the
drive and the list :meth:`~rotorbearing.multibody.params.MultibodyParams.component_records`,
whose first entry is the stern bearing (declared by the ``[stern_bearing]``, ``[stave]`` and
``[housing]`` tables) and whose further entries are the ``[[components]]`` of the TOML
files. Every entry is a frozen record with ``kind``, ``name`` and its station; :data:`KINDS`
maps its ``kind`` to the record class and to the component class that builds it
(:mod:`rotorbearing.multibody.component` has the protocol). Build, static solve, modes,
Campbell diagram and time simulation iterate that one list
(:func:`rotorbearing.multibody.build.model_components`).

Kinds registered here:

================== ======================================= ==============================================
kind               record                                  component
================== ======================================= ==============================================
contact_bearing    :class:`~.params_bearing.ContactBearingParams` :class:`~.bearing.SternBearing` (or, for the
                                                           stern bearing with ``model = "linear"``,
                                                           :class:`~.linear_bearing.LinearBearing`)
tuned_mass_damper  :class:`~.tmd.TunedMassDamperParams`    :class:`~.tmd.TunedMassDamper`
================== ======================================= ==============================================

A new kind is one module with its record (``kind``, ``name``, its station, ``check_in(params)``
for the checks against the whole model) and its component class (``from_record(record, params,
*, law, friction)``), and one :func:`register_kind` call.

The fixed parts whose variants are different components are families of classes picked by an
option (PyBaMM's options), registered under their role: the drive (``role = "drive"``:
``drive.model`` names it, ``"imposed"`` or ``"train"``; :func:`drive_component`), the support set
(``role = "supports"``: ``forward_support.arrangement``, ``"service"``, ``"pinned-pinned"`` or
``"free-free"``; :func:`supports_component`) and the stern bearing's bore mount (``role =
"housing"``: ``housing.kind``, ``"bearing_housing"`` when ``housing.enabled``, else
``"fixed_bore"``, which adds no component; :func:`housing_components`). No build step branches
on those options outside these look-ups (the closed-form references of the modes are picked by
the arrangement name: they are validation formulas, not parts of the model). ``solver.stave_coupling`` and ``stave.lumped`` /
``stave.held`` are not kinds: they are a solver setting and options of one bearing's stave
set, resolved inside the bearing's build (their docstrings say why).

Shaft kinds plug in the same way, under ``role = "shaft"``: the shaft slot of the record is built
by :func:`shaft_component` from the kind registered as :data:`DEFAULT_SHAFT_KIND` (the rigid-body chain of :mod:`rotorbearing.multibody.shaft`). A finite-element shaft becomes
``register_kind("fe_shaft", FEShaftParams, load_fe_shaft_class, role="shaft")`` plus a ``kind``
key in ``[shaft]`` that picks it; its component must give the handle the other components use
(``body_numbers``, ``node_numbers``, ``x_nodes_m``, ``ground_object``, ``element_length_m`` of
:class:`~rotorbearing.multibody.shaft.ShaftSystem`, and markers at a station through
:func:`~rotorbearing.multibody.shaft.shaft_marker_at`).

The finite-element shaft is registered so, as ``"fe"`` (:mod:`rotorbearing.multibody.fe_shaft`):
``[shaft] kind = "fe"`` picks it. A shaft kind whose nodes are not rigid bodies replaces the
fixed parts that attach to bodies (supports, drive, loads) by its own through
``fixed_parts(parts)``, and gives the bearings their segment nodes and kernel through the
handle's ``bearing_layout`` (:func:`rotorbearing.multibody.bearing_build.add_stern_bearing`).

Component classes are imported when a model is built (the loader), so that reading and
validating parameters does not import Exudyn or compile kernels.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Callable

from rotorbearing._validation import ParameterError
from rotorbearing.multibody.params_bearing import ContactBearingParams
from rotorbearing.multibody.tmd import TunedMassDamperParams

__all__ = ["ComponentKind", "KINDS", "DEFAULT_SHAFT_KIND", "register_kind", "kind_of", "component_class",
           "shaft_component", "drive_component", "supports_component", "housing_components", "record_from_table",
           "RESERVED_NAMES", "ROLES"]


@dataclass(frozen=True)
class ComponentKind:
    """One registered kind.

    Attributes
    ----------
    kind : str
    record : type
        Its frozen parameter record (fields ``name`` and ``kind`` among them).
    load_class : callable
        ``load_class() -> type``: the component class (imported when called).
    role : str
        ``"component"`` (an entry of the component list), ``"shaft"``, ``"drive"``,
        ``"supports"`` (a support set) or ``"housing"`` (the stern bearing's bore mount).
    """

    kind: str
    record: type
    load_class: Callable
    role: str = "component"


#: kind -> ComponentKind.
KINDS: dict = {}

#: Names an instance may not take: the parameter tables and the fixed parts of the model.
RESERVED_NAMES = ("shaft", "forward_support", "supports", "stave", "housing", "load_case", "operating", "drive",
                  "solver", "loads", "friction_law", "friction_table", "components")


#: Roles of a kind: an entry of the component list, the shaft, the drive, the support set, the bore mount.
ROLES = ("component", "shaft", "drive", "supports", "housing")


def register_kind(kind, record, load_class, *, role="component"):
    """Register (or replace) a kind; returns its :class:`ComponentKind`."""
    if role not in ROLES:
        raise ParameterError(f"register_kind: role = {role!r} is not one of {list(ROLES)}")
    entry = ComponentKind(kind=str(kind), record=record, load_class=load_class, role=role)
    KINDS[entry.kind] = entry
    return entry


def kind_of(kind, *, where="components", role="component") -> ComponentKind:
    """The registered kind ``kind`` of role ``role``, else ParameterError listing the kinds."""
    entry = KINDS.get(kind)
    if entry is None or entry.role != role:
        allowed = sorted(k for k, e in KINDS.items() if e.role == role)
        raise ParameterError(f"{where}: kind = {kind!r} is not a registered {role} kind; allowed: {allowed}")
    return entry


def component_class(record):
    """The component class that builds ``record`` (imported now)."""
    return kind_of(record.kind, where=record.name).load_class()


def _contact_bearing():
    from rotorbearing.multibody.bearing_object import SternBearing

    return SternBearing


def _tuned_mass_damper():
    from rotorbearing.multibody.tmd import TunedMassDamper

    return TunedMassDamper


def _rigid_body_chain():
    from rotorbearing.multibody.shaft import ShaftChain

    return ShaftChain


def _fe_shaft():
    from rotorbearing.multibody.fe_shaft import FeShaft

    return FeShaft


def _supports(arrangement):
    def load():
        from rotorbearing.multibody import supports

        return {c.arrangement: c for c in (supports.ServiceSupports, supports.PinnedPinnedSupports,
                                           supports.FreeFreeSupports)}[arrangement]

    return load


def _bearing_housing():
    from rotorbearing.multibody.housing import BearingHousing

    return BearingHousing


def _no_housing():
    return None


def _imposed_drive():
    from rotorbearing.multibody.drive import ImposedSpeedDrive

    return ImposedSpeedDrive


def _drive_train():
    from rotorbearing.multibody.drive_train import DriveTrain

    return DriveTrain


#: The shaft kind the model is built with unless ``shaft.kind`` says otherwise.
DEFAULT_SHAFT_KIND = "rigid_body_chain"

register_kind("contact_bearing", ContactBearingParams, _contact_bearing)
register_kind("tuned_mass_damper", TunedMassDamperParams, _tuned_mass_damper)
register_kind(DEFAULT_SHAFT_KIND, type(None), _rigid_body_chain, role="shaft")
register_kind("fe", type(None), _fe_shaft, role="shaft")
# drive kinds: the record is DriveParams, its ``model`` field the kind
register_kind("imposed", type(None), _imposed_drive, role="drive")
register_kind("train", type(None), _drive_train, role="drive")
# support sets: ``forward_support.arrangement`` is the kind
for _arrangement in ("service", "pinned-pinned", "free-free"):
    register_kind(_arrangement, type(None), _supports(_arrangement), role="supports")
# bore mounts: ``housing.kind`` (from ``housing.enabled``) is the kind; "fixed_bore" adds no component
register_kind("bearing_housing", type(None), _bearing_housing, role="housing")
register_kind("fixed_bore", type(None), _no_housing, role="housing")


def shaft_component(params, *, n_elements=None, omega0_rad_s=0.0):
    """The shaft component of ``params``: the kind ``params.shaft.kind`` (default :data:`DEFAULT_SHAFT_KIND`)."""
    cls = kind_of(getattr(params.shaft, "kind", DEFAULT_SHAFT_KIND), where="shaft.kind", role="shaft").load_class()
    return cls(params, n_elements, omega0_rad_s)


def supports_component(params, arrangement=None):
    """The support set of ``params`` (the kind ``forward_support.arrangement``) or, given, of
    ``arrangement`` (the validation supports of the modes): a
    :class:`~rotorbearing.multibody.supports.Supports` subclass instance."""
    from rotorbearing.multibody.shaft import check_supports

    name = check_supports(params.forward_support.arrangement if arrangement is None else arrangement)
    return kind_of(name, where="forward_support.arrangement", role="supports").load_class()(params)


def housing_components(params):
    """The bore mount of the stern bearing as a tuple of components: the kind ``params.housing.kind``
    (``"bearing_housing"``: :class:`~rotorbearing.multibody.housing.BearingHousing`, when
    ``housing.enabled``; ``"fixed_bore"``: none, the bore is fixed to ground)."""
    cls = kind_of(params.housing.kind, where="housing.enabled", role="housing").load_class()
    return () if cls is None else (cls(params),)


def drive_component(params, speed_profile=None):
    """The drive of ``params``: the class of the drive kind ``params.drive.model`` (``"imposed"``:
    :class:`~rotorbearing.multibody.drive.ImposedSpeedDrive`; ``"train"``:
    :class:`~rotorbearing.multibody.drive_train.DriveTrain`)."""
    cls = kind_of(params.drive.model, where="drive.model", role="drive").load_class()
    return cls(params, speed_profile)


def _with_nested(protos, table, where):
    """``table`` with every nested record table (a contact bearing's ``bearing``, ``stave``, a law's
    coefficients) merged into its record of ``protos`` (field -> current record)."""
    from rotorbearing.io import dataclass_from_dict

    out = dict(table)
    for key, sub in protos.items():
        if dataclasses.is_dataclass(sub) and isinstance(out.get(key), dict):
            names = {g.name for g in dataclasses.fields(sub)}
            bad = sorted(set(out[key]) - names)
            if bad:
                raise ParameterError(f"{where}.{key}: unknown parameter(s) {bad}; allowed: {sorted(names)}")
            out[key] = dataclass_from_dict(type(sub), {**dataclasses.asdict(sub), **out[key]}, where=f"{where}.{key}")
    return out


def _build(cls, values, where):
    from rotorbearing.io import dataclass_from_dict

    try:
        return dataclass_from_dict(cls, values, where=where)
    except ParameterError as exc:
        message = str(exc)
        raise ParameterError(message if message.startswith(where) else f"{where}: {message}") from None


def record_from_table(table, *, where, current=None, name=None):
    """A component record from a table (a ``[[components]]`` entry or a name-keyed override).

    Parameters
    ----------
    table : dict
        Its fields; ``kind`` is required for a new instance and, when given for an existing
        one, must be its kind. Nested records (a contact bearing's ``bearing`` and ``stave``)
        are tables of their fields.
    where : str
        Context of error messages.
    current : record or None
        The instance of that name already in the model (its fields are the defaults).
    name : str or None
        The instance name (default: ``table["name"]``, else the record's default).
    """
    if not isinstance(table, dict):
        raise ParameterError(f"{where}: a component must be a table, got {type(table).__name__}")
    table = dict(table)
    if name is not None:
        if table.get("name", name) != name:
            raise ParameterError(f"{where}: name = {table['name']!r} differs from the table's name {name!r}")
        table["name"] = name
    if current is not None:
        if table.get("kind", current.kind) != current.kind:
            raise ParameterError(f"{where}: kind = {table['kind']!r}, but {current.name!r} is a {current.kind!r}; "
                                 "an instance keeps its kind")
        fields = {f.name: getattr(current, f.name) for f in dataclasses.fields(current)}
        return _build(type(current), {**fields, **_with_nested(fields, table, where)}, where)
    if "kind" not in table:
        allowed = sorted(k for k, e in KINDS.items() if e.role == "component")
        raise ParameterError(f"{where}: a new component needs a kind (one of {allowed})")
    entry = kind_of(table["kind"], where=where)
    protos = {f.name: f.default_factory() for f in dataclasses.fields(entry.record)
              if f.default_factory is not dataclasses.MISSING}
    return _build(entry.record, _with_nested(protos, table, where), where)
