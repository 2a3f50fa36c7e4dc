"""The ``--quick`` / ``--preset`` options of the campaign studies, and where each preset's run goes.

One definition for every study that runs the campaign on a preset of ``models/presets/``
(load-comparison, load-mechanisms): ``--preset NAME`` picks the preset, ``--quick`` is the quick
preset, and without ``--out`` each preset writes into its own folder, so that no preset's run
replaces another's summary.
"""

from __future__ import annotations

import sys
from pathlib import Path

from rotorbearing._validation import ParameterError
from rotorbearing.presets import preset_names

__all__ = ["add_preset_options", "chosen_preset", "preset_out_dir", "UNCALIBRATED_NOTICE"]

#: Printed (stderr) when a study runs the default preset because none was named: that model is not
#: calibrated, and the calibrated one is a preset of its own (README, docs/water_film.md).
UNCALIBRATED_NOTICE = ("note: no --preset given, so this runs preset `default`, the model's uncalibrated defaults "
                       "(its bearing-level friction is flat against Table 1: 0.18 -> 0.14 where the rig measured "
                       "0.39 -> 0.12). The model calibrated to Table 1, with water in the bearing, is "
                       "--preset calibrated_film (README: the main job).")


def add_preset_options(parser, quick_help):
    """Add ``--quick`` (help ``quick_help``) and ``--preset`` (choices: every preset file) to ``parser``."""
    parser.add_argument("--quick", action="store_true", help=quick_help)
    parser.add_argument("--preset", default=None, choices=preset_names(),
                        help="preset (models/presets/<name>.toml; default: default, the uncalibrated model, or "
                             "quick with --quick; the calibrated model: calibrated_film)")


def chosen_preset(args) -> str:
    """The preset of parsed ``args``: ``--preset``, else quick with ``--quick``, else default.

    Raises
    ------
    ParameterError
        ``--quick`` with another ``--preset`` (before anything runs).
    """
    preset = args.preset or ("quick" if args.quick else "default")
    if args.quick and preset != "quick":
        raise ParameterError(f"--quick runs the quick preset; got --preset {preset}")
    if args.preset is None and not args.quick:
        print(UNCALIBRATED_NOTICE, file=sys.stderr, flush=True)
    return preset


def preset_out_dir(default_out, preset) -> Path:
    """Where a preset's run goes without ``--out``: ``default_out`` for the default preset (the README's),
    ``<default_out>_<preset>`` beside it for every other preset.

    Examples
    --------
    >>> preset_out_dir(Path("results/load_comparison"), "calibrated").as_posix()
    'results/load_comparison_calibrated'
    """
    default_out = Path(default_out)
    return default_out if preset == "default" else default_out.parent / f"{default_out.name}_{preset}"
