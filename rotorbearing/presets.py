"""Where the named parameter sets are: the package data folder ``rotorbearing/models/``.

The TOML and CSV files (parameter sets, load cases, sweep specs, Table 1) are shipped inside the
package, so a regular (non-editable) install finds them; the repository's top-level
``models/`` is a symbolic link to the same folder. Every reader takes its path from here.

Example
-------
>>> from rotorbearing.presets import model_path, load_case_names
>>> model_path("stern_shaft.toml").name
'stern_shaft.toml'
>>> load_case_names()
('0.2mpa', 'zero-load')
>>> len(preset_names()), preset_names()[:4]
(9, ('calibrated', 'calibrated_film', 'calibrated_film_tight', 'calibrated_tight'))
>>> read_preset("quick")["analysis"]["detection"]["segment_s"]
0.025
"""

from __future__ import annotations

import tomllib
from pathlib import Path

from rotorbearing._validation import ParameterError

__all__ = ["MODELS_DIR", "LOAD_CASE_DIR", "PRESET_DIR", "PRESET_KEYS", "model_path", "load_case_names",
           "load_cases_by_load", "load_case_path", "preset_names", "preset_path", "read_preset"]

#: The package's ``models/`` folder (parameter files with their sources; see its README.md).
MODELS_DIR = Path(__file__).resolve().parent / "models"

#: The load cases, one ``<name>.toml`` each.
LOAD_CASE_DIR = MODELS_DIR / "load_cases"

#: The presets (model parameters and analysis settings of a named kind of run), one ``<name>.toml`` each.
PRESET_DIR = MODELS_DIR / "presets"

#: The tables of a preset file and the keys each may hold (None: checked by the record it builds,
#: with the file named in the error: ``params`` by ``multibody_params_from_dict``, ``analysis`` by
#: :meth:`AnalysisSettings.from_dict <rotorbearing.analysis.settings.AnalysisSettings.from_dict>`).
PRESET_KEYS = {
    "description": (),
    "params": None,
    "replay": ("rtol", "lyapunov"),
    "analysis": None,
    # the seeded realizations of each case (rotorbearing.case.ensemble.EnsembleSettings, checked there)
    "ensemble": ("realizations", "base_seed", "ramp_jitter", "start_offset_max_s", "protocol"),
}


def model_path(*parts: str) -> Path:
    """Path of a file of the package's ``models/`` folder, e.g. ``model_path("sweeps", "fiv_onset.toml")``."""
    return MODELS_DIR.joinpath(*parts)


def load_case_names() -> tuple[str, ...]:
    """Names of the load cases shipped in ``models/load_cases/`` (file stems, sorted)."""
    return tuple(sorted(p.stem for p in LOAD_CASE_DIR.glob("*.toml")))


def load_cases_by_load() -> tuple[str, ...]:
    """The names of :func:`load_case_names` ordered by their ``bearing_pressure_pa``, lightest first
    (the order of the load comparison's records, tables and figures: ``('zero-load', '0.2mpa')``)."""

    def pressure(name):
        path = LOAD_CASE_DIR / f"{name}.toml"
        try:
            value = tomllib.loads(path.read_text(encoding="utf-8"))["load_case"]["bearing_pressure_pa"]
        except (OSError, tomllib.TOMLDecodeError, KeyError, TypeError) as exc:
            raise ParameterError(f"{path}: no readable [load_case] bearing_pressure_pa ({exc})") from None
        return (float(value), name)

    return tuple(sorted(load_case_names(), key=pressure))


def load_case_path(name: str) -> Path:
    """The file of load case ``name`` (one of :func:`load_case_names`).

    Raises
    ------
    ParameterError
        ``name`` is not a shipped load case.
    """
    names = load_case_names()
    if name not in names:
        raise ParameterError(f"load_case = {name!r} is not one of {list(names)}")
    return LOAD_CASE_DIR / f"{name}.toml"


def preset_names() -> tuple[str, ...]:
    """Names of the presets shipped in ``models/presets/`` (file stems, sorted)."""
    return tuple(sorted(p.stem for p in PRESET_DIR.glob("*.toml")))


def preset_path(name: str) -> Path:
    """The file of preset ``name`` (one of :func:`preset_names`).

    Raises
    ------
    ParameterError
        ``name`` is not a shipped preset.
    """
    names = preset_names()
    if name not in names:
        raise ParameterError(f"preset = {name!r} is not one of {list(names)}")
    return PRESET_DIR / f"{name}.toml"


def read_preset(name: str) -> dict:
    """The tables of preset ``name`` as read from its file (the one loader of presets).

    Checks the file's layout: only the tables of :data:`PRESET_KEYS`, ``description`` a string,
    the others tables, ``replay`` only its keys. The values of ``params`` and ``analysis`` are
    checked by the records built from them (which name the file, see :func:`preset_path`).

    Raises
    ------
    ParameterError
        Unknown preset, unreadable file, or an unknown table or key (naming it and the file).
    """
    path = preset_path(name)
    try:
        data = tomllib.loads(path.read_text(encoding="utf-8"))
    except (OSError, tomllib.TOMLDecodeError) as exc:
        raise ParameterError(f"preset file {path} cannot be read: {exc}") from None
    unknown = sorted(set(data) - set(PRESET_KEYS))
    if unknown:
        raise ParameterError(f"{path}: unknown key(s) {unknown}; allowed: {sorted(PRESET_KEYS)}")
    for key, allowed in PRESET_KEYS.items():
        if key not in data:
            continue
        if key == "description":
            if not isinstance(data[key], str):
                raise ParameterError(f"{path}: description must be a string, got {data[key]!r}")
            continue
        if not isinstance(data[key], dict):
            raise ParameterError(f"{path}: [{key}] must be a table, got {data[key]!r}")
        if allowed is not None:
            bad = sorted(set(data[key]) - set(allowed))
            if bad:
                raise ParameterError(f"{path}: [{key}] unknown key(s) {bad}; allowed: {sorted(allowed)}")
    return data
