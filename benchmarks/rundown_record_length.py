"""Record length of the verdict statistics under the run-down protocol (issue 15, section 4).

The earlier study (``benchmarks/ensemble_convergence.py``, runs from rest) found the verdicts not
converged in record length: at zero load, 22 rpm the detection rate fell 7/8, 3/8, 0/8, 0/4 at
0.1 / 0.2 / 0.4 / 0.8 s and the prominence 10.3 -> 3.8 dB, the window average drifting as if the
band were a transient of the start from rest. The campaign now runs the rig's run-down
(``models/presets/default.toml`` ``[ensemble] protocol = "rundown"``,
:mod:`rotorbearing.case.rundown`): each speed starts from the previous speed's final state. This
script asks the same question under that protocol.

For each studied case (default: zero load at 22 rpm and 0.2 MPa at 87 rpm, the two of the earlier
study) and each realization i (default 4; the campaign's draws,
:func:`rotorbearing.case.ensemble.realization_spec` with the preset's ``[ensemble]`` settings):

1. the run-down chain of the preset from 141 rpm down to the speed just above the studied one
   (:func:`~rotorbearing.case.rundown.run_rundown` on
   :func:`~rotorbearing.case.rundown.rundown_specs`, the preset's windows, realization i's draws
   at every speed as in the campaign), run ONCE; without the constant-friction reference and the
   reduced replays, which do not touch the model run whose final state is handed on;
2. from that chain's final state (:class:`~rotorbearing.multibody.run_state.RunState`), the
   studied speed with ``operating.record_s`` = 0.1, 0.2, 0.4 s (and 0.8 s with ``--long``)
   through :func:`rotorbearing.case.run_case` (``operating.start = "previous"``; the preset's
   transition ``ramp_s`` and ``settle_s`` before the record, with realization i's draws). The same
   state starts every continuation; that it is not mutated is checked (largest absolute change of
   every part of the state after all continuations, recorded).

At 0.2 s the continuation is the campaign's case of realization i (the campaign's chain runs the
same specs; its reference and replays do not change the detection, the prominence, the band
amplitude or mu_b).

Per record length: the detection probability with its Wilson interval, and mean with 95 %
interval of the band prominence [dB], the measured band amplitude [m/s^2] and mu_b [-]
(:func:`rotorbearing.case.ensemble.ensemble_summary`); whether each interval overlaps the longest
record's (``ensemble_convergence.agreement_with_longest``, imported); the stave regime of the
most loaded segment: stick fraction (``|sliding speed| < friction_v_reg_m_s``), stave peak-to-peak,
orbit and normal-force modulation (``rig_protocol.metrics``, imported) and the regime class of the
case summary; CPU time per run (process time of the worker, one core). The longest record is also
cut into consecutive windows of each shorter length (detection and regime per window): whether the
record is stationary at a fixed length, which the comparison across lengths cannot say, since the
rule's prominence and band amplitude are the largest Welch value in the band and fall with the
number of averages even on a stationary record; :func:`noise_reference` (the rule on seeded white
noise) gives that length dependence by construction.

Run: ``nice -n 10 python benchmarks/rundown_record_length.py [--workers N] [--realizations 4]
[--long] [--cases zero-load:22 0.2mpa:87] [--out benchmarks]``; writes
``rundown_record_length.json`` and ``.md`` (a ``## Findings`` section already in the ``.md``, written
by hand, is kept); ``--from-json PATH`` rewrites them from saved results. ``--smoke``: quick preset, one realization, 0.05 and 0.1 s records, files
``rundown_record_length_smoke.*``.
"""

from __future__ import annotations

import argparse
import copy
import dataclasses
import os
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
if str(HERE) not in sys.path:
    sys.path.insert(0, str(HERE))

from ensemble_convergence import _ci, agreement_with_longest  # noqa: E402  (the earlier study's check)
from rig_protocol import metrics as regime_metrics  # noqa: E402  (stick fraction, orbit, modulation)

from rotorbearing._validation import ParameterError  # noqa: E402
from rotorbearing.analysis.detection import detect  # noqa: E402
from rotorbearing.analysis.stats import detection_probability, mean_interval  # noqa: E402
from rotorbearing.case import CaseSpec, run_case  # noqa: E402
from rotorbearing.case.ensemble import (bearing_friction_coefficient, ensemble_summary,  # noqa: E402
                                        preset_ensemble, realization_spec)
from rotorbearing.case.rundown import RUNDOWN_SPEEDS_RPM, run_rundown, rundown_specs  # noqa: E402
from rotorbearing.case.spec import CaseOutputs  # noqa: E402
from rotorbearing.io import atomic_write_text, save_json, versions  # noqa: E402

CASES = (("zero-load", 22.0), ("0.2mpa", 87.0))
RECORD_S = (0.1, 0.2, 0.4)
LONG_RECORD_S = 0.8
SMOKE_RECORD_S = (0.05, 0.1)  # the second so that the window analysis of the longest record runs too
#: the per-realization quantities of the stave regime (rig_protocol.metrics keys) averaged per record length
REGIME_KEYS = ("stick_fraction", "stave_x_ptp_um", "orbit_ptp_y_um", "orbit_ptp_z_um",
               "segment_modulation_p95_p5_over_mean", "eccentricity_over_clearance", "mu_b", "orbit_turns")
#: per window of the longest record: the detection's numbers and the regime's
WINDOW_KEYS = ("detection_prominence_db", "detection_band_amplitude_m_s2") + REGIME_KEYS
#: the earlier study's from-rest files (same preset, same seeds: their first realizations are these draws)
FROM_REST = ("ensemble_convergence.json", "ensemble_convergence_long.json")


def parse_args(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--workers", type=int, default=None,
                   help="processes (default: 2 if the load average is below 2, else 1)")
    p.add_argument("--realizations", type=int, default=4, help="realizations per case (default 4)")
    p.add_argument("--record-s", type=float, nargs="+", default=list(RECORD_S), help="record lengths [s]")
    p.add_argument("--long", action="store_true", help=f"add a {LONG_RECORD_S:g} s record")
    p.add_argument("--preset", default="default")
    p.add_argument("--cases", nargs="+", default=None, metavar="LOAD:RPM",
                   help="cases as load_case:speed_rpm (default: " + ", ".join(f"{a}:{b:g}" for a, b in CASES) + ")")
    p.add_argument("--smoke", action="store_true", help="quick preset, one realization, 0.05 and 0.1 s records")
    p.add_argument("--dwell-s", type=float, default=0.0,
                   help="extra time held at the studied speed before its record [s] (default 0: the preset's "
                        "settling only); with it the output is rundown_dwell.{json,md}")
    p.add_argument("--out", type=Path, default=HERE)
    p.add_argument("--from-json", type=Path, default=None, metavar="PATH",
                   help="rewrite the .md (and the derived parts of the .json) from a saved .json, no simulation")
    args = p.parse_args(argv)
    if args.realizations < 1:
        p.error(f"--realizations must be >= 1, got {args.realizations}")
    if any(not 0.0 < x <= 10.0 for x in args.record_s):
        p.error(f"--record-s must lie in (0, 10] s, got {args.record_s}")
    if args.workers is not None and args.workers < 1:
        p.error(f"--workers must be >= 1, got {args.workers}")
    if not 0.0 <= args.dwell_s <= 10.0:
        p.error(f"--dwell-s must lie in [0, 10] s, got {args.dwell_s}")
    return args


def _cases(args):
    if args.cases is None:
        return list(CASES)
    out = []
    for c in args.cases:
        lc, sep, n = c.partition(":")
        if not sep:
            raise SystemExit(f"--cases: expected LOAD:RPM, got {c!r}")
        out.append((lc, float(n)))
    return out


def chain_speeds_rpm(speed_rpm) -> tuple:
    """The run-down speeds before ``speed_rpm`` [rpm]: the paper's, 141 rpm down to the one just above it."""
    above = tuple(s for s in RUNDOWN_SPEEDS_RPM if s > speed_rpm)
    if not above:
        raise ParameterError(f"speed_rpm must lie below the run-down's first speed {RUNDOWN_SPEEDS_RPM[0]:g} rpm, "
                             f"got {speed_rpm:g}")
    return above


def continuation_spec(preset, load_case, speed_rpm, record_s, settings, index, dwell_s=0.0):
    """The studied case of realization ``index``, record ``record_s`` [s], continued from a previous state,
    held ``dwell_s`` [s] longer than the preset's settling before the record."""
    spec = CaseSpec.from_preset(preset, load_case, speed_rpm, outputs=CaseOutputs(reference=False, keep_runs=True))
    op = spec.params.operating
    op = dataclasses.replace(op, record_s=float(record_s), start="previous", settle_s=op.settle_s + float(dwell_s))
    spec = spec.replace(params=dataclasses.replace(spec.params, operating=op))
    return realization_spec(spec, settings, index)


def _chain(preset, load_case, speed_rpm, settings, index):
    """Run the chain before ``speed_rpm`` for realization ``index``; (RundownResult, CPU s)."""
    specs = rundown_specs(preset, load_case, chain_speeds_rpm(speed_rpm), outputs=CaseOutputs(reference=False))
    specs = [realization_spec(s, settings, index)[0] for s in specs]
    t0 = time.process_time()
    chain = run_rundown(specs, start="previous")
    return chain, time.process_time() - t0


def _brief(result) -> dict:
    """The verdict numbers of one case result (a chain case or a continuation)."""
    s = result.summary
    return {"speed_rpm": result.spec.speed_rpm, "success": bool(result.success), "status": s.status,
            "detected": s.detected, "detection_prominence_db": s.detection_prominence_db,
            "detection_band_amplitude_m_s2": s.detection_band_amplitude_m_s2,
            "bearing_friction_coefficient": bearing_friction_coefficient(result),
            "regime": None if s.regime is None else s.regime.regime}


class _Window:
    """Samples ``sl`` of a SimulationResult, read the way ``rig_protocol.metrics`` reads one."""

    def __init__(self, run, sl):
        self.t, self._run, self._sl, self.wall_time_s = run.t[sl], run, sl, 0.0

    def __getitem__(self, name):
        return self._run[name][self._sl]


def window_stats(result, spec, lengths) -> dict:
    """Consecutive windows of each length in ``lengths`` [s] within the record of ``result``.

    Per window: the detection (:func:`rotorbearing.analysis.detection.detect` with the case's settings) on
    that slice of the measured record (the sensor chain ran over the whole record: a later window has no
    filter start-up, window 0 is the shorter record itself) and the regime metrics on that slice of the run.
    """
    run, sig = result.run, result.signals or {}
    if run is None or "measured_t" not in sig:
        return {}
    tm, am = sig["measured_t"], sig["measured_acceleration"]
    fs_run, fs_m = 1.0 / float(run.t[1] - run.t[0]), 1.0 / float(tm[1] - tm[0])
    out = {}
    for length in lengths:
        n_run, n_m = int(round(length * fs_run)), int(round(length * fs_m))
        rows = []
        for k in range(min(len(run.t) // n_run, len(tm) // n_m)):
            det = detect(tm[k * n_m:(k + 1) * n_m], am[k * n_m:(k + 1) * n_m], spec.analysis.detection)
            reg = regime_metrics(_Window(run, slice(k * n_run, (k + 1) * n_run)), spec.params)
            rows.append({"start_s": k * length, "detected": bool(det.detected),
                         "detection_prominence_db": det.prominence_db,
                         "detection_band_amplitude_m_s2": det.band_amplitude_m_s2,
                         **{key: reg[key] for key in REGIME_KEYS}})
        out[f"{length:g}"] = rows
    return out


def run_realization(task) -> dict:
    """One realization of one case: its chain once, then every record length from the chain's final state.

    ``task`` = (preset, load_case, speed_rpm, index, record lengths [s], EnsembleSettings, dwell [s]). Returns the
    continuations' CaseResults (without their runs and states) with their regime metrics and CPU times,
    the chain's cases in brief, and the largest change of the handed state over the continuations.
    """
    preset, lc, n, index, lengths, settings, dwell_s = task
    chain, cpu_chain = _chain(preset, lc, n, settings, index)
    out = {"index": index, "chain": [_brief(r) for r in chain.results], "chain_started_from": chain.started_from,
           "chain_cpu_s": cpu_chain, "records": {}}
    state = chain.results[-1].final_state
    if state is None:
        out["error"] = f"the chain's last case ({chain.results[-1].summary.status}) left no final state"
        return out
    before = copy.deepcopy(state)
    for length in lengths:
        spec, draws = continuation_spec(preset, lc, n, length, settings, index, dwell_s)
        t0 = time.process_time()
        result = run_case(spec, initial_state=state)
        cpu = time.process_time() - t0
        ok = result.run is not None and result.success
        out["records"][f"{length:g}"] = {
            "result": dataclasses.replace(result, run=None, reference_run=None, final_state=None),
            "brief": _brief(result), "draws": dataclasses.asdict(draws), "cpu_s": cpu,
            "simulated_s": spec.params.operating.ramp_s + spec.params.operating.settle_s + length,
            "regime_metrics": regime_metrics(result.run, spec.params) if ok else None}
        if length == max(lengths) and ok:
            out["windows"] = window_stats(result, spec, [x for x in lengths if x < length])
    changes = state.max_abs_difference(before)
    out["state_change_max"] = max(changes.values())
    out["state_change_parts"] = changes
    return out


def _mean(values):
    vals = [v for v in values if v is not None]
    return None if not vals else mean_interval(vals).to_dict()


def aggregate(runs, lengths) -> dict:
    """Per record length: ensemble_summary of the continuations, the regime means, CPU, per-realization rows."""
    out = {}
    for length in lengths:
        key = f"{length:g}"
        recs = [r["records"][key] for r in runs if key in r.get("records", {})]
        summary = ensemble_summary([rec["result"] for rec in recs])
        regime = {k: _mean([(rec["regime_metrics"] or {}).get(k) for rec in recs]) for k in REGIME_KEYS}
        classes = [rec["brief"]["regime"] for rec in recs]
        out[key] = {**summary, "regime": regime, "regime_classes": classes,
                    "cpu_s": _mean([rec["cpu_s"] for rec in recs]),
                    "simulated_s": _mean([rec["simulated_s"] for rec in recs]),
                    "per_realization": [{**rec["brief"], "index": r["index"], "draws": rec["draws"],
                                         "cpu_s": rec["cpu_s"], "regime_metrics": rec["regime_metrics"]}
                                        for r, rec in zip(runs, recs)]}
    return out


def aggregate_windows(runs) -> dict:
    """Per window length: per window index the detection probability and the means over the realizations,
    the same pooled over every window, and the largest |prominence| difference [dB] of window 0 to the
    record of that length run on its own (the same trajectory: a check of the slicing)."""
    out = {}
    for length in sorted({x for r in runs for x in r.get("windows", {})}, key=float):
        per = [r for r in runs if length in r.get("windows", {})]
        n_win = min(len(r["windows"][length]) for r in per)

        def stats(ws):
            return {"detection_probability": detection_probability([w["detected"] for w in ws]).to_dict(),
                    **{key: _mean([w[key] for w in ws]) for key in WINDOW_KEYS}}

        rows = [{"start_s": per[0]["windows"][length][k]["start_s"],
                 **stats([r["windows"][length][k] for r in per])} for k in range(n_win)]
        first = [abs(r["windows"][length][0]["detection_prominence_db"]
                     - r["records"][length]["brief"]["detection_prominence_db"])
                 for r in per if length in r["records"] and r["records"][length]["brief"]["detection_prominence_db"]
                 is not None]
        out[length] = {"windows": rows, "pooled": stats([w for r in per for w in r["windows"][length][:n_win]]),
                       "window0_vs_record_prominence_db_max": max(first) if first else None}
    return out


def noise_reference(preset, lengths, n_records=300, seed=0) -> dict:
    """What the detection rule gives on a stationary record without any band: white noise [-].

    Per record length [s]: mean and standard deviation of the prominence [dB] of ``n_records`` seeded
    unit-variance white-noise records at the preset's acquisition rate, through the case's
    :func:`~rotorbearing.analysis.detection.detect`, and the mean band amplitude over that of the longest
    record. The rule's statistic is the largest Welch value in the band: with fewer averages in a shorter
    record it is larger, for noise as for any broadband band, so this is the length dependence that a
    stationary record shows by construction (an independent reference: numpy noise, no model).
    """
    spec = CaseSpec.from_preset(preset, CASES[1][0], CASES[1][1])
    fs = spec.analysis.sensor.sample_rate_hz
    rng = np.random.default_rng(seed)
    out = {}
    for length in lengths:
        n = int(round(length * fs))
        t = np.arange(n) / fs
        dets = [detect(t, rng.standard_normal(n), spec.analysis.detection) for _ in range(n_records)]
        prom = np.array([d.prominence_db for d in dets])
        out[f"{length:g}"] = {"prominence_db_mean": float(np.mean(prom)), "prominence_db_std": float(np.std(prom, ddof=1)),
                              "band_amplitude_mean": float(np.mean([d.band_amplitude_m_s2 for d in dets]))}
    ref = out[f"{max(lengths):g}"]["band_amplitude_mean"]
    for v in out.values():
        v["band_amplitude_over_longest"] = v["band_amplitude_mean"] / ref
    return {"n_records": n_records, "seed": seed, "sample_rate_hz": fs, "record_length": out}


def _workers(requested):
    if requested is not None:
        return requested
    return 2 if os.getloadavg()[0] < 2.0 else 1


def run(args) -> dict:
    """Every case and realization (in parallel over the realizations); the JSON-ready result."""
    preset = "quick" if args.smoke else args.preset
    lengths = SMOKE_RECORD_S if args.smoke else tuple(args.record_s) + ((LONG_RECORD_S,) if args.long else ())
    lengths = tuple(sorted(set(lengths)))
    settings = preset_ensemble(preset)
    n_real = 1 if args.smoke else args.realizations
    settings = dataclasses.replace(settings, realizations=n_real)
    cases = _cases(args)
    tasks = [(preset, lc, n, i, lengths, settings, args.dwell_s) for lc, n in cases for i in range(n_real)]
    workers = _workers(args.workers)
    load_before = os.getloadavg()[0]
    t0 = time.perf_counter()
    with ProcessPoolExecutor(max_workers=workers) as pool:
        done = list(pool.map(run_realization, tasks))
    wall = time.perf_counter() - t0
    res = {"preset": preset, "record_s": list(lengths), "dwell_s": args.dwell_s, "ensemble": dataclasses.asdict(settings),
           "workers": workers, "load_average_start": load_before, "load_average_end": os.getloadavg()[0],
           "wall_s": wall, "cases": {}}
    for lc, n in cases:
        runs = [d for t, d in zip(tasks, done) if t[1] == lc and t[2] == n]
        entry = {"load_case": lc, "speed_rpm": n, "chain_speeds_rpm": list(chain_speeds_rpm(n)),
                 "record_length": aggregate(runs, lengths), "windows_of_longest": aggregate_windows(runs),
                 "chain": [{"index": r["index"], "cases": r["chain"], "started_from": list(r["chain_started_from"]),
                            "cpu_s": r["chain_cpu_s"], "error": r.get("error")} for r in runs],
                 "state_change_max": max((r.get("state_change_max", 0.0) for r in runs), default=None)}
        entry["agreement_with_longest"] = agreement_with_longest(entry)
        res["cases"][f"{lc}_{n:g}rpm"] = entry
    res["cpu_s_total"] = sum(r["chain_cpu_s"] + sum(x["cpu_s"] for x in r["records"].values()) for r in done)
    return res


def from_rest(key, out_dir=HERE) -> dict:
    """The earlier study's from-rest statistics of case ``key`` per record length (its files, if present):
    ``ensemble_convergence.json`` (8 realizations) first, ``_long.json`` (4) for the lengths it lacks."""
    import json

    rows = {}
    for name in FROM_REST:
        path = Path(out_dir) / name
        if not path.exists():
            continue
        case = json.loads(path.read_text()).get("cases", {}).get(key, {})
        for length, r in case.get("record_length", {}).items():
            rows.setdefault(length, {**r, "source": name})
    return rows


def _fmt(d, key, fmt="{:.3g}"):
    v = (d or {}).get(key)
    return "-" if v is None else fmt.format(v)


def _regime(r):
    reg = r["regime"]
    classes = ", ".join(sorted({c or "-" for c in r["regime_classes"]}))
    return (f"{_ci(reg['stick_fraction'], '{:.2f}')} | {_ci(reg['stave_x_ptp_um'], '{:.0f}')} | "
            f"{_ci(reg['orbit_ptp_y_um'], '{:.0f}')} | {_ci(reg['segment_modulation_p95_p5_over_mean'], '{:.3f}')} | "
            f"{classes}")


def _case_lines(key, e, out_dir, preset, noise):
    lines = [f"## {key}", "", f"Chain before the record: {', '.join(f'{s:g}' for s in e['chain_speeds_rpm'])} rpm "
             f"(CPU per realization {_ci(_mean([c['cpu_s'] for c in e['chain']]), '{:.0f}')} s). Largest change of "
             f"the handed state over all continuations: {e['state_change_max']!r} (0: not mutated).", "",
             "| record [s] | detected | prominence [dB] | band amplitude [m/s^2] | mu_b [-] | stick fraction [-] "
             "| stave p-p [um] | orbit y p-p [um] | N_seg (p95-p5)/mean | regime | CPU per run [s] |",
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    for length, r in e["record_length"].items():
        lines.append(f"| {length} | {_ci(r['detection_probability'])} | {_ci(r['detection_prominence_db'])} | "
                     f"{_ci(r['detection_band_amplitude_m_s2'])} | {_ci(r['bearing_friction_coefficient'], '{:.4f}')} | "
                     f"{_regime(r)} | {_fmt(r['cpu_s'], 'mean', '{:.0f}')} |")
    lines += ["", "Intervals overlapping those of the longest record: " + "; ".join(
        f"{length} s: " + ", ".join(f"{k} {'yes' if v else ('no' if v is False else '-')}" for k, v in a.items())
        for length, a in e["agreement_with_longest"].items()) + ".", ""]
    rl = e["record_length"]
    ref = (rl[max(rl, key=float)].get("detection_band_amplitude_m_s2") or {}).get("mean")
    if ref and noise:
        lines += ["Band amplitude over the longest record's (white noise in brackets): " + ", ".join(
            f"{k} s {r['detection_band_amplitude_m_s2']['mean'] / ref:.2f} ({noise[k]['band_amplitude_over_longest']:.2f})"
            for k, r in rl.items() if r.get("detection_band_amplitude_m_s2") and k in noise) + ".", ""]
    rest = from_rest(key, out_dir) if preset == "default" else {}  # the earlier study ran the default preset
    if rest:
        lines += ["From rest (the earlier study, same preset and seeds; its first realizations are these draws) "
                  "against the run-down:", "",
                  "| record [s] | detected rest / run-down | prominence [dB] rest / run-down "
                  "| band amplitude [m/s^2] rest / run-down | mu_b rest / run-down |", "|---|---|---|---|---|"]
        for length in sorted(set(rest) | set(e["record_length"]), key=float):
            a, b = rest.get(length, {}), e["record_length"].get(length, {})
            lines.append(" | ".join([f"| {length}"] + [
                f"{_ci(a.get(k), fmt)} / {_ci(b.get(k), fmt)}" for k, fmt in (
                    ("detection_probability", "{:.3g}"), ("detection_prominence_db", "{:.3g}"),
                    ("detection_band_amplitude_m_s2", "{:.3g}"), ("bearing_friction_coefficient", "{:.4f}"))]) + " |")
        lines.append("")
    return lines + _window_lines(e)


def _window_lines(e):
    win = e.get("windows_of_longest") or {}
    if not win:
        return []
    longest = max(e["record_length"], key=float)
    lines = [f"Consecutive windows of the {longest} s record (times from its start, which is the transition and "
             "settling after the previous speed): is the record stationary, and what does a window of each "
             "length give at the same place?", "",
             "| window [s] | detected | prominence [dB] | band amplitude [m/s^2] | mu_b [-] | stick fraction "
             "| orbit y p-p [um] | e/c | N_seg (p95-p5)/mean | orbit turns (+ with the spin) |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for length, w in win.items():
        rows = [(f"{r['start_s']:.2f}-{r['start_s'] + float(length):.2f}", r) for r in w["windows"]]
        rows.append((f"all {len(w['windows'])} of {length} s", w["pooled"]))
        for label, r in rows:
            lines.append(f"| {label} | {_ci(r['detection_probability'])} | {_ci(r['detection_prominence_db'])} | "
                         f"{_ci(r['detection_band_amplitude_m_s2'])} | {_ci(r['mu_b'], '{:.4f}')} | "
                         + " | ".join(_fmt(r[k], "mean", f) for k, f in (
                             ("stick_fraction", "{:.2f}"), ("orbit_ptp_y_um", "{:.0f}"),
                             ("eccentricity_over_clearance", "{:.2f}"),
                             ("segment_modulation_p95_p5_over_mean", "{:.3f}"), ("orbit_turns", "{:+.2f}"))) + " |")
    checks = ", ".join(f"{length} s {w['window0_vs_record_prominence_db_max']:.2g} dB" for length, w in win.items()
                       if w["window0_vs_record_prominence_db_max"] is not None)
    return lines + ["", f"Window 0 against the record of that length run on its own (largest prominence "
                    f"difference): {checks}. Not the same trajectory: the model's step is t_end / round(t_end / "
                    "step_s) (rotorbearing/multibody/build.py), so another record length changes the step by up to "
                    "1e-4 of itself from the first step on, and the chaotic stave response carries that difference "
                    "to the scale of the realization scatter.", ""]


def markdown(res, out_dir=HERE) -> str:
    """The generated part of the report (tables from ``res``)."""
    lines = ["# Record length under the run-down protocol", "",
             f"Preset `{res['preset']}`, ensemble {res['ensemble']}; records {res['record_s']} s after the preset's "
             f"transition and settling" + (f" and a dwell of {res['dwell_s']:g} s at the studied speed"
                                           if res.get("dwell_s") else "") + ", each from its realization's run-down chain (141 rpm down to the speed above "
             f"the studied one). Wall time {res['wall_s']:.0f} s with {res['workers']} workers, load average "
             f"{res['load_average_start']:.1f} at the start and {res['load_average_end']:.1f} at the end (shared "
             f"2-core machine); CPU {res['cpu_s_total']:.0f} s in total (process time of the workers' runs). "
             "Generated by `benchmarks/rundown_record_length.py`.", "",
             "Per record: mean and 95 % interval over the realizations (detection: successes/trials and Wilson "
             "interval); stick fraction, stave peak-to-peak, horizontal orbit and normal-force modulation of the most "
             "loaded segment as in `benchmarks/rig_protocol.py`; regime: the case summary's class of the stave record.",
             ""]
    noise = (res.get("noise_reference") or {}).get("record_length", {})
    if noise:
        nr = res["noise_reference"]
        lines += ["Reference without any band (`noise_reference`): the rule on seeded white noise, "
                  f"{nr['n_records']} records per length at {nr['sample_rate_hz']:g} Hz. Its statistic is the largest "
                  "Welch value in the band, larger with fewer averages: the length dependence a stationary "
                  "broadband record shows by construction.", "",
                  "| record [s] | prominence [dB], mean (std) | band amplitude over the longest record's |", "|---|---|---|"]
        lines += [f"| {k} | {v['prominence_db_mean']:.2f} ({v['prominence_db_std']:.2f}) | "
                  f"{v['band_amplitude_over_longest']:.3f} |" for k, v in noise.items()]
        lines.append("")
    for key, e in res["cases"].items():
        lines += _case_lines(key, e, out_dir, res["preset"], noise)
    return "\n".join(lines)


def _kept_findings(path) -> str:
    """The hand-written ``## Findings`` section of an existing report (empty if none)."""
    if not path.exists():
        return ""
    text = path.read_text()
    i = text.find("\n## Findings")
    return "" if i < 0 else text[i:].lstrip("\n")


def write_report(out_dir, stem, res, text) -> None:
    """``<stem>.json`` (``res``) and ``<stem>.md`` (``text``) in ``out_dir``, written atomically; a hand-written
    ``## Findings`` section already in the ``.md`` is kept after the generated text; ``text`` is printed."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    save_json(out_dir / f"{stem}.json", res, indent=1)
    md_path = out_dir / f"{stem}.md"
    findings = _kept_findings(md_path)
    atomic_write_text(md_path, text + ("\n" + findings if findings else ""))
    print(text)


def main(argv=None):
    args = parse_args(argv)
    if args.from_json is not None:  # the tables again from saved results, no simulation
        import json

        res = json.loads(args.from_json.read_text())
        stem = args.from_json.stem
    else:
        res = run(args)
        res["versions"] = versions()
        stem = ("rundown_record_length_smoke" if args.smoke else
                "rundown_dwell" if args.dwell_s > 0.0 else "rundown_record_length")
    res["noise_reference"] = noise_reference(res["preset"], [float(x) for x in res["record_s"]])
    write_report(args.out, stem, res, markdown(res))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
