"""Is the calibrated model's low-speed backward whirl under load a time-step artefact, or one of the liner damping?

benchmarks/rundown_dwell_convergence_calibrated.md found that the calibrated preset, held 2 s per speed
in the run-down, whirls backward under 0.2 MPa at 22-33 rpm and its mu_b collapses. This script starts
each speed from rest (no history), holds its record ``--hold-s`` seconds (default 2), realization 0 of the
preset's ensemble, at the preset's time step and at half of it, and at the preset's step with the stern
bearing's radial contact damping (``stern_bearing.contact_damping_ratio_s``, c = ratio x k, 1e-4 s: an
assumption, loss factor about 0.03 at the 50 Hz of the whirl) 3 and 10 times larger (10 x: loss factor
about 0.3, above the polymer liner's 0.04-0.2 of models/liners.toml), and with the radial clearance and the
liner stiffness at the ends of their sensitivity ranges (:data:`VARIANTS`), and reports per 0.2 s window
the bearing friction coefficient mu_b, the orbit's peak-to-peak size and its turns (negative: against the
spin) from :func:`rotorbearing.analysis.stave_regime` metrics (the dwell study's window statistics).

Run: ``python benchmarks/calibrated_whirl.py [--speeds 22 33] [--hold-s 2] [--workers 2]``; writes
``calibrated_whirl.{json,md}`` beside this file (a hand-written ``## Findings`` section is kept).
About 30-50 s of CPU per run at 33 rpm and the default step, twice that at half of it.
"""

from __future__ import annotations

import argparse
import dataclasses
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

from rundown_dwell_convergence import WINDOW_S, held_specs  # noqa: E402
from rundown_record_length import window_stats, write_report  # noqa: E402

from rotorbearing.case.ensemble import preset_ensemble  # noqa: E402
from rotorbearing.case.rundown import run_rundown  # noqa: E402
from rotorbearing.io import versions  # noqa: E402

PRESET = "calibrated"
LOAD = "0.2mpa"
#: The variants: (time-step factor, {stern_bearing field: factor}) on the preset's values. Clearance and liner
#: stiffness span the ranges of the one-at-a-time sensitivity (models/sweeps/sensitivity.toml: 0.1-0.5 mm,
#: 1e8-2.5e9 N/m^2), as does the contact damping (1e-5-1e-3 s; 10 x is its top).
VARIANTS = ((1.0, {}), (0.5, {}), (1.0, {"contact_damping_ratio_s": 3.0}), (1.0, {"contact_damping_ratio_s": 10.0}),
            (1.0, {"clearance_m": 0.4}), (1.0, {"clearance_m": 2.0}),
            (1.0, {"liner_stiffness_n_m2": 0.2}), (1.0, {"liner_stiffness_n_m2": 5.0}))
KEYS = ("mu_b", "orbit_ptp_y_um", "orbit_ptp_z_um", "orbit_turns")


def hold_parser(doc, *, speeds=True):
    """The options of a whirl study: ``--speeds`` (if ``speeds``), ``--hold-s``, ``--workers``, ``--out``;
    :func:`checked` validates them."""
    p = argparse.ArgumentParser(description=doc.splitlines()[0])
    if speeds:
        p.add_argument("--speeds", type=float, nargs="+", default=[22.0, 33.0], help="shaft speeds [rpm]")
    p.add_argument("--hold-s", type=float, default=2.0, help="record held at each speed [s] (default 2)")
    p.add_argument("--workers", type=int, default=2, help="processes (>= 1; default 2)")
    p.add_argument("--out", type=Path, default=HERE)
    return p


def checked(p, argv=None):
    """Parse ``argv`` with the parser of :func:`hold_parser`; exit 2 naming a bad value."""
    args = p.parse_args(argv)
    if args.workers < 1:
        p.error(f"--workers must be >= 1, got {args.workers}")
    if not WINDOW_S <= args.hold_s <= 10.0:
        p.error(f"--hold-s must lie in [{WINDOW_S:g}, 10] s, got {args.hold_s}")
    if any(not 22.0 <= n <= 141.0 for n in getattr(args, "speeds", ())):
        p.error(f"--speeds must lie in [22, 141] rpm (the campaign's range), got {args.speeds}")
    return args


def parse_args(argv=None):
    return checked(hold_parser(__doc__), argv)


def run_one(task) -> dict:
    """One speed from rest of ``preset`` and ``load`` at ``factor`` x the preset's step and the stern bearing's
    fields times ``scales``: its 0.2 s windows. ``task = (preset, load, speed, factor, scales, hold)``."""
    preset, load, speed, factor, scales, hold = task
    settings = dataclasses.replace(preset_ensemble(preset), realizations=1)
    (spec,) = held_specs(preset, load, [speed], hold, settings, 0)
    solver = dataclasses.replace(spec.params.solver, step_s=spec.params.solver.step_s * factor)
    sb = spec.params.stern_bearing
    bearing = dataclasses.replace(sb, **{k: getattr(sb, k) * f for k, f in scales.items()})
    spec = spec.replace(params=dataclasses.replace(spec.params, solver=solver, stern_bearing=bearing))
    t0 = time.process_time()
    result = run_rundown([spec], start="previous").results[0]
    cpu = time.process_time() - t0
    ok = result.run is not None and result.success
    windows = window_stats(result, result.spec, [WINDOW_S])[f"{WINDOW_S:g}"] if ok else []
    return {"load_case": load, "speed_rpm": speed, "step_factor": factor, "step_s": solver.step_s,
            "bearing_factors": scales, "water_viscosity_pa_s": bearing.water_viscosity_pa_s,
            "contact_damping_ratio_s": bearing.contact_damping_ratio_s, "clearance_m": bearing.clearance_m,
            "liner_stiffness_n_m2": bearing.liner_stiffness_n_m2, "success": bool(ok), "cpu_s": cpu,
            "windows": [{"start_s": w["start_s"], **{k: w[k] for k in KEYS}} for w in windows]}


def _label(run) -> str:
    """A column's heading: what the variant changes (the preset's values otherwise)."""
    parts = [f"step {run['step_s']:g} s"] if run["step_factor"] != 1.0 else []
    parts += [f"{k} x {f:g}" for k, f in run["bearing_factors"].items()]
    return ", ".join(parts) or "preset"


def cases(res) -> list:
    """The (load case, speed [rpm]) of the report's sections: ``res["load_case"]`` a name (one load, every
    speed of ``res["speeds_rpm"]``) or ``res["cases"]``, a list of [load, speed] pairs."""
    if isinstance(res["load_case"], str):
        return [(res["load_case"], s) for s in res["speeds_rpm"]]
    return [(lc, float(n)) for lc, n in res["cases"]]


def markdown(res, title="# The calibrated model's backward whirl under load against the time step and the liner "
             "damping") -> str:
    lines = [title, "",
             f"Generated by `benchmarks/{res.get('script', 'calibrated_whirl.py')}` (method in its docstring). "
             f"Preset `{res['preset']}`, "
             f"{res['load_case'] if isinstance(res['load_case'], str) else 'both loads'}, each speed from rest, realization 0, {res['hold_s']:g} s held; "
             f"{res['wall_s']:.0f} s wall, {res['cpu_s_total']:.0f} s of CPU. Per 0.2 s window: mu_b [-], orbit "
             "peak to peak y / z [um], orbit turns (negative: against the spin); a column per variant (what it changes "
             "of the stern bearing, as a factor on the preset's value).", ""]
    for load, speed in cases(res):
        runs = [r for r in res["runs"] if r["speed_rpm"] == speed and r.get("load_case", res["load_case"]) == load]
        head = "| window [s] | " + " | ".join(_label(r) for r in runs) + " |"
        title = f"{speed:g} rpm" if isinstance(res["load_case"], str) else f"{load}, {speed:g} rpm"
        lines += [f"## {title}", "", head, "|---" * (len(runs) + 1) + "|"]
        n = max((len(r["windows"]) for r in runs), default=0)
        for k in range(n):
            cells = []
            for r in runs:
                w = r["windows"][k] if k < len(r["windows"]) else None
                cells.append("-" if w is None else
                             f"{w['mu_b']:.3f}, {w['orbit_ptp_y_um']:.0f} / {w['orbit_ptp_z_um']:.0f}, "
                             f"{w['orbit_turns']:+.1f}")
            start = next(r["windows"][k]["start_s"] for r in runs if k < len(r["windows"]))
            lines.append(f"| {start:.1f}-{start + 0.2:.1f} | " + " | ".join(cells) + " |")
        lines.append("")
    return "\n".join(lines)


def main(argv=None):
    args = parse_args(argv)
    tasks = [(PRESET, LOAD, float(n), f, b, args.hold_s) for n in args.speeds for f, b in VARIANTS]
    t0 = time.perf_counter()
    with ProcessPoolExecutor(max_workers=args.workers) as pool:
        runs = list(pool.map(run_one, tasks))
    res = {"preset": PRESET, "load_case": LOAD, "hold_s": args.hold_s, "speeds_rpm": [float(n) for n in args.speeds],
           "variants": [{"step_factor": f, "bearing_factors": b} for f, b in VARIANTS], "wall_s": time.perf_counter() - t0,
           "cpu_s_total": sum(r["cpu_s"] for r in runs), "runs": runs, "versions": versions()}
    write_report(args.out, "calibrated_whirl", res, markdown(res))
    return 0 if all(r["success"] for r in runs) else 1


if __name__ == "__main__":
    sys.exit(main())
