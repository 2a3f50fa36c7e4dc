"""Figure of a stability scan: growth rate and frequency of the least stable modes against speed."""

from __future__ import annotations

import numpy as np

__all__ = ["plot_scan"]

_MARKERS = {"negative damping": "v", "mode coupling": "D", "stable": "o", "": "o"}


def plot_scan(scans, *, n_modes=12, ax=None):
    """Growth rate [1/s] and damped frequency [Hz] of the ``n_modes`` least stable modes per speed.

    Parameters
    ----------
    scans : sequence of StabilityScan
        One per load case (one colour each).
    n_modes : int
        Modes per speed.
    ax : sequence of two matplotlib Axes, optional

    Returns
    -------
    matplotlib.figure.Figure
        Top: growth rate against speed (symlog; marker = mechanism, x = the stave-only estimate);
        bottom: frequency against speed (filled: unstable).
    """
    import rotorbearing.plotting  # noqa: F401  (Agg)
    import matplotlib.pyplot as plt

    if ax is None:
        fig, ax = plt.subplots(2, 1, figsize=(7.0, 7.0), sharex=True)
    fig = ax[0].figure
    for c, scan in enumerate(scans):
        colour = f"C{c}"
        dx = (c - 0.5 * (len(scans) - 1)) * 1.5  # side by side per load [rpm]
        for p in scan.points:
            m = p.modes
            x = p.speed_rpm + dx
            k = min(int(n_modes), m.n_modes)
            for j in range(k):
                unstable = m.growth_rate_1_s[j] > scan.unstable_tol_1_s
                mk = _MARKERS.get(m.mechanism[j], "o")
                face = colour if unstable else "none"
                ax[0].plot(x, m.growth_rate_1_s[j], mk, mec=colour, mfc=face, ms=5)
                if m.frequency_hz[j] > 0.0:
                    ax[1].plot(x, m.frequency_hz[j], mk, mec=colour, mfc=face, ms=5)
            ax[0].plot(x, np.max(p.stave_only_growth_1_s), "x", color=colour, ms=8)
        ax[0].plot([], [], "s", color=colour, label=f"{scan.load_case}")
    ax[0].plot([], [], "v", color="k", mfc="none", label="negative damping")
    ax[0].plot([], [], "D", color="k", mfc="none", label="mode coupling")
    ax[0].plot([], [], "x", color="k", label="stave-only -(c + N dmu/dv)/(2m), max")
    ax[0].axhline(0.0, color="0.5", lw=0.8)
    ax[0].set_yscale("symlog", linthresh=1.0)
    ax[0].set_ylabel("growth rate Re(lambda) [1/s]")
    ax[0].legend(fontsize=7, loc="best")
    ax[1].set_yscale("log")
    ax[1].set_ylabel("damped frequency [Hz]")
    ax[1].set_xlabel("shaft speed [rpm] (load cases side by side, 1.5 rpm apart)")
    ax[0].set_title("least stable complex modes of the linearised model (filled: unstable)", fontsize=9)
    fig.tight_layout()
    return fig
