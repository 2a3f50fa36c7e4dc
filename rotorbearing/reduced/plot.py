"""Figures of a reduced-model case (:class:`rotorbearing.reduced.study.CaseAnalysis`).

One function per plot kind of the paper's Figs 6-9 -- displacement-time, phase trajectory,
Poincare map, spectrum -- each drawing the reference run and the ode45-like run on one
axes, plus the panels of the ode45-artefact investigation and of the rad/s-vs-Hz check.
Every function takes ``ax=None`` (or ``fig=None`` for panels) and returns the figure.

Units: the paper's system is dimensionless (m = k = K_b = 1), so the displacement is
labelled ``x_b [-]``, time ``t [s]`` and velocity ``dx_b/dt [1/s]``.
"""

from __future__ import annotations

import rotorbearing.plotting  # noqa: F401  (selects the Agg backend first)

import math

import matplotlib.pyplot as plt
import numpy as np

from rotorbearing.analysis.plot import plot_phase, plot_poincare, plot_spectrum, plot_time_history
from rotorbearing.plotting import new_axes

__all__ = [
    "X_LABEL",
    "V_LABEL",
    "T_LABEL",
    "plot_case_time",
    "plot_case_phase",
    "plot_case_poincare",
    "plot_case_spectrum",
    "plot_artefact",
    "plot_poincare_panel",
    "expected_frequencies_hz",
]

#: Axis labels in the paper's dimensionless unit system (m = k = K_b = 1).
X_LABEL = "x_b [-]"
V_LABEL = "dx_b/dt [1/s]"
T_LABEL = "t [s]"

REF_LABEL = "reference (DOP853, rtol 1e-10)"
ODE45_LABEL = "ode45-like (RK45, rtol 1e-3)"


def _title(ca) -> str:
    inp = ca.inputs()
    if inp["omega_input"] is None:
        return f"{ca.name}: y_j = 1"
    conv = f" = {inp['omega_rad_s']:.4g} rad/s" if inp["omega_unit_input"] != "rad/s" else ""
    return f"{ca.name}: A = {inp['amplitude']:g}, w = {inp['omega_input']:g} {inp['omega_unit_input']}{conv}"


def _regime_text(ca) -> str:
    if ca.regime is None:
        return "not classified"
    if ca.regime.period is not None:
        return f"{ca.regime.regime}, period {ca.regime.period}"
    return ca.regime.regime


def plot_case_time(ca, ax=None):
    """Displacement-time history ``x_b(t)`` of both runs; returns the figure."""
    fig, ax = new_axes(ax, figsize=(7.0, 3.8))
    plot_time_history(ca.reference.t, ca.reference["x"], ax=ax, xlabel=T_LABEL, ylabel=X_LABEL,
                      lw=0.7, color="C0", label=REF_LABEL)
    plot_time_history(ca.ode45.t, ca.ode45["x"], ax=ax, xlabel=T_LABEL, ylabel=X_LABEL,
                      lw=0.5, color="C1", ls="--", alpha=0.8, label=ODE45_LABEL)
    if "equilibrium_x" in ca.linear:
        ax.axhline(ca.linear["equilibrium_x"], color="0.4", lw=0.6, ls=":", label="x* = C0 + q_s v")
    ax.legend(fontsize=7, loc="upper right")
    d = ca.comparison.get("max_abs_diff_x")
    ax.set_title(f"{_title(ca)}\nmax |x_ode45 - x_ref| = {d:.3g}" if d is not None else _title(ca), fontsize=9)
    return fig


def plot_case_phase(ca, ax=None):
    """Phase trajectory ``(x_b, dx_b/dt)`` of both runs; returns the figure."""
    fig, ax = new_axes(ax, figsize=(5.2, 4.6))
    plot_phase(ca.reference["x"], ca.reference["xdot"], ax=ax, xlabel=X_LABEL, ylabel=V_LABEL,
               lw=0.5, color="C0", label=REF_LABEL)
    plot_phase(ca.ode45["x"], ca.ode45["xdot"], ax=ax, xlabel=X_LABEL, ylabel=V_LABEL,
               lw=0.3, color="C1", alpha=0.6, label=ODE45_LABEL)
    x0 = ca.case.x0
    ax.plot([x0[0]], [x0[1]], "ks", ms=4, label="x(0)")
    if "equilibrium_x" in ca.linear:
        ax.plot([ca.linear["equilibrium_x"]], [0.0], "k+", ms=8, label="equilibrium x*")
    ax.legend(fontsize=7, loc="upper right")
    ax.set_title(f"{_title(ca)}\nphase trajectory, 0-{ca.case.t_end_s:g} s", fontsize=9)
    return fig


def plot_case_poincare(ca, ax=None):
    """Poincare points of both runs; returns the figure.

    For a periodic normal force: the stroboscopic points ``(x_b, dx_b/dt)`` at ``t = n T``.
    For a constant one (an autonomous 2-D system, whose Poincare map is one-dimensional): the
    displacement at the section ``dx_b/dt = 0`` (downward, the maxima of ``x_b``) against the
    crossing time, with the closed-form envelope ``x* + a_0 exp(sigma (t - t_0))``.
    """
    if ca.period_s is None:
        return _plot_section_returns(ca, ax)
    fig, ax = new_axes(ax, figsize=(5.2, 4.6))
    if ca.poincare_reference.shape[0]:
        plot_poincare(ca.poincare_reference, ax=ax, xlabel=X_LABEL, ylabel=V_LABEL, s=22,
                      facecolors="none", edgecolors="C0", linewidths=0.7,
                      label=f"{REF_LABEL} ({ca.poincare_reference.shape[0]})")
    if ca.poincare_ode45.shape[0]:
        plot_poincare(ca.poincare_ode45, ax=ax, xlabel=X_LABEL, ylabel=V_LABEL, s=5, marker="x",
                      color="C1", linewidths=0.6, label=f"{ODE45_LABEL} ({ca.poincare_ode45.shape[0]})")
    y_star = ca.linear.get("periodic_orbit_y0")
    if y_star is not None:
        ax.plot([y_star[0]], [y_star[1]], "k+", ms=9, label="fixed point (periodic orbit)")
    ax.legend(fontsize=7, loc="upper right")
    ax.set_title(f"{_title(ca)}\nPoincare map (stroboscopic, t = n T): {_regime_text(ca)}", fontsize=9)
    return fig


def _plot_section_returns(ca, ax=None):
    fig, ax = new_axes(ax, figsize=(5.2, 4.6))
    lin = ca.linear
    if ca.poincare_reference.shape[0]:
        ax.plot(ca.poincare_t_reference, ca.poincare_reference[:, 0], "o", mfc="none", color="C0", ms=5,
                label=f"{REF_LABEL} ({ca.poincare_reference.shape[0]})")
    if ca.poincare_ode45.shape[0]:
        ax.plot(ca.poincare_t_ode45, ca.poincare_ode45[:, 0], "x", color="C1", ms=4,
                label=f"{ODE45_LABEL} ({ca.poincare_ode45.shape[0]})")
    if ca.poincare_reference.shape[0] and "equilibrium_x" in lin:
        t0 = ca.poincare_t_reference[0]
        tt = np.linspace(t0, ca.poincare_t_reference[-1], 200)
        a0 = ca.poincare_reference[0, 0] - lin["equilibrium_x"]
        ax.plot(tt, lin["equilibrium_x"] + a0 * np.exp(lin["growth_rate_1_s"] * (tt - t0)), "k:", lw=0.8,
                label=f"x* + a0 exp(sigma (t - t0)), sigma = {lin['growth_rate_1_s']:.3g} 1/s")
    ax.set_xlabel("crossing time t_k [s]")
    ax.set_ylabel("x_b at dx_b/dt = 0 (maxima) [-]")
    ax.ticklabel_format(useOffset=False, axis="y")
    ax.legend(fontsize=7, loc="lower right")
    g = lin.get("section_growth_first_to_last")
    extra = f", growth {100 * g:+.2f} % first to last" if g is not None else ""
    ax.set_title(f"{_title(ca)}\nPoincare section dx_b/dt = 0: {_regime_text(ca)}{extra}", fontsize=9)
    return fig


def expected_frequencies_hz(ca) -> list:
    """Lines the spectrum should show [Hz]: the free oscillation, the forcing and its sidebands."""
    o = ca.system.oscillator
    f_free = math.sqrt(o.stiffness_n_m / o.mass_kg) / (2.0 * math.pi)
    if ca.period_s is None:
        return [f_free]
    f_w = 1.0 / ca.period_s
    return [f_free, f_w, f_w - f_free, f_w + f_free]


def plot_case_spectrum(ca, ax=None):
    """Amplitude spectra of ``x_b`` of both runs, with the expected lines marked; returns the figure."""
    fig, ax = new_axes(ax, figsize=(7.0, 3.8))
    marks = expected_frequencies_hz(ca)
    f, a = ca.spectrum_reference
    plot_spectrum(f, a, ax=ax, logy=True, marks=marks, xlabel="f [Hz]", ylabel="amplitude of x_b [-]",
                  lw=0.8, color="C0", label=REF_LABEL, zorder=3)
    f45, a45 = ca.spectrum_ode45
    plot_spectrum(f45, a45, ax=ax, logy=True, xlabel="f [Hz]", ylabel="amplitude of x_b [-]",
                  lw=0.6, color="C1", alpha=0.8, label=ODE45_LABEL, zorder=2)
    f_hi = 1.0 if ca.period_s is None else 1.6 * max(marks)
    ax.set_xlim(0.0, f_hi)
    top = float(np.max(a)) if a.size else 1.0
    ax.set_ylim(top * 1e-9, top * 3.0)
    ax.legend(fontsize=7, loc="upper right")
    ax.set_title(f"{_title(ca)}\nspectrum of x_b (Hann, linear detrend); dotted: free, forcing, sidebands",
                 fontsize=9)
    return fig


_ARTEFACT_TITLES = {
    "reference_t=nT": "reference, t = n T (correct map)",
    "ode45_t=nT": "ode45, t = n T (dense output)",
    "ode45_nearest_output": "ode45 output point nearest n T",
    "ode45_every_output": "ode45, every output point (Refine 4)",
    "reference_t=n/w": "reference, every 1/w s (not synchronous)",
    "ode45_t=n/w": "ode45, every 1/w s (not synchronous)",
}


def plot_artefact(art, fig=None):
    """2x3 panel of the point sets of :func:`~rotorbearing.reduced.ode45_artefact.ode45_artefact_study`."""
    if fig is None:
        fig = plt.figure(figsize=(12.0, 7.6))
    axes = fig.subplots(2, 3, sharex=True, sharey=True)
    for ax, (name, P) in zip(axes.ravel(), art["sets"].items()):
        m = art["metrics"][name]
        ax.plot(P[:, 0], P[:, 1], ".", ms=1.6 if P.shape[0] > 2000 else 3.0, color="C0" if "reference" in name else "C1")
        cd = m["correlation_dimension"]
        cd_txt = "n/a" if cd is None or not np.isfinite(cd) else f"{cd:.2f}"
        k01 = "n/a" if m["k01"] is None else f"{m['k01']:.2f}"
        ax.set_title(f"{_ARTEFACT_TITLES.get(name, name)}\n{m['n_points']} pts, {m['n_clusters']} distinct, "
                     f"corr. dim {cd_txt}, K = {k01}", fontsize=8)
    for ax in axes[-1]:
        ax.set_xlabel(X_LABEL)
    for ax in axes[:, 0]:
        ax.set_ylabel(V_LABEL)
    fig.suptitle(f"{art['case']}: how the Poincare map is sampled (T = 2 pi / w = {art['period_s']:.4g} s, "
                 f"1/w = {art['alt_period_s']:.4g} s)", fontsize=10)
    fig.tight_layout()
    return fig


def plot_poincare_panel(analyses, fig=None):
    """One Poincare map per analysis, side by side (reference and ode45); returns the figure."""
    n = len(analyses)
    if fig is None:
        fig = plt.figure(figsize=(4.6 * n, 4.4))
    axes = np.atleast_1d(fig.subplots(1, n))
    for ax, ca in zip(axes, analyses):
        plot_case_poincare(ca, ax=ax)
        ax.title.set_fontsize(8)
        ax.legend(fontsize=6, loc="upper right")
    fig.tight_layout()
    return fig
