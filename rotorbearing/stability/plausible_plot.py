"""Figures of the plausible-space study: Sobol indices, Morris screening, onset speeds per load."""

from __future__ import annotations

import numpy as np

__all__ = ["plot_sobol", "plot_morris", "plot_onsets"]


def _tables(indices):
    return {k: v for k, v in indices.items() if "constant" not in v}


def plot_sobol(sobol, ax=None):
    """S1 and ST [-] with their 95 % half-widths per parameter, one panel per (non-constant) output.

    Parameters
    ----------
    sobol : dict
        output -> parameter -> {"S1", "S1_ci95", "ST", "ST_ci95"} (the study's summary).

    Returns
    -------
    matplotlib.figure.Figure
    """
    import rotorbearing.plotting  # noqa: F401  (Agg)
    import matplotlib.pyplot as plt

    tabs = _tables(sobol)
    n = max(len(tabs), 1)
    if ax is None:
        fig, ax = plt.subplots(n, 1, figsize=(8.0, 2.6 * n), squeeze=False)
        ax = ax[:, 0]
    fig = ax[0].figure
    for a, (name, t) in zip(ax, tabs.items()):
        pars = list(t)
        x = np.arange(len(pars))
        a.bar(x - 0.2, [t[p]["S1"] for p in pars], 0.4, yerr=[t[p]["S1_ci95"] for p in pars], label="S1", capsize=2)
        a.bar(x + 0.2, [t[p]["ST"] for p in pars], 0.4, yerr=[t[p]["ST_ci95"] for p in pars], label="ST", capsize=2)
        a.set_xticks(x, [p.replace("_", " ") for p in pars], rotation=30, ha="right", fontsize=7)
        a.set_ylabel("Sobol index [-]")
        a.set_title(name, fontsize=9)
        a.legend(fontsize=7)
    if not tabs:
        ax[0].text(0.5, 0.5, "every output constant over the sample", ha="center", transform=ax[0].transAxes)
    fig.tight_layout()
    return fig


def plot_morris(morris, ax=None):
    """Morris mu* against sigma per parameter [output units], one panel per (non-constant) output."""
    import rotorbearing.plotting  # noqa: F401  (Agg)
    import matplotlib.pyplot as plt

    tabs = _tables(morris)
    n = max(len(tabs), 1)
    if ax is None:
        fig, ax = plt.subplots(1, n, figsize=(4.2 * n, 3.8), squeeze=False)
        ax = ax[0]
    fig = ax[0].figure
    for a, (name, t) in zip(ax, tabs.items()):
        for p, v in t.items():
            a.errorbar(v["mu_star"], v["sigma"], xerr=v["mu_star_ci95"], fmt="o", ms=4)
            a.annotate(p.replace("_", " "), (v["mu_star"], v["sigma"]), fontsize=6)
        a.set_xlabel("mu* (output units)")
        a.set_ylabel("sigma (output units)")
        a.set_title(name, fontsize=9)
    fig.tight_layout()
    return fig


def plot_onsets(onset_zero_rpm, onset_loaded_rpm, ax=None):
    """Stave-mode onset speed [rpm] at 0.2 MPa against zero load, one dot per point (above the
    diagonal: the load raises the onset, i.e. widens the unstable range)."""
    import rotorbearing.plotting  # noqa: F401  (Agg)
    import matplotlib.pyplot as plt

    if ax is None:
        fig, ax = plt.subplots(figsize=(5.0, 4.6))
    fig = ax.figure
    z, l = np.asarray(onset_zero_rpm), np.asarray(onset_loaded_rpm)
    ax.plot(z, l, ".", ms=3, alpha=0.4)
    lim = [min(z.min(), l.min()) - 5.0, max(z.max(), l.max()) + 5.0]
    ax.plot(lim, lim, "k-", lw=0.8)
    ax.set_xlabel("stave-mode onset speed, zero load [rpm]")
    ax.set_ylabel("stave-mode onset speed, 0.2 MPa [rpm]")
    ax.set_title("onset speeds (censored to 22-141 rpm)", fontsize=9)
    fig.tight_layout()
    return fig
