"""A cheap, importable case function for exercising the sweep engine.

Worker processes (local or Dask) import case functions by module path, so test
and demonstration cases live here rather than in test files.
"""

from __future__ import annotations

import math

from rotorbearing.io import save_json


def damped_oscillator_case(record, case_dir):
    """Peak dynamic amplification of a damped oscillator (closed form).

    Record keys: ``zeta`` [-] (0 < zeta < 1/sqrt(2)), ``fail`` (bool, raise on purpose),
    ``crash`` (bool, kill the worker process on purpose),
    ``console`` (bool, print a banner and a warning straight to file descriptors 1 and 2,
    as Exudyn's C++ code does), ``sleep_s`` (float, wait first, to keep a case in flight),
    ``write_raw`` (bool), ``disk_full`` (bool, fail as a write to a full disk does:
    ``OSError(ENOSPC)``). Returns ``{"zeta", "peak_amplification", "resonance_ratio"}``:
    ``1 / (2 zeta sqrt(1 - zeta^2))`` at ``r = sqrt(1 - 2 zeta^2)``.
    """
    if record.get("sleep_s"):
        import time

        time.sleep(float(record["sleep_s"]))
    if record.get("crash"):
        import os

        os._exit(3)  # a hard crash of the worker process, as a segfault in compiled code would be
    if record.get("console"):
        import os

        os.write(1, b"+++ solver banner: STARTED +++\n")
        os.write(2, b"WARNING: memory allocations in the solver loop\n")
    if record.get("disk_full"):
        import errno

        raise OSError(errno.ENOSPC, "No space left on device", str(case_dir / "raw.json"))
    if record.get("fail"):
        raise RuntimeError(f"case with zeta={record['zeta']} fails on purpose")
    z = float(record["zeta"])
    out = {
        "zeta": z,
        "peak_amplification": 1.0 / (2.0 * z * math.sqrt(1.0 - z * z)),
        "resonance_ratio": math.sqrt(1.0 - 2.0 * z * z),
    }
    if record.get("write_raw"):
        save_json(case_dir / "raw.json", out)
    return out
