"""Partitioned stave integration: the staves' stick-slip outside the shaft's Newton iteration.

With ``build_multibody(..., stave_coupling="partitioned")`` the staves are not Exudyn
coordinates. Each stave is a 1-DOF oscillator in the sliding direction::

    m x'' + c x' + k x = F(t, x') = sum_i F_n,i(t) mu_s(w_i(t) - x')

(sum over the segments on the stave; ``w_i = Omega R + e_dot . t`` is the journal surface
speed along the tangent, ``mu_s`` the signed regularised coefficient
:func:`rotorbearing.friction.base.signed_coefficient`). Optionally k and c follow the stave's
pressure, ``k = k_ref (p / p_ref)^beta``, ``c = c_ref sqrt(k / k_ref)`` (damping ratio held;
``stiffness_pressure_exponent``): in the trapezoidal step each end uses its own k and c. :class:`StaveSubstepper` advances
all staves over each accepted shaft step [t0, t1] (Exudyn post-step user function) with
``F_n,i`` and ``w_i`` interpolated linearly between the two accepted shaft states (no
extrapolation: both ends are known when it runs). The shaft then runs its next step with
the segment friction coefficients of the stave state at t1 held fixed
(``F_f = mu_i F_n(q)``: the normal force stays implicit, the friction coefficient lags by
one step).

Sub-stepper: implicit trapezoidal rule per stave, the implicit equation reduced to one
scalar equation in the end velocity and solved by a bracketed Newton iteration (the
residual is monotone for sub-steps below ``2 m / (F_n |mu'|)`` of the falling branch,
about 1e-4 s here). Error control (adaptive sub-steps, each stave on its own): the local
error of the trapezoidal rule in the velocity, ``dt^3 / 12 |v'''|``, estimated from the
second divided difference of the stave acceleration over the last two sub-steps; a
sub-step with an estimate above ``tol_v_m_s`` is repeated with a smaller step
(``dt * max(0.2, 0.9 (tol/err)^(1/3))``, halved when Newton fails), the next step grows
by at most 2x and never exceeds the remaining part of the shaft step. In steady sliding
one sub-step covers the shaft step; at stick-slip transitions (the sliding speed crossing
the v_reg band) the sub-steps fall to about 1e-7 - 1e-6 s.

Output: the stave state is recorded at the output sample times (``set_samples``) by the
sub-stepper itself, from the cubic Hermite interpolants of the accepted sub-step that
contains each sample time (x from x and v, v from v and a; a from the equation of motion
there), not interpolated between shaft steps.

The integration is compiled (:mod:`rotorbearing.kernels.staves`, numba) and evaluates the
friction law through its kernel (:mod:`rotorbearing.kernels.friction`), so any law of
:mod:`rotorbearing.friction` takes the same path.
"""

from __future__ import annotations

import numpy as np

from rotorbearing._validation import check_real
from rotorbearing.kernels.friction import NO_FRICTION
from rotorbearing.kernels.staves import advance_staves, stave_coefficients, stave_factors, update_outputs

__all__ = ["DEFAULT_TOL_V_M_S", "StaveSubstepper"]

#: Local error tolerance of the stave velocity per sub-step [m/s] (a tenth of the default v_reg).
DEFAULT_TOL_V_M_S = 1e-3


class StaveSubstepper:
    """Adaptive implicit-trapezoidal integration of the staves between accepted shaft steps.

    Parameters
    ----------
    segment_stave : sequence of int
        Stave under every segment.
    mass_kg, stiffness_n_m, damping_n_s_m : float
        Stave modal mass, stiffness, damping (same for every stave).
    law : FrictionLaw or None
        Any law with a compiled kernel (every law of :mod:`rotorbearing.friction`).
    v_reg_m_s : float
        Friction regularisation speed [m/s].
    friction : bool
        False: no friction force (staves stay at rest unless preloaded).
    held : bool
        Staves held at zero (no integration).
    tol_v_m_s : float
        Local error tolerance of the velocity per sub-step [m/s].
    min_substep_s : float
        Smallest sub-step [s]; a sub-step this small is accepted whatever its error estimate.
    segment_area_m2 : float
        Projected area of a segment [m^2]: the contact pressure passed to the friction law is
        ``F_n / area``.
    stiffness_pressure_exponent : float
        beta of the load-dependent stave stiffness ``k(p) = k_ref (p / p_ref)^beta`` [-]
        (:attr:`rotorbearing.multibody.params.StaveParams.stiffness_pressure_exponent`);
        ``stiffness_n_m`` and ``damping_n_s_m`` are then the values at ``p_ref`` and the
        damping follows ``c = c_ref sqrt(k / k_ref)`` (damping ratio held). The stave pressure
        is the sum of its segments' normal forces over their area, floored at
        ``PRESSURE_FLOOR_FRACTION * p_ref``; 0 (default): constant k and c.
    reference_pressure_pa : float
        p_ref [Pa]: the pressure at which ``stiffness_n_m`` holds.

    Attributes
    ----------
    x, v, a : ndarray (n_staves,)
        Stave displacement [m], velocity [m/s], acceleration [m/s^2] at ``t``.
    mu_seg : ndarray (n_segments,)
        Signed friction coefficient of every segment at ``t`` (what the shaft uses in its next step).
    stats : dict
        ``substeps``, ``rejected``, ``newton_evaluations``, ``intervals``.
    """

    def __init__(self, segment_stave, mass_kg, stiffness_n_m, damping_n_s_m, law, v_reg_m_s, *,
                 friction=True, held=False, tol_v_m_s=DEFAULT_TOL_V_M_S, min_substep_s=1e-10, segment_area_m2=1.0,
                 stiffness_pressure_exponent=0.0, reference_pressure_pa=0.2e6):
        check_real("tol_v_m_s", tol_v_m_s, 0.0, 1.0, lo_open=True)
        check_real("stave.stiffness_pressure_exponent", stiffness_pressure_exponent, 0.0, 1.0)
        check_real("stave.reference_pressure_pa", reference_pressure_pa, 0.0, 1e9, lo_open=True)
        check_real("min_substep_s", min_substep_s, 0.0, 1.0, lo_open=True)
        check_real("segment_area_m2", segment_area_m2, 0.0, lo_open=True)
        seg = np.asarray([int(s) for s in segment_stave], dtype=np.int64)
        self.n_segments = len(seg)
        self.n_staves = int(seg.max()) + 1 if len(seg) else 0
        self.segment_stave = seg
        order = np.argsort(seg, kind="stable")
        self._idx = np.ascontiguousarray(order, dtype=np.int64)
        self._ptr = np.concatenate([[0], np.cumsum(np.bincount(seg, minlength=self.n_staves))]).astype(np.int64)
        self.m, self.k, self.c = float(mass_kg), float(stiffness_n_m), float(damping_n_s_m)
        self.law = law
        self.friction = bool(friction) and law is not None
        self.held = bool(held)
        self.tol_v = float(tol_v_m_s)
        self.min_dt = float(min_substep_s)
        self._code, self._coef = law.kernel() if self.friction else NO_FRICTION
        self._inv = 1.0 / float(v_reg_m_s)
        self._area = float(segment_area_m2)
        self.beta, self.p_ref = float(stiffness_pressure_exponent), float(reference_pressure_pa)
        n = self.n_staves
        self.x, self.v, self.a = np.zeros(n), np.zeros(n), np.zeros(n)
        self.mu_seg = np.zeros(self.n_segments)
        self.reaction = np.zeros(n)
        #: Keep ``reaction`` current after every step (set when a bearing housing reads it).
        self.track_reaction = False
        self._h_last = 0.0
        self.t = None
        self._fn = self._w = None
        self._stats = np.zeros(3, dtype=np.int64)
        self._intervals = 0
        self.set_samples(0.0, 1.0, 0)
        self._step_t, self._step_v = [], []

    @property
    def stats(self):
        return {"substeps": int(self._stats[0]), "rejected": int(self._stats[1]),
                "newton_evaluations": int(self._stats[2]), "intervals": self._intervals}

    def set_samples(self, t0_s, rate_hz, n_samples):
        """Record the stave state at ``t0_s + i / rate_hz``, i = 0 ... n_samples - 1 [s]."""
        self._t_rec0, self._fs = float(t0_s), float(rate_hz)
        self._rec = np.zeros((int(n_samples), 3, self.n_staves))
        self._cursor = np.zeros(self.n_staves, dtype=np.int64)

    def _reset_history(self):
        n = self.n_staves
        self._a_prev = np.full(n, np.nan)
        self._dt_prev = np.zeros(n)
        self._dt_next = np.full(n, np.nan)

    def _update_outputs(self, t, fn, w):
        self.t, self._fn, self._w = t, fn, w
        update_outputs(fn, w, self._ptr, self._idx, self.x, self.v, self.a, self.mu_seg, self.m, self.c, self.k,
                       self._code, self._coef, self._inv, self._area, self.held, self.beta, self.p_ref)
        if self.track_reaction:
            self._update_reaction(fn)

    def stiffness_factors(self, fn):
        """k(p) / k_ref of every stave at the segment normal forces ``fn`` [N]: its pressure
        sum_i F_n,i / (n_k area) through the sub-stepper's own compiled factor,
        :func:`rotorbearing.kernels.staves.stave_factors` (ones when beta = 0)."""
        if self.beta == 0.0:
            return np.ones(self.n_staves)
        fn = np.ascontiguousarray(fn, dtype=float)
        return stave_factors(fn, self._ptr, self._idx, self._area, self.beta, self.p_ref, np.empty(self.n_staves))

    def _update_reaction(self, fn):
        """The staves' spring and damper forces on the bearing housing, k(p) x + c(p) v [N] (in place), at
        the end of the coming shaft step: a first-order prediction over the last step length H (held at
        its start value the force would lag the stave by one step, 0.17 rad at 1350 Hz and 2e-5 s)."""
        H = self._h_last
        if self.beta == 0.0:
            np.multiply(self.k, self.x + H * self.v, out=self.reaction)
            self.reaction += self.c * (self.v + H * self.a)
        else:
            k_p, c_p = stave_coefficients(self.k, self.c, self.stiffness_factors(fn))
            self.reaction[:] = k_p * (self.x + H * self.v) + c_p * (self.v + H * self.a)

    def start(self, t, fn, w):
        """Set the shaft inputs at the start time; record the state if a sample falls there.

        Parameters
        ----------
        t : float
            Time [s].
        fn, w : sequence of float
            Segment normal force [N] and journal surface speed along t [m/s].
        """
        self._reset_history()
        self._cursor[:] = 0
        self._update_outputs(float(t), np.array(fn, dtype=float), np.array(w, dtype=float))
        self._step_t, self._step_v = [self.t], [self.v.copy()]
        n_rec = len(self._rec)
        if n_rec and abs(self._t_rec0 - self.t) <= 1e-12 * max(1.0, abs(self.t)):
            self._rec[0, 0], self._rec[0, 1], self._rec[0, 2] = self.x, self.v, self.a
            self._cursor[:] = 1
        elif n_rec and self._t_rec0 < self.t:
            raise ValueError(f"first sample time {self._t_rec0:g} s lies before the start time {self.t:g} s")

    def advance(self, t1, fn1, w1):
        """Integrate every stave from ``self.t`` to ``t1``, then update ``mu_seg``.

        ``fn1``, ``w1`` are the segment inputs of the accepted shaft state at ``t1``; in
        between, the inputs are interpolated linearly from those at ``self.t``.
        """
        t1 = float(t1)
        fn1, w1 = np.asarray(fn1, dtype=float), np.asarray(w1, dtype=float)
        H = t1 - self.t
        if H > 0.0:
            self._h_last = H
        if H > 0.0 and not self.held:
            self._intervals += 1
            advance_staves(self.t, H, self._fn, fn1, self._w, w1, self._ptr, self._idx, self.x, self.v, self.a,
                           self._a_prev, self._dt_prev, self._dt_next, self.m, self.c, self.k, self._code,
                           self._coef, self._inv, self._area, self.tol_v, self.min_dt, self._stats, self._rec,
                           self._cursor, self._t_rec0, self._fs, self.beta, self.p_ref)
        self._update_outputs(t1, fn1.copy(), w1.copy())
        self._step_t.append(t1)
        self._step_v.append(self.v.copy())

    def step_velocities(self):
        """Times of the shaft steps [s] and the stave velocities at their ends [m/s] (n_t, n_staves)."""
        return np.asarray(self._step_t, dtype=float), np.asarray(self._step_v, dtype=float).reshape(-1, self.n_staves)

    def history(self):
        """Sample times [s] reached so far and stave x [m], v [m/s], a [m/s^2] there (arrays (n_t, n_staves))."""
        n = int(self._cursor.min()) if self.n_staves and not self.held else 0
        if self.held:
            n = int(np.searchsorted(self._t_rec0 + np.arange(len(self._rec)) / self._fs, self.t, side="right"))
        t = self._t_rec0 + np.arange(n) / self._fs
        r = self._rec[:n]
        return t, r[:, 0, :].copy(), r[:, 1, :].copy(), r[:, 2, :].copy()
