"""The stave-level calibration study: for each liner preset, the inverse problem against Table 1.

Scenario-free: :func:`calibration_study` returns a typed :class:`CalibrationStudy` (``to_dict()``
for JSON); it writes no file. docs/calibration.md reports one run of it.

Per preset: the stave ranges of the liner (stiffness, mass, damping ratio, frequency), the best
least-squares fit (:func:`~rotorbearing.calibration.inverse.fit_table1`) with its residual at
each Table 1 speed, the sampled set of parameters consistent with the data within 0.02
(:func:`~rotorbearing.calibration.inverse.consistent_set`), the fitted stave's frequency and the
preset's frequency range against the 1.1-1.6 kHz band of Fig. 3 (a check of a prediction: the
band is not a target of this fit), and the fitted model's mean at 196-489 rpm (Table 1's rising
branch, not fitted: a prediction). Plus the baseline: the Table 1 Stribeck law itself on the
model's default stave (the flat bearing-level curve of the multibody model, at the stave level).
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np

from rotorbearing._validation import ParameterError
from rotorbearing.analysis.bands import FRICTION_BAND_HZ
from rotorbearing.calibration.inverse import (
    FIT_SETTINGS,
    TABLE1_TOLERANCE,
    CalibrationBounds,
    ConsistentSet,
    FitResult,
    consistent_set,
    fit_table1,
    stave_residuals,
    table1_targets,
)
from rotorbearing.calibration.liners import load_liners
from rotorbearing.calibration.stave_mean import StaveOscillator, mean_friction_curve
from rotorbearing.friction import load_table1
from rotorbearing.friction.fit import fit_stribeck

__all__ = ["PresetCalibration", "CalibrationStudy", "calibration_study"]


@dataclass(frozen=True)
class PresetCalibration:
    """The inverse problem for one liner preset (module docstring)."""

    name: str
    ranges: dict
    fit: FitResult
    consistent: ConsistentSet
    band_hz: tuple
    fit_in_band: bool
    preset_overlaps_band: bool
    prediction_speeds_m_s: np.ndarray
    prediction_mu_mean: np.ndarray
    prediction_table1: np.ndarray


@dataclass(frozen=True)
class CalibrationStudy:
    """All presets, the baseline (Table 1 law on the default stave) and the settings."""

    presets: dict
    baseline_speeds_m_s: np.ndarray
    baseline_table1: np.ndarray
    baseline_mu_mean: np.ndarray
    settings: dict
    tolerance: float

    def to_dict(self) -> dict:
        """Plain JSON-ready numbers (3 decimals for coefficients)."""
        def r3(a):
            return [round(float(x), 3) for x in np.atleast_1d(a)]

        out = {"tolerance": self.tolerance, "settings": self.settings,
               "baseline": {"speed_m_s": r3(self.baseline_speeds_m_s), "table1": r3(self.baseline_table1),
                            "mu_mean_default_stave": r3(self.baseline_mu_mean)}, "presets": {}}
        for name, p in self.presets.items():
            f = p.fit
            out["presets"][name] = {
                "ranges": {k: [float(f"{x:.4g}") for x in v] for k, v in p.ranges.items()},
                "best_fit": {k: float(f"{v:.4g}") for k, v in f.theta.items()},
                "natural_frequency_hz": round(f.natural_frequency_hz, 1),
                "mu_mean": r3(f.mu_mean), "residuals": r3(f.residuals), "stick_fraction": r3(f.stick_fraction),
                "max_abs_residual": round(f.max_abs_residual, 4), "meets_tolerance": f.meets_tolerance,
                "starts": [{"max_abs_residual": round(s["max_abs_residual"], 4),
                            "theta": {k: float(f"{v:.4g}") for k, v in s["theta"].items()}} for s in f.starts],
                "consistent": {"n_samples": p.consistent.n_samples, "n_kept": int(len(p.consistent.kept)),
                               "ranges": {k: [float(f"{x:.4g}") for x in v] for k, v in p.consistent.ranges.items()},
                               "worst_min": round(float(p.consistent.worst.min()), 4)},
                "band_hz": list(p.band_hz), "fit_in_band": p.fit_in_band,
                "preset_overlaps_band": p.preset_overlaps_band,
                "prediction_196_489_rpm": {"speed_m_s": r3(p.prediction_speeds_m_s),
                                           "mu_mean": r3(p.prediction_mu_mean), "table1": r3(p.prediction_table1)},
            }
        return out


def _prediction(theta, settings):
    """The fitted stave's mean at Table 1's rows above 141 rpm (not fitted)."""
    table = load_table1()
    v_all, mu_all = table1_targets(table, max_speed_rpm=1e4)
    keep = v_all > table1_targets(table)[0].max() + 1e-9
    res, _ = stave_residuals(theta, v_all[keep], mu_all[keep], settings)
    return v_all[keep], res + mu_all[keep], mu_all[keep]


def _one_preset(name, preset, geometry, n_starts, n_consistent, radius, seed, settings, max_nfev):
    bounds = CalibrationBounds.from_preset(preset, geometry)
    fit = fit_table1(bounds, n_starts=n_starts, seed=seed, settings=settings, max_nfev=max_nfev)
    cons = consistent_set(bounds, fit.vector, radius=radius, n_samples=n_consistent, seed=seed + 1, settings=settings)
    r = preset.ranges(geometry)
    f_lo, f_hi = r["natural_frequency_hz"]
    band = tuple(float(b) for b in FRICTION_BAND_HZ)
    v, mu, tab = _prediction(fit.vector, settings)
    return PresetCalibration(name, r, fit, cons, band, band[0] <= fit.natural_frequency_hz <= band[1],
                             f_lo <= band[1] and f_hi >= band[0], v, mu, tab)


def calibration_study(presets=None, *, n_starts=2, n_consistent=32, consistent_radius=0.02, seed=0,
                      settings=FIT_SETTINGS, max_nfev=40) -> CalibrationStudy:
    """Run the stave-level inverse problem for each liner preset (module docstring).

    Parameters
    ----------
    presets : sequence of str, optional
        Names in ``models/liners.toml`` (default all).
    n_starts, seed, max_nfev
        Of :func:`~rotorbearing.calibration.inverse.fit_table1`.
    n_consistent : int
        Samples of :func:`~rotorbearing.calibration.inverse.consistent_set` around each best fit
        (a power of 2: scrambled Sobol points).
    consistent_radius : float
        Half-width of the sampled box in normalised coordinates (0.1 kept no sample in the run of
        docs/calibration.md, 0.02 kept 5-6 of 32).
    settings : RecordSettings
        Stave records.

    Returns
    -------
    CalibrationStudy
    """
    geometry, all_presets = load_liners()
    names = list(all_presets) if presets is None else list(presets)
    unknown = sorted(set(names) - set(all_presets))
    if unknown:
        raise ParameterError(f"presets: unknown liner preset(s) {unknown}; allowed: {sorted(all_presets)}")
    out = {n: _one_preset(n, all_presets[n], geometry, n_starts, n_consistent, consistent_radius, seed, settings,
                         max_nfev)
           for n in names}
    v, mu = table1_targets()
    base = mean_friction_curve(fit_stribeck(load_table1()), v, StaveOscillator(), settings)
    return CalibrationStudy(out, v, mu, np.array([b.mu_mean for b in base]), asdict(settings), TABLE1_TOLERANCE)

