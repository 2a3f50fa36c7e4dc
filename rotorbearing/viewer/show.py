"""Open Exudyn's renderer on a built model or replay a stored solution in its solution viewer.

:func:`view_model` shows the model of a parameter set (a load case) as built;
:func:`view_solution` replays a stored multibody result (``rotorbearing simulate
--store-solution``) with :func:`exudyn.interactive.SolutionViewer`. With ``screenshot``
both draw one frame off-line into a PNG file and close the window (this also works
under a virtual display, ``xvfb-run``); without it they wait until the window is closed.
Without a display they raise :class:`~rotorbearing.viewer.display.NoDisplayError`
before Exudyn is asked to open a window.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from rotorbearing._validation import ParameterError
from rotorbearing.viewer.display import NoDisplayError, require_display

__all__ = ["WINDOW_SIZE", "SOLUTION_FOLDER", "store_solution", "load_solution", "view_model", "view_solution"]

#: Render window size [pixels] (width, height).
WINDOW_SIZE = (1024, 640)
#: Sub-folder of a case folder that holds the stored solution.
SOLUTION_FOLDER = "solution"


def store_solution(result, case_dir) -> Path:
    """Store what the viewer needs of a multibody result: ``case_dir/solution/`` (signals.npz, meta.json).

    Returns
    -------
    Path
        The solution folder.
    """
    from rotorbearing.viewer.scene import REQUIRED_SIGNALS

    missing = [s for s in REQUIRED_SIGNALS if s not in result.signals]
    if missing:
        raise ParameterError(f"store_solution: the result lacks signal(s) {missing} (status {result.status!r})")
    return result.save(Path(case_dir) / SOLUTION_FOLDER)


def load_solution(path):
    """Read a stored solution: a case folder holding ``solution/``, or the solution folder itself."""
    from rotorbearing.results import SimulationResult

    path = Path(path)
    for folder in (path / SOLUTION_FOLDER, path):
        if (folder / "meta.json").is_file() and (folder / "signals.npz").is_file():
            return SimulationResult.load(folder)
    raise ParameterError(f"{path}: no stored solution (expected {path / SOLUTION_FOLDER}/meta.json); run the case "
                         f"with `rotorbearing simulate ... --out {path} --store-solution` first")


def _settings(SC):
    v = SC.visualizationSettings
    v.view0.window.renderWindowSize = list(WINDOW_SIZE)
    v.general.backgroundColor = [1.0, 1.0, 1.0, 1.0]
    v.general.useGradientBackground = False
    v.general.autoFitScene = True
    v.general.showSolverInformation = False
    v.view0.scene.drawWorldBasis = False
    v.view0.scene.drawCoordinateSystem = False
    v.nodes.show = False
    v.markers.show = False
    v.sensors.show = False
    v.connectors.show = False
    v.loads.show = False
    v.openGL.multiSampling = 4
    # z up, seen from slightly above the shaft axis and from aft-starboard (rotate with the mouse;
    # the staves sit at the bottom of the bore, inside the translucent liner)
    v.openGL.advanced.initialModelRotation = _VIEW_ROTATION.tolist()


def _rot(axis, deg):
    c, s = np.cos(np.radians(deg)), np.sin(np.radians(deg))
    i, j = {"x": (1, 2), "y": (2, 0), "z": (0, 1)}[axis]
    m = np.eye(3)
    m[i, i], m[i, j], m[j, i], m[j, j] = c, -s, s, c
    return m


#: Model rotation of the initial view (rows: screen axes in model coordinates).
_VIEW_ROTATION = (_rot("x", -82.0) @ _rot("z", -35.0)).T


def _start(SC):
    require_display()
    if not SC.renderer.Start():
        raise NoDisplayError("no display: Exudyn's renderer could not open a window (OpenGL/GLFW start failed)")
    SC.renderer.ZoomAll()


def _screenshot(SC, path) -> Path:
    import matplotlib.pyplot as plt

    from rotorbearing.io import atomic_write_bytes

    _start(SC)
    try:
        SC.renderer.DoIdleTasks(0.2, printPauseMessage=False)
        img = np.asarray(SC.renderer.RedrawAndGetImage())
    finally:
        SC.renderer.Stop()
    import io

    buf = io.BytesIO()
    plt.imsave(buf, img, format="png")
    return atomic_write_bytes(Path(path), buf.getvalue())


def view_model(params, *, screenshot=None):
    """Show the multibody model of ``params`` as built (reference configuration) in Exudyn's renderer.

    Parameters
    ----------
    params : MultibodyParams
        E.g. ``rotorbearing.load_params(load_case="0.2mpa")``.
    screenshot : path-like, optional
        Draw one frame into this PNG file and close, instead of waiting for the window.

    Returns
    -------
    Path or None
        The screenshot file.

    Raises
    ------
    NoDisplayError
        No screen (one line; ``rotorbearing view`` exits with status 2).
    """
    from rotorbearing.multibody.build import build_multibody
    from rotorbearing.viewer.scene import decorate_built_model

    params.check_rigid_chain("the viewer")  # it draws the chain's bodies
    built = build_multibody(params)
    decorate_built_model(built)
    built.mbs.Assemble()
    _settings(built.SC)
    if screenshot is not None:
        return _screenshot(built.SC, screenshot)
    _start(built.SC)
    print("Exudyn renderer: close the window or press Q to quit", flush=True)
    try:
        built.SC.renderer.DoIdleTasks(printPauseMessage=False)  # until the window is closed
    finally:
        built.SC.renderer.Stop()
    return None


def view_solution(source, *, magnify=200.0, screenshot=None, frame=-1, max_frames=2000):
    """Replay a stored multibody solution in Exudyn's renderer and solution viewer.

    Parameters
    ----------
    source : SimulationResult or path-like
        A result, a case folder with ``solution/`` or the solution folder.
    magnify : float
        Displacement magnification [-] (default 200), in [1, 1e4].
    screenshot : path-like, optional
        Draw frame ``frame`` into this PNG file and close, instead of the interactive viewer.
    frame : int
        Frame of the screenshot (default the last).
    max_frames : int
        Frames of the replay, evenly spaced over the record.

    Returns
    -------
    Path or None
        The screenshot file.
    """
    import exudyn as exu

    from rotorbearing.results import SimulationResult
    from rotorbearing.viewer.scene import params_from_result, replay_scene, solution_from_result

    result = source if isinstance(source, SimulationResult) else load_solution(source)
    scene = replay_scene(params_from_result(result), magnify)
    sol = solution_from_result(scene, result, max_frames=max_frames)
    _settings(scene.SC)
    n = sol["nRows"]
    row = frame if frame >= 0 else n + frame
    if not 0 <= row < n:
        raise ParameterError(f"frame = {frame} must lie in [-{n}, {n - 1}] (the replay has {n} frames)")
    from exudyn.utilities import SetSolutionState

    SetSolutionState(scene.mbs, sol, row, exu.ConfigurationType.Current)
    if screenshot is not None:
        SetSolutionState(scene.mbs, sol, row, exu.ConfigurationType.Visualization, sendRedrawSignal=False)
        return _screenshot(scene.SC, screenshot)
    _start(scene.SC)
    try:
        from exudyn.interactive import SolutionViewer

        SolutionViewer(scene.mbs, sol, runOnStart=True, runMode=0,
                       title=f"rotorbearing: {result.params.get('load_case', {}).get('name', '')} "
                             f"x{magnify:g} displacements")
    finally:
        scene.SC.renderer.Stop()
    return None
