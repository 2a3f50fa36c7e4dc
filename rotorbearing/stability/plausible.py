"""The plausible parameter space of the stern bearing and the linear verdict at one of its points.

:data:`PLAUSIBLE_SPACE` lists every uncertain parameter the assembled linear model
(:mod:`rotorbearing.stability.assembly`) can carry, with its range and where the range comes from
(docs/plausible_space.md has the table). A point is a vector ``u`` in the unit cube, one entry
per parameter, mapped to the value uniformly or log-uniformly (:meth:`UncertainParameter.value`).

:data:`OUTPUTS` are the study's outputs of a point (columns of points.npz), :func:`base_rows` the
Sobol base rows of SALib's layout, :func:`confirmation_rows` the points chosen for time-domain
confirmation. :func:`point_overrides` turns a point's values into the nested parameter tables every
case override takes (the campaign's ``overrides``). :func:`evaluate_point` runs the linear
stability of one point under each load case at every speed and returns, per load, the stave-mode
onset speed and the unstable speed sets (stave modes; any mode); :func:`evaluate_chunk` is the
sweep engine's case function over a chunk of points (a case per point would make 10^4 files and 10^4 console captures, for 0.1 s of work each).

Parameters the linear model cannot carry, and why they are not in the space: the bearing housing
(no housing in the assembled model), the unbalance (a forcing: it does not change the linear
stability about steady sliding), the friction law *below* Table 1's lowest speed (steady sliding at
22-141 rpm samples the law at 0.21-1.37 m/s only; the local law's shape enters through
``friction_local_weight``).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from rotorbearing._validation import ParameterError, check_int, check_real

__all__ = ["UncertainParameter", "PLAUSIBLE_SPACE", "SPEEDS_RPM", "LOAD_CASES", "OUTPUTS", "base_rows",
           "confirmation_rows", "table1_stribeck", "LOCAL_LAW_POLYMER", "point_overrides", "point_params",
           "evaluate_point", "evaluate_chunk", "speed_mask", "mask_speeds"]

#: The paper's test speeds (negative slope of Table 1) [rpm].
SPEEDS_RPM = (22.0, 27.0, 33.0, 43.0, 54.0, 87.0, 141.0)

#: The two load cases compared (models/load_cases/).
LOAD_CASES = ("zero-load", "0.2mpa")


#: The stave-level calibration's local law for the polymer liner (docs/calibration.md, best fit:
#: mu0 0.802, mu1 0.011, a 1.404 s/m, no viscous term): a local law whose stick-slip average is Table 1.
LOCAL_LAW_POLYMER = (0.802, 0.011, 1.404, 0.0)


@dataclass(frozen=True)
class UncertainParameter:
    """One uncertain parameter: range, scale and the source of the range.

    Parameters
    ----------
    name : str
        Its name in the records and the results.
    path : str
        ``"section.field"`` of MultibodyParams, or ``"friction"`` for the friction-law parameters.
    lo, hi : float
        Range [unit], lo < hi.
    unit : str
    log : bool
        Log-uniform (ranges over a decade or more).
    source : str
        Where the range comes from.
    """

    name: str
    path: str
    lo: float
    hi: float
    unit: str
    log: bool = False
    source: str = ""

    def __post_init__(self):
        if not self.hi > self.lo or (self.log and self.lo <= 0.0):
            raise ParameterError(f"{self.name}: range [{self.lo:g}, {self.hi:g}] must have lo < hi (lo > 0 if log)")

    def value(self, u):
        """Value [unit] at the unit coordinate ``u`` in [0, 1]."""
        u = check_real(f"{self.name} (unit coordinate)", u, 0.0, 1.0)
        if self.log:
            return float(math.exp(math.log(self.lo) + u * (math.log(self.hi) - math.log(self.lo))))
        return float(self.lo + u * (self.hi - self.lo))


PLAUSIBLE_SPACE = (
    UncertainParameter("stave_mass_kg", "stave.mass_kg", 0.037, 0.25, "kg",
                       source="polymer preset's stave mass range 0.037-0.236 kg (docs/calibration.md, from "
                              "models/liners.toml), up to the default 0.25 kg"),
    UncertainParameter("stave_natural_frequency_hz", "stave.natural_frequency_hz", 1100.0, 1600.0, "Hz",
                       source="the 1.1-1.6 kHz band of the measured friction vibration (paper section 3.1, Fig. 3)"),
    UncertainParameter("stave_damping_ratio", "stave.damping_ratio", 0.02, 0.10, "-",
                       source="polymer loss factor 0.04-0.2 (models/liners.toml), zeta = eta / 2"),
    UncertainParameter("stave_stiffness_pressure_exponent", "stave.stiffness_pressure_exponent", 0.0, 1.0, "-",
                       source="tangential contact stiffness ~ N^beta, Mindlin 1/3 to Greenwood-Williamson 1 "
                              "(StaveParams docstring)"),
    UncertainParameter("liner_stiffness_n_m2", "stern_bearing.liner_stiffness_n_m2", 2.5e8, 3.5e9, "N/m^2", log=True,
                       source="E b / t with the polymer preset's E 0.15-0.7 GPa and b / t = 75 / 15 mm "
                              "(SternBearingParams docstring): 7.5e8-3.5e9, extended to half the default 5e8"),
    UncertainParameter("contact_damping_ratio_s", "stern_bearing.contact_damping_ratio_s", 4e-5, 2e-4, "s", log=True,
                       source="eta / omega at 160 Hz with the polymer loss factor 0.04-0.2 (the default 1e-4 s is "
                              "eta 0.1)"),
    UncertainParameter("clearance_m", "stern_bearing.clearance_m", 1.85e-4, 2.775e-4, "m",
                       source="diametral clearance 0.2-0.3 % of the 185 mm journal (SternBearingParams docstring)"),
    UncertainParameter("bore_slope_z", "stern_bearing.bore_slope_z", -2e-4, 2e-4, "rad",
                       source="vertical misalignment of the bore, of the order of the shaft's own slope at the "
                              "bearing (from memory, not a datum)"),
    UncertainParameter("forward_support_stiffness_n_m", "forward_support.stiffness_n_m", 1e8, 1e9, "N/m", log=True,
                       source="oil-film journal bearing of this size, 1e8-1e9 N/m (SupportParams docstring)"),
    UncertainParameter("friction_local_weight", "friction", 0.0, 1.0, "-",
                       source="Stribeck coefficients from the Table 1 fit (0) to the stave-level calibration's "
                              "polymer local law (1), linearly (docs/calibration.md)"),
    UncertainParameter("friction_hersey", "friction", 0.0, 1.0, "-",
                       source="pressure dependence of the law: >= 0.5 scales it by the Hersey number eta v / p "
                              "(rotorbearing.friction.pressure.HerseyScaled), < 0.5 load-independent"),
)


#: Outputs of every point, in this order (the Sobol and Morris targets).
OUTPUTS = ("onset_zero_load_rpm", "onset_0.2mpa_rpm", "n_unstable_zero_load", "n_unstable_0.2mpa",
           "compresses", "compresses_any_mode")


def base_rows(n_points, d):
    """Indices of the Sobol base matrices A and B in SALib's layout without second order
    (blocks of ``d + 2`` rows: A, AB_1 ... AB_d, B)."""
    blocks = np.arange(n_points // (d + 2)) * (d + 2)
    return np.sort(np.concatenate([blocks, blocks + d + 1]))


def confirmation_rows(Y, d, n=5):
    """Rows of the Sobol sample for the time-domain confirmations: closest to compressing, one per block.

    Parameters
    ----------
    Y : ndarray, shape (n_points, len(OUTPUTS))
        The Sobol points' outputs (points.npz ``sobol_outputs``), rows in SALib's layout.
    d : int
        Number of parameters (blocks of ``d + 2`` rows A, AB_1 ... AB_d, B: :func:`base_rows`).
    n : int
        How many rows, >= 1.

    Returns
    -------
    ndarray of int
        Up to ``n`` row indices, best first: among the compressing points if there are any, else
        among all, by decreasing margin ``onset_zero_load_rpm - onset_0.2mpa_rpm`` [rpm] (ties in
        row order), at most one row per block (the rows of a block differ from its A row in one
        coordinate: near-duplicates). Fewer than ``n`` when fewer blocks qualify.
    """
    n = check_int("n (confirmation points)", n, lo=1)
    d = check_int("d (parameters)", d, lo=1)
    Y = np.asarray(Y, dtype=float)
    if Y.ndim != 2 or Y.shape[1] != len(OUTPUTS):
        raise ParameterError(f"Y must have shape (n_points, {len(OUTPUTS)}) (columns {OUTPUTS}), got {Y.shape}")
    comp = Y[:, OUTPUTS.index("compresses")] > 0.5
    candidates = np.flatnonzero(comp) if comp.any() else np.arange(len(Y))
    margin = Y[candidates, 0] - Y[candidates, 1]
    picked, blocks = [], set()
    for i in candidates[np.argsort(-margin, kind="stable")]:
        if int(i) // (d + 2) not in blocks:
            blocks.add(int(i) // (d + 2))
            picked.append(int(i))
            if len(picked) == n:
                break
    return np.array(picked, dtype=int)


@lru_cache(maxsize=1)
def table1_stribeck():
    """(mu0, mu1, a [s/m], b [s/m]) of the Table 1 fit, ``friction_law = "best"`` (a Stribeck law with
    a viscous term, :func:`rotorbearing.friction.fit.best_law`)."""
    from rotorbearing.friction.fit import best_law

    law = best_law()
    return (float(law.mu0), float(law.mu1), float(law.a), float(law.b))


def _friction_record(weight, hersey):
    from rotorbearing.multibody.friction_law import StribeckLaw

    c = [(1.0 - weight) * a + weight * b for a, b in zip(table1_stribeck(), LOCAL_LAW_POLYMER)]
    return StribeckLaw(mu0=c[0], mu1=c[1], a_s_m=c[2], b_s_m=c[3], hersey=bool(hersey))


def point_overrides(values, space=PLAUSIBLE_SPACE) -> dict:
    """The parameter values of a point as nested tables of MultibodyParams (pure).

    The form every override of a case takes (``overrides`` of
    :func:`rotorbearing.case.preset_params` and the campaign's records, the tables of
    :func:`rotorbearing.multibody.params.multibody_params_from_dict`): each value goes to its
    parameter's ``path`` (``"section.field"`` -> ``{"section": {"field": value}}``); the friction
    parameters become one ``friction_law`` table (a Stribeck record with its ``kind``, the blend of
    ``friction_local_weight`` between the Table 1 fit and the calibration's local law, scaled by the
    Hersey number when ``friction_hersey >= 0.5``; a missing one of the two counts as 0).

    Parameters
    ----------
    values : dict
        Parameter name -> value [its unit].
    space : sequence of UncertainParameter

    Returns
    -------
    dict
        ``{"stave": {...}, "stern_bearing": {...}, "forward_support": {...}, "friction_law": {...}}``
        (only the sections the values touch).

    Raises
    ------
    ParameterError
        A name that is not a parameter of ``space`` (naming it and the allowed names).

    Example
    -------
    >>> point_overrides({"stave_damping_ratio": 0.05, "clearance_m": 2e-4})
    {'stave': {'damping_ratio': 0.05}, 'stern_bearing': {'clearance_m': 0.0002}}
    """
    known = {q.name: q for q in space}
    out = {}
    for name, v in values.items():
        if name not in known:
            raise ParameterError(f"{name!r} is not a parameter of the plausible space {sorted(known)}")
        if known[name].path != "friction":
            section, field = known[name].path.split(".")
            out.setdefault(section, {})[field] = float(v)
    if "friction_local_weight" in values or "friction_hersey" in values:
        rec = _friction_record(values.get("friction_local_weight", 0.0), values.get("friction_hersey", 0.0) >= 0.5)
        out["friction_law"] = dataclasses.asdict(rec)
    return out


def point_params(base, values, space=PLAUSIBLE_SPACE):
    """``base`` (MultibodyParams) with the parameter values ``values`` (name -> value [unit]) set:
    :func:`point_overrides` applied by :func:`rotorbearing.multibody.params.multibody_params_from_dict`."""
    from rotorbearing.multibody.params import multibody_params_from_dict

    return multibody_params_from_dict(point_overrides(values, space), where="plausible-space point", base=base)


def speed_mask(flags):
    """Bit mask (int) of a boolean sequence over the speeds (bit i: speed i)."""
    return int(sum(1 << i for i, f in enumerate(flags) if f))


def mask_speeds(mask, speeds_rpm=SPEEDS_RPM):
    """The speeds [rpm] of a bit mask."""
    return [s for i, s in enumerate(speeds_rpm) if int(mask) >> i & 1]


def evaluate_point(bases, values, speeds_rpm=SPEEDS_RPM, settings=None, space=PLAUSIBLE_SPACE):
    """Linear verdicts of one point of the space under every load case.

    Parameters
    ----------
    bases : dict of str -> MultibodyParams
        Load case name -> its parameters (the point's values are set on each).
    values : dict
        Parameter name -> value [unit].
    speeds_rpm : sequence of float
        Ascending speeds [rpm].
    settings : AssemblySettings, optional
    space : sequence of UncertainParameter

    Returns
    -------
    dict
        Per load case ``{"stave_onset_rpm", "stave_mask", "any_mask", "stave_growth_1_s" (per speed),
        "converged"}``; the onset is censored to ``[speeds[0], speeds[-1]]`` (stable everywhere:
        the lowest speed; unstable at the highest: the highest).
    """
    from rotorbearing.stability.assembly import assemble_linear_model, reduced_shaft
    from rotorbearing.stability.maps import onset_speed_rpm, point_stability
    from rotorbearing.stability.scan import UNSTABLE_TOL_1_S

    out = {}
    speeds = np.asarray(speeds_rpm, dtype=float)
    for name, base in bases.items():
        p = point_params(base, values, space)
        basis = reduced_shaft(p, settings)
        rows, q0 = [], None
        for s in speeds:
            m = assemble_linear_model(p, float(s), settings, basis=basis, q0=q0)
            q0 = m.state.x if m.static_converged else None
            rows.append(point_stability(m))
        stave = np.array([r[1] for r in rows])
        anyg = np.array([r[0] for r in rows])
        onset = float(onset_speed_rpm(speeds, stave[None, :], UNSTABLE_TOL_1_S)[0])
        out[name] = {"stave_onset_rpm": speeds[0] if math.isnan(onset) else onset,
                     "stave_mask": speed_mask(stave > UNSTABLE_TOL_1_S), "any_mask": speed_mask(anyg > UNSTABLE_TOL_1_S),
                     "stave_growth_1_s": stave.tolist(), "converged": bool(all(r[5] for r in rows))}
    return out


def evaluate_chunk(record, case_dir=None):
    """Sweep-engine case: :func:`evaluate_point` over the rows of a chunk of unit-cube points.

    ``record``: ``{"case_id", "names" (parameter names, the columns), "rows" (list of unit
    coordinates), "speeds_rpm", "load_cases", "n_elements", "n_modes"}``. Returns per load case the
    lists ``stave_onset_rpm``, ``stave_mask``, ``any_mask``, ``converged`` (one entry per row) and the
    process CPU time [s].
    """
    import time

    from rotorbearing.multibody.params import MultibodyParams, load_multibody_params
    from rotorbearing.presets import load_case_path
    from rotorbearing.stability.assembly import AssemblySettings

    c0 = time.process_time()
    space = {q.name: q for q in PLAUSIBLE_SPACE}
    names = list(record["names"])
    bases = {lc: load_multibody_params(load_case_path(lc), base=MultibodyParams()) for lc in record["load_cases"]}
    settings = AssemblySettings(n_elements=int(record["n_elements"]), n_modes=int(record["n_modes"]))
    res = {lc: {"stave_onset_rpm": [], "stave_mask": [], "any_mask": [], "converged": []} for lc in bases}
    for row in record["rows"]:
        values = {n: space[n].value(u) for n, u in zip(names, row)}
        point = evaluate_point(bases, values, record["speeds_rpm"], settings)
        for lc, r in point.items():
            for k in res[lc]:
                res[lc][k].append(r[k])
    return {"results": res, "n_points": len(record["rows"]), "cpu_s": time.process_time() - c0}
