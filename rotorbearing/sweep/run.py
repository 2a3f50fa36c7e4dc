"""Run a sweep spec into a folder: validate, lock the folder, write the spec, run the cases, summarise.

:func:`run_sweep` is what ``rotorbearing sweep SPEC.toml`` (:mod:`rotorbearing.commands.sweep`)
and the studies built on a sweep spec (:mod:`rotorbearing.studies.fiv_onset_map`) call. The
folder receives ``spec.toml`` (a copy), ``cases/``, ``summary.csv``, ``summary.json`` and
``timings.json``; every check (spec, executor, size, scheduler, folder) runs before anything is
written.
"""

from __future__ import annotations

import time
from pathlib import Path

from rotorbearing._validation import ParameterError

__all__ = ["CONFIRM_ABOVE_CASES", "CPU_S_PER_SIMULATED_S", "estimated_cpu_time_s", "run_sweep"]


def _resolve_executor(executor, scheduler):
    if executor is None:
        return "dask" if scheduler is not None else "processes"
    if scheduler is not None and executor != "dask":
        raise ParameterError(f"--scheduler {scheduler} needs --executor dask, not {executor!r}")
    return executor


#: Above this many multibody cases a run needs ``--yes`` (``yes=True``) after the CPU-time estimate.
CONFIRM_ABOVE_CASES = 2000

#: CPU seconds per simulated second of one multibody run, by stave coupling: the default model
#: at 0.2 MPa and 87 rpm (README benchmark: 10.9 partitioned, 59.2 monolithic). A rough guide:
#: finer meshes, more segments or other speeds change it.
CPU_S_PER_SIMULATED_S = {"partitioned": 11.0, "monolithic": 60.0}


def estimated_cpu_time_s(spec) -> float | None:
    """Rough CPU time [s] of every case of a multibody spec; None for other base models.

    Each case runs the model twice (with the friction law and the constant-friction
    reference) over ``ramp_s + settle_s + record_s``, at :data:`CPU_S_PER_SIMULATED_S`.
    """
    if spec.base_model != "multibody":
        return None
    total = 0.0
    for rec in spec.records:
        p = rec["params"]
        t_sim = p["operating.ramp_s"] + p["operating.settle_s"] + p["operating.record_s"]
        total += 2.0 * t_sim * CPU_S_PER_SIMULATED_S.get(p["solver.stave_coupling"], 60.0)
    return total


def _duration(seconds: float) -> str:
    if seconds < 3600:
        return f"{seconds / 60:.1f} CPU minutes"
    if seconds < 3 * 86400:
        return f"{seconds / 3600:.1f} CPU hours"
    return f"{seconds / 86400:.1f} CPU days"


def _check_size(spec, yes):
    """Refuse more than CONFIRM_ABOVE_CASES multibody cases without ``yes``, with the estimate."""
    cpu = estimated_cpu_time_s(spec)
    if cpu is None or spec.n_cases <= CONFIRM_ABOVE_CASES or yes:
        return
    raise ParameterError(
        f"{spec.source}: {spec.n_cases} multibody cases, estimated {_duration(cpu)} (rough: "
        f"{CPU_S_PER_SIMULATED_S['partitioned']:g} CPU s per simulated s and run, two runs per case); "
        f"more than {CONFIRM_ABOVE_CASES} cases need --yes"
    )


def run_sweep(spec, out_dir=None, *, executor=None, workers=None, scheduler=None, progress=True, yes=False,
              check_space=True):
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
    yes : bool
        Run more than :data:`CONFIRM_ABOVE_CASES` multibody cases.
    check_space : bool
        Refuse to start when the estimated output exceeds the free space (ResourceError).

    Returns
    -------
    (SweepSpec, list of CaseOutcome, dict)
        The spec, the outcomes in record order, and the JSON summary.

    Raises
    ------
    ParameterError
        Bad spec or options, an unreachable scheduler, an output folder that cannot be
        written or is in use by another run, or a large multibody sweep without ``yes``
        (all before anything is written).
    """
    from rotorbearing.argparsing import check_count, check_out_dir
    from rotorbearing.io import atomic_write_text, save_json
    from rotorbearing.sweep.engine import run_cases
    from rotorbearing.sweep.lock import out_dir_lock
    from rotorbearing.sweep.scheduler import check_scheduler_address
    from rotorbearing.sweep.spec import SweepSpec, load_spec
    from rotorbearing.sweep.summary import timings_record, write_summary

    spec = spec if isinstance(spec, SweepSpec) else load_spec(spec)
    executor = _resolve_executor(executor, scheduler)
    check_count("workers", workers)
    _check_size(spec, yes)
    if scheduler is not None:
        check_scheduler_address(scheduler)
    out = check_out_dir(out_dir if out_dir is not None else Path("results") / "sweeps" / spec.name)
    with out_dir_lock(out):
        if spec.text:
            atomic_write_text(out / "spec.toml", spec.text)
        else:
            save_json(out / "spec.json", {"source": spec.source, "base_model": spec.base_model,
                                          "fixed": spec.fixed, "grid": spec.grid, "list": spec.zipped})
        t0 = time.perf_counter()
        outcomes = run_cases(spec.model.case_fn, spec.records, out, executor=executor, workers=workers,
                             scheduler=scheduler, progress=progress, desc=f"sweep {spec.name}",
                             check_space=check_space)
        wall = time.perf_counter() - t0
        timings = timings_record(outcomes, executor=executor, workers=workers, scheduler=scheduler,
                                 wall_time_s=wall)
        summary = write_summary(out, spec, outcomes, timings=timings)
    return spec, outcomes, summary
