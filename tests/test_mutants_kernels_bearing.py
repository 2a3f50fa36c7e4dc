"""Tests of rotorbearing.kernels.bearing written for mutants that the suite let survive.

A frictionless bearing (no law) whose three shaft nodes are displaced together by 3.4e-4 m, beyond the
2.5e-4 m clearance, along +y, -y, +z or -z. Expected values, independent of the kernel: the bore is
round, so the generalised force of a displacement along y is that of the same displacement along z turned
by 90 degrees about the shaft axis ((f_y, f_z, m_x, m_y, m_z) -> (-f_z, f_y, m_x, -m_z, m_y)); and its size
is the linear contact law, n_seg K (delta - c) per node (K per segment, 6 segments on the 3 nodes as
2, 3, 1), within 1 % (the 1e-6 m onset smoothing against the 9e-5 m penetration). The suite's states all
had friction and a tilted contact normal, so a force exactly along y with no friction moment was never met.
"""

from __future__ import annotations

import numpy as np
import pytest

from rotorbearing.multibody.bearing_object import BearingKernel
from rotorbearing.multibody.contact_law import ContactLawParams
from rotorbearing.multibody.params import MultibodyParams

C, K, DELTA = 2.5e-4, 5e8 * 0.608 / 6, 3.4e-4
CP = ContactLawParams(clearance_m=C, stiffness_n_m=K, damping_n_s_m=1e-4 * K, radius_m=0.0925, v_reg_m_s=1e-2,
                      onset_m=1e-6)
SEG_NODE = np.array([0, 0, 1, 1, 1, 2])


def _kernel():
    xs = np.array(MultibodyParams().segment_centres_m())
    x_nodes = np.array([4.375, 4.625, 4.875])
    offs = np.zeros((6, 3))
    offs[:, 0] = xs - x_nodes[SEG_NODE]
    ref = np.zeros((3, 6))
    ref[:, 0] = x_nodes
    return BearingKernel(3, 6, ref, SEG_NODE, offs, np.arange(6), np.zeros((6, 2)), CP, None, True)


def _force(ev, dy, dz):
    q, qt = np.zeros(24), np.zeros(24)
    for j in range(3):
        q[6 * j + 1], q[6 * j + 2] = dy, dz
    return ev.force(q, qt)


def _turn(Q):
    """The node rows (f_y, f_z, m_x, m_y, m_z) turned by +90 degrees about the shaft axis."""
    out = Q.copy()
    for j in range(3):
        b = 6 * j
        out[b + 1], out[b + 2], out[b + 4], out[b + 5] = -Q[b + 2], Q[b + 1], -Q[b + 5], Q[b + 4]
    return out


@pytest.mark.parametrize("sign", [1.0, -1.0])
def test_frictionless_contact_along_y_is_the_turned_contact_along_z(sign):
    ev = _kernel()
    qy = _force(ev, sign * DELTA, 0.0)
    qz = _force(ev, 0.0, sign * DELTA)
    n_seg = np.bincount(SEG_NODE)
    np.testing.assert_allclose(np.abs(qz[2:18:6]), n_seg * K * (DELTA - C), rtol=1e-2)
    np.testing.assert_allclose(_turn(qy), qz, rtol=1e-12, atol=1e-9 * np.abs(qz).max())
