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


_INF = float("inf")


def _stribeck_constants(law, v_reg_m_s):
    """(mu1, mu0 - mu1, a, b, 1 / v_reg) of the closed-form Stribeck law, or None for any other law."""
    from rotorbearing.friction.laws import Stribeck

    if type(law) is Stribeck and law.outside == "extrapolate":
        return float(law.mu1), float(law.mu0 - law.mu1), float(law.a), float(law.b), 1.0 / float(v_reg_m_s)
    return None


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
        self._strib = _stribeck_constants(law, v_reg_m_s) if self.friction else None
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
    def _update_outputs(self, t, fn, w):
        self.t, self._fn, self._w = t, fn, w
        m, c, kk = self.m, self.c, self.k
        xs, vs, acc, mus = self.x, self.v, self.a, self.mu_seg
        mu = self._mu
        if self.held:
            for k in range(self.n_staves):
                xs[k] = vs[k] = acc[k] = 0.0
        for k, segs in enumerate(self.stave_segments):
            vk = vs[k]
            f = 0.0
            for i in segs:
                fi = fn[i]
                if fi != 0.0:
                    mi = mu(w[i] - vk)[0]
                    mus[i] = mi
                    f += fi * mi
                else:
                    mus[i] = 0.0
            if not self.held:
                acc[k] = (f - c * vk - kk * xs[k]) / m
        rt, rx, rv, ra = self._rec
        rt.append(t)
        rx.extend(xs)
        rv.extend(vs)
        ra.extend(acc)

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
            st = self.stats
            st["intervals"] += 1
            fn0, w0 = self._fn, self._w
            xs, vs, acc, aps, dtps, dts = self.x, self.v, self.a, self._a_prev, self._dt_prev, self._dt
            integrate = self._integrate
            n_sub = n_rej = n_ev = 0
            for k, segs in enumerate(self.stave_segments):
                x, v, a, ap, dtp, dt, ns, nr, ne = integrate(
                    H, [(fn0[i], fn1[i] - fn0[i], w0[i], w1[i] - w0[i]) for i in segs],
                    xs[k], vs[k], acc[k], aps[k], dtps[k], dts[k])
                xs[k], vs[k], acc[k] = x, v, a
                aps[k], dtps[k], dts[k] = ap, dtp, dt
                n_sub += ns
                n_rej += nr
                n_ev += ne
            st["substeps"] += n_sub
            st["rejected"] += n_rej
            st["newton_evaluations"] += n_ev
        self._update_outputs(t1, fn1, w1)

    def _integrate(self, H, seg_in, x, v, a, a_prev, dt_prev, dt):
        """Advance one stave over H.

        ``seg_in`` = [(F_n0, F_n1 - F_n0, w0, w1 - w0)] of its segments (linear inputs over the
        interval). Returns (x, v, a, a_prev, dt_prev, dt, substeps, rejected, newton evaluations).

        Each sub-step is one implicit-trapezoidal step, the implicit equation in the end velocity
        ``v1`` solved by a bracketed Newton iteration (friction law inlined for the closed-form
        Stribeck law), then the error check of the module docstring.
        """
        m, c, kk = self.m, self.c, self.k
        f0 = m * a + c * v + kk * x
        dt = H if dt is None else min(dt, H)
        tau = 0.0
        tol = self.tol_v
        ntol = 1e-4 * tol
        min_dt = self.min_dt
        strib = self._strib
        if strib is not None:
            mu1, dm, sa, sb, inv = strib
        mu = self._mu
        single = strib is not None and len(seg_in) == 1
        if single:
            ((fa, fd, wa, wd),) = seg_in
        inf = _INF
        n_sub = n_rej = n_ev = 0
        eps = 1e-12 * H
        while H - tau > eps:
            rem = H - tau
            prop = dt
            if dt >= rem or rem - dt < 0.05 * dt:
                dt = rem
            s1 = (tau + dt) / H
            if single:  # one segment on the stave (the usual case): scalar inputs
                fi = fa + s1 * fd
                wi = wa + s1 * wd
                one = fi != 0.0
            else:
                act = []
                for fa_, fd_, wa_, wd_ in seg_in:
                    fi_ = fa_ + s1 * fd_
                    if fi_ != 0.0:
                        act.append((fi_, wa_ + s1 * wd_))
            # one trapezoidal step: scalar implicit equation A v1 - h F(v1) - b = 0
            h = 0.5 * dt
            A = m + h * (c + h * kk)
            b = m * v + h * (f0 - c * v - 2.0 * kk * x - kk * h * v)
            v1 = v + dt * (f0 - c * v - kk * x) / m
            lo, hi = -inf, inf
            ok = False
            for _ in range(30):
                n_ev += 1
                f = df = 0.0
                if single:
                    if one:
                        vv = wi - v1
                        av = vv if vv >= 0.0 else -vv
                        ex = dm * exp(-sa * av)
                        mm = mu1 + ex + sb * av
                        th = tanh(vv * inv)
                        sg = 1.0 if vv > 0.0 else (-1.0 if vv < 0.0 else 0.0)
                        f += fi * (mm * th)
                        df += fi * ((sb - sa * ex) * sg * th + mm * (1.0 - th * th) * inv)
                elif strib is not None:
                    for fi, wi in act:
                        vv = wi - v1
                        av = vv if vv >= 0.0 else -vv
                        ex = dm * exp(-sa * av)
                        mm = mu1 + ex + sb * av
                        th = tanh(vv * inv)
                        sg = 1.0 if vv > 0.0 else (-1.0 if vv < 0.0 else 0.0)
                        f += fi * (mm * th)
                        df += fi * ((sb - sa * ex) * sg * th + mm * (1.0 - th * th) * inv)  # dF/dv1 = -df
                else:
                    for fi, wi in act:
                        mm, dmm = mu(wi - v1)
                        f += fi * mm
                        df += fi * dmm
                r = A * v1 - h * f - b
                if r > 0.0:
                    hi = v1
                elif r < 0.0:
                    lo = v1
                else:
                    x1, f1, ok = x + h * (v + v1), f, True
                    break
                step = -r / (A + h * df)
                vn = v1 + step
                if not lo < vn < hi:
                    if lo > -inf and hi < inf:
                        vn = 0.5 * (lo + hi)
                        step = vn - v1
                v1 = vn
                if abs(step) < ntol or (hi - lo) < ntol:
                    f1 = (A * v1 - b) / h
                    x1, ok = x + h * (v + v1), True
                    break
            if ok:
                a1 = (f1 - c * v1 - kk * x1) / m
                if a_prev is None:  # first sub-step: no history, a first difference (conservative)
                    err = dt / 12.0 * abs(a1 - a) / tol
                else:
                    d2 = 2.0 * ((a1 - a) / dt - (a - a_prev) / dt_prev) / (dt + dt_prev)
                    err = dt * dt * dt / 12.0 * abs(d2) / tol
                if err <= 1.0 or dt <= min_dt:
                    n_sub += 1
                    a_prev, dt_prev = a, dt
                    x, v, a, f0 = x1, v1, a1, f1
                    tau += dt
                    dt *= 2.0 if err < 0.0878 else 0.9 * err ** (-1.0 / 3.0)  # 0.9 * 0.0878^(-1/3) = 2
                    dt = max(dt, prop) if err <= 1.0 else dt  # a shortened last step keeps the proposal
                    continue
                fac = max(0.2, 0.9 * err ** (-1.0 / 3.0))
            else:
                fac = 0.5
            n_rej += 1
            dt = max(dt * fac, min_dt)
        return x, v, a, a_prev, dt_prev, dt, n_sub, n_rej, n_ev

    def history(self):
        """Recorded times [s] and stave x [m], v [m/s], a [m/s^2] (arrays (n_t,), (n_t, n_staves))."""
        rt, rx, rv, ra = self._rec
        n = self.n_staves
        return (np.asarray(rt, dtype=float), np.asarray(rx, dtype=float).reshape(-1, n),
                np.asarray(rv, dtype=float).reshape(-1, n), np.asarray(ra, dtype=float).reshape(-1, n))
