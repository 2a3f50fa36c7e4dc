"""Typed results of an FIV case: the multibody run, its FIV metrics and the reduced replays.

Frozen dataclasses with the unit in each field name (SI). ``to_dict()`` gives the JSON
layout that the case files (``cases/<id>.json``) have always had, and ``from_dict()``
reads it back (the sweep engine's resume loads those files); ``to_row()`` gives the flat
row of ``summary.csv`` (:data:`SUMMARY_COLUMNS`, the column names of the committed
results). A JSON key differs from its field name only where the field name adds the
unit (``band_peak`` [m/s^2] is the field ``band_peak_m_s2``); the mapping is each class's
``_KEYS``.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

__all__ = [
    "SUMMARY_COLUMNS",
    "SineFit",
    "NormalForceStats",
    "StaveRegime",
    "ReplaySummary",
    "ReducedReplays",
    "FIVCaseSummary",
    "REPLAY_DRIVES",
]

#: Columns of the load comparison's summary.csv (units in the names).
SUMMARY_COLUMNS = (
    "load_case", "speed_rpm", "status", "band_peak_m_s2", "band_peak_hz", "reference_band_peak_m_s2",
    "fiv_present", "regime", "lateral_rms_m_s2", "stave_amplitude_um", "stave_dominant_hz",
    "normal_force_mean_n", "normal_force_std_n", "normal_force_dominant_hz", "segment_force_mean_n",
    "segment_force_std_n", "segment_sine_fit_amplitude_n", "segment_sine_fit_hz", "segment_sine_fit_r2",
    "static_stern_bearing_force_n", "orbit_amplitude_y_um", "orbit_amplitude_z_um", "linear_damping_n_s_m",
    "reduced_recorded_amplitude_um", "reduced_sine_amplitude_um", "reduced_constant_amplitude_um",
    "reduced_recorded_fiv", "reduced_sine_fiv", "reduced_constant_fiv", "reduced_recorded_regime",
    "reduced_sine_regime", "reduced_constant_regime", "benettin_sine_per_cycle", "benettin_constant_per_cycle",
    "seconds_per_simulated_second",
    # the detection rule on the measured signal (trailing, so that older tables keep their columns)
    "detection_signal", "detected", "detection_prominence_db", "detection_peak_hz", "measured_band_peak_m_s2",
    "reference_detection_prominence_db",
    # the second declared rule: band amplitude over the rig's stated noise floor
    "detection_band_amplitude_m_s2", "detection_amplitude_db", "detection_rules_fired",
    "reference_detection_band_amplitude_m_s2",
)

#: The three normal-force drives of the replays (:func:`rotorbearing.fiv.replay.replay_reduced`).
REPLAY_DRIVES = ("recorded", "sine_fit", "constant")


class _Record:
    """``to_dict``/``from_dict`` through the class's field -> JSON key map ``_KEYS`` and nested types ``_NESTED``."""

    _KEYS: dict = {}
    _NESTED: dict = {}
    _TUPLES: tuple = ()
    #: fields left out of ``to_dict`` when None (keys that older files did not always have)
    _OPTIONAL_KEYS: tuple = ()

    def to_dict(self) -> dict:
        """JSON-able dict in the case files' layout."""
        from rotorbearing.io import to_jsonable

        out = {}
        for f in dataclasses.fields(self):
            v = getattr(self, f.name)
            if v is None and f.name in self._OPTIONAL_KEYS:
                continue
            if f.name in self._NESTED and v is not None:
                v = v.to_dict()
            out[self._KEYS.get(f.name, f.name)] = to_jsonable(v)
        return out

    @classmethod
    def from_dict(cls, d):
        """Inverse of :meth:`to_dict` (missing keys give None, unknown keys are ignored)."""
        if d is None:
            return None
        kw = {}
        for f in dataclasses.fields(cls):
            key = cls._KEYS.get(f.name, f.name)
            if key not in d:
                continue
            v = d[key]
            if f.name in cls._NESTED and v is not None:
                v = cls._NESTED[f.name]().from_dict(v)
            elif f.name in cls._TUPLES and v is not None:
                v = tuple(tuple(x) if isinstance(x, list) else x for x in v)
            kw[f.name] = v
        return cls(**kw)


@dataclass(frozen=True)
class SineFit(_Record):
    """Best fit ``mean + amplitude sin(omega t + phase)`` of a normal force.

    From :func:`rotorbearing.analysis.fiv_metrics.fit_sine`.

    Attributes
    ----------
    mean_n, amplitude_n : float
        [N].
    omega_rad_s : float
        [rad/s].
    frequency_hz : float
        [Hz].
    phase_rad : float
        [rad].
    r2 : float
        Coefficient of determination of the fit [-].
    rms_fluctuation_n : float
        RMS of the fluctuation about the mean [N].
    """

    mean_n: float | None = None
    amplitude_n: float | None = None
    omega_rad_s: float | None = None
    frequency_hz: float | None = None
    phase_rad: float | None = None
    r2: float | None = None
    rms_fluctuation_n: float | None = None

    _KEYS = {"mean_n": "mean", "amplitude_n": "amplitude", "rms_fluctuation_n": "rms_fluctuation"}


@dataclass(frozen=True)
class NormalForceStats(_Record):
    """Mean, fluctuation and spectrum of a normal-force history.

    From :func:`rotorbearing.analysis.fiv_metrics.normal_force_metrics`.

    Attributes
    ----------
    mean_n, std_n, min_n, max_n : float
        [N].
    dominant_hz : tuple of (float, float)
        Largest spectral peaks of the fluctuation: (frequency [Hz], amplitude [N]).
    sine_fit : SineFit
    """

    mean_n: float | None = None
    std_n: float | None = None
    min_n: float | None = None
    max_n: float | None = None
    dominant_hz: tuple = ()
    sine_fit: SineFit | None = None

    _NESTED = {"sine_fit": lambda: SineFit}
    _TUPLES = ("dominant_hz",)

    @classmethod
    def from_metrics(cls, d):
        """From the dict of :func:`~rotorbearing.analysis.fiv_metrics.normal_force_metrics`."""
        return cls.from_dict(d)


@dataclass(frozen=True)
class StaveRegime(_Record):
    """Regime of a stave record (:func:`rotorbearing.fiv.replay.stave_regime`).

    Attributes
    ----------
    regime : str
        One of :data:`rotorbearing.analysis.classify.REGIMES`.
    period : int or None
        Period in section crossings of a periodic record.
    reasons : tuple of str
    k01 : float or None
        0-1 test statistic [-].
    n_points : int or None
        Poincare section points.
    time_scale_s : float or None
    rosenstein_lyapunov_1_s : float or None
        Rosenstein's exponent from ``x`` [1/s] (reported, does not vote).
    rosenstein_lyapunov_per_cycle : float or None
        The same per mean section interval [-].
    section_spread : float or None
        Peak-to-peak of the section velocities over their mean magnitude [-].
    """

    regime: str | None = None
    period: int | None = None
    reasons: tuple = ()
    k01: float | None = None
    n_points: int | None = None
    time_scale_s: float | None = None
    rosenstein_lyapunov_1_s: float | None = None
    rosenstein_lyapunov_per_cycle: float | None = None
    section_spread: float | None = None

    _TUPLES = ("reasons",)
    _OPTIONAL_KEYS = ("k01", "n_points", "time_scale_s", "rosenstein_lyapunov_1_s",
                      "rosenstein_lyapunov_per_cycle", "section_spread")


@dataclass(frozen=True)
class ReplaySummary(_Record):
    """One reduced-model replay (one normal-force drive) of an FIV case.

    Attributes
    ----------
    status, message : str
    amplitude_m : float or None
        Half the peak-to-peak of the stave displacement over the second half [m].
    dominant_hz : float or None
        Dominant frequency of the displacement [Hz].
    band_peak_m_s2, band_peak_hz : float or None
        Friction-band peak of the stave acceleration [m/s^2] and its frequency [Hz].
    regime : str or None
        Regime of the replayed stave (:func:`~rotorbearing.fiv.replay.stave_regime`).
    fiv_present : bool or None
        Presence rule against the multibody constant-friction reference (None without one).
    benettin_lyapunov_1_s : float or None
        Largest Lyapunov exponent from the equations [1/s] (sine-fit and constant drives).
    nfev : int or None
        Right-hand-side evaluations of the replay.
    """

    status: str = ""
    message: str = ""
    amplitude_m: float | None = None
    dominant_hz: float | None = None
    band_peak_m_s2: float | None = None
    band_peak_hz: float | None = None
    regime: str | None = None
    fiv_present: bool | None = None
    benettin_lyapunov_1_s: float | None = None
    nfev: int | None = None

    _KEYS = {"band_peak_m_s2": "band_peak"}
    _OPTIONAL_KEYS = ("amplitude_m", "dominant_hz", "band_peak_m_s2", "band_peak_hz", "regime", "fiv_present",
                      "benettin_lyapunov_1_s", "nfev")

    @property
    def benettin_per_cycle(self):
        """Benettin exponent times the dominant period (per stick-slip cycle) [-], or None."""
        if self.benettin_lyapunov_1_s is None or not self.dominant_hz:
            return None
        return float(self.benettin_lyapunov_1_s) / float(self.dominant_hz)


@dataclass(frozen=True)
class ReducedReplays(_Record):
    """The three replays of an FIV case (:func:`rotorbearing.fiv.replay.replay_reduced`).

    Attributes
    ----------
    fitted_normal_force : SineFit
        The sine fit of the recorded normal force that drives ``sine_fit``.
    speed_m_s : float
        Journal surface speed [m/s].
    recorded, sine_fit, constant : ReplaySummary
        Driven by the recorded normal force, its sine fit, its mean.
    """

    fitted_normal_force: SineFit | None = None
    speed_m_s: float | None = None
    recorded: ReplaySummary | None = None
    sine_fit: ReplaySummary | None = None
    constant: ReplaySummary | None = None

    _NESTED = {"fitted_normal_force": lambda: SineFit, "recorded": lambda: ReplaySummary,
               "sine_fit": lambda: ReplaySummary, "constant": lambda: ReplaySummary}

    def drive(self, name) -> ReplaySummary | None:
        """The replay of drive ``name`` (one of :data:`REPLAY_DRIVES`)."""
        if name not in REPLAY_DRIVES:
            raise KeyError(f"unknown replay drive {name!r}; one of {REPLAY_DRIVES}")
        return getattr(self, name)


def _um(x):
    return None if x is None else 1e6 * float(x)


@dataclass(frozen=True)
class FIVCaseSummary(_Record):
    """Summary of one FIV case (:func:`rotorbearing.fiv.case.fiv_case`).

    The fields after ``fiv_present`` are None when a run did not succeed.

    Attributes
    ----------
    load_case : str
    speed_rpm : float
        Shaft speed [rpm].
    surface_speed_m_s : float
        Journal surface speed [m/s].
    friction_law : str
    status, message : str
        Of the multibody run.
    reference_status : str
        Of the constant-friction reference run.
    static_stern_bearing_force_n : float or None
        Static reaction of the stern bearing [N].
    static_segment_forces_n : tuple of float or None
        Static reaction of each segment [N].
    seconds_per_simulated_second : float or None
        CPU cost of the multibody run [s/s].
    stave_natural_frequency_hz : float
    stave_damping_ratio : float
        [-].
    band_hz : tuple of float
        Friction band (lo, hi) [Hz].
    fiv_present : bool or None
        FIV presence (None when a run failed or the band peak is not finite).
    preset : str or None
        Campaign preset (load comparison only).
    segment_index : int
        The most loaded segment, whose stave is analysed.
    friction_slope_s_m : float
        ``d mu / d v`` at the surface speed [s/m]; a pressure-dependent law at the static pressure of
        the analysed segment (:func:`rotorbearing.fiv.case.segment_pressure`).
    stave_damping_n_s_m, linear_damping_n_s_m : float
        Stave damping, and with the friction slope times the mean segment force [N s/m].
    band_peak_m_s2, band_peak_hz, band_rms_m_s2 : float
        Friction-band peak of the stave acceleration [m/s^2], its frequency [Hz], band RMS [m/s^2].
    lateral_rms_m_s2 : float
        RMS below the lateral frequency limit [m/s^2].
    lateral_peaks : tuple of (float, float)
        (frequency [Hz], amplitude [m/s^2]).
    reference_band_peak_m_s2 : float
        Band peak of the constant-friction reference [m/s^2].
    fiv_rule : str
        The presence rule with its numbers.
    stave_amplitude_m, stave_dominant_hz : float
        [m], [Hz].
    regime : StaveRegime
        Of the multibody stave.
    normal_force_total, normal_force_segment : NormalForceStats
        Whole bearing and most loaded segment.
    normal_force_min_segment_n : float
        Smallest segment force of the window [N].
    orbit_amplitude_y_m, orbit_amplitude_z_m, orbit_mean_eccentricity_m : float
        Journal orbit at mid-bearing [m].
    friction_torque_mean_n_m, drive_torque_mean_n_m : float
        [N m].
    reduced : ReducedReplays or None
        The replays (when run).
    detection_signal : str or None
        The measured signal: ``"housing_a_y"`` (housing horizontal acceleration, with
        ``housing.enabled``) or ``"stave_a"`` (the analysed stave's acceleration).
    detected : bool or None
        The detection rule (:func:`rotorbearing.analysis.detection.detect`) on that signal as
        measured (:func:`rotorbearing.analysis.sensor.measure`); None when not evaluated.
    detection_prominence_db : float or None
        Prominence of the friction band over its flanks in the measured record [dB].
    detection_peak_hz : float or None
        Frequency of the band's largest spectral density [Hz].
    measured_band_peak_m_s2 : float or None
        Friction-band peak of the measured record's amplitude spectrum [m/s^2].
    reference_detected : bool or None
    reference_detection_prominence_db : float or None
        The same rule on the constant-friction reference's measured record [-], [dB].
    detection_rule : str or None
        The detection with its numbers, or why it was not evaluated.
    detection_band_amplitude_m_s2 : float or None
        The friction band's amplitude in the measured record's Welch spectrum [m/s^2]
        (``Detection.band_amplitude_m_s2``, the quantity of the amplitude rule).
    detection_amplitude_db : float or None
        That amplitude over the declared noise floor of the rig [dB].
    detection_rules_fired : tuple of str or None
        The declared rules that fired on the measured record (``"prominence"``, ``"amplitude"``);
        ``detected`` follows the settings' ``verdict_rule``.
    reference_detection_band_amplitude_m_s2 : float or None
        The band amplitude of the constant-friction reference's measured record [m/s^2].
    """

    load_case: str = ""
    speed_rpm: float | None = None
    surface_speed_m_s: float | None = None
    friction_law: str = ""
    status: str = ""
    message: str = ""
    reference_status: str = ""
    static_stern_bearing_force_n: float | None = None
    static_segment_forces_n: tuple | None = None
    seconds_per_simulated_second: float | None = None
    stave_natural_frequency_hz: float | None = None
    stave_damping_ratio: float | None = None
    band_hz: tuple = ()
    fiv_present: bool | None = None
    preset: str | None = None
    segment_index: int | None = None
    friction_slope_s_m: float | None = None
    stave_damping_n_s_m: float | None = None
    linear_damping_n_s_m: float | None = None
    band_peak_m_s2: float | None = None
    band_peak_hz: float | None = None
    band_rms_m_s2: float | None = None
    lateral_rms_m_s2: float | None = None
    lateral_peaks: tuple | None = None
    reference_band_peak_m_s2: float | None = None
    fiv_rule: str | None = None
    stave_amplitude_m: float | None = None
    stave_dominant_hz: float | None = None
    regime: StaveRegime | None = None
    normal_force_total: NormalForceStats | None = None
    normal_force_segment: NormalForceStats | None = None
    normal_force_min_segment_n: float | None = None
    orbit_amplitude_y_m: float | None = None
    orbit_amplitude_z_m: float | None = None
    orbit_mean_eccentricity_m: float | None = None
    friction_torque_mean_n_m: float | None = None
    drive_torque_mean_n_m: float | None = None
    reduced: ReducedReplays | None = None
    detection_signal: str | None = None
    detected: bool | None = None
    detection_prominence_db: float | None = None
    detection_peak_hz: float | None = None
    measured_band_peak_m_s2: float | None = None
    reference_detected: bool | None = None
    reference_detection_prominence_db: float | None = None
    detection_rule: str | None = None
    detection_band_amplitude_m_s2: float | None = None
    detection_amplitude_db: float | None = None
    detection_rules_fired: tuple | None = None
    reference_detection_band_amplitude_m_s2: float | None = None

    _KEYS = {"band_peak_m_s2": "band_peak", "band_rms_m_s2": "band_rms", "lateral_rms_m_s2": "lateral_rms",
             "reference_band_peak_m_s2": "reference_band_peak"}
    _NESTED = {"regime": lambda: StaveRegime, "normal_force_total": lambda: NormalForceStats,
               "normal_force_segment": lambda: NormalForceStats, "reduced": lambda: ReducedReplays}
    _TUPLES = ("static_segment_forces_n", "band_hz", "lateral_peaks", "detection_rules_fired")
    # a failed case has only the header fields (as before); preset only in the load comparison
    _OPTIONAL_KEYS = tuple(f for f in (
        "preset", "segment_index", "friction_slope_s_m", "stave_damping_n_s_m", "linear_damping_n_s_m",
        "band_peak_m_s2", "band_peak_hz", "band_rms_m_s2", "lateral_rms_m_s2", "lateral_peaks",
        "reference_band_peak_m_s2", "fiv_rule", "stave_amplitude_m", "stave_dominant_hz", "regime",
        "normal_force_total", "normal_force_segment", "normal_force_min_segment_n", "orbit_amplitude_y_m",
        "orbit_amplitude_z_m", "orbit_mean_eccentricity_m", "friction_torque_mean_n_m", "drive_torque_mean_n_m",
        "reduced", "detection_signal", "detected", "detection_prominence_db", "detection_peak_hz",
        "measured_band_peak_m_s2", "reference_detected", "reference_detection_prominence_db", "detection_rule",
        "detection_band_amplitude_m_s2", "detection_amplitude_db", "detection_rules_fired",
        "reference_detection_band_amplitude_m_s2"))

    @property
    def completed(self) -> bool:
        """True when both runs succeeded and the FIV metrics exist."""
        return self.band_peak_m_s2 is not None

    def to_row(self) -> dict:
        """The flat row of summary.csv (keys :data:`SUMMARY_COLUMNS`; lengths in micrometres where named ``_um``)."""
        tot = self.normal_force_total or NormalForceStats()
        seg = self.normal_force_segment or NormalForceStats()
        fit = seg.sine_fit or SineFit()
        red = self.reduced or ReducedReplays()
        rec, sin, con = (r or ReplaySummary() for r in (red.recorded, red.sine_fit, red.constant))
        dom = tot.dominant_hz or ()
        return {
            "load_case": self.load_case,
            "speed_rpm": self.speed_rpm,
            "status": self.status,
            "band_peak_m_s2": self.band_peak_m_s2,
            "band_peak_hz": self.band_peak_hz,
            "reference_band_peak_m_s2": self.reference_band_peak_m_s2,
            "fiv_present": self.fiv_present,
            "regime": self.regime.regime if self.regime else None,
            "lateral_rms_m_s2": self.lateral_rms_m_s2,
            "stave_amplitude_um": _um(self.stave_amplitude_m),
            "stave_dominant_hz": self.stave_dominant_hz,
            "normal_force_mean_n": tot.mean_n,
            "normal_force_std_n": tot.std_n,
            "normal_force_dominant_hz": dom[0][0] if dom else None,
            "segment_force_mean_n": seg.mean_n,
            "segment_force_std_n": seg.std_n,
            "segment_sine_fit_amplitude_n": fit.amplitude_n,
            "segment_sine_fit_hz": fit.frequency_hz,
            "segment_sine_fit_r2": fit.r2,
            "static_stern_bearing_force_n": self.static_stern_bearing_force_n,
            "orbit_amplitude_y_um": _um(self.orbit_amplitude_y_m),
            "orbit_amplitude_z_um": _um(self.orbit_amplitude_z_m),
            "linear_damping_n_s_m": self.linear_damping_n_s_m,
            "reduced_recorded_amplitude_um": _um(rec.amplitude_m),
            "reduced_sine_amplitude_um": _um(sin.amplitude_m),
            "reduced_constant_amplitude_um": _um(con.amplitude_m),
            "reduced_recorded_fiv": rec.fiv_present,
            "reduced_sine_fiv": sin.fiv_present,
            "reduced_constant_fiv": con.fiv_present,
            "reduced_recorded_regime": rec.regime,
            "reduced_sine_regime": sin.regime,
            "reduced_constant_regime": con.regime,
            "benettin_sine_per_cycle": sin.benettin_per_cycle,
            "benettin_constant_per_cycle": con.benettin_per_cycle,
            "seconds_per_simulated_second": self.seconds_per_simulated_second,
            "detection_signal": self.detection_signal,
            "detected": self.detected,
            "detection_prominence_db": self.detection_prominence_db,
            "detection_peak_hz": self.detection_peak_hz,
            "measured_band_peak_m_s2": self.measured_band_peak_m_s2,
            "reference_detection_prominence_db": self.reference_detection_prominence_db,
            "detection_band_amplitude_m_s2": self.detection_band_amplitude_m_s2,
            "detection_amplitude_db": self.detection_amplitude_db,
            "detection_rules_fired": (None if self.detection_rules_fired is None
                                      else " ".join(self.detection_rules_fired) or "none"),
            "reference_detection_band_amplitude_m_s2": self.reference_detection_band_amplitude_m_s2,
        }
