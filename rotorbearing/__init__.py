"""rotorbearing: friction-induced vibration of a water-lubricated stern bearing.

The package reproduces the reduced 1-DOF model of the study "Research on the
influence of the normal vibration on the friction-induced vibration of the
water-lubricated stern bearing" (see ``models/README.md``) and extends it with an
Exudyn multibody model of the flexible stern shaft in its bearing.

Layout (data flows one way)::

    models/*.toml -> frozen parameter dataclasses (SI) -> build (pure)
    -> simulate -> Result -> rotorbearing.analysis (pure) -> save -> figures

Public API (numpydoc docstrings on each; a tutorial in ``docs/tutorial/``):

=============================  ==========================================================
``load_params``                multibody parameters: defaults, TOML files, load case, speed
``load_case``                  a load case by name (``"zero-load"``, ``"0.2mpa"``) or file
``override``                   a validated copy with values changed (``"stave.damping_ratio"``)
``load_comparison_params``     one case of the load comparison (presets ``models/presets/*.toml``)
``build``                      the Exudyn model of a parameter set (not solved)
``simulate``                   run the multibody model -> ``SimulationResult``
``fiv_case``                   FIV judgement: run + constant-friction reference + band peak
``compare_loads``              zero load vs 0.2 MPa at one speed, with the FIV judgement
``CaseSpec``                   one case: parameters + analysis settings + replays (``from_preset``)
``AnalysisSettings``           bands, presence and detection rules, sensor chain, spectrum settings
``run_case``                   run a ``CaseSpec`` -> ``CaseResult`` (what every door calls)
``CaseResult``                 verdicts and metrics, units in the names; ``to_frame()``, ``save()``
``reduced_cases``              the paper's reduced-model cases (Figs 6-9)
``run_reduced``                integrate one reduced case -> ``SimulationResult``
``run_sweep``                  a parameter sweep from a spec file or dict -> ``SweepResult``
``run_study``                  a named study of ``rotorbearing.studies`` (``rotorbearing run``)
``SimulationResult``           signals + provenance; ``plot()``, ``to_frame()``, ``save()``
``view_model``                 Exudyn's renderer on a built model (needs a display)
``view_solution``              replay a stored solution in Exudyn's solution viewer
``store_solution``             store what the viewer needs of a multibody result
``ParameterError``             every bad input: names the parameter, value and range
=============================  ==========================================================
"""

from rotorbearing._version import __version__  # noqa: F401

from rotorbearing._validation import ParameterError  # noqa: F401
from rotorbearing.api import (  # noqa: F401
    LOAD_CASE_NAMES,
    MODELS_DIR,
    AnalysisSettings,
    CaseResult,
    CaseSpec,
    SweepResult,
    build,
    compare_loads,
    fiv_case,
    load_case,
    load_comparison_params,
    load_params,
    override,
    reduced_cases,
    run_case,
    run_reduced,
    run_study,
    run_sweep,
    simulate,
)
from rotorbearing.multibody.params import LoadCase, MultibodyParams  # noqa: F401
from rotorbearing.results import SimulationResult  # noqa: F401
from rotorbearing.viewer.show import store_solution, view_model, view_solution  # noqa: F401

__all__ = [
    "ParameterError",
    "LOAD_CASE_NAMES",
    "MODELS_DIR",
    "MultibodyParams",
    "LoadCase",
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
    "SimulationResult",
    "view_model",
    "view_solution",
    "store_solution",
]
