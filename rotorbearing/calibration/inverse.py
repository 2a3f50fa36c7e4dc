"""The inverse problem at the stave level: a local law whose stave mean reproduces Table 1.

Find the local law ``mu_local(v_rel) = mu1 + (mu0 - mu1) exp(-a v_rel)`` (the paper's eq. (5),
:class:`rotorbearing.friction.Stribeck`; mu0 is the law below the table's 0.20 m/s), the stave
damping ratio and the stave's stiffness and mass within a liner preset's ranges, such that the
stave-level mean :func:`~rotorbearing.calibration.stave_mean.mean_friction` at the belt speeds
of Table 1's 7 rows of 22-141 rpm reproduces the measured coefficients within 0.02 absolute.

Method: bounded nonlinear least squares (``scipy.optimize.least_squares``, trust-region
reflective, finite-difference Jacobian) on the residuals ``mu_mean(v_i) - mu_table(v_i)``, in
normalised coordinates (each parameter mapped to [0, 1] over its bounds, logarithmically for
a, k and m), from several starts (the Table 1 Stribeck fit at the middle of the stave ranges,
then scrambled Sobol points, seeded). The set of parameters consistent with the data is
sampled (:func:`consistent_set`): scrambled Sobol points in a box around the best fit, kept
where every residual is within the tolerance.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import least_squares
from scipy.stats import qmc

from rotorbearing._validation import ParameterError, check_int, check_real
from rotorbearing.calibration.stave_mean import RecordSettings, StaveOscillator, mean_friction, segment_normal_force_n
from rotorbearing.friction import Stribeck, load_table1
from rotorbearing.friction.fit import fit_stribeck
from rotorbearing.units import rpm_to_surface_speed

__all__ = ["PARAMETER_NAMES", "TABLE1_TOLERANCE", "FIT_SETTINGS", "CalibrationBounds", "table1_targets",
           "local_law", "stave_of", "stave_residuals", "FitResult", "fit_table1", "ConsistentSet", "consistent_set"]

#: The identified parameters, in the order of every parameter vector.
PARAMETER_NAMES = ("mu0", "mu1", "a_s_m", "damping_ratio", "stiffness_n_m", "mass_kg")

#: Parameters mapped logarithmically onto [0, 1].
_LOG = (False, False, True, False, True, True)

#: The calibration constraint: |mu_mean - Table 1| <= 0.02 at each of the 7 speeds [-].
TABLE1_TOLERANCE = 0.02

#: Record settings of the fits: 0.03 s transient and 0.05 s averaged (at least 10 whole cycles);
#: the convergence measured in docs/calibration.md moves the mean by < 2e-4 from these to 4x longer.
FIT_SETTINGS = RecordSettings(transient_s=0.03, record_s=0.05)


@dataclass(frozen=True)
class CalibrationBounds:
    """Bounds [lo, hi] of each parameter of :data:`PARAMETER_NAMES` (units in the names)."""

    mu0: tuple = (0.05, 1.5)
    mu1: tuple = (0.01, 0.5)
    a_s_m: tuple = (0.05, 50.0)
    damping_ratio: tuple = (0.0, 0.2)
    stiffness_n_m: tuple = (1e7, 5e7)
    mass_kg: tuple = (0.04, 0.25)

    def __post_init__(self):
        for name, log in zip(PARAMETER_NAMES, _LOG):
            lo, hi = getattr(self, name)
            check_real(f"bounds.{name}[0]", lo, 0.0, lo_open=log)
            check_real(f"bounds.{name}[1]", hi, lo, lo_open=False)
            object.__setattr__(self, name, (float(lo), float(hi)))

    @classmethod
    def from_preset(cls, preset, geometry, **overrides):
        """Stiffness, mass and damping ratio from a liner preset's ranges; the law's bounds default."""
        r = preset.ranges(geometry)
        kw = {"damping_ratio": r["damping_ratio"], "stiffness_n_m": r["stiffness_n_m"], "mass_kg": r["mass_kg"]}
        kw.update(overrides)
        return cls(**kw)

    def as_arrays(self):
        """(lo, hi) arrays over :data:`PARAMETER_NAMES`."""
        lo = np.array([getattr(self, n)[0] for n in PARAMETER_NAMES])
        hi = np.array([getattr(self, n)[1] for n in PARAMETER_NAMES])
        return lo, hi

    def to_unit(self, theta):
        """Parameters -> [0, 1]^6 (log for a, k, m); a degenerate range maps to 0."""
        lo, hi = self.as_arrays()
        th = np.asarray(theta, dtype=float)
        out = np.zeros(len(PARAMETER_NAMES))
        for i, log in enumerate(_LOG):
            if hi[i] > lo[i]:
                out[i] = (math.log(th[i] / lo[i]) / math.log(hi[i] / lo[i]) if log
                          else (th[i] - lo[i]) / (hi[i] - lo[i]))
        return out

    def from_unit(self, u):
        """[0, 1]^6 -> parameters."""
        lo, hi = self.as_arrays()
        u = np.clip(np.asarray(u, dtype=float), 0.0, 1.0)
        return np.array([lo[i] * (hi[i] / lo[i]) ** u[i] if log else lo[i] + u[i] * (hi[i] - lo[i])
                         for i, log in enumerate(_LOG)])


def table1_targets(table=None, max_speed_rpm=141.0):
    """Belt speeds ``pi D n / 60`` [m/s] and coefficients [-] of Table 1's rows up to ``max_speed_rpm``
    (the 7 rows 22-141 rpm of the falling branch by default), ascending in speed."""
    table = load_table1() if table is None else table
    check_real("max_speed_rpm", max_speed_rpm, 0.0, lo_open=True)
    keep = np.asarray(table.speed_rpm) <= max_speed_rpm
    if not keep.any():
        raise ParameterError(f"max_speed_rpm = {max_speed_rpm:g} keeps no row of Table 1")
    order = np.argsort(np.asarray(table.speed_rpm)[keep])
    rpm = np.asarray(table.speed_rpm, dtype=float)[keep][order]
    return rpm_to_surface_speed(rpm, table.diameter_m), np.asarray(table.mu, dtype=float)[keep][order]


def local_law(theta) -> Stribeck:
    """The local law of a parameter vector (eq. (5), extrapolated beyond the table's speeds)."""
    return Stribeck(mu0=float(theta[0]), mu1=float(theta[1]), a=float(theta[2]), name="local")


def stave_of(theta, normal_force_n=None) -> StaveOscillator:
    """The stave of a parameter vector, at one segment's 0.2 MPa load unless ``normal_force_n`` [N]."""
    n = segment_normal_force_n() if normal_force_n is None else normal_force_n
    return StaveOscillator(mass_kg=float(theta[5]), stiffness_n_m=float(theta[4]), damping_ratio=float(theta[3]),
                           normal_force_n=n)


def stave_residuals(theta, speeds_m_s, targets, settings=FIT_SETTINGS, normal_force_n=None):
    """``mu_mean(v_i) - target_i`` [-] and the :class:`StaveMean` records at each speed."""
    law, stave = local_law(theta), stave_of(theta, normal_force_n)
    means = [mean_friction(law, v, stave, settings) for v in speeds_m_s]
    return np.array([m.mu_mean for m in means]) - np.asarray(targets, dtype=float), means


@dataclass(frozen=True)
class FitResult:
    """Best fit of :func:`fit_table1`.

    Attributes
    ----------
    theta : dict
        Parameters by :data:`PARAMETER_NAMES` (units in the names).
    speeds_m_s, targets, mu_mean, residuals, stick_fraction : ndarray
        Per Table 1 speed: belt speed [m/s], Table 1 [-], stave mean [-], mean - Table 1 [-],
        stick fraction [-].
    max_abs_residual : float
        Worst |residual| [-].
    meets_tolerance : bool
        ``max_abs_residual <= TABLE1_TOLERANCE``.
    natural_frequency_hz : float
        The fitted stave's sqrt(k / m) / (2 pi) [Hz].
    nfev : int
        Residual evaluations of all starts.
    starts : list of dict
        Each start's end point and worst residual.
    """

    theta: dict
    speeds_m_s: np.ndarray
    targets: np.ndarray
    mu_mean: np.ndarray
    residuals: np.ndarray
    stick_fraction: np.ndarray
    max_abs_residual: float
    meets_tolerance: bool
    natural_frequency_hz: float
    nfev: int
    starts: list = field(default_factory=list)

    @property
    def vector(self) -> np.ndarray:
        return np.array([self.theta[n] for n in PARAMETER_NAMES])


def _initial_points(bounds, n_starts, seed, x0=None):
    """``x0``, or the Table 1 Stribeck fit at the middle of the stave ranges; then Sobol points in [0, 1]^6."""
    lo, hi = bounds.as_arrays()
    if x0 is None:
        s = fit_stribeck(load_table1())
        mid = bounds.from_unit(np.full(len(PARAMETER_NAMES), 0.5))
        x0 = [s.mu0, s.mu1, s.a, mid[3], mid[4], mid[5]]
    first = np.clip(np.asarray(x0, dtype=float), lo, hi)
    pts = [bounds.to_unit(first)]
    if n_starts > 1:
        pts += list(qmc.Sobol(len(PARAMETER_NAMES), scramble=True, seed=seed).random(n_starts - 1))
    return pts


def fit_table1(bounds=None, *, n_starts=3, seed=0, settings=FIT_SETTINGS, speeds_m_s=None, targets=None,
               max_nfev=60, normal_force_n=None, x0=None) -> FitResult:
    """Least-squares fit of the stave mean to Table 1 (module docstring).

    Parameters
    ----------
    bounds : CalibrationBounds, optional
        Parameter bounds (default: the polymer-like default box). A degenerate range fixes a parameter.
    n_starts : int
        Starts (>= 1): the Table 1 fit first, then seeded Sobol points.
    seed : int
        Seed of the Sobol points.
    settings : RecordSettings
        Stave records of each evaluation.
    speeds_m_s, targets : array_like, optional
        Data to fit (default: Table 1's 7 rows of 22-141 rpm).
    max_nfev : int
        Residual evaluations per start.
    normal_force_n : float, optional
        Stave normal force [N] (default one segment at 0.2 MPa).
    x0 : array_like, optional
        First start, a parameter vector (clipped to the bounds); default the Table 1 Stribeck
        fit at the middle of the stave ranges.

    Returns
    -------
    FitResult
    """
    bounds = CalibrationBounds() if bounds is None else bounds
    check_int("n_starts", n_starts, 1, 1000)
    check_int("max_nfev", max_nfev, 1, 100000)
    if (speeds_m_s is None) != (targets is None):
        raise ParameterError("speeds_m_s and targets must be given together")
    if speeds_m_s is None:
        speeds_m_s, targets = table1_targets()
    speeds = np.asarray(speeds_m_s, dtype=float)
    targets = np.asarray(targets, dtype=float)
    if speeds.ndim != 1 or speeds.shape != targets.shape or speeds.size == 0:
        raise ParameterError(f"speeds_m_s {speeds.shape} and targets {targets.shape} must be equal 1-D shapes")
    lo, hi = bounds.as_arrays()
    free = hi > lo
    nfev = 0

    def full(u_free, u0):
        u = u0.copy()
        u[free] = u_free
        return bounds.from_unit(u)

    def fun(u_free, u0):
        nonlocal nfev
        nfev += 1
        return stave_residuals(full(u_free, u0), speeds, targets, settings, normal_force_n)[0]

    best, starts = None, []
    if x0 is not None and np.shape(x0) != (len(PARAMETER_NAMES),):
        raise ParameterError(f"x0 must have {len(PARAMETER_NAMES)} entries {PARAMETER_NAMES}, got shape {np.shape(x0)}")
    for u0 in _initial_points(bounds, n_starts, seed, x0):
        if free.any():
            sol = least_squares(fun, u0[free], args=(u0,), bounds=(0.0, 1.0), diff_step=1e-2, max_nfev=max_nfev,
                                x_scale=1.0)
            theta = full(sol.x, u0)
        else:
            theta = bounds.from_unit(u0)
        res = stave_residuals(theta, speeds, targets, settings, normal_force_n)[0]
        worst = float(np.max(np.abs(res)))
        starts.append({"theta": dict(zip(PARAMETER_NAMES, map(float, theta))), "max_abs_residual": worst})
        if best is None or float(res @ res) < float(best[1] @ best[1]):
            best = (theta, res)
    theta, _ = best
    res, means = stave_residuals(theta, speeds, targets, settings, normal_force_n)
    worst = float(np.max(np.abs(res)))
    st = stave_of(theta, normal_force_n)
    return FitResult(dict(zip(PARAMETER_NAMES, map(float, theta))), speeds, targets,
                     np.array([m.mu_mean for m in means]), res, np.array([m.stick_fraction for m in means]), worst,
                     worst <= TABLE1_TOLERANCE, st.natural_frequency_hz, nfev, starts)


@dataclass(frozen=True)
class ConsistentSet:
    """Parameters consistent with the data: sampled points with every residual within the tolerance.

    Attributes
    ----------
    kept : ndarray (n_kept, 6)
        The consistent parameter vectors (:data:`PARAMETER_NAMES`).
    worst : ndarray (n_samples,)
        Worst |residual| of every sample [-].
    n_samples : int
    ranges : dict
        name -> (min, max) over the kept points (empty if none is kept).
    tolerance : float
    """

    kept: np.ndarray
    worst: np.ndarray
    n_samples: int
    ranges: dict
    tolerance: float


def consistent_set(bounds, centre, *, radius=0.1, n_samples=32, seed=1, tolerance=TABLE1_TOLERANCE,
                   settings=FIT_SETTINGS, speeds_m_s=None, targets=None) -> ConsistentSet:
    """Sample the box of half-width ``radius`` (in normalised coordinates, clipped to [0, 1]) around
    ``centre`` (a parameter vector) with scrambled Sobol points; keep those within ``tolerance``."""
    check_real("radius", radius, 0.0, 1.0, lo_open=True)
    check_int("n_samples", n_samples, 1, 100000)
    check_real("tolerance", tolerance, 0.0, 1.0, lo_open=True)
    if speeds_m_s is None:
        speeds_m_s, targets = table1_targets()
    lo, hi = bounds.as_arrays()
    free = hi > lo
    c = bounds.to_unit(centre)
    pts = qmc.Sobol(len(PARAMETER_NAMES), scramble=True, seed=seed).random(n_samples)
    kept, worst = [], []
    for p in pts:
        u = np.where(free, np.clip(c + radius * (2.0 * p - 1.0), 0.0, 1.0), c)
        theta = bounds.from_unit(u)
        w = float(np.max(np.abs(stave_residuals(theta, speeds_m_s, targets, settings)[0])))
        worst.append(w)
        if w <= tolerance:
            kept.append(theta)
    kept = np.array(kept).reshape(-1, len(PARAMETER_NAMES))
    ranges = ({n: (float(kept[:, i].min()), float(kept[:, i].max())) for i, n in enumerate(PARAMETER_NAMES)}
              if len(kept) else {})
    return ConsistentSet(kept, np.array(worst), int(n_samples), ranges, float(tolerance))
