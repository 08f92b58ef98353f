"""Axial flight (propeller mode): propeller conventions, the measured propellers of the validation,
comparison with measurements, and contra-rotating pairs with swirl recovery (issue 6).

Public entry points:

* :class:`PropellerCoefficients` and the conversions of :mod:`.conventions` (J, CT_prop, CP_prop);
* :class:`PropellerPhysics` (physics switches) and :class:`PropellerModel` in :mod:`.models`; the
  built-in propellers (APC 10x7 SF, APC 4.2x4, NACA 658 propeller 5868-9) are the named cases of
  :mod:`coaxrotor.cases.propellers`;
* :func:`solve_propeller`, :func:`sweep_advance_ratio` (core BEMT in propeller mode);
* :func:`compare_propeller` (RMS errors against measured files, :mod:`.validation`);
* contra-rotating pairs are the core's coaxial BEMT (``coaxrotor.bemt.solve_coaxial``,
  ``coaxrotor.trim.trim_coaxial``) with :data:`.models.PAIR_OPTIONS`: the developed slipstream
  carrying the front rotor's swirl to the rear rotor.
"""

from .conventions import (
    CP_PROP_PER_CP,
    CT_PROP_PER_CT,
    PropellerCoefficients,
    advance_ratio,
    advance_ratio_from_climb_ratio,
    climb_ratio_from_advance_ratio,
    operating_point,
    rotor_speed_from_rpm,
)
from .models import PAIR_OPTIONS, PropellerModel, PropellerPhysics
from .solver import PropellerPoint, PropellerSweep, flow_state, solve_propeller, sweep_advance_ratio
from .validation import compare_propeller

__all__ = [
    "CP_PROP_PER_CP",
    "CT_PROP_PER_CT",
    "PAIR_OPTIONS",
    "PropellerCoefficients",
    "PropellerModel",
    "PropellerPhysics",
    "PropellerPoint",
    "PropellerSweep",
    "advance_ratio",
    "advance_ratio_from_climb_ratio",
    "climb_ratio_from_advance_ratio",
    "compare_propeller",
    "flow_state",
    "operating_point",
    "rotor_speed_from_rpm",
    "solve_propeller",
    "sweep_advance_ratio",
]
