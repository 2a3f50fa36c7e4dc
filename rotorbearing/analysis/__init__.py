"""Post-processing of simulated and measured responses (pure numpy/scipy functions).

* :mod:`~rotorbearing.analysis.spectrum` -- amplitude spectra, peaks, band RMS;
* :mod:`~rotorbearing.analysis.poincare` -- stroboscopic samples, section crossings,
  description of a Poincare set;
* :mod:`~rotorbearing.analysis.lyapunov` -- largest Lyapunov exponent (Benettin, Rosenstein);
* :mod:`~rotorbearing.analysis.chaos01` -- Gottwald-Melbourne 0-1 test;
* :mod:`~rotorbearing.analysis.classify` -- regime classification;
* :mod:`~rotorbearing.analysis.plot` -- figures (imported on demand, not here).
"""

from rotorbearing.analysis.chaos01 import zero_one_test
from rotorbearing.analysis.classify import RegimeResult, RegimeThresholds, classify_ode, classify_regime
from rotorbearing.analysis.lyapunov import largest_lyapunov_ode, largest_lyapunov_series
from rotorbearing.analysis.poincare import (
    poincare_structure,
    section_crossings,
    section_event,
    stroboscopic,
    stroboscopic_sampled,
)
from rotorbearing.analysis.spectrum import amplitude_spectrum, band_peak, band_rms, dominant_frequencies

__all__ = [
    "amplitude_spectrum",
    "dominant_frequencies",
    "band_peak",
    "band_rms",
    "stroboscopic",
    "stroboscopic_sampled",
    "section_crossings",
    "section_event",
    "poincare_structure",
    "largest_lyapunov_ode",
    "largest_lyapunov_series",
    "zero_one_test",
    "RegimeResult",
    "RegimeThresholds",
    "classify_regime",
    "classify_ode",
]
