"""Finite-element shaft (pure numpy/scipy): rotating Timoshenko beam elements with torsion and axial.

Modules: :mod:`~rotorbearing.fe.params` (mesh, material, supports), :mod:`~rotorbearing.fe.elements`
(element matrices), :mod:`~rotorbearing.fe.model` (assembly, supports, damping),
:mod:`~rotorbearing.fe.reduction` (Craig-Bampton), :mod:`~rotorbearing.fe.modal` (frequencies, whirl).
See docs/fe_shaft.md.
"""

from rotorbearing.fe.model import FeShaftModel, ModalDamping, RayleighDamping, build_fe_shaft, with_damping
from rotorbearing.fe.params import DOF_NAMES, FeShaftParams, PointSupport, pinned_pinned

__all__ = ["DOF_NAMES", "FeShaftParams", "PointSupport", "pinned_pinned", "FeShaftModel", "build_fe_shaft",
           "RayleighDamping", "ModalDamping", "with_damping"]
