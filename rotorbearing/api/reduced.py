"""Public API: the paper's reduced 1-DOF model -- named cases and one run.

The named cases (the paper's Figs 6-9) are read from ``models/paper_reduced.toml``
with :func:`rotorbearing.reduced.params.load_cases_toml`, built with
:func:`rotorbearing.reduced.model.build_case` and integrated with
:func:`rotorbearing.reduced.solve.simulate_reduced`.
"""

from __future__ import annotations

import dataclasses

from rotorbearing._validation import ParameterError

__all__ = ["PAPER_CASES_FILE", "reduced_cases", "run_reduced"]

from rotorbearing.api.params import MODELS_DIR

#: The paper's reduced-model cases.
PAPER_CASES_FILE = MODELS_DIR / "paper_reduced.toml"


def reduced_cases(path=None) -> dict:
    """Named reduced-model cases from a TOML file.

    Parameters
    ----------
    path : path-like, optional
        Default ``models/paper_reduced.toml`` (``fig6`` ... ``fig9``).

    Returns
    -------
    dict of str -> ReducedCase
        In file order. ``case.oscillator`` (m [kg], k [N/m], c [N s/m]),
        ``case.operating_point.speed_m_s`` [m/s], ``case.friction``, ``case.normal``,
        ``case.x0``, ``case.t_end_s`` [s].
    """
    from rotorbearing.reduced.params import load_cases_toml

    return load_cases_toml(PAPER_CASES_FILE if path is None else path)


def run_reduced(case="fig7", *, t_end_s=None, method="reference", n_samples=None, sample_dt_s=None, x0=None,
                path=None):
    """Integrate one reduced-model case.

    Parameters
    ----------
    case : str or ReducedCase
        A case name of :func:`reduced_cases` (``"fig6"`` ... ``"fig9"``), or a case.
    t_end_s : float, optional
        End time [s] (> 0); default the case's (the paper: 100 s).
    method : {"reference", "ode45"}
        ``"reference"``: DOP853, rtol 1e-10; ``"ode45"``: RK45 at MATLAB ode45's default
        tolerances (the paper's integrator).
    n_samples, sample_dt_s : optional
        Output sampling: number of uniform samples (>= 2) or spacing [s]; default 10001 samples.
    x0 : (float, float), optional
        Initial state (x [m], x' [m/s]); default the case's (paper: (0.1, 0.1)).
    path : path-like, optional
        Case file for a case given by name.

    Returns
    -------
    SimulationResult
        Signals ``"x"``, ``"xdot"``, ``"normal_force"``, ``"mu"``; the paper's cases are in
        its dimensionless unit system (m = k = K_b = 1), which ``result.units`` says.
    """
    from rotorbearing.reduced.model import build_case
    from rotorbearing.reduced.params import ReducedCase, ReducedSolverSettings
    from rotorbearing.reduced.solve import simulate_reduced

    if isinstance(case, str):
        cases = reduced_cases(path)
        if case not in cases:
            raise ParameterError(f"case = {case!r} is not one of {list(cases)}")
        case = cases[case]
    if not isinstance(case, ReducedCase):
        raise ParameterError(f"case must be a case name or a ReducedCase, got {type(case).__name__}")
    if t_end_s is not None:
        case = dataclasses.replace(case, t_end_s=t_end_s)
    settings = ReducedSolverSettings(t_end_s=case.t_end_s, method=method, n_samples=n_samples, sample_dt_s=sample_dt_s)
    return simulate_reduced(build_case(case), case.x0 if x0 is None else x0, settings)
