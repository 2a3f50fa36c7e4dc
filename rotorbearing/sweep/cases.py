"""Base models of parameter sweeps: parameter validation and the case functions.

:data:`BASE_MODELS` maps a base-model name to a :class:`BaseModel`: its case function
(a top-level, importable ``case_fn(record, case_dir) -> dict`` for
:func:`rotorbearing.sweep.engine.run_cases`), its parameter validator, and the units
of its parameters and results. A new base model plugs in with
:func:`register_base_model`.

* ``"reduced"`` -- the reduced 1-DOF model (paper eq 10, generalised):
  :class:`ReducedSweepParams`, :func:`reduced_case`.
* ``"multibody"`` -- the Exudyn model: parameters are the dotted field names of
  :class:`rotorbearing.multibody.params.MultibodyParams` (``"operating.speed_rpm"``),
  validated with :func:`~rotorbearing.multibody.params.multibody_params_from_dict`;
  :func:`multibody_case` imports :mod:`rotorbearing.multibody.simulate` only when it runs.

A record (built by :mod:`rotorbearing.sweep.spec`) is plain data::

    {"case_id": "c0003-1a2b3c4d", "base_model": "reduced", "index": 3,
     "params": {...every parameter...}, "swept": {...the swept ones...},
     "options": {"save_signals": false}}
"""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path

from rotorbearing._validation import check_choice
from rotorbearing.io import dataclass_from_dict
from rotorbearing.sweep.base_model import BASE_MODELS, BaseModel, flatten, register_base_model, unflatten
from rotorbearing.sweep.reduced_cases import ReducedSweepParams, reduced_case

__all__ = [
    "BaseModel",
    "BASE_MODELS",
    "register_base_model",
    "ReducedSweepParams",
    "reduced_case",
    "multibody_case",
    "multibody_spec",
    "flatten",
    "unflatten",
    "multibody_unit",
]


# --------------------------------------------------------------------------
# Multibody model
# --------------------------------------------------------------------------

_SUFFIX_UNITS = (
    ("_kg_m3", "kg/m^3"), ("_kg_m", "kg m"), ("_n_s_m", "N s/m"), ("_n_m2", "N/m^2"), ("_n_m", "N/m"),
    ("_mm_s", "mm/s"), ("_m_s", "m/s"), ("_rad_s", "rad/s"), ("_rpm", "rpm"), ("_pa", "Pa"), ("_hz", "Hz"), ("_kg", "kg"),
    ("_rad", "rad"), ("_ratio_s", "s"), ("_m", "m"), ("_s", "s"),
)

_MULTIBODY_RESULTS = {
    "status": "-", "message": "-", "fiv_present": "-", "regime": "-",
    "band_peak": "m/s^2", "band_peak_hz": "Hz", "reference_band_peak": "m/s^2",
    "stave_amplitude_m": "m", "stave_dominant_hz": "Hz", "linear_damping_n_s_m": "N s/m",
    "normal_force_total_mean": "N", "segment_force_mean": "N", "orbit_amplitude_y_m": "m",
    "orbit_amplitude_z_m": "m", "detected": "-", "detection_prominence_db": "dB", "detection_signal": "-",
}


def multibody_unit(name: str) -> str:
    """Unit of a dotted multibody parameter from its name suffix (``"..._rpm"`` -> ``"rpm"``)."""
    leaf = name.rsplit(".", 1)[-1]
    for suffix, unit in _SUFFIX_UNITS:
        if leaf.endswith(suffix):
            return unit
    return "1" if leaf in ("damping_ratio", "n_segments", "n_elements", "poisson_ratio", "liner_exponent",
                           "spectral_radius", "newton_rel_tol") else "-"


def _multibody_context(base_files):
    from rotorbearing.multibody.params import load_multibody_params

    return load_multibody_params(*base_files) if base_files else None


def _multibody_names(context=None):
    from rotorbearing.multibody.params import MultibodyParams

    return set(_flat_params(MultibodyParams() if context is None else context))


def friction_law_names():
    """Allowed values of ``friction_law``: :func:`rotorbearing.friction.fit.friction_law_choices`."""
    from rotorbearing.friction.fit import friction_law_choices

    return friction_law_choices()


def _flat_params(params):
    """Dotted names -> values of MultibodyParams, without deep copies (sections are flat dataclasses);
    the further component instances as ``<name>.<field>`` (``kind`` and ``name`` included)."""
    out = {}
    for f in dataclasses.fields(params):
        value = getattr(params, f.name)
        if f.name == "components":
            for rec in value:
                out.update(flatten(dataclasses.asdict(rec), f"{rec.name}."))
        elif dataclasses.is_dataclass(value):
            for g in dataclasses.fields(value):
                v = getattr(value, g.name)
                out[f"{f.name}.{g.name}"] = list(v) if isinstance(v, tuple) else v
        else:
            out[f.name] = value
    return out


#: Validated sections of the most recent base parameters: a sweep of 10^5 cases has only as many
#: distinct sections as values per axis, so each is built (and checked) once.
_SECTION_CACHE: dict = {"base": None, "flat": None, "sections": {}}


def _section_key(table):
    try:
        return tuple(sorted(table.items()))
    except TypeError:  # unhashable values (lists)
        return json.dumps(table, sort_keys=True, default=repr)


def _build_sections(nested, where, base):
    """``{section: (object, flat dict)}`` for the overridden sections, or None for anything unusual
    (unknown section or key, a non-table), which :func:`multibody_params_from_dict` then reports.

    The same steps as ``multibody_params_from_dict`` (defaults of ``base``'s section merged with
    the overrides, built with ``dataclass_from_dict``), memoised per section.
    """
    cache = _SECTION_CACHE
    if cache["base"] is not base:
        cache.update(base=base, flat=_flat_params(base), sections={})
    out = {}
    for name, table in nested.items():
        if name in ("friction_law", "friction_table"):
            if isinstance(table, dict):  # a law record's coefficients: the full path
                return None
            continue
        section = getattr(base, name, None)
        if not isinstance(table, dict) or not dataclasses.is_dataclass(section):
            return None
        names = {f.name for f in dataclasses.fields(section)}
        if not set(table) <= names:
            return None
        key = (name, _section_key(table))
        hit = cache["sections"].get(key)
        if hit is None:
            merged = {n: getattr(section, n) for n in names}
            merged.update(table)
            obj = dataclass_from_dict(type(section), merged, where=f"{where} [{name}]")
            hit = (obj, {f"{name}.{n}": (list(v) if isinstance(v, tuple) else v)
                         for n, v in ((n, getattr(obj, n)) for n in names)})
            cache["sections"][key] = hit
        out[name] = hit
    return out


def _multibody_validate(overrides, *, where, context=None):
    """Every dotted parameter after ``overrides``; named choices (``friction_law``) are checked
    here, when the spec is expanded, not in the worker."""
    from rotorbearing.multibody.params import MultibodyParams, multibody_params_from_dict

    base = context if context is not None else _default_multibody(MultibodyParams)
    nested = unflatten(overrides)
    sections = _build_sections(nested, where, base)
    if sections is None:
        params = multibody_params_from_dict(nested, where=where, base=base)
        flat = _flat_params(params)
    else:
        kwargs = {name: obj for name, (obj, _) in sections.items()}
        for key in ("friction_law", "friction_table"):
            if key in nested:
                kwargs[key] = nested[key]
        params = dataclasses.replace(base, **kwargs)  # cross-section checks of MultibodyParams
        flat = dict(_SECTION_CACHE["flat"])
        for _, part in sections.values():
            flat.update(part)
        if isinstance(params.friction_law, str):  # a law record is flattened with the base's sections
            flat["friction_law"] = params.friction_law
        flat["friction_table"] = params.friction_table
    if isinstance(params.friction_law, str):
        check_choice("friction_law", params.friction_law, friction_law_names())
    return _omit_unused_later_fields(flat)


def _omit_unused_later_fields(flat):
    """``flat`` without each group of :data:`~rotorbearing.multibody.params.LATER_FIELDS` whose
    fields all keep their defaults (as :meth:`MultibodyParams.to_dict` writes them), so that the
    records and case ids of sweeps that do not use a field added later stay those written before;
    a worker rebuilding the record fills them with the same defaults."""
    from rotorbearing.multibody.params import unused_later_fields

    for section, name in unused_later_fields(lambda sec, n: flat[f"{sec}.{n}"]):
        del flat[f"{section}.{name}"]
    return flat


_DEFAULT_MULTIBODY: list = []


def _default_multibody(cls):
    if not _DEFAULT_MULTIBODY:
        _DEFAULT_MULTIBODY.append(cls())
    return _DEFAULT_MULTIBODY[0]


def multibody_spec(record):
    """The :class:`~rotorbearing.case.CaseSpec` of a multibody sweep record.

    Its parameters are the record's; its analysis settings, replays and preset are those of the
    spec's preset (``options.case``, written by :func:`rotorbearing.sweep.spec.parse_spec` when
    the sweep names a ``preset``), else the defaults with the replays only when
    ``options.replay`` is set.
    """
    from rotorbearing.analysis.settings import AnalysisSettings
    from rotorbearing.case import CaseSpec, ReplaySettings
    from rotorbearing.multibody.params import multibody_params_from_dict

    where = f"case {record.get('case_id')}"
    params = multibody_params_from_dict(unflatten(dict(record["params"])), where=where)
    options = record.get("options", {})
    case = options.get("case")
    if case is None:
        return CaseSpec(params=params, replay=ReplaySettings(enabled=bool(options.get("replay", False))))
    return CaseSpec(params=params, analysis=AnalysisSettings.from_dict(case.get("analysis", {}), where=where),
                    replay=dataclass_from_dict(ReplaySettings, case.get("replay", {}), where=f"{where} [replay]"),
                    preset=case.get("preset"))


def multibody_case(record, case_dir):
    """Run one multibody case: its spec (:func:`multibody_spec`) through :func:`rotorbearing.case.run_case`.

    The same FIV judgement as the load comparison: the Exudyn run, its constant-friction
    reference, the friction-band peak of the stave under the most loaded segment and the
    presence rule, the detection rule on the measured signal; the reduced replays as the spec
    says. The simulator is imported when the case runs, so that sweeps can be specified and
    validated without it. Writes ``case_dir/signals.npz``; returns the flat scalars listed in
    ``_MULTIBODY_RESULTS``.

    Raises
    ------
    RuntimeError
        When the simulation status is "failed".
    """
    from rotorbearing.case import run_case

    result = run_case(multibody_spec(record))
    result.save_signals(Path(case_dir))
    s = result.summary
    if s.status == "failed" or s.reference_status == "failed":
        raise RuntimeError(f"multibody simulation failed: {s.message}")
    out = {
        "status": s.status, "message": s.message, "fiv_present": s.fiv_present,
        "regime": s.regime.regime if s.regime else None,
        "band_peak": s.band_peak_m_s2, "band_peak_hz": s.band_peak_hz,
        "reference_band_peak": s.reference_band_peak_m_s2,
        "stave_amplitude_m": s.stave_amplitude_m, "stave_dominant_hz": s.stave_dominant_hz,
        "linear_damping_n_s_m": s.linear_damping_n_s_m,
        "normal_force_total_mean": s.normal_force_total.mean_n if s.normal_force_total else None,
        "segment_force_mean": s.normal_force_segment.mean_n if s.normal_force_segment else None,
        "orbit_amplitude_y_m": s.orbit_amplitude_y_m, "orbit_amplitude_z_m": s.orbit_amplitude_z_m,
        # the experimenter's verdict: the detection rule on the measured signal (housing or stave)
        "detected": s.detected, "detection_prominence_db": s.detection_prominence_db,
        "detection_signal": s.detection_signal,
    }
    # the metrics of a run that did not succeed are absent (not null), as in earlier case files
    always = ("status", "message", "fiv_present", "regime", "normal_force_total_mean", "segment_force_mean")
    return {k: v for k, v in out.items() if v is not None or k in always}


def _multibody_output_bytes(record) -> float:
    """Estimated output of one multibody case [bytes] (the sweep engine's free-space check)."""
    from rotorbearing.fiv.case import case_output_bytes

    p = record["params"]
    return case_output_bytes(p.get("operating.record_s", 0.2), p.get("operating.sample_rate_hz", 20000.0))


multibody_case.output_bytes = _multibody_output_bytes


register_base_model(BaseModel(
    name="multibody", case_fn=multibody_case, validate=_multibody_validate, parameter_names=_multibody_names,
    make_context=_multibody_context, unit=multibody_unit, result_units=dict(_MULTIBODY_RESULTS),
))
