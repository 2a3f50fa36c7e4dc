"""Compiled numeric kernels (numba, ``cache=True``): each formula of the hot paths written once.

- :mod:`~rotorbearing.kernels.friction`: every friction law as a kernel spec ``(code, coef)``,
  ``mu(v, p)``, its slopes and the regularised sign;
- :mod:`~rotorbearing.kernels.contact`: node kinematics, segment geometry and the contact law;
- :mod:`~rotorbearing.kernels.bearing`: the stern-bearing element (force, Jacobian, stave
  inputs, recorded segment states);
- :mod:`~rotorbearing.kernels.staves`: the adaptive stave sub-stepper;
- :mod:`~rotorbearing.kernels.oscillator`: the reduced stave model, its normal force, an
  adaptive Dormand-Prince integrator and Benettin's exponent (:func:`warm_up_oscillator`).

The first call of a kernel compiles it (seconds) and writes numba's cache, so later
processes load it (milliseconds). :func:`warm_up` compiles or loads them all,
:func:`warm_up_oscillator` the reduced model's.

Cache location. numba checks a cached kernel against its own source file only, not
against the kernels it calls in other modules (a bearing kernel compiled with an older
friction kernel would be loaded unchanged). So the cache lives in a folder named by a
hash of all the kernel sources (:func:`cache_dir`): any change to any kernel starts a new
cache. It is ``rotorbearing/kernels/__pycache__/numba-<hash>`` where that is writable,
else ``~/.cache/rotorbearing/numba-<hash>``; a user's ``NUMBA_CACHE_DIR`` is the parent
folder instead.
"""

import hashlib
import os
from pathlib import Path

__all__ = ["cache_dir", "warm_up", "warm_up_oscillator"]


def cache_dir():
    """The numba cache folder of this version of the kernel sources (see the module docstring)."""
    here = Path(__file__).resolve().parent
    digest = hashlib.sha1()
    for src in sorted(here.glob("*.py")):
        digest.update(src.name.encode())
        digest.update(src.read_bytes())
    name = f"numba-{digest.hexdigest()[:12]}"
    user = os.environ.get("NUMBA_CACHE_DIR")
    if user:
        return Path(user) / name
    local = here / "__pycache__"
    try:
        local.mkdir(exist_ok=True)
        if os.access(local, os.W_OK):
            return local / name
    except OSError:
        pass
    return Path.home() / ".cache" / "rotorbearing" / name


def _configure_cache():
    import numba

    numba.config.CACHE_DIR = str(cache_dir())


_configure_cache()


def warm_up():
    """Compile (or load from numba's cache) every kernel once; returns the wall time [s]."""
    import time

    import numpy as np

    from rotorbearing.kernels import bearing, contact, friction, staves

    t0 = time.perf_counter()
    code, coef = friction.FAMILY_STRIBECK, np.array([0.0, 1.0, 0.0, 0.3, 0.1, 2.0, 0.0])
    z2 = np.zeros(2)
    friction.signed_mu_array(code, coef, z2, z2, 100.0)
    friction.law_mu_array(code, coef, z2, z2)
    cpar = np.array([1e-4, 1e8, 1.0, 1e4, 1e-6, 0.09, 100.0, 0.0, 0.01])
    contact.contact_array(z2, z2, z2, z2, z2, z2, cpar, code, coef)
    contact.normal_law_array(z2, z2, 1e8, 1.0, 1e4, 1e-6)
    ref = np.zeros((1, 6))
    seg_idx = np.zeros((1, 2), dtype=np.int64)
    seg_geo = np.zeros((1, 3))
    q = np.zeros(6)
    mu = np.zeros(1)
    for mono, n, hb in ((True, 7, -1), (False, 6, -1), (False, 8, 6)):
        seg_idx[0, 1] = 6 if mono else 0
        qq = np.zeros(n)
        bearing.bearing_force(qq, qq, ref, seg_idx, seg_geo, cpar, code, coef, mu, mono, n, hb, mu, hb >= 0)
        bearing.bearing_jacobian(qq, qq, 1.0, 0.0, ref, seg_idx, seg_geo, cpar, code, coef, mu, mono, n, hb, mu,
                                 hb >= 0)
    seg_idx[0, 1] = 0
    bearing.stave_inputs(q, q, ref, seg_idx, seg_geo, cpar, np.zeros(1), np.zeros(1), -1)
    bearing.segment_series(q[None], q[None], ref, seg_idx, seg_geo, np.zeros((1, 2)), np.zeros((1, 2)))
    ptr, idx = np.array([0, 1], dtype=np.int64), np.zeros(1, dtype=np.int64)
    x, v, a, ap, dtp, dtn = (np.zeros(1) for _ in range(6))
    ap[:] = dtn[:] = np.nan
    stats, cursor = np.zeros(3, dtype=np.int64), np.zeros(1, dtype=np.int64)
    staves.advance_staves(0.0, 1e-4, mu, mu, mu, mu, ptr, idx, x, v, a, ap, dtp, dtn, 1.0, 1.0, 1.0, code, coef,
                          100.0, 1.0, 1e-3, 1e-10, stats, np.zeros((1, 3, 1)), cursor, 0.0, 1e4, 0.0, 1.0)
    staves.update_outputs(mu, mu, ptr, idx, x, v, a, mu.copy(), 1.0, 1.0, 1.0, code, coef, 100.0, 1.0, False,
                          0.0, 1.0)
    return time.perf_counter() - t0


def warm_up_oscillator():
    """Compile (or load from numba's cache) the reduced-model kernels; returns the wall time [s]."""
    from rotorbearing.kernels.oscillator import warm_up as _warm_up

    return _warm_up()
