"""Public API: load parameters and load cases, override values (multibody model).

All values are SI inside (lengths [m], forces [N], pressures [Pa]); the names say
the unit (``speed_rpm``, ``bearing_pressure_pa``). Parameters are frozen dataclasses
(:class:`rotorbearing.multibody.params.MultibodyParams`); every change returns a new,
validated object, and a bad value raises :class:`rotorbearing.ParameterError` naming
the parameter, its value and the allowed range.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

from rotorbearing._validation import ParameterError
from rotorbearing.presets import MODELS_DIR, load_cases_by_load  # the package's models/ folder (see its README.md)

__all__ = ["MODELS_DIR", "LOAD_CASE_NAMES", "load_params", "load_case", "override", "load_comparison_params"]

#: Load cases shipped in ``models/load_cases/``, lightest first (read from the files).
LOAD_CASE_NAMES = load_cases_by_load()


def _nested(changes: dict) -> dict:
    """``{"stave.damping_ratio": 0.05}`` -> ``{"stave": {"damping_ratio": 0.05}}`` (nested tables kept)."""
    out: dict = {}
    for key, value in changes.items():
        if not isinstance(key, str) or not key:
            raise ParameterError(f"override: parameter names must be non-empty strings, got {key!r}")
        parts = key.split(".")
        if len(parts) > 2:
            raise ParameterError(f"override: {key!r} must be 'table.field' or a top-level name such as 'friction_law'")
        if len(parts) == 1:
            if isinstance(value, dict):
                out.setdefault(key, {}).update(value)
            else:
                out[key] = value
        else:
            table = out.setdefault(parts[0], {})
            if not isinstance(table, dict):
                raise ParameterError(f"override: {parts[0]!r} is given both as a value and as a table")
            table[parts[1]] = value
    return out


def override(params, changes=None, **fields):
    """Return a copy of ``params`` with some values changed (validated).

    Parameters
    ----------
    params : MultibodyParams
        The parameters to start from (unchanged).
    changes : dict, optional
        Dotted names or nested tables: ``{"stave.damping_ratio": 0.05}`` or
        ``{"stave": {"damping_ratio": 0.05}}``; top-level ``"friction_law"``.
    **fields
        The same with ``__`` for the dot: ``override(p, stave__damping_ratio=0.05)``.

    Returns
    -------
    MultibodyParams

    Raises
    ------
    ParameterError
        Unknown table or field (the message lists the allowed ones), or a value out of range.

    Examples
    --------
    >>> from rotorbearing import load_params, override
    >>> p = override(load_params(), {"operating.speed_rpm": 54.0}, stave__damping_ratio=0.05)
    >>> p.operating.speed_rpm, p.stave.damping_ratio
    (54.0, 0.05)
    """
    from rotorbearing.multibody.params import MultibodyParams, multibody_params_from_dict

    if not isinstance(params, MultibodyParams):
        raise ParameterError(f"override: params must be a MultibodyParams, got {type(params).__name__}")
    flat = dict(changes or {})
    for key, value in fields.items():
        flat[key.replace("__", ".")] = value
    if not flat:
        return params
    return multibody_params_from_dict(_nested(flat), where="override", base=params)


def load_case(name):
    """A load case by name (``"zero-load"``, ``"0.2mpa"``) or from a TOML file with a ``[load_case]`` table.

    Parameters
    ----------
    name : str or path-like or LoadCase
        One of :data:`LOAD_CASE_NAMES` (read from ``models/load_cases/<name>.toml``), a
        file path, or a LoadCase (returned as is).

    Returns
    -------
    LoadCase
        ``bearing_pressure_pa`` [Pa]: 0 for ``"zero-load"`` (self weight only), 0.2e6 for
        ``"0.2mpa"`` (22.5 kN on the 185 mm x 608 mm bearing).
    """
    from rotorbearing.multibody.params import LoadCase, read_load_case
    from rotorbearing.presets import load_case_path

    if isinstance(name, LoadCase):
        return name
    if isinstance(name, str) and name in LOAD_CASE_NAMES:
        return read_load_case(load_case_path(name))
    path = Path(name)
    if not path.suffix:
        raise ParameterError(f"load_case = {name!r} is not one of {list(LOAD_CASE_NAMES)} nor a .toml file")
    return read_load_case(path)


_read_load_case = load_case  # load_params' argument of the same name shadows it


def load_params(*files, load_case=None, speed_rpm=None, overrides=None):
    """Multibody parameters: the defaults, then TOML files, a load case, a speed and overrides.

    Parameters
    ----------
    *files : path-like
        Parameter files (``models/stern_shaft.toml`` layout); later files override
        earlier ones, unknown keys are an error. None: the package defaults, which are
        the values of ``models/stern_shaft.toml``.
    load_case : str or path-like or LoadCase, optional
        See :func:`load_case`.
    speed_rpm : float, optional
        Shaft speed [rpm] (``operating.speed_rpm``; range (0, 2000]).
    overrides : dict, optional
        Further changes, as for :func:`override`.

    Returns
    -------
    MultibodyParams

    Examples
    --------
    >>> from rotorbearing import load_params
    >>> p = load_params(load_case="0.2mpa", speed_rpm=87.0)
    >>> round(p.extra_load_n)   # 0.2 MPa * 0.185 m * 0.608 m [N]
    22496
    """
    from rotorbearing.multibody.params import load_multibody_params

    params = load_multibody_params(*files)
    if load_case is not None:
        params = dataclasses.replace(params, load_case=_read_load_case(load_case))
    changes = dict(overrides or {})
    if speed_rpm is not None:
        changes["operating.speed_rpm"] = speed_rpm
    return override(params, changes)


def load_comparison_params(load_case, speed_rpm, preset="quick", overrides=None):
    """Parameters of one case of the load comparison (``rotorbearing run load-comparison``).

    Parameters
    ----------
    load_case : {"zero-load", "0.2mpa"}
    speed_rpm : float
        Shaft speed [rpm].
    preset : {"quick", "default"}
        ``"quick"``: 10 shaft elements, 4 bearing segments, 0.02 s ramp + 0.02 s settling +
        0.05 s record (a first look, seconds per run). ``"default"``: the campaign's
        settings (20 elements, 6 segments, 0.05 + 0.05 + 0.2 s; about a minute per run).
    overrides : dict, optional
        Nested tables or dotted names, as for :func:`override`.

    Returns
    -------
    MultibodyParams
    """
    from rotorbearing.campaign.load_comparison import campaign_params

    return campaign_params(load_case, speed_rpm, preset, _nested(dict(overrides or {})) or None)
