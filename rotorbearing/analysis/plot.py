"""Plots of time histories, phase portraits, Poincare sets and spectra.

Every function takes ``ax=None`` (a new figure is made) and returns the figure;
axis labels carry units and default to SI (``"t [s]"`` ...), so pass the right
ones when the signal is not a displacement in metres.
"""

from __future__ import annotations

import rotorbearing.plotting  # noqa: F401  (selects the Agg backend first)

import numpy as np

from rotorbearing._validation import ParameterError
from rotorbearing.plotting import new_axes

__all__ = ["plot_time_history", "plot_phase", "plot_poincare", "plot_spectrum"]


def _need_label(name, value):
    if not isinstance(value, str) or "[" not in value or "]" not in value:
        raise ParameterError(f"{name} = {value!r} must be a label with its unit in brackets, e.g. 'x [m]'")
    return value


def plot_time_history(t, x, ax=None, xlabel="t [s]", ylabel="x [m]", label=None, **line_kw):
    """Line plot of ``x(t)``; returns the figure."""
    _need_label("xlabel", xlabel), _need_label("ylabel", ylabel)
    fig, ax = new_axes(ax)
    ax.plot(np.asarray(t), np.asarray(x), label=label, **line_kw)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    if label is not None:
        ax.legend()
    return fig


def plot_phase(x, v, ax=None, xlabel="x [m]", ylabel="v [m/s]", label=None, **line_kw):
    """Phase portrait ``v`` against ``x``; returns the figure."""
    _need_label("xlabel", xlabel), _need_label("ylabel", ylabel)
    fig, ax = new_axes(ax)
    line_kw.setdefault("lw", 0.6)
    ax.plot(np.asarray(x), np.asarray(v), label=label, **line_kw)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    if label is not None:
        ax.legend()
    return fig


def plot_poincare(points, ax=None, xlabel="x [m]", ylabel="v [m/s]", columns=(0, 1), label=None, **scatter_kw):
    """Scatter of Poincare points (columns ``columns`` of an (n, d) array); returns the figure."""
    P = np.asarray(points, dtype=float)
    if P.ndim != 2 or P.shape[1] <= max(columns):
        raise ParameterError(f"points must be an (n, d) array with d > {max(columns)}, got shape {P.shape}")
    _need_label("xlabel", xlabel), _need_label("ylabel", ylabel)
    fig, ax = new_axes(ax)
    scatter_kw.setdefault("s", 4)
    ax.scatter(P[:, columns[0]], P[:, columns[1]], label=label, **scatter_kw)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    if label is not None:
        ax.legend()
    return fig


def plot_spectrum(f, a, ax=None, logy=True, marks=None, band=None, xlabel="f [Hz]", ylabel="amplitude [m]",
                  label=None, **line_kw):
    """Amplitude spectrum; returns the figure.

    Parameters
    ----------
    f, a : array_like
        Frequencies [Hz] and amplitudes (from
        :func:`rotorbearing.analysis.spectrum.amplitude_spectrum`).
    logy : bool
        Logarithmic amplitude axis.
    marks : sequence of float or of (float, float), optional
        Frequencies [Hz] to mark with vertical dotted lines, or ``(f, a)``
        peaks (e.g. from ``dominant_frequencies``) to mark with points.
    band : (float, float), optional
        Frequency band [Hz] to shade (e.g. the friction region 1.1-1.6 kHz).
    """
    _need_label("xlabel", xlabel), _need_label("ylabel", ylabel)
    fig, ax = new_axes(ax)
    f = np.asarray(f, dtype=float)
    a = np.asarray(a, dtype=float)
    if logy:
        pos = a[a > 0]
        floor = pos.min() if pos.size else 1e-300
        ax.semilogy(f, np.maximum(a, floor), label=label, **line_kw)
    else:
        ax.plot(f, a, label=label, **line_kw)
    if band is not None:
        ax.axvspan(float(band[0]), float(band[1]), color="0.85", zorder=0)
    for mk in marks or ():
        if np.ndim(mk) == 0:
            ax.axvline(float(mk), ls=":", color="k", lw=0.8)
        else:
            ax.plot([mk[0]], [mk[1]], "o", mfc="none", color="C3")
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    if label is not None:
        ax.legend()
    return fig
