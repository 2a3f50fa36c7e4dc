"""Multibody check of the calibration: mu_b of the calibrated preset at Table 1's speeds.

For each speed, an ensemble (:func:`rotorbearing.case.ensemble.run_ensemble`: start-up ramp and record
start drawn per realization, seeded) of the ``calibrated`` preset (``models/presets/calibrated.toml``: the
set of ``models/calibration.toml``, the drive train, staves free, the calibration's sub-step tolerance)
under the 0.2 MPa load case, each realization run through :func:`rotorbearing.case.run_case` without the
constant-friction reference and without replays (``--protocol rundown``: realization i is instead one
run-down over the speeds from the fastest, every speed from the previous one's final state, as the rig
recorded Table 1). ``--preset`` and ``--friction-law`` choose another model or local law. Measured: the
bearing-level coefficient
``mu_b = mean friction torque / (R x mean total normal force)`` over the record
(:func:`rotorbearing.case.ensemble.bearing_friction_coefficient`) as the ensemble mean with its 95 %
interval, per realization its value over the record's four quarters (its drift), the analysed stave's
amplitude and dominant frequency, the stick fraction (time share of ``|sliding speed| < v_reg``, weighted
by the segments' normal forces) and the mean spin rate over the nominal. Beside it the stave-level
prediction, eq. (1) of :mod:`rotorbearing.calibration.joint`, at the same speeds and at Table 1's rows
above 141 rpm.

Writes ``summary.json`` and ``mu_b_vs_table1.png`` into ``--out`` (default
``results/calibration_multibody``). ``--quick``: 87 rpm only, one realization, a 0.05 s record. About
6 s of CPU per realization with the preset's 0.2 s record (measured on the shared 2-core machine).
"""

from __future__ import annotations

import argparse
import dataclasses
import sys
import time
from pathlib import Path

import numpy as np

from rotorbearing._validation import ParameterError, check_choice
from rotorbearing.calibration.joint import bearing_mean
from rotorbearing.calibration.plot import plot_mu_b_against_table1
from rotorbearing.calibration.inverse import PARAMETER_NAMES
from rotorbearing.calibration.record import load_calibration, record_theta, record_use
from rotorbearing.case import CaseOutputs, CaseSpec
from rotorbearing.case.ensemble import EnsembleSettings, bearing_friction_coefficient, ensemble_summary, run_ensemble
from rotorbearing.friction import load_table1
from rotorbearing.io import save_figure, save_json
from rotorbearing.multibody.friction_law import params_friction_law
from rotorbearing.presets import preset_names
from rotorbearing.units import rpm_to_surface_speed

FIT_SPEEDS_RPM = (22.0, 27.0, 33.0, 43.0, 54.0, 87.0, 141.0)

#: --protocol: every speed from rest; a run-down from the fastest speed started from rest, or in steady sliding.
PROTOCOLS = ("rest", "rundown", "rundown_sliding")


def stick_fraction(run, v_reg_m_s) -> float:
    """Force-weighted share of samples with ``|sliding speed| < v_reg`` over all segments [-]."""
    s = np.abs(np.asarray(run.signals["sliding_speed"]))
    n = np.clip(np.asarray(run.signals["normal_force"]), 0.0, None)
    return float(np.sum(n * (s < v_reg_m_s)) / np.sum(n))


def window_mu_b(run, radius_m, n_windows=4) -> list:
    """mu_b over ``n_windows`` consecutive equal windows of the record [-] (its drift and convergence)."""
    tq = np.array_split(np.asarray(run.signals["friction_torque"]), n_windows)
    n = np.array_split(np.asarray(run.signals["normal_force_total"]), n_windows)
    return [float(np.mean(a) / (radius_m * np.mean(b))) for a, b in zip(tq, n)]


def spin_ratio(run, speed_rpm) -> float:
    """Mean spin rate of the aft shaft segment over the nominal ``2 pi n / 60`` [-]."""
    return float(np.mean(run.signals["spin_rate"]) / (2.0 * np.pi * speed_rpm / 60.0))


def _realization(r, spec) -> dict:
    """The measured quantities of one realization (a CaseResult that kept its run)."""
    s = r.summary
    out = {"success": bool(r.success), "status": s.status, "mu_b": bearing_friction_coefficient(r),
           "stave_amplitude_um": None if s.stave_amplitude_m is None else 1e6 * s.stave_amplitude_m,
           "stave_dominant_hz": s.stave_dominant_hz, "detected": s.detected,
           "stick_fraction": None, "mu_b_quarters": None, "spin_ratio": None}
    if r.success and r.run is not None:
        out["stick_fraction"] = stick_fraction(r.run, spec.params.solver.friction_v_reg_m_s)
        out["mu_b_quarters"] = window_mu_b(r.run, spec.params.shaft.radius_m)
        out["spin_ratio"] = spin_ratio(r.run, spec.speed_rpm)
    return out


def _mean(values):
    v = [x for x in values if x is not None]
    return float(np.mean(v)) if v else None


def _point(spec, results, cpu_s) -> dict:
    """The measured quantities of one speed's realizations (CaseResults that kept their runs)."""
    reals = [_realization(r, spec) for r in results]
    stats = ensemble_summary(results)
    mu = stats["bearing_friction_coefficient"] or {}
    return {"speed_rpm": float(spec.speed_rpm), "realizations": len(results), "completed": stats["completed"],
            "cpu_s": round(cpu_s, 1), "multibody_mu_b": mu.get("mean"), "multibody_mu_b_ci95": mu.get("ci95"),
            "stave_amplitude_um": _mean([x["stave_amplitude_um"] for x in reals]),
            "stave_dominant_hz": _mean([x["stave_dominant_hz"] for x in reals]),
            "stick_fraction": _mean([x["stick_fraction"] for x in reals]),
            "detection_probability": stats["detection_probability"], "record_s": spec.params.operating.record_s,
            "stave_tol_v_m_s": spec.params.solver.stave_tol_v_m_s, "per_realization": reals}


def multibody_point(speed_rpm, preset, overrides=None, realizations=4, seed=0) -> dict:
    """An ensemble of the calibrated multibody case at ``speed_rpm`` [rpm] under 0.2 MPa, each realization
    from rest (:func:`rotorbearing.case.ensemble.run_ensemble`, its default variations): mu_b as mean with
    its 95 % interval, the regime (means over the realizations) and the CPU time [s]."""
    spec = CaseSpec.from_preset(preset, "0.2mpa", speed_rpm, overrides,
                                outputs=CaseOutputs(reference=False, keep_runs=True))
    t0 = time.process_time()
    ens = run_ensemble(spec, EnsembleSettings(realizations=realizations, base_seed=seed))
    return _point(spec, ens.results, time.process_time() - t0)


def rundown_points(speeds_rpm, preset, overrides=None, realizations=4, seed=0, sliding_start=False) -> list:
    """The run-down protocol: realization i is one chain over ``speeds_rpm`` from the fastest down, every
    speed from the previous one's final state (:func:`rotorbearing.case.rundown.run_rundown`; the start-up
    ramp and record start of realization i as in the ensemble), 0.2 MPa; per speed, as
    :func:`multibody_point` (the CPU time is the chains' total over the speeds). ``sliding_start``: the
    fastest speed starts at speed in steady sliding (no ramp, staves preloaded at their friction deflection,
    :func:`rotorbearing.multibody.simulate.simulate_multibody`) instead of a ramp from rest, whose stick-slip
    can outlast the ramp where sliding and stick-slip coexist."""
    from rotorbearing.case.ensemble import realization_spec
    from rotorbearing.case.rundown import run_rundown, rundown_specs

    order = sorted((float(n) for n in speeds_rpm), reverse=True)
    specs = rundown_specs(preset, "0.2mpa", order, overrides, outputs=CaseOutputs(reference=False, keep_runs=True))
    if sliding_start:  # ramp 0: the first case starts at speed with the staves preloaded (steady sliding)
        first = specs[0].params
        specs[0] = specs[0].replace(params=dataclasses.replace(first, operating=dataclasses.replace(first.operating,
                                                                                                 ramp_s=0.0)))
    settings = EnsembleSettings(realizations=realizations, base_seed=seed)
    t0 = time.process_time()
    chains = [run_rundown([realization_spec(s, settings, i)[0] for s in specs]).results for i in range(realizations)]
    cpu = (time.process_time() - t0) / len(specs)
    by_speed = {s.speed_rpm: _point(s, [c[j] for c in chains], cpu) for j, s in enumerate(specs)}
    return [by_speed[float(n)] for n in speeds_rpm]


def stave_level_point(theta, speed_rpm, law=None) -> dict:
    """Eq. (1) of calibration.joint at ``speed_rpm`` [rpm]: mu_b and the force-weighted stick fraction
    (``law``: the local law instead of ``theta``'s Stribeck law, e.g. a table law)."""
    b = bearing_mean(theta, float(rpm_to_surface_speed(speed_rpm)), law=law)
    return {"stave_level_mu_b": b.mu_b, "stave_level_stick_fraction": b.stick_fraction}


def run(speeds_rpm, out_dir, overrides=None, realizations=4, preset=None, protocol="rest") -> dict:
    """All points, the summary and the figure (module docstring). ``preset``: the model (default the record's,
    ``calibrated``); the stave-level prediction takes the model's values of the identified parameters where
    they differ from the record's (``record_use``: a re-identified mu0, an overridden stave frequency), and
    the model's own law where it is not a Stribeck record (a table law: its coefficients are not the record's).
    ``protocol``: ``"rest"``, every speed's realizations from rest (:func:`multibody_point`), ``"rundown"``,
    each realization one run-down over the speeds (:func:`rundown_points`), or ``"rundown_sliding"``, the same
    with the fastest speed started in steady sliding."""
    check_choice("protocol", protocol, PROTOCOLS)
    rec = load_calibration()
    preset = rec.preset if preset is None else preset
    theta = record_theta(rec)
    params = CaseSpec.from_preset(preset, "0.2mpa", 87.0, overrides).params
    differs = record_use(params, rec)["differs"]
    stribeck = getattr(params.friction_law, "kind", None) == "stribeck"

    def law(n):  # the model's own law at n [rpm] where it is not the record's Stribeck law (a table, a mean-speed term)
        return None if stribeck else params_friction_law(CaseSpec.from_preset(preset, "0.2mpa", n, overrides).params)

    for name, value in differs.items():  # the stave-level prediction with the model's own values
        if value is not None:
            theta[PARAMETER_NAMES.index(name)] = value
    tab = load_table1().mu_by_speed()
    rows = []
    chained = (iter(rundown_points(speeds_rpm, preset, overrides, realizations, sliding_start=protocol.endswith("sliding")))
               if protocol.startswith("rundown") else None)
    for n in speeds_rpm:
        row = {"speed_rpm": float(n), "table1": tab.get(float(n))}
        row.update(stave_level_point(theta, n, law(n)))
        row.update(next(chained) if chained is not None else multibody_point(n, preset, overrides, realizations))
        for key in ("stave_level_mu_b", "multibody_mu_b"):
            mu = row[key]
            row[key.replace("mu_b", "residual")] = None if mu is None or row["table1"] is None else mu - row["table1"]
        rows.append(row)
        print(f"{n:6.1f} rpm  Table 1 {row['table1']}  stave {row['stave_level_mu_b']:.4f}  "
              f"multibody {row['multibody_mu_b']}  cpu {row['cpu_s']} s", flush=True)
    above = [{"speed_rpm": float(n), "table1": tab[float(n)], **stave_level_point(theta, n, law(n))}
             for n in sorted(tab) if n > max(FIT_SPEEDS_RPM)]
    summary = {"preset": preset, "load_case": "0.2mpa", "protocol": protocol, "overrides": overrides or {},
               "model_differs": differs,
               "realizations": realizations, "points": rows,
               "stave_level_above_141_rpm": above, "calibration": rec.to_dict()}
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    save_json(out_dir / "summary.json", summary)
    save_figure(plot_mu_b_against_table1(rows), out_dir / "mu_b_vs_table1.png")
    return summary


def friction_law_table(path) -> dict:
    """The ``friction_law`` table of a TOML file (checked when the model is built, with the field named)."""
    import tomllib

    try:
        table = tomllib.loads(Path(path).read_text()).get("friction_law")
    except (OSError, tomllib.TOMLDecodeError) as exc:
        raise ParameterError(f"--friction-law {path}: {exc}") from None
    if not isinstance(table, dict):
        raise ParameterError(f"--friction-law {path}: no friction_law table in the file")
    return table


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="87 rpm only, 0.05 s record")
    ap.add_argument("--speeds", type=float, nargs="+", help="speeds [rpm] (default Table 1's 22-141 rpm)")
    ap.add_argument("--stave-hz", type=float, help="override the preset's stave natural frequency [Hz]")
    ap.add_argument("--settle-s", type=float, help="override the preset's settling time after the ramp [s]")
    ap.add_argument("--record-s", type=float, help="override the preset's record length [s]")
    ap.add_argument("--preset", choices=preset_names(), default=None,
                    help="the model (default the calibration record's preset, calibrated; calibrated_film: with water)")
    ap.add_argument("--realizations", type=int, default=None, help="ensemble size per speed (default 4; --quick 1)")
    ap.add_argument("--friction-law", type=Path, default=None,
                    help="TOML file whose friction_law table replaces the preset's local law (e.g. the table law "
                         "of benchmarks/calibration_local_table.py)")
    ap.add_argument("--protocol", choices=PROTOCOLS, default="rest",
                    help="rest: every speed from rest (default); rundown: each realization one run-down from the "
                         "fastest of --speeds, every speed from the previous one's final state; rundown_sliding: "
                         "the same with the fastest speed started in steady sliding (no ramp, staves preloaded)")
    ap.add_argument("--out", default="results/calibration_multibody", help="output folder")
    args = ap.parse_args(argv)
    speeds = args.speeds or ((87.0,) if args.quick else FIT_SPEEDS_RPM)
    overrides = {"operating": {"record_s": 0.05}} if args.quick else {}
    for key, value in (("settle_s", args.settle_s), ("record_s", args.record_s)):
        if value:
            overrides.setdefault("operating", {})[key] = value
    if args.stave_hz:
        overrides["stave"] = {"natural_frequency_hz": args.stave_hz}
    try:  # bad input (a law file, a speed) is refused before anything runs: exit 2, no traceback
        if args.friction_law is not None:
            overrides["friction_law"] = friction_law_table(args.friction_law)
        run(speeds, args.out, overrides, args.realizations or (1 if args.quick else 4), args.preset, args.protocol)
    except ParameterError as exc:
        print(f"calibration_multibody: error: {exc}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
