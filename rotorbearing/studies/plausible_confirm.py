"""Time-domain confirmations of the plausible-space study: do the detected speed sets follow the linear ones?

Run with ``rotorbearing run plausible-space --confirm [--quick] [--out DIR] [--workers N]
[--executor processes|serial|dask]``. It reads the study's ``points.npz`` and ``summary.json`` in
``--out`` (written by ``rotorbearing run plausible-space``; no eigen-analysis of the space is
rerun) and, for the points of :func:`rotorbearing.stability.plausible.confirmation_rows`
(the five closest to compressing, at most one per Sobol block; inside the compressing region
when it exists):

1. the linear verdicts again at the confirmation's speeds (:func:`rotorbearing.stability.plausible.
   evaluate_chunk`, the study's basis sizes): the unstable speed sets per load (stave modes; any mode);
2. the load comparison's time-domain ensembles with the point's values applied as parameter
   overrides (:func:`rotorbearing.stability.plausible.point_overrides` -> ``overrides`` of
   :func:`rotorbearing.campaign.load_comparison.campaign_records`): both load cases, the speeds,
   the preset's ``[ensemble]`` realizations, run by :func:`rotorbearing.campaign.load_comparison.
   load_comparison_case` on the sweep engine (``<out>/confirmations/cases/``: resumable, a
   cached realization is reused only for the same record);
3. per point the declared detection rules' verdicts (:mod:`rotorbearing.campaign.ensembles`:
   detection probability per speed with its Wilson interval, the detected / undecided / not
   detected status, the range verdict yes / no / undecided), and whether they follow the linear
   prediction (:func:`set_follows`, :func:`range_follows`).

:func:`run_confirmations` returns the study's summary with new ``confirmations`` (and
``confirmation_run``); ``rotorbearing run plausible-space --confirm``
(:mod:`rotorbearing.studies.plausible_space`) rewrites ``summary.json`` and ``report.md`` with it,
atomically, under the folder's lock; nothing else in the folder changes. Sizes: :data:`CONFIRM`.
"""

from __future__ import annotations

import json
import os
import time
from pathlib import Path

import numpy as np

from rotorbearing._validation import ParameterError
from rotorbearing.stability.plausible import SPEEDS_RPM
from rotorbearing.studies.campaign_cases import unjudged

__all__ = ["CONFIRM", "load_points", "point_values", "confirmation_records", "linear_sets", "set_follows",
           "range_follows", "judge_point", "run_confirmations"]

#: The stage's sizes: the campaign preset (its ``[ensemble]`` table gives the realizations), the
#: speeds [rpm] and the number of points. ``quick``: the quick preset at the key speed 87 rpm, for tests.
CONFIRM = {
    "default": {"preset": "default", "speeds_rpm": SPEEDS_RPM, "n_points": 5},
    "quick": {"preset": "quick", "speeds_rpm": (87.0,), "n_points": 5},
}


def load_points(out):
    """The study's Sobol points and outputs and its summary from ``out`` (``points.npz``, ``summary.json``).

    Returns
    -------
    X : ndarray, shape (n, d)
        Unit-cube coordinates (``sobol_unit``).
    Y : ndarray, shape (n, len(OUTPUTS))
        Outputs (``sobol_outputs``).
    summary : dict

    Raises
    ------
    ParameterError
        A missing or unreadable file, or arrays that do not fit the space (naming the file).
    """
    from rotorbearing.stability.plausible import OUTPUTS, PLAUSIBLE_SPACE

    out = Path(out)
    npz, js = out / "points.npz", out / "summary.json"
    for f in (npz, js):
        if not f.is_file():
            raise ParameterError(f"--out {out}: no {f.name} (run `rotorbearing run plausible-space --out {out}` "
                                 "first; --confirm reads its points)")
    try:
        with np.load(npz) as z:
            X, Y = np.asarray(z["sobol_unit"], dtype=float), np.asarray(z["sobol_outputs"], dtype=float)
        summary = json.loads(js.read_text(encoding="utf-8"))
    except (OSError, KeyError, ValueError) as exc:
        raise ParameterError(f"{npz} / {js}: unreadable ({exc})") from None
    if not isinstance(summary, dict) or not {"n_elements", "n_modes"} <= set(summary.get("sizes", {})):
        raise ParameterError(f"{js}: no sizes.n_elements / sizes.n_modes (the study's basis): not the study's "
                             "summary.json")
    d = len(PLAUSIBLE_SPACE)
    if X.ndim != 2 or X.shape[1] != d or Y.shape != (len(X), len(OUTPUTS)) or len(X) % (d + 2):
        raise ParameterError(f"{npz}: sobol_unit {X.shape} and sobol_outputs {Y.shape} must be (k ({d} + 2), {d}) "
                             f"and (k ({d} + 2), {len(OUTPUTS)})")
    return X, Y, summary


def point_values(u) -> dict:
    """Parameter name -> value [its unit] of the unit-cube point ``u`` (one coordinate per parameter)."""
    from rotorbearing.stability.plausible import PLAUSIBLE_SPACE

    return {q.name: q.value(float(x)) for q, x in zip(PLAUSIBLE_SPACE, u, strict=True)}


def confirmation_records(row, u, preset, speeds_rpm, ensemble=None):
    """The campaign records of one point: every realization of both load cases at ``speeds_rpm`` [rpm].

    :func:`rotorbearing.campaign.load_comparison.campaign_records` with the point's values as its
    ``overrides`` (:func:`rotorbearing.stability.plausible.point_overrides`) and ``ensemble`` (default
    the preset's); case and ensemble ids ``row<row>_<id>`` (unique over the points in one sweep folder,
    and one run-down chain per point, load and realization).
    """
    from rotorbearing.campaign.load_comparison import campaign_ensemble, campaign_records, prefix_ids
    from rotorbearing.stability.plausible import LOAD_CASES, point_overrides

    recs = campaign_records(preset, [float(s) for s in speeds_rpm], LOAD_CASES,
                            overrides=point_overrides(point_values(u)),
                            ensemble=campaign_ensemble(preset) if ensemble is None else ensemble)
    return [prefix_ids(r, f"row{int(row)}") for r in recs]


def linear_sets(rows, X, speeds_rpm, sizes) -> dict:
    """Row -> load case -> the linear verdicts at ``speeds_rpm`` [rpm] (one chunk of
    :func:`rotorbearing.stability.plausible.evaluate_chunk` with the study's ``n_elements`` and
    ``n_modes``): ``stave_unstable_rpm``, ``any_unstable_rpm``, ``stave_onset_rpm``, ``converged``."""
    from rotorbearing.stability.plausible import LOAD_CASES, PLAUSIBLE_SPACE, evaluate_chunk, mask_speeds

    rec = {"case_id": "confirmations", "names": [q.name for q in PLAUSIBLE_SPACE],
           "rows": np.asarray(X)[list(rows)].tolist(),
           "speeds_rpm": [float(s) for s in speeds_rpm], "load_cases": list(LOAD_CASES),
           "n_elements": int(sizes["n_elements"]), "n_modes": int(sizes["n_modes"])}
    res = evaluate_chunk(rec)["results"]
    return {int(r): {lc: {"stave_unstable_rpm": mask_speeds(res[lc]["stave_mask"][k], rec["speeds_rpm"]),
                          "any_unstable_rpm": mask_speeds(res[lc]["any_mask"][k], rec["speeds_rpm"]),
                          "stave_onset_rpm": float(res[lc]["stave_onset_rpm"][k]),
                          "converged": bool(res[lc]["converged"][k])} for lc in LOAD_CASES}
            for k, r in enumerate(rows)}


def set_follows(sure, possible, linear) -> str:
    """Does a detected speed set follow the linear unstable set ``linear``?

    ``"yes"`` when the detected set is decided (``sure`` equals ``possible``) and equals
    ``linear``; ``"undecided"`` when some resolution of the undecided speeds gives ``linear``
    (``sure`` within ``linear`` within ``possible``); ``"no"`` when none does.
    """
    s, p, lin = set(sure), set(possible), set(linear)
    if not (s <= lin <= p):
        return "no"
    return "yes" if s == p else "undecided"


def range_follows(verdict, linear_compresses) -> str:
    """Does the time-domain range verdict (``"yes"``, ``"no"``, ``"undecided"`` or None) follow the linear
    one (``linear_compresses``: the 0.2 MPa unstable set a strict subset of the zero-load one)?"""
    if verdict is None:
        return "not judged"
    if verdict == "undecided":
        return "undecided"
    return "yes" if (verdict == "yes") == bool(linear_compresses) else "no"


def judge_point(records, outcomes, linear) -> dict:
    """The time-domain verdicts of one point and whether they follow ``linear`` (pure).

    Parameters
    ----------
    records, outcomes : sequence
        The point's campaign records and their sweep outcomes, in the same order.
    linear : dict
        Load case -> :func:`linear_sets` entry.

    Returns
    -------
    dict
        ``detected_speeds`` and ``fiv_speeds`` (:func:`rotorbearing.campaign.ensembles.speed_verdicts`
        per load: speed, probability, ci95, successes, trials, status), ``range_verdict``
        (:func:`~rotorbearing.campaign.ensembles.load_range_verdicts`, by the detection rule and by the
        stave-level presence rule), ``follows_linear`` (per rule: per load :func:`set_follows` of the
        stave-mode set, and ``range``: :func:`range_follows`), ``realizations`` (asked, completed, failed)
        and ``status`` (``"run"`` when every realization was judged, else ``"incomplete"``).
    """
    from rotorbearing.campaign.ensembles import case_entries, group_results, load_range_verdicts, speed_verdicts
    from rotorbearing.campaign.mechanisms import compresses_range
    from rotorbearing.stability.plausible import LOAD_CASES

    zero, loaded = LOAD_CASES
    entries = case_entries(group_results(records, outcomes))
    out = {"detected_speeds": speed_verdicts(entries, "detected", load_cases=LOAD_CASES),
           "fiv_speeds": speed_verdicts(entries, "fiv_present", load_cases=LOAD_CASES),
           "range_verdict": load_range_verdicts(entries, light=zero, loaded=loaded)}
    lin_comp = compresses_range(linear[zero]["stave_unstable_rpm"], linear[loaded]["stave_unstable_rpm"])
    follows = {}
    for rule, key in (("detected", "detected_speeds"), ("fiv_present", "fiv_speeds")):
        follows[rule] = {lc: set_follows([r["speed_rpm"] for r in rows if r["status"] == "detected"],
                                         [r["speed_rpm"] for r in rows if r["status"] in ("detected", "undecided")],
                                         linear[lc]["stave_unstable_rpm"]) for lc, rows in out[key].items()}
        rv = out["range_verdict"][rule]
        follows[rule]["range"] = range_follows(None if rv is None else rv["verdict"], lin_comp)
    failed = len(unjudged(outcomes))  # engine failures and model runs that did not complete
    judged = all(r["status"] != "not judged" for rows in out["detected_speeds"].values() for r in rows)
    out.update({"linear": linear, "linear_compresses": bool(lin_comp), "follows_linear": follows,
                "realizations": {"asked": len(records), "failed": int(failed),
                                 "completed": int(sum(e["completed"] for e in entries.values()))},
                "status": "run" if failed == 0 and judged else "incomplete"})
    return out


def run_confirmations(out, mode="default", *, executor="processes", workers=None, scheduler=None,
                      progress=True, protocol=None) -> dict:
    """Run the confirmation stage on the study folder ``out``; return the study's summary with its new
    ``confirmations`` and ``confirmation_run`` (the caller writes it: ``rotorbearing run plausible-space
    --confirm`` rewrites summary.json and report.md).

    Parameters
    ----------
    out : path-like
        The study's folder (``points.npz``, ``summary.json``); the realizations go to
        ``out/confirmations/cases/`` (``out/confirmations_quick/`` in quick mode).
    mode : {"default", "quick"}
        :data:`CONFIRM`.
    executor, workers, scheduler, progress
        As :func:`rotorbearing.sweep.run_cases`.
    protocol : {"rundown", "rest"} or None
        How the realizations are run (:attr:`~rotorbearing.case.ensemble.EnsembleSettings.protocol`);
        default the preset's, as the load comparison.

    Returns
    -------
    dict
        ``summary.json``'s content, ``confirmations`` replaced: per point its row, block, values, the
        study's onsets, and :func:`judge_point`; ``confirmation_run``: sizes, counts, timing, versions.

    Raises
    ------
    ParameterError
        Unknown ``mode``; a folder without the study's files (:func:`load_points`), before anything
        is written.
    """
    from rotorbearing._validation import check_choice
    from rotorbearing.campaign.load_comparison import campaign_ensemble
    from rotorbearing.io import versions
    from rotorbearing.stability.plausible import OUTPUTS, PLAUSIBLE_SPACE, confirmation_rows
    from rotorbearing.studies.campaign_cases import run_campaign_cases

    cfg = CONFIRM[check_choice("mode", mode, tuple(CONFIRM))]
    ensemble = campaign_ensemble(cfg["preset"], protocol=protocol)
    out = Path(out)
    X, Y, summary = load_points(out)
    d = len(PLAUSIBLE_SPACE)
    rows = [int(r) for r in confirmation_rows(Y, d, cfg["n_points"])]
    recs = {r: confirmation_records(r, X[r], cfg["preset"], cfg["speeds_rpm"], ensemble) for r in rows}
    linear = linear_sets(rows, X, cfg["speeds_rpm"], summary["sizes"])
    sweep_dir = out / ("confirmations" if mode == "default" else f"confirmations_{mode}")
    t0 = time.perf_counter()
    outcomes = run_campaign_cases([x for r in rows for x in recs[r]], sweep_dir, ensemble, executor=executor,
                                  workers=workers, scheduler=scheduler, progress=progress,
                                  desc="plausible space, confirmations")
    wall_s = time.perf_counter() - t0
    by_id = {o.case_id: o for o in outcomes}
    summary["confirmations"] = [
        {"sobol_row": r, "sobol_block": r // (d + 2), "values": point_values(X[r]),
         "onset_zero_load_rpm": float(Y[r, 0]), "onset_0.2mpa_rpm": float(Y[r, 1]),
         "compresses": bool(Y[r, OUTPUTS.index("compresses")] > 0.5),
         **judge_point(recs[r], [by_id[x["case_id"]] for x in recs[r]], linear[r])} for r in rows]
    summary["confirmation_run"] = {
        "mode": mode, "preset": cfg["preset"], "protocol": ensemble.protocol, "speeds_rpm": list(cfg["speeds_rpm"]),
        "realizations_per_case": len(outcomes) // max(1, len(rows) * 2 * len(cfg["speeds_rpm"])),
        "realizations": len(outcomes), "run_now": int(sum(o.status == "done" for o in outcomes)),
        "cached": int(sum(o.status == "cached" for o in outcomes)), "failed": len(unjudged(outcomes)),
        "wall_s": wall_s, "sum_of_realization_wall_s": float(sum(o.wall_time_s for o in outcomes)),
        "executor": executor, "workers": workers or os.cpu_count(),
        "load_average_1min": os.getloadavg()[0] if hasattr(os, "getloadavg") else None,
        "selection": "the points closest to compressing (largest zero-load minus 0.2 MPa onset; inside the "
                     "compressing set when it is not empty), at most one per Sobol block",
        "versions": versions()}
    return summary
