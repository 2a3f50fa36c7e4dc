"""Reduced-model replays of a multibody stave, and the regime of a stave record.

:func:`replay_reduced` drives the reduced model (paper eq 7 generalised) with the
stave and the friction law of a multibody case, three ways: the recorded normal force of
the segment, its sine fit, its mean. The replays and their Benettin exponents run on the
compiled integrator (:mod:`rotorbearing.reduced.compiled`) at rtol
:data:`~rotorbearing.reduced.compiled.REPLAY_RTOL`: the stave displacement within 2e-5 of
its peak-to-peak of a converged (rtol 1e-11) run, in milliseconds per replay.

Load-dependent stave stiffness (``stave.stiffness_pressure_exponent`` beta != 0): the
replays keep the constant stave of :meth:`~rotorbearing.multibody.params.MultibodyParams.stave_modal`,
the stiffness and damping at ``stave.reference_pressure_pa`` (k_ref, c_ref), whatever the
recorded normal force; only the multibody sub-stepper follows k(N(t) / area). A replay of a
case with beta != 0 therefore differs from the multibody stave by that stiffness as well.
"""

from __future__ import annotations

import numpy as np

from rotorbearing.analysis.amplitude import settled_amplitude
from rotorbearing.analysis.fiv_metrics import FIVSettings, band_metrics, fiv_present, normal_force_metrics
from rotorbearing.analysis.spectrum import dominant_frequency
from rotorbearing.analysis.stave_regime import STAVE_SECTION_REL_TOL, stave_regime_record
from rotorbearing.fiv.summary import ReducedReplays, ReplaySummary, SineFit, StaveRegime
from rotorbearing.kernels.contact import surface_speed
from rotorbearing.units import rpm_to_rad_s

__all__ = ["STAVE_SECTION_REL_TOL", "BENETTIN_DT_RENORM_S", "stave_regime", "replay_reduced", "amplitude",
           "dominant_hz"]

#: Renormalisation interval of the replays' Benettin exponents [s].
BENETTIN_DT_RENORM_S = 1e-3


def stave_regime(t, x, v, aux, *, rosenstein=True) -> StaveRegime:
    """Regime of a stave record (:func:`rotorbearing.analysis.stave_regime.stave_regime_record`, typed).

    Parameters
    ----------
    t : ndarray
        Uniform sample times [s].
    x, v : ndarray
        Stave displacement [m] and velocity [m/s].
    aux : ndarray
        Normal force of the segment [N].
    rosenstein : bool
        Also estimate Rosenstein's exponent (reported only; the regime does not depend on it).

    Returns
    -------
    StaveRegime
    """
    return StaveRegime.from_dict(stave_regime_record(t, x, v, aux, rosenstein=rosenstein))


#: Half the peak-to-peak of the second half of a record (:func:`rotorbearing.analysis.amplitude.settled_amplitude`).
amplitude = settled_amplitude


def dominant_hz(t, x):
    """Dominant frequency of a record [Hz] (NaN when there is none)."""
    f = dominant_frequency(t, x, detrend="constant")
    return float("nan") if f is None else f


def replay_reduced(t, normal_n, x0, params, law, *, rtol=None, settings=None, reference_band_peak=None,
                   lyapunov=False) -> ReducedReplays:
    """The reduced model driven three ways by a recorded normal force.

    Parameters
    ----------
    t : ndarray
        Uniform times of the recorded window [s].
    normal_n : ndarray
        Recorded normal force of the segment [N].
    x0 : (float, float)
        Stave displacement [m] and velocity [m/s] at ``t[0]``.
    params : MultibodyParams
        Supplies the stave (m, k, c), the speed and the friction regularisation.
    law : FrictionLaw
    rtol : float or None
        Relative tolerance of the compiled replays and exponents; None:
        :data:`rotorbearing.reduced.compiled.REPLAY_RTOL` (accuracy stated there).
    settings : FIVSettings or None
    reference_band_peak : float or None
        Band peak of the multibody constant-friction reference, for the presence rule.
    lyapunov : bool
        Also compute the largest Lyapunov exponent of the ``"sine_fit"`` and ``"constant"``
        replays from their equations (Benettin, renormalised every
        :data:`BENETTIN_DT_RENORM_S` over the window after a transient of a tenth of it).
        The constant-force replay is a 2-D autonomous system whose exponent is exactly 0,
        so its finite-time value calibrates the other.

    Returns
    -------
    ReducedReplays
        For each of ``recorded``, ``sine_fit``, ``constant``: stave amplitude [m],
        dominant frequency [Hz], band peak [m/s^2], FIV presence, regime, status; and
        ``fitted_normal_force``, the sine fit used.
    """
    from rotorbearing.reduced.compiled import REPLAY_RTOL, benettin_compiled, integrate_compiled
    from rotorbearing.reduced.model import ReducedSystem
    from rotorbearing.reduced.normal_force import ConstantNormal, SampledNormal, SineNormal

    rtol = REPLAY_RTOL if rtol is None else float(rtol)
    fiv_settings = FIVSettings() if settings is None else settings
    v = surface_speed(float(rpm_to_rad_s(params.operating.speed_rpm)), params.shaft.radius_m, 0.0)
    tt = np.asarray(t, dtype=float) - float(t[0])
    nf = normal_force_metrics(tt, normal_n)
    fit = nf["sine_fit"]
    drives = {
        "recorded": SampledNormal(tt, np.asarray(normal_n, dtype=float), interpolation="cubic", unilateral=True),
        "sine_fit": SineNormal(fit["mean"], fit["amplitude"], max(fit["omega_rad_s"], 1e-9), fit["phase_rad"],
                               unilateral=True),
        "constant": ConstantNormal(max(nf["mean_n"], 0.0)),
    }
    out = {}
    for name, normal in drives.items():
        system = ReducedSystem.from_multibody_stave(params, law, normal)
        lam = None
        if lyapunov and name in ("sine_fit", "constant"):
            # one integration is the replay and its exponent: the variational run records the state
            lam, hist = benettin_compiled(system, x0, t_transient=0.1 * float(tt[-1]), t_total=float(tt[-1]),
                                          dt_renorm=BENETTIN_DT_RENORM_S, rtol=rtol, t_eval=tt)
            res = hist["run"]
        else:
            res = integrate_compiled(system, x0, tt, rtol=rtol)
        entry = {"status": res.status, "message": res.message, "nfev": res.nfev}
        if res.t.size > 8:
            bm = band_metrics(res.t, res.acceleration, fiv_settings)
            entry.update(
                amplitude_m=settled_amplitude(res.x),
                dominant_hz=dominant_hz(res.t, res.x),
                band_peak_m_s2=bm["band_peak"],
                band_peak_hz=bm["band_peak_hz"],
                regime=stave_regime(res.t, res.x, res.xdot, res.normal_force, rosenstein=False).regime,
            )
            if reference_band_peak is not None:
                entry["fiv_present"] = bool(fiv_present(bm["band_peak"], reference_band_peak, fiv_settings)[0])
            if lam is not None:
                entry["benettin_lyapunov_1_s"] = float(lam)
        out[name] = ReplaySummary(**entry)
    return ReducedReplays(fitted_normal_force=SineFit.from_dict(fit), speed_m_s=v, **out)
