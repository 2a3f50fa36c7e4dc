"""The interface every friction law implements, and the regularisation through zero.

A law gives the friction coefficient ``mu(v)`` as a function of the sliding-speed
magnitude ``v >= 0`` [m/s], and its slope ``dmu_dv(v)`` [s/m]. The sign of the
friction force follows the sliding velocity; :func:`signed_coefficient` smooths the
sign through zero so that an implicit or adaptive integrator can represent stick
(a very steep but finite slope around zero sliding speed).

Every law of :mod:`rotorbearing.friction` also gives its compiled kernel spec
(:meth:`FrictionLaw.kernel`, see :mod:`rotorbearing.kernels.friction`), and its ``mu``,
``dmu_dv`` and signed coefficient are evaluated by that kernel, the same code the
simulations run. A law written elsewhere that implements only ``mu`` and ``dmu_dv``
works where Python evaluates the law (the reduced model, :func:`signed_coefficient`);
the compiled paths (the multibody bearing and staves, compiled replays) call
:meth:`FrictionLaw.kernel`, which raises a TypeError naming such a law.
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

    #: True for a law whose mu depends on the contact pressure as well as the speed.
    pressure_dependent = False

    def dmu_dp(self, v_m_s, p_pa=None):
        """Slope d mu / d p [1/Pa]: 0 for a law of the speed alone (override for load-dependent laws)."""
        out = np.zeros(np.broadcast(v_m_s, 0.0 if p_pa is None else p_pa).shape)
        return float(out) if out.ndim == 0 else out

    def __call__(self, v_m_s):
        return self.mu(v_m_s)

    def kernel(self):
        """Kernel spec ``(code, coef)`` of :mod:`rotorbearing.kernels.friction`.

        Raises
        ------
        TypeError
            For a law without a compiled form (only ``mu`` and ``dmu_dv`` in Python).
        """
        raise TypeError(
            f"friction law {getattr(self, 'name', '?')!r} ({type(self).__name__}) has no compiled kernel; "
            "the compiled paths need one of the laws of rotorbearing.friction (or a kernel() method)"
        )


def signed_coefficient(law, v_slide_m_s, v_reg_m_s, p_pa=None):
    """Signed, regularised friction coefficient ``mu(|v|, p) * tanh(v / v_reg)``.

    Parameters
    ----------
    law : FrictionLaw
    v_slide_m_s : array_like
        Signed sliding velocity [m/s].
    v_reg_m_s : float
        Regularisation speed [m/s] (> 0); below it the coefficient goes smoothly to
        zero, which stands in for stick.
    p_pa : array_like or None
        Contact pressure [Pa] (broadcast against the velocity), for the pressure-dependent
        laws; None: the law's default (its reference pressure; ignored by the others).

    Returns
    -------
    ndarray
        Friction coefficient with the sign of the sliding velocity [-].
    """
    return _signed(law, v_slide_m_s, v_reg_m_s, p_pa)[0]


def signed_coefficient_slope(law, v_slide_m_s, v_reg_m_s, p_pa=None):
    """Derivative of :func:`signed_coefficient` with respect to the sliding velocity [s/m]."""
    return _signed(law, v_slide_m_s, v_reg_m_s, p_pa)[1]


def _signed(law, v_slide_m_s, v_reg_m_s, p_pa=None):
    """(coefficient, slope) of the signed law: the compiled kernel for laws that have one."""
    v = np.asarray(v_slide_m_s, dtype=float)
    check = getattr(law, "check_speeds", None)
    if check is None:  # a Python-only law: its own mu and dmu_dv, the kernel's regularised sign
        from rotorbearing.kernels.friction import regularised_sign_array

        a = np.abs(v)
        flat = np.ascontiguousarray(v.ravel())
        m = np.ascontiguousarray(np.broadcast_to(law.mu(a), v.shape), dtype=float).ravel()
        dm = np.ascontiguousarray(np.broadcast_to(law.dmu_dv(a), v.shape), dtype=float).ravel()
        mu, dmu = regularised_sign_array(m, dm, flat, 1.0 / float(v_reg_m_s))
        if v.ndim == 0:
            return float(mu[0]), float(dmu[0])
        return mu.reshape(v.shape), dmu.reshape(v.shape)
    from rotorbearing.kernels.friction import signed_mu_array

    check(np.abs(v))
    code, coef = law.kernel()
    if p_pa is None and not law.pressure_dependent:
        flat = np.ascontiguousarray(v.ravel())
        p_flat = np.zeros_like(flat)
    else:
        v, p = np.broadcast_arrays(v, law.check_pressures(p_pa))
        # like the simulations, no out-of-table error here: the kernel holds or extrapolates
        flat, p_flat = np.ascontiguousarray(v.ravel()), np.ascontiguousarray(p.ravel())
    mu, dmu, _ = signed_mu_array(code, coef, flat, p_flat, 1.0 / float(v_reg_m_s))
    if v.ndim == 0:
        return float(mu[0]), float(dmu[0])
    return mu.reshape(v.shape), dmu.reshape(v.shape)
