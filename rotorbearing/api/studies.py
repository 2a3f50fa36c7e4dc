"""Public API: parameter sweeps and the named studies (:mod:`rotorbearing.studies`).

A sweep is described by a spec (a TOML file or the same content as a dict; see
``docs/sweeps.md``), validated completely before anything runs, and executed by
:func:`rotorbearing.sweep.engine.run_cases` (resumable: a finished case in
``out_dir/cases/<id>.json`` is not recomputed).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from rotorbearing._validation import ParameterError

__all__ = ["SweepResult", "run_sweep", "run_study"]


@dataclass(frozen=True)
class SweepResult:
    """Outcome of :func:`run_sweep`.

    Attributes
    ----------
    spec : SweepSpec
        The validated spec (``spec.records``, ``spec.swept_names``, ``spec.model.result_units``).
    outcomes : tuple of CaseOutcome
        In record order: ``case_id``, ``status`` (``"done"``, ``"cached"``, ``"error"``),
        ``summary`` (the case's result dict), ``error``.
    out_dir : Path
        Where the cases were saved.
    """

    spec: object
    outcomes: tuple
    out_dir: Path

    @property
    def n_ok(self) -> int:
        """Number of cases with a result."""
        return sum(1 for o in self.outcomes if o.ok)

    def columns(self) -> dict:
        """One list per column, one entry per case (record order).

        Columns: ``"case_id"``, ``"ok"``, the swept parameters and the result keys of the
        base model, each named ``"<name> [<unit>]"``; a missing value is None.

        Returns
        -------
        dict of str -> list
        """
        model = self.spec.model
        swept = self.spec.swept_names
        keys = [k for k in model.result_units if any(o.summary and k in o.summary for o in self.outcomes)]
        cols = {"case_id": [o.case_id for o in self.outcomes], "ok": [o.ok for o in self.outcomes]}
        for name in swept:
            cols[f"{name} [{model.unit(name)}]"] = [rec["swept"][name] for rec in self.spec.records]
        for k in keys:
            cols[f"{k} [{model.result_units[k]}]"] = [(o.summary or {}).get(k) for o in self.outcomes]
        return cols

    def to_frame(self, backend="auto"):
        """The table of :meth:`columns` as a pandas DataFrame (when pandas is installed) or a dict of lists.

        Parameters
        ----------
        backend : {"auto", "pandas", "dict"}
            ``"auto"``: pandas if importable, else the dict.

        Returns
        -------
        pandas.DataFrame or dict of str -> list
        """
        from rotorbearing._validation import check_choice

        from rotorbearing.results import pandas_frame

        check_choice("backend", backend, ("auto", "pandas", "dict"))
        cols = self.columns()
        frame = pandas_frame(cols, backend)
        return cols if frame is None else frame

    def plot(self, x, y, *, ax=None):
        """Plot result ``y`` against swept parameter ``x`` (one marker per successful case).

        Parameters
        ----------
        x : str
            A swept parameter name (e.g. ``"omega_rad_s"``).
        y : str
            A result key (e.g. ``"max_abs_x_last_half"``).
        ax : matplotlib Axes, optional

        Returns
        -------
        matplotlib.figure.Figure
        """
        from rotorbearing.plotting import new_axes

        model = self.spec.model
        if x not in self.spec.swept_names:
            raise ParameterError(f"plot: x = {x!r} is not a swept parameter; swept: {self.spec.swept_names}")
        if y not in model.result_units:
            raise ParameterError(f"plot: y = {y!r} is not a result; results: {sorted(model.result_units)}")
        pts = [(rec["swept"][x], o.summary.get(y)) for rec, o in zip(self.spec.records, self.outcomes)
               if o.ok and isinstance(o.summary.get(y), (int, float)) and not isinstance(o.summary.get(y), bool)]
        fig, ax = new_axes(ax)
        if pts:
            xs, ys = zip(*sorted(pts))
            ax.plot(xs, ys, "o")
        ax.set_xlabel(f"{x} [{model.unit(x)}]")
        ax.set_ylabel(f"{y} [{model.result_units[y]}]")
        return fig


def _spec(spec):
    from rotorbearing.sweep.spec import SweepSpec, load_spec, parse_spec

    if isinstance(spec, SweepSpec):
        return spec
    if isinstance(spec, dict):
        return parse_spec(spec, where="<dict>", root_dir=Path.cwd(), default_name=str(spec.get("name", "sweep")))
    if isinstance(spec, (str, Path)):
        return load_spec(spec)
    raise ParameterError(f"spec must be a file path, a dict or a SweepSpec, got {type(spec).__name__}")


def run_sweep(spec, out_dir, *, executor="serial", workers=None, progress=False):
    """Run a parameter sweep of the reduced or the multibody model.

    Parameters
    ----------
    spec : path-like or dict or SweepSpec
        The spec file (``models/sweeps/reduced_example.toml``), or its content as a dict::

            {"base_model": "reduced", "base": {"t_end_s": 20.0},
             "grid": {"amplitude": [1.0, 10.0], "omega_rad_s": [2.0, 10.0]}}

        Relative ``base_files`` of a dict spec are taken from the current directory.
    out_dir : path-like
        Case summaries go to ``out_dir/cases/`` (a rerun resumes).
    executor : {"serial", "processes", "dask"}
        Default ``"serial"`` (in this process; right for notebooks and small sweeps).
    workers : int, optional
        Worker processes (``"processes"``, ``"dask"``).
    progress : bool
        Progress bar with ETA.

    Returns
    -------
    SweepResult

    Raises
    ------
    ParameterError
        A bad spec, naming the case and parameter, before anything runs.
    """
    from rotorbearing.sweep.engine import run_cases

    sp = _spec(spec)
    outcomes = run_cases(sp.model.case_fn, sp.records, out_dir, executor=executor, workers=workers,
                         progress=progress, desc=f"sweep {sp.name}")
    return SweepResult(spec=sp, outcomes=tuple(outcomes), out_dir=Path(out_dir))


def run_study(name, out_dir=None, *, quick=False, args=()):
    """Run a named study of :mod:`rotorbearing.studies` (what ``rotorbearing run NAME`` does).

    Parameters
    ----------
    name : str
        One of :data:`rotorbearing.studies.STUDIES` (``"paper-reduced"``, ``"load-comparison"``,
        ``"regime-map"``, ``"fiv-onset-map"``, ``"load-modulation-map"``, ``"rig-signal"``,
        ``"load-mechanisms"``).
    out_dir : path-like, optional
        Output folder (the study's ``--out``); default the study's own under ``results/``.
    quick : bool
        The study's ``--quick`` settings.
    args : sequence of str
        Further command-line options of the study (``["--workers", "2"]``).

    Returns
    -------
    int
        The study's exit status (0 = success).
    """
    from rotorbearing.studies import load_study

    module = load_study(name)
    argv = (["--quick"] if quick else []) + ([] if out_dir is None else ["--out", str(out_dir)]) + list(args)
    return int(module.main(argv) or 0)
