"""The interface every friction law implements, and the regularisation through zero.

A law gives the friction coefficient ``mu(v)`` as a function of the sliding-speed
magnitude ``v >= 0`` [m/s], and its slope ``dmu_dv(v)`` [s/m]. The sign of the
friction force follows the sliding velocity; :func:`signed_coefficient` smooths the
sign through zero so that an implicit or adaptive integrator can represent stick
(a very steep but finite slope around zero sliding speed).
"""

from __future__ import annotations

import abc

import numpy as np

__all__ = ["FrictionLaw", "signed_coefficient", "signed_coefficient_slope"]


class FrictionLaw(abc.ABC):
    """Speed-dependent friction coefficient.

    Subclasses are frozen dataclasses and implement :meth:`mu` and :meth:`dmu_dv`.

    Attributes
    ----------
    name : str
        Short identifier (``"paper_eq8"``, ``"quadratic_rpm"`` ...).
    valid_range_m_s : tuple of float
        Sliding speeds [m/s] over which the law was fitted or published.
    """

    name: str = "law"
    valid_range_m_s: tuple = (0.0, np.inf)

    @abc.abstractmethod
    def mu(self, v_m_s):
        """Friction coefficient [-] at sliding-speed magnitude ``v_m_s`` [m/s] (array-like)."""

    @abc.abstractmethod
    def dmu_dv(self, v_m_s):
        """Slope d mu / d v [s/m] at sliding-speed magnitude ``v_m_s`` [m/s]."""

    def __call__(self, v_m_s):
        return self.mu(v_m_s)


def signed_coefficient(law, v_slide_m_s, v_reg_m_s):
    """Signed, regularised friction coefficient ``mu(|v|) * tanh(v / v_reg)``.

    Parameters
    ----------
    law : FrictionLaw
    v_slide_m_s : array_like
        Signed sliding velocity [m/s].
    v_reg_m_s : float
        Regularisation speed [m/s] (> 0); below it the coefficient goes smoothly to
        zero, which stands in for stick.

    Returns
    -------
    ndarray
        Friction coefficient with the sign of the sliding velocity [-].
    """
    v = np.asarray(v_slide_m_s, dtype=float)
    return law.mu(np.abs(v)) * np.tanh(v / v_reg_m_s)


def signed_coefficient_slope(law, v_slide_m_s, v_reg_m_s):
    """Derivative of :func:`signed_coefficient` with respect to the sliding velocity [s/m]."""
    v = np.asarray(v_slide_m_s, dtype=float)
    a = np.abs(v)
    th = np.tanh(v / v_reg_m_s)
    return law.dmu_dv(a) * np.sign(v) * th + law.mu(a) * (1.0 - th**2) / v_reg_m_s
