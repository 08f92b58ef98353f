"""Performance metrics of single and coaxial rotors (paper Eqs. 23-37; docs/theory.md "Metrics").

All coefficients on ONE rotor's disk area. With a computed (BEMT/FVM) power the figures of merit
read:

* Coleman (Eq. 23):        FM = CW^1.5 / (sqrt 2 CP)
* equal sharing (Eq. 27):  FM = CW^1.5 / (2 CP)
* thrust sharing (Eq. 30): FM = (CTu^1.5 + CTl^1.5) / (sqrt 2 CP)
* per rotor:               FM_u = CTu^1.5 / (sqrt 2 CPu), FM_l = CTl^1.5 / (sqrt 2 CPl)

The paper's printed forms, with its momentum-theory power model in the denominator, are the
``*_model`` functions. Propulsive efficiency Eq. 31-33: eta = CT lambda_inf / CP; composite
efficiency Eqs. 34-37: eta_c = (CT lambda_inf + CP_ideal,u + CP_ideal,l) / CP.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from .momentum import ideal_power

if TYPE_CHECKING:  # annotations only: results imports this module (its figures of merit)
    from .results import CoaxialResult, RotorResult

SQRT2 = math.sqrt(2.0)


def _pos(x):
    return np.maximum(np.asarray(x, dtype=float), 0.0)


# ---- figures of merit ------------------------------------------------------------------------
def figure_of_merit(CT, CP):
    """Figure of merit of a single rotor (or one rotor of a coaxial at its own thrust): CT^1.5 / (sqrt 2 CP).

    Parameters
    ----------
    CT : array_like
        Thrust coefficient [-] (negative taken as 0).
    CP : array_like
        Power coefficient [-].

    Returns
    -------
    numpy.ndarray
        Figure of merit [-].
    """
    return _pos(CT) ** 1.5 / (SQRT2 * np.asarray(CP, dtype=float))


def figure_of_merit_coleman(CW, CP):
    """Eq. 23 with computed power: CW^1.5 / (sqrt 2 CP), CW = CTu + CTl.

    Parameters
    ----------
    CW : array_like
        System thrust coefficient CTu + CTl [-].
    CP : array_like
        System (shaft) power coefficient [-].

    Returns
    -------
    numpy.ndarray
        Figure of merit [-].
    """
    if type(CW) is float and type(CP) is float and CP != 0.0:  # one point (the energy checks), without numpy
        return max(CW, 0.0) ** 1.5 / (SQRT2 * CP)
    return _pos(CW) ** 1.5 / (SQRT2 * np.asarray(CP, dtype=float))


def figure_of_merit_equal_sharing(CW, CP):
    """Eq. 27 with computed power: CW^1.5 / (2 CP).

    Parameters
    ----------
    CW : array_like
        System thrust coefficient CTu + CTl [-].
    CP : array_like
        System (shaft) power coefficient [-].

    Returns
    -------
    numpy.ndarray
        Figure of merit [-].
    """
    return _pos(CW) ** 1.5 / (2.0 * np.asarray(CP, dtype=float))


def figure_of_merit_thrust_sharing(CT_upper, CT_lower, CP):
    """Eq. 30 with computed power: (CTu^1.5 + CTl^1.5) / (sqrt 2 CP) (ideal power Eq. 28).

    Parameters
    ----------
    CT_upper : array_like
        Upper-rotor thrust coefficient CTu [-].
    CT_lower : array_like
        Lower-rotor thrust coefficient CTl [-].
    CP : array_like
        System power coefficient [-].

    Returns
    -------
    numpy.ndarray
        Figure of merit [-].
    """
    return (_pos(CT_upper) ** 1.5 + _pos(CT_lower) ** 1.5) / (SQRT2 * np.asarray(CP, dtype=float))


def figure_of_merit_coleman_model(CW, kappa, kappa_int, cd0, solidity, n_rotors=2):
    """Eq. 23 as printed: (CW^1.5/sqrt2) / (kappa_int kappa CW^1.5/sqrt2 + N_r sigma Cd0/8).

    Parameters
    ----------
    CW : array_like
        System thrust coefficient [-].
    kappa : float
        Induced power factor [-].
    kappa_int : float
        Interference factor [-] (Eq. 22 base: relative to one rotor carrying W).
    cd0 : float
        Profile drag coefficient Cd0 [-].
    solidity : float
        ONE rotor's solidity sigma [-].
    n_rotors : int, optional
        Number of rotors N_r in the profile term (default 2).

    Returns
    -------
    numpy.ndarray
        Figure of merit [-].
    """
    ideal = _pos(CW) ** 1.5 / SQRT2
    return ideal / (kappa_int * kappa * ideal + n_rotors * solidity * cd0 / 8.0)


def figure_of_merit_equal_sharing_model(CW, kappa, kappa_int, cd0, solidity, n_rotors=2):
    """Eq. 27 as printed: (CW^1.5/2) / (kappa_int kappa CW^1.5/2 + N_r sigma Cd0/8).

    Parameters
    ----------
    CW : array_like
        System thrust coefficient [-].
    kappa : float
        Induced power factor [-].
    kappa_int : float
        Interference factor [-] (Eq. 22 base: relative to one rotor carrying W).
    cd0 : float
        Profile drag coefficient Cd0 [-].
    solidity : float
        ONE rotor's solidity sigma [-].
    n_rotors : int, optional
        Number of rotors N_r in the profile term (default 2).

    Returns
    -------
    numpy.ndarray
        Figure of merit [-].
    """
    ideal = _pos(CW) ** 1.5 / 2.0
    return ideal / (kappa_int * kappa * ideal + n_rotors * solidity * cd0 / 8.0)


def figure_of_merit_thrust_sharing_model(CT_upper, CT_lower, kappa, kappa_int, cd0, solidity, n_rotors=2):
    """Eq. 30 as printed: CTl^1.5/sqrt2 ((CTu/CTl)^1.5 + 1) / (kappa_int kappa CW^1.5/sqrt2 + N_r sigma Cd0/8).

    Parameters
    ----------
    CT_upper : array_like
        Upper-rotor thrust coefficient CTu [-].
    CT_lower : array_like
        Lower-rotor thrust coefficient CTl [-].
    kappa : float
        Induced power factor [-].
    kappa_int : float
        Interference factor [-] (Eq. 22 base: relative to one rotor carrying W).
    cd0 : float
        Profile drag coefficient Cd0 [-].
    solidity : float
        ONE rotor's solidity sigma [-].
    n_rotors : int, optional
        Number of rotors N_r in the profile term (default 2).

    Returns
    -------
    numpy.ndarray
        Figure of merit [-].
    """
    ctu, ctl = _pos(CT_upper), _pos(CT_lower)
    ideal = ctl**1.5 / SQRT2 * ((ctu / ctl) ** 1.5 + 1.0)
    cw = ctu + ctl
    return ideal / (kappa_int * kappa * cw**1.5 / SQRT2 + n_rotors * solidity * cd0 / 8.0)


# ---- efficiencies ----------------------------------------------------------------------------
def propulsive_efficiency(CT, CP, climb_ratio):
    """Eq. 31 (system) / Eqs. 32-33 (one rotor): eta = T V / P = CT lambda_inf / CP.

    Parameters
    ----------
    CT : array_like
        Thrust coefficient [-] (the system's or one rotor's).
    CP : array_like
        The matching power coefficient [-].
    climb_ratio : array_like
        lambda_inf = V / (Omega R) [-].

    Returns
    -------
    numpy.ndarray
        Propulsive efficiency [-].
    """
    return np.asarray(CT, dtype=float) * np.asarray(climb_ratio, dtype=float) / np.asarray(CP, dtype=float)


def ideal_power_axial(CT, climb_ratio):
    """Eqs. 36-37: CP_ideal = CT (sqrt(lambda_inf^2 + 2 CT)/2 - lambda_inf/2) (isolated rotor).

    Parameters
    ----------
    CT : array_like
        Thrust coefficient [-] (negative taken as 0).
    climb_ratio : array_like
        lambda_inf [-].

    Returns
    -------
    numpy.ndarray
        Ideal induced power coefficient [-].
    """
    ct = _pos(CT)
    li = np.asarray(climb_ratio, dtype=float)
    return ct * (0.5 * np.sqrt(li * li + 2.0 * ct) - 0.5 * li)


def composite_efficiency(CT_upper, CT_lower, CP, climb_ratio):
    """Eq. 35: eta_c = (CT lambda_inf + CP_ideal,u + CP_ideal,l) / CP with CP the total shaft power.

    Tends to the thrust-sharing FM (Eq. 30) in hover and to the propulsive efficiency at speed.

    Parameters
    ----------
    CT_upper : array_like
        Upper-rotor thrust coefficient CTu [-].
    CT_lower : array_like
        Lower-rotor thrust coefficient CTl [-].
    CP : array_like
        System shaft power coefficient [-].
    climb_ratio : array_like
        lambda_inf [-].

    Returns
    -------
    numpy.ndarray
        Composite efficiency [-].
    """
    cw = np.asarray(CT_upper, dtype=float) + np.asarray(CT_lower, dtype=float)
    li = np.asarray(climb_ratio, dtype=float)
    return (cw * li + ideal_power_axial(CT_upper, li) + ideal_power_axial(CT_lower, li)) / np.asarray(CP, dtype=float)


# ---- induced power factors -------------------------------------------------------------------
def induced_power_factor(result: RotorResult) -> float:
    """Induced power factor kappa = CP_i / CP_i,ideal(CT) of an isolated rotor; in hover CP_i / (CT^1.5 / sqrt 2).

    Parameters
    ----------
    result : RotorResult
        A computed single rotor (its CT, CP_induced and climb ratio).

    Returns
    -------
    float
        kappa [-] (NaN at zero thrust).
    """
    ideal = ideal_power(max(result.CT, 0.0), max(result.climb_ratio, 0.0))
    return result.CP_induced / ideal if ideal > 0 else math.nan


@dataclass(frozen=True)
class CoaxialInducedFactors:
    """Induced power factors of a coaxial (docs/theory.md, Metrics).

    Parameters
    ----------
    kappa_net : float
        CP_i / (2 CP_i,ideal(CW/2)) [-] (hover: CP_i / (CW^1.5 / 2)), i.e. kappa_int kappa.
    kappa_int : float
        CP_i,coax / (CP_i,u isolated + CP_i,l isolated) [-], each isolated rotor at its own thrust
        (the upper rotor is unaffected by the lower, so its isolated value is its coaxial value).
    kappa_upper : float
        The upper rotor's own single-rotor kappa at its thrust [-].
    kappa_lower_isolated : float
        The lower rotor's single-rotor kappa, run alone at its thrust [-].
    """

    kappa_net: float
    kappa_int: float
    kappa_upper: float
    kappa_lower_isolated: float


def coaxial_induced_factors(result: CoaxialResult, lower_isolated: RotorResult) -> CoaxialInducedFactors:
    """Induced power factors from a coaxial result and the lower rotor run alone at the same thrust.

    See :func:`coaxrotor.analysis.interference_factors` for the version that runs it.

    Parameters
    ----------
    result : CoaxialResult
        The computed coaxial.
    lower_isolated : RotorResult
        The lower rotor alone at the thrust it has in the coaxial.

    Returns
    -------
    CoaxialInducedFactors
    """
    li = max(result.climb_ratio, 0.0)
    cw = result.CT
    ref = 2.0 * ideal_power(max(0.5 * cw, 0.0), li)
    k_net = result.CP_induced / ref if ref > 0 else math.nan
    iso = result.upper.CP_induced + lower_isolated.CP_induced
    k_int = result.CP_induced / iso if iso > 0 else math.nan
    return CoaxialInducedFactors(k_net, k_int, induced_power_factor(result.upper), induced_power_factor(lower_isolated))


@dataclass(frozen=True)
class CoaxialFiguresOfMerit:
    """Every coaxial figure-of-merit definition of one computed result (:func:`coaxial_figures_of_merit`).

    Parameters
    ----------
    coleman : float
        Eq. 23 with computed power [-].
    equal_sharing : float
        Eq. 27 with computed power [-].
    thrust_sharing : float
        Eq. 30 with computed power [-].
    upper : float
        The upper rotor's own FM at its thrust [-].
    lower : float
        The lower rotor's own FM at its thrust [-].
    """

    coleman: float
    equal_sharing: float
    thrust_sharing: float
    upper: float
    lower: float


def coaxial_figures_of_merit(result: CoaxialResult) -> CoaxialFiguresOfMerit:
    """Return all coaxial FM definitions (Eqs. 23, 27, 30 and per rotor) from a computed result.

    Parameters
    ----------
    result : CoaxialResult
        The computed coaxial.

    Returns
    -------
    CoaxialFiguresOfMerit
    """
    # the rotors' thrusts on the system's basis (the same where both rotors run at one speed)
    cu, cl, cp = result.upper.CT, result.on_system_basis(result.lower)[0], result.CP
    return CoaxialFiguresOfMerit(
        float(figure_of_merit_coleman(cu + cl, cp)),
        float(figure_of_merit_equal_sharing(cu + cl, cp)),
        float(figure_of_merit_thrust_sharing(cu, cl, cp)),
        float(figure_of_merit(cu, result.upper.CP)),
        float(figure_of_merit(cl, result.lower.CP)),
    )
