"""A result object shared by the reduced model and the multibody model.

Modelled on scipy's ``OdeResult`` (status, message, success) and
python-control's ``TimeResponseData``: arrays plus the parameters and solver
settings that produced them, the package versions, and timing. ``save`` writes a
folder with ``signals.npz`` (arrays) and ``meta.json`` (everything else);
``load`` reads it back.
"""

from __future__ import annotations

import dataclasses
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from rotorbearing.io import load_json, save_json, save_npz, versions

__all__ = ["SimulationResult", "STATUS_SUCCESS", "STATUS_DIVERGENT", "STATUS_FAILED", "Timer"]

STATUS_SUCCESS = "success"
STATUS_DIVERGENT = "divergent"
STATUS_FAILED = "failed"


def pandas_frame(columns, backend):
    """A pandas DataFrame of ``columns`` (name -> 1-D data) for ``backend`` "auto" or "pandas", else None.

    ``"auto"`` returns None when pandas cannot be imported (the caller then builds its own
    table); ``"pandas"`` raises ImportError then.
    """
    if backend not in ("auto", "pandas"):
        return None
    try:
        import pandas as pd
    except ImportError:
        if backend == "pandas":
            raise ImportError("to_frame(backend='pandas') needs pandas: pip install pandas") from None
        return None
    return pd.DataFrame(columns)


@dataclass
class SimulationResult:
    """Time histories and provenance of one simulation.

    Attributes
    ----------
    t : ndarray, shape (n,)
        Sample times [s].
    signals : dict of str -> ndarray
        Recorded signals; first axis is time.
    units : dict of str -> str
        Unit of every signal (``"m"``, ``"N"``, ``"dimensionless"`` ...).
    status : str
        ``"success"``, ``"divergent"`` or ``"failed"``.
    message : str
        Human-readable explanation of the status.
    t_fail : float or None
        Time [s] at which the run diverged or failed.
    params : dict
        The parameters (as plain data) that produced the run.
    settings : dict
        Solver settings.
    info : dict
        Derived scalars (e.g. Floquet multipliers, timing).
    wall_time_s : float
        Wall-clock time of the run [s].
    versions : dict
        Package versions.
    final_state : RunState or None
        The multibody run's final state (:mod:`rotorbearing.multibody.run_state`), from which a
        following run may start; not saved, not part of equality.
    """

    t: np.ndarray
    signals: dict
    units: dict
    status: str = STATUS_SUCCESS
    message: str = ""
    t_fail: float | None = None
    params: dict = field(default_factory=dict)
    settings: dict = field(default_factory=dict)
    info: dict = field(default_factory=dict)
    wall_time_s: float = 0.0
    versions: dict = field(default_factory=versions)
    final_state: object = field(default=None, repr=False, compare=False)

    @property
    def success(self) -> bool:
        """True when the run reached its end time."""
        return self.status == STATUS_SUCCESS

    def __getitem__(self, name):
        return self.signals[name]

    def columns(self) -> dict:
        """The signals as flat columns: a dict of 1-D arrays keyed ``"<name> [<unit>]"``.

        The first column is ``"t [s]"``. A signal with more than one component per
        sample (e.g. ``normal_force``, shape (n, n_segments)) becomes one column per
        component, ``"normal_force[0] [N]"``, ``"normal_force[1] [N]"``, ...; components
        of higher-dimensional signals are numbered in C order. Pure numpy, no copy of
        one-dimensional signals.

        Returns
        -------
        dict of str -> ndarray, shape (n,)
        """
        cols = {"t [s]": np.asarray(self.t, dtype=float)}
        for name, arr in self.signals.items():
            arr = np.asarray(arr)
            unit = self.units.get(name, "")
            if arr.ndim == 1:
                cols[f"{name} [{unit}]"] = arr
            else:
                flat = arr.reshape(arr.shape[0], -1)
                for j in range(flat.shape[1]):
                    cols[f"{name}[{j}] [{unit}]"] = flat[:, j]
        return cols

    def to_frame(self, backend="auto"):
        """The signals as a table, one row per sample time.

        Parameters
        ----------
        backend : {"auto", "pandas", "numpy"}
            ``"pandas"``: a ``pandas.DataFrame`` (pandas is not a dependency of this
            package; ImportError when it is not installed). ``"numpy"``: a numpy
            structured array. ``"auto"`` (default): pandas when it can be imported,
            else numpy. Both are indexed by column name the same way
            (``frame["t [s]"]``) and have the columns of :meth:`columns`, in order.

        Returns
        -------
        pandas.DataFrame or numpy.ndarray (structured)
            The DataFrame has a default integer index and ``"t [s]"`` as its first
            column, so that the two kinds hold identical columns.

        Raises
        ------
        ParameterError
            ``backend`` is not one of the three names.
        """
        from rotorbearing._validation import check_choice

        check_choice("backend", backend, ("auto", "pandas", "numpy"))
        cols = self.columns()
        frame = pandas_frame(cols, backend)
        if frame is not None:
            return frame
        n = len(self.t)
        frame = np.empty(n, dtype=[(name, np.asarray(c).dtype) for name, c in cols.items()])
        for name, c in cols.items():
            frame[name] = c
        return frame

    def to_dataframe(self):
        """Return the signals as a pandas DataFrame indexed by time (needs pandas).

        Same columns as :meth:`columns` without ``"t [s]"``, which becomes the index.
        """
        import pandas as pd

        cols = self.columns()
        t = cols.pop("t [s]")
        return pd.DataFrame(cols, index=pd.Index(t, name="t [s]"))

    def plot(self, names=None, *, components=None, ax=None):
        """Plot signals against time (matplotlib, Agg; the figure is returned, not shown).

        Parameters
        ----------
        names : str or sequence of str, optional
            Signals to plot, one axes each (default: the first signal). Unknown names
            raise ParameterError listing the available ones.
        components : sequence of int, optional
            For multi-component signals (e.g. one column per bearing segment), the
            components to draw (default: all).
        ax : matplotlib Axes, optional
            Draw a single signal into this axes.

        Returns
        -------
        matplotlib.figure.Figure
        """
        from rotorbearing._validation import ParameterError
        from rotorbearing.plotting import new_axes, plt

        if names is None:
            names = list(self.signals)[:1]
        elif isinstance(names, str):
            names = [names]
        names = list(names)
        if not names:
            raise ParameterError("plot: the result has no signals to plot")
        unknown = [n for n in names if n not in self.signals]
        if unknown:
            raise ParameterError(f"plot: unknown signal(s) {unknown}; available: {sorted(self.signals)}")
        if ax is not None and len(names) != 1:
            raise ParameterError(f"plot: ax is for one signal, got {len(names)} names")
        if ax is not None:
            fig, axes = new_axes(ax)[0], [ax]
        else:
            fig, axes = plt.subplots(len(names), 1, figsize=(7.0, 2.4 * len(names) + 0.6), sharex=True,
                                     squeeze=False)
            axes = list(axes[:, 0])
        for a, name in zip(axes, names):
            arr = np.asarray(self.signals[name])
            flat = arr.reshape(arr.shape[0], -1)
            idx = range(flat.shape[1]) if components is None else components
            for j in idx:
                label = name if flat.shape[1] == 1 else f"{name}[{j}]"
                a.plot(self.t, flat[:, j], lw=0.8, label=label)
            a.set_ylabel(f"{name} [{self.units.get(name, '')}]")
            if flat.shape[1] > 1:
                a.legend(fontsize="small", ncol=min(flat.shape[1], 4))
        axes[-1].set_xlabel("t [s]")
        if self.status != STATUS_SUCCESS:
            axes[0].set_title(f"{self.status}: {self.message}", fontsize="small")
        return fig

    def meta(self) -> dict:
        """Everything but the arrays, as plain data."""
        d = {f.name: getattr(self, f.name) for f in dataclasses.fields(self)}
        d.pop("t")
        d.pop("signals")
        d.pop("final_state")
        d["success"] = self.success
        return d

    def save(self, folder) -> Path:
        """Write ``signals.npz`` and ``meta.json`` into ``folder`` (atomically, each file)."""
        folder = Path(folder)
        save_npz(folder / "signals.npz", t=self.t, **self.signals)
        save_json(folder / "meta.json", self.meta())
        return folder

    @classmethod
    def load(cls, folder) -> "SimulationResult":
        """Read a result written by :meth:`save`."""
        folder = Path(folder)
        meta = load_json(folder / "meta.json")
        meta.pop("success", None)
        with np.load(folder / "signals.npz") as data:
            t = data["t"]
            signals = {k: data[k] for k in data.files if k != "t"}
        return cls(t=t, signals=signals, **meta)


class Timer:
    """Context manager measuring wall-clock time [s] in ``.elapsed``."""

    def __enter__(self):
        self._t0 = time.perf_counter()
        self.elapsed = 0.0
        return self

    def __exit__(self, *exc):
        self.elapsed = time.perf_counter() - self._t0
        return False
