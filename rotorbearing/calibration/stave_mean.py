"""Stave-level mean friction: the time-mean friction coefficient a 1-DOF stave shows on a belt.

One stave of the bearing, a 1-DOF oscillator in the sliding direction under a constant
normal force N and a belt (journal surface) moving at a constant speed v::

    m x'' + c x' + k x = N mu_s(v - x')                                    (1)

(:mod:`rotorbearing.multibody.stave_stepper`, integrated by its compiled sub-stepper
:mod:`rotorbearing.kernels.staves`: implicit trapezoidal rule with error control through
stick-slip; ``mu_s`` is the local law with the regularised sign). The bearing-level
coefficient of the rig, friction torque over (R x load), becomes for one stave

    mu_mean(v) = <N mu_s(v - x')> / N,                                     (2)

the time-mean of the friction force over the mean normal force. Averaging (1) over a window
[t_a, t_b] of length T gives the exact identity

    <N mu_s> = k <x> + c (x_b - x_a) / T + m (x'_b - x'_a) / T,             (3)

which is how (2) is evaluated: ``<x>`` of the smooth displacement (trapezoidal rule on the
sub-stepper's Hermite samples) instead of the friction force, which jumps at every
stick-slip transition. The window is a whole number of cycles of the stave's motion: from
the first to the last upward crossing of x through its mean (interpolated between samples),
so that an incomplete cycle does not bias the mean; in steady sliding (no crossing) it is the
whole record after the transient. With constant N and v the system is autonomous in a
plane, so its attractor is an equilibrium (steady sliding, then ``mu_mean = mu_local(v)``
exactly) or a limit cycle, and the mean over whole cycles converges once the transient
is gone; :attr:`StaveMean.half_difference_mu` (the means of the first and second halves of
the cycles) measures it.

Start. ``"sliding"`` (default): steady sliding ``x = N mu(v) / k``, the stave velocity
perturbed by ``perturbation`` v: steady sliding is kept where it is stable even if a
stick-slip cycle coexists, as in the rig's slow run-down from high speed, where every speed
starts from the previous, sliding, state. ``"rest"``: x = 0, x' = 0 (a start from rest;
where sliding and stick-slip coexist it may land on the cycle).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from rotorbearing._validation import ParameterError, check_choice, check_real
from rotorbearing.analysis.stave_regime import steady_sliding
from rotorbearing.friction import TABLE1_PRESSURE_PA
from rotorbearing.kernels.oscillator import linearised_damping
from rotorbearing.multibody.stave_stepper import StaveSubstepper
from rotorbearing.units import SHAFT_DIAMETER_M

__all__ = ["SEGMENT_LENGTH_M", "segment_normal_force_n", "StaveOscillator",
           "RecordSettings", "StaveMean", "mean_friction", "mean_friction_curve", "critical_damping_ratio"]

#: Axial length of one contact segment (one stave): 0.608 m / 6 [m] (models/stern_shaft.toml).
SEGMENT_LENGTH_M = 0.608 / 6.0


def segment_normal_force_n(pressure_pa=TABLE1_PRESSURE_PA, length_m=SEGMENT_LENGTH_M,
                           diameter_m=SHAFT_DIAMETER_M) -> float:
    """Normal force on one segment at a specific pressure, ``p l D`` [N] (3749 N at 0.2 MPa)."""
    check_real("pressure_pa", pressure_pa, 0.0, 1e9, lo_open=True)
    check_real("length_m", length_m, 0.0, 100.0, lo_open=True)
    check_real("diameter_m", diameter_m, 0.0, 100.0, lo_open=True)
    return pressure_pa * length_m * diameter_m


@dataclass(frozen=True)
class StaveOscillator:
    """The 1-DOF stave of eq. (1).

    Parameters
    ----------
    mass_kg : float
        Modal mass [kg].
    stiffness_n_m : float
        Tangential stiffness [N/m].
    damping_ratio : float
        zeta [-]; ``c = 2 zeta sqrt(k m)``.
    normal_force_n : float
        Constant normal force [N] (default: one segment at 0.2 MPa).
    """

    mass_kg: float = 0.25
    stiffness_n_m: float = 0.25 * (2.0 * math.pi * 1350.0) ** 2
    damping_ratio: float = 0.02
    normal_force_n: float = segment_normal_force_n()

    def __post_init__(self):
        check_real("mass_kg", self.mass_kg, 0.0, 1e4, lo_open=True)
        check_real("stiffness_n_m", self.stiffness_n_m, 0.0, 1e13, lo_open=True)
        check_real("damping_ratio", self.damping_ratio, 0.0, 10.0)
        check_real("normal_force_n", self.normal_force_n, 0.0, 1e8, lo_open=True)

    @property
    def damping_n_s_m(self) -> float:
        """c = 2 zeta sqrt(k m) [N s/m]."""
        return 2.0 * self.damping_ratio * math.sqrt(self.stiffness_n_m * self.mass_kg)

    @property
    def natural_frequency_hz(self) -> float:
        """sqrt(k / m) / (2 pi) [Hz]."""
        return math.sqrt(self.stiffness_n_m / self.mass_kg) / (2.0 * math.pi)


@dataclass(frozen=True)
class RecordSettings:
    """How a stave record is run and averaged.

    Parameters
    ----------
    transient_s : float
        Discarded start [s].
    record_s : float
        Averaged record after the transient [s] (whole cycles inside it are used).
    samples_per_period : int
        Output samples per stave natural period (the sample rate is this times f_n).
    v_reg_m_s : float
        Regularisation speed of the friction sign [m/s] (the model's default 0.01 m/s).
    tol_v_m_s : float
        Local velocity error per sub-step [m/s]; 3e-5 m/s, 1/33 of the multibody model's default
        1e-3 m/s: at 22 rpm on the default stave the mean moves 0.1902 / 0.1883 / 0.1880 / 0.1878
        at 1e-3 / 1e-4 / 3e-5 / 1e-5 m/s (an independent Radau reference: 0.1877), so the
        model's default biases the stave mean by +0.0025 and 3e-5 m/s by +2e-4.
    start : {"sliding", "rest"}
        Initial state (module docstring).
    min_cycles : int
        Whole stick-slip cycles wanted in the averaging window: a record with fewer cycles (but at
        least one crossing) is run again with transient and record scaled up to reach them
        (slow cycles of a soft stave), at most to ``max_record_s``.
    max_record_s : float
        Longest transient + record of such a re-run [s].
    perturbation : float
        Stave velocity of the sliding start as a fraction of v [-].
    """

    transient_s: float = 0.05
    record_s: float = 0.1
    samples_per_period: int = 40
    v_reg_m_s: float = 1e-2
    tol_v_m_s: float = 3e-5
    start: str = "sliding"
    perturbation: float = 1e-2
    min_cycles: int = 10
    max_record_s: float = 5.0

    def __post_init__(self):
        check_real("transient_s", self.transient_s, 0.0, 100.0)
        check_real("record_s", self.record_s, 0.0, 100.0, lo_open=True)
        check_real("samples_per_period", self.samples_per_period, 8, 10000)
        check_real("v_reg_m_s", self.v_reg_m_s, 0.0, 1.0, lo_open=True)
        check_real("tol_v_m_s", self.tol_v_m_s, 0.0, 1.0, lo_open=True)
        check_choice("start", self.start, ("sliding", "rest"))
        check_real("perturbation", self.perturbation, 0.0, 1.0)
        check_real("min_cycles", self.min_cycles, 2, 1e6)
        check_real("max_record_s", self.max_record_s, self.transient_s + self.record_s, 1e3)


@dataclass(frozen=True)
class StaveMean:
    """Result of :func:`mean_friction` at one belt speed.

    Attributes
    ----------
    speed_m_s : float
        Belt speed v [m/s].
    mu_mean : float
        Time-mean friction coefficient, eq. (2) [-].
    mu_local : float
        The local law at v, ``mu(v)`` [-] (what steady sliding gives).
    stick_fraction : float
        Fraction of the averaged time with ``|v - x'| < v_reg`` [-].
    n_cycles : int
        Whole cycles averaged (0: steady sliding, the whole record averaged).
    averaged_s : float
        Length of the averaging window [s].
    half_difference_mu : float
        |mean over the first half of the cycles - mean over the second half| [-] (0 without cycles).
    amplitude_m : float
        Half the peak-to-peak stave displacement in the window [m].
    """

    speed_m_s: float
    mu_mean: float
    mu_local: float
    stick_fraction: float
    n_cycles: int
    averaged_s: float
    half_difference_mu: float
    amplitude_m: float


#: Output samples per call of the sub-stepper (its largest sub-step): with 40 samples a period, an eighth of it.
_CHUNK_SAMPLES = 5


def _run(law, speed_m_s, stave, settings):
    """Sample times [s], x [m], x' [m/s] of the stave after the transient (the sub-stepper's samples)."""
    fs = settings.samples_per_period * stave.natural_frequency_hz
    n_tr = int(math.ceil(settings.transient_s * fs))
    n = n_tr + int(math.ceil(settings.record_s * fs)) + 1
    sub = StaveSubstepper([0], stave.mass_kg, stave.stiffness_n_m, stave.damping_n_s_m, law, settings.v_reg_m_s,
                          tol_v_m_s=settings.tol_v_m_s, segment_area_m2=SEGMENT_LENGTH_M * SHAFT_DIAMETER_M)
    sub.set_samples(0.0, fs, n)
    if settings.start == "sliding":
        sub.x[:] = stave.normal_force_n * float(law.mu(speed_m_s)) / stave.stiffness_n_m
        sub.v[:] = settings.perturbation * speed_m_s
    fn, w = [stave.normal_force_n], [speed_m_s]
    sub.start(0.0, fn, w)
    # the sub-stepper's sub-steps never exceed the interval it is given: advance in intervals of
    # _CHUNK_SAMPLES samples (an eighth of a period), as the shaft steps bound them in the multibody model
    for j in range(_CHUNK_SAMPLES, n - 1 + _CHUNK_SAMPLES, _CHUNK_SAMPLES):
        sub.advance(min(j, n - 1) / fs, fn, w)
    t, x, v, _ = sub.history()
    if len(t) != n:
        raise RuntimeError(f"stave sub-stepper returned {len(t)} of {n} samples at v = {speed_m_s:g} m/s")
    return t[n_tr:], x[n_tr:, 0], v[n_tr:, 0]


def _window_mean(t, x, v, stave, ia, ib, ta, tb, xa, xb, va, vb):
    """Mean friction force [N] over [ta, tb] by eq. (3); samples ia..ib lie inside, the ends interpolated."""
    tw = np.concatenate([[ta], t[ia:ib + 1], [tb]])
    xw = np.concatenate([[xa], x[ia:ib + 1], [xb]])
    T = tb - ta
    return (stave.stiffness_n_m * np.trapezoid(xw, tw) / T + stave.damping_n_s_m * (xb - xa) / T
            + stave.mass_kg * (vb - va) / T)


def _crossings(t, x):
    """Upward crossings of x through its mean: (index of the sample before, time, velocity weight)."""
    xm = float(np.mean(x))
    i = np.nonzero((x[:-1] < xm) & (x[1:] >= xm))[0]
    th = (xm - x[i]) / (x[i + 1] - x[i])
    return xm, i, t[i] + th * (t[i + 1] - t[i]), th


def mean_friction(law, speed_m_s, stave=None, settings=None) -> StaveMean:
    """Time-mean friction coefficient of a stave on a belt at speed v, eq. (2).

    Parameters
    ----------
    law : FrictionLaw
        The local law ``mu_local(v_rel)`` (any law of :mod:`rotorbearing.friction`).
    speed_m_s : float
        Belt (journal surface) speed v [m/s], > 0.
    stave : StaveOscillator, optional
        Default: the model's stave (0.25 kg, 1350 Hz, zeta 0.02) at one segment's 0.2 MPa load.
    settings : RecordSettings, optional

    Returns
    -------
    StaveMean

    Examples
    --------
    >>> from rotorbearing.friction import Stribeck
    >>> r = mean_friction(Stribeck(mu0=0.3, mu1=0.1, a=1.0), 1.0, StaveOscillator(damping_ratio=1.0))
    >>> round(r.mu_mean, 4) == round(r.mu_local, 4)
    True
    """
    check_real("speed_m_s", speed_m_s, 0.0, 1e3, lo_open=True)
    stave = StaveOscillator() if stave is None else stave
    settings = RecordSettings() if settings is None else settings
    t, x, v = _run(law, float(speed_m_s), stave, settings)
    xm, idx, tc, th = _crossings(t, x)
    total_s = settings.transient_s + settings.record_s
    moving = not steady_sliding(x)  # steady sliding: no re-run for cycles
    if moving and len(idx) - 1 < settings.min_cycles and total_s < settings.max_record_s:
        scale = min(1.25 * settings.min_cycles / max(len(idx) - 1, 1), settings.max_record_s / total_s)
        settings = replace(settings, transient_s=settings.transient_s * scale, record_s=settings.record_s * scale)
        t, x, v = _run(law, float(speed_m_s), stave, settings)
        xm, idx, tc, th = _crossings(t, x)
    vc = v[idx] + th * (v[idx + 1] - v[idx])
    n_cycles = len(idx) - 1
    if n_cycles >= 2:
        a, b = 0, n_cycles
        f = _window_mean(t, x, v, stave, idx[a] + 1, idx[b], tc[a], tc[b], xm, xm, vc[a], vc[b])
        h = (a + b) // 2
        f1 = _window_mean(t, x, v, stave, idx[a] + 1, idx[h], tc[a], tc[h], xm, xm, vc[a], vc[h])
        f2 = _window_mean(t, x, v, stave, idx[h] + 1, idx[b], tc[h], tc[b], xm, xm, vc[h], vc[b])
        sel = slice(idx[a] + 1, idx[b] + 1)
        half, ta, tb = abs(f1 - f2) / stave.normal_force_n, tc[a], tc[b]
    else:
        n_cycles, sel, half = 0, slice(0, len(t)), 0.0
        ta, tb = t[0], t[-1]
        f = _window_mean(t, x, v, stave, 1, len(t) - 2, ta, tb, x[0], x[-1], v[0], v[-1])
    stick = float(np.mean(np.abs(speed_m_s - v[sel]) < settings.v_reg_m_s))
    xs = x[sel]
    return StaveMean(float(speed_m_s), float(f / stave.normal_force_n), float(law.mu(speed_m_s)), stick,
                     int(n_cycles), float(tb - ta), float(half), float(0.5 * (xs.max() - xs.min())))


def critical_damping_ratio(law, speed_m_s, stave=None) -> float:
    """Damping ratio above which steady sliding at belt speed v is linearly stable [-].

    Steady sliding is stable when the linearised damping ``c + N dmu/dv`` is positive
    (:func:`rotorbearing.kernels.oscillator.linearised_damping`), i.e. for
    ``zeta > -N mu'(v) / (2 sqrt(k m))``; 0 where the law rises. Above it the stave slides steadily
    and its mean is the law itself, ``mu_mean(v) = mu_local(v)``.

    Parameters
    ----------
    law : FrictionLaw
    speed_m_s : float
        Belt speed [m/s], > 0.
    stave : StaveOscillator, optional
        Mass, stiffness and normal force (its damping is not used).
    """
    check_real("speed_m_s", speed_m_s, 0.0, 1e3, lo_open=True)
    stave = StaveOscillator() if stave is None else stave
    c_crit = -linearised_damping(0.0, stave.normal_force_n, float(law.dmu_dv(speed_m_s)))
    return max(c_crit, 0.0) / (2.0 * math.sqrt(stave.stiffness_n_m * stave.mass_kg))


def mean_friction_curve(law, speeds_m_s, stave=None, settings=None) -> list:
    """:func:`mean_friction` at each belt speed [m/s]; a list of :class:`StaveMean`."""
    speeds = np.atleast_1d(np.asarray(speeds_m_s, dtype=float))
    if speeds.ndim != 1 or speeds.size == 0:
        raise ParameterError(f"speeds_m_s must be a non-empty 1-D sequence, got shape {speeds.shape}")
    return [mean_friction(law, s, stave, settings) for s in speeds]
