"""Public API: build and simulate the Exudyn multibody model, judge FIV, compare load cases.

Wraps the high-level entry points :func:`rotorbearing.multibody.build.build_multibody`,
:func:`rotorbearing.multibody.simulate.simulate_multibody` and
:func:`rotorbearing.fiv.case.fiv_case`; Exudyn is imported only when a
function here runs.
"""

from __future__ import annotations

from pathlib import Path

from rotorbearing._validation import ParameterError

__all__ = ["build", "simulate", "fiv_case", "compare_loads", "COMPARISON_KEYS"]

#: Summary fields that :func:`compare_loads` tabulates, with their units.
COMPARISON_KEYS = {
    "status": "-",
    "fiv_present": "-",
    "band_peak_m_s2": "m/s^2",
    "band_peak_hz": "Hz",
    "reference_band_peak_m_s2": "m/s^2",
    "stave_amplitude_m": "m",
    "stave_dominant_hz": "Hz",
    "linear_damping_n_s_m": "N s/m",
    "orbit_amplitude_y_m": "m",
    "orbit_amplitude_z_m": "m",
}


def _check_params(params, where):
    from rotorbearing.multibody.params import MultibodyParams

    if not isinstance(params, MultibodyParams):
        raise ParameterError(f"{where}: params must be a MultibodyParams (see load_params), got {type(params).__name__}")


def build(params):
    """Build the Exudyn model of ``params`` (not assembled, not solved).

    Parameters
    ----------
    params : MultibodyParams

    Returns
    -------
    BuiltModel
        ``.SC`` (exudyn.SystemContainer), ``.mbs`` (exudyn.MainSystem), ``.params`` and
        handles into the model; for inspection or the viewer (:func:`rotorbearing.view_model`).
        To simulate, call :func:`simulate` with the parameters instead.
    """
    from rotorbearing.multibody.build import build_multibody

    _check_params(params, "build")
    return build_multibody(params)


def simulate(params, *, t_end_s=None, progress=False, max_wall_s=None):
    """Simulate the shaft in its stern bearing: static equilibrium, start-up ramp, recorded window.

    Parameters
    ----------
    params : MultibodyParams
    t_end_s : float, optional
        End time [s]; default ``ramp_s + settle_s + record_s`` of ``params.operating``.
    progress : bool
        tqdm progress bar on stderr.
    max_wall_s : float, optional
        Wall-clock limit [s]; beyond it the result has status ``"failed"``.

    Returns
    -------
    SimulationResult
        Signals sampled at ``operating.sample_rate_hz`` over the recorded window
        (``result.signals``, units in ``result.units``): journal displacement and
        normal/friction forces per bearing segment, stave motion, torques, spin rate.
        ``result.to_frame()``, ``result.plot(["stave_a", "normal_force"])``,
        ``result.save(folder)``. A failed or divergent run is a result with
        ``status != "success"`` and ``t_fail``, not an exception. What Exudyn printed is
        in ``result.info["console"]`` (not on the screen); when it holds warnings, one line
        on stderr says how many.

    Raises
    ------
    KeyboardInterrupt
        On Ctrl-C, even when it arrives inside Exudyn (which reports it as a solver failure).
    """
    from rotorbearing.console import report_run_warnings
    from rotorbearing.multibody.simulate import simulate_multibody

    _check_params(params, "simulate")
    res = simulate_multibody(params, t_end_s=t_end_s, progress=progress, max_wall_s=max_wall_s)
    report_run_warnings(res, "simulate")
    return res


def fiv_case(params, out_dir, *, replay=False, analysis=None):
    """Is there friction-induced vibration? The load comparison's judgement of one parameter set.

    Runs the model twice -- with the negative-slope friction law and with a constant
    friction coefficient (the reference, no instability) -- and compares the stave
    acceleration's peak in the friction band; measures the signal as the rig would and applies
    the detection rule (docs/conventions.md). The case is
    ``rotorbearing.case.CaseSpec(params, analysis, ReplaySettings(enabled=replay))``, run by
    :func:`rotorbearing.case.run_case` (as every other door does).

    Parameters
    ----------
    params : MultibodyParams
    out_dir : path-like
        Folder for ``signals.npz`` (the signals of the figures).
    replay : bool
        Also replay the reduced model with the recorded normal force (adds seconds).
    analysis : AnalysisSettings, optional
        Bands, presence and detection rules, sensor chain (default
        :class:`~rotorbearing.analysis.settings.AnalysisSettings`; a preset's are
        ``rotorbearing.case.read_case_preset(name).analysis``).

    Returns
    -------
    CaseResult
        Typed result (:class:`rotorbearing.case.CaseResult`; units in the field names, read
        through it from its :class:`~rotorbearing.fiv.summary.FIVCaseSummary`): ``fiv_present``
        (None when a run failed), ``detected``, ``band_peak_m_s2``, ``band_peak_hz``,
        ``reference_band_peak_m_s2``, ``stave_amplitude_m``, ``orbit_amplitude_y_m``, ``regime``
        ...; ``to_frame()``, ``to_row()`` (the CSV row), ``to_dict()``, ``save(folder)``.
    """
    from rotorbearing.analysis.settings import AnalysisSettings
    from rotorbearing.case import CaseSpec, ReplaySettings

    _check_params(params, "fiv_case")
    spec = CaseSpec(params=params, analysis=AnalysisSettings() if analysis is None else analysis,
                    replay=ReplaySettings(enabled=bool(replay)))
    return _run_and_save(spec, Path(out_dir))


def _run_and_save(spec, out):
    """``run_case(spec)``, its signals written to ``out/signals.npz`` (the API's files, outside the case)."""
    from rotorbearing.case import run_case

    result = run_case(spec)
    out.mkdir(parents=True, exist_ok=True)
    result.save_signals(out)
    return result


def compare_loads(speed_rpm, out_dir, *, load_cases=None, preset="quick", overrides=None):
    """Zero load against 0.2 MPa (or other load cases) at one speed, with the FIV judgement.

    Each load case is the spec ``CaseSpec.from_preset(preset, load_case, speed_rpm, overrides)``
    run by :func:`rotorbearing.case.run_case`: the same parameters, analysis settings and replays
    as ``rotorbearing run load-comparison`` (``--quick`` for the quick preset) at that speed, so
    the same verdicts.

    Parameters
    ----------
    speed_rpm : float
        Shaft speed [rpm] (the paper's negative-slope range is 22-141 rpm).
    out_dir : path-like
        One sub-folder per load case receives its ``signals.npz``.
    load_cases : sequence of str, optional
        Names of :data:`rotorbearing.api.params.LOAD_CASE_NAMES` (default: all, lightest first).
    preset : str
        A preset of ``models/presets/`` (``"quick"``, ``"default"``); see
        :func:`rotorbearing.load_comparison_params`.
    overrides : dict, optional
        Parameter changes applied to every load case.

    Returns
    -------
    dict of str -> CaseResult
        Load case -> its :class:`rotorbearing.case.CaseResult` (as :func:`fiv_case` returns).
    """
    from rotorbearing.api.params import LOAD_CASE_NAMES, _nested
    from rotorbearing.case import CaseSpec

    load_cases = LOAD_CASE_NAMES if load_cases is None else load_cases
    if isinstance(load_cases, str) or not load_cases:
        raise ParameterError(f"load_cases = {load_cases!r} must be a non-empty sequence of load-case names")
    nested = _nested(dict(overrides or {})) or None
    specs = {lc: CaseSpec.from_preset(preset, lc, speed_rpm, nested) for lc in load_cases}  # validate all first
    return {lc: _run_and_save(spec, Path(out_dir) / lc) for lc, spec in specs.items()}
