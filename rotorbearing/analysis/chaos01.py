"""The Gottwald-Melbourne 0-1 test for chaos (correlation method).

Input is a scalar observable ``phi(j)``, ``j = 1..N``, sampled once per
"return": stroboscopically once per forcing period, or at successive section
crossings / local maxima for an autonomous system.

Oversampling caveat: a continuous signal sampled many times per oscillation
(e.g. a 10 kHz accelerometer record) is locally smooth, so the translation
variables ``p_c, q_c`` follow slow, nearly periodic loops for a long stretch of
``n``; the test then reads K well below 1 for chaotic data unless ``N`` is
enormous. Sample at a time step comparable with the mean period (or
stroboscopically) before calling :func:`zero_one_test` (Gottwald & Melbourne,
"The 0-1 test for chaos: a review", Lect. Notes Phys. 915 (2016) 221).
"""

from __future__ import annotations

import numpy as np

from rotorbearing._validation import ParameterError, check_array, check_int, check_real

__all__ = ["zero_one_test", "zero_one_k_values", "DEFAULT_SEED"]

#: Default seed of the generator that draws the frequencies ``c``.
DEFAULT_SEED = 20090101


def zero_one_k_values(phi, n_c=100, c_range=(np.pi / 5.0, 4.0 * np.pi / 5.0), n_cut=None, seed=DEFAULT_SEED,
                      rtol_constant=1e-10):
    """``K_c`` for ``n_c`` random frequencies ``c`` (see :func:`zero_one_test`).

    Returns
    -------
    c : ndarray, shape (n_c,)
        The frequencies [rad per sample].
    k_c : ndarray, shape (n_c,)
        Correlation coefficient of ``D_c(n)`` with ``n`` for each ``c``, in
        [-1, 1] (clipped to [0, 1] by :func:`zero_one_test`).
    """
    phi = check_array("phi", phi, min_len=20)
    n_c = check_int("n_c", n_c, lo=1)
    c_lo = check_real("c_range[0]", c_range[0], lo=0.0, lo_open=True)
    c_hi = check_real("c_range[1]", c_range[1], lo=c_lo, hi=np.pi, hi_open=True)
    N = phi.size
    n_cut = N // 10 if n_cut is None else check_int("n_cut", n_cut, lo=3, hi=N // 2)
    if n_cut < 3:
        raise ParameterError(f"phi has {N} samples; the 0-1 test needs at least 30 (n_cut = N/10 >= 3)")
    rng = np.random.default_rng(seed)
    c = rng.uniform(c_lo, c_hi, n_c)
    scale = float(np.max(np.abs(phi)))
    if np.ptp(phi) <= rtol_constant * max(scale, 1e-300):
        # a constant sequence is a fixed point: regular, K = 0
        return c, np.zeros(n_c)
    j = np.arange(1, N + 1)
    # translation variables p_c(n), q_c(n), n = 1..N   (eq. 2 of Gottwald & Melbourne 2009)
    ang = np.outer(c, j)
    p = np.cumsum(phi[None, :] * np.cos(ang), axis=1)
    q = np.cumsum(phi[None, :] * np.sin(ang), axis=1)
    ns = np.arange(1, n_cut + 1)
    # mean square displacement M_c(n) = <(p(j+n)-p(j))^2 + (q(j+n)-q(j))^2>_j over j = 1..N-n,
    # with the cross term from an FFT autocorrelation: O(N log N) per c for all n at once
    nfft = 1 << int(np.ceil(np.log2(2 * N)))
    M = np.empty((n_c, n_cut))
    for z in (p, q):
        z2 = z**2
        cs = np.concatenate((np.zeros((n_c, 1)), np.cumsum(z2, axis=1)), axis=1)
        spec = np.fft.rfft(z, nfft, axis=1)
        acf = np.fft.irfft(np.abs(spec) ** 2, nfft, axis=1)[:, 1 : n_cut + 1]
        # sum_{j=0}^{N-n-1} z[j+n]^2 + z[j]^2 - 2 z[j+n] z[j]
        head = cs[:, N - ns]  # sum of z[j]^2, j < N-n
        tail = cs[:, N][:, None] - cs[:, ns]  # sum of z[j]^2, j >= n
        part = (head + tail - 2.0 * acf) / (N - ns)[None, :]
        M = part if z is p else M + part
    mean_phi = phi.mean()
    v_osc = mean_phi**2 * (1.0 - np.cos(np.outer(c, ns))) / (1.0 - np.cos(c))[:, None]
    D = M - v_osc  # modified mean square displacement (eq. 5)
    xi = ns - ns.mean()
    Dc = D - D.mean(axis=1, keepdims=True)
    den = np.sqrt(np.sum(xi**2) * np.sum(Dc**2, axis=1))
    k_c = np.where(den > 0.0, (Dc @ xi) / np.where(den > 0.0, den, 1.0), 0.0)
    return c, k_c


def zero_one_test(phi, n_c=100, c_range=(np.pi / 5.0, 4.0 * np.pi / 5.0), n_cut=None, seed=DEFAULT_SEED,
                  rtol_constant=1e-10):
    """Gottwald-Melbourne 0-1 test: K ~ 0 for regular, K ~ 1 for chaotic dynamics.

    Parameters
    ----------
    phi : array_like, shape (N,)
        Scalar observable, one sample per return (N >= 30; 500-5000 is typical).
        See the module docstring for the oversampling caveat.
    n_c : int
        Number of random frequencies ``c``.
    c_range : (float, float)
        Interval of ``c`` [rad/sample]; ``(pi/5, 4 pi/5)`` avoids the resonances
        at 0 and pi.
    n_cut : int or None
        Largest lag ``n`` of the mean square displacement; default ``N / 10``.
    seed : int
        Seed of ``numpy.random.default_rng`` drawing ``c`` (fixed default, so
        that the result is reproducible).
    rtol_constant : float
        A sequence with ``ptp(phi) <= rtol_constant * max|phi|`` is taken as
        constant (a fixed point of the map) and gives K = 0.

    Returns
    -------
    float
        ``K = median_c K_c`` clipped to [0, 1].

    Notes
    -----
    ``p_c(n) = sum_{j<=n} phi(j) cos(j c)``, ``q_c(n) = sum_{j<=n} phi(j) sin(j c)``;
    ``M_c(n) = <[p_c(j+n) - p_c(j)]^2 + [q_c(j+n) - q_c(j)]^2>_j``;
    ``D_c(n) = M_c(n) - (E phi)^2 (1 - cos n c) / (1 - cos c)``;
    ``K_c = corr(n, D_c(n))`` for ``n = 1..n_cut``; the median over ``c``
    discards the few ``c`` that resonate with a periodic ``phi``
    (Gottwald & Melbourne, SIAM J. Appl. Dyn. Syst. 8 (2009) 129, section 3).

    Examples
    --------
    >>> x = np.empty(2000); x[0] = 0.3
    >>> for i in range(1, x.size): x[i] = 4.0 * x[i - 1] * (1.0 - x[i - 1])
    >>> zero_one_test(x) > 0.9
    True
    """
    _, k_c = zero_one_k_values(phi, n_c=n_c, c_range=c_range, n_cut=n_cut, seed=seed, rtol_constant=rtol_constant)
    return float(np.clip(np.median(k_c), 0.0, 1.0))
