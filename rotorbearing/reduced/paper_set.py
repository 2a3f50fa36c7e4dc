"""The reduced model's named parameter sets as data: the ``[parameters.<name>]`` tables of a case file.

The paper's set is declared once, in ``[parameters.paper]`` of ``models/paper_reduced.toml``;
:data:`PAPER_TABLE` is that table as read (``c0`` filled in from eq 8), the source of the defaults of
:class:`rotorbearing.reduced.params.ReducedParams`, of
:class:`rotorbearing.reduced.settings.ReducedSolverSettings` and of
:data:`rotorbearing.reduced.params.PAPER_PARAMETERS` (the validated record).
"""

from __future__ import annotations

from types import MappingProxyType

from rotorbearing._validation import ParameterError
from rotorbearing.friction.laws import PAPER_EQ8_COEFFICIENTS
from rotorbearing.io import read_toml
from rotorbearing.presets import model_path

__all__ = ["PAPER_CASES_FILE", "PAPER_TABLE", "paper_default", "parameter_tables"]

#: The file that declares the paper's parameter set (``[parameters.paper]``) and its cases (Figs 6-9).
PAPER_CASES_FILE = model_path("paper_reduced.toml")


def parameter_tables(path, data) -> dict:
    """The ``[parameters.<name>]`` tables of a case file, as dicts (keys are checked by
    :class:`rotorbearing.reduced.params.ReducedParams`).

    ``c0`` is filled in from the intercept of eq (8) (:data:`rotorbearing.friction.laws.PAPER_EQ8_COEFFICIENTS`)
    where a set does not state it, so the paper's 0.409 is written once.
    """
    tables = data.get("parameters", {})
    if not isinstance(tables, dict) or not all(isinstance(t, dict) for t in tables.values()):
        raise ParameterError(f"{path}: [parameters] must hold one table per named set, [parameters.<name>]")
    return {name: {"c0": PAPER_EQ8_COEFFICIENTS["c0"], **table} for name, table in tables.items()}


def paper_default(name):
    """The paper's value of field ``name``, as ``models/paper_reduced.toml`` declares it."""
    try:
        return PAPER_TABLE[name]
    except KeyError:
        raise ParameterError(f"{PAPER_CASES_FILE} [parameters.paper]: missing {name!r}") from None


#: ``[parameters.paper]`` as read (read-only; validated as :data:`rotorbearing.reduced.params.PAPER_PARAMETERS`).
PAPER_TABLE = MappingProxyType(parameter_tables(PAPER_CASES_FILE, read_toml(PAPER_CASES_FILE)).get("paper", {}))
