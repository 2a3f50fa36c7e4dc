"""The linear model ``M q'' + C q' + K q = 0`` about steady sliding, shared by both ways of building it.

:class:`LinearModel` holds what the numpy assembly
(:class:`rotorbearing.stability.assembly.AssembledModel`) and the Exudyn linearisation
(:class:`rotorbearing.stability.linearise.LinearisedModel`) have in common: the speed, the matrices, the
shape basis and the coordinate groups, and the analyses made of them (eigenvalues, complex modes, the
staves cut from the rest, the stave-only criterion). Each subclass says through three small methods where
its staves are and what their contact state is; nothing else of it is read here.

The stave-only criterion (the onset of the 1-DOF stave oscillator, the paper's linearised model)::

    c_k + N_k <dmu/dv>_k,   N_k = sum_{i on k} N_i,   N_k <dmu/dv>_k = sum_{i on k} N_i dmu/dv_i

per stave ``k`` over the contact segments ``i`` under it: the stave's damping plus its normal force
times the normal-force-weighted friction slope (:func:`rotorbearing.kernels.oscillator.linearised_damping`);
negative, steady sliding of the stave alone is unstable.

Examples
--------
>>> from rotorbearing.multibody.params import MultibodyParams
>>> from rotorbearing.stability.assembly import assemble_linear_model
>>> m = assemble_linear_model(MultibodyParams(), 87.0)
>>> m.stave_only_damping_n_s_m().shape, bool(m.eigenvalues().imag.min() >= 0.0)
((6,), True)
"""

from __future__ import annotations

import abc
import dataclasses
from dataclasses import dataclass

import numpy as np

__all__ = ["LinearModel"]


@dataclass(frozen=True, eq=False)
class LinearModel(abc.ABC):
    """``M q'' + C q' + K q = 0`` about steady sliding at one speed (module docstring).

    Attributes
    ----------
    speed_rpm : float
        Shaft speed [rpm].
    spin_rad_s : float
        The same speed [rad/s].
    mass, damping, stiffness : ndarray (n, n)
        ``M`` [kg, kg m^2], ``C`` [N s/m, ...], ``K`` [N/m, ...] in the model's coordinates ``q``
        (SI); damping and stiffness non-symmetric.
    basis : ndarray (n_full, n)
        Shape (full) coordinates ``= basis @ q``.
    mass_full : ndarray (n_full, n_full)
        Mass in the shape coordinates (energy shares of the modes).
    groups : dict of str -> ndarray
        Shape-coordinate indices of the named groups ("stave", "shaft bending", "torsion", ...).

    Notes
    -----
    A subclass provides :meth:`_stave_coordinates`, :meth:`_segment_contact` and
    :meth:`_stave_damping`; they are methods with names of their own, so that no dataclass field of a
    subclass shadows (and takes as its default) an attribute of this class.
    """

    speed_rpm: float
    spin_rad_s: float
    mass: np.ndarray
    damping: np.ndarray
    stiffness: np.ndarray
    basis: np.ndarray
    mass_full: np.ndarray
    groups: dict

    @abc.abstractmethod
    def _stave_coordinates(self) -> np.ndarray:
        """Index in ``q`` of every stave (empty for held staves)."""

    @abc.abstractmethod
    def _segment_contact(self) -> tuple:
        """``(segment_stave, normal_force_n, friction_slope_s_m)`` of every contact segment: the stave
        under it [-], its steady normal force N_i [N] and friction slope dmu/dv_i [s/m], arrays (n_seg,)."""

    @abc.abstractmethod
    def _stave_damping(self):
        """Damping c of the staves [N s/m]: a float (all alike) or an array (n_staves,)."""

    def eigenvalues(self) -> np.ndarray:
        """Eigenvalues of the state matrix [1/s], one of each conjugate pair (Im >= 0), least stable first.

        No eigenvectors: the fast path of the maps (:meth:`modes` for shapes and classification).
        """
        from rotorbearing.analysis.complex_modes import state_matrix

        lam = np.linalg.eigvals(state_matrix(self.mass, self.damping, self.stiffness))
        lam = lam[lam.imag >= 0.0]
        return lam[np.argsort(-lam.real)]

    def modes(self, **kwargs):
        """:func:`rotorbearing.analysis.complex_modes.complex_modes` with this model's groups and basis.

        Parameters
        ----------
        **kwargs
            Passed on (``classify``, ``n_track_steps``, ``unstable_tol_1_s``, ...).

        Returns
        -------
        ComplexModes
        """
        from rotorbearing.analysis.complex_modes import complex_modes

        return complex_modes(self.mass, self.damping, self.stiffness, groups=self.groups, basis=self.basis,
                             shape_mass=self.mass_full, **kwargs)

    def decoupled_staves(self):
        """The same model with every stiffness and damping term between a stave and the rest zeroed.

        Returns
        -------
        LinearModel
            Of the same class; each stave is then the 1-DOF oscillator ``m x'' + c_lin x' + k x = 0``
            of its own diagonal terms.
        """
        K, C = self.stiffness.copy(), self.damping.copy()
        s = np.asarray(self._stave_coordinates(), dtype=int)
        rest = np.setdiff1d(np.arange(K.shape[0]), s)
        for A in (K, C):
            A[np.ix_(s, rest)] = 0.0
            A[np.ix_(rest, s)] = 0.0
        return dataclasses.replace(self, damping=C, stiffness=K)

    def stave_only_damping_n_s_m(self) -> np.ndarray:
        """The stave-only criterion ``c + sum_i N_i dmu/dv_i`` of every stave over its segments [N s/m].

        Returns
        -------
        ndarray (n_staves,)
            ``n_staves = max(segment_stave) + 1``; negative: the stave alone is unstable (module
            docstring, :func:`rotorbearing.kernels.oscillator.linearised_damping`).
        """
        from rotorbearing.kernels.oscillator import linearised_damping

        seg_stave, fn, slope = (np.asarray(a) for a in self._segment_contact())
        n_st = int(seg_stave.max()) + 1 if seg_stave.size else 0
        c = np.broadcast_to(np.asarray(self._stave_damping(), dtype=float), (n_st,))
        n_k = np.bincount(seg_stave, weights=fn, minlength=n_st)
        ns_k = np.bincount(seg_stave, weights=fn * slope, minlength=n_st)
        return np.array([linearised_damping(float(ck), float(n), float(f / n) if n > 0 else 0.0)
                         for ck, n, f in zip(c, n_k, ns_k)])
