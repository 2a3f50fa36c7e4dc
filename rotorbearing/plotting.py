"""Shared plotting helpers (Agg backend, no windows).

Every plot function in the package takes ``ax=None`` and returns the figure; no
function here calls ``plt.show()``.
"""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def new_axes(ax=None, *, figsize=(6.0, 4.0)):
    """Return ``(fig, ax)``: the given axes and its figure, or a new pair."""
    if ax is not None:
        return ax.figure, ax
    fig, ax = plt.subplots(figsize=figsize)
    return fig, ax
