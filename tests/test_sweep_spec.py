"""Parameter sweeps: spec validation, identical summaries on every executor, resume, failures.

Expected values:

* executors: the case function is a pure function of its record, so summary.csv must be
  byte-identical on serial, local processes and a Dask LocalCluster;
* the reduced cases' physics: for the paper's zero-mean modulation det Phi = 1
  (Liouville), so away from resonance (w = 10) the multipliers are a complex pair with
  |mu| = 1 and rotation number 1/w + O((q_s A)^2); at w = 2 (principal parametric
  resonance) first-order averaging gives ln|mu| = pi eps / 4 with eps = |q_s| A
  (tests/test_reduced_floquet.py states the same rule).
"""

from __future__ import annotations

import math
import textwrap

import pytest

from rotorbearing import ParameterError
from rotorbearing.cli import main as cli_main
from rotorbearing.commands.sweep import run_sweep
from rotorbearing.io import load_json
from rotorbearing.sweep.spec import load_spec

Q_S = -0.000722545

SMALL = """
base_model = "reduced"
name = "small"
[base]
t_end_s = 12.0
[grid]
amplitude = [1.0, 10.0]
omega_rad_s = [2.0, 10.0]
"""


def _write(tmp_path, text, name="spec.toml"):
    path = tmp_path / name
    path.write_text(textwrap.dedent(text))
    return path


def test_identical_summaries_on_every_executor(tmp_path):
    """serial, processes (2) and a Dask LocalCluster (2 workers) give byte-identical summaries."""
    spec = _write(tmp_path, SMALL)
    texts = {}
    for ex in ("serial", "processes", "dask"):
        _, outcomes, summary = run_sweep(spec, tmp_path / ex, executor=ex, workers=None if ex == "serial" else 2,
                                         progress=False)
        assert [o.status for o in outcomes] == ["done"] * 4
        texts[ex] = ((tmp_path / ex / "summary.csv").read_text(), (tmp_path / ex / "summary.json").read_text())
        for f in ("spec.toml", "timings.json"):
            assert (tmp_path / ex / f).exists()
    assert texts["serial"] == texts["processes"] == texts["dask"]
    assert load_json(tmp_path / "dask" / "timings.json")["executor"] == "dask"
    res = {(c["swept"]["amplitude"], c["swept"]["omega_rad_s"]): c["result"] for c in summary["cases"]}
    # away from resonance: unit circle, rotation 1/w
    r = res[(10.0, 10.0)]
    assert r["floquet_max_modulus"] == pytest.approx(1.0, abs=1e-9)
    assert r["rotation_number"] == pytest.approx(0.1, abs=1e-6)
    assert r["regime"] in ("quasi-periodic", "periodic")
    # principal parametric resonance: ln|mu| = pi eps / 4 to O(eps^2)
    eps = abs(Q_S) * 10.0
    r = res[(10.0, 2.0)]
    assert math.log(r["floquet_max_modulus"]) / (math.pi * eps / 4) == pytest.approx(1.0, abs=10 * eps)
    assert r["regime"] == "divergent"
    header = (tmp_path / "serial" / "summary.csv").read_text().splitlines()[0]
    assert "amplitude [m]" in header and "omega_rad_s [rad/s]" in header and "x_end [m]" in header


def test_resume_runs_only_the_missing_case(tmp_path):
    """Deleting one case file: the next run recomputes only that case, the summary is unchanged."""
    spec = _write(tmp_path, SMALL)
    out = tmp_path / "out"
    run_sweep(spec, out, executor="serial", progress=False)
    before = (out / "summary.csv").read_text()
    victim = sorted((out / "cases").glob("c0002-*.json"))[0]
    victim.unlink()
    _, outcomes, _ = run_sweep(spec, out, executor="serial", progress=False)
    assert [o.status for o in outcomes] == ["cached", "cached", "done", "cached"]
    assert (out / "summary.csv").read_text() == before
    assert load_json(out / "timings.json")["n_ran"] == 1


def test_failing_case_is_isolated(tmp_path):
    """A wall-clock budget of 1e-9 s passes validation but fails in the solver: that case is an
    error (reported with its message), the others finish; the CLI exits 1."""
    spec = _write(tmp_path, """
        base_model = "reduced"
        [base]
        t_end_s = 12.0
        omega_rad_s = 10.0
        [list]
        amplitude = [1.0, 10.0, 5.0]
        max_wall_time_s = [60.0, 1e-9, 60.0]
    """)
    _, outcomes, summary = run_sweep(spec, tmp_path / "out", executor="processes", workers=2, progress=False)
    assert [o.status for o in outcomes] == ["done", "error", "done"]
    assert "wall-clock budget" in outcomes[1].error
    assert summary["n_error"] == 1 and summary["n_ok"] == 2
    assert (tmp_path / "out" / "cases" / f"{outcomes[1].case_id}.error.json").exists()
    row = [line for line in (tmp_path / "out" / "summary.csv").read_text().splitlines()
           if line.startswith(outcomes[1].case_id)][0]
    assert ",error," in row and "RuntimeError" in row
    assert cli_main(["sweep", str(spec), "--out", str(tmp_path / "cli"), "--executor", "serial",
                     "--no-progress"]) == 1


BAD_SPECS = {
    "unknown base model": ('base_model = "fem"\n[grid]\namplitude = [1.0]\n', r"base_model = 'fem'"),
    "unknown parameter": ('base_model = "reduced"\n[grid]\nomega = [1.0, 2.0]\n', r"grid\.omega: unknown parameter"),
    "empty grid": ('base_model = "reduced"\n[grid]\namplitude = []\n', r"grid\.amplitude is empty"),
    "no grid": ('base_model = "reduced"\n[base]\namplitude = 1.0\n', r"needs a non-empty \[grid\] or \[list\]"),
    "negative speed": ('base_model = "reduced"\n[grid]\nspeed_m_s = [0.83, -1.0]\n',
                       r"case 1 \(speed_m_s=-1.0\).*speed_m_s = -1 is outside.*grid\.speed_m_s\[1\]"),
    "unequal lists": ('base_model = "reduced"\n[list]\namplitude = [1.0, 2.0]\nomega_rad_s = [3.0]\n',
                      r"unequal lengths \{'amplitude': 2, 'omega_rad_s': 1\}"),
    "unknown top-level key": ('base_model = "reduced"\nexecutor = "dask"\n[grid]\namplitude = [1.0]\n',
                              r"unknown top-level key\(s\) \['executor'\]"),
    "given twice": ('base_model = "reduced"\n[base]\namplitude = 1.0\n[grid]\namplitude = [2.0]\n',
                    r"\['amplitude'\] given in both \[base\] and \[grid\]"),
    "multibody bad value": ('base_model = "multibody"\n[grid]\n"operating.speed_rpm" = [87.0, -5.0]\n',
                            r"case 1 \(operating\.speed_rpm=-5\.0\).*operating\.speed_rpm"),
    "multibody unknown": ('base_model = "multibody"\n[grid.stern_bearing]\nclearence_m = [1e-4]\n',
                          r"grid\.stern_bearing\.clearence_m: unknown parameter"),
}


@pytest.mark.parametrize("kind", sorted(BAD_SPECS))
def test_spec_errors_before_anything_runs(tmp_path, kind):
    """Each kind of spec error raises ParameterError naming the entry; no case file is written."""
    text, pattern = BAD_SPECS[kind]
    spec = _write(tmp_path, text)
    with pytest.raises(ParameterError, match=pattern):
        run_sweep(spec, tmp_path / "out", executor="serial", progress=False)
    assert not (tmp_path / "out").exists()


def test_cli_exit_2_on_bad_spec(tmp_path, capsys):
    """The CLI reports the spec error on stderr and exits with status 2."""
    spec = _write(tmp_path, BAD_SPECS["negative speed"][0])
    assert cli_main(["sweep", str(spec), "--out", str(tmp_path / "out"), "--executor", "serial"]) == 2
    assert "speed_m_s" in capsys.readouterr().err
    assert not (tmp_path / "out").exists()


def test_multibody_spec_validates_without_simulate(tmp_path):
    """A multibody grid over dotted names expands to 2 x 2 validated records with every parameter
    (defaults from the base file); the case function is not imported or run by validation."""
    spec = _write(tmp_path, """
        base_model = "multibody"
        base_files = ["stern.toml"]
        [grid]
        "operating.speed_rpm" = [50.0, 87.0]
        [grid.load_case]
        bearing_pressure_pa = [0.0, 0.2e6]
    """)
    (tmp_path / "stern.toml").write_text("[stave]\ndamping_ratio = 0.03\n")
    s = load_spec(spec)
    assert s.n_cases == 4 and s.swept_names == ["operating.speed_rpm", "load_case.bearing_pressure_pa"]
    rec = s.records[3]["params"]
    assert rec["operating.speed_rpm"] == 87.0 and rec["load_case.bearing_pressure_pa"] == 2e5
    assert rec["stave.damping_ratio"] == 0.03
    assert s.model.unit("load_case.bearing_pressure_pa") == "Pa"
    assert s.model.unit("operating.speed_rpm") == "rpm"


def test_multibody_spec_without_preset_stores_the_analysis_settings_it_is_judged_by():
    """A multibody sweep without ``preset`` (the shipped fiv_onset.toml) stores in every record the
    analysis settings and replays its cases run with: preset None, the default AnalysisSettings (the
    paper's friction band 1.1-1.6 kHz, the 10 dB detection margin) and no replays; multibody_spec
    turns the record back into exactly that specification. So a change of a default is a new case
    (another fingerprint), not a cached one judged under other settings."""
    from rotorbearing.analysis.settings import AnalysisSettings
    from rotorbearing.presets import model_path
    from rotorbearing.sweep.cases import multibody_spec
    from rotorbearing.sweep.spec import load_spec

    spec = load_spec(model_path("sweeps", "fiv_onset.toml"))
    for rec in spec.records:
        case = rec["options"]["case"]
        assert case["preset"] is None and case["replay"]["enabled"] is False
        assert case["analysis"]["band_hz"] == [1100.0, 1600.0]
        assert case["analysis"]["detection"]["margin_db"] == 10.0
    cs = multibody_spec(spec.records[0])
    assert cs.analysis == AnalysisSettings() and cs.replay.enabled is False and cs.preset is None
    changed = dict(spec.records[0], options={**spec.records[0]["options"], "case": {
        **spec.records[0]["options"]["case"], "analysis": {**AnalysisSettings().to_dict(), "lateral_max_hz": 700.0}}})
    assert multibody_spec(changed).analysis.lateral_max_hz == 700.0
