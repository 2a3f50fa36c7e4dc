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

Under the run-down protocol (the preset's ``[ensemble] protocol = "rundown"``,
:attr:`~rotorbearing.case.ensemble.EnsembleSettings.protocol`) the engine's records are chains
instead (:func:`rundown_chains`): realization i of every speed of one load case, 141 -> 22 rpm,
run by :func:`load_comparison_chain` with each speed starting from the previous speed's final
state (:func:`rotorbearing.case.rundown.run_rundown`); :func:`expand_chains` turns the chains'
outcomes back into one outcome per case record, so that everything after the run reads the same
per-case results under either protocol.
"""

from __future__ import annotations

import copy
import dataclasses
from pathlib import Path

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
    "rundown_chains",
    "chain_id",
    "prefix_ids",
    "load_comparison_chain",
    "expand_chains",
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


def campaign_ensemble(preset="default", realizations=None, base_seed=None, protocol=None) -> EnsembleSettings:
    """The ensemble settings of ``preset`` (its ``[ensemble]`` table), with ``realizations``,
    ``base_seed`` and ``protocol`` replacing the preset's when given (validated by
    :class:`~rotorbearing.case.ensemble.EnsembleSettings`: whole numbers, [1, 10000] and >= 0;
    ``"rest"`` or ``"rundown"``)."""
    settings = preset_ensemble(preset)
    given = {k: v for k, v in (("realizations", realizations), ("base_seed", base_seed), ("protocol", protocol))
             if v is not None}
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


def prefix_ids(record, prefix) -> dict:
    """``record`` with its case and ensemble ids prefixed by ``prefix + "_"`` (in place; returned).

    For studies that run the campaign's records under several variants in one sweep folder (a
    hypothesis, a parameter point): the case ids stay unique, and the ensemble id (hence the run-down
    family, :func:`rundown_chains`) keeps the variant, so that one chain never mixes two variants.
    """
    record["case_id"] = f"{prefix}_{record['case_id']}"
    record["ensemble_id"] = f"{prefix}_{record['ensemble_id']}"
    return record


def _family(record) -> str:
    """The record's ensemble id without its speed: the case family a run-down chains (``"zero-load"``,
    ``"H1_0.2mpa"``)."""
    eid, suffix = record.get("ensemble_id", record["case_id"]), f"_{float(record['speed_rpm']):g}rpm"
    if not eid.endswith(suffix):
        raise ParameterError(f"case {record['case_id']}: ensemble id {eid!r} does not end with its speed {suffix!r}")
    return eid[: -len(suffix)]


def chain_id(record) -> str:
    """Id of the run-down chain that holds case ``record``: ``"<family>_rundown_r<i>"`` (:func:`rundown_chains`)."""
    index = int(record["realization"]["index"]) if "realization" in record else 0
    return f"{_family(record)}_rundown_r{index}"


def rundown_chains(records) -> list:
    """The engine's records of the run-down protocol: one chain per case family and realization (pure).

    A family is the records that differ only in their speed (same load case, preset, overrides,
    hypothesis: the ensemble id without its speed). Realization i of a family, its speeds in
    descending order (the paper's run-down, 141 -> 22 rpm), is one chain record
    ``{"case_id": "<family>_rundown_r<i>", "chain": [case records]}``; every case record after the
    first has ``params.operating.start = "previous"`` (what its spec will say), so that the chain's
    fingerprint covers every case, its parameters, draws and place in the chain: a cached chain is
    reused only for the same chain.

    Raises
    ------
    ParameterError
        Two records of one family and realization at the same speed.
    """
    families = {}
    for rec in records:
        families.setdefault(chain_id(rec), []).append(rec)
    chains = []
    for cid, recs in families.items():
        recs = sorted(recs, key=lambda r: -float(r["speed_rpm"]))
        speeds = [float(r["speed_rpm"]) for r in recs]
        if len(set(speeds)) != len(speeds):
            raise ParameterError(f"run-down {cid}: a speed appears twice in {speeds}")
        subs = [copy.deepcopy(r) for r in recs]
        for r in subs[1:]:
            r["params"]["operating"]["start"] = "previous"
        chains.append({"case_id": cid, "chain": subs})
    return chains


def load_comparison_chain(record, case_dir):
    """Run one run-down chain (:func:`rundown_chains`): its cases in order, each from the previous case's
    final state (:func:`rotorbearing.case.rundown.run_rundown`), each case's signals written to
    ``case_dir/<case id>/signals.npz``.

    Returns
    -------
    dict
        ``{"chain": [...]}``: per case what :func:`load_comparison_case` returns, with its
        ``"case_id"`` and ``"protocol": {"chain", "started_from"}`` (``"rest"`` for the first case, and for a case after
        a failed one, else ``"previous"``).
    """
    from rotorbearing.case.rundown import run_rundown

    pairs = [record_spec(r, with_draws=True) for r in record["chain"]]
    run = run_rundown([spec for spec, _ in pairs], start="previous")
    cases = []
    for sub, (_, draws), result, started in zip(record["chain"], pairs, run.results, run.started_from):
        result.save_signals(Path(case_dir) / sub["case_id"])
        out = result.to_dict()
        if draws is not None:
            out["realization"] = dataclasses.asdict(draws)
        out["case_id"] = sub["case_id"]
        out["protocol"] = {"chain": record["case_id"], "started_from": started}
        cases.append(out)
    return {"chain": cases}


def expand_chains(records, chains, outcomes) -> list:
    """One outcome per case record, in the order of ``records``, from the chains' outcomes (pure).

    Each case gets its chain's status, its own summary (None when the chain failed: then every case
    of it carries the chain's error) and an equal share of the chain's wall time.
    """
    by_case = {}
    for chain, o in zip(chains, outcomes):
        subs = (o.summary or {}).get("chain") or [None] * len(chain["chain"])
        share = o.wall_time_s / max(len(chain["chain"]), 1)
        for rec, summary in zip(chain["chain"], subs):
            by_case[rec["case_id"]] = dataclasses.replace(o, case_id=rec["case_id"], summary=summary,
                                                          wall_time_s=share)
    return [by_case[r["case_id"]] for r in records]


def _case_output_bytes(record) -> float:
    """Estimated output of one case [bytes] (the sweep engine's free-space check)."""
    from rotorbearing.fiv.case import case_output_bytes

    op = record["params"]["operating"]
    return case_output_bytes(op["record_s"], op["sample_rate_hz"])


load_comparison_case.output_bytes = _case_output_bytes
load_comparison_chain.output_bytes = lambda record: sum(_case_output_bytes(r) for r in record["chain"])

#: Bytes of the figures a campaign writes per case (spectrum, time history, orbit: ~60 kB each
#: measured) and once (the summary figures and the report).
FIGURE_BYTES_PER_CASE, FIGURE_BYTES_FIXED = 200_000.0, 300_000.0
