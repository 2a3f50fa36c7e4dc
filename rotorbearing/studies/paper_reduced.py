"""Study: the paper's four reduced-model cases (section 3.2, Figs 6-9), checked one by one.

Runs the cases of ``models/paper_reduced.toml`` (v = 0.83 m/s, q_s = -0.000722545,
C0 = 0.409, x(0) = (0.1, 0.1), 100 s): y_j = 1; A = 1, w = 10; A = 10, w = 10;
A = 10, w = 100 -- each with the paper's integrator (ode45-like RK45, rtol 1e-3) and the
DOP853 reference (rtol 1e-10) -- then investigates how ode45 and the Poincare sampling could
make Fig 9 look fractal, and repeats Figs 7-9 with w read in the other unit (Hz instead of
rad/s, or back). Writes into ``--out`` (default ``results/paper_reduced``): four PNGs per case
(time, phase, Poincare, spectrum), ``artefact_fig9.png``, ``omega_unit_check.png``,
``summary.json`` and ``report.md`` (the paper's statements with verdicts and numbers, written by
:mod:`rotorbearing.studies.paper_reduced_report`).

Usage: ``rotorbearing run paper-reduced [--out DIR] [--quick] [--omega-unit rad/s|Hz]``
or ``python scenarios/paper_reduced_cases.py ...``. ``--quick`` runs 20 s instead of 100 s.
"""

from __future__ import annotations

import sys
import time
from dataclasses import replace
from pathlib import Path

from rotorbearing.argparsing import ArgumentParser, check_out_dir
from rotorbearing.io import atomic_write_text, save_figure, save_json, to_jsonable, versions
from rotorbearing.presets import MODELS_DIR, model_path
from rotorbearing.reduced.params import OMEGA_UNITS, PAPER_PARAMETERS, load_cases_toml
from rotorbearing.reduced.ode45_artefact import ode45_artefact_study
from rotorbearing.reduced import study as reduced_study
from rotorbearing.reduced.study import with_omega_unit
from rotorbearing.studies import RESULTS_DIR
from rotorbearing.studies.paper_reduced_report import PLOT_KINDS, _g, _regime, _wn, ca_w, render_report
from rotorbearing.studies.quick import quick_settings

CASES_TOML = model_path("paper_reduced.toml")
QUICK_T_END_S = quick_settings("paper_reduced")["t_end_s"]  # models/studies/quick.toml


def _log(msg):
    print(f"[paper-reduced] {msg}", file=sys.stderr, flush=True)


def parse_args(argv):
    p = ArgumentParser(prog="rotorbearing run paper-reduced", description=__doc__.split("\n\n")[0])
    p.add_argument("--out", type=Path, default=RESULTS_DIR / "paper_reduced", help="output folder")
    p.add_argument("--quick", action="store_true", help=f"t_end = {QUICK_T_END_S:g} s instead of {PAPER_PARAMETERS.t_end_s:g} s (tests)")
    p.add_argument("--omega-unit", choices=OMEGA_UNITS, default="rad/s",
                   help="unit of the quoted w = 10, 100 for the main run (default rad/s: w is the argument of "
                        "sin(w t)); the other unit is run as the alternative reading")
    return p.parse_args(argv)


# --------------------------------------------------------------------------
# verdicts: each returns (verdict, [evidence lines])
# --------------------------------------------------------------------------

def _cmp_line(ca):
    c = ca.comparison
    return (f"ode45 vs reference: max |x_ode45 - x_ref| = {_g(c['max_abs_diff_x'], '.3g')} "
            f"({100 * c['max_abs_diff_x_relative']:.2g} % of the reference peak-to-peak), end-state error "
            f"{100 * c['rel_error_end']:.3g} %.")


def verdict_fig6(ca):
    lin = ca.linear
    sigma = lin["growth_rate_1_s"]
    ev = [
        f"Eq (10) with y_j = 1 is x'' + q_s x' + x = C0 + q_s v: linear, constant coefficients. Eigenvalues "
        f"{lin['eigenvalues'][0][0]:.6g} +- {abs(lin['eigenvalues'][0][1]):.9g}i 1/s: "
        f"Re lambda = -q_s/2 = {sigma:.4g} 1/s.",
        f"So the oscillation about x* = C0 + q_s v = {lin['equilibrium_x']:.6g} grows: per return the maxima grow "
        f"by the factor {_g(lin.get('section_return_ratio_measured'), '.7f')} (theory exp(sigma T_d) = "
        f"{_g(lin.get('return_ratio_theory'), '.7f')}); first to last maximum within {ca.case.t_end_s:g} s: "
        f"{100 * lin.get('section_growth_first_to_last', float('nan')):+.2f} % (envelope theory "
        f"exp(sigma t) - 1 = {100 * lin['growth_over_record_theory']:+.2f} % over the record)"
        + (f"; e-folding time {lin['e_folding_time_s']:.4g} s." if "e_folding_time_s" in lin else "."),
        f"Reference against the closed form x(t) = x* + exp(sigma t)(u0 cos w_d t + (v0 - sigma u0)/w_d sin w_d t): "
        f"max |error| = {lin['closed_form_max_abs_error_x']:.2g}.",
        "A linear system has no limit cycle (no isolated closed orbit): every solution is the same spiral scaled; "
        f"the phase point is on a slowly expanding spiral, not on a stable limit ring. Classifier: {_regime(ca)} "
        f"(its name for a response that grows without bound; multiplier over the damped period |mu| = "
        f"{_g(lin.get('return_ratio_theory'), '.6f')} > 1).",
        _cmp_line(ca),
    ]
    if sigma > 0:
        verdict = "does not hold"
        ev.append(f"What holds: over {ca.case.t_end_s:g} s the growth is small (a few %), so the orbit looks closed "
                  "and the Poincare points look like one point; but the motion is unstable (an unstable focus), not a "
                  "stable limit cycle.")
    elif sigma < 0:
        verdict = "does not hold"
        ev.append("The oscillation decays (stable focus); it is not a limit cycle.")
    else:
        verdict = "partly"
        ev.append("Re lambda = 0: a centre, closed orbits for every amplitude, but no isolated limit cycle.")
    return verdict, ev


def _mu_line(ca):
    lin = ca.linear
    return (f"Floquet multipliers |mu| - 1 = {lin['modulus_minus_one'][0]:.2g} (det Phi = {lin['det_monodromy']:.13f}, "
            f"Liouville: exp(-q_s A int sin) = {lin['det_liouville']:g}); exact largest Lyapunov exponent "
            f"ln|mu|/T = {ca.lyapunov_1_s:.2g} 1/s; rotation number {lin['rotation_number']:.12f}.")


def _near_rational(rho, max_q=200):
    """``(p, q, |rho - p/q|)`` with the smallest q <= max_q for which |rho - p/q| < 1e-6."""
    for q in range(1, max_q + 1):
        p = round(rho * q)
        if abs(rho - p / q) < 1e-6:
            return p, q, abs(rho - p / q)
    return None


def _poincare_line(ca):
    st = ca.regime.evidence.get("structure", {}) if ca.regime else {}
    cd = st.get("correlation_dimension")
    return (f"Reference Poincare set ({ca.poincare_reference.shape[0]} stroboscopic points at t = nT): "
            f"{st.get('n_clusters')} distinct points, recurrence period {st.get('period')}, closed curve "
            f"{st.get('closed_curve')}, correlation dimension {_g(cd, '.2f')}; the points match the exact linear "
            f"map z_(n+1) - y* = Phi (z_n - y*) to {ca.linear.get('floquet_map_max_deviation_relative', float('nan')):.1g} "
            f"(relative); 0-1 test K = {_g(ca.k01, '.3f')}.")


def verdict_fig7(ca, fig6):
    lin = ca.linear
    env = ca.regime.evidence.get("trend", {}) if ca.regime else {}
    rat = _near_rational(lin["rotation_number"])
    unstable = lin["largest_modulus"] > 1.0 + 1e-6
    reg = ca.regime.regime if ca.regime else None
    if reg == "quasi-periodic":
        quasi = "holds"
    elif reg == "periodic" and (ca.regime.period or 1) > 1:
        quasi = "partly"
    else:
        quasi = "does not hold"
    ev = [
        "The sine normal force has zero mean, so the negative damping q_s A sin(wt) averages to zero over a period: "
        + _mu_line(ca),
        f"The motion is the free oscillation ({_wn(ca):g} rad/s) plus the forced response at w = "
        f"{ca.inputs()['omega_rad_s']:g} "
        f"rad/s (periodic orbit y*(0) = ({lin['periodic_orbit_y0'][0]:.3g}, {lin['periodic_orbit_y0'][1]:.4g}))"
        + (f"; the rotation number differs from {rat[0]}/{rat[1]} by only {rat[2]:.2g}, so within the record the "
           f"Poincare map is {rat[1]} points (period-{rat[1]}), not a closed curve." if rat else "."),
        _poincare_line(ca),
        f"Classifier: {_regime(ca)}. Envelope of x last/first window = {_g(env.get('ratio_last_first'), '.4f')} "
        f"(Fig 6 grows {100 * fig6.linear['growth_over_record_theory']:+.2f} % over the same time; here the invariant "
        f"amplitude of the stroboscopic points is constant to {_g(lin.get('invariant_spread_reference'), '.1e')}).",
        _cmp_line(ca),
        f"'More complex, periodic effect on the trajectory': holds (a {ca.inputs()['omega_rad_s']:g} rad/s ripple on the "
        f"{_wn(ca):g} rad/s loop). 'Quasi-periodic': {quasi}. 'No longer stable': "
        + ("holds." if unstable else "does not hold: |mu| = 1, bounded; the motion is neutrally stable and, unlike "
           "Fig 6, does not grow."),
    ]
    verdict = "holds" if quasi == "holds" and unstable else ("does not hold" if quasi == "does not hold"
                                                               and not unstable else "partly")
    return verdict, ev


def verdict_fig8(ca, fig7):
    a8, a7 = ca.amplitudes(), fig7.amplitudes()
    r7, r8 = fig7.regime, ca.regime
    same = r7 is not None and r8 is not None and r7.regime == r8.regime and r7.period == r8.period
    bigger = a8["x_ptp"] > a7["x_ptp"]
    y7, y8 = fig7.linear["periodic_orbit_y0"], ca.linear["periodic_orbit_y0"]
    ev = [
        f"Peak-to-peak displacement {a7['x_ptp']:.4g} (Fig 7, A = {fig7.inputs()['amplitude']:g}) -> {a8['x_ptp']:.4g} "
        f"(Fig 8, A = {ca.inputs()['amplitude']:g}): x "
        f"{a8['x_ptp'] / a7['x_ptp']:.3g}; velocity {a7['xdot_ptp']:.4g} -> {a8['xdot_ptp']:.4g}.",
        f"The growth is not proportional to A: only the forced part scales with A (initial velocity of the periodic "
        f"orbit y*'(0) = {y7[1]:.4g} -> {y8[1]:.4g}, x {y8[1] / y7[1]:.4g}); the free oscillation is set by x(0) - y*(0) "
        f"(invariant amplitude {fig7.linear.get('invariant_amplitude_median', float('nan')):.4g} -> "
        f"{ca.linear.get('invariant_amplitude_median', float('nan')):.4g}).",
        "Fig 8: " + _mu_line(ca),
        "Fig 8: " + _poincare_line(ca),
        f"Regimes: Fig 7 {_regime(fig7)}, Fig 8 {_regime(ca)}: the same form. (The paper's 'as the amplitude A is "
        f"0' must mean Fig 7, A = {fig7.inputs()['amplitude']:g}.)",
        _cmp_line(ca),
    ]
    verdict = "holds" if (same and bigger) else ("partly" if (same or bigger) else "does not hold")
    return verdict, ev


def verdict_fig9(ca, art, art_alt=None):
    reg = ca.regime.regime if ca.regime else None
    chaotic = reg == "chaotic"
    rat = _near_rational(ca.linear["rotation_number"])
    m = art["metrics"] if art else {}
    ev = [
        "Eq (10) is linear in the state: a linear ODE cannot be chaotic (nearby solutions separate by the same "
        "monodromy matrix, whose multipliers are on the unit circle). " + _mu_line(ca),
        _poincare_line(ca),
        f"Classifier: {_regime(ca)} ("
        + (f"rotation number {rat[0]}/{rat[1]} + {rat[2]:.1g}: the {rat[1]} points are the {_wn(ca):g} rad/s free "
           f"oscillation seen once per forcing period" if rat else "the points fill one closed invariant curve")
        + "; one invariant ellipse, no fractal structure).",
        _cmp_line(ca),
    ]
    if m:
        e, f = m["ode45_every_output"], m["reference_t=n/w"]
        ev.append(f"A fractal-looking set does come out of the sampling (see the ode45 section): (x, x') at every ode45 output point "
                  f"has correlation dimension {_g(e['correlation_dimension'], '.2f')} and sampling every 1/w = "
                  f"{art['alt_period_s']:.3g} s gives {_g(f['correlation_dimension'], '.2f')} even with the reference "
                  f"solution -- a band around the loop -- while K stays {_g(f['k01'], '.2f')}.")
    if art_alt:
        ma = art_alt["metrics"]["ode45_t=nT"]
        ev.append(f"With w read in the other unit ({art_alt['case']}), ode45's own error turns the correct "
                  f"stroboscopic map into jumping nested rings (invariant spread {100 * ma['invariant_spread']:.3g} %, "
                  f"correlation dimension {_g(ma['correlation_dimension'], '.2f')}; reference: one ellipse).")
    ev.append(f"'Displacement still stable' and 'a more complex motion on a loop' hold (bounded; a "
              f"{ca_w(ca):.4g} rad/s ripple on the loop); 'fractal, chaotic' does not.")
    return ("holds" if chaotic else "does not hold"), ev


# --------------------------------------------------------------------------
# main
# --------------------------------------------------------------------------

def _resonance_check(amplitude) -> dict:
    """Largest Floquet modulus of eq (10) with ``A = amplitude`` (the paper's Figs 8-9: 10) at the centre of the
    principal parametric resonance, ``w = 2 w_n = 2`` rad/s, just outside it (``w + 0.01``), and the tongue's
    edges on a grid of +-0.01 rad/s around the centre."""
    import numpy as np

    from rotorbearing.reduced.floquet import floquet_analysis, monodromy_batch, multipliers_from_monodromy
    from rotorbearing.reduced.model import paper_system
    from rotorbearing.reduced.params import PAPER_PARAMETERS as P

    centre = 2.0 * P.natural_frequency_rad_s
    w = np.linspace(centre - 0.01, centre + 0.01, 4001)
    mod = np.abs(multipliers_from_monodromy(monodromy_batch(np.full_like(w, P.q_s * amplitude), w)))[:, 0]
    inside = w[mod > 1.0 + 1e-9]
    return {"amplitude": amplitude, "centre_rad_s": centre, "outside_rad_s": centre + 0.01,
            "w2_A10": floquet_analysis(paper_system(amplitude, centre)).largest_modulus,
            "w2.01_A10": floquet_analysis(paper_system(amplitude, centre + 0.01)).largest_modulus,
            "tongue_rad_s": [float(inside.min()), float(inside.max())] if inside.size else [None, None]}


def _save_case_figures(ca, out):
    from rotorbearing.reduced import plot as rplot

    fns = {"time": rplot.plot_case_time, "phase": rplot.plot_case_phase,
           "poincare": rplot.plot_case_poincare, "spectrum": rplot.plot_case_spectrum}
    return [save_figure(fns[k](ca), out / f"{ca.name}_{k}.png") for k in PLOT_KINDS]


def _case_record(ca, ver):
    s = ca.summary()
    s["versions"] = ver
    return s


def main(argv=None) -> int:
    args = parse_args(argv)
    t_start = time.perf_counter()
    out = check_out_dir(args.out)
    unit = args.omega_unit
    other = "Hz" if unit == "rad/s" else "rad/s"
    cases = load_cases_toml(CASES_TOML)
    if args.quick:
        cases = {n: replace(c, t_end_s=QUICK_T_END_S) for n, c in cases.items()}
    cases = {n: with_omega_unit(c, unit) for n, c in cases.items()}
    from rotorbearing.reduced import plot as rplot

    main_an = {}
    for name, case in cases.items():
        _log(f"{name}: {case.description} -- simulating (reference + ode45) and analysing")
        main_an[name] = ca = reduced_study.analyze_case(case)
        _log(f"{name}: regime {_regime(ca)}; {ca.timings_s['total_s']:.1f} s; writing figures")
        _save_case_figures(ca, out)
    arts = {}
    for name in ("fig7", "fig8", "fig9"):
        _log(f"{name}: ode45 native output and Poincare sampling variants")
        arts[name] = ode45_artefact_study(main_an[name])
    save_figure(rplot.plot_artefact(arts["fig9"]), out / "artefact_fig9.png")
    alt = {}
    for name in ("fig7", "fig8", "fig9"):
        suffix = "hz" if other == "Hz" else "rad_s"
        _log(f"{name}: alternative reading w in {other}")
        alt[name] = reduced_study.analyze_case(with_omega_unit(cases[name], other, name=f"{name}_{suffix}"))
    save_figure(rplot.plot_poincare_panel(list(alt.values())), out / "omega_unit_check.png")
    a9 = alt["fig9"]
    _log(f"{a9.name}: ode45 native output and Poincare sampling variants")
    arts[a9.name] = ode45_artefact_study(a9)
    save_figure(rplot.plot_artefact(arts[a9.name]), out / f"artefact_{a9.name}.png")
    verdicts = {
        "fig6": verdict_fig6(main_an["fig6"]),
        "fig7": verdict_fig7(main_an["fig7"], main_an["fig6"]),
        "fig8": verdict_fig8(main_an["fig8"], main_an["fig7"]),
        "fig9": verdict_fig9(main_an["fig9"], arts["fig9"], arts.get(alt["fig9"].name)),
    }
    ver = versions()
    meta = {"quick": bool(args.quick), "omega_unit": unit, "omega_unit_alt": other,
            "t_end_s": cases["fig6"].t_end_s, "wall_time_s": time.perf_counter() - t_start,
            "resonance": _resonance_check(cases["fig9"].normal.amplitude)}
    summary = {
        "study": "paper-reduced: the paper's Figs 6-9 (eq 10)",
        "cases_file": str(CASES_TOML.relative_to(MODELS_DIR.parent)),
        "settings": meta,
        "units": "paper units m = k = K_b = 1: x dimensionless, t in s",
        "cases": {n: {**_case_record(ca, ver), "verdict": verdicts[n][0], "verdict_evidence": verdicts[n][1]}
                  for n, ca in main_an.items()},
        "ode45_artefact": {n: {k: v for k, v in a.items() if k != "sets"} for n, a in arts.items()},
        "omega_unit_alternative": {n: _case_record(ca, ver) for n, ca in alt.items()},
        "versions": ver,
    }
    meta["wall_time_s"] = time.perf_counter() - t_start
    atomic_write_text(out / "report.md", render_report(main_an, verdicts, arts, alt, meta))
    summary["settings"]["wall_time_s"] = meta["wall_time_s"]
    save_json(out / "summary.json", to_jsonable(summary))
    _log(f"done in {meta['wall_time_s']:.1f} s; wrote {out}")
    return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
