"""The joint calibration: Table 1 at the bearing level and the location of the Fig. 3 band, nothing else.

Targets (issue 15, section 1):

1. **Table 1**: the bearing-level coefficient at 0.2 MPa at the 7 speeds of 22-141 rpm within
   0.02 absolute. The bearing level is what the rig measured and what the multibody model's
   ``mu_b`` is, friction torque over (R x total normal force): with the staves independent
   (shaft held at its static position) that is the force-weighted mean of the stave means,

       mu_b(v) = sum_i N_i mu_mean(v; N_i) / sum_i N_i,                          (1)

   over the stave of each contact segment at its own normal force ``N_i``. The default forces are
   the multibody model's static segment forces under its 0.2 MPa load case
   (:data:`rotorbearing.friction.pressure.TABLE1_SEGMENT_FORCES_N`, 1534-7994 N, 426-82 kPa): a
   stave's stick-slip mean depends on its normal force, so one stave at the nominal 3749 N
   (:mod:`rotorbearing.calibration.inverse`) is not the bearing.
2. **The band**: at 87 rpm under 0.2 MPa, the friction vibration of the analysed stave (the most
   loaded segment, 426 kPa) lies in 1.1-1.6 kHz (:data:`rotorbearing.analysis.bands.FRICTION_BAND_HZ`).
   Its frequency is the stave's stick-slip cycle rate, whole cycles over their duration
   (:attr:`StaveMean.n_cycles` / :attr:`StaveMean.averaged_s`), not the natural frequency: a
   stick-slip cycle with stick phases is slower than ``f_n``. A stave that slides steadily at
   87 rpm has no friction vibration; its frequency is then taken as ``f_n`` (where a damped
   ring-down would show) and the residual below is still a distance to the band.

Residuals: the 7 ``mu_b(v_i) - Table 1_i`` and one band residual
``TABLE1_TOLERANCE * d / BAND_SCALE_HZ``, with d the distance of the frequency from the band
(0 inside it): 250 Hz (the band's half-width) outside the band weighs as a 0.02 miss.

Method: bounded nonlinear least squares as in :func:`~rotorbearing.calibration.inverse.fit_table1`
(``scipy.optimize.least_squares``, trust-region reflective, finite differences, normalised
coordinates), from the given starts. No Bayesian library: with a deterministic model whose error
(the stave mean's sub-step bias, 2e-4) is two orders under the tolerance, the question is whether
the feasible set is empty, which the worst residual answers; a likelihood would need a noise
model for Table 1 that the paper does not give.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import least_squares

from rotorbearing._validation import ParameterError, check_int, check_real
from rotorbearing.analysis.bands import FRICTION_BAND_HZ
from rotorbearing.analysis.stave_regime import STEADY_SLIDING_REL
from rotorbearing.calibration.inverse import (
    FIT_SETTINGS,
    PARAMETER_NAMES,
    TABLE1_TOLERANCE,
    CalibrationBounds,
    local_law,
    stave_of,
    table1_targets,
)
from rotorbearing.calibration.stave_mean import mean_friction
from rotorbearing.friction.pressure import TABLE1_SEGMENT_FORCES_N
from rotorbearing.units import rpm_to_surface_speed

__all__ = ["BAND_SPEED_RPM", "BAND_SCALE_HZ", "JOINT_STARTS", "BearingMean", "bearing_mean", "band_frequency_hz",
           "joint_residuals", "JointFit", "fit_joint", "run_joint_calibration"]

#: Speed of the band target (Fig. 3): 87 rpm [rpm].
BAND_SPEED_RPM = 87.0

#: Distance from the band [Hz] that weighs as a Table 1 miss of TABLE1_TOLERANCE: the band's half-width.
BAND_SCALE_HZ = 0.5 * (FRICTION_BAND_HZ[1] - FRICTION_BAND_HZ[0])


@dataclass(frozen=True)
class BearingMean:
    """Eq. (1) at one speed: the bearing mean and its staves.

    Attributes
    ----------
    speed_m_s : float
        Belt speed [m/s].
    mu_b : float
        Force-weighted mean of the stave means, eq. (1) [-].
    staves : tuple of StaveMean
        One per segment force, in the order of the forces.
    forces_n : tuple of float
        Segment normal forces [N].
    """

    speed_m_s: float
    mu_b: float
    staves: tuple
    forces_n: tuple

    @property
    def stick_fraction(self) -> float:
        """Force-weighted stick fraction of the staves [-]."""
        w = np.asarray(self.forces_n)
        return float(np.dot(w, [s.stick_fraction for s in self.staves]) / w.sum())


def _forces(forces_n):
    f = tuple(float(x) for x in (TABLE1_SEGMENT_FORCES_N if forces_n is None else forces_n))
    if not f or any(not (x > 0.0) for x in f):
        raise ParameterError(f"forces_n must be positive segment normal forces [N], got {list(f)}")
    return f


def bearing_mean(theta, speed_m_s, forces_n=None, settings=FIT_SETTINGS, law=None) -> BearingMean:
    """Eq. (1): the force-weighted mean of the stave means at belt speed ``speed_m_s`` [m/s].

    Parameters
    ----------
    theta : array_like
        Parameter vector of :data:`~rotorbearing.calibration.inverse.PARAMETER_NAMES`.
    speed_m_s : float
        Belt speed [m/s].
    forces_n : sequence of float, optional
        Segment normal forces [N] (default the multibody model's under 0.2 MPa, module docstring).
    settings : RecordSettings
    law : FrictionLaw, optional
        The local law, instead of the Stribeck law of ``theta``'s first three entries (e.g. one with a
        viscous term); the stave is ``theta``'s either way.

    Returns
    -------
    BearingMean
    """
    f = _forces(forces_n)
    law = local_law(theta) if law is None else law
    staves = tuple(mean_friction(law, speed_m_s, stave_of(theta, n), settings) for n in f)
    mu_b = sum(n * s.mu_mean for n, s in zip(f, staves)) / sum(f)
    return BearingMean(float(speed_m_s), float(mu_b), staves, f)


def band_frequency_hz(theta, stave_mean, normal_force_n) -> float:
    """Friction-vibration frequency of a stave record [Hz]: its cycle rate, or ``f_n`` in steady sliding.

    Steady sliding: a peak-to-peak displacement under ``STEADY_SLIDING_REL`` (1e-3) of the mean
    deflection ``N mu_mean / k`` (the criterion of :func:`rotorbearing.analysis.stave_regime.steady_sliding`,
    which :func:`~rotorbearing.calibration.stave_mean.mean_friction` uses), or fewer than 2 whole cycles.
    """
    stave = stave_of(theta, normal_force_n)
    deflection_m = normal_force_n * abs(stave_mean.mu_mean) / stave.stiffness_n_m
    moving = 2.0 * stave_mean.amplitude_m > STEADY_SLIDING_REL * deflection_m
    if moving and stave_mean.n_cycles >= 2 and stave_mean.averaged_s > 0.0:
        return stave_mean.n_cycles / stave_mean.averaged_s
    return stave.natural_frequency_hz


def _band_residual(freq_hz, band_hz):
    d = max(band_hz[0] - freq_hz, freq_hz - band_hz[1], 0.0)
    return TABLE1_TOLERANCE * d / BAND_SCALE_HZ


def joint_residuals(theta, speeds_m_s, targets, forces_n=None, settings=FIT_SETTINGS, band_hz=FRICTION_BAND_HZ,
                    law=None):
    """The 8 residuals (module docstring) and the :class:`BearingMean` of each speed.

    The band speed (87 rpm) must be among ``speeds_m_s``; its analysed stave is the one of the
    largest force. ``law``: the local law instead of ``theta``'s (:func:`bearing_mean`). Returns
    ``(residuals, means, band_frequency_hz)``.
    """
    speeds = np.asarray(speeds_m_s, dtype=float)
    v87 = float(rpm_to_surface_speed(BAND_SPEED_RPM))
    i87 = int(np.argmin(np.abs(speeds - v87)))
    if abs(speeds[i87] - v87) > 1e-6:
        raise ParameterError(f"speeds_m_s must contain the band speed {v87:.4f} m/s ({BAND_SPEED_RPM:g} rpm)")
    means = [bearing_mean(theta, v, forces_n, settings, law=law) for v in speeds]
    analysed = int(np.argmax(means[i87].forces_n))
    freq = band_frequency_hz(theta, means[i87].staves[analysed], means[i87].forces_n[analysed])
    res = np.array([m.mu_b for m in means]) - np.asarray(targets, dtype=float)
    return np.append(res, _band_residual(freq, band_hz)), means, float(freq)


@dataclass(frozen=True)
class JointFit:
    """Best joint fit of :func:`fit_joint`.

    Attributes
    ----------
    theta : dict
        :data:`PARAMETER_NAMES` -> value (units in the names).
    speeds_m_s, targets, mu_b, residuals, stick_fraction : ndarray
        Table 1 speeds [m/s] and values [-], eq. (1) [-], ``mu_b - Table 1`` [-], force-weighted stick fraction [-].
    band_frequency_hz : float
        The analysed stave's friction-vibration frequency at 87 rpm [Hz].
    in_band : bool
    natural_frequency_hz : float
        ``f_n`` of the stave [Hz].
    max_abs_residual : float
        Worst |Table 1 residual| [-].
    meets_targets : bool
        Every Table 1 residual within TABLE1_TOLERANCE and the frequency in the band.
    nfev : int
    starts : list of dict
        Each start's end point, worst Table 1 residual and band frequency.
    """

    theta: dict
    speeds_m_s: np.ndarray
    targets: np.ndarray
    mu_b: np.ndarray
    residuals: np.ndarray
    stick_fraction: np.ndarray
    band_frequency_hz: float
    in_band: bool
    natural_frequency_hz: float
    max_abs_residual: float
    meets_targets: bool
    nfev: int
    starts: list = field(default_factory=list)

    @property
    def vector(self) -> np.ndarray:
        return np.array([self.theta[n] for n in PARAMETER_NAMES])


def _evaluate(theta, speeds, targets, forces_n, settings, band_hz, nfev, starts):
    res, means, freq = joint_residuals(theta, speeds, targets, forces_n, settings, band_hz)
    table = res[:-1]
    worst = float(np.max(np.abs(table)))
    in_band = band_hz[0] <= freq <= band_hz[1]
    return JointFit(dict(zip(PARAMETER_NAMES, map(float, theta))), speeds, np.asarray(targets, dtype=float),
                    np.array([m.mu_b for m in means]), table, np.array([m.stick_fraction for m in means]), freq,
                    bool(in_band), stave_of(theta).natural_frequency_hz, worst,
                    bool(worst <= TABLE1_TOLERANCE and in_band), nfev, starts)


def fit_joint(bounds: CalibrationBounds, starts, *, forces_n=None, settings=FIT_SETTINGS, max_nfev=30,
              band_hz=FRICTION_BAND_HZ) -> JointFit:
    """Least squares on the 8 joint residuals (module docstring) from each start; the best by sum of squares.

    Parameters
    ----------
    bounds : CalibrationBounds
        Parameter bounds (a degenerate range fixes a parameter).
    starts : sequence of array_like
        Start vectors over :data:`PARAMETER_NAMES` (clipped to the bounds).
    forces_n : sequence of float, optional
        Segment normal forces [N] of eq. (1).
    settings : RecordSettings
    max_nfev : int
        Residual evaluations per start (the finite-difference Jacobian's not counted).
    band_hz : (float, float)
        The band [Hz].

    Returns
    -------
    JointFit
    """
    check_int("max_nfev", max_nfev, 1, 100000)
    check_real("band_hz[0]", band_hz[0], 0.0, lo_open=True)
    check_real("band_hz[1]", band_hz[1], band_hz[0], lo_open=True)
    starts = [np.asarray(s, dtype=float) for s in starts]
    if not starts or any(s.shape != (len(PARAMETER_NAMES),) for s in starts):
        raise ParameterError(f"starts must be vectors of {len(PARAMETER_NAMES)} entries {PARAMETER_NAMES}")
    speeds, targets = table1_targets()
    lo, hi = bounds.as_arrays()
    free = hi > lo
    count = [0]

    def fun(u_free, u0):
        count[0] += 1
        u = u0.copy()
        u[free] = u_free
        return joint_residuals(bounds.from_unit(u), speeds, targets, forces_n, settings, band_hz)[0]

    best, log = None, []
    for s in starts:
        u0 = bounds.to_unit(np.clip(s, lo, hi))
        if free.any():
            sol = least_squares(fun, u0[free], args=(u0,), bounds=(0.0, 1.0), diff_step=1e-2, max_nfev=max_nfev)
            u0[free] = sol.x
            cost = 2.0 * sol.cost
        else:
            cost = float(np.sum(fun(u0[free], u0) ** 2))
        theta = bounds.from_unit(u0)
        log.append({"theta": dict(zip(PARAMETER_NAMES, map(float, theta))), "cost": float(cost)})
        if best is None or cost < best[1]:
            best = (theta, cost)
    out = _evaluate(best[0], speeds, targets, forces_n, settings, band_hz, count[0], log)
    return out


#: The starts of the run recorded in models/calibration.toml: the single-stave polymer solution of
#: docs/calibration.md (mu0 0.802, mu1 0.011, a 1.404, zeta 0.027, k 4.85e7, m 0.227) and a point with a
#: higher static coefficient and a softer, lighter stave.
JOINT_STARTS = ((0.802, 0.011, 1.404, 0.027, 4.85e7, 0.227), (1.0, 0.011, 1.0, 0.03, 3.0e7, 0.2))


def run_joint_calibration(preset="polymer", *, starts=JOINT_STARTS, max_nfev=20, settings=FIT_SETTINGS) -> JointFit:
    """The joint calibration as recorded in ``models/calibration.toml``: :func:`fit_joint` over a liner
    preset's ranges (``models/liners.toml``) from :data:`JOINT_STARTS`, 20 evaluations per start
    (measured: 172 evaluations, 258 s of CPU on the shared 2-core machine).

    Parameters
    ----------
    preset : str
        Liner preset name (``"polymer"``: the only preset whose frequency range reaches the band;
        rubber rings at 141-729 Hz, composite at >= 3.75 kHz).
    starts, max_nfev, settings
        Of :func:`fit_joint`.
    """
    from rotorbearing.calibration.liners import load_liners

    geometry, presets = load_liners()
    if preset not in presets:
        raise ParameterError(f"preset = {preset!r} is not one of {sorted(presets)}")
    return fit_joint(CalibrationBounds.from_preset(presets[preset], geometry), starts, max_nfev=max_nfev,
                     settings=settings)
