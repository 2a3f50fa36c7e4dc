"""``rotorbearing sweep SPEC.toml``: run a parameter sweep of a base model.

``rotorbearing sweep SPEC.toml [--executor serial|processes|dask] [--scheduler ADDR]
[--workers N] [--out DIR] [--no-progress] [--dry-run]``

The spec (:mod:`rotorbearing.sweep.spec`, ``docs/sweeps.md``) is validated completely --
every record -- before anything runs or is written; a bad spec exits with status 2.
Cases run through :func:`rotorbearing.sweep.engine.run_cases` (resumable, fault-isolating);
``--out`` (default ``results/sweeps/<spec name>``) receives ``spec.toml`` (a copy),
``cases/``, ``summary.csv``, ``summary.json`` and ``timings.json``. Exit status 0 when every
case succeeded, 1 when some failed (they are listed, and retried by the next run).
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

from rotorbearing._validation import ParameterError
from rotorbearing.sweep.engine import EXECUTORS

__all__ = ["add_parser", "run", "run_sweep"]


def add_parser(sub):
    p = sub.add_parser(
        "sweep",
        help="run a parameter sweep (grid or zipped list) of the reduced or multibody model",
        description=(
            "Run a parameter sweep described by a TOML spec: a base model (reduced or multibody), "
            "fixed values, and a grid (cartesian product) or list (zipped) of swept values."
        ),
    )
    p.add_argument("spec", metavar="SPEC.toml", help="sweep specification (see docs/sweeps.md)")
    p.add_argument("--executor", choices=EXECUTORS, default=None,
                   help="where cases run (default processes; dask when --scheduler is given)")
    p.add_argument("--scheduler", metavar="ADDR", default=None,
                   help="address of an existing Dask scheduler, e.g. tcp://host:8786 (implies dask)")
    p.add_argument("--workers", type=int, default=None, help="worker processes / LocalCluster workers")
    p.add_argument("--out", metavar="DIR", default=None, help="output folder (default results/sweeps/<name>)")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.add_argument("--dry-run", action="store_true", help="validate the spec and list the cases, run nothing")
    p.set_defaults(func=run)


def _resolve_executor(executor, scheduler):
    if executor is None:
        return "dask" if scheduler is not None else "processes"
    if scheduler is not None and executor != "dask":
        raise ParameterError(f"--scheduler {scheduler} needs --executor dask, not {executor!r}")
    return executor


def run_sweep(spec, out_dir=None, *, executor=None, workers=None, scheduler=None, progress=True):
    """Validate ``spec``, run its cases and write the summary files.

    Parameters
    ----------
    spec : path-like or SweepSpec
        Spec file, or an already parsed spec.
    out_dir : path-like or None
        Output folder; default ``results/sweeps/<spec name>``.
    executor, workers, scheduler, progress
        See :func:`rotorbearing.sweep.engine.run_cases`; ``executor=None`` means
        ``"processes"``, or ``"dask"`` when a scheduler is given.

    Returns
    -------
    (SweepSpec, list of CaseOutcome, dict)
        The spec, the outcomes in record order, and the JSON summary.

    Raises
    ------
    ParameterError
        Bad spec or options (before anything is written).
    """
    from rotorbearing.io import atomic_write_text, save_json
    from rotorbearing.sweep.engine import run_cases
    from rotorbearing.sweep.spec import SweepSpec, load_spec
    from rotorbearing.sweep.summary import timings_record, write_summary

    spec = spec if isinstance(spec, SweepSpec) else load_spec(spec)
    executor = _resolve_executor(executor, scheduler)
    if workers is not None and (not isinstance(workers, int) or workers < 1):
        raise ParameterError(f"workers = {workers!r} must be a positive integer")
    out = Path(out_dir) if out_dir is not None else Path("results") / "sweeps" / spec.name
    out.mkdir(parents=True, exist_ok=True)
    if spec.text:
        atomic_write_text(out / "spec.toml", spec.text)
    else:
        save_json(out / "spec.json", {"source": spec.source, "base_model": spec.base_model,
                                      "fixed": spec.fixed, "grid": spec.grid, "list": spec.zipped})
    t0 = time.perf_counter()
    outcomes = run_cases(spec.model.case_fn, spec.records, out, executor=executor, workers=workers,
                         scheduler=scheduler, progress=progress, desc=f"sweep {spec.name}")
    wall = time.perf_counter() - t0
    timings = timings_record(outcomes, executor=executor, workers=workers, scheduler=scheduler, wall_time_s=wall)
    summary = write_summary(out, spec, outcomes, timings=timings)
    return spec, outcomes, summary


def run(args) -> int:
    from rotorbearing.sweep.spec import load_spec

    spec = load_spec(args.spec)
    executor = _resolve_executor(args.executor, args.scheduler)
    if args.dry_run:
        print(f"{spec.source}: base model {spec.base_model!r}, {spec.n_cases} case(s), swept {spec.swept_names}")
        for rec in spec.records:
            print(f"  {rec['case_id']}: {rec['swept']}")
        return 0
    spec, outcomes, summary = run_sweep(spec, args.out, executor=executor, workers=args.workers,
                                        scheduler=args.scheduler, progress=not args.no_progress)
    out = Path(args.out) if args.out else Path("results") / "sweeps" / spec.name
    n_cached = sum(1 for o in outcomes if o.status == "cached")
    print(f"sweep {spec.name}: {summary['n_ok']}/{summary['n_cases']} ok ({n_cached} from earlier runs), "
          f"executor {executor}; wrote {out}/summary.csv, summary.json, timings.json")
    failed = [o for o in outcomes if not o.ok]
    for o in failed:
        first = (o.error or "").strip().splitlines()[0] if o.error else ""
        print(f"  FAILED {o.case_id}: {first} (details: {out}/cases/{o.case_id}.error.json)", file=sys.stderr)
    return 1 if failed else 0
