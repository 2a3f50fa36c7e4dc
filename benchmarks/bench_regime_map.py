"""Benchmark: batched Floquet multipliers of the regime map against a per-point solve_ivp loop.

Run ``python benchmarks/bench_regime_map.py [--n-a 200 --n-w 200 --subset 400 --json FILE]``; the
measurement itself is :func:`rotorbearing.studies.regime_map_benchmark.run_benchmark` (also run by
``rotorbearing run regime-map``).

The method (reference, per-point loop at its best tolerance, batched grid, all in one run) is
described in that module's docstring.
"""

from __future__ import annotations

import argparse
import os
import sys

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

from rotorbearing.studies.regime_map_benchmark import run_benchmark  # noqa: E402


def main(argv=None) -> int:
    from dataclasses import replace

    from rotorbearing.reduced.params import PAPER_PARAMETERS
    from rotorbearing.reduced.regime_map import MAP_ETA, RegimeMapParams

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n-a", type=int, default=200)
    ap.add_argument("--n-w", type=int, default=200)
    ap.add_argument("--subset", type=int, default=400)
    ap.add_argument("--eta", type=float, default=MAP_ETA)
    ap.add_argument("--n0", type=float, default=0.0, help="mean normal displacement N0 [m] (c_mean = q_s K_b N0)")
    ap.add_argument("--damping", type=float, default=0.0, help="structural damping c [N s/m]")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--json", metavar="FILE", help="also write the result as JSON")
    args = ap.parse_args(argv)
    p = RegimeMapParams(model=replace(PAPER_PARAMETERS, n0=args.n0, damping_n_s_m=args.damping),
                        n_a=args.n_a, n_omega=args.n_w, eta=args.eta)
    res = run_benchmark(p, n_subset=args.subset, seed=args.seed)
    loop, grid = res["per_point_loop"], res["batched_grid"]
    print(f"grid {res['grid'][0]} x {res['grid'][1]} = {res['n_points']} points, subset {res['n_subset']}")
    for row in loop["ladder"]:
        print(f"  loop rtol {row['rtol']:.0e}: max error {row['max_error']:.2e}, "
              f"{1e3 * row['time_per_point_s']:.3f} ms/point")
    print(f"per-point loop (rtol {loop['chosen_rtol']:.0e}, error {loop['max_error']:.2e}): "
          f"extrapolated {loop['extrapolated_grid_time_s']:.2f} s")
    print(f"monodromy_batch (eta {grid['eta']}, error {grid['max_error_on_subset']:.2e}): "
          f"{grid['grid_time_s']:.4f} s -> speed-up {grid['speedup_vs_loop']:.0f}x")
    if args.json:
        from rotorbearing.io import save_json

        save_json(args.json, res)
    return 0


if __name__ == "__main__":
    sys.exit(main())
