"""Regime map of the reduced model over the modulation amplitude A and frequency w (pure).

The reduced model with the linearised friction and ``N = K_b (N0 + A sin(w t))``
(paper eq 10 for ``N0 = 0``, ``c = 0``, ``m = k = K_b = 1``) is the linear periodic system::

    m x'' + [c + q_s K_b N0 + q_s K_b A sin(w t)] x' + k x = N(t) (C0 + q_s v).

Its homogeneous part is a damping-modulated oscillator. The modulation has zero mean,
so the mean damping is ``c_mean = c + q_s K_b N0`` and, by Liouville's formula, the
product of the two Floquet multipliers is ``exp(-c_mean T / m)``. Instability of the
zero-mean case comes only from parametric resonance, in tongues around
``w = 2 w_n / j`` (``w_n = sqrt(k/m)``, ``j = 1, 2, ...``) whose width grows like
``eps^j`` with ``eps = |q_s| K_b A / m``; the first tongue is ``|w - 2 w_n| < eps/2`` to
first order in ``eps`` (averaging). With the paper's ``q_s = -7.2e-4`` s/m the tongues
are invisible unless ``eps`` is O(1), i.e. ``A`` of order 1000: the map therefore runs
over ``A`` in ``[0, A_max]`` with ``A_max = 2500`` by default (``|q_s| A`` up to 1.8) and
reports ``q_s K_b A`` alongside.

:func:`rotorbearing.reduced.magnus.monodromy_batch` (the batched fourth-order Magnus
integrator) gives the monodromies; :func:`classify_multipliers`
and :func:`tongue_index` turn multipliers into regimes and tongues;
:func:`compute_regime_map` does the whole grid.

Regime rules (``tol`` = :attr:`RegimeMapParams.tol`, multipliers ``mu``, ``|mu_1| >= |mu_2|``); the
integer code of a regime is its index in the shared :data:`REGIMES` tuple
(:data:`rotorbearing.analysis.classify.REGIMES`: 0 decaying, 1 periodic, 2 quasi-periodic, 4 divergent;
3, chaotic, does not occur in a linear system), and a saved map carries that list (``regime_names``):

- **decaying** -- ``|mu_1| < 1 - tol`` and the forcing is constant (``A = 0``) or zero
  (``C0 + q_s v = 0``): the motion dies out onto the static equilibrium;
- **periodic** -- ``|mu_1| < 1 - tol`` with a periodic forcing: the forced T-periodic
  orbit attracts every solution; also ``| |mu_1| - 1 | <= tol`` with a rotation number
  within ``rotation_tol`` of ``p/q``, ``q <= max_denominator`` (the free motion is
  qT-periodic; ``period`` = q);
- **quasi-periodic** -- ``| |mu_1| - 1 | <= tol`` otherwise: multipliers on the unit
  circle with an irrational rotation number, the free oscillation neither grows nor
  decays and is incommensurate with the forcing;
- **divergent** -- ``|mu_1| > 1 + tol``.

The rotation number is ``rho = |arg mu_1| / (2 pi)`` in ``[0, 1/2]`` (the multiplier gives
it modulo 1 and up to sign).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from rotorbearing._validation import ParameterError, check_int, check_real
from rotorbearing.analysis.classify import REGIMES
from rotorbearing.reduced.floquet import multipliers_from_monodromy
from rotorbearing.reduced.magnus import monodromy_batch
from rotorbearing.reduced.params import PAPER_PARAMETERS, ReducedParams

__all__ = [
    "REGIMES",
    "MAP_REGIMES",
    "RegimeMapParams",
    "RegimeMap",
    "multipliers_2x2",
    "multiplier_error",
    "classify_multipliers",
    "tongue_index",
    "compute_regime_map",
]

#: The regimes the Floquet rules give (a linear system is never chaotic); a map's integer codes are
#: indices into the shared :data:`REGIMES` (:data:`rotorbearing.analysis.classify.REGIMES`), and a
#: saved map carries that list.
MAP_REGIMES = ("decaying", "periodic", "quasi-periodic", "divergent")
assert set(MAP_REGIMES) <= set(REGIMES)

#: Default Magnus step bound of the map: measured largest-multiplier error about 4e-7 on the
#: default grid (benchmarks/bench_regime_map.py), inside the 1e-6 accuracy target.
MAP_ETA = 0.07


# --------------------------------------------------------------------------
# Parameters
# --------------------------------------------------------------------------


#: The fields of :class:`~rotorbearing.reduced.params.ReducedParams` a map reads (the grid replaces ``A`` and
#: ``w``; the initial state, the end time and ``unilateral`` do not enter the monodromy), in the order the
#: saved summaries list them.
MODEL_FIELDS = ("q_s", "k_b", "n0", "damping_n_s_m", "mass_kg", "stiffness_n_m", "c0", "speed_m_s")


@dataclass(frozen=True)
class RegimeMapParams:
    """Grid and model of the A-w regime map.

    Parameters
    ----------
    model : ReducedParams
        The reduced model (default :data:`~rotorbearing.reduced.params.PAPER_PARAMETERS`, the paper's
        set): ``q_s`` [s/m], ``K_b`` [N/m], ``N0`` [m] of ``N = K_b (N0 + A sin(w t))`` (0: the paper's
        eq 10; 1 is its ``y_j = 1`` baseline, a mean negative damping ``q_s K_b N0``), ``c``, ``m``, ``k``
        (the map needs ``k > 0``), and ``C0``, ``v``, which only decide whether the forcing
        ``N (C0 + q_s v)`` vanishes (regime "decaying"). Its ``amplitude``, ``omega_rad_s``, ``x0``,
        ``t_end_s`` and ``unilateral`` are not used: the grid gives ``A`` and ``w``.
    a_max : float
        Largest amplitude ``A`` [m] of ``y_j = A sin(w t)`` (> 0; default 2500, so that
        ``|q_s| K_b A`` reaches 1.8 with the paper's ``q_s``). The grid starts at 0.
    n_a : int
        Number of amplitudes (>= 2; default 200).
    omega_min_rad_s, omega_max_rad_s : float
        Frequency range [rad/s] (0 < min < max; default 0.25 to 4, which holds the first
        four tongues at ``w = 2, 1, 2/3, 1/2`` for ``w_n = 1``).
    n_omega : int
        Number of frequencies (>= 2; default 200).
    tol : float
        Unit-circle tolerance on ``|mu|`` (default 1e-6, above the integration error).
    rotation_tol : float
        Distance of the rotation number to ``p/q`` that counts as rational (default 1e-6).
    max_denominator : int
        Largest ``q`` of a rational rotation number (default 12).
    eta : float
        Step bound of the Magnus integrator (see :func:`rotorbearing.reduced.magnus.monodromy_batch`).

    Examples
    --------
    >>> from dataclasses import replace
    >>> p = RegimeMapParams(model=replace(PAPER_PARAMETERS, n0=1.0), n_a=10, n_omega=10)
    >>> p.model.c_mean == p.model.q_s   # c + q_s K_b N0 with c = 0, K_b = N0 = 1
    True
    """

    model: ReducedParams = PAPER_PARAMETERS
    a_max: float = 2500.0
    n_a: int = 200
    omega_min_rad_s: float = 0.25
    omega_max_rad_s: float = 4.0
    n_omega: int = 200
    tol: float = 1e-6
    rotation_tol: float = 1e-6
    max_denominator: int = 12
    eta: float = MAP_ETA

    def __post_init__(self):
        s = object.__setattr__
        if not isinstance(self.model, ReducedParams):
            raise ParameterError(f"model must be a ReducedParams, got {type(self.model).__name__}")
        if self.model.stiffness_n_m == 0.0:  # the map's frequency axis is read against w_n = sqrt(k/m)
            raise ParameterError("stiffness_n_m = 0 has no natural frequency: the regime map needs k > 0")
        s(self, "a_max", check_real("a_max", self.a_max, lo=0.0, lo_open=True))
        s(self, "n_a", check_int("n_a", self.n_a, lo=2, hi=20000))
        s(self, "omega_min_rad_s", check_real("omega_min_rad_s", self.omega_min_rad_s, lo=0.0, lo_open=True))
        s(self, "omega_max_rad_s", check_real("omega_max_rad_s", self.omega_max_rad_s,
                                              lo=self.omega_min_rad_s, lo_open=True))
        s(self, "n_omega", check_int("n_omega", self.n_omega, lo=2, hi=20000))
        s(self, "tol", check_real("tol", self.tol, lo=0.0, hi=0.1))
        s(self, "rotation_tol", check_real("rotation_tol", self.rotation_tol, lo=0.0, hi=0.1))
        s(self, "max_denominator", check_int("max_denominator", self.max_denominator, lo=1, hi=1000))
        s(self, "eta", check_real("eta", self.eta, lo=0.0, hi=0.5, lo_open=True))

    def flat(self) -> dict:
        """The map's model fields (:data:`MODEL_FIELDS`) and grid settings as one plain dict (saved summaries)."""
        grid = {f: getattr(self, f) for f in self.__dataclass_fields__ if f != "model"}
        model = {f: getattr(self.model, f) for f in MODEL_FIELDS}
        keys = ("a_max", "n_a", "omega_min_rad_s", "omega_max_rad_s", "n_omega")
        return {**{k: grid.pop(k) for k in keys}, **model, **grid}

    def amplitudes(self) -> np.ndarray:
        """Grid of ``A`` [m], shape (n_a,)."""
        return np.linspace(0.0, self.a_max, self.n_a)

    def omegas(self) -> np.ndarray:
        """Grid of ``w`` [rad/s], shape (n_omega,)."""
        return np.linspace(self.omega_min_rad_s, self.omega_max_rad_s, self.n_omega)


# --------------------------------------------------------------------------
# Multipliers, regimes, tongues
# --------------------------------------------------------------------------


def multipliers_2x2(phi):
    """Eigenvalues of stacked 2x2 matrices, largest modulus first, and whether they are real.

    Returns
    -------
    mu : ndarray, complex, shape (..., 2)
    real : ndarray of bool, shape (...)
        ``(tr/2)^2 >= det``: a real pair (parametric-resonance type).
    """
    phi = np.asarray(phi, dtype=float)
    tr = phi[..., 0, 0] + phi[..., 1, 1]
    det = phi[..., 0, 0] * phi[..., 1, 1] - phi[..., 0, 1] * phi[..., 1, 0]
    return multipliers_from_monodromy(phi), (0.25 * tr * tr >= det)


def multiplier_error(mu, mu_ref):
    """Error of a multiplier pair against a reference pair, relative to ``max(1, |mu_ref_1|)``.

    ``min`` over the two pairings of ``max_i |mu_i - mu_ref_j|`` (a complex pair may come out
    in either order), so both the modulus and the rotation (argument) count.
    """
    mu = np.asarray(mu, dtype=complex)
    ref = np.asarray(mu_ref, dtype=complex)
    straight = np.maximum(np.abs(mu[..., 0] - ref[..., 0]), np.abs(mu[..., 1] - ref[..., 1]))
    swapped = np.maximum(np.abs(mu[..., 0] - ref[..., 1]), np.abs(mu[..., 1] - ref[..., 0]))
    return np.minimum(straight, swapped) / np.maximum(1.0, np.abs(ref[..., 0]))


def _rational_period(rho, rotation_tol, max_denominator):
    """Smallest q <= max_denominator with |rho - p/q| <= rotation_tol (0 when none)."""
    period = np.zeros(np.shape(rho), dtype=np.int64)
    for q in range(1, max_denominator + 1):
        hit = (period == 0) & (np.abs(rho * q - np.round(rho * q)) <= rotation_tol * q)
        period[hit] = q
    return period


def classify_multipliers(mu, forced, *, tol=1e-6, rotation_tol=1e-6, max_denominator=12):
    """Regime code (index into :data:`REGIMES`) and period for each multiplier pair.

    Parameters
    ----------
    mu : array_like, complex, shape (..., 2)
        Multipliers, largest modulus first.
    forced : array_like of bool, broadcast to ``mu.shape[:-1]``
        Whether the forcing is periodic (not constant or zero).
    tol, rotation_tol, max_denominator
        See :class:`RegimeMapParams` and the module docstring for the rules.

    Returns
    -------
    code : ndarray of int8
    period : ndarray of int
        Period in forcing periods for "periodic" (1 for an attracting forced orbit, q for
        a rational rotation on the unit circle), 0 otherwise.
    rotation_number : ndarray
        ``|arg mu_1| / (2 pi)`` in [0, 1/2].
    """
    mu = np.asarray(mu, dtype=complex)
    mod = np.abs(mu[..., 0])
    rho = np.abs(np.angle(mu[..., 0])) / (2.0 * math.pi)
    forced = np.broadcast_to(np.asarray(forced, dtype=bool), mod.shape)
    code = np.full(mod.shape, REGIMES.index("quasi-periodic"), dtype=np.int8)
    period = np.zeros(mod.shape, dtype=np.int64)
    inside = mod < 1.0 - tol
    code[inside & ~forced] = REGIMES.index("decaying")
    code[inside & forced] = REGIMES.index("periodic")
    period[inside & forced] = 1
    on_circle = ~inside & (mod <= 1.0 + tol)
    q = _rational_period(rho, rotation_tol, max_denominator)
    rational = on_circle & (q > 0)
    code[rational] = REGIMES.index("periodic")
    period[rational] = q[rational]
    code[mod > 1.0 + tol] = REGIMES.index("divergent")
    return code, period, rho


def tongue_index(mu, real, omega_rad_s, natural_frequency_rad_s=1.0, *, tol=1e-6):
    """Parametric-resonance tongue of each unstable point (0 = not in a tongue).

    A point is in a tongue when ``|mu_1| > 1 + tol`` and the multipliers are real. Tongue
    ``j`` is centred at ``w = 2 w_n / j``; its multipliers are negative for odd ``j``
    (period-2 response) and positive for even ``j``. The index is the integer of the
    multiplier's parity nearest to ``2 w_n / w``.
    """
    mu = np.asarray(mu, dtype=complex)
    w = np.broadcast_to(np.asarray(omega_rad_s, dtype=float), mu.shape[:-1])
    x = 2.0 * natural_frequency_rad_s / w
    neg = mu[..., 0].real < 0
    odd = 2 * np.floor((x - 1.0) / 2.0 + 0.5) + 1          # nearest odd integer
    even = np.maximum(2 * np.floor(x / 2.0 + 0.5), 2)        # nearest even integer >= 2
    j = np.where(neg, np.maximum(odd, 1), even).astype(np.int64)
    unstable = (np.abs(mu[..., 0]) > 1.0 + tol) & np.asarray(real, dtype=bool)
    return np.where(unstable, j, 0)


# --------------------------------------------------------------------------
# The map
# --------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class RegimeMap:
    """Floquet regime map on an ``A x w`` grid (arrays indexed ``[i_a, i_w]``).

    Attributes
    ----------
    params : RegimeMapParams
    amplitude : ndarray (n_a,)
        ``A`` [m].
    omega_rad_s : ndarray (n_omega,)
        ``w`` [rad/s].
    q_s_times_a : ndarray (n_a,)
        ``q_s K_b A`` [N s/m], the modulation amplitude of the damping coefficient.
    multipliers : ndarray complex (n_a, n_omega, 2)
    largest_modulus, rotation_number : ndarray (n_a, n_omega)
    stable : ndarray bool
        ``max |mu| <= 1 + tol``.
    regime : ndarray int8
        Index into :data:`REGIMES`.
    period : ndarray int
        Period (forcing periods) of "periodic" points, else 0.
    tongue : ndarray int
        Tongue index (0 = none), see :func:`tongue_index`.
    real_multipliers : ndarray bool
    """

    params: RegimeMapParams
    amplitude: np.ndarray
    omega_rad_s: np.ndarray
    q_s_times_a: np.ndarray
    multipliers: np.ndarray
    largest_modulus: np.ndarray
    rotation_number: np.ndarray
    stable: np.ndarray
    regime: np.ndarray
    period: np.ndarray
    tongue: np.ndarray
    real_multipliers: np.ndarray
    info: dict = field(default_factory=dict)

    def arrays(self) -> dict:
        """Arrays for ``save_npz`` (complex multipliers split into real and imaginary parts)."""
        return {
            "amplitude_m": self.amplitude,
            "omega_rad_s": self.omega_rad_s,
            "q_s_times_a_n_s_m": self.q_s_times_a,
            "multipliers_real": self.multipliers.real,
            "multipliers_imag": self.multipliers.imag,
            "largest_modulus": self.largest_modulus,
            "rotation_number": self.rotation_number,
            "stable": self.stable,
            "regime": self.regime,
            "regime_names": np.array(REGIMES),
            "period": self.period,
            "tongue": self.tongue,
            "real_multipliers": self.real_multipliers,
        }

    def tongue_edges(self, j=1, i_a=None):
        """Frequencies [rad/s] of the first and last grid point of tongue ``j`` in row ``i_a``.

        Returns ``(nan, nan)`` if the row has no point of that tongue. Default row: the last
        (largest A).
        """
        i_a = self.amplitude.size - 1 if i_a is None else i_a
        hit = np.flatnonzero(self.tongue[i_a] == j)
        if hit.size == 0:
            return (float("nan"), float("nan"))
        return (float(self.omega_rad_s[hit[0]]), float(self.omega_rad_s[hit[-1]]))

    def summary(self) -> dict:
        """Plain-data summary: grid, model, regime fractions, tongue areas and edges."""
        g, p = self.params, self.params.model
        n = self.regime.size
        fractions = {name: float(np.count_nonzero(self.regime == REGIMES.index(name))) / n for name in MAP_REGIMES}
        tongues = {}
        for j in sorted(int(t) for t in np.unique(self.tongue) if t > 0):
            lo, hi = self.tongue_edges(j)
            tongues[str(j)] = {
                "centre_rad_s": 2.0 * p.natural_frequency_rad_s / j,
                "area_fraction": float(np.count_nonzero(self.tongue == j)) / n,
                "edges_at_a_max_rad_s": [lo, hi],
                "max_modulus": float(np.max(np.where(self.tongue == j, self.largest_modulus, 0.0))),
            }
        # first tongue against first-order averaging |w - 2 w_n| < eps / 2, at eps ~ 0.2 w_n
        eps = np.abs(self.q_s_times_a) / p.mass_kg
        i_small = int(np.argmin(np.abs(eps - 0.2 * p.natural_frequency_rad_s)))
        lo, hi = self.tongue_edges(1, i_small)
        dw = float(self.omega_rad_s[1] - self.omega_rad_s[0])
        return {
            "equation": "m x'' + [c + q_s K_b N0 + q_s K_b A sin(w t)] x' + k x = K_b (N0 + A sin(w t)) (C0 + q_s v)",
            "params": self.params.flat(),
            "c_mean_n_s_m": p.c_mean,
            "grid": {"n_a": g.n_a, "n_omega": g.n_omega, "a_range_m": [0.0, g.a_max],
                     "omega_range_rad_s": [g.omega_min_rad_s, g.omega_max_rad_s],
                     "q_s_times_a_range_n_s_m": [float(self.q_s_times_a[0]), float(self.q_s_times_a[-1])]},
            "regimes": list(REGIMES),
            "regime_fractions": fractions,
            "stable_fraction": float(np.count_nonzero(self.stable)) / n,
            "largest_modulus_max": float(self.largest_modulus.max()),
            "tongues": tongues,
            "first_tongue_check": {
                "eps": float(eps[i_small]),
                "amplitude_m": float(self.amplitude[i_small]),
                "edges_rad_s": [lo, hi],
                "averaging_edges_rad_s": [2.0 * p.natural_frequency_rad_s - eps[i_small] / 2.0,
                                          2.0 * p.natural_frequency_rad_s + eps[i_small] / 2.0],
                "grid_spacing_rad_s": dw,
            },
            **self.info,
        }


def compute_regime_map(params=None) -> RegimeMap:
    """Floquet multipliers, stability, regimes and tongues on the A-w grid.

    Parameters
    ----------
    params : RegimeMapParams or None

    Returns
    -------
    RegimeMap
        Monodromies from :func:`rotorbearing.reduced.magnus.monodromy_batch` (``info["method"]``
        keeps the name ``"grid"`` the saved maps use for it).
    """
    p = RegimeMapParams() if params is None else params
    if not isinstance(p, RegimeMapParams):
        raise ParameterError(f"params must be a RegimeMapParams, got {type(p).__name__}")
    m = p.model
    a = p.amplitudes()
    w = p.omegas()
    qa = m.q_s * m.k_b * a
    phi = monodromy_batch(qa[:, None], w[None, :], m.c_mean, m.stiffness_n_m, m.mass_kg, eta=p.eta)
    mu, real = multipliers_2x2(phi)
    forcing_amp = float(m.friction_model().mu_relative(m.speed_m_s))  # C0 + q_s v
    forced = (a[:, None] != 0.0) & (forcing_amp != 0.0) & np.ones((1, w.size), dtype=bool)
    code, period, rho = classify_multipliers(mu, forced, tol=p.tol, rotation_tol=p.rotation_tol,
                                             max_denominator=p.max_denominator)
    mod = np.abs(mu[..., 0])
    tongue = tongue_index(mu, real, w[None, :], m.natural_frequency_rad_s, tol=p.tol)
    return RegimeMap(
        params=p, amplitude=a, omega_rad_s=w, q_s_times_a=qa, multipliers=mu, largest_modulus=mod,
        rotation_number=rho, stable=mod <= 1.0 + p.tol, regime=code, period=period, tongue=tongue,
        real_multipliers=real, info={"method": "grid"},
    )
