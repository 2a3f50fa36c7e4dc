"""The local law's static coefficient mu0 re-identified in the multibody model with water in the bearing.

The joint calibration (models/calibration.toml) identified the local Stribeck law and the stave with the
stave-level model (calibration.joint, eq. (1)): the journal held still. In the multibody model the water
film (preset ``calibrated_film``) quiets the journal's lateral motion, and mu_b at 22-33 rpm rises by
0.009-0.016 over the film-free model (from rest, scenarios/calibration_multibody.py), so that 27 rpm
leaves Table 1's 0.02 (+0.027). Table 1 is a calibration target, so this script re-identifies one
parameter of the local law against it in the multibody model itself: a scan of mu0 (the other law and
stave parameters held at the joint fit), each point the calibration scenario's ensemble from rest
(``--realizations`` per speed, 0.2 MPa, staves free, drive train, the preset's 0.2 s record) at Table 1's
7 negative-slope speeds. Reported per mu0: mu_b and its residual at each speed, the worst residual, and
the analysed stave's dominant frequency at 87 rpm (the Fig 3 band, the calibration's second target, is
1.1-1.6 kHz). The consistent set is the mu0 interval over which every residual is within 0.02 (the
issue's tolerance), bracketed by the scan's points.

``--protocol rundown``: the rig's protocol instead, as the campaign runs it (Table 1 was measured in a
slow run-down): each realization one run-down 141 -> 22 rpm, every speed from the previous speed's final
state (``case.rundown``), the realizations those of the preset's ensemble (the campaign's own, without
the constant-friction reference); writes ``calibration_film_mu0_rundown.{json,md}``.

``--clearance-m C`` (run-down only): the scan at another radial clearance than the preset's assumed
0.25 mm (benchmarks/calibration_film_assumptions.md: the clearance moves Table 1's residuals to the
0.02), so that the consistent mu0 set is given over the clearance's range, not at one assumed value;
writes ``calibration_film_mu0_rundown_clearance_<C in mm>mm.{json,md}``.

Run: ``python benchmarks/calibration_film_mu0.py [--mu0 0.804 0.795 ...] [--realizations 2] [--workers 2]
[--protocol rest|rundown] [--clearance-m C]``; writes ``calibration_film_mu0.{json,md}`` beside this file (a hand-written
``## Findings`` section is kept). About 5 s of CPU per realization and speed.
"""

from __future__ import annotations

import argparse
import functools
import importlib.util
import json
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

from rundown_record_length import write_report  # noqa: E402

from rotorbearing.calibration.record import load_calibration  # noqa: E402
from rotorbearing.io import versions  # noqa: E402
from rotorbearing.presets import read_preset  # noqa: E402

PRESET = "calibrated_film"
SPEEDS_RPM = (22.0, 27.0, 33.0, 43.0, 54.0, 87.0, 141.0)
TOLERANCE = 0.02
DEFAULT_MU0 = (0.804, 0.795, 0.790, 0.785, 0.780, 0.775)


@functools.lru_cache(maxsize=1)
def _scenario():
    """scenarios/calibration_multibody.py as a module, loaded once per process."""
    path = HERE.parent / "scenarios" / "calibration_multibody.py"
    spec = importlib.util.spec_from_file_location("calibration_multibody", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def parse_args(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--mu0", type=float, nargs="+", default=list(DEFAULT_MU0), help="static coefficients [-]")
    p.add_argument("--realizations", type=int, default=2, help="realizations per speed (>= 1; default 2)")
    p.add_argument("--workers", type=int, default=2, help="processes (>= 1; default 2)")
    p.add_argument("--protocol", choices=("rest", "rundown"), default="rest",
                   help="each speed from rest (default, the calibration scenario's) or the campaign's run-down")
    p.add_argument("--clearance-m", type=float, default=None, metavar="C",
                   help="radial clearance [m] of the scan (run-down only; default: the preset's)")
    p.add_argument("--merge", type=Path, nargs="+", default=[], metavar="JSON",
                   help="earlier outputs of this script (same protocol) whose points join this run's")
    p.add_argument("--out", type=Path, default=HERE)
    args = p.parse_args(argv)
    if args.workers < 1 or args.realizations < 1:
        p.error(f"--workers and --realizations must be >= 1, got {args.workers} and {args.realizations}")
    if args.clearance_m is not None and args.protocol != "rundown":
        p.error("--clearance-m needs --protocol rundown")
    if args.clearance_m is not None and not 2e-5 <= args.clearance_m <= 2e-3:
        p.error(f"--clearance-m must lie in [2e-05, 0.002] m, got {args.clearance_m:g}")
    law = read_preset(PRESET)["params"]["friction_law"]
    if any(not law["mu1"] < m <= 1.5 for m in args.mu0):
        p.error(f"--mu0 must lie in ({law['mu1']}, 1.5] (above the preset's mu1), got {args.mu0}")
    return args


def run_point(task) -> dict:
    """One mu0 at one speed: the scenario's ensemble point with the preset's law at that mu0."""
    mu0, speed, realizations = task
    law = dict(read_preset(PRESET)["params"]["friction_law"], mu0=float(mu0))
    point = _scenario().multibody_point(speed, PRESET, {"friction_law": law}, realizations)
    return {"mu0": float(mu0), **{k: point[k] for k in ("speed_rpm", "completed", "cpu_s", "multibody_mu_b",
                                                         "multibody_mu_b_ci95", "stave_dominant_hz",
                                                         "stick_fraction")}}


def rundown_chain(overrides, index, preset=PRESET) -> list:
    """Realization ``index`` of ``preset``'s ensemble with parameter ``overrides`` (nested tables): the
    run-down 141 -> 22 rpm under 0.2 MPa (no constant-friction reference), per speed its mu_b and the
    analysed stave's dominant frequency (``index``, ``speed_rpm``, ``success``, ``mu_b``,
    ``stave_dominant_hz``, ``cpu_s``)."""
    from rotorbearing.case.ensemble import bearing_friction_coefficient, preset_ensemble, realization_spec
    from rotorbearing.case.rundown import run_rundown, rundown_specs
    from rotorbearing.case.spec import CaseOutputs

    settings = preset_ensemble(preset)
    specs = rundown_specs(preset, "0.2mpa", sorted(SPEEDS_RPM, reverse=True), overrides,
                          outputs=CaseOutputs(reference=False))
    t0 = time.process_time()
    chain = run_rundown([realization_spec(s, settings, index)[0] for s in specs])
    cpu = time.process_time() - t0
    return [{"index": index, "speed_rpm": r.spec.speed_rpm, "success": bool(r.success),
             "mu_b": bearing_friction_coefficient(r) if r.success else None,
             "stave_dominant_hz": r.summary.stave_dominant_hz, "cpu_s": cpu / len(specs)} for r in chain.results]


def run_chain(task) -> list:
    """One mu0, one realization of the preset's ensemble (:func:`rundown_chain` with the law at that mu0 and,
    when given, the radial clearance [m])."""
    mu0, index, clearance_m = task
    over = {"friction_law": dict(read_preset(PRESET)["params"]["friction_law"], mu0=float(mu0))}
    if clearance_m is not None:
        over["stern_bearing"] = {"clearance_m": float(clearance_m)}
    return [{"mu0": float(mu0), **row} for row in rundown_chain(over, index)]


def rundown_points(chains) -> list:
    """Per (mu0, speed): the realizations' mean mu_b with its 95 % interval, as the scan's points."""
    from rotorbearing.analysis.stats import mean_interval

    rows = [p for chain in chains for p in chain]
    out = []
    for mu0 in sorted({p["mu0"] for p in rows}, reverse=True):
        for n in SPEEDS_RPM:
            mine = [p for p in rows if p["mu0"] == mu0 and p["speed_rpm"] == n]
            mus = [p["mu_b"] for p in mine if p["mu_b"] is not None]
            hz = [p["stave_dominant_hz"] for p in mine if p["stave_dominant_hz"] is not None]
            ci = mean_interval(mus).to_dict() if mus else None
            out.append({"mu0": mu0, "speed_rpm": n, "completed": len(mus), "cpu_s": sum(p["cpu_s"] for p in mine),
                        "multibody_mu_b": ci["mean"] if ci else None, "multibody_mu_b_ci95": ci["ci95"] if ci else None,
                        "stave_dominant_hz": sum(hz) / len(hz) if hz else None, "stick_fraction": None})
    return out


def analyse(points, table) -> list:
    """Per mu0: residuals per speed, the worst, and the 87-rpm stave frequency."""
    out = []
    for mu0 in sorted({p["mu0"] for p in points}, reverse=True):
        mine = {p["speed_rpm"]: p for p in points if p["mu0"] == mu0}
        res = {f"{n:g}": (None if mine[n]["multibody_mu_b"] is None else mine[n]["multibody_mu_b"] - table[n])
               for n in SPEEDS_RPM}
        vals = [r for r in res.values() if r is not None]
        worst = max(vals, key=abs) if len(vals) == len(SPEEDS_RPM) else None
        out.append({"mu0": mu0, "residuals": res, "worst_residual": worst,
                    "within_tolerance": worst is not None and abs(worst) <= TOLERANCE,
                    "stave_dominant_hz_87rpm": mine[87.0]["stave_dominant_hz"]})
    return out


def consistent_interval(rows) -> dict:
    """The scanned mu0 values within tolerance, and the brackets of the interval they span."""
    ok = sorted(r["mu0"] for r in rows if r["within_tolerance"])
    allv = sorted(r["mu0"] for r in rows)
    if not ok:
        return {"within": [], "lower_bracket": None, "upper_bracket": None}
    below = [m for m in allv if m < ok[0]]
    above = [m for m in allv if m > ok[-1]]
    return {"within": ok, "lower_bracket": [below[-1] if below else None, ok[0]],
            "upper_bracket": [ok[-1], above[0] if above else None]}


def merged(res, earlier, table) -> dict:
    """``res`` with the points of ``earlier`` outputs (same protocol and realizations; a scan refined in steps)
    joined, this run's points winning at a repeated mu0, and the rows, consistent set and totals recomputed."""
    points, runs = list(res["points"]), list(res["runs"])
    mine = {p["mu0"] for p in points}
    for old in earlier:
        if old.get("clearance_m") != res.get("clearance_m"):
            raise SystemExit(f"--merge: an output at clearance {old.get('clearance_m')}, this run at "
                             f"{res.get('clearance_m')}")
        if old.get("protocol", "rest") != res["protocol"] or old["realizations"] != res["realizations"]:
            raise SystemExit(f"--merge: an output of protocol {old.get('protocol', 'rest')!r} with "
                             f"{old['realizations']} realizations, this run {res['protocol']!r} / {res['realizations']}")
        points += [p for p in old["points"] if p["mu0"] not in mine]
        runs += old.get("runs", [{"mu0": sorted({p["mu0"] for p in old["points"]}, reverse=True),
                                  "wall_s": old["wall_s"], "cpu_s": old["cpu_s_total"]}])
    rows = analyse(points, table)
    return {**res, "points": points, "rows": rows, "consistent": consistent_interval(rows), "runs": runs,
            "wall_s": sum(r["wall_s"] for r in runs), "cpu_s_total": sum(r["cpu_s"] for r in runs)}


def residual_table(rows, label, cell) -> list:
    """Markdown lines of a residual table: a row per entry of ``rows`` (``residuals`` per speed,
    ``worst_residual``, ``within_tolerance``, ``stave_dominant_hz_87rpm``), its first column headed ``label``
    and filled by ``cell(row)``."""
    lines = [f"| {label} | " + " | ".join(f"{n:g} rpm" for n in SPEEDS_RPM) + " | worst | within 0.02 | stave at 87 rpm [Hz] |",
             "|---" * (len(SPEEDS_RPM) + 4) + "|"]
    for r in rows:
        cells = ["-" if r["residuals"][f"{n:g}"] is None else f"{r['residuals'][f'{n:g}']:+.4f}" for n in SPEEDS_RPM]
        worst = "-" if r["worst_residual"] is None else f"{r['worst_residual']:+.4f}"
        hz = "-" if r["stave_dominant_hz_87rpm"] is None else f"{r['stave_dominant_hz_87rpm']:.0f}"
        lines.append(f"| {cell(r)} | " + " | ".join(cells) + f" | {worst} | {'yes' if r['within_tolerance'] else 'no'}"
                     f" | {hz} |")
    return lines


def markdown(res) -> str:
    lines = ["# The local law's mu0 re-identified in the multibody model with the water film", "",
             f"Generated by `benchmarks/calibration_film_mu0.py` (method in its docstring). Preset `{res['preset']}`"
             + ("" if res.get("clearance_m") is None else f" with the radial clearance at {1e3 * res['clearance_m']:g} mm")
             + ", "
             f"0.2 MPa, {'from rest' if res.get('protocol', 'rest') == 'rest' else 'run-down 141 -> 22 rpm'}, "
             f"{res['realizations']} realization(s) per speed; {res['wall_s']:.0f} s wall, "
             f"{res['cpu_s_total']:.0f} s of CPU. Residual = multibody mu_b - Table 1; tolerance "
             f"{TOLERANCE:g}.", "",
             *residual_table(res["rows"], "mu0", lambda r: f"{r['mu0']:.3f}")]
    c = res["consistent"]
    lines += ["", f"Scanned mu0 within the tolerance: {', '.join(f'{m:.3f}' for m in c['within']) or 'none'}"
              + ("" if not c["within"] else f"; the interval's lower end lies in {c['lower_bracket']}, its upper end "
                 f"in {c['upper_bracket']} (None: not bracketed by the scan)."), ""]
    return "\n".join(lines)


def main(argv=None):
    args = parse_args(argv)
    rec = load_calibration()
    table = {float(n): float(m) for n, m in zip(*_table1())}
    t0 = time.perf_counter()
    with ProcessPoolExecutor(max_workers=args.workers) as pool:
        if args.protocol == "rest":
            points = list(pool.map(run_point, [(m, n, args.realizations) for m in args.mu0 for n in SPEEDS_RPM]))
        else:
            points = rundown_points(list(pool.map(run_chain, [(m, i, args.clearance_m) for m in args.mu0
                                                                for i in range(args.realizations)])))
    res = {"preset": PRESET, "protocol": args.protocol, "calibration_record": rec.to_dict(),
           **({} if args.clearance_m is None else {"clearance_m": args.clearance_m}),
           "realizations": args.realizations, "speeds_rpm": list(SPEEDS_RPM), "tolerance": TOLERANCE,
           "points": points, "runs": [{"mu0": sorted(set(args.mu0), reverse=True), "wall_s": time.perf_counter() - t0,
                                       "cpu_s": sum(p["cpu_s"] for p in points)}], "versions": versions()}
    res = merged(res, [json.loads(path.read_text()) for path in args.merge], table)
    stem = "calibration_film_mu0" + ("" if args.protocol == "rest" else "_rundown") + (
        "" if args.clearance_m is None else f"_clearance_{1e3 * args.clearance_m:g}mm")
    write_report(args.out, stem, res, markdown(res))
    return 0 if all(p["completed"] == args.realizations for p in points) else 1


def _table1():
    from rotorbearing.friction.table import load_table1

    t = load_table1()
    keep = [i for i, n in enumerate(t.speed_rpm) if float(n) in SPEEDS_RPM]
    return [float(t.speed_rpm[i]) for i in keep], [float(t.mu[i]) for i in keep]


if __name__ == "__main__":
    sys.exit(main())
