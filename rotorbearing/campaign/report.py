"""Tables and the report of the load comparison, built from the case summaries (pure text)."""

from __future__ import annotations

import csv
import io

from rotorbearing.campaign.mechanisms import compresses_range
from rotorbearing.fiv.summary import SUMMARY_COLUMNS, FIVCaseSummary

__all__ = ["SUMMARY_COLUMNS", "REALIZATION_COLUMNS", "summary_rows", "summary_csv", "fiv_speed_ranges",
           "report_markdown", "first_realization_rows"]

#: Trailing columns of summary.csv when the cases are ensembles: the case (load case x speed) a
#: row belongs to and the realization's index and seed (:mod:`rotorbearing.case.ensemble`). A
#: table of single records (written before ensembles) has none of them and still reads.
REALIZATION_COLUMNS = ("ensemble_id", "realization", "realization_seed")

#: Where the load-comparison verdict on the load's effect points for the candidate mechanisms.
MECHANISMS_POINTER = ("Which mechanisms could make the load compress the range (pressure-dependent friction, "
                      "load-stiffened staves, the housing and sensor, the drive train) is tested, hypothesis by "
                      "hypothesis, in [results/load_mechanisms/report.md](../load_mechanisms/report.md).")


def summary_rows(outcomes):
    """Flatten case summaries (CaseOutcome list) into rows with :data:`SUMMARY_COLUMNS`, one per realization.

    Each summary (a case file's dict) is read back as a
    :class:`~rotorbearing.fiv.summary.FIVCaseSummary`, whose ``to_row()`` is the row; a
    realization's case file adds :data:`REALIZATION_COLUMNS` (its case's ensemble id, its index
    and seed). Sorted by load case, speed and realization.
    """
    rows = []
    for o in outcomes:
        s = o.summary or {}
        if not s:
            rows.append({"load_case": o.case_id, "status": f"error: {str(o.error).splitlines()[0]}"})
            continue
        row = FIVCaseSummary.from_dict(s).to_row()
        draw = s.get("realization")
        if isinstance(draw, dict):
            row.update({"ensemble_id": f"{row['load_case']}_{float(row['speed_rpm']):g}rpm",
                        "realization": draw.get("index"), "realization_seed": draw.get("seed")})
        rows.append(row)
    rows.sort(key=lambda r: (str(r.get("load_case")), r.get("speed_rpm") or 0.0, r.get("realization") or 0))
    return rows


def first_realization_rows(rows):
    """The rows of each case's first realization (index 0, or the single record of a table without
    realizations): the representative record shown in the report's per-case tables."""
    return [r for r in rows if not r.get("realization")]


def _fmt(v):
    if v is None:
        return ""
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, float):
        return f"{v:.6g}"
    return str(v)


def summary_csv(rows):
    """CSV text of the rows (every column of :data:`SUMMARY_COLUMNS`, then :data:`REALIZATION_COLUMNS` when
    a row has a realization: a table of single records keeps the columns it always had)."""
    cols = SUMMARY_COLUMNS + (REALIZATION_COLUMNS if any("realization" in r for r in rows) else ())
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(cols)
    for r in rows:
        w.writerow([_fmt(r.get(c)) for c in cols])
    return buf.getvalue()


def fiv_speed_ranges(rows):
    """Load case -> sorted speeds [rpm] at which FIV is present."""
    out = {}
    for r in rows:
        out.setdefault(r["load_case"], [])
        if r.get("fiv_present"):
            out[r["load_case"]].append(r["speed_rpm"])
    return {k: sorted(v) for k, v in out.items()}


def _table(rows, cols, headers):
    lines = ["| " + " | ".join(headers) + " |", "|" + "---|" * len(headers)]
    for r in rows:
        lines.append("| " + " | ".join(_fmt(r.get(c)) if not isinstance(r.get(c), float)
                                       else f"{r[c]:.4g}" for c in cols) + " |")
    return "\n".join(lines)


def _verdict_load(ranges):
    z = set(ranges.get("zero-load", []))
    p = set(ranges.get("0.2mpa", []))
    if compresses_range(z, p):
        return "holds", f"FIV at {sorted(z)} rpm without load but only at {sorted(p)} rpm under 0.2 MPa"
    if p == z:
        return "does not hold", f"FIV appears at the same speeds with and without load ({sorted(z)} rpm)"
    if z < p:
        return "does not hold (the opposite)", (
            f"the load widens the range: FIV at {sorted(p)} rpm under 0.2 MPa but only at {sorted(z)} rpm without load")
    return "does not hold", f"the ranges differ without one containing the other: zero load {sorted(z)}, 0.2 MPa {sorted(p)}"


def _damping_note(rows):
    """Compare the linearised stave damping c + N dmu/dv of the two load cases speed by speed."""
    by = {}
    for r in rows:
        if r.get("linear_damping_n_s_m") is not None:
            by.setdefault(r["speed_rpm"], {})[r["load_case"]] = r["linear_damping_n_s_m"]
    pairs = [(n, d["zero-load"], d["0.2mpa"]) for n, d in sorted(by.items()) if {"zero-load", "0.2mpa"} <= set(d)]
    if not pairs:
        return ""
    lower = sum(1 for _, z, p in pairs if p < z)
    text = (f"The linearised stave damping c + N dmu/dv (cases table) is lower under load at {lower} of "
            f"{len(pairs)} speeds. The friction force is the normal force times mu(v), so the negative slope "
            "enters the damping multiplied by the normal force")
    if lower == len(pairs):
        return text + ": a larger load makes steady sliding less stable in this model."
    return text + "; here the load redistributes the segment forces, so the effect is mixed."


def _subcritical_note(rows):
    sub = [f"{r['load_case']} {r['speed_rpm']:g} rpm" for r in rows
           if r.get("fiv_present") and (r.get("linear_damping_n_s_m") or -1.0) > 0.0]
    if not sub:
        return ""
    return (" FIV with positive linearised damping (" + ", ".join(sub) + ") is subcritical: steady sliding is "
            "stable to small disturbances, but the start-up puts the stave on a coexisting stick-slip cycle.")


def _verdict_normal(diffs, n_same, max_rel, rows):
    """Verdict on 'normal vibration makes FIV quasi-periodic/chaotic and harder to sustain'.

    Three parts, each decided from the replays of the same stave: (i) regime -- the
    constant-force replay (c) against the recorded-force replay (a); (ii) chaos -- the
    Benettin exponent of the sine-fit replay (b) against that of (c), whose exact value is 0;
    (iii) "harder to sustain" -- the FIV verdict and the amplitude of (a) against (c).
    """
    if not diffs:
        return "Verdict: not decided (no successful replays)."
    rel_fluct = [r["segment_force_std_n"] / r["segment_force_mean_n"] for r in rows
                 if r.get("segment_force_std_n") is not None and r.get("segment_force_mean_n")]
    parts = []
    if rel_fluct:
        parts.append(f"The emergent normal-force fluctuation of the most loaded segment is "
                     f"{100 * min(rel_fluct):.3g}-{100 * max(rel_fluct):.3g} % (RMS) of its mean.")
    # (i) regime
    pairs = [(r, r.get("reduced_constant_regime"), r.get("reduced_recorded_regime")) for r in rows
             if r.get("reduced_constant_regime") and r.get("reduced_recorded_regime")]
    turned = [r for r, c, a in pairs if c == "periodic" and a in ("quasi-periodic", "chaotic")]
    regime_holds = bool(pairs) and len(turned) > len(pairs) / 2
    if pairs:
        parts.append(f"(i) Regime: with a constant normal force the stave's stick-slip is periodic in "
                     f"{sum(c == 'periodic' for _, c, _ in pairs)} of {len(pairs)} cases; the recorded, fluctuating "
                     f"force makes it quasi-periodic or irregular in {len(turned)} of them.")
    # (ii) chaos
    lam = [(r, r["benettin_sine_per_cycle"], r["benettin_constant_per_cycle"]) for r in rows
           if r.get("benettin_sine_per_cycle") is not None and r.get("benettin_constant_per_cycle") is not None]
    above = [r for r, b, c in lam if b > 2.0 * c]
    if lam:
        parts.append(
            f"(ii) Chaos: the paper's own assumption, a normal force mean + A sin(wt) fitted to the recording (b), "
            f"gives a largest Lyapunov exponent of {min(b for _, b, _ in lam):.3g}-{max(b for _, b, _ in lam):.3g} "
            f"per cycle, against {min(c for _, _, c in lam):.3g}-{max(c for _, _, c in lam):.3g} for the constant "
            "force (c), whose exact value is 0 (the resolution of a 0.2 s estimate); (b) exceeds twice (c) in "
            f"{len(above)} of {len(lam)} cases" + (": " + ", ".join(f"{r['load_case']} {r['speed_rpm']:g} rpm"
                                                           for r in above) if above else "") + ".")
    # (iii) harder to sustain
    higher = [d for d in diffs if d[2] > 0.0]
    parts.append(f"(iii) Sustaining FIV: replays with the recorded force (a) and with its mean (c) give the same FIV "
                 f"verdict in {n_same} of {len(diffs)} cases; the fluctuating force raises the stave amplitude in "
                 f"{len(higher)} of {len(diffs)} cases (by up to {100 * max_rel:.3g} %) instead of suppressing it.")
    sustain_holds = n_same < len(diffs)
    if regime_holds and not sustain_holds:
        verdict = ("Verdict: partly. The normal vibration that the model produces does make the stick-slip "
                   "quasi-periodic, as the paper says, but it neither suppresses FIV nor makes it harder to sustain"
                   + ("; chaos is not established" if len(above) <= len(lam) / 2 else "") + ".")
    elif not regime_holds and not sustain_holds:
        verdict = "Verdict: does not hold in this model."
    else:
        verdict = "Verdict: partly."
    return verdict + " " + " ".join(parts)


def report_markdown(rows, *, setup, figures, timing, preset, ensemble=None):
    """The campaign report (markdown) with a claim-by-claim verdict computed from ``rows``.

    With ``ensemble`` (the study's ensemble block: per-case statistics, detected speeds, range
    verdicts, the Fig 11 trend, the lateral premise; :mod:`rotorbearing.campaign.ensemble_report`),
    the verdict on the load is the ensembles' yes / no / undecided, and the per-case tables show each case's first
    realization (every realization is a row of ``summary.csv``).

    Parameters
    ----------
    rows : list of dict
        From :func:`summary_rows`.
    setup : list of (str, str, str)
        Parameter table: name, value, source or reasoning.
    figures : dict
        Figure key -> relative path.
    timing : dict
        Wall times of the campaign.
    preset : str
    """
    from rotorbearing.campaign.ensemble_report import (detection_rule_lines, ensemble_lines, fig11_lines,
                                                       lateral_premise_lines, table1_lines)

    ok = [r for r in first_realization_rows(rows) if r.get("status") == "success"]
    ranges = fiv_speed_ranges(ok)
    lines = _setup_and_cases_lines(ok, len(rows), setup, figures, ranges, preset, ensemble is not None)
    if ensemble is not None:
        lines += table1_lines(ensemble.get("table1"))
        lines += ensemble_lines(ensemble)
        lines += fig11_lines(ensemble["fig11"], figures["fig11_ensemble"])
        if ensemble.get("lateral_premise") is not None:
            lines += lateral_premise_lines(ensemble["lateral_premise"])
        if ensemble.get("detection_rules") is not None:
            lines += detection_rule_lines(ensemble["detection_rules"])
    lines += _reduced_lines(ok, figures)
    lines += _paper_verdict_lines(ok, ranges, None if ensemble is None else ensemble["range_verdict"])
    lines += [
        "## Timing",
        "",
        *[f"- {k}: {v}" for k, v in timing.items()],
        "",
    ]
    return "\n".join(lines)


def _normal_vibration_diffs(ok):
    """Recorded N(t) against its mean in the reduced replay, per case with both amplitudes.

    Returns ``(load, speed [rpm], amplitude ratio - 1, FIV recorded, FIV constant)`` tuples, how many
    have the same FIV verdict and the largest ``|ratio - 1|``.
    """
    diffs = []
    for r in ok:
        a_rec, a_con = r.get("reduced_recorded_amplitude_um"), r.get("reduced_constant_amplitude_um")
        if a_rec and a_con:
            diffs.append((r["load_case"], r["speed_rpm"], a_rec / a_con - 1.0,
                          r.get("reduced_recorded_fiv"), r.get("reduced_constant_fiv")))
    n_same = sum(1 for d in diffs if d[3] == d[4])
    max_rel = max((abs(d[2]) for d in diffs), default=float("nan"))
    return diffs, n_same, max_rel


def _setup_and_cases_lines(ok, n_rows, setup, figures, ranges, preset, ensembles=False):
    """Title, set-up table, FIV rule, Fig 11 and the cases' tables."""
    first = (" The per-case tables below show the first realization of each case (`realization` 0 in "
             "`summary.csv`); the ensemble statistics are in the next sections.") if ensembles else ""
    return [
        "# Load comparison: zero load against 0.2 MPa, multibody model against the reduced model",
        "",
        f"Preset `{preset}`; {len(ok)} cases shown, {n_rows} records (realizations) in `summary.csv`. Generated by "
        "`rotorbearing run load-comparison`; every number below is computed from `summary.csv` and "
        "`summary.json`." + first,
        "",
        "## Set-up",
        "",
        "| parameter | value | source or reasoning |",
        "|---|---|---|",
        *[f"| {a} | {b} | {c} |" for a, b, c in setup],
        "",
        "FIV rule: the friction-band (1.1-1.6 kHz) peak of the bearing acceleration (the sliding-direction "
        "acceleration of the stave under the most loaded segment, horizontal at the bottom of the bore) is at "
        "least 10x (20 dB) the peak of the same case run with a speed-independent friction coefficient mu(Omega R), "
        "and at least 1 m/s^2.",
        "",
        "## The paper's Fig 11 from the model",
        "",
        f"![band peak against speed]({figures['fig11']})",
        "",
        ("Speeds with FIV in the first realization: " if ensembles else "Speeds with FIV: ")
        + "; ".join(f"{k}: {v if v else 'none'}" for k, v in sorted(ranges.items())) + ".",
        "",
        "## Cases",
        "",
        _table(ok, ("load_case", "speed_rpm", "band_peak_m_s2", "band_peak_hz", "reference_band_peak_m_s2",
                    "fiv_present", "regime", "stave_amplitude_um", "stave_dominant_hz", "linear_damping_n_s_m"),
               ("load", "n [rpm]", "band peak [m/s^2]", "at [Hz]", "reference peak [m/s^2]", "FIV", "regime",
                "stave amplitude [um]", "stave dominant [Hz]", "c + N dmu/dv [N s/m]")),
        "",
        "`c + N dmu/dv` is the stave's linearised damping at the mean segment force: negative means steady "
        "sliding is unstable (negative-slope friction outweighs the stave damping)." + _subcritical_note(ok),
        "",
        "## The emergent normal motion (what the paper prescribed as A sin(wt))",
        "",
        _table(ok, ("load_case", "speed_rpm", "normal_force_mean_n", "static_stern_bearing_force_n",
                    "normal_force_std_n", "normal_force_dominant_hz", "segment_force_mean_n",
                    "segment_sine_fit_amplitude_n", "segment_sine_fit_hz", "segment_sine_fit_r2",
                    "orbit_amplitude_y_um", "orbit_amplitude_z_um"),
               ("load", "n [rpm]", "mean N [N]", "static N [N]", "N fluctuation RMS [N]", "dominant [Hz]",
                "segment mean [N]", "sine-fit A [N]", "sine-fit f [Hz]", "sine-fit r2", "orbit y [um]",
                "orbit z [um]")),
        "",
    ]


def _reduced_lines(ok, figures):
    """The comparison with the reduced model and the regimes' table."""
    return [
        "## Against the reduced model",
        "",
        f"![reduced against multibody]({figures['reduced']})",
        "",
        _table(ok, ("load_case", "speed_rpm", "stave_amplitude_um", "reduced_recorded_amplitude_um",
                    "reduced_sine_amplitude_um", "reduced_constant_amplitude_um", "fiv_present",
                    "reduced_recorded_fiv", "reduced_sine_fiv", "reduced_constant_fiv"),
               ("load", "n [rpm]", "multibody [um]", "(a) recorded N [um]", "(b) sine fit [um]",
                "(c) constant N [um]", "FIV multibody", "FIV (a)", "FIV (b)", "FIV (c)")),
        "",
        "Regimes of the stave motion (Poincare section at the upward mean crossings of the stave "
        "displacement, 0-1 test) and the largest Lyapunov exponent of the replays from their equations "
        "(Benettin, per stick-slip cycle; the constant-force replay is a 2-D autonomous system whose exponent is "
        "exactly 0, so its finite-time value is the resolution of the estimate). The labels from sampled records "
        "rest on a few hundred section points and the 0-1 test; where they say 'chaotic' but the Benettin exponent "
        "of the same replay is no larger than the constant-force value, the exponent is the better evidence:",
        "",
        _table(ok, ("load_case", "speed_rpm", "regime", "reduced_recorded_regime", "reduced_sine_regime",
                    "reduced_constant_regime", "benettin_sine_per_cycle", "benettin_constant_per_cycle"),
               ("load", "n [rpm]", "multibody", "(a) recorded N", "(b) sine fit", "(c) constant N",
                "lambda T (b)", "lambda T (c)")),
        "",
    ]


def _load_verdict_text(ranges, range_verdicts):
    """Verdict 1: from the ensembles (yes / no / undecided by both rules) or, without, from one record's sets."""
    from rotorbearing.campaign.ensemble_report import range_verdict_text

    if range_verdicts is None:
        v_load, why_load = _verdict_load(ranges)
        return f"Verdict: {v_load}. In the model, {why_load}. "
    return ("Verdict from the ensembles (yes: the 0.2 MPa set is a strict subset of the zero-load set however "
            "the undecided speeds fall; no: it is not, however they fall; undecided otherwise). "
            + range_verdict_text(range_verdicts.get("detected"), "the detection rule (what the rig measured)") + " "
            + range_verdict_text(range_verdicts.get("fiv_present"), "the stave-level presence rule") + " ")


def _paper_verdict_lines(ok, ranges, range_verdicts=None):
    """The verdicts on the paper's two conclusions and the multibody model's regimes."""
    diffs, n_same, max_rel = _normal_vibration_diffs(ok)
    regimes = {}
    for r in ok:
        regimes.setdefault(r.get("regime"), []).append(f"{r['load_case']} {r['speed_rpm']:g}")
    return [
        "## Verdicts on the paper's conclusions",
        "",
        "**1. \"The increase of load compresses the speed range where the friction-induced vibration occurs.\"**",
        _load_verdict_text(ranges, range_verdicts) + _damping_note(ok)
        + " " + MECHANISMS_POINTER,
        "",
        "**2. \"The normal vibration makes the friction-induced vibration quasi-periodic or chaotic and harder to "
        "sustain.\"**",
        _verdict_normal(diffs, n_same, max_rel, ok),
        "",
        "Regimes of the stave motion in the multibody model: "
        + "; ".join(f"{k}: {', '.join(v)}" for k, v in regimes.items()) + ".",
        "",
    ]
