"""Figures of the A-w regime map (data from :func:`rotorbearing.reduced.regime_map.compute_regime_map`)."""

from __future__ import annotations

import rotorbearing.plotting as rbplot  # noqa: I001  (selects the Agg backend first)

import numpy as np
from matplotlib.colors import BoundaryNorm, ListedColormap

from rotorbearing.reduced.regime_map import MAP_REGIMES, REGIMES

__all__ = ["plot_largest_modulus", "plot_regimes", "plot_regime_map"]

#: Colour of each regime of :data:`MAP_REGIMES`.
_REGIME_COLOURS = ("#4c72b0", "#55a868", "#dddddd", "#c44e52")


def _decorate(ax, rmap, label_tongues=True):
    p = rmap.params.model
    ax.set_xlabel("w [rad/s]")
    ax.set_ylabel(f"A [m]  (K_b = {p.k_b:g} N/m)")
    qk = abs(p.q_s * p.k_b)
    if qk > 0:
        sec = ax.secondary_yaxis("right", functions=(lambda a: a * qk, lambda e: e / qk))
        sec.set_ylabel("|q_s| K_b A [N s/m]")
    if label_tongues:
        wn = p.natural_frequency_rad_s
        for j in sorted(int(t) for t in np.unique(rmap.tongue) if t > 0):
            wc = 2.0 * wn / j
            if rmap.omega_rad_s[0] <= wc <= rmap.omega_rad_s[-1]:
                ax.axvline(wc, color="0.4", lw=0.5, ls=":")
                ax.text(wc, 0.02, f"j={j}", transform=ax.get_xaxis_transform(), ha="center", va="bottom",
                        fontsize=7, color="0.2", rotation=90)


def plot_largest_modulus(rmap, ax=None, *, vmax=None):
    """``log10 max|mu|`` over the grid with the stability boundary ``max|mu| = 1 + tol``.

    Parameters
    ----------
    rmap : RegimeMap
    ax : matplotlib Axes or None
    vmax : float or None
        Upper colour limit of ``log10 max|mu|`` (default: the data maximum).

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, ax = rbplot.new_axes(ax, figsize=(7.0, 4.5))
    growth = np.log10(np.maximum(rmap.largest_modulus, 1e-300))
    top = float(growth.max()) if vmax is None else vmax
    mesh = ax.pcolormesh(rmap.omega_rad_s, rmap.amplitude, growth, shading="nearest", cmap="magma_r",
                         vmin=min(0.0, float(growth.min())), vmax=max(top, 1e-12))
    fig.colorbar(mesh, ax=ax, pad=0.12, label="log10 max|mu| [-]")
    if np.any(rmap.stable) and not np.all(rmap.stable):
        ax.contour(rmap.omega_rad_s, rmap.amplitude, rmap.stable.astype(float), levels=[0.5],
                   colors="tab:cyan", linewidths=0.8)
    _decorate(ax, rmap)
    ax.set_title(f"largest Floquet multiplier, c_mean = {rmap.params.model.c_mean:g} N s/m")
    return fig


def plot_regimes(rmap, ax=None):
    """Regime of every grid point (colours by :data:`MAP_REGIMES`).

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, ax = rbplot.new_axes(ax, figsize=(7.0, 4.5))
    cmap = ListedColormap(_REGIME_COLOURS)
    norm = BoundaryNorm(np.arange(len(MAP_REGIMES) + 1) - 0.5, cmap.N)
    # codes (indices into REGIMES) -> positions in MAP_REGIMES, so the colour bar lists only the map's regimes
    pos = np.full(len(REGIMES), -1, dtype=np.int8)
    for i, name in enumerate(MAP_REGIMES):
        pos[REGIMES.index(name)] = i
    mesh = ax.pcolormesh(rmap.omega_rad_s, rmap.amplitude, pos[rmap.regime], shading="nearest", cmap=cmap,
                         norm=norm)
    cb = fig.colorbar(mesh, ax=ax, pad=0.12, ticks=np.arange(len(MAP_REGIMES)))
    cb.ax.set_yticklabels(list(MAP_REGIMES))
    _decorate(ax, rmap)
    ax.set_title("regime (Floquet rules, see rotorbearing.reduced.regime_map)")
    return fig


def plot_regime_map(rmap):
    """Two panels: the largest multiplier (with the stability boundary) and the regimes.

    Returns
    -------
    matplotlib.figure.Figure
    """
    import matplotlib.pyplot as plt

    fig, (a1, a2) = plt.subplots(2, 1, figsize=(7.5, 9.0), sharex=True)
    plot_largest_modulus(rmap, a1)
    plot_regimes(rmap, a2)
    a1.set_xlabel("")
    fig.tight_layout()
    return fig
