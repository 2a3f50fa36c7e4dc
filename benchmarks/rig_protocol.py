"""Sensitivity of the orbit and the normal-force modulation to unbalance and misalignment; run-down vs start from rest.

Run as a script (not a test; a few short runs, about 5 min CPU on one core)::

    nice -n 10 python benchmarks/rig_protocol.py [--part excitation|rundown|all] [--out benchmarks/rig_protocol.json]

``excitation``: 0.2 MPa, 87 rpm (the paper's Fig 3-5 case), default preset, record one shaft
revolution (0.69 s) after a 0.05 s ramp and 0.1 s settling; over the balance grade
(G 0 / 2.5 / 6.3 / 16 / 40 mm/s at the straight bore) and the misalignment (relative slope of the
journal in the bore: aligned 0, +-0.3 mrad, the straight bore's sag slope; bore offset +-0.1 mm)
at G 6.3. Per run: orbit size (peak-to-peak y, z of the journal at mid-bearing), mean
eccentricity over the clearance, radial thickness, angular span about the bore centre and the
crescent ratio (arc length over radial thickness: a flat crescent hugging the bore is >> 1), the
1x and 2x shaft-speed harmonics of the horizontal orbit, the normal-force modulation (1x
amplitude of the total normal force over its mean; p95 - p5 of the most loaded segment over its
mean), the bearing-level friction coefficient and the stave's stick fraction.

``rundown``: 0.2 MPa, the seven speeds 141 -> 22 rpm, as a run-down
(:func:`rotorbearing.case.rundown.run_rundown`) and each from rest, record 0.1 s after 0.05 s
transition and 0.05 s settling; and the 141 rpm coexistence: 141 rpm reached by a run-down from
196 rpm started in steady sliding (ramp 0, staves preloaded at their friction deflection) against
141 rpm from rest.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import math
import time
from pathlib import Path

import numpy as np

from rotorbearing.io import save_json, to_jsonable, versions

HERE = Path(__file__).resolve().parent
R = dataclasses.replace


def _harmonic(t, x, omega, k):
    """Amplitude of the k-th shaft-speed harmonic of x(t) (least squares over the record)."""
    a = np.column_stack([np.cos(k * omega * t), np.sin(k * omega * t), np.ones_like(t)])
    c, *_ = np.linalg.lstsq(a, x, rcond=None)
    return float(math.hypot(c[0], c[1]))


def metrics(res, params):
    """The orbit, modulation and friction numbers of one run (module docstring)."""
    t = res.t
    y, z = res["journal_y_mid"], res["journal_z_mid"]
    e = np.hypot(y, z)
    ang = np.unwrap(np.arctan2(z, y))
    radial_ptp = float(np.ptp(e))
    span = float(np.ptp(ang))
    omega = params.operating.speed_rpm * math.pi / 30.0
    ntot = res["normal_force_total"]
    j = int(np.argmax(np.mean(res["normal_force"], axis=0)))
    nseg = res["normal_force"][:, j]
    p5, p95 = np.percentile(nseg, [5, 95])
    slide = res["sliding_speed"][:, j]
    return {
        "orbit_ptp_y_um": 1e6 * float(np.ptp(y)), "orbit_ptp_z_um": 1e6 * float(np.ptp(z)),
        "eccentricity_over_clearance": float(np.mean(e)) / params.stern_bearing.clearance_m,
        "radial_ptp_um": 1e6 * radial_ptp, "angular_span_deg": math.degrees(span),
        "crescent_ratio": float(np.mean(e)) * span / max(radial_ptp, 1e-12),
        "mean_angle_deg": math.degrees(float(np.mean(ang))),
        # net turns of the journal centre about the bore centre over the record, + in the spin's direction
        # (forward whirl), - against it (backward whirl: the journal rolling round the bore)
        "orbit_turns": float(ang[-1] - ang[0]) / (2.0 * math.pi) * float(np.sign(np.mean(res["spin_rate"]))),
        "y_1x_um": 1e6 * _harmonic(t, y, omega, 1), "y_2x_um": 1e6 * _harmonic(t, y, omega, 2),
        "normal_force_total_1x_over_mean": _harmonic(t, ntot, omega, 1) / float(np.mean(ntot)),
        "segment_modulation_p95_p5_over_mean": float(p95 - p5) / float(np.mean(nseg)),
        "mu_b": float(np.mean(res["friction_torque"])) / (params.shaft.radius_m * float(np.mean(ntot))),
        "stick_fraction": float(np.mean(np.abs(slide) < params.solver.friction_v_reg_m_s)),
        "stave_x_ptp_um": 1e6 * float(np.ptp(res["stave_x"][:, j if res["stave_x"].shape[1] > 1 else 0])),
        "wall_s": float(res.wall_time_s),
    }


def excitation():
    from rotorbearing.case.spec import preset_params
    from rotorbearing.multibody.alignment import misaligned_bore, shaft_slope_in_bearing
    from rotorbearing.multibody.simulate import simulate_multibody

    base = preset_params("0.2mpa", 87.0, "default")
    base = R(base, operating=R(base.operating, ramp_s=0.05, settle_s=0.1, record_s=0.69))
    sag = shaft_slope_in_bearing(base)["slope_z"]
    runs = []
    for g in (0.0, 2.5, 6.3, 16.0, 40.0):
        runs.append((f"straight bore, G {g:g}", {"grade": g, "relative_slope_rad": sag, "offset_m": 0.0},
                     R(base, load_case=R(base.load_case, balance_grade_mm_s=g))))
    g63 = R(base, load_case=R(base.load_case, balance_grade_mm_s=6.3))
    for rel, off in ((0.0, 0.0), (3e-4, 0.0), (-3e-4, 0.0), (0.0, 1e-4), (0.0, -1e-4)):
        runs.append((f"G 6.3, relative slope {1e3 * rel:+.1f} mrad, offset {1e3 * off:+.1f} mm",
                     {"grade": 6.3, "relative_slope_rad": rel, "offset_m": off}, misaligned_bore(g63, rel, off)))
    out = {"sag_slope_rad": sag, "runs": []}
    for label, knobs, p in runs:
        res = simulate_multibody(p)
        row = {"label": label, **knobs, "bore_slope_z": p.stern_bearing.bore_slope_z, "status": res.status}
        if res.success:
            row.update(metrics(res, p))
        out["runs"].append(row)
        print(json.dumps(to_jsonable(row)), flush=True)
    return out


def rundown():
    from rotorbearing.case.rundown import RUNDOWN_SPEEDS_RPM, rundown_specs, run_rundown
    from rotorbearing.case.spec import CaseOutputs, preset_params
    from rotorbearing.multibody.simulate import simulate_multibody

    outputs = CaseOutputs(reference=False, keep_runs=True)
    specs = rundown_specs("default", "0.2mpa", RUNDOWN_SPEEDS_RPM, outputs=outputs)
    specs = [s.replace(params=R(s.params, operating=R(s.params.operating, ramp_s=0.05, settle_s=0.05, record_s=0.1)))
             for s in specs]
    out = {}
    for start in ("previous", "rest"):
        t0 = time.process_time()
        rd = run_rundown(specs, start=start)
        out[start] = [{"speed_rpm": r.spec.speed_rpm, "started_from": f, "status": r.run.status,
                       **(metrics(r.run, r.spec.params) if r.run.success else {})}
                      for r, f in zip(rd.results, rd.started_from)]
        out[f"{start}_cpu_s"] = time.process_time() - t0
        for row in out[start]:
            print(start, json.dumps(to_jsonable(row)), flush=True)
    # 141 rpm coexistence: reached from steady sliding at 196 rpm, or from rest
    p196 = preset_params("0.2mpa", 196.0, "default")
    p196 = R(p196, operating=R(p196.operating, ramp_s=0.0, settle_s=0.0, record_s=0.1))
    a = simulate_multibody(p196)  # starts at speed, staves preloaded: the steady-sliding start
    p141 = specs[0].params
    b = simulate_multibody(R(p141, operating=R(p141.operating, start="previous")), initial_state=a.final_state)
    c = simulate_multibody(p141)
    out["coexistence_141"] = {"from_sliding_196": metrics(b, p141), "from_rest": metrics(c, p141),
                              "196_sliding_start": metrics(a, p196)}
    print(json.dumps(to_jsonable(out["coexistence_141"])), flush=True)
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--part", choices=("excitation", "rundown", "all"), default="all")
    ap.add_argument("--out", default=str(HERE / "rig_protocol.json"))
    args = ap.parse_args(argv)
    path = Path(args.out)
    data = json.loads(path.read_text()) if path.exists() else {}
    if args.part in ("excitation", "all"):
        data["excitation"] = excitation()
    if args.part in ("rundown", "all"):
        data["rundown"] = rundown()
    data["versions"] = versions()
    save_json(path, to_jsonable(data))


if __name__ == "__main__":
    main()
