"""Benchmark of the multibody model: wall seconds per simulated second at 87 rpm.

Run as a script (not a test)::

    /work/venv/bin/python benchmarks/bench_multibody.py [--t-end 0.1] [--profile]

For both load cases it times the dynamic solve of the contact + friction model
(default parameters: best-fit friction law, v_reg = 1e-2 m/s, step 2e-5 s) and, in
the same run, the lower bound: the same shaft with Exudyn's built-in linear springs
at the segment centres instead of contact, friction and staves. It prints a table
and writes ``benchmarks/results.json`` with the timings, Exudyn's timer split,
Newton iterations, Jacobian updates, user-function calls and, with ``--profile``,
the top cProfile entries of the 0.2 MPa run.
"""

from __future__ import annotations

import argparse
import cProfile
import contextlib
import dataclasses
import io
import os
import pstats
import sys
import time
from pathlib import Path

from rotorbearing.io import save_json, versions
from rotorbearing.multibody.params import LoadCase, MultibodyParams, OperatingParams

HERE = Path(__file__).resolve().parent
CASES = {"zero-load": LoadCase(name="zero-load"), "0.2mpa": LoadCase(name="0.2mpa", bearing_pressure_pa=0.2e6)}


def _params(load, n_elements=None, **op):
    p = MultibodyParams(load_case=load, operating=OperatingParams(**op))
    if n_elements is not None:
        p = dataclasses.replace(p, shaft=dataclasses.replace(p.shaft, n_elements=n_elements))
    return p


def time_contact(params, t_end, *, quiet=True):
    """Dynamic wall time of the contact model from static equilibrium to t_end (ramp included)."""
    from rotorbearing.multibody.build import build_multibody
    from rotorbearing.multibody.simulate import run_dynamic
    from rotorbearing.multibody.static import equilibrate

    built = build_multibody(params)
    built.mbs.Assemble()
    equilibrate(built)
    out = io.StringIO()
    with contextlib.redirect_stdout(out) if quiet else contextlib.nullcontext():
        run = run_dynamic(built, t_end, timers=True)
    ev = built.bearing.user_function
    return {
        "status": run["status"],
        "wall_s": run["wall_s"],
        "s_per_s": run["wall_s"] / t_end,
        "t_end_s": t_end,
        "dofs": int(len(built.mbs.systemData.GetODE2Coordinates())),
        "force_calls_per_step": ev.calls / max(run["info"]["steps"], 1),
        "jacobian_calls_per_step": ev.jac_calls / max(run["info"]["steps"], 1),
        **run["info"],
    }


def time_linear(params, t_end, *, quiet=True):
    """The lower bound: same shaft, linear springs at the segment centres (no staves, no friction)."""
    import exudyn as exu

    from rotorbearing.multibody.build import build_multibody, solver_settings

    built = build_multibody(params, bearing_model="linear")
    mbs = built.mbs
    mbs.Assemble()
    ss = solver_settings(params, 1.0)
    ss.staticSolver.loadStepDuration = 1e-9
    ss.staticSolver.verboseMode = 0
    mbs.SolveStatic(ss, updateInitialValues=True)
    ss = solver_settings(params, t_end)
    ss.show.computationTime = True
    out = io.StringIO()
    t0 = time.perf_counter()
    with contextlib.redirect_stdout(out) if quiet else contextlib.nullcontext():
        ok = mbs.SolveDynamic(ss, solverType=exu.DynamicSolverType.GeneralizedAlpha)
    wall = time.perf_counter() - t0
    it = mbs.sys["dynamicSolver"].it
    tm = mbs.sys["dynamicSolver"].timer
    return {
        "status": "success" if ok else "failed",
        "wall_s": wall,
        "s_per_s": wall / t_end,
        "t_end_s": t_end,
        "dofs": int(len(mbs.systemData.GetODE2Coordinates())),
        "steps": int(it.currentStepIndex),
        "newton_iterations": int(it.newtonStepsCount),
        "jacobian_updates": int(it.newtonJacobiCount),
        "timers_s": {k: float(getattr(tm, k)) for k in dir(tm) if not k.startswith("_")
                     and isinstance(getattr(tm, k), float)},
    }


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--t-end", type=float, default=0.1, help="simulated time per case [s] (default 0.1)")
    ap.add_argument("--ramp", type=float, default=0.05, help="start-up ramp [s] (default 0.05)")
    ap.add_argument("--profile", action="store_true", help="cProfile the 0.2 MPa contact run")
    ap.add_argument("--n-elements", type=int, default=None, help="shaft segments (default from params)")
    ap.add_argument("--out", type=Path, default=HERE / "results.json")
    args = ap.parse_args(argv)
    rows = {}
    for name, lc in CASES.items():
        p = _params(lc, args.n_elements, ramp_s=args.ramp)
        rows[name] = {"contact": time_contact(p, args.t_end), "linear": time_linear(p, args.t_end)}
    profile = None
    if args.profile:
        p = _params(CASES["0.2mpa"], args.n_elements, ramp_s=args.ramp)
        pr = cProfile.Profile()
        pr.enable()
        time_contact(p, min(args.t_end, 0.05))
        pr.disable()
        buf = io.StringIO()
        pstats.Stats(pr, stream=buf).sort_stats("tottime").print_stats(12)
        profile = buf.getvalue()
    print(f"{'case':<10} {'model':<8} {'DOF':>4} {'steps':>6} {'Newton/step':>11} {'Jac/step':>8} "
          f"{'s per sim s':>11} {'ratio':>6}")
    for name, r in rows.items():
        lo = r["linear"]["s_per_s"]
        for model in ("contact", "linear"):
            x = r[model]
            print(f"{name:<10} {model:<8} {x['dofs']:>4} {x['steps']:>6} "
                  f"{x['newton_iterations'] / max(x['steps'], 1):>11.2f} "
                  f"{x['jacobian_updates'] / max(x['steps'], 1):>8.3f} {x['s_per_s']:>11.1f} "
                  f"{x['s_per_s'] / lo:>6.1f}")
    if profile:
        print(profile)
    save_json(args.out, {"t_end_s": args.t_end, "ramp_s": args.ramp, "n_elements": args.n_elements,
                         "cpu_count": os.cpu_count(), "results": rows, "profile": profile,
                         "versions": versions()})
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
