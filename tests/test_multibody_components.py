"""The component protocol of the multibody model and the compiled kernels' cache.

Each test says what it checks and where the expected value comes from.
"""

import json
import subprocess
import sys

import numpy as np
import pytest

from rotorbearing.multibody.params import LoadCase, MultibodyParams, OperatingParams

LOADED = LoadCase(name="0.2mpa", bearing_pressure_pa=0.2e6)


def _short(**sections):
    import dataclasses

    p = MultibodyParams(load_case=LOADED, operating=OperatingParams(ramp_s=0.01, settle_s=0.0, record_s=0.01))
    return dataclasses.replace(p, **{k: dataclasses.replace(getattr(p, k), **v) for k, v in sections.items()})


@pytest.mark.exudyn
def test_linear_bearing_component_runs_through_simulate_multibody():
    """The lower bound (stern_bearing.model = "linear") is a component and runs through simulate_multibody:
    its static solve balances weight + 0.2 MPa load (statics: the components' forces on the shaft sum to
    zero, residual below 1e-9 of the load), and its spring forces carry the load the forward support does
    not (stern + forward = weight + p D L)."""
    from rotorbearing.multibody.simulate import simulate_multibody

    p = _short(stern_bearing={"model": "linear"})
    res = simulate_multibody(p)
    assert res.success, res.message
    st = res.info["static"]
    load = p.shaft.mass_kg * 9.81 + 0.2e6 * 0.185 * 0.608
    assert st["applied_load_n"] == pytest.approx(load, rel=1e-12)
    assert st["relative_residual"] < 1e-9
    assert st["stern_bearing_force_yz_n"][1] + st["forward_bearing_force_n"][1] == pytest.approx(load, rel=1e-9)
    assert set(res.signals) >= {"normal_force", "normal_force_total", "drive_torque", "spin_rate"}
    assert res.units["normal_force"] == "N" and res.settings["build"]["components"][-1] == "LinearBearing"


@pytest.mark.exudyn
def test_extra_component_adds_its_signal_without_touching_the_others():
    """A new part of the model is one component: a displacement probe on the aft segment is added through
    simulate_multibody(extra_components=...); its signal and unit appear in the result and the default
    components' signals keep their names. The probe adds no mass and no load, so the static stern-bearing
    force equals that of the run without it (to 1e-6 relative: the same equations)."""
    import exudyn.itemInterface as eii

    from rotorbearing.multibody.component import Component, stored
    from rotorbearing.multibody.simulate import SIGNAL_UNITS, simulate_multibody

    class AftProbe(Component):
        name = "aft_probe"

        def add(self, mbs, built):
            import exudyn as exu

            sh = built.handles["shaft"]
            return int(mbs.AddSensor(eii.SensorBody(bodyNumber=sh.body_numbers[-1], localPosition=[0.0, 0.0, 0.0],
                                                    outputVariableType=exu.OutputVariableType.Displacement,
                                                    storeInternal=True, writeToFile=False)))

        def signals(self, built, t, keep, ts):
            z = stored(built.mbs, built.handles[self.name], keep)[:, 3]
            return {"aft_probe_z": (np.interp(ts, t, z), "m")}

    p = _short()
    base = simulate_multibody(p)
    res = simulate_multibody(p, extra_components=(AftProbe(),))
    assert res.success and base.success
    assert res.units["aft_probe_z"] == "m" and res["aft_probe_z"].shape == res.t.shape
    assert set(res.signals) - {"aft_probe_z"} == set(SIGNAL_UNITS) == set(base.signals)
    assert res.info["static"]["stern_bearing_force_n"] == pytest.approx(base.info["static"]["stern_bearing_force_n"],
                                                                       rel=1e-6)


_CACHE_PROBE = """
import json
from numba.core.registry import CPUDispatcher
from rotorbearing.kernels import bearing, contact, friction, staves, warm_up
warm_up()
out = {}
for m in (bearing, contact, friction, staves):
    for name, obj in vars(m).items():
        if isinstance(obj, CPUDispatcher) and obj.__module__ == m.__name__ and obj.signatures:
            out[m.__name__ + "." + name] = [sum(obj.stats.cache_hits.values()), sum(obj.stats.cache_misses.values())]
print(json.dumps(out))
"""


def test_kernels_load_from_numba_cache_in_a_new_process():
    """The compiled kernels are cached (numba cache=True): after this session's start-up compiled them
    (tests/conftest.py), a fresh interpreter's warm-up loads every kernel it calls from numba's cache and
    compiles none (numba's own counters: a cache hit for each of the ten entry points, no miss). Counted,
    not timed (was a wall-clock bound of 5 s against the 10-20 s of a compilation, flaky on a loaded machine)."""
    out = subprocess.run([sys.executable, "-c", _CACHE_PROBE], capture_output=True, text=True, timeout=300,
                         check=True)
    stats = json.loads(out.stdout.strip().splitlines()[-1])
    assert len(stats) >= 10, stats
    assert all(hits >= 1 and misses == 0 for hits, misses in stats.values()), stats
