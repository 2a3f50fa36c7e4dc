"""``rotorbearing static``: static equilibrium of the loaded shaft in the stern bearing.

Examples
--------
``rotorbearing static --load-case 0.2mpa --json`` prints a JSON object with
"stern_bearing_force_n" (total normal force), "forward_bearing_force_n" (y, z),
"segment_forces_n", "eccentricity_m" (per segment), "max_eccentricity_m",
"residual_n" and "relative_residual" (force balance), "applied_load_n" and
"load_case". Without ``--json`` a short table is printed. ``--params FILE``
(repeatable) overrides parameters; the load case file
``models/load_cases/<name>.toml`` is applied last.
"""

from __future__ import annotations

import json
from pathlib import Path

from rotorbearing._validation import ParameterError
from rotorbearing.presets import LOAD_CASE_DIR  # noqa: F401  (folder of the load-case files)


def load_case_names():
    """Names of the load cases available in ``models/load_cases/`` (file stems, sorted)."""
    return sorted(p.stem for p in LOAD_CASE_DIR.glob("*.toml"))


def load_case_path(name: str) -> Path:
    """Path of load case ``name``; an unknown name raises ParameterError listing the allowed names."""
    names = load_case_names()
    if name not in names:
        raise ParameterError(f"load case = {name!r} is unknown; allowed names: {names}")
    return LOAD_CASE_DIR / f"{name}.toml"


def add_parser(sub):
    p = sub.add_parser(
        "static",
        help="static equilibrium of the shaft in the stern bearing (bearing forces, eccentricity)",
        description="Static equilibrium (no spin, no friction) of the Exudyn model for a load case.",
    )
    p.add_argument("--load-case", default="zero-load", help="load case name (models/load_cases/NAME.toml)")
    p.add_argument("--params", type=Path, action="append", default=None, help="parameter TOML file(s) (repeatable)")
    p.add_argument("--set", dest="overrides", action="append", default=[], metavar="NAME=VALUE",
                   help="override one value, e.g. --set tmd.mass_kg=30 (repeatable)")
    p.add_argument("--json", action="store_true", help="print a JSON object instead of the table")
    p.set_defaults(func=run)


def static_summary(load_case: str, params_files=(), overrides=None) -> dict:
    """Static equilibrium of a load case as a JSON-ready dict (every component's summary under
    ``"components"``, by instance name)."""
    from rotorbearing.api.params import override
    from rotorbearing.multibody.params import load_multibody_params
    from rotorbearing.multibody.static import solve_static

    path = load_case_path(load_case)
    params = override(load_multibody_params(*(list(params_files or ()) + [path])), overrides or {})
    res = solve_static(params)
    out = {"load_case": load_case}
    out.update(res.to_dict())
    return out


def run(args) -> int:
    from rotorbearing.commands.simulate import parse_set

    out = static_summary(args.load_case, args.params, parse_set(args.overrides))
    if args.json:
        print(json.dumps(out, indent=2))
    else:
        print(f"load case                 {out['load_case']}")
        print(f"applied load [N]          {out['applied_load_n']:.1f}")
        print(f"stern bearing force [N]   {out['stern_bearing_force_n']:.1f}")
        fy, fz = out["forward_bearing_force_n"]
        print(f"forward bearing force [N] y {fy:.1f}, z {fz:.1f}")
        print("segment forces [N]        " + ", ".join(f"{v:.1f}" for v in out["segment_forces_n"]))
        print("eccentricity [mm]         " + ", ".join(f"{1e3 * v:.4f}" for v in out["eccentricity_m"]))
        for name, part in out["components"].items():
            if name not in ("supports", "loads", "stern_bearing", "housing"):
                print(f"{name}: " + "; ".join(f"{k} {v}" for k, v in part.items()))
        print(f"relative residual         {out['relative_residual']:.2e}")
    return 0 if out["converged"] else 1
