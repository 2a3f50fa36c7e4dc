"""Figures of the load comparison, made from saved summaries and per-case signals.

Every function takes ``ax=None`` (or creates its own figure) and returns the figure.
"""

from __future__ import annotations

import numpy as np

import rotorbearing.plotting  # noqa: F401  (selects Agg before pyplot is imported)
import matplotlib.pyplot as plt  # noqa: E402
from rotorbearing.analysis.bands import FRICTION_BAND_HZ, LATERAL_MAX_HZ
from rotorbearing.analysis.plot import plot_spectrum
from rotorbearing.analysis.spectrum import amplitude_spectrum
from rotorbearing.campaign import load_case_style as lcs
from rotorbearing.plotting import new_axes

__all__ = ["plot_band_peak_vs_speed", "plot_fig11_ensemble", "plot_case_spectrum", "plot_case_time_history", "plot_case_orbit",
           "plot_reduced_comparison"]



def _by_load(summaries):
    out = {}
    for r in summaries:
        out.setdefault(r.load_case, []).append(r)
    for v in out.values():
        v.sort(key=lambda r: r.speed_rpm)
    return out


def _replay_amplitude(summary, drive):
    """Stave amplitude [m] of one replay of a case, NaN when it was not run."""
    rep = summary.reduced.drive(drive) if summary.reduced is not None else None
    return np.nan if rep is None or rep.amplitude_m is None else rep.amplitude_m


def plot_band_peak_vs_speed(rows, ax=None):
    """The paper's Fig 11 from the model: friction-band peak against speed, both load cases.

    ``rows`` are :class:`~rotorbearing.fiv.summary.FIVCaseSummary` of the cases.

    Filled markers: FIV present by the presence rule; open markers: absent. The
    constant-friction reference peaks are drawn dashed.
    """
    fig, ax = new_axes(ax, figsize=(6.5, 4.2))
    for lc, rs in _by_load(rows).items():
        st = lcs.style(lc)
        ok = [r for r in rs if r.band_peak_m_s2 is not None]
        n = np.array([r.speed_rpm for r in ok])
        peak = np.array([r.band_peak_m_s2 for r in ok])
        ref = np.array([r.reference_band_peak_m_s2 for r in ok])
        present = np.array([bool(r.fiv_present) for r in ok])
        ax.plot(n, peak, "-", color=st["color"], label=lcs.label(lc))
        ax.plot(n[present], peak[present], st["marker"], color=st["color"], ls="none")
        ax.plot(n[~present], peak[~present], st["marker"], mfc="white", color=st["color"], ls="none")
        ax.plot(n, ref, "--", color=st["color"], lw=0.8, label=f"{lcs.label(lc)}, constant-mu reference")
    ax.set_yscale("log")
    ax.set_xlabel("shaft speed n [rpm]")
    ax.set_ylabel("friction-band peak of bearing acceleration [m/s^2]")
    ax.set_title("Friction-band (1.1-1.6 kHz) peak; filled = FIV present")
    ax.legend(fontsize=7)
    ax.grid(True, which="both", alpha=0.3)
    return fig


def _errorbars(entries, key):
    """Speeds [rpm], values and (lower, upper) error lengths of a statistic over the cases of one load."""
    es = sorted((e for e in entries if e.get(key)), key=lambda e: e["speed_rpm"])
    n = np.array([e["speed_rpm"] for e in es])
    mid = np.array([e[key]["mean" if "mean" in e[key] else "estimate"] for e in es], dtype=float)
    ci = np.array([e[key]["ci95"] if e[key].get("ci95") is not None else [m, m] for e, m in zip(es, mid)],
                  dtype=float).reshape(-1, 2)
    return n, mid, np.vstack([mid - ci[:, 0], ci[:, 1] - mid]).clip(min=0.0)


def plot_fig11_ensemble(entries, threshold=0.5):
    """The paper's Fig 11 from the ensembles: band amplitude and detection probability against speed, per load.

    Parameters
    ----------
    entries : iterable of dict
        The campaign's per-case entries (:func:`rotorbearing.campaign.ensembles.case_entries`
        values): ``load_case``, ``speed_rpm``, ``detection_band_amplitude_m_s2`` (mean, ci95) and
        ``detection_probability`` (estimate, ci95).
    threshold : float
        The detection threshold on the probability, drawn as a line [-].

    Returns
    -------
    matplotlib.figure.Figure
        Left: band amplitude of the measured record [m/s^2], ensemble mean with its 95 % interval
        (log scale); right: detection probability with its Wilson interval.
    """
    entries = list(entries)
    fig, (ax_a, ax_p) = plt.subplots(1, 2, figsize=(11.0, 4.2))
    for lc in dict.fromkeys(e["load_case"] for e in entries):
        st = lcs.style(lc)
        mine = [e for e in entries if e["load_case"] == lc]
        for ax, key in ((ax_a, "detection_band_amplitude_m_s2"), (ax_p, "detection_probability")):
            n, mid, err = _errorbars(mine, key)
            if n.size:
                ax.errorbar(n, mid, yerr=err, marker=st["marker"], color=st["color"], capsize=3, label=lcs.label(lc))
    ax_a.set_yscale("log")
    ax_a.set_ylabel("band amplitude of the measured acceleration [m/s^2]")
    ax_a.set_title("Band amplitude (1.1-1.6 kHz): mean, 95 % interval")
    ax_p.axhline(threshold, color="0.5", ls=":", lw=1.0, label=f"threshold {threshold:g}")
    ax_p.set_ylim(-0.03, 1.03)
    ax_p.set_ylabel("detection probability [-]")
    ax_p.set_title("Detection probability: k/n, Wilson 95 % interval")
    for ax in (ax_a, ax_p):
        ax.set_xlabel("shaft speed n [rpm]")
        ax.grid(True, which="both", alpha=0.3)
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize=7)
    return fig


def plot_case_spectrum(data, title, band_hz=FRICTION_BAND_HZ, stave_hz=None, lateral_max_hz=LATERAL_MAX_HZ):
    """Horizontal bearing-acceleration spectrum of one case (paper Figs 3 and 10)."""
    t = np.asarray(data["t"])
    ref = np.asarray(data["reference_bearing_acceleration"])
    f, a = amplitude_spectrum(t, data["bearing_acceleration"])
    # the reference run's record may hold a sample more or less than the run's (a record start between two
    # samples, as the ensembles' drawn start times give): its own grid, same start and spacing
    fr, ar = amplitude_spectrum(t[0] + (t[1] - t[0]) * np.arange(ref.size), ref)
    fig, ax = new_axes(None, figsize=(6.5, 3.8))
    plot_spectrum(f, np.maximum(a, 1e-12), ax=ax, band=band_hz, ylabel="amplitude [m/s^2]", label="model")
    ax.plot(fr, np.maximum(ar, 1e-12), color="0.6", lw=0.7, label="constant-mu reference")
    if stave_hz is not None:
        ax.axvline(stave_hz, color="k", ls=":", lw=1.0, label=f"stave natural frequency {stave_hz:g} Hz")
    ax.axvline(lateral_max_hz, color="tab:green", ls="--", lw=0.8, label=f"lateral region < {lateral_max_hz:g} Hz")
    ax.set_xlim(0, min(4000.0, f[-1]))
    ax.set_title(title)
    ax.legend(fontsize=7)
    return fig


def plot_case_time_history(data, title):
    """Bearing acceleration against time (paper Fig 4) with the segment normal force."""
    fig, axes = plt.subplots(2, 1, figsize=(6.5, 4.6), sharex=True)
    t = data["t"]
    axes[0].plot(t, data["bearing_acceleration"], lw=0.5)
    axes[0].set_ylabel("bearing acceleration [m/s^2]")
    axes[0].set_title(title)
    axes[1].plot(t, data["normal_force_segment"] / 1e3, lw=0.7, label="most loaded segment")
    axes[1].plot(t, data["normal_force_total"] / 1e3, lw=0.7, label="whole bearing")
    axes[1].set_ylabel("normal force [kN]")
    axes[1].set_xlabel("t [s]")
    axes[1].legend(fontsize=7)
    return fig


def plot_case_orbit(data, title, clearance_m=None):
    """Journal-centre orbit at mid-bearing (paper Fig 5), in micrometres."""
    fig, ax = new_axes(None, figsize=(4.6, 4.4))
    ax.plot(data["journal_y_mid"] * 1e6, data["journal_z_mid"] * 1e6, lw=0.6)
    if clearance_m is not None:
        th = np.linspace(0, 2 * np.pi, 200)
        ax.plot(clearance_m * 1e6 * np.cos(th), clearance_m * 1e6 * np.sin(th), "k--", lw=0.6, label="clearance")
        ax.legend(fontsize=7)
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("horizontal y [um]")
    ax.set_ylabel("vertical z [um]")
    ax.set_title(title)
    return fig


def plot_reduced_comparison(rows):
    """Stave amplitude against speed: multibody model and the three reduced-model replays.

    ``rows`` are :class:`~rotorbearing.fiv.summary.FIVCaseSummary` of the cases.
    """
    groups = _by_load(rows)
    fig, axes = plt.subplots(1, len(groups), figsize=(5.2 * len(groups), 4.0), squeeze=False)
    kinds = (("recorded", "reduced, recorded N(t)", "tab:orange", "s"),
             ("sine_fit", "reduced, mean + A sin(wt)", "tab:green", "^"),
             ("constant", "reduced, constant N", "tab:purple", "v"))
    for ax, (lc, rs) in zip(axes[0], groups.items()):
        ok = [r for r in rs if r.stave_amplitude_m is not None]
        n = [r.speed_rpm for r in ok]
        ax.plot(n, [r.stave_amplitude_m * 1e6 for r in ok], "k-o", label="multibody")
        for key, label, color, marker in kinds:
            amp = [_replay_amplitude(r, key) for r in ok]
            ax.plot(n, np.asarray(amp, dtype=float) * 1e6, marker=marker, color=color, ls="--", label=label)
        ax.set_xlabel("shaft speed n [rpm]")
        ax.set_ylabel("stave amplitude [um]")
        ax.set_title(lcs.label(lc))
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7)
    return fig
