"""The case specification: model parameters + analysis settings + replays + preset name.

A :class:`CaseSpec` is everything a case's result depends on, frozen and validated; its
:meth:`~CaseSpec.to_dict` is what a result stores and what a cache fingerprints. Presets
(``models/presets/<name>.toml``, read by :func:`rotorbearing.presets.read_preset`) are turned
into specs here: :func:`read_case_preset` validates a preset file (parameter overrides, replays,
analysis settings), :func:`preset_params` builds the parameters of a load case and speed under it,
:meth:`CaseSpec.from_preset` both.

Example
-------
>>> spec = CaseSpec.from_preset("quick", "0.2mpa", 87.0)
>>> spec.params.operating.record_s, spec.analysis.detection.segment_s, spec.replay.lyapunov
(0.05, 0.025, False)
>>> CaseSpec.from_dict(spec.to_dict()) == spec
True
"""

from __future__ import annotations

import dataclasses
import functools
import json
from dataclasses import dataclass, field

from rotorbearing._validation import ParameterError, check_choice, check_real
from rotorbearing.analysis.settings import AnalysisSettings
from rotorbearing.presets import load_case_path, load_cases_by_load, preset_names, preset_path, read_preset
from rotorbearing.reduced.compiled import REPLAY_RTOL

__all__ = ["ReplaySettings", "CaseOutputs", "CasePreset", "CaseSpec", "read_case_preset", "preset_params"]


@dataclass(frozen=True)
class ReplaySettings:
    """The reduced-model replays of a case (:func:`rotorbearing.fiv.replay.replay_reduced`).

    Parameters
    ----------
    enabled : bool
        Run the three replays (recorded, sine-fit and constant normal force).
    rtol : float
        Their relative tolerance, in [1e-13, 1e-2]; :data:`rotorbearing.reduced.compiled.REPLAY_RTOL`.
    lyapunov : bool
        Benettin exponents of the sine-fit and constant-force replays.
    """

    enabled: bool = True
    rtol: float = REPLAY_RTOL
    lyapunov: bool = False

    def __post_init__(self):
        for name in ("enabled", "lyapunov"):
            if not isinstance(getattr(self, name), bool):
                raise ParameterError(f"replay.{name} must be true or false, got {getattr(self, name)!r}")
        check_real("replay.rtol", self.rtol, 1e-13, 1e-2)


@dataclass(frozen=True)
class CaseOutputs:
    """What :func:`rotorbearing.case.run_case` runs besides the model, and what its result keeps.

    Parameters
    ----------
    reference : bool
        Run the constant-friction reference (:func:`rotorbearing.fiv.case.reference_run`). Without it
        the stave-level verdict ``fiv_present`` and the reference's fields are None (a single run, as
        ``rotorbearing simulate`` makes); the measured record and its detection are still judged.
    keep_runs : bool
        The result keeps the model's and the reference's SimulationResults (``result.run``,
        ``result.reference_run``: every recorded signal, e.g. all staves), for callers that need
        more than the summary and the figure signals. Not saved, not part of equality.

    Raises
    ------
    ParameterError
        A value that is not true or false.
    """

    reference: bool = True
    keep_runs: bool = False

    def __post_init__(self):
        for name in ("reference", "keep_runs"):
            if not isinstance(getattr(self, name), bool):
                raise ParameterError(f"outputs.{name} must be true or false, got {getattr(self, name)!r}")


@dataclass(frozen=True)
class CasePreset:
    """A validated preset file (:func:`read_case_preset`).

    Attributes
    ----------
    name : str
    path : str
        Its file.
    description : str
    params_json : str
        The parameter overrides (nested tables of MultibodyParams) as JSON; :meth:`params_table` gives a copy.
    replay : ReplaySettings
    analysis : AnalysisSettings
    """

    name: str
    path: str
    description: str
    params_json: str
    replay: ReplaySettings
    analysis: AnalysisSettings

    def params_table(self) -> dict:
        """The parameter overrides (a fresh copy)."""
        return json.loads(self.params_json)


@functools.lru_cache(maxsize=None)
def read_case_preset(name: str) -> CasePreset:
    """Preset ``name`` (``models/presets/<name>.toml``), every table validated.

    Raises
    ------
    ParameterError
        Unknown preset; an unknown table or key, or a bad value, in the file (the message names
        the key and the file).
    """
    from rotorbearing.io import dataclass_from_dict
    from rotorbearing.multibody.params import multibody_params_from_dict

    data = read_preset(name)  # unknown preset, tables, replay keys
    path = preset_path(name)
    params = data.get("params", {})
    multibody_params_from_dict(params, where=f"{path} [params]")  # unknown sections and keys, bad values
    replay = dataclass_from_dict(ReplaySettings, {"rtol": REPLAY_RTOL, **data.get("replay", {})},
                                 where=f"{path} [replay]")
    analysis = AnalysisSettings.from_dict(data.get("analysis", {}), where=str(path))
    return CasePreset(name=name, path=str(path), description=data.get("description", ""),
                      params_json=json.dumps(params), replay=replay, analysis=analysis)


def preset_params(load_case, speed_rpm, preset="default", overrides=None):
    """MultibodyParams of load case ``load_case`` at ``speed_rpm`` [rpm] under ``preset`` (pure).

    The model's defaults, the load case of ``models/load_cases/<load_case>.toml``, the preset's
    parameter overrides, the speed, then ``overrides`` (further nested tables, e.g.
    ``{"stave": {"damping_ratio": 0.05}}``, merged into the preset's; a record table with another
    ``kind``, e.g. ``{"friction_law": {"kind": "pchip", ...}}`` over a Stribeck law, replaces it; fields of
    a law without a ``kind``, e.g. ``{"friction_law": {"mu0": 0.76}}``, over a mean-speed law go into its
    base law).
    """
    from rotorbearing.multibody.friction_law import merge_law_fields
    from rotorbearing.multibody.params import MultibodyParams, multibody_params_from_dict, read_load_case

    check_choice("load_case", load_case, load_cases_by_load())
    check_choice("preset", preset, preset_names())
    base = MultibodyParams(load_case=read_load_case(load_case_path(load_case)))
    table = {k: dict(v) for k, v in read_case_preset(preset).params_table().items()}
    table.setdefault("operating", {})["speed_rpm"] = float(speed_rpm)
    for name, sub in (overrides or {}).items():
        mine = table.get(name)
        if name == "friction_law" and isinstance(sub, dict) and "kind" not in sub and isinstance(mine, dict):
            table[name] = merge_law_fields(mine, sub)  # coefficients of the preset's law (a mean-speed law's: its base's)
        elif isinstance(sub, dict) and isinstance(mine, dict) and sub.get("kind", mine.get("kind")) == mine.get("kind"):
            mine.update(sub)  # fields of the preset's table (or of its record of the same kind)
        else:
            table[name] = dict(sub) if isinstance(sub, dict) else sub  # a value, or a record of another kind
    return multibody_params_from_dict(table, where=f"case {load_case} {speed_rpm} rpm (preset {preset})", base=base)


@dataclass(frozen=True)
class CaseSpec:
    """One case: what :func:`rotorbearing.case.run_case` runs, and what its result stores.

    Parameters
    ----------
    params : MultibodyParams
        The model (load case, speed and record window included).
    analysis : AnalysisSettings
        Presence rule, sensor chain, detection rule, spectrum settings.
    replay : ReplaySettings
    preset : str or None
        The preset the spec was made from (provenance; None for a spec made by hand).
    outputs : CaseOutputs
        The reference run and what the result keeps.

    Raises
    ------
    ParameterError
        A part of the wrong type, or replays without the reference run (the replays' verdicts are
        judged against the reference's band peak).
    """

    params: object
    analysis: AnalysisSettings = field(default_factory=AnalysisSettings)
    replay: ReplaySettings = field(default_factory=ReplaySettings)
    preset: str | None = None
    outputs: CaseOutputs = field(default_factory=CaseOutputs)

    def __post_init__(self):
        from rotorbearing.multibody.params import MultibodyParams

        if not isinstance(self.params, MultibodyParams):
            raise ParameterError(f"CaseSpec.params must be a MultibodyParams, got {type(self.params).__name__}")
        if not isinstance(self.analysis, AnalysisSettings):
            raise ParameterError(f"CaseSpec.analysis must be an AnalysisSettings, got {type(self.analysis).__name__}")
        if not isinstance(self.replay, ReplaySettings):
            raise ParameterError(f"CaseSpec.replay must be a ReplaySettings, got {type(self.replay).__name__}")
        if self.preset is not None and not isinstance(self.preset, str):
            raise ParameterError(f"CaseSpec.preset must be a name or None, got {self.preset!r}")
        if not isinstance(self.outputs, CaseOutputs):
            raise ParameterError(f"CaseSpec.outputs must be a CaseOutputs, got {type(self.outputs).__name__}")
        if self.replay.enabled and not self.outputs.reference:
            raise ParameterError("CaseSpec: replay.enabled = true needs outputs.reference = true (the replays are "
                                 "judged against the reference's band peak); disable the replays or keep the reference")

    @classmethod
    def from_preset(cls, preset, load_case, speed_rpm, overrides=None, *, outputs=None) -> CaseSpec:
        """The spec of ``load_case`` at ``speed_rpm`` [rpm] under ``preset``: its parameters
        (:func:`preset_params`), analysis settings and replays; ``outputs`` (default
        :class:`CaseOutputs`). Without the reference run the preset's replays are disabled."""
        p = read_case_preset(preset)
        outputs = CaseOutputs() if outputs is None else outputs
        replay = p.replay if getattr(outputs, "reference", True) else dataclasses.replace(p.replay, enabled=False)
        return cls(params=preset_params(load_case, speed_rpm, preset, overrides), analysis=p.analysis,
                   replay=replay, preset=preset, outputs=outputs)

    @property
    def load_case(self) -> str:
        """Name of the load case."""
        return self.params.load_case.name

    @property
    def speed_rpm(self) -> float:
        """Shaft speed [rpm]."""
        return float(self.params.operating.speed_rpm)

    def replace(self, **changes) -> CaseSpec:
        """A copy with fields replaced (validated again)."""
        return dataclasses.replace(self, **changes)

    def to_dict(self) -> dict:
        """JSON-able: ``preset``, ``params`` (every parameter, nested tables), ``analysis``, ``replay``, and
        ``outputs`` when it is not the default (so that the stored specs and cache fingerprints of the
        default, reference-run cases are those written before the option existed)."""
        from rotorbearing.io import to_jsonable

        out = {"preset": self.preset, "params": to_jsonable(self.params.to_dict()),
               "analysis": self.analysis.to_dict(), "replay": dataclasses.asdict(self.replay)}
        if self.outputs != CaseOutputs():
            out["outputs"] = dataclasses.asdict(self.outputs)
        return out

    @classmethod
    def from_dict(cls, data, *, where: str = "case spec") -> CaseSpec:
        """Inverse of :meth:`to_dict`; unknown keys raise ParameterError naming them and ``where``."""
        from rotorbearing.io import dataclass_from_dict
        from rotorbearing.multibody.params import multibody_params_from_dict

        if not isinstance(data, dict):
            raise ParameterError(f"{where}: expected a table, got {type(data).__name__}")
        allowed = ["analysis", "outputs", "params", "preset", "replay"]
        unknown = sorted(set(data) - set(allowed))
        if unknown:
            raise ParameterError(f"{where}: unknown key(s) {unknown}; allowed: {allowed}")
        return cls(params=multibody_params_from_dict(data.get("params", {}), where=f"{where} [params]"),
                   analysis=AnalysisSettings.from_dict(data.get("analysis", {}), where=where),
                   replay=dataclass_from_dict(ReplaySettings, data.get("replay", {}), where=f"{where} [replay]"),
                   preset=data.get("preset"),
                   outputs=dataclass_from_dict(CaseOutputs, data.get("outputs", {}), where=f"{where} [outputs]"))
