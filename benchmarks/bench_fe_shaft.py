"""Benchmark and Exudyn prototype of the FE shaft: ObjectGenericODE2 eigenvalues and time-integration cost.

Run as a script (not a test)::

    python benchmarks/bench_fe_shaft.py [--t-end 0.1] [--step 2e-5] [--n-elements 40]
        [--modes 20 40 80] [--repeat 1] [--no-chain] [--out benchmarks/fe_shaft.json]

What it does, in one run (one thread, this machine):

1. Builds the FE shaft of :mod:`rotorbearing.fe` with the multibody model's shaft parameters
   (5 m x 185 mm steel, ``rotorbearing.multibody.params.ShaftParams``) and its stations (the
   forward support, the six contact-segment centres), full mesh and Craig-Bampton bases (boundary:
   uy, uz, rx at the segments, ux, uy, uz at the forward support; ``--modes`` fixed-interface
   modes each).
2. Free-free: puts the full and one reduced model's constant M and K into an Exudyn
   ``ObjectGenericODE2`` on one ``NodeGenericODE2`` and compares ``mbs.ComputeODE2Eigenvalues``
   (dense) with numpy's ``scipy.linalg.eigh`` (all elastic frequencies below 2 kHz).
3. Time integration: the same shaft with the chain's linear lower-bound supports (the forward
   support spring-damper and one linear spring-damper per contact segment, the stiffness of
   ``stern_bearing.model = "linear"``; the drive coupling as a torsional spring to ground at
   x = 0, where the chain has the drive train), spinning at 87 rpm (the gyroscopic matrix times the spin
   in the damping matrix, plus Rayleigh beta = ``shaft.damping_s``), self weight (consistent) and the
   0.2 MPa extra load (22.5 kN over the six segment nodes) as a constant ``forceVector``, started at
   rest: generalized-alpha (spectral radius 0.8), EigenSparse, modified Newton with the
   project's tolerances, step ``--step``, ``--t-end`` simulated. Cost = wall time of
   ``SolveDynamic`` / simulated time. The response of a segment's uz is recorded to compare
   the reduced bases with the full mesh.
4. Beside it (unless ``--no-chain``): the rigid chain's lower bound of ``bench_multibody.py``
   (the same supports as Exudyn connectors, 0.2 MPa, 87 rpm, ramp included) at the same step.

Writes ``--out`` (JSON) and prints a table; benchmarks/fe_shaft.md discusses the numbers.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
import time
from pathlib import Path

import numpy as np

from rotorbearing.fe import FeShaftParams, PointSupport, RayleighDamping, build_fe_shaft, with_damping
from rotorbearing.fe.modal import undamped_modes
from rotorbearing.fe.reduction import craig_bampton
from rotorbearing.io import save_json, to_jsonable, versions

HERE = Path(__file__).resolve().parent

SPEED_RPM = 87.0
G_M_S2 = 9.81


def _setup():
    from rotorbearing.multibody.params import MultibodyParams

    mp = MultibodyParams()
    return mp, tuple(mp.segment_centres_m()), mp.forward_support.position_m


def boundary(seg, fwd):
    """Craig-Bampton boundary stations and DOFs: the contact kinematics' and the forward support's."""
    return (*seg, fwd), [("uy", "uz", "rx")] * len(seg) + [("ux", "uy", "uz")]


def service_supports(mp, seg, fwd):
    """The chain's linear lower-bound supports as PointSupports (forward spring-damper, segment springs)."""
    fs, sb, beta = mp.forward_support, mp.stern_bearing, mp.shaft.damping_s
    k_seg = mp.segment_stiffness_n_m
    c_seg = sb.contact_damping_ratio_s * k_seg
    out = [PointSupport(fwd, stiffness=(fs.axial_stiffness_n_m, fs.stiffness_n_m, fs.stiffness_n_m, 0, 0, 0),
                        damping=(beta * fs.axial_stiffness_n_m, fs.damping_n_s_m, fs.damping_n_s_m, 0, 0, 0),
                        name="forward")]
    out += [PointSupport(x, stiffness=(0, k_seg, k_seg, 0, 0, 0), damping=(0, c_seg, c_seg, 0, 0, 0),
                         name=f"segment{i}") for i, x in enumerate(seg)]
    k_t = mp.drive.coupling_stiffness_n_m_rad  # the drive coupling as a torsional spring to ground at x = 0
    out.append(PointSupport(0.0, stiffness=(0, 0, 0, k_t, 0, 0), damping=(0, 0, 0, beta * k_t, 0, 0), name="drive"))
    return tuple(out)


def mesh_load(model, mp, seg):
    """Self weight (consistent line load, -z) and the 0.2 MPa extra load p D L split over the segment
    nodes (as the chain's loads component splits it over the segments) [N]."""
    f = model.line_load(q_z_n_m=-mp.shaft.density_kg_m3 * mp.shaft.area_m2 * G_M_S2)
    extra = _extra_load_n(mp)
    for s in seg:
        f[model.mesh_dof(s, "uz")] -= extra / len(seg)
    return f


def _extra_load_n(mp):
    import dataclasses

    from rotorbearing.multibody.params import LoadCase

    return dataclasses.replace(mp, load_case=LoadCase(bearing_pressure_pa=0.2e6)).extra_load_n


def _container(a, sparse):
    """The matrix as given (dense numpy) or as an Exudyn MatrixContainer of sparse triplets
    (:func:`rotorbearing.multibody.fe_shaft.matrix_container`)."""
    if not sparse:
        return a
    from rotorbearing.multibody.fe_shaft import matrix_container

    return matrix_container(a)


def add_generic_ode2(mbs, model, damping=None, force=None, sparse=False):
    """One NodeGenericODE2 with model.n_coordinates coordinates and one ObjectGenericODE2 of constant matrices.

    ``sparse``: pass the matrices as sparse MatrixContainers (the full mesh's are banded).
    """
    import exudyn.itemInterface as eii

    n = model.n_coordinates
    node = mbs.AddNode(eii.NodeGenericODE2(referenceCoordinates=[0.0] * n, initialCoordinates=[0.0] * n,
                                           initialCoordinates_t=[0.0] * n, numberOfODE2Coordinates=n))
    kw = {"nodeNumbers": [node], "massMatrix": _container(model.mass, sparse),
          "stiffnessMatrix": _container(model.stiffness, sparse)}
    if damping is not None:
        kw["dampingMatrix"] = _container(damping, sparse)
    if force is not None:
        kw["forceVector"] = list(force)
    obj = mbs.AddObject(eii.ObjectGenericODE2(**kw))
    return node, obj


def eigen_check(model, f_max_hz=2000.0):
    """Exudyn's ComputeODE2Eigenvalues against numpy's eigh for a free-free model (elastic, < f_max)."""
    import exudyn as exu

    sc = exu.SystemContainer()
    mbs = sc.AddSystem()
    add_generic_ode2(mbs, model)
    mbs.Assemble()
    t0 = time.perf_counter()
    w2_exu, _ = mbs.ComputeODE2Eigenvalues()
    t_exu = time.perf_counter() - t0
    f_exu = np.sort(np.sqrt(np.abs(np.asarray(w2_exu)))) / (2 * math.pi)
    f_np, _ = undamped_modes(model)
    sel = (f_np > 0.5) & (f_np < f_max_hz)
    n_rigid = int(np.sum(f_np <= 0.5))
    return {"n_coordinates": model.n_coordinates, "n_compared": int(sel.sum()),
            "n_rigid_numpy": n_rigid, "n_rigid_exudyn": int(np.sum(f_exu <= 0.5)),
            "max_rel_diff": float(np.max(np.abs(f_exu[sel] / f_np[sel] - 1.0))),
            "first_elastic_hz": float(f_np[sel][0]), "exudyn_eigen_s": t_exu}


def _settings(step_s, t_end_s):
    import exudyn as exu

    from rotorbearing.multibody.params_run import MultibodySolverSettings

    sv = MultibodySolverSettings()
    ss = exu.SimulationSettings()
    ti = ss.timeIntegration
    ti.endTime = float(t_end_s)
    ti.numberOfSteps = max(1, int(round(t_end_s / step_s)))
    ti.newton.relativeTolerance = sv.newton_rel_tol
    ti.newton.absoluteTolerance = sv.newton_abs_tol
    ti.newton.maxIterations = sv.newton_max_iterations
    ti.newton.useModifiedNewton = True
    ti.generalizedAlpha.spectralRadius = sv.spectral_radius
    ti.verboseMode = 0
    ss.linearSolver.solverType = exu.LinearSolverType.EigenSparse
    ss.linearSolver.reuseAnalyzedPattern = True
    ss.solution.file.write = False
    ss.solution.sensors.writePeriod = step_s
    ss.show.computationTime = False
    return ss


def time_fe(model, mp, seg, step_s, t_end_s, sparse):
    """Wall and CPU seconds per simulated second of the spinning, loaded FE shaft; its segment-uz response."""
    import exudyn as exu

    omega = SPEED_RPM * 2 * math.pi / 60.0
    damped = with_damping(model, RayleighDamping(0.0, mp.shaft.damping_s))
    c = damped.damping + omega * damped.gyroscopic
    f = damped.basis.T @ mesh_load(model, mp, seg)
    sc = exu.SystemContainer()
    mbs = sc.AddSystem()
    node, _ = add_generic_ode2(mbs, damped, c, f, sparse)
    i_uz = model.coordinate(seg[3], "uz")
    sens = mbs.AddSensor(exu.itemInterface.SensorNode(nodeNumber=node, storeInternal=True,
                                                      outputVariableType=exu.OutputVariableType.Coordinates))
    mbs.Assemble()
    ss = _settings(step_s, t_end_s)
    t0, c0 = time.perf_counter(), time.process_time()
    ok = bool(mbs.SolveDynamic(ss, solverType=exu.DynamicSolverType.GeneralizedAlpha))
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    data = np.asarray(mbs.GetSensorStoredData(sens))
    it = mbs.sys["dynamicSolver"].it
    steps = max(int(it.currentStepIndex), 1)
    return {"ok": ok, "s_per_s": wall / t_end_s, "cpu_s_per_s": cpu / t_end_s, "steps": steps,
            "n_coordinates": model.n_coordinates,
            "newton_per_step": int(it.newtonStepsCount) / steps, "jacobian_updates": int(it.newtonJacobiCount),
            "segment_uz_m": data[:, 1 + i_uz], "time_s": data[:, 0]}


def static_check(model, mp, seg):
    """Static segment-uz deflection under the load [m] (numpy), for the response comparison."""
    u = model.static_deflection(mesh_load(model, mp, seg))
    return float(u[model.mesh_dof(seg[3], "uz")])


def time_chain(step_s, t_end_s):
    """The rigid chain's linear-spring lower bound at 0.2 MPa, 87 rpm (bench_multibody.time_run).

    ``s_per_s`` is the dynamic solve's wall time per simulated second (as bench_multibody);
    ``cpu_total_s_per_s`` the process CPU time of the whole run (build and static solve included,
    so an upper bound of the dynamic solve's CPU cost) per simulated second.
    """
    if str(HERE) not in sys.path:
        sys.path.insert(0, str(HERE))
    from bench_multibody import time_run

    c0 = time.process_time()
    r = time_run("0.2mpa", "lower_bound", step_s, t_end_s)
    return {**r, "cpu_total_s_per_s": (time.process_time() - c0) / t_end_s}


def build_models(mp, seg, fwd, n_elements, modes, supports):
    """{"full": model, "cb<N>": reduced model, ...} of the shaft with ``supports``."""
    p = FeShaftParams.from_shaft(mp.shaft, n_elements=n_elements, station_positions_m=(*seg, fwd))
    full = build_fe_shaft(p, supports)
    pos, dofs = boundary(seg, fwd)
    out = {"full": full}
    for n in modes:
        out[f"cb{n}"] = craig_bampton(full, pos, n, dofs)
    return out


def _band_error(model, full, f_max_hz):
    f_full, _ = undamped_modes(full)
    f_red, _ = undamped_modes(model)
    idx = np.flatnonzero((f_full > 0.5) & (f_full < f_max_hz))
    if idx.size and idx[-1] >= f_red.size:
        return float("inf")  # the reduced model has fewer modes than the band
    return float(np.max(np.abs(f_red[idx] / f_full[idx] - 1.0)))


def run(args):
    """All measurements as one JSON-able dict."""
    mp, seg, fwd = _setup()
    free = build_models(mp, seg, fwd, args.n_elements, args.modes, ())
    eig = {name: eigen_check(m) for name, m in free.items()}
    service = build_models(mp, seg, fwd, args.n_elements, args.modes, service_supports(mp, seg, fwd))
    band = {name: {f"{f:g}": _band_error(m, service["full"], f) for f in (500.0, 1000.0, 2000.0)}
            for name, m in service.items() if name != "full"}
    best = {}
    for _ in range(args.repeat):
        for name, m in service.items():
            for sparse in (True, False):
                key = f"{name}/{'sparse' if sparse else 'dense'}"
                r = time_fe(m, mp, seg, args.step, args.t_end, sparse)
                if key not in best or r["s_per_s"] < best[key]["s_per_s"]:
                    best[key] = r
        if not args.no_chain:
            r = time_chain(args.step, args.t_end)
            if "chain" not in best or r["s_per_s"] < best["chain"]["s_per_s"]:
                best["chain"] = r
    ref = best["full/sparse"]["segment_uz_m"]
    timing = {}
    for name, r in best.items():
        row = {k: v for k, v in r.items() if k not in ("segment_uz_m", "time_s")}
        if name != "chain":
            row["segment_uz_max_diff_to_full_m"] = float(np.max(np.abs(r["segment_uz_m"] - ref)))
            row["segment_uz_final_m"] = float(r["segment_uz_m"][-1])
        timing[name] = row
    return {"t_end_s": args.t_end, "step_s": args.step, "speed_rpm": SPEED_RPM, "n_elements": args.n_elements,
            "n_nodes": int(free["full"].node_x_m.size), "modes": list(args.modes), "repeat": args.repeat,
            "cpu_count": os.cpu_count(), "versions": versions(),
            "boundary": "uy, uz, rx at the 6 contact-segment centres; ux, uy, uz at the forward support",
            "free_free_eigenvalues": eig, "reduced_band_max_rel_error": band,
            "segment_uz_static_m": static_check(service["full"], mp, seg), "time_integration": timing}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--t-end", type=float, default=0.1, help="simulated time per run [s] (default 0.1)")
    ap.add_argument("--step", type=float, default=2e-5, help="time step [s] (default 2e-5)")
    ap.add_argument("--n-elements", type=int, default=40, help="target number of elements (default 40)")
    ap.add_argument("--modes", type=int, nargs="+", default=[20, 40, 80],
                    help="fixed-interface modes of the Craig-Bampton bases (default 20 40 80)")
    ap.add_argument("--repeat", type=int, default=1, help="runs per configuration, fastest kept (default 1)")
    ap.add_argument("--no-chain", action="store_true", help="skip the rigid chain's lower bound")
    ap.add_argument("--out", type=Path, default=HERE / "fe_shaft.json")
    args = ap.parse_args(argv)
    if not args.t_end > 0.05 and not args.no_chain:
        ap.error(f"--t-end = {args.t_end:g} must exceed the chain's 0.05 s ramp (or use --no-chain)")
    if args.repeat < 1 or args.step <= 0 or args.n_elements < 2:
        ap.error("--repeat >= 1, --step > 0 and --n-elements >= 2 are required")
    out = run(args)
    save_json(args.out, to_jsonable(out))
    print(f"{'basis':<12} {'coords':>6} {'wall s/s':>8} {'CPU s/s':>8} {'Newton/step':>11} "
          f"{'max |uz - full| [m]':>20}")
    for name, r in out["time_integration"].items():
        cpu = r.get("cpu_s_per_s", r.get("cpu_total_s_per_s", float("nan")))
        print(f"{name:<12} {str(r.get('n_coordinates', '-')):>6} {r['s_per_s']:>8.3f} {cpu:>8.3f} "
              f"{r['newton_per_step']:>11.2f} "
              f"{r.get('segment_uz_max_diff_to_full_m', float('nan')):>20.3e}")
    print(json.dumps(to_jsonable({"free_free_eigenvalues": out["free_free_eigenvalues"],
                                  "reduced_band_max_rel_error": out["reduced_band_max_rel_error"]}), indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
