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


def run_case(spec: CaseSpec) -> CaseResult:
    """Run ``spec``: the multibody run, its constant-friction reference, the FIV metrics, the measured
    record and its detection, and (``spec.replay.enabled``) the reduced replays.

    Parameters
    ----------
    spec : CaseSpec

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
    from rotorbearing.fiv.case import evaluate_fiv_case

    if not isinstance(spec, CaseSpec):
        raise ParameterError(f"run_case: spec must be a CaseSpec (see CaseSpec.from_preset), got {type(spec).__name__}")
    a, r = spec.analysis, spec.replay
    summary, signals = evaluate_fiv_case(spec.params, replay=r.enabled, replay_rtol=r.rtol, replay_lyapunov=r.lyapunov,
                                         settings=a.fiv, sensor_settings=a.sensor, detection_settings=a.detection)
    if spec.preset is not None:
        summary = dataclasses.replace(summary, preset=spec.preset)
    return CaseResult(spec=spec, summary=summary, signals=signals)
