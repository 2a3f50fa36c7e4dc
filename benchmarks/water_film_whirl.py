"""Does the water film keep the calibrated model out of the backward whirl, and over which film parameters?

The calibrated preset held at a speed whirls backward under 0.2 MPa at 22-33 rpm and loses Table 1 there
(benchmarks/rundown_dwell_convergence_calibrated.md); with a 0.1 mm clearance it whirls at zero load
instead (benchmarks/rundown_dwell_convergence_calibrated_tight.md). The preset ``calibrated_film`` adds
the water between the journal and the lands (``stern_bearing.water_viscosity_pa_s`` = 1.0e-3 Pa s, the
squeeze film of :func:`rotorbearing.kernels.contact.film_force`). This script starts each case from rest
(no history), holds its record ``--hold-s`` seconds (default 2), realization 0 of the preset's ensemble,
with the film's parameters and the clearance at the ends of their ranges (:data:`VARIANTS`, factors on the
preset's values) and without water (factor 0: the calibrated preset itself), and reports per 0.2 s window
the bearing friction coefficient mu_b, the orbit's peak-to-peak size and its turns (negative: against the
spin), as benchmarks/calibrated_whirl.py does (whose worker it runs).

The ranges: water 10-30 C is 1.31e-3 to 0.80e-3 Pa s (factors 1.31 and 0.8); the land width 0.030-0.048 m
(0.75 and 1.2: the groove from 18 mm down to none); the taper gap 2-20 um (0.4 and 4); the clearance
0.1-0.5 mm (0.4 and 2, models/sweeps/sensitivity.toml).

Run: ``python benchmarks/water_film_whirl.py [--hold-s 2] [--workers 2]``; writes
``water_film_whirl.{json,md}`` beside this file (a hand-written ``## Findings`` section is kept). About
30-60 s of CPU per run.
"""

from __future__ import annotations

import sys
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

from calibrated_whirl import checked, hold_parser, markdown, run_one  # noqa: E402
from rundown_record_length import write_report  # noqa: E402

from rotorbearing.io import versions  # noqa: E402

PRESET = "calibrated_film"
#: (load case, speed [rpm]): where the calibrated presets whirled when held (under load at 22 rpm with the
#: default clearance; at zero load at 33 and 54 rpm with 0.1 mm, and with the default clearance at 54 rpm).
CASES = (("0.2mpa", 22.0), ("zero-load", 33.0), ("zero-load", 54.0))
#: Factors on the preset's stern-bearing fields (module docstring).
VARIANTS = ({}, {"water_viscosity_pa_s": 0.0}, {"water_viscosity_pa_s": 0.8}, {"water_viscosity_pa_s": 1.31},
            {"film_land_width_m": 0.75}, {"film_land_width_m": 1.2}, {"film_min_gap_m": 0.4},
            {"film_min_gap_m": 4.0}, {"clearance_m": 0.4}, {"clearance_m": 2.0})


def parse_args(argv=None):
    return checked(hold_parser(__doc__, speeds=False), argv)


def main(argv=None):
    args = parse_args(argv)
    tasks = [(PRESET, lc, n, 1.0, b, args.hold_s) for lc, n in CASES for b in VARIANTS]
    t0 = time.perf_counter()
    with ProcessPoolExecutor(max_workers=args.workers) as pool:
        runs = list(pool.map(run_one, tasks))
    res = {"script": "water_film_whirl.py", "preset": PRESET, "load_case": sorted({lc for lc, _ in CASES}),
           "cases": [list(c) for c in CASES], "hold_s": args.hold_s,
           "speeds_rpm": sorted({n for _, n in CASES}), "variants": [{"bearing_factors": b} for b in VARIANTS],
           "wall_s": time.perf_counter() - t0, "cpu_s_total": sum(r["cpu_s"] for r in runs), "runs": runs,
           "versions": versions()}
    write_report(args.out, "water_film_whirl", res,
                 markdown(res, "# The water film against the backward whirl, over the film's parameters"))
    return 0 if all(r["success"] for r in runs) else 1


if __name__ == "__main__":
    sys.exit(main())
