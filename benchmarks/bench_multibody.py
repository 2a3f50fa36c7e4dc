"""Benchmark of the multibody model: wall seconds per simulated second at 87 rpm.

Run as a script (not a test)::

    /work/venv/bin/python benchmarks/bench_multibody.py [--t-end 0.1] [--profile]

For both load cases it times the dynamic solve of the contact + friction model
(default parameters: best-fit friction law, v_reg = 1e-2 m/s, step 2e-5 s), monolithic
(staves in Exudyn's Newton iteration) and partitioned (``stave_coupling="partitioned"``:
staves sub-stepped between the shaft steps), and, in the same run, the lower bound: the same shaft with Exudyn's built-in linear springs
at the segment centres instead of contact, friction and staves. It prints a table
and writes ``benchmarks/results.json`` with the timings, Exudyn's timer split,
Newton iterations, Jacobian updates, user-function calls and, with ``--profile``,
the top cProfile entries of the 0.2 MPa run.

With ``--study`` it also runs the accuracy/speed study of the solver and model options
(time step, Newton tolerance and iteration limit, friction regularisation v_reg, shaft
segments) on the 0.2 MPa case through :func:`rotorbearing.multibody.simulate.simulate_multibody`
(ramp 0.05 s, settle 0.05 s, recorded 0.05 s) and reports, per option, the time and the
change of the stave amplitude, the friction-band peak of the stave acceleration
(:func:`rotorbearing.analysis.fiv.band_metrics`), the mean stern-bearing force and the
mean friction torque against the default run of the same study.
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


def time_contact(params, t_end, *, quiet=True, stave_coupling="monolithic"):
    """Dynamic wall time of the contact model from static equilibrium to t_end (ramp included)."""
    from rotorbearing.multibody.build import build_multibody
    from rotorbearing.multibody.simulate import run_dynamic
    from rotorbearing.multibody.static import equilibrate

    built = build_multibody(params, stave_coupling=stave_coupling)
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
        "stave_coupling": stave_coupling,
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


#: Options of the study: label -> (solver-field changes, shaft n_elements, extra Exudyn settings).
STUDY = {
    "default": ({}, None, {}),
    "step 1e-5 s": ({"step_s": 1e-5}, None, {}),
    "step 4e-5 s": ({"step_s": 4e-5}, None, {}),
    "Newton rel 1e-7": ({"newton_rel_tol": 1e-7}, None, {}),
    "Newton rel 1e-5": ({"newton_rel_tol": 1e-5}, None, {}),
    "Newton maxIt 25 (old)": ({}, None, {"maxIterations": 25}),
    "v_reg 5e-3": ({"friction_v_reg_m_s": 5e-3}, None, {}),
    "v_reg 2e-2": ({"friction_v_reg_m_s": 2e-2}, None, {}),
    "v_reg 5e-2": ({"friction_v_reg_m_s": 5e-2}, None, {}),
    "10 shaft segments": ({}, 10, {}),
}


def _study_metrics(res):
    import numpy as np

    from rotorbearing.analysis.fiv import band_metrics

    x = res["stave_x"]
    a = res["stave_a"]
    bm = [band_metrics(res.t, a[:, i]) for i in range(a.shape[1])]
    return {
        "stave_amplitude_m": float(np.mean(0.5 * (x.max(axis=0) - x.min(axis=0)))),
        "band_peak_m_s2": float(np.mean([b["band_peak"] for b in bm])),
        "band_peak_hz": float(np.mean([b["band_peak_hz"] for b in bm])),
        "mean_stern_force_n": float(res["normal_force_total"].mean()),
        "mean_friction_torque_n_m": float(res["friction_torque"].mean()),
    }


def run_study(load=None, labels=None):
    """The option study (see module docstring); returns label -> timing, solver statistics, metrics."""
    import rotorbearing.multibody.build as build_mod
    from rotorbearing.multibody.simulate import simulate_multibody

    load = CASES["0.2mpa"] if load is None else load
    out = {}
    orig = build_mod.solver_settings
    for label, (solver, n_el, newton) in STUDY.items():
        if labels is not None and label not in labels:
            continue
        p = _params(load, n_el, ramp_s=0.05, settle_s=0.05, record_s=0.05)
        p = dataclasses.replace(p, solver=dataclasses.replace(p.solver, **solver))

        def patched(*a, _newton=newton, **k):
            ss = orig(*a, **k)
            for key, val in _newton.items():
                setattr(ss.timeIntegration.newton, key, val)
            return ss

        build_mod.solver_settings = patched
        try:
            t0 = time.perf_counter()
            res = simulate_multibody(p)
            wall = time.perf_counter() - t0
        finally:
            build_mod.solver_settings = orig
        inf = res.info
        row = {"status": res.status, "s_per_s": inf.get("seconds_per_simulated_second"), "wall_s": wall,
               "newton_per_step": inf.get("newton_iterations", 0) / max(inf.get("steps", 1), 1),
               "jacobians_per_step": inf.get("jacobian_updates", 0) / max(inf.get("steps", 1), 1),
               "steps": inf.get("steps")}
        if res.status == "success":
            row.update(_study_metrics(res))
        out[label] = row
        print(f"study {label}: {row}", flush=True)
    ref = out.get("default")
    if ref and ref["status"] == "success":
        for row in out.values():
            if row["status"] == "success":
                row["change_vs_default"] = {k: row[k] / ref[k] - 1.0 for k in
                                            ("stave_amplitude_m", "band_peak_m_s2", "mean_stern_force_n",
                                             "mean_friction_torque_n_m")}
                row["time_vs_default"] = row["s_per_s"] / ref["s_per_s"]
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--t-end", type=float, default=0.1, help="simulated time per case [s] (default 0.1)")
    ap.add_argument("--ramp", type=float, default=0.05, help="start-up ramp [s] (default 0.05)")
    ap.add_argument("--profile", action="store_true", help="cProfile the 0.2 MPa contact run")
    ap.add_argument("--n-elements", type=int, default=None, help="shaft segments (default from params)")
    ap.add_argument("--study", action="store_true", help="also run the option study (0.2 MPa, 0.15 s each)")
    ap.add_argument("--out", type=Path, default=HERE / "results.json")
    args = ap.parse_args(argv)
    rows = {}
    for name, lc in CASES.items():
        p = _params(lc, args.n_elements, ramp_s=args.ramp)
        rows[name] = {"contact": time_contact(p, args.t_end), "linear": time_linear(p, args.t_end),
                      "partitioned": time_contact(p, args.t_end, stave_coupling="partitioned")}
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
        pr = cProfile.Profile()
        pr.enable()
        time_contact(p, min(args.t_end, 0.05), stave_coupling="partitioned")
        pr.disable()
        buf = io.StringIO()
        pstats.Stats(pr, stream=buf).sort_stats("tottime").print_stats(14)
        profile += "\n--- partitioned ---\n" + buf.getvalue()
    print(f"{'case':<10} {'model':<8} {'DOF':>4} {'steps':>6} {'Newton/step':>11} {'Jac/step':>8} "
          f"{'s per sim s':>11} {'ratio':>6}")
    for name, r in rows.items():
        lo = r["linear"]["s_per_s"]
        for model in ("contact", "partitioned", "linear"):
            x = r[model]
            print(f"{name:<10} {model:<8} {x['dofs']:>4} {x['steps']:>6} "
                  f"{x['newton_iterations'] / max(x['steps'], 1):>11.2f} "
                  f"{x['jacobian_updates'] / max(x['steps'], 1):>8.3f} {x['s_per_s']:>11.1f} "
                  f"{x['s_per_s'] / lo:>6.1f}")
    if profile:
        print(profile)
    study = run_study() if args.study else None
    if study:
        print(f"{'option':<22} {'s/s':>7} {'x default':>9} {'Newton/step':>11} {'amp':>7} {'band pk':>8} "
              f"{'F_n':>7} {'T_f':>7}")
        for label, r in study.items():
            if r["status"] != "success":
                print(f"{label:<22} {r['status']}")
                continue
            c = r.get("change_vs_default", {})
            print(f"{label:<22} {r['s_per_s']:>7.1f} {r.get('time_vs_default', float('nan')):>9.2f} "
                  f"{r['newton_per_step']:>11.2f} "
                  + " ".join(f"{100 * c.get(k, float('nan')):>+6.1f}%" for k in
                             ("stave_amplitude_m", "band_peak_m_s2", "mean_stern_force_n", "mean_friction_torque_n_m")))
    save_json(args.out, {"t_end_s": args.t_end, "ramp_s": args.ramp, "n_elements": args.n_elements,
                         "cpu_count": os.cpu_count(), "results": rows, "profile": profile, "study": study,
                         "versions": versions()})
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
