"""One FIV case: a multibody run, its constant-friction reference, the FIV metrics and the replays.

:func:`fiv_case` serves the load comparison (:mod:`rotorbearing.campaign.load_comparison`)
and multibody sweeps (``rotorbearing sweep``), so that both judge FIV by the same rule. It

1. runs the Exudyn model (:func:`rotorbearing.multibody.simulate.simulate_multibody`)
   with the case's friction law, and again with a speed-independent friction coefficient
   ``mu(Omega R)`` (the *reference*: the same loads and the same mean friction, but no
   negative slope, so no friction-induced instability), the latter at the shaft step
   :data:`REFERENCE_STEP_S` its dynamics allow;
2. computes the FIV metrics of the bearing vibration signal -- the sliding-direction
   acceleration of the stave of the most loaded segment, which at the bottom of the bore
   is the horizontal direction the paper measured -- the regime of that stave's motion,
   and the emergent normal motion (the normal force of that segment and the journal orbit
   at mid-bearing);
3. replays the reduced model with the same stave and friction law
   (:func:`rotorbearing.fiv.replay.replay_reduced`);
4. builds the *measured* signal -- the housing's horizontal acceleration ``housing_a_y``
   when ``params.housing.enabled``, else the analysed stave's acceleration -- passes it
   through the rig's accelerometer and acquisition (:func:`rotorbearing.analysis.sensor.measure`)
   and applies the detection rule (:func:`rotorbearing.analysis.detection.detect`), for the
   run and for its reference (see :func:`measured_detection`);
5. saves the few signals the figures need into ``case_dir/signals.npz`` and returns a
   :class:`~rotorbearing.fiv.summary.FIVCaseSummary`.

``fiv_present`` is the stave-level verdict (band peak of the stave against the reference);
``detected`` is what the experimenter would see in the measured record.
"""

from __future__ import annotations

import dataclasses
import math
from typing import NamedTuple

import numpy as np

from rotorbearing._validation import ParameterError
from rotorbearing.analysis.amplitude import half_peak_to_peak, settled_amplitude
from rotorbearing.analysis.detection import DetectionSettings, detect
from rotorbearing.analysis.fiv_metrics import FIVSettings, band_metrics, fiv_present, normal_force_metrics
from rotorbearing.analysis.sensor import measure
from rotorbearing.fiv.replay import dominant_hz, replay_reduced, stave_regime
from rotorbearing.fiv.summary import FIVCaseSummary, NormalForceStats
from rotorbearing.io import save_npz
from rotorbearing.kernels.oscillator import linearised_damping
from rotorbearing.multibody.friction_law import journal_speed_m_s, params_friction_law

__all__ = ["REFERENCE_STEP_S", "fiv_case", "evaluate_fiv_case", "evaluate_fiv_runs", "FIVEvaluation", "case_output_bytes", "constant_law", "reference_run",
           "segment_pressure", "measured_signal", "measured_detection", "MeasuredDetection"]


#: Bytes per recorded sample that a case writes (signals.npz compressed, measured on the quick
#: preset: 72 kB for 1001 samples; 80 leaves room for the housing's channels), and the fixed part
#: (the case file and its console log).
_BYTES_PER_SAMPLE, _BYTES_FIXED = 80.0, 24_000.0


def case_output_bytes(record_s: float, sample_rate_hz: float) -> float:
    """Estimated output of one :func:`fiv_case` [bytes] for its record window [s] and sample rate [Hz].

    For the free-space check of campaigns and sweeps (:mod:`rotorbearing.faults`); a rough
    upper estimate, not a promise.
    """
    return _BYTES_FIXED + _BYTES_PER_SAMPLE * (float(record_s) * float(sample_rate_hz) + 1.0)


def _mu_and_slope(law, v_m_s, p_pa):
    """(mu, dmu/dv) of ``law`` at ``v_m_s`` [m/s]; a pressure-dependent law at ``p_pa`` [Pa], evaluated as the
    simulations do (the compiled kernel: a table is held at its edges)."""
    if p_pa is None or not getattr(law, "pressure_dependent", False):
        return float(law.mu(v_m_s)), float(law.dmu_dv(v_m_s))
    from rotorbearing.kernels.friction import law_mu_array

    mu, dmu, _ = law_mu_array(*law.kernel(), np.array([float(v_m_s)]), np.array([float(p_pa)]))
    return float(mu[0]), float(dmu[0])


def constant_law(law, v_m_s, p_pa=None):
    """The reference law: the coefficient of ``law`` at ``v_m_s`` [m/s] (and, for a pressure-dependent law,
    at the pressure ``p_pa`` [Pa]), at every speed and pressure."""
    from rotorbearing.friction.laws import Quadratic

    return Quadratic(c0=_mu_and_slope(law, v_m_s, p_pa)[0], c1=0.0, c2=0.0, variable="m_s",
                     name="constant_reference")


def segment_pressure(params, result, segment):
    """Static contact pressure of the segment ``segment`` of the run ``result`` [Pa].

    Its static normal force (``result.info["static"]["segment_forces_n"]``) over the segment's
    projected area ``l_seg D`` (``params.segment_area_m2``): the pressure the segment's contact
    law :func:`rotorbearing.kernels.friction.contact_pressure` is evaluated at, at the static
    equilibrium the run starts from. Without a static result, the run's mean normal force of
    that segment over the area.
    """
    forces = result.info.get("static", {}).get("segment_forces_n")
    if forces is not None and len(forces) > segment:
        f = float(forces[segment])
    else:
        f = float(np.mean(result["normal_force"][:, segment]))
    return f / params.segment_area_m2


#: Shaft step of the constant-friction reference run [s] (or the case's own step, if coarser).
#: The reference has no negative slope and no stick-slip; against 2e-5 s, a 1e-4 s step left
#: its mean segment and total normal forces and its friction torque unchanged to 5 digits and
#: its band peak at noise level (below 0.09 m/s^2, against the presence floor of 1 m/s^2) at
#: 22, 87 and 141 rpm under both loads, at a quarter of the cost (benchmarks/README.md).
REFERENCE_STEP_S = 1e-4


def _law_pressure(params, law, result, segment):
    """The pressure at which a pressure-dependent law is read for the reference and the linear damping
    [Pa]: the static pressure of the analysed segment (:func:`segment_pressure`); None for the others."""
    return segment_pressure(params, result, segment) if getattr(law, "pressure_dependent", False) else None


def reference_run(params, law, result, segment=None):
    """The constant-friction reference of the run ``result`` of ``params`` with ``law``.

    The same model with the friction coefficient fixed at ``mu(Omega R)``, at the shaft step
    :data:`REFERENCE_STEP_S` or the run's own, if coarser. A pressure-dependent law is read at the
    static pressure of the analysed segment ``segment`` (default: the most loaded segment of
    ``result``, the one whose stave the FIV metrics judge), not at the bearing-mean pressure: the
    reference must carry the friction level the analysed stave sees (about 200 kPa at zero load
    and 426 kPa under 0.2 MPa, against bearing means of 48.5 and 251 kPa).
    The reference starts from rest whatever ``operating.start`` says (a case of a run-down: with no
    negative slope it has one steady state, and the previous case's state is the full model's).
    Returns the reference's SimulationResult.
    """
    from rotorbearing.multibody.simulate import simulate_multibody

    segment = _analysed_segment(result) if segment is None else int(segment)
    ref_params = dataclasses.replace(
        params, solver=dataclasses.replace(params.solver, step_s=max(params.solver.step_s, REFERENCE_STEP_S)),
        operating=dataclasses.replace(params.operating, start="rest"))
    return simulate_multibody(ref_params, law=constant_law(law, journal_speed_m_s(params),
                                                           _law_pressure(params, law, result, segment)))


def _most_loaded(result):
    """The analysed segment: the one with the largest mean normal force over the record."""
    return int(np.argmax(np.mean(result["normal_force"], axis=0)))


def _analysed_segment(result):
    """:func:`_most_loaded` of a run with samples; of a run without, the statically most loaded segment."""
    nf = result.signals.get("normal_force")
    if nf is not None and np.asarray(nf).ndim == 2 and np.asarray(nf).shape[0] > 0:
        return _most_loaded(result)
    forces = result.info.get("static", {}).get("segment_forces_n")
    return int(np.argmax(forces)) if forces is not None and len(forces) else 0


@dataclasses.dataclass(frozen=True)
class MeasuredDetection:
    """A signal as the rig records it, and the detection rule applied to it.

    Attributes
    ----------
    t_s, acceleration_m_s2 : ndarray or None
        The acquisition's samples [s] and the recorded acceleration [m/s^2] (None when the
        record could not be measured).
    detection : Detection or None
        :func:`rotorbearing.analysis.detection.detect` of the record.
    band_peak_m_s2 : float or None
        Friction-band peak of the record's amplitude spectrum [m/s^2]
        (:func:`rotorbearing.analysis.fiv_metrics.band_metrics`), the Fig 11 quantity of a measured signal.
    message : str
        Why the detection was not evaluated ("" when it was).
    """

    t_s: np.ndarray | None = None
    acceleration_m_s2: np.ndarray | None = None
    detection: object | None = None
    band_peak_m_s2: float | None = None
    message: str = ""


def measured_detection(t_s, acceleration_m_s2, *, sensor_settings=None, detection_settings=None,
                       fiv_settings=None) -> MeasuredDetection:
    """Measure ``acceleration_m_s2`` (sensor noise, anti-alias filter, sampling) and apply the detection rule.

    Parameters
    ----------
    t_s : array_like
        Uniform sample times of the simulated signal [s].
    acceleration_m_s2 : array_like
        Simulated acceleration [m/s^2].
    sensor_settings : SensorSettings or None
    detection_settings : DetectionSettings or None
    fiv_settings : FIVSettings or None
        The friction band of the record's band peak.

    Returns
    -------
    MeasuredDetection
        With ``detection`` None and the reason in ``message`` when the record cannot be
        measured or judged (too short for two Welch segments, a simulation rate that is not a
        multiple of the acquisition rate): the case is still a valid FIV case.

    Examples
    --------
    >>> t = np.arange(4000) / 20000.0
    >>> m = measured_detection(t, 100.0 * np.sin(2 * np.pi * 1350.0 * t))
    >>> bool(m.detection.detected), round(m.detection.peak_hz)
    (True, 1360)
    """
    try:
        t_daq, a_daq = measure(t_s, acceleration_m_s2, sensor_settings)
        det = detect(t_daq, a_daq, detection_settings)
        bp = band_metrics(t_daq, a_daq, fiv_settings)["band_peak"]
    except ParameterError as exc:
        return MeasuredDetection(message=f"detection not evaluated: {exc}")
    return MeasuredDetection(t_s=t_daq, acceleration_m_s2=a_daq, detection=det, band_peak_m_s2=float(bp))


def measured_signal(params, result, stave_column):
    """The signal the rig's accelerometer sees: (name, acceleration [m/s^2], note).

    ``"housing_a_y"`` (the housing's horizontal acceleration) when ``params.housing.enabled``
    and the run recorded it, else ``"stave_a"`` of ``stave_column`` (the analysed stave's column
    of ``stave_a``).
    ``note`` says when the housing was enabled but the run has no ``housing_a_y`` (a model
    without the housing component), so that the stave was judged instead.
    """
    stave = result["stave_a"][:, stave_column]
    housing = getattr(params, "housing", None)
    if housing is not None and housing.enabled:
        if "housing_a_y" in result.signals:
            return "housing_a_y", np.asarray(result["housing_a_y"], dtype=float).reshape(-1), ""
        return "stave_a", stave, "housing.enabled but the run recorded no housing_a_y: the stave acceleration is judged"
    return "stave_a", stave, ""


def fiv_case(params, case_dir, *, replay=True, replay_rtol=None, replay_lyapunov=False,
             settings=None, sensor_settings=None, detection_settings=None) -> FIVCaseSummary:
    """:func:`evaluate_fiv_case`, with its signals written to ``case_dir/signals.npz`` (when the runs succeeded).

    Parameters
    ----------
    params : MultibodyParams
    case_dir : Path
        Folder for ``signals.npz`` (the signals the figures need).
    replay, replay_rtol, replay_lyapunov, settings, sensor_settings, detection_settings
        See :func:`evaluate_fiv_case`.

    Returns
    -------
    FIVCaseSummary
    """
    summary, signals = evaluate_fiv_case(params, replay=replay, replay_rtol=replay_rtol,
                                         replay_lyapunov=replay_lyapunov, settings=settings,
                                         sensor_settings=sensor_settings, detection_settings=detection_settings)
    if signals is not None:
        save_npz(case_dir / "signals.npz", **signals)
    return summary


class FIVEvaluation(NamedTuple):
    """What :func:`evaluate_fiv_runs` returns: the summary, the figure signals and the two runs."""

    summary: FIVCaseSummary
    signals: dict | None
    run: object
    reference: object | None


def evaluate_fiv_case(params, *, replay=True, replay_rtol=None, replay_lyapunov=False,
                      settings=None, sensor_settings=None, detection_settings=None):
    """Multibody run + constant-friction reference + FIV metrics (+ reduced replays) of one parameter set.

    Writes no file (:func:`fiv_case` and the callers of ``rotorbearing.case.run_case`` do).
    :func:`evaluate_fiv_runs` with the reference run, without the runs.

    Parameters
    ----------
    params : MultibodyParams
    replay : bool
        Also run the three reduced-model replays.
    replay_rtol : float or None
        Relative tolerance of the replays (None: the compiled replays' default,
        :data:`rotorbearing.reduced.compiled.REPLAY_RTOL`).
    replay_lyapunov : bool
        Benettin exponents of the sine-fit and constant-force replays (see
        :func:`~rotorbearing.fiv.replay.replay_reduced`).
    settings : FIVSettings or None
    sensor_settings : SensorSettings or None
        Accelerometer and acquisition of the measured signal (default
        :class:`~rotorbearing.analysis.sensor.SensorSettings`).
    detection_settings : DetectionSettings or None
        The detection rule (default :class:`~rotorbearing.analysis.detection.DetectionSettings`).

    Returns
    -------
    summary : FIVCaseSummary
        ``fiv_present`` is None when a run did not succeed (and the metrics are then None).
        ``detected`` and the other detection fields are None when a run did not succeed or
        the record could not be judged (``detection_rule`` says why).
    signals : dict of str -> ndarray, or None
        The signals the figures need (the entries of ``signals.npz``: ``t`` [s],
        ``bearing_acceleration`` [m/s^2], ...); None when a run did not succeed.
    """
    e = evaluate_fiv_runs(params, replay=replay, replay_rtol=replay_rtol, replay_lyapunov=replay_lyapunov,
                          settings=settings, sensor_settings=sensor_settings, detection_settings=detection_settings)
    return e.summary, e.signals


def evaluate_fiv_runs(params, *, replay=True, replay_rtol=None, replay_lyapunov=False, settings=None,
                      sensor_settings=None, detection_settings=None, reference=True, progress=False,
                      initial_state=None) -> FIVEvaluation:
    """:func:`evaluate_fiv_case`, optionally without the reference run, returning the runs too.

    Parameters
    ----------
    params, replay, replay_rtol, replay_lyapunov, settings, sensor_settings, detection_settings
        See :func:`evaluate_fiv_case`.
    reference : bool
        Run the constant-friction reference. Without it ``fiv_present``, ``reference_*`` and the
        replays are None (``replay=True`` is refused: the replays are judged against the
        reference's band peak); the stave metrics, the measured record and its detection are kept.
    progress : bool
        A progress bar for the model run (tqdm, stderr).
    initial_state : RunState, optional
        The model run starts from it (a run-down's previous speed,
        :func:`rotorbearing.case.rundown.run_rundown`); the reference run starts from rest.

    Returns
    -------
    FIVEvaluation
        ``summary``, ``signals`` (as :func:`evaluate_fiv_case`), ``run`` and ``reference`` (the
        SimulationResults; ``reference`` None without the reference run).
    """
    from rotorbearing.multibody.simulate import simulate_multibody

    if replay and not reference:
        raise ParameterError("evaluate_fiv_runs: replay=True needs reference=True (the replays are judged "
                             "against the reference's band peak)")
    fiv_settings = FIVSettings() if settings is None else settings
    law = params_friction_law(params)
    v = journal_speed_m_s(params)
    res = simulate_multibody(params, law=law, progress=progress, initial_state=initial_state)
    ref = reference_run(params, law, res) if reference else None
    head = _case_head(params, law, v, res, ref, fiv_settings)
    if not (res.success and res.t.size > 16 and (ref is None or (ref.success and ref.t.size > 16))):
        return FIVEvaluation(FIVCaseSummary(**head, fiv_present=None), None, res, ref)
    t = res.t
    j = _most_loaded(res)
    p_seg = _law_pressure(params, law, res, j)
    stave_col = j if res["stave_x"].shape[1] > 1 else 0  # one column: a lumped stave
    sig = res["stave_a"][:, stave_col]
    bm = band_metrics(t, sig, fiv_settings)
    if ref is not None:
        sig_ref = ref["stave_a"][:, stave_col]
        bm_ref = band_metrics(ref.t, sig_ref, fiv_settings)
        present, rule = fiv_present(bm["band_peak"], bm_ref["band_peak"], fiv_settings)
    else:
        sig_ref, bm_ref, present, rule = None, {"band_peak": None}, None, "not judged: no reference run"
    kw = dict(sensor_settings=sensor_settings, detection_settings=detection_settings, fiv_settings=fiv_settings)
    det_name, det_note, meas, meas_ref = _measure_pair(params, res, ref, stave_col, kw)
    x_st = res["stave_x"][:, stave_col]
    n_seg = res["normal_force"][:, j]
    motion = _motion_fields(res, stave_col, j)
    reduced = None if not replay else replay_reduced(
        t, n_seg, (float(x_st[0]), float(res["stave_v"][0, stave_col])), params, law, rtol=replay_rtol,
        settings=fiv_settings, reference_band_peak=bm_ref["band_peak"], lyapunov=replay_lyapunov)
    signals = dict(t=t, bearing_acceleration=sig, **({} if sig_ref is None else {"reference_bearing_acceleration": sig_ref}),
                   stave_x=x_st, normal_force_segment=n_seg, normal_force_total=res["normal_force_total"],
                   journal_y_mid=res["journal_y_mid"], journal_z_mid=res["journal_z_mid"],
                   **_measured_arrays(meas, meas_ref))
    summary = FIVCaseSummary(
        **head,
        fiv_present=bool(present) if present is not None and math.isfinite(bm["band_peak"]) else None,
        segment_index=j,
        **_linear_fields(params, law, v, p_seg, motion["normal_force_segment"].mean_n),
        band_peak_m_s2=bm["band_peak"], band_peak_hz=bm["band_peak_hz"], band_rms_m_s2=bm["band_rms"],
        lateral_rms_m_s2=bm["lateral_rms"], lateral_peaks=tuple(tuple(p) for p in bm["lateral_peaks"]),
        reference_band_peak_m_s2=bm_ref["band_peak"], fiv_rule=rule,
        **motion,
        reduced=reduced,
        **_detection_fields(det_name, det_note, meas, meas_ref,
                            (detection_settings or DetectionSettings()).margin_db),
    )
    return FIVEvaluation(summary, signals, res, ref)


def _measure_pair(params, res, ref, stave_col, kw):
    """The measured records of the run and of its reference, and the detection rule on each:
    (signal name, note, MeasuredDetection of the run, of the reference)."""
    det_name, det_sig, det_note = measured_signal(params, res, stave_col)
    if ref is None:
        return det_name, det_note, measured_detection(res.t, det_sig, **kw), MeasuredDetection(message="no reference run")
    _, det_ref_sig, _ = measured_signal(params, ref, stave_col)
    return det_name, det_note, measured_detection(res.t, det_sig, **kw), measured_detection(ref.t, det_ref_sig, **kw)


def _case_head(params, law, v, res, ref, fiv_settings):
    """The fields of :class:`FIVCaseSummary` that every case has, judged or not."""
    static = res.info.get("static", {})
    seg_static = static.get("segment_forces_n")
    return dict(
        load_case=params.load_case.name,
        speed_rpm=float(params.operating.speed_rpm),
        surface_speed_m_s=v,
        friction_law=law.name,
        status=res.status,
        message=res.message,
        reference_status="not run" if ref is None else ref.status,
        static_stern_bearing_force_n=static.get("stern_bearing_force_n"),
        static_segment_forces_n=None if seg_static is None else tuple(float(f) for f in seg_static),
        seconds_per_simulated_second=res.info.get("seconds_per_simulated_second"),
        stave_natural_frequency_hz=params.stave.natural_frequency_hz,
        stave_damping_ratio=params.stave.damping_ratio,
        band_hz=(fiv_settings.band_lo_hz, fiv_settings.band_hi_hz),
    )


def _motion_fields(res, stave_col, j):
    """The analysed stave's motion, the normal forces, the orbit and the torques of a run."""
    t = res.t
    x_st = res["stave_x"][:, stave_col]
    n_seg = res["normal_force"][:, j]
    orbit_y, orbit_z = res["journal_y_mid"], res["journal_z_mid"]
    return dict(
        stave_amplitude_m=settled_amplitude(x_st),
        stave_dominant_hz=dominant_hz(t, x_st),
        regime=stave_regime(t, x_st, res["stave_v"][:, stave_col], n_seg),
        normal_force_total=NormalForceStats.from_metrics(normal_force_metrics(t, res["normal_force_total"])),
        normal_force_segment=NormalForceStats.from_metrics(normal_force_metrics(t, n_seg)),
        normal_force_min_segment_n=float(np.min(res["normal_force"])),
        orbit_amplitude_y_m=float(half_peak_to_peak(orbit_y)),
        orbit_amplitude_z_m=float(half_peak_to_peak(orbit_z)),
        orbit_mean_eccentricity_m=float(np.mean(np.hypot(orbit_y, orbit_z))),
        friction_torque_mean_n_m=float(np.mean(res["friction_torque"])),
        drive_torque_mean_n_m=float(np.mean(res["drive_torque"])),
    )


def _linear_fields(params, law, v, p_seg, n_mean):
    """Friction slope at the analysed segment's pressure ``p_seg`` [Pa] (None: a load-independent law),
    the stave damping and the linearised damping ``c + N dmu/dv`` with the segment's mean force [N]."""
    slope = _mu_and_slope(law, v, p_seg)[1]
    c_stave = params.stave_modal()[2]
    return dict(friction_slope_s_m=slope, stave_damping_n_s_m=c_stave,
                linear_damping_n_s_m=float(linearised_damping(float(c_stave), float(n_mean), float(slope))))


def _measured_arrays(meas, meas_ref):
    """signals.npz entries of the measured records (none when a record was not measured)."""
    out = {}
    for prefix, m in (("", meas), ("reference_", meas_ref)):
        if m.t_s is not None:
            out[f"{prefix}measured_t"] = m.t_s
            out[f"{prefix}measured_acceleration"] = m.acceleration_m_s2
    return out


def _detection_fields(name, note, meas, meas_ref, margin_db):
    """The detection fields of :class:`FIVCaseSummary` from the run's and the reference's records."""
    det, det_ref = meas.detection, meas_ref.detection
    if det is None:
        return dict(detection_signal=name, detection_rule=meas.message)
    rule = (f"{name} measured: band prominence {det.prominence_db:.3g} dB at {det.peak_hz:.4g} Hz "
            f"({'>=' if det.detected else '<'} {margin_db:g} dB: {'detected' if det.detected else 'not detected'}; "
            "reference "
            + (f"{det_ref.prominence_db:.3g} dB)" if det_ref is not None else "not judged)"))
    return dict(
        detection_signal=name,
        detected=bool(det.detected),
        detection_prominence_db=float(det.prominence_db),
        detection_peak_hz=float(det.peak_hz),
        measured_band_peak_m_s2=meas.band_peak_m_s2,
        reference_detected=None if det_ref is None else bool(det_ref.detected),
        reference_detection_prominence_db=None if det_ref is None else float(det_ref.prominence_db),
        detection_rule=rule + (f"; {note}" if note else ""),
        detection_band_amplitude_m_s2=float(det.band_amplitude_m_s2),
        detection_amplitude_db=float(det.amplitude_db),
        detection_rules_fired=tuple(det.rules_fired),
        reference_detection_band_amplitude_m_s2=None if det_ref is None else float(det_ref.band_amplitude_m_s2),
    )
