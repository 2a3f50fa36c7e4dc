"""The package version, in a module of its own so that low layers (io, sweep) can read it
without importing the package's ``__init__`` (which imports the public API, the top layer)."""

__version__ = "0.4.0"
