# %% [markdown]
# # 1. Zero load against 0.2 MPa at one speed (multibody model)
#
# Load parameters and load cases, override a value, build and simulate the Exudyn model,
# look at the results, and judge friction-induced vibration (FIV) the way the load
# comparison does.
#
# Settings: ``--quick`` uses the load comparison's ``"quick"`` preset (10 shaft elements,
# 4 bearing segments, 0.09 s simulated; the script takes about 10 s). The full settings are the
# ``"default"`` preset (20 elements, 6 segments, 0.05 s ramp + 0.05 s settling + 0.2 s
# record; the script takes about 30 s on 2 cores).

# %%
import os
import sys

if "__file__" in globals():  # run as a script: _settings.py sits beside it (in a notebook: the cwd)
    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from _settings import settings  # noqa: E402

import numpy as np  # noqa: E402

import rotorbearing as rb  # noqa: E402
from rotorbearing.io import save_figure  # noqa: E402

quick, out = settings("t1_load_comparison")
preset = "quick" if quick else "default"
SPEED_RPM = 87.0   # the paper's Fig. 3 speed; the negative-slope range is 22-141 rpm

# %% [markdown]
# ## Parameters
#
# ``load_params`` reads ``models/stern_shaft.toml``-style files (default: the package
# defaults, which are that file), a load case and a speed. Everything is SI; every value
# is checked, and a bad one names itself and its allowed range.

# %%
p = rb.load_params(load_case="0.2mpa", speed_rpm=SPEED_RPM)
print(f"extra load {p.extra_load_n:.0f} N on the {1e3 * p.stern_bearing.length_m:g} mm bearing, "
      f"stave {p.stave.natural_frequency_hz:g} Hz")
p_damped = rb.override(p, {"stave.damping_ratio": 0.05})          # a validated copy
print("stave damping ratio:", p.stave.damping_ratio, "->", p_damped.stave.damping_ratio)
try:
    rb.override(p, {"stern_bearing.clearance_m": -1e-3})
except rb.ParameterError as exc:
    print("rejected:", exc)

# %% [markdown]
# ## Build and simulate one case
#
# ``build`` gives the Exudyn model (``built.mbs``) for inspection or the viewer;
# ``simulate`` builds, finds the static equilibrium, ramps the speed up and records.

# %%
params = {lc: rb.load_comparison_params(lc, SPEED_RPM, preset) for lc in ("zero-load", "0.2mpa")}
built = rb.build(params["0.2mpa"])
print(f"Exudyn model: {built.mbs.systemData.NumberOfNodes()} nodes, {built.mbs.systemData.NumberOfObjects()} objects")

results = {lc: rb.simulate(pp) for lc, pp in params.items()}
for lc, res in results.items():
    print(f"{lc}: {res.status}, {res.t.size} samples, {res.wall_time_s:.1f} s wall, "
          f"mean normal force {np.mean(res['normal_force_total']):.4g} N")
    assert res.success, res.message

# %% [markdown]
# ## The result object
#
# ``res.signals`` (arrays, first axis time), ``res.units``, ``res.to_frame()`` (a pandas
# DataFrame if pandas is installed, else a numpy structured array, same column names),
# ``res.plot(names)`` (a matplotlib figure), ``res.save(folder)`` / ``SimulationResult.load``.

# %%
res = results["0.2mpa"]
frame = res.to_frame()
print(type(frame).__name__, "with columns", list(frame.dtype.names if hasattr(frame, "dtype") else frame.columns)[:5],
      "...")
save_figure(res.plot(["stave_a", "normal_force", "journal_z_mid"]), out / "signals_0.2mpa.png")
res.save(out / "result_0.2mpa")
assert rb.SimulationResult.load(out / "result_0.2mpa")["stave_x"].shape == res["stave_x"].shape

# %% [markdown]
# ## Is there FIV? Zero load against 0.2 MPa
#
# ``compare_loads`` runs each load case with the negative-slope friction law and with a
# constant friction coefficient (the reference) and compares the stave acceleration's peak
# in the 1.1-1.6 kHz band (``docs/conventions.md``). Two runs per load case.

# %%
cmp = rb.compare_loads(SPEED_RPM, out / "compare", preset=preset)
print(f"{'load case':>10} {'FIV':>5} {'band peak [m/s^2]':>18} {'reference':>10} {'stave amplitude [um]':>21}")
for lc, s in cmp.items():  # typed results (rotorbearing.case.CaseResult: the FIVCaseSummary fields, the spec)
    print(f"{lc:>10} {str(s.fiv_present):>5} {s.band_peak_m_s2:18.4g} {s.reference_band_peak_m_s2:10.4g} "
          f"{1e6 * s.stave_amplitude_m:21.4g}")
assert all(s.fiv_present is not None for s in cmp.values())
print("ok")
