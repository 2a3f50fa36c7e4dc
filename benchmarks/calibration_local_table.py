"""Does a local law of any shape give the calibrated stave all 11 rows of Table 1 (22-489 rpm)?

The joint calibration fits an exponential Stribeck local law; its closest fit, and the film preset's
re-identified one (models/presets/calibrated_film.toml), fail Table 1's rising branch (196-489 rpm),
where the staves slide steadily and see the law itself, which falls to mu1 = 0.010. A viscous term
``b v`` does not close the gap (benchmarks/calibration_rising_branch.md: a b large enough for the plateau
lifts the stick-slip means below 196 rpm). This script removes the restriction to a law family: the
local law is a shape-preserving cubic (PCHIP, :class:`rotorbearing.friction.laws.MonotoneInterpolation`)
through nodes at v = 0 and at Table 1's 11 speeds, each node value free in [0.01, 1.5]; above the last
node the law is held (``outside = "clip"``). So the question is the inverse problem itself: is there a
local law for this stave whose bearing-level mean is Table 1 at every row, and does the band survive?

Method: eq. (1) of :mod:`rotorbearing.calibration.joint` (the force-weighted mean of the stave means over
the multibody model's six static segment forces under 0.2 MPa, sliding start) at the 11 speeds, plus the
band residual at 87 rpm (:func:`~rotorbearing.calibration.joint.joint_residuals`); the stave held at the
``calibrated_film`` preset's (the calibration record's zeta 0.020, k 4.865e7 N/m, m 0.236 kg); the 12 node
values fitted by bounded least squares (``scipy.optimize.least_squares``, trust region reflective,
finite differences) from two starts: (1) the film preset's Stribeck law at the nodes up to 141 rpm and
Table 1's values above (the rows where the staves slide steadily, so that the law is the mean); (2) the
film preset's law at every node. Targets: measured data only (Table 1 and the Fig. 3 band). About 2 s
of CPU per evaluation, 13 evaluations per Jacobian.

Run: ``python benchmarks/calibration_local_table.py [--max-nfev 150]``; writes
``calibration_local_table.{json,md}`` beside this file (a hand-written ``## Findings`` section is kept).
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

from calibration_rising_branch import residual_rows  # noqa: E402
from rundown_record_length import write_report  # noqa: E402

from rotorbearing.analysis.bands import FRICTION_BAND_HZ  # noqa: E402
from rotorbearing.calibration.inverse import PARAMETER_NAMES, TABLE1_TOLERANCE, local_law, table1_targets  # noqa: E402
from rotorbearing.calibration.joint import joint_residuals  # noqa: E402
from rotorbearing.calibration.record import load_calibration, model_theta, record_theta  # noqa: E402
from rotorbearing.case import CaseSpec  # noqa: E402
from rotorbearing.friction.laws import MonotoneInterpolation  # noqa: E402
from rotorbearing.friction.table import load_table1  # noqa: E402
from rotorbearing.io import atomic_write_text, versions  # noqa: E402
from rotorbearing.units import rpm_to_surface_speed  # noqa: E402

#: The preset whose stave and law are the starting point.
PRESET = "calibrated_film"
#: Bounds of every node value [-].
LOWER, UPPER = 0.01, 1.5


def parse_args(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--max-nfev", type=int, default=150, help="evaluations per start (>= 1; default 150)")
    p.add_argument("--starts", type=int, nargs="+", default=[1, 2], choices=[1, 2], help="which starts (default both)")
    p.add_argument("--extra-nodes-rpm", type=float, nargs="*", default=[],
                   help="further nodes [rpm] between Table 1's speeds (e.g. 168 300: more freedom where the "
                        "141-rpm stick-slip samples the law); output stem calibration_local_table_extra")
    p.add_argument("--out", type=Path, default=HERE)
    args = p.parse_args(argv)
    if args.max_nfev < 1:
        p.error(f"--max-nfev must be >= 1, got {args.max_nfev}")
    bad = [n for n in args.extra_nodes_rpm if not 0.0 < n < 2000.0]
    if bad:
        p.error(f"--extra-nodes-rpm must lie in (0, 2000) rpm, got {bad}")
    return args


def preset_theta(preset=PRESET) -> np.ndarray:
    """The calibration parameter vector with the preset's own values (its re-identified mu0)."""
    theta = np.asarray(record_theta(load_calibration()), dtype=float)
    params = CaseSpec.from_preset(preset, "0.2mpa", 87.0).params
    for name, value in model_theta(params).items():
        theta[PARAMETER_NAMES.index(name)] = value
    return theta


def law_of(nodes_v, mu_nodes) -> MonotoneInterpolation:
    """The local law through the nodes, held beyond them."""
    return MonotoneInterpolation(v_nodes_m_s=tuple(nodes_v), mu_nodes=tuple(float(x) for x in mu_nodes),
                                 outside="clip", name="local_table")


def evaluate(mu_nodes, nodes_v, theta, speeds_m_s, targets, n_falling) -> dict:
    """Residuals (eq. (1) - Table 1) of the table law at every speed, the band, the regime."""
    res_band, means, freq = joint_residuals(theta, speeds_m_s, targets, law=law_of(nodes_v, mu_nodes))
    res = res_band[:-1]
    worst = float(np.max(np.abs(res)))
    return {"mu_nodes": [float(x) for x in mu_nodes], "mu_b": [x.mu_b for x in means], "residuals": res.tolist(),
            "stick_fraction": [x.stick_fraction for x in means], "band_frequency_hz": freq,
            "band_residual": float(res_band[-1]), "worst_falling": float(np.max(np.abs(res[:n_falling]))),
            "worst_rising": float(np.max(np.abs(res[n_falling:]))), "worst": worst,
            "meets_table1": bool(worst <= TABLE1_TOLERANCE),
            "in_band": bool(FRICTION_BAND_HZ[0] <= freq <= FRICTION_BAND_HZ[1])}


def run(args) -> dict:
    theta = preset_theta()
    table = load_table1()
    speeds, targets = table1_targets(table, max_speed_rpm=float(np.max(table.speed_rpm)))
    order = np.argsort(speeds)
    speeds, targets = np.asarray(speeds)[order], np.asarray(targets)[order]
    rpm = np.sort(np.asarray(table.speed_rpm, dtype=float))
    n_falling = int(np.sum(rpm <= 141.0))
    extra = rpm_to_surface_speed(np.asarray(args.extra_nodes_rpm, dtype=float))
    nodes_v = np.unique(np.concatenate([[0.0], speeds, extra]))
    film_law = local_law(theta)
    film_at_nodes = np.array([float(film_law.mu(v)) for v in nodes_v])
    # start 1: the film law where the staves stick-slip (up to 141 rpm), Table 1 interpolated above
    table_above = np.interp(nodes_v, speeds[n_falling:], targets[n_falling:])
    starts = {1: np.where(nodes_v <= speeds[n_falling - 1] + 1e-9, film_at_nodes, table_above), 2: film_at_nodes}
    t0 = time.process_time()
    baseline = evaluate(film_at_nodes, nodes_v, theta, speeds, targets, n_falling)
    fits = []
    for k in args.starts:
        x0 = np.clip(starts[k], LOWER, UPPER)

        def fun(x):
            e = evaluate(x, nodes_v, theta, speeds, targets, n_falling)
            return np.append(e["residuals"], e["band_residual"])

        sol = least_squares(fun, x0, bounds=(LOWER, UPPER), x_scale=0.02, diff_step=1e-3, max_nfev=args.max_nfev)
        end = evaluate(sol.x, nodes_v, theta, speeds, targets, n_falling)
        end.update({"start": k, "start_nodes": x0.tolist(), "nfev": int(sol.nfev), "cost": float(sol.cost),
                    "status": int(sol.status), "message": str(sol.message),
                    "on_bounds": [i for i, x in enumerate(sol.x) if np.isclose(x, LOWER) or np.isclose(x, UPPER)]})
        fits.append(end)
        print(f"start {k}: worst {end['worst']:.4f}, band {end['band_frequency_hz']:.0f} Hz, nfev {sol.nfev}",
              flush=True)
    return {"preset": PRESET, "speeds_rpm": rpm.tolist(), "targets": targets.tolist(), "nodes_v_m_s": nodes_v.tolist(),
            "tolerance": TABLE1_TOLERANCE, "band_hz": list(FRICTION_BAND_HZ),
            "stave": {"damping_ratio": theta[3], "stiffness_n_m": theta[4], "mass_kg": theta[5]},
            "bounds": [LOWER, UPPER], "baseline": baseline, "fits": fits, "cpu_s": time.process_time() - t0,
            "versions": versions()}


def markdown(res) -> str:
    rpm = res["speeds_rpm"]
    rows = residual_rows(rpm, res["targets"], [(f"{res['preset']} (Stribeck)", res["baseline"])]
                         + [(f"fit from start {f['start']}", f) for f in res["fits"]])
    nodes = ["| node [m/s] | " + " | ".join(f"{v:.3f}" for v in res["nodes_v_m_s"]) + " |",
             "|---" * (len(res["nodes_v_m_s"]) + 1) + "|",
             f"| {res['preset']} law | " + " | ".join(f"{x:.3f}" for x in res["baseline"]["mu_nodes"]) + " |"]
    for f in res["fits"]:
        nodes.append(f"| fit {f['start']} | " + " | ".join(f"{x:.3f}" for x in f["mu_nodes"]) + " |")
    stick = ["| stick fraction | " + " | ".join(f"{n:g}" for n in rpm) + " |", "|---" * (len(rpm) + 1) + "|",
             f"| {res['preset']} | " + " | ".join(f"{x:.2f}" for x in res["baseline"]["stick_fraction"]) + " |"]
    for f in res["fits"]:
        stick.append(f"| fit {f['start']} | " + " | ".join(f"{x:.2f}" for x in f["stick_fraction"]) + " |")
    st = res["stave"]
    verdicts = ", ".join(f"fit {f['start']} {'yes' if f['meets_table1'] else 'no'} / "
                         f"{'yes' if f['in_band'] else 'no'}" for f in res["fits"])
    lines = ["# A local law of any shape: Table 1's 11 rows at the bearing level (stave level, eq. (1))", "",
             "Generated by `benchmarks/calibration_local_table.py` (method in its docstring). Residuals eq. (1) - "
             "Table 1 at each speed [rpm]; the stave held at the preset's (zeta "
             f"{st['damping_ratio']:.3f}, k {st['stiffness_n_m']:.4g} N/m, m {st['mass_kg']:.3f} kg); the band "
             "frequency is the analysed stave's cycle rate at 87 rpm.", "", *rows, "",
             "Local law, PCHIP through the nodes (held beyond the last):", "", *nodes, "", *stick, "",
             f"Table 1 (all 11 rows within {res['tolerance']:g}) / band: {verdicts}. Evaluations "
             + ", ".join(str(f["nfev"]) for f in res["fits"]) + f"; {res['cpu_s']:.0f} s of CPU.", ""]
    return "\n".join(lines)


def law_toml(res) -> str:
    """The best fit's law (smallest worst residual) as a ``friction_law`` table, for the multibody check
    (``scenarios/calibration_multibody.py --friction-law``)."""
    best = min(res["fits"], key=lambda f: f["worst"])
    fmt = lambda xs: "[" + ", ".join(f"{x:.6g}" for x in xs) + "]"  # noqa: E731
    return (f"# The local table law of benchmarks/calibration_local_table.py, fit from start {best['start']} "
            f"(worst stave-level residual {best['worst']:.3f}).\n"
            f"friction_law = {{kind = \"pchip\", v_nodes_m_s = {fmt(res['nodes_v_m_s'])}, "
            f"mu_nodes = {fmt(best['mu_nodes'])}, outside = \"clip\"}}\n")


def main(argv=None):
    args = parse_args(argv)
    res = run(args)
    stem = "calibration_local_table_extra" if args.extra_nodes_rpm else "calibration_local_table"
    write_report(args.out, stem, res, markdown(res))
    atomic_write_text(Path(args.out) / f"{stem}_law.toml", law_toml(res))
    return 0


if __name__ == "__main__":
    sys.exit(main())
