"""The load comparison campaign: its records, presets and one case (issue 4).

A case is a pure function of its record ``{"case_id", "load_case", "speed_rpm",
"preset"}`` (see :func:`campaign_records`): :func:`load_comparison_case` builds the
parameters of the record and runs :func:`rotorbearing.fiv.case.fiv_case` (multibody run,
constant-friction reference, FIV metrics, reduced replays), returning the case file's
JSON dict (:meth:`rotorbearing.fiv.summary.FIVCaseSummary.to_dict`).
"""

from __future__ import annotations

import dataclasses

from rotorbearing._validation import ParameterError, check_choice
from rotorbearing.reduced.compiled import REPLAY_RTOL

__all__ = [
    "SPEEDS_RPM",
    "LOAD_CASES",
    "PRESETS",
    "campaign_params",
    "campaign_records",
    "load_comparison_case",
]

#: The paper's negative-slope speed points (Table 1, section 2.3) [rpm].
SPEEDS_RPM = (22.0, 27.0, 33.0, 43.0, 54.0, 87.0, 141.0)

#: Load cases: name -> specific bearing pressure [Pa] (models/load_cases/).
LOAD_CASES = {"zero-load": 0.0, "0.2mpa": 0.2e6}

#: Presets: parameter overrides (nested tables of MultibodyParams), replay settings and, where the
#: record is shorter than the default detection rule needs, detection settings
#: (:class:`rotorbearing.analysis.detection.DetectionSettings` fields). The quick preset's 0.05 s
#: record holds one 0.05 s Welch segment, not the two the rule needs; 0.025 s segments (40 Hz
#: resolution, three half-overlapping averages) still resolve the 1.1-1.6 kHz band and its 400 Hz flanks.
PRESETS = {
    "quick": {
        "params": {
            "shaft": {"n_elements": 10},
            "stern_bearing": {"n_segments": 4},
            "operating": {"ramp_s": 0.02, "settle_s": 0.02, "record_s": 0.05, "sample_rate_hz": 20000.0},
        },
        "replay_rtol": REPLAY_RTOL,
        "replay_lyapunov": False,
        "detection": {"segment_s": 0.025},
    },
    "default": {
        "params": {
            "operating": {"ramp_s": 0.05, "settle_s": 0.05, "record_s": 0.2, "sample_rate_hz": 20000.0},
        },
        "replay_rtol": REPLAY_RTOL,
        "replay_lyapunov": True,
    },
}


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
    from rotorbearing.multibody.params import LoadCase, MultibodyParams, multibody_params_from_dict

    check_choice("load_case", load_case, tuple(LOAD_CASES))
    check_choice("preset", preset, tuple(PRESETS))
    base = MultibodyParams(load_case=LoadCase(name=load_case, bearing_pressure_pa=LOAD_CASES[load_case]))
    table = {k: dict(v) for k, v in PRESETS[preset]["params"].items()}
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
    ``preset``, ``overrides``) and, for the engine's fingerprint, everything that changes
    the result: every resolved parameter (``params``, nested tables of MultibodyParams) and
    the preset's replay settings (``replay``). A cached case is therefore reused only for the
    same preset, overrides and parameters (:mod:`rotorbearing.sweep.casefile`).
    """
    import dataclasses

    from rotorbearing.io import to_jsonable

    records = []
    for lc in load_cases:
        for n in speeds_rpm:
            params = campaign_params(lc, n, preset, overrides)  # raises on bad input, naming the entry
            rec = {"case_id": f"{lc}_{n:g}rpm", "load_case": lc, "speed_rpm": float(n), "preset": preset,
                   "params": to_jsonable(dataclasses.asdict(params)),
                   "replay": {k: v for k, v in PRESETS[preset].items() if k != "params"}}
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
    from rotorbearing.analysis.detection import DetectionSettings
    from rotorbearing.fiv.case import fiv_case

    preset = record.get("preset", "default")
    params = campaign_params(record["load_case"], record["speed_rpm"], preset, record.get("overrides"))
    summary = fiv_case(params, case_dir, replay=True, replay_rtol=PRESETS[preset]["replay_rtol"],
                       replay_lyapunov=PRESETS[preset]["replay_lyapunov"],
                       detection_settings=DetectionSettings(**PRESETS[preset].get("detection", {})))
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
