"""Figure of stability maps: the largest growth rate over speed x parameter, one panel per load case."""

from __future__ import annotations

import numpy as np

__all__ = ["plot_maps"]


def plot_maps(maps, *, fields=("stave_growth_1_s", "shaft_growth_1_s"), log_values=None, ax=None):
    """Largest growth rates [1/s] (symmetric log colour) over speed [rpm] x parameter, per load case.

    Parameters
    ----------
    maps : sequence of StabilityMap
        One per load case (one column each), same parameter.
    fields : sequence of str
        Growth fields of :data:`rotorbearing.stability.maps.POINT_FIELDS`, one row each (default:
        the stave modes, the shaft modes).
    log_values : bool, optional
        Log parameter axis (default: when the values span more than a decade and are positive).
    ax : 2-D array of matplotlib Axes (len(fields), len(maps)), optional

    Returns
    -------
    matplotlib.figure.Figure
        Colour: growth rate; black line: the stability boundary (growth = the unstable
        tolerance); white dots: the stave-mode onset speed of every value.
    """
    import rotorbearing.plotting  # noqa: F401  (Agg)
    import matplotlib.pyplot as plt
    from matplotlib.colors import SymLogNorm

    maps = list(maps)
    if ax is None:
        fig, ax = plt.subplots(len(fields), len(maps), figsize=(4.6 * len(maps), 3.6 * len(fields)), squeeze=False,
                               sharex=True, sharey=True)
    fig = ax[0][0].figure
    vmax = max(float(np.nanmax(np.abs(np.where(np.isfinite(m.data[f]), m.data[f], 0.0)))) for m in maps for f in fields)
    norm = SymLogNorm(linthresh=1.0, vmin=-max(vmax, 1.0), vmax=max(vmax, 1.0))
    for r, fname in enumerate(fields):
        for a, m in zip(ax[r], maps):
            g = np.where(np.isfinite(m.data[fname]), m.data[fname], np.nan)
            x, y = m.speeds_rpm, m.values
            mesh = a.pcolormesh(x, y, g, norm=norm, cmap="RdBu_r", shading="nearest")
            if g.shape[0] > 1 and g.shape[1] > 1 and np.nanmin(g) < m.unstable_tol_1_s < np.nanmax(g):
                a.contour(x, y, g - m.unstable_tol_1_s, levels=[0.0], colors="k", linewidths=1.2)
            if fname == "stave_growth_1_s":
                a.plot(m.onset_speed_rpm(), y, "o", mfc="w", mec="k", ms=4, label="stave-mode onset speed")
                a.legend(fontsize=7, loc="best")
            a.set_title(f"{m.load_case or 'load case'}: {fname.replace('_1_s', '')} [1/s]", fontsize=9)
            lg = log_values if log_values is not None else bool(np.all(y > 0) and y.max() > 10.0 * y.min())
            if lg:
                a.set_yscale("log")
        ax[r][0].set_ylabel(maps[0].parameter)
    for a in ax[-1]:
        a.set_xlabel("shaft speed [rpm]")
    fig.colorbar(mesh, ax=[a for row in ax for a in row], label="growth rate Re(lambda) [1/s] (red: unstable)")
    return fig
