"""Normal-force histories N(t) for the reduced 1-DOF friction oscillator.

In the paper the normal force on the bearing slat is ``K_b * y_j(t)`` with the
journal's normal motion ``y_j = A sin(w t)`` (eq 7 and eq 9), or ``y_j = 1`` when
the lateral vibration is ignored (Fig. 6). This module generalises that to any
normal-force history:

* :class:`ConstantNormal` -- ``N = n0``;
* :class:`SineNormal` -- ``N = mean + amplitude * sin(w t + phase)``;
* :class:`PaperNormal` -- ``N = K_b * A * sin(w t)`` (zero mean, exactly as eq 9);
* :class:`SampledNormal` -- a recorded signal (e.g. the contact force of a
  multibody run), interpolated linearly or with a cubic spline.

Every history is a frozen dataclass with a vectorised ``__call__(t)``, a
``period`` (``None`` when it is not periodic), ``mean()`` (over one period, or
over the record) and ``valid_time_range_s``. With ``unilateral=True`` the force is
clamped to ``max(N, 0)``: a contact cannot pull.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from rotorbearing._validation import ParameterError, check_array, check_choice, check_real
from rotorbearing.ranges import check_reduced

__all__ = [
    "NormalForce",
    "ConstantNormal",
    "SineNormal",
    "PaperNormal",
    "SampledNormal",
    "clamped_sine_mean",
]


def clamped_sine_mean(mean, amplitude):
    """Mean of ``max(mean + amplitude * sin(theta), 0)`` over one period.

    Parameters
    ----------
    mean, amplitude : float
        Offset and amplitude of the sine (same unit as the result).

    Returns
    -------
    float

    Notes
    -----
    With ``r = mean / |amplitude|`` in (-1, 1) the positive part lasts
    ``pi + 2 arcsin r`` of the period and
    ``<max(m + a sin, 0)> = [m (pi/2 + arcsin r) + |a| sqrt(1 - r^2)] / pi``.

    Examples
    --------
    >>> round(clamped_sine_mean(0.0, 1.0), 6)  # half-wave rectified sine: 1/pi
    0.31831
    """
    a = abs(float(amplitude))
    m = float(mean)
    if a == 0.0 or m >= a:
        return max(m, 0.0)
    if m <= -a:
        return 0.0
    r = m / a
    return (m * (0.5 * math.pi + math.asin(r)) + a * math.sqrt(1.0 - r * r)) / math.pi


def cached_kernel(obj):
    """``obj.kernel()`` built once and kept on the (frozen) object; None when it has no compiled form
    (``kernel()`` raises TypeError). Used by the normal-force histories and the reduced system."""
    spec = obj.__dict__.get("_compiled_spec")
    if spec is None:
        try:
            spec = obj.kernel()
        except TypeError:
            spec = ()
        object.__setattr__(obj, "_compiled_spec", spec)
    return spec or None


_NO_SAMPLES = np.zeros(2)
_NO_COEF = np.zeros((1, 2))


class NormalForce:
    """Base of the normal-force histories (not instantiated directly).

    Subclasses provide :meth:`kernel` (the compiled form that evaluates N(t):
    :func:`rotorbearing.kernels.oscillator.normal_force`, the one formula of each history),
    ``period`` and ``mean()``; ``unilateral`` is a dataclass field of every subclass. A
    history written elsewhere without a compiled form provides ``_raw(t)`` instead.
    """

    unilateral: bool = False
    kind: str = "normal"

    #: Time interval [s] over which the history is defined.
    valid_time_range_s: tuple = (-math.inf, math.inf)

    def _raw(self, t):  # pragma: no cover - abstract
        raise NotImplementedError

    def _compiled(self):
        """:meth:`kernel`, built once per history (None for a history without a compiled form)."""
        return cached_kernel(self)

    def _check_times(self, t_min, t_max):
        """Raise ParameterError if N is asked for outside the history (a record only)."""

    def __call__(self, t_s):
        """Normal force [N] at time(s) ``t_s`` [s] (scalar or array): the compiled kernel."""
        t = np.asarray(t_s, dtype=float)
        spec = self._compiled()
        if spec is None:  # a history written elsewhere, in Python only
            n = self._raw(t)
            return np.maximum(n, 0.0) if self.unilateral else n
        if t.size:
            self._check_times(float(np.min(t)), float(np.max(t)))
        from rotorbearing.kernels.oscillator import normal_force_array

        return normal_force_array(*spec, np.ascontiguousarray(t.ravel())).reshape(t.shape)[()]

    def scalar(self, t_s: float) -> float:
        """Normal force [N] at one time ``t_s`` [s] (fast path for the integrators): the compiled kernel."""
        spec = self._compiled()
        if spec is None:
            return float(self(t_s))
        t = float(t_s)
        self._check_times(t, t)
        from rotorbearing.kernels.oscillator import normal_force

        return normal_force(*spec, t)

    def kernel(self):
        """Compiled form ``(ncode, npar, tk, ck)`` of :mod:`rotorbearing.kernels.oscillator`.

        Raises
        ------
        TypeError
            For a history without a compiled form.
        """
        raise TypeError(f"{type(self).__name__} has no compiled form")

    def _sine_kernel(self, mean, amplitude, omega, phase):
        from rotorbearing.kernels.oscillator import NORMAL_SINE

        return (NORMAL_SINE, np.array([float(self.unilateral), mean, amplitude, omega, phase]),
                _NO_SAMPLES, _NO_COEF)

    @property
    def period(self):
        """Period [s], or None when the history is not periodic."""
        return None

    def check_time_range(self, t0_s, t1_s):
        """Raise ParameterError if ``[t0_s, t1_s]`` is not inside ``valid_time_range_s``."""
        lo, hi = self.valid_time_range_s
        span = max(hi - lo, 1.0) if math.isfinite(hi - lo) else 1.0
        slack = 1e-12 * span
        if t0_s < lo - slack or t1_s > hi + slack:
            raise ParameterError(
                f"{type(self).__name__}: requested time interval [{t0_s:g}, {t1_s:g}] s lies "
                f"outside the recorded range [{lo:g}, {hi:g}] s; extrapolating a recorded normal "
                f"force is not allowed (shorten t_end_s or record a longer signal)"
            )

    def describe(self) -> dict:
        """Plain-data description for result provenance."""
        out = {"kind": self.kind}
        for name in self.__dataclass_fields__:  # type: ignore[attr-defined]
            out[name] = getattr(self, name)
        out["period_s"] = self.period
        return out


def _check_bool(name, value):
    if not isinstance(value, (bool, np.bool_)):
        raise ParameterError(f"{name} must be true or false, got {value!r}")
    return bool(value)


@dataclass(frozen=True)
class ConstantNormal(NormalForce):
    """Constant normal force ``N = n0_n``.

    Parameters
    ----------
    n0_n : float
        Normal force [N] (in the paper's unit system ``K_b * y_j = 1``). Any finite value;
        a negative value pulls unless ``unilateral``.
    unilateral : bool
        Clamp to ``max(N, 0)``.

    Examples
    --------
    >>> float(ConstantNormal(2.0)(3.0))
    2.0
    """

    n0_n: float
    unilateral: bool = False
    kind = "constant"

    def __post_init__(self):
        object.__setattr__(self, "n0_n", check_real("n0_n", self.n0_n))
        object.__setattr__(self, "unilateral", _check_bool("unilateral", self.unilateral))

    def kernel(self):
        """Compiled form (see :meth:`NormalForce.kernel`)."""
        from rotorbearing.kernels.oscillator import NORMAL_CONSTANT

        return (NORMAL_CONSTANT, np.array([float(self.unilateral), self.n0_n, 0.0, 0.0, 0.0]),
                _NO_SAMPLES, _NO_COEF)

    def mean(self):
        """Mean normal force [N]."""
        return max(self.n0_n, 0.0) if self.unilateral else self.n0_n


@dataclass(frozen=True)
class SineNormal(NormalForce):
    """Harmonic normal force ``N = mean_n + amplitude_n * sin(omega_rad_s * t + phase_rad)``.

    Parameters
    ----------
    mean_n : float
        Mean force [N].
    amplitude_n : float
        Amplitude [N] (any sign).
    omega_rad_s : float
        Angular frequency [rad/s], > 0.
    phase_rad : float
        Phase [rad].
    unilateral : bool
        Clamp to ``max(N, 0)``.
    """

    mean_n: float
    amplitude_n: float
    omega_rad_s: float
    phase_rad: float = 0.0
    unilateral: bool = False
    kind = "sine"

    def __post_init__(self):
        object.__setattr__(self, "mean_n", check_real("mean_n", self.mean_n))
        object.__setattr__(self, "amplitude_n", check_real("amplitude_n", self.amplitude_n))
        object.__setattr__(
            self, "omega_rad_s", check_real("omega_rad_s", self.omega_rad_s, lo=0.0, lo_open=True)
        )
        object.__setattr__(self, "phase_rad", check_real("phase_rad", self.phase_rad))
        object.__setattr__(self, "unilateral", _check_bool("unilateral", self.unilateral))

    def kernel(self):
        """Compiled form (see :meth:`NormalForce.kernel`)."""
        return self._sine_kernel(self.mean_n, self.amplitude_n, self.omega_rad_s, self.phase_rad)

    @property
    def period(self):
        """Period ``2 pi / omega`` [s]."""
        return 2.0 * math.pi / self.omega_rad_s

    def mean(self):
        """Mean over one period [N] (of the clamped signal when unilateral)."""
        if self.unilateral:
            return clamped_sine_mean(self.mean_n, self.amplitude_n)
        return self.mean_n


@dataclass(frozen=True)
class PaperNormal(NormalForce):
    """The paper's normal force ``N = K_b * y_j = K_b * A * sin(w t)`` (eq 7 with eq 9).

    Parameters
    ----------
    k_b : float
        Compression stiffness of the bearing ``K_b`` [N/m] (paper: 1), > 0.
    amplitude : float
        Amplitude ``A`` of the journal's normal motion [m] (paper: 1 or 10), in [0, 1e4].
    omega_rad_s : float
        Angular frequency ``w`` [rad/s], in (0, 1e4] (the ranges of
        :data:`rotorbearing.ranges.REDUCED_RANGES`). The paper writes ``sin(wt)`` and quotes
        "10 Hz"; this class takes rad/s (convert at the boundary, see
        ``rotorbearing.units.hz_to_rad_s``).
    unilateral : bool
        Clamp to ``max(N, 0)``. The paper does not clamp: its force has zero mean.

    Notes
    -----
    Zero mean, so for the paper's linearised friction the integral of the damping
    coefficient over a period vanishes and the monodromy matrix has determinant 1.
    """

    k_b: float
    amplitude: float
    omega_rad_s: float
    unilateral: bool = False
    kind = "paper"

    def __post_init__(self):
        for name in ("k_b", "amplitude", "omega_rad_s"):  # the ranges of rotorbearing.ranges.REDUCED_RANGES
            object.__setattr__(self, name, check_reduced(name, getattr(self, name)))
        object.__setattr__(self, "unilateral", _check_bool("unilateral", self.unilateral))

    @property
    def amplitude_n(self):
        """Force amplitude ``K_b * A`` [N]."""
        return self.k_b * self.amplitude

    def kernel(self):
        """Compiled form (see :meth:`NormalForce.kernel`): a sine of mean 0 and amplitude ``K_b A``."""
        return self._sine_kernel(0.0, self.k_b * self.amplitude, self.omega_rad_s, 0.0)

    @property
    def period(self):
        """Period ``2 pi / w`` [s]."""
        return 2.0 * math.pi / self.omega_rad_s

    def mean(self):
        """Mean over one period [N]: 0, or ``K_b |A| / pi`` when unilateral."""
        if self.unilateral:
            return clamped_sine_mean(0.0, self.amplitude_n)
        return 0.0


@dataclass(frozen=True, eq=False)
class SampledNormal(NormalForce):
    """A recorded normal-force signal, interpolated between its samples.

    Parameters
    ----------
    t_s : array_like, shape (n,)
        Strictly increasing sample times [s], n >= 2 (n >= 4 for ``"cubic"``).
    n_n : array_like, shape (n,)
        Normal force [N] at ``t_s``.
    interpolation : {"linear", "cubic"}
        ``"linear"``: piecewise linear, error
        ``<= h^2 max|N''| / 8`` for sample spacing ``h``. ``"cubic"``: not-a-knot cubic
        spline (``scipy.interpolate.CubicSpline``), error ``O(h^4 max|N''''|)``.
    unilateral : bool
        Clamp to ``max(N, 0)`` after interpolation.

    Notes
    -----
    The signal is defined only on ``[t_s[0], t_s[-1]]``. Evaluating outside raises
    ParameterError, and :func:`rotorbearing.reduced.solve.simulate_reduced` checks the
    requested run against the record before it starts. With ``"linear"`` the force has
    a kink at every sample, which an adaptive integrator at tight tolerance pays for with
    rejected steps near each sample; prefer ``"cubic"`` for tight-tolerance runs of
    finely sampled records. ``period`` is None (a record
    is not assumed periodic); ``mean()`` is the trapezoidal time average of the record.
    """

    t_s: np.ndarray
    n_n: np.ndarray
    interpolation: str = "linear"
    unilateral: bool = False
    kind = "sampled"
    _spline: object = field(default=None, init=False, repr=False)
    _kernel: tuple = field(default=None, init=False, repr=False)

    def __post_init__(self):
        t = check_array("t_s", self.t_s, ndim=1, min_len=2).copy()
        n = check_array("n_n", self.n_n, ndim=1, min_len=2).copy()
        if t.shape != n.shape:
            raise ParameterError(f"t_s and n_n must have the same length, got {t.size} and {n.size}")
        if not np.all(np.diff(t) > 0):
            raise ParameterError("t_s must be strictly increasing")
        check_choice("interpolation", self.interpolation, ("linear", "cubic"))
        if self.interpolation == "cubic" and t.size < 4:
            raise ParameterError(f"cubic interpolation needs at least 4 samples, got {t.size}")
        t.setflags(write=False)
        n.setflags(write=False)
        object.__setattr__(self, "t_s", t)
        object.__setattr__(self, "n_n", n)
        object.__setattr__(self, "unilateral", _check_bool("unilateral", self.unilateral))
        from rotorbearing.kernels.oscillator import NORMAL_SAMPLED_CUBIC, NORMAL_SAMPLED_LINEAR

        if self.interpolation == "cubic":
            from scipy.interpolate import CubicSpline

            spline = CubicSpline(t, n, bc_type="not-a-knot")
            object.__setattr__(self, "_spline", spline)
            # the spline's piecewise-polynomial coefficients, evaluated by the compiled kernel
            code, coef = NORMAL_SAMPLED_CUBIC, np.ascontiguousarray(spline.c, dtype=float)
        else:
            code, coef = NORMAL_SAMPLED_LINEAR, n[None, :].copy()
        # writable arrays: numba compiles one specialisation for them (read-only ones are another type)
        npar = np.array([float(self.unilateral), 0.0, 0.0, 0.0, 0.0])
        object.__setattr__(self, "_kernel", (code, npar, np.array(t), coef))

    @property
    def valid_time_range_s(self):
        """``(t_s[0], t_s[-1])`` [s]."""
        return (float(self.t_s[0]), float(self.t_s[-1]))

    def _check_times(self, t_min, t_max):
        lo, hi = self.valid_time_range_s
        slack = 1e-12 * (hi - lo)
        if t_min < lo - slack or t_max > hi + slack:
            raise ParameterError(
                f"SampledNormal evaluated at t in [{t_min:g}, {t_max:g}] s, outside the "
                f"recorded range [{lo:g}, {hi:g}] s"
            )

    def kernel(self):
        """Compiled form (see :meth:`NormalForce.kernel`): the samples and their interpolation coefficients."""
        return self._kernel

    def mean(self):
        """Trapezoidal time average of the record [N] (of the clamped record when unilateral)."""
        n = np.maximum(self.n_n, 0.0) if self.unilateral else self.n_n
        return float(np.trapezoid(n, self.t_s) / (self.t_s[-1] - self.t_s[0]))

    def describe(self) -> dict:
        """Summary of the record (not the arrays) for result provenance."""
        return {
            "kind": self.kind,
            "n_samples": int(self.t_s.size),
            "t_range_s": list(self.valid_time_range_s),
            "interpolation": self.interpolation,
            "unilateral": self.unilateral,
            "mean_n": self.mean(),
            "period_s": None,
        }
