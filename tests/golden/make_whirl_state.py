"""Write whirl_state_54rpm.npz: a run-down state from which the static solve's Newton fails.

The final state of realization 1 of the calibrated preset's zero-load run-down 141 -> 87 -> 54 rpm
(`rotorbearing run load-comparison --preset calibrated`, 2026-12-18): there the journal whirls round
the bore, and the static solve of the next speed (43 rpm) started from it did not converge, which
failed the case until `rotorbearing.multibody.simulate.static_from` retried from the assembled
configuration. tests/test_rig_protocol.py::test_static_solve_from_a_whirl_state_is_retried reads it.
Run: ``python tests/golden/make_whirl_state.py`` (about 15 s of CPU).
"""

from pathlib import Path

import numpy as np

from rotorbearing.case.ensemble import preset_ensemble, realization_spec
from rotorbearing.case.rundown import run_rundown, rundown_specs
from rotorbearing.case.spec import CaseOutputs

OUT = Path(__file__).with_name("whirl_state_54rpm.npz")


def main():
    settings = preset_ensemble("calibrated")
    specs = rundown_specs("calibrated", "zero-load", (141.0, 87.0, 54.0), outputs=CaseOutputs(reference=False))
    chain = run_rundown([realization_spec(s, settings, 1)[0] for s in specs])
    st = chain.results[-1].final_state
    arrays = {f"system_{i}": np.asarray(a) for i, a in enumerate(st.system_state)}
    for cname, parts in st.components.items():
        for k, v in parts.items():
            arrays[f"component__{cname}__{k}"] = np.asarray(v)
    np.savez_compressed(OUT, **arrays, drive_angle_rad=st.drive_angle_rad, drive_speed_rad_s=st.drive_speed_rad_s,
                        t_s=st.t_s)
    print(OUT, OUT.stat().st_size, "bytes")


if __name__ == "__main__":
    main()
