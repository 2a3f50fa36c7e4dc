"""Sweep specifications: a TOML file naming a base model, fixed values and the swept ones.

Format (see ``docs/sweeps.md`` and ``models/sweeps/reduced_example.toml``)::

    base_model = "reduced"            # a key of rotorbearing.sweep.cases.BASE_MODELS
    name = "fig8-neighbourhood"       # optional; default: the file name
    description = "..."               # optional
    base_files = ["../stern_shaft.toml"]   # optional, multibody only (relative to this file)
    save_signals = false              # optional: case functions save their raw signals
    preset = "quick"                  # optional, multibody only: a preset of models/presets/ (its
                                      # parameters under [base], its analysis settings and replays)
    [[components]]                    # optional, multibody only: further component instances
    kind = "tuned_mass_damper"        # (as in a parameter file); their fields are then parameters
    name = "tmd"                      # of the sweep under their instance name ("tmd.mass_kg")
    position_m = 2.5
    mass_kg = 26.0
    stiffness_n_m = 5.0e5

    [base]                            # fixed values (override the model defaults)
    t_end_s = 50.0

    [grid]                            # cartesian product, first key varies slowest
    amplitude = [1.0, 10.0]
    omega_rad_s = [2.0, 10.0]

    [list]                            # zipped: equal lengths, one case per position
    speed_m_s = [0.5, 0.83]
    c0 = [0.40, 0.409]

Parameter names are those of the base model; multibody names are dotted
(``"operating.speed_rpm"``; a TOML sub-table ``[grid.operating]`` gives the same). With
both ``[grid]`` and ``[list]`` the zipped list is one more axis of the product, varying
fastest. Every record is validated by building the base model's parameter dataclasses
before anything runs; errors are :class:`~rotorbearing._validation.ParameterError` naming
the spec file and the entry.

Case ids are ``c<index>-<hash>``: the position in the expansion (so a sorted table is in
grid order) and 8 hex digits of a hash of the record's content (the base model, parameter
names, options and the ``repr`` of every value). Whether a cached result may be reused is
decided by the engine's fingerprint of the whole record, not by the id
(:mod:`rotorbearing.sweep.casefile`). Expansion and validation take linear time: about
50 microseconds per case (10^5 cases in a few seconds).
"""

from __future__ import annotations

import hashlib
import itertools
import json
from dataclasses import dataclass, field
from pathlib import Path

from rotorbearing._validation import ParameterError
from rotorbearing.io import read_toml, to_jsonable
from rotorbearing.sweep.cases import BASE_MODELS

__all__ = ["SweepSpec", "load_spec", "parse_spec", "TOP_LEVEL_KEYS"]

TOP_LEVEL_KEYS = ("base_model", "name", "description", "base_files", "save_signals", "preset", "components", "base",
                  "grid", "list")


def _fmt(v):
    return json.dumps(to_jsonable(v))


@dataclass(frozen=True)
class SweepSpec:
    """A parsed and validated sweep.

    Attributes
    ----------
    base_model : str
    name, description : str
    source : str
        Where the spec came from (file path or ``"<dict>"``).
    text : str
        The spec file's text ("" for a dict).
    fixed : dict
        Fixed values as given (flat names).
    grid, zipped : dict of str -> tuple
        Swept values as given (flat names), in file order.
    base_files : tuple of str
        Resolved base parameter files (multibody).
    save_signals : bool
    records : tuple of dict
        The validated records (see :mod:`rotorbearing.sweep.cases`).
    """

    base_model: str
    name: str
    description: str
    source: str
    text: str
    fixed: dict
    grid: dict
    zipped: dict
    base_files: tuple
    save_signals: bool
    records: tuple = field(repr=False)

    @property
    def swept_names(self) -> list:
        """Swept parameter names: grid axes in order, then the zipped ones."""
        return list(self.grid) + list(self.zipped)

    @property
    def n_cases(self) -> int:
        return len(self.records)

    @property
    def model(self):
        """The :class:`~rotorbearing.sweep.cases.BaseModel`."""
        return BASE_MODELS[self.base_model]


def _flatten_once(table, kind, where, prefix="", origins=None, out=None):
    """Dotted names -> values, refusing a name given twice (``"a.b" = ...`` and ``[kind.a] b = ...``)."""
    origins = {} if origins is None else origins
    out = {} if out is None else out
    for key, value in table.items():
        name = f"{prefix}{key}"
        here = f"[{kind}] {json.dumps(key)}" if not prefix else f"[{kind}.{prefix[:-1]}] {json.dumps(key)}"
        if isinstance(value, dict):
            _flatten_once(value, kind, where, name + ".", origins, out)
            continue
        if name in origins:
            raise ParameterError(
                f"{where}: parameter {name!r} is given twice in [{kind}]: as {origins[name]} and as {here}; "
                "give it once"
            )
        origins[name] = here
        out[name] = value
    return out


def _table(data, key, where):
    value = data.get(key, {})
    if not isinstance(value, dict):
        raise ParameterError(f"{where}: [{key}] must be a table, got {type(value).__name__}")
    return _flatten_once(value, key, where)


_PLAIN = (float, int, str, bool, type(None))


def _jsonable_flat(d: dict) -> dict:
    """:func:`to_jsonable` of a flat dict, with a fast path for plain scalar values."""
    return {k: (v if type(v) in _PLAIN and not (type(v) is float and v != v) else to_jsonable(v))
            for k, v in d.items()}


def _axes(table, kind, where):
    axes = {}
    for name, values in table.items():
        if not isinstance(values, list):
            raise ParameterError(
                f"{where}: {kind}.{name} must be a list of values, got {type(values).__name__} {values!r}"
            )
        if not values:
            raise ParameterError(f"{where}: {kind}.{name} is empty: the sweep would have no cases")
        axes[name] = tuple(values)
    return axes


def parse_spec(data: dict, *, where: str = "<dict>", root_dir=None, text: str = "", default_name="sweep"):
    """Validate a spec given as a dict (the parsed TOML) and expand it into records.

    Parameters
    ----------
    data : dict
        Top-level keys :data:`TOP_LEVEL_KEYS` only.
    where : str
        Name used in error messages (the file).
    root_dir : path-like or None
        Folder that relative ``base_files`` are resolved against (default: cwd).
    text : str
        Original text, kept for the spec copy in the output folder.
    default_name : str
        Name when the spec gives none.

    Returns
    -------
    SweepSpec

    Raises
    ------
    ParameterError
        Unknown top-level key or base model, unknown parameter, a parameter given twice,
        an empty grid or list entry, zipped lists of unequal length, no swept parameter,
        or a record whose parameters do not validate (the message names the case, its
        swept values and their positions).
    """
    base_model, model, name, description, save_signals, resolved, context = _spec_header(
        data, where, root_dir, default_name)
    fixed = _table(data, "base", where)
    grid = _axes(_table(data, "grid", where), "grid", where)
    zipped = _axes(_table(data, "list", where), "list", where)
    if not grid and not zipped:
        raise ParameterError(f"{where}: the sweep needs a non-empty [grid] or [list] table")
    _check_parameter_tables(where, base_model, model.parameter_names(context), fixed, grid, zipped)
    fixed, case_options = _with_preset(data, base_model, where, fixed, grid, zipped)
    options = {"save_signals": save_signals}
    if case_options is not None:
        options["case"] = case_options
    records = _expand_records(model, base_model, where, context, fixed, grid, _combinations(grid, zipped), options)
    return SweepSpec(base_model=base_model, name=name, description=description, source=where, text=text,
                     fixed=fixed, grid=grid, zipped=zipped, base_files=resolved, save_signals=save_signals,
                     records=tuple(records))


def _spec_header(data, where, root_dir, default_name):
    """The spec's checked top-level entries: base model (name and entry of :data:`BASE_MODELS`), name,
    description, save_signals, the resolved base files and the model's context built from them."""
    if not isinstance(data, dict):
        raise ParameterError(f"{where}: a sweep spec must be a table, got {type(data).__name__}")
    unknown = sorted(set(data) - set(TOP_LEVEL_KEYS))
    if unknown:
        raise ParameterError(f"{where}: unknown top-level key(s) {unknown}; allowed: {list(TOP_LEVEL_KEYS)}")
    if "base_model" not in data:
        raise ParameterError(f"{where}: missing base_model (one of {sorted(BASE_MODELS)})")
    base_model = data["base_model"]
    if base_model not in BASE_MODELS:
        raise ParameterError(f"{where}: base_model = {base_model!r} is not one of {sorted(BASE_MODELS)}")
    model = BASE_MODELS[base_model]
    name = data.get("name", default_name)
    description = data.get("description", "")
    for key, val in (("name", name), ("description", description)):
        if not isinstance(val, str):
            raise ParameterError(f"{where}: {key} must be a string, got {val!r}")
    if not name or any(c in name for c in "/\\:") or name.startswith("."):
        raise ParameterError(f"{where}: name = {name!r} must be a non-empty file-name-safe string")
    save_signals = data.get("save_signals", False)
    if not isinstance(save_signals, bool):
        raise ParameterError(f"{where}: save_signals must be true or false, got {save_signals!r}")
    base_files = data.get("base_files", [])
    if not isinstance(base_files, list) or not all(isinstance(f, str) for f in base_files):
        raise ParameterError(f"{where}: base_files must be a list of file names, got {base_files!r}")
    root = Path.cwd() if root_dir is None else Path(root_dir)
    resolved = tuple(str((root / f).resolve()) for f in base_files)
    try:
        context = model.make_context([Path(f) for f in resolved])
    except ParameterError as exc:
        raise ParameterError(f"{where}: base_files: {exc}") from None
    context = _with_components(data, base_model, context, where)
    return base_model, model, name, description, save_signals, resolved, context


def _check_parameter_tables(where, base_model, allowed, fixed, grid, zipped):
    """Every [base], [grid] and [list] name is a parameter of the model, given once; zipped lists match."""
    for kind, table in (("base", fixed), ("grid", grid), ("list", zipped)):
        for pname in table:
            if pname not in allowed:
                raise ParameterError(
                    f"{where}: {kind}.{pname}: unknown parameter of base model {base_model!r}; "
                    f"allowed: {sorted(allowed)}"
                )
    for a_kind, a_tab, b_kind, b_tab in (("base", fixed, "grid", grid), ("base", fixed, "list", zipped),
                                         ("grid", grid, "list", zipped)):
        both = sorted(set(a_tab) & set(b_tab))
        if both:
            raise ParameterError(f"{where}: parameter(s) {both} given in both [{a_kind}] and [{b_kind}]")
    lengths = {k: len(v) for k, v in zipped.items()}
    if len(set(lengths.values())) > 1:
        raise ParameterError(f"{where}: [list] entries have unequal lengths {lengths}; zipped lists must match")


def _combinations(grid, zipped):
    """The cases' ``(name, position, value)`` entries: the product over grid axes (first slowest),
    the zipped block as the last (fastest) axis."""
    axes = [[(name, i, v) for i, v in enumerate(values)] for name, values in grid.items()]
    if zipped:
        n_zip = len(next(iter(zipped.values())))
        axes.append([tuple((name, i, values[i]) for name, values in zipped.items()) for i in range(n_zip)])
    combos = []
    for combo in itertools.product(*axes):
        entries = []
        for item in combo:
            entries.extend(item if isinstance(item[0], tuple) else [item])
        combos.append(entries)
    return combos


def _expand_records(model, base_model, where, context, fixed, grid, combos, options):
    """One validated record per combination, with a stable case id (index and a digest of the parameters)."""
    width = max(4, len(str(len(combos) - 1)))
    records, seen = [], {}
    key_text = names = None
    for index, entries in enumerate(combos):
        swept = {name: v for name, _, v in entries}
        try:
            params = model.validate({**fixed, **swept}, where=f"{where}: case {index}", context=context)
        except ParameterError as exc:
            label = ", ".join(f"{name}={_fmt(v)}" for name, _, v in entries)
            origin = ", ".join(f"{'grid' if name in grid else 'list'}.{name}[{i}]" for name, i, _ in entries)
            msg = str(exc)
            prefix = f"{where}: case {index}"
            msg = msg[len(prefix):].lstrip(":") if msg.startswith(prefix) else " " + msg
            raise ParameterError(f"{prefix} ({label}):{msg} [entries {origin}]") from None
        params = _jsonable_flat(params)
        if key_text is None:
            names = tuple(params)
            key_text = json.dumps({"base_model": base_model, "names": names, "options": options}, sort_keys=True)
        if tuple(params) == names:  # the usual case: the same names in the same order in every record
            blob = key_text + repr(tuple(params.values()))
        else:  # pragma: no cover - a validator that returns other names for some records
            blob = json.dumps({"base_model": base_model, "params": params, "options": options}, sort_keys=True)
        if blob in seen:
            label = ", ".join(f"{name}={_fmt(v)}" for name, _, v in entries)
            raise ParameterError(
                f"{where}: case {index} ({label}) repeats case {seen[blob]}: every case must be distinct"
            )
        seen[blob] = index
        digest = hashlib.sha1(blob.encode()).hexdigest()[:8]
        records.append({
            "case_id": f"c{index:0{width}d}-{digest}",
            "base_model": base_model,
            "index": index,
            "params": params,
            "swept": _jsonable_flat(swept),
            "options": dict(options),
        })
    return records


def _with_components(data, base_model, context, where):
    """The base parameters with the spec's ``[[components]]`` added (multibody only)."""
    if "components" not in data:
        return context
    if base_model != "multibody":
        raise ParameterError(f"{where}: components: component instances are for base_model = 'multibody'")
    from rotorbearing.multibody.params import MultibodyParams, multibody_params_from_dict

    return multibody_params_from_dict({"components": data["components"]}, where=where,
                                      base=MultibodyParams() if context is None else context)


def _with_preset(data, base_model, where, fixed, grid, zipped):
    """``(fixed values, options.case)`` of a spec: its preset's, or the default settings'.

    The preset's parameters (``models/presets/<name>.toml``) go under ``[base]``: the spec's own
    ``[base]``, ``[grid]`` and ``[list]`` values win. ``options.case`` carries the preset's name,
    analysis settings and replays into every record (so into the fingerprint and the case files),
    where :func:`rotorbearing.sweep.cases.multibody_spec` reads them. A multibody spec without a
    preset stores the default analysis settings and no replays the same way (``preset`` None), so
    that a record says how it was judged and a change of those defaults is a new case; a reduced
    spec has no case options (``(fixed, None)``).
    """
    import dataclasses

    from rotorbearing.analysis.settings import AnalysisSettings
    from rotorbearing.case import ReplaySettings, read_case_preset
    from rotorbearing.sweep.cases import flatten

    if "preset" not in data:
        if base_model != "multibody":
            return fixed, None
        return fixed, {"preset": None, "analysis": AnalysisSettings().to_dict(),
                       "replay": dataclasses.asdict(ReplaySettings(enabled=False))}
    name = data["preset"]
    if base_model != "multibody":
        raise ParameterError(f"{where}: preset = {name!r}: presets are for base_model = 'multibody'")
    if not isinstance(name, str):
        raise ParameterError(f"{where}: preset must be a name, got {name!r}")
    try:
        preset = read_case_preset(name)
    except ParameterError as exc:
        raise ParameterError(f"{where}: {exc}") from None
    swept = set(grid) | set(zipped)
    merged = {k: v for k, v in flatten(preset.params_table()).items() if k not in swept}
    merged.update(fixed)
    return merged, {"preset": name, "analysis": preset.analysis.to_dict(), "replay": dataclasses.asdict(preset.replay)}


def load_spec(path) -> SweepSpec:
    """Read and validate a sweep spec file (see the module docstring for the format)."""
    path = Path(path)
    data = read_toml(path)
    text = path.read_text(encoding="utf-8")
    return parse_spec(data, where=str(path), root_dir=path.parent, text=text, default_name=path.stem)
