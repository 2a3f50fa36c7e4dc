"""The ``"reduced"`` sweep base model: the reduced 1-DOF model (paper eq 10, generalised),
:class:`ReducedSweepParams` and its case function :func:`reduced_case`."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from rotorbearing._validation import ParameterError, check_choice, check_int
from rotorbearing.io import dataclass_from_dict
from rotorbearing.reduced.params import ReducedParams
from rotorbearing.sweep.base_model import BaseModel, register_base_model

__all__ = ["ReducedSweepParams", "reduced_case"]


# --------------------------------------------------------------------------
# Reduced model
# --------------------------------------------------------------------------

_REDUCED_UNITS = {
    "amplitude": "m", "omega_rad_s": "rad/s", "speed_m_s": "m/s", "q_s": "s/m", "c0": "1",
    "n0": "m", "k_b": "N/m", "mass_kg": "kg", "stiffness_n_m": "N/m", "damping_n_s_m": "N s/m",
    "unilateral": "bool", "x0": "m, m/s", "t_end_s": "s", "method": "-", "samples_per_period": "1",
    "max_wall_time_s": "s",
}

_REDUCED_RESULTS = {
    "status": "-", "t_reached_s": "s", "x_end": "m", "xdot_end": "m/s", "max_abs_x_last_half": "m",
    "regime": "-", "regime_period": "periods", "regime_source": "-", "regime_poincare": "-",
    "floquet_max_modulus": "1", "rotation_number": "1", "dominant_frequency_hz": "Hz",
}


@dataclass(frozen=True)
class ReducedSweepParams(ReducedParams):
    """One case of the reduced model: the model's one record plus the settings of its run.

    The model fields (``amplitude``, ``omega_rad_s``, ``speed_m_s``, ``q_s``, ``c0``, ``n0``, ``k_b``,
    ``mass_kg``, ``stiffness_n_m``, ``damping_n_s_m``, ``unilateral``, ``x0``, ``t_end_s``), their
    ranges (:data:`rotorbearing.ranges.REDUCED_RANGES`, those of ``rotorbearing reduced``) and their
    defaults are those of :class:`rotorbearing.reduced.params.ReducedParams` (the paper's set), except
    ``amplitude = 10``: the defaults are the paper's Fig. 8 case.

    Parameters
    ----------
    amplitude : float
        ``A`` [m] ([0, 1e4]; default 10, Fig. 8).
    t_end_s : float
        End time [s] ((0, 1e4] and >= one forcing period; paper 100).
    method : {"reference", "ode45"}
        Integrator preset of :class:`rotorbearing.reduced.params.ReducedSolverSettings`.
    samples_per_period : int
        Output samples per forcing period (8 to 1000).
    max_wall_time_s : float
        Wall-clock budget of the run [s] (> 0); past it the run fails and the case raises.
    """

    amplitude: float = 10.0  # Fig. 8: ten times the set's A = 1 (Fig. 7)
    method: str = "reference"
    samples_per_period: int = 32
    max_wall_time_s: float = 60.0

    def __post_init__(self):
        super().__post_init__()  # the model's fields, ranges of rotorbearing.ranges
        s = object.__setattr__
        s(self, "samples_per_period", check_int("samples_per_period", self.samples_per_period, lo=8, hi=1000))
        period = self.period_s
        if self.t_end_s < period:
            raise ParameterError(
                f"t_end_s = {self.t_end_s:g} s is shorter than one forcing period 2 pi / omega_rad_s = {period:g} s"
            )
        n_samples = self.t_end_s / period * self.samples_per_period
        if n_samples > 5e6:
            raise ParameterError(
                f"t_end_s = {self.t_end_s:g} s with {self.samples_per_period} samples per period of "
                f"{period:g} s gives {n_samples:.3g} samples (> 5e6); shorten t_end_s"
            )
        self.solver_settings()   # validates method, max_wall_time_s

    def solver_settings(self):
        """The :class:`~rotorbearing.reduced.params.ReducedSolverSettings` of this case."""
        from rotorbearing.reduced.params import ReducedSolverSettings

        check_choice("method", self.method, ("reference", "ode45"))
        return ReducedSolverSettings(t_end_s=self.t_end_s, method=self.method,
                                     sample_dt_s=self.period_s / self.samples_per_period,
                                     max_wall_time_s=self.max_wall_time_s)


#: The parameter names of a reduced sweep record in the order its case ids hash them (rotorbearing.sweep.spec
#: hashes the names and values in record order): the order the sweep record declared them before it extended
#: ReducedParams (whose inherited m, k, c come first), so the ids of existing sweeps stay the same.
_REDUCED_FIELDS = ("amplitude", "omega_rad_s", "speed_m_s", "q_s", "c0", "n0", "k_b", "mass_kg", "stiffness_n_m",
                   "damping_n_s_m", "unilateral", "x0", "t_end_s", "method", "samples_per_period", "max_wall_time_s")
assert set(_REDUCED_FIELDS) == {f.name for f in dataclasses.fields(ReducedSweepParams)}
_REDUCED_DEFAULTS: dict = {}


def _fields_dict(obj, names):
    """Shallow ``{name: value}`` of a flat dataclass (``dataclasses.asdict`` deep-copies, 10x slower)."""
    return {n: getattr(obj, n) for n in names}


def _reduced_validate(overrides, *, where, context=None):
    if not _REDUCED_DEFAULTS:
        _REDUCED_DEFAULTS.update(_fields_dict(ReducedSweepParams(), _REDUCED_FIELDS))
    merged = {**_REDUCED_DEFAULTS, **overrides}
    try:
        p = dataclass_from_dict(ReducedSweepParams, merged, where=where)
    except TypeError as exc:  # pragma: no cover - defensive
        raise ParameterError(f"{where}: {exc}") from None
    d = _fields_dict(p, _REDUCED_FIELDS)
    d["x0"] = list(d["x0"])
    return d


def _reduced_names(context=None):
    return {f.name for f in dataclasses.fields(ReducedSweepParams)}


def _no_base_files(base_files):
    if base_files:
        raise ParameterError("base model 'reduced' takes its fixed values from [base], not base_files")
    return None


def _regime_poincare(t, x, xd, period, t_from):
    """classify_regime on the stroboscopic points after ``t_from``; None with fewer than 30 points."""
    from rotorbearing.analysis.classify import classify_regime
    from rotorbearing.analysis.poincare import stroboscopic_sampled

    keep = t >= t_from - 1e-12
    if np.count_nonzero(keep) < 16:
        return None
    try:
        _, pts = stroboscopic_sampled(t[keep], np.column_stack([x[keep], xd[keep]]), 0.0, period)
        if pts.shape[0] < 30:   # fewer points cannot tell a closed curve from a cloud
            return None
        res = classify_regime(pts, t, np.column_stack([x, xd]), period=period)
    except ParameterError:
        return None
    return res.regime if res.period is None else f"{res.regime}-{res.period}"


def reduced_case(record, case_dir):
    """Run one reduced-model case: simulation, Floquet regime, summary numbers.

    Returns
    -------
    dict
        ``status`` (of the simulation: success or divergent), ``t_reached_s``, the end
        state ``x_end`` [m], ``xdot_end`` [m/s] (reference integrator by default),
        ``max_abs_x_last_half`` [m] (over ``t >= t_reached / 2``), ``regime`` and
        ``regime_period`` (from the Floquet multipliers of the linear periodic system by
        the rules of :func:`rotorbearing.reduced.regime_map.classify_multipliers`; from
        :func:`rotorbearing.analysis.classify.classify_regime` on the stroboscopic points
        when the system is not linear and periodic), ``regime_source``, ``regime_poincare``
        (classify_regime on the stroboscopic points of the second half, for comparison),
        ``floquet_max_modulus``, ``rotation_number``, ``dominant_frequency_hz`` (largest
        peak of the amplitude spectrum of x over the second half).

    Raises
    ------
    RuntimeError
        When the simulation fails (solver failure, wall-clock budget): the engine records
        the case as an error and a later run retries it.
    """
    from rotorbearing.analysis.spectrum import dominant_frequency
    from rotorbearing.reduced.floquet import floquet_analysis
    from rotorbearing.analysis.classify import REGIMES
    from rotorbearing.reduced.regime_map import classify_multipliers
    from rotorbearing.reduced.solve import simulate_reduced

    p = dataclass_from_dict(ReducedSweepParams, dict(record["params"]), where=f"case {record.get('case_id')}")
    from rotorbearing.reduced.model import ReducedSystem

    system = ReducedSystem.from_params(p)
    res = simulate_reduced(system, p.x0, p.solver_settings())
    if res.status == "failed":
        raise RuntimeError(f"reduced simulation failed: {res.message}")
    t, x, xd = res.t, res["x"], res["xdot"]
    t_last = float(t[-1])
    half = t >= 0.5 * t_last
    out = {
        "status": res.status,
        "t_reached_s": t_last,
        "x_end": float(x[-1]),
        "xdot_end": float(xd[-1]),
        "max_abs_x_last_half": float(np.max(np.abs(x[half]))),
        "regime_poincare": _regime_poincare(t, x, xd, p.period_s, 0.5 * t_last),
    }
    if system.is_linear and system.period is not None:
        fl = floquet_analysis(system)
        forced = p.amplitude != 0.0 and float(system.friction.mu_relative(p.speed_m_s)) != 0.0
        code, period, rho = classify_multipliers(fl.multipliers[None, :], forced)
        regime = REGIMES[int(code[0])]
        out.update(regime=regime, regime_period=int(period[0]) if regime == "periodic" else None,
                   regime_source="floquet", floquet_max_modulus=fl.largest_modulus,
                   rotation_number=float(rho[0]))
    else:  # pragma: no cover - every reduced sweep case is linear and periodic today
        rp = out["regime_poincare"] or "unknown"
        name, _, k = rp.partition("-")
        out.update(regime=name, regime_period=int(k) if k else None, regime_source="poincare",
                   floquet_max_modulus=None, rotation_number=None)
    if res.status == "divergent":
        out["regime"], out["regime_period"] = "divergent", None
    out["dominant_frequency_hz"] = dominant_frequency(t[half], x[half]) if np.count_nonzero(half) >= 16 else None
    if record.get("options", {}).get("save_signals"):
        res.save(Path(case_dir))
    return out


register_base_model(BaseModel(
    name="reduced", case_fn=reduced_case, validate=_reduced_validate, parameter_names=_reduced_names,
    make_context=_no_base_files, unit=lambda name: _REDUCED_UNITS.get(name, "-"),
    result_units=dict(_REDUCED_RESULTS),
))
