"""Atomic file output, strict TOML input and run provenance.

Every file the package writes goes through :func:`atomic_write_bytes`: the data
is written to a temporary file in the destination folder and renamed over the
target, so an interrupted run never leaves a half-written file. A write that fails
because of the machine (disk full, quota, read-only file system) removes its temporary
file, leaves the target as it was and raises :class:`rotorbearing.faults.ResourceError`
naming the file and the folder; :func:`remove_temporaries` clears the temporary files a
killed process could not remove.
"""

from __future__ import annotations

import dataclasses
import io
import json
import os
import platform
import tempfile
import tomllib
from pathlib import Path

import numpy as np

from rotorbearing._validation import ParameterError
from rotorbearing.faults import is_resource_error, resource_error

__all__ = [
    "atomic_write_bytes",
    "atomic_write_text",
    "remove_temporaries",
    "save_json",
    "load_json",
    "save_npz",
    "save_figure",
    "read_toml",
    "dataclass_from_dict",
    "versions",
    "to_jsonable",
]


_UMASK = os.umask(0)
os.umask(_UMASK)


def _write_all(fh, data: bytes, path=None) -> None:
    """Write, flush and fsync ``data`` to ``fh`` (the file ``path``): the one place bytes reach a file
    (tests wrap it to emulate a full disk)."""
    fh.write(data)
    fh.flush()
    os.fsync(fh.fileno())


def atomic_write_bytes(path, data: bytes, *, what: str | None = None) -> Path:
    """Write ``data`` to ``path`` atomically (temporary file + rename).

    Parameters
    ----------
    path : path-like
        Target file; its folder is created if missing.
    data : bytes
    what : str, optional
        What the file is, for the message of a :class:`~rotorbearing.faults.ResourceError`.

    Raises
    ------
    ResourceError
        When the disk is full, a quota is exhausted or the file system is read-only; the
        temporary file is removed and ``path`` is left as it was.
    """
    path = Path(path)
    tmp = None
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=TMP_SUFFIX)
        os.chmod(tmp, 0o666 & ~_UMASK)  # mkstemp creates 0600; give the usual permissions
        with os.fdopen(fd, "wb") as fh:
            _write_all(fh, data, tmp)
        os.replace(tmp, path)
    except BaseException as exc:
        if tmp is not None:
            try:
                os.unlink(tmp)
            except FileNotFoundError:
                pass
        if is_resource_error(exc) and isinstance(exc, OSError):
            raise resource_error(exc, path, what) from None
        raise
    return path


#: Suffix of the temporary files of :func:`atomic_write_bytes` (``.<name>.<random>.tmp``).
TMP_SUFFIX = ".tmp"


def remove_temporaries(folder) -> list:
    """Remove the temporary files :func:`atomic_write_bytes` left under ``folder`` (a killed writer).

    Only files named ``.<name>.<random>.tmp`` are removed; call it only while holding the
    folder's lock (:mod:`rotorbearing.sweep.lock`), so that no other run is writing there.
    Returns the removed paths.
    """
    removed = []
    for tmp in Path(folder).rglob(f".*{TMP_SUFFIX}"):
        if tmp.is_file() and tmp.name.count(".") >= 3:
            try:
                tmp.unlink()
                removed.append(tmp)
            except OSError:
                pass
    return removed


def atomic_write_text(path, text: str, *, what: str | None = None) -> Path:
    """Write UTF-8 ``text`` to ``path`` atomically (see :func:`atomic_write_bytes`)."""
    return atomic_write_bytes(path, text.encode("utf-8"), what=what)


def to_jsonable(obj):
    """Convert numpy scalars/arrays, dataclasses, paths and complex numbers to JSON types."""
    if dataclasses.is_dataclass(obj) and not isinstance(obj, type):
        return {f.name: to_jsonable(getattr(obj, f.name)) for f in dataclasses.fields(obj)}
    if isinstance(obj, dict):
        return {str(k): to_jsonable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [to_jsonable(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return to_jsonable(obj.tolist())
    if isinstance(obj, (complex, np.complexfloating)):
        return [float(obj.real), float(obj.imag)]
    if isinstance(obj, np.integer):
        return int(obj)
    if isinstance(obj, (float, np.floating)):
        v = float(obj)
        return v if np.isfinite(v) else None
    if isinstance(obj, np.bool_):
        return bool(obj)
    if isinstance(obj, Path):
        return str(obj)
    return obj


def save_json(path, obj, *, indent=2, what: str | None = None) -> Path:
    """Save ``obj`` as JSON (numpy types converted, NaN/inf written as null), atomically."""
    return atomic_write_text(path, json.dumps(to_jsonable(obj), indent=indent) + "\n", what=what)


def load_json(path):
    """Load a JSON file."""
    with open(path, encoding="utf-8") as fh:
        return json.load(fh)


def save_npz(path, **arrays) -> Path:
    """Save arrays to a compressed ``.npz`` file atomically."""
    buf = io.BytesIO()
    np.savez_compressed(buf, **arrays)
    return atomic_write_bytes(path, buf.getvalue())


def save_figure(fig, path, *, dpi=120) -> Path:
    """Save a matplotlib figure atomically (format from the suffix) and close it."""
    import matplotlib.pyplot as plt

    path = Path(path)
    buf = io.BytesIO()
    try:
        fig.savefig(buf, format=path.suffix.lstrip(".") or "png", dpi=dpi, bbox_inches="tight")
    finally:
        plt.close(fig)
    return atomic_write_bytes(path, buf.getvalue(), what=f"figure {path.name}")


def read_toml(path) -> dict:
    """Read a TOML file; a missing file, a folder, an unreadable file or a syntax error raises
    ParameterError naming the file."""
    path = Path(path)
    if path.is_dir():
        raise ParameterError(f"parameter file {path} is a folder, not a file")
    try:
        with open(path, "rb") as fh:
            return tomllib.load(fh)
    except FileNotFoundError:
        raise ParameterError(f"parameter file {path} does not exist") from None
    except OSError as exc:
        raise ParameterError(f"parameter file {path} cannot be read ({exc.strerror or exc})") from None
    except tomllib.TOMLDecodeError as exc:
        raise ParameterError(f"parameter file {path} is not valid TOML: {exc}") from None


def dataclass_from_dict(cls, data: dict, *, where: str = ""):
    """Build dataclass ``cls`` from ``data``; unknown keys are an error.

    Parameters
    ----------
    cls : type
        A dataclass type whose ``__post_init__`` validates the values.
    data : dict
        Field values. Keys that are not fields of ``cls`` raise ParameterError.
    where : str
        Context for the error message (file and table name).
    """
    if not isinstance(data, dict):
        raise ParameterError(f"{where or cls.__name__}: expected a table, got {type(data).__name__}")
    names = {f.name for f in dataclasses.fields(cls) if f.init}
    unknown = sorted(set(data) - names)
    if unknown:
        raise ParameterError(
            f"{where or cls.__name__}: unknown parameter(s) {unknown}; allowed: {sorted(names)}"
        )
    return cls(**data)


def versions() -> dict:
    """Versions of the packages that determine a result, for provenance."""
    import scipy

    from rotorbearing._version import __version__

    out = {
        "rotorbearing": __version__,
        "python": platform.python_version(),
        "numpy": np.__version__,
        "scipy": scipy.__version__,
        "platform": platform.platform(),
    }
    try:
        import matplotlib

        out["matplotlib"] = matplotlib.__version__
    except ImportError:  # pragma: no cover
        pass
    try:
        from importlib.metadata import version

        out["exudyn"] = version("exudyn")
    except Exception:  # pragma: no cover - exudyn missing
        out["exudyn"] = None
    return out
