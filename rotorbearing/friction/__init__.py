"""Friction laws fitted to the paper's Table 1 (see ``models/table1_friction.csv``)."""

from rotorbearing.friction.base import FrictionLaw, signed_coefficient, signed_coefficient_slope  # noqa: F401
