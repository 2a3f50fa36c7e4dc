"""Study: the paper's four reduced-model cases (section 3.2, Figs 6-9), checked one by one.

Runs the cases of ``models/paper_reduced.toml`` (v = 0.83 m/s, q_s = -0.000722545,
C0 = 0.409, x(0) = (0.1, 0.1), 100 s): y_j = 1; A = 1, w = 10; A = 10, w = 10;
A = 10, w = 100 -- each with the paper's integrator (ode45-like RK45, rtol 1e-3) and the
DOP853 reference (rtol 1e-10) -- then investigates how ode45 and the Poincare sampling could
make Fig 9 look fractal, and repeats Figs 7-9 with w read in the other unit (Hz instead of
rad/s, or back). Writes into ``--out`` (default ``results/paper_reduced``): four PNGs per case
(time, phase, Poincare, spectrum), ``artefact_fig9.png``, ``omega_unit_check.png``,
``summary.json`` and ``report.md`` (the paper's statements with verdicts and numbers).

Usage: ``rotorbearing run paper-reduced [--out DIR] [--quick] [--omega-unit rad/s|Hz]``
or ``python scenarios/paper_reduced_cases.py ...``. ``--quick`` runs 20 s instead of 100 s.
"""

from __future__ import annotations

import math
import sys
import time
from dataclasses import replace
from pathlib import Path

from rotorbearing.argparsing import ArgumentParser, check_out_dir
from rotorbearing.io import atomic_write_text, save_figure, save_json, to_jsonable, versions
from rotorbearing.presets import MODELS_DIR, model_path
from rotorbearing.reduced.params import OMEGA_UNITS, load_cases_toml
from rotorbearing.reduced.ode45_artefact import ode45_artefact_study
from rotorbearing.reduced import study as reduced_study
from rotorbearing.reduced.study import with_omega_unit
from rotorbearing.studies import RESULTS_DIR
from rotorbearing.studies.quick import quick_settings

CASES_TOML = model_path("paper_reduced.toml")
QUICK_T_END_S = quick_settings("paper_reduced")["t_end_s"]  # models/studies/quick.toml
PLOT_KINDS = ("time", "phase", "poincare", "spectrum")
FIG = {"fig6": 6, "fig7": 7, "fig8": 8, "fig9": 9}

QUOTES = {
    "fig6": ("From the figure, it can be seen that after 100 s passes on, the motion form of the unit mass block "
             "is still stable, and the phase point on the phase trajectory is always on the stable limit ring. "
             "The Poincare map also shows that the motion of the block belongs to the periodic motion."),
    "fig7": ("Still, the phase trajectory shows that the lateral vibration periodic response of the journal indeed "
             "affects the friction-induced vibration of the unit mass block of the bearing slat, and the motion of "
             "the block becomes more complex, with the periodic effect on the trajectory. Besides, the Poincare map "
             "shows that the motion becomes the quasi-periodic state, and this phenomenon indicates that the motion "
             "is no longer stable."),
    "fig8": ("With the amplitude A increasing, the vibration displacement of the block also increases accordingly, "
             "and the phase trajectory and the Poincare map show the same form as the amplitude A is 0, only with "
             "bigger value. It means that the variation of the amplitude of lateral vibration response makes the "
             "motion of friction-induced vibration of the block more complex and bigger, but no affections on the "
             "form of it."),
    "fig9": ("From this figure, it can be seen that the vibration displacement of the block is still stable, but "
             "the phase trajectory shows that the mass block is in a more complex motion on a loop, and the "
             "Poincare map also presents that the motion has fractal characteristics of the chaotic state."),
}
CONCLUSION_1 = ("1) The lateral vibration of the stern shaft journal will aggravate the amplitude of the stern "
                "bearing's friction-induced vibration, with the tendency to periodize and even chaos the motion of "
                "the friction-induced vibration. This trend will make it impossible to maintain a steady-state of "
                "friction-induced vibration, and the friction-induced vibration will also not be detected anymore.")


def _log(msg):
    print(f"[paper-reduced] {msg}", file=sys.stderr, flush=True)


def parse_args(argv):
    p = ArgumentParser(prog="rotorbearing run paper-reduced", description=__doc__.split("\n\n")[0])
    p.add_argument("--out", type=Path, default=RESULTS_DIR / "paper_reduced", help="output folder")
    p.add_argument("--quick", action="store_true", help=f"t_end = {QUICK_T_END_S:g} s instead of 100 s (tests)")
    p.add_argument("--omega-unit", choices=OMEGA_UNITS, default="rad/s",
                   help="unit of the quoted w = 10, 100 for the main run (default rad/s: w is the argument of "
                        "sin(w t)); the other unit is run as the alternative reading")
    return p.parse_args(argv)


# --------------------------------------------------------------------------
# verdicts: each returns (verdict, [evidence lines])
# --------------------------------------------------------------------------

def _g(x, fmt=".4g"):
    return "n/a" if x is None or (isinstance(x, float) and not math.isfinite(x)) else format(x, fmt)


def ca_w(ca):
    """Forcing angular frequency [rad/s] of a case."""
    return ca.inputs()["omega_rad_s"]


def _regime(ca):
    if ca.regime is None:
        return "not classified"
    return ca.regime.regime + (f" (period {ca.regime.period})" if ca.regime.period else "")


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
        ev.append("What holds: over 100 s the growth is small (a few %), so the orbit looks closed and the "
                  "Poincare points look like one point; but the motion is unstable (an unstable focus), not a "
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
        f"The motion is the free oscillation (1 rad/s) plus the forced response at w = {ca.inputs()['omega_rad_s']:g} "
        f"rad/s (periodic orbit y*(0) = ({lin['periodic_orbit_y0'][0]:.3g}, {lin['periodic_orbit_y0'][1]:.4g}))"
        + (f"; the rotation number differs from {rat[0]}/{rat[1]} by only {rat[2]:.2g}, so within the record the "
           f"Poincare map is {rat[1]} points (period-{rat[1]}), not a closed curve." if rat else "."),
        _poincare_line(ca),
        f"Classifier: {_regime(ca)}. Envelope of x last/first window = {_g(env.get('ratio_last_first'), '.4f')} "
        f"(Fig 6 grows {100 * fig6.linear['growth_over_record_theory']:+.2f} % over the same time; here the invariant "
        f"amplitude of the stroboscopic points is constant to {_g(lin.get('invariant_spread_reference'), '.1e')}).",
        _cmp_line(ca),
        f"'More complex, periodic effect on the trajectory': holds (a {ca.inputs()['omega_rad_s']:g} rad/s ripple on the "
        f"1 rad/s loop). 'Quasi-periodic': {quasi}. 'No longer stable': "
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
        f"Peak-to-peak displacement {a7['x_ptp']:.4g} (Fig 7, A = 1) -> {a8['x_ptp']:.4g} (Fig 8, A = 10): x "
        f"{a8['x_ptp'] / a7['x_ptp']:.3g}; velocity {a7['xdot_ptp']:.4g} -> {a8['xdot_ptp']:.4g}.",
        f"The growth is not proportional to A: only the forced part scales with A (initial velocity of the periodic "
        f"orbit y*'(0) = {y7[1]:.4g} -> {y8[1]:.4g}, x {y8[1] / y7[1]:.4g}); the free oscillation is set by x(0) - y*(0) "
        f"(invariant amplitude {fig7.linear.get('invariant_amplitude_median', float('nan')):.4g} -> "
        f"{ca.linear.get('invariant_amplitude_median', float('nan')):.4g}).",
        "Fig 8: " + _mu_line(ca),
        "Fig 8: " + _poincare_line(ca),
        f"Regimes: Fig 7 {_regime(fig7)}, Fig 8 {_regime(ca)}: the same form. (The paper's 'as the amplitude A is "
        f"0' must mean Fig 7, A = 1.)",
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
        + (f"rotation number {rat[0]}/{rat[1]} + {rat[2]:.1g}: the {rat[1]} points are the 1 rad/s free oscillation "
           f"seen once per forcing period" if rat else "the points fill one closed invariant curve")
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
# report
# --------------------------------------------------------------------------

def _img(name, kind, label):
    return f"![{label}]({name}_{kind}.png)"


def _artefact_table(arts):
    names = ("reference_t=nT", "ode45_t=nT", "ode45_nearest_output", "ode45_every_output", "reference_t=n/w",
             "ode45_t=n/w")
    lines = ["| case | point set | points | distinct | recurrence period | closed curve | corr. dim | "
             "invariant spread | K (0-1) |", "|---|---|---|---|---|---|---|---|---|"]
    for case, art in arts.items():
        for n in names:
            m = art["metrics"][n]
            lines.append(f"| {case} | {n} | {m['n_points']} | {m['n_clusters']} | {m['period']} | "
                         f"{m['closed_curve']} | {_g(m['correlation_dimension'], '.2f')} | "
                         f"{_g(m.get('invariant_spread'), '.2g')} | {_g(m['k01'], '.2f')} |")
    return "\n".join(lines)


def _omega_table(main, alt, unit, other):
    lines = ["| case | reading | w [rad/s] | rotation number | max abs(mu) - 1 | lambda [1/s] | K | regime | "
             "x peak-to-peak | ode45 end error |", "|---|---|---|---|---|---|---|---|---|---|"]
    for name in alt:
        for tag, ca in ((unit, main[name]), (other, alt[name])):
            lin = ca.linear
            lines.append(
                f"| {name} | {ca.inputs()['omega_input']:g} {tag} | {ca.inputs()['omega_rad_s']:.5g} | "
                f"{lin['rotation_number']:.6g} | {lin['largest_modulus'] - 1:.1e} | {ca.lyapunov_1_s:.1e} | "
                f"{_g(ca.k01, '.2f')} | {_regime(ca)} | {ca.amplitudes()['x_ptp']:.4g} | "
                f"{100 * ca.comparison['rel_error_end']:.3g} % |")
    return "\n".join(lines)


def _artefact_findings(art, ca) -> str:
    """Numbered findings for one artefact study, phrased from its numbers."""
    m = art["metrics"]
    ref, tol = m["reference_t=nT"], m["ode45_t=nT"]
    txt = (f"ode45 took {art['ode45_steps']} steps ({art['ode45_nfev']} evaluations); its output points are "
           f"{art['mean_output_spacing_s']:.3g} s apart on average ({art['forcing_phase_per_output_rad']:.2f} rad of "
           f"forcing phase), so the output point nearest nT misses it by up to {art['max_nearest_time_error_s']:.3g} s. ")
    head = (f"the ode45 map at t = nT has {tol['n_clusters']} distinct points against {ref['n_clusters']}, invariant "
            f"spread {100 * tol['invariant_spread']:.3g} % (reference {ref['invariant_spread']:.1e}), correlation "
            f"dimension {_g(tol['correlation_dimension'], '.2f')} against {_g(ref['correlation_dimension'], '.2f')}")
    if tol["invariant_spread"] < 0.1:
        txt += (f"(1) The loose tolerance alone does not make the map fractal: {head} -- still a thin ring, the points "
                f"smeared along it by the phase drift. ")
    else:
        txt += (f"(1) The loose tolerance alone breaks the map: {head} -- nested rings between which the points jump, "
                f"from the rtol 1e-3 amplitude error (end-state error {100 * ca.comparison['rel_error_end']:.3g} %). ")
    ev, r_alt, o_alt = m["ode45_every_output"], m["reference_t=n/w"], m["ode45_t=n/w"]
    txt += (f"(2) Points not synchronous with the forcing: every ode45 output point gives correlation dimension "
            f"{_g(ev['correlation_dimension'], '.2f')}, every 1/w = {art['alt_period_s']:.3g} s gives "
            f"{_g(o_alt['correlation_dimension'], '.2f')} (ode45) and {_g(r_alt['correlation_dimension'], '.2f')} "
            f"(reference)")
    if (r_alt["correlation_dimension"] or 0) > 1.2:
        txt += (" -- a 2-D band around the loop even with the reference solution: the sampling, not the integrator, "
                f"makes it (the {ca_w(ca):.4g} rad/s ripple, forced velocity amplitude "
                f"{abs(ca.linear['periodic_orbit_y0'][1]):.3g}, seen at unrelated forcing phases).")
    else:
        txt += "."
    return txt


def _artefact_conclusion(by_unit) -> str:
    """Which mechanism can explain a 'fractal' Fig 9 under each reading of w."""
    out = []
    for tag, (art, _) in by_unit.items():
        if art is None:
            continue
        m = art["metrics"]
        if m["ode45_t=nT"]["invariant_spread"] >= 0.1:
            out.append(f"if the paper's sin(wt) had w in {tag}, ode45's tolerance alone produces a broken, "
                       "multi-ring map")
        elif (m["reference_t=n/w"]["correlation_dimension"] or 0) > 1.2:
            out.append(f"if w was in {tag}, only a Poincare sampling not synchronous with the forcing produces a "
                       "fractal-looking band")
    if not out:
        return ""
    text = "; ".join(out)
    return text[0].upper() + text[1:] + ". Either way the structure belongs to the numerics, not to eq (10)."


def render_report(main, verdicts, arts, alt, meta) -> str:
    """The study's report.md: introduction, one section per figure, the ode45 artefact, the w reading,
    the verdict on the paper's conclusion 1 and the timings."""
    unit, other = meta["omega_unit"], meta["omega_unit_alt"]
    L = _intro_lines(meta, unit)
    L += _case_lines(main, verdicts)
    L += _artefact_lines(main, arts, alt, unit, other)
    L += _omega_lines(main, alt, unit, other)
    L += _conclusion_lines(main, meta)
    L += _timing_lines(main, alt, other, meta)
    return "\n".join(L) + "\n"


def _intro_lines(meta, unit):
    """Title, how the report was made and what was integrated."""
    L = ["# The paper's reduced model, Figs 6-9: what eq (10) actually does", ""]
    L.append(f"Generated by `rotorbearing run paper-reduced{' --quick' if meta['quick'] else ''}"
             f"{'' if unit == 'rad/s' else ' --omega-unit Hz'}` (t_end = {meta['t_end_s']:g} s"
             f"{'; QUICK RUN, the paper uses 100 s' if meta['quick'] else ''}; w read in {unit} for the main cases). "
             "Paper units: m = k = K_b = 1, so x_b is dimensionless ([-]), t is in s and dx_b/dt in 1/s.")
    L += ["", "Equation (10): x'' + q_s y_j x' + x = y_j (C0 + q_s v), v = 0.83 m/s, q_s = -0.000722545 s/m, "
          "C0 = 0.409, x(0) = (0.1, 0.1). Each case is integrated twice: with the paper's integrator (scipy RK45 at "
          "MATLAB ode45's defaults: rtol 1e-3, atol 1e-6, MaxStep t_end/10) and with a DOP853 reference (rtol 1e-10, "
          "atol 1e-12). Both are drawn in every figure. The Lyapunov exponent is exact for a linear system, "
          "ln max|mu| / T from the Floquet multipliers (max Re of the eigenvalues for y_j = 1), instead of a "
          "trajectory estimate; the 0-1 test runs on the stroboscopic series of x.", ""]
    return L


def _case_lines(main, verdicts):
    """One section per figure: the paper's words, the verdict, its evidence and the plots."""
    L = []
    for name, ca in main.items():
        verdict, ev = verdicts[name]
        L.append(f"## Fig {FIG[name]}: {ca.case.description}")
        L += ["", f"> {QUOTES[name]}", "", f"**Verdict: {verdict}.**", ""]
        L += [f"- {e}" for e in ev]
        L += ["", " ".join(_img(name, k, f"Fig {FIG[name]} {k}") for k in PLOT_KINDS[:2]), "",
              " ".join(_img(name, k, f"Fig {FIG[name]} {k}") for k in PLOT_KINDS[2:]), ""]
    return L


def _artefact_lines(main, arts, alt, unit, other):
    """Where a 'fractal' Poincare map of Fig 9 can come from: the point sets compared."""
    L = []
    L += ["## The ode45 artefact: where a 'fractal' Poincare map of Fig 9 can come from", ""]
    if arts:
        L.append("A linear equation cannot produce a chaotic (fractal) Poincare map, so the question is how the paper's "
                 "figure was made. Six point sets of each sine case are compared: the correct stroboscopic map "
                 "(t = nT, T = 2 pi / w) from the reference and from ode45's dense output; the ode45 output point "
                 "nearest each nT (what picking samples from `[t, y] = ode45(...)` gives); (x, x') at every ode45 "
                 "output point (Refine 4, i.e. the trajectory drawn as dots); and sampling every 1/w s (w read as a "
                 "frequency for the sampling while the equation has sin(wt)), from both solvers. 'invariant spread' is "
                 "the relative spread of the conserved quadratic form of the exact stroboscopic map (0 when all "
                 "points are on one invariant ellipse).")
        L += ["", _artefact_table(arts), ""]
        ks = [m["k01"] for a in arts.values() for m in a["metrics"].values() if m["k01"] is not None]
        by_unit = {unit: (arts.get("fig9"), main["fig9"]), other: (arts.get(alt["fig9"].name), alt["fig9"])}
        for tag in ("rad/s", "Hz"):
            art, ca = by_unit.get(tag, (None, None))
            if art is None:
                continue
            L += [f"Findings, {ca.name} (w read in {tag}: {ca_w(ca):.4g} rad/s): " + _artefact_findings(art, ca), "",
                  f"![ode45 artefact, {ca.name}](artefact_{ca.name}.png)", ""]
        d7 = arts["fig7"]["metrics"]["ode45_every_output"]["correlation_dimension"]
        d9 = arts["fig9"]["metrics"]["ode45_every_output"]["correlation_dimension"]
        L.append(
            f"Fig 7 against Fig 9 ({unit} reading): drawn at every ode45 output point, the Fig 7 trajectory "
            f"({ca_w(main['fig7']):.4g} rad/s ripple, {ca_w(main['fig7']):.0f} ripples per 2 pi s loop) has correlation "
            f"dimension {_g(d7, '.2f')}, the Fig 9 one ({ca_w(main['fig9']):.4g} rad/s) {_g(d9, '.2f')}"
            + (", consistent with the paper calling Fig 7 'quasi-periodic' and only Fig 9 'fractal'" if d7 < 1.2 < d9
               else "")
            + f". K of the 0-1 test is at most {max(ks) if ks else float('nan'):.3f} for every set in the table: none "
              "is chaotic. " + _artefact_conclusion(by_unit)
            + " The paper's figures themselves were not available to compare. (scipy's RK45 measures the error in "
              "the RMS norm, MATLAB's ode45 in the max norm, so the step sequence is close to, not identical with, "
              "the paper's.)")
        L.append("")
    return L


def _omega_lines(main, alt, unit, other):
    """The 'rad/s vs Hz' reading of w: both readings compared."""
    L = []
    L += ["## The 'rad/s vs Hz' reading of w", "",
          f"The paper writes y_j = A sin(wt) with w = 10 and calls it '10 Hz' (and '100 Hz'). The main cases read w "
          f"in {unit}; the alternative reading ({other}) is run below.", "", _omega_table(main, alt, unit, other), ""]
    both = list(main.values())[1:] + list(alt.values())
    dmu = max(abs(ca.linear["largest_modulus"] - 1.0) for ca in both)
    lam = max(abs(ca.lyapunov_1_s) for ca in both)
    kk = [ca.k01 for ca in both if ca.k01 is not None]
    chaotic = [ca.name for ca in both if ca.regime and ca.regime.regime == "chaotic"]
    L.append(
        f"Under both readings every sine case keeps max| |mu| - 1 | <= {dmu:.1e}, an exact Lyapunov exponent "
        f"|lambda| <= {lam:.1e} 1/s" + (f", K <= {max(kk):.3f}" if kk else "") + " and bounded motion; "
        + ("no case is chaotic. " if not chaotic else f"chaotic: {chaotic}. ")
        + "What changes: with w = 2 pi x 10 and 2 pi x 100 rad/s the rotation numbers 1/(2 pi x 10) and "
          "1/(2 pi x 100) are not close to 1/10 and 1/100, so the stroboscopic sets become closed invariant "
          "curves (quasi-periodic) instead of 10- and 100-point sets; the forced ripple shrinks with 1/(w^2 - 1); and "
          "ode45's error grows with w (last column). The Hz reading makes Fig 7 literally quasi-periodic, as the "
          "paper says, but not unstable: qualitatively (stability, regularity) nothing changes.")
    L += ["", "![Poincare maps, alternative w reading](omega_unit_check.png)", ""]
    return L


def _conclusion_lines(main, meta):
    """What eq (10) says about the paper's conclusion 1."""
    L = []
    f6, f7, f8, f9 = (main[n] for n in ("fig6", "fig7", "fig8", "fig9"))
    half = {n: 0.5 * ca.amplitudes()["x_ptp"] for n, ca in main.items()}
    L += ["## What this means for the paper's conclusion 1", "", f"> {CONCLUSION_1}", ""]
    L.append(
        f"In eq (10) the lateral vibration enters only through y_j. With y_j = 1 (Fig 6) the negative slope q_s gives "
        f"negative damping and a slowly growing oscillation (Re lambda = {f6.linear['growth_rate_1_s']:.3g} 1/s, "
        f"{100 * f6.linear['growth_over_record_theory']:+.1f} % in {meta['t_end_s']:g} s) -- the classic friction-"
        f"induced instability. With y_j = A sin(wt) the normal force, and with it the negative damping, has zero "
        f"mean: det of the monodromy matrix is exactly 1 and the multipliers sit on the unit circle "
        f"(|mu| - 1 = {f7.linear['modulus_minus_one'][0]:.0e}, {f8.linear['modulus_minus_one'][0]:.0e}, "
        f"{f9.linear['modulus_minus_one'][0]:.0e}), so the oscillation neither grows nor decays. The amplitude is "
        f"not 'aggravated' in general: with the same x(0) the half peak-to-peak displacement is "
        f"{half['fig6']:.3g} (Fig 6), {half['fig7']:.3g} (Fig 7), {half['fig8']:.3g} (Fig 8), {half['fig9']:.3g} "
        f"(Fig 9); it is set by how far x(0) lies from the equilibrium or periodic orbit, and the forced part scales "
        f"with A (C0 + q_s v)/(w^2 - 1). The motion becomes two-frequency (free + forced), periodic or quasi-"
        f"periodic, never chaotic (linear equation; exact Lyapunov exponent 0; K = 0). 'Impossible to maintain a "
        f"steady state' is, if anything, reversed: the y_j = 1 case is the one that grows. A sine y_j can destabilise "
        f"eq (10) only by parametric resonance (det = 1, so |mu| > 1 needs a real pair of multipliers); the principal "
        f"tongue is at twice the natural frequency (A = 10: max|mu| = "
        f"{meta['resonance']['w2_A10']:.5f} at w = 2 rad/s, but {meta['resonance']['w2.01_A10']:.12f} already at "
        f"w = 2.01 rad/s: |mu| > 1 only for w in [{meta['resonance']['tongue_rad_s'][0]:.5f}, "
        f"{meta['resonance']['tongue_rad_s'][1]:.5f}] rad/s, a width of about |q_s A| = "
        f"{abs(f9.case.friction.q_s) * 10:.5f}; the tongues near 2/n rad/s are narrower still); the paper's w = 10 "
        f"and 100 are far from them. "
        f"Conclusion 1 is therefore "
        f"not supported by eq (10); the figures that suggest it are explained by the short record (Fig 6), the "
        f"near-rational frequency ratio (Figs 7-8) and the Poincare sampling (Fig 9). Note also that y_j = A sin(wt) "
        f"makes the normal force negative (pulling) half of the time; a mean load plus vibration, "
        f"y_j = 1 + A sin(wt), would be the physically meaningful input (not evaluated here).")
    return L


def _timing_lines(main, alt, other, meta):
    """Wall times of every case and of the whole study."""
    L = ["", "## Timings", ""]
    for name, ca in {**main, **{f"{k} ({other})": v for k, v in alt.items()}}.items():
        t = ca.timings_s
        L.append(f"- {name}: reference {t['simulate_reference_s']:.2f} s, ode45 {t['simulate_ode45_s']:.2f} s, "
                 f"analysis total {t['total_s']:.2f} s")
    L.append(f"- whole study: {meta['wall_time_s']:.1f} s")
    return L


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
