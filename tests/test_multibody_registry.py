"""The model as a list of component instances: records, registry, TOML, overrides, sweeps.

No Exudyn here: these are the parameter side's rules (a duplicate name is an error, an
unknown kind or field names the allowed ones, an instance is overridden by its name, the
default model's serialisation is unchanged so committed case files and sweep fingerprints
stay valid). The expected values are the inputs themselves (round trips) or the rules.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

import rotorbearing as rb
from rotorbearing import ParameterError
from rotorbearing.multibody.params import ContactBearingParams, MultibodyParams, multibody_params_from_dict
from rotorbearing.multibody.registry import KINDS, kind_of
from rotorbearing.multibody.tmd import TunedMassDamperParams, den_hartog_optimum

TMD = {"kind": "tuned_mass_damper", "name": "tmd", "position_m": 2.5, "mass_kg": 20.0, "stiffness_n_m": 1e5}


def test_registry_kinds_and_unknown_kind():
    """Every registered component kind has its record and class; an unknown kind lists the allowed ones."""
    assert kind_of("tuned_mass_damper").record is TunedMassDamperParams
    assert kind_of("contact_bearing").record is ContactBearingParams
    assert kind_of("rigid_body_chain", role="shaft").role == "shaft"
    with pytest.raises(ParameterError, match=r"kind = 'damper' is not a registered component kind.*tuned_mass_damper"):
        multibody_params_from_dict({"components": [{**TMD, "kind": "damper"}]})
    assert {k for k, e in KINDS.items() if e.role == "component"} >= {"tuned_mass_damper", "contact_bearing"}


def test_component_list_starts_with_the_stern_bearing():
    """The stern bearing is the first instance of the list, built from the [stern_bearing]/[stave] tables."""
    p = multibody_params_from_dict({"components": [TMD], "stave": {"damping_ratio": 0.05}})
    names = [r.name for r in p.component_records]
    assert names == ["stern_bearing", "tmd"]
    assert p.component("stern_bearing").stave.damping_ratio == 0.05
    assert p.component("tmd").mass_kg == 20.0
    with pytest.raises(ParameterError, match="no component named 'aft'"):
        p.component("aft")


def test_duplicate_and_reserved_names_are_errors():
    """Two instances of one name, or an instance named like a table or the stern bearing, are refused."""
    with pytest.raises(ParameterError, match="two instances are named 'tmd'"):
        MultibodyParams(components=(TunedMassDamperParams(**{k: v for k, v in TMD.items() if k != "kind"}),) * 2)
    with pytest.raises(ParameterError, match="two instances are named 'stern_bearing'"):
        MultibodyParams(components=(TunedMassDamperParams(**{**{k: v for k, v in TMD.items() if k != "kind"},
                                                             "name": "stern_bearing"}),))
    # in a file, an entry named stern_bearing is the stern bearing itself, whose kind it cannot change
    with pytest.raises(ParameterError, match="'stern_bearing' is a 'contact_bearing'"):
        multibody_params_from_dict({"components": [{**TMD, "name": "stern_bearing"}]})
    with pytest.raises(ParameterError, match="name = 'drive' is reserved"):
        multibody_params_from_dict({"components": [{**TMD, "name": "drive"}]})


def test_missing_and_bad_fields_name_the_instance():
    """A tuned mass damper needs its station, mass and stiffness; an unknown field lists the allowed ones."""
    with pytest.raises(ParameterError, match="tmd.mass_kg must be given"):
        multibody_params_from_dict({"components": [{k: v for k, v in TMD.items() if k != "mass_kg"}]})
    with pytest.raises(ParameterError, match=r"unknown parameter\(s\) \['mass'\]"):
        multibody_params_from_dict({"components": [{**TMD, "mass": 3.0}]})
    with pytest.raises(ParameterError, match="tmd.position_m = 7 lies beyond the shaft end 5 m"):
        multibody_params_from_dict({"components": [{**TMD, "position_m": 7.0}]})
    with pytest.raises(ParameterError, match="tmd.stiffness_n_m"):
        multibody_params_from_dict({"components": [{**TMD, "stiffness_n_m": -1.0}]})


def test_override_by_instance_name_api_and_dotted():
    """rb.override changes an instance by its dotted name and keeps the others; its kind cannot change."""
    p = rb.override(rb.load_params(), {"components": [TMD]})
    q = rb.override(p, {"tmd.mass_kg": 30.0}, tmd__damping_n_s_m=12.0)
    assert (q.component("tmd").mass_kg, q.component("tmd").damping_n_s_m) == (30.0, 12.0)
    assert p.component("tmd").mass_kg == 20.0  # unchanged (frozen records)
    with pytest.raises(ParameterError, match="an instance keeps its kind"):
        rb.override(p, {"tmd": {"kind": "contact_bearing"}})
    with pytest.raises(ParameterError, match=r"unknown table\(s\) \['tdm'\]"):
        rb.override(p, {"tdm.mass_kg": 1.0})


def test_toml_array_of_tables(tmp_path):
    """[[components]] in a parameter file, with nested bearing tables; a later file overrides by name."""
    f1 = tmp_path / "a.toml"
    f1.write_text('[[components]]\nkind = "tuned_mass_damper"\nname = "tmd"\nposition_m = 2.5\nmass_kg = 20.0\n'
                  'stiffness_n_m = 1e5\n\n[[components]]\nkind = "contact_bearing"\nname = "mid"\n'
                  'bearing = {aft_end_m = 2.8, length_m = 0.3, n_segments = 2}\nstave = {damping_ratio = 0.1}\n')
    f2 = tmp_path / "b.toml"
    f2.write_text('[tmd]\nmass_kg = 40.0\n\n[[components]]\nname = "mid"\nbearing = {clearance_m = 0.3e-3}\n')
    p = rb.load_params(f1, f2)
    tmd, mid = p.component("tmd"), p.component("mid")
    assert tmd.mass_kg == 40.0 and tmd.stiffness_n_m == 1e5
    assert (mid.bearing.aft_end_m, mid.bearing.length_m, mid.bearing.n_segments) == (2.8, 0.3, 2)
    assert mid.bearing.clearance_m == 0.3e-3 and mid.stave.damping_ratio == 0.1


def test_second_bearing_placement_is_checked():
    """A further bearing needs its own station, off the stern bearing, aft of the forward support."""
    with pytest.raises(ParameterError, match="mid.bearing.aft_end_m must be given"):
        multibody_params_from_dict({"mid": {"kind": "contact_bearing"}})
    with pytest.raises(ParameterError, match="overlaps the stern bearing"):
        multibody_params_from_dict({"mid": {"kind": "contact_bearing", "bearing": {"aft_end_m": 4.6}}})
    with pytest.raises(ParameterError, match="mid: forward_support.position_m"):
        multibody_params_from_dict({"mid": {"kind": "contact_bearing", "bearing": {"aft_end_m": 0.5,
                                                                                    "length_m": 0.3}}})


def test_default_serialisation_is_unchanged_and_round_trips():
    """The default model's to_dict has no 'components' key and no balance-grade keys (the committed case
    files' layout); a model with instances round-trips through to_dict / from_dict."""
    d = MultibodyParams().to_dict()
    assert "components" not in d
    layout = {k: v for k, v in dataclasses.asdict(MultibodyParams()).items() if k != "components"}
    for key in ("balance_grade_mm_s", "balance_speed_rpm"):  # written only when a grade is set
        layout["load_case"].pop(key)
    layout["operating"].pop("start")  # written only for a run-down's continued case
    for key in ("kind", "fe_n_elements", "fe_modes"):  # written only for another shaft kind or mesh
        layout["shaft"].pop(key)
    assert d == layout
    p = multibody_params_from_dict({"components": [TMD, {"kind": "contact_bearing", "name": "mid",
                                                         "bearing": {"aft_end_m": 2.8, "length_m": 0.3}}]})
    assert multibody_params_from_dict(p.to_dict()) == p
    assert rb.CaseSpec.from_dict(rb.CaseSpec(params=p).to_dict()) == rb.CaseSpec(params=p)


def test_sweep_spec_components_key_and_instance_parameters():
    """A sweep spec's [[components]] adds instances whose fields are swept by '<name>.<field>'; the
    default model's records carry no component entries (fingerprints of committed sweeps unchanged)."""
    from rotorbearing.sweep.cases import multibody_spec
    from rotorbearing.sweep.spec import parse_spec

    spec = parse_spec({"base_model": "multibody", "components": [TMD],
                       "grid": {"tmd.mass_kg": [10.0, 20.0], "operating.speed_rpm": [50.0]}})
    assert [r["swept"]["tmd.mass_kg"] for r in spec.records] == [10.0, 20.0]
    assert spec.records[1]["params"]["tmd.kind"] == "tuned_mass_damper"
    assert multibody_spec(spec.records[0]).params.component("tmd").mass_kg == 10.0
    plain = parse_spec({"base_model": "multibody", "grid": {"operating.speed_rpm": [50.0]}})
    assert not any(k.startswith("components") or k.startswith("tmd") for k in plain.records[0]["params"])
    with pytest.raises(ParameterError, match="unknown parameter of base model"):
        parse_spec({"base_model": "multibody", "grid": {"tmd.mass_kg": [10.0]}})
    with pytest.raises(ParameterError, match="component instances are for base_model = 'multibody'"):
        parse_spec({"base_model": "reduced", "components": [TMD], "grid": {"amplitude": [1.0]}})


def test_den_hartog_optimum_closed_form():
    """Den Hartog (1956, section 3.3): f_d = f / (1 + mu), zeta = sqrt(3 mu / (8 (1 + mu)^3)), written out here."""
    m, k, c = den_hartog_optimum(500.0, 20.0, 0.05)
    w = 2 * 3.141592653589793 * 20.0 / 1.05
    zeta = (3 * 0.05 / (8 * 1.05**3)) ** 0.5
    assert m == pytest.approx(25.0, rel=1e-14)
    assert k == pytest.approx(25.0 * w**2, rel=1e-14)
    assert c == pytest.approx(2 * zeta * 25.0 * w, rel=1e-14)
    assert zeta == pytest.approx(0.1273, abs=1e-4)  # the textbook value for mu = 0.05


# --------------------------------------------------------------------------- friction-law records


def _best_as_record():
    from rotorbearing.friction import fit

    b = fit.best_law()
    return b, {"kind": "stribeck", "mu0": b.mu0, "mu1": b.mu1, "a_s_m": b.a, "b_s_m": b.b}


def test_friction_law_record_from_toml_is_the_same_kernel(tmp_path):
    """A Stribeck record with the coefficients of the default fit ("best") gives the same compiled kernel
    (family code and coefficient array, bit for bit) as the name: the record is the law's data, its class
    owns the kernel family (FAMILY_STRIBECK; a quadratic record: FAMILY_POLY2)."""
    from rotorbearing.kernels.friction import FAMILY_POLY2, FAMILY_STRIBECK

    best, rec = _best_as_record()
    f = tmp_path / "law.toml"
    f.write_text("friction_law = {" + ", ".join(f"{k} = {v!r}" if not isinstance(v, str) else f'{k} = "{v}"'
                                                for k, v in rec.items()) + "}\n")
    p = rb.load_params(f)
    code, coef = p.friction_law.law().kernel()
    assert code == best.kernel()[0] == FAMILY_STRIBECK
    assert coef.tobytes() == best.kernel()[1].tobytes()
    q = rb.override(p, {"components": [{"kind": "contact_bearing", "name": "mid", "bearing": {"aft_end_m": 2.8},
                                        "friction_law": {"kind": "quadratic", "c0": 0.35, "c1": -1.9e-3,
                                                         "c2": 3e-6}}]})
    assert q.component("mid").friction_law.law().kernel()[0] == FAMILY_POLY2
    assert q.component("stern_bearing").friction_law == p.friction_law


def test_friction_law_record_checks_and_overrides():
    """Its coefficients are checked by the law's own rules; a dotted override changes one coefficient."""
    _, rec = _best_as_record()
    with pytest.raises(ParameterError, match=r"friction_law \(Stribeck\): mu0"):
        rb.override(rb.load_params(), {"friction_law": {**rec, "mu0": -1.0}})
    with pytest.raises(ParameterError, match=r"kind = 'coulomb' is not one of \['mean_speed', 'pchip', 'quadratic', 'stribeck'\]"):
        rb.override(rb.load_params(), {"friction_law": {"kind": "coulomb", "mu": 0.1}})
    with pytest.raises(ParameterError, match="friction_table = 'x.csv' is used only with friction_law = 'table'"):
        rb.override(rb.load_params(), {"friction_law": rec, "friction_table": "x.csv"})
    p = rb.override(rb.load_params(), {"friction_law": rec})
    q = rb.override(p, {"friction_law.mu0": 0.7})
    assert (q.friction_law.mu0, q.friction_law.mu1) == (0.7, rec["mu1"])
    assert multibody_params_from_dict(q.to_dict()) == q


def test_pchip_law_record_is_the_interpolation_through_its_nodes():
    """A table record (kind "pchip") is the PCHIP law through its nodes: it gives the piecewise-cubic kernel
    family, passes through every node (Fritsch-Carlson interpolates), agrees with scipy's PchipInterpolator
    between them to 1e-12, is held beyond the last node (outside = "clip"), survives the parameter record's
    round trip (lists from TOML become tuples), and refuses bad nodes by name."""
    from scipy.interpolate import PchipInterpolator

    from rotorbearing.kernels.friction import FAMILY_PIECEWISE_CUBIC

    v, mu = [0.0, 0.5, 1.4, 1.9, 4.7], [0.76, 0.43, 0.17, 0.108, 0.115]
    p = rb.override(rb.load_params(), {"friction_law": {"kind": "pchip", "v_nodes_m_s": v, "mu_nodes": mu}})
    law = p.friction_law.law()
    assert law.kernel()[0] == FAMILY_PIECEWISE_CUBIC
    assert [float(law.mu(x)) for x in v] == pytest.approx(mu, abs=1e-14)
    x = np.linspace(0.0, 4.7, 37)
    assert np.asarray(law.mu(x), dtype=float) == pytest.approx(PchipInterpolator(v, mu)(x), rel=1e-12)
    assert float(law.mu(9.0)) == pytest.approx(0.115, abs=1e-14)
    assert multibody_params_from_dict(p.to_dict()) == p
    with pytest.raises(ParameterError, match="v_nodes_m_s has 2 entries but mu_nodes has 5"):
        rb.override(p, {"friction_law.v_nodes_m_s": [0.0, 1.0]})
    with pytest.raises(ParameterError, match="friction_law.mu_nodes must be a list of numbers, got 0.3"):
        rb.override(p, {"friction_law.mu_nodes": 0.3})


def test_sweep_over_a_friction_law_coefficient(tmp_path):
    """A sweep whose base file gives the law as a record varies its coefficient by 'friction_law.mu0'."""
    from rotorbearing.sweep.cases import multibody_spec
    from rotorbearing.sweep.spec import parse_spec

    _, rec = _best_as_record()
    base = tmp_path / "base.toml"
    base.write_text("friction_law = {" + ", ".join(f"{k} = {v!r}" if not isinstance(v, str) else f'{k} = "{v}"'
                                                   for k, v in rec.items()) + "}\n")
    spec = parse_spec({"base_model": "multibody", "base_files": [str(base)], "grid": {"friction_law.mu0": [0.5, 0.6]},
                       "list": {"operating.speed_rpm": [50.0]}})
    laws = [multibody_spec(r).params.friction_law for r in spec.records]
    assert [law.mu0 for law in laws] == [0.5, 0.6] and all(law.mu1 == rec["mu1"] for law in laws)


def test_drive_kinds_are_registered():
    """drive.model names a drive kind of the registry; an unknown one lists the registered kinds."""
    from rotorbearing.multibody.drive import ImposedSpeedDrive
    from rotorbearing.multibody.drive_train import DriveTrain

    assert kind_of("imposed", role="drive").load_class() is ImposedSpeedDrive
    assert kind_of("train", role="drive").load_class() is DriveTrain
    with pytest.raises(ParameterError, match=r"drive.model = 'belt'.*'imposed', 'train'"):
        rb.override(rb.load_params(), {"drive.model": "belt"})


def test_support_sets_and_bore_mounts_are_registered_classes():
    """``forward_support.arrangement`` and ``housing.enabled`` pick classes of one family from the
    registry: the service set carries the bearings and turns the connector's Force output (minus the
    reaction, supports.py's measured -4575.5 N for +4575.5 N) into the reaction (sign -1); the
    joints of pinned-pinned give the reaction itself (+1); a fixed bore adds no component."""
    from rotorbearing.multibody.housing import BearingHousing
    from rotorbearing.multibody.registry import housing_components, supports_component
    from rotorbearing.multibody.supports import FreeFreeSupports, PinnedPinnedSupports, ServiceSupports

    p = MultibodyParams()
    service = supports_component(p)
    assert type(service) is ServiceSupports and service.carries_bearings and service.force_sign == -1.0
    pinned = supports_component(p, "pinned-pinned")
    assert type(pinned) is PinnedPinnedSupports and not pinned.carries_bearings and pinned.force_sign == 1.0
    assert type(supports_component(p, "free-free")) is FreeFreeSupports
    with pytest.raises(ParameterError, match="clamped"):
        supports_component(p, "clamped")
    assert housing_components(p) == ()
    (housing,) = housing_components(multibody_params_from_dict({"housing": {"enabled": True}}))
    assert type(housing) is BearingHousing and housing.name == "housing"
