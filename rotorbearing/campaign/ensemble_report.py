"""The load comparison report's ensemble sections: per-case statistics, detected speeds, the range verdict, Fig 11 (pure text).

Input: the ``ensemble`` block the study builds (:mod:`rotorbearing.campaign.ensembles`):
``{"settings", "cases", "detected_speeds", "fiv_speeds", "range_verdict", "fig11", "lateral_premise",
"detection_rules"}``.
"""

from __future__ import annotations

from rotorbearing.analysis.rig_spectrum import mean_ci_text
from rotorbearing.analysis.stats import interval_verdict
from rotorbearing.campaign.ensembles import DECLINE_MAX_RPM, DETECTED_THRESHOLD
from rotorbearing.campaign.load_case_style import label

__all__ = ["ensemble_lines", "range_verdict_text", "fig11_lines", "lateral_premise_lines", "detection_rule_lines"]

#: The paper's Fig 11 observation judged here (its conclusion on the load).
PAPER_FIG11 = ("faster decline of the band amplitude toward low speed under load; under 0.2 MPa not detected at "
               "<= 43 rpm, at zero load still detected there")

#: The paper's premise judged by :func:`lateral_premise_lines` (section 2.3).
PAPER_PREMISE = ("\"when the load changes, the response amplitude of the stern shaft journal changes accordingly\" "
                 "(section 2.3), read in section 3.3 as the load enlarging the lateral response (Fig. 10(b))")

#: How the lateral quantities are shown: key -> (column label, scale to the shown unit, format).
LATERAL_COLUMNS = {"orbit_amplitude_y_m": ("orbit y [um]", 1e6, "{:.1f}"),
                   "orbit_amplitude_z_m": ("orbit z [um]", 1e6, "{:.1f}"),
                   "normal_force_modulation_depth": ("modulation depth [-]", 1.0, "{:.3f}")}


def _ci(d, fmt="{:.3g}", scale=1.0):
    if not d:
        return "-"
    if "estimate" in d:
        return f"{d['successes']}/{d['trials']} [{d['ci95'][0]:.2f}, {d['ci95'][1]:.2f}]"
    return mean_ci_text(d, fmt, scale)


def _speeds(v):
    """``"22, 27 rpm"``, or ``"none"``."""
    return ", ".join(f"{x:g}" for x in v) + " rpm" if v else "none"


def _case_table(cases):
    lines = ["| load | n [rpm] | realizations (judged) | detected k/n [95 % CI] | FIV present k/n [95 % CI] | "
             "band peak [m/s^2] | prominence [dB] | band amplitude [m/s^2] | mu_b [-] |",
             "|---|---|---|---|---|---|---|---|---|"]
    for e in sorted(cases.values(), key=lambda e: (e["load_case"], e["speed_rpm"])):
        lines.append(f"| {e['load_case']} | {e['speed_rpm']:g} | {e['realizations']} ({e['completed']}) | "
                     f"{_ci(e.get('detection_probability'))} | {_ci(e.get('fiv_present_probability'))} | "
                     f"{_ci(e.get('band_peak_m_s2'))} | {_ci(e.get('detection_prominence_db'), '{:.1f}')} | "
                     f"{_ci(e.get('detection_band_amplitude_m_s2'))} | "
                     f"{_ci(e.get('bearing_friction_coefficient'), '{:.3f}')} |")
    return lines


def range_verdict_text(rv, what) -> str:
    """One sentence: the verdict of :func:`rotorbearing.analysis.stats.range_verdict` and the sets it rests on."""
    if rv is None:
        return f"By {what}: not decided (no speed judged under both loads)."
    return (f"By {what}: **{rv['verdict']}**. Zero load: {_speeds(rv['sure_b'])} for sure, "
            f"{_speeds(rv['possible_b'])} possibly; 0.2 MPa: {_speeds(rv['sure_a'])} for sure, "
            f"{_speeds(rv['possible_a'])} possibly.")


def ensemble_lines(ensemble) -> list:
    """The report's section on the ensembles: settings, the per-case table, detected speeds per load."""
    st = ensemble["settings"]
    lines = [
        "## Every case as an ensemble",
        "",
        f"Each case is an ensemble of {st['realizations']} seeded realizations (base seed {st['base_seed']}): the "
        f"start-up ramp varied by +-{100 * st['ramp_jitter']:g} %, the record's start delayed by 0-"
        f"{1e3 * st['start_offset_max_s']:g} ms, the unbalance phase drawn in [-pi, pi) when the load case has "
        "an unbalance (`rotorbearing/case/ensemble.py`). Detection and presence as k of n with the Wilson 95 % "
        "interval, the metrics as mean [95 % Student-t interval]. A speed is *detected* when the interval of "
        f"its detection probability lies wholly above {DETECTED_THRESHOLD:g}, *not detected* when wholly below, "
        "*undecided* otherwise.",
        "",
        *_case_table(ensemble["cases"]),
        "",
    ]
    for key, what in (("detected_speeds", "detection rule"), ("fiv_speeds", "stave-level presence rule")):
        for lc, rows in ensemble[key].items():
            cells = [f"{r['speed_rpm']:g} ({r['status']}, p = {r['probability']:.2f})" if r["probability"] is not None
                     else f"{r['speed_rpm']:g} (not judged)" for r in rows]
            lines.append(f"- {what}, {label(lc)}: " + ("; ".join(cells) if cells else "no case") + ".")
    return lines + [""]


def fig11_lines(trend, figure) -> list:
    """The paper's Fig 11 judged as a prediction: amplitude against speed, decline rate, lowest detected speed."""
    lines = ["## The paper's Fig 11 judged as a prediction", "",
             f"The paper: {PAPER_FIG11}. The model's band amplitude (the amplitude rule's quantity on the "
             "measured record) against speed, ensemble mean with its 95 % interval, and the detection "
             "probability with its Wilson interval:", "", f"![Fig 11 with intervals]({figure})", "",
             "| load | decline rate toward low speed [dB per doubling of speed, 95 % CI] | fitted over [rpm] | "
             "lowest detected speed [rpm] | lowest possibly detected speed [rpm] |", "|---|---|---|---|---|"]
    for lc, t in trend.items():
        d = t["decline_rate"]
        rate = "-" if d is None else f"{d['db_per_doubling']:.2f} [{d['ci95'][0]:.2f}, {d['ci95'][1]:.2f}]"
        span = "-" if d is None else f"{min(d['speeds_rpm']):g}-{max(d['speeds_rpm']):g} ({d['points']} points)"
        low = "none" if t["lowest_detected_rpm"] is None else f"{t['lowest_detected_rpm']:g}"
        poss = "none" if t["lowest_possibly_detected_rpm"] is None else f"{t['lowest_possibly_detected_rpm']:g}"
        lines.append(f"| {label(lc)} | {rate} | {span} | {low} | {poss} |")
    lines += ["", f"The decline rate is the least-squares slope of 20 log10(band amplitude) against log2(speed) "
              f"over every realization at the speeds <= {DECLINE_MAX_RPM:g} rpm (positive: the level falls toward "
              "low speed). " + _decline_verdict(trend), ""]
    return lines


def _decline_verdict(trend) -> str:
    """Is the decline faster under load (intervals of the two slopes apart), slower, or undecided?"""
    from rotorbearing.presets import load_cases_by_load

    lcs = load_cases_by_load()
    a, b = (trend.get(lc, {}).get("decline_rate") for lc in (lcs[-1], lcs[0]))
    if a is None or b is None:
        return "Faster decline under load: not decided (too few points)."
    v = {"yes": "yes (the loaded slope's interval lies wholly above the zero-load one)",
         "no": "no, the opposite (the loaded slope's interval lies wholly below the zero-load one)",
         "undecided": "undecided (the two slopes' intervals overlap)"}[interval_verdict(a["ci95"], b["ci95"])]
    return f"Faster decline under load: {v}."


def lateral_premise_lines(premise) -> list:
    """The paper's premise that the load enlarges the lateral response, judged per speed with intervals.

    ``premise`` is :func:`rotorbearing.campaign.ensembles.lateral_premise`'s dict.
    """
    keys = [k for k in premise["quantities"] if k in LATERAL_COLUMNS]
    light, loaded = label(premise["light"]), label(premise["loaded"])
    head = "| n [rpm] | " + " | ".join(f"{LATERAL_COLUMNS[k][0]}: {light} | {loaded} | larger under load?"
                                       for k in keys) + " |"
    lines = ["## The lateral premise: does the load enlarge the journal's lateral response?", "",
             f"The paper's premise: {PAPER_PREMISE}. Judged on the ensembles: the journal orbit at mid-bearing "
             "(half peak-to-peak over the record, horizontal y and vertical z) and the modulation depth of the "
             "analysed (most loaded) segment's normal force (sine-fit amplitude / sine-fit mean), ensemble mean "
             "[95 % Student-t interval]. *yes*: the loaded interval lies wholly above the zero-load one; *no*: "
             "wholly below; *undecided*: they overlap.", "", head, "|---|" + "---|---|---|" * len(keys)]
    for row in premise["per_speed"]:
        cells = []
        for k in keys:
            _, scale, fmt = LATERAL_COLUMNS[k]
            d = row.get(k)
            cells += ["-", "-", "-"] if d is None else [_ci(d["light"], fmt, scale), _ci(d["loaded"], fmt, scale),
                                                         d["verdict"]]
        lines.append(f"| {row['speed_rpm']:g} | " + " | ".join(cells) + " |")
    lines += ["", f"Overall: **{premise['overall']['verdict']}** (yes or no when every quantity at every speed is; "
              f"mixed when both occur; undecided otherwise). Per quantity: {premise['overall']['text']}.", ""]
    return lines


def detection_rule_lines(rates) -> list:
    """Both declared detection rules on the campaign's own records: false-alarm rate against the
    requirement and detection power, per load and pooled.

    ``rates`` is :func:`rotorbearing.campaign.ensembles.detection_rule_rates`'s dict.
    """
    limit = rates["max_false_alarm"]
    lines = ["## The declared detection rules on this campaign's records", "",
             "Each rule at the margin declared in the preset before the run, applied to the measured record of "
             "every realization and of its constant-friction reference (same loads and mean friction, no negative "
             "slope: no FIV by construction). *False alarms*: firings on the references, k/n [Wilson 95 %]; the "
             f"requirement is a rate of at most {limit:.0%}: *yes* when the whole interval is at or below it, *no* "
             "when it lies wholly above, else *undecided*. *Power*: firings on the realizations with stave-level "
             "FIV present. The verdicts of the campaign are by its verdict rule "
             f"(`{rates['settings']['verdict_rule']}`).", "",
             "| rule | declared | load | false alarms | at most " + f"{limit:.0%}? | power | largest reference | "
             "smallest with FIV |", "|---|---|---|---|---|---|---|---|"]
    formats = {"prominence": "{:.1f} dB", "amplitude": "{:.3g} m/s^2"}
    pooled = rates["all"] or {}
    for rule, entry in pooled.items():
        fmt = formats.get(rule, "{:.3g}")
        rows = [("all", entry)] + [(label(lc), (per or {}).get(rule)) for lc, per in rates["per_load"].items()]
        for name, e in rows:
            if e is None:
                continue
            ref_max = fmt.format(e["reference_max"]) if name == "all" else ""
            fiv_min = fmt.format(e["fiv_min"]) if name == "all" and e["fiv_min"] is not None else ""
            lines.append(f"| {rule} | {e['description'] if name == 'all' else ''} | {name} | {_ci(e['false_alarm'])} | "
                         f"{e['meets_requirement']} | {_ci(e['power'])} | {ref_max} | {fiv_min} |")
    lines += ["", "Every threshold between a rule's largest reference value and its smallest value with FIV gives "
              "the same verdicts on these records; a window that does not open (largest reference above smallest "
              "FIV) means no margin of that rule separates them.", ""]
    verdicts = rates.get("verdicts") or {}
    if verdicts:
        loads = list(next(iter(verdicts.values()))["detected_speeds"])
        lines += ["Each rule as if it were the verdict rule (the same realizations; a speed is detected when the "
                  "Wilson interval of its probability lies wholly above 1/2):", "",
                  "| rule | " + " | ".join(f"detected {label(lc)}" for lc in loads) + " | the load compresses the range |",
                  "|---|" + "---|" * len(loads) + "---|"]
        for rule, v in verdicts.items():
            sure = [_speeds([r["speed_rpm"] for r in v["detected_speeds"][lc] if r["status"] == "detected"])
                    for lc in loads]
            rv = v["range_verdict"]
            lines.append(f"| {rule} | " + " | ".join(sure) + f" | {'-' if rv is None else rv['verdict']} |")
        lines.append("")
    return lines


def table1_lines(check) -> list:
    """The report's section on the calibration target: mu_b against Table 1 per speed (:func:`table1_check
    <rotorbearing.campaign.ensembles.table1_check>`)."""
    if not check:
        return []
    lines = [f"## Table 1 at the bearing level ({label(check['load_case'])}, the calibration target)", "",
             f"mu_b = mean friction torque / (R x mean total normal force) over the record, ensemble mean with its "
             f"95 % interval, against the rig's Table 1; allowed |mu_b - Table 1| <= {check['tolerance']:g}.", "",
             "| n [rpm] | Table 1 | mu_b [95 % CI] | mu_b - Table 1 | within |", "|---|---|---|---|---|"]
    for r in check["rows"]:
        ci = "" if r["mu_b_ci95"] is None else f" [{r['mu_b_ci95'][0]:.3f}, {r['mu_b_ci95'][1]:.3f}]"
        lines.append(f"| {r['speed_rpm']:g} | {r['table1']:.3f} | {r['mu_b']:.3f}{ci} | {r['residual']:+.3f} | "
                     f"{'yes' if r['within'] else 'no'} |")
    lines += ["", f"Worst |mu_b - Table 1| = {check['worst_abs_residual']:.3f}: "
              + ("every speed within the tolerance." if check["all_within"] else "NOT within the tolerance at every "
                 "speed (a model not calibrated to Table 1, or a calibration that fails here)."), ""]
    return lines
