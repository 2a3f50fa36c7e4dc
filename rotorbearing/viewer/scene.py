"""What the renderer draws: a built model with graphics added, or a replay scene for a stored solution.

Built model (:func:`decorate_built_model`): the model of
:func:`rotorbearing.multibody.build.build_multibody` with graphics attached to its shaft
bodies and a ground object carrying the bearing segments, the staves, the forward
support and the liner rings of every further bearing; a tuned mass damper is drawn on its
own mass point. Its physics is untouched; it is built for viewing only. The replay scene
draws the further bearings and the dampers at rest (the record has no signals to move them
by in the replay's reconstruction).

Replay scene (:func:`replay_scene`, :func:`solution_from_result`): a model that is never
solved -- one rigid body per shaft element and one point per stave -- whose coordinates
are reconstructed, frame by frame, from the recorded signals of a
:class:`~rotorbearing.results.SimulationResult`:

* the journal displacement at the segment centres (``journal_y``, ``journal_z``, relative
  to the bore, plus the bore offset) and at the forward support (``-forward_bearing_force /
  stiffness``) are joined by a natural cubic spline along the shaft (the model records
  the shaft only there, so between them the line is an interpolation, not the solution);
* the spin angle is the time integral of ``spin_rate`` from the start of the record;
* the staves slide along y by ``stave_x``.

Displacements are magnified by ``magnify`` (default 200: the 0.25 mm clearance is drawn
as 50 mm); the bore is drawn at ``R + magnify * c`` so that contact looks like contact.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from rotorbearing._validation import ParameterError, check_int, check_real
from rotorbearing.viewer import graphics as gr

__all__ = ["REQUIRED_SIGNALS", "ReplayScene", "decorate_built_model", "replay_scene", "solution_from_result",
           "params_from_result", "stave_width_m"]

#: Signals of a multibody result the replay needs.
REQUIRED_SIGNALS = ("journal_y", "journal_z", "spin_rate", "stave_x")


def stave_width_m(params):
    """Drawn stave width [m]: a twelfth of the journal circumference (as assumed for the stave mass)."""
    return np.pi * params.shaft.diameter_m / 12.0


def _stave_depth_m(bore_radius_m):
    return -(bore_radius_m + 0.5 * gr.STAVE_THICKNESS_M)


def decorate_built_model(built):
    """Attach graphics to a built (not yet assembled) model: shaft bodies, bearing segments, staves.

    Parameters
    ----------
    built : BuiltModel
        From :func:`rotorbearing.multibody.build.build_multibody`.

    Returns
    -------
    int
        The ground object added for the bearing, staves and forward support.
    """
    import exudyn.itemInterface as ei

    p, mbs = built.params, built.mbs
    shaft = built.shaft
    bodies = getattr(shaft, "body_numbers", None)
    if not bodies:
        raise ParameterError("viewer: the built model exposes no shaft body numbers (BuiltModel.shaft.body_numbers)")
    length = p.shaft.length_m / len(bodies)
    for b in bodies:
        mbs.SetObjectParameter(b, "VgraphicsData", gr.shaft_element(length, p.shaft.radius_m))
    bore = p.shaft.radius_m + p.stern_bearing.clearance_m
    import exudyn.graphics as g

    ground = gr.bearing_segments(p, bore_radius_m=bore) + gr.forward_support(p)
    for xc, ln in gr.stave_positions(p):
        ground += [g.Move(d, [xc, 0.0, _stave_depth_m(bore)]) for d in gr.stave_box(ln, stave_width_m(p))]
    ground += _further_components(built)
    return int(mbs.AddObject(ei.ObjectGround(visualization=ei.VObjectGround(graphicsData=ground))))


def _further_components(built):
    """Ground graphics of the further instances of a built model; a tuned mass damper is drawn on its
    own mass point instead (it moves with it)."""
    from rotorbearing.multibody.tmd import TunedMassDamperParams

    p = built.params
    for rec in p.components:
        if isinstance(rec, TunedMassDamperParams):
            built.mbs.SetObjectParameter(built.handles[rec.name].body, "VgraphicsData", gr.tuned_mass_damper(p, rec))
    return gr.further_components(p, records=[r for r in p.components if not isinstance(r, TunedMassDamperParams)])


@dataclass
class ReplayScene:
    """A model for replaying a stored solution (never solved).

    Attributes
    ----------
    SC, mbs : exudyn.SystemContainer, exudyn.MainSystem
    params : MultibodyParams
    magnify : float
        Displacement magnification [-].
    x_elements_m : ndarray
        Axial centres of the drawn shaft elements [m].
    shaft_objects, stave_objects : list of int
        Object numbers (rigid bodies, mass points).
    """

    SC: object
    mbs: object
    params: object
    magnify: float
    x_elements_m: np.ndarray
    shaft_objects: list
    stave_objects: list


def replay_scene(params, magnify=200.0):
    """Build and assemble the replay scene of ``params`` (see the module docstring).

    Parameters
    ----------
    params : MultibodyParams
    magnify : float
        Displacement magnification, in [1, 1e4].
    """
    import exudyn as exu
    import exudyn.itemInterface as ei

    magnify = check_real("magnify", magnify, 1.0, 1e4)
    SC = exu.SystemContainer()
    mbs = SC.AddSystem()
    n = params.shaft.n_elements
    length = params.shaft.length_m / n
    R = params.shaft.radius_m
    xs = (np.arange(n) + 0.5) * length
    shaft_objects = []
    for x in xs:
        nd = mbs.AddNode(ei.NodeRigidBodyRxyz(referenceCoordinates=[float(x), 0.0, 0.0, 0.0, 0.0, 0.0]))
        shaft_objects.append(int(mbs.AddObject(ei.ObjectRigidBody(
            mass=1.0, inertia=[1.0, 1.0, 1.0, 0.0, 0.0, 0.0], nodeNumber=nd,
            visualization=ei.VObjectRigidBody(graphicsData=gr.shaft_element(length, R))))))
    bore = R + magnify * params.stern_bearing.clearance_m
    mbs.AddObject(ei.ObjectGround(visualization=ei.VObjectGround(
        graphicsData=gr.bearing_segments(params, bore_radius_m=bore) + gr.forward_support(params)
        + gr.further_components(params, magnify=magnify))))
    stave_objects = []
    for xc, ln in gr.stave_positions(params):
        nd = mbs.AddNode(ei.NodePoint(referenceCoordinates=[xc, 0.0, _stave_depth_m(bore)]))
        stave_objects.append(int(mbs.AddObject(ei.ObjectMassPoint(
            mass=1.0, nodeNumber=nd,
            visualization=ei.VObjectMassPoint(graphicsData=gr.stave_box(ln, stave_width_m(params)))))))
    mbs.Assemble()
    return ReplayScene(SC, mbs, params, magnify, xs, shaft_objects, stave_objects)


def params_from_result(result):
    """The MultibodyParams stored in a multibody result's ``params``."""
    from rotorbearing.multibody.params import multibody_params_from_dict

    if not isinstance(result.params, dict) or "shaft" not in result.params:
        raise ParameterError("viewer: the result holds no multibody parameters (is it a reduced-model result?)")
    return multibody_params_from_dict(result.params, where="stored solution (meta.json params)")


def _bore_centre(params, x):
    sb = params.stern_bearing
    dx = np.asarray(x) - params.bearing_centre_m
    return sb.bore_offset_y_m + sb.bore_slope_y * dx, sb.bore_offset_z_m + sb.bore_slope_z * dx


def solution_from_result(scene, result, *, max_frames=2000):
    """Exudyn solution (the dict of ``exudyn.utilities.LoadSolutionFile``) of the replay scene.

    Parameters
    ----------
    scene : ReplayScene
    result : SimulationResult
        A multibody result with :data:`REQUIRED_SIGNALS` (``forward_bearing_force`` optional).
    max_frames : int
        At most this many frames, evenly spaced over the record (>= 2).

    Returns
    -------
    dict
        ``data`` (frames x (1 + n_ODE2): time, coordinates), ``columnsExported``,
        ``nColumns``, ``nRows``.
    """
    from scipy.interpolate import CubicSpline
    from scipy.integrate import cumulative_trapezoid

    missing = [s for s in REQUIRED_SIGNALS if s not in result.signals]
    if missing:
        raise ParameterError(f"viewer: the stored result lacks signal(s) {missing}; a multibody result has "
                             f"{list(REQUIRED_SIGNALS)}")
    max_frames = check_int("max_frames", max_frames, 2, 1_000_000)
    t = np.asarray(result.t, dtype=float)
    if t.size < 2:
        raise ParameterError(f"viewer: the stored result has {t.size} sample(s) (status {result.status!r}: "
                             f"{result.message}); nothing to replay")
    p, mag = scene.params, scene.magnify
    idx = np.unique(np.round(np.linspace(0, t.size - 1, min(t.size, max_frames))).astype(int))
    xs_seg = np.asarray(p.segment_centres_m())
    by, bz = _bore_centre(p, xs_seg)
    uy = np.asarray(result["journal_y"], dtype=float)[idx] + by   # (frames, n_seg)
    uz = np.asarray(result["journal_z"], dtype=float)[idx] + bz
    x_pts = xs_seg
    if "forward_bearing_force" in result.signals:
        f = np.asarray(result["forward_bearing_force"], dtype=float)[idx]
        k = p.forward_support.stiffness_n_m
        x_pts = np.r_[p.forward_support.position_m, xs_seg]
        uy = np.c_[-f[:, 0] / k, uy]
        uz = np.c_[-f[:, 1] / k, uz]
    xe = scene.x_elements_m
    if x_pts.size >= 2:
        sy, sz = CubicSpline(x_pts, uy.T, bc_type="natural"), CubicSpline(x_pts, uz.T, bc_type="natural")
        ey, ez = sy(xe).T, sz(xe).T                 # (frames, n_el)
        dy, dz = sy(xe, 1).T, sz(xe, 1).T
    else:  # one segment, no forward force: a rigid translation
        ey, ez = np.repeat(uy, xe.size, axis=1), np.repeat(uz, xe.size, axis=1)
        dy = dz = np.zeros_like(ey)
    phi = cumulative_trapezoid(np.asarray(result["spin_rate"], dtype=float), t, initial=0.0)[idx]
    c, s = np.cos(phi)[:, None], np.sin(phi)[:, None]
    # NodeRigidBodyRxyz: A = Rx(phi) Ry(theta) Rz(psi); the small tilts that give the global axis
    # slopes (dy, dz) at spin phi are psi = c dy + s dz, theta = s dy - c dz
    psi, theta = mag * (c * dy + s * dz), mag * (s * dy - c * dz)
    sd = scene.mbs.systemData
    n_ode2 = len(sd.GetODE2Coordinates())
    ltg_shaft = [list(sd.GetObjectLTGODE2(o)) for o in scene.shaft_objects]
    ltg_staves = [list(sd.GetObjectLTGODE2(o)) for o in scene.stave_objects]
    data = np.zeros((idx.size, 1 + n_ode2))
    data[:, 0] = t[idx]
    for j, ltg in enumerate(ltg_shaft):
        data[:, 1 + ltg[1]] = mag * ey[:, j]
        data[:, 1 + ltg[2]] = mag * ez[:, j]
        data[:, 1 + ltg[3]] = phi
        data[:, 1 + ltg[4]] = theta[:, j]
        data[:, 1 + ltg[5]] = psi[:, j]
    sx = np.asarray(result["stave_x"], dtype=float)[idx].reshape(idx.size, -1)
    if sx.shape[1] != len(ltg_staves):
        raise ParameterError(f"viewer: the result has {sx.shape[1]} stave(s), the parameters {len(ltg_staves)}")
    for j, ltg in enumerate(ltg_staves):
        data[:, 1 + ltg[1]] = mag * sx[:, j]
    return {"data": data, "columnsExported": [n_ode2, 0, 0, 0, 0, 0, 0], "nColumns": data.shape[1],
            "nRows": data.shape[0]}
