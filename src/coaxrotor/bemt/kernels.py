"""Compiled per-station BEMT kernel (Leishman & Ananthan 2006, Eqs. 4-19; docs/theory.md): the one
station solve behind every door (single rotor, both rotors of a coaxial, propellers and
contra-rotating pairs, the design kernels, the batched sweeps, the free-wake coupling).

Per annulus the kernel takes the velocity ARRIVING at it, in Omega R units:

``lam_in``  axial: lambda_inf for the upper rotor and the lower rotor outside the slipstream
            (Eqs. 15, 19); lambda_inf + the upper rotor's developed induced velocity inside it
            (Eq. 18 as docs/theory.md fixes it, or a mass-conserving developed slipstream)
``vt_in``   tangential, positive against the blade's motion: 0 for an isolated rotor, the upper
            rotor's swirl for the lower rotor of a contra-rotating pair; the air's velocity
            relative to the blade is then vy = r + vt_in

so the upper rotor, the lower rotor in the upper slipstream (axial plus counter-swirl), a propeller
in cruise and a windmilling proprotor are the same call. Notation (paper symbols):

``lam``     total axial inflow ratio at the disk, lambda (positive down), Eq. 7
``F``       Prandtl tip (and optional root) loss factor, Eqs. 9-10
``phi``     inflow angle: lam/r in the paper's small-angle form, atan(lam / Ut) in the general form
``a_t``     own tangential induction a' = u_t / r (u_t the swirl at the disk, half its far-wake value)

Each annulus satisfies  blade-element thrust (Eq. 12)  =  momentum thrust (Eq. 11 generalised):

    (sigma/2) W^2 (cl cos(phi) - cd sin(phi))  =  4 F |lam| (lam - lam_in) r

and, with swirl, blade-element torque = angular momentum, (sigma/2) W^2 ct r = 4 F |lam| u_t r^2.

Two forms of ONE kernel (``form``):

* small-angle (the paper's Eqs. 12-19, paper-faithful): phi = lam/r, W = r, thrust from cl.
  With a linear lift curve the balance is the paper's quadratic, whose root is Eq. 15 (Eq. 18 with
  lam_in); :func:`eq15_inflow` gives it in closed form and the tests check the two agree. The root
  is found by a safeguarded Newton iteration on lam (bracketed, bisection fallback) with F(lam)
  inside, i.e. the paper's tip-loss iteration converged fully. No swirl (``vt_in`` is ignored).
  The turbulent-wake/brake state (no momentum root above lam_in/2) holds lam at lam_in/2 and
  flags the station, as the paper's momentum theory has no answer there.
* general: lift and drag resolved through phi, swirl optional, solved in phi with the single
  residual of Ning (2014, "A simple solution method for the blade element momentum equations with
  guaranteed convergence", Wind Energy 17) in its propeller form. With sigma' = sigma/(2 r),
  k = sigma' cn / (4 F sin^2 phi), k' = sigma' ct / (4 F |sin phi| cos phi) (0 without swirl),
  the momentum equations give lam = lam_in / G(k) and Ut = vy / (1 + k') with G = 1 - k
  (flow through the disk in the thrust direction), and the residual

      R(phi) = sin(phi) G - (lam_in / vy) cos(phi) (1 + k')

  vanishes where tan(phi) = lam / Ut. Both balances are closed exactly at the root (no inner
  swirl iteration, no clamp on a'); hover (lam_in = 0) needs no special case. The root is found
  by a safeguarded Newton iteration in phi (analytic dR/dphi) inside a sign-change bracket on
  (0, pi/2), or (-pi/2, 0) for flow up through the disk; a scan finds the bracket where the
  endpoints do not give one. The physical root is the one where R increases through zero.
  Turbulent-wake / high-thrust windmill state: where the annulus slows the arriving flow by more
  than 40% (axial induction a = 1 - lam/lam_in > 0.4, G > 5/3) momentum theory fails; Buhl's
  (2005, NREL/TP-500-36834) empirical thrust with tip loss, CT = 8/9 + (4F - 40/9) a +
  (50/9 - 4F) a^2, replaces it (``high_thrust=HT_BUHL``), continuous in value and slope at 0.4.
  Such stations are reported as STATE_BRAKE (converged, with the empirical correction).
  The section is evaluated at the Reynolds and Mach numbers of W = Ut / cos(phi), lagged by one
  Newton step and converged with it (no section dependence on W: exact at once).

Implicit-differentiation outputs: each station writes the TOTAL derivatives of lam, dCT/dr,
dCQ/dr and the own swirl u_t with respect to the local pitch theta, the incoming axial velocity
lam_in and the incoming swirl vt_in (rows ``O_D*``), so trims have exact Jacobians and the
optimiser exact gradients (the section's Reynolds/Mach dependence on W is left out of them).

Flow states: ``STATE_NORMAL``; ``STATE_WINDMILL`` (0 < lam < lam_in: negative thrust, momentum
valid); ``STATE_BRAKE`` (turbulent wake: the general form's Buhl correction, or the small-angle
form's held lam_in/2); ``STATE_REVERSE`` (negative thrust with no climb: flow up through the
annulus); ``STATE_NOT_CONVERGED``. A station never returns NaN for a physical impossibility.
"""

from __future__ import annotations

import math
import warnings

import numpy as np
from numba import njit
from numba.core.errors import NumbaIRAssumptionWarning



def ignore_inlined_scope_check() -> None:
    """Silence one message of Numba's internal check of the IR it inlines (``inline="always"`` of
    the section overloads and the station residuals): it reports variables of the inlined closures
    as out of scope, a pedantic note about Numba's own IR, not a fault of the compiled code (the
    inlined and called kernels agree bit for bit, tests/unit). Called at import; used by
    ``coaxrotor.reproduce``, which resets the warning filters to record a study's warnings."""
    warnings.filterwarnings("ignore", message=r"(?s).*variable '.*' is not in scope",
                            category=NumbaIRAssumptionWarning)


ignore_inlined_scope_check()

# (NO_BRACKET also serves design.kernels' calls of station_residual)
from ..airfoils.kernels import (NO_BLEND, NO_BRACKET, section_bracket, section_eval, section_eval_blended,
                               section_speed_independent)

# forms and options (strings at the API, small ints only inside the kernels)
FORM_SMALL_ANGLE = 0
FORM_GENERAL = 1
LOSS_NONE = 0
LOSS_PRANDTL = 1  # the paper's Eq. 10: f = (Nb/2)(1 - r)/(r phi)
LOSS_PRANDTL_SINE = 2  # propeller form (Glauert): f = (Nb/2)(1 - r)/(r sin phi)
LOSS_PRANDTL_TAN = 3  # wake advance ratio form (XROTOR/QPROP): f = (Nb/2)(1 - r)/(r tan phi)
HT_NONE = 0  # momentum theory everywhere (turbulent-wake stations flagged only)
HT_BUHL = 1  # Buhl's (2005) empirical thrust above axial induction 0.4 (general form)

# station states
STATE_NORMAL = 0
STATE_WINDMILL = 1
STATE_BRAKE = 2
STATE_NOT_CONVERGED = 3
STATE_REVERSE = 4  # negative thrust with no climb (flow up through the annulus)

# output rows of the per-station array
O_LAM = 0
O_PHI = 1
O_ALPHA = 2
O_CL = 3
O_CD = 4
O_F = 5
O_SWIRL = 6  # own tangential induction a' = u_t / r
O_RE = 7
O_MACH = 8
O_DCT = 9  # dCT/dr
O_DCQ = 10  # dCQ/dr (= dCP/dr)
O_DCP0 = 11  # profile part of dCP/dr
O_DLAM_DTHETA = 12  # total d lam / d theta at this station (implicit differentiation)
O_DLAM_DLAMIN = 13  # total d lam / d lam_in
O_DLAM_DVT = 14  # total d lam / d vt_in
O_DCT_DTHETA = 15  # total d(dCT/dr)/d theta
O_DCT_DLAMIN = 16
O_DCT_DVT = 17
O_DCQ_DTHETA = 18
O_DCQ_DLAMIN = 19
O_DCQ_DVT = 20
O_DUT_DTHETA = 21  # total d u_t / d theta (u_t = a' r, the own swirl at the disk)
O_DUT_DLAMIN = 22
O_DUT_DVT = 23
O_STATE = 24
O_ITER = 25
O_RESIDUAL = 26  # final residual: thrust imbalance (small-angle) or R(phi) (general)
O_VT_IN = 27  # incoming tangential velocity (record)
O_PITCH = 28  # blade pitch theta the station was solved at [rad] (record)
O_LAM_IN = 29  # incoming axial inflow ratio lambda_in (record)
N_OUT = 30

TWO_OVER_PI = 2.0 / math.pi

# Runtime flags: a flag passed from compiled code as a constant (a literal True or False) makes numba
# compile the callee once more, for that literal type, beside the version every other caller uses
# with a runtime bool; the station solves cost 7-10 s each to compile. Compiled call sites
# therefore pass their constant flags as ``bool(True)`` / ``bool(False)`` (a runtime bool to numba's
# typing): one compiled version per kernel and section type, whichever door a solve came in by.
HALF_PI = 0.5 * math.pi

# The fast-math flags of the station kernels: no NaN, inf or signed-zero bookkeeping, but no
# contraction, reassociation or approximate functions either, which would let LLVM round a kernel
# differently in each caller it is inlined into (a batched sweep must equal the looped solves bit
# for bit).
VALUE_SAFE_FASTMATH = {"nnan", "ninf", "nsz"}


@njit(cache=True, error_model="numpy", _nrt=False, inline="always", fastmath=VALUE_SAFE_FASTMATH)
def loss_factor(k, phi, form):
    """One Prandtl loss factor (Eqs. 9-10), with its derivative in phi.

    F = (2/pi) arccos(exp(-f)), f = k / |d(phi)|, d = phi (the paper's Eq. 10, LOSS_PRANDTL),
    sin(phi) (LOSS_PRANDTL_SINE) or tan(phi) (LOSS_PRANDTL_TAN).

    Parameters
    ----------
    k : float
        (Nb/2)(1 - r)/r for the tip, (Nb/2)(r - r_0)/r_0 for the root [-]; k >= 1e299 gives F = 1.
    phi : float
        Inflow angle [rad].
    form : int
        LOSS_NONE, LOSS_PRANDTL, LOSS_PRANDTL_SINE or LOSS_PRANDTL_TAN.

    Returns
    -------
    (F, dF/dphi) : tuple of float
        The factor [-] and its derivative [1/rad].
    """
    if form == LOSS_NONE or k >= 1e299:
        return 1.0, 0.0
    if k <= 0.0:
        return 0.0, 0.0
    if form == LOSS_PRANDTL:
        d = phi
        dd = 1.0
    elif form == LOSS_PRANDTL_SINE:
        d = math.sin(phi)
        dd = math.cos(phi)
    else:
        c = math.cos(phi)
        d = math.sin(phi) / c
        dd = 1.0 / (c * c)
    ad = abs(d)
    if ad < 1e-12:
        return 1.0, 0.0
    f = k / ad
    if f > 40.0:
        return 1.0, 0.0
    e = math.exp(-f)
    F = TWO_OVER_PI * math.acos(e)
    # dF/df = (2/pi) e / sqrt(1 - e^2); df/dphi = -(f/|d|) sign(d) d'(phi)
    dFdf = TWO_OVER_PI * e / math.sqrt(max(1.0 - e * e, 1e-300))
    s = 1.0 if d >= 0.0 else -1.0
    return F, dFdf * (-f / ad) * s * dd


@njit(cache=True, error_model="numpy", _nrt=False, inline="always", fastmath=VALUE_SAFE_FASTMATH)
def _losses(k_tip, k_root, phi, tip_form, root_form):
    """Combined loss factor F = F_tip F_root (Eqs. 9-10) and dF/dphi; helper of :func:`station_residual`
    and :func:`phi_state` (``k_root`` <= 0: no root loss).
    """
    Ft, dFt = loss_factor(k_tip, phi, tip_form)
    if k_root > 0.0:
        Fr, dFr = loss_factor(k_root, phi, root_form)
    else:
        Fr = 1.0
        dFr = 0.0
    return Ft * Fr, dFt * Fr + Ft * dFr


@njit(cache=True, error_model="numpy", _nrt=False)
def eq15_inflow(sigma, lift_slope, theta, r, climb_ratio, F):
    """Closed-form inflow of Eq. 15 (Eqs. 18-19 with ``climb_ratio`` the incoming inflow).

    lam = sqrt((s - lam_in/2)^2 + sigma Cla theta r / (8F)) - (s - lam_in/2), s = sigma Cla/(16F),
    for a linear lift curve through zero (theta measured from zero lift).

    Parameters
    ----------
    sigma : float
        Local solidity [-].
    lift_slope : float
        Lift-curve slope Cl_alpha [1/rad].
    theta : float
        Blade pitch from zero lift [rad].
    r : float
        Radial station r/R [-].
    climb_ratio : float
        Incoming axial inflow lambda_inf (or lambda_inf + (A/A_c) lambda_u, Eq. 18) [-].
    F : float
        Prandtl loss factor (Eq. 9) [-].

    Returns
    -------
    float
        Inflow ratio lambda [-].
    """
    s = sigma * lift_slope / (16.0 * F) - 0.5 * climb_ratio
    return math.sqrt(s * s + sigma * lift_slope * theta * r / (8.0 * F)) - s


@njit(cache=True, error_model="numpy", _nrt=False, fastmath=VALUE_SAFE_FASTMATH)
def station_residual(
    lam, r, sigma, theta, lam_in, chord, k_tip, k_root, form, tip_form, root_form,
    kind, params, blob, tip_speed, density, viscosity, sound, has_bracket, brk, blend,
):
    """Thrust balance of one annulus as an explicit function of lam (no swirl): Eqs. 11-12.

    Blade-element thrust (Eq. 12; small-angle: cl only, W = r, phi = lam/r; general: cn through
    phi = atan(lam/r), W^2 = lam^2 + r^2) minus the momentum thrust 4 F |lam| (lam - lam_in) r
    (Eq. 11 generalised, F of Eqs. 9-10). The small-angle form's Newton iteration runs on it; the
    design sensitivities differentiate it.

    Parameters
    ----------
    lam : float
        Axial inflow ratio at the disk, lambda (Eq. 7) [-].
    r : float
        Radial station r/R [-].
    sigma : float
        Local solidity [-].
    theta : float
        Blade pitch [rad].
    lam_in : float
        Axial velocity arriving at the annulus, Omega R units [-].
    chord : float
        Chord [m] (for the Reynolds number).
    k_tip, k_root : float
        (Nb/2)(1 - r)/r of the tip loss (>= 1e299: none) and (Nb/2)(r - r_0)/r_0 of the root loss
        (<= 0: none) of Eq. 10 [-].
    form : int
        FORM_SMALL_ANGLE or FORM_GENERAL.
    tip_form, root_form : int
        LOSS_NONE, LOSS_PRANDTL, LOSS_PRANDTL_SINE or LOSS_PRANDTL_TAN (:func:`loss_factor`).
    kind, params, blob
        The station's packed section (``coaxrotor.airfoils.base``).
    tip_speed : float
        Omega R [m/s].
    density : float
        Air density [kg/m^3].
    viscosity : float
        Dynamic viscosity [Pa s].
    sound : float
        Speed of sound [m/s].
    has_bracket, brk
        Whether a table's (Re, M) bracket is fixed for the station (small-angle form), and that
        bracket (``NO_BRACKET`` otherwise).
    blend
        The table's blended alpha interval from the previous evaluation, reused while alpha stays
        inside it (``NO_BLEND`` for none).

    Returns
    -------
    tuple
        (R, dR/dlam, dR/dtheta, be_thrust, F, dF/dlam, phi, alpha, cl, cd, dcl, dcd, W2, Re, M,
        dphi/dlam, blend): the residual [-], its derivatives, the blade-element thrust, the loss
        factor, the angles [rad], the section coefficients and their alpha derivatives [1/rad],
        W^2 [-], the Reynolds and Mach numbers and the current blended interval.
    """
    if form == FORM_SMALL_ANGLE:
        phi = lam / r
        dphi = 1.0 / r
        W2 = r * r
        W = r
        # the small-angle form has no meaning beyond |phi| = pi/2 (it occurs only at the axis in
        # strong climb); limiting phi there keeps alpha in the section's domain and R continuous
        if phi > HALF_PI:
            phi = HALF_PI
            dphi = 0.0
        elif phi < -HALF_PI:
            phi = -HALF_PI
            dphi = 0.0
    else:
        phi = math.atan2(lam, r)
        W2 = lam * lam + r * r
        dphi = r / W2
        W = math.sqrt(W2)
    alpha = theta - phi
    Re = density * W * tip_speed * chord / viscosity
    M = W * tip_speed / sound
    cl, cd, dcl, dcd, blend = section_eval_blended(kind, params, blob, alpha, Re, M, has_bracket, brk, blend)
    F, dFp = _losses(k_tip, k_root, phi, tip_form, root_form)
    dF = dFp * dphi
    if form == FORM_SMALL_ANGLE:
        be = 0.5 * sigma * W2 * cl
        dbe_dalpha = 0.5 * sigma * W2 * dcl
        dbe_dlam = -dbe_dalpha * dphi
    else:
        cph = math.cos(phi)
        sph = math.sin(phi)
        cn = cl * cph - cd * sph
        dcn_dalpha = dcl * cph - dcd * sph
        dcn_dphi_fixed = -cl * sph - cd * cph
        be = 0.5 * sigma * W2 * cn
        dbe_dalpha = 0.5 * sigma * W2 * dcn_dalpha
        # d/dlam: W2 -> 2 lam; alpha -> -dphi; cos/sin(phi) -> dphi
        dbe_dlam = 0.5 * sigma * (2.0 * lam * cn + W2 * (-dcn_dalpha * dphi + dcn_dphi_fixed * dphi))
    alam = abs(lam)
    slam = 1.0 if lam >= 0.0 else -1.0
    mom = 4.0 * F * alam * (lam - lam_in) * r
    dmom = 4.0 * r * (dF * alam * (lam - lam_in) + F * (slam * (lam - lam_in) + alam))
    R = be - mom
    dR = dbe_dlam - dmom
    return R, dR, dbe_dalpha, be, F, dF, phi, alpha, cl, cd, dcl, dcd, W2, Re, M, dphi, blend


NO_GUESS = -1e300

# station_residual inlined at the one evaluation site of the small-angle iteration
# (:func:`_solve_small_angle`): the station's Reynolds and Mach numbers and 1/r are then hoisted out
# of the iteration and the residual state stays in registers (docs/theory.md, "Developing"); the
# same function, not a copy (inlined in Numba IR, never compiled on its own, hence no cache)
_station_residual_inlined = njit(cache=False, error_model="numpy", _nrt=False, inline="always",
                                 fastmath=VALUE_SAFE_FASTMATH)(getattr(station_residual, "py_func", station_residual))


@njit(cache=True, error_model="numpy", _nrt=False, inline="always")
def _newton_step_negligible(R, dR, step, x, prev_x, prev_dR, have_prev, small_residual, curvature_limit):
    """Whether the Newton step ``step`` = -R/dR from ``x`` may be taken without another evaluation
    (the state moved to first order, error O(step^2)): where |R| <= ``small_residual``
    (1e-2 sqrt(tol) of the residual's scale, so the error ~ R^2 is far below tol), or, with a
    previous evaluation (``have_prev``: at ``prev_x``, slope ``prev_dR``; same flow region, exact
    slope) and this step 1000 times smaller than the last (Newton's quadratic regime), where the
    curvature R'' bounds the step's error R'' step^2 / 2 by ``curvature_limit`` / 2 (tol/20 of the
    scale). R'' is the larger of its two measures over the last step, the change of R' and what a
    Newton step leaves (R'' dx^2 / 2), so that a kink or a bisection step between the two
    evaluations cannot hide it. Helper of :func:`_solve_small_angle` and ``_solve_general``."""
    if abs(R) <= small_residual:
        return True
    if not have_prev or x == prev_x or abs(step) > 1e-3 * abs(x - prev_x):
        return False
    dx_last = x - prev_x
    curvature = max(abs((dR - prev_dR) / dx_last), 2.0 * abs(R) / (dx_last * dx_last))
    return curvature * step * step <= curvature_limit


@njit(cache=True, error_model="numpy", _nrt=False, inline="always")
def _taylor_step(res, step, lam, r, sigma, lam_in):
    """The small-angle residual state of :func:`station_residual` moved from lam to lam + step to
    first order (W = r fixed; alpha, phi, cl, cd and F linear in the step); thrust and residual are
    recomputed from the moved state, so the returned residual is the remaining O(step^2) part.
    Helper of ``_solve_small_angle`` (Eqs. 11-12).
    """
    (R, dR, dbe_dalpha, be, F, dF, phi, alpha, cl, cd, dcl, dcd, W2, Re, M, dphi, blend) = res
    lam1 = lam + step
    dalpha = -dphi * step
    phi1 = phi + dphi * step
    alpha1 = alpha + dalpha
    cl1 = cl + dcl * dalpha
    cd1 = cd + dcd * dalpha
    F1 = F + dF * step
    be1 = 0.5 * sigma * W2 * cl1
    R1 = be1 - 4.0 * F1 * abs(lam1) * (lam1 - lam_in) * r
    return (R1, dR, dbe_dalpha, be1, F1, dF, phi1, alpha1, cl1, cd1, dcl, dcd, W2, Re, M, dphi, blend)


@njit(cache=True, error_model="numpy", _nrt=False)
def _eq15_linear(r, sigma, th0, lam_in, cla, F):
    """Eq. 15 (with the incoming inflow lam_in, Eq. 18) for a linear lift cla (alpha - alpha_0),
    th0 = theta - alpha_0, at the loss factor F; lam_in where the root is not real."""
    s = sigma * cla / (16.0 * F) - 0.5 * lam_in
    disc = s * s + sigma * cla * th0 * r / (8.0 * F)
    return math.sqrt(disc) - s if disc > 0.0 else lam_in


@njit(cache=True, error_model="numpy", _nrt=False)
def _linear_lift(kind, params):
    """The section's linear lift of Eq. 15 for the start of the station iteration (helper of
    :func:`_initial_inflow` and :func:`_initial_inflow_tangent`): (slope, zero-lift angle)
    from P_GUESS_SLOPE/P_GUESS_ALPHA0 (slots 22, 23) where given, else the analytic section's own
    (slots 0, 1), else thin-airfoil 2 pi about zero."""
    if params[22] > 0.0:
        return params[22], params[23]
    if kind == 0:
        return params[0], params[1]
    return 2.0 * math.pi, 0.0


@njit(cache=True, error_model="numpy", _nrt=False)
def _initial_inflow(r, sigma, theta, lam_in, k_tip, kind, params):
    """Start of the station iteration: Eq. 15 with the section's linear lift (:func:`_linear_lift`)
    at F = 1 (:func:`_first_estimate`), then one Newton step on lam = Eq15(F(lam)) from there.

    The paper's next tip-loss iteration, lam_e = Eq15(F(lam_1)), falls short where F changes fast
    with the inflow (the tip annuli: F falls as the inflow rises, so F(lam_1) > F(lam) and
    lam_e < lam). The Newton step uses the slope dEq15/dF dF/dlam at lam_1, which both evaluations
    give without another loss factor: lam = lam_1 + (lam_e - lam_1) / (1 - dEq15/dF dF/dlam), past
    lam_e (the fixed point alone where 1 - dEq15/dF dF/dlam is not in (0.1, 1])."""
    lam1, F, dF = _first_estimate(r, sigma, theta, lam_in, k_tip, kind, params)
    cla, alpha_0 = _linear_lift(kind, params)
    return _eq15_newton(r, sigma, theta - alpha_0, lam_in, cla, lam1, F, dF)


@njit(cache=True, error_model="numpy", _nrt=False)
def _eq15_newton(r, sigma, th0, lam_in, cla, lam1, F, dF):
    """One Newton step on g(lam) = lam - Eq15(F(lam)) (Eq. 15 with the incoming inflow, Eq. 18) from
    ``lam1``, where the loss factor is F and dF/dlam is ``dF``; the fixed-point value Eq15(F)
    where the slope is not usable (lam_in where Eq. 15 has no real root). Helper of
    :func:`_initial_inflow` and :func:`_initial_inflow_tangent`."""
    a16 = sigma * cla / (16.0 * F)
    s = a16 - 0.5 * lam_in
    q = sigma * cla * th0 * r / (8.0 * F)
    disc = s * s + q
    if disc <= 0.0:
        return lam_in
    root = math.sqrt(disc)
    lam_e = root - s
    # d Eq15 / dF at fixed lam_in: s and q are both proportional to 1/F
    dlam_dF = (a16 / F) * (1.0 - s / root) - q / (2.0 * F * root)
    slope = 1.0 - dlam_dF * dF
    if slope > 0.1 and slope <= 1.0:
        return lam1 + (lam_e - lam1) / slope
    return lam_e


@njit(cache=True, error_model="numpy", _nrt=False)
def _first_estimate(r, sigma, theta, lam_in, k_tip, kind, params):
    """The first estimate of :func:`_initial_inflow` and :func:`_initial_inflow_tangent`: Eq. 15 with the section's linear lift
    (:func:`_linear_lift`) at F = 1, and F there (Eqs. 9-10). Returns (lam, F, dF/dlam) (F at least
    0.05, dF/dlam 0 where it is held there)."""
    cla, alpha_0 = _linear_lift(kind, params)
    lam = _eq15_linear(r, sigma, theta - alpha_0, lam_in, cla, 1.0)
    F, dF_dphi = loss_factor(k_tip, lam / r, LOSS_PRANDTL)
    if F < 0.05:
        return lam, 0.05, 0.0
    return lam, F, dF_dphi / r


@njit(cache=True, error_model="numpy", _nrt=False)
def _initial_inflow_tangent(r, sigma, theta, lam_in, k_tip, kind, params, lam, F, dF, cl_g, dcl_g):
    """:func:`_initial_inflow` for a tabulated (nonlinear) lift curve in the small-angle form: after
    the first estimate (``lam``, ``F``, ``dF`` = dF/dlam of :func:`_first_estimate`), the lift is
    replaced by its tangent at that estimate's angle of attack (``cl_g``, ``dcl_g``: the section
    there, which the caller evaluates as the iteration does (W = Omega r); the secant through the
    zero-lift angle near stall), so Eq. 15 solves the lift-linearised annulus exactly, and the loss
    factor's change with the inflow is taken by the Newton step of :func:`_eq15_newton`. Returns lam."""
    cla, alpha_0 = _linear_lift(kind, params)
    th0 = theta - alpha_0
    alpha0 = theta - th0
    a_g = theta - lam / r
    if dcl_g > 0.2 * cla and dcl_g < 2.0 * cla:
        cla = dcl_g
        th0 = theta - (a_g - cl_g / dcl_g)
    elif abs(a_g - alpha0) > 1e-3:
        sec = cl_g / (a_g - alpha0)
        if sec > 0.2 * cla and sec < 2.0 * cla:
            cla = sec
    return _eq15_newton(r, sigma, th0, lam_in, cla, lam, F, dF)


@njit(cache=True, error_model="numpy", _nrt=False, fastmath=VALUE_SAFE_FASTMATH)
def _solve_small_angle(
    r, sigma, theta, lam_in, chord, k_tip, k_root, tip_form, root_form,
    kind, params, blob, tip_speed, density, viscosity, sound, lam_guess, tol, max_iter, out, j, derivatives,
    has_bracket, brk,
):
    """The paper's small-angle form (Eqs. 12-19): safeguarded Newton on lam, to ``tol`` relative
    to 1% of the annulus' thrust gradient at cl = 1. The momentum domain is lam >= lam_in/2 (for
    lam_in > 0). ``derivatives`` False leaves the implicit-differentiation rows unwritten (a batch
    of fixed-collective solves reads only the totals). W = Omega r: the station's Reynolds and Mach
    numbers do not change while lambda iterates, so a table's (Re, M) brackets ``(has_bracket,
    brk)`` come from the caller (:func:`station_bracket`, once per station and air)."""
    scale = max(0.5 * sigma * r * r * 0.01, 1e-14)
    lam_min = 0.5 * lam_in if lam_in > 0.0 else -1e300
    blend = NO_BLEND
    if lam_guess > NO_GUESS * 0.5 and lam_guess >= lam_min:
        lam = lam_guess
    elif kind != 0:
        lam1, F1, dF1 = _first_estimate(r, sigma, theta, lam_in, k_tip, kind, params)
        # the section at the first estimate, as the iteration evaluates it (W = Omega r, phi = lam/r
        # held within pi/2; its blend carries on), for the tangent start
        phi1 = min(max(lam1 / r, -HALF_PI), HALF_PI)
        cl1, _cd1, dcl1, _dcd1, blend = section_eval_blended(
            kind, params, blob, theta - phi1, density * r * tip_speed * chord / viscosity, r * tip_speed / sound,
            has_bracket, brk, blend)
        lam = _initial_inflow_tangent(r, sigma, theta, lam_in, k_tip, kind, params, lam1, F1, dF1, cl1, dcl1)
        if lam < lam_min:
            lam = lam_min
    else:
        lam = _initial_inflow(r, sigma, theta, lam_in, k_tip, kind, params)
        if lam < lam_min:
            lam = lam_min
    lo = lam_min
    hi = 1e300
    state = STATE_NORMAL
    converged = False
    it = 0
    # once a Newton step is tiny (|R| <= 1e-2 sqrt(tol) scale, so the step's own error ~ R^2 is far
    # below tol), take it without another section evaluation: the state moves by its first-order
    # Taylor update (exact to O(step^2); see _taylor_step)
    taylor_tol = 1e-2 * math.sqrt(tol) * scale
    prev_lam = NO_GUESS  # the previous evaluation (for the curvature of the last step)
    prev_dR = 0.0
    while True:
        # the one evaluation site (station_residual inlined once: compile time); the blend of the
        # table interval carries on from evaluation to evaluation
        res = _station_residual_inlined(lam, r, sigma, theta, lam_in, chord, k_tip, k_root, FORM_SMALL_ANGLE,
                                        tip_form, root_form, kind, params, blob, tip_speed, density, viscosity, sound,
                                        has_bracket, brk, blend)
        blend = res[16]
        if it == max_iter:
            break  # (the evaluation after the last step)
        it += 1
        R = res[0]
        dR = res[1]
        if abs(R) <= tol * scale:
            converged = True
            break
        if dR < 0.0:
            step = -R / dR
            if _newton_step_negligible(R, dR, step, lam, prev_lam, prev_dR, prev_lam > NO_GUESS * 0.5, taylor_tol,
                                       0.1 * tol * scale) and lam + step >= lam_min:
                res = _taylor_step(res, step, lam, r, sigma, lam_in)
                lam = lam + step
                converged = True
                break
        prev_lam = lam
        prev_dR = dR
        if R > 0.0:
            lo = lam
        else:
            hi = lam
            if lam <= lam_min:
                # no momentum root above lam_in/2: turbulent wake / brake state
                state = STATE_BRAKE
                break
        lam_new = lam - R / dR if dR < 0.0 else lam
        if not (dR < 0.0 and lam_new > lo and lam_new < hi):
            if hi < 1e299 and lo > -1e299:
                lam_new = 0.5 * (lo + hi)
            elif hi < 1e299:
                lam_new = hi - max(0.02, 2.0 * abs(hi))
            else:
                lam_new = lam + max(0.02, 2.0 * abs(lam))
            if lam_new < lam_min:
                lam_new = lam_min
        if abs(lam_new - lam) <= 4e-16 * max(1e-3, abs(lam)):
            lam = lam_new
            converged = True
            break
        lam = lam_new
    if state == STATE_NORMAL:
        if not converged:
            state = STATE_NOT_CONVERGED
        elif lam < lam_in:
            state = STATE_WINDMILL if lam_in > 0.0 else STATE_REVERSE
    (R, dR, dbe_dalpha, be, F, dF, phi, alpha, cl, cd, dcl, dcd, W2, Re, M, dphi, _blend) = res
    out[O_LAM, j] = lam
    out[O_PHI, j] = phi
    out[O_ALPHA, j] = alpha
    out[O_CL, j] = cl
    out[O_CD, j] = cd
    out[O_F, j] = F
    out[O_SWIRL, j] = 0.0
    out[O_RE, j] = Re
    out[O_MACH, j] = M
    out[O_DCT, j] = be
    # dCQ/dr = (sigma/2) r^2 (cl phi + cd) r = lam dCT/dr + (sigma/2) cd r^3 (Eqs. 16-17)
    dcp0 = 0.5 * sigma * cd * r * r * r
    out[O_DCQ, j] = lam * be + dcp0
    out[O_DCP0, j] = dcp0
    if derivatives:
        # implicit differentiation of R(lam, theta, lam_in) = 0; dR/dlam_in = +4 F |lam| r
        if dR != 0.0 and state != STATE_BRAKE:
            dlam_dth = -dbe_dalpha / dR
            dlam_dlamin = -(4.0 * F * abs(lam) * r) / dR
        else:
            dlam_dth = 0.0
            dlam_dlamin = 0.5 if state == STATE_BRAKE else 0.0
        dbe_dlam = -dbe_dalpha * dphi
        dcq_dlam = be + lam * dbe_dlam - 0.5 * sigma * dcd * r * r * r * dphi
        dcq_dth = lam * dbe_dalpha + 0.5 * sigma * dcd * r * r * r
        out[O_DLAM_DTHETA, j] = dlam_dth
        out[O_DLAM_DLAMIN, j] = dlam_dlamin
        out[O_DLAM_DVT, j] = 0.0
        out[O_DCT_DTHETA, j] = dbe_dalpha + dbe_dlam * dlam_dth
        out[O_DCT_DLAMIN, j] = dbe_dlam * dlam_dlamin
        out[O_DCT_DVT, j] = 0.0
        out[O_DCQ_DTHETA, j] = dcq_dth + dcq_dlam * dlam_dth
        out[O_DCQ_DLAMIN, j] = dcq_dlam * dlam_dlamin
        out[O_DCQ_DVT, j] = 0.0
        out[O_DUT_DTHETA, j] = 0.0
        out[O_DUT_DLAMIN, j] = 0.0
        out[O_DUT_DVT, j] = 0.0
    out[O_STATE, j] = state
    out[O_ITER, j] = it
    out[O_RESIDUAL, j] = R
    out[O_VT_IN, j] = 0.0
    out[O_PITCH, j] = theta
    out[O_LAM_IN, j] = lam_in


@njit(cache=True, error_model="numpy", _nrt=False, inline="always")
def _buhl(k_wt, F):
    """Axial induction a of Buhl's (2005) empirical thrust in the turbulent-wake state, from
    4 F k_wt (1 - a)^2 = 8/9 + (4F - 40/9) a + (50/9 - 4F) a^2 (the blade-element thrust written
    with the wind-turbine k_wt = G - 1 set equal to Buhl's curve), the root below 1; returns
    (a, da/dk_wt, da/dF) by implicit differentiation of the quadratic Q(a) = 0. Helper of
    :func:`phi_state` (``high_thrust=HT_BUHL``; not a paper equation: Buhl, NREL/TP-500-36834).
    """
    x = 2.0 * F * k_wt
    g1 = x + F - 10.0 / 9.0
    g2 = max(x - F * (4.0 / 3.0 - F), 0.0)
    g3 = x + 2.0 * F - 25.0 / 9.0
    if abs(g3) < 1e-6:
        a = 1.0 - 1.0 / (2.0 * math.sqrt(max(g2, 1e-300)))
    else:
        a = (g1 - math.sqrt(g2)) / g3
    A = 4.0 * F * k_wt - 50.0 / 9.0 + 4.0 * F
    B = -8.0 * F * k_wt - 4.0 * F + 40.0 / 9.0
    dQa = 2.0 * A * a + B
    om = 1.0 - a
    dQk = 4.0 * F * om * om
    dQF = 4.0 * k_wt * om * om - 4.0 * a * om
    if dQa == 0.0:
        return a, 0.0, 0.0
    return a, -dQk / dQa, -dQF / dQa


@njit(cache=True, error_model="numpy", _nrt=False)
def phi_state(phi, r, sigma, theta, vx, vy, chord, k_tip, k_root, tip_form, root_form, swirl, high_thrust,
              kind, params, blob, tip_speed, density, viscosity, sound, kp_re, cl_lnw, cd_lnw):
    """Everything of the general form at inflow angle ``phi`` (Eqs. 9-12 resolved through phi, Ning 2014).

    Serves ``_solve_general`` (module docstring). The section is taken at the Reynolds and Mach
    numbers of the relative speed W = vy / ((1 + kp_re) cos phi), exact in phi; only the swirl factor
    ``kp_re`` in it comes from the previous evaluation (the iteration converges it; without swirl it
    is 0 and W exact).

    Parameters
    ----------
    phi : float
        Inflow angle [rad].
    r : float
        Radial station r/R [-].
    sigma : float
        Local solidity [-].
    theta : float
        Blade pitch [rad].
    vx, vy : float
        Arriving axial velocity lam_in and tangential velocity r + vt_in, Omega R units [-].
    chord : float
        Chord [m].
    k_tip, k_root : float
        (Nb/2)(1 - r)/r of the tip loss (>= 1e299: none) and (Nb/2)(r - r_0)/r_0 of the root loss
        (<= 0: none) of Eq. 10 [-].
    tip_form, root_form : int
        LOSS_NONE, LOSS_PRANDTL, LOSS_PRANDTL_SINE or LOSS_PRANDTL_TAN (:func:`loss_factor`).
    swirl : bool
        Include the tangential balance (k'); without it k' = 0.
    high_thrust : int
        HT_NONE or HT_BUHL (Buhl's empirical thrust above axial induction 0.4).
    kind, params, blob
        The station's packed section (``coaxrotor.airfoils.base``).
    tip_speed : float
        Omega R [m/s].
    density : float
        Air density [kg/m^3].
    viscosity : float
        Dynamic viscosity [Pa s].
    sound : float
        Speed of sound [m/s].
    kp_re : float
        k' of the previous evaluation, used only for W in the Reynolds and Mach numbers.
    cl_lnw, cd_lnw : float
        d(cl, cd)/d ln W of the section (its Reynolds and Mach dependence), so that dR/dphi
        includes W(phi).

    Returns
    -------
    tuple
        (R, dR/dphi, dR/dtheta, G, dG/dphi, dG/dtheta, k', dk'/dphi, dk'/dtheta, F, cl, cd, cn, ct,
        cn_phi, cn_theta, ct_phi, ct_theta, Re, M, k', region, dF/dphi, dR/dkp_re, dk'/dkp_re);
        region 0 momentum, 1 Buhl; the last two the sensitivities to the lagged ``kp_re`` (0 for a
        section independent of its relative speed).
    """
    s = math.sin(phi)
    c = math.cos(phi)
    alpha = theta - phi
    W_re = abs(vy / ((1.0 + kp_re) * max(c, 1e-12)))
    Re = density * W_re * tip_speed * chord / viscosity
    M = W_re * tip_speed / sound
    cl, cd, dcl, dcd = section_eval(kind, params, blob, alpha, Re, M)
    F, dF = _losses(k_tip, k_root, phi, tip_form, root_form)
    if F < 1e-12:
        F = 1e-12
        dF = 0.0
    sp = 0.5 * sigma / r
    cn = cl * c - cd * s
    ct = cl * s + cd * c
    cn_t = dcl * c - dcd * s
    ct_t = dcl * s + dcd * c
    # d/dphi at fixed theta: alpha = theta - phi, the resolution angle, and W (d ln W/dphi = tan phi)
    tph = s / max(c, 1e-12)
    cn_p = -cn_t - cl * s - cd * c + (cl_lnw * c - cd_lnw * s) * tph
    ct_p = -ct_t + cl * c - cd * s + (cl_lnw * s + cd_lnw * c) * tph
    s2 = s * s
    Fs2 = F * s2
    k = 0.25 * sp * cn / Fs2
    k_p = 0.25 * sp * (cn_p / Fs2 - cn * (dF * s2 + 2.0 * F * s * c) / (Fs2 * Fs2))
    k_t = 0.25 * sp * cn_t / Fs2
    sg = 1.0 if s >= 0.0 else -1.0
    # the lagged k' enters through W = vy / ((1 + kp_re) cos phi) in the Reynolds and Mach numbers
    lnw_k = -1.0 / (1.0 + kp_re)
    cn_k = (cl_lnw * c - cd_lnw * s) * lnw_k
    ct_k = (cl_lnw * s + cd_lnw * c) * lnw_k
    k_k = 0.25 * sp * cn_k / Fs2
    kp_k = 0.0
    if swirl:
        den = 4.0 * F * abs(s) * c
        den_p = 4.0 * (dF * abs(s) * c + F * sg * (c * c - s2))
        kp = sp * ct / den
        kp_p = sp * (ct_p * den - ct * den_p) / (den * den)
        kp_t = sp * ct_t / den
        kp_k = sp * ct_k / den
    else:
        kp = 0.0
        kp_p = 0.0
        kp_t = 0.0
    G = 1.0 - sg * k
    G_p = -sg * k_p
    G_t = -sg * k_t
    G_k = -sg * k_k
    region = 0
    if high_thrust == HT_BUHL and sg * vx > 0.0 and G > 5.0 / 3.0:
        # the annulus slows the arriving flow by more than 40%: Buhl's empirical thrust
        kw = G - 1.0
        a, a_k, a_F = _buhl(kw, F)
        G = 1.0 / (1.0 - a)
        GG = G * G
        G_p = GG * (a_k * G_p + a_F * dF)
        G_t = GG * a_k * G_t
        G_k = GG * a_k * G_k
        region = 1
    q = vx / vy
    R = s * G - q * c * (1.0 + kp)
    R_p = c * G + s * G_p - q * (-s * (1.0 + kp) + c * kp_p)
    R_t = s * G_t - q * c * kp_t
    R_k = s * G_k - q * c * kp_k
    return (R, R_p, R_t, G, G_p, G_t, kp, kp_p, kp_t, F, cl, cd, cn, ct, cn_p, cn_t, ct_p, ct_t, Re, M,
            kp, region, dF, R_k, kp_k)


@njit(cache=True, error_model="numpy", _nrt=False, inline="always")
def _phi_state_step(st, step, phi, cl_lnw, cd_lnw):
    """The state of :func:`phi_state` at ``phi`` moved to phi + step to first order (the values
    linear in the step, their derivatives kept): exact to O(step^2), which the caller makes
    negligible. Helper of ``_solve_general`` (its last Newton step, as :func:`_taylor_step` is of
    the small-angle form; Eqs. 9-12 through phi)."""
    (R, R_p, R_t, G, G_p, G_t, kp, kp_p, kp_t, F, cl, cd, cn, ct, cn_p, cn_t, ct_p, ct_t, Re, M, _kp, region,
     F_p, R_k, kp_k) = st
    s = math.sin(phi)
    c = math.cos(phi)
    # the section's alpha derivatives from those of the resolved coefficients (a rotation by phi)
    dcl = cn_t * c + ct_t * s
    dcd = ct_t * c - cn_t * s
    tph = s / max(c, 1e-12)
    cl_p = -dcl + cl_lnw * tph
    cd_p = -dcd + cd_lnw * tph
    kp1 = kp + kp_p * step
    return (R + R_p * step, R_p, R_t, G + G_p * step, G_p, G_t, kp1, kp_p, kp_t, F + F_p * step, cl + cl_p * step,
            cd + cd_p * step, cn + cn_p * step, ct + ct_p * step, cn_p, cn_t, ct_p, ct_t, Re, M, kp1, region, F_p,
            R_k, kp_k)


PHI_EDGE = 1e-7
# evaluations of a station in which the general form's step also solves for the lagged swirl factor;
# after that the plain lag (a safety limit: the NACA 658 propeller's stations converge in 5-6)
COUPLED_LAG_ITERATIONS = 8

# phi_state inlined at the one evaluation site of :func:`_solve_general` (as
# _station_residual_inlined for the small-angle form; the scan for a bracket calls phi_state)
_phi_state_inlined = njit(cache=False, error_model="numpy", _nrt=False, inline="always")(
    getattr(phi_state, "py_func", phi_state))


@njit(cache=True, error_model="numpy", _nrt=False)
def _solve_general(
    r, sigma, theta, lam_in, vt_in, chord, k_tip, k_root, tip_form, root_form, swirl, high_thrust,
    kind, params, blob, tip_speed, density, viscosity, sound, lam_guess, tol, max_iter, out, j, derivatives,
):
    """The general form in phi (module docstring; Eqs. 9-12 resolved through phi): safeguarded
    Newton inside a sign-change bracket on :func:`phi_state`. Helper of :func:`solve_station`,
    which passes its arguments (``k_tip``, ``k_root`` as there) and the column ``j`` of ``out``.
    """
    vx = lam_in
    vy = r + vt_in
    if not (vy > 0.0):
        vy = 1e-9
    # -- initial guess: a previous solution, or Eq. 15 with the section's linear lift
    if lam_guess > NO_GUESS * 0.5:
        lam0 = lam_guess
    else:
        lam0 = _initial_inflow(r, sigma, theta, lam_in, k_tip, kind, params)
    phi = math.atan2(lam0, vy)
    kp_lag = 0.0  # the swirl factor k' in the section's relative speed (lagged by one evaluation)
    # the section's sensitivity to its relative speed (Reynolds and Mach numbers), once per station
    cl_lnw = 0.0
    cd_lnw = 0.0
    if not section_speed_independent(kind, params):
        c0 = math.cos(phi)
        W0 = vy / max(c0, 1e-6)
        re0 = density * W0 * tip_speed * chord / viscosity
        m0 = W0 * tip_speed / sound
        cl1, cd1, _d1, _d2 = section_eval(kind, params, blob, theta - phi, re0, m0)
        cl2, cd2, _d1, _d2 = section_eval(kind, params, blob, theta - phi, re0 * 1.0001, m0 * 1.0001)
        cl_lnw = (cl2 - cl1) / math.log(1.0001)
        cd_lnw = (cd2 - cd1) / math.log(1.0001)
    speed_dependent = swirl and (cl_lnw != 0.0 or cd_lnw != 0.0)
    # the bracket assumed from the propeller working state: R(0+) < 0 < R(pi/2) (Ning 2014);
    # verified below when the iteration runs into its ends
    if phi > 0.0 or vx > 0.0:
        lo = PHI_EDGE
        hi = HALF_PI - PHI_EDGE
    else:
        lo = -HALF_PI + PHI_EDGE
        hi = -PHI_EDGE
    phi = min(max(phi, lo + 1e-6), hi - 1e-6)
    lo_known = False
    hi_known = False
    converged = False
    scanned = False
    taylor_tol = 1e-2 * math.sqrt(tol)
    prev_phi = 1e300  # the previous evaluation (for the curvature of the last step)
    prev_dR = 0.0
    prev_region = -1
    it = 0
    while True:
        # the one evaluation site (phi_state inlined once: compile time)
        st = _phi_state_inlined(phi, r, sigma, theta, vx, vy, chord, k_tip, k_root, tip_form, root_form, swirl,
                                high_thrust, kind, params, blob, tip_speed, density, viscosity, sound, kp_lag, cl_lnw,
                                cd_lnw)
        if it == max_iter:
            break  # (the evaluation after the last step)
        it += 1
        R = st[0]
        dR = st[1]
        kp_next = st[20]
        kp_settled = (not speed_dependent) or abs(kp_next - kp_lag) <= 1e-12 * (1.0 + abs(kp_lag))
        sph = abs(math.sin(phi))
        scale = sph * (1.0 + abs(1.0 - st[3])) + abs(vx / vy) * math.cos(phi) * (1.0 + abs(st[6]))
        if abs(R) <= tol * scale and kp_settled and dR > 0.0:
            converged = True
            break
        # the last Newton step without another evaluation (:func:`_newton_step_negligible`); the
        # curvature rule not for a section that depends on its relative speed, whose R' (with
        # d(cl, cd)/d ln W probed once at the start) is not exact
        if kp_settled and dR > 0.0:
            step = -R / dR
            have_prev = cl_lnw == 0.0 and cd_lnw == 0.0 and prev_phi < 1e299 and st[21] == prev_region
            if _newton_step_negligible(R, dR, step, phi, prev_phi, prev_dR, have_prev, taylor_tol * scale,
                                       0.1 * tol * scale) and phi + step >= lo and phi + step <= hi:
                st = _phi_state_step(st, step, phi, cl_lnw, cd_lnw)
                phi = phi + step
                converged = True
                break
        prev_phi = phi
        prev_dR = dR
        prev_region = st[21]
        # the bracket is updated only from evaluations whose lagged swirl factor (in the section's
        # relative speed) has settled, so that it brackets the root of the converged function
        # The physical root is where R rises through zero: keep lo < hi with R(lo) < 0 < R(hi).
        # A negative point right of a positive one means a falling crossing lies between them and
        # the rising root further right; a positive point left of a negative one is ignored.
        if (not speed_dependent) or abs(kp_next - kp_lag) <= 1e-9 * (1.0 + abs(kp_lag)):
            if R < 0.0:
                if hi_known and phi >= hi:
                    hi = HALF_PI - PHI_EDGE if phi > 0.0 else -PHI_EDGE
                    hi_known = False
                lo = phi
                lo_known = True
            elif R > 0.0 and not (lo_known and phi <= lo):
                hi = phi
                hi_known = True
        # with a speed-dependent section the step solves for phi and the lagged k' together: k' =
        # g(phi, kp_re) has its fixed point at kp_re + (g - kp_re) / (1 - dg/dkp_re), and R moves
        # with it (R_k), so that both converge quadratically instead of k' at the lag's linear rate
        R_n = R
        dR_n = dR
        kp_move = kp_next - kp_lag
        kp_slope = 0.0  # d(fixed-point k')/dphi
        if speed_dependent and it <= COUPLED_LAG_ITERATIONS:
            d_fix = 1.0 - st[24]
            if d_fix > 0.5 and d_fix < 2.0:
                kp_move = kp_move / d_fix
                kp_slope = st[7] / d_fix
                R_n = R + st[23] * kp_move
                dR_n = dR + st[23] * kp_slope
        new = phi - R_n / dR_n if dR_n > 0.0 else phi
        newton = True
        # (inclusive: a step of round-off size from a point just made lo or hi stays Newton)
        if not (dR_n > 0.0 and new >= lo and new <= hi):
            # the coupled step left the bracket, which R at the lagged k' set (near the root the
            # two differ in the last digits): the plain step, else bisection
            kp_move = kp_next - kp_lag
            kp_slope = 0.0
            new = phi - R / dR if dR > 0.0 else phi
            if not (dR > 0.0 and new >= lo and new <= hi):
                new = 0.5 * (lo + hi)
                newton = False
        if abs(new - phi) <= 1e-15 * max(1.0, abs(phi)) and kp_settled:
            converged = abs(R) <= 1e-9
            if converged:
                break
        if (hi - lo) < 1e-13 and not (lo_known and hi_known):
            # the iteration ran into an end of the assumed bracket without a sign change there:
            # scan both half-ranges for the crossing where R increases through zero
            if scanned:
                break
            scanned = True
            found = False
            n_scan = 48
            best_lo = 0.0
            best_hi = 0.0
            for half in range(2):
                if found:
                    break
                if half == 0:
                    a0 = PHI_EDGE
                    a1 = HALF_PI - PHI_EDGE
                else:
                    a0 = -HALF_PI + PHI_EDGE
                    a1 = -PHI_EDGE
                prev_p = a0
                prev_r = phi_state(a0, r, sigma, theta, vx, vy, chord, k_tip, k_root, tip_form, root_form, swirl,
                                   high_thrust, kind, params, blob, tip_speed, density, viscosity, sound, kp_lag,
                                   cl_lnw, cd_lnw)[0]
                # the rightmost rising crossing of this half-range
                for m in range(1, n_scan + 1):
                    t = m / n_scan
                    pm = a0 + (a1 - a0) * t * t if half == 0 else a1 - (a1 - a0) * t * t
                    rm = phi_state(pm, r, sigma, theta, vx, vy, chord, k_tip, k_root, tip_form, root_form, swirl,
                                   high_thrust, kind, params, blob, tip_speed, density, viscosity, sound, kp_lag,
                                   cl_lnw, cd_lnw)[0]
                    if half == 0:
                        if prev_r < 0.0 and rm >= 0.0:
                            best_lo = prev_p
                            best_hi = pm
                            found = True
                    else:
                        # walking down from -0: a rising crossing has R >= 0 above, R < 0 below
                        if rm < 0.0 and prev_r >= 0.0 and not found:
                            best_lo = pm
                            best_hi = prev_p
                            found = True
                    prev_p = pm
                    prev_r = rm
            if not found:
                break
            lo = best_lo
            hi = best_hi
            lo_known = True
            hi_known = True
            new = 0.5 * (lo + hi)
            newton = False
        if abs(kp_next) < 1e3:
            # the k' the next evaluation's W uses: the fixed point predicted at the new phi (Newton),
            # else the last evaluation's k'
            kp_lag = kp_lag + kp_move + kp_slope * (new - phi) if newton and speed_dependent else kp_next
        phi = new
    (R, R_p, R_t, G, G_p, G_t, kp, kp_p, kp_t, F, cl, cd, cn, ct, cn_p, cn_t, ct_p, ct_t, Re, M, _kp,
     region, _F_p, _R_k, _kp_k) = st
    s = math.sin(phi)
    c = math.cos(phi)
    opk = 1.0 + kp
    Ut = vy / opk
    lam = Ut * s / c
    W2 = Ut * Ut / (c * c)
    u_t = vy - Ut
    state = STATE_NORMAL
    if not converged or not math.isfinite(lam):
        state = STATE_NOT_CONVERGED
    elif region == 1 or (vx > 0.0 and lam < 0.0):
        state = STATE_BRAKE
    elif lam < vx:
        state = STATE_WINDMILL if vx > 0.0 else STATE_REVERSE
    half_s = 0.5 * sigma
    be = half_s * W2 * cn
    dcq = half_s * W2 * ct * r
    out[O_LAM, j] = lam
    out[O_PHI, j] = phi
    out[O_ALPHA, j] = theta - phi
    out[O_CL, j] = cl
    out[O_CD, j] = cd
    out[O_F, j] = F
    out[O_SWIRL, j] = u_t / r
    out[O_RE, j] = Re
    out[O_MACH, j] = M
    out[O_DCT, j] = be
    out[O_DCQ, j] = dcq
    # profile power: the drag's share of the torque plus its share of the thrust power
    out[O_DCP0, j] = half_s * W2 * cd * (r * c + lam * s)
    if derivatives:
        # implicit differentiation of R(phi; theta, vx, vy) = 0
        if R_p != 0.0 and state != STATE_NOT_CONVERGED:
            R_vx = -c * opk / vy
            R_vy = vx * c * opk / (vy * vy)
            dph_th = -R_t / R_p
            dph_vx = -R_vx / R_p
            dph_vy = -R_vy / R_p
        else:
            dph_th = 0.0
            dph_vx = 0.0
            dph_vy = 0.0
        # partials at fixed phi of Ut = vy/(1 + k'), lam = Ut tan(phi), W^2 = Ut^2/cos^2(phi)
        Ut_p = -vy * kp_p / (opk * opk)
        Ut_t = -vy * kp_t / (opk * opk)
        Ut_vy = 1.0 / opk
        lam_p = Ut_p * s / c + Ut / (c * c)
        lam_t = Ut_t * s / c
        lam_vy = Ut_vy * s / c
        W2_p = 2.0 * Ut * Ut_p / (c * c) + 2.0 * Ut * Ut * s / (c * c * c)
        W2_t = 2.0 * Ut * Ut_t / (c * c)
        W2_vy = 2.0 * Ut * Ut_vy / (c * c)
        ct_b_p = half_s * (W2_p * cn + W2 * cn_p)
        ct_b_t = half_s * (W2_t * cn + W2 * cn_t)
        ct_b_vy = half_s * W2_vy * cn
        cq_b_p = half_s * r * (W2_p * ct + W2 * ct_p)
        cq_b_t = half_s * r * (W2_t * ct + W2 * ct_t)
        cq_b_vy = half_s * r * W2_vy * ct
        out[O_DLAM_DTHETA, j] = lam_t + lam_p * dph_th
        out[O_DLAM_DLAMIN, j] = lam_p * dph_vx
        out[O_DLAM_DVT, j] = lam_vy + lam_p * dph_vy
        out[O_DCT_DTHETA, j] = ct_b_t + ct_b_p * dph_th
        out[O_DCT_DLAMIN, j] = ct_b_p * dph_vx
        out[O_DCT_DVT, j] = ct_b_vy + ct_b_p * dph_vy
        out[O_DCQ_DTHETA, j] = cq_b_t + cq_b_p * dph_th
        out[O_DCQ_DLAMIN, j] = cq_b_p * dph_vx
        out[O_DCQ_DVT, j] = cq_b_vy + cq_b_p * dph_vy
        out[O_DUT_DTHETA, j] = -(Ut_t + Ut_p * dph_th)
        out[O_DUT_DLAMIN, j] = -Ut_p * dph_vx
        out[O_DUT_DVT, j] = 1.0 - (Ut_vy + Ut_p * dph_vy)
    out[O_STATE, j] = state
    out[O_ITER, j] = it
    out[O_RESIDUAL, j] = R
    out[O_VT_IN, j] = vt_in
    out[O_PITCH, j] = theta
    out[O_LAM_IN, j] = lam_in


@njit(cache=True, error_model="numpy", _nrt=False)
def _loss_constants(r, n_blades, r_root, tip_loss, root_loss):
    """k = (Nb/2)(1 - r)/r of the tip loss and (Nb/2)(r - r_0)/r_0 of the root loss (Eq. 10) at
    station r; k_tip = 1e300 (F = 1) without a tip loss, k_root = 0 without a root loss. Helper of
    :func:`solve_station` and the rotor loops."""
    k_tip = 0.5 * n_blades * (1.0 - r) / r if tip_loss != LOSS_NONE else 1e300
    k_root = 0.0
    if root_loss != LOSS_NONE and r_root > 0.0:
        k_root = 0.5 * n_blades * (r - r_root) / r_root
    return k_tip, k_root


@njit(cache=True, error_model="numpy", _nrt=False, inline="always")
def station_bracket(r, chord, kind, params, blob, tip_speed, density, viscosity, sound):
    """(has_bracket, bracket) of a station's section at W = Omega r (``airfoils.kernels.section_bracket``
    at the station's Reynolds and Mach numbers): what the small-angle iteration holds fixed. Serves
    :func:`solve_station`, :func:`_stations_small_angle` and :func:`station_brackets`.

    Parameters
    ----------
    r, chord : float
        Station r/R [-] and chord [m].
    kind, params, blob
        The station's packed section.
    tip_speed, density, viscosity, sound : float
        Omega R [m/s], air density [kg/m^3], dynamic viscosity [Pa s], speed of sound [m/s].

    Returns
    -------
    tuple
        (False, NO_BRACKET) for an analytic section, else (True, the table's brackets).
    """
    return section_bracket(kind, params, blob, density * r * tip_speed * chord / viscosity, r * tip_speed / sound)


N_BRACKET = 7  # rows of a station-bracket array (station_brackets)
NO_BRACKETS = np.empty((N_BRACKET, 0))  # no brackets given: the small-angle loop searches its own


@njit(cache=True, error_model="numpy", _nrt=False)
def station_brackets(r, chord, kinds, params, blob, tip_speed, density, viscosity, sound, brackets):
    """The table brackets of every station (:func:`station_bracket`) as rows of ``brackets``
    (N_BRACKET, n), for solves that repeat at one air and tip speed: a trim's passes, a batch's
    points, repeated single solves; used by ``bemt.solver.PreparedRotor.brackets_for`` and the
    batch kernel (``coaxrotor.sweeps``). The small-angle
    loop reads them in place of its own search (:func:`_stations_small_angle`), bit for bit the
    same numbers.

    Parameters
    ----------
    r, chord : numpy.ndarray
        Per station: r/R [-] and chord [m].
    kinds, params, blob
        Per station: the packed section (``coaxrotor.airfoils.base``).
    tip_speed, density, viscosity, sound : float
        Omega R [m/s], air density [kg/m^3], dynamic viscosity [Pa s], speed of sound [m/s].
    brackets : numpy.ndarray
        (N_BRACKET, n), written: Mach, Reynolds and thickness index and weight, and the drag factor.
    """
    for j in range(r.size):
        _, brk = station_bracket(r[j], chord[j], kinds[j], params[j], blob, tip_speed, density, viscosity, sound)
        brackets[0, j] = brk[0]
        brackets[1, j] = brk[1]
        brackets[2, j] = brk[2]
        brackets[3, j] = brk[3]
        brackets[4, j] = brk[4]
        brackets[5, j] = brk[5]
        brackets[6, j] = brk[6]


@njit(cache=True, error_model="numpy", _nrt=False)
def solve_station(
    r, sigma, theta, lam_in, vt_in, chord, n_blades, r_root, tip_loss, root_loss, form, swirl, high_thrust,
    kind, params, blob, tip_speed, density, viscosity, sound, lam_guess, tol, max_iter, out, j,
):
    """Solve one annulus (Eqs. 9-15, or Eqs. 18-19 with the incoming flow) and write its rows.

    Writes the O_* rows of column ``j`` of ``out`` (inflow, angles, section coefficients, loss
    factor, swirl, Reynolds and Mach numbers, dCT/dr and dCQ/dr of Eqs. 16-17, their
    implicit-differentiation derivatives, state, iterations and residual).

    Parameters
    ----------
    r, sigma, chord : float
        Station r/R [-], local solidity [-] and chord [m].
    theta : float
        Blade pitch [rad].
    lam_in, vt_in : float
        Axial and tangential (positive against the blade) velocity arriving at the annulus, in
        Omega R units [-].
    n_blades, r_root : float
        Number of blades and root cutout r_0/R [-] (for the loss factors, Eq. 10).
    tip_loss, root_loss, form, swirl, high_thrust : int
        LOSS_*, FORM_SMALL_ANGLE (the paper's Eqs. 12-19) or FORM_GENERAL, swirl on (1) or off (0),
        HT_NONE or HT_BUHL; swirl and high_thrust act in the general form.
    kind, params, blob :
        The station's packed section (``coaxrotor.airfoils.base``).
    tip_speed, density, viscosity, sound : float
        Omega R [m/s], air density [kg/m^3], dynamic viscosity [Pa s], speed of sound [m/s].
    lam_guess : float
        A previous solution (e.g. inside a trim) or NO_GUESS (then Eq. 15 with the section's
        linear lift).
    tol, max_iter : float, int
        Relative tolerance of the root and iteration limit.
    out : numpy.ndarray
        (N_OUT, n) station rows, written in place; ``j`` its column.
    """
    k_tip, k_root = _loss_constants(r, n_blades, r_root, tip_loss, root_loss)
    if form == FORM_SMALL_ANGLE:
        _, brk = station_bracket(r, chord, kind, params, blob, tip_speed, density, viscosity, sound)
        # (flags as runtime bools, never literals: see 'Runtime flags' at the top of this module)
        _solve_small_angle(r, sigma, theta, lam_in, chord, k_tip, k_root, tip_loss, root_loss, kind, params, blob,
                           tip_speed, density, viscosity, sound, lam_guess, tol, max_iter, out, j, bool(True),
                           kind != 0, brk)
    else:
        _solve_general(r, sigma, theta, lam_in, vt_in, chord, k_tip, k_root, tip_loss, root_loss, swirl != 0,
                       high_thrust, kind, params, blob, tip_speed, density, viscosity, sound, lam_guess, tol,
                       max_iter, out, j, bool(True))


def solve_rotor_stations(
    r, dr, sigma, theta, lam_in, vt_in, chord, n_blades, r_root, tip_loss, root_loss, form, swirl, high_thrust,
    kinds, params, blob, tip_speed, density, viscosity, sound, lam_guess, tol, max_iter, out, brackets=None,
):
    """Solve every annulus of one rotor (stations are independent, Eq. 13).

    Each station as :func:`solve_station` does it. A Python function over one compiled loop per form
    (:func:`_stations_small_angle`, :func:`_stations_general`), so that a run compiles only the
    form it uses.

    Parameters
    ----------
    r, dr, sigma, theta, lam_in, vt_in, chord : numpy.ndarray
        Per station: r/R [-], width [-], solidity [-], pitch [rad], incoming axial and tangential
        velocities [Omega R units] and chord [m].
    n_blades, r_root : float
        Number of blades and root cutout r_0/R [-].
    tip_loss, root_loss, form, swirl, high_thrust : int
        LOSS_*, FORM_SMALL_ANGLE or FORM_GENERAL, swirl on (1) or off (0), HT_NONE or HT_BUHL.
    kinds, params : numpy.ndarray
        Per station: the packed section's kind and parameter row.
    blob : numpy.ndarray
        The section tables (``coaxrotor.airfoils.base``).
    tip_speed, density, viscosity, sound : float
        Omega R [m/s], air density [kg/m^3], dynamic viscosity [Pa s], speed of sound [m/s].
    lam_guess : numpy.ndarray
        Per-station warm starts (NO_GUESS where none).
    tol, max_iter : float, int
        Relative tolerance of the root and iteration limit.
    out : numpy.ndarray
        (N_OUT, n) rows, written in place.
    brackets : numpy.ndarray or None, optional
        The small-angle form's table brackets at this air (:func:`station_brackets`; default None:
        searched per station).
    """
    if form == FORM_SMALL_ANGLE:
        _stations_small_angle(r, sigma, theta, lam_in, chord, n_blades, r_root, tip_loss, root_loss, kinds, params,
                              blob, tip_speed, density, viscosity, sound, lam_guess, tol, max_iter, out, True,
                              NO_BRACKETS if brackets is None else brackets)
    else:
        _stations_general(r, sigma, theta, lam_in, vt_in, chord, n_blades, r_root, tip_loss, root_loss, swirl != 0,
                          high_thrust, kinds, params, blob, tip_speed, density, viscosity, sound, lam_guess, tol,
                          max_iter, out, True)


@njit(cache=True, error_model="numpy", _nrt=False)
def _stations_small_angle(r, sigma, theta, lam_in, chord, n_blades, r_root, tip_loss, root_loss, kinds, params, blob,
                          tip_speed, density, viscosity, sound, lam_guess, tol, max_iter, out, derivatives, brackets):
    """The small-angle form (Eqs. 12-19) at every station; helper of :func:`solve_rotor_stations`
    (``derivatives`` as :func:`_solve_small_angle`; ``brackets`` the tables' brackets at this air,
    :func:`station_brackets`, or an array with no columns: searched here)."""
    # two sweeps: the cold starts of analytic sections first (Eq. 15, :func:`_initial_inflow`), each
    # station's short and independent of the others, so the processor overlaps consecutive ones;
    # then the iterations from them (bit for bit the one-sweep result; tables keep their own start)
    for j in range(r.size):
        guess = lam_guess[j]
        if kinds[j] == 0 and not (guess > NO_GUESS * 0.5):
            k_tip, k_root = _loss_constants(r[j], n_blades, r_root, tip_loss, root_loss)
            guess = _initial_inflow(r[j], sigma[j], theta[j], lam_in[j], k_tip, kinds[j], params[j])
            if lam_in[j] > 0.0 and guess < 0.5 * lam_in[j]:
                guess = 0.5 * lam_in[j]  # the momentum domain (as _solve_small_angle limits its start)
        out[O_LAM, j] = guess
    given = brackets.shape[1] == r.size
    for j in range(r.size):
        k_tip, k_root = _loss_constants(r[j], n_blades, r_root, tip_loss, root_loss)
        if given:
            has_bracket = kinds[j] != 0
            brk = (int(brackets[0, j]), brackets[1, j], int(brackets[2, j]), brackets[3, j], int(brackets[4, j]),
                   brackets[5, j], brackets[6, j])
        else:
            has_bracket, brk = station_bracket(r[j], chord[j], kinds[j], params[j], blob, tip_speed, density,
                                               viscosity, sound)
        _solve_small_angle(r[j], sigma[j], theta[j], lam_in[j], chord[j], k_tip, k_root, tip_loss, root_loss, kinds[j],
                           params[j], blob, tip_speed, density, viscosity, sound, out[O_LAM, j], tol, max_iter, out, j,
                           derivatives, has_bracket, brk)


@njit(cache=True, error_model="numpy", _nrt=False)
def _stations_general(r, sigma, theta, lam_in, vt_in, chord, n_blades, r_root, tip_loss, root_loss, swirl,
                      high_thrust, kinds, params, blob, tip_speed, density, viscosity, sound, lam_guess, tol,
                      max_iter, out, derivatives):
    """The general form in phi (Eqs. 9-12 through phi, with the incoming swirl) at every station;
    helper of :func:`solve_rotor_stations`."""
    # two sweeps, as :func:`_stations_small_angle`: the cold starts (Eq. 15), then the iterations
    for j in range(r.size):
        guess = lam_guess[j]
        if not (guess > NO_GUESS * 0.5):
            k_tip, k_root = _loss_constants(r[j], n_blades, r_root, tip_loss, root_loss)
            guess = _initial_inflow(r[j], sigma[j], theta[j], lam_in[j], k_tip, kinds[j], params[j])
        out[O_LAM, j] = guess
    for j in range(r.size):
        k_tip, k_root = _loss_constants(r[j], n_blades, r_root, tip_loss, root_loss)
        _solve_general(r[j], sigma[j], theta[j], lam_in[j], vt_in[j], chord[j], k_tip, k_root, tip_loss, root_loss,
                       swirl, high_thrust, kinds[j], params[j], blob, tip_speed, density, viscosity, sound,
                       out[O_LAM, j], tol, max_iter, out, j, derivatives)


def solve_isolated_rotor(r, dr, sigma, twist, collective, climb_ratio, vt_zeros, chord, n_blades, r_root, tip_loss,
                         root_loss, form, swirl, high_thrust, kinds, params, blob, tip_speed, density, viscosity, sound,
                         no_guess, tol, max_iter, out, brackets):
    """An isolated rotor at a fixed collective in one compiled call: the pitch theta = collective +
    twist and the free stream lambda_in = lambda_inf written into their rows of ``out`` (``O_PITCH``,
    ``O_LAM_IN``), every annulus solved cold as :func:`solve_rotor_stations` solves it (the same
    station loops), and the totals summed (:func:`summarize_rotor`). Serves
    ``coaxrotor.bemt.solver.solve_rotor`` (one dispatch instead of three, no per-solve arrays). A
    Python function over one compiled function per form (:func:`_isolated_small_angle`,
    :func:`_isolated_general`), so that a run compiles only the form it uses.

    Parameters
    ----------
    r, dr, sigma, twist, chord : numpy.ndarray
        Per station: r/R [-], width [-], solidity [-], twist [rad] and chord [m].
    collective, climb_ratio : float
        Collective theta_0 [rad] and lambda_inf [-].
    vt_zeros, no_guess : numpy.ndarray
        Per station: zeros (no incoming swirl) and NO_GUESS (cold starts).
    n_blades, r_root, tip_loss, root_loss, form, swirl, high_thrust, kinds, params, blob, tip_speed, density, viscosity, sound, tol, max_iter
        As :func:`solve_rotor_stations`.
    out : numpy.ndarray
        (N_OUT, n) rows, written in place.
    brackets : numpy.ndarray
        The tables' brackets at this air (:func:`station_brackets`) or no columns; read by the
        small-angle form only (the general form's speed W changes with phi).

    Returns
    -------
    tuple
        :func:`summarize_rotor` of the solution.
    """
    if form == FORM_SMALL_ANGLE:
        return _isolated_small_angle(r, dr, sigma, twist, collective, climb_ratio, chord, n_blades, r_root, tip_loss,
                                     root_loss, kinds, params, blob, tip_speed, density, viscosity, sound, no_guess,
                                     tol, max_iter, out, brackets)
    return _isolated_general(r, dr, sigma, twist, collective, climb_ratio, vt_zeros, chord, n_blades, r_root, tip_loss,
                             root_loss, swirl != 0, high_thrust, kinds, params, blob, tip_speed, density, viscosity,
                             sound, no_guess, tol, max_iter, out)


@njit(cache=True, error_model="numpy", _nrt=False, inline="always")
def _free_stream_rows(twist, collective, climb_ratio, out):
    """Write the pitch theta = collective + twist and lambda_in = lambda_inf into the rows
    ``O_PITCH`` and ``O_LAM_IN`` of ``out``; helper of :func:`_isolated_small_angle` and
    :func:`_isolated_general`."""
    for j in range(twist.size):
        out[O_PITCH, j] = collective + twist[j]
        out[O_LAM_IN, j] = climb_ratio


@njit(cache=True, error_model="numpy", _nrt=False)
def _isolated_small_angle(r, dr, sigma, twist, collective, climb_ratio, chord, n_blades, r_root, tip_loss, root_loss,
                          kinds, params, blob, tip_speed, density, viscosity, sound, no_guess, tol, max_iter, out,
                          brackets):
    """:func:`solve_isolated_rotor` in the small-angle form (:func:`_stations_small_angle`); helper of
    :func:`solve_isolated_rotor`."""
    _free_stream_rows(twist, collective, climb_ratio, out)
    _stations_small_angle(r, sigma, out[O_PITCH], out[O_LAM_IN], chord, n_blades, r_root, tip_loss, root_loss, kinds,
                          params, blob, tip_speed, density, viscosity, sound, no_guess, tol, max_iter, out,
                          bool(True), brackets)
    return summarize_rotor(out, dr)


@njit(cache=True, error_model="numpy", _nrt=False)
def _isolated_general(r, dr, sigma, twist, collective, climb_ratio, vt_zeros, chord, n_blades, r_root, tip_loss,
                      root_loss, swirl, high_thrust, kinds, params, blob, tip_speed, density, viscosity, sound,
                      no_guess, tol, max_iter, out):
    """:func:`solve_isolated_rotor` in the general form (:func:`_stations_general`); helper of
    :func:`solve_isolated_rotor`."""
    _free_stream_rows(twist, collective, climb_ratio, out)
    _stations_general(r, sigma, out[O_PITCH], out[O_LAM_IN], vt_zeros, chord, n_blades, r_root, tip_loss, root_loss,
                      swirl, high_thrust, kinds, params, blob, tip_speed, density, viscosity, sound, no_guess, tol,
                      max_iter, out, bool(True))
    return summarize_rotor(out, dr)


@njit(cache=True, error_model="numpy", _nrt=False)
def station_ranges(reynolds, mach):
    """(min Re, max Re, min M, max M) of the stations, for the table range check.

    Used by ``coaxrotor.bemt.solver`` after a solve by :func:`solve_rotor_stations`.

    Parameters
    ----------
    reynolds, mach : numpy.ndarray
        Per-station Reynolds and Mach numbers [-] (at least one station).

    Returns
    -------
    tuple of float
        (min Re, max Re, min M, max M).
    """
    re_lo = re_hi = reynolds[0]
    m_lo = m_hi = mach[0]
    for j in range(1, reynolds.size):
        re_lo = min(re_lo, reynolds[j])
        re_hi = max(re_hi, reynolds[j])
        m_lo = min(m_lo, mach[j])
        m_hi = max(m_hi, mach[j])
    return re_lo, re_hi, m_lo, m_hi


@njit(cache=True, error_model="numpy")
def summarize_rotor(out, dr):
    """Totals of one rotor from its station rows (midpoint rule on Eqs. 16-17) and station counts.

    Parameters
    ----------
    out : numpy.ndarray
        (N_OUT, n) station rows of :func:`solve_rotor_stations`.
    dr : numpy.ndarray
        Annulus widths [-].

    Returns
    -------
    tuple
        (CT, CQ, CP_profile [-], max iterations, max |residual|, number of stations in the
        windmill, brake, not-converged and reverse states).
    """
    ct = 0.0
    cq = 0.0
    cp0 = 0.0
    it = 0.0
    res = 0.0
    n_windmill = 0  # (counters, not an array: the batch calls this for every point, without allocation)
    n_brake = 0
    n_not_converged = 0
    n_reverse = 0
    for j in range(dr.size):
        ct += out[O_DCT, j] * dr[j]
        cq += out[O_DCQ, j] * dr[j]
        cp0 += out[O_DCP0, j] * dr[j]
        it = max(it, out[O_ITER, j])
        res = max(res, abs(out[O_RESIDUAL, j]))
        state = out[O_STATE, j]
        if state == STATE_WINDMILL:
            n_windmill += 1
        elif state == STATE_BRAKE:
            n_brake += 1
        elif state == STATE_NOT_CONVERGED:
            n_not_converged += 1
        elif state == STATE_REVERSE:
            n_reverse += 1
    return ct, cq, cp0, int(it), res, n_windmill, n_brake, n_not_converged, n_reverse


# lower-rotor slipstream models (BEMTSettings.lower_inflow)
SLIP_STREAMTUBE = 0
SLIP_SAME_RADIUS = 1
SLIP_DISK_AVERAGE = 2
SLIP_DEVELOPED = 3


@njit(cache=True, error_model="numpy", _nrt=False)
def development_factor(z):
    """Development of an actuator disk's induced velocity behind it.

    kappa(z) = 1 + z / sqrt(z^2 + 1): the induced axial velocity a distance z behind a uniformly
    loaded actuator disk, on its axis, over its value at the disk (1 at the disk, 2 far
    downstream; the limit A/A_c = 2 of Eq. 18).

    Parameters
    ----------
    z : float
        Distance behind the disk over the radius [-] (negative values count as 0).

    Returns
    -------
    float
        kappa [-].
    """
    z = max(z, 0.0)
    return 1.0 + z / math.sqrt(z * z + 1.0)


@njit(cache=True, error_model="numpy", _nrt=False, inline="always")
def _search_left(a, x):
    """``numpy.searchsorted(a, x)`` (side "left") on the sorted array ``a`` by bisection; helper of
    :func:`_interp_upper` and :func:`lower_incoming_into` (numba's generic searchsorted compiles
    for seconds)."""
    lo = 0
    hi = a.size
    while lo < hi:
        mid = (lo + hi) // 2
        if a[mid] < x:
            lo = mid + 1
        else:
            hi = mid
    return lo


@njit(cache=True, error_model="numpy", _nrt=False)
def _interp_upper(r_upper, values, ru):
    """Linear interpolation of ``values`` on the upper stations ``r_upper`` at ``ru`` (clamped at the
    ends): (value, k, t); helper of :func:`lower_incoming`.
    """
    nu = r_upper.size
    if nu == 1:
        return values[0], 0, 0.0
    if ru <= r_upper[0]:
        k = 0
        t = 0.0
    elif ru >= r_upper[nu - 1]:
        k = nu - 2
        t = 1.0
    else:
        k = _search_left(r_upper, ru) - 1
        t = (ru - r_upper[k]) / (r_upper[k + 1] - r_upper[k])
    return values[k] * (1.0 - t) + values[k + 1] * t, k, t


@njit(cache=True, error_model="numpy")
def lower_incoming(r_lower, lam_inf, r_upper, lam_i_upper, ut_upper, dr_upper, r_root_upper, wake_contraction,
                   variant, separation, carry_swirl):
    """Axial and tangential velocity arriving at the lower rotor's annuli from the upper slipstream.

    Axial (Eqs. 18-19; docs/theory.md), by ``variant``:

    * 0 'streamtube' (default): lam_inf + lam_iu(r / r_c) / r_c^2 inside r_c (the upper annulus at
      r_u reaches the lower rotor at r_c r_u; the induced flow of each streamtube conserved);
    * 1 'same-radius': lam_inf + lam_iu(r) / r_c^2 inside r_c (Eq. 18 read literally);
    * 2 'disk-average': lam_inf + <lam_iu> / r_c^2 inside r_c, <.> the area average over the upper
      disk;
    * 3 'developed': a mass-conserving developed slipstream: the upper rotor's induced velocity has
      grown to kappa(z) lam_iu at z = separation/R (:func:`development_factor`) and each streamtube
      conserves its mass flux, (lam_inf + lam_iu) d(r_u^2) = (lam_inf + kappa lam_iu) d(r_l^2),
      which maps r_u to r_l and gives the contraction r_c = r_l(1) from the loading (the ideal
      2^-1/2 in hover far downstream; in climb less contraction, and no loss of the free-stream mass
      flux).

    Outside the slipstream the lower rotor sees lam_inf (Eq. 19); inside the upper rotor's root
    cutout the streamtube carries no induced velocity.

    Tangential (``carry_swirl``): the upper annulus leaves with the swirl 2 u_t,u (twice its value
    at the disk, the actuator-disk jump); angular momentum is conserved along the streamtube, so the
    lower annulus at r_l meets vt_in = 2 u_t,u(r_u) r_u / r_l turning against its blades
    (counter-rotation).

    Parameters
    ----------
    r_lower : numpy.ndarray
        Lower-rotor stations r/R [-].
    lam_inf : float
        Free-stream (climb) inflow ratio lambda_inf [-].
    r_upper, dr_upper : numpy.ndarray
        Upper-rotor stations r/R and annulus widths [-].
    lam_i_upper : numpy.ndarray
        Upper rotor's induced inflow per station (its lam minus its incoming axial velocity),
        in the upper rotor's Omega R units [-].
    ut_upper : numpy.ndarray
        Upper rotor's own swirl at the disk u_t per station, Omega R units [-].
    r_root_upper : float
        Upper rotor's root cutout r_0/R [-].
    wake_contraction : float
        Slipstream radius r_c at the lower rotor over R [-] (variants 0-2; variant 3 computes it).
    variant : int
        SLIP_STREAMTUBE, SLIP_SAME_RADIUS, SLIP_DISK_AVERAGE or SLIP_DEVELOPED.
    separation : float
        Rotor separation over R [-] (variant 3).
    carry_swirl : bool
        Carry the upper rotor's swirl to the lower rotor.

    Returns
    -------
    tuple
        (lam_in_lower, vt_in_lower, idx, w, inside, source_radius, r_c): the incoming axial and
        tangential velocities per lower station [-], the interpolation data (index, weight) on the
        upper stations for the chain rule, whether the station is inside the slipstream, the upper
        radius each lower station's streamtube came from (NaN outside) and the contraction used.
        Computed by :func:`lower_incoming_into`.
    """
    n = r_lower.size
    lam_in = np.empty(n)
    vt_in = np.empty(n)
    idx = np.empty(n, dtype=np.int64)
    w = np.empty(n)
    inside = np.empty(n, dtype=np.bool_)
    src = np.empty(n)
    rc = lower_incoming_into(r_lower, lam_inf, r_upper, lam_i_upper, ut_upper, dr_upper, r_root_upper,
                             wake_contraction, variant, separation, carry_swirl, lam_in, vt_in, idx, w, inside, src)
    return lam_in, vt_in, idx, w, inside, src, rc


@njit(cache=True, error_model="numpy")
def lower_incoming_into(r_lower, lam_inf, r_upper, lam_i_upper, ut_upper, dr_upper, r_root_upper, wake_contraction,
                        variant, separation, carry_swirl, lam_in, vt_in, idx, w, inside, src):
    """:func:`lower_incoming` (Eqs. 18-19) written into the caller's arrays (one entry per lower
    station, every entry set). Serves :func:`lower_incoming` and the coaxial passes
    (:func:`coaxial_small_angle`, :func:`coaxial_general`), which take no arrays back to Python.

    Parameters
    ----------
    r_lower, lam_inf, r_upper, lam_i_upper, ut_upper, dr_upper, r_root_upper, wake_contraction, variant, separation, carry_swirl
        As :func:`lower_incoming`.
    lam_in, vt_in, w, src : numpy.ndarray
        Filled: incoming axial and tangential velocity [-], interpolation weight [-], source radius
        on the upper rotor [-] (NaN outside the slipstream).
    idx : numpy.ndarray of int64
        Filled: the upper station below each lower station's streamtube point.
    inside : numpy.ndarray of bool
        Filled: whether the lower station is inside the slipstream.

    Returns
    -------
    float
        The contraction r_c used [-].
    """
    n = r_lower.size
    for j in range(n):
        vt_in[j] = 0.0
        idx[j] = 0
        w[j] = 0.0
        inside[j] = False
        src[j] = np.nan
    nu = r_upper.size
    rc = wake_contraction
    kappa = 1.0
    rl2 = np.empty(nu + 1)
    ru2 = np.empty(nu + 1)
    if variant == SLIP_DEVELOPED:
        kappa = development_factor(separation)
        # edges of the upper annuli and their images at the lower plane (continuity per streamtube)
        ru2[0] = (r_upper[0] - 0.5 * dr_upper[0]) ** 2
        rl2[0] = ru2[0]
        for k in range(nu):
            e1 = r_upper[k] + 0.5 * dr_upper[k]
            ru2[k + 1] = e1 * e1
            num = lam_inf + lam_i_upper[k]
            den = lam_inf + kappa * lam_i_upper[k]
            ratio = num / den if abs(den) > 1e-12 else 1.0 / kappa
            ratio = min(max(ratio, 0.05), 20.0)
            rl2[k + 1] = rl2[k] + ratio * (ru2[k + 1] - ru2[k])
        rc = math.sqrt(rl2[nu])
    rc2 = rc * rc
    avg = 0.0
    if variant == SLIP_DISK_AVERAGE:
        for k in range(nu):
            avg += lam_i_upper[k] * 2.0 * r_upper[k] * dr_upper[k]  # area average over the unit disk
    for j in range(n):
        rl = r_lower[j]
        lam_in[j] = lam_inf
        if rl > rc:
            continue
        if variant == SLIP_DEVELOPED:
            if rl * rl < rl2[0]:
                continue
            # the upper radius of this streamtube: the map r_l^2 -> r_u^2 is piecewise linear
            m = _search_left(rl2, rl * rl) - 1
            m = min(max(m, 0), nu - 1)
            t2 = (rl * rl - rl2[m]) / (rl2[m + 1] - rl2[m]) if rl2[m + 1] > rl2[m] else 0.0
            ru = math.sqrt(ru2[m] + t2 * (ru2[m + 1] - ru2[m]))
        elif variant == SLIP_SAME_RADIUS:
            ru = rl
        else:
            ru = rl / rc
        if ru < r_root_upper:
            continue
        val, k, t = _interp_upper(r_upper, lam_i_upper, ru)
        inside[j] = True
        idx[j] = k
        w[j] = t
        src[j] = ru
        if variant == SLIP_DISK_AVERAGE:
            lam_in[j] = lam_inf + avg / rc2
        elif variant == SLIP_DEVELOPED:
            lam_in[j] = lam_inf + kappa * val
        else:
            lam_in[j] = lam_inf + val / rc2
        if carry_swirl:
            ut, _k, _t = _interp_upper(r_upper, ut_upper, ru)
            vt_in[j] = 2.0 * ut * ru / rl
    return rc


@njit(cache=True, error_model="numpy")
def _slipstream(out_u, r_u, dr_u, root_u, lam_in_u, r_l, climb_ratio, speed_ratio, wake_contraction, variant,
                separation, carry_swirl, lam_in_l, vt_in_l, idx, w, inside, src):
    """The velocities arriving at the lower rotor (:func:`lower_incoming_into`) from the upper
    rotor's station rows ``out_u`` (its induced inflow lam - lam_in,u and its swirl a' r), in the
    lower rotor's own units (divided by ``speed_ratio`` s = Omega_l / Omega_u); returns r_c (Eqs.
    18-19). Helper of :func:`coaxial_small_angle` and :func:`coaxial_general`."""
    nu = r_u.size
    lam_iu = np.empty(nu)
    ut_u = np.empty(nu)
    for k in range(nu):
        lam_iu[k] = out_u[O_LAM, k] - lam_in_u[k]
        ut_u[k] = out_u[O_SWIRL, k] * r_u[k]
    rc = lower_incoming_into(r_l, climb_ratio, r_u, lam_iu, ut_u, dr_u, root_u, wake_contraction, variant, separation,
                             carry_swirl, lam_in_l, vt_in_l, idx, w, inside, src)
    if speed_ratio != 1.0:
        for j in range(r_l.size):
            lam_in_l[j] = lam_in_l[j] / speed_ratio
            vt_in_l[j] = vt_in_l[j] / speed_ratio
    return rc


@njit(cache=True, error_model="numpy")
def predicted_inflow(prev, prev_lam_in, dtheta, lam_in, vt_in, with_swirl):
    """Warm start of a rotor's stations from its previous solution ``prev`` (station rows, or an
    array with no columns for a cold start: every entry NO_GUESS): the first-order prediction
    lam + dlam/dtheta dtheta + dlam/dlam_in (lam_in - lam_in,prev) (+ dlam/dvt (vt_in - vt_in,prev)
    ``with_swirl``) from the implicit-differentiation rows, so that a trim's next evaluation starts
    within O(step^2) of its answer (the previous inflow alone is often a worse start than Eq. 15).
    A prediction below half the incoming inflow (the momentum domain) falls back to the previous
    inflow. Serves :func:`coaxial_small_angle`, :func:`coaxial_general` and the single-rotor trim.

    Parameters
    ----------
    prev : numpy.ndarray
        The previous station rows (N_OUT, n), or shape (N_OUT, 0) for none.
    prev_lam_in : numpy.ndarray
        The axial inflow that arrived at each station then [-].
    dtheta : float
        The change of pitch since [rad].
    lam_in : numpy.ndarray
        The axial inflow arriving now [-].
    vt_in : numpy.ndarray
        The tangential velocity arriving now [-] (read only ``with_swirl``).
    with_swirl : bool
        Include the change of the incoming swirl.

    Returns
    -------
    numpy.ndarray
        The starting inflow ratio per station [-] (NO_GUESS: start cold).
    """
    n = lam_in.size
    guess = np.empty(n)
    if prev.shape[1] != n:
        for j in range(n):
            guess[j] = NO_GUESS
        return guess
    for j in range(n):
        g = prev[O_LAM, j] + prev[O_DLAM_DTHETA, j] * dtheta + prev[O_DLAM_DLAMIN, j] * (lam_in[j] - prev_lam_in[j])
        if with_swirl:
            g += prev[O_DLAM_DVT, j] * (vt_in[j] - prev[O_VT_IN, j])
        if not (g == g) or (lam_in[j] > 0.0 and g < 0.5 * lam_in[j]):
            g = prev[O_LAM, j]
        guess[j] = g
    return guess


@njit(cache=True, error_model="numpy", _nrt=False)
def _pass_totals(rc, out_u, r_u, dr_u, out_l, r_l, dr_l, idx, w, inside, variant, separation, carry_swirl):
    """What a coaxial pass returns: (r_c, upper (CT, CQ, dCT/dtheta, dCQ/dtheta, stations not
    converged), the same for the lower rotor in its own units, d(CT_l, CQ_l)/d(theta_u)):
    :func:`rotor_totals_with_derivatives` of each rotor and :func:`lower_wrt_upper_collective`
    (the trims' Jacobian, Eqs. 16-19 differentiated)."""
    tu = rotor_totals_with_derivatives(out_u, dr_u)
    tl = rotor_totals_with_derivatives(out_l, dr_l)
    dl = lower_wrt_upper_collective(out_u, r_u, dr_u, out_l, r_l, dr_l, idx, w, inside, rc, variant, separation,
                                    carry_swirl)
    return rc, tu, tl, dl


@njit(cache=True, error_model="numpy", _nrt=False)
def _no_pass_totals(rc):
    """What a coaxial pass returns without its derivative rows (``derivatives`` False: a batch
    point, which sums its totals itself): :func:`_pass_totals`'s types, zeros. Helper of
    :func:`coaxial_small_angle` and :func:`coaxial_general`."""
    return rc, (0.0, 0.0, 0.0, 0.0, 0), (0.0, 0.0, 0.0, 0.0, 0), (0.0, 0.0)


@njit(cache=True, error_model="numpy")
def coaxial_small_angle(
    r_u, dr_u, sigma_u, theta_u, lam_in_u, chord_u, nb_u, root_u, kinds_u, params_u, blob_u, tip_speed_u,
    prev_u, prev_lam_in_u, dtheta_u,
    r_l, dr_l, sigma_l, theta_l, chord_l, nb_l, root_l, kinds_l, params_l, blob_l, tip_speed_l,
    prev_l, prev_lam_in_l, dtheta_l,
    tip_loss, root_loss, density, viscosity, sound, climb_ratio, speed_ratio, wake_contraction, variant, separation,
    tol, max_iter, out_u, out_l, lam_in_l, vt_in_l, idx, w, inside, src, derivatives, brackets_u, brackets_l,
):
    """One pass of the paper's coaxial (Eqs. 12-19, small-angle form): the upper rotor's stations
    (:func:`_stations_small_angle`), the slipstream at the lower rotor (Eqs. 18-19,
    :func:`_slipstream`) and the lower rotor's stations in it; every array written in place, and
    :func:`_pass_totals` returned. One compiled call for what a coaxial solve, a trim evaluation
    and a batch point each do (``bemt.solver.coaxial_stations``, ``sweeps``).

    Parameters
    ----------
    r_u, dr_u, sigma_u, theta_u, lam_in_u, chord_u : numpy.ndarray
        The upper rotor per station: r/R, width [-], solidity [-], pitch [rad], incoming axial
        inflow [-] and chord [m].
    nb_u, root_u : float
        Its number of blades and root cutout r_0/R [-].
    kinds_u, params_u, blob_u
        Its packed sections (``coaxrotor.airfoils.base``).
    tip_speed_u : float
        Its tip speed [m/s].
    prev_u, prev_lam_in_u, dtheta_u
        Its warm start (:func:`predicted_inflow`; ``prev_u`` with no columns: cold).
    r_l, dr_l, sigma_l, theta_l, chord_l, nb_l, root_l, kinds_l, params_l, blob_l, tip_speed_l, prev_l, prev_lam_in_l, dtheta_l
        The same for the lower rotor (in its own units).
    tip_loss, root_loss : int
        LOSS_* codes.
    density, viscosity, sound : float
        Air density [kg/m^3], viscosity [Pa s], speed of sound [m/s].
    climb_ratio, speed_ratio : float
        lambda_inf on the upper rotor's tip speed [-] and s = Omega_l / Omega_u [-].
    wake_contraction, variant, separation
        r_c [-], the SLIP_* mapping and the rotor spacing over R [-] (:func:`lower_incoming`).
    tol, max_iter : float, int
        The stations' tolerance and iteration limit.
    out_u, out_l : numpy.ndarray
        (N_OUT, n) station rows, written.
    lam_in_l, vt_in_l, idx, w, inside, src : numpy.ndarray
        The slipstream at the lower rotor, written (:func:`lower_incoming_into`).
    derivatives : bool
        Write the stations' implicit-differentiation rows and return the totals with their
        derivatives (False: a batch point; the rows are left unwritten and zeros returned).
    brackets_u, brackets_l : numpy.ndarray
        Each rotor's table brackets at its air (:func:`station_brackets`), or no columns.

    Returns
    -------
    tuple
        :func:`_pass_totals`: r_c, both rotors' totals with their collective derivatives and
        d(CT_l, CQ_l)/d(theta_u).
    """
    no_swirl = bool(False)  # (a runtime bool: the helpers compiled once for both forms, 'Runtime flags')
    guess_u = predicted_inflow(prev_u, prev_lam_in_u, dtheta_u, lam_in_u, lam_in_u, no_swirl)
    _stations_small_angle(r_u, sigma_u, theta_u, lam_in_u, chord_u, nb_u, root_u, tip_loss, root_loss, kinds_u,
                          params_u, blob_u, tip_speed_u, density, viscosity, sound, guess_u, tol, max_iter, out_u,
                          derivatives, brackets_u)
    rc = _slipstream(out_u, r_u, dr_u, root_u, lam_in_u, r_l, climb_ratio, speed_ratio, wake_contraction, variant,
                     separation, no_swirl, lam_in_l, vt_in_l, idx, w, inside, src)
    guess_l = predicted_inflow(prev_l, prev_lam_in_l, dtheta_l, lam_in_l, vt_in_l, no_swirl)
    _stations_small_angle(r_l, sigma_l, theta_l, lam_in_l, chord_l, nb_l, root_l, tip_loss, root_loss, kinds_l,
                          params_l, blob_l, tip_speed_l, density, viscosity, sound, guess_l, tol, max_iter, out_l,
                          derivatives, brackets_l)
    if not derivatives:
        return _no_pass_totals(rc)
    return _pass_totals(rc, out_u, r_u, dr_u, out_l, r_l, dr_l, idx, w, inside, variant, separation, no_swirl)


@njit(cache=True, error_model="numpy")
def coaxial_general(
    r_u, dr_u, sigma_u, theta_u, lam_in_u, chord_u, nb_u, root_u, kinds_u, params_u, blob_u, tip_speed_u,
    prev_u, prev_lam_in_u, dtheta_u,
    r_l, dr_l, sigma_l, theta_l, chord_l, nb_l, root_l, kinds_l, params_l, blob_l, tip_speed_l,
    prev_l, prev_lam_in_l, dtheta_l,
    tip_loss, root_loss, swirl, high_thrust, carry_swirl, density, viscosity, sound, climb_ratio, speed_ratio,
    wake_contraction, variant, separation, tol, max_iter, vt_in_u, out_u, out_l, lam_in_l, vt_in_l, idx, w, inside,
    src, derivatives,
):
    """:func:`coaxial_small_angle` in the general form in phi (:func:`_stations_general`, Eqs. 9-12
    through phi), the lower rotor meeting the upper rotor's swirl where ``carry_swirl`` is set.

    Parameters
    ----------
    r_u, dr_u, sigma_u, theta_u, lam_in_u, chord_u, nb_u, root_u, kinds_u, params_u, blob_u, tip_speed_u, prev_u, prev_lam_in_u, dtheta_u
        The upper rotor, as :func:`coaxial_small_angle`.
    r_l, dr_l, sigma_l, theta_l, chord_l, nb_l, root_l, kinds_l, params_l, blob_l, tip_speed_l, prev_l, prev_lam_in_l, dtheta_l
        The lower rotor, as :func:`coaxial_small_angle`.
    tip_loss, root_loss, density, viscosity, sound, climb_ratio, speed_ratio, wake_contraction, variant, separation, tol, max_iter
        As :func:`coaxial_small_angle`.
    swirl : bool
        Solve the swirl (the torque balance).
    high_thrust : int
        HT_NONE or HT_BUHL.
    carry_swirl : bool
        The upper rotor's swirl reaches the lower rotor.
    vt_in_u : numpy.ndarray
        Tangential velocity arriving at the upper stations [-] (zeros).
    out_u, out_l, lam_in_l, vt_in_l, idx, w, inside, src : numpy.ndarray
        Written, as :func:`coaxial_small_angle`.
    derivatives : bool
        As :func:`coaxial_small_angle`.

    Returns
    -------
    tuple
        :func:`_pass_totals`.
    """
    guess_u = predicted_inflow(prev_u, prev_lam_in_u, dtheta_u, lam_in_u, vt_in_u, bool(False))
    _stations_general(r_u, sigma_u, theta_u, lam_in_u, vt_in_u, chord_u, nb_u, root_u, tip_loss, root_loss, swirl,
                      high_thrust, kinds_u, params_u, blob_u, tip_speed_u, density, viscosity, sound, guess_u, tol,
                      max_iter, out_u, derivatives)
    rc = _slipstream(out_u, r_u, dr_u, root_u, lam_in_u, r_l, climb_ratio, speed_ratio, wake_contraction, variant,
                     separation, carry_swirl, lam_in_l, vt_in_l, idx, w, inside, src)
    guess_l = predicted_inflow(prev_l, prev_lam_in_l, dtheta_l, lam_in_l, vt_in_l, carry_swirl)
    _stations_general(r_l, sigma_l, theta_l, lam_in_l, vt_in_l, chord_l, nb_l, root_l, tip_loss, root_loss, swirl,
                      high_thrust, kinds_l, params_l, blob_l, tip_speed_l, density, viscosity, sound, guess_l, tol,
                      max_iter, out_l, derivatives)
    if not derivatives:
        return _no_pass_totals(rc)
    return _pass_totals(rc, out_u, r_u, dr_u, out_l, r_l, dr_l, idx, w, inside, variant, separation, carry_swirl)


@njit(cache=True, error_model="numpy", _nrt=False)
def rotor_totals_with_derivatives(out, dr):
    """CT, CQ (Eqs. 16-17) and their derivatives with respect to the collective.

    dX/dtheta = sum_j dX_j/dtheta dr_j from the implicit-differentiation rows (a uniform change of
    pitch).

    Parameters
    ----------
    out : numpy.ndarray
        (N_OUT, n) station rows.
    dr : numpy.ndarray
        Annulus widths [-].

    Returns
    -------
    tuple
        (CT, CQ [-], dCT/dtheta, dCQ/dtheta [1/rad], number of stations not converged).
    """
    ct = 0.0
    cq = 0.0
    dct = 0.0
    dcq = 0.0
    n_nc = 0
    for j in range(dr.size):
        ct += out[O_DCT, j] * dr[j]
        cq += out[O_DCQ, j] * dr[j]
        dct += out[O_DCT_DTHETA, j] * dr[j]
        dcq += out[O_DCQ_DTHETA, j] * dr[j]
        if out[O_STATE, j] == STATE_NOT_CONVERGED:
            n_nc += 1
    return ct, cq, dct, dcq, n_nc


@njit(cache=True, error_model="numpy", _nrt=False)
def lower_wrt_upper_collective(out_u, r_u, dr_u, out_l, r_l, dr_l, idx, w, inside, wake_contraction, variant,
                               separation, carry_swirl):
    """d(CT_l, CQ_l)/d(collective_upper) through the slipstream (Eqs. 18-19).

    The chain rule over :func:`lower_incoming`, axial and swirl parts. For the developed
    slipstream the contraction's own dependence on the loading is left out (its effect on the
    lower rotor's totals is second order).

    Parameters
    ----------
    out_u, r_u, dr_u : numpy.ndarray
        The upper rotor's station rows, stations r/R and widths [-].
    out_l, r_l, dr_l : numpy.ndarray
        The same for the lower rotor.
    idx, w, inside : numpy.ndarray
        The interpolation data of :func:`lower_incoming`.
    wake_contraction : float
        r_c [-]; ``variant`` the SLIP_* model, ``separation`` the rotor spacing over R [-],
        ``carry_swirl`` whether the upper swirl reaches the lower rotor.

    Returns
    -------
    (dCT_l/dtheta_u, dCQ_l/dtheta_u) : tuple of float
        [1/rad].
    """
    rc2 = wake_contraction * wake_contraction
    dmean = 0.0
    if variant == SLIP_DISK_AVERAGE:
        for k in range(r_u.size):
            dmean += out_u[O_DLAM_DTHETA, k] * 2.0 * r_u[k] * dr_u[k]
    kappa = development_factor(separation) if variant == SLIP_DEVELOPED else 1.0
    nu = r_u.size
    dct = 0.0
    dcq = 0.0
    for j in range(dr_l.size):
        if not inside[j]:
            continue
        k = idx[j]
        k1 = min(k + 1, nu - 1)
        dlam_u = out_u[O_DLAM_DTHETA, k] * (1.0 - w[j]) + out_u[O_DLAM_DTHETA, k1] * w[j]
        if variant == SLIP_DISK_AVERAGE:
            dlamin = dmean / rc2
        elif variant == SLIP_DEVELOPED:
            dlamin = kappa * dlam_u
        else:
            dlamin = dlam_u / rc2
        dct += out_l[O_DCT_DLAMIN, j] * dlamin * dr_l[j]
        dcq += out_l[O_DCQ_DLAMIN, j] * dlamin * dr_l[j]
        if carry_swirl:
            dut = out_u[O_DUT_DTHETA, k] * (1.0 - w[j]) + out_u[O_DUT_DTHETA, k1] * w[j]
            if variant == SLIP_SAME_RADIUS:
                ru = r_l[j]
            else:
                ru = r_u[k] * (1.0 - w[j]) + r_u[k1] * w[j]
            dvt = 2.0 * dut * ru / r_l[j]
            dct += out_l[O_DCT_DVT, j] * dvt * dr_l[j]
            dcq += out_l[O_DCQ_DVT, j] * dvt * dr_l[j]
    return dct, dcq
