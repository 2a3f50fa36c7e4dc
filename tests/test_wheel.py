"""A regular (non-editable) install runs its studies: wheel -> fresh venv -> a folder outside the repository.

The wheel is built from the package's own files (``setup.cfg``, ``pyproject.toml``,
``README.md``, ``rotorbearing/``, copied into a temporary folder so that the build leaves no
``build/`` behind in the repository; pip's isolated build takes setuptools and wheel from the
package registry or its cache). It is installed into a fresh virtual environment, and from a
temporary folder outside the repository the installed ``rotorbearing`` console script runs
``rotorbearing run regime-map --quick`` (the quickest real study: the 60 x 60 Floquet map and
its benchmark against a per-point solve_ivp loop, about 7 s; ``paper-reduced --quick`` takes
45 s and ``rig-signal --quick`` 63 s on the same 2-core host), and a script reads the shipped
parameter files (presets, load cases, the paper's cases, Table 1).

Two variants:

* ``test_wheel_runs_a_study_from_elsewhere`` (default suite): the fresh venv gets the wheel with
  ``--no-deps``; its dependencies (numpy, scipy, numba, exudyn, matplotlib) come from the test
  venv's site-packages through one ``.pth`` line, because installing them takes minutes. This
  still proves that the package runs without the repository: a directory named in a ``.pth``
  file is put on ``sys.path`` but the ``.pth`` files inside it are not processed, so the test
  venv's editable hook onto the repository never runs; the test asserts that ``rotorbearing``,
  its studies and its parameter files are loaded from the fresh venv and that no module or path
  of the repository is in use.
* ``test_wheel_with_its_dependencies_from_the_registry`` (``-m slow``): the same wheel with its
  dependencies installed by pip (from the registry, through pip's cache), then the same checks.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]

#: Run inside the fresh venv: where the package, a study and the parameter files come from.
CHECK = r"""
import json, sys
import rotorbearing as rb
import rotorbearing.studies.regime_map as study
from rotorbearing.friction import load_table1
from rotorbearing.presets import MODELS_DIR, load_case_names
p = rb.load_params(load_case="0.2mpa")
print(json.dumps({
    "package": rb.__file__, "study": study.__file__, "models": str(MODELS_DIR),
    "load_cases": list(load_case_names()), "bearing_pressure_pa": p.load_case.bearing_pressure_pa,
    "reduced_cases": sorted(rb.reduced_cases()), "table1_rows": len(load_table1().speed_rpm),
    "modules": sorted({m.__file__ for m in list(sys.modules.values())
                       if (getattr(m, "__name__", "") or "").startswith("rotorbearing") and getattr(m, "__file__", None)}),
    "sys_path": sys.path, "editable_hook": [m for m in sys.modules if "__editable__" in m],
}))
"""


def _env():
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "PYTHONHOME", "VIRTUAL_ENV")}
    env.update(MPLBACKEND="Agg", OPENBLAS_NUM_THREADS="1")
    return env


def _run(cmd, cwd, timeout):
    proc = subprocess.run([str(c) for c in cmd], cwd=cwd, env=_env(), capture_output=True, text=True,
                          timeout=timeout)
    assert proc.returncode == 0, f"{cmd}: exit {proc.returncode}\n{proc.stdout[-3000:]}\n{proc.stderr[-3000:]}"
    return proc.stdout


@pytest.fixture(scope="module")
def wheel(tmp_path_factory):
    """The wheel of the package, built from a copy of its files."""
    src = tmp_path_factory.mktemp("src")
    for name in ("setup.cfg", "pyproject.toml", "README.md"):
        shutil.copy2(ROOT / name, src / name)
    shutil.copytree(ROOT / "rotorbearing", src / "rotorbearing", ignore=shutil.ignore_patterns("__pycache__"))
    dist = tmp_path_factory.mktemp("dist")
    _run([sys.executable, "-m", "pip", "wheel", str(src), "--no-deps", "-q", "-w", str(dist)], cwd=src, timeout=300)
    (whl,) = dist.glob("rotorbearing-*.whl")
    return whl


def _purelib(python):
    return Path(_run([python, "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"], cwd="/",
                     timeout=60).strip())


def _check_install(venv, elsewhere, dependencies=None):
    """The installed package runs a study and reads its parameter files, none of it from the repository.

    ``dependencies``: the one directory on ``sys.path`` allowed inside the repository (the test
    venv's site-packages of the fast variant, which lives in the clone).
    """
    bindir = venv / "bin"
    info = json.loads(_run([bindir / "python", "-c", CHECK], cwd=elsewhere, timeout=120))
    inside = str(venv.resolve())
    for key in ("package", "study", "models"):
        assert str(Path(info[key]).resolve()).startswith(inside), (key, info[key])
    assert all(str(Path(m).resolve()).startswith(inside) for m in info["modules"]), info["modules"]
    in_repo = [p for p in info["sys_path"] if p and (Path(p).resolve() == ROOT or
                                                     str(Path(p).resolve()).startswith(str(ROOT) + os.sep))]
    assert in_repo == ([] if dependencies is None else [str(dependencies)]), info["sys_path"]
    assert info["editable_hook"] == []
    assert info["load_cases"] == ["0.2mpa", "zero-load"] and info["bearing_pressure_pa"] == 0.2e6
    assert info["reduced_cases"] == ["fig6", "fig7", "fig8", "fig9"] and info["table1_rows"] == 11

    out = elsewhere / "regime_map_out"
    log = _run([bindir / "rotorbearing", "run", "regime-map", "--quick", "--out", out], cwd=elsewhere, timeout=600)
    assert "regime map 60 x 60" in log
    summary = json.loads((out / "summary.json").read_text())
    assert (summary["grid"]["n_a"], summary["grid"]["n_omega"]) == (60, 60)
    assert "benchmark" in summary and summary["benchmark"]["batched_grid"]["accuracy_ok"]
    assert {p.name for p in out.iterdir()} >= {"regime_map.npz", "regime_map.png", "summary.json"}


def test_wheel_runs_a_study_from_elsewhere(wheel, tmp_path):
    venv = tmp_path / "venv"
    _run([sys.executable, "-m", "venv", "--without-pip", venv], cwd=tmp_path, timeout=120)
    here = Path(next(p for p in sys.path if p.endswith("site-packages") and Path(p, "numpy").is_dir()))
    (_purelib(venv / "bin" / "python") / "_test_venv_dependencies.pth").write_text(f"{here}\n")
    _run([sys.executable, "-m", "pip", "--python", venv / "bin" / "python", "install", "--no-deps", "-q", wheel],
         cwd=tmp_path, timeout=300)
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    _check_install(venv, elsewhere, dependencies=here)


@pytest.mark.slow
def test_wheel_with_its_dependencies_from_the_registry(wheel, tmp_path):
    venv = tmp_path / "venv"
    _run([sys.executable, "-m", "venv", venv], cwd=tmp_path, timeout=300)
    _run([venv / "bin" / "python", "-m", "pip", "install", "-q", wheel], cwd=tmp_path, timeout=1800)
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    _check_install(venv, elsewhere)
