"""Campbell diagram of the shaft model (plot only; data from :func:`rotorbearing.multibody.modes.campbell`)."""

from __future__ import annotations

import rotorbearing.plotting as rbplot  # noqa: I001  (selects the Agg backend first)

import numpy as np

__all__ = ["plot_campbell"]


def plot_campbell(result, ax=None, *, show_torsion=False, paper_range_rpm=(22.0, 141.0)):
    """Plot forward (solid) and backward (dashed) whirl frequencies against speed, with the 1x line.

    Parameters
    ----------
    result : CampbellResult
    ax : matplotlib Axes or None
    show_torsion : bool
        Also draw the (speed-independent) torsional frequencies as dotted lines.
    paper_range_rpm : (float, float) or None
        Shade the speed range of the paper's friction-vibration tests.

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, ax = rbplot.new_axes(ax)
    n = np.asarray(result.speeds_rpm, dtype=float)
    fw, bw = np.asarray(result.forward_hz), np.asarray(result.backward_hz)
    colors = []
    for k in range(fw.shape[1]):
        (line,) = ax.plot(n, fw[:, k], "-", lw=1.5, label="forward whirl" if k == 0 else None)
        colors.append(line.get_color())
        ax.plot(n, bw[:, k], "--", lw=1.0, color=line.get_color(), label="backward whirl" if k == 0 else None)
        ax.annotate(f"B{k + 1}", (n[-1], fw[-1, k]), textcoords="offset points", xytext=(3, -3), fontsize=8)
    top = float(np.nanmax(fw))
    if show_torsion:
        for j, ft in enumerate(np.atleast_1d(result.torsional_hz)):
            ax.axhline(ft, ls=":", color="0.4", lw=1.0, label="torsion" if j == 0 else None)
            top = max(top, float(ft))
    ax.plot(n, n / 60.0, "k-", lw=0.8, label="1x (n / 60)")
    if paper_range_rpm is not None:
        ax.axvspan(*paper_range_rpm, color="0.9", zorder=0, label="paper's test range")
    ax.set_title(f"Campbell diagram ({result.supports}, {result.n_elements} segments)", fontsize=9)
    ax.set_xlabel("shaft speed n [rpm]")
    ax.set_ylabel("frequency [Hz]")
    ax.set_xlim(n.min(), n.max())
    ax.set_ylim(0.0, 1.7 * top)
    ax.legend(fontsize=7, loc="upper left")
    ax.grid(True, lw=0.3)
    # the split is far too small to see on the main axes: show it in an inset
    ins = ax.inset_axes([0.56, 0.66, 0.40, 0.28])
    for k in range(fw.shape[1]):
        ins.plot(n, 1e3 * (fw[:, k] - bw[:, k]), color=colors[k], lw=1.0)
    ins.set_xlabel("n [rpm]", fontsize=6, labelpad=1)
    ins.set_ylabel("f_fw - f_bw [mHz]", fontsize=6, labelpad=1)
    ins.tick_params(labelsize=6)
    ins.set_xlim(n.min(), n.max())
    ins.grid(True, lw=0.3)
    return fig
