"""Which mechanism could make the 0.2 MPa load compress the FIV speed range? The hypotheses.

The paper (conclusion on the load) reports that under 0.2 MPa friction-induced vibration is no
longer detected at <= 43 rpm while it still is at zero load. The default multibody model does
not reproduce this (results/load_comparison/report.md): with a load-independent mu(v) the
stave's linearised damping is ``c + N dmu/dv``, so a larger normal force N only deepens the
negative damping and widens the unstable range. Each hypothesis below is a named, documented
set of parameter overrides on top of the default model (nested tables of
:class:`~rotorbearing.multibody.params.MultibodyParams`, as
:func:`~rotorbearing.campaign.load_comparison.campaign_params` takes them), evaluated
identically: the load comparison's 14 cases (both loads x 7 speeds) through
:func:`rotorbearing.fiv.case.fiv_case`.

Two verdicts per case: ``fiv_present`` (stave level: the band peak of the stave's acceleration
against the constant-friction reference) and ``detected`` (the detection rule on the measured
signal: the housing's acceleration with ``housing.enabled``, else the stave's). A hypothesis
that includes the housing (H3) is judged by what the sensor sees, the others at stave level
(:attr:`Hypothesis.judged_by`), and :func:`compresses_range` compares the two loads' judged sets.

Everything here is pure (no I/O); the study is :mod:`rotorbearing.studies.load_mechanisms`.
"""

from __future__ import annotations

import copy
from dataclasses import dataclass, field

from rotorbearing._validation import ParameterError
from rotorbearing.presets import load_cases_by_load

__all__ = [
    "Hypothesis",
    "HYPOTHESES",
    "HERTZ_MINDLIN_BETA",
    "ROUGH_CONTACT_BETA",
    "check_hypotheses",
    "check_distinct",
    "hypothesis_overrides",
    "hypothesis_models",
    "distinct_hypotheses",
    "compresses_range",
    "loses_low_speeds",
    "mechanism_records",
    "speed_sets",
    "speed_probabilities",
    "ensemble_range_verdict",
    "judged_speeds",
    "PAPER_LOW_SPEED_LIMIT_RPM",
]

#: beta of H2. The stave-journal contact is a nominally conformal contact of a rough polymer
#: surface under a small nominal pressure (0.05-0.2 MPa), not a single smooth sphere: for that
#: geometry the sources collected in StaveParams.stiffness_pressure_exponent give a tangential
#: stiffness proportional to the load -- Greenwood-Williamson asperities with Mindlin contacts
#: (exponentially distributed heights), Persson's theory for randomly rough elastomers at small
#: loads, and the simulations and ultrasonic measurements quoted there -- so beta = 1 is the
#: value they support best. It is also the upper end of the allowed range, i.e. the strongest
#: load-stiffening the literature admits, which is what a test of the mechanism needs.
ROUGH_CONTACT_BETA = 1.0

#: The lower bracket: one Hertz-Mindlin sphere, k_t ~ N^(1/3) (Mindlin 1949), hypothesis H2-mindlin.
HERTZ_MINDLIN_BETA = 1.0 / 3.0

#: The paper's statement: at 0.2 MPa FIV is not detected at and below this speed [rpm].
PAPER_LOW_SPEED_LIMIT_RPM = 43.0


@dataclass(frozen=True)
class Hypothesis:
    """A candidate mechanism: parameter overrides on top of the default model.

    Attributes
    ----------
    name : str
        Short name (``"H0"``, ``"H1"``, ...), also the prefix of its case ids.
    title : str
        One line.
    description : str
        What it changes and why it could compress the range.
    overrides : dict
        Nested parameter tables (``{"stave": {"stiffness_pressure_exponent": 1.0}}``); ``{}`` is
        the default model.
    """

    name: str
    title: str
    description: str
    overrides: dict = field(default_factory=dict)

    @property
    def uses_housing(self) -> bool:
        """True when the housing (and so the housing-mounted sensor) is part of the model."""
        return bool(self.overrides.get("housing", {}).get("enabled", False))

    @property
    def judged_by(self) -> str:
        """``"detected_speeds_rpm"`` (measured signal) with the housing, else ``"fiv_speeds_rpm"`` (stave level)."""
        return "detected_speeds_rpm" if self.uses_housing else "fiv_speeds_rpm"

    def overrides_copy(self) -> dict:
        """A deep copy of the overrides (records must not share mutable tables)."""
        return copy.deepcopy(self.overrides)


def _merge(*tables):
    out = {}
    for t in tables:
        for k, v in t.items():
            if isinstance(v, dict):
                out.setdefault(k, {}).update(v)
            else:
                out[k] = v
    return out


_H1 = {"friction_law": "best_hersey"}
_H2 = {"stave": {"stiffness_pressure_exponent": ROUGH_CONTACT_BETA}}
_H3 = {"housing": {"enabled": True}}
_H4 = {"drive": {"model": "train"}}

_LIST = (
    Hypothesis("H0", "load-independent friction (the default model)",
               "mu(v) from Table 1, the same at every contact pressure; staves of constant stiffness, no "
               "housing, imposed spin. The reference every other hypothesis is compared with.", {}),
    Hypothesis("H1", "Hersey-scaled friction",
               "friction_law = best_hersey: Table 1 taken at 0.2 MPa and scaled by the Hersey number "
               "eta v / p, mu(v, p) = C(v) mu_0.2MPa(v p_ref / p), with C(v) chosen so that the force-weighted "
               "mean over the segments' static pressures under the 0.2 MPa load case is Table 1 (the rig "
               "measured torque / (R W), a bearing-level mean): the lightly loaded contact sits at a larger "
               "Hersey number, further along the Stribeck curve. The reference and c + N dmu/dv are read at "
               "the analysed segment's static pressure. "
               "Makes the load change the friction slope itself, the one way the load enters c + N dmu/dv "
               "other than through N.", _H1),
    Hypothesis("H2", f"load-stiffened staves, beta = {ROUGH_CONTACT_BETA:g}",
               f"stave.stiffness_pressure_exponent = {ROUGH_CONTACT_BETA:g}: k(p) = k_ref (p / 0.2 MPa)^beta "
               "(rough conformal polymer contact: tangential stiffness proportional to the load; see "
               "ROUGH_CONTACT_BETA). A stiffer stave under load has a higher critical damping "
               "2 sqrt(k m) and a natural frequency that moves with the load; at zero load the staves "
               "soften and their frequency falls (half of 1350 Hz at a quarter of p_ref).", _H2),
    Hypothesis("H2-mindlin", "load-stiffened staves, beta = 1/3",
               "stave.stiffness_pressure_exponent = 1/3: one Hertz-Mindlin sphere, the weakest "
               "load-stiffening of the range the literature gives (lower bracket of H2).",
               {"stave": {"stiffness_pressure_exponent": HERTZ_MINDLIN_BETA}}),
    Hypothesis("H3", "housing and housing-mounted sensor",
               "housing.enabled = true with H0 physics: the bore sits in a 300 kg housing on its mount, and "
               "FIV is judged as the experimenter did, by the detection rule on the housing's horizontal "
               "acceleration through the accelerometer and acquisition model. Could compress the *detected* "
               "range if the transfer path from stave to housing hid the low-speed squeal under load.", _H3),
    Hypothesis("H3-soft-mount", "housing and sensor, mount stiffness x 0.2",
               "H3 with the housing mount at 1e8 N/m (housing mode 92 Hz instead of 205 Hz), the lower end of "
               "the 1e8-1e9 N/m range of the default's reasoning: the sensitivity of H3's detected sets to the "
               "transfer path the paper does not describe.",
               {"housing": {"enabled": True, "stiffness_y_n_m": 1e8, "stiffness_z_n_m": 1e8}}),
    Hypothesis("H3-stiff-mount", "housing and sensor, mount stiffness x 5",
               "H3 with the housing mount at 2.5e9 N/m (housing mode 460 Hz), above the upper end of that "
               "range: the other side of the same sensitivity.",
               {"housing": {"enabled": True, "stiffness_y_n_m": 2.5e9, "stiffness_z_n_m": 2.5e9}}),
    Hypothesis("H4", "drive train",
               "drive.model = train: motor, gear, flexible coupling and PI speed controller instead of the "
               "imposed spin. Could matter if the torsional dynamics under the larger friction torque "
               "changed the sliding speed seen by the staves.", _H4),
    Hypothesis("H1+H2+H3", "Hersey friction, load-stiffened staves, housing and sensor",
               "H1, H2 and H3 together: the pressure-dependent contact mechanisms judged through the sensor.",
               _merge(_H1, _H2, _H3)),
    Hypothesis("all", "every mechanism", "H1, H2, H3 and H4 together.", _merge(_H1, _H2, _H3, _H4)),
)

#: Name -> hypothesis, in the order of the report.
HYPOTHESES = {h.name: h for h in _LIST}



def check_hypotheses(names) -> tuple:
    """The names, validated: each one of :data:`HYPOTHESES`, none twice, at least one.

    Raises
    ------
    ParameterError
        Naming the parameter ``hypotheses``, the bad value and the allowed names.
    """
    names = tuple(names)
    if not names:
        raise ParameterError(f"hypotheses: give at least one of {list(HYPOTHESES)}")
    bad = [n for n in names if n not in HYPOTHESES]
    if bad:
        raise ParameterError(f"hypotheses = {bad[0]!r} is not one of {list(HYPOTHESES)}")
    dup = sorted({n for n in names if names.count(n) > 1})
    if dup:
        raise ParameterError(f"hypotheses: {dup} given more than once")
    return names


def compresses_range(zero_load_speeds_rpm, loaded_speeds_rpm) -> bool:
    """True iff the loaded FIV speed set is a strict subset of the zero-load one.

    The paper's statement that the load "compresses the speed range" in set form: every speed
    with FIV under 0.2 MPa also has FIV at zero load, and at least one zero-load FIV speed has
    none under load. Equal sets, a wider loaded set, or sets that overlap without containment
    are not a compression. Two empty sets are equal, hence False.

    Parameters
    ----------
    zero_load_speeds_rpm, loaded_speeds_rpm : iterable of float
        Speeds [rpm] at which FIV is present (or detected) per load case.

    Examples
    --------
    >>> compresses_range([22, 27, 33, 43, 54, 87, 141], [54, 87, 141])
    True
    >>> compresses_range([54, 87], [54, 87])
    False
    """
    z = {float(v) for v in zero_load_speeds_rpm}
    p = {float(v) for v in loaded_speeds_rpm}
    return p < z


def loses_low_speeds(zero_load_speeds_rpm, loaded_speeds_rpm, limit_rpm=PAPER_LOW_SPEED_LIMIT_RPM) -> bool:
    """The paper's pattern: :func:`compresses_range`, and no loaded FIV speed at or below ``limit_rpm`` [rpm]
    while the zero-load set has at least one there.

    Examples
    --------
    >>> loses_low_speeds([22, 43, 87], [87])
    True
    >>> loses_low_speeds([22, 43, 87], [22, 43])   # compressed, but at the high end
    False
    """
    z = {float(v) for v in zero_load_speeds_rpm}
    p = {float(v) for v in loaded_speeds_rpm}
    return compresses_range(z, p) and any(v <= limit_rpm for v in z) and not any(v <= limit_rpm for v in p)


def speed_probabilities(summaries, flag="fiv_present") -> dict:
    """Load case -> speed [rpm] -> the ensemble's probability of ``flag`` (a Proportion, None when nothing was judged).

    Parameters
    ----------
    summaries : iterable of FIVCaseSummary
        Every realization of one hypothesis's cases (a single record is an ensemble of one).
    flag : str or callable
        ``"fiv_present"``, ``"detected"``, or ``flag(summary) -> bool or None``; None (a failed run,
        an unjudged record) is left out of both k and n
        (:func:`rotorbearing.analysis.stats.detection_probability`).
    """
    from rotorbearing.analysis.stats import detection_probability

    get = flag if callable(flag) else (lambda s: getattr(s, flag))
    flags = {}
    for s in summaries:
        flags.setdefault(s.load_case, {}).setdefault(float(s.speed_rpm), []).append(get(s))
    return {lc: {n: (detection_probability(v) if any(f is not None for f in v) else None)
                 for n, v in sorted(by.items())} for lc, by in flags.items()}


def speed_sets(summaries, load_cases=None, threshold=0.5) -> dict:
    """Load case -> the speeds [rpm] with FIV and detected, from the ensembles of case summaries.

    A speed is in ``fiv_speeds_rpm`` / ``detected_speeds_rpm`` when the Wilson interval of its
    probability lies wholly above ``threshold`` (present for sure), and in ``fiv_possible_rpm`` /
    ``detected_possible_rpm`` when the interval is not wholly below it (the membership rule of
    :func:`rotorbearing.analysis.stats.range_verdict`). An ensemble of one record decides nothing
    (its interval always contains 1/2): sure sets empty, possible sets every judged speed.

    Parameters
    ----------
    summaries : iterable of FIVCaseSummary
        One hypothesis's realizations; a verdict None (a failed run or an unjudged record) is not counted.
    load_cases : tuple of str, optional
        Keys always present in the result (empty lists when a load had no case); default the
        load cases of ``models/load_cases/``, lightest first.
    threshold : float
        In (0, 1) (default 1/2: present in most realizations).
    """
    summaries = list(summaries)
    if load_cases is None:
        load_cases = load_cases_by_load()
    keys = ("fiv_speeds_rpm", "detected_speeds_rpm", "fiv_possible_rpm", "detected_possible_rpm")
    out = {lc: {k: [] for k in keys} for lc in load_cases}
    for flag, sure, poss in (("fiv_present", keys[0], keys[2]), ("detected", keys[1], keys[3])):
        for lc, by in speed_probabilities(summaries, flag).items():
            d = out.setdefault(lc, {k: [] for k in keys})
            d[sure] = [n for n, p in by.items() if p is not None and p.ci95[0] > threshold]
            d[poss] = [n for n, p in by.items() if p is not None and p.ci95[1] >= threshold]
    return out


def ensemble_range_verdict(summaries, flag, rule=None, light=None, loaded=None, threshold=0.5):
    """Does the ``loaded`` load compress ``light``'s range: :func:`rotorbearing.analysis.stats.range_verdict`
    on the ensembles' probabilities of ``flag`` (see :func:`speed_probabilities`), over the speeds both
    loads have judged. ``rule`` is the monotone set rule (default :func:`compresses_range`; also
    :func:`loses_low_speeds`). Returns the RangeVerdict, or None when no speed is judged under both loads.
    """
    from rotorbearing.analysis.stats import range_verdict

    lcs = load_cases_by_load()
    light, loaded = light or lcs[0], loaded or lcs[-1]
    probs = speed_probabilities(summaries, flag)
    a, b = probs.get(loaded, {}), probs.get(light, {})
    speeds = [n for n in sorted(set(a) & set(b)) if a[n] is not None and b[n] is not None]
    if not speeds:
        return None
    return range_verdict(speeds, [a[n] for n in speeds], [b[n] for n in speeds], rule or compresses_range,
                         threshold=threshold)


def judged_speeds(hypothesis, sets) -> dict:
    """Load case -> the speeds the hypothesis is judged by (:attr:`Hypothesis.judged_by`) [rpm]."""
    return {lc: d[hypothesis.judged_by] for lc, d in sets.items()}


#: H1's law override: the Hersey scaling of the model's own law (``"best_hersey"`` on the default law ``"best"``;
#: on a preset whose law is a coefficient record, that record with ``hersey = true``).
HERSEY_OF_MODEL_LAW = "best_hersey"


def hypothesis_overrides(hypothesis, preset="default") -> dict:
    """The overrides ``hypothesis`` makes on top of ``preset`` (pure): its own, with two readings.

    - **H1's law is the preset's own law, Hersey-scaled.** The override ``friction_law = "best_hersey"``
      names the Hersey scaling of the default law ``"best"``; on a preset whose law is a coefficient
      record (the calibrated preset's local Stribeck law) it becomes that record with ``hersey = true``
      (:class:`~rotorbearing.friction.pressure.HerseyScaled` of it, normalised in the same way: its
      force-weighted mean over the 0.2 MPa load case's static pressures is the preset's law).
    - **What the preset already sets is not an override.** An entry equal to the preset's value
      (H4's drive train on the calibrated preset, which has it) is dropped, so that
      :func:`distinct_hypotheses` can tell which hypotheses change the preset's model at all.

    Raises
    ------
    ParameterError
        A Hersey hypothesis on a preset whose law is a name other than ``"best"`` (a table, a fit by name):
        there is no Hersey scaling of it to make.
    """
    from rotorbearing.case.spec import read_case_preset

    return _overrides_on(hypothesis, preset, read_case_preset(preset).params_table())


def _overrides_on(hypothesis, preset, table) -> dict:
    """:func:`hypothesis_overrides` on the preset's parameter table ``table`` (read once by the callers)."""
    from rotorbearing.multibody.friction_law import friction_law_record

    over = hypothesis.overrides_copy()
    law = table.get("friction_law", "best")
    if over.get("friction_law") == HERSEY_OF_MODEL_LAW and law != "best":
        if not isinstance(law, dict):
            raise ParameterError(f"hypothesis {hypothesis.name}: preset {preset!r} has friction_law = {law!r}, "
                                 "which has no Hersey scaling; allowed: 'best' or a coefficient record")
        friction_law_record(law, where=f"preset {preset} friction_law")  # the record's own checks
        over["friction_law"] = ({**law, "base": {**law["base"], "hersey": True}} if law.get("kind") == "mean_speed"
                                else {**law, "hersey": True})  # a mean-speed law: its base law Hersey-scaled
    out = {}
    for key, value in over.items():
        if isinstance(value, dict) and isinstance(table.get(key), dict) and key != "friction_law":
            changed = {k: v for k, v in value.items() if table[key].get(k) != v}
            if changed:
                out[key] = changed
        elif table.get(key) != value:
            out[key] = value
    return out


def _models(names, preset) -> list:
    """``(name, overrides, twin)`` per validated name, in order: its :func:`hypothesis_overrides` on ``preset``
    (the preset read once) and the earlier name with the same overrides (None for a model of its own)."""
    from rotorbearing.case.spec import read_case_preset

    table = read_case_preset(preset).params_table()
    rows = []
    for name in check_hypotheses(names):
        over = _overrides_on(HYPOTHESES[name], preset, table)
        twin = next((n for n, o, t in rows if t is None and o == over), None)
        rows.append((name, over, twin))
    return rows


def distinct_hypotheses(names, preset="default") -> tuple:
    """The hypotheses of ``names`` that make a model of their own on ``preset``: each whose
    :func:`hypothesis_overrides` differ from those of every earlier one (H0's are ``{}``), in order.
    On the calibrated preset H4 (drive train: the preset has it) is H0, and ``all`` is H1+H2+H3."""
    return tuple(name for name, _, twin in _models(names, preset) if twin is None)


def hypothesis_models(names, preset="default") -> dict:
    """Name -> :func:`hypothesis_overrides` on ``preset`` of each of ``names`` (validated, in order), each a
    model of its own there.

    Raises
    ------
    ParameterError
        An unknown or repeated name (:func:`check_hypotheses`), or a hypothesis that repeats an earlier
        one's model on this preset, naming both.
    """
    out = {}
    for name, over, twin in _models(names, preset):
        if twin is not None:
            raise ParameterError(f"hypotheses: {name} is the same model as {twin} on preset {preset!r} "
                                 f"(its overrides {HYPOTHESES[name].overrides} add nothing the preset does not set); "
                                 f"run one of them")
        out[name] = over
    return out


def check_distinct(names, preset="default") -> tuple:
    """``names`` validated (:func:`check_hypotheses`) and each a model of its own on ``preset``
    (:func:`hypothesis_models`, which raises ParameterError naming the repeat and its twin)."""
    return tuple(hypothesis_models(names, preset))


def mechanism_records(names, preset="default", speeds_rpm=None, load_cases=None, ensemble=None):
    """Campaign records of the hypotheses, each case id prefixed by its hypothesis (validated before anything runs).

    Each record is a load-comparison record
    (:func:`~rotorbearing.campaign.load_comparison.campaign_records`) with the hypothesis's
    overrides and a ``hypothesis`` entry, so that the load comparison's case function runs it and
    the sweep engine's fingerprint sees the overrides; one record per realization of each case
    (``ensemble``: :class:`~rotorbearing.case.ensemble.EnsembleSettings`, default the preset's),
    case and ensemble ids prefixed by the hypothesis. The overrides are those the hypothesis makes on
    ``preset`` (:func:`hypothesis_overrides`); two hypotheses that are one model there are refused
    (:func:`hypothesis_models`).

    Returns
    -------
    list of dict
    """
    from rotorbearing.campaign.load_comparison import LOAD_CASES, SPEEDS_RPM, campaign_records, prefix_ids

    records = []
    for name, over in hypothesis_models(names, preset).items():
        for rec in campaign_records(preset, SPEEDS_RPM if speeds_rpm is None else speeds_rpm,
                                    tuple(LOAD_CASES) if load_cases is None else load_cases,
                                    overrides=over or None, ensemble=ensemble):
            prefix_ids(rec, name)["hypothesis"] = name
            records.append(rec)
    return records
