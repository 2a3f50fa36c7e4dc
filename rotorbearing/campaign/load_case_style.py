"""How the shipped load cases are drawn and named in the campaign's figures (the one place).

The load cases themselves are the files of ``models/load_cases/``
(:func:`rotorbearing.presets.load_case_names`); this module only says how each one looks
in a figure. A load case without an entry is drawn with :data:`OTHER_STYLE` and its name.
"""

from __future__ import annotations

__all__ = ["LOAD_CASE_STYLE", "LOAD_CASE_LABEL", "LOAD_CASE_SHORT_LABEL", "OTHER_STYLE", "style", "label"]

#: Line colour and marker of each shipped load case.
LOAD_CASE_STYLE = {"zero-load": {"color": "tab:blue", "marker": "o"}, "0.2mpa": {"color": "tab:red", "marker": "s"}}

#: Style of a load case without an entry in :data:`LOAD_CASE_STYLE`.
OTHER_STYLE = {"color": "k", "marker": "^"}

#: Legend and title text of each load case (load comparison figures).
LOAD_CASE_LABEL = {"zero-load": "zero load (self weight)", "0.2mpa": "0.2 MPa"}

#: Shorter legend text (the per-hypothesis grid of the load-mechanisms study).
LOAD_CASE_SHORT_LABEL = {"zero-load": "zero load", "0.2mpa": "0.2 MPa"}


def style(load_case: str) -> dict:
    """A copy of the colour and marker of ``load_case`` (:data:`OTHER_STYLE` when it has none)."""
    return dict(LOAD_CASE_STYLE.get(load_case, OTHER_STYLE))


def label(load_case: str, short: bool = False) -> str:
    """Legend text of ``load_case`` (its name when it has none)."""
    return (LOAD_CASE_SHORT_LABEL if short else LOAD_CASE_LABEL).get(load_case, load_case)
