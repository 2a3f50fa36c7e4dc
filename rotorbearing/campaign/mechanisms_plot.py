"""Figures of the load-mechanisms study: the paper's Fig 11 per hypothesis, from saved case summaries.

Every function returns the figure; :func:`plot_fig11_analog` takes ``ax=None``.
"""

from __future__ import annotations

import math

import numpy as np

import rotorbearing.plotting  # noqa: F401  (selects Agg before pyplot is imported)
import matplotlib.pyplot as plt  # noqa: E402
from rotorbearing.campaign import load_case_style as lcs  # noqa: E402
from rotorbearing.plotting import new_axes  # noqa: E402

__all__ = ["plot_fig11_analog", "plot_fig11_grid"]

_SIGNAL = {"housing_a_y": "housing horizontal acceleration", "stave_a": "stave acceleration"}


def _signal_label(summaries):
    names = sorted({s.detection_signal for s in summaries if s.detection_signal})
    return " / ".join(_SIGNAL.get(n, n) for n in names) or "measured signal"


def plot_fig11_analog(summaries, title="", ax=None, legend=True):
    """Friction-band peak of the measured (judged) signal against speed, both loads (paper Fig 11).

    Parameters
    ----------
    summaries : list of FIVCaseSummary
        One hypothesis's cases (every realization); ``measured_band_peak_m_s2`` [m/s^2] is drawn,
        a marker per realization and a line through the median per speed.
    title : str
    ax : matplotlib Axes or None
    legend : bool

    Notes
    -----
    Filled markers: detected by the detection rule on the measured record; open: not detected;
    a black ``+`` on a marker: FIV present at stave level (``fiv_present``). Cases whose record
    was not judged are left out.
    """
    fig, ax = new_axes(ax, figsize=(6.5, 4.2))
    by = {}
    for s in summaries:
        if s.measured_band_peak_m_s2 is not None and math.isfinite(s.measured_band_peak_m_s2):
            by.setdefault(s.load_case, []).append(s)
    for lc, rs in sorted(by.items()):
        rs.sort(key=lambda r: r.speed_rpm)
        st = lcs.style(lc)
        n = np.array([r.speed_rpm for r in rs])
        peak = np.maximum(np.array([r.measured_band_peak_m_s2 for r in rs]), 1e-12)
        det = np.array([bool(r.detected) for r in rs])
        fiv = np.array([bool(r.fiv_present) for r in rs])
        speeds = np.unique(n)  # every realization is a marker; the line joins the medians per speed
        ax.plot(speeds, [np.median(peak[n == v]) for v in speeds], "-", color=st["color"],
                label=lcs.label(lc, short=True))
        ax.plot(n[det], peak[det], st["marker"], color=st["color"], ls="none")
        ax.plot(n[~det], peak[~det], st["marker"], mfc="white", color=st["color"], ls="none")
        ax.plot(n[fiv], peak[fiv], "+", color="k", ms=9, ls="none")
    ax.set_yscale("log")
    ax.set_xlabel("shaft speed n [rpm]")
    ax.set_ylabel("band peak (1.1-1.6 kHz) [m/s^2]")
    ax.set_title(title + (f"\n{_signal_label(summaries)}" if summaries else ""), fontsize=8)
    ax.grid(True, which="both", alpha=0.3)
    if legend:
        ax.plot([], [], "o", color="gray", label="detected (filled) / not (open)")
        ax.plot([], [], "+", color="k", label="FIV at stave level")
        ax.legend(fontsize=6)
    return fig


def plot_fig11_grid(by_hypothesis):
    """One panel of :func:`plot_fig11_analog` per hypothesis (dict name -> (title, summaries)), shared axes."""
    n = len(by_hypothesis)
    cols = min(4, n)
    rows = int(math.ceil(n / cols))
    fig, axes = plt.subplots(rows, cols, figsize=(3.6 * cols, 3.2 * rows), sharex=True, sharey=True,
                             squeeze=False)
    for k, (name, (title, summaries)) in enumerate(by_hypothesis.items()):
        plot_fig11_analog(summaries, title=f"{name}: {title}", ax=axes.flat[k], legend=(k == 0))
    for ax in axes.flat[n:]:
        ax.set_visible(False)
    fig.suptitle("Band peak of the measured signal against speed (paper Fig 11), per hypothesis", fontsize=10)
    fig.tight_layout()
    return fig
