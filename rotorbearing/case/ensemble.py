"""An ensemble of seeded realizations of one case, run through :func:`rotorbearing.case.run_case`.

A stave in stick-slip is chaotic: one record of a case is one draw of its verdicts, and a
different start gives a different band peak, prominence and detection. An ensemble runs the
same :class:`~rotorbearing.case.spec.CaseSpec` ``n`` times with what the rig does not control
drawn afresh for each realization, and reports the verdicts as a detection probability with
its Wilson interval and the metrics as means with Student-t intervals
(:mod:`rotorbearing.analysis.stats`).

What varies per realization (:class:`EnsembleSettings`, :func:`realization_spec`)

- the start-up: the ramp duration ``operating.ramp_s`` scaled by ``1 + u``, u uniform in
  ``[-ramp_jitter, ramp_jitter]``. The rig's start-up is not reproducible to a few per cent; in
  the model it changes the whole trajectory, so that the stave's state at the start of the
  record (its initial state for the recorded window) differs between realizations at no
  extra cost. A run that starts at speed (``ramp_s = 0``) gets no such variation;
- the start of the record, i.e. the shaft phase and the time into the motion at which it starts:
  ``operating.settle_s`` plus an offset uniform in ``[0, start_offset_max_s]`` (the simulated
  time grows by at most that much);
- the unbalance phase ``load_case.unbalance_phase_rad``, uniform in [-pi, pi), when the load
  case has an unbalance (``unbalance_kg_m > 0`` or a balance grade,
  :func:`rotorbearing.multibody.loads.unbalance_kg_m`; without one it has no effect and is kept).

A direct perturbation of the staves' initial displacements would need a parameter of the
multibody model (the staves start at rest, or at their static friction deflection for a run
started at speed); it is not one of the varied quantities.

Seeds. Realization ``i`` of base seed ``s`` draws from ``numpy.random.SeedSequence(s,
spawn_key=(i,))`` (:func:`realization_seed`): reproducible, independent between realizations,
and independent of the ensemble size, so that a larger ensemble keeps the first realizations.

Example
-------
>>> from rotorbearing.case import CaseSpec
>>> spec = CaseSpec.from_preset("quick", "0.2mpa", 87.0)
>>> ens = run_ensemble(spec, EnsembleSettings(realizations=8, base_seed=1))     # doctest: +SKIP
>>> ens.summary()["detection_probability"]                                     # doctest: +SKIP
{'successes': 0, 'trials': 8, 'estimate': 0.0, 'ci95': [0.0, 0.324...]}
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from rotorbearing._validation import ParameterError, check_choice, check_real
from rotorbearing.analysis.stats import detection_probability, mean_interval
from rotorbearing.case.result import CaseResult
from rotorbearing.case.run import run_case
from rotorbearing.case.spec import CaseSpec
from rotorbearing.multibody.loads import unbalance_kg_m

__all__ = ["PROTOCOLS", "EnsembleSettings", "Realization", "EnsembleResult", "realization_seed", "realization_spec",
           "run_ensemble", "bearing_friction_coefficient", "ensemble_summary", "reference_records",
           "preset_ensemble", "realization_record", "realization_from_record", "mean_entry", "probability_entry"]


#: How a campaign's realizations are run (:attr:`EnsembleSettings.protocol`).
PROTOCOLS = ("rest", "rundown")


@dataclass(frozen=True)
class EnsembleSettings:
    """How many realizations, from which seed, and how much each varies.

    Parameters
    ----------
    realizations : int
        Number of realizations n, 1 ... 10000 (default 8).
    base_seed : int
        Seed of the ensemble, >= 0 (default 0).
    ramp_jitter : float
        Relative half-width of the start-up ramp's variation, in [0, 0.5] (default 0.05).
    start_offset_max_s : float
        Largest delay of the record's start [s], in [0, 10] (default 0.005: several periods of
        the 0.7-1.4 kHz stave motion; sampling the shaft phase needs up to a revolution,
        60 / n_rpm s).
    protocol : {"rest", "rundown"}
        How the realizations of a campaign are run (:data:`PROTOCOLS`): ``"rest"``, every case on its
        own from the static equilibrium at rest; ``"rundown"``, the rig's protocol
        (:mod:`rotorbearing.case.rundown`): realization i of every speed of one load case is one
        run-down chain, 141 -> 22 rpm, each speed starting from the previous speed's final state
        (the campaign's :func:`~rotorbearing.campaign.load_comparison.rundown_chains`). Not part of a
        realization's draws: the draws of realization i are the same under both.
    """

    realizations: int = 8
    base_seed: int = 0
    ramp_jitter: float = 0.05
    start_offset_max_s: float = 0.005
    protocol: str = "rest"

    def __post_init__(self):
        for name, lo, hi in (("realizations", 1, 10_000), ("base_seed", 0, 2**63 - 1)):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or not lo <= v <= hi:
                raise ParameterError(f"ensemble.{name} must be a whole number in [{lo}, {hi}], got {v!r}")
        check_real("ensemble.ramp_jitter", self.ramp_jitter, 0.0, 0.5)
        check_real("ensemble.start_offset_max_s", self.start_offset_max_s, 0.0, 10.0)
        check_choice("ensemble.protocol", self.protocol, PROTOCOLS)


@dataclass(frozen=True)
class Realization:
    """What one realization drew.

    Attributes
    ----------
    index : int
    seed : int
        The realization's own seed (:func:`realization_seed`).
    ramp_s, settle_s : float
        Its start-up ramp and settling time [s].
    unbalance_phase_rad : float
        Its unbalance phase [rad] (the spec's own when the load case has no unbalance).
    """

    index: int
    seed: int
    ramp_s: float
    settle_s: float
    unbalance_phase_rad: float


def realization_seed(base_seed, index) -> int:
    """Seed of realization ``index`` of the ensemble ``base_seed``: the first 64-bit word of
    ``SeedSequence(base_seed, spawn_key=(index,))`` (reproducible on every machine)."""
    return int(np.random.SeedSequence(int(base_seed), spawn_key=(int(index),)).generate_state(1, np.uint64)[0])


def realization_spec(spec: CaseSpec, settings: EnsembleSettings, index: int) -> tuple[CaseSpec, Realization]:
    """The spec of realization ``index`` of ``spec`` under ``settings``, and what it drew (pure)."""
    seed = realization_seed(settings.base_seed, index)
    rng = np.random.default_rng(seed)
    u_ramp, u_start, u_phase = rng.random(3)
    op, lc = spec.params.operating, spec.params.load_case
    ramp = op.ramp_s * (1.0 + settings.ramp_jitter * (2.0 * u_ramp - 1.0))
    settle = op.settle_s + settings.start_offset_max_s * u_start
    phase = -math.pi + 2.0 * math.pi * u_phase if unbalance_kg_m(spec.params) > 0.0 else lc.unbalance_phase_rad
    params = dataclasses.replace(
        spec.params, operating=dataclasses.replace(op, ramp_s=float(ramp), settle_s=float(settle)),
        load_case=dataclasses.replace(lc, unbalance_phase_rad=float(phase)))
    return spec.replace(params=params), Realization(int(index), seed, float(ramp), float(settle), float(phase))


def preset_ensemble(name: str) -> EnsembleSettings:
    """The ensemble settings of preset ``name``: its ``[ensemble]`` table, validated.

    ``models/presets/<name>.toml`` declares ``realizations``, ``base_seed``, ``ramp_jitter``,
    ``start_offset_max_s`` and ``protocol`` (the fields of :class:`EnsembleSettings`); a missing key takes the
    field's default, an unknown one is an error naming the file.

    Raises
    ------
    ParameterError
        Unknown preset, unknown key or a value out of range (naming the file and the field).

    Examples
    --------
    >>> preset_ensemble("quick").realizations >= 1
    True
    """
    from rotorbearing.io import dataclass_from_dict
    from rotorbearing.presets import preset_path, read_preset

    table = read_preset(name).get("ensemble", {})
    return dataclass_from_dict(EnsembleSettings, dict(table), where=f"{preset_path(name)} [ensemble]")


def realization_record(settings: EnsembleSettings, index: int) -> dict:
    """What a case record holds of realization ``index`` of ``settings`` (JSON-ready).

    ``{"index", "seed", "base_seed", "ramp_jitter", "start_offset_max_s"}``: everything the
    realization's draws depend on (not the ensemble size, so that a larger ensemble reuses the
    cached realizations of a smaller one), the seed written out so that a cached case file says
    which draw it holds and its fingerprint changes with it.
    """
    if isinstance(index, bool) or not isinstance(index, (int, np.integer)) or not 0 <= index < settings.realizations:
        raise ParameterError(f"realization index must be a whole number in [0, {settings.realizations - 1}], "
                             f"got {index!r}")
    return {"index": int(index), "seed": realization_seed(settings.base_seed, index),
            "base_seed": int(settings.base_seed), "ramp_jitter": float(settings.ramp_jitter),
            "start_offset_max_s": float(settings.start_offset_max_s)}


def realization_from_record(spec: CaseSpec, record: dict, *, where: str = "realization") -> tuple[CaseSpec, Realization]:
    """Inverse of :func:`realization_record` applied to ``spec``: the realization's spec and draws.

    Raises
    ------
    ParameterError
        A missing or unknown key, a bad value, or a ``seed`` that is not the one of
        ``(base_seed, index)`` (a record edited by hand or written by other code).
    """
    keys = {"index", "seed", "base_seed", "ramp_jitter", "start_offset_max_s"}
    if not isinstance(record, dict) or set(record) != keys:
        got = sorted(record) if isinstance(record, dict) else type(record).__name__
        raise ParameterError(f"{where}: expected the keys {sorted(keys)}, got {got}")
    index = record["index"]
    if isinstance(index, bool) or not isinstance(index, (int, np.integer)) or index < 0:
        raise ParameterError(f"{where}.index must be a whole number >= 0, got {index!r}")
    settings = EnsembleSettings(realizations=int(index) + 1, base_seed=record["base_seed"],
                                ramp_jitter=record["ramp_jitter"], start_offset_max_s=record["start_offset_max_s"])
    expected = realization_seed(settings.base_seed, index)
    if record["seed"] != expected:
        raise ParameterError(f"{where}.seed = {record['seed']!r} is not the seed of base_seed "
                             f"{settings.base_seed}, index {index} ({expected})")
    return realization_spec(spec, settings, int(index))


def bearing_friction_coefficient(result: CaseResult) -> float | None:
    """Bearing-level friction coefficient of a case, as the rig measured Table 1 [-].

    ``mu_b = mean friction torque / (R x mean total normal force)`` over the record: the torque
    the journal's friction exerts over the journal radius R times the mean sum of the segment
    normal forces, the rig's Table 1 quantity. None when the case did not complete.
    """
    s = result.summary
    if s.friction_torque_mean_n_m is None or s.normal_force_total is None:
        return None
    n = s.normal_force_total.mean_n
    if n is None or not n > 0:
        return None
    return float(s.friction_torque_mean_n_m) / (result.spec.params.shaft.radius_m * float(n))


def mean_entry(values) -> dict | None:
    """The summary entry of a per-realization quantity: :meth:`mean_interval(values).to_dict()
    <rotorbearing.analysis.stats.MeanInterval.to_dict>` (``mean``, ``ci95``, ``std``, ``n``) over the
    finite values, None when no realization provides one (None and NaN left out)."""
    vals = [v for v in values if v is not None and math.isfinite(v)]
    return None if not vals else mean_interval(vals).to_dict()


def probability_entry(flags) -> dict | None:
    """The summary entry of a verdict's probability over realizations: :func:`detection_probability
    <rotorbearing.analysis.stats.detection_probability>` of ``flags`` (bool or None per realization, None
    not judged) as ``{"successes", "trials", "estimate", "ci95"}``; None when no realization was judged."""
    flags = list(flags)
    return None if not any(f is not None for f in flags) else detection_probability(flags).to_dict()


def ensemble_summary(results) -> dict:
    """Verdict statistics of an ensemble's results (pure).

    Returns
    -------
    dict
        ``realizations`` (n), ``completed`` (cases judged), ``detection_probability`` and
        ``fiv_present_probability`` (``successes``, ``trials``, ``estimate``, ``ci95``: Wilson),
        ``reference_detection_probability`` (the rule on the constant-friction references,
        a false-alarm estimate), and as ``mean``, ``ci95``, ``std``, ``n`` (Student t):
        ``band_peak_m_s2`` (stave band peak), ``measured_band_peak_m_s2``,
        ``detection_prominence_db``, ``detection_band_amplitude_m_s2`` (the amplitude rule's band
        amplitude of the measured record, the quantity of the paper's Fig 11) and
        ``bearing_friction_coefficient``. An entry is None
        when no realization provides it.
    """
    results = list(results)
    s = [r.summary for r in results]
    return {
        "realizations": len(results),
        "completed": sum(1 for r in results if r.success),
        "detection_probability": probability_entry([x.detected for x in s]),
        "fiv_present_probability": probability_entry([x.fiv_present for x in s]),
        "reference_detection_probability": probability_entry([x.reference_detected for x in s]),
        "band_peak_m_s2": mean_entry([x.band_peak_m_s2 for x in s]),
        "measured_band_peak_m_s2": mean_entry([x.measured_band_peak_m_s2 for x in s]),
        "detection_prominence_db": mean_entry([x.detection_prominence_db for x in s]),
        "detection_band_amplitude_m_s2": mean_entry([x.detection_band_amplitude_m_s2 for x in s]),
        "bearing_friction_coefficient": mean_entry([bearing_friction_coefficient(r) for r in results]),
    }


def reference_records(results) -> list:
    """The measured records of the cases' constant-friction references, ``[(t_s, acceleration_m_s2), ...]``.

    Records without FIV by construction, for the rule's false-alarm rate
    (:func:`rotorbearing.analysis.detection.false_alarm_rate`); cases without a measured
    reference record (a failed run, a record too short to measure) are left out.
    """
    out = []
    for r in results:
        sig = r.signals or {}
        if "reference_measured_t" in sig and "reference_measured_acceleration" in sig:
            out.append((sig["reference_measured_t"], sig["reference_measured_acceleration"]))
    return out


@dataclass(frozen=True)
class EnsembleResult:
    """The realizations of one case and their statistics.

    Attributes
    ----------
    spec : CaseSpec
        The case every realization varies.
    settings : EnsembleSettings
    realizations : tuple of Realization
    results : tuple of CaseResult
        One per realization, in order.
    """

    spec: CaseSpec
    settings: EnsembleSettings
    realizations: tuple
    results: tuple

    def summary(self) -> dict:
        """:func:`ensemble_summary` of the results, with the settings and what each realization drew."""
        return {**ensemble_summary(self.results), "settings": dataclasses.asdict(self.settings),
                "draws": [dataclasses.asdict(r) for r in self.realizations]}


def run_ensemble(spec: CaseSpec, settings: EnsembleSettings | None = None, *, map_fn=map) -> EnsembleResult:
    """Run ``settings.realizations`` seeded realizations of ``spec`` through :func:`run_case`.

    Parameters
    ----------
    spec : CaseSpec
    settings : EnsembleSettings or None
        Default :class:`EnsembleSettings`.
    map_fn : callable
        ``map_fn(run_case, specs)`` runs the realizations (default the built-in ``map``; an
        executor's ``map`` runs them in parallel with the same results, each being a pure
        function of its spec).

    Returns
    -------
    EnsembleResult
    """
    if not isinstance(spec, CaseSpec):
        raise ParameterError(f"run_ensemble: spec must be a CaseSpec, got {type(spec).__name__}")
    settings = EnsembleSettings() if settings is None else settings
    if not isinstance(settings, EnsembleSettings):
        raise ParameterError(f"run_ensemble: settings must be an EnsembleSettings, got {type(settings).__name__}")
    pairs = [realization_spec(spec, settings, i) for i in range(settings.realizations)]
    results = tuple(map_fn(run_case, [p[0] for p in pairs]))
    return EnsembleResult(spec=spec, settings=settings, realizations=tuple(p[1] for p in pairs), results=results)
