"""The calibrated parameter set as data: ``models/calibration.toml``, and the ``calibration`` entry of a summary.

The record names the preset that carries the set into the multibody model
(``models/presets/<preset>.toml``, selected by ``CaseSpec.from_preset(<preset>, ...)``), and for each
identified parameter its value, the range consistent with the data and its source; then the Table 1
residuals of the stave level (:func:`rotorbearing.calibration.joint.bearing_mean`) and of the
multibody model (``mu_b`` measured by ``scenarios/calibration_multibody.py``), with how they were
measured. :func:`load_calibration` validates it (unknown keys are an error);
:func:`calibration_summary` gives the plain dict that a summary.json stores.
"""

from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass

from rotorbearing._validation import ParameterError
from rotorbearing.calibration.inverse import PARAMETER_NAMES
from rotorbearing.presets import model_path

__all__ = ["CALIBRATION_FILE", "IdentifiedParameter", "CalibrationRecord", "load_calibration",
           "calibration_summary", "record_theta", "model_theta", "record_use"]

#: The record's file in ``models/``.
CALIBRATION_FILE = "calibration.toml"

_TOP_KEYS = ("preset", "description", "method", "targets", "finding", "parameters", "residuals")
_PARAM_KEYS = ("value", "range", "source")
_RESIDUAL_KEYS = ("speeds_rpm", "table1", "stave_level", "multibody", "multibody_ci95", "stave_level_settings",
                  "multibody_settings", "band_frequency_hz", "band_hz")


@dataclass(frozen=True)
class IdentifiedParameter:
    """One identified parameter: value and consistent range [lo, hi] (units in its name), and its source."""

    name: str
    value: float
    range: tuple
    source: str

    def __post_init__(self):
        v, r = self.value, self.range
        if not (isinstance(v, (int, float)) and math.isfinite(v)):
            raise ParameterError(f"parameters.{self.name}.value must be a finite number, got {v!r}")
        if not (isinstance(r, (list, tuple)) and len(r) == 2 and all(isinstance(x, (int, float)) for x in r)):
            raise ParameterError(f"parameters.{self.name}.range must be [lo, hi], got {r!r}")
        if not r[0] <= v <= r[1]:
            raise ParameterError(f"parameters.{self.name}: value {v:g} outside its range [{r[0]:g}, {r[1]:g}]")
        if not isinstance(self.source, str) or not self.source:
            raise ParameterError(f"parameters.{self.name}.source must be a non-empty string")
        object.__setattr__(self, "range", (float(r[0]), float(r[1])))
        object.__setattr__(self, "value", float(v))


@dataclass(frozen=True)
class CalibrationRecord:
    """``models/calibration.toml`` as read (module docstring); ``parameters`` maps name -> IdentifiedParameter."""

    preset: str
    description: str
    method: str
    targets: str
    finding: str
    parameters: dict
    residuals: dict

    def to_dict(self) -> dict:
        """The ``calibration`` entry of a summary.json: parameters with ranges and sources, the residuals."""
        return {"preset": self.preset, "description": self.description, "method": self.method,
                "targets": self.targets, "finding": self.finding,
                "parameters": {n: {"value": p.value, "range": list(p.range), "source": p.source}
                               for n, p in self.parameters.items()},
                "table1_residuals": dict(self.residuals)}


def _check_keys(where, table, allowed, required=()):
    if not isinstance(table, dict):
        raise ParameterError(f"{where} must be a table, got {type(table).__name__}")
    bad = sorted(set(table) - set(allowed))
    missing = sorted(set(required) - set(table))
    if bad or missing:
        raise ParameterError(f"{where}: unknown key(s) {bad}, missing {missing}; allowed: {list(allowed)}")


def _check_residuals(res, where):
    _check_keys(where, res, _RESIDUAL_KEYS, ("speeds_rpm", "table1", "stave_level"))
    n = len(res["speeds_rpm"])
    for key in ("table1", "stave_level", "multibody", "multibody_ci95"):
        if key in res and len(res[key]) != n:
            raise ParameterError(f"{where}.{key} has {len(res[key])} entries, speeds_rpm has {n}")


def load_calibration(path=None) -> CalibrationRecord:
    """Read and validate the calibration record (default ``models/calibration.toml``).

    Raises
    ------
    ParameterError
        Unreadable file; an unknown or missing key; a parameter outside :data:`PARAMETER_NAMES`, a value
        outside its range; residual lists whose lengths differ from ``speeds_rpm``.
    """
    path = model_path(CALIBRATION_FILE) if path is None else path
    try:
        with open(path, "rb") as f:
            data = tomllib.load(f)
    except (OSError, tomllib.TOMLDecodeError) as exc:
        raise ParameterError(f"{path}: cannot read the calibration record ({exc})") from exc
    _check_keys(str(path), data, _TOP_KEYS, _TOP_KEYS)
    params = {}
    for name, table in data["parameters"].items():
        if name not in PARAMETER_NAMES:
            raise ParameterError(f"{path}: parameters.{name} is not one of {list(PARAMETER_NAMES)}")
        _check_keys(f"{path} parameters.{name}", table, _PARAM_KEYS, _PARAM_KEYS)
        params[name] = IdentifiedParameter(name=name, **table)
    missing = [n for n in PARAMETER_NAMES if n not in params]
    if missing:
        raise ParameterError(f"{path}: parameters {missing} missing")
    _check_residuals(data["residuals"], f"{path} residuals")
    return CalibrationRecord(preset=str(data["preset"]), description=str(data["description"]),
                             method=str(data["method"]), targets=str(data["targets"]), finding=str(data["finding"]),
                             parameters={n: params[n] for n in PARAMETER_NAMES}, residuals=dict(data["residuals"]))


def record_theta(record: CalibrationRecord):
    """The record's parameter vector over :data:`PARAMETER_NAMES`."""
    return [record.parameters[n].value for n in PARAMETER_NAMES]


def model_theta(params) -> dict:
    """The identified parameters' values in a multibody parameter set (``MultibodyParams``): the local
    Stribeck law's ``mu0, mu1, a_s_m`` and the stave's damping ratio, stiffness ``m (2 pi f_n)^2`` [N/m]
    and mass [kg] (``StaveParams.stiffness_n_m``, over the reference length the record's mass refers to); None
    for the law's entries when the model's law is not a Stribeck record (a mean-speed law: its base law, the
    instantaneous one the record identifies)."""
    law = params.friction_law
    if getattr(law, "kind", None) == "mean_speed":
        law = law.base
    stribeck = getattr(law, "kind", None) == "stribeck"
    st = params.stave
    return {"mu0": law.mu0 if stribeck else None, "mu1": law.mu1 if stribeck else None,
            "a_s_m": law.a_s_m if stribeck else None, "damping_ratio": st.damping_ratio,
            "stiffness_n_m": st.stiffness_n_m, "mass_kg": st.mass_kg}


def record_use(params, record=None, rtol=1e-3) -> dict:
    """Whether a model carries the record's identified set: ``{"used": bool, "differs": {name: value}}``,
    ``used`` when every identified parameter equals the record's within ``rtol`` (relative), ``differs``
    the model's values of those that do not (a preset that re-identifies one, or the uncalibrated default).

    Examples
    --------
    >>> from rotorbearing.case.spec import CaseSpec
    >>> record_use(CaseSpec.from_preset("calibrated", "0.2mpa", 87.0).params)["used"]
    True
    >>> sorted(record_use(CaseSpec.from_preset("default", "0.2mpa", 87.0).params)["differs"])
    ['a_s_m', 'mass_kg', 'mu0', 'mu1', 'stiffness_n_m']
    """
    rec = load_calibration() if record is None else record
    mine = model_theta(params)
    differs = {}
    for name in PARAMETER_NAMES:
        want, have = rec.parameters[name].value, mine[name]
        if have is None or abs(have - want) > rtol * abs(want):
            differs[name] = have
    return {"used": not differs, "differs": differs}


def calibration_summary(path=None) -> dict:
    """The ``calibration`` entry for a summary.json (:meth:`CalibrationRecord.to_dict` of :func:`load_calibration`).

    Examples
    --------
    >>> entry = calibration_summary()
    >>> sorted(entry["parameters"]) == sorted(PARAMETER_NAMES)
    True
    """
    return load_calibration(path).to_dict()
