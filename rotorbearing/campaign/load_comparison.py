"""The load comparison campaign: its records and one case (zero load against 0.2 MPa over speed); presets are ``models/presets/*.toml``.

Every case (load case x speed) is an ensemble of seeded realizations
(:mod:`rotorbearing.case.ensemble`; the ensemble size and its variation are the preset's
``[ensemble]`` table), and every realization is one record of the sweep engine: a pure function
of ``{"case_id", "ensemble_id", "load_case", "speed_rpm", "preset", "realization", ...}`` (see
:func:`campaign_records`). :func:`load_comparison_case` builds the spec of the record
(:func:`record_spec`: the case's spec with the realization's draws) and runs it with
:func:`rotorbearing.case.run_case` (multibody run, constant-friction reference, FIV metrics,
measured detection, reduced replays), returning the case file's JSON dict
(:meth:`rotorbearing.case.CaseResult.to_dict` with the realization's draws under
``"realization"``). The realization's index and seed are part of the record, hence of the
engine's fingerprint: a cached file is reused only for the same draw.
"""

from __future__ import annotations

import copy
import dataclasses

from rotorbearing._validation import ParameterError
from rotorbearing.analysis.settings import AnalysisSettings
from rotorbearing.case import CaseSpec, ReplaySettings, preset_params, read_case_preset, run_case
from rotorbearing.case.ensemble import EnsembleSettings, preset_ensemble, realization_from_record, realization_record
from rotorbearing.io import dataclass_from_dict
from rotorbearing.multibody.params import omit_unused_later_fields
from rotorbearing.presets import load_cases_by_load

__all__ = [
    "SPEEDS_RPM",
    "LOAD_CASES",
    "campaign_preset",
    "campaign_params",
    "campaign_records",
    "campaign_ensemble",
    "ensemble_id",
    "load_comparison_case",
    "record_spec",
]

#: The paper's negative-slope speed points (Table 1, section 2.3) [rpm].
SPEEDS_RPM = (22.0, 27.0, 33.0, 43.0, 54.0, 87.0, 141.0)

#: Load cases: the files of ``models/load_cases/``, lightest first (:func:`rotorbearing.presets.load_cases_by_load`).
LOAD_CASES = load_cases_by_load()


def campaign_preset(name) -> dict:
    """Preset ``name`` (``models/presets/<name>.toml``, :func:`rotorbearing.case.read_case_preset`), validated.

    Returns
    -------
    dict
        ``params``: parameter overrides (nested tables of MultibodyParams, a fresh copy);
        ``replay``: ``{"rtol", "lyapunov"}`` of the reduced replays; ``analysis``: the
        :class:`~rotorbearing.analysis.settings.AnalysisSettings`.
    """
    p = read_case_preset(name)
    return {"params": p.params_table(), "replay": {"rtol": p.replay.rtol, "lyapunov": p.replay.lyapunov},
            "analysis": p.analysis}


def campaign_params(load_case, speed_rpm, preset="default", overrides=None):
    """MultibodyParams of one case (pure): :func:`rotorbearing.case.preset_params`.

    Parameters
    ----------
    load_case : str
        One of :data:`LOAD_CASES`.
    speed_rpm : float
        Shaft speed [rpm].
    preset : str
        One of :func:`rotorbearing.presets.preset_names` (``"quick"``, ``"default"``).
    overrides : dict or None
        Further nested parameter tables (e.g. ``{"stave": {"damping_ratio": 0.05}}``).
    """
    return preset_params(load_case, speed_rpm, preset, overrides)


def ensemble_id(load_case, speed_rpm) -> str:
    """Id of a case's ensemble, ``"<load case>_<n>rpm"`` (the case ids before ensembles)."""
    return f"{load_case}_{float(speed_rpm):g}rpm"


def campaign_ensemble(preset="default", realizations=None, base_seed=None) -> EnsembleSettings:
    """The ensemble settings of ``preset`` (its ``[ensemble]`` table), with ``realizations`` and
    ``base_seed`` replacing the preset's when given (validated by
    :class:`~rotorbearing.case.ensemble.EnsembleSettings`: whole numbers, [1, 10000] and >= 0)."""
    settings = preset_ensemble(preset)
    given = {k: v for k, v in (("realizations", realizations), ("base_seed", base_seed)) if v is not None}
    return dataclasses.replace(settings, **given) if given else settings


def campaign_records(preset="default", speeds_rpm=SPEEDS_RPM, load_cases=tuple(LOAD_CASES), overrides=None,
                     ensemble=None):
    """Parameter records of the campaign, one per realization of each case, validated before anything runs.

    Each record holds what the case function reads (``load_case``, ``speed_rpm``,
    ``preset``, ``overrides``, ``replay``, ``analysis``, ``realization``) and, for the engine's
    fingerprint, everything that changes the result: every resolved parameter of the case
    (``params``, nested tables of MultibodyParams, before the realization's draws), the preset's
    replay settings (``replay``), its analysis settings (``analysis``, :meth:`AnalysisSettings.to_dict
    <rotorbearing.analysis.settings.AnalysisSettings.to_dict>`, every value written out) and the
    realization (:func:`rotorbearing.case.ensemble.realization_record`: index, seed, base seed and
    the variation's half-widths). A cached case is therefore reused only for the same preset,
    overrides, parameters, settings and draw (:mod:`rotorbearing.sweep.casefile`); the case file
    stores the record, so every result carries the settings that made it.

    Parameters
    ----------
    preset : str
    speeds_rpm : sequence of float
        [rpm]
    load_cases : sequence of str
    overrides : dict or None
    ensemble : EnsembleSettings or None
        The realizations of each case; default the preset's (:func:`campaign_ensemble`).

    Returns
    -------
    list of dict
        Case ids ``"<load case>_<n>rpm_r<i>"``; ``ensemble_id`` (:func:`ensemble_id`) groups a case's
        realizations.
    """
    from rotorbearing.io import to_jsonable

    preset_data = campaign_preset(preset)
    ensemble = campaign_ensemble(preset) if ensemble is None else ensemble
    if not isinstance(ensemble, EnsembleSettings):
        raise ParameterError(f"ensemble must be an EnsembleSettings, got {type(ensemble).__name__}")
    records = []
    for lc in load_cases:
        for n in speeds_rpm:
            params = campaign_params(lc, n, preset, overrides)  # raises on bad input, naming the entry
            base = {"ensemble_id": ensemble_id(lc, n), "load_case": lc, "speed_rpm": float(n), "preset": preset,
                    "params": to_jsonable(omit_unused_later_fields(params, dataclasses.asdict(params))),
                    "replay": preset_data["replay"], "analysis": preset_data["analysis"].to_dict()}
            if overrides:
                base["overrides"] = overrides
            for i in range(ensemble.realizations):
                records.append({"case_id": f"{base['ensemble_id']}_r{i}", **copy.deepcopy(base),
                                "realization": realization_record(ensemble, i)})
    if not records:
        raise ParameterError("the campaign has no cases: give at least one speed and one load case")
    return records


def load_comparison_case(record, case_dir):
    """Run one case of the campaign: the record's :class:`~rotorbearing.case.CaseSpec` through
    :func:`rotorbearing.case.run_case`, its signals written to ``case_dir/signals.npz``.

    The spec is the record's: the parameters of its load case, speed, preset and overrides, the
    replay and analysis settings it carries (those the fingerprint covers; a record without them
    takes its preset's), and the draws of its realization (a record without ``realization``, as
    before ensembles, runs the case's spec itself).

    Returns
    -------
    dict
        :meth:`CaseResult.to_dict <rotorbearing.case.CaseResult.to_dict>` of the case (the
        :class:`~rotorbearing.fiv.summary.FIVCaseSummary` layout, its preset, and the spec under
        ``"spec"``) and, for a realization, its draws under ``"realization"`` (index, seed, ramp_s,
        settle_s, unbalance_phase_rad): what the sweep engine saves as the case file.
    """
    spec, draws = record_spec(record, with_draws=True)
    result = run_case(spec)
    result.save_signals(case_dir)
    out = result.to_dict()
    if draws is not None:
        out["realization"] = dataclasses.asdict(draws)
    return out


def record_spec(record, *, with_draws=False):
    """The :class:`~rotorbearing.case.CaseSpec` of a campaign record (:func:`campaign_records`).

    With ``with_draws`` a pair ``(spec, draws)``: the realization's
    :class:`~rotorbearing.case.ensemble.Realization` (None for a record without one).
    """
    preset = record.get("preset", "default")
    where = f"case {record.get('case_id')}"
    defaults = read_case_preset(preset)
    params = campaign_params(record["load_case"], record["speed_rpm"], preset, record.get("overrides"))
    replay = defaults.replay if "replay" not in record else \
        dataclass_from_dict(ReplaySettings, {"enabled": True, **record["replay"]}, where=f"{where} [replay]")
    analysis = defaults.analysis if "analysis" not in record else \
        AnalysisSettings.from_dict(record["analysis"], where=where)
    spec = CaseSpec(params=params, analysis=analysis, replay=replay, preset=preset)
    draws = None
    if "realization" in record:
        spec, draws = realization_from_record(spec, record["realization"], where=f"{where} [realization]")
    return (spec, draws) if with_draws else spec


def _case_output_bytes(record) -> float:
    """Estimated output of one case [bytes] (the sweep engine's free-space check)."""
    from rotorbearing.fiv.case import case_output_bytes

    op = record["params"]["operating"]
    return case_output_bytes(op["record_s"], op["sample_rate_hz"])


load_comparison_case.output_bytes = _case_output_bytes

#: Bytes of the figures a campaign writes per case (spectrum, time history, orbit: ~60 kB each
#: measured) and once (the summary figures and the report).
FIGURE_BYTES_PER_CASE, FIGURE_BYTES_FIXED = 200_000.0, 300_000.0
