"""Normal-load modulation of the nonlinear stave: the map, and the averaging prediction.

The stave of the multibody model (:meth:`ReducedSystem.from_multibody_stave`: one 101 mm
segment, 0.25 kg, 1350 Hz, zeta 0.02) with the regularised Table 1 friction law and a
harmonically modulated normal force::

    m x'' + c x' + k x = N(t) mu_s(v - x'),     N(t) = N0 (1 + eps sin(w t))            (1)

(``mu_s`` the signed law, ``mu(|v_r|) tanh(v_r / v_reg)``: stick is the near-zero relative
speed ``|v - x'| < v_reg``). The paper's own equation is linear in the state and cannot show
whether normal vibration destabilises or suppresses friction vibration; (1) can.
:func:`modulation_map` maps it over ``eps`` and ``w / w_stave`` (``w_stave = sqrt(k/m)``).

Averaging (fast modulation, ``w >> w_stave``)
---------------------------------------------
Separate the motion into a slow part and a fast part (the method of direct separation of
motions; Blekhman, *Vibrational Mechanics*, World Scientific 2000), ``x = z(t) + phi(t, w t)``
with ``phi`` of zero mean over a modulation period. With ``u = v - z'`` the slow relative
speed and the fast equation linearised about it,

    m phi'' + c_f phi' + k phi = eps N0 mu_s(u) sin(w t),     c_f = c + N0 mu_s'(u),      (2)

so ``phi' = V cos(w t - theta)`` with the velocity amplitude
``V = eps N0 mu_s(u) w / |k - m w^2 + i c_f w|`` (``-> eps N0 mu_s(u) / (m w)`` for
``w >> w_stave``). Averaging (1) over a modulation period at fixed ``z``:

    m z'' + c z' + k z = N0 < (1 + eps sin(w t)) mu_s(u - phi') >.                        (3)

* First order in ``eps``: ``phi' = O(eps / w)`` and ``<sin> = 0``, so the right-hand side is
  ``N0 mu_s(u)``: to first order fast modulation does nothing, the averaged system is the
  constant-force system, with the steady-sliding damping ``c + N0 mu_s'(v)`` unchanged.
* Second order: expanding ``mu_s(u - phi')`` gives ``N0 [mu_s + mu_s'' V^2 / 4 + ...]``, the
  friction characteristic averaged over a velocity oscillation of amplitude V ("dither"): its
  curvature smooths the characteristic, and a negative slope that is flattened by the
  averaging over ``[u - V, u + V]`` is weakened.

The linear stability of steady sliding follows exactly from Liouville's formula: the
variational equation along the ``2 pi / w``-periodic sliding orbit ``x_p`` is
``m d'' + [c + N(t) mu_s'(v - x_p')] d' + k d = 0``; away from the parametric-resonance
tongues (``w`` not near ``2 w_stave / j``) its two Floquet multipliers are complex
conjugate, so both have the growth rate

    sigma = -( c + < N(t) mu_s'(v - x_p'(t)) > ) / (2 m).                                  (4)

(When the negative damping is so large that the constant-force roots are real -- damping ratio
below -1, at 0.2 MPa and 22 rpm -- the multipliers are real, (4) gives only their product, and
the prediction is the larger root of ``m s^2 + d s + k`` with the averaged damping ``d``.)

The averaging prediction :func:`averaged_growth_rate` evaluates (4) with ``x_p' = phi'`` from
(2); for ``eps = 0`` it is the constant-force value ``-(c + N0 mu_s'(v)) / (2 m)``; its
second-order change is ``-N0 [mu_s''' V^2 / 4 - eps mu_s'' <sin(w t) phi'>] / (2 m)``.
:func:`floquet_growth_rate` computes the growth rate of the simulated system: the periodic
sliding orbit by Newton shooting on the period map of the compiled integrator, its monodromy
matrix by central differences (the test ``tests/test_load_modulation.py`` compares the two).

Averaging says nothing about stick-slip: the stick phase is the non-smooth part of the
motion, where ``|v - x'| < v_reg`` and the expansion of ``mu_s`` fails. The map shows what
modulation does there.

Literature (cited from memory; not checked against the papers here): Tolstoi, "Significance
of the normal degree of freedom and natural normal vibrations in contact friction", Wear 10
(1967) 199-213, found that normal vibrations of the contact lower the apparent friction and can
suppress stick-slip; Hess & Soom, "Normal vibrations and friction under harmonic loads",
J. Tribol. 113 (1991), parts I and II, measured the mean friction under harmonic normal load;
Thomsen, "Using fast vibrations to quench friction-induced oscillations", J. Sound Vib. 228
(1999) 1079-1102, derived by the same separation of motions that fast excitation smooths the
effective friction characteristic and can cancel its negative slope, and so quench the
friction-induced oscillation (there with tangential excitation; here the normal modulation
produces the fast tangential velocity ``V`` through the friction force itself).

Map rules (:func:`map_point`)
-----------------------------
Each point starts at the steady-sliding equilibrium ``x = N0 mu_s(v) / k`` with a velocity
perturbation ``perturbation_m_s``, runs ``transient_s`` and is judged over the following
``record_s`` sampled at ``sample_rate_hz``:

* **amplitude**: half the peak-to-peak of ``x`` over the record (as the campaign's replays,
  but over the whole record after the transient);
* **stick fraction**: the fraction of samples with ``|v - x'| < v_reg``;
* **regime**: :func:`rotorbearing.analysis.stave_regime.stave_regime_record` on the record (Poincare section at
  the upward crossings of ``x`` through its mean, with ``(x', N)``; 0-1 test), the classifier
  of the campaign's replays; and a contact label: ``"stick-slip"`` if the stick fraction is
  positive, ``"slip oscillation"`` if there is no stick but the stave oscillates (the
  presence rule below), ``"steady sliding"`` otherwise;
* **detected**: the detection rule of :mod:`rotorbearing.analysis.detection` (Welch
  prominence of the 1.1-1.6 kHz band over its flanks, 10 dB) applied to the stave
  acceleration, a stand-in for the housing signal (no transfer path, no sensor noise);
* **FIV present**: the campaign's presence rule (:func:`rotorbearing.analysis.fiv_metrics.fiv_present`):
  friction-band peak of the stave acceleration at least 10 times that of the same run with the
  speed-independent friction ``mu = mu(v)`` (same ``N(t)``: the forced response alone) and
  above 1 m/s^2.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np

from rotorbearing._validation import ParameterError, check_real
from rotorbearing.analysis.amplitude import half_peak_to_peak

__all__ = [
    "ModulationMapSettings",
    "stave_system",
    "map_point",
    "modulation_map",
    "fast_velocity_amplitude",
    "averaged_growth_rate",
    "constant_force_growth_rate",
    "growth_rate_from_damping",
    "floquet_growth_rate",
]

#: Relative tolerance of the map's runs: at 22 rpm zero load the stick-slip amplitude agrees with
#: rtol 1e-8 to 1e-6 relative (eps 0 to 0.3, w / w_stave 0.01 to 10), at half the cost.
MAP_RTOL = 1e-6


def _check_tuple(name, values, lo, hi, *, min_len=1):
    vals = tuple(float(v) for v in values)
    if len(vals) < min_len:
        raise ParameterError(f"{name} must have at least {min_len} value(s), got {len(vals)}")
    for v in vals:
        check_real(name, v, lo, hi)
    if list(vals) != sorted(set(vals)):
        raise ParameterError(f"{name} must be strictly increasing, got {vals}")
    return vals


@dataclass(frozen=True)
class ModulationMapSettings:
    """Grid and run settings of the modulation map.

    Parameters
    ----------
    load_cases : tuple of str
        Load cases, each a file of ``models/load_cases/`` (:func:`rotorbearing.presets.load_case_names`:
        ``"zero-load"``, ``"0.2mpa"``).
    speeds_rpm : tuple of float
        Shaft speeds [rpm], in [1, 1000].
    eps_values : tuple of float
        Relative modulation amplitudes ``eps`` [-], in [0, 1] (the clamp ``N >= 0`` never acts).
    ratio_values : tuple of float
        Modulation frequencies ``w / w_stave`` [-], in [1e-3, 100].
    transient_s : float
        Discarded start [s], in [0, 10].
    record_s : float
        Judged record [s], in [0.1, 10] (the detection rule needs two 0.05 s segments).
    sample_rate_hz : float
        Output rate [Hz], in [4000, 1e6] (Nyquist above the detection rule's upper flank).
    perturbation_m_s : float
        Initial velocity off steady sliding [m/s], in (0, 1].
    rtol : float
        Relative tolerance of the compiled integrator, in [1e-12, 1e-3].
    """

    load_cases: tuple = ("zero-load", "0.2mpa")
    speeds_rpm: tuple = (22.0, 43.0, 87.0, 141.0)
    eps_values: tuple = (0.0, 0.1, 0.2, 0.3, 0.4, 0.5)
    ratio_values: tuple = (0.01, 0.03, 0.1, 0.3, 0.6, 1.0, 2.0, 4.0, 10.0)
    transient_s: float = 0.05
    record_s: float = 0.15
    sample_rate_hz: float = 20000.0
    perturbation_m_s: float = 1e-3
    rtol: float = MAP_RTOL

    def __post_init__(self):
        from rotorbearing.presets import load_case_names

        lc, names = tuple(self.load_cases), load_case_names()
        if not lc or any(c not in names for c in lc):
            raise ParameterError(f"load_cases = {lc!r}: each must be one of {sorted(names)}")
        object.__setattr__(self, "load_cases", lc)
        object.__setattr__(self, "speeds_rpm", _check_tuple("speeds_rpm", self.speeds_rpm, 1.0, 1000.0))
        object.__setattr__(self, "eps_values", _check_tuple("eps_values", self.eps_values, 0.0, 1.0))
        object.__setattr__(self, "ratio_values", _check_tuple("ratio_values", self.ratio_values, 1e-3, 100.0))
        check_real("transient_s", self.transient_s, 0.0, 10.0)
        check_real("record_s", self.record_s, 0.1, 10.0)
        check_real("sample_rate_hz", self.sample_rate_hz, 4000.0, 1e6)
        check_real("perturbation_m_s", self.perturbation_m_s, 0.0, 1.0, lo_open=True)
        check_real("rtol", self.rtol, 1e-12, 1e-3)




def stave_system(params, law, n0_n, eps=0.0, omega_rad_s=1.0, *, friction=None):
    """The stave (1) of ``params`` with ``N = n0_n (1 + eps sin(omega t))``.

    Parameters
    ----------
    params : MultibodyParams
        Stave, speed, regularisation (:meth:`ReducedSystem.from_multibody_stave`).
    law : FrictionLaw
    n0_n : float
        Mean normal force [N], > 0.
    eps : float
        Relative modulation amplitude [-], in [0, 1].
    omega_rad_s : float
        Modulation angular frequency [rad/s], > 0.
    friction : LinearizedFriction or None
        Replaces ``law`` (the speed-independent reference of the presence rule).

    Returns
    -------
    ReducedSystem
    """
    from rotorbearing.reduced.model import ReducedSystem
    from rotorbearing.reduced.normal_force import SineNormal

    n0 = check_real("n0_n", n0_n, 0.0, lo_open=True)
    eps = check_real("eps", eps, 0.0, 1.0)
    normal = SineNormal(n0, eps * n0, check_real("omega_rad_s", omega_rad_s, 0.0, lo_open=True), 0.0,
                        unilateral=True)
    return ReducedSystem.from_multibody_stave(params, law if friction is None else friction, normal)


def _stave_rates(params):
    m, k, c = params.stave_modal()
    return m, k, c, math.sqrt(k / m)


def map_point(params, law, n0_n, eps, ratio, settings=None):
    """One point of the map: run (1) and judge it (module docstring, "Map rules").

    Parameters
    ----------
    params : MultibodyParams
    law : FrictionLaw
    n0_n : float
        Mean normal force [N].
    eps : float
        Relative modulation amplitude [-].
    ratio : float
        ``w / w_stave`` [-].
    settings : ModulationMapSettings or None

    Returns
    -------
    dict
        ``eps``, ``ratio``, ``omega_rad_s``, ``status``, ``amplitude_m``, ``stick_fraction``,
        ``regime``, ``contact``, ``detected``, ``prominence_db``, ``band_peak_m_s2``,
        ``reference_band_peak_m_s2``, ``fiv_present``, ``nfev``, ``wall_time_s``.
    """
    from rotorbearing.analysis.detection import detect
    from rotorbearing.analysis.fiv_metrics import FIVSettings, band_metrics, fiv_present
    from rotorbearing.analysis.stave_regime import stave_regime_record
    from rotorbearing.reduced.compiled import integrate_compiled
    from rotorbearing.reduced.params import LinearizedFriction

    s = ModulationMapSettings() if settings is None else settings
    t0 = time.perf_counter()
    m, k, c, wn = _stave_rates(params)
    omega = float(ratio) * wn
    system = stave_system(params, law, n0_n, eps, omega)
    v = system.speed_m_s
    mu_v = float(system.mu(v, n0_n))
    x0 = (n0_n * mu_v / k, s.perturbation_m_s)
    n_t = int(round((s.transient_s + s.record_s) * s.sample_rate_hz)) + 1
    t = np.arange(n_t) / s.sample_rate_hz
    out = {"eps": float(eps), "ratio": float(ratio), "omega_rad_s": omega}
    res = integrate_compiled(system, x0, t, rtol=s.rtol)
    out["status"] = res.status
    out["nfev"] = res.nfev
    if res.status != "success":
        out.update(amplitude_m=math.nan, stick_fraction=math.nan, regime="failed", contact="failed",
                   detected=False, prominence_db=math.nan, band_peak_m_s2=math.nan,
                   reference_band_peak_m_s2=math.nan, fiv_present=False, message=res.message,
                   wall_time_s=time.perf_counter() - t0)
        return out
    sel = res.t >= s.transient_s - 0.5 / s.sample_rate_hz
    tr, xr, vr, ar, nr = res.t[sel], res.x[sel], res.xdot[sel], res.acceleration[sel], res.normal_force[sel]
    ref = integrate_compiled(stave_system(params, law, n0_n, eps, omega, friction=LinearizedFriction(mu_v, 0.0)),
                             x0, t, rtol=s.rtol)
    fs = FIVSettings()
    peak = float(band_metrics(tr, ar, fs)["band_peak"])
    ref_peak = float(band_metrics(tr, ref.acceleration[sel], fs)["band_peak"])
    present = bool(fiv_present(peak, ref_peak, fs)[0])
    stick = float(np.mean(np.abs(v - vr) < system.v_reg_m_s))
    det = detect(tr, ar)
    reg = stave_regime_record(tr, xr, vr, nr)
    contact = "stick-slip" if stick > 0.0 else ("slip oscillation" if present else "steady sliding")
    out.update(amplitude_m=float(half_peak_to_peak(xr)), stick_fraction=stick, regime=reg["regime"], contact=contact,
               detected=bool(det.detected), prominence_db=float(det.prominence_db), band_peak_m_s2=peak,
               reference_band_peak_m_s2=ref_peak, fiv_present=present, wall_time_s=time.perf_counter() - t0)
    return out


def modulation_map(params_by_case, law, n0_by_case, settings=None, *, progress=None):
    """The map over ``settings.eps_values x settings.ratio_values`` for each (load case, speed).

    Parameters
    ----------
    params_by_case : dict
        ``(load_case, speed_rpm) -> MultibodyParams``.
    law : FrictionLaw
    n0_by_case : dict
        ``(load_case, speed_rpm) -> N0`` [N].
    settings : ModulationMapSettings or None
    progress : callable or None
        Called with a one-line message after each (load case, speed).

    Returns
    -------
    dict
        ``(load_case, speed_rpm) -> {"n0_n", "speed_m_s", "points": list of dict}`` (the
        points in row-major order, eps outer, ratio inner).
    """
    s = ModulationMapSettings() if settings is None else settings
    out = {}
    for lc in s.load_cases:
        for n in s.speeds_rpm:
            key = (lc, n)
            if key not in params_by_case or key not in n0_by_case:
                raise ParameterError(f"no parameters or N0 for load case {lc!r} at {n:g} rpm")
            p, n0 = params_by_case[key], float(n0_by_case[key])
            t0 = time.perf_counter()
            pts = [map_point(p, law, n0, e, r, s) for e in s.eps_values for r in s.ratio_values]
            m, k, c, wn = _stave_rates(p)
            sysc = stave_system(p, law, n0)
            out[key] = {"n0_n": n0, "speed_m_s": sysc.speed_m_s, "omega_stave_rad_s": wn,
                        "constant_force_growth_rate_1_s": constant_force_growth_rate(p, law, n0),
                        "points": pts, "wall_time_s": time.perf_counter() - t0}
            if progress is not None:
                progress(f"{lc} {n:g} rpm: {len(pts)} points in {time.perf_counter() - t0:.1f} s")
    return out


# ----------------------------------------------------------------------------- averaging
def fast_velocity_amplitude(params, law, n0_n, eps, omega_rad_s):
    """Velocity amplitude ``V`` [m/s] and phase lag ``theta`` [rad] of the fast motion (2) about steady sliding.

    ``phi = eps N0 mu_s(v) / |Z| sin(w t - theta)`` with ``Z = k - m w^2 + i c_f w``,
    ``c_f = c + N0 mu_s'(v)``; ``V = w eps N0 mu_s(v) / |Z|``.
    """
    system = stave_system(params, law, n0_n, eps, omega_rad_s)
    m, k, c, _ = _stave_rates(params)
    v = system.speed_m_s
    cf = c + n0_n * float(system.dmu(v, n0_n))
    z = complex(k - m * omega_rad_s**2, cf * omega_rad_s)
    f = eps * n0_n * float(system.mu(v, n0_n))
    return omega_rad_s * f / abs(z), math.atan2(z.imag, z.real)


def growth_rate_from_damping(m, k, d):
    """Largest real part [1/s] of the roots of ``m s^2 + d s + k = 0``.

    ``-d / (2 m)`` while the roots are complex (``d^2 < 4 k m``); past that (a negative
    damping ratio below -1, as at 0.2 MPa and 22 rpm) the larger real root
    ``-d / (2 m) + sqrt((d / 2 m)^2 - k / m)``.
    """
    a = -d / (2.0 * m)
    disc = a * a - k / m
    return a + math.sqrt(disc) if disc > 0.0 else a


def constant_force_growth_rate(params, law, n0_n):
    """Growth rate [1/s] of steady sliding under the constant force ``N0``: damping ``c + N0 mu_s'(v)``.

    ``-(c + N0 mu_s'(v)) / (2 m)`` for an oscillatory instability
    (:func:`growth_rate_from_damping`).
    """
    system = stave_system(params, law, n0_n)
    m, k, c, _ = _stave_rates(params)
    return growth_rate_from_damping(m, k, c + n0_n * float(system.dmu(system.speed_m_s, n0_n)))


def averaged_growth_rate(params, law, n0_n, eps, omega_rad_s, *, n_quad=256):
    """Averaging prediction of the growth rate of steady sliding [1/s]: eq (4) with ``x_p' = phi'`` of eq (2).

    ``-(c + <N(t) mu_s'(v - phi'(t))>) / (2 m)``, the mean over one modulation period by the
    ``n_quad``-point rectangle rule (spectrally accurate for a periodic integrand). When the
    averaged damping ``d = c + <N mu_s'>`` makes the averaged oscillator ``m s^2 + d s + k``
    overdamped, its larger real root (:func:`growth_rate_from_damping`): eq (4) then gives
    only the sum of the two exponents, and the averaged autonomous system their split.
    """
    system = stave_system(params, law, n0_n, eps, omega_rad_s)
    m, k, c, _ = _stave_rates(params)
    vamp, theta = fast_velocity_amplitude(params, law, n0_n, eps, omega_rad_s)
    tau = 2.0 * math.pi * np.arange(n_quad) / n_quad
    n = n0_n * (1.0 + eps * np.sin(tau))
    # phi = X sin(tau - theta) -> phi' = V cos(tau - theta)
    vr = system.speed_m_s - vamp * np.cos(tau - theta)
    return growth_rate_from_damping(m, k, c + float(np.mean(n * system.dmu(vr, n))))


def floquet_growth_rate(params, law, n0_n, eps, omega_rad_s, *, rtol=1e-11):
    """Growth rate [1/s] of the simulated periodic sliding orbit of (1): ``ln |multiplier| / T``.

    The orbit: Newton shooting (``scipy.optimize.fsolve``) on the period map ``P`` of the
    compiled integrator over ``T = 2 pi / w``, started at the averaging approximation
    (steady sliding plus ``phi`` of eq 2); the monodromy matrix: central differences of ``P``.

    Returns
    -------
    dict
        ``growth_rate_1_s`` (of the largest multiplier), ``multipliers`` (complex, as
        ``[re, im]`` pairs), ``complex_pair`` (bool), ``liouville_growth_rate_1_s`` (eq 4 on the
        computed orbit, exact when the pair is complex), ``fixed_point`` (x [m], x' [m/s]),
        ``residual`` (scaled ``|P(y) - y|``), ``slips`` (the orbit never reaches
        ``|v - x'| < v_reg``).
    """
    from scipy.optimize import fsolve

    from rotorbearing.reduced.compiled import integrate_compiled

    system = stave_system(params, law, n0_n, eps, omega_rad_s)
    m, k, c, _ = _stave_rates(params)
    period = 2.0 * math.pi / omega_rad_s
    v = system.speed_m_s
    mu_v = float(system.mu(v, n0_n))
    vamp, theta = fast_velocity_amplitude(params, law, n0_n, eps, omega_rad_s)
    scale = np.array([max(n0_n * mu_v / k, 1e-9), max(vamp, 1e-3 * v)])

    def pmap(y):
        r = integrate_compiled(system, y, np.array([0.0, period]), rtol=rtol, atol=1e-16)
        if r.status != "success":
            raise ParameterError(f"floquet_growth_rate: period map failed: {r.message}")
        return np.array([r.x[-1], r.xdot[-1]])

    y0 = np.array([n0_n * mu_v / k + vamp / omega_rad_s * math.sin(-theta), vamp * math.cos(-theta)])
    z = fsolve(lambda zz: (pmap(zz * scale) - zz * scale) / scale, y0 / scale, xtol=1e-13)
    yp = z * scale
    resid = float(np.max(np.abs((pmap(yp) - yp) / scale)))
    h = 1e-5
    mono = np.empty((2, 2))
    for j in range(2):
        dy = np.zeros(2)
        dy[j] = h * scale[j]
        mono[:, j] = (pmap(yp + dy) - pmap(yp - dy)) / (2.0 * dy[j])
    mult = np.linalg.eigvals(mono)
    i = int(np.argmax(np.abs(mult)))
    tq = np.linspace(0.0, period, 513)
    r = integrate_compiled(system, yp, tq, rtol=rtol, atol=1e-16)
    nq = r.normal_force[:-1]
    lv = -(c + float(np.mean(nq * system.dmu(v - r.xdot[:-1], nq)))) / (2.0 * m)
    return {"growth_rate_1_s": math.log(abs(mult[i])) / period,
            "multipliers": [[float(q.real), float(q.imag)] for q in mult],
            "complex_pair": bool(abs(mult[0].imag) > 0.0),
            "liouville_growth_rate_1_s": lv, "fixed_point": [float(yp[0]), float(yp[1])], "residual": resid,
            "slips": bool(np.all(np.abs(v - r.xdot) >= system.v_reg_m_s))}
