"""Benchmark of the FE shaft kind in the whole model: s/s at 0.2 MPa, 87 rpm, its linear-spring bound,
the kernels' own time per step, the rigid chain beside it, and the step convergence study for this shaft.

Run as a script (not a test)::

    python benchmarks/bench_fe_coupled.py [--t-end 0.3] [--steps 2e-5 1e-4 2e-4] [--modes 0 20 40]
        [--repeat 1] [--convergence] [--out benchmarks/fe_coupled.json]

1. Timing, in one run, interleaved (fastest of ``--repeat``), one thread: for every step and every
   shaft (``fe`` full mesh and Craig-Bampton with ``--modes`` modes, ``rigid_body_chain``)

   - ``model``: the default model (contact, friction, partitioned staves; ``campaign_params("0.2mpa",
     87, "default")`` with a 0.05 s ramp, no settling, ``--t-end`` simulated), static equilibrium
     first, then the dynamic solve timed (process CPU time and wall time of ``run_dynamic``);
   - ``linear``: the same shaft with Exudyn's built-in linear spring-dampers at the segment centres
     (segment liner stiffness and contact damping), no user function: the chain's
     ``stern_bearing.model = "linear"``; for the FE shaft (whose stations are coordinates, not
     bodies) one ``ObjectConnectorCoordinateSpringDamper`` on ``uy`` and one on ``uz`` per segment;
   - the kernels' own time: the bearing element's force and Jacobian user functions and the stave
     post-step hook, timed inside the run (``time.perf_counter`` around each call, the Python
     wrapper included; ``time.process_time``): the floor of this formulation.

2. ``--convergence`` (``--report-only`` redoes the comparisons from a saved ``--out``;
   ``--convergence-only RPM ...`` runs only this study, at those speeds and ``--steps``): the method of ``benchmarks/convergence_step.py`` (ensemble of four members
   perturbed in tolerances and start time; every step's ensemble mean against the 2e-5 s ensemble,
   with that ensemble's scatter, 2 % on amplitude and mean forces, one FFT bin on frequencies, the
   Hann scalloping on the band peak) for the FE shaft (``--conv-modes``), at a reduced size: 0.2 MPa
   and 87 rpm only, the default campaign window.

Writes ``--out`` (JSON) and ``--out`` with ``.md``; prints the tables.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from pathlib import Path

import numpy as np

from rotorbearing.io import save_json, to_jsonable, versions

HERE = Path(__file__).resolve().parent
SPEED_RPM = 87.0


def _params(kind, modes, step_s, t_end_s, linear=False, extra=None):
    from rotorbearing.campaign.load_comparison import campaign_params

    over = {"solver": {"step_s": step_s}, "operating": {"ramp_s": 0.05, "settle_s": 0.0, "record_s": t_end_s - 0.05}}
    if kind == "fe":
        over["shaft"] = {"kind": "fe", "fe_modes": int(modes)}
    if linear and kind != "fe":
        over["stern_bearing"] = {"model": "linear"}
    for k, v in (extra or {}).items():
        over.setdefault(k, {}).update(v)
    return campaign_params("0.2mpa", SPEED_RPM, "default", over)


class _Timer:
    """Accumulated process CPU seconds and calls of wrapped callables."""

    def __init__(self):
        self.s, self.calls = 0.0, 0

    def wrap(self, fn):
        def timed(*a, **k):
            t0 = time.process_time()
            try:
                return fn(*a, **k)
            finally:
                self.s += time.process_time() - t0
                self.calls += 1
        return timed


def _instrument(built):
    """Time the stern bearing's force, Jacobian and stave hook inside the run; returns the timers."""
    bearing = next(c for c in built.components if c.name == "stern_bearing")
    ev = built.handles["stern_bearing"].user_function
    timers = {"force": _Timer(), "jacobian": _Timer(), "staves": _Timer()}
    ev.force = timers["force"].wrap(ev.force)
    ev.jacobian = timers["jacobian"].wrap(ev.jacobian)
    orig = bearing.post_step

    def post_step(built_):
        hook = orig(built_)
        return None if hook is None else timers["staves"].wrap(hook)

    bearing.post_step = post_step
    return timers


def _add_fe_linear_springs(mbs, built):
    """The FE shaft's linear-spring bearing: coordinate spring-dampers on uy, uz at every segment station."""
    import exudyn.itemInterface as eii

    p, h = built.params, built.handles["shaft"]
    k = p.segment_stiffness_n_m
    c = p.stern_bearing.contact_damping_ratio_s * k
    gnode = mbs.AddNode(eii.NodePointGround(referenceCoordinates=[0.0, 0.0, 0.0]))
    mg = mbs.AddMarker(eii.MarkerNodeCoordinate(nodeNumber=gnode, coordinate=0))
    for x in p.segment_centres_m():
        for d in ("uy", "uz"):
            m = h.coordinate_marker(mbs, x, d)
            mbs.AddObject(eii.ObjectConnectorCoordinateSpringDamper(markerNumbers=[mg, m], stiffness=k, damping=c))


def _build(kind, modes, step_s, t_end_s, variant):
    """The built model: :func:`build_multibody`, or for the FE shaft's linear bound its components with
    the stern bearing replaced by the coordinate springs."""
    from rotorbearing.multibody.build import BuiltModel, build_multibody, model_components
    from rotorbearing.multibody.component import Component

    p = _params(kind, modes, step_s, t_end_s, linear=variant == "linear")
    if not (kind == "fe" and variant == "linear"):
        return build_multibody(p)
    import exudyn as exu

    class _Springs(Component):
        name = "stern_bearing"

        def add(self, mbs, built):
            _add_fe_linear_springs(mbs, built)
            return {}

    parts = tuple(c for c in model_components(p) if c.name != "stern_bearing") + (_Springs(),)
    SC = exu.SystemContainer()
    mbs = SC.AddSystem()
    built = BuiltModel(SC=SC, mbs=mbs, params=p, components=parts)
    for c in parts:
        built.handles[c.name] = c.add(mbs, built)
    return built


def time_coupled(kind, modes, step_s, t_end_s, variant):
    """One timed dynamic solve: CPU and wall s/s, steps, Newton iterations, kernel time, key metrics."""
    from rotorbearing.multibody.simulate import collect_signals, run_dynamic
    from rotorbearing.multibody.static import equilibrate

    built = _build(kind, modes, step_s, t_end_s, variant)
    built.mbs.Assemble()
    static = equilibrate(built)
    for c in built.components:
        c.before_run(built, preload=True)
    op = built.params.operating
    n_samples = int(np.floor((t_end_s - 0.05) * op.sample_rate_hz + 1e-9)) + 1
    for c in built.components:
        c.set_samples(built, 0.05, op.sample_rate_hz, n_samples)
    timers = _instrument(built) if variant == "model" else None
    c0 = time.process_time()
    run = run_dynamic(built, t_end_s)
    cpu = time.process_time() - c0
    info = run["info"]
    steps = max(int(info.get("steps", 1)), 1)
    out = {"kind": kind, "modes": int(modes), "step_s": step_s, "variant": variant, "status": run["status"],
           "static_converged": bool(static.converged), "cpu_s_per_s": cpu / t_end_s,
           "wall_s_per_s": run["wall_s"] / t_end_s, "steps": steps,
           "newton_per_step": info.get("newton_iterations", 0) / steps,
           "jacobians": info.get("jacobian_updates", info.get("newton_jacobians"))}
    if kind == "fe":
        out["n_coordinates"] = int(built.handles["shaft"].layout.n_coordinates)
    if timers is not None:
        kt = sum(t.s for t in timers.values())
        out["kernel_s_per_step"] = kt / steps
        out["kernel_s_per_s"] = kt / t_end_s
        out["kernel_calls"] = {k: t.calls for k, t in timers.items()}
        out["kernel_s"] = {k: t.s for k, t in timers.items()}
        ts = 0.05 + np.arange(n_samples) / op.sample_rate_hz
        _, sig, _ = collect_signals(built, ts)
        j = int(np.argmax(sig["normal_force"].mean(axis=0)))
        half = sig["stave_x"][:, j][n_samples // 2:]
        out["metrics"] = {"normal_force_mean_n": float(sig["normal_force"][:, j].mean()),
                          "friction_torque_mean_n_m": float(sig["friction_torque"].mean()),
                          "stave_amplitude_m": 0.5 * float(np.ptp(half)),
                          "static_segment_forces_n": static.segment_forces_n.tolist()}
    return out


def convergence(modes, speeds_rpm=(SPEED_RPM,), steps_s=(2e-5, 5e-5, 1e-4, 2e-4)):
    """convergence_step.py's method for the FE shaft with ``modes`` (0: full mesh), both loads at
    ``speeds_rpm``, ``steps_s`` (the first the reference)."""
    if str(HERE) not in sys.path:
        sys.path.insert(0, str(HERE))
    import convergence_step as cs

    cs.CASES = [(lc, float(n)) for lc in ("0.2mpa", "zero-load") for n in speeds_rpm]
    cs.STEPS_S = tuple(steps_s)
    cs.MEMBERS = {k: {**v, "shaft": {"kind": "fe", "fe_modes": int(modes)}} for k, v in cs.MEMBERS.items()}
    jobs = [(lc, n, s, m) for lc, n in cs.CASES for s in cs.STEPS_S for m in cs.MEMBERS]
    runs = [cs.run_one(j) for j in jobs]
    rows = cs.assess(runs)
    verdict = {f"{s:g}": all(r["ok"] for r in rows if r["step_s"] == s) for s in cs.STEPS_S[1:]}
    return {"modes": int(modes), "steps_s": list(cs.STEPS_S), "members": list(cs.MEMBERS), "runs": runs,
            "assessment": rows, "accepted": verdict, "markdown": cs.markdown(rows, runs)}


def basis_against_full(runs, full_runs, step_s=2e-5, reference_step_s=None):
    """A reduced basis's ensemble at ``step_s`` against the full mesh's ensemble at ``step_s``, with
    convergence_step's bounds (the full ensemble's scatter, 2 % on amplitude and mean forces, one FFT
    bin, the band peak's scalloping): per load case and metric."""
    if str(HERE) not in sys.path:
        sys.path.insert(0, str(HERE))
    import convergence_step as cs

    ref_step = step_s if reference_step_s is None else reference_step_s
    ref = [dict(r, step_s=0.0) for r in full_runs if r["step_s"] in (ref_step, 0.0)]
    red = [r for r in runs if r["step_s"] == step_s]
    saved = cs.STEPS_S, cs.CASES
    cs.STEPS_S, cs.CASES = (0.0, step_s), [("0.2mpa", SPEED_RPM), ("zero-load", SPEED_RPM)]
    try:
        rows = cs.assess(ref + red)
    finally:
        cs.STEPS_S, cs.CASES = saved
    return {"step_s": step_s, "rows": rows, "all_within": all(r["ok"] for r in rows)}


def fe_against_chain(full_runs, chain_json=HERE / "convergence_step.json", step_s=2e-5):
    """The FE full mesh's ensemble at ``step_s`` against the rigid chain's (the committed
    ``convergence_step.json``, same method and members, another run) with the chain ensemble's bounds."""
    chain = [dict(r, step_s=0.0) for r in json.loads(Path(chain_json).read_text())["runs"]
             if r["step_s"] == step_s and r["speed_rpm"] == SPEED_RPM]
    return basis_against_full(full_runs, chain, step_s=step_s, reference_step_s=step_s)


def _markdown(out):
    lines = [f"# FE shaft kind in the whole model: 0.2 MPa, {SPEED_RPM:g} rpm, {out['t_end_s']:g} s simulated", "",
             "| shaft | coordinates | step [s] | variant | CPU s/s | wall s/s | Newton/step | kernels s/s | "
             "kernels us/step | ratio to linear (CPU) |", "|---|---|---|---|---|---|---|---|---|---|"]
    for key, r in out["timing"].items():
        lin = out["timing"].get(key.replace("/model", "/linear"))
        ratio = r["cpu_s_per_s"] / lin["cpu_s_per_s"] if lin and r["variant"] == "model" else float("nan")
        ks = r.get("kernel_s_per_s", float("nan"))
        kus = 1e6 * r.get("kernel_s_per_step", float("nan"))
        lines.append(f"| {r['kind']}{'' if r['kind'] != 'fe' else (' CB ' + str(r['modes']) if r['modes'] else ' full')}"
                     f" | {r.get('n_coordinates', '-')} | {r['step_s']:g} | {r['variant']} | {r['cpu_s_per_s']:.3f} | "
                     f"{r['wall_s_per_s']:.3f} | {r['newton_per_step']:.2f} | {ks:.3f} | {kus:.1f} | {ratio:.2f} |")
    for name, c in out.get("convergence", {}).items():
        lines += ["", f"## Step convergence, FE shaft {name} (accepted: {c['accepted']})", "", c["markdown"]]
    for name, b in out.get("basis_vs_full", {}).items():
        title = name if "vs" in name else f"{name} against the full mesh"
        lines += ["", f"## {title}, both at {b['step_s']:g} s (all within: {b['all_within']})", "",
                  "| load | metric | reference mean | reference scatter | deviation | bound | within |", "|---|---|---|---|---|---|---|"]
        for r in b["rows"]:
            if "deviation" in r:
                lines.append(f"| {r['load_case']} | {r['metric']} | {r['reference_mean']:.4g} | "
                             f"{100 * r['reference_scatter']:.2f} % | {100 * r['deviation']:+.2f} % | "
                             f"{100 * r['bound']:.2f} % | {'yes' if r['ok'] else 'NO'} |")
    return "\n".join(lines) + "\n"


def _compare(out):
    """The reduced bases against the full mesh and the full mesh against the chain (from the runs in ``out``)."""
    if "full" in out.get("convergence", {}):
        full = out["convergence"]["full"]["runs"]
        out["basis_vs_full"] = {name: basis_against_full(c["runs"], full)
                                for name, c in out["convergence"].items() if name != "full"}
        out["basis_vs_full"]["full vs rigid chain"] = fe_against_chain(full)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--t-end", type=float, default=0.3, help="simulated time per timed run [s] (default 0.3)")
    ap.add_argument("--steps", type=float, nargs="+", default=[2e-5, 5e-5, 1e-4, 2e-4])
    ap.add_argument("--modes", type=int, nargs="+", default=[0, 20, 40], help="FE bases (0: full mesh)")
    ap.add_argument("--no-chain", action="store_true")
    ap.add_argument("--repeat", type=int, default=1)
    ap.add_argument("--convergence", action="store_true", help="run the step convergence study for the FE shaft")
    ap.add_argument("--conv-modes", type=int, nargs="+", default=[0, 40])
    ap.add_argument("--out", type=Path, default=HERE / "fe_coupled.json")
    ap.add_argument("--report-only", action="store_true", help="recompute the comparisons and the .md from --out")
    ap.add_argument("--convergence-only", type=float, nargs="+", metavar="RPM",
                    help="only the convergence study, at these speeds, steps --steps (first: reference), into --out")
    args = ap.parse_args(argv)
    if args.report_only:
        out = json.loads(args.out.read_text())
        _compare(out)
        save_json(args.out, to_jsonable(out))
        args.out.with_suffix(".md").write_text(_markdown(out))
        print(_markdown(out))
        return 0
    if args.convergence_only:
        out = {"versions": versions(), "convergence": {("full" if m == 0 else f"cb{m}"): convergence(
            m, args.convergence_only, args.steps) for m in args.conv_modes}}
        save_json(args.out, to_jsonable(out))
        md = "\n".join(f"## Step convergence, FE shaft {k} (accepted: {c['accepted']})\n\n{c['markdown']}"
                       for k, c in out["convergence"].items())
        args.out.with_suffix(".md").write_text(md)
        print(md)
        return 0
    if not args.t_end > 0.05 or args.repeat < 1:
        ap.error("--t-end > 0.05 s and --repeat >= 1 are required")
    shafts = [("fe", m) for m in args.modes] + ([] if args.no_chain else [("rigid_body_chain", 0)])
    best = {}
    for _ in range(args.repeat):
        for step in args.steps:
            for kind, m in shafts:
                for variant in ("model", "linear"):
                    key = f"{kind}{'' if kind != 'fe' else m}/{step:g}/{variant}"
                    r = time_coupled(kind, m, step, args.t_end, variant)
                    if key not in best or r["cpu_s_per_s"] < best[key]["cpu_s_per_s"]:
                        best[key] = r
                    print(key, f"{r['cpu_s_per_s']:.3f} CPU s/s", r["status"], flush=True)
    out = {"t_end_s": args.t_end, "speed_rpm": SPEED_RPM, "load_case": "0.2mpa", "repeat": args.repeat,
           "cpu_count": os.cpu_count(), "versions": versions(), "timing": best}
    if args.convergence:
        out["convergence"] = {("full" if m == 0 else f"cb{m}"): convergence(m) for m in args.conv_modes}
        _compare(out)
    save_json(args.out, to_jsonable(out))
    md = _markdown(out)
    args.out.with_suffix(".md").write_text(md)
    print(md)
    return 0


if __name__ == "__main__":
    sys.exit(main())
