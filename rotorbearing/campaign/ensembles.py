"""The load comparison's cases as ensembles: per-case statistics, detected speeds and the range verdict (pure).

The sweep engine returns one outcome per realization (:func:`rotorbearing.campaign.load_comparison.
campaign_records`); here they are grouped by case (load case x speed, the record's ``ensemble_id``)
and turned into what the campaign reports:

- :func:`case_entries`: per case the ensemble statistics of
  :func:`rotorbearing.case.ensemble.ensemble_summary` (detection probability with its Wilson
  interval, band peak, prominence, band amplitude and mu_b as means with Student-t intervals);
- :func:`speed_verdicts`: per load the speeds with their detection (or FIV) probability and whether
  the speed is detected (interval wholly above 1/2), not detected (wholly below) or undecided;
- :func:`load_range_verdicts`: "the load compresses the range" as ``"yes"``, ``"no"`` or
  ``"undecided"`` (:func:`rotorbearing.analysis.stats.range_verdict` with the set rule
  :func:`rotorbearing.campaign.mechanisms.compresses_range`), by the detection rule and by the
  stave-level presence rule;
- :func:`band_amplitude_trend`: the paper's Fig 11 judged as a prediction: band amplitude against
  speed per load, its decline rate toward low speed and the lowest detected speed;
- :func:`lateral_premise`: the paper's premise that the load enlarges the journal's lateral
  response (section 3.3), per speed and quantity (orbit, normal-force modulation depth) as
  ``"yes"``, ``"no"`` or ``"undecided"`` from the two loads' intervals.
- :func:`detection_rule_rates`: both declared detection rules on the campaign's own records, each
  rule's false-alarm rate on the constant-friction references (against the 5 % requirement) and its
  detection power on the realizations with stave-level FIV, per load and pooled, with Wilson
  intervals (:func:`rotorbearing.case.false_alarm.rates_from_statistics`).

No I/O: case summaries (dicts of the case files) in, dicts out.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
from scipy import stats as _sps

from rotorbearing._validation import ParameterError
from rotorbearing.analysis.detection import RULES
from rotorbearing.analysis.stats import CONFIDENCE, Proportion, interval_verdict, range_verdict
from rotorbearing.case.ensemble import ensemble_summary, mean_entry, probability_entry
from rotorbearing.case.false_alarm import MAX_FALSE_ALARM, rates_from_statistics
from rotorbearing.campaign.mechanisms import compresses_range
from rotorbearing.presets import load_cases_by_load

__all__ = ["DETECTED_THRESHOLD", "VERDICT_KEYS", "group_results", "case_entries", "speed_verdicts",
           "load_range_verdicts", "band_amplitude_trend", "decline_rate", "DECLINE_MAX_RPM", "LATERAL_KEYS",
           "normal_force_modulation_depth", "lateral_quantities", "lateral_premise", "detection_rule_rates",
           "rule_verdicts", "table1_check", "TABLE1_TOLERANCE"]

#: The bearing-level friction coefficient must lie within this of Table 1 at each speed (issue 15) [-].
TABLE1_TOLERANCE = 0.02

#: A speed counts as detected when its probability's interval lies wholly above this (majority) [-].
DETECTED_THRESHOLD = 0.5

#: The two verdicts of a case and the summary key of their ensemble probability.
VERDICT_KEYS = {"detected": "detection_probability", "fiv_present": "fiv_present_probability"}

#: The decline rate toward low speed is fitted over the campaign speeds up to this one [rpm]: the
#: paper's low-speed end of Fig 11, 22-87 rpm (141 rpm is past the friction slope's steep part).
DECLINE_MAX_RPM = 87.0

#: The lateral response of a realization (:func:`lateral_quantities`), each a mean / ci95 entry of a
#: case: the journal orbit's half peak-to-peak at mid-bearing, horizontal and vertical [m], and the
#: analysed segment's normal-force modulation depth [-] (:func:`normal_force_modulation_depth`).
LATERAL_KEYS = ("orbit_amplitude_y_m", "orbit_amplitude_z_m", "normal_force_modulation_depth")


def group_results(records, outcomes) -> dict:
    """Ensemble id -> ``{"load_case", "speed_rpm", "results", "case_ids", "planned"}`` (pure).

    ``records`` and ``outcomes`` are in the same order (as :func:`rotorbearing.sweep.run_cases`
    returns them); ``results`` are the :class:`~rotorbearing.case.CaseResult` of the realizations
    with a summary, in record order; ``planned`` counts the realizations asked for (failed
    ones included). A record without ``ensemble_id`` (written before ensembles) is its own case.
    """
    from rotorbearing.case import CaseResult

    out = {}
    for rec, o in zip(records, outcomes):
        eid = rec.get("ensemble_id", rec["case_id"])
        g = out.setdefault(eid, {"load_case": rec["load_case"], "speed_rpm": float(rec["speed_rpm"]),
                                 "results": [], "case_ids": [], "planned": 0})
        g["planned"] += 1
        if o.summary:
            g["results"].append(CaseResult.from_dict(o.summary, where=f"case {o.case_id}"))
            g["case_ids"].append(o.case_id)
    return out


def case_entries(groups) -> dict:
    """Ensemble id -> the summary.json entry of the case (pure).

    Each entry: ``load_case``, ``speed_rpm``, ``realizations`` (asked for), ``completed`` (judged),
    ``failed`` (not judged: no result, or a model run that did not complete; ``realizations`` =
    ``completed`` + ``failed``), ``realization_case_ids``, and the statistics of
    :func:`rotorbearing.case.ensemble.ensemble_summary`: ``detection_probability``,
    ``fiv_present_probability``, ``reference_detection_probability`` (``successes``, ``trials``,
    ``estimate``, ``ci95``), ``band_peak_m_s2``, ``measured_band_peak_m_s2``,
    ``detection_prominence_db``, ``detection_band_amplitude_m_s2`` and
    ``bearing_friction_coefficient`` (``mean``, ``ci95``, ``std``, ``n``); and the lateral response
    :data:`LATERAL_KEYS` (:func:`lateral_quantities`) as the same mean / ci95 entries
    (:func:`rotorbearing.case.ensemble.mean_entry`).
    """
    out = {}
    for eid, g in groups.items():
        stats = ensemble_summary(g["results"]) if g["results"] else {}
        if g["results"]:
            lateral = [lateral_quantities(r.summary) for r in g["results"]]
            stats.update({k: mean_entry([q[k] for q in lateral]) for k in LATERAL_KEYS})
        out[eid] = {"load_case": g["load_case"], "speed_rpm": g["speed_rpm"], **stats,
                    "realizations": g["planned"], "completed": stats.get("completed", 0),
                    "failed": g["planned"] - stats.get("completed", 0), "realization_case_ids": list(g["case_ids"])}
    return out


def _proportion(d):
    return None if d is None else Proportion(d["successes"], d["trials"], d["estimate"], tuple(d["ci95"]))


def _status(p, threshold):
    if p is None:
        return "not judged"
    lo, hi = p.ci95
    return "detected" if lo > threshold else ("not detected" if hi < threshold else "undecided")


def speed_verdicts(entries, verdict="detected", threshold=DETECTED_THRESHOLD, load_cases=None) -> dict:
    """Load case -> ``[{"speed_rpm", "probability", "ci95", "successes", "trials", "status"}, ...]`` by speed.

    ``status`` is ``"detected"`` when the probability's interval lies wholly above ``threshold``,
    ``"not detected"`` wholly below, ``"undecided"`` when it contains it, ``"not judged"`` when no
    realization was judged. ``verdict`` is ``"detected"`` (the detection rule on the measured
    record) or ``"fiv_present"`` (stave-level presence rule).
    """
    if verdict not in VERDICT_KEYS:
        raise ParameterError(f"verdict = {verdict!r} is not one of {list(VERDICT_KEYS)}")
    load_cases = load_cases_by_load() if load_cases is None else load_cases
    out = {lc: [] for lc in load_cases}
    for e in sorted(entries.values(), key=lambda e: e["speed_rpm"]):
        p = _proportion(e.get(VERDICT_KEYS[verdict]))
        out.setdefault(e["load_case"], []).append({
            "speed_rpm": e["speed_rpm"], "probability": None if p is None else p.estimate,
            "ci95": None if p is None else list(p.ci95), "successes": None if p is None else p.successes,
            "trials": None if p is None else p.trials, "status": _status(p, threshold)})
    return out


def load_range_verdicts(entries, light=None, loaded=None, threshold=DETECTED_THRESHOLD) -> dict:
    """``{"detected": ..., "fiv_present": ...}``: does the ``loaded`` load compress ``light``'s speed range?

    Each value is :meth:`RangeVerdict.to_dict <rotorbearing.analysis.stats.RangeVerdict.to_dict>`
    (``verdict`` "yes", "no" or "undecided", the sure and possible speed sets per load) of
    :func:`~rotorbearing.analysis.stats.range_verdict` with the strict-subset rule
    :func:`~rotorbearing.campaign.mechanisms.compresses_range`, over the speeds both loads have
    judged; None when there is no such speed. Defaults: the lightest and the most loaded load case.
    """
    lcs = load_cases_by_load()
    light, loaded = light or lcs[0], loaded or lcs[-1]
    out = {}
    for verdict, key in VERDICT_KEYS.items():
        by = {}
        for e in entries.values():
            p = _proportion(e.get(key))
            if p is not None:
                by.setdefault(e["speed_rpm"], {})[e["load_case"]] = p
        speeds = sorted(n for n, d in by.items() if {light, loaded} <= set(d))
        out[verdict] = None if not speeds else range_verdict(
            speeds, [by[n][loaded] for n in speeds], [by[n][light] for n in speeds], compresses_range,
            threshold=threshold).to_dict()
    return out


def decline_rate(speeds_rpm, amplitudes_m_s2, confidence=CONFIDENCE) -> dict | None:
    """Least-squares slope of the band level against log2 of speed [dB per doubling of speed], with its interval.

    Parameters
    ----------
    speeds_rpm, amplitudes_m_s2 : array_like
        One pair per realization and speed (every realization a point, so that the interval
        carries the spread between realizations as well as the misfit of the line).

    Returns
    -------
    dict or None
        ``{"db_per_doubling", "ci95", "points", "speeds_rpm"}``; None with fewer than two distinct
        speeds or fewer than three points. Positive: the level falls toward low speed.

    Notes
    -----
    ``L = 20 log10(A / 1 m/s^2) = a + b log2(n)``, ``b`` by ordinary least squares and its interval
    ``b -+ t_{(1+c)/2, m-2} s / sqrt(sum (x - xbar)^2)``, ``s^2`` the residual variance over the
    ``m`` points. A doubling of speed raises the level by ``b`` dB.
    """
    n = np.asarray(speeds_rpm, dtype=float)
    a = np.asarray(amplitudes_m_s2, dtype=float)
    ok = np.isfinite(n) & np.isfinite(a) & (a > 0) & (n > 0)
    n, a = n[ok], a[ok]
    if a.size < 3 or np.unique(n).size < 2:
        return None
    x, y = np.log2(n), 20.0 * np.log10(a)
    xm = x - x.mean()
    sxx = float(np.sum(xm * xm))
    b = float(np.sum(xm * (y - y.mean())) / sxx)
    resid = y - y.mean() - b * xm
    s2 = float(np.sum(resid * resid)) / (a.size - 2)
    half = float(_sps.t.ppf(0.5 + 0.5 * confidence, a.size - 2)) * math.sqrt(s2 / sxx)
    return {"db_per_doubling": b, "ci95": [b - half, b + half], "points": int(a.size),
            "speeds_rpm": sorted({float(v) for v in n})}


def band_amplitude_trend(groups, entries, max_rpm=DECLINE_MAX_RPM, threshold=DETECTED_THRESHOLD) -> dict:
    """The paper's Fig 11 as a prediction, per load case (pure).

    Returns
    -------
    dict
        Load case -> ``{"speeds_rpm", "band_amplitude_m_s2"`` (per speed: ``mean``, ``ci95`` of the
        measured band amplitude, the amplitude rule's quantity, the one Fig 11 plots),
        ``"decline_rate"`` (:func:`decline_rate` over the speeds <= ``max_rpm`` [rpm]),
        ``"lowest_detected_rpm"`` (lowest speed whose detection probability's interval lies wholly
        above ``threshold``), ``"lowest_possibly_detected_rpm"`` (lowest whose interval is not
        wholly below it)``}``; None where nothing qualifies.
    """
    out = {}
    for lc, rows in speed_verdicts(entries, "detected", threshold).items():
        es = sorted((e for e in entries.values() if e["load_case"] == lc), key=lambda e: e["speed_rpm"])
        pts = [(g["speed_rpm"], r.summary.detection_band_amplitude_m_s2) for g in groups.values()
               if g["load_case"] == lc and g["speed_rpm"] <= max_rpm for r in g["results"]]
        sure = [r["speed_rpm"] for r in rows if r["status"] == "detected"]
        poss = [r["speed_rpm"] for r in rows if r["status"] in ("detected", "undecided")]
        out[lc] = {
            "speeds_rpm": [e["speed_rpm"] for e in es],
            "band_amplitude_m_s2": [e.get("detection_band_amplitude_m_s2") for e in es],
            "decline_rate": decline_rate([p[0] for p in pts], [np.nan if p[1] is None else p[1] for p in pts]),
            "lowest_detected_rpm": min(sure) if sure else None,
            "lowest_possibly_detected_rpm": min(poss) if poss else None,
        }
    return out


def normal_force_modulation_depth(summary) -> float | None:
    """Modulation depth of the analysed segment's normal force [-]: sine-fit amplitude / sine-fit mean.

    The analysed segment is the most loaded one (``summary.normal_force_segment``, the segment over
    the analysed stave); its force over the record is fitted by ``mean + A sin(omega t + phase)``
    (:func:`rotorbearing.analysis.fiv_metrics.fit_sine`), and the depth is ``A / mean``: the
    relative size of the normal vibration the paper prescribes as ``A sin(W t)`` (section 2). None
    when the case has no fit or a mean that is not positive.

    Parameters
    ----------
    summary : FIVCaseSummary
    """
    seg = summary.normal_force_segment
    fit = None if seg is None else seg.sine_fit
    if fit is None or fit.amplitude_n is None or fit.mean_n is None or not fit.mean_n > 0.0:
        return None
    return float(abs(fit.amplitude_n)) / float(fit.mean_n)


def lateral_quantities(summary) -> dict:
    """The lateral response of one realization: :data:`LATERAL_KEYS` -> value (None where missing).

    ``orbit_amplitude_y_m`` and ``orbit_amplitude_z_m``: half peak-to-peak of the journal centre at
    mid-bearing over the record, horizontal and vertical [m]; ``normal_force_modulation_depth``
    (:func:`normal_force_modulation_depth`) [-].
    """
    return {"orbit_amplitude_y_m": summary.orbit_amplitude_y_m, "orbit_amplitude_z_m": summary.orbit_amplitude_z_m,
            "normal_force_modulation_depth": normal_force_modulation_depth(summary)}


def _combine(verdicts) -> str:
    """One verdict from several: ``"yes"`` / ``"no"`` when all are, ``"mixed"`` when both occur or a part
    is mixed (decided, but not the same everywhere), ``"undecided"`` otherwise (the undecided parts could
    still fall either way; also when there is no part)."""
    v = set(verdicts)
    if v in ({"yes"}, {"no"}):
        return v.pop()
    return "mixed" if {"yes", "no"} <= v or "mixed" in v else "undecided"


def lateral_premise(entries, light=None, loaded=None, keys=LATERAL_KEYS) -> dict:
    """The paper's premise "the load enlarges the journal's lateral response", judged per speed (pure).

    Parameters
    ----------
    entries : dict
        :func:`case_entries` (ensemble id -> case entry with the :data:`LATERAL_KEYS` mean / ci95
        entries).
    light, loaded : str or None
        Load cases compared; default the lightest and the most loaded
        (:func:`rotorbearing.presets.load_cases_by_load`: zero load and 0.2 MPa).
    keys : sequence of str
        The quantities compared (default :data:`LATERAL_KEYS`).

    Returns
    -------
    dict
        ``light``, ``loaded``, ``quantities``; ``per_speed``: per speed judged under both loads,
        ``{"speed_rpm", <key>: {"verdict", "loaded", "light", "ratio"}}`` with ``verdict`` from
        :func:`rotorbearing.analysis.stats.interval_verdict` ("yes": the loaded interval lies wholly
        above the light one, "no": wholly below, "undecided": they overlap or one has no interval),
        ``loaded`` / ``light`` the two mean / ci95 entries and ``ratio`` the ratio of their means;
        ``per_quantity``: key -> ``{"verdict", "yes_rpm", "no_rpm", "undecided_rpm"}``; ``overall``:
        ``{"verdict", "text"}``. A quantity's verdict over the speeds and the overall one over the
        quantities: "yes" or "no" when every part is, "mixed" when both occur, else "undecided".
    """
    lcs = load_cases_by_load()
    light, loaded = light or lcs[0], loaded or lcs[-1]
    by = {}
    for e in entries.values():
        by.setdefault(e["speed_rpm"], {})[e["load_case"]] = e
    per_speed = []
    for n in sorted(s for s, d in by.items() if {light, loaded} <= set(d)):
        row = {"speed_rpm": n}
        for k in keys:
            a, b = by[n][loaded].get(k), by[n][light].get(k)
            if a is None or b is None:
                continue
            row[k] = {"verdict": interval_verdict(a["ci95"], b["ci95"]), "loaded": a, "light": b,
                      "ratio": a["mean"] / b["mean"] if b["mean"] else None}
        per_speed.append(row)
    per_quantity = {}
    for k in keys:
        rows = [r for r in per_speed if k in r]
        per_quantity[k] = {"verdict": _combine(r[k]["verdict"] for r in rows),
                           **{f"{v}_rpm": [r["speed_rpm"] for r in rows if r[k]["verdict"] == v]
                              for v in ("yes", "no", "undecided")}}
    overall = _combine(q["verdict"] for q in per_quantity.values() if q["yes_rpm"] or q["no_rpm"] or
                       q["undecided_rpm"])
    text = "; ".join(f"{k}: {q['verdict']} (larger under load at {_rpm(q['yes_rpm'])}, smaller at "
                     f"{_rpm(q['no_rpm'])}, undecided at {_rpm(q['undecided_rpm'])})" for k, q in per_quantity.items())
    return {"light": light, "loaded": loaded, "quantities": list(keys), "per_speed": per_speed,
            "per_quantity": per_quantity, "overall": {"verdict": overall, "text": text}}


def _rpm(speeds) -> str:
    return ", ".join(f"{s:g}" for s in speeds) + " rpm" if speeds else "no speed"


def _rule_statistics(results):
    """(reference stats, FIV stats, fiv_present) of realizations: each record's (prominence [dB], band
    amplitude [m/s^2]); a realization without a judged record of either kind is left out of that set."""
    refs, fivs, present = [], [], []
    for r in results:
        s = r.summary
        if s.reference_detection_prominence_db is not None and s.reference_detection_band_amplitude_m_s2 is not None:
            refs.append((s.reference_detection_prominence_db, s.reference_detection_band_amplitude_m_s2))
        if s.detection_prominence_db is not None and s.detection_band_amplitude_m_s2 is not None:
            fivs.append((s.detection_prominence_db, s.detection_band_amplitude_m_s2))
            present.append(s.fiv_present)
    return refs, fivs, present


def detection_rule_rates(groups, max_false_alarm=MAX_FALSE_ALARM) -> dict | None:
    """Both declared detection rules measured on the campaign's own records (pure).

    Per load case (in :func:`rotorbearing.presets.load_cases_by_load` order) and pooled over the
    loads (``"all"``): for each rule of :data:`rotorbearing.analysis.detection.RULES` at its
    declared margin, the false-alarm rate on the constant-friction references of every realization
    (no FIV by construction), whether it meets the ``max_false_alarm`` requirement (``"yes"``,
    ``"no"``, ``"undecided"`` from the Wilson interval) and the detection power on the
    realizations with stave-level FIV present (:class:`rotorbearing.case.false_alarm.RuleRates`;
    the per-record values are kept in the pooled entry only). The rules are those the cases were
    judged with (``spec.analysis.detection``); None without any judged reference record.

    Raises
    ------
    ParameterError
        Realizations judged with different detection settings (one campaign declares one set).
    """
    results = [(g["load_case"], r) for g in groups.values() for r in g["results"]]
    settings = {r.spec.analysis.detection for _, r in results}
    if len(settings) > 1:
        raise ParameterError(f"the campaign's realizations were judged with {len(settings)} detection settings")
    refs, _, _ = _rule_statistics([r for _, r in results])
    if not refs:
        return None
    rules = settings.pop()

    def study(subset, values):
        refs, fivs, present = _rule_statistics(subset)
        if not refs:
            return None
        d = rates_from_statistics(refs, fivs, rules, fiv_present=present, max_false_alarm=max_false_alarm).to_dict()
        if not values:
            for entry in d["rules"].values():
                del entry["reference_values"], entry["fiv_values"]
        return d["rules"]

    loads = [lc for lc in load_cases_by_load() if any(lc == name for name, _ in results)]
    loads += sorted({name for name, _ in results} - set(loads))
    return {"settings": dataclasses.asdict(rules), "max_false_alarm": float(max_false_alarm),
            "all": study([r for _, r in results], True),
            "per_load": {lc: study([r for name, r in results if name == lc], False) for lc in loads},
            "verdicts": rule_verdicts(groups)}


def rule_verdicts(groups, threshold=DETECTED_THRESHOLD) -> dict:
    """Rule -> ``{"detected_speeds", "range_verdict"}``: each declared rule of
    :data:`rotorbearing.analysis.detection.RULES` as if it were the verdict rule (pure).

    Per case the probability that the rule fired (``detection_rules_fired`` of each realization,
    Wilson interval), the detected speeds per load (:func:`speed_verdicts`) and "the load compresses
    the range" (:func:`load_range_verdicts`, yes / no / undecided), from the same realizations as the
    campaign's own verdicts, which are those of its ``verdict_rule``.
    """
    out = {}
    for rule in RULES:
        entries = {}
        for eid, g in groups.items():
            flags = [None if r.summary.detection_rules_fired is None else rule in r.summary.detection_rules_fired
                     for r in g["results"]]
            entries[eid] = {"load_case": g["load_case"], "speed_rpm": g["speed_rpm"],
                            "detection_probability": probability_entry(flags)}
        out[rule] = {"detected_speeds": speed_verdicts(entries, "detected", threshold),
                     "range_verdict": load_range_verdicts(entries, threshold=threshold)["detected"]}
    return out


def table1_check(entries, table1, load_case="0.2mpa", tolerance=TABLE1_TOLERANCE) -> dict | None:
    """The run's bearing-level friction coefficient against Table 1 (the calibration target), pure.

    Parameters
    ----------
    entries : dict
        :func:`case_entries` (each with ``bearing_friction_coefficient``: ``mean``, ``ci95``).
    table1 : dict
        Table 1, speed [rpm] -> coefficient [-] (measured at 0.2 MPa).
    load_case : str
        The load case Table 1 was measured at.
    tolerance : float
        Allowed ``|mu_b - Table 1|`` [-].

    Returns
    -------
    dict or None
        ``load_case``, ``tolerance``, ``rows`` (per speed of both: ``speed_rpm``, ``table1``, ``mu_b``,
        ``mu_b_ci95``, ``residual`` = mu_b - Table 1 and ``residual_ci95``, ``within``: ``|residual|`` at most
        the tolerance), ``worst_abs_residual`` and ``all_within``; None when no case of ``load_case`` has a
        Table 1 row and a mean.
    """
    rows = []
    for e in sorted(entries.values(), key=lambda e: e["speed_rpm"]):
        mu = e.get("bearing_friction_coefficient") or {}
        target = table1.get(float(e["speed_rpm"]))
        if e["load_case"] != load_case or target is None or mu.get("mean") is None:
            continue
        r = float(mu["mean"]) - float(target)
        ci = mu.get("ci95")
        rows.append({"speed_rpm": float(e["speed_rpm"]), "table1": float(target), "mu_b": float(mu["mean"]),
                     "mu_b_ci95": ci, "residual": r,
                     "residual_ci95": None if ci is None else [float(ci[0]) - target, float(ci[1]) - target],
                     "within": abs(r) <= tolerance})
    if not rows:
        return None
    return {"load_case": load_case, "tolerance": tolerance, "rows": rows,
            "worst_abs_residual": max(abs(r["residual"]) for r in rows),
            "all_within": all(r["within"] for r in rows)}
