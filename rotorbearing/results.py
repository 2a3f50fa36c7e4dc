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

    @property
    def success(self) -> bool:
        """True when the run reached its end time."""
        return self.status == STATUS_SUCCESS

    def __getitem__(self, name):
        return self.signals[name]

    def to_dataframe(self):
        """Return the signals as a pandas DataFrame indexed by time (needs pandas)."""
        import pandas as pd

        cols = {}
        for name, arr in self.signals.items():
            arr = np.asarray(arr)
            if arr.ndim == 1:
                cols[f"{name} [{self.units.get(name, '')}]"] = arr
            else:
                for j in range(arr.shape[1]):
                    cols[f"{name}[{j}] [{self.units.get(name, '')}]"] = arr[:, j]
        return pd.DataFrame(cols, index=pd.Index(self.t, name="t [s]"))

    def meta(self) -> dict:
        """Everything but the arrays, as plain data."""
        d = {f.name: getattr(self, f.name) for f in dataclasses.fields(self)}
        d.pop("t")
        d.pop("signals")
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
