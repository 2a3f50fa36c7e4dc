"""The registry of sweep base models: :class:`BaseModel`, :data:`BASE_MODELS`,
:func:`register_base_model`, and the flat <-> nested parameter helpers.

The base models themselves are in :mod:`rotorbearing.sweep.reduced_cases` and
:mod:`rotorbearing.sweep.cases` (multibody); :mod:`rotorbearing.sweep.cases` imports both, so
importing it registers every base model.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

from rotorbearing._validation import ParameterError

# --------------------------------------------------------------------------
# Registry
# --------------------------------------------------------------------------


@dataclass(frozen=True)
class BaseModel:
    """A base model that sweeps can vary.

    Attributes
    ----------
    name : str
    case_fn : callable
        Top-level ``case_fn(record, case_dir) -> dict``.
    validate : callable
        ``validate(overrides: dict, *, where: str, context) -> dict``: every parameter
        (flat, JSON-able) after applying ``overrides``; raises ParameterError naming
        ``where``. Called for every record before anything runs.
    parameter_names : callable
        ``parameter_names(context) -> set of str``: the names a spec may vary.
    make_context : callable
        ``make_context(base_files: list of Path) -> object`` handed to ``validate``
        (e.g. the base parameters read from files); raises ParameterError.
    unit : callable
        ``unit(name) -> str``: unit of a parameter, for table headers.
    result_units : dict
        Result keys in table order, with their units.
    """

    name: str
    case_fn: Callable
    validate: Callable
    parameter_names: Callable
    make_context: Callable
    unit: Callable
    result_units: dict


BASE_MODELS: dict = {}


def register_base_model(model: BaseModel) -> BaseModel:
    """Add (or replace) a base model in :data:`BASE_MODELS`."""
    if not isinstance(model, BaseModel):
        raise ParameterError(f"expected a BaseModel, got {type(model).__name__}")
    BASE_MODELS[model.name] = model
    return model


def flatten(data: dict, prefix: str = "") -> dict:
    """Nested tables -> dotted names (``{"a": {"b": 1}}`` -> ``{"a.b": 1}``); lists are values."""
    out = {}
    for key, value in data.items():
        name = f"{prefix}{key}"
        if isinstance(value, dict):
            out.update(flatten(value, name + "."))
        else:
            out[name] = value
    return out


def unflatten(flat: dict) -> dict:
    """Dotted names -> nested tables (inverse of :func:`flatten`)."""
    out: dict = {}
    for name, value in flat.items():
        parts = name.split(".")
        node = out
        for part in parts[:-1]:
            node = node.setdefault(part, {})
            if not isinstance(node, dict):
                raise ParameterError(f"parameter {name!r} conflicts with a value at {part!r}")
        node[parts[-1]] = value
    return out
