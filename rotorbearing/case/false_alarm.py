"""False-alarm rate and detection power of the declared detection rules, measured on ensembles.

Each detection rule (:mod:`rotorbearing.analysis.detection`: band
prominence, band amplitude over the rig's noise floor) is declared with its margin in the preset
files before any study runs; this module measures, for each rule at its declared margin,

- the **false-alarm rate**: the share of records without FIV on which the rule fires. The records
  are the measured records of the constant-friction references of every realization (the same
  loads, mean friction and start-up, no negative slope: no FIV by construction);
- the **detection power**: the share of records with FIV on which it fires. The records are the
  measured records of the realizations whose stave-level verdict says FIV is present
  (``fiv_present``: the stave's band peak against its constant-friction reference); the
  share over all realizations (``firing``) is reported too;

each as k of n with its Wilson 95 % interval (:func:`rotorbearing.analysis.stats.wilson_interval`),
and whether the false-alarm rate meets the requirement (at most ``max_false_alarm``, 5 %):
``"yes"`` when the whole interval is at or below it, ``"no"`` when it lies wholly above, else
``"undecided"`` (k = 0 of n gives an upper end ``z^2 / (n + z^2)``, at most 5 % from n = 73).

Both rules are applied to the same records (:func:`rotorbearing.analysis.detection.detect`
reads them once), so the two rules are compared on the same draws. The per-record statistics
(prominence [dB], band amplitude [m/s^2]) are kept, so that the sensitivity to a margin or to the
assumed noise floor is explicit: every threshold between the largest reference value and the
smallest FIV value separates the two sets alike.

:func:`rule_rates` is pure (records in, rates out); :func:`measure_false_alarms` runs the
ensembles of a preset's cases (:func:`rotorbearing.case.ensemble.run_ensemble`, replays off: the
rates need only the measured records) and applies it.

Example
-------
>>> import numpy as np
>>> t = np.arange(4000) / 2e4
>>> rng = np.random.default_rng(0)
>>> quiet = [(t, 1e-3 * rng.standard_normal(t.size)) for _ in range(3)]
>>> loud = [(t, 5.0 * np.sin(2 * np.pi * 1360.0 * t) + 1e-3 * rng.standard_normal(t.size))] * 2
>>> res = rule_rates(quiet, loud)
>>> res.rule("amplitude").false_alarm.successes, res.rule("amplitude").power.successes
(0, 2)
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from rotorbearing._validation import ParameterError, check_real
from rotorbearing.analysis.detection import RULES, DetectionSettings, detect
from rotorbearing.analysis.stats import Proportion, detection_probability

__all__ = ["RuleRates", "FalseAlarmStudy", "rule_rates", "rates_from_statistics", "case_records",
           "measure_false_alarms"]

#: The requirement on a declared rule: its false-alarm rate is at most 5 %.
MAX_FALSE_ALARM = 0.05


def _proportion(flags) -> Proportion | None:
    """The share of records a rule fired on, with its interval; None without records."""
    flags = [bool(f) for f in flags]
    return detection_probability(flags) if flags else None


@dataclass(frozen=True)
class RuleRates:
    """One rule's false-alarm rate and detection power at its declared margin.

    Attributes
    ----------
    rule : str
        ``"prominence"`` or ``"amplitude"``.
    description : str
        The rule at its declared margin (:meth:`DetectionSettings.describe`).
    false_alarm : Proportion
        Firings on the reference records (no FIV), Wilson interval.
    power : Proportion or None
        Firings on the records with FIV present; None without such records.
    firing : Proportion or None
        Firings on all FIV-model records (FIV present or not); None without FIV-model records.
    meets_requirement : str
        ``"yes"``, ``"no"`` or ``"undecided"``: the false-alarm interval against ``max_false_alarm``.
    reference_values, fiv_values : tuple of float
        The rule's statistic on each reference record and each record with FIV present:
        prominence [dB] or band amplitude [m/s^2].
    """

    rule: str
    description: str
    false_alarm: Proportion
    power: Proportion | None
    firing: Proportion | None
    meets_requirement: str
    reference_values: tuple
    fiv_values: tuple

    def to_dict(self) -> dict:
        """JSON-ready, with the largest reference value and the smallest FIV value (the threshold
        window in which the verdicts do not change)."""
        return {"rule": self.rule, "description": self.description, "false_alarm": self.false_alarm.to_dict(),
                "power": None if self.power is None else self.power.to_dict(),
                "firing": None if self.firing is None else self.firing.to_dict(),
                "meets_requirement": self.meets_requirement,
                "reference_max": max(self.reference_values), "fiv_min": min(self.fiv_values, default=None),
                "reference_values": list(self.reference_values), "fiv_values": list(self.fiv_values)}


@dataclass(frozen=True)
class FalseAlarmStudy:
    """The rates of both rules on one set of records.

    Attributes
    ----------
    settings : DetectionSettings
        The declared rules.
    max_false_alarm : float
        The requirement [-].
    rules : tuple of RuleRates
        One per rule of :data:`rotorbearing.analysis.detection.RULES`.
    cases : tuple of dict
        Per case (when measured by :func:`measure_false_alarms`): ``load_case``, ``speed_rpm``,
        ``realizations`` and, per rule, the case's own false alarms and firings (k, n).
    """

    settings: DetectionSettings
    max_false_alarm: float
    rules: tuple
    cases: tuple = ()

    def rule(self, name) -> RuleRates:
        """The :class:`RuleRates` of rule ``name``."""
        for r in self.rules:
            if r.rule == name:
                return r
        raise ParameterError(f"rule must be one of {list(RULES)}, got {name!r}")

    def to_dict(self) -> dict:
        """JSON-ready."""
        return {"settings": dataclasses.asdict(self.settings), "max_false_alarm": self.max_false_alarm,
                "rules": {r.rule: r.to_dict() for r in self.rules}, "cases": list(self.cases)}


def _judge(records, settings):
    out = []
    for t, x in records:
        out.append(detect(np.asarray(t, dtype=float), np.asarray(x, dtype=float), settings))
    return out


def _statistic(stats, rule):
    """The rule's statistic of a record's (prominence [dB], band amplitude [m/s^2])."""
    return float(stats[0] if rule == "prominence" else stats[1])


def rule_rates(reference_records, fiv_records, settings=None, *, fiv_present=None,
               max_false_alarm=MAX_FALSE_ALARM) -> FalseAlarmStudy:
    """False-alarm rate and detection power of each declared rule on given records (pure).

    Parameters
    ----------
    reference_records : iterable of (t_s, signal)
        Measured records without FIV [s], [m/s^2]; at least one.
    fiv_records : iterable of (t_s, signal)
        Measured records of the FIV model [s], [m/s^2] (may be empty).
    settings : DetectionSettings or None
        The declared rules and margins (default :class:`DetectionSettings`).
    fiv_present : sequence of bool or None, optional
        Per FIV record, whether FIV is present (stave-level verdict); records with False or
        None count in ``firing`` only. Default: all present.
    max_false_alarm : float
        The requirement, in [0, 1] (default 0.05).

    Returns
    -------
    FalseAlarmStudy

    Raises
    ------
    ParameterError
        No reference record, a record the rules cannot judge, ``fiv_present`` of another length.
    """
    s = _settings(settings, max_false_alarm)
    stats = [(d.prominence_db, d.band_amplitude_m_s2) for d in _judge(reference_records, s)]
    if not stats:
        raise ParameterError("reference_records: no reference record given")
    fiv = [(d.prominence_db, d.band_amplitude_m_s2) for d in _judge(fiv_records, s)]
    return rates_from_statistics(stats, fiv, s, fiv_present=fiv_present, max_false_alarm=max_false_alarm)


def _settings(settings, max_false_alarm) -> DetectionSettings:
    """The declared rules (default :class:`DetectionSettings`), both arguments checked."""
    s = DetectionSettings() if settings is None else settings
    if not isinstance(s, DetectionSettings):
        raise ParameterError(f"settings must be a DetectionSettings, got {type(s).__name__}")
    check_real("max_false_alarm", max_false_alarm, 0.0, 1.0)
    return s


def rates_from_statistics(reference_stats, fiv_stats, settings=None, *, fiv_present=None,
                          max_false_alarm=MAX_FALSE_ALARM) -> FalseAlarmStudy:
    """:func:`rule_rates` from the records' stored statistics instead of the records (pure).

    For results that keep each record's detection statistics but not the record, e.g. a campaign's
    case files (``detection_prominence_db``, ``detection_band_amplitude_m_s2`` and their
    ``reference_`` twins): each rule's verdict is :meth:`DetectionSettings.fires
    <rotorbearing.analysis.detection.DetectionSettings.fires>` on them, the decision
    :func:`~rotorbearing.analysis.detection.detect` makes, so the rates equal :func:`rule_rates` on
    the records (test).

    Parameters
    ----------
    reference_stats : iterable of (float, float)
        Per record without FIV: (prominence [dB], band amplitude [m/s^2]); at least one.
    fiv_stats : iterable of (float, float)
        The same for each record of the FIV model (may be empty).
    settings, fiv_present, max_false_alarm
        As for :func:`rule_rates`.

    Returns
    -------
    FalseAlarmStudy
    """
    s = _settings(settings, max_false_alarm)
    ref = [(float(p), float(a)) for p, a in reference_stats]
    if not ref:
        raise ParameterError("reference_stats: no reference record given")
    fiv = [(float(p), float(a)) for p, a in fiv_stats]
    present = [True] * len(fiv) if fiv_present is None else [p is True for p in fiv_present]
    if len(present) != len(fiv):
        raise ParameterError(f"fiv_present has {len(present)} entries for {len(fiv)} FIV records")
    with_fiv = [x for x, p in zip(fiv, present) if p]
    rules = []
    for rule in RULES:
        fa = _proportion(s.fires(rule, *x) for x in ref)
        rules.append(RuleRates(
            rule=rule, description=s.describe(rule), false_alarm=fa,
            power=_proportion(s.fires(rule, *x) for x in with_fiv), firing=_proportion(s.fires(rule, *x) for x in fiv),
            meets_requirement=fa.at_most(max_false_alarm),
            reference_values=tuple(_statistic(x, rule) for x in ref),
            fiv_values=tuple(_statistic(x, rule) for x in with_fiv)))
    return FalseAlarmStudy(settings=s, max_false_alarm=float(max_false_alarm), rules=tuple(rules))


def case_records(results):
    """The measured records of an ensemble's results: (reference records, FIV records, fiv_present flags).

    A realization without a measured reference or FIV record (a failed run) is left out of that set.
    """
    refs, fivs, present = [], [], []
    for r in results:
        sig = r.signals or {}
        if "reference_measured_t" in sig and "reference_measured_acceleration" in sig:
            refs.append((sig["reference_measured_t"], sig["reference_measured_acceleration"]))
        if "measured_t" in sig and "measured_acceleration" in sig:
            fivs.append((sig["measured_t"], sig["measured_acceleration"]))
            present.append(r.summary.fiv_present)
    return refs, fivs, present


def _case_entry(spec, n, refs, fivs, present, settings):
    ref = _judge(refs, settings)
    fiv = _judge(fivs, settings)
    entry = {"load_case": spec.load_case, "speed_rpm": spec.speed_rpm, "realizations": n,
             "fiv_present": [p for p in present]}
    for rule in RULES:
        entry[rule] = {"false_alarms": [sum(d.fired(rule) for d in ref), len(ref)],
                       "fired_with_fiv": [sum(d.fired(rule) for d, p in zip(fiv, present) if p is True),
                                          sum(1 for p in present if p is True)]}
    return entry


def measure_false_alarms(preset, cases, ensemble=None, *, max_false_alarm=MAX_FALSE_ALARM,
                         map_fn=map) -> FalseAlarmStudy:
    """Run reference and FIV ensembles of ``cases`` under ``preset`` and measure both rules' rates.

    Parameters
    ----------
    preset : str
        Preset name (``"quick"``, ``"default"``): the model, the record and the declared rules
        (``[analysis.detection]``).
    cases : iterable of (load_case, speed_rpm)
        E.g. ``[("zero-load", 22.0), ("0.2mpa", 87.0)]``.
    ensemble : EnsembleSettings or None
        Realizations per case and their seed (default :class:`~rotorbearing.case.ensemble.EnsembleSettings`).
    max_false_alarm : float
        The requirement (default 0.05).
    map_fn : callable
        Passed to :func:`~rotorbearing.case.ensemble.run_ensemble`.

    Returns
    -------
    FalseAlarmStudy
        Pooled over every realization of every case, with the per-case counts in ``cases``.
    """
    from rotorbearing.case.ensemble import EnsembleSettings, run_ensemble
    from rotorbearing.case.spec import CaseSpec

    ens = EnsembleSettings() if ensemble is None else ensemble
    settings, all_ref, all_fiv, all_present, entries = None, [], [], [], []
    for load_case, speed_rpm in cases:
        spec = CaseSpec.from_preset(preset, load_case, float(speed_rpm))
        spec = spec.replace(replay=dataclasses.replace(spec.replay, enabled=False))
        settings = spec.analysis.detection
        refs, fivs, present = case_records(run_ensemble(spec, ens, map_fn=map_fn).results)
        entries.append(_case_entry(spec, ens.realizations, refs, fivs, present, settings))
        all_ref += refs
        all_fiv += fivs
        all_present += present
    if settings is None:
        raise ParameterError("cases: no case given")
    study = rule_rates(all_ref, all_fiv, settings, fiv_present=all_present, max_false_alarm=max_false_alarm)
    return dataclasses.replace(study, cases=tuple(entries))
