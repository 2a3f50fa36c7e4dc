"""``rotorbearing run NAME``: run a named study from ``scenarios/``.

Each study is a script ``scenarios/<name>.py`` with ``main(argv=None) -> int``;
the remaining command-line arguments are passed on to it.
"""

from __future__ import annotations

import argparse
import importlib.util
from pathlib import Path

from rotorbearing._validation import ParameterError

#: Study name -> script in scenarios/.
STUDIES = {
    "paper-reduced": "paper_reduced_cases.py",
    "load-comparison": "load_comparison.py",
    "regime-map": "regime_map.py",
    "fiv-onset-map": "fiv_onset_map.py",
    "load-modulation-map": "load_modulation_map.py",
    "rig-signal": "rig_signal.py",
    "load-mechanisms": "load_mechanisms.py",
}

SCENARIO_DIR = Path(__file__).resolve().parents[2] / "scenarios"


def load_scenario(name: str):
    """Import and return the scenario module for study ``name``."""
    if name not in STUDIES:
        raise ParameterError(f"study = {name!r} is not one of {sorted(STUDIES)}")
    path = SCENARIO_DIR / STUDIES[name]
    if not path.exists():
        raise ParameterError(
            f"study {name!r}: script {path} not found (install the package from a clone "
            "with `pip install -e .` so that scenarios/ sits beside it)"
        )
    spec = importlib.util.spec_from_file_location(f"rotorbearing_scenario_{path.stem}", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def add_parser(sub):
    p = sub.add_parser(
        "run",
        help="run a named study (paper-reduced, load-comparison, regime-map, fiv-onset-map, load-modulation-map, "
             "rig-signal, load-mechanisms)",
        description="Run a named study; options after the name go to the study (try NAME --help).",
    )
    p.add_argument("study", help=f"one of {', '.join(STUDIES)}")
    p.add_argument("study_args", nargs=argparse.REMAINDER, help="options passed to the study")
    p.set_defaults(func=run)


def run(args) -> int:
    module = load_scenario(args.study)
    return int(module.main(args.study_args) or 0)
