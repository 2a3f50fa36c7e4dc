"""Collect the outcomes of a sweep into a table: ``summary.csv``, ``summary.json``, ``timings.json``.

The summary is a pure function of the spec and the case summaries: rows are sorted by
case id, and nothing in ``summary.csv`` / ``summary.json`` depends on the executor, the
host, timings or whether a case ran now or was found from an earlier run (cached and
freshly run cases are both ``"ok"``). Errors are reported by their first line (exception
type and message), without the traceback. Timings, executor and host go to
``timings.json``.

CSV conventions: columns ``case_id``, ``case_status`` (``ok`` / ``error``), one column per
swept parameter named ``"<name> [<unit>]"``, the result columns ``"<key> [<unit>]"`` in
the base model's order (then any other keys, sorted), and ``error``. Floats are written
with ``repr`` (shortest round-trip text), missing values as empty cells, lists as JSON.
"""

from __future__ import annotations

import csv
import io
import json
import platform

from rotorbearing.io import atomic_write_text, save_json, to_jsonable, versions

__all__ = ["summary_rows", "build_summary", "write_summary", "timings_record"]


def _cell(v):
    if v is None:
        return ""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        return repr(v)
    if isinstance(v, (list, dict)):
        return json.dumps(v)
    return str(v)


def _first_line(error):
    return None if error is None else str(error).strip().splitlines()[0]


def _result_keys(model, outcomes):
    keys = list(model.result_units)
    extra = sorted({k for o in outcomes if o.summary for k in o.summary} - set(keys))
    present = {k for o in outcomes if o.summary for k in o.summary}
    return [k for k in keys if k in present] + extra


def summary_rows(spec, outcomes):
    """Rows (dicts) of the summary table, sorted by case id, and the column names."""
    model = spec.model
    by_id = {r["case_id"]: r for r in spec.records}
    swept = spec.swept_names
    rkeys = _result_keys(model, outcomes)
    pcols = [f"{n} [{model.unit(n)}]" for n in swept]
    rcols = [f"{k} [{model.result_units.get(k, '-')}]" for k in rkeys]
    columns = ["case_id", "case_status", *pcols, *rcols, "error"]
    rows = []
    for o in sorted(outcomes, key=lambda o: o.case_id):
        rec = by_id[o.case_id]
        row = {"case_id": o.case_id, "case_status": "ok" if o.ok else "error"}
        for n, col in zip(swept, pcols):
            row[col] = rec["swept"][n]
        res = o.summary or {}
        for k, col in zip(rkeys, rcols):
            row[col] = res.get(k)
        row["error"] = _first_line(o.error)
        rows.append(row)
    return rows, columns


def build_summary(spec, outcomes) -> dict:
    """The JSON summary (no timings, no host): spec, fixed values, units and every case."""
    model = spec.model
    rows, columns = summary_rows(spec, outcomes)
    by_id = {r["case_id"]: r for r in spec.records}
    first = spec.records[0]["params"]
    fixed = {k: v for k, v in first.items() if k not in spec.swept_names}
    cases = []
    for o in sorted(outcomes, key=lambda o: o.case_id):
        cases.append({
            "case_id": o.case_id,
            "index": by_id[o.case_id]["index"],
            "status": "ok" if o.ok else "error",
            "swept": by_id[o.case_id]["swept"],
            "result": o.summary,
            "error": _first_line(o.error),
        })
    return to_jsonable({
        "name": spec.name,
        "base_model": spec.base_model,
        "description": spec.description,
        "n_cases": len(outcomes),
        "n_ok": sum(1 for o in outcomes if o.ok),
        "n_error": sum(1 for o in outcomes if not o.ok),
        "swept": spec.swept_names,
        "fixed": fixed,
        "units": {"parameters": {n: model.unit(n) for n in first},
                  "results": dict(model.result_units)},
        "columns": columns,
        "cases": cases,
    })


def timings_record(outcomes, *, executor, workers, scheduler, wall_time_s) -> dict:
    """What depends on where and when the sweep ran: per-case wall times and status, host."""
    return to_jsonable({
        "executor": executor,
        "workers": workers,
        "scheduler": scheduler,
        "wall_time_s": wall_time_s,
        "host": platform.node(),
        "versions": versions(),
        "n_ran": sum(1 for o in outcomes if o.status == "done"),
        "n_cached": sum(1 for o in outcomes if o.status == "cached"),
        "n_error": sum(1 for o in outcomes if o.status == "error"),
        "cases": {o.case_id: {"status": o.status, "wall_time_s": o.wall_time_s}
                  for o in sorted(outcomes, key=lambda o: o.case_id)},
    })


def write_summary(out_dir, spec, outcomes, *, timings: dict) -> dict:
    """Write ``summary.csv``, ``summary.json`` and ``timings.json`` into ``out_dir`` (atomically).

    Returns
    -------
    dict
        The JSON summary.
    """
    from pathlib import Path

    out = Path(out_dir)
    rows, columns = summary_rows(spec, outcomes)
    buf = io.StringIO()
    writer = csv.writer(buf, lineterminator="\n")
    writer.writerow(columns)
    for row in rows:
        writer.writerow([_cell(to_jsonable(row[c])) for c in columns])
    atomic_write_text(out / "summary.csv", buf.getvalue())
    summary = build_summary(spec, outcomes)
    save_json(out / "summary.json", summary)
    save_json(out / "timings.json", timings)
    return summary
