"""The studies' ``--quick`` settings, read from ``models/studies/quick.toml`` (one file, one reader).

Each study takes its table with :func:`quick_settings`; the file's tables and keys are
checked against :data:`QUICK_KEYS`, so a misspelt key is an error naming the file, the
table and the key, not a silently ignored setting.
"""

from __future__ import annotations

import copy
from functools import lru_cache

from rotorbearing._validation import ParameterError
from rotorbearing.io import read_toml
from rotorbearing.presets import model_path

__all__ = ["QUICK_FILE", "QUICK_KEYS", "quick_settings"]

QUICK_FILE = model_path("studies", "quick.toml")

#: Study -> the keys its table may hold.
QUICK_KEYS = {
    "paper_reduced": ("t_end_s",),
    "regime_map": ("n_grid", "benchmark_subset", "benchmark_repeat"),
    "fiv_onset_map": ("grid", "base"),
    "rig_signal": ("operating",),
    "load_mechanisms": ("hypotheses",),
    "load_modulation_map": ("load_cases", "speeds_rpm", "eps_values", "ratio_values", "transient_s", "record_s"),
}


@lru_cache(maxsize=None)
def _read(path: str) -> dict:
    data = read_toml(path)
    for study, table in data.items():
        if study not in QUICK_KEYS:
            raise ParameterError(f"{path}: unknown study [{study}]; allowed: {sorted(QUICK_KEYS)}")
        unknown = sorted(set(table) - set(QUICK_KEYS[study]))
        if unknown:
            raise ParameterError(f"{path}: [{study}] unknown key(s) {unknown}; allowed: {list(QUICK_KEYS[study])}")
    return data


def quick_settings(study: str) -> dict:
    """A copy of the ``--quick`` table of ``study`` (one of :data:`QUICK_KEYS`)."""
    if study not in QUICK_KEYS:
        raise ParameterError(f"study = {study!r} is not one of {sorted(QUICK_KEYS)}")
    return copy.deepcopy(_read(str(QUICK_FILE)).get(study, {}))
