"""``rotorbearing run NAME``: run a named study of :mod:`rotorbearing.studies`.

Each study is a module of the package with ``main(argv=None) -> int``; the remaining
command-line arguments are passed on to it. It works the same from an editable and a
regular install (the studies and their parameter files are inside the package).
"""

from __future__ import annotations

import argparse

from rotorbearing.studies import STUDIES, load_study

#: The module of a study by name (kept under its old name for the tests and scripts that use it).
load_scenario = load_study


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
    module = load_study(args.study)
    return int(module.main(args.study_args) or 0)
