"""Simple (global) momentum theory of a coaxial rotor (paper: "Momentum Theory for a Coaxial",
Table 1 and the appendix, Eqs. 1-3, A1-A25), general interference problem, power polars
(Eqs. 21-22) and their least-squares fit to measured polars.

Everything is non-dimensional on ONE rotor's disk area A and tip speed Omega R: inflow ratios
lambda = v / (Omega R), CT = T / (rho A (Omega R)^2), CP = P / (rho A (Omega R)^3).

General problem (lower rotor in the upper rotor's contracted slipstream, docs/theory.md): the upper
rotor is an isolated actuator disk, CTu = 2 (lambda_inf + lambda_u) lambda_u. Its slipstream
arrives at the lower rotor over the fraction a = r_c^2 of the disk with axial velocity
lambda_inf + lambda_u / a (Eq. 18's A/A_c factor); the lower rotor adds a uniform lambda_l over its
whole disk, so its mass flow is (lambda_inf + lambda_u + lambda_l) (this holds for any a). With a
uniform far-wake velocity w of the lower rotor, momentum and energy give (A11, A13 generalised)

    CTl = mu w - mu_u u_s - lambda_l lambda_inf
    CTl mu = mu w^2 / 2 - mu_u u_s^2 / 2 - lambda_l lambda_inf^2 / 2

with mu = lambda_inf + lambda_u + lambda_l, mu_u = lambda_inf + lambda_u and u_s = lambda_inf +
lambda_u / a. For hover and a = 1/2 these are the appendix's Cases 3 and 4 exactly. Cases 1-2
(rotors in one plane) are one actuator disk carrying CW: both rotors see the same lambda.

Interference factor: the paper's Table 1 values come from the appendix's ratio (A18, A25)

    kappa_int (appendix) = (P_u/T_u + P_l/T_l) / (2 v_h),   v_h the upper rotor's isolated value,

which for equal thrust is (P_i)coax / (2 P_i isolated at W/2) (Eq. 2), but for the torque-balanced
Case 4 is an average of the two rotors' induced velocities, not a power ratio. docs/theory.md (Conventions) defines
kappa_int as (P_i)coax / (2 P_i isolated at W/2); by that power ratio Case 4 gives 1.2810,
hardly different from Case 3's 1.2808 (1.2657 relative to isolated rotors at their own, unequal
thrusts). All three and the ratio to isolated rotors at their own thrusts,
are reported by :func:`coaxial_momentum`, so the choice is explicit.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq, least_squares

from ._validation import InputError, choice, finite_array, finite_float, in_range, non_negative, positive
from .controls import bracketed_root

IDEAL_WAKE_CONTRACTION = 2.0**-0.5


def isolated_inflow(CT: float, climb_ratio: float = 0.0) -> float:
    """Induced inflow lambda_i of an isolated actuator disk: CT = 2 (lambda_inf + lambda_i) lambda_i.

    Simple momentum theory of an isolated rotor, the basis of Eqs. 36-37.

    Parameters
    ----------
    CT : float
        Thrust coefficient [-] (>= 0: the normal working state).
    climb_ratio : float, optional
        lambda_inf = V / (Omega R) [-] (default 0, hover).

    Returns
    -------
    float
        lambda_i = -lambda_inf / 2 + sqrt(lambda_inf^2 / 4 + CT / 2) [-].
    """
    if CT < 0:
        raise InputError("CT", CT, "a thrust coefficient >= 0 (momentum theory of the normal working state)")
    return -0.5 * climb_ratio + math.sqrt(0.25 * climb_ratio**2 + 0.5 * CT)


def ideal_power(CT: float, climb_ratio: float = 0.0) -> float:
    """Ideal induced power coefficient of an isolated rotor, CT lambda_i (Eqs. 36-37 without the climb part).

    CT (sqrt(lambda_inf^2 + 2 CT)/2 - lambda_inf/2); in hover CT^1.5 / sqrt 2.

    Parameters
    ----------
    CT : float
        Thrust coefficient [-].
    climb_ratio : float, optional
        lambda_inf = V / (Omega R) [-] (default 0).

    Returns
    -------
    float
        Induced power coefficient [-].
    """
    return CT * isolated_inflow(CT, climb_ratio)


def lower_rotor_inflow(CT_lower: float, upper_inflow: float, climb_ratio: float = 0.0,
                       wake_contraction: float = IDEAL_WAKE_CONTRACTION) -> tuple[float, float]:
    """Solve the lower rotor in the upper rotor's slipstream (module docstring: A11, A13 generalised).

    Parameters
    ----------
    CT_lower : float
        Lower-rotor thrust coefficient CTl [-] (>= 0).
    upper_inflow : float
        The upper rotor's induced inflow lambda_u [-].
    climb_ratio : float, optional
        lambda_inf [-] (default 0).
    wake_contraction : float, optional
        r_c of the upper slipstream at the lower rotor [-] (default the ideal 2^-1/2).

    Returns
    -------
    tuple of (float, float)
        The lower rotor's own induced inflow lambda_l [-] and its far-wake velocity w / (Omega R) [-].
    """
    a = wake_contraction**2
    li, lu = climb_ratio, upper_inflow
    mu_u = li + lu
    us = li + lu / a

    def energy_residual(ll):
        mu = li + lu + ll
        w = (CT_lower + mu_u * us + ll * li) / mu
        return CT_lower * mu - 0.5 * mu * w * w + 0.5 * mu_u * us * us + 0.5 * ll * li * li

    hi = max(1e-3, 2.0 * math.sqrt(abs(CT_lower)) + 1e-3)
    while energy_residual(hi) < 0.0:
        hi *= 2.0
        if hi > 1e3:
            raise InputError("CT_lower", CT_lower, "a lower-rotor thrust that momentum theory can carry")
    lo = 0.0
    if CT_lower < 0.0:
        raise InputError("CT_lower", CT_lower, "a lower-rotor thrust >= 0")
    # for a = r_c^2 <= 1 the residual at lambda_l = 0 is -CTl lambda_u (1/a - 1) - CTl^2 / (2 mu_u) <= 0;
    # a value >= 0 there is round-off (CTl -> 0, a -> 1): the lower rotor then adds no inflow
    if energy_residual(lo) >= 0.0:
        ll = 0.0
    else:
        ll = brentq(energy_residual, lo, hi, xtol=1e-15, rtol=1e-15, maxiter=200)
    mu = li + lu + ll
    return ll, (CT_lower + mu_u * us + ll * li) / mu


@dataclass(frozen=True)
class CoaxialMomentumResult:
    """Result of the coaxial momentum theory at a system thrust CW = CTu + CTl (one rotor's disk area).

    Parameters
    ----------
    CW : float
        System thrust coefficient [-].
    CT_upper : float
        Upper-rotor thrust coefficient [-].
    CT_lower : float
        Lower-rotor thrust coefficient [-].
    inflow_upper : float
        Induced inflow lambda_u at the upper rotor [-].
    inflow_lower : float
        The lower rotor's own induced inflow lambda_l [-] (added to the slipstream).
    CP_upper : float
        Upper-rotor power coefficient [-], induced plus climb.
    CP_lower : float
        Lower-rotor power coefficient [-], induced plus climb.
    CP_induced : float
        System induced power coefficient [-] (climb part removed).
    climb_ratio : float
        lambda_inf [-].
    wake_contraction : float or None
        r_c [-] (None for rotors in one plane, Cases 1-2).
    sharing : str
        The thrust sharing asked for (``"torque-balance"``, ``"equal-thrust"`` or the ratio as text).
    kappa_int_appendix : float
        Table 1's ratio (A18, A25) [-].
    kappa_int_half_thrust : float
        P_i coax / (2 P_i isolated at CW/2) [-] (docs/theory.md).
    kappa_int_own_thrusts : float
        P_i coax / (P_i iso(CTu) + P_i iso(CTl)) [-].
    converged : bool
        Always True (closed form or bracketed root).
    message : str
        How it was solved.
    n_iterations : int
        Root-finder evaluations of the torque balance (0 otherwise).
    residual : float
        Relative torque imbalance |CPu - CPl| / CPu (0 without torque balance).
    """

    CW: float
    CT_upper: float
    CT_lower: float
    inflow_upper: float  # induced lambda at the upper rotor
    inflow_lower: float  # lower rotor's own induced lambda (added to the slipstream)
    CP_upper: float  # induced + climb power
    CP_lower: float
    CP_induced: float  # system induced power (climb part removed)
    climb_ratio: float
    wake_contraction: float | None  # None for rotors in one plane
    sharing: str
    kappa_int_appendix: float  # Table 1's ratio (A18, A25)
    kappa_int_half_thrust: float  # P_i coax / (2 P_i isolated at CW/2) (docs/theory.md)
    kappa_int_own_thrusts: float  # P_i coax / (P_i iso(CTu) + P_i iso(CTl))
    converged: bool
    message: str
    n_iterations: int
    residual: float

    @property
    def thrust_sharing(self) -> float:
        """Thrust ratio CTu / CTl [-]."""
        return self.CT_upper / self.CT_lower


def _kappas(CW, CTu, CTl, CPu, CPl, li, lam_u_iso):
    cpi = CPu + CPl - CW * li
    iso_half = 2.0 * ideal_power(0.5 * CW, li)
    iso_own = ideal_power(CTu, li) + ideal_power(CTl, li)
    k_app = ((CPu - CTu * li) / CTu + (CPl - CTl * li) / CTl) / (2.0 * lam_u_iso)
    return k_app, cpi / iso_half, cpi / iso_own, cpi


def coaxial_momentum(CW: float, sharing: str | float = "torque-balance", *,
                     wake_contraction: float | None = IDEAL_WAKE_CONTRACTION,
                     climb_ratio: float = 0.0) -> CoaxialMomentumResult:
    """General coaxial momentum problem (module docstring; Table 1 and the appendix for r_c = 2^-1/2 in hover).

    Parameters
    ----------
    CW : float
        System thrust coefficient CTu + CTl [-] (> 0).
    sharing : str or float, optional
        ``"torque-balance"`` (P_u = P_l, default), ``"equal-thrust"``, or a number CTu / CTl.
    wake_contraction : float or None, optional
        r_c of the upper slipstream at the lower rotor [-] (default the ideal 0.707), or None for
        rotors in one plane (Cases 1-2).
    climb_ratio : float, optional
        lambda_inf = V / (Omega R) [-] (>= 0; default 0, hover).

    Returns
    -------
    CoaxialMomentumResult
    """
    CW = positive("CW", CW)
    li = non_negative("climb_ratio", climb_ratio)
    if isinstance(sharing, str):
        choice("sharing", sharing, ("torque-balance", "equal-thrust"))
    else:
        positive("sharing", sharing)
    if wake_contraction is None:
        # one actuator disk carrying CW: both rotors see lambda_e (A1); torque balance needs Tu = Tl
        le = isolated_inflow(CW, li)
        if sharing == "torque-balance" or sharing == "equal-thrust":
            CTu = CTl = 0.5 * CW
        else:
            CTu = CW * sharing / (1.0 + sharing)
            CTl = CW - CTu
        CPu, CPl = CTu * (li + le), CTl * (li + le)
        k_app, k_half, k_own, cpi = _kappas(CW, CTu, CTl, CPu, CPl, li, isolated_inflow(CTu, li))
        return CoaxialMomentumResult(CW, CTu, CTl, le, 0.0, CPu, CPl, cpi, li, None, str(sharing),
                                     k_app, k_half, k_own, True, "converged (closed form)", 0, 0.0)
    rc = in_range("wake_contraction", wake_contraction, 0.0, 1.0, low_open=True)

    def state(CTu):
        lu = isolated_inflow(CTu, li)
        CTl = CW - CTu
        ll, _ = lower_rotor_inflow(CTl, lu, li, rc)
        CPu = CTu * (li + lu)
        CPl = CTl * (li + lu + ll)
        return lu, ll, CTl, CPu, CPl

    n_it = 0
    if sharing == "equal-thrust":
        CTu = 0.5 * CW
    elif sharing == "torque-balance":
        g = lambda x: (lambda s: s[3] - s[4])(state(x))
        CTu, n_it = bracketed_root(g, 1e-6 * CW, CW * (1 - 1e-6), xtol=1e-16)
    else:
        CTu = CW * sharing / (1.0 + sharing)
    lu, ll, CTl, CPu, CPl = state(CTu)
    res = abs(CPu - CPl) / CPu if sharing == "torque-balance" else 0.0
    k_app, k_half, k_own, cpi = _kappas(CW, CTu, CTl, CPu, CPl, li, isolated_inflow(CTu, li))
    return CoaxialMomentumResult(CW, CTu, CTl, lu, ll, CPu, CPl, cpi, li, rc, str(sharing),
                                 k_app, k_half, k_own, True, "converged", n_it, res)


@dataclass(frozen=True)
class Table1Row:
    """One row of the paper's Table 1 (:func:`table1`).

    Parameters
    ----------
    case : int
        Case 1-4.
    description : str
        What the case is.
    lower_inflow_ratio : float
        v_l / v_u [-].
    kappa_int : float
        The appendix ratio, as printed in Table 1 [-].
    kappa_int_half_thrust : float
        P_i coax / (2 P_i isolated at W/2) [-].
    kappa_int_own_thrusts : float
        P_i coax over the isolated rotors at their own thrusts [-].
    thrust_sharing : float
        CTu / CTl [-].
    """

    case: int
    description: str
    lower_inflow_ratio: float  # v_l / v_u
    kappa_int: float  # the appendix ratio, as printed in Table 1
    kappa_int_half_thrust: float
    kappa_int_own_thrusts: float
    thrust_sharing: float  # CTu / CTl


def table1(CW: float = 0.008) -> list[Table1Row]:
    """Table 1 of the paper computed from the momentum equations (hover; the ratios do not depend on CW).

    Case 1/2: rotors in one plane, equal thrust / torque balance; Case 3/4: lower rotor in the vena
    contracta (r_c = 2^-1/2), equal thrust / torque balance (Eqs. 2-3, A1-A25).

    Parameters
    ----------
    CW : float, optional
        System thrust coefficient [-] (default 0.008).

    Returns
    -------
    list of Table1Row
        Cases 1 to 4.
    """
    specs = [
        (1, "same plane, equal thrust", None, "equal-thrust"),
        (2, "same plane, torque balance", None, "torque-balance"),
        (3, "lower rotor in the vena contracta, equal thrust", IDEAL_WAKE_CONTRACTION, "equal-thrust"),
        (4, "lower rotor in the vena contracta, torque balance", IDEAL_WAKE_CONTRACTION, "torque-balance"),
    ]
    rows = []
    for case, text, rc, sharing in specs:
        m = coaxial_momentum(CW, sharing, wake_contraction=rc)
        ratio = (m.inflow_lower / m.inflow_upper) if rc is not None else 1.0
        rows.append(Table1Row(case, text, ratio, m.kappa_int_appendix, m.kappa_int_half_thrust,
                              m.kappa_int_own_thrusts, m.thrust_sharing))
    return rows


def case4_cubic_root() -> float:
    """Return the real root x = v_l / v_u of 2x^3 + 5x^2 + 2x - 2 = 0, x = 0.4376.

    Eq. A24 with the dimensionally consistent last term (docs/theory.md, Momentum theory).
    """
    roots = np.roots([2.0, 5.0, 2.0, -2.0])
    real = roots[np.abs(roots.imag) < 1e-12].real
    return float(real[real > 0][0])


# ---------------------------------------------------------------------------------------------
# power polars
def power_single(CT, kappa: float, cd0: float, solidity: float):
    """Eq. 21: CP = kappa CT^1.5 / sqrt 2 + sigma Cd0 / 8 (one rotor).

    Parameters
    ----------
    CT : array_like
        Thrust coefficient [-].
    kappa : float
        Induced power factor [-].
    cd0 : float
        Profile drag coefficient Cd0 [-].
    solidity : float
        sigma [-].

    Returns
    -------
    numpy.ndarray
        Power coefficient CP [-].
    """
    CT = np.asarray(CT, dtype=float)
    return kappa * np.abs(CT) ** 1.5 / math.sqrt(2.0) + solidity * cd0 / 8.0


def power_coaxial_eq22(CW, kappa: float, kappa_int: float, cd0: float, solidity: float):
    """Eq. 22 AS PRINTED: CP = kappa_int kappa CW^1.5 / sqrt 2 + 2 sigma Cd0 / 8.

    Normalisation: the induced term is relative to ONE rotor carrying the whole thrust W
    (CP = CW^1.5 / sqrt 2), not to two isolated rotors at W/2 (CP = CW^1.5 / 2): kappa_int here is
    sqrt 2 smaller than Table 1's base would give (docs/theory.md, "Eq. 22"). The paper's fit
    kappa = 1.1, kappa_int = 1.26, Cd0 = 0.011 uses this form.

    Parameters
    ----------
    CW : array_like
        System thrust coefficient [-].
    kappa : float
        Induced power factor [-].
    kappa_int : float
        Interference factor on the Eq. 22 base [-].
    cd0 : float
        Profile drag coefficient Cd0 [-].
    solidity : float
        ONE rotor's solidity sigma [-].

    Returns
    -------
    numpy.ndarray
        System power coefficient CP [-].
    """
    CW = np.asarray(CW, dtype=float)
    return kappa_int * kappa * np.abs(CW) ** 1.5 / math.sqrt(2.0) + 2.0 * solidity * cd0 / 8.0


@dataclass(frozen=True)
class PolarFit:
    """Least-squares fit of kappa, kappa_int (Eq. 22 normalisation) and Cd0 to measured polars.

    Parameters
    ----------
    kappa : float
        Induced power factor [-] (Eqs. 21-22).
    kappa_int : float
        Interference factor on the Eq. 22 base [-].
    cd0 : float
        Profile drag coefficient Cd0 [-].
    rms_relative_error : float
        RMS of the relative CP errors [-].
    n_points : int
        Measured points fitted.
    converged : bool
        The least-squares solver's success flag.
    message : str
        Its message.
    n_iterations : int
        Function evaluations.
    residual : float
        Largest gradient component at the solution.
    normalisation : str, optional
        What kappa_int is relative to.
    """

    kappa: float
    kappa_int: float
    cd0: float
    rms_relative_error: float
    n_points: int
    converged: bool
    message: str
    n_iterations: int
    residual: float
    normalisation: str = "Eq. 22 as printed (induced power relative to one rotor carrying W)"


def fit_power_polars(single_CT, single_CP, coaxial_CT, coaxial_CP, solidity: float,
                     guess=(1.15, 1.2, 0.01)) -> PolarFit:
    """Fit (kappa, kappa_int, Cd0) to single-rotor (Eq. 21) and coaxial (Eq. 22) measured polars at once.

    Minimises the relative CP errors, within kappa, kappa_int in [0.5, 3] and Cd0 in [0, 0.1].

    Parameters
    ----------
    single_CT : array_like
        Single-rotor thrust coefficients [-].
    single_CP : array_like
        Single-rotor power coefficients [-] (as many as ``single_CT``).
    coaxial_CT : array_like
        Coaxial system thrust coefficients [-].
    coaxial_CP : array_like
        Coaxial system power coefficients [-] (as many as ``coaxial_CT``).
    solidity : float
        ONE rotor's solidity sigma [-].
    guess : tuple of float, optional
        Starting (kappa, kappa_int, Cd0) (default (1.15, 1.2, 0.01)).

    Returns
    -------
    PolarFit
    """
    sct = finite_array("single_CT", single_CT)
    scp = finite_array("single_CP", single_CP)
    cct = finite_array("coaxial_CT", coaxial_CT)
    ccp = finite_array("coaxial_CP", coaxial_CP)
    if sct.size != scp.size:
        raise InputError("single_CP", single_CP, f"{sct.size} values like single_CT")
    if cct.size != ccp.size:
        raise InputError("coaxial_CP", coaxial_CP, f"{cct.size} values like coaxial_CT")
    if sct.size + cct.size < 3:
        raise InputError("data", sct.size + cct.size, "at least three measured points")
    sigma = positive("solidity", solidity)

    def resid(p):
        k, ki, cd0 = p
        r1 = power_single(sct, k, cd0, sigma) / scp - 1.0
        r2 = power_coaxial_eq22(cct, k, ki, cd0, sigma) / ccp - 1.0
        return np.concatenate([r1, r2])

    sol = least_squares(resid, np.asarray(guess, dtype=float), bounds=([0.5, 0.5, 0.0], [3.0, 3.0, 0.1]),
                        xtol=1e-14, ftol=1e-14, gtol=1e-14)
    rms = float(np.sqrt(np.mean(sol.fun**2)))
    return PolarFit(float(sol.x[0]), float(sol.x[1]), float(sol.x[2]), rms, sct.size + cct.size,
                    bool(sol.success), str(sol.message), int(sol.nfev), float(np.max(np.abs(sol.grad))))
