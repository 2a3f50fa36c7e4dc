"""The viewer draws the further instances: a second bearing's liner rings and a tuned mass damper.

Expected values: the geometry the drawing must have, from the parameters alone: a ring per segment of
the second bearing spanning 96 % of its segment inside [aft_end - length, aft_end], with the inner radius
R + magnify c (R = 92.5 mm, c of that bearing); the damper a cube of edge (m / 7850 kg/m^3)^(1/3) at its
station. Exudyn's graphics are plain data, so no display is needed.
"""

from __future__ import annotations

import numpy as np
import pytest

import rotorbearing as rb
from rotorbearing.viewer import graphics as gr

MID = {"kind": "contact_bearing", "name": "mid_bearing",
       "bearing": {"aft_end_m": 2.8, "length_m": 0.3, "n_segments": 3, "clearance_m": 4.0e-4}}
TMD = {"kind": "tuned_mass_damper", "name": "tmd", "position_m": 1.5, "mass_kg": 60.0, "stiffness_n_m": 2e6}


def _params():
    return rb.override(rb.load_params(), {"components": [MID, TMD]})


def test_further_components_geometry():
    """Three rings in [2.5, 2.8] m with inner radius R + 50 c (magnify 50), then one cube at x = 1.5 m."""
    p = _params()
    parts = gr.further_components(p, magnify=50.0)
    assert len(parts) == 3 + 1
    R, c = p.shaft.radius_m, 4.0e-4
    for i, ring in enumerate(parts[:3]):
        pts = np.asarray(ring["points"], dtype=float).reshape(-1, 3)
        lo, hi = 2.5 + 0.1 * i, 2.5 + 0.1 * (i + 1)
        assert pts[:, 0].min() == pytest.approx(lo + 0.02 * 0.1, abs=1e-12)
        assert pts[:, 0].max() == pytest.approx(hi - 0.02 * 0.1, abs=1e-12)
        r = np.hypot(pts[:, 1], pts[:, 2])
        assert r.min() == pytest.approx(R + 50.0 * c, rel=1e-9)
        assert r.max() == pytest.approx(R + 50.0 * c + gr.LINER_THICKNESS_M, rel=1e-9)
    cube = np.asarray(parts[3]["points"], dtype=float).reshape(-1, 3)
    edge = (60.0 / 7850.0) ** (1.0 / 3.0)
    assert cube[:, 0].max() - cube[:, 0].min() == pytest.approx(edge, rel=1e-9)
    assert 0.5 * (cube[:, 0].max() + cube[:, 0].min()) == pytest.approx(1.5, abs=1e-12)
    assert cube[:, 2].max() == pytest.approx(-1.4 * R, rel=1e-9)


def test_records_filter_and_no_components():
    """``records`` limits the drawing; a model without further instances draws nothing more."""
    p = _params()
    assert len(gr.further_components(p, records=[p.component("tmd")])) == 1
    assert gr.further_components(rb.load_params()) == []


@pytest.mark.exudyn
def test_decorated_built_model_draws_them():
    """The built model's ground object carries the stern bearing's and the second bearing's rings; the
    damper's mass point carries its cube (viewing only: the graphics are set before assembly)."""
    from rotorbearing.multibody.build import build_multibody
    from rotorbearing.viewer.scene import decorate_built_model

    p = rb.override(_params(), {"shaft.n_elements": 10})
    built = build_multibody(p)
    ground = decorate_built_model(built)
    data = built.mbs.GetObject(ground, addGraphicsData=True)["VgraphicsData"]
    pts = np.concatenate([np.asarray(d["points"], dtype=float).reshape(-1, 3) for d in data])
    mid = pts[(pts[:, 0] > 2.5) & (pts[:, 0] < 2.8)]  # only the second bearing lies there
    assert len(mid) > 0
    assert np.hypot(mid[:, 1], mid[:, 2]).min() == pytest.approx(p.shaft.radius_m + 4.0e-4, rel=1e-6)  # float32
    stern = pts[pts[:, 0] > p.bearing_aft_end_m - p.stern_bearing.length_m]
    assert len(stern) > 0
    body = built.mbs.GetObject(built.handles["tmd"].body, addGraphicsData=True)["VgraphicsData"]
    cube = np.concatenate([np.asarray(d["points"], dtype=float).reshape(-1, 3) for d in body])
    assert cube[:, 0].max() - cube[:, 0].min() == pytest.approx((60.0 / 7850.0) ** (1.0 / 3.0), rel=1e-6)
