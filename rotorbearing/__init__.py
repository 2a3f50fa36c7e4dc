"""rotorbearing: friction-induced vibration of a water-lubricated stern bearing.

The package reproduces the reduced 1-DOF model of the study "Research on the
influence of the normal vibration on the friction-induced vibration of the
water-lubricated stern bearing" (see ``models/README.md``) and extends it with an
Exudyn multibody model of the flexible stern shaft in its bearing.

Layout (data flows one way)::

    models/*.toml -> frozen parameter dataclasses (SI) -> build (pure)
    -> simulate -> Result -> rotorbearing.analysis (pure) -> save -> figures
"""

__version__ = "0.1.0"

from rotorbearing._validation import ParameterError  # noqa: F401
