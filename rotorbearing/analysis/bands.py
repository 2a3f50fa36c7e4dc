"""The frequency regions of the paper's vibration spectra, declared once.

The paper reads friction-induced vibration from "small-peak groups in the range from 1.1 kHz
to 1.6 kHz" of the bearing's horizontal vibration spectrum, and the shaft's lateral vibration
from the harmonics below 800 Hz (section 3.1, Figs 3 and 10). Every setting, default and figure
that needs these regions reads them from here: the presence rule
(:class:`~rotorbearing.analysis.fiv_metrics.FIVSettings`), the detection rule
(:class:`~rotorbearing.analysis.detection.DetectionSettings`), the spectral statements
(:class:`~rotorbearing.analysis.rig_spectrum.SpectrumSettings`) and the plots; a case that uses
other regions says so in its analysis settings (:class:`~rotorbearing.analysis.settings.AnalysisSettings`).
"""

from __future__ import annotations

__all__ = ["FRICTION_BAND_HZ", "LATERAL_MAX_HZ"]

#: The friction band (lower, upper edge) [Hz]: paper, section 3.1.
FRICTION_BAND_HZ = (1100.0, 1600.0)

#: Upper edge of the lateral-vibration region [Hz]: paper, section 3.1.
LATERAL_MAX_HZ = 800.0
