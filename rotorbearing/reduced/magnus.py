"""Monodromy matrices of damping-modulated oscillators by the fourth-order Magnus method.

The one implementation of the batched monodromy of ``m x'' + [c + qa sin(w t)] x' + k x = 0``
over one period ``T = 2 pi / w`` (the homogeneous part of the reduced model with a sine
normal force, paper eq 10); :func:`rotorbearing.reduced.floquet.monodromy_batch` and the
regime map (:mod:`rotorbearing.reduced.regime_map`) use it. The equation is integrated in
the normalised time ``tau = w t`` so that all points share one step grid, with two
Gauss-Legendre nodes per step, ``Omega = h/2 (A1 + A2) + sqrt(3)/12 h^2 [A2, A1]`` (Blanes,
Casas, Oteo & Ros, Physics Reports 470 (2009) 151-238).
"""

from __future__ import annotations

import math

import numpy as np

from rotorbearing._validation import ParameterError, check_int, check_real

__all__ = ["BATCH_ETA", "batch_steps_required", "monodromy_batch"]

_ELEMENT_BUDGET = 1 << 14   # elements per (steps x points) block: 128 kB per array (cache-resident)

#: Default Magnus step bound ``eta`` on ``h_tau * max(1, rate / w)``: measured relative
#: error of the largest multiplier about 4e-3 * eta**4 (about 3e-9 at eta = 0.03).
BATCH_ETA = 0.03


def batch_steps_required(q_s_times_a, omega_rad_s, c=0.0, k=1.0, m=1.0, eta=BATCH_ETA):
    """Steps per period each point needs in :func:`monodromy_batch` (array of int).

    ``n = ceil(2 pi max(1, rate / w) / eta)`` with
    ``rate = max(sqrt(k/m), (|c| + |q_s K_b A|) / m)`` [1/s]: the step in real time,
    ``2 pi / (w n)``, is at most ``eta / rate`` and the step in ``tau`` at most ``eta``.
    """
    qa = np.abs(np.asarray(q_s_times_a, dtype=float))
    w = np.asarray(omega_rad_s, dtype=float)
    rate = np.maximum(math.sqrt(k / m), (abs(c) + qa) / m)
    return np.ceil(2.0 * math.pi * np.maximum(1.0, rate / w) / eta).astype(np.int64)


def _taylor_terms(delta_max):
    """Terms j = 0..J-1 of cosh(sqrt d) = sum d^j/(2j)! so the first neglected one is < 2^-60."""
    j, term = 1, delta_max
    while term / math.factorial(2 * j) > 2.0 ** -60:
        j += 1
        term *= delta_max
        if j > 40:
            raise ParameterError(f"Magnus step too large (|delta| = {delta_max:g}); lower eta")
    return j


def _chunk_product(qm, u, a, cm, n, span):
    """Product of the ``n`` Magnus-4 step matrices over tau in [0, span] for 1-D point arrays.

    Returns the four entries and the log of the scalar factor ``exp(sum tr(Omega)/2)``.
    """
    h = span / n
    g = math.sqrt(3.0) / 6.0
    tau = np.arange(n) * h
    s1 = np.sin(tau + (0.5 - g) * h)[:, None]
    s2 = np.sin(tau + (0.5 + g) * h)[:, None]
    ds, ss = s1 - s2, s1 + s2
    f = math.sqrt(3.0) / 12.0 * h * h
    beta1 = -qm * u                      # b_i = -(cm + qm sin) u = beta0 + beta1 sin
    beta0 = -cm * u
    o01 = (u * h)[None, :] + (f * u * beta1)[None, :] * ds      # (n, P)
    o10 = (a * h)[None, :] - (f * a * beta1)[None, :] * ds
    n00 = (-0.5 * h * beta0)[None, :] - (0.25 * h * beta1)[None, :] * ss
    delta = n00 * n00 + o01 * o10
    jt = _taylor_terms(float(np.max(np.abs(delta))) if delta.size else 0.0)
    # C = sum d^j/(2j)!, S = sum d^j/(2j+1)!  (Horner)
    C = np.full_like(delta, 1.0 / math.factorial(2 * jt - 2))
    S = np.full_like(delta, 1.0 / math.factorial(2 * jt - 1))
    for j in range(jt - 2, -1, -1):
        C *= delta
        C += 1.0 / math.factorial(2 * j)
        S *= delta
        S += 1.0 / math.factorial(2 * j + 1)
    e00 = C + S * n00
    e11 = C - S * n00
    e01 = S * o01
    e10 = S * o10
    # tree product Phi = E_{n-1} ... E_1 E_0
    while e00.shape[0] > 1:
        m = e00.shape[0]
        odd = m % 2
        a00, a01, a10, a11 = e00[0:m - odd:2], e01[0:m - odd:2], e10[0:m - odd:2], e11[0:m - odd:2]
        b00, b01, b10, b11 = e00[1::2], e01[1::2], e10[1::2], e11[1::2]
        p00 = b00 * a00 + b01 * a10
        p01 = b00 * a01 + b01 * a11
        p10 = b10 * a00 + b11 * a10
        p11 = b10 * a01 + b11 * a11
        if odd:
            p00, p01, p10, p11 = (np.concatenate([p, e[-1:]]) for p, e in
                                  ((p00, e00), (p01, e01), (p10, e10), (p11, e11)))
        e00, e01, e10, e11 = p00, p01, p10, p11
    # sum over steps of tr(Omega)/2 = -sum n00
    log_scale = 0.5 * h * beta0 * n + 0.25 * h * beta1 * float(np.sum(ss))
    return e00[0], e01[0], e10[0], e11[0], log_scale


def monodromy_batch(q_s_times_a, omega_rad_s, c=0.0, k=1.0, m=1.0, n_steps=None, *, eta=BATCH_ETA,
                    max_steps=2_000_000):
    """Monodromy matrices ``Phi(2 pi / w, 0)`` of ``m x'' + [c + qa sin(w t)] x' + k x = 0``, many at once.

    The paper's eq (10) is ``qa = q_s * A`` (``K_b = 1``), ``c = 0``, ``k = m = 1``. A sine
    normal force with mean ``N0`` is covered by passing ``c + q_s N0`` as ``c``.

    Parameters
    ----------
    q_s_times_a : array_like
        ``qa = q_s K_b A`` [N s/m], broadcast with ``omega_rad_s``.
    omega_rad_s : array_like
        ``w`` [rad/s], > 0.
    c, k, m : float
        Mean damping [N s/m] (any sign), stiffness [N/m] (>= 0), mass [kg] (> 0).
    n_steps : int or None
        Steps per period for every point; None: per point from :func:`batch_steps_required`.
    eta : float
        Step bound of the automatic choice, in (0, 0.5].
    max_steps : int
        Refuse (ParameterError) points that need more steps per period.

    Returns
    -------
    ndarray, shape broadcast_shape + (2, 2)

    Notes
    -----
    ``tr Omega`` is the two-point Gauss rule of ``tr J``, exact over a full period of a
    sine, so ``det Phi = exp(-c T / m)`` to round-off (``det = 1`` for the paper's case).
    Measured against DOP853 at rtol 1e-12 (tests/test_reduced_floquet.py) the relative
    error of the largest multiplier is below 1e-8 at the default ``eta``. Organised for
    large grids (each point measured in benchmarks/bench_regime_map.py):

    * **No transcendental function per step.** ``exp(Omega) = e^{tr/2} (C I + S N)`` with
      ``N`` the traceless part, ``delta = -det N``, ``C = cosh sqrt(delta)`` and
      ``S = sinh sqrt(delta) / sqrt(delta)``; since ``|delta| = O(eta^2)`` both are summed
      as short Taylor series in ``delta`` (Horner, first neglected term < 2^-60), and the
      scalar factors ``e^{tr/2}`` commute and are multiplied once per point at the end.
    * **Half a period when c = 0.** ``J(-tau) = -R J(tau) R`` with ``R = diag(1, -1)``
      (the system is reversible), so ``Phi(-tau) = R Phi(tau) R`` and with
      ``P = Phi(pi, 0)``: ``Phi(2 pi, 0) = Phi(0, -pi) P = R P^{-1} R P``, i.e.
      ``[[ps + qr, 2qs], [2pr, ps + qr]] / det P``; ``det Phi = 1`` exactly.
    * **All steps at once.** Points are grouped by step count in buckets of ratio
      ``2^(1/8)`` (at most 9 % extra steps, against up to 100 % with power-of-two
      groups); the step matrices of a block of points are built for every step in a
      few array operations and multiplied by a pairwise (tree) product, so the number of
      numpy calls grows like ``log2(n)`` rather than ``n``.
    """
    qa, w, c, k, m, eta = _checked_inputs(q_s_times_a, omega_rad_s, c, k, m, eta)
    shape = qa.shape
    qa, w = qa.ravel(), w.ravel()
    out = np.empty((qa.size, 2, 2))
    if qa.size == 0:
        return out.reshape(shape + (2, 2))
    if n_steps is not None:
        need = np.full(qa.size, check_int("n_steps", n_steps, lo=1, hi=max_steps), dtype=np.int64)
    else:
        need = batch_steps_required(qa, w, c, k, m, eta)
    if need.max() > max_steps:
        i = int(need.argmax())
        raise ParameterError(f"point q_s*A = {qa[i]:g}, w = {w[i]:g} rad/s needs {need[i]} steps > {max_steps}")
    half = c == 0.0
    span = math.pi if half else 2.0 * math.pi
    if half:
        need = np.ceil(need / 2.0).astype(np.int64)
    bucket = np.ceil(8.0 * np.log2(need) - 1e-9).astype(np.int64)
    order = np.argsort(bucket, kind="stable")
    bounds = np.flatnonzero(np.diff(bucket[order])) + 1
    for idx in np.split(order, bounds):
        n = int(need[idx].max())
        per = max(1, _ELEMENT_BUDGET // n)
        for start in range(0, idx.size, per):
            sel = idx[start:start + per]
            u = 1.0 / w[sel]
            p, q, r, s, log_scale = _chunk_product(qa[sel] / m, u, -(k / m) * u, c / m, n, span)
            _store(out, sel, p, q, r, s, log_scale, half)
    return out.reshape(shape + (2, 2))


def _checked_inputs(q_s_times_a, omega_rad_s, c, k, m, eta):
    """The broadcast point arrays and the checked scalars of :func:`monodromy_batch`."""
    qa, w = np.broadcast_arrays(np.asarray(q_s_times_a, dtype=float), np.asarray(omega_rad_s, dtype=float))
    if not (np.all(np.isfinite(qa)) and np.all(np.isfinite(w))):
        raise ParameterError("q_s_times_a and omega_rad_s must be finite")
    if w.size and np.any(w <= 0):
        raise ParameterError(f"omega_rad_s must be > 0, got min {w.min():g}")
    c = check_real("c", c)
    k = check_real("k", k, lo=0.0)
    m = check_real("m", m, lo=0.0, lo_open=True)
    eta = check_real("eta", eta, lo=0.0, hi=0.5, lo_open=True)
    return qa, w, c, k, m, eta


def _store(out, sel, p, q, r, s, log_scale, half):
    """Write the monodromy of the points ``sel`` from their product ``[[p, q], [r, s]]``.

    ``half``: the product covers half a period, ``Phi = R P^-1 R P``; else the whole period
    with the scalar factor ``exp(log_scale)``.
    """
    if half:
        det_p = p * s - q * r
        diag = (p * s + q * r) / det_p
        out[sel, 0, 0], out[sel, 1, 1] = diag, diag
        out[sel, 0, 1] = 2.0 * q * s / det_p
        out[sel, 1, 0] = 2.0 * p * r / det_p
    else:
        scale = np.exp(log_scale)
        out[sel, 0, 0], out[sel, 0, 1] = scale * p, scale * q
        out[sel, 1, 0], out[sel, 1, 1] = scale * r, scale * s
