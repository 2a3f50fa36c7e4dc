"""Case files of the sweep engine: what a finished case stores, and when it may be reused.

A finished case is ``<out>/cases/<id>.json``::

    {"case_id": ..., "record": {...}, "fingerprint": "<40 hex>", "code_version": "0.1.0",
     "summary": {...}, "error": null, "wall_time_s": 1.23}

The *fingerprint* is the SHA-1 of the record (every parameter, as JSON with sorted keys)
and the package version. A cached case is reused only when its file validates
(:func:`read_case_file`) and its fingerprint equals that of the record asked for now;
otherwise the file is set aside (:func:`set_aside`) and the case is recomputed.
"""

from __future__ import annotations

import hashlib
import json
import math
import os
import time
from pathlib import Path

from rotorbearing._version import __version__
from rotorbearing.io import to_jsonable

__all__ = ["CaseFileError", "fingerprint", "read_case_file", "set_aside", "record_difference", "CODE_VERSION"]

#: Code version that enters every fingerprint (the package version).
CODE_VERSION = __version__


class CaseFileError(Exception):
    """A case file that cannot be reused: unreadable, not JSON, or missing or malformed entries."""


def fingerprint(record, code_version: str = CODE_VERSION) -> str:
    """SHA-1 (40 hex digits) of ``record`` (JSON, sorted keys) and ``code_version``."""
    blob = json.dumps({"record": to_jsonable(record), "code_version": code_version}, sort_keys=True)
    return hashlib.sha1(blob.encode()).hexdigest()


def read_case_file(path, case_id: str) -> dict:
    """Load and validate a finished case's file.

    Parameters
    ----------
    path : path-like
        ``<out>/cases/<id>.json``.
    case_id : str
        The id the file must carry.

    Returns
    -------
    dict
        The file's content, with ``summary`` a dict, ``record`` a dict, ``fingerprint`` a
        string (None for a file written before fingerprints existed: it never matches, the
        case is stale) and ``wall_time_s`` a finite number >= 0.

    Raises
    ------
    CaseFileError
        With the reason (not JSON, truncated, wrong id, missing or mistyped entry).
    """
    try:
        text = Path(path).read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise CaseFileError(f"cannot be read ({type(exc).__name__}: {exc})") from None
    try:
        data = json.loads(text)
    except json.JSONDecodeError as exc:
        raise CaseFileError(f"is not valid JSON ({exc})") from None
    if not isinstance(data, dict):
        raise CaseFileError(f"holds a {type(data).__name__}, not a JSON object")
    if data.get("case_id") != case_id:
        raise CaseFileError(f"has case_id {data.get('case_id')!r}, expected {case_id!r}")
    for key, kind in (("record", dict), ("summary", dict)):
        if key not in data:
            raise CaseFileError(f"has no {key!r} entry")
        if not isinstance(data[key], kind):
            raise CaseFileError(f"entry {key!r} is a {type(data[key]).__name__}, not a {kind.__name__}")
    # a file written before fingerprints existed is well formed but never matches (stale)
    data.setdefault("fingerprint", None)
    if data["fingerprint"] is not None and not isinstance(data["fingerprint"], str):
        raise CaseFileError(f"entry 'fingerprint' is a {type(data['fingerprint']).__name__}, not a str")
    if data.get("error") is not None:
        raise CaseFileError("records an error, not a finished case")
    wall = data.get("wall_time_s")
    if isinstance(wall, bool) or not isinstance(wall, (int, float)) or not math.isfinite(wall) or wall < 0:
        raise CaseFileError(f"entry 'wall_time_s' = {wall!r} is not a finite number >= 0")
    return data


def set_aside(path, reason: str = "invalid") -> Path:
    """Rename ``path`` to ``<name>.<reason>-<UTC time>[-n]`` beside it, so it is kept but never reused."""
    path = Path(path)
    stamp = time.strftime("%Y%m%dT%H%M%SZ", time.gmtime())
    target = path.with_name(f"{path.name}.{reason}-{stamp}")
    n = 1
    while target.exists():
        target = path.with_name(f"{path.name}.{reason}-{stamp}-{n}")
        n += 1
    os.replace(path, target)
    return target


def _short(value, limit=40):
    text = json.dumps(value, sort_keys=True)
    return text if len(text) <= limit else text[: limit - 3] + "..."


def record_difference(saved: dict, record: dict, *, saved_version=None, limit: int = 3) -> str:
    """What differs between a saved record and the one asked for now, for messages.

    Nested tables (e.g. ``params``) are compared key by key; at most ``limit`` entries are named.
    """
    saved, record = to_jsonable(saved), to_jsonable(record)
    diffs = []

    def walk(a, b, prefix):
        for key in sorted(set(a) | set(b)):
            name = f"{prefix}{key}"
            if key not in a:
                diffs.append(f"{name} not in the cached record")
            elif key not in b:
                diffs.append(f"{name} only in the cached record")
            elif isinstance(a[key], dict) and isinstance(b[key], dict):
                walk(a[key], b[key], name + ".")
            elif a[key] != b[key]:
                diffs.append(f"{name}: cached {_short(a[key])}, now {_short(b[key])}")

    walk(saved, record, "")
    diffs.sort(key=lambda d: d.split(":")[0].count("."))  # top-level entries (e.g. preset) first
    if saved_version != CODE_VERSION:
        diffs.insert(0, f"code version: cached {saved_version!r}, now {CODE_VERSION!r}")
    if not diffs:
        return "fingerprint differs"
    more = f" and {len(diffs) - limit} more" if len(diffs) > limit else ""
    return "; ".join(diffs[:limit]) + more
