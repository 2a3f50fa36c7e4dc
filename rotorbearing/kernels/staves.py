"""Compiled stave sub-stepper: adaptive implicit trapezoidal rule through stick-slip.

The scheme of :mod:`rotorbearing.multibody.stave_stepper` (its docstring has the equations and the
error control); this is its only implementation. Every stave k is a 1-DOF oscillator
``m x'' + c x' + k x = sum_i F_n,i(t) mu_s(w_i(t) - x', p_i)`` over the segments i on it
(CSR tables ``ptr``, ``idx``), with the inputs linear over the shaft step. With the
load-dependent stiffness (``beta != 0``) k and c of each stave are ``k_ref r, c_ref sqrt(r)``,
``r = stiffness_factor(p)`` at the stave's pressure ``p = sum_i F_n,i / (n_k area)`` at the time
they are evaluated; ``beta = 0`` takes the constant-coefficient arithmetic unchanged.

State vectors (n_staves,): ``x, v, a`` and the error-control history ``a_prev, dt_prev,
dt_next`` (NaN: none yet). ``stats`` (int64, 3): sub-steps, rejected sub-steps, Newton
evaluations. Output samples: the stave state is written at the sample times
``t_s = t0_rec + n / fs`` that fall in an accepted sub-step, with x and v from the cubic
Hermite interpolants of the sub-step (x from x, v; v from v, a) and a from the equation of
motion at t_s; ``rec`` is (n_samples, 3, n_staves) and ``cursor[0]`` the next sample.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from rotorbearing.kernels.friction import contact_pressure, signed_mu, sliding_speed

__all__ = ["PRESSURE_FLOOR_FRACTION", "stiffness_factor", "stave_coefficients", "stave_factors", "stave_force",
           "advance_staves", "update_outputs"]

#: Floor of the stave pressure in the load-dependent stiffness, as a fraction of p_ref [-]:
#: a stave out of contact (p = 0) keeps k_ref * 0.01^beta (beta = 1: 1 % of k_ref, a tenth
#: of the frequency) instead of becoming a free mass.
PRESSURE_FLOOR_FRACTION = 0.01


@njit(cache=True)
def stiffness_factor(p, beta, p_ref):
    """k(p) / k_ref = (max(p, 0.01 p_ref) / p_ref)^beta [-] for the stave pressure p [Pa].

    The only place the load-dependent stave stiffness is written; the damping follows as
    c = c_ref sqrt(k / k_ref) (damping ratio held). ``beta = 0`` returns 1.
    """
    if beta == 0.0:
        return 1.0
    return (max(p, PRESSURE_FLOOR_FRACTION * p_ref) / p_ref) ** beta


@njit(cache=True)
def stave_coefficients(kk, c, r):
    """Stiffness and damping of a stave at the factor ``r = k / k_ref`` (:func:`stiffness_factor`):
    ``(k_ref r, c_ref sqrt(r))`` [N/m, N s/m], the damping ratio held. ``r`` may be a float or an array."""
    return kk * r, c * np.sqrt(r)


@njit(cache=True)
def _stave_factor(s, k, ptr, idx, fn0, dfn, area, beta, p_ref):
    """k / k_ref of stave k at the fraction s of the step: its pressure sum_i F_n,i / (n_k area)."""
    if beta == 0.0:
        return 1.0
    f = 0.0
    for jj in range(ptr[k], ptr[k + 1]):
        i = idx[jj]
        f += fn0[i] + s * dfn[i]
    return stiffness_factor(f / ((ptr[k + 1] - ptr[k]) * area), beta, p_ref)


@njit(cache=True)
def stave_factors(fn, ptr, idx, area, beta, p_ref, out):
    """k / k_ref of every stave at the segment normal forces ``fn`` [N], into ``out`` (n_staves,).

    The factor the sub-stepper uses (:func:`_stave_factor` at the step's start), for the Python side
    (:meth:`rotorbearing.multibody.stave_stepper.StaveSubstepper.stiffness_factors`); a stave without a segment
    has pressure 0 (the floor).
    """
    for k in range(out.shape[0]):
        if ptr[k + 1] == ptr[k]:
            out[k] = stiffness_factor(0.0, beta, p_ref)
        else:
            out[k] = _stave_factor(0.0, k, ptr, idx, fn, fn, area, beta, p_ref)
    return out


@njit(cache=True)
def stave_force(s, v1, k, ptr, idx, fn0, dfn, w0, dw, code, coef, inv, area):
    """Friction force on stave k at the fraction s of the step and stave velocity v1, and dF/d(w - v1)."""
    f = df = 0.0
    for jj in range(ptr[k], ptr[k + 1]):
        i = idx[jj]
        fi = fn0[i] + s * dfn[i]
        if fi != 0.0:
            mm, dmm, _ = signed_mu(code, coef, sliding_speed(w0[i] + s * dw[i], v1), contact_pressure(fi, area), inv)
            f += fi * mm
            df += fi * dmm
    return f, df


@njit(cache=True)
def _record(rec, cursor, t_rec0, fs, n_rec, t_a, t_b, k, x, v, a, x1, v1, a1, H, tau, dt, ptr, idx, fn0, dfn, w0,
            dw, code, coef, inv, area, m, c, kk, beta, p_ref):
    """Write the samples with times in (t_a, t_b] of stave k (cubic Hermite inside the sub-step)."""
    n = cursor[k]
    while n < n_rec:
        ts = t_rec0 + n / fs
        if ts > t_b + 1e-12 * max(1.0, abs(t_b)):
            break
        if ts < t_a - 1e-12 * max(1.0, abs(t_a)):
            n += 1
            continue
        th = min(max((ts - t_a) / dt, 0.0), 1.0)
        h00 = (1.0 + 2.0 * th) * (1.0 - th) ** 2
        h10 = th * (1.0 - th) ** 2
        h01 = th * th * (3.0 - 2.0 * th)
        h11 = th * th * (th - 1.0)
        xs = h00 * x + h10 * dt * v + h01 * x1 + h11 * dt * v1
        vs = h00 * v + h10 * dt * a + h01 * v1 + h11 * dt * a1
        s = (tau + th * dt) / H
        f, _ = stave_force(s, vs, k, ptr, idx, fn0, dfn, w0, dw, code, coef, inv, area)
        if beta == 0.0:
            rec[n, 0, k], rec[n, 1, k], rec[n, 2, k] = xs, vs, (f - c * vs - kk * xs) / m
        else:
            r = _stave_factor(s, k, ptr, idx, fn0, dfn, area, beta, p_ref)
            kr, cr = stave_coefficients(kk, c, r)
            rec[n, 0, k], rec[n, 1, k], rec[n, 2, k] = xs, vs, (f - cr * vs - kr * xs) / m
        n += 1
    cursor[k] = n


@njit(cache=True)
def _solve_end_velocity(s1, v1, A, b, h, ntol, k, ptr, idx, fn0, dfn, w0, dw, code, coef, inv, area, stats):
    """Safeguarded Newton solve of the trapezoidal step ``A v1 - h f(s1, v1) - b = 0`` for stave ``k``.

    Starts at the predictor ``v1`` [m/s]; bisects inside the bracket when a Newton step leaves
    it; stops when the step or the bracket is below ``ntol`` (at most 30 iterations, counted
    in ``stats[2]``). Returns ``(converged, v1, f1)`` with ``f1`` the friction force there [N].
    """
    lo, hi = -math.inf, math.inf
    for _ in range(30):
        stats[2] += 1
        f, df = stave_force(s1, v1, k, ptr, idx, fn0, dfn, w0, dw, code, coef, inv, area)
        r = A * v1 - h * f - b
        if r > 0.0:
            hi = v1
        elif r < 0.0:
            lo = v1
        else:
            return True, v1, f
        step = -r / (A + h * df)
        vn = v1 + step
        if not lo < vn < hi:
            if lo > -math.inf and hi < math.inf:
                vn = 0.5 * (lo + hi)
                step = vn - v1
        v1 = vn
        if abs(step) < ntol or (hi - lo) < ntol:
            return True, v1, (A * v1 - b) / h
    return False, v1, 0.0


@njit(cache=True)
def _local_error(dt, a1, ak, ap, dtp, tol):
    """Trapezoidal local error over ``tol``: ``dt^3 / 12 |a''|`` from the last two sub-steps [-].

    On the first sub-step (``ap`` NaN: no history) a first difference, ``dt / 12 |a1 - ak|``
    (conservative).
    """
    if math.isnan(ap):
        return dt / 12.0 * abs(a1 - ak) / tol
    d2 = 2.0 * ((a1 - ak) / dt - (ak - ap) / dtp) / (dt + dtp)
    return dt * dt * dt / 12.0 * abs(d2) / tol


@njit(cache=True)
def advance_staves(t0, H, fn0, fn1, w0, w1, ptr, idx, x, v, a, a_prev, dt_prev, dt_next, m, c, kk, code, coef,
                   inv, area, tol, min_dt, stats, rec, cursor, t_rec0, fs, beta, p_ref):
    """Integrate every stave over the shaft step [t0, t0 + H] (inputs linear in between).

    ``kk, c`` are the stiffness and damping at ``p_ref``; with ``beta != 0`` each stave's
    are ``kk r, c sqrt(r)``, ``r = stiffness_factor(p(s))`` at its pressure at either end of
    every sub-step (the trapezoidal rule with the coefficients of each end: the implicit
    equation at the end s1 uses k(s1), c(s1)).
    """
    n_st = ptr.shape[0] - 1
    n_rec = rec.shape[0]
    dfn = fn1 - fn0
    dw = w1 - w0
    ntol = 1e-4 * tol
    eps = 1e-12 * H
    for k in range(n_st):
        xk, vk, ak = x[k], v[k], a[k]
        ap, dtp = a_prev[k], dt_prev[k]
        dt = H if math.isnan(dt_next[k]) else min(dt_next[k], H)
        r0 = _stave_factor(0.0, k, ptr, idx, fn0, dfn, area, beta, p_ref)
        k0, c0 = stave_coefficients(kk, c, r0)  # beta = 0: kk, c exactly (r0 = 1)
        f0 = m * ak + c0 * vk + k0 * xk
        tau = 0.0
        while H - tau > eps:
            rem = H - tau
            prop = dt
            if dt >= rem or rem - dt < 0.05 * dt:
                dt = rem
            s1 = (tau + dt) / H
            h = 0.5 * dt
            if beta == 0.0:
                k1, c1 = kk, c
                A = m + h * (c + h * kk)
                b = m * vk + h * (f0 - c * vk - 2.0 * kk * xk - kk * h * vk)
                v1 = vk + dt * (f0 - c * vk - kk * xk) / m
            else:
                r1 = _stave_factor(s1, k, ptr, idx, fn0, dfn, area, beta, p_ref)
                k1, c1 = stave_coefficients(kk, c, r1)
                A = m + h * (c1 + h * k1)
                b = m * vk + h * (f0 - c0 * vk - k0 * xk - k1 * xk - k1 * h * vk)
                v1 = vk + dt * (f0 - c0 * vk - k0 * xk) / m
            ok, v1, f1 = _solve_end_velocity(s1, v1, A, b, h, ntol, k, ptr, idx, fn0, dfn, w0, dw, code, coef, inv,
                                             area, stats)
            if ok:
                x1 = xk + h * (vk + v1)
                a1 = (f1 - c1 * v1 - k1 * x1) / m
                err = _local_error(dt, a1, ak, ap, dtp, tol)
                if err <= 1.0 or dt <= min_dt:
                    stats[0] += 1
                    if n_rec > 0:
                        _record(rec, cursor, t_rec0, fs, n_rec, t0 + tau, t0 + tau + dt, k, xk, vk, ak, x1, v1, a1,
                                H, tau, dt, ptr, idx, fn0, dfn, w0, dw, code, coef, inv, area, m, c, kk, beta,
                                p_ref)
                    ap, dtp = ak, dt
                    xk, vk, ak, f0 = x1, v1, a1, f1
                    k0, c0 = k1, c1
                    tau += dt
                    dt *= 2.0 if err < 0.0878 else 0.9 * err ** (-1.0 / 3.0)  # 0.9 * 0.0878^(-1/3) = 2
                    if err <= 1.0:
                        dt = max(dt, prop)  # a shortened last step keeps the proposal
                    continue
                fac = max(0.2, 0.9 * err ** (-1.0 / 3.0))
            else:
                fac = 0.5
            stats[1] += 1
            dt = max(dt * fac, min_dt)
        x[k], v[k], a[k] = xk, vk, ak
        a_prev[k], dt_prev[k], dt_next[k] = ap, dtp, dt


@njit(cache=True)
def update_outputs(fn, w, ptr, idx, x, v, a, mu_seg, m, c, kk, code, coef, inv, area, held, beta, p_ref):
    """Segment friction coefficients and stave accelerations for the inputs ``fn, w`` at the step end
    (stiffness and damping at each stave's pressure there when ``beta != 0``)."""
    n_st = ptr.shape[0] - 1
    for k in range(n_st):
        if held:
            x[k] = v[k] = a[k] = 0.0
        vk = v[k]
        f = 0.0
        for jj in range(ptr[k], ptr[k + 1]):
            i = idx[jj]
            fi = fn[i]
            if fi != 0.0:
                mi = signed_mu(code, coef, sliding_speed(w[i], vk), contact_pressure(fi, area), inv)[0]
                mu_seg[i] = mi
                f += fi * mi
            else:
                mu_seg[i] = 0.0
        if not held:
            if beta == 0.0:
                a[k] = (f - c * vk - kk * x[k]) / m
            else:
                r = _stave_factor(0.0, k, ptr, idx, fn, fn, area, beta, p_ref)
                kr, cr = stave_coefficients(kk, c, r)
                a[k] = (f - cr * vk - kr * x[k]) / m
