"""Benchmark of the multibody model: wall seconds per simulated second at 87 rpm, with its lower bound.

Run as a script (not a test)::

    python benchmarks/bench_multibody.py [--t-end 0.1] [--repeat 2] [--json] [--out FILE]

For both load cases (``0.2mpa``, ``zero-load``) at 87 rpm it times, in the same run and
interleaved, the dynamic solve (static equilibrium not included, the start-up ramp
included) of

- ``model``: the default model (contact, friction, partitioned staves);
- ``monolithic``: the staves inside Exudyn's Newton iteration (``solver.stave_coupling``);
- ``lower_bound``: the same shaft with Exudyn's built-in linear springs at the segment
  centres instead of contact, friction and staves (``stern_bearing.model = "linear"``);
- ``housing``: the default model with the bearing housing (``housing.enabled``, at 2e-5 s),

each through :func:`rotorbearing.multibody.simulate.simulate_multibody`, at the default
shaft step, at 2e-5 s and at ``--extra-steps`` (the monolithic model only at 2e-5 s, where
it is stable). With
``--repeat N`` every configuration runs N times (interleaved) and the fastest is kept: the
machine's noise only ever adds time. ``--json`` prints the result as JSON (also written to
``--out``, default ``benchmarks/results.json``), with the ratio model / lower bound at each
step.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from pathlib import Path

from rotorbearing.io import save_json, to_jsonable, versions

HERE = Path(__file__).resolve().parent
CASES = ("0.2mpa", "zero-load")
REFERENCE_STEP_S = 2e-5


def _params(load_case, variant, step_s, t_end_s):
    from rotorbearing.campaign.load_comparison import campaign_params

    over = {"solver": {"step_s": step_s}, "operating": {"ramp_s": 0.05, "settle_s": 0.0, "record_s": t_end_s - 0.05}}
    if variant == "monolithic":
        over["solver"]["stave_coupling"] = "monolithic"
    if variant == "lower_bound":
        over["stern_bearing"] = {"model": "linear"}
    if variant == "housing":
        over["housing"] = {"enabled": True}
    return campaign_params(load_case, 87.0, "default", over)


def time_run(load_case, variant, step_s, t_end_s):
    """One timed run: status, seconds per simulated second, steps, Newton iterations per step."""
    from rotorbearing.multibody.simulate import simulate_multibody

    res = simulate_multibody(_params(load_case, variant, step_s, t_end_s))
    inf = res.info
    steps = max(int(inf.get("steps", 1)), 1)
    return {"status": res.status, "s_per_s": float(inf["dynamic_wall_s"]) / t_end_s, "steps": steps,
            "newton_per_step": inf.get("newton_iterations", 0) / steps}


def main(argv=None) -> int:
    from rotorbearing.multibody.params import MultibodySolverSettings

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--t-end", type=float, default=0.1, help="simulated time per run [s] (default 0.1, > 0.05)")
    ap.add_argument("--repeat", type=int, default=1, help="runs per configuration, fastest kept (default 1)")
    ap.add_argument("--json", action="store_true", help="print the result as JSON")
    ap.add_argument("--out", type=Path, default=HERE / "results.json")
    ap.add_argument("--extra-steps", type=float, nargs="*", default=[1e-4],
                    help="further shaft steps [s] to time, for information (default 1e-4; the convergence study "
                         "says which steps are accurate)")
    args = ap.parse_args(argv)
    if not args.t_end > 0.05:
        ap.error(f"--t-end = {args.t_end:g} must exceed the 0.05 s ramp")
    if args.repeat < 1:
        ap.error(f"--repeat = {args.repeat} must be >= 1")
    default_step = MultibodySolverSettings().step_s
    steps = sorted({default_step, REFERENCE_STEP_S, *args.extra_steps}, reverse=True)
    configs = [(lc, v, s) for lc in CASES for s in steps for v in ("model", "lower_bound")]
    configs += [(lc, v, REFERENCE_STEP_S) for lc in CASES for v in ("monolithic", "housing")]
    best = {}
    for _ in range(args.repeat):
        for lc, v, s in configs:
            r = time_run(lc, v, s, args.t_end)
            key = (lc, v, s)
            if key not in best or r["s_per_s"] < best[key]["s_per_s"]:
                best[key] = r
    out = {"t_end_s": args.t_end, "speed_rpm": 87.0, "default_step_s": default_step, "repeat": args.repeat,
           "cpu_count": os.cpu_count(), "versions": versions(), "cases": {}}
    for lc in CASES:
        rows = {}
        for s in steps:
            m, lb = best[(lc, "model", s)], best[(lc, "lower_bound", s)]
            rows[f"{s:g}"] = {"model": m, "lower_bound": lb, "ratio": m["s_per_s"] / lb["s_per_s"]}
        mono = best[(lc, "monolithic", REFERENCE_STEP_S)]
        m2 = best[(lc, "model", REFERENCE_STEP_S)]
        rows[f"{REFERENCE_STEP_S:g}"]["monolithic"] = mono
        hous = best[(lc, "housing", REFERENCE_STEP_S)]
        rows[f"{REFERENCE_STEP_S:g}"]["housing"] = {**hous, "ratio_to_model": hous["s_per_s"] / m2["s_per_s"]}
        out["cases"][lc] = rows
    save_json(args.out, to_jsonable(out))
    if args.json:
        print(json.dumps(to_jsonable(out), indent=1))
    else:
        print(f"{'case':<10} {'step [s]':>8} {'model s/s':>9} {'lower bound':>11} {'ratio':>6} {'Newton/step':>11}")
        for lc, rows in out["cases"].items():
            for s, r in rows.items():
                print(f"{lc:<10} {s:>8} {r['model']['s_per_s']:>9.2f} {r['lower_bound']['s_per_s']:>11.2f} "
                      f"{r['ratio']:>6.2f} {r['model']['newton_per_step']:>11.2f}")
            print(f"{lc:<10} {'2e-05':>8} monolithic {rows['2e-05']['monolithic']['s_per_s']:.2f} s/s")
            h = rows["2e-05"]["housing"]
            print(f"{lc:<10} {'2e-05':>8} housing {h['s_per_s']:.2f} s/s ({h['ratio_to_model']:.2f}x the model)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
