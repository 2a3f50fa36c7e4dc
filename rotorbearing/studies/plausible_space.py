"""Does the 0.2 MPa load compress the linearly unstable speed range anywhere in the plausible parameter space?

Run with ``rotorbearing run plausible-space [--quick] [--confirm] [--out DIR] [--workers N]
[--executor processes|serial|dask] [--scheduler ADDR] [--no-progress]``. The space is
:data:`rotorbearing.stability.plausible.PLAUSIBLE_SPACE` (every uncertain parameter with its range and
source; docs/plausible_space.md). Each point is the assembled linear model
(:mod:`rotorbearing.stability.assembly`) at the seven test speeds under zero load and 0.2 MPa.

1. Morris screening (SALib, ``r`` trajectories, 4 levels): mu* and sigma of every output.
2. Sobol indices (SALib, Saltelli's scheme with a scrambled Sobol sequence, ``N (D + 2)`` points,
   first and total order with their 95 % bootstrap intervals) of the outputs: the stave-mode onset
   speed under each load, the number of unstable test speeds under each load (the size of the
   unstable set: the set itself is not a scalar), and the indicator "the 0.2 MPa unstable set is a
   strict subset of the zero-load one" (stave modes; also with any mode).
3. ``fraction_compressing``: the share of the Sobol base points (the 2 N rows of the matrices A and
   B, each uniform over the space) where the indicator holds, with a Wilson 95 % interval;
   ``region``: per parameter, the range and 5-95 % quantiles of the compressing base points (each
   block counted once: an AB_i row is a near-duplicate of its block's A row), or, when there are
   none, of the five points closest to compressing (largest zero-load onset minus 0.2 MPa onset, one
   per block: the confirmations' rows); ``confirmations``: five points for time-domain ensembles (the closest to compressing,
   at most one per Sobol block: :func:`rotorbearing.stability.plausible.confirmation_rows`), listed
   with status "not run".
4. ``--confirm`` (a separate stage, :mod:`rotorbearing.studies.plausible_confirm`): the load
   comparison's time-domain ensembles at those points, read from the folder's points.npz; it
   rewrites only ``confirmations`` (status "run" with the detected sets, probabilities, range
   verdicts and whether they follow the linear sets), ``confirmation_run`` and report.md.

The points run as chunks on the sweep engine (one case per chunk of points: a case per point would
write 10^4 files and capture 10^4 consoles for a tenth of a second of work each), so the run is
resumable and runs serially, on processes or on Dask. Outputs: summary.json, report.md, figures/
(default folder results/plausible_space, or results/plausible_space_quick with --quick).
"""

from __future__ import annotations

import os
import sys
import time
import warnings
from pathlib import Path

import numpy as np

from rotorbearing.argparsing import ArgumentParser, check_count, check_out_dir
from rotorbearing.io import atomic_write_text, save_figure, save_json, versions
from rotorbearing.stability.plausible import OUTPUTS, base_rows, confirmation_rows  # noqa: F401 (the study's names)
from rotorbearing.studies import RESULTS_DIR

DEFAULT_OUT = RESULTS_DIR / "plausible_space"

#: Sizes of a run: Morris trajectories r, Sobol base samples N (768 (D + 2) + 20 (D + 1) = 10224
#: points, about 10^4; 768 is not a power of 2, which costs the Sobol sequence its balance, not its
#: validity), points per chunk,
#: the assembly's basis (12 fixed-interface modes: the stave modes within 2e-4 where the onset is
#: decided, docs/plausible_space.md) and the seeds.
SIZES = {
    "default": {"morris_r": 20, "sobol_n": 768, "chunk": 256, "n_elements": 40, "n_modes": 12, "seed": 16},
    "quick": {"morris_r": 4, "sobol_n": 16, "chunk": 64, "n_elements": 40, "n_modes": 12, "seed": 16},
}


def parse_args(argv):
    p = ArgumentParser(prog="rotorbearing run plausible-space", description=__doc__.splitlines()[0])
    p.add_argument("--quick", action="store_true", help="Morris r = 4, Sobol N = 16 (256 points, about a minute)")
    p.add_argument("--out", type=Path, default=None, help=f"output folder (default {DEFAULT_OUT})")
    p.add_argument("--workers", type=int, default=None, help="worker processes (>= 1; default: all cores)")
    p.add_argument("--executor", choices=("processes", "serial", "dask"), default="processes")
    p.add_argument("--scheduler", default=None, help="address of a Dask scheduler (with --executor dask)")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.add_argument("--confirm", action="store_true",
                   help="run only the time-domain confirmations of the points in --out (reads points.npz and "
                        "summary.json there; with --quick the quick preset at 87 rpm)")
    p.add_argument("--protocol", default=None,
                   help="with --confirm: rundown or rest (default: the preset's [ensemble] protocol)")
    return p.parse_args(argv)


def problem():
    """The SALib problem: every parameter on the unit interval (mapped to its range by the space)."""
    from rotorbearing.stability.plausible import PLAUSIBLE_SPACE

    return {"num_vars": len(PLAUSIBLE_SPACE), "names": [q.name for q in PLAUSIBLE_SPACE],
            "bounds": [[0.0, 1.0]] * len(PLAUSIBLE_SPACE)}


def chunk_records(kind, X, sizes):
    """Sweep-engine records of the rows of ``X`` (unit cube), ``sizes["chunk"]`` rows each."""
    from rotorbearing.stability.plausible import LOAD_CASES, SPEEDS_RPM

    names = problem()["names"]
    c = int(sizes["chunk"])
    return [{"case_id": f"{kind}_{i // c:04d}", "names": names, "rows": np.asarray(X[i:i + c]).tolist(),
             "speeds_rpm": list(SPEEDS_RPM), "load_cases": list(LOAD_CASES), "n_elements": sizes["n_elements"],
             "n_modes": sizes["n_modes"]} for i in range(0, len(X), c)]


def outputs_of(outcomes):
    """(n_points, len(OUTPUTS)) array and the converged flags from the chunks' summaries (in order)."""
    from rotorbearing.stability.plausible import LOAD_CASES

    rows, ok = [], []
    for o in outcomes:
        if not o.ok:
            raise RuntimeError(f"chunk {o.case_id} failed: {o.error}")
        r = o.summary["results"]
        z, l = r[LOAD_CASES[0]], r[LOAD_CASES[1]]
        for i in range(len(z["stave_mask"])):
            sz, sl, az, al = z["stave_mask"][i], l["stave_mask"][i], z["any_mask"][i], l["any_mask"][i]
            rows.append([z["stave_onset_rpm"][i], l["stave_onset_rpm"][i], bin(sz).count("1"), bin(sl).count("1"),
                         float((sl & ~sz) == 0 and sl != sz), float((al & ~az) == 0 and al != az)])
            ok.append(bool(z["converged"][i] and l["converged"][i]))
    return np.array(rows, dtype=float), np.array(ok)


def _run_points(kind, X, sizes, out, args, workers):
    from rotorbearing.sweep import run_cases
    from rotorbearing.stability.plausible import evaluate_chunk

    records = chunk_records(kind, X, sizes)
    t0 = time.perf_counter()
    outcomes = run_cases(evaluate_chunk, records, out / kind, executor=args.executor, workers=workers,
                         scheduler=args.scheduler, progress=not args.no_progress, desc=f"plausible space, {kind}")
    Y, ok = outputs_of(outcomes)
    timing = {"points": int(len(X)), "chunks": len(records), "wall_s": time.perf_counter() - t0,
              "cpu_s_of_the_chunks": float(sum(o.summary["cpu_s"] for o in outcomes)),
              "chunks_cached": int(sum(o.status == "cached" for o in outcomes))}
    return Y, ok, timing


def morris_indices(X, Y, seed):
    """Morris mu*, its 95 % interval and sigma of every output (SALib), parameter -> dict."""
    from SALib.analyze import morris

    prob, out = problem(), {}
    for k, name in enumerate(OUTPUTS):
        if np.ptp(Y[:, k]) == 0.0:
            out[name] = {"constant": float(Y[0, k])}
            continue
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)
            r = morris.analyze(prob, X, Y[:, k], num_levels=4, conf_level=0.95, seed=seed)
        out[name] = {n: {"mu_star": float(r["mu_star"][i]), "mu_star_ci95": float(r["mu_star_conf"][i]),
                         "sigma": float(r["sigma"][i])} for i, n in enumerate(prob["names"])}
    return out


def sobol_indices(Y, seed):
    """First- and total-order Sobol indices with 95 % bootstrap half-widths (SALib), per output."""
    from SALib.analyze import sobol

    prob, out = problem(), {}
    for k, name in enumerate(OUTPUTS):
        if np.ptp(Y[:, k]) == 0.0:
            out[name] = {"constant": float(Y[0, k]),
                         "note": "the output is the same at every point: there is no variance to apportion"}
            continue
        with warnings.catch_warnings():  # SALib warns of constant sub-samples (a step-like output) and 0/0
            warnings.simplefilter("ignore", RuntimeWarning)
            warnings.simplefilter("ignore", UserWarning)
            r = sobol.analyze(prob, Y[:, k], calc_second_order=False, conf_level=0.95, seed=seed)
        out[name] = {n: {"S1": float(r["S1"][i]), "S1_ci95": float(r["S1_conf"][i]), "ST": float(r["ST"][i]),
                         "ST_ci95": float(r["ST_conf"][i])} for i, n in enumerate(prob["names"])}
    return out


def region_and_confirmations(X, Y):
    """``region`` (which parameters, in which ranges) and the five ``confirmations`` points."""
    from rotorbearing.stability.plausible import PLAUSIBLE_SPACE

    d = len(PLAUSIBLE_SPACE)
    comp = Y[:, OUTPUTS.index("compresses")] > 0.5
    base = base_rows(len(Y), d)
    pick = confirmation_rows(Y, d)
    # the region is described on independent points: the base matrices A and B (an AB_i row is its
    # block's A row with one coordinate changed, a near-duplicate that would weight its block twice)
    if comp[base].any():
        idx, kind = base[comp[base]], "compressing base points (Sobol matrices A and B)"
    elif comp.any():
        idx = confirmation_rows(Y, d, n=len(Y) // (d + 2))
        kind = "compressing points, one per Sobol block (no base point compresses)"
    else:
        idx, kind = pick, ("no compressing point: the five closest (largest onset difference), one per Sobol block "
                           "as the confirmations")
    region = {"basis": kind, "n_points": int(idx.size), "parameters": {}}
    for j, q in enumerate(PLAUSIBLE_SPACE):
        vals = np.array([q.value(u) for u in X[idx, j]])
        region["parameters"][q.name] = {"range": [float(vals.min()), float(vals.max())],
                                        "q05_q95": [float(np.quantile(vals, 0.05)), float(np.quantile(vals, 0.95))],
                                        "plausible_range": [q.lo, q.hi], "unit": q.unit}
    confirmations = [{"sobol_row": int(i), "sobol_block": int(i) // (d + 2),
                      "values": {q.name: q.value(float(X[i, j])) for j, q in enumerate(PLAUSIBLE_SPACE)},
                      "onset_zero_load_rpm": float(Y[i, 0]), "onset_0.2mpa_rpm": float(Y[i, 1]),
                      "compresses": bool(comp[i]), "status": "not run",
                      "why": "time-domain ensembles with the declared detection rules are a separate stage: "
                             "rotorbearing run plausible-space --confirm"} for i in pick]
    return region, confirmations


def main(argv=None) -> int:
    args = parse_args(argv)
    workers = check_count("--workers", args.workers)
    preset = "quick" if args.quick else "default"
    out = args.out or (DEFAULT_OUT.parent / "plausible_space_quick" if args.quick else DEFAULT_OUT)
    if args.confirm:
        return _confirm(args, preset, out, workers)
    return _run(args, SIZES[preset], preset, check_out_dir(out), workers)


def _confirm(args, mode, out, workers):
    """``--confirm``: the time-domain confirmations (:mod:`rotorbearing.studies.plausible_confirm`) of the
    points in ``out``, then summary.json and report.md rewritten atomically under the folder's lock."""
    from rotorbearing.studies.plausible_confirm import load_points, run_confirmations
    from rotorbearing.sweep.lock import out_dir_lock
    from rotorbearing.sweep.scheduler import check_scheduler_address

    load_points(out)  # bad input before the lock creates anything
    if args.protocol is not None:
        from rotorbearing.case.ensemble import EnsembleSettings

        EnsembleSettings(protocol=args.protocol)  # a bad protocol named before anything runs
    if args.scheduler is not None:
        check_scheduler_address(args.scheduler)
    with out_dir_lock(out):
        summary = run_confirmations(out, mode, executor=args.executor, workers=workers, scheduler=args.scheduler,
                                    progress=not args.no_progress, protocol=args.protocol)
        save_json(Path(out) / "summary.json", summary)
        atomic_write_text(Path(out) / "report.md", report_markdown(summary))
    conf = summary["confirmations"]
    for c in conf:
        rv = {k: (v or {}).get("verdict") for k, v in c["range_verdict"].items()}
        print(f"row {c['sobol_row']}: {c['status']}; range verdict {rv}; follows the linear prediction "
              f"{ {k: v['range'] for k, v in c['follows_linear'].items()} }")
    print(f"plausible-space --confirm ({mode}): {len(conf)} points; {Path(out) / 'summary.json'}")
    return 0 if conf and all(c["status"] == "run" for c in conf) else 1


def _run(args, sizes, preset, out, workers):
    from SALib.sample import morris as morris_sample
    from SALib.sample import sobol as sobol_sample

    from rotorbearing.analysis.stats import wilson_interval
    from rotorbearing.stability.plausible import LOAD_CASES, PLAUSIBLE_SPACE, SPEEDS_RPM

    prob, d = problem(), len(PLAUSIBLE_SPACE)
    t0 = time.perf_counter()
    Xm = morris_sample.sample(prob, int(sizes["morris_r"]), num_levels=4, seed=int(sizes["seed"]))
    Ym, okm, tm = _run_points("morris", Xm, sizes, out, args, workers)
    with warnings.catch_warnings():  # N = 768 is not a power of 2: SALib warns (balance, not validity)
        warnings.simplefilter("ignore", UserWarning)
        Xs = sobol_sample.sample(prob, int(sizes["sobol_n"]), calc_second_order=False, scramble=True,
                                 seed=int(sizes["seed"]))
    Ys, oks, ts = _run_points("sobol", Xs, sizes, out, args, workers)
    base = base_rows(len(Xs), d)
    k = int(np.sum(Ys[base, OUTPUTS.index("compresses")] > 0.5))
    lo, hi = wilson_interval(k, base.size)
    region, confirmations = region_and_confirmations(Xs, Ys)
    n_analyses = (len(Xm) + len(Xs)) * len(SPEEDS_RPM) * len(LOAD_CASES)
    cpu = tm["cpu_s_of_the_chunks"] + ts["cpu_s_of_the_chunks"]
    summary = {
        "preset": preset, "sizes": sizes, "speeds_rpm": list(SPEEDS_RPM), "load_cases": list(LOAD_CASES),
        "space": [{"name": q.name, "path": q.path, "range": [q.lo, q.hi], "unit": q.unit, "log": q.log,
                   "source": q.source} for q in PLAUSIBLE_SPACE],
        "fraction_compressing": {"value": k / base.size, "ci95": [lo, hi], "k": k, "n": int(base.size),
                                 "of": "the Sobol base points (matrices A and B)"},
        "fraction_compressing_any_mode": float(np.mean(Ys[base, OUTPUTS.index("compresses_any_mode")] > 0.5)),
        "outputs": {name: {"mean": float(np.mean(Ys[base, i])), "min": float(np.min(Ys[:, i])),
                           "max": float(np.max(Ys[:, i]))} for i, name in enumerate(OUTPUTS)},
        "sobol": sobol_indices(Ys, int(sizes["seed"])), "morris": morris_indices(Xm, Ym, int(sizes["seed"])),
        "region": region, "confirmations": confirmations,
        "static_converged": {"morris": int(okm.sum()), "sobol": int(oks.sum()), "of": int(okm.size + oks.size)},
        "timing": {"morris": tm, "sobol": ts, "eigen_analyses": n_analyses, "wall_s": time.perf_counter() - t0,
                   "cpu_s_per_analysis": cpu / n_analyses, "workers": workers or os.cpu_count(),
                   "load_average_1min": os.getloadavg()[0] if hasattr(os, "getloadavg") else None},
        "versions": versions(),
    }
    _write(out, summary, Xs, Ys, Xm, Ym)
    print(f"plausible-space ({preset}): {len(Xm) + len(Xs)} points x {len(SPEEDS_RPM)} speeds x {len(LOAD_CASES)} "
          f"loads in {summary['timing']['wall_s']:.0f} s; fraction compressing {k}/{base.size} "
          f"(ci95 {lo:.3f}-{hi:.3f}); {out}")
    return 0 if okm.all() and oks.all() else 1


def _write(out, summary, Xs, Ys, Xm, Ym):
    from rotorbearing.stability.plausible_plot import plot_morris, plot_onsets, plot_sobol

    figures = {"sobol": "figures/sobol.png", "morris": "figures/morris.png", "onsets": "figures/onsets.png"}
    save_figure(plot_sobol(summary["sobol"]), out / figures["sobol"])
    save_figure(plot_morris(summary["morris"]), out / figures["morris"])
    save_figure(plot_onsets(Ys[:, 0], Ys[:, 1]), out / figures["onsets"])
    summary["figures"] = figures
    np.savez_compressed(out / "points.npz", sobol_unit=Xs, sobol_outputs=Ys, morris_unit=Xm, morris_outputs=Ym,
                        outputs=np.array(OUTPUTS))
    save_json(out / "summary.json", summary)
    atomic_write_text(out / "report.md", report_markdown(summary))


def _fmt_range(r):
    return f"{r[0]:.4g} - {r[1]:.4g}"


def _speed_set(rows, statuses):
    return ", ".join(f"{r['speed_rpm']:g}" for r in rows if r["status"] in statuses) or "-"


def _detected_text(rows):
    """Speeds detected for sure, then the undecided ones in brackets, then the probabilities per speed."""
    und = _speed_set(rows, ("undecided",))
    probs = " ".join("-" if r["probability"] is None else f"{r['probability']:.2g}" for r in rows)
    return f"{_speed_set(rows, ('detected',))}" + ("" if und == "-" else f" (undecided {und})") + f"; p = {probs}"


def _confirmation_lines(summary):
    """The report's confirmations: one row per point with the linear and the time-domain speed sets."""
    conf = summary["confirmations"]
    run = [c for c in conf if c.get("status", "not run") != "not run"]
    if not run:
        return [f"{len(conf)} points listed in summary.json `confirmations`, status "
                f"`{conf[0]['status'] if conf else '-'}` (`rotorbearing run plausible-space --confirm` runs them)."]
    cr = summary.get("confirmation_run", {})
    zero, loaded = summary["load_cases"]
    protocol = {"rundown": "run-down 141 -> 22 rpm (each speed from the previous speed's final state)",
                "rest": "every case from rest"}.get(cr.get("protocol", "rest"))
    lines = [f"{len(run)} points ({cr.get('selection', '')}), preset `{cr.get('preset')}`, {protocol}, "
             f"{cr.get('realizations_per_case')} realizations per case, speeds "
             f"{', '.join(f'{s:g}' for s in cr.get('speeds_rpm', []))} rpm; {cr.get('realizations')} realizations "
             f"({cr.get('run_now')} run now, {cr.get('cached')} cached from an earlier run of the stage, "
             f"{cr.get('failed')} failed; {cr.get('wall_s', float('nan')):.0f} s wall now on {cr.get('workers')} "
             f"worker(s); the realizations' own wall times sum to "
             f"{cr.get('sum_of_realization_wall_s', float('nan')):.0f} s). Detected: the prominence "
             "rule's detection probability's Wilson 95 % interval wholly above 1/2 (the campaign's rule); the "
             "linear set: the stave modes' unstable speeds.", "",
             "| Sobol row | linear onset zero / 0.2 MPa [rpm] | linear unstable set (both loads: zero / 0.2 MPa) "
             f"| detected, {zero} [rpm] | detected, {loaded} [rpm] | range verdict (detection; stave presence) "
             "| follows linear (zero, 0.2 MPa, range): detection / stave presence | status |",
             "|---|---|---|---|---|---|---|---|"]
    for c in run:
        lin = c["linear"]
        ds, rv = c["detected_speeds"], c["range_verdict"]
        follows = " / ".join(", ".join(fl[k] for k in (zero, loaded, "range")) for fl in
                             (c["follows_linear"]["detected"], c["follows_linear"]["fiv_present"]))
        verdicts = "; ".join((rv.get(k) or {}).get("verdict", "-") for k in ("detected", "fiv_present"))
        lines.append(f"| {c['sobol_row']} | {c['onset_zero_load_rpm']:.1f} / {c['onset_0.2mpa_rpm']:.1f} | "
                     f"{', '.join(f'{s:g}' for s in lin[zero]['stave_unstable_rpm']) or '-'} / "
                     f"{', '.join(f'{s:g}' for s in lin[loaded]['stave_unstable_rpm']) or '-'} | "
                     f"{_detected_text(ds[zero])} | {_detected_text(ds[loaded])} | {verdicts} | "
                     f"{follows} | {c['status']} |")
    return lines


def report_markdown(summary) -> str:
    """report.md of the study (numbers from ``summary``)."""
    fc = summary["fraction_compressing"]
    t = summary["timing"]
    lines = [
        "# The load effect over the plausible parameter space (linear stability)", "",
        f"Preset `{summary['preset']}`: Morris r = {summary['sizes']['morris_r']}, Sobol N = "
        f"{summary['sizes']['sobol_n']}; {t['eigen_analyses']} eigen-analyses (points x 7 speeds x 2 loads) of the "
        f"assembled linear model in {t['wall_s']:.0f} s wall on {t['workers']} workers "
        f"({t['cpu_s_per_analysis'] * 1e3:.1f} ms CPU each; load average {t['load_average_1min']}).", "",
        "**Question.** Is the 0.2 MPa load's linearly unstable speed set (stave modes, growth > 0.01 1/s, at the "
        "test speeds 22-141 rpm) a strict subset of the zero-load one, as the paper's Fig. 11 says of the "
        "measured FIV range?", "",
        f"**Answer.** fraction_compressing = {fc['value']:.4f} ({fc['k']} of {fc['n']} {fc['of']}), Wilson 95 % "
        f"interval {fc['ci95'][0]:.4f} - {fc['ci95'][1]:.4f}; with any mode (shaft modes too): "
        f"{summary['fraction_compressing_any_mode']:.4f}.", "",
        "## Outputs over the space (Sobol base points)", "", "| output | mean | min | max |", "|---|---|---|---|"]
    for name, o in summary["outputs"].items():
        lines.append(f"| {name} | {o['mean']:.4g} | {o['min']:.4g} | {o['max']:.4g} |")
    lines += ["", "## Sobol indices (first order S1, total ST, 95 % half-widths)", ""]
    for name, table in summary["sobol"].items():
        if "constant" in table:
            lines += [f"* `{name}`: constant ({table['constant']:g}) over the sample: no variance to apportion.", ""]
            continue
        lines += [f"### {name}", "", "| parameter | S1 | ST |", "|---|---|---|"]
        for par, v in sorted(table.items(), key=lambda kv: -kv[1]["ST"]):
            lines.append(f"| {par} | {v['S1']:.3f} +- {v['S1_ci95']:.3f} | {v['ST']:.3f} +- {v['ST_ci95']:.3f} |")
        lines.append("")
    r = summary["region"]
    lines += ["## Region", "", f"Basis: {r['basis']} ({r['n_points']} points).", "",
              "| parameter | range there | 5-95 % there | plausible range | unit |", "|---|---|---|---|---|"]
    for par, v in r["parameters"].items():
        lines.append(f"| {par} | {_fmt_range(v['range'])} | {_fmt_range(v['q05_q95'])} | "
                     f"{_fmt_range(v['plausible_range'])} | {v['unit']} |")
    lines += ["", "## Confirmations (time domain)", "", *_confirmation_lines(summary), "",
              "## The space", "", "| parameter | range | unit | source |", "|---|---|---|---|"]
    for q in summary["space"]:
        lines.append(f"| {q['name']} | {_fmt_range(q['range'])}{' (log)' if q['log'] else ''} | {q['unit']} | "
                     f"{q['source']} |")
    lines += ["", "![Sobol indices](figures/sobol.png)", "", "![Morris screening](figures/morris.png)", "",
              "![Onset speeds](figures/onsets.png)", ""]
    return "\n".join(lines)


if __name__ == "__main__":
    sys.exit(main())
