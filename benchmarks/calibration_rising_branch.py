"""Can a viscous term give the calibrated stave Table 1's rising branch (196-489 rpm) too?

The joint calibration (docs/calibration.md, "Joint calibration") fits the Stribeck local law
``mu = mu1 + (mu0 - mu1) exp(-a v)`` and the stave to Table 1's falling branch (22-141 rpm) and the
Fig. 3 band. Its closest fit fails the rising branch (196-489 rpm: -0.010 ... -0.101), where the staves
slide steadily and see the law itself, which falls to mu1 = 0.010. This script asks whether the law's
own rising branch, the viscous term ``b v`` of :class:`rotorbearing.friction.laws.Stribeck`, closes that
gap without losing the falling branch or the band: both are measured data (Table 1 and Fig. 3), so all
11 rows of Table 1 and the band are the targets here.

Method: eq. (1) of :mod:`rotorbearing.calibration.joint` (the force-weighted mean of the stave means over
the multibody model's six static segment forces under 0.2 MPa) at the 11 speeds of Table 1, plus the band
residual at 87 rpm (:func:`~rotorbearing.calibration.joint.joint_residuals`' definition); the stave is
held at the calibration record (models/calibration.toml: the polymer preset's bounds, where the joint fit
ended) and the law's four coefficients (mu0, mu1, a, b) are fitted by bounded least squares
(``scipy.optimize.least_squares``, trust region reflective) from two starts: the calibrated law with a
small b, and a plateau law (mu1 about Table 1's 0.11, small b). About 2 s of CPU per evaluation.

Run: ``python benchmarks/calibration_rising_branch.py [--max-nfev 40]``; writes
``calibration_rising_branch.{json,md}`` beside this file (a hand-written ``## Findings`` section is kept).
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np
from scipy.optimize import least_squares

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

from rundown_record_length import write_report  # noqa: E402

from rotorbearing.analysis.bands import FRICTION_BAND_HZ  # noqa: E402
from rotorbearing.calibration.inverse import TABLE1_TOLERANCE, table1_targets  # noqa: E402
from rotorbearing.calibration.joint import joint_residuals  # noqa: E402
from rotorbearing.calibration.record import load_calibration, record_theta  # noqa: E402
from rotorbearing.friction.laws import Stribeck  # noqa: E402
from rotorbearing.friction.table import load_table1  # noqa: E402
from rotorbearing.io import versions  # noqa: E402

#: Law coefficients fitted, with their bounds: mu0, mu1 [-], a [s/m], b [s/m] (b: up to 20x the slope of
#: Table 1's rising branch, (0.115 - 0.108) / (4.74 - 1.90 m/s) = 0.0025 s/m).
NAMES = ("mu0", "mu1", "a_s_m", "b_s_m")
LOWER = (0.3, 0.01, 0.3, 0.0)
UPPER = (1.5, 0.2, 5.0, 0.05)
SCALE = (0.1, 0.02, 0.2, 0.005)
#: The two starts: the calibrated law with a small b; a plateau law near Table 1's high-speed level.
STARTS = ((0.804, 0.010, 1.108, 0.005), (0.8, 0.10, 3.0, 0.003))


def parse_args(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--max-nfev", type=int, default=40, help="evaluations per start (>= 1; default 40)")
    p.add_argument("--out", type=Path, default=HERE)
    args = p.parse_args(argv)
    if args.max_nfev < 1:
        p.error(f"--max-nfev must be >= 1, got {args.max_nfev}")
    return args


def evaluate(law_x, theta, speeds_m_s, targets) -> dict:
    """Residuals of the law ``law_x`` = (mu0, mu1, a, b) on the stave of ``theta`` at every speed, and the band
    (:func:`~rotorbearing.calibration.joint.joint_residuals` with that law)."""
    law = Stribeck(mu0=law_x[0], mu1=law_x[1], a=law_x[2], b=law_x[3], name="local")
    res_band, means, freq = joint_residuals(theta, speeds_m_s, targets, law=law)
    res = res_band[:-1]
    return {"law": dict(zip(NAMES, map(float, law_x))), "mu_b": [x.mu_b for x in means],
            "residuals": res.tolist(), "stick_fraction": [x.stick_fraction for x in means],
            "band_frequency_hz": freq, "band_residual": float(res_band[-1]),
            "worst_falling": float(np.max(np.abs(res[:7]))), "worst_rising": float(np.max(np.abs(res[7:]))),
            "worst": float(np.max(np.abs(res))),
            "meets": bool(np.max(np.abs(res)) <= TABLE1_TOLERANCE and FRICTION_BAND_HZ[0] <= freq <= FRICTION_BAND_HZ[1])}


def run(args) -> dict:
    theta = np.asarray(record_theta(load_calibration()), dtype=float)
    table = load_table1()
    speeds, targets = table1_targets(table, max_speed_rpm=float(np.max(table.speed_rpm)))
    rpm = np.sort(np.asarray(table.speed_rpm, dtype=float))
    t0 = time.process_time()
    baseline = evaluate((*theta[:3], 0.0), theta, speeds, targets)
    fits = []
    for x0 in STARTS:
        def fun(x):
            e = evaluate(x, theta, speeds, targets)
            return np.append(e["residuals"], e["band_residual"])

        sol = least_squares(fun, np.asarray(x0), bounds=(LOWER, UPPER), x_scale=SCALE, diff_step=1e-3,
                            max_nfev=args.max_nfev)
        end = evaluate(sol.x, theta, speeds, targets)
        end.update({"start": dict(zip(NAMES, x0)), "nfev": int(sol.nfev), "cost": float(sol.cost),
                    "on_bounds": [n for n, x, lo, hi in zip(NAMES, sol.x, LOWER, UPPER)
                                  if np.isclose(x, lo, atol=1e-4) or np.isclose(x, hi, atol=1e-4)]})
        fits.append(end)
    return {"speeds_rpm": rpm.tolist(), "targets": targets.tolist(), "tolerance": TABLE1_TOLERANCE,
            "band_hz": list(FRICTION_BAND_HZ), "stave": {"damping_ratio": theta[3], "stiffness_n_m": theta[4],
                                                         "mass_kg": theta[5]},
            "bounds": {n: [lo, hi] for n, lo, hi in zip(NAMES, LOWER, UPPER)}, "baseline_b0": baseline,
            "fits": fits, "cpu_s": time.process_time() - t0, "versions": versions()}


def residual_rows(rpm, targets, labelled) -> list:
    """Markdown rows of Table 1's 11 rows and, per ``(label, entry)``, the entry's residuals, band frequency and
    worst residual on each branch (entries of :func:`evaluate` or of calibration_local_table.py)."""
    head = "| law | " + " | ".join(f"{n:g}" for n in rpm) + " | band [Hz] | worst 22-141 | worst 196-489 |"
    rows = [head, "|---" * (len(rpm) + 4) + "|",
            "| Table 1 | " + " | ".join(f"{x:.3f}" for x in targets) + " | 1100-1600 | | |"]
    for label, e in labelled:
        rows.append(f"| {label} | " + " | ".join(f"{x:+.3f}" for x in e["residuals"])
                    + f" | {e['band_frequency_hz']:.0f} | {e['worst_falling']:.3f} | {e['worst_rising']:.3f} |")
    return rows


def markdown(res) -> str:
    labelled = [("calibrated, b = 0", res["baseline_b0"])]
    for i, f in enumerate(res["fits"]):
        law = ", ".join(f"{k} {v:.4g}" for k, v in f["law"].items())
        labelled.append((f"fit {i + 1} ({law})", f))
    rows = residual_rows(res["speeds_rpm"], res["targets"], labelled)
    st = res["stave"]
    lines = ["# Table 1's rising branch with a viscous term (calibrated stave)", "",
             "Generated by `benchmarks/calibration_rising_branch.py` (method in its docstring). Residuals "
             "eq. (1) - Table 1 at each speed [rpm]; the stave held at the calibration record (zeta "
             f"{st['damping_ratio']:.3f}, k {st['stiffness_n_m']:.4g} N/m, m {st['mass_kg']:.3f} kg); the band "
             "frequency is the analysed stave's cycle rate at 87 rpm.", "", *rows, "",
             f"Meets Table 1 (all 11 rows within {res['tolerance']:g}) and the band: "
             + ", ".join(f"fit {i + 1} {'yes' if f['meets'] else 'no'}" for i, f in enumerate(res["fits"]))
             + ". Coefficients on a bound: "
             + "; ".join(f"fit {i + 1} {', '.join(f['on_bounds']) or 'none'}" for i, f in enumerate(res["fits"]))
             + f". Evaluations {', '.join(str(f['nfev']) for f in res['fits'])}; {res['cpu_s']:.0f} s of CPU.", ""]
    return "\n".join(lines)


def main(argv=None):
    args = parse_args(argv)
    res = run(args)
    write_report(args.out, "calibration_rising_branch", res, markdown(res))
    return 0


if __name__ == "__main__":
    sys.exit(main())
