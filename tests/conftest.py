"""Test configuration.

One BLAS thread: on a 2-core machine shared by pytest and Exudyn, multithreaded
OpenBLAS made small eigen solves 10-100x slower (measured, see docs).
Matplotlib uses the headless Agg backend.
"""

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("MPLBACKEND", "Agg")
