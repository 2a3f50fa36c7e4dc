"""Partitioned stave integration: the staves' stick-slip outside the shaft's Newton iteration.

With ``build_multibody(..., stave_coupling="partitioned")`` the staves are not Exudyn
coordinates. Each stave is a 1-DOF oscillator in the sliding direction::

    m x'' + c x' + k x = F(t, x') = sum_i F_n,i(t) mu_s(w_i(t) - x')

(sum over the segments on the stave; ``w_i = Omega R + e_dot . t`` is the journal surface
speed along the tangent, ``mu_s`` the signed regularised coefficient
:func:`rotorbearing.friction.base.signed_coefficient`). :class:`StaveSubstepper` advances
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
"""

from __future__ import annotations

from math import exp, tanh

import numpy as np

from rotorbearing._validation import check_real

__all__ = ["DEFAULT_TOL_V_M_S", "scalar_friction", "StaveSubstepper"]

#: Local error tolerance of the stave velocity per sub-step [m/s] (a tenth of the default v_reg).
DEFAULT_TOL_V_M_S = 1e-3


def scalar_friction(law, v_reg_m_s):
    """``f(v) -> (mu_s, dmu_s/dv)`` of the signed regularised coefficient for one float.

    Closed form for :class:`rotorbearing.friction.laws.Stribeck` with
    ``outside="extrapolate"`` (the best-fit law); any other law through its ``mu`` and
    ``dmu_dv`` (same numbers, slower). A law of None gives zero friction.
    """
    from rotorbearing.friction.laws import Stribeck

    inv = 1.0 / float(v_reg_m_s)
    if law is None:
        return lambda v: (0.0, 0.0)
    if type(law) is Stribeck and law.outside == "extrapolate":
        mu1, dm, a, b = float(law.mu1), float(law.mu0 - law.mu1), float(law.a), float(law.b)

        def f(v):
            av = v if v >= 0.0 else -v
            ex = dm * exp(-a * av)
            m = mu1 + ex + b * av
            th = tanh(v * inv)
            sg = 1.0 if v > 0.0 else (-1.0 if v < 0.0 else 0.0)
            return m * th, (b - a * ex) * sg * th + m * (1.0 - th * th) * inv

        return f

    def g(v):
        av = abs(v)
        m = float(np.asarray(law.mu(av)))
        dmv = float(np.asarray(law.dmu_dv(av)))
        th = tanh(v * inv)
        sg = 1.0 if v > 0.0 else (-1.0 if v < 0.0 else 0.0)
        return m * th, dmv * sg * th + m * (1.0 - th * th) * inv

    return g


class StaveSubstepper:
    """Adaptive implicit-trapezoidal integration of the staves between accepted shaft steps.

    Parameters
    ----------
    segment_stave : sequence of int
        Stave under every segment.
    mass_kg, stiffness_n_m, damping_n_s_m : float
        Stave modal mass, stiffness, damping (same for every stave).
    law : FrictionLaw or None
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

    Attributes
    ----------
    x, v, a : list of float
        Stave displacement [m], velocity [m/s], acceleration [m/s^2] at ``t``.
    mu_seg : list of float
        Signed friction coefficient of every segment at ``t`` (what the shaft uses in its next step).
    stats : dict
        ``substeps``, ``rejected``, ``newton_evaluations``, ``intervals``.
    """

    def __init__(self, segment_stave, mass_kg, stiffness_n_m, damping_n_s_m, law, v_reg_m_s, *,
                 friction=True, held=False, tol_v_m_s=DEFAULT_TOL_V_M_S, min_substep_s=1e-10):
        check_real("tol_v_m_s", tol_v_m_s, 0.0, 1.0, lo_open=True)
        check_real("min_substep_s", min_substep_s, 0.0, 1.0, lo_open=True)
        seg = [int(s) for s in segment_stave]
        self.n_segments = len(seg)
        self.n_staves = max(seg) + 1 if seg else 0
        self.segment_stave = seg
        self.stave_segments = [[i for i, s in enumerate(seg) if s == k] for k in range(self.n_staves)]
        self.m, self.k, self.c = float(mass_kg), float(stiffness_n_m), float(damping_n_s_m)
        self.law = law
        self.friction = bool(friction) and law is not None
        self.held = bool(held)
        self.tol_v = float(tol_v_m_s)
        self.min_dt = float(min_substep_s)
        self._mu = scalar_friction(law if self.friction else None, v_reg_m_s)
        n = self.n_staves
        self.x, self.v, self.a = [0.0] * n, [0.0] * n, [0.0] * n
        self._a_prev = [None] * n
        self._dt_prev = [0.0] * n
        self._dt = [None] * n
        self.mu_seg = [0.0] * self.n_segments
        self.t = None
        self._fn = self._w = None
        self._rec = ([], [], [], [])
        self.stats = {"substeps": 0, "rejected": 0, "newton_evaluations": 0, "intervals": 0}

    # ------------------------------------------------------------------------------------------
    def _force(self, k, fns, ws, v):
        f = 0.0
        for i in self.stave_segments[k]:
            if fns[i] != 0.0:
                f += fns[i] * self._mu(ws[i] - v)[0]
        return f

    def _update_outputs(self, t, fn, w):
        self.t, self._fn, self._w = t, fn, w
        m, c, kk = self.m, self.c, self.k
        for k in range(self.n_staves):
            if self.held:
                self.x[k] = self.v[k] = self.a[k] = 0.0
            else:
                self.a[k] = (self._force(k, fn, w, self.v[k]) - c * self.v[k] - kk * self.x[k]) / m
        vk = self.v
        for i, k in enumerate(self.segment_stave):
            self.mu_seg[i] = self._mu(w[i] - vk[k])[0] if fn[i] != 0.0 else 0.0
        rt, rx, rv, ra = self._rec
        rt.append(t)
        rx.append(list(self.x))
        rv.append(list(self.v))
        ra.append(list(self.a))

    def start(self, t, fn, w):
        """Set the shaft inputs at the start time and record the initial stave state.

        Parameters
        ----------
        t : float
            Time [s].
        fn, w : sequence of float
            Segment normal force [N] and journal surface speed along t [m/s].
        """
        self._rec = ([], [], [], [])
        self._a_prev = [None] * self.n_staves
        self._dt = [None] * self.n_staves
        self._update_outputs(float(t), list(fn), list(w))

    def advance(self, t1, fn1, w1):
        """Integrate every stave from ``self.t`` to ``t1``, then update ``mu_seg`` and record.

        ``fn1``, ``w1`` are the segment inputs of the accepted shaft state at ``t1``; in
        between, the inputs are interpolated linearly from those at ``self.t``.
        """
        t1 = float(t1)
        fn1, w1 = list(fn1), list(w1)
        H = t1 - self.t
        if H > 0.0 and not self.held:
            self.stats["intervals"] += 1
            for k in range(self.n_staves):
                x, v, a, ap, dtp, dt = self._integrate(
                    k, H, self._fn, self._w, fn1, w1,
                    (self.x[k], self.v[k], self.a[k], self._a_prev[k], self._dt_prev[k], self._dt[k]))
                self.x[k], self.v[k], self.a[k] = x, v, a
                self._a_prev[k], self._dt_prev[k], self._dt[k] = ap, dtp, dt
        self._update_outputs(t1, fn1, w1)

    def _trapezoidal(self, k, x, v, f0, dt, fns, ws):
        """One trapezoidal step: (x1, v1, f1, converged) with f1 the consistent end force."""
        m, c, kk = self.m, self.c, self.k
        h = 0.5 * dt
        A = m + h * (c + h * kk)
        b = m * v + h * (f0 - c * v - 2.0 * kk * x - kk * h * v)
        segs = [i for i in self.stave_segments[k] if fns[i] != 0.0]
        mu = self._mu
        v1 = v + dt * (f0 - c * v - kk * x) / m
        lo, hi = -np.inf, np.inf
        tol = 1e-4 * self.tol_v
        st = self.stats
        for _ in range(30):
            st["newton_evaluations"] += 1
            f, df = 0.0, 0.0
            for i in segs:
                mm, dmm = mu(ws[i] - v1)
                f += fns[i] * mm
                df += fns[i] * dmm  # dF/dv1 = -df
            r = A * v1 - h * f - b
            if r > 0.0:
                hi = v1
            elif r < 0.0:
                lo = v1
            else:
                return x + h * (v + v1), v1, f, True
            step = -r / (A + h * df)
            vn = v1 + step
            if not lo < vn < hi:
                if lo > -np.inf and hi < np.inf:
                    vn = 0.5 * (lo + hi)
                    step = vn - v1
            v1 = vn
            if abs(step) < tol or (hi - lo) < tol:
                f1 = (A * v1 - b) / h
                return x + h * (v + v1), v1, f1, True
        return x, v, f0, False

    def _integrate(self, k, H, fn0, w0, fn1, w1, state):
        """Advance stave k over H from ``state`` = (x, v, a, a_prev, dt_prev, dt); returns the new state."""
        m, c, kk = self.m, self.c, self.k
        segs = self.stave_segments[k]
        x, v, a, a_prev, dt_prev, dt = state
        f0 = m * a + c * v + kk * x
        dt = H if dt is None else min(dt, H)
        tau = 0.0
        st = self.stats
        fns = list(fn1)
        ws = list(w1)
        tol = self.tol_v
        while H - tau > 1e-12 * H:
            rem = H - tau
            prop = dt
            if dt >= rem or rem - dt < 0.05 * dt:
                dt = rem
            s1 = (tau + dt) / H
            for i in segs:
                fns[i] = fn0[i] + s1 * (fn1[i] - fn0[i])
                ws[i] = w0[i] + s1 * (w1[i] - w0[i])
            x1, v1, f1, ok = self._trapezoidal(k, x, v, f0, dt, fns, ws)
            if ok:
                a1 = (f1 - c * v1 - kk * x1) / m
                if a_prev is None:  # first sub-step: no history, a first difference (conservative)
                    err = dt / 12.0 * abs(a1 - a) / tol
                else:
                    d2 = 2.0 * ((a1 - a) / dt - (a - a_prev) / dt_prev) / (dt + dt_prev)
                    err = dt * dt * dt / 12.0 * abs(d2) / tol
                if err <= 1.0 or dt <= self.min_dt:
                    st["substeps"] += 1
                    a_prev, dt_prev = a, dt
                    x, v, a, f0 = x1, v1, a1, f1
                    tau += dt
                    dt *= 2.0 if err < 0.0878 else 0.9 * err ** (-1.0 / 3.0)  # 0.9 * 0.0878^(-1/3) = 2
                    dt = max(dt, prop) if err <= 1.0 else dt  # a shortened last step keeps the proposal
                    continue
                fac = max(0.2, 0.9 * err ** (-1.0 / 3.0))
            else:
                fac = 0.5
            st["rejected"] += 1
            dt = max(dt * fac, self.min_dt)
        return x, v, a, a_prev, dt_prev, dt

    def history(self):
        """Recorded times [s] and stave x [m], v [m/s], a [m/s^2] (arrays (n_t,), (n_t, n_staves))."""
        rt, rx, rv, ra = self._rec
        n = self.n_staves
        return (np.asarray(rt, dtype=float), np.asarray(rx, dtype=float).reshape(-1, n),
                np.asarray(rv, dtype=float).reshape(-1, n), np.asarray(ra, dtype=float).reshape(-1, n))
