"""Linear theory in the multibody model: with load-independent friction (H0) the
supercritical onset of stave oscillation is where steady sliding loses linear stability, c + N dmu/dv = 0."""

from __future__ import annotations

import math

import numpy as np
import pytest

#: Grid step of the stave damping ratio [-].
GRID_STEP = 0.01


def _run(load, speed, zeta):
    from rotorbearing.campaign.load_comparison import campaign_params
    from rotorbearing.multibody.simulate import simulate_multibody

    # start at speed (ramp_s = 0) with the staves preloaded at their static friction deflection: the
    # staves begin next to steady sliding, so a small oscillation grows or does not by linear stability
    # alone (a ramp through the steeper low-speed slope would start a stick-slip cycle first)
    p = campaign_params(load, speed, "quick", overrides={
        "operating": {"ramp_s": 0.0, "settle_s": 0.0, "record_s": 0.04}, "stave": {"damping_ratio": zeta}})
    r = simulate_multibody(p)
    assert r.success, r.message
    return p, r


def _growth(r, j):
    """Envelope growth of stave j's velocity: ratio of the RMS over the last and the first quarter of the
    window, and the rate ln(ratio) / (time between the quarters' centres) [1/s]."""
    v = r["stave_v"][:, j] - r["stave_v"][:, j].mean()
    q = len(v) // 4
    ratio = float(np.std(v[-q:]) / np.std(v[:q]))
    return ratio, math.log(ratio) / float(r.t[-q // 2] - r.t[q // 2])


@pytest.mark.parametrize("load, speed", [("0.2mpa", 141.0), ("zero-load", 87.0)])
def test_h0_supercritical_onset_matches_linear_stability(load, speed):
    """On a grid of stave damping ratios with step 0.01 around the linear boundary zeta_crit = -N mu'(v) /
    (2 sqrt(k m)) (N the mean force of the most loaded segment in steady sliding, v the surface speed;
    about 0.038 at 0.2 MPa, 141 rpm and 0.089 at zero load, 87 rpm), a stave started next to steady sliding grows (by more
    than e over 30 ms) exactly below the boundary: the grown/not-grown boundary of the grid lies within one
    grid step of zeta_crit. Above it the stave keeps only its small response to the shaft (ratio about 1).
    The growth rate at the lowest grid point equals the linear one, omega_n (zeta_crit - zeta), within 10 %
    (measured within 5 %): the shaft coupling barely changes the stave's linear damping."""
    from rotorbearing.multibody.build import resolve_friction_law
    from rotorbearing.units import rpm_to_rad_s

    # the linearisation point: steady sliding, from a well-damped run (zeta 0.3, no growth); its mean
    # segment forces differ from the static ones (friction shifts the journal sideways in the bore)
    p0, r0 = _run(load, speed, 0.3)
    law = resolve_friction_law(p0.friction_law)
    m, k, _ = p0.stave_modal()
    fn = r0["normal_force"].mean(axis=0)
    j = int(np.argmax(fn))
    v = float(rpm_to_rad_s(speed)) * p0.shaft.radius_m
    zc = -fn[j] * float(law.dmu_dv(v)) / (2.0 * math.sqrt(k * m))
    grid = GRID_STEP * (np.floor(zc / GRID_STEP) + np.arange(-1, 3))  # two points below, two above
    grown = {}
    rates = {}
    for z in grid:
        _, r = _run(load, speed, float(z))
        ratio, rate = _growth(r, j)
        grown[float(z)] = ratio > math.e
        rates[float(z)] = rate
    below = [z for z in grown if grown[z]]
    above = [z for z in grown if not grown[z]]
    assert below and above, grown
    assert max(below) < min(above), grown  # one boundary
    boundary = 0.5 * (max(below) + min(above))
    assert abs(boundary - zc) <= GRID_STEP, (boundary, zc, grown)
    wn = 2.0 * math.pi * p0.stave.natural_frequency_hz
    z_low = float(grid[0])
    assert rates[z_low] == pytest.approx(wn * (zc - z_low), rel=0.10)
