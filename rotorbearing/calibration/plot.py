"""Figure of the calibration: bearing-level friction coefficient against Table 1, with the FIV regime per speed."""

from __future__ import annotations

import numpy as np

from rotorbearing.plotting import new_axes, plt

__all__ = ["plot_mu_b_against_table1"]


def _finite(values):
    return np.array([np.nan if v is None else float(v) for v in values], dtype=float)


def plot_mu_b_against_table1(rows, *, ax=None, tolerance=0.02):
    """mu_b(v) of the calibrated model against Table 1 (top) and the FIV regime per speed (bottom).

    Parameters
    ----------
    rows : sequence of dict
        One per speed with ``speed_rpm`` [rpm], ``table1`` [-], ``stave_level_mu_b`` [-],
        ``multibody_mu_b`` [-] (None if not run), optionally ``multibody_mu_b_ci95`` ([lo, hi] [-]),
        ``stave_amplitude_um`` [um] (multibody, analysed stave) and ``stick_fraction`` [-] (multibody,
        force-weighted over the segments), None allowed.
    ax : matplotlib Axes, optional
        The top axes; the regime panel is added below it in a new figure when None.
    tolerance : float
        Half-width of the band drawn around Table 1 [-].

    Returns
    -------
    matplotlib.figure.Figure
    """
    if ax is None:
        fig, (ax, ax2) = plt.subplots(2, 1, figsize=(6.5, 6.0), sharex=True, height_ratios=(3, 2))
    else:
        fig, ax = new_axes(ax)
        ax2 = None
    n = _finite([r["speed_rpm"] for r in rows])
    tab = _finite([r["table1"] for r in rows])
    ax.fill_between(n, tab - tolerance, tab + tolerance, color="0.85", label=f"Table 1 +- {tolerance:g}")
    ax.plot(n, tab, "ko-", label="Table 1 (rig, 0.2 MPa)")
    ax.plot(n, _finite([r["stave_level_mu_b"] for r in rows]), "s--", color="tab:blue",
            label="stave level, eq. (1) of calibration.joint")
    mb = _finite([r["multibody_mu_b"] for r in rows])
    ci = [r.get("multibody_mu_b_ci95") or (None, None) for r in rows]
    lo, hi = _finite([c[0] for c in ci]), _finite([c[1] for c in ci])
    yerr = np.vstack([np.where(np.isfinite(lo), mb - lo, 0.0), np.where(np.isfinite(hi), hi - mb, 0.0)])
    ax.errorbar(n, mb, yerr=yerr, fmt="D-", color="tab:red", capsize=3,
                label="multibody $\\mu_b$ (staves free, drive train; 95 % interval)")
    ax.set_ylabel("bearing friction coefficient $\\mu_b$ [-]")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    if ax2 is not None:
        ax2.plot(n, _finite([r["stave_amplitude_um"] for r in rows]), "D-", color="tab:red")
        ax2.set_ylabel("stave amplitude [$\\mu$m]", color="tab:red")
        ax2.set_xlabel("shaft speed [rpm]")
        ax3 = ax2.twinx()
        ax3.plot(n, _finite([r["stick_fraction"] for r in rows]), "o:", color="tab:green")
        ax3.set_ylabel("stick fraction [-]", color="tab:green")
        ax3.set_ylim(0.0, 1.0)
        ax2.grid(alpha=0.3)
    else:
        ax.set_xlabel("shaft speed [rpm]")
    return fig
