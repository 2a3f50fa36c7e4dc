"""The shared linear-model base (:mod:`rotorbearing.stability.linear_model`) on a model built by hand.

References (none is the code under test): the stave-only criterion ``c + N1 dmu/dv_1 + N2 dmu/dv_2``
written out here from hand-chosen numbers (the paper's linearised stave damping summed over the two
segments under one stave); the decoupling checked entry by entry against the hand-built matrices; the
decoupled stave's eigenvalue against the closed-form root of ``m s^2 + c s + k = 0`` of its diagonal.
"""

from __future__ import annotations

import cmath
from dataclasses import dataclass

import numpy as np
import pytest

from rotorbearing.stability.assembly import AssembledModel
from rotorbearing.stability.linear_model import LinearModel
from rotorbearing.stability.linearise import LinearisedModel

# coordinates [shaft y, shaft twist, stave]: the stave is q[2]; two contact segments, both on it
M = np.diag([400.0, 3.0, 2.5])
K = np.array([[5.0e7, 1.0e4, -2.0e5],
              [3.0e3, 8.0e5, -7.0e2],
              [-1.5e5, 4.0e2, 6.0e6]])
C = np.array([[900.0, 30.0, -80.0],
              [25.0, 40.0, -6.0],
              [-70.0, 5.0, 150.0]])
FN_N = np.array([800.0, 300.0])  # N_1, N_2 [N]
SLOPE_S_M = np.array([-0.05, 0.02])  # dmu/dv_1, dmu/dv_2 [s/m]
C_STAVE_N_S_M = 120.0


@dataclass(frozen=True, eq=False)
class HandModel(LinearModel):
    stave_damping_n_s_m: object
    segment_stave: np.ndarray
    normal_force_n: np.ndarray
    friction_slope_s_m: np.ndarray

    def _stave_coordinates(self):
        return np.array([2])

    def _segment_contact(self):
        return self.segment_stave, self.normal_force_n, self.friction_slope_s_m

    def _stave_damping(self):
        return self.stave_damping_n_s_m


def hand_model(c=C_STAVE_N_S_M, segment_stave=(0, 0), fn_n=FN_N, slope_s_m=SLOPE_S_M):
    return HandModel(speed_rpm=87.0, spin_rad_s=87.0 * np.pi / 30.0, mass=M, damping=C, stiffness=K,
                     basis=np.eye(3), mass_full=M, groups={"stave": np.array([2])}, stave_damping_n_s_m=c,
                     segment_stave=np.asarray(segment_stave), normal_force_n=np.asarray(fn_n),
                     friction_slope_s_m=np.asarray(slope_s_m))


def test_stave_only_damping_is_c_plus_sum_n_slope():
    """One stave on two segments: c + N1 dmu/dv_1 + N2 dmu/dv_2 = 120 - 40 + 6 = 86 N s/m (by hand)."""
    want = C_STAVE_N_S_M + 800.0 * -0.05 + 300.0 * 0.02
    got = hand_model().stave_only_damping_n_s_m()
    assert got.shape == (1,)
    np.testing.assert_allclose(got, [want], rtol=1e-14)
    np.testing.assert_allclose(got, [86.0], rtol=1e-14)


def test_stave_only_damping_broadcasts_per_stave_damping():
    """Two staves (segments 0, 1 on stave 0, segment 2 on stave 1) with their own c [N s/m]: c_0 + N1 s1 +
    N2 s2 and c_1 + N3 s3 (by hand); a scalar c is the same for both."""
    kw = dict(segment_stave=(0, 0, 1), fn_n=np.r_[FN_N, 500.0], slope_s_m=np.r_[SLOPE_S_M, -0.01])
    got = hand_model(c=np.array([120.0, 60.0]), **kw).stave_only_damping_n_s_m()
    np.testing.assert_allclose(got, [120.0 - 40.0 + 6.0, 60.0 + 500.0 * -0.01], rtol=1e-14)
    got = hand_model(c=120.0, **kw).stave_only_damping_n_s_m()
    np.testing.assert_allclose(got, [86.0, 120.0 - 5.0], rtol=1e-14)


def test_decoupled_staves_zeroes_exactly_the_stave_rest_terms():
    """K and C lose exactly their stave<->rest entries (rows and columns 2 against 0, 1); all others,
    the mass and the class stay; the stave's eigenvalue is then the root of 2.5 s^2 + 150 s + 6e6."""
    m = hand_model()
    dec = m.decoupled_staves()
    assert type(dec) is HandModel and dec.stave_damping_n_s_m == m.stave_damping_n_s_m
    coupling = np.zeros((3, 3), dtype=bool)
    coupling[2, :2] = coupling[:2, 2] = True
    for new, old in ((dec.stiffness, K), (dec.damping, C)):
        assert np.all(new[coupling] == 0.0)
        np.testing.assert_array_equal(new[~coupling], old[~coupling])
    np.testing.assert_array_equal(dec.mass, M)
    np.testing.assert_array_equal(m.stiffness, K)  # the original untouched
    root = (-150.0 + cmath.sqrt(150.0 ** 2 - 4.0 * 2.5 * 6.0e6)) / (2.0 * 2.5)
    lam = dec.eigenvalues()
    assert np.min(np.abs(lam - root)) < 1e-10 * abs(root)


def test_subclasses_share_the_base():
    """Both builders' models are LinearModels and the base itself cannot be built without the hooks."""
    assert issubclass(AssembledModel, LinearModel) and issubclass(LinearisedModel, LinearModel)
    with pytest.raises(TypeError, match="abstract"):
        LinearModel(speed_rpm=1.0, spin_rad_s=0.1, mass=M, damping=C, stiffness=K, basis=np.eye(3),
                    mass_full=M, groups={})
