"""Figures of the friction laws against Table 1 (no I/O; save with rotorbearing.io.save_figure)."""

from __future__ import annotations

import rotorbearing.plotting  # noqa: F401  (selects the Agg backend first)

import matplotlib.pyplot as plt
import numpy as np

from rotorbearing._validation import ParameterError
from rotorbearing.friction.table import Table1
from rotorbearing.units import rpm_to_surface_speed, surface_speed_to_rpm

__all__ = ["plot_fits"]

_STYLES = {
    "paper_eq8": dict(color="tab:red", ls="--"),
    "quadratic_rpm": dict(color="tab:orange", ls="-"),
    "quadratic_m_s": dict(color="tab:olive", ls=":", lw=2.5),
    "stribeck": dict(color="tab:blue", ls="-"),
    "stribeck_viscous": dict(color="tab:cyan", ls="-."),
    "pchip": dict(color="tab:gray", ls="-", lw=1.0),
}


def _as_law(item):
    return getattr(item, "law", item)


def plot_fits(table: Table1, fits: dict, ax=None, *, slope_panel=False, n_points=400):
    """Table 1 and friction-law curves mu(v).

    Parameters
    ----------
    table : Table1
    fits : dict of str -> FitReport or FrictionLaw
        Curves to draw, keyed by name (e.g. the output of
        :func:`rotorbearing.friction.fit.fit_all`).
    ax : matplotlib Axes, optional
        Axes for the mu(v) panel; only allowed without ``slope_panel``.
    slope_panel : bool
        Add a second panel with the slope d mu / d n [1/rpm] of each law and the paper's
        slope column (symmetric-log scale: the slopes span 2e-5 to 1e-2 and change sign).
    n_points : int
        Points per curve.

    Returns
    -------
    matplotlib.figure.Figure
        x axis "sliding speed v [m/s]" with a secondary axis in rpm on top; y axis
        "friction coefficient mu [-]".
    """
    if slope_panel and ax is not None:
        raise ParameterError("ax: cannot be given together with slope_panel=True (the figure has two panels)")
    if slope_panel:
        fig, (ax, ax_s) = plt.subplots(2, 1, figsize=(7.0, 7.5), sharex=True)
    else:
        fig, ax = rotorbearing.plotting.new_axes(ax, figsize=(7.0, 4.5))
        ax_s = None
    d = table.diameter_m
    lo, hi = table.range_m_s
    v = np.linspace(0.5 * lo, 1.05 * hi, n_points)
    for name, item in fits.items():
        law = _as_law(item)
        style = _STYLES.get(name, {})
        label = name
        rms = getattr(item, "rms", None)
        if rms is not None:
            label = f"{name} (rms {rms:.4f})"
        ax.plot(v, law.mu(v), label=label, **style)
        if ax_s is not None:
            ax_s.plot(v, law.dmu_dv(v) * float(rpm_to_surface_speed(1.0, d)), label=name, **style)
    ax.plot(table.v_m_s, table.mu, "ko", ms=5, label="Table 1", zorder=5)
    ax.set_ylabel("friction coefficient mu [-]")
    ax.set_xlim(0.0, 1.05 * hi)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    top = ax.secondary_xaxis(
        "top",
        functions=(lambda x: surface_speed_to_rpm(x, d), lambda n: rpm_to_surface_speed(n, d)),
    )
    top.set_xlabel("shaft speed n [rpm]")
    if ax_s is None:
        ax.set_xlabel("sliding speed v [m/s]")
    else:
        ok = np.isfinite(table.slope_per_rpm)
        ax_s.plot(table.v_m_s[ok], table.slope_per_rpm[ok], "ks", ms=5, label="Table 1 slope column", zorder=5)
        ax_s.axhline(0.0, color="k", lw=0.5)
        ax_s.set_yscale("symlog", linthresh=1e-5)
        ax_s.set_ylabel("slope d mu / d n [1/rpm]")
        ax_s.set_xlabel("sliding speed v [m/s]")
        ax_s.grid(True, alpha=0.3)
        ax_s.legend(fontsize=8)
    return fig
