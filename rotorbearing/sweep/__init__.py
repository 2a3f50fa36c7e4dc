"""One engine for every campaign and parameter sweep: serial, local processes or Dask."""

from rotorbearing.sweep.engine import CaseOutcome, case_id_for, run_cases  # noqa: F401
