"""``rotorbearing sweep SPEC.toml``: run a parameter sweep of a base model.

``rotorbearing sweep SPEC.toml [--executor serial|processes|dask] [--scheduler ADDR]
[--workers N] [--out DIR] [--no-progress] [--dry-run] [--yes] [--ignore-free-space]``

The spec (:mod:`rotorbearing.sweep.spec`, ``docs/sweeps.md``) is validated completely --
every record -- before anything runs or is written; a bad spec exits with status 2.
Cases run through :func:`rotorbearing.sweep.engine.run_cases` (resumable, fault-isolating);
``--out`` (default ``results/sweeps/<spec name>``) receives ``spec.toml`` (a copy),
``cases/``, ``summary.csv``, ``summary.json`` and ``timings.json``. Exit status 0 when every
case succeeded, 1 when some failed (they are listed, and retried by the next run), 2 for bad
input, 74 when the disk is full or read-only (before the start, from the estimated output,
or during the run: finished cases are kept), 130 on Ctrl-C (:mod:`rotorbearing.faults`).
"""

from __future__ import annotations

import sys
from pathlib import Path

from rotorbearing.faults import IGNORE_FREE_SPACE_OPTION
from rotorbearing.sweep.engine import EXECUTORS
from rotorbearing.sweep.run import CONFIRM_ABOVE_CASES, _duration, _resolve_executor, estimated_cpu_time_s, run_sweep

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
    p.add_argument("--workers", type=int, default=None, help="worker processes / LocalCluster workers (>= 1)")
    p.add_argument("--out", metavar="DIR", default=None, help="output folder (default results/sweeps/<name>)")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.add_argument("--dry-run", action="store_true",
                   help="validate the spec, list the cases (the first 50) and the CPU-time estimate, run nothing")
    p.add_argument("--yes", action="store_true",
                   help=f"run more than {CONFIRM_ABOVE_CASES} multibody cases (the estimate is shown without it)")
    p.add_argument(IGNORE_FREE_SPACE_OPTION, action="store_true",
                   help="start even when the estimated output exceeds the free space of --out")
    p.set_defaults(func=run)


#: A dry run lists at most this many cases (then the count of the rest).
DRY_RUN_LIST = 50


def run(args) -> int:
    from rotorbearing.argparsing import check_count
    from rotorbearing.sweep.spec import load_spec

    workers = check_count("--workers", args.workers)
    executor = _resolve_executor(args.executor, args.scheduler)
    spec = load_spec(args.spec)
    if args.dry_run:
        print(f"{spec.source}: base model {spec.base_model!r}, {spec.n_cases} case(s), swept {spec.swept_names}")
        for rec in spec.records[:DRY_RUN_LIST]:
            print(f"  {rec['case_id']}: {rec['swept']}")
        if spec.n_cases > DRY_RUN_LIST:
            print(f"  ... and {spec.n_cases - DRY_RUN_LIST} more (last: {spec.records[-1]['case_id']}: "
                  f"{spec.records[-1]['swept']})")
        cpu = estimated_cpu_time_s(spec)
        if cpu is not None:
            need = " (needs --yes)" if spec.n_cases > CONFIRM_ABOVE_CASES else ""
            print(f"estimated {_duration(cpu)}{need}")
        return 0
    spec, outcomes, summary = run_sweep(spec, args.out, executor=executor, workers=workers,
                                        scheduler=args.scheduler, progress=not args.no_progress, yes=args.yes,
                                        check_space=not args.ignore_free_space)
    out = Path(args.out) if args.out else Path("results") / "sweeps" / spec.name
    n_cached = sum(1 for o in outcomes if o.status == "cached")
    print(f"sweep {spec.name}: {summary['n_ok']}/{summary['n_cases']} ok ({n_cached} from earlier runs), "
          f"executor {executor}; wrote {out}/summary.csv, summary.json, timings.json")
    failed = [o for o in outcomes if not o.ok]
    for o in failed:
        first = (o.error or "").strip().splitlines()[0] if o.error else ""
        print(f"  FAILED {o.case_id}: {first} (details: {out}/cases/{o.case_id}.error.json)", file=sys.stderr)
    return 1 if failed else 0
