"""The ``--quick`` / ``--preset`` options of the campaign studies, and where each preset's run goes.

One definition for every study that runs the campaign on a preset of ``models/presets/``
(load-comparison, load-mechanisms, rig-signal): ``--preset NAME`` picks the preset, ``--quick`` is the
quick preset, and without ``--out`` each preset writes into its own folder, so that no preset's run
replaces another's summary.

Without ``--preset`` a study runs :data:`CAMPAIGN_PRESET`, the model calibrated to both of the rig's
measurements, Table 1 and the Fig 3 band (``calibrated_film_tight``, the README's main job); preset
``default`` is the model's uncalibrated parameter defaults. A study run on a preset outside :data:`CALIBRATED_PRESETS` says on stderr that its model is
not consistent with Table 1 (:data:`UNCALIBRATED_NOTICE`).
"""

from __future__ import annotations

import sys
from pathlib import Path

from rotorbearing._validation import ParameterError
from rotorbearing.presets import preset_names

__all__ = ["add_preset_options", "chosen_preset", "preset_out_dir", "CAMPAIGN_PRESET", "CALIBRATED_PRESETS",
           "UNCALIBRATED_NOTICE"]

#: The preset a campaign study runs without ``--preset`` (README: the main job): the calibrated model with water
#: in the bearing (docs/water_film.md) at the 0.1 mm clearance, the one preset that meets both calibration targets,
#: Table 1 (all 11 rows in the rig's run-down) and the Fig 3 band at 87 rpm under 0.2 MPa (docs/calibration.md).
#: Until 2026-12-18 (eighth session) it was calibrated_film, which meets Table 1 but rings 40-60 Hz above the band.
CAMPAIGN_PRESET = "calibrated_film_tight"

#: The presets whose multibody model holds Table 1 within 0.02 at 22-141 rpm under 0.2 MPa in the campaign's
#: run-down (tests/test_calibration_joint.py, the film presets' run-down test; full is the main job's model,
#: tests/test_presets.py): calibrated_film (Table 1 only), the main job's calibrated_film_tight (Table 1 and the
#: band) and the main job with the convergence study's ensemble size.
CALIBRATED_PRESETS = ("calibrated_film", "calibrated_film_tight", "full")

#: Printed (stderr) when a study runs a preset outside CALIBRATED_PRESETS (README, docs/water_film.md).
UNCALIBRATED_NOTICE = ("note: preset `{preset}` is not calibrated to Table 1 (the defaults' bearing-level friction "
                       "is flat: 0.18 -> 0.14 where the rig measured 0.39 -> 0.12; the calibrated preset without "
                       "water whirls when held). The model calibrated to Table 1 and the Fig 3 band, with water in the "
                       "bearing, is preset calibrated_film_tight, which runs without --preset (README: the main job).")


def add_preset_options(parser, quick_help):
    """Add ``--quick`` (help ``quick_help``) and ``--preset`` (choices: every preset file) to ``parser``."""
    parser.add_argument("--quick", action="store_true", help=quick_help)
    parser.add_argument("--preset", default=None, choices=preset_names(),
                        help=f"preset (models/presets/<name>.toml; default: {CAMPAIGN_PRESET}, the model calibrated "
                             "to Table 1 and the Fig 3 band, or quick with --quick; preset 'default' is the model's "
                             "uncalibrated parameter defaults)")


def chosen_preset(args) -> str:
    """The preset of parsed ``args``: ``--preset``, else quick with ``--quick``, else :data:`CAMPAIGN_PRESET`.
    A preset outside :data:`CALIBRATED_PRESETS` is announced on stderr (:data:`UNCALIBRATED_NOTICE`).

    Raises
    ------
    ParameterError
        ``--quick`` with another ``--preset`` (before anything runs).
    """
    preset = args.preset or ("quick" if args.quick else CAMPAIGN_PRESET)
    if args.quick and preset != "quick":
        raise ParameterError(f"--quick runs the quick preset; got --preset {preset}")
    if preset not in CALIBRATED_PRESETS:
        print(UNCALIBRATED_NOTICE.format(preset=preset), file=sys.stderr, flush=True)
    return preset


def preset_out_dir(default_out, preset) -> Path:
    """Where a preset's run goes without ``--out``: ``default_out`` for preset ``default`` (the uncalibrated defaults),
    ``<default_out>_<preset>`` beside it for every other preset.

    Examples
    --------
    >>> preset_out_dir(Path("results/load_comparison"), "calibrated").as_posix()
    'results/load_comparison_calibrated'
    """
    default_out = Path(default_out)
    return default_out if preset == "default" else default_out.parent / f"{default_out.name}_{preset}"
