"""Propeller conventions at the edges of the package, and their exact conversion to the rotorcraft ones.

Propeller practice (NACA, UIUC, McCrink & Gregory) uses, with n the rotational speed in rev/s and D the
diameter:

    J = V / (n D),   CT_prop = T / (rho n^2 D^4),   CP_prop = P / (rho n^3 D^5),   CQ_prop = Q / (rho n^2 D^5),
    efficiency eta = T V / P = J CT_prop / CP_prop.

Inside the package every coefficient is on the rotorcraft convention of docs/theory.md (one rotor's disk
area A = pi R^2 and its tip speed Omega R):  CT = T / (rho A (Omega R)^2), CP = P / (rho A (Omega R)^3),
lambda_inf = V / (Omega R). With Omega = 2 pi n and R = D/2, rho A (Omega R)^2 = rho pi^3 n^2 D^4 / 4 and
rho A (Omega R)^3 = rho pi^4 n^3 D^5 / 4, hence (exactly)

    CT_prop = (pi^3 / 4) CT,   CP_prop = (pi^4 / 4) CP,   CQ_prop = CP_prop / (2 pi) = (pi^3 / 8) CQ,
    J = pi lambda_inf,         eta = lambda_inf CT / CP = J CT_prop / CP_prop.

This module is the only place where these factors appear. The propeller quantities carry the suffix
``_prop`` (``CT_prop``, ``CP_prop``) so they cannot be mistaken for the rotorcraft ``CT``/``CP``.
Inputs in rpm are converted here (:func:`rotor_speed_from_rpm`); everything else is SI.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .._validation import InputError, finite_float, positive
from ..operating import Atmosphere, OperatingPoint

#: CT_prop / CT (exact): T = CT rho pi R^2 (Omega R)^2 = CT rho (pi^3/4) n^2 D^4
CT_PROP_PER_CT = math.pi**3 / 4.0
#: CP_prop / CP (exact): P = CP rho pi R^2 (Omega R)^3 = CP rho (pi^4/4) n^3 D^5
CP_PROP_PER_CP = math.pi**4 / 4.0
#: J / lambda_inf (exact): V/(n D) = pi V/(Omega R)
J_PER_CLIMB_RATIO = math.pi


def _arr(x):
    a = np.asarray(x, dtype=float)
    return float(a) if a.ndim == 0 else a


def rotor_speed_from_rpm(rpm) -> float:
    """Return Omega [rad/s] from revolutions per minute.

    Parameters
    ----------
    rpm : float
        Rotational speed [rev/min] (> 0).
    """
    r = finite_float("rpm", rpm)
    if r <= 0:
        raise InputError("rpm", rpm, "a positive rotational speed [rev/min]")
    return 2.0 * math.pi * r / 60.0


def rpm_from_rotor_speed(rotor_speed: float) -> float:
    """Return revolutions per minute from Omega [rad/s].

    Parameters
    ----------
    rotor_speed : float
        Omega [rad/s] (> 0).
    """
    return float(positive("rotor_speed", rotor_speed)) * 60.0 / (2.0 * math.pi)


def advance_ratio(speed, rotor_speed, diameter):
    """Return the advance ratio J = V / (n D) [-], with n = Omega / (2 pi) [rev/s].

    Parameters
    ----------
    speed : array_like
        Axial speed V [m/s].
    rotor_speed : array_like
        Omega [rad/s].
    diameter : array_like
        Diameter D [m].
    """
    n = np.asarray(rotor_speed, dtype=float) / (2.0 * math.pi)
    return _arr(np.asarray(speed, dtype=float) / (n * np.asarray(diameter, dtype=float)))


def climb_ratio_from_advance_ratio(J):
    """Return lambda_inf = V / (Omega R) = J / pi [-].

    Parameters
    ----------
    J : array_like
        Advance ratio [-].
    """
    return _arr(np.asarray(J, dtype=float) / J_PER_CLIMB_RATIO)


def advance_ratio_from_climb_ratio(climb_ratio):
    """Return J = pi lambda_inf [-].

    Parameters
    ----------
    climb_ratio : array_like
        lambda_inf = V / (Omega R) [-].
    """
    return _arr(np.asarray(climb_ratio, dtype=float) * J_PER_CLIMB_RATIO)


def operating_point(advance_ratio_J: float, rpm: float, diameter: float,
                    atmosphere: Atmosphere = Atmosphere()) -> OperatingPoint:
    """Return the OperatingPoint of a propeller running at advance ratio J and ``rpm``.

    Omega = 2 pi rpm / 60, V = J n D (axial speed, positive towards the propeller's thrust side moving
    forward, i.e. the climb direction of docs/theory.md).

    Parameters
    ----------
    advance_ratio_J : float
        J = V / (n D) [-].
    rpm : float
        Rotational speed [rev/min].
    diameter : float
        Diameter D [m].
    atmosphere : Atmosphere, optional
        Air (default ISA sea level).

    Returns
    -------
    OperatingPoint
    """
    J = finite_float("advance_ratio", advance_ratio_J)
    D = positive("diameter", diameter)
    omega = rotor_speed_from_rpm(rpm)
    return OperatingPoint(rotor_speed=omega, climb_speed=J * (omega / (2.0 * math.pi)) * D, atmosphere=atmosphere)


@dataclass(frozen=True)
class PropellerCoefficients:
    """Propeller-convention coefficients (numbers or arrays of equal shape).

    Build from rotorcraft coefficients with :meth:`from_rotor`, convert back with :meth:`to_rotor`.

    Parameters
    ----------
    J : float or numpy.ndarray
        Advance ratio V / (n D) [-].
    CT_prop : float or numpy.ndarray
        T / (rho n^2 D^4) [-].
    CP_prop : float or numpy.ndarray
        P / (rho n^3 D^5) [-].
    """

    J: float | np.ndarray
    CT_prop: float | np.ndarray
    CP_prop: float | np.ndarray

    def __post_init__(self):
        for name in ("J", "CT_prop", "CP_prop"):
            object.__setattr__(self, name, _arr(getattr(self, name)))

    @classmethod
    def from_rotor(cls, CT, CP, climb_ratio) -> "PropellerCoefficients":
        """Convert rotorcraft coefficients to the propeller convention (exact factors of the module docstring).

        Parameters
        ----------
        CT : array_like
            T / (rho A (Omega R)^2) [-].
        CP : array_like
            P / (rho A (Omega R)^3) [-].
        climb_ratio : array_like
            lambda_inf = V / (Omega R) [-].

        Returns
        -------
        PropellerCoefficients
        """
        return cls(
            J=np.asarray(climb_ratio, dtype=float) * J_PER_CLIMB_RATIO,
            CT_prop=np.asarray(CT, dtype=float) * CT_PROP_PER_CT,
            CP_prop=np.asarray(CP, dtype=float) * CP_PROP_PER_CP,
        )

    def to_rotor(self) -> tuple:
        """Return ``(CT, CP, climb_ratio)`` on the rotorcraft convention (docs/theory.md, Conventions).

        Returns
        -------
        tuple
            CT [-], CP [-] and lambda_inf [-], numbers or arrays.
        """
        return (
            _arr(np.asarray(self.CT_prop) / CT_PROP_PER_CT),
            _arr(np.asarray(self.CP_prop) / CP_PROP_PER_CP),
            _arr(np.asarray(self.J) / J_PER_CLIMB_RATIO),
        )

    @property
    def CQ_prop(self):
        """Q/(rho n^2 D^5) = CP_prop / (2 pi)."""
        return _arr(np.asarray(self.CP_prop) / (2.0 * math.pi))

    @property
    def efficiency(self):
        """eta = J CT_prop / CP_prop (NaN where CP_prop = 0)."""
        cp = np.asarray(self.CP_prop, dtype=float)
        with np.errstate(divide="ignore", invalid="ignore"):
            eta = np.asarray(self.J) * np.asarray(self.CT_prop) / cp
        return _arr(np.where(cp == 0.0, np.nan, eta))

    def thrust(self, density: float, rpm: float, diameter: float):
        """Return the thrust T [N] = CT_prop rho n^2 D^4.

        Parameters
        ----------
        density : float
            Air density rho [kg/m^3].
        rpm : float
            Rotational speed [rev/min].
        diameter : float
            Propeller diameter D [m].
        """
        n = rotor_speed_from_rpm(rpm) / (2.0 * math.pi)
        return _arr(np.asarray(self.CT_prop) * density * n**2 * diameter**4)

    def power(self, density: float, rpm: float, diameter: float):
        """Return the shaft power P [W] = CP_prop rho n^3 D^5.

        Parameters
        ----------
        density : float
            Air density rho [kg/m^3].
        rpm : float
            Rotational speed [rev/min].
        diameter : float
            Propeller diameter D [m].
        """
        n = rotor_speed_from_rpm(rpm) / (2.0 * math.pi)
        return _arr(np.asarray(self.CP_prop) * density * n**3 * diameter**5)
