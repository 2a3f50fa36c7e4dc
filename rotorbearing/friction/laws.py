"""Speed-dependent friction coefficients mu(v) of the water-lubricated stern bearing.

Every law is a frozen dataclass implementing :class:`rotorbearing.friction.base.FrictionLaw`:
``mu(v_m_s)`` and ``dmu_dv(v_m_s)`` in terms of the sliding-speed magnitude v [m/s]
(vectorised; scalar in, float out), a ``name`` and the speed range ``valid_range_m_s`` it
was fitted on. Outside that range the ``outside`` field decides:

``"extrapolate"``
    evaluate the formula as it is (no message);
``"clip"``
    evaluate at the nearest end of the range, i.e. ``mu(clip(v, lo, hi))``; the slope is
    then 0 outside the range (the derivative of the clipped function);
``"warn"``
    extrapolate, and emit a ``RuntimeWarning`` naming the law and the offending speed(s).

Contact pressure. ``mu``, ``dmu_dv`` and ``dmu_dp`` take an optional contact pressure
``p_pa`` [Pa] (broadcast against the speed). The laws here do not depend on it
(``dmu_dp = 0``, ``mu(v, p) = mu(v)`` exactly); the pressure-dependent laws are in
:mod:`rotorbearing.friction.pressure`. Calls without ``p_pa`` work unchanged.

Negative speeds raise ParameterError: the laws take the *magnitude* of the sliding
velocity; use :func:`rotorbearing.friction.base.signed_coefficient` for the signed
coefficient. NaN passes through (a diverging simulation must not raise from here).

Defaults and why: the polynomial laws (:class:`PaperEq8`, :class:`Quadratic`) and
:class:`Stribeck` extrapolate, because the paper itself evaluates eq. (8) outside the
measured range (its ``C0 = f(0) = 0.409``) and the Stribeck form has physical limits at
v -> 0 (mu0) and large v (mu1 + b v); a simulation whose sliding speed passes below
0.213 m/s must not flood the log. :class:`MonotoneInterpolation` clips, because the end
cubics of a PCHIP interpolant have no physical meaning outside the data.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass, field

import numpy as np
from scipy.interpolate import PchipInterpolator

from rotorbearing._validation import ParameterError, check_array, check_choice, check_real
from rotorbearing.friction.base import FrictionLaw
from rotorbearing.kernels.friction import FAMILY_PIECEWISE_CUBIC, FAMILY_POLY2, FAMILY_STRIBECK
from rotorbearing.units import SHAFT_DIAMETER_M, rpm_to_surface_speed, surface_speed_to_rpm

__all__ = [
    "OUTSIDE_POLICIES",
    "TABLE1_RANGE_M_S",
    "PAPER_EQ8_COEFFICIENTS",
    "PaperEq8",
    "Quadratic",
    "Stribeck",
    "MonotoneInterpolation",
]

#: Allowed values of the ``outside`` field.
OUTSIDE_POLICIES = ("extrapolate", "clip", "warn")

#: Sliding-speed range of Table 1 (22 ... 489 rpm on the 0.185 m shaft) [m/s].
TABLE1_RANGE_M_S = (
    float(rpm_to_surface_speed(22.0, SHAFT_DIAMETER_M)),
    float(rpm_to_surface_speed(489.0, SHAFT_DIAMETER_M)),
)

#: Published coefficients of eq. (8), ``f = c2 n^2 + c1 n + c0`` with n in rpm.
PAPER_EQ8_COEFFICIENTS = {"c0": 0.409, "c1": -0.0019, "c2": 0.000003}


def _check_range(name, rng):
    try:
        lo, hi = rng
    except (TypeError, ValueError):
        raise ParameterError(f"{name} must be a pair (lo, hi) [m/s], got {rng!r}") from None
    lo = check_real(f"{name}[0]", lo, lo=0.0)
    hi = check_real(f"{name}[1]", hi, lo=lo, lo_open=True)
    return (lo, hi)


def _as_output(v_in, out):
    """Return a float for scalar input, an ndarray otherwise."""
    return float(out) if np.ndim(v_in) == 0 else out


class _RangePolicyMixin:
    """Shared input handling (magnitude check, out-of-range policy) and evaluation by the kernel.

    ``mu`` and ``dmu_dv`` evaluate the compiled kernel of :meth:`kernel`
    (:mod:`rotorbearing.kernels.friction`), so the numbers here are those the simulations
    use. Subclasses set ``_spec = (code, family coefficients)`` in ``__post_init__`` through
    :meth:`_set_kernel`.
    """

    def _validate_common(self):
        check_choice("outside", self.outside, OUTSIDE_POLICIES)
        object.__setattr__(self, "valid_range_m_s", _check_range("valid_range_m_s", self.valid_range_m_s))
        if not isinstance(self.name, str) or not self.name:
            raise ParameterError(f"name must be a non-empty string, got {self.name!r}")

    def _set_kernel(self, code, family_coef):
        lo, hi = self.valid_range_m_s
        coef = np.concatenate([[lo, hi, 1.0 if self.outside == "clip" else 0.0], np.asarray(family_coef, float)])
        coef.setflags(write=False)
        object.__setattr__(self, "_spec", (int(code), coef))

    def kernel(self):
        """Kernel spec ``(code, coef)`` (see :mod:`rotorbearing.kernels.friction`)."""
        return self._spec

    def check_speeds(self, v_m_s):
        """Check sliding-speed magnitudes [m/s]: ParameterError if negative; the "warn" policy warns."""
        v = np.asarray(v_m_s, dtype=float)
        if np.any(v < 0):
            raise ParameterError(
                f"{self.name}: v_m_s must be a sliding-speed magnitude >= 0, got min {np.nanmin(v):g} m/s "
                "(use rotorbearing.friction.signed_coefficient for signed velocities)"
            )
        if self.outside == "warn":
            lo, hi = self.valid_range_m_s
            out = (v < lo) | (v > hi)
            if np.any(out):
                bad = v[out]
                warnings.warn(
                    f"friction law {self.name!r}: sliding speed v = {bad.min():g}"
                    + (f" ... {bad.max():g}" if bad.size > 1 else "")
                    + f" m/s ({bad.size} value(s)) outside its valid range [{lo:g}, {hi:g}] m/s; extrapolating",
                    RuntimeWarning,
                    stacklevel=4,
                )
        return v

    #: True for a law whose mu depends on the contact pressure (:mod:`rotorbearing.friction.pressure`).
    pressure_dependent = False

    def default_pressure_pa(self):
        """Pressure [Pa] taken when a call gives none: 0 (ignored) for a load-independent law."""
        return 0.0

    def check_pressures(self, p_pa):
        """Contact pressures [Pa] as an array (None: :meth:`default_pressure_pa`); ParameterError if < 0."""
        if p_pa is None:
            return np.asarray(self.default_pressure_pa(), dtype=float)
        p = np.asarray(p_pa, dtype=float)
        if np.any(p < 0):
            raise ParameterError(f"{self.name}: p_pa must be a contact pressure >= 0 [Pa], got min {np.nanmin(p):g}")
        return p

    def _evaluate(self, v_m_s, p_pa=None):
        from rotorbearing.kernels.friction import law_mu_array

        v = self.check_speeds(v_m_s)
        code, coef = self._spec
        if p_pa is None and not self.pressure_dependent:
            flat = np.ascontiguousarray(v.ravel())
            mu, dmu, dp = law_mu_array(code, coef, flat, np.zeros_like(flat))
            return mu.reshape(v.shape), dmu.reshape(v.shape), dp.reshape(v.shape)
        v, p = np.broadcast_arrays(v, self.check_pressures(p_pa))
        self._check_inside(v, p)
        mu, dmu, dp = law_mu_array(code, coef, np.ascontiguousarray(v.ravel()), np.ascontiguousarray(p.ravel()))
        return mu.reshape(v.shape), dmu.reshape(v.shape), dp.reshape(v.shape)

    def _check_inside(self, v, p):
        """Hook: laws that refuse to extrapolate raise here (see PressureTable)."""

    def mu(self, v_m_s, p_pa=None):
        """Friction coefficient [-] at sliding-speed magnitude ``v_m_s`` [m/s] and contact pressure ``p_pa`` [Pa].

        ``p_pa`` (array-like, broadcast against ``v_m_s``) matters for the pressure-dependent
        laws only; None takes :meth:`default_pressure_pa`.
        """
        return _as_output(np.broadcast(v_m_s, 0.0 if p_pa is None else p_pa), self._evaluate(v_m_s, p_pa)[0])

    def dmu_dv(self, v_m_s, p_pa=None):
        """Slope d mu / d v [s/m] at sliding-speed magnitude ``v_m_s`` [m/s] (0 outside if clipped)."""
        return _as_output(np.broadcast(v_m_s, 0.0 if p_pa is None else p_pa), self._evaluate(v_m_s, p_pa)[1])

    def dmu_dp(self, v_m_s, p_pa=None):
        """Slope d mu / d p [1/Pa] at ``v_m_s`` [m/s], ``p_pa`` [Pa] (0 for a load-independent law)."""
        return _as_output(np.broadcast(v_m_s, 0.0 if p_pa is None else p_pa), self._evaluate(v_m_s, p_pa)[2])


def _poly_in_variable(variable, diameter_m):
    """Factor k such that the polynomial variable is x = k * v (v in m/s)."""
    if variable == "rpm":
        return float(surface_speed_to_rpm(1.0, diameter_m))  # 60 / (pi D) [rpm per m/s]
    return 1.0


@dataclass(frozen=True)
class Quadratic(_RangePolicyMixin, FrictionLaw):
    """Quadratic friction law ``mu = c0 + c1 x + c2 x^2``, x = n [rpm] or v [m/s].

    Parameters
    ----------
    c0 : float
        Constant [-].
    c1 : float
        Linear coefficient [1/rpm] or [s/m], according to ``variable``.
    c2 : float
        Quadratic coefficient [1/rpm^2] or [s^2/m^2].
    variable : {"rpm", "m_s"}
        Independent variable of the polynomial. For "rpm", ``n = 60 v / (pi D)``.
    diameter_m : float
        Shaft diameter D [m] for the rpm conversion (0.185 m, paper section 2.2).
    valid_range_m_s : tuple of float
        Speeds the coefficients were fitted on [m/s] (default: Table 1, 0.213-4.737 m/s).
    outside : {"extrapolate", "clip", "warn"}
        Out-of-range policy (default "extrapolate", as the paper does with eq. (8)).
    name : str
        Identifier.

    Notes
    -----
    A quadratic in n and a quadratic in v = pi D n / 60 span the same functions, so the
    least-squares fits "quadratic_rpm" and "quadratic_m_s" are the same curve with
    coefficients related by ``c_k(m/s) = c_k(rpm) * (60 / (pi D))**k``.

    Examples
    --------
    >>> q = Quadratic(0.409, -0.0019, 3e-6, variable="rpm")
    >>> round(q.mu(float(q.valid_range_m_s[0])), 4)   # 22 rpm
    0.3687
    """

    c0: float
    c1: float
    c2: float
    variable: str = "rpm"
    diameter_m: float = SHAFT_DIAMETER_M
    valid_range_m_s: tuple = TABLE1_RANGE_M_S
    outside: str = "extrapolate"
    name: str = "quadratic"
    _spec: object = field(init=False, repr=False, compare=False, default=None)

    def __post_init__(self):
        for k in ("c0", "c1", "c2"):
            object.__setattr__(self, k, check_real(k, getattr(self, k)))
        check_choice("variable", self.variable, ("rpm", "m_s"))
        object.__setattr__(self, "diameter_m", check_real("diameter_m", self.diameter_m, lo=0, lo_open=True))
        self._validate_common()
        k = _poly_in_variable(self.variable, self.diameter_m)
        self._set_kernel(FAMILY_POLY2, (self.c0, self.c1, self.c2, k))

    @property
    def coefficients(self) -> dict:
        """``{"c0", "c1", "c2"}`` in the units of ``variable``."""
        return {"c0": self.c0, "c1": self.c1, "c2": self.c2}



@dataclass(frozen=True)
class PaperEq8(Quadratic):
    """The paper's eq. (8), ``f = 0.000003 n^2 - 0.0019 n + 0.409``, n = shaft speed [rpm].

    Parameters
    ----------
    c0, c1, c2 : float
        Default: the published coefficients (:data:`PAPER_EQ8_COEFFICIENTS`).
    diameter_m : float
        Shaft diameter D [m] converting v to n = 60 v / (pi D).
    valid_range_m_s, outside, name
        As :class:`Quadratic` (default "extrapolate": the paper takes ``C0 = f(0)``).

    Notes
    -----
    The paper writes the variable as v, but with v in m/s (0.2-4.7) the formula is
    0.400-0.409, nowhere near the table (0.108-0.391); with n in rpm it has the shape of
    the data. Even so it does not reproduce Table 1: its constant 0.409 is 0.055 above the
    least-squares value 0.354 (the c1, c2 agree with the least-squares fit to the printed
    digits), giving an rms error of 0.068 and a worst error of +0.108 at 87 rpm
    (see :func:`rotorbearing.friction.fit.fit_all`).

    References
    ----------
    Paper, section 2.2, eq. (8) and Table 1.
    """

    c0: float = PAPER_EQ8_COEFFICIENTS["c0"]
    c1: float = PAPER_EQ8_COEFFICIENTS["c1"]
    c2: float = PAPER_EQ8_COEFFICIENTS["c2"]
    variable: str = "rpm"
    name: str = "paper_eq8"

    def __post_init__(self):
        if self.variable != "rpm":
            raise ParameterError(f"variable = {self.variable!r}: eq. (8) is a polynomial in rpm only")
        super().__post_init__()


@dataclass(frozen=True)
class Stribeck(_RangePolicyMixin, FrictionLaw):
    """Exponential (Stribeck-type) law ``mu = mu1 + (mu0 - mu1) exp(-a v) + b v``.

    Parameters
    ----------
    mu0 : float
        Limit at v -> 0 (the "static" coefficient of eq. (5)) [-], > 0.
    mu1 : float
        Asymptotic dynamic coefficient [-], > 0.
    a : float
        Inverse velocity constant [s/m], > 0.
    b : float
        Optional viscous slope [s/m], >= 0 (0 gives eq. (5) exactly).
    valid_range_m_s : tuple of float
        Speeds fitted on [m/s].
    outside : {"extrapolate", "clip", "warn"}
        Default "extrapolate": the form has physical limits at both ends.
    name : str
        Identifier.

    Notes
    -----
    Eq. (5) of the paper, ``F = N [mu1 + (mu0 - mu1) exp(-a r theta_dot)]``, with the
    surface speed ``r theta_dot = v``, plus the viscous term ``b v``.

    Examples
    --------
    >>> s = Stribeck(mu0=0.6, mu1=0.11, a=3.0)
    >>> s.mu(0.0)
    0.6
    """

    mu0: float
    mu1: float
    a: float
    b: float = 0.0
    valid_range_m_s: tuple = TABLE1_RANGE_M_S
    outside: str = "extrapolate"
    name: str = "stribeck"
    _spec: object = field(init=False, repr=False, compare=False, default=None)

    def __post_init__(self):
        object.__setattr__(self, "mu0", check_real("mu0", self.mu0, lo=0, lo_open=True))
        object.__setattr__(self, "mu1", check_real("mu1", self.mu1, lo=0, lo_open=True))
        object.__setattr__(self, "a", check_real("a", self.a, lo=0, lo_open=True))
        object.__setattr__(self, "b", check_real("b", self.b, lo=0))
        self._validate_common()
        self._set_kernel(FAMILY_STRIBECK, (self.mu0, self.mu1, self.a, self.b))

    @property
    def coefficients(self) -> dict:
        """``{"mu0", "mu1", "a_s_m", "b_s_m"}``."""
        return {"mu0": self.mu0, "mu1": self.mu1, "a_s_m": self.a, "b_s_m": self.b}



@dataclass(frozen=True)
class MonotoneInterpolation(_RangePolicyMixin, FrictionLaw):
    """Shape-preserving cubic (PCHIP) interpolation of mu through tabulated points.

    Parameters
    ----------
    v_nodes_m_s : tuple of float
        Sliding speeds of the nodes [m/s], distinct, >= 0 (any order; sorted here).
    mu_nodes : tuple of float
        Friction coefficients at the nodes [-].
    valid_range_m_s : tuple of float or None
        Default None: the node range.
    outside : {"extrapolate", "clip", "warn"}
        Default "clip": the end cubics have no meaning outside the data.
    name : str
        Identifier.

    Notes
    -----
    ``scipy.interpolate.PchipInterpolator`` (Fritsch-Carlson): C1, passes through every
    node, monotone between nodes where the data are; the slope is its analytic
    derivative.
    """

    v_nodes_m_s: tuple
    mu_nodes: tuple
    valid_range_m_s: tuple | None = None
    outside: str = "clip"
    name: str = "pchip"
    _spec: object = field(init=False, repr=False, compare=False, default=None)

    def __post_init__(self):
        v = check_array("v_nodes_m_s", self.v_nodes_m_s, min_len=2)
        m = check_array("mu_nodes", self.mu_nodes, min_len=2)
        if len(v) != len(m):
            raise ParameterError(f"v_nodes_m_s has {len(v)} entries but mu_nodes has {len(m)}")
        if np.any(v < 0):
            raise ParameterError(f"v_nodes_m_s must be >= 0, got min {v.min():g}")
        order = np.argsort(v)
        v, m = v[order], m[order]
        if np.any(np.diff(v) <= 0):
            raise ParameterError("v_nodes_m_s contains repeated speeds")
        object.__setattr__(self, "v_nodes_m_s", tuple(float(x) for x in v))
        object.__setattr__(self, "mu_nodes", tuple(float(x) for x in m))
        if self.valid_range_m_s is None:
            object.__setattr__(self, "valid_range_m_s", (float(v[0]), float(v[-1])))
        self._validate_common()
        interp = PchipInterpolator(v, m, extrapolate=True)
        self._set_kernel(FAMILY_PIECEWISE_CUBIC, np.concatenate([[len(v)], interp.x, np.ravel(interp.c)]))

    @property
    def coefficients(self) -> dict:
        """The nodes: ``{"v_nodes_m_s": [...], "mu_nodes": [...]}``."""
        return {"v_nodes_m_s": list(self.v_nodes_m_s), "mu_nodes": list(self.mu_nodes)}
