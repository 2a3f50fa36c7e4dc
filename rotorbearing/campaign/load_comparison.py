"""The load comparison campaign: its records and one case (issue 4); presets are ``models/presets/*.toml``.

A case is a pure function of its record ``{"case_id", "load_case", "speed_rpm",
"preset"}`` (see :func:`campaign_records`): :func:`load_comparison_case` builds the
parameters of the record and runs :func:`rotorbearing.fiv.case.fiv_case` (multibody run,
constant-friction reference, FIV metrics, reduced replays), returning the case file's
JSON dict (:meth:`rotorbearing.fiv.summary.FIVCaseSummary.to_dict`).
"""

from __future__ import annotations

import dataclasses
import functools
import json

from rotorbearing._validation import ParameterError, check_choice
from rotorbearing.presets import load_case_path, load_cases_by_load, preset_names, preset_path, read_preset
from rotorbearing.reduced.compiled import REPLAY_RTOL

__all__ = [
    "SPEEDS_RPM",
    "LOAD_CASES",
    "campaign_preset",
    "campaign_params",
    "campaign_records",
    "load_comparison_case",
]

#: The paper's negative-slope speed points (Table 1, section 2.3) [rpm].
SPEEDS_RPM = (22.0, 27.0, 33.0, 43.0, 54.0, 87.0, 141.0)

#: Load cases: the files of ``models/load_cases/``, lightest first (:func:`rotorbearing.presets.load_cases_by_load`).
LOAD_CASES = load_cases_by_load()


@functools.lru_cache(maxsize=None)
def _campaign_preset(name):
    from rotorbearing.analysis.settings import AnalysisSettings
    from rotorbearing.multibody.params import multibody_params_from_dict

    data = read_preset(name)  # raises on an unknown preset, table or replay key, naming the file
    path = preset_path(name)
    multibody_params_from_dict(data.get("params", {}), where=f"{path} [params]")  # unknown keys, bad values
    replay = data.get("replay", {})
    analysis = AnalysisSettings.from_dict(data.get("analysis", {}), where=str(path))
    return json.dumps(data.get("params", {})), float(replay.get("rtol", REPLAY_RTOL)), \
        bool(replay.get("lyapunov", False)), analysis


def campaign_preset(name) -> dict:
    """Preset ``name`` (``models/presets/<name>.toml``), validated.

    Returns
    -------
    dict
        ``params``: parameter overrides (nested tables of MultibodyParams, a fresh copy);
        ``replay``: ``{"rtol", "lyapunov"}`` of the reduced replays; ``analysis``: the
        :class:`~rotorbearing.analysis.settings.AnalysisSettings`.
    """
    params, rtol, lyapunov, analysis = _campaign_preset(name)
    return {"params": json.loads(params), "replay": {"rtol": rtol, "lyapunov": lyapunov}, "analysis": analysis}


def campaign_params(load_case, speed_rpm, preset="default", overrides=None):
    """MultibodyParams of one case (pure).

    Parameters
    ----------
    load_case : {"zero-load", "0.2mpa"}
    speed_rpm : float
        Shaft speed [rpm].
    preset : {"quick", "default"}
    overrides : dict or None
        Further nested parameter tables (e.g. ``{"stave": {"damping_ratio": 0.05}}``).
    """
    from rotorbearing.multibody.params import MultibodyParams, multibody_params_from_dict, read_load_case

    check_choice("load_case", load_case, tuple(LOAD_CASES))
    check_choice("preset", preset, preset_names())
    base = MultibodyParams(load_case=read_load_case(load_case_path(load_case)))
    table = {k: dict(v) for k, v in campaign_preset(preset)["params"].items()}
    table.setdefault("operating", {})["speed_rpm"] = float(speed_rpm)
    for name, sub in (overrides or {}).items():
        if isinstance(sub, dict):
            table.setdefault(name, {}).update(sub)
        else:
            table[name] = sub
    return multibody_params_from_dict(table, where=f"campaign case {load_case} {speed_rpm} rpm", base=base)


def campaign_records(preset="default", speeds_rpm=SPEEDS_RPM, load_cases=tuple(LOAD_CASES), overrides=None):
    """Parameter records of the campaign, validated before anything runs.

    Each record holds what the case function reads (``load_case``, ``speed_rpm``,
    ``preset``, ``overrides``, ``replay``, ``analysis``) and, for the engine's fingerprint,
    everything that changes the result: every resolved parameter (``params``, nested tables of
    MultibodyParams), the preset's replay settings (``replay``) and its analysis settings
    (``analysis``, :meth:`AnalysisSettings.to_dict
    <rotorbearing.analysis.settings.AnalysisSettings.to_dict>`, every value written out). A cached
    case is therefore reused only for the same preset, overrides, parameters and settings
    (:mod:`rotorbearing.sweep.casefile`); the case file stores the record, so every result
    carries the settings that made it.
    """
    import dataclasses

    from rotorbearing.io import to_jsonable

    preset_data = campaign_preset(preset)
    records = []
    for lc in load_cases:
        for n in speeds_rpm:
            params = campaign_params(lc, n, preset, overrides)  # raises on bad input, naming the entry
            rec = {"case_id": f"{lc}_{n:g}rpm", "load_case": lc, "speed_rpm": float(n), "preset": preset,
                   "params": to_jsonable(dataclasses.asdict(params)),
                   "replay": preset_data["replay"], "analysis": preset_data["analysis"].to_dict()}
            if overrides:
                rec["overrides"] = overrides
            records.append(rec)
    if not records:
        raise ParameterError("the campaign has no cases: give at least one speed and one load case")
    return records


def load_comparison_case(record, case_dir):
    """Run one case of the campaign (see the module docstring).

    Returns
    -------
    dict
        :meth:`FIVCaseSummary.to_dict <rotorbearing.fiv.summary.FIVCaseSummary.to_dict>` of the
        case, with its preset (what the sweep engine saves as the case file).
    """
    from rotorbearing.analysis.settings import AnalysisSettings
    from rotorbearing.fiv.case import fiv_case

    preset = record.get("preset", "default")
    params = campaign_params(record["load_case"], record["speed_rpm"], preset, record.get("overrides"))
    defaults = campaign_preset(preset)
    replay = record.get("replay", defaults["replay"])
    analysis = (AnalysisSettings.from_dict(record["analysis"], where=f"case {record.get('case_id')}")
                if "analysis" in record else defaults["analysis"])
    summary = fiv_case(params, case_dir, replay=True, replay_rtol=replay["rtol"], replay_lyapunov=replay["lyapunov"],
                       settings=analysis.fiv, sensor_settings=analysis.sensor, detection_settings=analysis.detection)
    return dataclasses.replace(summary, load_case=record["load_case"], preset=preset).to_dict()


def _case_output_bytes(record) -> float:
    """Estimated output of one case [bytes] (the sweep engine's free-space check)."""
    from rotorbearing.fiv.case import case_output_bytes

    op = record["params"]["operating"]
    return case_output_bytes(op["record_s"], op["sample_rate_hz"])


load_comparison_case.output_bytes = _case_output_bytes

#: Bytes of the figures a campaign writes per case (spectrum, time history, orbit: ~60 kB each
#: measured) and once (the summary figures and the report).
FIGURE_BYTES_PER_CASE, FIGURE_BYTES_FIXED = 200_000.0, 300_000.0
