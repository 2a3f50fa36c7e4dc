"""``models/stern_shaft.toml`` equals the dataclass defaults of the multibody parameters.

The single source of the reference system's values is the dataclass defaults in
:mod:`rotorbearing.multibody.params` and :mod:`rotorbearing.multibody.params_run` (they
carry the reasoning and the checks of every field); ``models/stern_shaft.toml`` is the same
set written out as data, and ``rotorbearing.load_params()`` documents that the two are the
same. This test compares them field by field, from the raw TOML (not through the loader,
which would fill a missing key with the default and hide it), value and type (an ``int``
field written ``20.0`` is a difference). A field the file leaves out must be listed in
:data:`NOT_IN_FILE` with the reason.
"""

from __future__ import annotations

import dataclasses
import tomllib

from rotorbearing.multibody.params import MultibodyParams
from rotorbearing.presets import model_path

#: Fields of the defaults that the file does not write, and why.
NOT_IN_FILE = {
    "stern_bearing.aft_end_m": "None (flush with the shaft end) has no TOML spelling; the file says so in a comment",
    "components": "the reference system has no further component instances; an empty [[components]] array has no "
                  "TOML spelling (the file shows the form in a comment)",
}


def _flat_defaults():
    out = {}
    params = MultibodyParams()
    for top in dataclasses.fields(params):
        value = getattr(params, top.name)
        if dataclasses.is_dataclass(value):
            for f in dataclasses.fields(value):
                out[f"{top.name}.{f.name}"] = getattr(value, f.name)
        else:
            out[top.name] = value
    return out


def _flat_file():
    with open(model_path("stern_shaft.toml"), "rb") as fh:
        data = tomllib.load(fh)
    out = {}
    for key, value in data.items():
        if isinstance(value, dict):
            for sub, v in value.items():
                out[f"{key}.{sub}"] = v
        else:
            out[key] = value
    return out


def _differences(defaults, file):
    lines = []
    for name in sorted(set(defaults) | set(file)):
        if name in NOT_IN_FILE:
            if name in file:
                lines.append(f"{name}: listed in NOT_IN_FILE but the file writes it ({file[name]!r})")
            continue
        if name not in file:
            lines.append(f"{name}: default {defaults[name]!r}, missing from the file")
        elif name not in defaults:
            lines.append(f"{name}: file {file[name]!r}, no such field in the dataclasses")
        else:
            d, f = defaults[name], file[name]
            if type(d) is not type(f) or d != f:
                lines.append(f"{name}: default {d!r} ({type(d).__name__}), file {f!r} ({type(f).__name__})")
    return lines


def test_stern_shaft_toml_equals_the_dataclass_defaults():
    diff = _differences(_flat_defaults(), _flat_file())
    assert not diff, "models/stern_shaft.toml differs from the dataclass defaults:\n  " + "\n  ".join(diff)


def test_the_comparison_reports_a_changed_a_missing_and_an_unknown_value():
    defaults = {"a.x": 1.0, "a.n": 20, "b": "best", "stern_bearing.aft_end_m": None}
    file = {"a.x": 1.0000001, "a.n": 20.0, "c": 3}
    diff = "\n".join(_differences(defaults, file))
    assert "a.x: default 1.0 (float), file 1.0000001 (float)" in diff
    assert "a.n: default 20 (int), file 20.0 (float)" in diff
    assert "b: default 'best', missing from the file" in diff
    assert "c: file 3, no such field" in diff
    assert "aft_end_m" not in diff


def test_every_default_is_also_what_the_loader_reads_from_the_file():
    from rotorbearing.multibody.params import load_multibody_params

    assert load_multibody_params(model_path("stern_shaft.toml")) == MultibodyParams()
