"""Convergence of the ensemble verdict statistics with record length and with ensemble size.

Which record length and how many realizations should a case of the load comparison have? For a
few cases of the campaign (default: zero load at 22 rpm, the closest detection call of the
single-record campaign, 10.3 dB against the 10 dB margin; 0.2 MPa at 87 rpm, the golden case) an
ensemble of seeded realizations (:func:`rotorbearing.case.ensemble.run_ensemble`, the default
preset's variation: start-up ramp +-5 %, record start delayed by 0-5 ms) is run at several
record lengths (``operating.record_s``; the ramp and settling unchanged), and the statistics the
campaign reports are compared:

- record length: per length the detection probability (Wilson interval), and mean and 95 %
  interval of the band prominence [dB], the measured band amplitude [m/s^2] (the amplitude
  rule's quantity, Fig 11's) and the bearing friction coefficient mu_b [-]; whether the means
  at a length agree with those of the longest record within their intervals, and the spread
  between realizations (sample standard deviation) per length;
- ensemble size: at the default record length the first n realizations (n = 2, 4, 8, ...; the
  seeds do not depend on the ensemble size) give each interval's half-width against n, and
  from the largest ensemble's standard deviation the smallest n whose Student-t half-width
  meets a target: prominence 1 dB, band amplitude 10 % of its mean, mu_b 0.005 (a quarter of
  the 0.02 Table 1 tolerance). Detection probabilities need no measurement for the smallest n:
  k = 0 or k = n decides against the 1/2 threshold (Wilson interval wholly on one side) from
  n = 4 on (closed form, printed).

The shaft phase: the default model has no unbalance and no misalignment, so nothing modulates
the load at the shaft frequency and a record need not cover a revolution; with an unbalance the
ensemble draws its phase uniformly in [-pi, pi) (:func:`rotorbearing.case.ensemble.realization_spec`),
so that the realizations sample the shaft phase at the record start.

Run: ``nice -n 10 python benchmarks/ensemble_convergence.py [--workers 2] [--realizations 8]
[--extra 8] [--record-s 0.1 0.2 0.4] [--quick] [--out benchmarks]``; writes
``ensemble_convergence.json`` and ``ensemble_convergence.md``.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import math
import os
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np
from scipy import stats as sps

CASES = (("zero-load", 22.0), ("0.2mpa", 87.0))
RECORD_S = (0.1, 0.2, 0.4)
DEFAULT_RECORD_S = 0.2
METRICS = ("detection_prominence_db", "detection_band_amplitude_m_s2", "bearing_friction_coefficient",
           "band_peak_m_s2")
#: target half-widths of the 95 % intervals: absolute (prominence [dB], mu_b [-]) or relative to the mean
TARGETS = {"detection_prominence_db": ("abs", 1.0), "detection_band_amplitude_m_s2": ("rel", 0.10),
           "bearing_friction_coefficient": ("abs", 0.005)}


def parse_args(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--workers", type=int, default=2)
    p.add_argument("--realizations", type=int, default=8, help="realizations per case and record length")
    p.add_argument("--extra", type=int, default=8, help="further realizations at the default record length")
    p.add_argument("--record-s", type=float, nargs="+", default=list(RECORD_S))
    p.add_argument("--preset", default="default")
    p.add_argument("--cases", nargs="+", default=None, metavar="LOAD:RPM",
                   help="cases as load_case:speed_rpm (default: " + ", ".join(f"{a}:{b:g}" for a, b in CASES) + ")")
    p.add_argument("--quick", action="store_true", help="quick preset, 0.05/0.1 s records, 4 + 4 realizations")
    p.add_argument("--out", type=Path, default=Path(__file__).resolve().parent)
    return p.parse_args(argv)


def _spec(preset, lc, n, record_s):
    from rotorbearing.case import CaseSpec

    spec = CaseSpec.from_preset(preset, lc, n)
    op = dataclasses.replace(spec.params.operating, record_s=float(record_s))
    return spec.replace(params=dataclasses.replace(spec.params, operating=op))


def _values(ens, key):
    from rotorbearing.case.ensemble import bearing_friction_coefficient

    if key == "bearing_friction_coefficient":
        v = [bearing_friction_coefficient(r) for r in ens.results]
    else:
        v = [getattr(r.summary, key) for r in ens.results]
    return [float(x) for x in v if x is not None and math.isfinite(x)]


def _half(values):
    x = np.asarray(values, dtype=float)
    if x.size < 2:
        return None
    return float(sps.t.ppf(0.975, x.size - 1) * np.std(x, ddof=1) / math.sqrt(x.size))


def n_required(std, mean, target):
    """Smallest n >= 2 with t_{0.975, n-1} std / sqrt(n) <= the target half-width (absolute or relative)."""
    kind, value = target
    goal = value * abs(mean) if kind == "rel" else value
    if std == 0.0:
        return 2
    for n in range(2, 10_001):
        if sps.t.ppf(0.975, n - 1) * std / math.sqrt(n) <= goal:
            return n
    return None


def smallest_deciding_n(rate=1.0, threshold=0.5):
    """Smallest n (a multiple of 4 for rate 3/4) at which k = rate n and k = (1 - rate) n have their Wilson
    intervals wholly on one side of ``threshold`` (rate 1: a unanimous ensemble, k = 0 or k = n)."""
    from rotorbearing.analysis.stats import wilson_interval

    for n in range(1, 1000):
        k = rate * n
        if not float(k).is_integer():
            continue
        if wilson_interval(int(k), n)[0] > threshold and wilson_interval(n - int(k), n)[1] < threshold:
            return n
    return None


def _ensemble(spec, settings, pool):
    from rotorbearing.case.ensemble import run_ensemble

    return run_ensemble(spec, settings, map_fn=pool.map)


def _stats(ens):
    s = ens.summary()
    return {k: s[k] for k in ("realizations", "completed", "detection_probability", "fiv_present_probability",
                              "detection_prominence_db", "detection_band_amplitude_m_s2", "band_peak_m_s2",
                              "bearing_friction_coefficient")}


def run(args):
    from rotorbearing.case.ensemble import preset_ensemble

    preset = "quick" if args.quick else args.preset
    lengths = (0.05, 0.1) if args.quick and args.record_s == list(RECORD_S) else tuple(args.record_s)
    n_real = 4 if args.quick else args.realizations
    extra = 4 if args.quick else args.extra
    base = preset_ensemble(preset)
    default_len = lengths[0] if args.quick else DEFAULT_RECORD_S
    out = {"preset": preset, "record_s": list(lengths), "default_record_s": default_len, "cases": {},
           "variation": dataclasses.asdict(base), "smallest_deciding_n": smallest_deciding_n(),
           "smallest_n_deciding_three_quarters": smallest_deciding_n(0.75)}
    t_all = time.perf_counter()
    with ProcessPoolExecutor(max_workers=args.workers) as pool:
        cases = CASES if args.cases is None else [(c.split(":")[0], float(c.split(":")[1])) for c in args.cases]
        for lc, n in cases:
            key = f"{lc}_{n:g}rpm"
            entry = {"record_length": {}, "ensemble_size": {}}
            for length in lengths:
                m = n_real + (extra if length == default_len else 0)
                t0 = time.perf_counter()
                ens = _ensemble(_spec(preset, lc, n, length), dataclasses.replace(base, realizations=m), pool)
                wall = time.perf_counter() - t0
                first = dataclasses.replace(ens, results=ens.results[:n_real], realizations=ens.realizations[:n_real])
                entry["record_length"][f"{length:g}"] = {
                    **_stats(first), "std": {k: (float(np.std(v, ddof=1)) if len(v) > 1 else None)
                                             for k in METRICS for v in [_values(first, k)]},
                    "wall_s": wall, "wall_s_per_realization": wall / m * args.workers}
                print(f"{key} record {length:g} s: {m} realizations in {wall:.1f} s", flush=True)
                if length == default_len:
                    sizes = [k for k in (2, 4, 8, 16, 32, 64) if k <= m]
                    entry["ensemble_size"] = {
                        "sizes": sizes,
                        "half_width": {k: [_half(_values(ens, k)[:s]) for s in sizes] for k in METRICS},
                        "detection_ci95": [list(_stats(dataclasses.replace(
                            ens, results=ens.results[:s], realizations=ens.realizations[:s]))
                            ["detection_probability"]["ci95"]) for s in sizes],
                        "n_required": {k: n_required(float(np.std(_values(ens, k), ddof=1)),
                                                     float(np.mean(_values(ens, k))), TARGETS[k])
                                       for k in TARGETS if len(_values(ens, k)) > 1},
                        "largest": m}
            out["cases"][key] = entry
    out["wall_s"] = time.perf_counter() - t_all
    out["workers"] = args.workers
    out["load_average"] = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    for e in out["cases"].values():
        e["agreement_with_longest"] = agreement_with_longest(e)
    out["full_realizations"] = full_realizations(out)
    return out


#: The targets that set the `full` preset's ensemble size (the prominence's is reported, not used: the
#: verdict is the detection probability, whose resolution is the 3/4 criterion).
FULL_TARGETS = ("detection_band_amplitude_m_s2", "bearing_friction_coefficient")


def full_realizations(res):
    """The ensemble size the study asks for: a detection rate of 3/4 (or 1/4) decided against 1/2, and the
    band amplitude and mu_b targets met at every studied case."""
    needed = [v for e in res["cases"].values() for k, v in e["ensemble_size"].get("n_required", {}).items()
              if k in FULL_TARGETS and v]
    return max([res["smallest_n_deciding_three_quarters"]] + needed)


def _ci(d, fmt="{:.3g}"):
    if d is None:
        return "-"
    if "estimate" in d:
        return f"{d['successes']}/{d['trials']} [{d['ci95'][0]:.2f}, {d['ci95'][1]:.2f}]"
    ci = d.get("ci95")
    return fmt.format(d["mean"]) + ("" if ci is None else f" [{fmt.format(ci[0])}, {fmt.format(ci[1])}]")


def _overlap(a, b):
    if not a or not b or a.get("ci95") is None or b.get("ci95") is None:
        return None
    return a["ci95"][0] <= b["ci95"][1] and b["ci95"][0] <= a["ci95"][1]


def agreement_with_longest(entry):
    """Record length -> metric -> do its interval and the longest record's overlap (None if not computed)."""
    rl = entry["record_length"]
    longest = rl[max(rl, key=float)]
    keys = ("detection_probability", "detection_prominence_db", "detection_band_amplitude_m_s2",
            "bearing_friction_coefficient")
    return {length: {k: _overlap(r[k], longest[k]) for k in keys} for length, r in rl.items()}


SHAFT_PHASE = (
    "Shaft phase and record length: the default model has no unbalance and no misalignment, and the shaft, "
    "journal and bore are axisymmetric, so nothing modulates the load at the shaft frequency and a record "
    "need not cover a revolution (2.7 s at 22 rpm, 14 times the 0.2 s record). With an unbalance the "
    "ensemble draws its phase uniformly in [-pi, pi) for every realization, so that the shaft phase at the "
    "record start is sampled uniformly over the ensemble: the realizations sample the shaft phase instead "
    "of each record covering a revolution (the issue's second option).")


def markdown(res):
    lines = ["# Ensemble convergence: record length and ensemble size", "",
             f"Preset `{res['preset']}`, variation {res['variation']}; wall time {res['wall_s']:.0f} s with "
             f"{res.get('workers', '?')} workers, machine load average {res.get('load_average', float('nan')):.1f} "
             "(shared machine: the wall times per realization are upper bounds of the cost). "
             "Generated by `benchmarks/ensemble_convergence.py`.", "", SHAFT_PHASE, "",
             f"Smallest ensemble in which a unanimous verdict (k = 0 or k = n) is decided against the 1/2 "
             f"threshold by its Wilson interval: n = {res['smallest_deciding_n']}; in which a detection rate of 3/4 "
             f"(or 1/4) is decided: n = {res['smallest_n_deciding_three_quarters']} (closed form).", ""]
    for key, e in res["cases"].items():
        lines += [f"## {key}", "", "### Record length", "",
                  "| record [s] | detected | prominence [dB] | band amplitude [m/s^2] | mu_b [-] | std prominence [dB] "
                  "| std amplitude [m/s^2] | wall per realization, 1 core [s] |", "|---|---|---|---|---|---|---|---|"]
        for length, r in e["record_length"].items():
            lines.append(f"| {length} | {_ci(r['detection_probability'])} | {_ci(r['detection_prominence_db'])} | "
                         f"{_ci(r['detection_band_amplitude_m_s2'])} | {_ci(r['bearing_friction_coefficient'], '{:.4f}')} | "
                         f"{r['std']['detection_prominence_db'] or float('nan'):.3g} | "
                         f"{r['std']['detection_band_amplitude_m_s2'] or float('nan'):.3g} | "
                         f"{r['wall_s_per_realization']:.1f} |")
        agree = agreement_with_longest(e)
        lines += ["", "Intervals overlapping those of the longest record: " + "; ".join(
            f"{length} s: " + ", ".join(f"{k} {'yes' if v else ('no' if v is False else '-')}" for k, v in a.items())
            for length, a in agree.items()) + "."]
        es = e["ensemble_size"]
        if es:
            lines += ["", "### Ensemble size (95 % half-widths of the first n realizations)", "",
                      "| n | " + " | ".join(METRICS) + " | detection ci95 |", "|---|" + "---|" * (len(METRICS) + 1)]
            for i, s in enumerate(es["sizes"]):
                lines.append(f"| {s} | " + " | ".join("-" if es["half_width"][k][i] is None else
                                                        f"{es['half_width'][k][i]:.3g}" for k in METRICS)
                             + f" | [{es['detection_ci95'][i][0]:.2f}, {es['detection_ci95'][i][1]:.2f}] |")
            lines += ["", "Smallest n meeting the targets " + str({k: v for k, v in TARGETS.items()}) + ": "
                      + ", ".join(f"{k} {v}" for k, v in es["n_required"].items()) + ".", ""]
    lines += [f"Ensemble size the study asks for (the `full` preset): a 3/4 detection rate decided, and the band "
              f"amplitude and mu_b targets met at every case above: **{res['full_realizations']}**. The prominence "
              "target (1 dB) is reported but does not set it: the verdict is the detection probability, not the "
              "mean prominence.", ""]
    return "\n".join(lines)


def main(argv=None):
    args = parse_args(argv)
    res = run(args)
    stem = "ensemble_convergence_quick" if args.quick else "ensemble_convergence"
    args.out.mkdir(parents=True, exist_ok=True)
    (args.out / f"{stem}.json").write_text(json.dumps(res, indent=1, default=float) + "\n")
    (args.out / f"{stem}.md").write_text(markdown(res))
    print(markdown(res))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
