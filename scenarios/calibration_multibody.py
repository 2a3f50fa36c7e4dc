"""Multibody check of the calibration: mu_b of the calibrated preset at Table 1's speeds.

For each speed, one case of the ``calibrated`` preset (``models/presets/calibrated.toml``: the set of
``models/calibration.toml``, the drive train, staves free, the calibration's sub-step tolerance) under
the 0.2 MPa load case, run through :func:`rotorbearing.case.run_case` without the constant-friction
reference and without replays. Measured: the bearing-level coefficient
``mu_b = mean friction torque / (R x mean total normal force)`` over the record
(:func:`rotorbearing.case.ensemble.bearing_friction_coefficient`), the analysed stave's amplitude and
dominant frequency, and the stick fraction (time share of ``|sliding speed| < v_reg``, weighted by the
segments' normal forces). Beside it the stave-level prediction, eq. (1) of
:mod:`rotorbearing.calibration.joint`, at the same speeds and at Table 1's rows above 141 rpm.

Writes ``summary.json`` and ``mu_b_vs_table1.png`` into ``--out`` (default
``results/calibration_multibody``). ``--quick``: 87 rpm only, a 0.05 s record. About 20-40 s of CPU
per case with the default preset's record (0.2 s).
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

from rotorbearing.calibration.joint import bearing_mean
from rotorbearing.calibration.plot import plot_mu_b_against_table1
from rotorbearing.calibration.record import load_calibration, record_theta
from rotorbearing.case import CaseOutputs, CaseSpec, run_case
from rotorbearing.case.ensemble import bearing_friction_coefficient
from rotorbearing.friction import load_table1
from rotorbearing.io import save_figure, save_json
from rotorbearing.units import rpm_to_surface_speed

FIT_SPEEDS_RPM = (22.0, 27.0, 33.0, 43.0, 54.0, 87.0, 141.0)


def stick_fraction(run, v_reg_m_s) -> float:
    """Force-weighted share of samples with ``|sliding speed| < v_reg`` over all segments [-]."""
    s = np.abs(np.asarray(run.signals["sliding_speed"]))
    n = np.clip(np.asarray(run.signals["normal_force"]), 0.0, None)
    return float(np.sum(n * (s < v_reg_m_s)) / np.sum(n))


def half_record_mu_b(run, radius_m) -> tuple:
    """mu_b over the first and the second half of the record [-] (a measure of its convergence)."""
    tq = np.asarray(run.signals["friction_torque"])
    n = np.asarray(run.signals["normal_force_total"])
    h = len(tq) // 2
    return tuple(float(np.mean(tq[s]) / (radius_m * np.mean(n[s]))) for s in (slice(0, h), slice(h, None)))


def multibody_point(speed_rpm, preset, overrides=None) -> dict:
    """One calibrated multibody case at ``speed_rpm`` [rpm] under 0.2 MPa: mu_b, regime, CPU time [s]."""
    spec = CaseSpec.from_preset(preset, "0.2mpa", speed_rpm, overrides,
                                outputs=CaseOutputs(reference=False, keep_runs=True))
    t0 = time.process_time()
    r = run_case(spec)
    cpu_s = time.process_time() - t0
    s = r.summary
    out = {"speed_rpm": float(speed_rpm), "success": bool(r.success), "status": s.status, "cpu_s": round(cpu_s, 1),
           "multibody_mu_b": bearing_friction_coefficient(r),
           "stave_amplitude_um": None if s.stave_amplitude_m is None else 1e6 * s.stave_amplitude_m,
           "stave_dominant_hz": s.stave_dominant_hz, "fiv_present": s.fiv_present,
           "detection_peak_hz": s.detection_peak_hz, "detected": s.detected,
           "stick_fraction": None, "record_s": spec.params.operating.record_s,
           "stave_tol_v_m_s": spec.params.solver.stave_tol_v_m_s}
    if r.success and r.run is not None:
        out["stick_fraction"] = stick_fraction(r.run, spec.params.solver.friction_v_reg_m_s)
        out["multibody_mu_b_halves"] = half_record_mu_b(r.run, spec.params.shaft.radius_m)
    return out


def stave_level_point(theta, speed_rpm) -> dict:
    """Eq. (1) of calibration.joint at ``speed_rpm`` [rpm]: mu_b and the force-weighted stick fraction."""
    b = bearing_mean(theta, float(rpm_to_surface_speed(speed_rpm)))
    return {"stave_level_mu_b": b.mu_b, "stave_level_stick_fraction": b.stick_fraction}


def run(speeds_rpm, out_dir, overrides=None) -> dict:
    """All points, the summary and the figure (module docstring)."""
    rec = load_calibration()
    theta = record_theta(rec)
    f_hz = (overrides or {}).get("stave", {}).get("natural_frequency_hz")
    if f_hz:  # the stave-level prediction with the same stave: k = m (2 pi f)^2
        theta[4] = theta[5] * (2.0 * np.pi * f_hz) ** 2
    table = load_table1()
    tab = dict(zip(map(float, table.speed_rpm), map(float, table.mu)))
    rows = []
    for n in speeds_rpm:
        row = {"speed_rpm": float(n), "table1": tab.get(float(n))}
        row.update(stave_level_point(theta, n))
        row.update(multibody_point(n, rec.preset, overrides))
        for key in ("stave_level_mu_b", "multibody_mu_b"):
            mu = row[key]
            row[key.replace("mu_b", "residual")] = None if mu is None or row["table1"] is None else mu - row["table1"]
        rows.append(row)
        print(f"{n:6.1f} rpm  Table 1 {row['table1']}  stave {row['stave_level_mu_b']:.4f}  "
              f"multibody {row['multibody_mu_b']}  cpu {row['cpu_s']} s", flush=True)
    above = [{"speed_rpm": float(n), "table1": tab[float(n)], **stave_level_point(theta, n)}
             for n in sorted(tab) if n > max(FIT_SPEEDS_RPM)]
    summary = {"preset": rec.preset, "load_case": "0.2mpa", "overrides": overrides or {}, "points": rows,
               "stave_level_above_141_rpm": above, "calibration": rec.to_dict()}
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    save_json(out_dir / "summary.json", summary)
    save_figure(plot_mu_b_against_table1(rows), out_dir / "mu_b_vs_table1.png")
    return summary


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="87 rpm only, 0.05 s record")
    ap.add_argument("--speeds", type=float, nargs="+", help="speeds [rpm] (default Table 1's 22-141 rpm)")
    ap.add_argument("--stave-hz", type=float, help="override the preset's stave natural frequency [Hz]")
    ap.add_argument("--out", default="results/calibration_multibody", help="output folder")
    args = ap.parse_args(argv)
    speeds = args.speeds or ((87.0,) if args.quick else FIT_SPEEDS_RPM)
    overrides = {"operating": {"record_s": 0.05}} if args.quick else {}
    if args.stave_hz:
        overrides["stave"] = {"natural_frequency_hz": args.stave_hz}
    run(speeds, args.out, overrides)
    return 0


if __name__ == "__main__":
    sys.exit(main())
