"""The docstring examples of the package run and print what they show (docs that run).

Every ``>>>`` example in ``rotorbearing/`` is executed by :mod:`doctest` (examples marked
``# doctest: +SKIP`` are the long runs and are skipped by doctest itself); the expected output
written in the docstring is the reference, so a changed result or a renamed argument fails here.
"""

import doctest
import importlib
import pkgutil

import pytest

import rotorbearing

MODULES = sorted(m.name for m in pkgutil.walk_packages(rotorbearing.__path__, "rotorbearing."))


@pytest.mark.parametrize("name", MODULES)
def test_docstring_examples_run(name):
    """The module's examples give the output their docstrings show (doctest's own comparison)."""
    module = importlib.import_module(name)
    result = doctest.testmod(module, optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE, report=True)
    assert result.failed == 0, f"{name}: {result.failed} of {result.attempted} examples failed"
