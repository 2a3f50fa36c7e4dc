"""The named studies: one module each, run by ``rotorbearing run NAME`` and :func:`rotorbearing.run_study`.

Each module has ``main(argv=None) -> int`` (its options are those after the study name on the
command line; ``rotorbearing run NAME --help``). The repository's ``scenarios/<name>.py`` are
short scripts that call these modules.

A study writes into ``--out``; its default is a folder under :data:`RESULTS_DIR`, relative to
the current directory (``results/<study>`` when run from the repository's root, where the
committed results live).

=========================  ==========================================================
``paper-reduced``          :mod:`rotorbearing.studies.paper_reduced` (the paper's Figs 6-9)
``load-comparison``        :mod:`rotorbearing.studies.load_comparison`
``regime-map``             :mod:`rotorbearing.studies.regime_map`
``fiv-onset-map``          :mod:`rotorbearing.studies.fiv_onset_map`
``load-modulation-map``    :mod:`rotorbearing.studies.load_modulation_map`
``rig-signal``             :mod:`rotorbearing.studies.rig_signal`
``load-mechanisms``        :mod:`rotorbearing.studies.load_mechanisms`
``plausible-space``        :mod:`rotorbearing.studies.plausible_space`
=========================  ==========================================================
"""

from __future__ import annotations

import importlib
from pathlib import Path

from rotorbearing._validation import ParameterError

__all__ = ["RESULTS_DIR", "STUDIES", "load_study"]

#: Root of the studies' default output folders (relative: the current directory's ``results/``).
RESULTS_DIR = Path("results")

#: Study name -> its module (imported only when the study runs).
STUDIES = {
    "paper-reduced": "rotorbearing.studies.paper_reduced",
    "load-comparison": "rotorbearing.studies.load_comparison",
    "regime-map": "rotorbearing.studies.regime_map",
    "fiv-onset-map": "rotorbearing.studies.fiv_onset_map",
    "load-modulation-map": "rotorbearing.studies.load_modulation_map",
    "rig-signal": "rotorbearing.studies.rig_signal",
    "load-mechanisms": "rotorbearing.studies.load_mechanisms",
    "plausible-space": "rotorbearing.studies.plausible_space",
}


def load_study(name: str):
    """The module of study ``name`` (one of :data:`STUDIES`), with its ``main(argv=None) -> int``.

    Raises
    ------
    ParameterError
        ``name`` is not a study.
    """
    if name not in STUDIES:
        raise ParameterError(f"study = {name!r} is not one of {sorted(STUDIES)}")
    return importlib.import_module(STUDIES[name])
