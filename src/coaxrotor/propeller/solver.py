"""Propeller-mode runs of the core BEMT: one advance ratio, sweeps in J, results in both conventions.

The core (``coaxrotor.bemt.solve_rotor``) does the work at an ``OperatingPoint`` built from J, rpm and
the diameter (:func:`coaxrotor.propeller.conventions.operating_point`); this module only converts
and classifies. The overall flow state is reported from the signs of thrust and power (propeller
practice, e.g. Glauert's propeller charts):

* ``"propeller"``  thrust > 0, power > 0 (the working state);
* ``"brake"``      thrust <= 0, power > 0 (the propeller absorbs power and makes drag, past
  the zero-thrust advance ratio);
* ``"windmill"``   thrust <= 0, power <= 0 (the flow drives the propeller);
* ``"unknown"``    thrust > 0 with power <= 0 (not a physical steady state of a propeller).

Station states come from the core kernels (windmill annuli, turbulent-wake/brake annuli where
momentum theory fails, unconverged annuli) and are counted on the result; a windmill or brake
state is a reported outcome, ``converged`` stays True unless an annulus failed to converge.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .._validation import finite_float
from ..bemt import solve_rotor
from ..bemt.solver import prepare_rotor
from ..operating import Atmosphere
from ..results import RotorResult
from .conventions import PropellerCoefficients, operating_point, rotor_speed_from_rpm
from .models import PropellerModel, PropellerPhysics

FLOW_STATES = ("propeller", "brake", "windmill", "unknown")
SEA_LEVEL = Atmosphere.isa(0.0)


def flow_state(CT: float, CP: float) -> str:
    """Return the overall flow state from the signs of thrust and power (see the module docstring).

    Parameters
    ----------
    CT : float
        Thrust coefficient (either convention) [-].
    CP : float
        Power coefficient (either convention) [-].

    Returns
    -------
    str
        ``"propeller"``, ``"brake"``, ``"windmill"`` or ``"unknown"``.
    """
    if CT > 0.0:
        return "propeller" if CP > 0.0 else "unknown"
    return "brake" if CP > 0.0 else "windmill"


@dataclass(frozen=True)
class PropellerPoint:
    """A propeller at one advance ratio: propeller-convention coefficients and the core result.

    Parameters
    ----------
    J : float
        Advance ratio V / (n D) [-].
    rpm : float
        Rotational speed [rev/min].
    coefficients : PropellerCoefficients
        The propeller-convention coefficients.
    rotor : RotorResult
        The core's result (rotorcraft coefficients, spanwise arrays, station states).
    state : str
        Overall flow state (:func:`flow_state`).
    n_windmill_stations : int
        Annuli in the windmill state.
    n_brake_stations : int
        Annuli in the turbulent-wake / brake state.
    n_unconverged_stations : int
        Annuli whose inflow did not converge.
    converged : bool
        The core's solve converged.
    message : str
        The core's message, prefixed by the state where it is not "propeller".
    """

    J: float
    rpm: float
    coefficients: PropellerCoefficients
    rotor: RotorResult
    state: str
    n_windmill_stations: int
    n_brake_stations: int
    n_unconverged_stations: int
    converged: bool
    message: str

    @property
    def CT_prop(self) -> float:
        """T / (rho n^2 D^4) [-]."""
        return float(self.coefficients.CT_prop)

    @property
    def CP_prop(self) -> float:
        """P / (rho n^3 D^5) [-]."""
        return float(self.coefficients.CP_prop)

    @property
    def efficiency(self) -> float:
        """Propulsive efficiency J CT_prop / CP_prop [-]."""
        return float(self.coefficients.efficiency)

    @property
    def thrust(self) -> float:
        """Thrust T [N]."""
        return self.rotor.thrust

    @property
    def power(self) -> float:
        """Shaft power P [W]."""
        return self.rotor.power


def point_from_result(J: float, rpm: float, res: RotorResult) -> PropellerPoint:
    """Return a :class:`PropellerPoint` from a core result (converts and classifies).

    Parameters
    ----------
    J : float
        Advance ratio [-].
    rpm : float
        Rotational speed [rev/min].
    res : RotorResult
        The core's result at that operating point.
    """
    st = np.asarray(res.station_state)
    n_w, n_b, n_nc = (int(np.sum(st == k)) for k in (1, 2, 3))
    coef = PropellerCoefficients.from_rotor(res.CT, res.CP, res.climb_ratio)
    state = flow_state(res.CT, res.CP)
    msg = res.message if state == "propeller" else f"{state} state; {res.message}"
    return PropellerPoint(float(J), float(rpm), coef, res, state, n_w, n_b, n_nc, bool(res.converged), msg)


def solve_propeller(model: PropellerModel, advance_ratio: float, rpm: float, atmosphere: Atmosphere = SEA_LEVEL,
                    physics: PropellerPhysics | None = None, collective: float | None = None) -> PropellerPoint:
    """Solve the propeller at one advance ratio J and ``rpm``.

    Parameters
    ----------
    model : PropellerModel
        The propeller (rotor, diameter, collective, physics).
    advance_ratio : float
        J = V / (n D) [-].
    rpm : float
        Rotational speed [rev/min].
    atmosphere : Atmosphere, optional
        Air (default ISA sea level).
    physics : PropellerPhysics, optional
        Defaults to the model's (its section tables were built with it; passing other BEMT switches
        here changes only the BEMT settings, not the section tables).
    collective : float, optional
        Blade-angle offset [rad] overriding the model's collective.

    Returns
    -------
    PropellerPoint
    """
    physics = physics or model.physics
    settings = physics.bemt_settings()
    op = operating_point(advance_ratio, rpm, model.diameter, atmosphere)
    c = model.collective if collective is None else finite_float("collective", collective)
    return point_from_result(advance_ratio, rpm, solve_rotor(prepare_rotor(model.rotor, settings), op, c, settings))


@dataclass(frozen=True)
class PropellerSweep:
    """A sweep in advance ratio at fixed rpm.

    Parameters
    ----------
    J : numpy.ndarray
        Advance ratios [-].
    rpm : float
        Rotational speed [rev/min].
    points : tuple of PropellerPoint
        One per advance ratio.
    """

    J: np.ndarray
    rpm: float
    points: tuple

    @property
    def CT_prop(self) -> np.ndarray:
        """CT_prop [-] of every point."""
        return np.array([p.CT_prop for p in self.points])

    @property
    def CP_prop(self) -> np.ndarray:
        """CP_prop [-] of every point."""
        return np.array([p.CP_prop for p in self.points])

    @property
    def efficiency(self) -> np.ndarray:
        """Efficiency [-] of every point."""
        return np.array([p.efficiency for p in self.points])

    @property
    def states(self) -> tuple:
        """Flow state of every point."""
        return tuple(p.state for p in self.points)

    @property
    def converged(self) -> np.ndarray:
        """Whether every point converged (bool array)."""
        return np.array([p.converged for p in self.points])

    def zero_thrust_advance_ratio(self) -> float:
        """Return the J [-] at which CT_prop crosses zero (linear interpolation; NaN if it does not)."""
        ct = self.CT_prop
        for k in range(ct.size - 1):
            if ct[k] > 0.0 >= ct[k + 1]:
                return float(self.J[k] + (self.J[k + 1] - self.J[k]) * ct[k] / (ct[k] - ct[k + 1]))
        return math.nan


def sweep_advance_ratio(model: PropellerModel, advance_ratios, rpm: float, atmosphere: Atmosphere = SEA_LEVEL,
                        physics: PropellerPhysics | None = None, collective: float | None = None) -> PropellerSweep:
    """:func:`solve_propeller` over advance ratios at one rpm (the rotor is discretised once).

    Parameters
    ----------
    model : PropellerModel
        The propeller (rotor, diameter, collective, physics).
    advance_ratios : array_like
        J values [-].
    rpm : float
        Rotational speed [rev/min].
    atmosphere : Atmosphere, optional
        Air (default ISA sea level).
    physics : PropellerPhysics, optional
        Defaults to the model's (its section tables were built with it; passing other BEMT switches
        here changes only the BEMT settings, not the section tables).
    collective : float, optional
        Blade-angle offset [rad] overriding the model's collective.

    Returns
    -------
    PropellerSweep
    """
    physics = physics or model.physics
    settings = physics.bemt_settings()
    prep = prepare_rotor(model.rotor, settings)
    c = model.collective if collective is None else finite_float("collective", collective)
    J = np.asarray(advance_ratios, dtype=float).ravel()
    pts = []
    for j in J:
        op = operating_point(float(j), rpm, model.diameter, atmosphere)
        pts.append(point_from_result(float(j), rpm, solve_rotor(prep, op, c, settings)))
    return PropellerSweep(J, float(rpm), tuple(pts))


__all__ = ["PropellerPoint", "PropellerSweep", "flow_state", "solve_propeller", "sweep_advance_ratio",
           "rotor_speed_from_rpm", "FLOW_STATES"]
