"""The case layer: one case specification, one function that runs it, one typed result.

* :class:`~rotorbearing.case.spec.CaseSpec` -- the model parameters, the analysis settings
  (:class:`~rotorbearing.analysis.settings.AnalysisSettings`), the replays and the preset name;
  :meth:`CaseSpec.from_preset <rotorbearing.case.spec.CaseSpec.from_preset>` builds one from
  ``models/presets/<name>.toml``, a load case and a speed;
* :func:`~rotorbearing.case.run.run_case` -- ``run_case(spec) -> CaseResult``: the one door through
  which the API (``rotorbearing.compare_loads``, ``rotorbearing.fiv_case``), the load-comparison
  campaign and multibody sweeps run a case. It writes no file;
* :class:`~rotorbearing.case.result.CaseResult` -- the typed result (the FIV summary with units in
  its field names, the spec, the signals): ``to_frame()``, ``to_dict()``, ``save()`` / ``load()``;
* :func:`~rotorbearing.case.rundown.run_rundown` -- the rig's run-down protocol: a list of specs,
  each case starting from the previous one's final state.
"""

from rotorbearing.case.result import CaseResult
from rotorbearing.case.rundown import RundownResult, run_rundown, rundown_specs
from rotorbearing.case.run import run_case
from rotorbearing.case.spec import CaseOutputs, CasePreset, CaseSpec, ReplaySettings, preset_params, read_case_preset

__all__ = ["RundownResult", "run_rundown", "rundown_specs", "CaseSpec", "CaseOutputs", "CasePreset", "ReplaySettings", "CaseResult", "run_case", "read_case_preset", "preset_params"]
