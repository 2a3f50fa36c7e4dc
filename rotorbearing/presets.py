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
"""

from __future__ import annotations

from pathlib import Path

from rotorbearing._validation import ParameterError

__all__ = ["MODELS_DIR", "LOAD_CASE_DIR", "model_path", "load_case_names", "load_case_path"]

#: The package's ``models/`` folder (parameter files with their sources; see its README.md).
MODELS_DIR = Path(__file__).resolve().parent / "models"

#: The load cases, one ``<name>.toml`` each.
LOAD_CASE_DIR = MODELS_DIR / "load_cases"


def model_path(*parts: str) -> Path:
    """Path of a file of the package's ``models/`` folder, e.g. ``model_path("sweeps", "fiv_onset.toml")``."""
    return MODELS_DIR.joinpath(*parts)


def load_case_names() -> tuple[str, ...]:
    """Names of the load cases shipped in ``models/load_cases/`` (file stems, sorted)."""
    return tuple(sorted(p.stem for p in LOAD_CASE_DIR.glob("*.toml")))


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
