"""The stern bearing declared as a ``[[components]]`` entry equals the same bearing declared by tables.

Expected values: the record read from the tables ``[stern_bearing]``, ``[stave]`` and ``friction_law``
(the spelling of the committed presets, load cases and sweeps, read by the code before the component
entry existed) is the reference; the entry ``[[components]] kind = "contact_bearing", name =
"stern_bearing"`` must give the identical parameter record (every field equal, so every result built
from it is the same), and the static solution built from both records must agree to the last bit.
"""

from __future__ import annotations

import pytest

import rotorbearing as rb
from rotorbearing._validation import ParameterError
from rotorbearing.multibody.params import MultibodyParams, load_multibody_params

LAW = 'friction_law = {kind = "stribeck", mu0 = 0.6, mu1 = 0.12, a_s_m = 3.0, b_s_m = 4.0e-4}\n'
TABLES = LAW + '[stern_bearing]\nclearance_m = 3.0e-4\nn_segments = 4\n[stave]\ndamping_ratio = 0.03\nheld = true\n'
ENTRY = ('[[components]]\nkind = "contact_bearing"\nname = "stern_bearing"\n'
         'bearing = {clearance_m = 3.0e-4, n_segments = 4}\nstave = {damping_ratio = 0.03, held = true}\n'
         'friction_law = {kind = "stribeck", mu0 = 0.6, mu1 = 0.12, a_s_m = 3.0, b_s_m = 4.0e-4}\n')


def _read(tmp_path, text, name):
    f = tmp_path / name
    f.write_text(text)
    return load_multibody_params(f)


def test_entry_equals_tables(tmp_path):
    """Both spellings give the identical record, the stern bearing's fields differ from the defaults
    (so the test sees the entry applied) and no further instance is created."""
    a = _read(tmp_path, TABLES, "tables.toml")
    b = _read(tmp_path, ENTRY, "entry.toml")
    assert a == b
    assert a.to_dict() == b.to_dict()
    assert b.components == ()
    assert b.stern_bearing.clearance_m == 3.0e-4 and b.stave.damping_ratio == 0.03 and b.stave.held
    assert b.friction_law.mu0 == 0.6
    assert a != MultibodyParams()


def test_entry_then_dotted_names(tmp_path):
    """After the entry the established dotted names still change the stern bearing (``stave.*``,
    ``stern_bearing.*``), and an entry given through ``rb.override`` equals the dotted change."""
    b = _read(tmp_path, ENTRY, "entry.toml")
    c = rb.override(b, {"stave.damping_ratio": 0.05, "stern_bearing.n_segments": 6})
    assert c.stave.damping_ratio == 0.05 and c.stern_bearing.n_segments == 6
    d = rb.override(b, {"components": [{"name": "stern_bearing", "stave": {"damping_ratio": 0.05},
                                        "bearing": {"n_segments": 6}}]})
    assert c == d


def test_entry_after_tables_overrides_them(tmp_path):
    """In one file the entry is applied after the tables (a later declaration wins, as for every
    instance); fields it does not name keep the tables' values."""
    p = _read(tmp_path, TABLES + '[[components]]\nname = "stern_bearing"\nstave = {damping_ratio = 0.07}\n', "x.toml")
    assert p.stave.damping_ratio == 0.07 and p.stave.held and p.stern_bearing.clearance_m == 3.0e-4


@pytest.mark.parametrize("table, match", [
    ({"name": "stern_bearing", "kind": "tuned_mass_damper"}, "keeps its kind"),
    ({"name": "stern_bearing", "stave": {"dampingratio": 0.1}}, "dampingratio"),
    ({"name": "stern_bearing", "bearing": {"clearance_m": -1.0}}, "clearance_m"),
])
def test_entry_errors(table, match):
    """A wrong kind, an unknown field or a value out of range in the entry is a ParameterError naming it."""
    with pytest.raises(ParameterError, match=match):
        rb.override(MultibodyParams(), {"components": [table]})


@pytest.mark.exudyn
def test_static_solution_identical(tmp_path):
    """The static equilibrium of both records (the quick preset's shaft) is equal bit for bit."""
    from rotorbearing.multibody.static import solve_static

    base = rb.CaseSpec.from_preset("quick", "0.2mpa", 87.0).params
    a = rb.override(base, {"stave.damping_ratio": 0.03, "stern_bearing.clearance_m": 3.0e-4})
    b = rb.override(base, {"components": [{"kind": "contact_bearing", "name": "stern_bearing",
                                           "stave": {"damping_ratio": 0.03}, "bearing": {"clearance_m": 3.0e-4}}]})
    sa, sb = solve_static(a), solve_static(b)
    assert sa.stern_bearing_force_n == sb.stern_bearing_force_n
    assert sa.to_dict() == sb.to_dict()
    assert sa.stern_bearing_force_n > 0.0
