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
folder instead. "Writable" is tested by writing a probe file (a read-only file system
passes ``os.access`` for root). When none of them is writable, the kernels go to a private
temporary cache (``<tmp>/rotorbearing-numba-<uid>/numba-<hash>``, mode 0700, owned by the
user; a fresh ``mkdtemp`` folder if that one is not), with a one-line warning on stderr.

Damaged cache. A cache entry that cannot be loaded (truncated or garbage ``.nbi``/``.nbc``
files, as a disk error or an interrupted copy leaves them) is set aside -- its files renamed
``<name>.damaged-<UTC time>``, never deleted -- and the kernel is compiled again, with a
one-line warning; a cache entry that cannot be saved (disk full) is skipped with a warning
(the next process compiles it again). This guards numba's ``Cache.load_overload`` and
``save_overload`` for the caches under :func:`cache_dir` only (:func:`_guard_numba_cache`).
"""

import functools
import hashlib
import os
import sys
import tempfile
import time
from pathlib import Path

__all__ = ["cache_dir", "probe_writable", "warm_up", "warm_up_oscillator"]


def _warn(message):
    print(f"rotorbearing: warning: {message}", file=sys.stderr, flush=True)


def probe_writable(folder) -> None:
    """Create ``folder`` (and its parents) and write and remove a probe file in it.

    The one write probe of the package: the numba cache folder (:func:`cache_dir`) and every ``--out``
    folder (:func:`rotorbearing.argparsing.check_out_dir`) are tested with it. Writing a file, not
    ``os.access``, is the test because a read-only file system passes ``os.access`` for root.

    Raises
    ------
    OSError
        When the folder cannot be created or the file not written (its ``errno`` says why).
    """
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    fd, probe = tempfile.mkstemp(dir=folder, prefix=".write-probe-")
    os.close(fd)
    os.unlink(probe)


def _writable(folder: Path) -> str | None:
    """None when ``folder`` can be created and a file written in it (:func:`probe_writable`), else the reason."""
    try:
        probe_writable(folder)
    except OSError as exc:
        return exc.strerror or str(exc)
    return None


def _private_temporary(name: str) -> Path:
    """``<tmp>/rotorbearing-numba-<uid>/<name>``, kept only if it is this user's and nobody else's."""
    base = Path(tempfile.gettempdir()) / f"rotorbearing-numba-{os.getuid()}"
    try:
        base.mkdir(mode=0o700, exist_ok=True)
        st = base.lstat()
        if base.is_symlink() or st.st_uid != os.getuid() or st.st_mode & 0o077:
            raise PermissionError(f"{base} is not private")
        if _writable(base / name) is None:
            return base / name
    except OSError:
        pass
    return Path(tempfile.mkdtemp(prefix="rotorbearing-numba-")) / name


def _source_hash(here: Path) -> str:
    digest = hashlib.sha1()
    for src in sorted(here.glob("*.py")):
        digest.update(src.name.encode())
        digest.update(src.read_bytes())
    return f"numba-{digest.hexdigest()[:12]}"


@functools.lru_cache(maxsize=None)
def cache_dir():
    """The numba cache folder of this version of the kernel sources (see the module docstring)."""
    here = Path(__file__).resolve().parent
    name = _source_hash(here)
    user = os.environ.get("NUMBA_CACHE_DIR")
    candidates = [Path(user) / name] if user else [here / "__pycache__" / name,
                                                   Path.home() / ".cache" / "rotorbearing" / name]
    reasons = []
    for folder in candidates:
        why = _writable(folder)
        if why is None:
            return folder
        reasons.append(f"{folder} ({why})")
    fallback = _private_temporary(name)
    _warn(f"the numba cache folder {' nor '.join(reasons)} is not writable; compiled kernels go to the private "
          f"temporary cache {fallback}" + (" (set NUMBA_CACHE_DIR to a writable folder)" if user else ""))
    return fallback


def _ours(cache) -> bool:
    path = getattr(cache, "_cache_path", None)
    return path is not None and Path(path).resolve().is_relative_to(cache_dir().resolve())


def _set_aside_entry(cache, exc) -> None:
    """Rename the index and data files of a cache entry that failed to load, and say so in one line."""
    cache_file = cache._cache_file
    index = Path(cache_file._index_path)
    stem = index.name[: -len(".nbi")]
    stamp = time.strftime("%Y%m%dT%H%M%SZ", time.gmtime())
    moved = []
    for path in [index, *sorted(index.parent.glob(f"{stem}.*.nbc"))]:
        try:
            os.replace(path, path.with_name(f"{path.name}.damaged-{stamp}-{os.getpid()}"))
            moved.append(path.name)
        except FileNotFoundError:  # another process set it aside first
            pass
    what = f"{type(exc).__name__}: {exc}".splitlines()[0][:120]
    _warn(f"damaged numba cache entry of {stem} in {index.parent} ({what}); set aside "
          f"{len(moved)} file(s) as *.damaged-{stamp}-{os.getpid()}; compiling the kernel again")


def _guard_numba_cache():
    """Wrap numba's Cache.load_overload / save_overload so that our cache survives damage (idempotent)."""
    from numba.core import caching

    cls = caching.Cache
    if getattr(cls, "_rotorbearing_guarded", False):
        return
    load, save = cls.load_overload, cls.save_overload

    @functools.wraps(load)
    def load_overload(self, sig, target_context):
        try:
            return load(self, sig, target_context)
        except Exception as exc:  # noqa: BLE001 - any damage of the entry: unpickling, EOF, rebuild
            if not _ours(self):
                raise
            _set_aside_entry(self, exc)
            return None  # numba compiles the kernel and saves a fresh entry

    @functools.wraps(save)
    def save_overload(self, sig, data):
        try:
            return save(self, sig, data)
        except OSError as exc:
            if not _ours(self):
                raise
            _warn(f"could not save a compiled kernel to the numba cache {self._cache_path} "
                  f"({exc.strerror or exc}); the next process compiles it again")

    cls.load_overload, cls.save_overload = load_overload, save_overload
    cls._rotorbearing_guarded = True


def _configure_cache():
    import numba

    numba.config.CACHE_DIR = str(cache_dir())
    _guard_numba_cache()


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
    cpar = np.array([1e-4, 1e8, 1.0, 1e4, 1e-6, 0.09, 100.0, 0.0, 0.01, 1e-10, 12.0, 5e-6])
    contact.contact_array(z2, z2, z2, z2, z2, z2, cpar, code, coef)
    contact.normal_law_array(z2, z2, 1e8, 1.0, 1e4, 1e-6)
    contact.film_force_array(z2, z2, z2, z2, cpar)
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
