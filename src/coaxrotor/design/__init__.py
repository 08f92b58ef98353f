"""Optimum coaxial rotor design (Leishman & Ananthan 2006, "Optimum Hovering Coaxial Rotor" to
"Composite Efficiency Metric"; docs/design.md).

* :mod:`~coaxrotor.design.ideal`: the paper's inverse (ideal) designs - uniform disk loading on both
  rotors, hyperbolic twist on the upper and double-hyperbolic twist on the lower rotor, trimmed to
  torque balance or equal thrust; hybrid (weighted-average) blades; planform helpers.
* :mod:`~coaxrotor.design.performance`: torque-balanced sweeps over collective and tip speed ratio.
* :mod:`~coaxrotor.design.sensitivity`: exact gradients of the coaxial BEMT w.r.t. pitch and chord.
* :mod:`~coaxrotor.design.optimize`: multi-point optimisation of twist and chord (SLSQP).

The paper's MTR proprotor is a named case (:mod:`coaxrotor.cases.mtr`); the paper's Figs. 23-53 are
written by :mod:`coaxrotor.reproduce.design`.
"""

from .ideal import (
    HybridDesign,
    IdealCoaxialDesign,
    RotorDesign,
    constant_chord,
    designed_coaxial,
    hybrid_design,
    ideal_coaxial,
    ideal_rotor,
    linear_section,
    linear_thrust_target,
    tapered_chord,
    with_planform,
)

from .optimize import (
    DesignCondition,
    OptimisationResult,
    Parameterisation,
    condition_performance,
    optimise,
    starting_design,
)
from .performance import axial_map, balanced_sweep, isolated_map, torque_balanced

__all__ = [
    "DesignCondition",
    "OptimisationResult",
    "Parameterisation",
    "axial_map",
    "balanced_sweep",
    "condition_performance",
    "isolated_map",
    "optimise",
    "starting_design",
    "torque_balanced",
    "HybridDesign",
    "IdealCoaxialDesign",
    "RotorDesign",
    "constant_chord",
    "designed_coaxial",
    "hybrid_design",
    "ideal_coaxial",
    "ideal_rotor",
    "linear_section",
    "linear_thrust_target",
    "tapered_chord",
    "with_planform",
]
