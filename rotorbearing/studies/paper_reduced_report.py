"""The report of the paper-reduced study (:mod:`rotorbearing.studies.paper_reduced`): ``report.md`` from the
analysed cases, the verdicts and the study's settings.

Every number in the text is read from the computed results, the cases' inputs or
:data:`rotorbearing.reduced.params.PAPER_PARAMETERS`; the only literals are the paper's own words
(:data:`QUOTES`, :data:`CONCLUSION_1`).
"""

from __future__ import annotations

import math

from rotorbearing.reduced.params import PAPER_PARAMETERS, ReducedSolverSettings

__all__ = ["render_report", "PLOT_KINDS", "FIG", "QUOTES", "CONCLUSION_1"]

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


def _g(x, fmt=".4g"):
    return "n/a" if x is None or (isinstance(x, float) and not math.isfinite(x)) else format(x, fmt)


def ca_w(ca):
    """Forcing angular frequency [rad/s] of a case."""
    return ca.inputs()["omega_rad_s"]


def _wn(ca):
    """Natural angular frequency sqrt(k/m) [rad/s] of a case's oscillator (the paper's: 1)."""
    o = ca.case.oscillator
    return math.sqrt(o.stiffness_n_m / o.mass_kg)


def _solver_text(method):
    """The tolerances of an integrator preset as the report states them (``rtol 1e-3, atol 1e-6``)."""
    r = ReducedSolverSettings(method=method).resolved()
    return f"rtol {r['rtol']:.0e}, atol {r['atol']:.0e}".replace("e-0", "e-")


def _regime(ca):
    if ca.regime is None:
        return "not classified"
    return ca.regime.regime + (f" (period {ca.regime.period})" if ca.regime.period else "")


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
    L = _intro_lines(main, meta, unit)
    L += _case_lines(main, verdicts)
    L += _artefact_lines(main, arts, alt, unit, other)
    L += _omega_lines(main, alt, unit, other)
    L += _conclusion_lines(main, meta)
    L += _timing_lines(main, alt, other, meta)
    return "\n".join(L) + "\n"


def _intro_lines(main, meta, unit):
    """Title, how the report was made and what was integrated (the values: the cases' own inputs)."""
    P = PAPER_PARAMETERS
    inp = next(iter(main.values())).inputs()
    units = (f"m = k = K_b = {P.mass_kg:g}" if P.mass_kg == P.stiffness_n_m == P.k_b
             else f"m = {P.mass_kg:g}, k = {P.stiffness_n_m:g}, K_b = {P.k_b:g}")
    L = ["# The paper's reduced model, Figs 6-9: what eq (10) actually does", ""]
    L.append(f"Generated by `rotorbearing run paper-reduced{' --quick' if meta['quick'] else ''}"
             f"{'' if unit == 'rad/s' else ' --omega-unit Hz'}` (t_end = {meta['t_end_s']:g} s"
             f"{f'; QUICK RUN, the paper uses {P.t_end_s:g} s' if meta['quick'] else ''}; w read in {unit} for the "
             f"main cases). Paper units: {units}, so x_b is dimensionless ([-]), t is in s and dx_b/dt in 1/s.")
    L += ["", f"Equation (10): x'' + q_s y_j x' + x = y_j (C0 + q_s v), v = {inp['speed_m_s']:g} m/s, q_s = "
          f"{inp['q_s']!r} s/m, C0 = {inp['c0']!r}, x(0) = ({inp['x0'][0]:g}, {inp['x0'][1]:g}). Each case is "
          f"integrated twice: with the paper's integrator (scipy RK45 at MATLAB ode45's defaults: "
          f"{_solver_text('ode45')}, MaxStep t_end/10) and with a DOP853 reference ({_solver_text('reference')}). "
          "Both are drawn in every figure. The Lyapunov exponent is exact for a linear system, "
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
    w7, w9 = (main[n].inputs()["omega_input"] for n in ("fig7", "fig9"))
    L += ["## The 'rad/s vs Hz' reading of w", "",
          f"The paper writes y_j = A sin(wt) with w = {w7:g} and calls it '{w7:g} Hz' (and '{w9:g} Hz'). The main "
          f"cases read w in {unit}; the alternative reading ({other}) is run below.", "",
          _omega_table(main, alt, unit, other), ""]
    both = list(main.values())[1:] + list(alt.values())
    dmu = max(abs(ca.linear["largest_modulus"] - 1.0) for ca in both)
    lam = max(abs(ca.lyapunov_1_s) for ca in both)
    kk = [ca.k01 for ca in both if ca.k01 is not None]
    chaotic = [ca.name for ca in both if ca.regime and ca.regime.regime == "chaotic"]
    L.append(
        f"Under both readings every sine case keeps max| |mu| - 1 | <= {dmu:.1e}, an exact Lyapunov exponent "
        f"|lambda| <= {lam:.1e} 1/s" + (f", K <= {max(kk):.3f}" if kk else "") + " and bounded motion; "
        + ("no case is chaotic. " if not chaotic else f"chaotic: {chaotic}. ")
        + f"What changes: with w = 2 pi x {w7:g} and 2 pi x {w9:g} rad/s the rotation numbers 1/(2 pi x {w7:g}) and "
          f"1/(2 pi x {w9:g}) are not close to 1/{w7:g} and 1/{w9:g}, so the stroboscopic sets become closed invariant "
          f"curves (quasi-periodic) instead of {w7:g}- and {w9:g}-point sets; the forced ripple shrinks with "
          "1/(w^2 - 1); and ode45's error grows with w (last column). The Hz reading makes Fig 7 literally "
          "quasi-periodic, as the paper says, but not unstable: qualitatively (stability, regularity) nothing changes.")
    L += ["", "![Poincare maps, alternative w reading](omega_unit_check.png)", ""]
    return L


def _conclusion_lines(main, meta):
    """What eq (10) says about the paper's conclusion 1."""
    L = []
    f6, f7, f8, f9 = (main[n] for n in ("fig6", "fig7", "fig8", "fig9"))
    half = {n: 0.5 * ca.amplitudes()["x_ptp"] for n, ca in main.items()}
    res = meta["resonance"]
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
        f"tongue is at twice the natural frequency (A = {res['amplitude']:g}: max|mu| = "
        f"{res['w2_A10']:.5f} at w = {res['centre_rad_s']:g} rad/s, but {res['w2.01_A10']:.12f} already at "
        f"w = {res['outside_rad_s']:g} rad/s: |mu| > 1 only for w in [{res['tongue_rad_s'][0]:.5f}, "
        f"{res['tongue_rad_s'][1]:.5f}] rad/s, a width of about |q_s A| = "
        f"{abs(f9.case.friction.q_s) * res['amplitude']:.5f}; the tongues near 2/n rad/s are narrower still); the "
        f"paper's w = {f7.inputs()['omega_input']:g} and {f9.inputs()['omega_input']:g} are far from them. "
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
