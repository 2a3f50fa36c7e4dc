"""The public API of rotorbearing, re-exported by the top-level package.

One import gives everything a script or notebook needs::

    import rotorbearing as rb
    p = rb.load_params(load_case="0.2mpa", speed_rpm=87.0)
    res = rb.simulate(rb.override(p, {"operating.record_s": 0.05}))
    res.plot(["stave_a", "normal_force"]); table = res.to_frame()

See ``docs/tutorial/`` for runnable scripts. Modules: :mod:`~rotorbearing.api.params`
(parameters, load cases, overrides), :mod:`~rotorbearing.api.multibody` (build,
simulate, FIV judgement, load comparison; both run :func:`rotorbearing.case.run_case`), :mod:`~rotorbearing.api.reduced` (the paper's
reduced model), :mod:`~rotorbearing.api.studies` (sweeps, named studies).
"""

from rotorbearing.analysis.settings import AnalysisSettings
from rotorbearing.api.multibody import build, compare_loads, fiv_case, simulate
from rotorbearing.case import CaseResult, CaseSpec, run_case
from rotorbearing.api.params import LOAD_CASE_NAMES, MODELS_DIR, load_case, load_comparison_params, load_params, override
from rotorbearing.api.reduced import reduced_cases, run_reduced
from rotorbearing.api.studies import SweepResult, run_study, run_sweep

__all__ = [
    "LOAD_CASE_NAMES",
    "MODELS_DIR",
    "load_params",
    "load_case",
    "override",
    "load_comparison_params",
    "build",
    "simulate",
    "fiv_case",
    "compare_loads",
    "CaseSpec",
    "AnalysisSettings",
    "run_case",
    "CaseResult",
    "reduced_cases",
    "run_reduced",
    "run_sweep",
    "run_study",
    "SweepResult",
]
