"""The reduced 1-DOF friction oscillator with a time-varying normal force.

Paper eq (7), generalised to any normal-force history ``N(t)`` and friction law::

    m x'' + c x' + k x = N(t) * mu(v - x')                                  (7')

With the paper's linearised friction ``mu = C0 + q_s (v - x')`` (eq 6) this is
linear in the state::

    m x'' + [c + q_s N(t)] x' + k x = N(t) (C0 + q_s v)

and with ``m = k = K_b = 1``, ``c = 0``, ``N = y_j = A sin(w t)`` it is eq (10)::

    x1' = x2,
    x2' = -q_s A sin(w t) x2 - x1 + A sin(w t) (C0 + q_s v).               (10)

:func:`build_reduced` is pure and returns a frozen :class:`ReducedSystem`;
:func:`paper_system` builds eq (10) exactly.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from rotorbearing._validation import ParameterError, check_choice, check_real
from rotorbearing.friction.base import FrictionLaw, signed_coefficient, signed_coefficient_slope
from rotorbearing.kernels.contact import surface_speed
from rotorbearing.kernels.friction import contact_pressure, sliding_speed
from rotorbearing.kernels.oscillator import linearised_damping, reduced_acceleration, stave_acceleration, stave_signals
from rotorbearing.reduced.normal_force import ConstantNormal, NormalForce, PaperNormal, cached_kernel
from rotorbearing.reduced.params import (
    PAPER_PARAMETERS,
    UNIT_SYSTEMS,
    LinearizedFriction,
    OscillatorParams,
    ReducedOperatingPoint,
    ReducedParams,
)
from rotorbearing.units import hz_to_rad_s

__all__ = ["ReducedSystem", "build_reduced", "build_case", "paper_system"]


def _linearised_damping(c, n, dmu_dv):
    """:func:`rotorbearing.kernels.oscillator.linearised_damping` ``c + N dmu/dv`` [N s/m], element by
    element where ``n`` or ``dmu_dv`` are arrays."""
    if np.ndim(n) == 0 and np.ndim(dmu_dv) == 0:
        return linearised_damping(float(c), float(n), float(dmu_dv))
    return np.vectorize(linearised_damping, otypes=[float])(float(c), n, dmu_dv)



@dataclass(frozen=True, eq=False)
class ReducedSystem:
    """A built reduced model: right-hand side, Jacobian and derived quantities.

    Build with :func:`build_reduced`; do not mutate. State ``y = (x, x')``.

    Attributes
    ----------
    oscillator : OscillatorParams
    friction : LinearizedFriction or FrictionLaw
    normal : NormalForce
    speed_m_s : float
        Journal surface speed ``v`` [m/s].
    v_reg_m_s : float
        Regularisation speed of the sign of a FrictionLaw [m/s] (unused by the
        linearised law).
    unit_system : {"SI", "paper"}
    notes : dict
        Provenance (e.g. the angular frequency as given and its unit).
    contact_area_m2 : float or None
        Area [m^2] over which ``N`` acts: the friction law is evaluated at the contact
        pressure ``p = max(N, 0) / A``. Needed by a pressure-dependent law
        (:mod:`rotorbearing.friction.pressure`); None (the paper's model) otherwise.
    """

    oscillator: OscillatorParams
    friction: object
    normal: NormalForce
    speed_m_s: float
    v_reg_m_s: float = 1e-3
    unit_system: str = "SI"
    notes: dict = field(default_factory=dict)
    contact_area_m2: float | None = None

    # -- constructors: every declaration of a reduced model builds this record ----------------
    @classmethod
    def from_paper(cls, amplitude=None, omega_rad_s=None, speed_m_s=None, q_s=None, c0=None, *, omega_hz=None,
                   k_b=PAPER_PARAMETERS.k_b) -> "ReducedSystem":
        """The paper's eq (10) (see :func:`paper_system`, which it is)."""
        kw = {k: v for k, v in (("speed_m_s", speed_m_s), ("q_s", q_s), ("c0", c0)) if v is not None}
        return paper_system(amplitude, omega_rad_s, omega_hz=omega_hz, k_b=k_b, **kw)

    @classmethod
    def from_params(cls, params, amplitude=None, omega_rad_s=None) -> "ReducedSystem":
        """The system of the reduced model's record (SI units): its oscillator, its linearised friction,
        ``N = K_b (N0 + A sin(w t))`` (:meth:`~rotorbearing.reduced.params.ReducedParams.normal_force`) and its speed.

        Parameters
        ----------
        params : ReducedParams
        amplitude, omega_rad_s : float, optional
            ``A`` [m] and ``w`` [rad/s] in place of the record's (a regime map's grid point).
        """
        if not isinstance(params, ReducedParams):
            raise ParameterError(f"params must be a ReducedParams, got {type(params).__name__}")
        return build_reduced(params.oscillator, params.friction_model(), params.normal_force(amplitude, omega_rad_s),
                             params.speed_m_s)

    @classmethod
    def from_case(cls, case) -> "ReducedSystem":
        """The system of a named :class:`~rotorbearing.reduced.params.ReducedCase` (see :func:`build_case`)."""
        return build_case(case)

    @classmethod
    def from_toml(cls, path, name) -> "ReducedSystem":
        """The system of case ``name`` of a case file (``models/paper_reduced.toml``, :func:`load_cases_toml`)."""
        from rotorbearing.reduced.params import load_cases_toml

        cases = load_cases_toml(path)
        if name not in cases:
            raise ParameterError(f"{path}: no case {name!r}; cases: {sorted(cases)}")
        return build_case(cases[name])

    @classmethod
    def from_multibody_stave(cls, params, law, normal) -> "ReducedSystem":
        """The stave of a multibody model as the reduced model (the FIV replays).

        Parameters
        ----------
        params : MultibodyParams
            Supplies the stave's modal mass, stiffness and damping
            (:meth:`~rotorbearing.multibody.params.MultibodyParams.stave_modal`), the journal
            surface speed ``Omega R``, the friction regularisation speed and the contact area
            of one segment (segment length x shaft diameter, as the multibody bearing), over
            which the segment's normal force ``normal`` acts. The stave keeps k_ref and c_ref
            (those at ``stave.reference_pressure_pa``) even when
            ``stave.stiffness_pressure_exponent`` is not 0: the reduced model's stiffness does
            not follow the normal force.
        law : FrictionLaw
        normal : NormalForce
        """
        from rotorbearing.units import rpm_to_rad_s

        m, k, c = params.stave_modal()
        v = surface_speed(float(rpm_to_rad_s(params.operating.speed_rpm)), params.shaft.radius_m, 0.0)
        return build_reduced(OscillatorParams(mass_kg=m, stiffness_n_m=k, damping_n_s_m=c), law, normal, v,
                             v_reg_m_s=params.solver.friction_v_reg_m_s,
                             notes={"source": "multibody stave", "speed_rpm": float(params.operating.speed_rpm)},
                             contact_area_m2=params.segment_area_m2)

    # -- friction ----------------------------------------------------------
    @property
    def is_linear(self) -> bool:
        """True for :class:`LinearizedFriction`: the equation is linear in the state."""
        return isinstance(self.friction, LinearizedFriction)

    def pressure(self, normal_n):
        """Contact pressure ``max(N, 0) / A`` [Pa] the law sees, or None (no area or a load-independent law)."""
        if self.contact_area_m2 is None or not getattr(self.friction, "pressure_dependent", False):
            return None
        return contact_pressure(np.maximum(np.asarray(normal_n, dtype=float), 0.0), float(self.contact_area_m2))

    def mu(self, v_rel_m_s, normal_n=None):
        """Friction coefficient [-] at the signed relative speed ``v - x'`` [m/s] (and normal force [N])."""
        if self.is_linear:
            return self.friction.mu_relative(v_rel_m_s)
        p = None if normal_n is None else self.pressure(normal_n)
        return signed_coefficient(self.friction, v_rel_m_s, self.v_reg_m_s, p)

    def dmu(self, v_rel_m_s, normal_n=None):
        """``d mu / d v_rel`` [s/m] at the signed relative speed [m/s] (and normal force [N])."""
        if self.is_linear:
            return self.friction.slope_relative(v_rel_m_s)
        p = None if normal_n is None else self.pressure(normal_n)
        return signed_coefficient_slope(self.friction, v_rel_m_s, self.v_reg_m_s, p)

    # -- dynamics ----------------------------------------------------------
    def _compiled(self):
        """:meth:`kernel`, built once (None for a law or force without a compiled form)."""
        return cached_kernel(self)

    def rhs(self, t, y):
        """``dy/dt`` for ``y = (x, x')``; ``y`` may be (2,) or (2, k) (solve_ivp vectorised).

        The compiled equation of motion (:func:`rotorbearing.kernels.oscillator.stave_acceleration`);
        a friction law or normal force without a compiled form is evaluated in Python and put
        into the same compiled :func:`~rotorbearing.kernels.oscillator.reduced_acceleration`.

        Parameters
        ----------
        t : float or ndarray
            Time [s] (broadcast against ``y[0]``).
        y : array_like, shape (2,) or (2, k)
            Displacement [m] and velocity [m/s].
        """
        y = np.asarray(y, dtype=float)
        x, xd = y[0], y[1]
        spec = self._compiled()
        if spec is not None:
            tt, xx, vv = np.broadcast_arrays(np.asarray(t, dtype=float), x, xd)
            if tt.size:
                self.normal._check_times(float(np.min(tt)), float(np.max(tt)))
            flat = (np.ascontiguousarray(a.ravel()) for a in (tt, xx, vv))
            xdd = stave_signals(*spec, *flat)[0].reshape(tt.shape)
        else:
            o = self.oscillator
            n = self.normal(t)
            xdd = np.vectorize(reduced_acceleration, otypes=[float])(
                o.mass_kg, o.damping_n_s_m, o.stiffness_n_m, n, self.mu(sliding_speed(self.speed_m_s, xd), n), x, xd)
        return np.stack([np.broadcast_to(xd, np.shape(xdd)), xdd])

    def rhs_scalar(self):
        """A fast ``f(t, y)`` for one time and a (2,) state (what ``solve_ivp`` calls).

        Same values as :meth:`rhs`: the compiled equation of motion at one point.
        """
        spec = self._compiled()
        check = self.normal._check_times
        if spec is not None:
            def f_compiled(t, y):
                t = float(t)
                check(t, t)
                xd = float(y[1])
                return np.array([xd, stave_acceleration(*spec, t, float(y[0]), xd)[0]])

            return f_compiled
        o = self.oscillator
        m, c, k = o.mass_kg, o.damping_n_s_m, o.stiffness_n_m
        v = self.speed_m_s
        ns = self.normal.scalar
        mu = self.mu

        def f_python(t, y):
            x, xd = float(y[0]), float(y[1])
            n = ns(t)
            return np.array([xd, reduced_acceleration(m, c, k, n, float(mu(sliding_speed(v, xd), n)), x, xd)])

        return f_python

    def kernel(self):
        """Compiled form ``(sysp, fcode, fcoef, ncode, npar, tk, ck)`` of :mod:`rotorbearing.kernels.oscillator`.

        The arguments of :func:`~rotorbearing.kernels.oscillator.stave_acceleration` (and of the
        compiled integrator) before the time and state: the same equation as :meth:`rhs`.

        Raises
        ------
        TypeError
            If the friction law or the normal force has no compiled form.
        """
        from rotorbearing.kernels.oscillator import FRICTION_LINEARIZED

        o = self.oscillator
        area = math.inf if self.contact_area_m2 is None else float(self.contact_area_m2)
        sysp = np.array([o.mass_kg, o.damping_n_s_m, o.stiffness_n_m, self.speed_m_s, 1.0 / self.v_reg_m_s,
                         area])
        if self.is_linear:
            fcode, fcoef = FRICTION_LINEARIZED, np.array([self.friction.c0, self.friction.q_s])
        else:
            fcode, fcoef = self.friction.kernel()
        ncode, npar, tk, ck = self.normal.kernel()
        # fresh writable C arrays: one numba specialisation (read-only arrays are another type)
        return (sysp, int(fcode), np.array(fcoef, dtype=float), int(ncode), np.array(npar, dtype=float),
                np.array(tk, dtype=float), np.array(ck, dtype=float, order="C"))

    def jacobian(self, t, y=None):
        """``d rhs / d y`` (2x2) at time ``t`` [s]; exact for the linearised friction.

        For :class:`LinearizedFriction` it does not depend on ``y`` (may be None).
        """
        o = self.oscillator
        if y is None:
            if not self.is_linear:
                raise ParameterError("jacobian of a nonlinear friction law needs the state y")
            xd = 0.0
        else:
            xd = float(np.asarray(y, dtype=float)[1])
        n = float(self.normal(float(t)))
        a22 = -linearised_damping(float(o.damping_n_s_m), n, float(self.dmu(sliding_speed(self.speed_m_s, xd), n))) / o.mass_kg
        return np.array([[0.0, 1.0], [-o.stiffness_n_m / o.mass_kg, a22]])

    def damping_coefficient(self, t, y=None):
        """Coefficient of ``x'`` in ``x'' + d(t) x' + (k/m) x = ...`` [1/s].

        ``d(t) = (c + q_s N(t)) / m`` for the linearised friction (the paper's eq 9 has
        ``y_j q_s``); for a FrictionLaw, the local value ``(c + N mu'(v - x')) / m`` at the
        state ``y``. The trace of the Jacobian is ``-d(t)``, so by Liouville
        ``det Phi(T) = exp(-int_0^T d dt)``.

        Notes
        -----
        With ``q_s < 0`` (the negative-slope region) a positive ``N`` gives a
        *negative* coefficient: friction pumps energy in.
        """
        o = self.oscillator
        n = self.normal(t)
        if self.is_linear:
            return _linearised_damping(o.damping_n_s_m, n, self.friction.q_s) / o.mass_kg
        if y is None:
            raise ParameterError("damping_coefficient of a nonlinear friction law needs the state y")
        xd = np.asarray(y, dtype=float)[1]
        return _linearised_damping(o.damping_n_s_m, n, self.dmu(sliding_speed(self.speed_m_s, xd), n)) / o.mass_kg

    def forcing(self, t):
        """State-independent part ``N(t) (C0 + q_s v) / m`` of ``x''`` [m/s^2] (linear case)."""
        if not self.is_linear:
            raise ParameterError("forcing() is defined for the linearised friction only")
        return self.normal(t) * float(self.friction.mu_relative(self.speed_m_s)) / self.oscillator.mass_kg

    @property
    def period(self):
        """Period of the coefficients [s] (that of N(t)), or None."""
        return self.normal.period

    def static_equilibrium(self) -> float:
        """Static offset ``x* = N mu(v) / k`` [m] for a constant normal force.

        For the paper's y_j = 1 case, ``x* = C0 + q_s v``.

        Raises
        ------
        ParameterError
            If N is not constant or k = 0.
        """
        if not isinstance(self.normal, ConstantNormal):
            raise ParameterError(
                f"static_equilibrium needs a ConstantNormal force, got {type(self.normal).__name__}"
            )
        k = self.oscillator.stiffness_n_m
        if k == 0.0:
            raise ParameterError("static_equilibrium needs stiffness_n_m > 0")
        n = self.normal(0.0)
        return float(n * self.mu(self.speed_m_s, n) / k)

    # -- units and provenance ----------------------------------------------
    def units(self) -> dict:
        """Units of the recorded signals."""
        if self.unit_system == "paper":
            d = "dimensionless"
            return {"x": d, "xdot": d, "normal_force": d, "mu": d}
        return {"x": "m", "xdot": "m/s", "normal_force": "N", "mu": "dimensionless"}

    def describe(self) -> dict:
        """Plain-data description (parameters, friction, normal force, unit system)."""
        from rotorbearing.io import to_jsonable

        fr = self.friction
        if self.is_linear:
            fdesc = {"kind": "linearized", "c0": fr.c0, "q_s": fr.q_s}
        else:
            fdesc = {"kind": "law", "class": type(fr).__name__,
                     "name": getattr(fr, "name", ""), "v_reg_m_s": self.v_reg_m_s}
            try:
                fdesc["fields"] = to_jsonable(fr)
            except Exception:  # pragma: no cover - non-dataclass law
                pass
            if getattr(fr, "pressure_dependent", False):
                fdesc["contact_area_m2"] = self.contact_area_m2
        return {
            "oscillator": to_jsonable(self.oscillator),
            "speed_m_s": self.speed_m_s,
            "friction": fdesc,
            "normal": to_jsonable(self.normal.describe()),
            "unit_system": self.unit_system,
            "notes": to_jsonable(self.notes),
        }


def build_reduced(oscillator, friction, normal, speed_m_s, *, v_reg_m_s=1e-3,
                  unit_system="SI", notes=None, contact_area_m2=None) -> ReducedSystem:
    """Build the reduced model (7') from its parts (pure).

    Parameters
    ----------
    oscillator : OscillatorParams
        ``m``, ``k``, ``c``; a :class:`~rotorbearing.reduced.params.ReducedParams` gives its own.
    friction : LinearizedFriction or rotorbearing.friction.base.FrictionLaw
        A FrictionLaw gives ``mu(|v - x'|)`` signed by
        :func:`rotorbearing.friction.base.signed_coefficient`.
    normal : NormalForce
        Normal-force history [N].
    speed_m_s : float or ReducedOperatingPoint
        Journal surface speed ``v`` [m/s], > 0.
    v_reg_m_s : float
        Regularisation speed of the friction sign [m/s], > 0 (FrictionLaw only).
    unit_system : {"SI", "paper"}
    notes : dict or None
        Provenance carried into results.
    contact_area_m2 : float or None
        Area over which ``N`` acts [m^2], > 0: the law gets ``p = max(N, 0) / A``. Required
        for a pressure-dependent law; None otherwise (the paper's model).

    Returns
    -------
    ReducedSystem

    Examples
    --------
    >>> sysm = build_reduced(OscillatorParams(), LinearizedFriction(0.409, -0.0007),
    ...                      ConstantNormal(1.0), 0.83)
    >>> sysm.is_linear
    True
    """
    if not isinstance(oscillator, OscillatorParams):
        raise ParameterError(f"oscillator must be an OscillatorParams, got {type(oscillator).__name__}")
    oscillator = oscillator if type(oscillator) is OscillatorParams else oscillator.oscillator  # m, k, c only
    if not isinstance(friction, (LinearizedFriction, FrictionLaw)):
        raise ParameterError(
            f"friction must be a LinearizedFriction or a FrictionLaw, got {type(friction).__name__}"
        )
    if not isinstance(normal, NormalForce):
        raise ParameterError(f"normal must be a NormalForce, got {type(normal).__name__}")
    if isinstance(speed_m_s, ReducedOperatingPoint):
        speed_m_s = speed_m_s.speed_m_s
    speed = check_real("speed_m_s", speed_m_s, lo=0.0, lo_open=True)
    v_reg = check_real("v_reg_m_s", v_reg_m_s, lo=0.0, lo_open=True)
    check_choice("unit_system", unit_system, UNIT_SYSTEMS)
    area = None if contact_area_m2 is None else check_real("contact_area_m2", contact_area_m2, lo=0.0, lo_open=True)
    if area is None and getattr(friction, "pressure_dependent", False):
        raise ParameterError(
            f"contact_area_m2: the friction law {getattr(friction, 'name', '')!r} depends on the contact pressure, "
            "so the reduced model needs the area over which N acts (contact_area_m2 > 0)"
        )
    return ReducedSystem(oscillator, friction, normal, speed, v_reg, unit_system, dict(notes or {}), area)


def build_case(case) -> ReducedSystem:
    """Build the system of a :class:`rotorbearing.reduced.params.ReducedCase`."""
    notes = {"case": case.name}
    if case.normal.omega is not None:
        notes["omega_input"] = case.normal.omega
        notes["omega_unit"] = case.normal.omega_unit or "rad/s"
        notes["omega_rad_s"] = case.normal.omega_rad_s
    return build_reduced(case.oscillator, case.friction_model(), case.normal_force(),
                         case.operating_point.speed_m_s, unit_system=case.unit_system, notes=notes)


def paper_system(amplitude=None, omega_rad_s=None, speed_m_s=PAPER_PARAMETERS.speed_m_s, q_s=PAPER_PARAMETERS.q_s,
                 c0=PAPER_PARAMETERS.c0, *, omega_hz=None, k_b=PAPER_PARAMETERS.k_b) -> ReducedSystem:
    """The paper's eq (10): m = k = K_b = 1, c = 0, linearised friction.

    Parameters
    ----------
    amplitude : float or None
        ``A`` of ``y_j = A sin(w t)``; None gives ``y_j = 1`` (Fig. 6).
    omega_rad_s : float or None
        ``w`` [rad/s] (the paper's ``sin(wt)`` read literally: Fig. 7 uses 10).
    speed_m_s, q_s, c0 : float
        ``v`` [m/s], ``q_s`` [s/m], ``C0`` [-] (paper: 0.83, -0.000722545, 0.409).
    omega_hz : float or None
        Alternative to ``omega_rad_s``: the paper's "10 Hz" read as a frequency,
        converted with ``hz_to_rad_s``. Give at most one of the two.
    k_b : float
        ``K_b`` (paper: 1). The defaults, and m, k, c, are those of
        :data:`rotorbearing.reduced.params.PAPER_PARAMETERS`.

    Returns
    -------
    ReducedSystem
        ``unit_system = "paper"``; ``notes`` records the frequency as given and its unit.

    Examples
    --------
    >>> s = paper_system()
    >>> round(s.static_equilibrium(), 9)  # C0 + q_s v
    0.408400288
    """
    notes = {"equation": "paper eq (10)"}
    if amplitude is None:
        if omega_rad_s is not None or omega_hz is not None:
            raise ParameterError("omega is only used with an amplitude (y_j = A sin(w t))")
        normal = ConstantNormal(k_b * 1.0)
        notes["y_j"] = 1.0
    else:
        if (omega_rad_s is None) == (omega_hz is None):
            raise ParameterError("give exactly one of omega_rad_s and omega_hz with an amplitude")
        if omega_hz is not None:
            w_hz = check_real("omega_hz", omega_hz, lo=0.0, lo_open=True)
            omega = float(hz_to_rad_s(w_hz))
            notes.update(omega_input=w_hz, omega_unit="Hz")
        else:
            omega = check_real("omega_rad_s", omega_rad_s, lo=0.0, lo_open=True)
            notes.update(omega_input=omega, omega_unit="rad/s")
        notes["omega_rad_s"] = omega
        notes["period_s"] = 2.0 * math.pi / omega
        normal = PaperNormal(k_b, amplitude, omega)
    return build_reduced(PAPER_PARAMETERS.oscillator, LinearizedFriction(c0, q_s), normal,
                         speed_m_s, unit_system="paper", notes=notes)
