"""Table 1 at the bearing level over the water film's assumptions: does the calibration rest on them?

Preset ``calibrated_film`` meets Table 1 within 0.02 at all 7 negative-slope speeds under 0.2 MPa
(results/load_comparison_calibrated_film), with mu0 re-identified in this model
(benchmarks/calibration_film_mu0*.md). The film's parameters were not identified: the water's
viscosity is fresh water at 20 C, the land width, the taper gap below which the liner carries the land
and the radial clearance are assumptions (docs/water_film.md). The rig's water was at 30 C (Table 1's
test conditions, models/table1_friction.csv). benchmarks/water_film_whirl.md measured these
assumptions held at 22 rpm from rest (mu_b +-0.025); this script measures them where the calibration
is judged: the campaign's run-down 141 -> 22 rpm under 0.2 MPa (staves free, drive train), realizations
0 .. n-1 of the preset's ensemble (the campaign's own draws, without the constant-friction reference),
one parameter changed at a time (:data:`VARIANTS`), every other value the preset's. Reported per variant:
the mean mu_b over the realizations and its residual against Table 1 at each speed, the worst residual,
and whether every residual is within the calibration's 0.02.

The ``preset`` variant is the campaign itself: its mu_b equal those of the committed campaign's first
realizations at 0.2 MPa (a check of the script).

Run: ``python benchmarks/calibration_film_assumptions.py [--realizations 2] [--workers 2]
[--variants NAME ...]``; writes ``calibration_film_assumptions.{json,md}`` beside this file (a
hand-written ``## Findings`` section is kept). About 50 s of CPU per realization and variant.
"""

from __future__ import annotations

import argparse
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

from calibration_film_mu0 import PRESET, SPEEDS_RPM, TOLERANCE, _table1, residual_table, rundown_chain  # noqa: E402
from rundown_record_length import write_report  # noqa: E402

from rotorbearing.io import versions  # noqa: E402

#: Variant -> overrides of the preset's [stern_bearing] table, each at an end of the range
#: docs/water_film.md gives for it (the water at 30 C is the rig's own, Table 1's test condition).
VARIANTS = {
    "preset": {},
    "water 30 C (the rig's)": {"water_viscosity_pa_s": 0.797e-3},
    "water 10 C": {"water_viscosity_pa_s": 1.306e-3},
    "lands 30 mm": {"film_land_width_m": 0.030},
    "lands 48 mm": {"film_land_width_m": 0.048},
    "taper gap 2 um": {"film_min_gap_m": 2.0e-6},
    "taper gap 20 um": {"film_min_gap_m": 2.0e-5},
    "clearance 0.1 mm": {"clearance_m": 1.0e-4},
    "clearance 0.5 mm": {"clearance_m": 5.0e-4},
}


def parse_args(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--realizations", type=int, default=2, help="realizations per variant (>= 1; default 2)")
    p.add_argument("--workers", type=int, default=2, help="processes (>= 1; default 2)")
    p.add_argument("--variants", nargs="+", default=list(VARIANTS), choices=list(VARIANTS), metavar="NAME",
                   help=f"variants to run (default all): {', '.join(VARIANTS)}")
    p.add_argument("--out", type=Path, default=HERE)
    args = p.parse_args(argv)
    if args.workers < 1 or args.realizations < 1:
        p.error(f"--workers and --realizations must be >= 1, got {args.workers} and {args.realizations}")
    return args


def run_variant(task) -> list:
    """One variant, one realization: :func:`calibration_film_mu0.rundown_chain` with the variant's overrides."""
    name, index = task
    over = {"stern_bearing": dict(VARIANTS[name])} if VARIANTS[name] else {}
    return [{"variant": name, **row} for row in rundown_chain(over, index)]


def analyse(rows, table, realizations) -> list:
    """Per variant: mean mu_b and residual per speed, the worst residual, within tolerance (pure)."""
    out = []
    for name in dict.fromkeys(r["variant"] for r in rows):
        mine = [r for r in rows if r["variant"] == name]
        mu, res = {}, {}
        for n in SPEEDS_RPM:
            vals = [r["mu_b"] for r in mine if r["speed_rpm"] == n and r["mu_b"] is not None]
            mu[f"{n:g}"] = sum(vals) / len(vals) if len(vals) == realizations else None
            res[f"{n:g}"] = None if mu[f"{n:g}"] is None else mu[f"{n:g}"] - table[n]
        vals = [v for v in res.values() if v is not None]
        worst = max(vals, key=abs) if len(vals) == len(SPEEDS_RPM) else None
        hz = [r["stave_dominant_hz"] for r in mine if r["speed_rpm"] == 87.0 and r["stave_dominant_hz"] is not None]
        out.append({"variant": name, "overrides": VARIANTS[name], "mu_b": mu, "residuals": res,
                    "worst_residual": worst, "within_tolerance": worst is not None and abs(worst) <= TOLERANCE,
                    "stave_dominant_hz_87rpm": sum(hz) / len(hz) if hz else None,
                    "cpu_s": sum(r["cpu_s"] for r in mine)})
    return out


def markdown(res) -> str:
    lines = ["# Table 1 over the water film's assumptions (run-down, 0.2 MPa)", "",
             f"Generated by `benchmarks/calibration_film_assumptions.py` (method in its docstring). Preset "
             f"`{res['preset']}`, realizations 0-{res['realizations'] - 1} of its ensemble, one run-down "
             f"141 -> 22 rpm each; {res['wall_s']:.0f} s wall, {res['cpu_s_total']:.0f} s of CPU. Residual = mean "
             f"mu_b over the realizations - Table 1; tolerance {TOLERANCE:g}.", "",
             *residual_table(res["rows"], "variant", lambda r: r["variant"])]
    ok = [r["variant"] for r in res["rows"] if r["within_tolerance"]]
    lines += ["", f"Within 0.02 at every speed: {', '.join(ok) or 'none'} ({len(ok)} of {len(res['rows'])}).", ""]
    return "\n".join(lines)


def main(argv=None):
    args = parse_args(argv)
    table = {float(n): float(m) for n, m in zip(*_table1())}
    t0 = time.perf_counter()
    with ProcessPoolExecutor(max_workers=args.workers) as pool:
        chains = list(pool.map(run_variant, [(v, i) for v in args.variants for i in range(args.realizations)]))
    rows = [row for chain in chains for row in chain]
    res = {"preset": PRESET, "realizations": args.realizations, "speeds_rpm": list(SPEEDS_RPM),
           "tolerance": TOLERANCE, "runs": rows, "rows": analyse(rows, table, args.realizations),
           "wall_s": time.perf_counter() - t0, "cpu_s_total": sum(r["cpu_s"] for r in rows), "versions": versions()}
    write_report(args.out, "calibration_film_assumptions", res, markdown(res))
    return 0 if all(r["success"] for r in rows) else 1


if __name__ == "__main__":
    sys.exit(main())
