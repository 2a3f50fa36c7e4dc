"""Exudyn graphics of the stern shaft, the bearing segments, the staves and the further components (pure, no model).

Lengths [m]; the axis is global x (x = 0 forward end), z up. The staves sit at the
bottom of the bore, where the journal rests under load, and slide along +y (the
journal surface there moves along +y for the positive spin about +x).
"""

from __future__ import annotations

__all__ = ["LINER_THICKNESS_M", "STAVE_THICKNESS_M", "shaft_element", "bearing_segments", "stave_box",
           "stave_positions", "forward_support", "tuned_mass_damper", "further_components", "COLORS"]

#: Drawn thickness of the liner ring [m] (graphics only; the model's liner is a stiffness law).
LINER_THICKNESS_M = 0.03
#: Drawn thickness of a stave [m].
STAVE_THICKNESS_M = 0.02

COLORS = {
    "shaft": [0.75, 0.78, 0.85, 1.0],
    "stripe": [0.85, 0.2, 0.15, 1.0],
    "segment_a": [0.2, 0.45, 0.8, 0.35],
    "segment_b": [0.1, 0.7, 0.5, 0.35],
    "stave": [0.95, 0.6, 0.1, 1.0],
    "support": [0.3, 0.3, 0.3, 0.6],
    "tmd": [0.55, 0.25, 0.7, 1.0],
}


def _g():
    import exudyn.graphics as g

    return g


def shaft_element(length_m, radius_m, *, stripe=True):
    """One shaft segment in body coordinates: a cylinder along x centred at 0, and a stripe showing spin.

    Returns
    -------
    list of dict
        Exudyn graphics data.
    """
    g = _g()
    out = [g.Cylinder(pAxis=[-0.5 * length_m, 0.0, 0.0], vAxis=[length_m, 0.0, 0.0], radius=radius_m,
                      color=COLORS["shaft"], nTiles=24)]
    if stripe:
        w = 0.25 * radius_m
        out.append(g.Brick(centerPoint=[0.0, 0.0, radius_m], size=[0.98 * length_m, w, 0.1 * radius_m],
                           color=COLORS["stripe"]))
    return out


def bearing_segments(params, *, bore_radius_m):
    """Translucent liner rings, one per contact segment, alternating in colour (global coordinates).

    Parameters
    ----------
    params : MultibodyParams
    bore_radius_m : float
        Inner radius of the rings [m] (journal radius + clearance, magnified in a replay).
    """
    g = _g()
    seg = params.segment_length_m
    out = []
    for i, xc in enumerate(params.segment_centres_m()):
        out.append(g.Cylinder(pAxis=[xc - 0.48 * seg, 0.0, 0.0], vAxis=[0.96 * seg, 0.0, 0.0],
                              radius=bore_radius_m + LINER_THICKNESS_M, radiusInner=bore_radius_m,
                              color=COLORS["segment_a" if i % 2 == 0 else "segment_b"], nTiles=32))
    return out


def stave_positions(params):
    """(axial centre [m], axial length [m]) of each modelled stave: one per segment, or one lumped."""
    if params.stave.lumped:
        return [(params.bearing_centre_m, params.stern_bearing.length_m)]
    return [(xc, params.segment_length_m) for xc in params.segment_centres_m()]


def stave_box(length_m, width_m):
    """A stave in its own coordinates (centred at 0): a box ``length x width x STAVE_THICKNESS_M``."""
    g = _g()
    return [g.Brick(centerPoint=[0.0, 0.0, 0.0], size=[0.9 * length_m, width_m, STAVE_THICKNESS_M],
                    color=COLORS["stave"])]


def forward_support(params):
    """The forward support as a short dark ring around the shaft (global coordinates)."""
    g = _g()
    r = params.shaft.radius_m
    x = params.forward_support.position_m
    return [g.Cylinder(pAxis=[x - 0.04, 0.0, 0.0], vAxis=[0.08, 0.0, 0.0], radius=1.35 * r, radiusInner=1.05 * r,
                       color=COLORS["support"], nTiles=24)]


def tuned_mass_damper(params, record):
    """A tuned mass damper in its own coordinates (its node on the shaft axis at 0): a cube of the
    damper's mass in steel (7850 kg/m^3, edge at least half the shaft radius), hung below the shaft."""
    g = _g()
    r = params.shaft.radius_m
    edge = max(0.5 * r, (float(record.mass_kg) / 7850.0) ** (1.0 / 3.0))
    return [g.Brick(centerPoint=[0.0, 0.0, -(1.4 * r + 0.5 * edge)], size=[edge, edge, edge], color=COLORS["tmd"])]


def further_components(params, *, magnify=1.0, records=None):
    """Ground graphics of the instances of ``params.components`` (global coordinates).

    A further contact bearing: its liner rings (:func:`bearing_segments` of its bearing view) at
    the bore ``R + magnify * c`` of its own clearance; a tuned mass damper: its cube at its station
    (:func:`tuned_mass_damper`). Other kinds are not drawn.

    Parameters
    ----------
    params : MultibodyParams
    magnify : float
        Displacement magnification of the drawing [-] (the bore is drawn at ``R + magnify * c``).
    records : sequence of records or None
        Draw these instances of ``params`` only (None: all of ``params.components``).
    """
    from rotorbearing.multibody.params_bearing import ContactBearingParams
    from rotorbearing.multibody.tmd import TunedMassDamperParams

    g = _g()
    out = []
    for rec in params.components if records is None else records:
        if isinstance(rec, ContactBearingParams):
            view = params.bearing_view(rec)
            out += bearing_segments(view, bore_radius_m=view.shaft.radius_m + magnify * rec.bearing.clearance_m)
        elif isinstance(rec, TunedMassDamperParams):
            out += [g.Move(d, [float(rec.position_m), 0.0, 0.0]) for d in tuned_mass_damper(params, rec)]
    return out
