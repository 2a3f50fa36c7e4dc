"""One reduced-model case analysed end to end: the paper's Figs 6-9 and ``rotorbearing reduced``.

:func:`analyze_case` runs a :class:`~rotorbearing.reduced.params.ReducedCase` twice (the
paper's integrator, MATLAB-ode45-like RK45 at rtol 1e-3, and the DOP853 reference at
rtol 1e-10), and collects what the paper's figures show and what decides the regime:

* the time history and phase trajectory (uniform samples of both runs);
* the Poincare set: stroboscopic points at ``t = k T`` (``T = 2 pi / w``, the forcing
  period) for a sine normal force, the downward zero crossings of ``x'`` (the maxima of
  ``x``) for a constant one;
* the linear analysis -- eq (10) is linear in the state: Floquet multipliers, rotation
  number, forced periodic orbit and the invariant quadratic form of the stroboscopic map
  for a periodic normal force; eigenvalues, growth rate, equilibrium and the closed-form
  solution for a constant one;
* the chaos indicators: the largest Lyapunov exponent *exactly* from the Floquet
  exponents (``lambda = ln max|mu| / T``, or ``max Re`` of the eigenvalues; for a linear
  system this is the exponent, no trajectory estimate is needed) and the 0-1 test on the
  stroboscopic series of ``x``;
* the regime from :func:`rotorbearing.analysis.classify.classify_regime` (for a constant normal
  force with ``max Re lambda < 0`` the eigenvalues decide directly: "decaying");
* amplitude spectra of ``x``.

Everything here is a pure function of its inputs (no I/O, no plotting);
:mod:`rotorbearing.reduced.plot` draws the figures. The investigation of the paper's
integrator's Poincare sampling is :func:`rotorbearing.reduced.ode45_artefact.ode45_artefact_study`; the paper-specific verdicts
are written by :mod:`rotorbearing.studies.paper_reduced` from these numbers.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field, replace

import numpy as np
from scipy.integrate import solve_ivp

from rotorbearing._validation import ParameterError, check_int, check_real
from rotorbearing.analysis.chaos01 import zero_one_test
from rotorbearing.analysis.classify import RegimeResult, RegimeThresholds, classify_regime
from rotorbearing.analysis.poincare import section_crossings
from rotorbearing.analysis.spectrum import amplitude_spectrum, dominant_frequencies
from rotorbearing.io import to_jsonable
from rotorbearing.reduced.invariants import (  # noqa: F401 - part of this module's interface
    _linear_constant,
    _linear_periodic,
    constant_normal_solution,
    invariant_amplitude,
    invariant_quadratic_form,
    relative_spread,
)
from rotorbearing.reduced.model import build_case
from rotorbearing.reduced.params import (
    FrictionSpec,
    NormalSpec,
    PAPER_PARAMETERS,
    ReducedCase,
    ReducedOperatingPoint,
    ReducedSolverSettings,
)
from rotorbearing.reduced.solve import compare_runs, simulate_reduced

__all__ = [
    "StudySettings",
    "CaseAnalysis",
    "paper_case",
    "with_omega_unit",
    "analyze_case",
    "constant_normal_solution",
    "invariant_quadratic_form",
    "invariant_amplitude",
    "MAX_SAMPLES",
    "MIN_POINTS_01",
]

#: Largest number of uniform output samples per run (memory guard for long, fast cases).
MAX_SAMPLES = 4_000_000
#: Fewest Poincare points for the 0-1 test (its lag range is N/10; with fewer points K is noise:
#: measured K = 0.96 for an exactly period-10 series of 32 points, 0.00 with 160).
MIN_POINTS_01 = 100


@dataclass(frozen=True)
class StudySettings:
    """Sampling and classification settings of :func:`analyze_case`.

    Parameters
    ----------
    min_samples_per_period : int
        Fewest output samples per forcing period (>= 8, default 20). The sample spacing is
        ``T / k`` with an integer ``k``, so that every ``k``-th sample is a stroboscopic point.
    max_sample_dt_s : float
        Largest output spacing [s] (default 0.02, i.e. > 300 samples per free period
        ``2 pi`` s of the paper's oscillator); for a constant normal force the spacing is
        ``max_sample_dt_s / 2``.
    max_period : int
        Largest period-k looked for in the Poincare set (default 128: the paper's w = 100
        rad/s gives a rotation number 1/100, a 100-point set).
    rel_tol : float
        Point-coincidence tolerance of the Poincare set relative to its scale (default 1e-3).
    n_c : int
        Number of random frequencies of the 0-1 test (default 100).
    """

    min_samples_per_period: int = 20
    max_sample_dt_s: float = 0.02
    max_period: int = 128
    rel_tol: float = 1e-3
    n_c: int = 100

    def __post_init__(self):
        check_int("min_samples_per_period", self.min_samples_per_period, lo=8, hi=10_000)
        check_real("max_sample_dt_s", self.max_sample_dt_s, lo=0.0, hi=1.0, lo_open=True)
        check_int("max_period", self.max_period, lo=1, hi=10_000)
        check_real("rel_tol", self.rel_tol, lo=0.0, hi=0.5, lo_open=True)
        check_int("n_c", self.n_c, lo=1, hi=10_000)

    def sample_step(self, period_s):
        """``(dt_s, k)``: output spacing [s] and samples per period (``k`` = None without a period)."""
        if period_s is None:
            return 0.5 * self.max_sample_dt_s, None
        k = max(self.min_samples_per_period, int(math.ceil(period_s / self.max_sample_dt_s - 1e-12)))
        return period_s / k, k


def paper_case(*, amplitude=PAPER_PARAMETERS.amplitude, omega=PAPER_PARAMETERS.omega_rad_s, omega_unit="rad/s",
               speed_m_s=PAPER_PARAMETERS.speed_m_s, q_s=PAPER_PARAMETERS.q_s, c0=PAPER_PARAMETERS.c0,
               x0=PAPER_PARAMETERS.x0, t_end_s=PAPER_PARAMETERS.t_end_s, constant_normal=False,
               name="cli") -> ReducedCase:
    """A :class:`ReducedCase` of the paper's eq (10) (m = k = K_b = 1, c = 0, paper units).

    Parameters
    ----------
    amplitude : float
        ``A`` of ``y_j = A sin(w t)`` [-] (ignored with ``constant_normal``).
    omega : float
        ``w`` in ``omega_unit`` (ignored with ``constant_normal``).
    omega_unit : {"rad/s", "Hz"}
        Unit of ``omega``; Hz is converted with ``2 pi``.
    speed_m_s, q_s, c0 : float
        ``v`` [m/s], ``q_s`` [s/m], ``C0`` [-].
    x0 : (float, float)
        Initial ``(x, x')``.
    t_end_s : float
        End time [s].
    constant_normal : bool
        ``y_j = 1`` (the paper's Fig 6) instead of the sine.
    name : str
        Case name.

    Returns
    -------
    ReducedCase
    """
    if constant_normal:
        normal = NormalSpec(kind="constant", n0_n=1.0)
        desc = "y_j = 1 (constant unit normal motion)"
    else:
        normal = NormalSpec(kind="paper", k_b=PAPER_PARAMETERS.k_b, amplitude=amplitude, omega=omega,
                            omega_unit=omega_unit)
        desc = f"y_j = A sin(w t), A = {amplitude:g}, w = {omega:g} {omega_unit}"
    return ReducedCase(
        name=name, oscillator=PAPER_PARAMETERS.oscillator, operating_point=ReducedOperatingPoint(speed_m_s),
        friction=FrictionSpec(kind="linearized", c0=c0, q_s=q_s), normal=normal, x0=tuple(x0),
        t_end_s=t_end_s, unit_system="paper", description=desc, source="rotorbearing reduced (paper eq 10)",
    )


def with_omega_unit(case: ReducedCase, unit: str, name: str | None = None) -> ReducedCase:
    """The same case with its quoted ``omega`` read in ``unit`` ("rad/s" or "Hz").

    A constant-normal case is returned unchanged. ``name`` renames the case (default: keep).
    """
    if case.normal.omega is None:
        return case
    return replace(case, normal=replace(case.normal, omega_unit=unit), name=name or case.name)


@dataclass(frozen=True, eq=False)
class CaseAnalysis:
    """Everything :func:`analyze_case` found for one case.

    Attributes
    ----------
    case : ReducedCase
    system : ReducedSystem
    settings : StudySettings
    reference, ode45 : SimulationResult
        Uniformly sampled runs (spacing ``dt_s``): DOP853 rtol 1e-10 and RK45 rtol 1e-3.
    dt_s : float
        Output spacing [s].
    comparison : dict
        ode45 against the reference on the common grid: ``max_abs_diff_x``,
        ``max_abs_x_reference``, ``rel_error_end``, ``state_end_*``, ``nfev_*``.
    poincare_kind : str
        How the Poincare points were taken.
    poincare_reference, poincare_ode45 : ndarray, shape (n, 2)
        Poincare points ``(x, x')``; ``poincare_t_*`` their times [s].
    linear : dict
        The linear analysis (see :func:`analyze_case`).
    floquet : FloquetResult or None
        For a periodic normal force.
    lyapunov_1_s : float or None
        Largest Lyapunov exponent [1/s], exact for the linear model.
    k01 : float or None
        0-1 test K of the reference Poincare series of ``x`` (None with < 30 points).
    regime : RegimeResult or None
        None when the reference run failed.
    spectrum_reference, spectrum_ode45 : (ndarray, ndarray)
        ``(f_hz, amplitude)`` of ``x``.
    peaks : list of (float, float)
        The four largest spectral peaks of the reference ``x``.
    timings_s : dict
        Wall-clock times [s].
    """

    case: ReducedCase
    system: object
    settings: StudySettings
    reference: object
    ode45: object
    dt_s: float
    comparison: dict
    poincare_kind: str
    poincare_t_reference: np.ndarray
    poincare_reference: np.ndarray
    poincare_t_ode45: np.ndarray
    poincare_ode45: np.ndarray
    linear: dict
    floquet: object
    lyapunov_1_s: float | None
    k01: float | None
    regime: RegimeResult | None
    spectrum_reference: tuple
    spectrum_ode45: tuple
    peaks: list
    timings_s: dict = field(default_factory=dict)

    @property
    def name(self) -> str:
        """Case name."""
        return self.case.name

    @property
    def period_s(self):
        """Forcing period [s] or None."""
        return self.system.period

    def inputs(self) -> dict:
        """The case's inputs as plain data (omega as given and in rad/s)."""
        n = self.case.normal
        return {
            "name": self.case.name,
            "description": self.case.description,
            "normal": "constant" if n.kind == "constant" else "A sin(w t)",
            "amplitude": n.amplitude if n.kind == "paper" else None,
            "omega_input": n.omega,
            "omega_unit_input": (n.omega_unit or "rad/s") if n.omega is not None else None,
            "omega_rad_s": n.omega_rad_s,
            "period_s": self.period_s,
            "speed_m_s": self.case.operating_point.speed_m_s,
            "q_s": self.case.friction.q_s,
            "c0": self.case.friction.c0,
            "x0": list(self.case.x0),
            "t_end_s": self.case.t_end_s,
            "unit_system": "paper (m = k = K_b = 1): x dimensionless, t in s",
        }

    def amplitudes(self) -> dict:
        """Displacement measures of the reference run [-]."""
        x = self.reference["x"]
        n = x.size
        tail = x[n // 2:]
        return {
            "x_ptp": float(np.ptp(x)),
            "x_mean": float(np.mean(x)),
            "x_ptp_second_half": float(np.ptp(tail)),
            "xdot_ptp": float(np.ptp(self.reference["xdot"])),
        }

    def summary(self) -> dict:
        """Plain-data summary (JSON-ready) of the inputs, results and evidence."""
        reg = self.regime
        fl = self.floquet
        return to_jsonable({
            "inputs": self.inputs(),
            "status_reference": self.reference.status,
            "status_ode45": self.ode45.status,
            "message_reference": self.reference.message,
            "state_end": self.comparison.get("state_end_reference") if self.reference.success else None,
            "state_end_ode45": self.comparison.get("state_end_ode45") if self.ode45.success else None,
            "t_end_s": self.case.t_end_s,
            "t_last_s": float(self.reference.t[-1]) if self.reference.t.size else None,
            "state_last": ([float(self.reference["x"][-1]), float(self.reference["xdot"][-1])]
                           if self.reference.t.size else None),
            "t_fail_s": self.reference.t_fail,
            "t_end_reached_s": float(self.reference.t[-1]) if self.reference.t.size else None,
            "ode45_vs_reference": self.comparison,
            "floquet_multipliers": None if fl is None else fl.multipliers,
            "floquet_moduli": None if fl is None else fl.moduli,
            "rotation_number": None if fl is None else fl.rotation_number,
            "linear": self.linear,
            "lyapunov_1_s": self.lyapunov_1_s,
            "lyapunov_method": self.linear.get("lyapunov_method"),
            "k01": self.k01,
            "regime": None if reg is None else reg.regime,
            "regime_period": None if reg is None else reg.period,
            "regime_reasons": [] if reg is None else reg.reasons,
            "regime_evidence": None if reg is None else _slim_evidence(reg.evidence),
            "regime_note": self.linear.get("regime_note"),
            "poincare": {
                "kind": self.poincare_kind,
                "n_reference": int(self.poincare_reference.shape[0]),
                "n_ode45": int(self.poincare_ode45.shape[0]),
            },
            "amplitudes": self.amplitudes(),
            "spectral_peaks_hz": [[f, a] for f, a in self.peaks],
            "sample_dt_s": self.dt_s,
            "timings_s": self.timings_s,
        })


def _slim_evidence(ev: dict) -> dict:
    """Regime evidence without the bulky per-window lists kept twice."""
    out = dict(ev)
    out.pop("thresholds", None)
    return out


def _state_at_end(system, res, t_end_s, method):
    """State at exactly ``t_end_s`` [s]: the last uniform sample, continued with the run's own settings.

    The uniform grid ``k dt`` usually stops short of ``t_end_s`` (by less than ``dt``); the last
    sample is integrated on to ``t_end_s`` with the same preset (DOP853 rtol 1e-10 or ode45's
    RK45 rtol 1e-3). None when the run did not reach its last sample.
    """
    if not res.success or res.t.size == 0:
        return None
    y = np.array([res["x"][-1], res["xdot"][-1]])
    t_last = float(res.t[-1])
    if t_end_s - t_last <= 1e-12 * max(1.0, t_end_s):
        return y
    opts = ReducedSolverSettings(t_end_s=t_end_s, method=method).resolved()
    sol = solve_ivp(system.rhs_scalar(), (t_last, t_end_s), y, **opts)
    return sol.y[:, -1] if sol.status == 0 else None


def _state(res):
    return np.column_stack([res["x"], res["xdot"]])


def analyze_case(case: ReducedCase, settings: StudySettings | None = None) -> CaseAnalysis:
    """Run and analyse one case (pure; a few seconds for the paper's cases).

    Parameters
    ----------
    case : ReducedCase
        Must use the linearised friction (eq 10 or its constant-``N`` variant).
    settings : StudySettings or None

    Returns
    -------
    CaseAnalysis

    Raises
    ------
    ParameterError
        Bad case, or more than :data:`MAX_SAMPLES` output samples.

    Notes
    -----
    Both runs are sampled on the same uniform grid ``dt = T / k`` (a periodic force) or
    ``max_sample_dt_s / 2`` (a constant one). Poincare points of the periodic case are every
    ``k``-th sample (exactly ``t = n T``, from the solvers' dense output); of the constant case
    the downward zero crossings of ``x'`` located on the samples by a cubic spline. The regime
    is :func:`classify_regime` fed with the reference Poincare points, the reference ``x(t)``,
    the multipliers, the exact exponent and the 0-1 K; for a constant force the multipliers over
    the damped period stand in for Floquet multipliers.
    """
    st = StudySettings() if settings is None else settings
    t_all = time.perf_counter()
    timings = {}
    system = build_case(case)
    period = system.period
    dt, k = st.sample_step(period)
    n_samples = int(math.floor(case.t_end_s / dt + 1e-9)) + 1
    if n_samples > MAX_SAMPLES:
        raise ParameterError(
            f"t_end_s = {case.t_end_s:g} s with a sample spacing of {dt:.3g} s needs {n_samples} samples "
            f"> {MAX_SAMPLES}; shorten t_end or lower the forcing frequency"
        )
    runs = {}
    for method in ("reference", "ode45"):
        t0 = time.perf_counter()
        runs[method] = simulate_reduced(system, case.x0, ReducedSolverSettings(t_end_s=case.t_end_s, method=method,
                                                                        sample_dt_s=dt))
        timings[f"simulate_{method}_s"] = time.perf_counter() - t0
    ref, o45 = runs["reference"], runs["ode45"]
    end_ref = _state_at_end(system, ref, case.t_end_s, "reference")
    end_45 = _state_at_end(system, o45, case.t_end_s, "ode45")
    comparison = compare_runs(o45, ref, end_45, end_ref)

    t0 = time.perf_counter()
    kind, t_ref, P_ref, t_45, P_45 = _poincare_sets(ref, o45, period, k)
    timings["poincare_s"] = time.perf_counter() - t0

    t0 = time.perf_counter()
    floquet, multipliers, lyap, lin = _linear_analysis(system, case.x0, ref, P_ref, P_45)
    timings["linear_analysis_s"] = time.perf_counter() - t0

    t0 = time.perf_counter()
    k01 = _zero_one(ref, P_ref, st, lin)
    timings["zero_one_s"] = time.perf_counter() - t0

    t0 = time.perf_counter()
    regime = _classify(ref, P_ref, t_ref, period, multipliers, lyap, k01, st, lin)
    timings["classify_s"] = time.perf_counter() - t0

    t0 = time.perf_counter()
    spec_ref = _spectrum(ref)
    spec_45 = _spectrum(o45)
    peaks = _peaks(spec_ref)
    timings["spectrum_s"] = time.perf_counter() - t0
    timings["total_s"] = time.perf_counter() - t_all
    return CaseAnalysis(
        case=case, system=system, settings=st, reference=ref, ode45=o45, dt_s=dt, comparison=comparison,
        poincare_kind=kind, poincare_t_reference=t_ref, poincare_reference=P_ref, poincare_t_ode45=t_45,
        poincare_ode45=P_45, linear=lin, floquet=floquet, lyapunov_1_s=lyap, k01=k01, regime=regime,
        spectrum_reference=spec_ref, spectrum_ode45=spec_45, peaks=peaks, timings_s=timings,
    )


def _poincare_sets(ref, o45, period, k):
    """The Poincare sets of both runs: their description, times [s] and points (x, x')."""
    if period is not None:
        kind = f"stroboscopic at t = n T, T = 2 pi / w = {period:.6g} s (every {k}th sample)"
        t_ref, P_ref = ref.t[::k], _state(ref)[::k]
        t_45, P_45 = o45.t[::k], _state(o45)[::k]
    else:
        kind = "section x' = 0 downward (maxima of x), cubic-spline crossings on the samples"
        t_ref, P_ref = _crossings(ref)
        t_45, P_45 = _crossings(o45)
    return kind, t_ref, P_ref, t_45, P_45


def _linear_analysis(system, x0, ref, P_ref, P_45):
    """Floquet analysis (None for a constant force), multipliers, the exact exponent [1/s] and the linear dict."""
    if system.period is not None:
        floquet, lyap, lin, _, S = _linear_periodic(system, x0, P_ref)
        if S is not None and P_45.shape[0] and lin.get("periodic_orbit_y0") is not None:
            lin["invariant_spread_ode45"] = relative_spread(
                invariant_amplitude(P_45, lin["periodic_orbit_y0"], S))
        return floquet, floquet.multipliers, lyap, lin
    lyap, lin = _linear_constant(system, x0, ref, P_ref)
    return None, np.array([complex(*m) for m in lin["multipliers_over_damped_period"]]), lyap, lin


def _zero_one(ref, P_ref, st, lin):
    """0-1 test K of the reference Poincare points' x; None (noted in ``lin``) when too few or the run failed."""
    if P_ref.shape[0] >= MIN_POINTS_01 and ref.success:
        return zero_one_test(P_ref[:, 0], n_c=st.n_c)
    lin["k01_note"] = f"0-1 test skipped: {P_ref.shape[0]} Poincare points (< {MIN_POINTS_01})"
    return None


def _peaks(spec):
    """Up to four dominant (frequency, amplitude) peaks of a spectrum, without round-off ripples."""
    if spec[0].size <= 3:
        return []
    peaks = dominant_frequencies(*spec, n=4, fmin=float(spec[0][1]))
    return [p for p in peaks if p[1] > 1e-6 * peaks[0][1]]  # drop round-off ripples


def _crossings(res):
    if res.t.size < 4:
        return np.empty(0), np.empty((0, 2))
    return section_crossings(res.t, _state(res), 1, 0.0, -1)


def _spectrum(res):
    if res.t.size < 16:
        return np.empty(0), np.empty(0)
    return amplitude_spectrum(res.t, res["x"], window="hann", detrend=True)


def _classify(ref, P, t_pts, period, multipliers, lyap, k01, st, lin):
    if ref.status == "divergent":
        return RegimeResult("divergent", None, {"t_fail_s": ref.t_fail, "message": ref.message},
                            [f"reference run diverged: {ref.message}"])
    if not ref.success:
        lin["regime_note"] = f"reference run failed: {ref.message}"
        return None
    thresholds = RegimeThresholds(max_period=st.max_period, rel_tol=st.rel_tol)
    kw = {}
    if period is None:
        # autonomous linear system: the eigenvalues decide exactly; the classifier's rule 3
        # ("multipliers inside: settles onto the forced response, period 1") would misname a decay
        sigma = lin["growth_rate_1_s"]
        if sigma < 0:
            return RegimeResult("decaying", None, {"eigenvalues": lin["eigenvalues"], "growth_rate_1_s": sigma},
                                [f"all eigenvalues have Re < 0 (max {sigma:.4g} 1/s): the motion decays to x*"])
        if sigma == 0:
            multipliers = None
        kw["section_times"] = t_pts if t_pts.size >= 2 else None
    try:
        return classify_regime(P if P.shape[0] else None, ref.t, ref["x"], period=period,
                               floquet_multipliers=multipliers, lyapunov=lyap, k01=k01,
                               thresholds=thresholds, **kw)
    except ParameterError as exc:
        lin["regime_note"] = f"not classified: {exc}"
        return None
