"""Benchmark: batched Floquet multipliers of the regime map against a per-point solve_ivp loop.

Part of the regime-map study (:mod:`rotorbearing.studies.regime_map`, its ``benchmark`` entry);
standalone: ``python benchmarks/bench_regime_map.py [--n-a 200 --n-w 200 --subset 400 --json FILE]``.

Method (all measured in one run, on one machine):

1. Reference multipliers on a seeded random subset of the grid points: DOP853 at
   rtol 1e-13, atol 1e-15 (:func:`rotorbearing.reduced.floquet.monodromy`).
2. Per-point loop: the same function on the subset at the loosest rtol of
   1e-6, 3e-7, 1e-7, 3e-8, 1e-8, 1e-9 (atol = rtol / 100) whose largest multiplier
   error (:func:`rotorbearing.reduced.regime_map.multiplier_error`) is <= the target
   1e-6 -- the loop's best setting at the required accuracy. Its time per point times the
   grid size is the extrapolated loop time.
3. Batched: :func:`~rotorbearing.reduced.magnus.monodromy_batch` (the one batched Magnus
   monodromy) over the whole grid (best of ``repeat`` runs) at the map's ``eta``; its error
   is measured on the same subset.

The speed-up is the extrapolated loop time over the batched grid time.
"""

from __future__ import annotations

import math
import time

import numpy as np

__all__ = ["RTOL_LADDER", "TARGET_ERROR", "point_system", "per_point_multipliers", "run_benchmark"]

#: Tolerance ladder of the per-point loop, loosest first.
RTOL_LADDER = (1e-6, 3e-7, 1e-7, 3e-8, 1e-8, 1e-9)
TARGET_ERROR = 1e-6


def point_system(p, amplitude, omega):
    """The reduced system of one map point: the map's model with ``A`` [m] and ``w`` [rad/s] of the point."""
    from rotorbearing.reduced.model import ReducedSystem

    return ReducedSystem.from_params(p.model, float(amplitude), float(omega))


def per_point_multipliers(p, amplitudes, omegas, rtol, atol):
    """Multipliers (n, 2) from a loop of DOP853 monodromy solves; also the wall time [s]."""
    from rotorbearing.reduced.floquet import monodromy, multipliers_from_monodromy

    t0 = time.perf_counter()
    phis = [monodromy(point_system(p, a, w), rtol=rtol, atol=atol) for a, w in zip(amplitudes, omegas)]
    wall = time.perf_counter() - t0
    return multipliers_from_monodromy(np.array(phis)), wall


def _loop_ladder(p, a_sub, w_sub, mu_ref, target):
    """The per-point loop down :data:`RTOL_LADDER` until its error is <= ``target``: (ladder, chosen step)."""
    from rotorbearing.reduced.regime_map import multiplier_error

    ladder = []
    chosen = None
    for rtol in RTOL_LADDER:
        mu, wall = per_point_multipliers(p, a_sub, w_sub, rtol, rtol * 1e-2)
        err = float(multiplier_error(mu, mu_ref).max())
        ladder.append({"rtol": rtol, "atol": rtol * 1e-2, "max_error": err, "time_per_point_s": wall / a_sub.size})
        if err <= target:
            chosen = ladder[-1]
            break
    if chosen is None:
        chosen = ladder[-1]
    return ladder, chosen


def run_benchmark(params=None, *, n_subset=400, seed=0, repeat=3, target=TARGET_ERROR):
    """Measure the batched map against the per-point loop; returns a JSON-able dict."""
    from rotorbearing.reduced.floquet import multipliers_from_monodromy
    from rotorbearing.reduced.magnus import monodromy_batch
    from rotorbearing.reduced.regime_map import RegimeMapParams, multiplier_error

    p = RegimeMapParams() if params is None else params
    a, w = p.amplitudes(), p.omegas()
    m = p.model
    qa_grid = (m.q_s * m.k_b * a)[:, None] * np.ones((1, w.size))
    w_grid = np.ones((a.size, 1)) * w[None, :]
    n_grid = qa_grid.size
    rng = np.random.default_rng(seed)
    sub = np.sort(rng.choice(n_grid, size=min(n_subset, n_grid), replace=False))
    a_sub = (np.ones((1, w.size)) * a[:, None]).ravel()[sub]
    w_sub = w_grid.ravel()[sub]

    mu_ref, t_ref = per_point_multipliers(p, a_sub, w_sub, 1e-13, 1e-15)

    def batched(fn):
        best, phi = math.inf, None
        for _ in range(repeat):
            t0 = time.perf_counter()
            phi = fn(qa_grid, w_grid, m.c_mean, m.stiffness_n_m, m.mass_kg, eta=p.eta)
            best = min(best, time.perf_counter() - t0)
        err = multiplier_error(multipliers_from_monodromy(phi.reshape(-1, 2, 2)[sub]), mu_ref)
        return best, float(err.max())

    t_grid, err_grid = batched(monodromy_batch)

    ladder, chosen = _loop_ladder(p, a_sub, w_sub, mu_ref, target)
    t_loop = chosen["time_per_point_s"] * n_grid
    return {
        "grid": [int(a.size), int(w.size)],
        "n_points": int(n_grid),
        "n_subset": int(sub.size),
        "seed": seed,
        "target_max_error": target,
        "reference": {"method": "DOP853 rtol 1e-13 atol 1e-15 (rotorbearing.reduced.floquet.monodromy)",
                      "time_per_point_s": t_ref / sub.size},
        "per_point_loop": {
            "method": "rotorbearing.reduced.floquet.monodromy (solve_ivp DOP853) per point",
            "ladder": ladder,
            "chosen_rtol": chosen["rtol"],
            "max_error": chosen["max_error"],
            "accuracy_ok": chosen["max_error"] <= target,
            "time_per_point_s": chosen["time_per_point_s"],
            "extrapolated_grid_time_s": t_loop,
        },
        "batched_grid": {
            "method": "rotorbearing.reduced.magnus.monodromy_batch",
            "eta": p.eta,
            "c_mean_n_s_m": m.c_mean,
            "half_period_symmetry": m.c_mean == 0.0,
            "grid_time_s": t_grid,
            "max_error_on_subset": err_grid,
            "accuracy_ok": err_grid <= target,
            "speedup_vs_loop": t_loop / t_grid,
        },
        "timing": f"best of {repeat} for the batched runs; one pass for the loop",
    }
