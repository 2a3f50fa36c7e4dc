"""The analysis settings of a case, as one validated, frozen record.

Everything that turns a simulated run into verdicts, besides the model itself: the presence
rule and its bands (:class:`~rotorbearing.analysis.fiv_metrics.FIVSettings`), the rig's sensor chain
(:class:`~rotorbearing.analysis.sensor.SensorSettings`), the two detection rules on the measured
record, band prominence and band amplitude over the rig's noise floor, with their margins and the
rule that makes the verdict (:class:`~rotorbearing.analysis.detection.DetectionSettings`) and the spectral statements
(:class:`~rotorbearing.analysis.rig_spectrum.SpectrumSettings`). The record is part of a case
specification (``rotorbearing.case.CaseSpec``), is declared in the preset files
(``models/presets/*.toml``, table ``[analysis]``) and is stored with every case result, so that it
enters the case's fingerprint: a cached case is reused only under the same settings.

The friction band and the lateral region are one setting each (``band_hz``,
``lateral_max_hz``), applied to every rule that reads them; their defaults are
:mod:`rotorbearing.analysis.bands`.

File layout (every key optional; the defaults are the records' defaults)::

    [analysis]
    band_hz = [1100.0, 1600.0]       # friction band [Hz]
    lateral_max_hz = 800.0           # lateral-vibration region [Hz]
    [analysis.fiv]                   # presence_ratio, presence_floor
    [analysis.detection]             # flank_hz, segment_s, margin_db (prominence rule),
                                     # noise_floor_m_s2, amplitude_margin_db (amplitude rule), verdict_rule
    [analysis.sensor]                # noise_density, sample_rate_hz, cutoff_fraction, filter_order, seed,
                                     # filter_kind, stopband_db, stopband_fraction
    [analysis.spectrum]              # segment_s, peak_margin_db

Example
-------
>>> s = AnalysisSettings.from_dict({"detection": {"segment_s": 0.025}})
>>> s.band_hz, s.detection.segment_s, s.fiv.band_hi_hz
((1100.0, 1600.0), 0.025, 1600.0)
>>> AnalysisSettings.from_dict(s.to_dict()) == s
True
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field

from rotorbearing._validation import ParameterError
from rotorbearing.analysis.bands import FRICTION_BAND_HZ, LATERAL_MAX_HZ
from rotorbearing.analysis.detection import DetectionSettings
from rotorbearing.analysis.fiv_metrics import FIVSettings
from rotorbearing.analysis.rig_spectrum import SpectrumSettings
from rotorbearing.analysis.sensor import SensorSettings

__all__ = ["AnalysisSettings"]

#: Sub-tables -> (record type, its fields that the top-level band_hz / lateral_max_hz set).
_PARTS = {
    "fiv": (FIVSettings, {"band_lo_hz", "band_hi_hz", "lateral_max_hz"}),
    "detection": (DetectionSettings, {"band_lo_hz", "band_hi_hz"}),
    "sensor": (SensorSettings, set()),
    "spectrum": (SpectrumSettings, {"lateral_hi_hz"}),
}


@dataclass(frozen=True)
class AnalysisSettings:
    """Presence rule, sensor chain, detection rule and spectrum settings of a case (module docstring).

    Parameters
    ----------
    fiv : FIVSettings
    detection : DetectionSettings
    sensor : SensorSettings
    spectrum : SpectrumSettings

    Raises
    ------
    ParameterError
        A part of the wrong type, or the parts disagree on the friction band or the lateral
        region (one setting each: give them as ``band_hz``, ``lateral_max_hz``).
    """

    fiv: FIVSettings = field(default_factory=FIVSettings)
    detection: DetectionSettings = field(default_factory=DetectionSettings)
    sensor: SensorSettings = field(default_factory=SensorSettings)
    spectrum: SpectrumSettings = field(default_factory=SpectrumSettings)

    def __post_init__(self):
        for name, (cls, _) in _PARTS.items():
            if not isinstance(getattr(self, name), cls):
                raise ParameterError(f"analysis.{name} must be a {cls.__name__}, got {type(getattr(self, name)).__name__}")
        fiv_band = (self.fiv.band_lo_hz, self.fiv.band_hi_hz)
        det_band = (self.detection.band_lo_hz, self.detection.band_hi_hz)
        if fiv_band != det_band:
            raise ParameterError(f"analysis: the friction band is one setting (analysis.band_hz), but the presence "
                                 f"rule has {fiv_band} Hz and the detection rule {det_band} Hz")
        if self.fiv.lateral_max_hz != self.spectrum.lateral_hi_hz:
            raise ParameterError(f"analysis: the lateral region is one setting (analysis.lateral_max_hz), but the "
                                 f"presence rule has {self.fiv.lateral_max_hz} Hz and the spectrum "
                                 f"{self.spectrum.lateral_hi_hz} Hz")

    @property
    def band_hz(self) -> tuple[float, float]:
        """The friction band (lower, upper edge) [Hz]."""
        return (self.fiv.band_lo_hz, self.fiv.band_hi_hz)

    @property
    def lateral_max_hz(self) -> float:
        """Upper edge of the lateral-vibration region [Hz]."""
        return self.fiv.lateral_max_hz

    @classmethod
    def from_dict(cls, table=None, *, where: str = "analysis settings") -> AnalysisSettings:
        """The settings of an ``[analysis]`` table (module docstring); unknown keys raise ParameterError
        naming the key and ``where`` (the file)."""
        from rotorbearing.io import dataclass_from_dict

        table = {} if table is None else table
        if not isinstance(table, dict):
            raise ParameterError(f"{where} [analysis]: expected a table, got {type(table).__name__}")
        allowed = {"band_hz", "lateral_max_hz", *_PARTS}
        unknown = sorted(set(table) - allowed)
        if unknown:
            raise ParameterError(f"{where} [analysis]: unknown key(s) {unknown}; allowed: {sorted(allowed)}")
        band = table.get("band_hz", FRICTION_BAND_HZ)
        if not isinstance(band, (list, tuple)) or len(band) != 2:
            raise ParameterError(f"{where} [analysis]: band_hz must be [lower, upper] in Hz, got {band!r}")
        lateral = table.get("lateral_max_hz", LATERAL_MAX_HZ)
        shared = {"band_lo_hz": band[0], "band_hi_hz": band[1], "lateral_max_hz": lateral, "lateral_hi_hz": lateral}
        parts = {}
        for name, (part_cls, set_above) in _PARTS.items():
            sub = table.get(name, {})
            if not isinstance(sub, dict):
                raise ParameterError(f"{where} [analysis.{name}]: expected a table, got {type(sub).__name__}")
            clash = sorted(set(sub) & set(shared))
            if clash:
                raise ParameterError(f"{where} [analysis.{name}]: {clash} are set once for all rules, as "
                                     f"[analysis] band_hz / lateral_max_hz")
            parts[name] = dataclass_from_dict(part_cls, {**{k: shared[k] for k in set_above}, **sub},
                                              where=f"{where} [analysis.{name}]")
        return cls(**parts)

    def to_dict(self) -> dict:
        """The ``[analysis]`` table of these settings, every value written out (the inverse of :meth:`from_dict`)."""
        out = {"band_hz": list(self.band_hz), "lateral_max_hz": self.lateral_max_hz}
        for name, (_, set_above) in _PARTS.items():
            out[name] = {k: v for k, v in dataclasses.asdict(getattr(self, name)).items() if k not in set_above}
        return out
