"""Run a pure case function over parameter records, resumably, on a chosen executor.

A *case* is a pure function ``case_fn(record: dict, case_dir: Path) -> dict`` of its
parameter record: it returns a JSON-able summary and may write raw data into
``case_dir``. The engine

- gives each record a stable id (its ``"case_id"`` entry, or a hash of the record) and
  refuses duplicate ids (checked in linear time),
- holds a lock on the output folder, so that two runs never compute into one folder
  (:mod:`rotorbearing.sweep.lock`),
- reuses a finished case ``<out>/cases/<id>.json`` only when the file validates and its
  fingerprint (record + code version) equals the record's now; a damaged file or one
  computed for another record is set aside (renamed, named in a note) and the case is
  recomputed (:mod:`rotorbearing.sweep.casefile`),
- runs the rest serially, on local worker processes (default, no server) or on a
  Dask cluster (a ``LocalCluster`` when no scheduler address is given),
- saves every summary atomically the moment its case finishes,
- records a failing case with its error in ``<id>.error.json`` without stopping
  the others (a later run retries it); when a worker process dies, only the case it
  was running fails: the pool is rebuilt, the cases that were in flight with it are rerun
  one at a time, and the queue goes on,
- captures what each case prints to file descriptors 1 and 2 (Exudyn's C++ output) into
  ``cases/<id>.log`` and shows a one-line summary of the warnings at the end,
- shows a tqdm progress bar over the cases run now, with the cached ones counted apart,
- tells a failure of the machine from a failure of the model: a case or the engine meeting a
  full disk, a quota or a read-only file system (:mod:`rotorbearing.faults`) records no case
  as failed; the run stops (workers too), temporary files are removed, the finished cases
  stay, and :class:`~rotorbearing.faults.ResourceError` names the file. Before it starts, the
  estimated output (``case_fn.output_bytes(record)`` per case, default
  :data:`DEFAULT_CASE_BYTES`) is compared with the free space,
- stops on Ctrl-C (SIGINT to the process or its group) within about a second: the workers
  ignore SIGINT and are terminated by the engine, temporary files are removed, the lock is
  released, and :class:`~rotorbearing.faults.Interrupted` says what was kept and how to resume.

The same records give identical summaries on every executor because each case
is a pure function of its record (seeds, if any, belong in the record).
"""

from __future__ import annotations

import hashlib
import json
import os
import sys
import time
import traceback
from collections import Counter, deque
from contextlib import contextmanager
from concurrent.futures import ALL_COMPLETED, FIRST_COMPLETED, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass
from pathlib import Path

from rotorbearing._validation import ParameterError, check_choice
from rotorbearing.faults import Interrupted, ResourceError, check_free_space, is_resource_error, make_folder
from rotorbearing.interrupt import ignore_in_worker
from rotorbearing.io import atomic_write_text, remove_temporaries, save_json, to_jsonable
from rotorbearing.sweep.casefile import (
    CODE_VERSION,
    CaseFileError,
    fingerprint,
    read_case_file,
    record_difference,
    set_aside,
)
from rotorbearing.console import capture_console, warning_lines, warning_summary
from rotorbearing.sweep.lock import out_dir_lock
from rotorbearing.sweep.scheduler import check_scheduler_address, connect_timeout_s

__all__ = ["CaseOutcome", "run_cases", "case_id_for", "check_unique_ids", "EXECUTORS"]

EXECUTORS = ("serial", "processes", "dask")

#: At most this many notes about set-aside case files are printed one by one.
MAX_NOTES = 10

#: Output of one case [bytes] when its case function has no ``output_bytes(record)`` estimate.
DEFAULT_CASE_BYTES = 16_000

#: Fixed headroom of the free-space check [bytes] (summaries, logs, the lock).
SPACE_MARGIN_BYTES = 200_000

#: Seconds the workers get to end after SIGTERM before they are killed (a Ctrl-C stops the run
#: within about this time).
STOP_GRACE_S = 1.0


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
    console_warnings : tuple of str
        Warning lines the case printed to the console (this run only).
    """

    case_id: str
    status: str
    summary: dict | None
    error: str | None = None
    wall_time_s: float = 0.0
    console_warnings: tuple = ()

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


def check_unique_ids(ids) -> None:
    """Raise ParameterError naming the repeated ids (at most 10); linear time."""
    counts = Counter(ids)
    dup = sorted(i for i, n in counts.items() if n > 1)
    if dup:
        more = f" and {len(dup) - 10} more" if len(dup) > 10 else ""
        raise ParameterError(f"duplicate case ids {dup[:10]}{more}: every record must be distinct")


def _execute(case_fn, record, case_dir):
    """Run one case with its console captured, catching every exception (runs inside the worker)."""
    t0 = time.perf_counter()
    fault = None
    with capture_console() as console:
        try:
            summary = to_jsonable(case_fn(record, Path(case_dir)))
            error = None
        except BaseException as exc:  # noqa: BLE001 - isolate any failure of one case
            if isinstance(exc, KeyboardInterrupt):
                raise
            summary, error = None, f"{type(exc).__name__}: {exc}\n{traceback.format_exc()}"
            if is_resource_error(exc):  # the machine, not the model: no failed case
                error, fault = None, (str(exc) if isinstance(exc, ResourceError) else
                                      f"cannot write {getattr(exc, 'filename', None) or 'a file'} of case "
                                      f"{Path(case_dir).name}: {exc.strerror or exc}")
    return {"summary": summary, "error": error, "fault": fault, "wall_time_s": time.perf_counter() - t0,
            "console": console.text}


def _worker_error(exc, detail=""):
    return {"summary": None, "error": f"worker failed{detail}: {type(exc).__name__}: {exc}",
            "wall_time_s": 0.0, "console": ""}


def _progress(total, desc, enabled):
    from tqdm.auto import tqdm

    return tqdm(total=total, desc=desc, unit="case", disable=not enabled, dynamic_ncols=True)


def _note(message, bar=None):
    """A message on stderr that does not break the progress bar."""
    if bar is not None and not bar.disable:
        bar.write(message, file=sys.stderr)
    else:
        print(message, file=sys.stderr)


def _find_cached(ids, records, cases_dir, desc):
    """Split records into reusable cached outcomes and the ones to run; set bad files aside."""
    outcomes, todo, notes = {}, [], []
    for cid, rec in zip(ids, records):
        path = cases_dir / f"{cid}.json"
        fp = fingerprint(rec)
        if path.exists():
            try:
                saved = read_case_file(path, cid)
            except CaseFileError as exc:
                moved = set_aside(path, "invalid")
                notes.append(f"case file {path} {exc}; moved to {moved.name}; recomputing")
            else:
                if saved["fingerprint"] == fp:
                    outcomes[cid] = CaseOutcome(cid, "cached", saved["summary"], None, float(saved["wall_time_s"]))
                    continue
                why = record_difference(saved["record"], rec, saved_version=saved.get("code_version"))
                moved = set_aside(path, "stale")
                notes.append(f"case file {path} was computed for another record or code version ({why}); "
                             f"moved to {moved.name}; recomputing")
        todo.append((cid, rec, fp))
    for text in notes[:MAX_NOTES]:
        _note(f"{desc}: warning: {text}")
    if len(notes) > MAX_NOTES:
        _note(f"{desc}: warning: {len(notes) - MAX_NOTES} more case files set aside (see {cases_dir}/*.invalid-*, "
              "*.stale-*)")
    return outcomes, todo


def run_cases(
    case_fn, records, out_dir, *, executor: str = "processes", workers: int | None = None,
    scheduler: str | None = None, progress: bool = True, desc: str = "cases", check_space: bool = True,
    extra_output_bytes: float = 0.0,
):
    """Run ``case_fn`` over ``records``, saving each summary atomically; resume finished ones.

    Parameters
    ----------
    case_fn : callable
        Top-level (picklable) function ``case_fn(record, case_dir) -> dict``.
    records : sequence of dict
        Parameter records (JSON-able). Everything that changes a result must be in the
        record: a cached case is reused only for the same record and code version.
    out_dir : path-like
        Campaign folder; summaries go to ``out_dir/cases/<id>.json``, console output to
        ``out_dir/cases/<id>.log`` and raw files to ``out_dir/cases/<id>/``.
    executor : {"serial", "processes", "dask"}
        Where cases run. ``"processes"`` uses local worker processes (no server).
    workers : int or None
        Number of worker processes (default: ``os.cpu_count()``), or Dask workers of a LocalCluster.
    scheduler : str or None
        Address of an existing Dask scheduler (``tcp://host:port``); only with ``"dask"``.
        It is checked (format, and a connection within :func:`connect_timeout_s`) before
        anything is written.
    progress, desc : bool, str
        Show a progress bar with an ETA; the run's name in messages and the progress bar.
    check_space : bool
        Refuse to start when the estimated output of the cases to run (plus
        ``extra_output_bytes``) exceeds the free space of ``out_dir``'s file system.
    extra_output_bytes : float
        Output the caller writes besides the cases (figures, reports) [bytes].

    Returns
    -------
    list of CaseOutcome
        In the order of ``records``.

    Raises
    ------
    ParameterError
        Bad arguments, duplicate ids, an unreachable scheduler, or the output folder in
        use by another run (:class:`~rotorbearing.sweep.lock.OutDirBusy`).
    ResourceError
        Not enough free space for the estimated output, or a file that could not be written
        (disk full, quota, read-only): the run stops, finished cases are kept.
    Interrupted
        Ctrl-C: the run stops, finished cases are kept.
    """
    _check_run_arguments(executor, scheduler, workers)
    records = list(records)
    ids = [case_id_for(r) for r in records]
    check_unique_ids(ids)
    if scheduler is not None:
        check_scheduler_address(scheduler)
    with out_dir_lock(out_dir):
        cases_dir = make_folder(Path(out_dir) / "cases", what="the cases folder")
        outcomes, todo = _find_cached(ids, records, cases_dir, desc)
        if check_space and todo:
            _check_case_space(case_fn, todo, out_dir, extra_output_bytes, desc)
        n_cached = len(outcomes)
        console_warnings = {}
        bar = _progress(len(todo), f"{desc} ({n_cached} cached)" if n_cached else desc, progress and bool(todo))

        def finish(cid, rec, fp, res):
            _save_outcome(cases_dir, cid, rec, fp, res, outcomes, console_warnings)
            bar.update()

        try:
            _dispatch(case_fn, todo, cases_dir, executor, workers, scheduler, finish, bar)
        except (KeyboardInterrupt, ResourceError) as exc:
            bar.close()
            remove_temporaries(out_dir)
            raise _stopped(exc, desc, outcomes, n_cached, len(ids), cases_dir) from None
        finally:
            bar.close()
        line = warning_summary(console_warnings)
        if line:
            _note(f"{desc}: {line}")
    return [outcomes[cid] for cid in ids]


def _check_run_arguments(executor, scheduler, workers):
    """The executor, the scheduler (only with Dask) and the worker count of :func:`run_cases`."""
    check_choice("executor", executor, EXECUTORS)
    if scheduler is not None and executor != "dask":
        raise ParameterError(f"scheduler = {scheduler!r} is only used with executor 'dask', not {executor!r}")
    if workers is not None and (isinstance(workers, bool) or not isinstance(workers, int) or workers < 1):
        raise ParameterError(f"workers = {workers!r} must be a positive integer")


def _check_case_space(case_fn, todo, out_dir, extra_output_bytes, desc):
    """ResourceError if the estimated output of the cases to run does not fit on ``out_dir``'s disk."""
    estimate = getattr(case_fn, "output_bytes", None)
    need = sum(estimate(rec) if estimate else DEFAULT_CASE_BYTES for _, rec, _ in todo)
    check_free_space(out_dir, need + extra_output_bytes + SPACE_MARGIN_BYTES,
                     f"{len(todo)} case(s) of {desc}" + (" and its figures" if extra_output_bytes else ""))


def _save_outcome(cases_dir, cid, rec, fp, res, outcomes, console_warnings):
    """Write one finished case (result or error record, then its console log) and enter its outcome.

    A worker's file fault (``res["fault"]``) is raised as a ResourceError; console warnings
    go to ``console_warnings[cid]``.
    """
    if res.get("fault"):
        raise ResourceError(res["fault"])
    text = res.get("console") or ""
    warn = tuple(warning_lines(text))
    if warn:
        console_warnings[cid] = warn
    entry = {"case_id": cid, "record": rec, "fingerprint": fp, "code_version": CODE_VERSION,
             "summary": res["summary"], "error": res["error"], "wall_time_s": res["wall_time_s"]}
    if res["error"] is None:  # the result first: a log that does not fit loses no case
        save_json(cases_dir / f"{cid}.json", entry, what=f"the result of case {cid}")
        err_path = cases_dir / f"{cid}.error.json"
        if err_path.exists():
            err_path.unlink()
        outcomes[cid] = CaseOutcome(cid, "done", res["summary"], None, res["wall_time_s"], warn)
    else:
        save_json(cases_dir / f"{cid}.error.json", entry, what=f"the error record of case {cid}")
        outcomes[cid] = CaseOutcome(cid, "error", None, res["error"], res["wall_time_s"], warn)
    log_path = cases_dir / f"{cid}.log"
    if text:
        atomic_write_text(log_path, text, what=f"the console log of case {cid}")
    elif log_path.exists():
        log_path.unlink()


def _dispatch(case_fn, todo, cases_dir, executor, workers, scheduler, finish, bar):
    """Run the cases ``todo`` on the executor, calling ``finish(cid, record, fingerprint, result)`` for each."""
    if executor == "serial" or not todo:
        for cid, rec, fp in todo:
            finish(cid, rec, fp, _execute(case_fn, rec, cases_dir / cid))
    elif executor == "processes":
        _run_processes(case_fn, todo, cases_dir, workers or os.cpu_count() or 1, finish, bar)
    else:
        _run_dask(case_fn, todo, cases_dir, workers, scheduler, finish)


def _stopped(exc, desc, outcomes, n_cached, n_cases, cases_dir):
    """The Interrupted (Ctrl-C) or ResourceError to raise when a run stops early, saying what is kept."""
    n_new = sum(1 for o in outcomes.values() if o.status == "done")
    kept = (f"{n_new} case(s) finished in this run and {n_cached} from earlier runs are kept in {cases_dir}; "
            f"the other {n_cases - n_new - n_cached} run when the same command is given again (it resumes)")
    if isinstance(exc, KeyboardInterrupt):
        return Interrupted(f"{desc}: interrupted (Ctrl-C); {kept}")
    return ResourceError(f"{desc}: {exc} ({kept})", path=exc.path, errno=exc.errno)


def _new_pool(n_workers):
    return ProcessPoolExecutor(max_workers=n_workers, initializer=ignore_in_worker)


def _stop_pool(pool):
    """End a pool now: terminate its workers (SIGTERM, then SIGKILL after STOP_GRACE_S), cancel the rest."""
    procs = list((getattr(pool, "_processes", None) or {}).values())  # pid -> Process; no public accessor
    for proc in procs:
        try:
            proc.terminate()
        except (OSError, ValueError, AttributeError):  # pragma: no cover - already gone
            pass
    deadline = time.monotonic() + STOP_GRACE_S
    for proc in procs:
        proc.join(max(0.0, deadline - time.monotonic()))
        if proc.is_alive():  # pragma: no cover - a worker stuck in compiled code without signal checks
            proc.kill()
            proc.join(1.0)
    pool.shutdown(wait=True, cancel_futures=True)


@contextmanager
def _pool(n_workers):
    """A worker pool that is shut down normally, or stopped at once when the block raises."""
    pool = _new_pool(n_workers)
    try:
        yield pool
    except BaseException:
        _stop_pool(pool)
        raise
    pool.shutdown(wait=True)


def _run_processes(case_fn, todo, cases_dir, n_workers, finish, bar):
    """Local worker processes; a dead worker fails only its own case.

    At most ``n_workers`` cases are in flight, so every submitted case is running. When
    the pool breaks (a worker died), the cases that completed are kept, the pool is shut
    down, and each case that was in flight is rerun alone in a fresh one-worker pool: if
    it kills that worker too, it is the one that fails. Then a new pool takes the queue.
    The workers ignore SIGINT; a Ctrl-C (or an environment failure) in the parent stops
    them (:func:`_stop_pool`).
    """
    queue = deque(todo)
    while queue:
        suspects = []
        n_queued = len(queue)
        with _pool(min(n_workers, len(queue))) as pool:
            inflight = {}
            broken = False
            while queue or inflight:
                while queue and len(inflight) < n_workers and not broken:
                    item = queue.popleft()
                    try:
                        inflight[pool.submit(_execute, case_fn, item[1], cases_dir / item[0])] = item
                    except BrokenProcessPool:
                        queue.appendleft(item)
                        broken = True
                if not inflight:
                    break
                done, _ = wait(inflight, return_when=ALL_COMPLETED if broken else FIRST_COMPLETED)
                if not broken and any(isinstance(f.exception(), BrokenProcessPool) for f in done):
                    broken = True
                    done, _ = wait(inflight)  # every other in-flight future ends now too
                for fut in done:
                    item = inflight.pop(fut)
                    exc = fut.exception()
                    if isinstance(exc, BrokenProcessPool):
                        suspects.append(item)
                    elif exc is not None:
                        finish(*item, _worker_error(exc))
                    else:
                        finish(*item, fut.result())
                if broken and not inflight:
                    break
        if not suspects and len(queue) == n_queued:  # the pool broke before running anything: do not loop
            finish(*queue.popleft(), _worker_error(BrokenProcessPool("no worker process could run this case")))
        elif len(suspects) == 1:
            finish(*suspects[0], _worker_error(BrokenProcessPool("the worker process running this case died")))
        else:
            for item in suspects:
                bar.set_postfix_str(f"rerunning {item[0]} alone after a worker died", refresh=True)
                with _pool(1) as solo:
                    fut = solo.submit(_execute, case_fn, item[1], cases_dir / item[0])
                    exc = fut.exception()
                    if exc is None:
                        res = fut.result()
                    else:
                        res = _worker_error(exc, " (the case was rerun alone and its worker process died again)")
                finish(*item, res)
            if suspects:
                bar.set_postfix_str("")


def _run_dask(case_fn, todo, cases_dir, workers, scheduler, finish):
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
        try:
            client = Client(scheduler, timeout=connect_timeout_s())
        except (OSError, TimeoutError) as exc:
            raise ParameterError(
                f"scheduler = {scheduler!r}: no Dask scheduler answered within {connect_timeout_s():g} s "
                f"({type(exc).__name__}: {exc})"
            ) from None
    try:
        futs = [client.submit(_execute, case_fn, rec, str(cases_dir / cid), pure=False) for cid, rec, _ in todo]
        meta = {f.key: item for f, item in zip(futs, todo)}
        for fut in dask_as_completed(futs):
            item = meta[fut.key]
            try:
                res = fut.result()
            except Exception as exc:  # noqa: BLE001 - a killed Dask worker ...
                res = _worker_error(exc)
            finish(*item, res)
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
