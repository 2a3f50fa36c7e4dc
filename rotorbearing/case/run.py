"""``run_case(spec) -> CaseResult``: the one function that runs a case specification.

The API (``rotorbearing.fiv_case``, ``rotorbearing.compare_loads``), the load-comparison campaign
(:func:`rotorbearing.campaign.load_comparison.load_comparison_case`) and multibody sweeps
(:func:`rotorbearing.sweep.cases.multibody_case`) call it, so that they judge a specification the
same way. It writes no file: the callers save what they need (:meth:`CaseResult.save`,
:meth:`CaseResult.save_signals`).
"""

from __future__ import annotations

import dataclasses

from rotorbearing._validation import ParameterError
from rotorbearing.case.result import CaseResult
from rotorbearing.case.spec import CaseSpec

__all__ = ["run_case"]


def run_case(spec: CaseSpec, *, progress: bool = False, initial_state=None) -> CaseResult:
    """Run ``spec``: the multibody run, its constant-friction reference (``spec.outputs.reference``), the FIV
    metrics, the measured record and its detection, and (``spec.replay.enabled``) the reduced replays.

    Parameters
    ----------
    spec : CaseSpec
    progress : bool
        A progress bar for the model run (tqdm, stderr); changes nothing in the result.
    initial_state : RunState, optional
        Start the model run from this state instead of rest (a run-down,
        :func:`rotorbearing.case.rundown.run_rundown`); the result's ``final_state`` is the state
        it ends in.

    Returns
    -------
    CaseResult
        A run that fails or diverges is a result (``result.success`` False, ``status`` saying
        why), not an exception.

    Examples
    --------
    >>> from rotorbearing.case import CaseSpec, run_case
    >>> result = run_case(CaseSpec.from_preset("quick", "0.2mpa", 87.0))   # doctest: +SKIP
    >>> result.fiv_present, result.detected                               # doctest: +SKIP
    (True, True)
    """
    from rotorbearing.fiv.case import evaluate_fiv_runs

    if not isinstance(spec, CaseSpec):
        raise ParameterError(f"run_case: spec must be a CaseSpec (see CaseSpec.from_preset), got {type(spec).__name__}")
    a, r, o = spec.analysis, spec.replay, spec.outputs
    e = evaluate_fiv_runs(spec.params, replay=r.enabled, replay_rtol=r.rtol, replay_lyapunov=r.lyapunov,
                          settings=a.fiv, sensor_settings=a.sensor, detection_settings=a.detection,
                          reference=o.reference, progress=progress, initial_state=initial_state)
    summary = e.summary if spec.preset is None else dataclasses.replace(e.summary, preset=spec.preset)
    runs = dict(run=e.run, reference_run=e.reference) if o.keep_runs else {}
    return CaseResult(spec=spec, summary=summary, signals=e.signals, final_state=e.run.final_state, **runs)
