"""Run a pure case function over parameter records, resumably, on a chosen executor.

A *case* is a pure function ``case_fn(record: dict, case_dir: Path) -> dict`` of its
parameter record: it returns a JSON-able summary and may write raw data into
``case_dir``. The engine

- gives each record a stable id (its ``"case_id"`` entry, or a hash of the record),
- skips records whose summary ``<out>/cases/<id>.json`` already exists (resume),
- runs the rest serially, on local worker processes (default, no server) or on a
  Dask cluster (a ``LocalCluster`` when no scheduler address is given),
- saves every summary atomically the moment its case finishes,
- records a failing case with its error in ``<id>.error.json`` without stopping
  the others (a later run retries it),
- shows a tqdm progress bar with an ETA.

The same records give identical summaries on every executor because each case
is a pure function of its record (seeds, if any, belong in the record).
"""

from __future__ import annotations

import hashlib
import json
import os
import time
import traceback
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import dataclass
from pathlib import Path

from rotorbearing._validation import ParameterError, check_choice
from rotorbearing.io import load_json, save_json, to_jsonable

__all__ = ["CaseOutcome", "run_cases", "case_id_for", "EXECUTORS"]

EXECUTORS = ("serial", "processes", "dask")


@dataclass(frozen=True)
class CaseOutcome:
    """What happened to one case.

    Attributes
    ----------
    case_id : str
    status : str
        ``"done"`` (ran now), ``"cached"`` (found from an earlier run) or ``"error"``.
    summary : dict or None
        The case's summary (None on error).
    error : str or None
        The error message and traceback on error.
    wall_time_s : float
        Wall time of the case [s] (for a cached case, the time it took when it ran).
    """

    case_id: str
    status: str
    summary: dict | None
    error: str | None = None
    wall_time_s: float = 0.0

    @property
    def ok(self) -> bool:
        return self.status in ("done", "cached")


def case_id_for(record: dict) -> str:
    """Stable id of a record: its ``case_id`` entry, else a 12-hex-digit hash of its content."""
    if "case_id" in record:
        cid = str(record["case_id"])
        if not cid or any(c in cid for c in "/\\:") or cid.startswith("."):
            raise ParameterError(f"case_id = {cid!r} must be a non-empty file-name-safe string")
        return cid
    blob = json.dumps(to_jsonable(record), sort_keys=True).encode()
    return hashlib.sha1(blob).hexdigest()[:12]


def _execute(case_fn, record, case_dir):
    """Run one case, catching every exception (runs inside the worker)."""
    t0 = time.perf_counter()
    try:
        summary = case_fn(record, Path(case_dir))
        return {"summary": to_jsonable(summary), "error": None, "wall_time_s": time.perf_counter() - t0}
    except BaseException as exc:  # noqa: BLE001 - isolate any failure of one case
        if isinstance(exc, KeyboardInterrupt):
            raise
        msg = f"{type(exc).__name__}: {exc}\n{traceback.format_exc()}"
        return {"summary": None, "error": msg, "wall_time_s": time.perf_counter() - t0}


def _result_or_error(fut):
    """The worker's result, or an error record when the worker itself died (e.g. a crash in C++)."""
    try:
        return fut.result()
    except Exception as exc:  # noqa: BLE001 - BrokenProcessPool, a killed Dask worker ...
        return {"summary": None, "error": f"worker failed: {type(exc).__name__}: {exc}", "wall_time_s": 0.0}


def _progress(total, desc, enabled):
    from tqdm.auto import tqdm

    return tqdm(total=total, desc=desc, unit="case", disable=not enabled, dynamic_ncols=True)


def run_cases(
    case_fn,
    records,
    out_dir,
    *,
    executor: str = "processes",
    workers: int | None = None,
    scheduler: str | None = None,
    progress: bool = True,
    desc: str = "cases",
):
    """Run ``case_fn`` over ``records``, saving each summary atomically; resume finished ones.

    Parameters
    ----------
    case_fn : callable
        Top-level (picklable) function ``case_fn(record, case_dir) -> dict``.
    records : sequence of dict
        Parameter records (JSON-able).
    out_dir : path-like
        Campaign folder; summaries go to ``out_dir/cases/<id>.json`` and raw files to
        ``out_dir/cases/<id>/``.
    executor : {"serial", "processes", "dask"}
        Where cases run. ``"processes"`` uses local worker processes (no server).
    workers : int or None
        Number of worker processes (default: ``os.cpu_count()``), or Dask workers of a
        LocalCluster.
    scheduler : str or None
        Address of an existing Dask scheduler (``tcp://host:port``); only with ``"dask"``.
    progress : bool
        Show a progress bar with an ETA.

    Returns
    -------
    list of CaseOutcome
        In the order of ``records``.
    """
    check_choice("executor", executor, EXECUTORS)
    if scheduler is not None and executor != "dask":
        raise ParameterError(f"scheduler = {scheduler!r} is only used with executor 'dask', not {executor!r}")
    if workers is not None and (not isinstance(workers, int) or workers < 1):
        raise ParameterError(f"workers = {workers!r} must be a positive integer")
    records = list(records)
    ids = [case_id_for(r) for r in records]
    dup = sorted({i for i in ids if ids.count(i) > 1})
    if dup:
        raise ParameterError(f"duplicate case ids {dup}: every record must be distinct")

    cases_dir = Path(out_dir) / "cases"
    cases_dir.mkdir(parents=True, exist_ok=True)
    outcomes: dict[str, CaseOutcome] = {}
    todo = []
    for cid, rec in zip(ids, records):
        summary_path = cases_dir / f"{cid}.json"
        if summary_path.exists():
            saved = load_json(summary_path)
            outcomes[cid] = CaseOutcome(cid, "cached", saved["summary"], None, float(saved.get("wall_time_s", 0.0)))
        else:
            todo.append((cid, rec))

    def finish(cid, rec, res):
        if res["error"] is None:
            save_json(cases_dir / f"{cid}.json", {"case_id": cid, "record": rec, **res})
            err_path = cases_dir / f"{cid}.error.json"
            if err_path.exists():
                err_path.unlink()
            outcomes[cid] = CaseOutcome(cid, "done", res["summary"], None, res["wall_time_s"])
        else:
            save_json(cases_dir / f"{cid}.error.json", {"case_id": cid, "record": rec, **res})
            outcomes[cid] = CaseOutcome(cid, "error", None, res["error"], res["wall_time_s"])

    bar = _progress(len(records), desc, progress)
    bar.update(len(records) - len(todo))
    try:
        if executor == "serial" or not todo:
            for cid, rec in todo:
                finish(cid, rec, _execute(case_fn, rec, cases_dir / cid))
                bar.update()
        elif executor == "processes":
            n = workers or os.cpu_count() or 1
            with ProcessPoolExecutor(max_workers=min(n, len(todo))) as pool:
                futs = {pool.submit(_execute, case_fn, rec, cases_dir / cid): (cid, rec) for cid, rec in todo}
                for fut in as_completed(futs):
                    cid, rec = futs[fut]
                    finish(cid, rec, _result_or_error(fut))
                    bar.update()
        else:
            _run_dask(case_fn, todo, cases_dir, workers, scheduler, finish, bar)
    finally:
        bar.close()
    return [outcomes[cid] for cid in ids]


def _run_dask(case_fn, todo, cases_dir, workers, scheduler, finish, bar):
    try:
        from dask.distributed import Client, LocalCluster, as_completed as dask_as_completed
    except ImportError:  # pragma: no cover - depends on the environment
        raise ParameterError(
            "executor 'dask' needs dask.distributed: pip install -e '.[dask]'"
        ) from None
    cluster = None
    if scheduler is None:
        cluster = LocalCluster(
            n_workers=workers or os.cpu_count() or 1,
            threads_per_worker=1,
            processes=True,
            dashboard_address=None,
        )
        client = Client(cluster)
    else:
        client = Client(scheduler)
    try:
        futs = [client.submit(_execute, case_fn, rec, str(cases_dir / cid), pure=False) for cid, rec in todo]
        meta = {f.key: (cid, rec) for f, (cid, rec) in zip(futs, todo)}
        for fut in dask_as_completed(futs):
            cid, rec = meta[fut.key]
            finish(cid, rec, _result_or_error(fut))
            bar.update()
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
