"""The typed result of one case: its FIV summary, the spec that made it, and its signals.

In the style of python-control's ``TimeResponseData``: named fields with units in their names
(those of :class:`~rotorbearing.fiv.summary.FIVCaseSummary`, read through the result:
``result.detected``, ``result.band_peak_m_s2``), ``to_frame()`` for a table, ``to_dict()`` /
``from_dict()`` for JSON and ``save()`` / ``load()`` for a folder. The spec travels with the result
(``to_dict()["spec"]``), so a stored result says which parameters and settings produced it.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from rotorbearing.case.spec import CaseSpec
from rotorbearing.fiv.summary import FIVCaseSummary

__all__ = ["CaseResult", "RESULT_FILE", "SIGNALS_FILE"]

#: File names of :meth:`CaseResult.save`.
RESULT_FILE, SIGNALS_FILE = "case.json", "signals.npz"


@dataclass(frozen=True)
class CaseResult:
    """Outcome of :func:`rotorbearing.case.run_case`.

    Attributes
    ----------
    spec : CaseSpec
        What was run.
    summary : FIVCaseSummary
        The verdicts and metrics, units in the field names (``fiv_present``, ``detected``,
        ``band_peak_m_s2``, ``detection_prominence_db``, ...); each is also an attribute of the
        result itself (``result.detected``).
    signals : dict of str -> ndarray, or None
        The signals the figures need (``t`` [s], ``bearing_acceleration`` [m/s^2],
        ``normal_force_segment`` [N], ``measured_t``, ``measured_acceleration``, ...); None when a
        run did not succeed or the result was loaded without them. Not part of equality.
    run, reference_run : SimulationResult or None
        The model's run and its constant-friction reference, every recorded signal, when
        ``spec.outputs.keep_runs``; else None (and ``reference_run`` None without the reference).
        Neither saved nor part of equality.
    final_state : RunState or None
        The model run's final state (:mod:`rotorbearing.multibody.run_state`): where the next
        speed of a run-down starts. Neither saved nor part of equality.
    """

    spec: CaseSpec
    summary: FIVCaseSummary
    signals: dict | None = field(default=None, repr=False, compare=False)
    run: object | None = field(default=None, repr=False, compare=False)
    reference_run: object | None = field(default=None, repr=False, compare=False)
    final_state: object | None = field(default=None, repr=False, compare=False)

    def __getattr__(self, name):
        # only called for names that are not attributes of the result: the summary's fields
        summary = self.__dict__.get("summary")
        if summary is None or name.startswith("_") or not hasattr(summary, name):
            raise AttributeError(f"{type(self).__name__!r} object has no attribute {name!r}")
        return getattr(summary, name)

    @property
    def success(self) -> bool:
        """The runs (the model and, if ``spec.outputs.reference``, its constant-friction reference) succeeded
        and the case was judged (``fiv_present`` set; without the reference: the metrics computed)."""
        s = self.summary
        if not self.spec.outputs.reference:
            return s.status == "success" and s.band_peak_m_s2 is not None
        return s.status == "success" and s.reference_status == "success" and s.fiv_present is not None

    def largest_stave_amplitude_m(self, reference=False) -> float | None:
        """Largest whole-record half peak-to-peak over all staves [m] of the run (or of its ``reference``)
        (:func:`rotorbearing.analysis.amplitude.largest_stave_amplitude`); None when that run did not
        succeed. Needs the kept runs (``spec.outputs.keep_runs``).

        Raises
        ------
        ParameterError
            The result keeps no runs.
        """
        from rotorbearing._validation import ParameterError
        from rotorbearing.analysis.amplitude import largest_stave_amplitude

        if not self.spec.outputs.keep_runs:
            raise ParameterError("CaseResult.largest_stave_amplitude_m needs the runs: CaseSpec.outputs.keep_runs = True")
        r = self.reference_run if reference else self.run
        return None if r is None or not r.success else largest_stave_amplitude(r["stave_x"])

    def verdicts(self) -> dict:
        """The case's verdicts: ``fiv_present`` (stave band peak against the reference), ``detected``
        (the detection rule on the measured record), ``reference_detected``."""
        s = self.summary
        return {"fiv_present": s.fiv_present, "detected": s.detected, "reference_detected": s.reference_detected}

    def plot(self, signal="bearing_acceleration", ax=None, **line_kw):
        """Amplitude spectrum of one of the result's signals with the spec's friction band shaded.

        Forwards to :func:`rotorbearing.analysis.plot.plot_spectrum` (no plotting here).

        Parameters
        ----------
        signal : str
            An acceleration of :attr:`signals` [m/s^2]: ``"bearing_acceleration"`` (the analysed
            stave), ``"reference_bearing_acceleration"``, ``"measured_acceleration"`` (the
            measured record, on ``measured_t``) or ``"reference_measured_acceleration"``.
        ax : matplotlib Axes, optional

        Returns
        -------
        matplotlib.figure.Figure
        """
        from rotorbearing._validation import ParameterError
        from rotorbearing.analysis.plot import plot_spectrum
        from rotorbearing.analysis.spectrum import amplitude_spectrum

        if self.signals is None or signal not in self.signals:
            have = sorted(self.signals or ())
            raise ParameterError(f"CaseResult.plot: no signal {signal!r} in this result (it has {have})")
        t_key = ("reference_measured_t" if signal.startswith("reference_") else "measured_t") \
            if signal.endswith("measured_acceleration") else "t"
        f, a = amplitude_spectrum(self.signals[t_key], self.signals[signal])
        return plot_spectrum(f, a, ax=ax, band=self.spec.analysis.band_hz, ylabel=f"{signal} [m/s^2]",
                             label=f"{self.summary.load_case}, {self.summary.speed_rpm:g} rpm", **line_kw)

    def to_dict(self) -> dict:
        """The case file's layout (:meth:`FIVCaseSummary.to_dict`) with the spec under ``"spec"``."""
        return {**self.summary.to_dict(), "spec": self.spec.to_dict()}

    @classmethod
    def from_dict(cls, data, *, where: str = "case result") -> CaseResult:
        """Inverse of :meth:`to_dict` (without signals)."""
        return cls(spec=CaseSpec.from_dict(data["spec"], where=f"{where} [spec]"),
                   summary=FIVCaseSummary.from_dict(data))

    def to_frame(self, backend="auto"):
        """The case as a one-row table: the columns of ``summary.csv`` (units in the names).

        Parameters
        ----------
        backend : {"auto", "pandas", "numpy"}
            As :meth:`rotorbearing.results.SimulationResult.to_frame`: a pandas DataFrame
            (pandas is optional) or a numpy structured array of one row.
        """
        import numpy as np

        from rotorbearing._validation import check_choice
        from rotorbearing.results import pandas_frame

        check_choice("backend", backend, ("auto", "pandas", "numpy"))
        row = self.summary.to_row()
        frame = pandas_frame({k: [v] for k, v in row.items()}, backend)
        if frame is not None:
            return frame
        return np.array([tuple(row.values())], dtype=[(k, object) for k in row])

    def save(self, folder) -> Path:
        """Write ``case.json`` (:meth:`to_dict`) and, when there are signals, ``signals.npz`` into ``folder``
        (atomically, each file). Not called by :func:`run_case`: the caller decides what is written."""
        from rotorbearing.io import save_json, save_npz

        folder = Path(folder)
        if self.signals is not None:
            save_npz(folder / SIGNALS_FILE, **self.signals)
        save_json(folder / RESULT_FILE, self.to_dict())
        return folder

    def save_signals(self, folder) -> Path | None:
        """Write only ``signals.npz`` into ``folder`` (the layout of the campaign's and sweeps' case folders)."""
        from rotorbearing.io import save_npz

        if self.signals is None:
            return None
        return save_npz(Path(folder) / SIGNALS_FILE, **self.signals)

    @classmethod
    def load(cls, folder) -> CaseResult:
        """Read a result written by :meth:`save` (with its signals, if saved)."""
        import numpy as np

        from rotorbearing.io import load_json

        folder = Path(folder)
        result = cls.from_dict(load_json(folder / RESULT_FILE), where=str(folder / RESULT_FILE))
        npz = folder / SIGNALS_FILE
        if npz.exists():
            with np.load(npz) as data:
                signals = {k: data[k] for k in data.files}
            result = cls(spec=result.spec, summary=result.summary, signals=signals)
        return result
