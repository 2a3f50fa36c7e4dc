"""Regime map of the reduced model over the modulation amplitude A and frequency w.

``rotorbearing run regime-map [--out DIR] [--quick] [--n-a N] [--n-w N] [--a-max A]
[--w-min W] [--w-max W] [--n0 N0] [--damping C] [--q-s Q] [--eta E] [--subset N]
[--no-benchmark]``

Computes the Floquet multipliers of paper eq (10), generalised to
``N = K_b (N0 + A sin(w t))``, on an ``n_a x n_w`` grid (default 200 x 200, A in
[0, 2500] m, w in [0.25, 4] rad/s) with the batched integrator of
:mod:`rotorbearing.reduced.regime_map`. With the paper's ``q_s = -7.2e-4`` s/m the
parametric-resonance tongues only open when ``|q_s| A`` is O(1), hence A up to 2500
(``|q_s| A`` up to 1.8); ``--n0 1`` adds the paper's ``y_j = 1`` mean normal force, a mean
negative damping ``q_s K_b N0``.

Writes into ``--out`` (default ``results/regime_map``):

* ``regime_map.npz`` -- the arrays of :meth:`RegimeMap.arrays`;
* ``regime_map.png`` -- largest multiplier with the stability boundary, and the regimes;
* ``summary.json`` -- grid, regime fractions, tongues, the first-tongue check against
  averaging, timings, and the benchmark against a per-point solve_ivp loop
  (:mod:`rotorbearing.studies.regime_map_benchmark`) on a subset of ``--subset`` points.

``--quick``: 60 x 60 grid and a 40-point benchmark subset (a few seconds).
"""

from __future__ import annotations

import sys
import time

from rotorbearing.argparsing import ArgumentParser, check_count, check_out_dir

def build_parser():
    from rotorbearing.reduced.params import PAPER_PARAMETERS
    from rotorbearing.reduced.regime_map import MAP_ETA, RegimeMapParams

    d, m = RegimeMapParams(), PAPER_PARAMETERS
    ap = ArgumentParser(prog="rotorbearing run regime-map",
                                 description="Floquet regime map of the reduced model over A and w.")
    ap.add_argument("--out", default="results/regime_map", help="output folder (default results/regime_map)")
    ap.add_argument("--quick", action="store_true", help="60 x 60 grid, 40-point benchmark subset")
    ap.add_argument("--n-a", type=int, default=None, help=f"number of amplitudes (>= 2; default {d.n_a})")
    ap.add_argument("--n-w", type=int, default=None, help=f"number of frequencies (>= 2; default {d.n_omega})")
    ap.add_argument("--a-max", type=float, default=d.a_max, help=f"largest A [m] (default {d.a_max:g})")
    ap.add_argument("--w-min", type=float, default=d.omega_min_rad_s, help="smallest w [rad/s]")
    ap.add_argument("--w-max", type=float, default=d.omega_max_rad_s, help="largest w [rad/s]")
    ap.add_argument("--n0", type=float, default=m.n0,
                    help=f"mean normal displacement N0 [m] (default {m.n0:g}; paper y_j = 1 baseline: 1)")
    ap.add_argument("--damping", type=float, default=m.damping_n_s_m,
                    help=f"structural damping c [N s/m] (default {m.damping_n_s_m:g})")
    ap.add_argument("--q-s", type=float, default=m.q_s, help=f"friction slope q_s [s/m] (default {m.q_s:g})")
    ap.add_argument("--eta", type=float, default=MAP_ETA, help=f"Magnus step bound (default {MAP_ETA})")
    ap.add_argument("--subset", type=int, default=None, help="benchmark subset size (>= 1; default 400; quick 40)")
    ap.add_argument("--no-benchmark", action="store_true", help="skip the per-point solve_ivp comparison")
    return ap


def main(argv=None) -> int:
    import numpy as np

    from dataclasses import replace

    from rotorbearing.io import save_figure, save_json, save_npz, versions
    from rotorbearing.reduced.params import PAPER_PARAMETERS
    from rotorbearing.reduced.regime_map import RegimeMapParams, compute_regime_map
    from rotorbearing.reduced.regime_map_plot import plot_regime_map
    from rotorbearing.studies.quick import quick_settings

    args = build_parser().parse_args(argv)
    quick = quick_settings("regime_map") if args.quick else {}  # models/studies/quick.toml
    n_def = quick.get("n_grid", 200)
    n_a, n_w = check_count("--n-a", args.n_a, lo=2), check_count("--n-w", args.n_w, lo=2)
    subset = check_count("--subset", args.subset)
    model = replace(PAPER_PARAMETERS, q_s=args.q_s, n0=args.n0, damping_n_s_m=args.damping)
    params = RegimeMapParams(
        model=model, a_max=args.a_max, n_a=n_def if n_a is None else n_a, omega_min_rad_s=args.w_min,
        omega_max_rad_s=args.w_max, n_omega=n_def if n_w is None else n_w, eta=args.eta,
    )
    out = check_out_dir(args.out)
    t0 = time.perf_counter()
    rmap = compute_regime_map(params)
    t_map = time.perf_counter() - t0
    summary = rmap.summary()
    summary["timings_s"] = {"regime_map": t_map}
    summary["positive_real_unstable_points"] = int(np.count_nonzero(
        (~rmap.stable) & rmap.real_multipliers & (rmap.multipliers[..., 0].real > 0)))
    if not args.no_benchmark:
        from rotorbearing.studies.regime_map_benchmark import run_benchmark

        n_sub = subset if subset is not None else quick.get("benchmark_subset", 400)
        t1 = time.perf_counter()
        summary["benchmark"] = run_benchmark(params, n_subset=n_sub, repeat=quick.get("benchmark_repeat", 3))
        summary["timings_s"]["benchmark"] = time.perf_counter() - t1
    summary["versions"] = versions()
    save_npz(out / "regime_map.npz", **rmap.arrays())
    t2 = time.perf_counter()
    save_figure(plot_regime_map(rmap), out / "regime_map.png", dpi=110)
    summary["timings_s"]["figure"] = time.perf_counter() - t2
    save_json(out / "summary.json", summary)
    fr = summary["regime_fractions"]
    print(f"regime map {params.n_a} x {params.n_omega}: {t_map:.3f} s; stable fraction "
          f"{summary['stable_fraction']:.3f}; " + ", ".join(f"{k} {v:.3f}" for k, v in fr.items()))
    if "benchmark" in summary:
        b = summary["benchmark"]
        print(f"benchmark: per-point loop {b['per_point_loop']['extrapolated_grid_time_s']:.2f} s (extrapolated, "
              f"rtol {b['per_point_loop']['chosen_rtol']:.0e}) vs batched {b['batched_grid']['grid_time_s']:.4f} s: "
              f"speed-up {b['batched_grid']['speedup_vs_loop']:.0f}x (errors "
              f"{b['per_point_loop']['max_error']:.1e} / {b['batched_grid']['max_error_on_subset']:.1e})")
    print(f"wrote {out}/regime_map.npz, regime_map.png, summary.json")
    return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
