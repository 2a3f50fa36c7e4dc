"""The rig's run-down protocol: the speeds in sequence, each starting from the previous one's final state.

The paper recorded its speed points "in the slow run-down process" (section 2.3: the long shaft's
large start torque made the run-up hard to control at low speed), 141 -> 22 rpm over the seven
speeds of Table 1 with a negative slope. :func:`run_rundown` runs a list of case
specifications that way: case k starts from the final state of case k - 1 (shaft, staves,
housing, drive: :mod:`rotorbearing.multibody.run_state`), its drive reference going from the
previous speed to its own over its ``operating.ramp_s`` (a cosine transition,
:class:`rotorbearing.multibody.drive.ContinuedProfile`), then ``settle_s`` unrecorded and
``record_s`` recorded, as from rest. ``start="rest"`` runs every case from the static
equilibrium at rest instead (the project's protocol so far), so that the two can be compared:
where stick-slip and steady sliding coexist, the state a speed is reached from decides which
one is recorded.

The first case starts from rest (the rig was brought up to speed before the run-down), or from
``initial_state``. A case that fails leaves no final state: the next one starts from rest and
:attr:`RundownResult.started_from` says so. The constant-friction reference of each case
(:func:`rotorbearing.fiv.case.reference_run`) starts from rest: with no negative slope it has
one steady state.

Example
-------
>>> from rotorbearing.case.rundown import rundown_specs, run_rundown
>>> specs = rundown_specs("quick", "0.2mpa", speeds_rpm=(141.0, 87.0))
>>> [s.speed_rpm for s in specs]
[141.0, 87.0]
>>> out = run_rundown(specs)                        # doctest: +SKIP
>>> out.started_from                                # doctest: +SKIP
('rest', 'previous')
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

from rotorbearing._validation import ParameterError, check_choice
from rotorbearing.case.result import CaseResult
from rotorbearing.case.run import run_case
from rotorbearing.case.spec import CaseSpec

__all__ = ["RUNDOWN_SPEEDS_RPM", "START_CHOICES", "RundownResult", "rundown_specs", "run_rundown"]

#: The paper's recorded speeds in run-down order [rpm] (Table 1, the negative-slope points).
RUNDOWN_SPEEDS_RPM = (141.0, 87.0, 54.0, 43.0, 33.0, 27.0, 22.0)

#: ``"previous"``: each case from the previous case's final state; ``"rest"``: each from rest.
START_CHOICES = ("previous", "rest")


@dataclass(frozen=True)
class RundownResult:
    """The cases of a run-down, in the order run.

    Attributes
    ----------
    results : tuple of CaseResult
        Their specs have ``operating.start`` set to how each case was run (``"rest"`` or
        ``"previous"``), so that a saved case says it; the chain itself is the list of specs.
    started_from : tuple of str
        Per case: ``"rest"``, ``"previous"`` (the previous case's final state) or ``"given"``
        (the ``initial_state`` passed in, first case only).
    start : str
        The protocol asked for (:data:`START_CHOICES`).
    """

    results: tuple
    started_from: tuple
    start: str

    def __iter__(self):
        return iter(self.results)

    def __len__(self):
        return len(self.results)

    @property
    def speeds_rpm(self) -> tuple:
        """Shaft speed of every case [rpm]."""
        return tuple(r.spec.speed_rpm for r in self.results)


def rundown_specs(preset, load_case, speeds_rpm=RUNDOWN_SPEEDS_RPM, overrides=None, *, outputs=None) -> list:
    """The case specifications of a run-down: ``load_case`` under ``preset`` at ``speeds_rpm`` [rpm], in order
    (:meth:`CaseSpec.from_preset <rotorbearing.case.spec.CaseSpec.from_preset>`)."""
    if not speeds_rpm:
        raise ParameterError("rundown_specs: speeds_rpm must name at least one speed, got an empty sequence")
    return [CaseSpec.from_preset(preset, load_case, float(n), overrides, outputs=outputs) for n in speeds_rpm]


def run_rundown(specs, *, start="previous", initial_state=None, progress=False) -> RundownResult:
    """Run ``specs`` in order, each from the previous one's final state (``start="previous"``) or from rest.

    Parameters
    ----------
    specs : sequence of CaseSpec
        The cases, in run order (a run-down: descending speeds); the same model (the number of
        coordinates of every part must match; speed, record window and protocol may differ).
    start : {"previous", "rest"}
        The protocol (module docstring).
    initial_state : RunState, optional
        With ``start="previous"``: the state the first case starts from (default: rest).
    progress : bool
        Progress bars for the model runs.

    Returns
    -------
    RundownResult

    Raises
    ------
    ParameterError
        An empty list, an entry that is not a CaseSpec, an unknown ``start``, an
        ``initial_state`` with ``start="rest"``, or a state that does not fit the next model.
    """
    check_choice("start", start, START_CHOICES)
    specs = list(specs)
    if not specs:
        raise ParameterError("run_rundown: specs must hold at least one CaseSpec, got none")
    for i, s in enumerate(specs):
        if not isinstance(s, CaseSpec):
            raise ParameterError(f"run_rundown: specs[{i}] must be a CaseSpec, got {type(s).__name__}")
    if start == "rest" and initial_state is not None:
        raise ParameterError("run_rundown: initial_state is used with start=\"previous\" only")
    results, started = [], []
    state = initial_state
    for k, spec in enumerate(specs):
        use = state if start == "previous" else None
        started.append("rest" if use is None else ("given" if k == 0 else "previous"))
        op = spec.params.operating
        spec = spec.replace(params=dataclasses.replace(spec.params, operating=dataclasses.replace(
            op, start="rest" if use is None else "previous")))  # the stored spec says how it was reached
        result: CaseResult = run_case(spec, progress=progress, initial_state=use)
        results.append(result)
        state = result.final_state
    return RundownResult(results=tuple(results), started_from=tuple(started), start=start)
