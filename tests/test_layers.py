"""The package's layers (setup.cfg, ``[importlinter:contract:layers]``; docs/layers.md) hold.

``lint-imports`` (import-linter) checks three contracts on the import graph of the source
(every import, including those inside functions): each layer imports only from the layers
below it; no two sibling modules or packages import each other, at any depth; and the kernels,
friction laws, analysis and reduced model do not depend on Exudyn. The second test shows that
the check can fail: the same layers listed upside down must be reported broken.
"""

from __future__ import annotations

import configparser
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
SETUP_CFG = ROOT / "setup.cfg"

pytest.importorskip("importlinter", reason="import-linter is in the [test] extra")

#: The layers, top to bottom, as docs/layers.md states them.
LAYERS = ["cli", "commands", "api", "studies", "campaign | sweep", "case",
          "fiv | viewer | stability | calibration",
          "multibody | reduced", "friction | analysis | fe", "results",
          "io | plotting | presets | argparsing | ranges | units | console | interrupt",
          "_validation | _version | faults", "kernels"]


def _layers_of(cfg: configparser.ConfigParser) -> list[str]:
    return [line.strip() for line in cfg["importlinter:contract:layers"]["layers"].splitlines() if line.strip()]


def _lint_imports() -> Path:
    exe = Path(sys.executable).with_name("lint-imports")
    if not exe.exists():
        pytest.skip(f"{exe} not installed (pip install -e '.[test]')")
    return exe


def test_contract_names_the_layers_and_lint_imports_passes():
    cfg = configparser.ConfigParser()
    cfg.read(SETUP_CFG)
    assert _layers_of(cfg) == LAYERS
    assert cfg["importlinter:contract:layers"]["exhaustive"].strip() == "true"
    assert "ignore_imports" not in cfg["importlinter:contract:layers"]
    proc = subprocess.run([str(_lint_imports()), "--config", str(SETUP_CFG), "--no-cache"], cwd=ROOT,
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert "3 kept, 0 broken" in proc.stdout


def test_layers_upside_down_are_reported_broken(tmp_path):
    cfg = configparser.ConfigParser()
    cfg.read(SETUP_CFG)
    for section in [s for s in cfg.sections() if s.startswith("importlinter:contract:") and not s.endswith(":layers")]:
        cfg.remove_section(section)
    cfg["importlinter:contract:layers"]["layers"] = "\n" + "\n".join(reversed(LAYERS))
    path = tmp_path / "upside_down.cfg"
    with path.open("w") as f:
        cfg.write(f)
    proc = subprocess.run([str(_lint_imports()), "--config", str(path), "--no-cache"], cwd=ROOT,
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 1, proc.stdout + proc.stderr
    assert "BROKEN" in proc.stdout
    assert "rotorbearing.cli is not allowed to import rotorbearing.argparsing" in proc.stdout
