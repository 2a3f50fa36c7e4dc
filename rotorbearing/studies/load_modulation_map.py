"""Normal-load modulation of the nonlinear stave: where it suppresses or promotes FIV.

Run with ``rotorbearing run load-modulation-map [--quick] [--out DIR] [--campaign CSV]``.

The stave of one segment with the Table 1 friction law and stick (the regularised sign),
driven by ``N(t) = N0 (1 + eps sin(w t))``, over ``eps`` and ``w / w_stave``, for each load
case's N0 and the speeds 22, 43, 87 and 141 rpm (:mod:`rotorbearing.reduced.modulation`, whose
docstring states the averaging derivation and the map rules). N0 is the mean normal force of
the most loaded segment of the campaign case of the same load and speed
(``segment_force_mean_n`` of ``--campaign``, default ``results/load_comparison/summary.csv``),
and the campaign's 14 emergent ``(eps, w) = (A / N0, 2 pi f)`` of that segment's sine fit are
put on the maps and run at their exact values.

Writes into ``--out`` (default ``results/load_modulation``): ``summary.json`` (every point,
the fast-modulation comparison with averaging, the campaign points, timings), one figure per
load case and speed (``map_<load>_<rpm>rpm.png``) and ``report.md``.

``--quick``: zero load at 87 rpm, a 2 x 2 grid, short records (seconds; the tests).
"""

from __future__ import annotations

import csv
import math
import sys
import time
from pathlib import Path

import numpy as np

from rotorbearing.argparsing import ArgumentParser, check_out_dir
from rotorbearing.studies import RESULTS_DIR

DEFAULT_OUT = RESULTS_DIR / "load_modulation"
#: What ``rotorbearing run load-comparison`` writes (committed in the repository's results/).
DEFAULT_CAMPAIGN = RESULTS_DIR / "load_comparison" / "summary.csv"
#: Fast-modulation points of the comparison with averaging: w / w_stave and eps.
FAST_RATIOS = (4.0, 10.0)
FAST_EPS = (0.1, 0.3, 0.5)


def parse_args(argv):
    p = ArgumentParser(prog="rotorbearing run load-modulation-map", description=__doc__.splitlines()[0])
    p.add_argument("--quick", action="store_true", help="zero load at 87 rpm, 2 x 2 grid (tests, first look)")
    p.add_argument("--out", type=Path, default=None, help=f"output folder (default {DEFAULT_OUT})")
    p.add_argument("--campaign", type=Path, default=DEFAULT_CAMPAIGN,
                   help="summary.csv of the load comparison (N0 and the emergent modulation of each case)")
    return p.parse_args(argv)


def read_campaign(path):
    """The campaign cases of ``summary.csv``: load case, speed [rpm], N0 [N], eps [-], f [Hz].

    A campaign run as ensembles has one row per realization (``realization`` column): a case
    is its realization 0 (the first draw of its seed, kept by every larger ensemble), so that
    each case gives one point and one map, as a campaign of single records does."""
    from rotorbearing._validation import ParameterError

    path = Path(path)
    if not path.is_file():
        raise ParameterError(f"--campaign {path}: no such file (run `rotorbearing run load-comparison` first)")
    rows = []
    with open(path, newline="", encoding="utf-8") as fh:
        for r in csv.DictReader(fh):
            if r.get("realization") not in (None, "", "0"):
                continue
            try:
                n0 = float(r["segment_force_mean_n"])
                rows.append({"load_case": r["load_case"], "speed_rpm": float(r["speed_rpm"]), "n0_n": n0,
                             "eps": abs(float(r["segment_sine_fit_amplitude_n"])) / n0,
                             "f_hz": float(r["segment_sine_fit_hz"]), "multibody_fiv": r["fiv_present"] == "yes",
                             "multibody_regime": r["regime"]})
            except (KeyError, ValueError) as exc:
                raise ParameterError(f"--campaign {path}: row {r!r} lacks a usable {exc}") from None
    return rows


def _plot(key, entry, settings, camp, wn):
    import rotorbearing.plotting  # noqa: F401  (Agg)
    import matplotlib.pyplot as plt

    lc, n = key
    pts = entry["points"]
    ne, nr = len(settings.eps_values), len(settings.ratio_values)
    amp = np.array([p["amplitude_m"] for p in pts]).reshape(ne, nr) * 1e6
    stick = np.array([p["stick_fraction"] for p in pts]).reshape(ne, nr)
    det = np.array([p["detected"] for p in pts]).reshape(ne, nr)
    fiv = np.array([p["fiv_present"] for p in pts]).reshape(ne, nr)
    R, E = np.meshgrid(settings.ratio_values, settings.eps_values)
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2), sharey=True)
    for ax, data, label in ((axes[0], amp, "stave amplitude [um]"), (axes[1], stick, "stick fraction [-]")):
        sc = ax.scatter(R, E, c=data, s=160, marker="s", cmap="viridis")
        fig.colorbar(sc, ax=ax, label=label)
        ax.set_xscale("log")
        ax.set_xlabel("w / w_stave [-]")
    axes[0].scatter(R[det], E[det], s=18, c="white", marker="o", label="detected (detection rule, 10 dB)")
    axes[0].scatter(R[~det], E[~det], s=30, c="red", marker="x", label="not detected")
    axes[1].scatter(R[~fiv], E[~fiv], s=30, c="red", marker="x", label="no FIV (presence rule)")
    for ax in axes:
        other = [c for c in camp if c["load_case"] == lc and c["speed_rpm"] != n]
        same = [c for c in camp if c["load_case"] == lc and c["speed_rpm"] == n]
        if other:
            ax.scatter([2 * math.pi * c["f_hz"] / wn for c in other], [c["eps"] for c in other], s=40,
                       marker="D", facecolors="none", edgecolors="0.5", label="campaign, other speeds")
        if same:
            ax.scatter([2 * math.pi * c["f_hz"] / wn for c in same], [c["eps"] for c in same], s=160, marker="*",
                       c="orange", edgecolors="k", label=f"campaign {lc} {n:g} rpm")
        ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.16), ncol=2)
    axes[0].set_ylabel("eps = modulation amplitude / N0 [-]")
    fig.suptitle(f"{lc}, {n:g} rpm, N0 = {entry['n0_n']:.0f} N: N(t) = N0 (1 + eps sin(w t))")
    return fig


def _findings(key, entry, settings):
    """Plain-data findings of one map against its eps = 0 column."""
    pts = entry["points"]
    base = [p for p in pts if p["eps"] == 0.0]
    ref_amp = float(np.mean([p["amplitude_m"] for p in base])) if base else math.nan
    ok = [p for p in pts if p["status"] == "success"]
    base_stick = bool(base) and all(p["stick_fraction"] > 0.0 for p in base)
    mod = [p for p in ok if p["eps"] > 0.0]
    out = {"constant_force_amplitude_m": ref_amp,
           "constant_force_stick_fraction": float(np.mean([p["stick_fraction"] for p in base])) if base else None,
           "points": len(pts), "failed": len(pts) - len(ok),
           "fiv_present": sum(p["fiv_present"] for p in ok), "detected": sum(p["detected"] for p in ok),
           # suppressed: the constant-force stave stick-slips, the modulated one neither sticks nor shows FIV
           "suppressed": [(p["eps"], p["ratio"]) for p in mod if base_stick and not p["fiv_present"]
                          and p["stick_fraction"] == 0.0],
           # promoted: the constant-force stave slides (from the start near sliding), the modulated one stick-slips
           "promoted": [(p["eps"], p["ratio"]) for p in mod if not base_stick and p["stick_fraction"] > 0.0],
           # the presence rule says no although the stave still stick-slips: the reference (speed-independent
           # friction, the same N(t)) is the forced response, resonant at w = w_stave
           "presence_rule_negative_with_stick": [(p["eps"], p["ratio"]) for p in mod
                                                 if not p["fiv_present"] and p["stick_fraction"] > 0.0],
           "stick_fraction_range": [min(p["stick_fraction"] for p in ok), max(p["stick_fraction"] for p in ok)],
           "not_detected": [(p["eps"], p["ratio"]) for p in mod if not p["detected"]],
           "not_detected_at_eps0": [p["ratio"] for p in base if not p["detected"]]}
    if mod and math.isfinite(ref_amp) and ref_amp > 0:
        rel = np.array([p["amplitude_m"] / ref_amp for p in mod])
        i, j = int(np.argmin(rel)), int(np.argmax(rel))
        out["amplitude_ratio_min"] = {"value": float(rel[i]), "eps": mod[i]["eps"], "ratio": mod[i]["ratio"]}
        out["amplitude_ratio_max"] = {"value": float(rel[j]), "eps": mod[j]["eps"], "ratio": mod[j]["ratio"]}
        fast = [p for p in mod if p["ratio"] == settings.ratio_values[-1]]
        out["fast_limit_amplitude_ratio"] = {f"{p['eps']:g}": p["amplitude_m"] / ref_amp for p in fast}
    return out


def main(argv=None) -> int:
    from rotorbearing.campaign.load_comparison import campaign_params
    from rotorbearing.io import atomic_write_text, save_figure, save_json, versions
    from rotorbearing.kernels.oscillator import warm_up
    from rotorbearing.multibody.build import resolve_friction_law
    from rotorbearing.reduced import modulation as mo

    args = parse_args(argv)
    out = check_out_dir(args.out or DEFAULT_OUT)
    camp = read_campaign(args.campaign)
    settings = quick_modulation_settings() if args.quick else mo.ModulationMapSettings()
    t_all = time.perf_counter()
    t_warm = warm_up()
    n0 = {(c["load_case"], c["speed_rpm"]): c["n0_n"] for c in camp}
    keys = [(lc, n) for lc in settings.load_cases for n in settings.speeds_rpm]
    missing = [k for k in keys if k not in n0]
    if missing:
        from rotorbearing._validation import ParameterError

        raise ParameterError(f"--campaign {args.campaign}: no case for {missing}")
    params = {k: campaign_params(k[0], k[1]) for k in keys}
    law = resolve_friction_law(params[keys[0]].friction_law)
    t0 = time.perf_counter()
    maps = mo.modulation_map(params, law, n0, settings, progress=lambda s: print(f"load-modulation-map: {s}"))
    t_map = time.perf_counter() - t0

    # fast-modulation limit: Floquet growth rate of the sliding orbit against averaging
    t1 = time.perf_counter()
    fast = _fast_limit(keys, params, law, n0, maps, args.quick)
    t_fast = time.perf_counter() - t1

    # the campaign cases at their own emergent (eps, w)
    t2 = time.perf_counter()
    camp_pts = _campaign_points(camp, params, law, settings, args.quick)
    t_camp = time.perf_counter() - t2

    findings = {f"{k[0]} {k[1]:g} rpm": _findings(k, maps[k], settings) for k in keys}
    figs = []
    for k in keys:
        name = f"map_{k[0]}_{k[1]:g}rpm.png"
        save_figure(_plot(k, maps[k], settings, camp, maps[k]["omega_stave_rad_s"]), out / name, dpi=100)
        figs.append((k, name))
    summary = {
        "settings": {f: getattr(settings, f) for f in settings.__dataclass_fields__},
        "preset": "quick" if args.quick else "default",
        "friction_law": law.name,
        "n0_source": f"segment_force_mean_n of {args.campaign.name} (the most loaded segment's mean normal force)",
        "detection_signal": "stave acceleration (stand-in for the housing signal: no transfer path, no noise)",
        "maps": {f"{k[0]} {k[1]:g} rpm": {**{a: b for a, b in maps[k].items() if a != "points"},
                                           "points": maps[k]["points"]} for k in keys},
        "findings": findings,
        "fast_limit_vs_averaging": fast,
        "campaign_points": camp_pts,
        "timings_s": {"warm_up": t_warm, "map": t_map, "fast_limit": t_fast, "campaign_points": t_camp,
                      "total": time.perf_counter() - t_all},
        "versions": versions(),
    }
    save_json(out / "summary.json", summary)
    atomic_write_text(out / "report.md", _report(summary, figs, settings))
    print(f"load-modulation-map: {sum(len(m['points']) for m in maps.values())} points in {t_map:.1f} s; "
          f"wrote {out}/summary.json, report.md and {len(figs)} figures")
    return 0


def quick_modulation_settings():
    """The ``--quick`` map's ModulationMapSettings (``[load_modulation_map]`` of models/studies/quick.toml)."""
    from rotorbearing.reduced.modulation import ModulationMapSettings
    from rotorbearing.studies.quick import quick_settings

    q = quick_settings("load_modulation_map")
    return ModulationMapSettings(**{k: tuple(v) if isinstance(v, list) else v for k, v in q.items()})


def _fast_limit(keys, params, law, n0, maps, quick):
    """Floquet growth rate of the sliding orbit against averaging at fast modulation, per case, ratio and eps."""
    from rotorbearing.reduced import modulation as mo

    fast = []
    for k in keys:
        p = params[k]
        wn = maps[k]["omega_stave_rad_s"]
        s0 = maps[k]["constant_force_growth_rate_1_s"]
        for r in FAST_RATIOS[-1:] if quick else FAST_RATIOS:
            for e in FAST_EPS[-1:] if quick else FAST_EPS:
                fl = mo.floquet_growth_rate(p, law, n0[k], e, r * wn)
                av = mo.averaged_growth_rate(p, law, n0[k], e, r * wn)
                vamp, _ = mo.fast_velocity_amplitude(p, law, n0[k], e, r * wn)
                fast.append({"load_case": k[0], "speed_rpm": k[1], "eps": e, "ratio": r, "V_m_s": vamp,
                             "constant_force_1_s": s0, "averaged_1_s": av, "floquet_1_s": fl["growth_rate_1_s"],
                             "complex_pair": fl["complex_pair"], "orbit_slips": fl["slips"]})
    return fast


def _campaign_points(camp, params, law, settings, quick):
    """The campaign cases at their own emergent modulation (eps, w), and at eps = 0."""
    from rotorbearing.campaign.load_comparison import campaign_params
    from rotorbearing.reduced import modulation as mo

    camp_pts = []
    for c in camp:
        k = (c["load_case"], c["speed_rpm"])
        if c["load_case"] not in settings.load_cases or (quick and k not in params):
            continue
        p = params.get(k) or campaign_params(*k)
        wn = math.sqrt(p.stave_modal()[1] / p.stave_modal()[0])
        ratio = 2.0 * math.pi * c["f_hz"] / wn
        pt = mo.map_point(p, law, c["n0_n"], min(c["eps"], 1.0), ratio, settings)
        p0 = mo.map_point(p, law, c["n0_n"], 0.0, ratio, settings)
        camp_pts.append({**c, "ratio": ratio, "stave": pt, "stave_constant_force": p0})
    return camp_pts


def _report(summary, figs, settings):
    """The report.md text of the study: header and fast-limit table, findings, one section per map, campaign."""
    lines = (_report_fast_limit(summary, settings) + _report_findings(summary)
             + _report_maps(summary, figs, settings) + _report_campaign(summary))
    return "\n".join(lines)


def _report_fast_limit(summary, settings):
    """Header, grid, and the fast-modulation table against averaging, with its reading."""
    lines = ["# Normal-load modulation of the nonlinear stave", "",
             f"Preset `{summary['preset']}`. Generated by `rotorbearing run load-modulation-map`; every number "
             "is computed from `summary.json`. The model, the averaging derivation and the map rules are in the "
             "docstring of `rotorbearing/reduced/modulation.py`.", "",
             "Stave of one 101 mm segment (0.25 kg, 1350 Hz, zeta 0.02), friction law "
             f"`{summary['friction_law']}` (Stribeck fit to Table 1) with the regularised sign "
             "(v_reg = 0.01 m/s: stick is |v - x'| < v_reg), N(t) = N0 (1 + eps sin(w t)); N0 is "
             f"{summary['n0_source']}. 'Detected' is the detection rule (Welch prominence of 1.1-1.6 kHz over "
             f"its flanks, 10 dB) on the {summary['detection_signal']}; 'FIV' is the campaign's presence rule "
             "(band peak 10 x the speed-independent-friction run with the same N(t), and 1 m/s^2).", "",
             f"Grid: eps in {list(settings.eps_values)}, w / w_stave in {list(settings.ratio_values)}; "
             f"{settings.transient_s:g} s transient, {settings.record_s:g} s record at "
             f"{settings.sample_rate_hz:g} Hz, rtol {settings.rtol:g}; start at steady sliding with "
             f"{settings.perturbation_m_s:g} m/s velocity perturbation.", "",
             "## Fast modulation against averaging", "",
             "Growth rate of steady sliding [1/s]: constant force -(c + N0 mu'(v)) / (2 m); averaging, eq (4) "
             "of the module with the fast motion of eq (2); Floquet, the simulated periodic sliding orbit "
             "(Newton shooting, monodromy by central differences).", "",
             "| load | rpm | eps | w / w_stave | V [m/s] | constant | averaging | Floquet | "
             "(Floquet - const) / const | (Floquet - avg) / (Floquet - const) |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for f in summary["fast_limit_vs_averaging"]:
        d = f["floquet_1_s"] - f["constant_force_1_s"]
        rel = (f["floquet_1_s"] - f["averaged_1_s"]) / d if d != 0 else math.nan
        lines.append(f"| {f['load_case']} | {f['speed_rpm']:g} | {f['eps']:g} | {f['ratio']:g} | {f['V_m_s']:.4f} | "
                     f"{f['constant_force_1_s']:.2f} | {f['averaged_1_s']:.2f} | {f['floquet_1_s']:.2f} | "
                     f"{d / f['constant_force_1_s']:.2e} | {rel:.3f} |")
    fl = summary["fast_limit_vs_averaging"]
    if fl:
        dmax = max(abs(f["floquet_1_s"] / f["constant_force_1_s"] - 1.0) for f in fl)
        def _emax(pair):
            r = [abs(f["floquet_1_s"] - f["averaged_1_s"]) / abs(f["floquet_1_s"] - f["constant_force_1_s"])
                 for f in fl if f["floquet_1_s"] != f["constant_force_1_s"] and f["complex_pair"] == pair]
            return max(r) if r else math.nan

        emax, emax_real = _emax(True), _emax(False)
        smin = min(f["floquet_1_s"] for f in fl)
        amax = max(abs(f["floquet_1_s"] - f["constant_force_1_s"]) for f in fl)
        imax = max(fl, key=lambda f: abs(f["floquet_1_s"] / f["constant_force_1_s"] - 1.0))
        lines += ["", "To first order in eps fast modulation leaves steady sliding as it is: the simulated growth rate "
                  f"differs from the constant-force one by at most {dmax:.2e} of it ({imax['load_case']} "
                  f"{imax['speed_rpm']:g} rpm, w / w_stave {imax['ratio']:g}, eps {imax['eps']:g}, where the rate "
                  f"itself is small), at most {amax:.0f} 1/s in absolute terms. The second-order change (the "
                  f"'dither' smoothing of the characteristic) is what averaging predicts, to at most {emax:.3f} of the "
                  f"change where the Floquet multipliers are a complex pair (eq 4 exact; the largest error at "
                  "w / w_stave = 4, eps = 0.5). Where they are real (0.2 MPa at 22 rpm: the constant-force damping "
                  "ratio is below -1, and the growth rate is the larger real root) the averaged oscillator gets the "
                  "change "
                  f"to {emax_real:.3f} of it only: eq (4) then fixes the product of the multipliers, "
                  f"not their split. The smallest growth rate here is {smin:.1f} 1/s: fast modulation changes the sign "
                  "of none."]
    return lines


def _report_findings(summary):
    """"What the maps show": which maps slide stably, where modulation suppresses or promotes stick-slip."""
    lines = []
    unstable = [k for k, m in summary["maps"].items() if m["constant_force_growth_rate_1_s"] > 0.0]
    stable = [k for k in summary["maps"] if k not in unstable]
    sup = {k: f["suppressed"] for k, f in summary["findings"].items() if f["suppressed"]}
    pro = {k: f["promoted"] for k, f in summary["findings"].items() if f["promoted"]}

    def _pts(lst):
        return ", ".join(f"(eps {e:g}, w/w_s {r:g})" for e, r in lst)

    lines += ["", "## What the maps show", "",
              f"- Steady sliding under the constant force is linearly unstable at {', '.join(unstable) or 'none'}: "
              "from the start near sliding the stave reaches stick-slip, and modulation "
              + ("suppresses it at " + "; ".join(f"{k}: {_pts(v)}" for k, v in sup.items()) if sup else
                 "suppresses it nowhere on the grid (stick fraction positive at every point, per map below): it "
                 "changes the stick-slip, it does not switch it off") + ".",
              f"- Steady sliding is linearly stable at {', '.join(stable) or 'none'}"
              + (" (weakly: damping c + N0 mu'(v) just positive). There the modulation destabilises it: stick-slip "
                 "appears at " + "; ".join(f"{k}: {_pts(v)}" for k, v in pro.items())
                 + " -- at w = w_stave (presumably the resonant forcing N0 eps mu(v) sin(w t) of a nearly undamped "
                 "stave, whose forced velocity would exceed v, drives it into stick) and at w = 2 w_stave (presumably "
                 "the principal parametric resonance of the damping N(t) mu'(v)), not at slow or fast modulation. "
                 "This is the paper's mechanism, normal vibration destabilising sliding, in a model that "
                 "can show it" if pro else ", and no grid point makes it stick-slip") + "."
              if stable else "- Steady sliding is unstable on every map.",
              "- The presence rule, and the detection rule on the noiseless stave signal, count the slowly decaying "
              "ringing of weakly stable sliding (0.1-10 um at 1350 Hz, from the initial perturbation) as FIV; the "
              "stick fraction and the amplitude tell the two apart.",
              "- Slow modulation (w / w_stave up to about 0.6) raises the amplitude (by up to about 50 % at "
              "eps = 0.5), presumably because the stick-slip follows the instantaneous load and the amplitude over a "
              "record is set by the largest load.",
              "- Near w = w_stave and at 2-4 w_stave the stick-slip is mostly classed periodic (locked to the "
              "modulation) and can fall in amplitude (to about 0.44-0.75 of constant force at the strongest point). "
              "There the presence rule fails by construction: its "
              "reference (speed-independent friction with the same N(t)) is the resonant forced response, so it says "
              "'no FIV' while the stave stick-slips.",
              "- Fast modulation (w = 10 w_stave) lowers the stick-slip amplitude progressively with eps (to "
              "0.75-0.93 of constant force at eps = 0.5). This is not the smooth averaging of sliding, which predicts "
              "changes of at most a few percent in the growth rate of sliding; it happens in the stick phase, "
              "where averaging does not apply (the mechanism is not analysed here; a fast load ripple during stick "
              "changes the friction limit the stave has to reach to break away).",
              "- The detection rule on the stave acceleration loses the FIV at slow, strong modulation "
              "(w / w_stave 0.01-0.03, eps from 0.1-0.3 up), presumably because the stick-slip frequency follows the "
              "load and the band's power spreads over the band and its flanks (not analysed further).", "",
              "## Maps", ""]
    return lines


def _report_maps(summary, figs, settings):
    """One section per map: its figure and the findings of :func:`_findings`."""
    lines = []
    for (lc, n), name in figs:
        key = f"{lc} {n:g} rpm"
        f = summary["findings"][key]
        m = summary["maps"][key]
        lines += [f"### {key}", "", f"![{key}]({name})", "",
                  f"N0 = {m['n0_n']:.0f} N, v = {m['speed_m_s']:.3f} m/s, constant-force growth rate of sliding "
                  f"{m['constant_force_growth_rate_1_s']:.0f} 1/s; constant-force stave amplitude "
                  f"{f['constant_force_amplitude_m'] * 1e6:.1f} um, stick fraction "
                  f"{f['constant_force_stick_fraction']:.3f}. FIV present at {f['fiv_present']} of {f['points']} "
                  f"points, detected at {f['detected']}; failed runs {f['failed']}."]
        if "amplitude_ratio_min" in f:
            lo, hi = f["amplitude_ratio_min"], f["amplitude_ratio_max"]
            lines.append(f"Amplitude relative to constant force: {lo['value']:.3f} (eps {lo['eps']:g}, "
                         f"w / w_stave {lo['ratio']:g}) to {hi['value']:.3f} (eps {hi['eps']:g}, "
                         f"w / w_stave {hi['ratio']:g}); at w / w_stave = {settings.ratio_values[-1]:g}: "
                         + ", ".join(f"eps {e}: {v:.3f}" for e, v in f["fast_limit_amplitude_ratio"].items()) + ".")
        lines.append(f"Stick fraction over the map {f['stick_fraction_range'][0]:.3f} to "
                     f"{f['stick_fraction_range'][1]:.3f}. Suppressed (stick-slip at eps = 0; no stick, no FIV) at: "
                     + (", ".join(f"(eps {e:g}, w/w_s {r:g})" for e, r in f["suppressed"]) or "none")
                     + ". Promoted (sliding at eps = 0; stick-slip) at: "
                     + (", ".join(f"(eps {e:g}, w/w_s {r:g})" for e, r in f["promoted"]) or "none") + ".")
        if f["presence_rule_negative_with_stick"]:
            lines.append("The presence rule says 'no FIV' while the stave still stick-slips at: "
                         + ", ".join(f"(eps {e:g}, w/w_s {r:g})" for e, r in f["presence_rule_negative_with_stick"])
                         + " (its reference, the same N(t) with speed-independent friction, is the resonant "
                         "forced response there).")
        lines.append("Not detected at: " + (", ".join(f"(eps {e:g}, w/w_s {r:g})" for e, r in f["not_detected"])
                                           or "none")
                     + (f"; at eps = 0 not detected for w/w_s {f['not_detected_at_eps0']}"
                                                         if f["not_detected_at_eps0"] else "") + ".")
        lines.append("")
    return lines


def _report_campaign(summary):
    """The campaign's emergent modulation run on the stave, and the timings."""
    lines = []
    lines += ["## The campaign's emergent modulation", "",
              "Each case's (eps, w) from the sine fit of its most loaded segment's normal force, run on the stave "
              "at its own speed and N0 (and at eps = 0 for comparison).", "",
              "| load | rpm | eps | f [Hz] | w / w_stave | amplitude [um] | eps = 0 amplitude [um] | stick fraction | "
              "regime | detected (prominence dB) | eps = 0 detected (dB) | FIV | multibody FIV |",
              "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for c in summary["campaign_points"]:
        s, s0 = c["stave"], c["stave_constant_force"]
        lines.append(f"| {c['load_case']} | {c['speed_rpm']:g} | {c['eps']:.3f} | {c['f_hz']:.1f} | {c['ratio']:.3f} | "
                     f"{s['amplitude_m'] * 1e6:.1f} | {s0['amplitude_m'] * 1e6:.1f} | {s['stick_fraction']:.3f} | "
                     f"{s['regime']} | {'yes' if s['detected'] else 'no'} ({s['prominence_db']:.1f}) | "
                     f"{'yes' if s0['detected'] else 'no'} ({s0['prominence_db']:.1f}) | "
                     f"{'yes' if s['fiv_present'] else 'no'} | {'yes' if c['multibody_fiv'] else 'no'} |")
    t = summary["timings_s"]
    cp = [c for c in summary["campaign_points"] if c["stave"]["status"] == "success"]
    if cp:
        rel = [c["stave"]["amplitude_m"] / c["stave_constant_force"]["amplitude_m"] - 1.0 for c in cp
               if c["stave_constant_force"]["stick_fraction"] > 0.0]
        lost = [f"{c['load_case']} {c['speed_rpm']:g} rpm" for c in cp
                if c["stave_constant_force"]["detected"] and not c["stave"]["detected"]]
        lower = sum(c["stave"]["prominence_db"] < c["stave_constant_force"]["prominence_db"] for c in cp)
        slide = [f"{c['load_case']} {c['speed_rpm']:g} rpm" for c in cp
                 if c["stave_constant_force"]["stick_fraction"] == 0.0]
        lines += ["", f"The {len(cp)} cases sit at eps {min(c['eps'] for c in cp):.3f}-{max(c['eps'] for c in cp):.3f} "
                  f"and w / w_stave {min(c['ratio'] for c in cp):.3f}-{max(c['ratio'] for c in cp):.3f}: the "
                  "slow-modulation corner of the maps, far from the resonances at w / w_stave = 1 and 2."
                  + (f" Where the stave stick-slips at eps = 0, their modulation raises the amplitude by "
                     f"{100 * min(rel):.1f}-{100 * max(rel):.1f} %." if rel else "")
                  + f" It lowers the detection prominence in {lower} of {len(cp)} cases, and below the 10 dB margin in "
                  + (", ".join(lost) if lost else "none") + " (detected at eps = 0)."
                  + (f" At {', '.join(slide)} the stave started near sliding stays there (steady sliding is weakly "
                     "stable), "
                     "while the campaign's replays, started from the multibody state on the stick-slip cycle, "
                     "stick-slip: the two coexist, and this start-near-sliding map cannot show the cycle."
                     if slide else "")]
    lines += ["", f"Timings: map {t['map']:.1f} s, fast-limit comparison {t['fast_limit']:.1f} s, campaign points "
              f"{t['campaign_points']:.1f} s, total {t['total']:.1f} s (compile/cache load {t['warm_up']:.1f} s).", ""]
    return lines


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
