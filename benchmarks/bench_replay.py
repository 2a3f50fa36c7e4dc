"""Benchmark: the FIV replays of one default campaign case, compiled against the scipy path they replace.

Run ``python benchmarks/bench_replay.py [--load-case zero-load --speed 87 --json FILE]``.

Method (all measured in one run, on one machine):

1. The multibody run of the case (default preset: 0.2 s window at 20 kHz) gives the
   recorded normal force of the most loaded segment and the stave's initial state.
2. Compiled: :func:`rotorbearing.fiv.replay.replay_reduced` with the Benettin exponents
   (3 replays, 2 exponents) at :data:`rotorbearing.reduced.compiled.REPLAY_RTOL`; CPU time
   after a warm-up call (numba's cache loaded).
3. scipy, as the replays ran before: ``simulate_reduced`` (DOP853, rtol 1e-6, atol 1e-12)
   for the three drives and ``largest_lyapunov_ode`` (two-trajectory, d0 1e-9, rtol 1e-7)
   for the sine-fit and constant drives; CPU time.
4. Reference for the recorded drive: DOP853 at rtol 1e-11, atol 1e-15; the displacement
   error of steps 2 and 3 relative to its peak-to-peak, and their amplitude error.
"""

from __future__ import annotations

import argparse
import json
import os
import time

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numpy as np  # noqa: E402


def _errors(x, ref):
    n = ref.size
    ptp = float(np.ptp(ref))
    amp = 0.5 * float(np.ptp(ref[n // 2:]))
    return {"max_abs_x_over_ptp": float(np.max(np.abs(x - ref))) / ptp,
            "amplitude_rel": 0.5 * float(np.ptp(x[n // 2:])) / amp - 1.0}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--load-case", default="zero-load")
    ap.add_argument("--speed", type=float, default=87.0, help="shaft speed [rpm]")
    ap.add_argument("--json", default=None, help="write the numbers to this file")
    args = ap.parse_args(argv)

    from rotorbearing.analysis.fiv_metrics import normal_force_metrics
    from rotorbearing.analysis.lyapunov import largest_lyapunov_ode
    from rotorbearing.campaign.load_comparison import campaign_params
    from rotorbearing.fiv.replay import replay_reduced
    from rotorbearing.kernels import warm_up_oscillator
    from rotorbearing.multibody.build import resolve_friction_law
    from rotorbearing.multibody.simulate import simulate_multibody
    from rotorbearing.reduced.compiled import REPLAY_RTOL, integrate_compiled
    from rotorbearing.reduced.model import ReducedSystem
    from rotorbearing.reduced.normal_force import ConstantNormal, SampledNormal, SineNormal
    from rotorbearing.reduced.params import ReducedSolverSettings
    from rotorbearing.reduced.solve import simulate_reduced

    params = campaign_params(args.load_case, args.speed, "default")
    law = resolve_friction_law(params.friction_law)
    c0 = time.process_time()
    res = simulate_multibody(params, law=law)
    cpu_multibody = time.process_time() - c0
    j = int(np.argmax(np.mean(res["normal_force"], axis=0)))
    col = j if res["stave_x"].shape[1] > 1 else 0
    x0 = (float(res["stave_x"][0, col]), float(res["stave_v"][0, col]))
    t = res.t - res.t[0]
    n_rec = res["normal_force"][:, j]

    warm_up_oscillator()
    replay_reduced(res.t[:600], n_rec[:600], x0, params, law, lyapunov=True)
    c0 = time.process_time()
    compiled = replay_reduced(res.t, n_rec, x0, params, law, lyapunov=True, reference_band_peak=1.0)
    cpu_compiled = time.process_time() - c0

    fit = normal_force_metrics(t, n_rec)["sine_fit"]
    drives = {
        "recorded": SampledNormal(t, n_rec, interpolation="cubic", unilateral=True),
        "sine_fit": SineNormal(fit["mean"], fit["amplitude"], max(fit["omega_rad_s"], 1e-9), fit["phase_rad"],
                               unilateral=True),
        "constant": ConstantNormal(max(float(np.mean(n_rec)), 0.0)),
    }
    systems = {k: ReducedSystem.from_multibody_stave(params, law, nf) for k, nf in drives.items()}

    def scipy_run(system, rtol, atol):
        return simulate_reduced(system, x0, ReducedSolverSettings(t_end_s=float(t[-1]), method="reference", rtol=rtol,
                                                           atol=atol, n_samples=t.size, max_wall_time_s=3600.0))

    c0 = time.process_time()
    old = {k: scipy_run(s, 1e-6, 1e-12) for k, s in systems.items()}
    lam_old = {k: largest_lyapunov_ode(systems[k].rhs_scalar(), list(x0), t_transient=0.1 * float(t[-1]),
                                       t_total=float(t[-1]), dt_renorm=1e-3, rtol=1e-7, atol=1e-12, d0=1e-9)[0]
               for k in ("sine_fit", "constant")}
    cpu_scipy = time.process_time() - c0

    ref = scipy_run(systems["recorded"], 1e-11, 1e-15)
    new_rec = integrate_compiled(systems["recorded"], x0, t)
    out = {
        "case": f"{args.load_case} {args.speed:g} rpm (default preset)",
        "cpu_multibody_run_s": cpu_multibody,
        "cpu_replays_and_exponents_compiled_s": cpu_compiled,
        "cpu_replays_and_exponents_scipy_s": cpu_scipy,
        "replay_rtol_compiled": REPLAY_RTOL,
        "recorded_vs_dop853_rtol_1e-11": {"compiled": _errors(new_rec.x, ref["x"]),
                                          "scipy_dop853_rtol_1e-6": _errors(old["recorded"]["x"], ref["x"])},
        "benettin_1_s": {k: {"compiled": compiled.drive(k).benettin_lyapunov_1_s, "scipy": float(lam_old[k])}
                         for k in ("sine_fit", "constant")},
        "amplitude_m": {k: {"compiled": compiled.drive(k).amplitude_m,
                            "scipy": 0.5 * float(np.ptp(old[k]["x"][t.size // 2:]))} for k in drives},
    }
    text = json.dumps(out, indent=2)
    print(text)
    if args.json:
        with open(args.json, "w") as fh:
            fh.write(text + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
