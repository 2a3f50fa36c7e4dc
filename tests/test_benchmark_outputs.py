"""Where the preset-aware benchmark scripts write: no preset's run replaces another's files.

Expected values: the committed names (benchmarks/rundown_dwell_convergence.{json,md} is the default
preset's study, rundown_dwell_convergence_calibrated.* the calibrated one's) and the campaign folders of
rotorbearing.studies.load_comparison.default_out_dir (tested in test_load_comparison_ensembles.py).
"""

import importlib.util
from pathlib import Path

import pytest

from rotorbearing.presets import preset_names
from rotorbearing.studies.load_comparison import default_out_dir

BENCH = Path(__file__).resolve().parents[1] / "benchmarks"


def _load(name):
    spec = importlib.util.spec_from_file_location(name, BENCH / f"{name}.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_dwell_convergence_names_its_output_per_preset_and_compares_with_that_presets_campaign():
    """Each preset gets its own report stem (default: the committed name; --smoke its own), and each is
    compared with its own committed campaign (results/load_comparison[_<preset>]/summary.json); the two
    committed studies are where these names say; an unknown preset is refused by argparse (exit 2)."""
    mod = _load("rundown_dwell_convergence")
    stems = {n: mod.report_stem(mod.parse_args(["--preset", n])) for n in preset_names()}
    assert stems["default"] == "rundown_dwell_convergence"
    assert len(set(stems.values())) == len(stems)
    assert all(stems[n] == f"rundown_dwell_convergence_{n}" for n in stems if n != "default")
    assert mod.report_stem(mod.parse_args(["--smoke"])) == "rundown_dwell_convergence_smoke"
    for n in ("default", "calibrated"):
        assert (BENCH / f"{stems[n]}.json").exists()
        path = mod.campaign_summary_path(n)
        assert path == mod.ROOT / default_out_dir(n) / "summary.json" and path.exists()
    with pytest.raises(SystemExit) as e:
        mod.parse_args(["--preset", "nonesuch"])
    assert e.value.code == 2


def test_film_assumption_variants_are_valid_models_that_each_change_one_value():
    """benchmarks/calibration_film_assumptions.py: every variant builds a valid 0.2 MPa model of preset
    calibrated_film (the parameters' own checks), and differs from the preset's in exactly the one
    [stern_bearing] value it names (the preset row none), at the ends docs/water_film.md gives: water
    0.797e-3 Pa s (30 C, the rig's, Table 1) and 1.306e-3 (10 C), lands 30 / 48 mm, taper gap 2 / 20 um,
    clearance 0.1 / 0.5 mm."""
    import dataclasses

    from rotorbearing.case.spec import preset_params

    mod = _load("calibration_film_assumptions")
    base = dataclasses.asdict(preset_params("0.2mpa", 87.0, mod.PRESET).stern_bearing)
    for name, over in mod.VARIANTS.items():
        p = preset_params("0.2mpa", 87.0, mod.PRESET, {"stern_bearing": dict(over)} if over else None)
        got = dataclasses.asdict(p.stern_bearing)
        assert {k for k in got if got[k] != base[k]} == set(over), name
        assert all(got[k] == v for k, v in over.items())
    assert mod.VARIANTS["water 30 C (the rig's)"] == {"water_viscosity_pa_s": 0.797e-3}
    assert len(mod.VARIANTS) == 9 and mod.VARIANTS["preset"] == {}
