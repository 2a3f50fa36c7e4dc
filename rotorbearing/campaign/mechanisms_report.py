"""The load-mechanisms study's results and report (pure: case summaries in, dicts and markdown out)."""

from __future__ import annotations

from rotorbearing.campaign.mechanisms import (
    HYPOTHESES,
    PAPER_LOW_SPEED_LIMIT_RPM,
    ensemble_range_verdict,
    judged_speeds,
    loses_low_speeds,
    speed_probabilities,
    speed_sets,
)
from rotorbearing.campaign.load_case_style import label
from rotorbearing.presets import load_cases_by_load

__all__ = ["hypothesis_result", "report_markdown", "margin_sensitivity", "RANGE_DEFINITION", "MARGINS_DB"]

#: The load cases, lightest first (``models/load_cases/``).
LOAD_CASES = load_cases_by_load()

#: The two load cases the study compares: the lightest (zero load) and the most loaded (0.2 MPa).
LIGHT, LOADED = LOAD_CASES[0], LOAD_CASES[-1]

#: Detection margins [dB] of the margin study (the rule's own margin, fixed before the study, is 10 dB).
MARGINS_DB = tuple(float(m) for m in range(3, 31))

#: The definition of "the FIV speed range" used by compresses_range (written into the report).
RANGE_DEFINITION = (
    "The *FIV speed range* of a load case is the set of campaign speeds (22, 27, 33, 43, 54, 87, 141 rpm) at "
    "which FIV is judged present: for a hypothesis with the housing (H3 and the combinations containing it) "
    "the speeds where the detection rule fires on the measured housing signal (`detected`), for the others "
    "the speeds with stave-level FIV (`fiv_present`: the stave's 1.1-1.6 kHz band peak at least 10x that of "
    "the constant-friction reference and at least 1 m/s^2). Every case is an ensemble of seeded realizations: "
    "a speed is in the set *for sure* when the Wilson 95 % interval of its probability (k of n realizations) "
    "lies wholly above 1/2, *possibly* when the interval is not wholly below 1/2; a realization that failed or "
    "could not be judged is not counted. `compresses_range` is \"yes\" when the 0.2 MPa set is a strict subset "
    "of the zero-load set however the undecided speeds fall (every possible loaded speed among the sure "
    "zero-load ones, and a sure zero-load speed not possible under load), \"no\" when it is not however they "
    "fall, \"undecided\" otherwise (rotorbearing.analysis.stats.range_verdict), at the declared detection "
    "margin. The paper's own observation is the stronger pattern `loses_low_speeds` (same three values): "
    f"compressed, with no FIV under load at or below {PAPER_LOW_SPEED_LIMIT_RPM:g} rpm while the zero-load "
    "set has some there.")


def hypothesis_result(hypothesis, summaries, overrides=None) -> dict:
    """The summary.json entry of one hypothesis from its case summaries (FIVCaseSummary list); ``overrides``
    are those its cases ran with (:func:`~rotorbearing.campaign.mechanisms.hypothesis_overrides` on the
    study's preset; default the hypothesis's own)."""
    summaries = list(summaries)
    sets = speed_sets(summaries)
    judged = judged_speeds(hypothesis, sets)
    flag = "detected" if hypothesis.uses_housing else "fiv_present"
    signals = sorted({s.detection_signal for s in summaries if s.detection_signal})
    fallback = sum(1 for s in summaries if s.detection_rule and "no housing_a_y" in s.detection_rule)
    comp = ensemble_range_verdict(summaries, flag)
    low = ensemble_range_verdict(summaries, flag, loses_low_speeds)
    probs = {lc: {f"{n:g}": {k: (None if p is None else p.to_dict()) for k, p in
                             (("fiv_present", by.get(n)), ("detected", det.get(lc, {}).get(n)))}
                  for n in by} for lc, by in speed_probabilities(summaries, "fiv_present").items()
             for det in [speed_probabilities(summaries, "detected")]}
    return {
        **sets,
        "compresses_range": "undecided" if comp is None else comp.verdict,
        "loses_low_speeds": "undecided" if low is None else low.verdict,
        "range_verdict": None if comp is None else comp.to_dict(),
        "probabilities": probs,
        "realizations": max((len(v) for v in _by_case(summaries).values()), default=0),
        "judged_by": hypothesis.judged_by,
        "judged_speeds_rpm": judged,
        "title": hypothesis.title,
        "description": hypothesis.description,
        "overrides": hypothesis.overrides_copy() if overrides is None else overrides,
        "detection_signals": signals,
        "cases_without_recorded_housing": fallback,
        "cases": len(summaries),
        "failed_cases": sum(1 for s in summaries if s.fiv_present is None),
        "margin_sensitivity": margin_sensitivity(summaries),
    }


def _by_case(summaries):
    out = {}
    for s in summaries:
        out.setdefault((s.load_case, float(s.speed_rpm)), []).append(s)
    return out


def margin_sensitivity(summaries, margins_db=MARGINS_DB) -> dict:
    """The detected ranges' verdicts if the detection margin were another value (pure, no reruns; a
    sensitivity only: the verdicts of the study are at the declared margin).

    A realization counts as detected at margin m when its recorded band prominence is >= m [dB] (a
    failed or unjudged one is not counted); the ensembles' verdicts at m are those of
    :func:`~rotorbearing.campaign.mechanisms.ensemble_range_verdict`. Returns
    ``compresses_range_at_db`` and ``loses_low_speeds_at_db``: the margins at which the verdict is
    "yes", and ``reference_detected_at_db``: margin -> how many constant-friction references (of
    every realization) the rule would fire on there.
    """
    from rotorbearing.campaign.mechanisms import compresses_range

    summaries = list(summaries)
    out = {"compresses_range_at_db": [], "loses_low_speeds_at_db": [], "reference_detected_at_db": {}}
    for m in margins_db:
        def flag(s, m=m):
            return None if s.detection_prominence_db is None else s.detection_prominence_db >= m

        for key, rule in (("compresses_range_at_db", compresses_range), ("loses_low_speeds_at_db", loses_low_speeds)):
            v = ensemble_range_verdict(summaries, flag, rule)
            if v is not None and v.verdict == "yes":
                out[key].append(float(m))
        out["reference_detected_at_db"][f"{m:g}"] = sum(
            1 for s in summaries
            if s.reference_detection_prominence_db is not None and s.reference_detection_prominence_db >= m)
    return out


def _margin_lines(results):
    """The report's section on the detection margin."""
    lines = ["## Sensitivity to the detection margin", "",
             "The rule's margin, 10 dB, was fixed before this study (`rotorbearing/analysis/detection.py`) and is "
             "not tuned here. The band prominences of the table above say what another margin would have "
             f"decided: the margins ({MARGINS_DB[0]:g}-{MARGINS_DB[-1]:g} dB, 1 dB steps) at which the two loads' "
             "*detected* sets would compress the range or show the paper's low-speed pattern, for every "
             "hypothesis (for those judged at stave level this is the stave signal through the sensor).", "",
             "| hypothesis | compresses at [dB] | paper's low-speed pattern at [dB] | references detected at 10 dB |",
             "|---|---|---|---|"]
    for name, r in results.items():
        ms = r["margin_sensitivity"]
        lines.append(f"| {name} | {_margins(ms['compresses_range_at_db'])} | "
                     f"{_margins(ms['loses_low_speeds_at_db'])} | {ms['reference_detected_at_db'].get('10', 0)} |")
    return lines + [""]


def _margins(v):
    """Compact list of margins: runs of consecutive values as ranges."""
    if not v:
        return "none"
    runs, start, prev = [], v[0], v[0]
    for m in list(v[1:]) + [None]:
        if m is not None and m == prev + 1.0:
            prev = m
            continue
        runs.append(f"{start:g}" if start == prev else f"{start:g}-{prev:g}")
        if m is not None:
            start = prev = m
    return ", ".join(runs)


def _speeds(v):
    return ", ".join(f"{x:g}" for x in v) if v else "none"


def _speeds_rpm(v):
    """``_speeds`` with its unit: "22, 27 rpm", or "none" (no unit on an empty set)."""
    return f"{_speeds(v)} rpm" if v else "none"


def _yes(v):
    """A verdict cell: "yes", "no" or "undecided" (a bool of an older file read as yes / no)."""
    v = ("yes" if v else "no") if isinstance(v, bool) else str(v)
    return "**yes**" if v == "yes" else v


def _damping_by_speed(summaries):
    """speed -> {load: c + N dmu/dv [N s/m]}."""
    out = {}
    for s in summaries:
        if s.linear_damping_n_s_m is not None:
            out.setdefault(s.speed_rpm, {})[s.load_case] = s.linear_damping_n_s_m
    return dict(sorted(out.items()))


def _linear_theory(summaries_by_hypothesis):
    h0 = summaries_by_hypothesis.get("H0", [])
    pairs = [(n, d[LIGHT], d[LOADED]) for n, d in _damping_by_speed(h0).items() if {LIGHT, LOADED} <= set(d)]
    lines = [
        "## Linear theory",
        "",
        "With a load-independent mu(v) (H0) the friction force on a stave is N mu(v_rel), and linearised about "
        "steady sliding its velocity derivative adds N dmu/dv to the stave's damping: the linear damping is "
        "c + N dmu/dv. Over 22-141 rpm the Table 1 slope dmu/dv is negative, so a larger normal force N lowers "
        "the damping at every speed, and the set of speeds where c + N dmu/dv < 0 (steady sliding unstable) "
        "under 0.2 MPa contains the zero-load one. In linear theory a load-independent mu(v) can only widen the "
        "unstable range with load, never compress it.",
    ]
    if pairs:
        lower = sum(1 for _, z, p in pairs if p < z)
        lines += ["", f"In the H0 cases c + N dmu/dv (mean force of the most loaded segment) is lower under load "
                  f"at {lower} of {len(pairs)} speeds."]
    tables = {n: _damping_by_speed(summaries_by_hypothesis.get(n, [])) for n in ("H0", "H1")}
    speeds = sorted(set(tables["H0"]) | set(tables["H1"]))
    if speeds:
        lines += ["", "c + N dmu/dv [N s/m] at the mean force of the most loaded segment (negative: steady sliding "
                  "linearly unstable):", "",
                  "| n [rpm] | " + " | ".join(f"{h} {label(lc, short=True)}" for h in ("H0", "H1") for lc in (LIGHT, LOADED))
                  + " |", "|---|---|---|---|---|"]
        for n in speeds:
            vals = [tables[h].get(n, {}).get(lc) for h in ("H0", "H1") for lc in (LIGHT, LOADED)]
            lines.append(f"| {n:g} | " + " | ".join("-" if v is None else f"{v:.4g}" for v in vals) + " |")
    h1_stable = [n for n, d in tables["H1"].items() if (d.get(LIGHT) or -1.0) > 0.0]
    lines += [
        "",
        "The other mechanisms in the same linear picture. H1 makes the slope itself depend on the pressure, "
        "dmu/dv = mu_0.2MPa'(v p_ref/p) p_ref/p, so that N dmu/dv is about p_ref l D mu_0.2MPa'(v p_ref/p): the "
        "explicit factor N cancels, and what is left is the slope at the Hersey-scaled speed, which at zero load "
        "(p below p_ref) lies further along the decaying Stribeck curve, i.e. less negative: the zero-load stave "
        "is the *more* stable one"
        + (f" (in the table, steady sliding at zero load is linearly stable at {_speeds(sorted(h1_stable))} rpm "
           "under H1, and stays unstable at every speed under 0.2 MPa)" if h1_stable else "")
        + ". If linear stability decided, H1 would narrow the *zero-load* range at its high-speed end, leaving "
        "FIV under load at more speeds than without -- the opposite of the paper. "
        "H2 raises the stave damping with the load only as c ~ sqrt(k(p)) ~ p^(beta/2) (damping ratio held), "
        "slower than N ~ p for every beta <= 1, so it cannot reverse the trend either; it also moves the "
        "stave frequency, (p/0.2 MPa)^(beta/2) x 1350 Hz: at a quarter of p_ref, half of it for beta = 1. H3 and "
        "H4 do not change the stave's linear damping at all: the housing changes what is measured, the drive "
        "train the spin the staves see. Any compression must therefore come from the nonlinear (stick-slip, "
        "subcritical) response or from the measurement.",
        "",
        "Note: the `linear_damping_n_s_m` of a case uses the stave damping at k_ref; under H2 the actual "
        "c(p) differs by (p/p_ref)^(beta/2).",
    ]
    return lines


def _reasoning(name, res, summaries):
    h = HYPOTHESES[name]
    j = res["judged_speeds_rpm"]
    z, p = set(j[LIGHT]), set(j[LOADED])
    what = "detected (measured signal)" if h.uses_housing else "stave-level FIV"
    if p == z:
        rel = f"the same speeds under both loads ({_speeds_rpm(sorted(z))})"
    elif p < z:
        rel = (f"a compressed range under load: {_speeds_rpm(sorted(p))} against {_speeds_rpm(sorted(z))} at "
               "zero load")
    elif z < p:
        rel = f"a wider range under load: {_speeds_rpm(sorted(p))} against {_speeds_rpm(sorted(z))} at zero load"
    else:
        rel = f"ranges that differ without containment: zero load {_speeds(sorted(z))}, 0.2 MPa {_speeds(sorted(p))}"
    text = (f"**{name}** ({h.title}), judged by {what} over ensembles of {res.get('realizations', 1)} "
            f"realizations (speeds present for sure): {rel}; compresses the range: {res['compresses_range']}.")
    if res["compresses_range"] == "yes":
        text += (" The paper's low-speed pattern: " + res["loses_low_speeds"] + ".")
    # stave level against detection, when they disagree
    for lc in LOAD_CASES:
        f, d = set(res[lc]["fiv_speeds_rpm"]), set(res[lc]["detected_speeds_rpm"])
        if f != d:
            text += (f" At {lc}, stave-level FIV at {_speeds_rpm(sorted(f))}, detected at {_speeds_rpm(sorted(d))}.")
    ref_det = [s for s in summaries if s.reference_detected]
    if ref_det:
        text += (f" The detection rule also fires on the constant-friction reference in {len(ref_det)} of "
                 f"{len(summaries)} realizations (see the caveat below).")
    sub = sorted({f"{s.load_case} {s.speed_rpm:g} rpm" for s in summaries
                  if s.fiv_present and s.linear_damping_n_s_m is not None and s.linear_damping_n_s_m > 0.0})
    if sub:
        text += (" Stave-level FIV although steady sliding is linearly stable (interpretation: subcritical, the "
                 "start-up reaches a coexisting stick-slip cycle): " + ", ".join(sub) + ".")
    if h.uses_housing and res["cases_without_recorded_housing"]:
        text += (f" In {res['cases_without_recorded_housing']} of {res['cases']} cases the run recorded no housing "
                 "acceleration (this build has no housing component): the stave acceleration was judged instead, "
                 "so this row is H0 physics through the sensor, not a test of the housing.")
    if res["failed_cases"]:
        text += f" {res['failed_cases']} case(s) failed or were not judged."
    return text


def _prominence_table(summaries_by_hypothesis):
    """Band prominence of the measured record [dB], run (reference) per hypothesis, load and speed."""
    speeds = sorted({s.speed_rpm for ss in summaries_by_hypothesis.values() for s in ss})
    lines = ["| hypothesis | load | " + " | ".join(f"{n:g} rpm" for n in speeds) + " |",
             "|---|---|" + "---|" * len(speeds)]

    def cell(group):
        vals = [s.detection_prominence_db for s in group or () if s.detection_prominence_db is not None]
        if not vals:
            return "-"
        refs = [s.reference_detection_prominence_db for s in group if s.reference_detection_prominence_db is not None]
        k = sum(1 for s in group if s.detected)
        mark = "**" if 2 * k > len(group) else ""
        ref = f"{sum(refs) / len(refs):.0f}" if refs else "-"
        return f"{mark}{sum(vals) / len(vals):.0f}{mark} ({ref}; {k}/{len(group)})"

    for name, ss in summaries_by_hypothesis.items():
        for lc in LOAD_CASES:
            by_n = {n: g for (c, n), g in _by_case(ss).items() if c == lc}
            lines.append(f"| {name} | {lc} | " + " | ".join(cell(by_n.get(n)) for n in speeds) + " |")
    return lines


def _ref_detected(summaries_by_hypothesis):
    """(load, speed) -> in how many hypotheses the constant-friction reference was detected."""
    out = {}
    for ss in summaries_by_hypothesis.values():
        for s in ss:
            if s.reference_detected:
                out[(s.load_case, s.speed_rpm)] = out.get((s.load_case, s.speed_rpm), 0) + 1
    return out


def report_markdown(results, summaries_by_hypothesis, *, preset, figures, onset, timing):
    """The study report.

    Parameters
    ----------
    results : dict
        Name -> :func:`hypothesis_result`.
    summaries_by_hypothesis : dict
        Name -> list of FIVCaseSummary.
    preset : str
    figures : dict
        Key -> path relative to the report.
    onset : dict
        Load case -> the onset map's fiv_onset.json content (may be empty).
    timing : dict
        Label -> text.
    """
    lines = _intro_lines(preset)
    lines += _verdict_lines(results, summaries_by_hypothesis)
    lines += _reasoning_lines(results, summaries_by_hypothesis, figures)
    lines += _linear_theory(summaries_by_hypothesis)
    lines += _onset_lines(onset, figures)
    lines += ["## Timing", "", *[f"- {k}: {v}" for k, v in timing.items()], ""]
    return "\n".join(lines)


def _campaign_ref(preset):
    """Where the preset's own load comparison says whether its model shows the paper's observation."""
    if preset in ("default", "quick"):
        return "the default model does not show this (results/load_comparison/report.md)"
    return (f"whether the model of preset `{preset}` shows it is in its load comparison "
            f"(results/load_comparison_{preset}/report.md) and, hypothesis by hypothesis, below")


def _intro_lines(preset):
    """The report's title, purpose, definitions and the verdict table's header."""
    return [
        "# Which mechanism could make the load compress the FIV speed range?",
        "",
        f"Preset `{preset}`. Generated by `rotorbearing run load-mechanisms`; every number below comes from "
        "`summary.json` and the case files in `cases/`. The paper reports that under 0.2 MPa friction-induced "
        "vibration is no longer detected at <= 43 rpm while it still is at zero load (its conclusion on the "
        f"load); {_campaign_ref(preset)}. Each hypothesis "
        f"below is a parameter-override set on the model of preset `{preset}`, run over the same 14 cases (both "
        "loads x 7 speeds) through the same FIV case function.",
        "",
        *([] if preset in ("default", "quick") else [
            f"**On preset `{preset}`** H0 is that preset's model (its parameters: models/presets/{preset}.toml), "
            "not the default's; the descriptions and the linear-theory paragraph below name the default model's "
            "values (its 1350 Hz stave, Table 1 as the law). H1 scales the preset's own law by the Hersey number, normalised as for the "
            "default; a hypothesis whose overrides the preset already sets is not run "
            "(rotorbearing.campaign.mechanisms.hypothesis_overrides; the overrides each case ran with are in the "
            "table *Hypotheses and their overrides*).", ""]),
        "## Definitions",
        "",
        RANGE_DEFINITION,
        "",
        "Two verdicts are kept for every case. *Stave level* (`fiv_present`) compares the friction-band peak of "
        "the stave under the most loaded segment with the constant-friction reference. *Detected* "
        "(`detected`) applies the experimenter's rule to a measured record: the signal passes the accelerometer "
        "and acquisition model (noise 1.5e-5 m/s^2/sqrt(Hz), 4 kHz anti-alias filter, 10 kHz sampling) and is "
        "detected when the 1.1-1.6 kHz band stands at least 10 dB above the median of its 400 Hz flanks. "
        "**For the hypotheses without the housing the measured signal is the stave's own acceleration** "
        "(there is no housing to carry a sensor); only the housing hypotheses measure `housing_a_y`.",
        "",
        "## Verdicts",
        "",
        "| hypothesis | judged by | " + " | ".join(f"{what} {label(lc, short=True)} [rpm]" for what in ("FIV", "detected")
                                                  for lc in (LIGHT, LOADED))
        + " | compresses_range | paper's low-speed pattern |",
        "|---|---|---|---|---|---|---|---|",
    ]


def _verdict_lines(results, summaries_by_hypothesis):
    """The verdict table's rows and what the verdicts say across hypotheses."""
    lines = []
    for name, r in results.items():
        lines.append(f"| {name} | {'detected' if r['judged_by'] == 'detected_speeds_rpm' else 'stave level'} | "
                     f"{_speeds(r[LIGHT]['fiv_speeds_rpm'])} | {_speeds(r[LOADED]['fiv_speeds_rpm'])} | "
                     f"{_speeds(r[LIGHT]['detected_speeds_rpm'])} | "
                     f"{_speeds(r[LOADED]['detected_speeds_rpm'])} | {_yes(r['compresses_range'])} | "
                     f"{_yes(r['loses_low_speeds'])} |")
    n_comp = [n for n, r in results.items() if r["compresses_range"] == "yes"]
    n_und = [n for n, r in results.items() if r["compresses_range"] == "undecided"]
    same = [n for n, r in results.items() if r[LIGHT]["fiv_speeds_rpm"] == r[LOADED]["fiv_speeds_rpm"]]
    every = [s for ss in summaries_by_hypothesis.values() for s in ss if s.reference_detected is not None]
    ref_hits = sum(1 for s in every if s.reference_detected)
    no_housing = [n for n, r in results.items() if HYPOTHESES[n].uses_housing and r["cases_without_recorded_housing"]]
    fragile = []
    for name, r in results.items():
        ms = r["margin_sensitivity"]
        if r["judged_by"] == "detected_speeds_rpm" and ms["compresses_range_at_db"]:
            fragile.append(f"{name} compresses at margins {_margins(ms['compresses_range_at_db'])} dB"
                           + (f" and shows the paper's low-speed pattern at {_margins(ms['loses_low_speeds_at_db'])} dB"
                              if ms["loses_low_speeds_at_db"] else ""))
    lines += ["", "The speed sets are those present *for sure* (the Wilson interval of k of n realizations wholly above "
              "1/2; summary.json also lists the possible ones and every probability); compresses_range and the "
              "low-speed pattern are yes / no / undecided from the intervals (Definitions).",
              "", (("Hypotheses that compress the range: " + ", ".join(n_comp) + ".") if n_comp else
                   "No hypothesis compresses the range for sure.")
              + (f" Undecided (the intervals allow either): {', '.join(n_und)}." if n_und else ""),
              *(["", "That is at the rule's 10 dB margin, fixed before the study. The verdicts of the hypotheses judged by "
                 "detection depend on that margin (section *Sensitivity to the detection margin*): "
                 + "; ".join(fragile) + "."] if fragile else []),
              "", f"At stave level FIV appears at the same speeds under both loads in {len(same)} of {len(results)} "
              "hypotheses" + (f" ({', '.join(same)})" if same and len(same) < len(results) else "") + ". The "
              f"detection rule fires on the constant-friction reference in {ref_hits} of {len(every)} realizations, so "
              "in this model a detected/not-detected difference says more about the spectral shape of the "
              "measured signal than about the presence of FIV (caveat below)."]
    never = {lc: sorted(set.intersection(*[
        {s.speed_rpm for s in ss if s.load_case == lc and s.detected is False}
        for ss in summaries_by_hypothesis.values()])) for lc in LOAD_CASES} \
        if summaries_by_hypothesis else {}
    if never:
        def _or_none(v):
            return f"{_speeds(v)} rpm" if v else "none"

        lines += ["", f"Speeds detected in no hypothesis: {label(LIGHT, short=True)} {_or_none(never[LIGHT])}, "
                  f"{label(LOADED, short=True)} {_or_none(never[LOADED])}. A detected set with the low-speed end missing under load is what "
                  "the paper reports; whether the load compresses the detected range is judged within each "
                  "hypothesis (the table above)" + ("." if n_comp else ", where the zero-load set misses speeds "
                                                    "of its own, so the sets do not nest.")]
    if no_housing:
        lines += ["", f"**{', '.join(no_housing)}: no housing physics in this build.** The runs recorded no "
                  "`housing_a_y` (the housing component is not part of this version), so these rows judge the "
                  "stave's acceleration through the sensor with the other mechanisms' physics; they are not yet "
                  "a test of the housing (rerun after the housing component is available)."]
    return lines


def _reasoning_lines(results, summaries_by_hypothesis, figures):
    """Reasoning per hypothesis, the detection rule's caveat, the margins, the overrides and the Fig 11 grid."""
    lines = []
    lines += ["", "## Reasoning, hypothesis by hypothesis", ""]
    for name, r in results.items():
        lines += [_reasoning(name, r, summaries_by_hypothesis.get(name, [])), ""]
    lines += [
        "Caveat on the detection rule: it measures how far the band stands out of its flanks, not how strong "
        "the vibration is. A stick-slip stave is broadband (its cycle at a few hundred Hz puts harmonics into "
        "the flanks), so its band may not stand out; a quiet stave ringing at its natural frequency in a "
        "noiseless model (the constant-friction reference, excited by the start-up and the whirl) stands out "
        "clearly although its level is tiny compared with any squeal. A rig's background vibration would "
        "bury the latter; the model has only the accelerometer noise. References detected here: "
        + (", ".join(f"{lc} {n:g} rpm ({k}x)" for (lc, n), k in sorted(_ref_detected(summaries_by_hypothesis).items()))
           or "none") + ". The numbers: band prominence of the "
        "measured record over its flanks [dB], mean over the realizations of the run and, in brackets, of its "
        "constant-friction reference, with the number of realizations detected (k/n); bold where most realizations "
        "are detected (>= 10 dB):",
        "",
        *_prominence_table(summaries_by_hypothesis),
        "",
        *_margin_lines(results),
        "## Hypotheses and their overrides",
        "",
        "| hypothesis | overrides | description |", "|---|---|---|",
    ]
    for name, r in results.items():
        lines.append(f"| {name} | `{r['overrides']}` | {r['description']} |")
    lines += ["", "## The paper's Fig 11, per hypothesis", "",
              "Band peak of the measured signal (the judged one) against speed, log scale, both loads; filled "
              "markers detected, open not detected, `+` FIV at stave level.", "",
              f"![Fig 11 per hypothesis]({figures['fig11_grid']})", ""]
    return lines


def _onset_lines(onset, figures):
    """The onset maps' section (one paragraph and figure per load case)."""
    lines = []
    lines += ["", "## Onset maps (H0): speed x stave damping ratio, both loads", ""]
    if not onset:
        lines += ["Not run (`--no-onset-maps`, or a preset other than default and quick: the maps are of the "
                  "default model).", ""]
    for lc, o in onset.items():
        if not o:
            lines += [f"{lc}: no result.", ""]
            continue
        lines += [f"**{lc}** ({o.get('cases')} cases): FIV in {o.get('fiv_present')}, the linear-stability rule "
                  f"(FIV iff c + N dmu/dv < 0) agrees in {o.get('agree_with_linear_stability')}. Critical damping "
                  "ratio zeta_crit = -N dmu/dv / (2 sqrt(k m)) by speed: "
                  + ", ".join(f"{n} rpm {z:.3g}" for n, z in o.get("critical_damping_ratio", {}).items()) + ".",
                  "", f"![onset map {lc}]({figures.get('onset_' + lc, '')})", ""]
    if len(onset) == 2 and all(onset.values()):
        zc = {lc: o["critical_damping_ratio"] for lc, o in onset.items()}
        common = [n for n in zc[LIGHT] if n in zc[LOADED]]
        higher = [n for n in common if zc[LOADED][n] > zc[LIGHT][n]]
        lines += [f"The critical damping ratio is higher under 0.2 MPa at {len(higher)} of {len(common)} speeds: "
                  "the load enlarges the unstable region of the map, as linear theory says.", ""]
    return lines
