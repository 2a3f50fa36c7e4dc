"""The campaign's figure styles (rotorbearing.campaign.load_case_style) and the shipped load cases.

The expected set is the stems of models/load_cases/*.toml, read by rotorbearing.presets: a load case
added as a file but not given a colour and labels (or a style left behind for a removed one) fails here.
"""

from rotorbearing.campaign.load_case_style import (
    LOAD_CASE_LABEL,
    LOAD_CASE_SHORT_LABEL,
    LOAD_CASE_STYLE,
    OTHER_STYLE,
    label,
    style,
)
from rotorbearing.presets import load_case_names


def test_every_shipped_load_case_has_one_style_and_its_labels():
    """Style, label and short label are given for exactly the shipped load cases, with distinct colours."""
    names = set(load_case_names())
    assert set(LOAD_CASE_STYLE) == names
    assert set(LOAD_CASE_LABEL) == names
    assert set(LOAD_CASE_SHORT_LABEL) == names
    assert len({s["color"] for s in LOAD_CASE_STYLE.values()}) == len(names)


def test_unknown_load_case_falls_back_to_its_name_and_the_other_style():
    """A load case without an entry is drawn black with its own name; style() returns a copy."""
    assert style("1mpa") == OTHER_STYLE and style("1mpa") is not OTHER_STYLE
    assert label("1mpa") == "1mpa" and label("1mpa", short=True) == "1mpa"
    assert label("zero-load") == "zero load (self weight)" and label("zero-load", short=True) == "zero load"
