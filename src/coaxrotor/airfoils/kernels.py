"""Compiled evaluation of packed section models (see ``base.py`` for the layout).

``section_eval(kind, params, blob, alpha, reynolds, mach)`` returns ``(cl, cd, dcl_dalpha,
dcd_dalpha)``; the derivatives are those of the evaluated model (piecewise, zero where cl is
clipped), used by the Newton inflow iterations and by sensitivity analysis.
``section_eval_cm`` returns ``(cl, cd, cm)`` for the Python face.

Angles are radians, folded into [-pi, pi). A Reynolds number <= 0 means "not given": the analytic
model then skips its Reynolds scaling and a table uses its lowest tabulated Reynolds number. The
kernels never warn; the Python face (:meth:`TabulatedSection.check_range`) does.

Models shared by the analytic sections and the extrapolation of tables (each cited where defined):
compressibility of the lift (Prandtl-Glauert, Karman-Tsien), wave drag (Korn + Lock), post-stall
(Viterna-Corrigan with AirfoilPrep-style reverse flow, or a flat plate) and a flat-plate
centre-of-pressure model for the pitching moment.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, types
from numba.extending import overload

from .base import (
    KIND_ANALYTIC,
    P_ALPHA0,
    P_CD_MAX,
    P_CLA,
    P_CLMAX,
    P_CLMIN,
    P_CM0,
    P_COMPRESS,
    P_D0,
    P_D1,
    P_D2,
    P_DRAG_RISE,
    P_KORN_KA,
    P_MACH_CAP,
    P_RE_EXP,
    P_RE_REF,
    P_REV_LIFT,
    P_STALL,
    P_STALL_BLEND,
    P_TAB_MAP_SCALE,
    P_TAB_NALPHA,
    P_TAB_NMACH,
    P_TAB_NMAP,
    P_TAB_NRE,
    P_TAB_NTHICK,
    P_TAB_OFFSET,
    P_TAB_CD_SCALE,
    P_TAB_RE_EXP,
    P_TAB_THICKNESS,
    P_THICKNESS,
)

PI = math.pi
HALF_PI = 0.5 * math.pi
LOCK_DM = 0.10772173450159418  # (0.1/80)**(1/3): M_dd - M_cr for Lock's law (dcd/dM = 0.1 at M_dd)
COMPRESS_NONE = 0
COMPRESS_PG = 1
COMPRESS_KT = 2
STALL_CLIP = 0
STALL_VITERNA = 1
STALL_FLAT_PLATE = 2
KORN_CL_SMOOTH = 0.1  # |cl| ~ cl tanh(cl / 0.1) in Korn's relation
KT_Q_CAP = 0.5  # Karman-Tsien loading term q is limited to KT_Q_CAP * beta (then continued linearly)


@njit(cache=True, _nrt=False, inline="always")
def _wrap_angle(alpha):
    """Angle ``alpha`` [rad] folded into [-pi, pi); helper of :func:`analytic_full` and
    :func:`_table_interval` (serves every section kernel).
    """
    if -PI <= alpha < PI:
        return alpha
    return (alpha + PI) % (2.0 * PI) - PI


# ------------------------------------------------------------------------------------------------
# compressibility
# ------------------------------------------------------------------------------------------------
@njit(cache=True, _nrt=False)
def compressibility_factor(code, mach, mach_cap):
    """Prandtl-Glauert lift factor 1/beta, beta = sqrt(1 - M^2), M capped at ``mach_cap`` < 1.

    Glauert (1928); Leishman, Principles of Helicopter Aerodynamics (2nd ed., 2006), Sect. 7.6.
    Not an equation of Leishman & Ananthan (2006), who only mention the Glauert correction; used by
    the generated sections (``airfoils.generated``), whose compressibility it serves.

    Parameters
    ----------
    code : int
        Compressibility model: 0 none (factor 1), otherwise the Prandtl-Glauert factor (the
        Karman-Tsien lift of :func:`compressible_lift` reduces to it at small lift).
    mach : float
        Mach number [-]; <= 0 means incompressible (factor 1).
    mach_cap : float
        Largest Mach number used [-] (< 1).

    Returns
    -------
    float
        1/beta [-]; 1 for ``code == 0`` or ``mach`` <= 0.
    """
    if code == 0 or mach <= 0.0:
        return 1.0
    m = min(mach, mach_cap)
    return 1.0 / math.sqrt(1.0 - m * m)


@njit(cache=True, _nrt=False)
def compressible_lift(code, cl0, mach, mach_cap):
    """Compressible lift from the incompressible ``cl0``; serves :func:`analytic_full`.

    * code 1, Prandtl-Glauert: cl = cl0 / beta, beta = sqrt(1 - M^2).
    * code 2, Karman-Tsien (von Karman 1941; Tsien 1939): the rule
      Cp = Cp0 / (beta + M^2/(1+beta) Cp0/2) applied to the two surfaces of a thin, uniformly
      loaded section (Cp0 = -+cl0/2 on the upper/lower surface) gives
      cl = cl0 beta / (beta^2 - q^2), q = M^2 cl0 / (4 (1 + beta)).
      This is odd in cl0 (a symmetric section stays symmetric), reduces to Prandtl-Glauert as
      cl0 -> 0 and grows faster at high lift. q is limited to 0.5 beta and the curve continued
      linearly beyond (C1), which only matters far past any realistic Cl_max.

    Section-model physics, not an equation of Leishman & Ananthan (2006).

    Parameters
    ----------
    code : int
        Compressibility model: 0 none, 1 Prandtl-Glauert, 2 Karman-Tsien.
    cl0 : float
        Incompressible lift coefficient [-].
    mach : float
        Mach number [-]; <= 0 means incompressible (cl = cl0).
    mach_cap : float
        Largest Mach number used [-] (< 1).

    Returns
    -------
    cl : float
        Compressible lift coefficient [-].
    dcl_dcl0 : float
        Its derivative d cl / d cl0 [-].
    """
    if code == 0 or mach <= 0.0:
        return cl0, 1.0
    m = min(mach, mach_cap)
    beta = math.sqrt(1.0 - m * m)
    c = m * m / (4.0 * (1.0 + beta))  # q = c cl0
    if code == 1 or c < 1e-12:  # (Karman-Tsien equals Prandtl-Glauert to round-off there)
        return cl0 / beta, 1.0 / beta
    x = abs(cl0)
    xcap = KT_Q_CAP * beta / c
    b2 = beta * beta
    if x <= xcap:
        den = b2 - (c * x) ** 2
        f = x * beta / den
        df = beta * (b2 + (c * x) ** 2) / (den * den)
    else:
        den = b2 - (c * xcap) ** 2
        fc = xcap * beta / den
        df = beta * (b2 + (c * xcap) ** 2) / (den * den)
        f = fc + df * (x - xcap)
    if cl0 < 0.0:
        f = -f
    return f, df


@njit(cache=True, _nrt=False)
def incompressible_lift_for(code, cl, mach, mach_cap):
    """Inverse of :func:`compressible_lift`: the cl0 whose compressible lift is ``cl``.

    Serves :func:`_analytic_stall_angles` (the incompressible lift at Cl_max / Cl_min). For
    Karman-Tsien it solves the quadratic of the inverse in a cancellation-free form, and inverts
    the linear continuation beyond the q limit.

    Parameters
    ----------
    code : int
        Compressibility model: 0 none, 1 Prandtl-Glauert, 2 Karman-Tsien.
    cl : float
        Compressible lift coefficient [-].
    mach : float
        Mach number [-]; <= 0 means incompressible (cl0 = cl).
    mach_cap : float
        Largest Mach number used [-] (< 1).

    Returns
    -------
    float
        The incompressible lift coefficient cl0 [-].
    """
    if code == 0 or mach <= 0.0:
        return cl
    m = min(mach, mach_cap)
    beta = math.sqrt(1.0 - m * m)
    c = m * m / (4.0 * (1.0 + beta))
    if code == 1 or c < 1e-12:
        return cl * beta
    y = abs(cl)
    xcap = KT_Q_CAP * beta / c
    b2 = beta * beta
    den = b2 - (c * xcap) ** 2
    fcap = xcap * beta / den
    if y <= fcap:
        # y (b2 - c^2 x^2) = x beta  ->  y c^2 x^2 + beta x - y b2 = 0; the positive root in the
        # cancellation-free form (exact as M -> 0, where it tends to the Prandtl-Glauert y beta)
        a2 = y * c * c
        x = 2.0 * y * b2 / (beta + math.sqrt(b2 + 4.0 * a2 * y * b2))
    else:
        df = beta * (b2 + (c * xcap) ** 2) / (den * den)
        x = xcap + (y - fcap) / df
    return -x if cl < 0.0 else x


@njit(cache=True, _nrt=False)
def korn_drag_rise(cl, mach, thickness, kappa_a):
    """Wave drag from Korn's relation and Lock's fourth-power law; serves :func:`analytic_full`
    (and the generated sections, ``airfoils.generated``).

    Korn's relation as generalised by Mason (Configuration Aerodynamics, Sect. 7.5.2) for an
    unswept section: M_dd = kappa_a - |cl|/10 - t/c (kappa_a = 0.87 for conventional sections,
    0.95 supercritical); critical Mach number M_cr = M_dd - (0.1/80)^(1/3); wave drag
    cd_w = 20 (M - M_cr)^4 above M_cr (Lock's empirical law, as in Mason and in AeroSandbox), so
    that dcd/dM = 0.1 at M_dd (the usual definition of drag divergence). |cl| is smoothed as
    cl tanh(cl / 0.1) (within 0.5% of |cl| beyond |cl| = 0.3, and exactly 0 at zero lift), so the
    wave drag is smooth and even in cl instead of having a cusp at zero lift (AeroSandbox smooths
    |cl| the same way, with a softmax). Not an equation of Leishman & Ananthan (2006).

    Parameters
    ----------
    cl : float
        Lift coefficient [-].
    mach : float
        Mach number [-].
    thickness : float
        Thickness-to-chord ratio t/c [-].
    kappa_a : float
        Korn's technology factor [-].

    Returns
    -------
    cd_wave : float
        Wave drag coefficient [-] (0 at or below M_cr).
    dcd_wave_dcl : float
        Its derivative d cd_wave / d cl [-].
    """
    x = cl / KORN_CL_SMOOTH
    th = math.tanh(x)
    acl = cl * th
    dacl = th + x * (1.0 - th * th)
    mdd = kappa_a - acl / 10.0 - thickness
    mcr = mdd - LOCK_DM
    if mach <= mcr:
        return 0.0, 0.0
    dm = mach - mcr
    cdw = 20.0 * dm**4
    # d mcr / d cl = -dacl/10
    return cdw, 8.0 * dm**3 * dacl


# ------------------------------------------------------------------------------------------------
# post-stall models
# ------------------------------------------------------------------------------------------------
@njit(cache=True, _nrt=False)
def _viterna(alpha, cl_s, cd_s, alpha_s, cdmax):
    """Viterna-Corrigan post-stall model on alpha_s <= alpha <= pi/2: (cl, cd, dcl, dcd).

    Helper of :func:`_post_stall_positive`. cl = A1 sin 2a + A2 cos^2 a / sin a,
    cd = B1 sin^2 a + B2 cos a with B1 = cd_max, A1 = B1/2,
    A2 = (cl_s - cd_max sin a_s cos a_s) sin a_s / cos^2 a_s,
    B2 = (cd_s - cd_max sin^2 a_s) / cos a_s (Viterna & Corrigan, "Fixed pitch rotor performance
    of large horizontal axis wind turbines", NASA CP-2230, 1982), matched in value at (a_s, cl_s,
    cd_s) (arguments ``alpha_s``, ``cl_s``, ``cd_s``; ``cdmax`` is cd_max). cl(pi/2) = 0 and
    cd(pi/2) = cd_max exactly. dcl, dcd are the derivatives in ``alpha`` [1/rad].
    """
    sa = math.sin(alpha)
    ca = math.cos(alpha)
    ss = math.sin(alpha_s)
    cs = math.cos(alpha_s)
    a1 = 0.5 * cdmax
    a2 = (cl_s - cdmax * ss * cs) * ss / (cs * cs)
    b2 = (cd_s - cdmax * ss * ss) / cs
    cl = 2.0 * a1 * sa * ca + a2 * ca * ca / sa
    cd = cdmax * sa * sa + b2 * ca
    dcl = 2.0 * a1 * math.cos(2.0 * alpha) - a2 * ca * (1.0 + sa * sa) / (sa * sa)
    dcd = 2.0 * cdmax * sa * ca - b2 * sa
    return cl, cd, dcl, dcd


@njit(cache=True, _nrt=False)
def _post_stall_positive(a, ap, clp, cdp, cdmax, krev, cdr0, model, blend):
    """Post-stall branch for ap < a <= pi, matched at (ap, clp, cdp): (cl, cd, dcl, dcd).

    Helper of :func:`post_stall` (arguments as there). Viterna (model 1), after AirfoilPrep
    (Hansen, NREL) for the reverse-flow side:
      ap < a <= pi/2         Viterna (:func:`_viterna`);
      pi/2 < a <= pi - ap    cl = -krev cl_V(pi - a), cd = cd_V(pi - a) (reflected about 90 deg);
      pi - ap < a <= pi      the section in reverse flow near zero incidence, a' = a - pi:
                             cl = krev (clp/ap) a', cd = cdr0 + (cdp - cdr0) (a'/ap)^2.
    Continuous everywhere, finite at +-180 deg (cl = 0, cd = cdr0 there).
    Flat plate (model 2): cl_fp = cd_max sin a cos a, cd_fp = cdr0 + cd_max sin^2 a (normal-force
    model of a flat plate, e.g. Hoerner, Fluid-Dynamic Lift, 1985), blended from the stall point
    with a smoothstep over ``blend`` radians.
    """
    if model == STALL_FLAT_PLATE:
        sa = math.sin(a)
        ca = math.cos(a)
        clf = cdmax * sa * ca
        cdf = cdr0 + cdmax * sa * sa
        dclf = cdmax * (ca * ca - sa * sa)
        dcdf = 2.0 * cdmax * sa * ca
        x = (a - ap) / blend
        if x >= 1.0:
            return clf, cdf, dclf, dcdf
        w = x * x * (3.0 - 2.0 * x)
        dw = 6.0 * x * (1.0 - x) / blend
        cl = (1.0 - w) * clp + w * clf
        cd = (1.0 - w) * cdp + w * cdf
        dcl = (clf - clp) * dw + w * dclf
        dcd = (cdf - cdp) * dw + w * dcdf
        return cl, cd, dcl, dcd
    if a <= HALF_PI:
        return _viterna(a, clp, cdp, ap, cdmax)
    if a <= PI - ap:
        c1, c2, c3, c4 = _viterna(PI - a, clp, cdp, ap, cdmax)
        return -krev * c1, c2, krev * c3, -c4
    ar = a - PI
    x = ar / ap
    return krev * clp * x, cdr0 + (cdp - cdr0) * x * x, krev * clp / ap, 2.0 * (cdp - cdr0) * x / ap


@njit(cache=True, _nrt=False)
def post_stall(a, ap, clp, cdp, an, cln, cdn, cdmax, krev, cdr0, model, blend):
    """Post-stall coefficients outside [an, ap] (a in [-pi, pi)); serves :func:`analytic_full` and
    the table builder (through :func:`post_stall_many`).

    The positive side is matched at (ap, clp, cdp), the negative side by mirror symmetry at
    (an, cln, cdn): cl(a) = -cl+(-a) built from (-an, -cln, cdn). A symmetric section
    (an = -ap, cln = -clp, cdn = cdp) gives an odd cl and an even cd. The models (Viterna &
    Corrigan 1982 with AirfoilPrep-style reverse flow, or a flat plate after Hoerner 1985) are
    those of :func:`_post_stall_positive`; not an equation of Leishman & Ananthan (2006).

    Parameters
    ----------
    a : float
        Angle of attack [rad], in [-pi, pi), outside [an, ap].
    ap, clp, cdp : float
        Positive stall angle [rad] and the lift and drag coefficients [-] there.
    an, cln, cdn : float
        Negative stall angle [rad] and the lift and drag coefficients [-] there.
    cdmax : float
        Drag coefficient at 90 deg [-].
    krev : float
        Lift factor of the reverse-flow side [-] (cl there is -krev times the reflected forward cl).
    cdr0 : float
        Drag coefficient at +-180 deg [-].
    model : int
        Post-stall model: 1 Viterna-Corrigan, 2 flat plate.
    blend : float
        Width [rad] of the smoothstep blend from the stall point to the flat plate (model 2).

    Returns
    -------
    cl, cd : float
        Lift and drag coefficients [-].
    dcl, dcd : float
        Their derivatives in ``a`` [1/rad].
    """
    if a > ap:
        return _post_stall_positive(a, ap, clp, cdp, cdmax, krev, cdr0, model, blend)
    c1, c2, c3, c4 = _post_stall_positive(-a, -an, -cln, cdn, cdmax, krev, cdr0, model, blend)
    return -c1, c2, c3, -c4


@njit(cache=True, _nrt=False)
def flat_plate_moment(a, cl, cd):
    """Quarter-chord moment of a flat-plate normal force; helper of :func:`post_stall_moment`.

    The centre of pressure moves linearly from the quarter chord at 0 to mid-chord at 90 deg and
    the 3/4 chord at 180 deg: cm = -cn (x_cp - 1/4), cn = cl cos a + cd sin a,
    x_cp = 1/4 + |a| / (2 pi) (a flat-plate model, not an equation of Leishman & Ananthan 2006).

    Parameters
    ----------
    a : float
        Angle of attack [rad], in [-pi, pi].
    cl, cd : float
        Lift and drag coefficients [-] at ``a``.

    Returns
    -------
    float
        Quarter-chord pitching-moment coefficient cm [-].
    """
    cn = cl * math.cos(a) + cd * math.sin(a)
    return -cn * 0.5 * abs(a) / PI


@njit(cache=True, _nrt=False)
def post_stall_moment(a, cl, cd, ap, cmp_, clp, cdp, an, cmn, cln, cdn):
    """Pitching moment outside [an, ap], continuous at the match points and at +-180 deg; serves
    :func:`analytic_full` and the table builder (through :func:`post_stall_moment_many`).

    cm = cm_s w + cm_pi (1 - w) + cm_fp(a) - w cm_fp(a_s), with w falling linearly from 1 at the
    match point a_s to 0 at +-pi and cm_pi = (cm_p + cm_n)/2 (cm_fp: :func:`flat_plate_moment`).

    Parameters
    ----------
    a : float
        Angle of attack [rad], in [-pi, pi), outside [an, ap].
    cl, cd : float
        Lift and drag coefficients [-] at ``a`` (from :func:`post_stall`).
    ap, cmp_, clp, cdp : float
        Positive stall angle [rad] and the moment, lift and drag coefficients [-] there.
    an, cmn, cln, cdn : float
        Negative stall angle [rad] and the moment, lift and drag coefficients [-] there.

    Returns
    -------
    float
        Quarter-chord pitching-moment coefficient cm [-].
    """
    if a > ap:
        w = (PI - a) / (PI - ap)
        cmf_s = flat_plate_moment(ap, clp, cdp)
        cms = cmp_
    else:
        w = (PI + a) / (PI + an)
        cmf_s = flat_plate_moment(an, cln, cdn)
        cms = cmn
    cm_pi = 0.5 * (cmp_ + cmn)
    return cms * w + cm_pi * (1.0 - w) + flat_plate_moment(a, cl, cd) - w * cmf_s


# ------------------------------------------------------------------------------------------------
# analytic section
# ------------------------------------------------------------------------------------------------
@njit(cache=True, _nrt=False)
def _analytic_stall_angles(p, mach):
    """(alpha_s+, alpha_s-) [rad] where the compressible linear lift reaches Cl_max / Cl_min at
    ``mach``; helper of :func:`analytic_full` (and used by ``AnalyticSection``). ``p`` is the
    packed analytic parameter vector (layout in ``base.py``).
    """
    code = int(p[P_COMPRESS])
    cap = p[P_MACH_CAP]
    cla = p[P_CLA]
    x_p = incompressible_lift_for(code, p[P_CLMAX], mach, cap)
    x_n = incompressible_lift_for(code, p[P_CLMIN], mach, cap)
    return p[P_ALPHA0] + x_p / cla, p[P_ALPHA0] + x_n / cla


@njit(cache=True, _nrt=False, inline="always")
def analytic_full(p, alpha, reynolds, mach):
    """Analytic section (see ``AnalyticSection``); serves :func:`section_eval`, :func:`section_eval_cm`
    and :func:`evaluate_compiled_full`.

    cl = cl_alpha (alpha - alpha0), made compressible by :func:`compressible_lift`
    (Prandtl-Glauert or Karman-Tsien); beyond Cl_max / Cl_min clipped or continued by
    :func:`post_stall` and :func:`post_stall_moment`. cd = (d0 + d1 ae + d2 ae^2) (Re_ref/Re)^n,
    ae = alpha - alpha0 (a turbulent flat-plate skin-friction scaling for n = 0.2), plus the
    Korn/Lock wave drag of :func:`korn_drag_rise` when enabled. cm = cm0 before stall. These are
    section-model physics, not equations of Leishman & Ananthan (2006), whose BEMT takes only the
    lift-curve slope and zero-lift angle.

    Parameters
    ----------
    p : ndarray of float64
        Packed parameters of the analytic section (``P_*`` layout in ``base.py``).
    alpha : float
        Angle of attack [rad] (folded into [-pi, pi)).
    reynolds : float
        Reynolds number [-]; <= 0 means not given (no Reynolds scaling).
    mach : float
        Mach number [-]; <= 0 means incompressible.

    Returns
    -------
    cl, cd, cm : float
        Lift, drag and quarter-chord moment coefficients [-].
    dcl, dcd : float
        d cl / d alpha and d cd / d alpha [1/rad] (dcl = 0 where cl is clipped).
    """
    alpha0 = p[P_ALPHA0]
    code = int(p[P_COMPRESS])
    cap = p[P_MACH_CAP]
    cla = p[P_CLA]
    re_fac = 1.0
    if p[P_RE_REF] > 0.0 and reynolds > 0.0:
        re_fac = (p[P_RE_REF] / reynolds) ** p[P_RE_EXP]
    clmax = p[P_CLMAX]
    clmin = p[P_CLMIN]
    a = _wrap_angle(alpha)
    ae = a - alpha0
    cl, dfac = compressible_lift(code, cla * ae, mach, cap)
    dcl = dfac * cla
    cm = p[P_CM0]
    cd = (p[P_D0] + p[P_D1] * ae + p[P_D2] * ae * ae) * re_fac
    dcd = (p[P_D1] + 2.0 * p[P_D2] * ae) * re_fac
    stall = int(p[P_STALL])
    if cl > clmax or cl < clmin:
        if stall == STALL_CLIP:
            cl = clmax if cl > clmax else clmin
            dcl = 0.0
        else:
            ap, an = _analytic_stall_angles(p, mach)
            ep = ap - alpha0
            en = an - alpha0
            cdp = (p[P_D0] + p[P_D1] * ep + p[P_D2] * ep * ep) * re_fac
            cdn = (p[P_D0] + p[P_D1] * en + p[P_D2] * en * en) * re_fac
            cdr0 = p[P_D0] * re_fac
            cl, cd, dcl, dcd = post_stall(
                a, ap, clmax, cdp, an, clmin, cdn, p[P_CD_MAX], p[P_REV_LIFT], cdr0, stall, p[P_STALL_BLEND]
            )
            cm = post_stall_moment(a, cl, cd, ap, p[P_CM0], clmax, cdp, an, p[P_CM0], clmin, cdn)
    if int(p[P_DRAG_RISE]) == 1:
        cdw, dcdw = korn_drag_rise(cl, min(mach, cap), p[P_THICKNESS], p[P_KORN_KA])
        cd += cdw
        dcd += dcdw * dcl
    return cl, cd, cm, dcl, dcd


@njit(cache=True, _nrt=False, inline="always")
def analytic_eval(p, alpha, reynolds, mach):
    """Lift and drag of an analytic section with their alpha-derivatives (:func:`analytic_full`
    without cm); serves :func:`section_eval`.

    Parameters
    ----------
    p : ndarray of float64
        Packed parameters of the analytic section (layout in ``base.py``).
    alpha : float
        Angle of attack [rad].
    reynolds : float
        Reynolds number [-]; <= 0 means not given.
    mach : float
        Mach number [-].

    Returns
    -------
    tuple of float
        (cl, cd, dcl/dalpha, dcd/dalpha): coefficients [-] and derivatives [1/rad].
    """
    cl, cd, _, dcl, dcd = analytic_full(p, alpha, reynolds, mach)
    return cl, cd, dcl, dcd


# ------------------------------------------------------------------------------------------------
# tables
# ------------------------------------------------------------------------------------------------
@njit(cache=True, _nrt=False, inline="always")
def _bracket(blob, start, n, x):
    """(i, w): x ~ g[i] (1-w) + g[i+1] w on the grid g = blob[start:start+n], clamped to the ends;
    helper of :func:`table_bracket` and :func:`table_core` (bisection on the sorted grid).
    """
    if n == 1:
        return 0, 0.0
    if x <= blob[start]:
        return 0, 0.0
    if x >= blob[start + n - 1]:
        return n - 2, 1.0
    lo = 0
    hi = n - 1
    while hi - lo > 1:
        mid = (lo + hi) >> 1
        if blob[start + mid] <= x:
            lo = mid
        else:
            hi = mid
    return lo, (x - blob[start + lo]) / (blob[start + lo + 1] - blob[start + lo])


@njit(cache=True, _nrt=False)
def table_bracket(p, blob, reynolds, mach):
    """The Mach, Reynolds-number and thickness brackets of a tabulated section at (Re, M); serves
    :func:`table_interp` and :func:`section_bracket` (the BEMT station kernels).

    A solver whose station Reynolds and Mach numbers stay fixed while the angle of attack
    iterates (the small-angle BEMT, W = Omega r) computes this once per station and calls
    :func:`table_interp` in its iteration. Brackets and Reynolds scaling as in :func:`table_core`.

    Parameters
    ----------
    p : ndarray of float64
        Packed parameters of the table (``P_TAB_*`` layout in ``base.py``).
    blob : ndarray of float64
        Packed table data (grids, index map and node data; layout in :func:`table_core`).
    reynolds : float
        Reynolds number [-]; <= 0 means not given (the lowest tabulated one is used).
    mach : float
        Mach number [-].

    Returns
    -------
    tuple
        (im, wm, ir, wr, it, wt, re_fac): the lower grid index and weight in Mach, log10 Re and
        t/c, and the drag factor [-] (the Reynolds extrapolation times ``p[P_TAB_CD_SCALE]``).
    """
    off = int(p[P_TAB_OFFSET])
    na = int(p[P_TAB_NALPHA])
    nm = int(p[P_TAB_NMACH])
    nr = int(p[P_TAB_NRE])
    nt = int(p[P_TAB_NTHICK])
    mg = off + na
    rg = mg + nm
    tg = rg + nr
    im, wm = _bracket(blob, mg, nm, mach)
    re_fac = 1.0
    lre = blob[rg]
    n_re = p[P_TAB_RE_EXP]
    if reynolds > 0.0 and (nr > 1 or n_re > 0.0):
        lre = math.log10(reynolds)
        lo = blob[rg]
        hi = blob[rg + nr - 1]
        if lre < lo:
            re_fac = 10.0 ** (n_re * (lo - lre))
        elif lre > hi:
            re_fac = 10.0 ** (n_re * (hi - lre))
    ir, wr = _bracket(blob, rg, nr, lre)
    it, wt = _bracket(blob, tg, nt, p[P_TAB_THICKNESS])
    return im, wm, ir, wr, it, wt, re_fac * p[P_TAB_CD_SCALE]


@njit(cache=True, _nrt=False)
def _table_interval(p, blob, alpha):
    """(wrapped alpha, interval i, its start a0, its width h) of a table's alpha grid, found in O(1)
    through the uniform index map of the blob; helper of :func:`table_interp`, :func:`table_core`
    and :func:`table_blend`.
    """
    off = int(p[P_TAB_OFFSET])
    na = int(p[P_TAB_NALPHA])
    nmap = int(p[P_TAB_NMAP])
    mp = off + na + int(p[P_TAB_NMACH]) + int(p[P_TAB_NRE]) + int(p[P_TAB_NTHICK])
    a = _wrap_angle(alpha)
    j = int((a + PI) * p[P_TAB_MAP_SCALE])
    if j >= nmap:
        j = nmap - 1
    elif j < 0:
        j = 0
    i = int(blob[mp + j])
    while i < na - 2 and blob[off + i + 1] <= a:
        i += 1
    a0 = blob[off + i]
    return a, i, a0, blob[off + i + 1] - a0


@njit(cache=True, _nrt=False)
def _corner_blend(p, blob, i, brk, want_cm):
    """Node values and slopes (v0, m0, v1, m1) of cl, cd and (when ``want_cm``) cm on alpha interval
    i, blended linearly over the 2-8 Mach/Reynolds/thickness corners of ``brk``: a 12-tuple.
    Helper of :func:`table_interp`, :func:`table_core` and :func:`table_blend`.
    """
    im, wm, ir, wr, it, wt, _ = brk
    na = int(p[P_TAB_NALPHA])
    nm = int(p[P_TAB_NMACH])
    nr = int(p[P_TAB_NRE])
    nt = int(p[P_TAB_NTHICK])
    data = int(p[P_TAB_OFFSET]) + na + nm + nr + nt + int(p[P_TAB_NMAP])
    s_coef = 2 * na
    s_m = 3 * s_coef
    s_r = nm * s_m
    s_t = nr * s_r
    lv0 = lm0 = lv1 = lm1 = 0.0
    dv0 = dm0 = dv1 = dm1 = 0.0
    mv0 = mm0 = mv1 = mm1 = 0.0
    for jt in range(2 if nt > 1 else 1):
        ft = (1.0 - wt) if jt == 0 else wt
        if ft == 0.0:
            continue
        for jr in range(2 if nr > 1 else 1):
            fr = (1.0 - wr) if jr == 0 else wr
            if fr == 0.0:
                continue
            for jm in range(2 if nm > 1 else 1):
                fm = (1.0 - wm) if jm == 0 else wm
                if fm == 0.0:
                    continue
                f = ft * fr * fm
                b = data + (it + jt) * s_t + (ir + jr) * s_r + (im + jm) * s_m + 2 * i
                lv0 += f * blob[b]
                lm0 += f * blob[b + 1]
                lv1 += f * blob[b + 2]
                lm1 += f * blob[b + 3]
                b += s_coef
                dv0 += f * blob[b]
                dm0 += f * blob[b + 1]
                dv1 += f * blob[b + 2]
                dm1 += f * blob[b + 3]
                if want_cm:
                    b += s_coef
                    mv0 += f * blob[b]
                    mm0 += f * blob[b + 1]
                    mv1 += f * blob[b + 2]
                    mm1 += f * blob[b + 3]
    return lv0, lm0, lv1, lm1, dv0, dm0, dv1, dm1, mv0, mm0, mv1, mm1


@njit(cache=True, _nrt=False, inline="always")
def _hermite_basis(a, a0, h):
    """Cubic Hermite basis (h00, h10, h01, h11) and its a-derivative (g00, g10, g01, g11) at a on
    the interval [a0, a0 + h] (the h10/h11 terms carry h: they multiply slopes); helper of
    :func:`_interpolate` and :func:`blend_eval`.
    """
    s = (a - a0) / h
    s2 = s * s
    s3 = s2 * s
    inv_h = 1.0 / h
    return ((2.0 * s3 - 3.0 * s2 + 1.0), (s3 - 2.0 * s2 + s) * h, (-2.0 * s3 + 3.0 * s2), (s3 - s2) * h,
            (6.0 * s2 - 6.0 * s) * inv_h, 3.0 * s2 - 4.0 * s + 1.0, (-6.0 * s2 + 6.0 * s) * inv_h, 3.0 * s2 - 2.0 * s)


@njit(cache=True, _nrt=False, inline="always")
def _hermite(basis, v0, m0, v1, m1):
    """(value, d/da) of the cubic Hermite through (v0, slope m0) and (v1, m1) with ``basis`` from
    :func:`_hermite_basis`; helper of :func:`_interpolate` and :func:`blend_eval`.
    """
    h00, h10, h01, h11, g00, g10, g01, g11 = basis
    return h00 * v0 + h10 * m0 + h01 * v1 + h11 * m1, g00 * v0 + g10 * m0 + g01 * v1 + g11 * m1


@njit(cache=True, _nrt=False)
def _interpolate(a, a0, h, blended, re_fac, want_cm):
    """(cl, cd, cm, dcl/dalpha, dcd/dalpha) at a from the blended node data of :func:`_corner_blend`,
    cd scaled by ``re_fac``; helper of :func:`table_interp` and :func:`table_core`.
    """
    lv0, lm0, lv1, lm1, dv0, dm0, dv1, dm1, mv0, mm0, mv1, mm1 = blended
    basis = _hermite_basis(a, a0, h)
    cl, dcl = _hermite(basis, lv0, lm0, lv1, lm1)
    cd, dcd = _hermite(basis, dv0, dm0, dv1, dm1)
    cm = 0.0
    if want_cm:
        cm, _ = _hermite(basis, mv0, mm0, mv1, mm1)
    return cl, cd * re_fac, cm, dcl, dcd * re_fac


@njit(cache=True, _nrt=False)
def table_interp(p, blob, alpha, brk, want_cm):
    """A tabulated section at ``alpha`` inside the brackets ``brk`` of :func:`table_bracket` (see
    :func:`table_core`); serves :func:`section_eval_bracketed` and :func:`section_eval_blended`.

    Parameters
    ----------
    p : ndarray of float64
        Packed parameters of the table (layout in ``base.py``).
    blob : ndarray of float64
        Packed table data.
    alpha : float
        Angle of attack [rad].
    brk : tuple
        Mach/Reynolds/thickness brackets from :func:`table_bracket`.
    want_cm : bool
        Whether to interpolate cm (0 is returned otherwise).

    Returns
    -------
    tuple of float
        (cl, cd, cm, dcl/dalpha, dcd/dalpha): coefficients [-] and derivatives [1/rad].
    """
    a, i, a0, h = _table_interval(p, blob, alpha)
    return _interpolate(a, a0, h, _corner_blend(p, blob, i, brk, want_cm), brk[6], want_cm)


@njit(cache=True, _nrt=False)
def table_core(p, blob, alpha, reynolds, mach, want_cm):
    """Tabulated section (or a thickness family of them); serves :func:`table_eval`,
    :func:`section_eval_cm` and :func:`evaluate_compiled_full`.

    Blob layout from ``p[P_TAB_OFFSET]``: alpha[na] (rad, -pi..pi), mach[nm], log10 Re[nr],
    t/c[nt], map[nmap], then node data [nt][nr][nm][coef: cl, cd, cm][na][value, slope].
    In alpha: cubic Hermite on the node values and slopes (C1; the builder takes the slopes from
    monotone PCHIP fits of the data and from the exact derivative of the post-stall model), with
    an O(1) interval lookup through a uniform index map. Linear in Mach, log10 Re and t/c, held
    constant outside their ranges, except that below/above the Reynolds range cd is scaled by
    (Re_edge / Re)**n (n = ``p[P_TAB_RE_EXP]``, a turbulent skin-friction law for n = 0.2; a
    table of one unknown Reynolds number has n = 0). cd is multiplied by ``p[P_TAB_CD_SCALE]``.
    Not an equation of Leishman & Ananthan (2006).

    Parameters
    ----------
    p : ndarray of float64
        Packed parameters of the table (``P_TAB_*`` layout in ``base.py``).
    blob : ndarray of float64
        Packed table data (layout above).
    alpha : float
        Angle of attack [rad] (folded into [-pi, pi)).
    reynolds : float
        Reynolds number [-]; <= 0 means not given (the lowest tabulated one is used).
    mach : float
        Mach number [-].
    want_cm : bool
        Whether to interpolate cm (0 is returned otherwise).

    Returns
    -------
    tuple of float
        (cl, cd, cm, dcl/dalpha, dcd/dalpha): coefficients [-] and derivatives [1/rad].
    """
    # The Mach/Reynolds/thickness brackets are written out here rather than taken from
    # table_bracket: composed from that helper, this full lookup measured 70-90 ns against 50-55 ns
    # (benchmarks on the 2-CPU development machine; numba/LLVM schedule the inlined helper's
    # log10 and searches less well). table_bracket serves the solvers' once-per-station path.
    a, i, a0, h = _table_interval(p, blob, alpha)
    off = int(p[P_TAB_OFFSET])
    mg = off + int(p[P_TAB_NALPHA])
    nm = int(p[P_TAB_NMACH])
    rg = mg + nm
    nr = int(p[P_TAB_NRE])
    im, wm = _bracket(blob, mg, nm, mach)
    re_fac = p[P_TAB_CD_SCALE]
    lre = blob[rg]
    n_re = p[P_TAB_RE_EXP]
    if reynolds > 0.0 and (nr > 1 or n_re > 0.0):
        lre = math.log10(reynolds)
        if lre < blob[rg]:
            re_fac *= 10.0 ** (n_re * (blob[rg] - lre))
        elif lre > blob[rg + nr - 1]:
            re_fac *= 10.0 ** (n_re * (blob[rg + nr - 1] - lre))
    ir, wr = _bracket(blob, rg, nr, lre)
    it, wt = _bracket(blob, rg + nr, int(p[P_TAB_NTHICK]), p[P_TAB_THICKNESS])
    return _interpolate(a, a0, h, _corner_blend(p, blob, i, (im, wm, ir, wr, it, wt, re_fac), want_cm),
                        re_fac, want_cm)


@njit(cache=True, _nrt=False)
def table_eval(p, blob, alpha, reynolds, mach):
    """Lift and drag of a tabulated section with their alpha-derivatives (:func:`table_core`
    without cm); serves :func:`section_eval`.

    Parameters
    ----------
    p : ndarray of float64
        Packed parameters of the table (layout in ``base.py``).
    blob : ndarray of float64
        Packed table data.
    alpha : float
        Angle of attack [rad].
    reynolds : float
        Reynolds number [-]; <= 0 means not given.
    mach : float
        Mach number [-].

    Returns
    -------
    tuple of float
        (cl, cd, dcl/dalpha, dcd/dalpha): coefficients [-] and derivatives [1/rad].
    """
    cl, cd, _, dcl, dcd = table_core(p, blob, alpha, reynolds, mach, False)
    return cl, cd, dcl, dcd


NO_BRACKET = (0, 0.0, 0, 0.0, 0, 0.0, 1.0)
# an empty alpha interval: no angle falls inside it (see table_blend)
NO_BLEND = (math.inf, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0)


@njit(cache=True, _nrt=False)
def table_blend(p, blob, alpha, brk):
    """The Mach/Reynolds/thickness blend of a table's node data on the alpha interval holding
    ``alpha`` (inside the brackets ``brk``); serves :func:`section_eval_blended`.

    :func:`blend_eval` then gives (cl, cd, dcl, dcd) anywhere on [a0, a0 + h) from the cubic
    Hermite basis alone, the same numbers :func:`table_interp` gives there. A wrapped angle
    (outside [-pi, pi)) gets a0 = inf, so that the blend is never reused.

    Parameters
    ----------
    p : ndarray of float64
        Packed parameters of the table (layout in ``base.py``).
    blob : ndarray of float64
        Packed table data.
    alpha : float
        Angle of attack [rad].
    brk : tuple
        Mach/Reynolds/thickness brackets from :func:`table_bracket`.

    Returns
    -------
    tuple of float
        (a0, h, cl0, cl0', cl1, cl1', cd0, cd0', cd1, cd1', re_fac): the interval [rad], the node
        values and slopes of cl and cd, and the drag factor [-].
    """
    a, i, a0, h = _table_interval(p, blob, alpha)
    if alpha != a:
        a0 = math.inf  # a wrapped angle: no reuse
    lv0, lm0, lv1, lm1, dv0, dm0, dv1, dm1, _, _, _, _ = _corner_blend(p, blob, i, brk, False)
    return (a0, h, lv0, lm0, lv1, lm1, dv0, dm0, dv1, dm1, brk[6])


@njit(cache=True, _nrt=False, inline="always")
def blend_eval(blend, alpha):
    """Lift and drag from a :func:`table_blend` (alpha in its interval); serves
    :func:`section_eval_blended`.

    Parameters
    ----------
    blend : tuple of float
        The interval blend from :func:`table_blend`.
    alpha : float
        Angle of attack [rad], in [a0, a0 + h) of ``blend``.

    Returns
    -------
    tuple of float
        (cl, cd, dcl/dalpha, dcd/dalpha): coefficients [-] and derivatives [1/rad].
    """
    a0, h, lv0, lm0, lv1, lm1, dv0, dm0, dv1, dm1, re_fac = blend
    basis = _hermite_basis(alpha, a0, h)
    cl, dcl = _hermite(basis, lv0, lm0, lv1, lm1)
    cd, dcd = _hermite(basis, dv0, dm0, dv1, dm1)
    return cl, cd * re_fac, dcl, dcd * re_fac


@njit(cache=True, _nrt=False, inline="always")
def section_speed_independent(kind, params):
    """Whether a packed section's coefficients are independent of its relative speed (no Reynolds
    or Mach number dependence): an analytic section without compressibility, Reynolds scaling or
    drag rise. Serves the general-form BEMT station kernel (``bemt.kernels._solve_general``),
    which then needs no probe of the section's speed sensitivity.

    Parameters
    ----------
    kind, params : int, ndarray of float64
        The packed section: its kind and parameter row (layouts in ``base.py``).

    Returns
    -------
    bool
        True where cl and cd depend on the angle of attack alone.
    """
    return (kind == KIND_ANALYTIC and params[P_COMPRESS] == 0.0 and params[P_DRAG_RISE] == 0.0
            and not (params[P_RE_REF] > 0.0))


@njit(cache=True, _nrt=False, inline="always")
def section_eval_blended(kind, params, blob, alpha, reynolds, mach, has_bracket, brk, blend):
    """:func:`section_eval_bracketed` that reuses ``blend`` (a :func:`table_blend`) when alpha lies
    in its interval; serves the small-angle BEMT station kernels (``bemt.kernels``).

    Parameters
    ----------
    kind : int
        Section kind: ``KIND_ANALYTIC`` or a table (``base.py``).
    params : ndarray of float64
        Packed parameters of the section (layout in ``base.py``).
    blob : ndarray of float64
        Packed table data (unused by an analytic section).
    alpha : float
        Angle of attack [rad].
    reynolds : float
        Reynolds number [-]; <= 0 means not given (used only without a bracket).
    mach : float
        Mach number [-] (used only without a bracket).
    has_bracket : bool
        Whether ``brk`` holds the table's brackets (from :func:`section_bracket`).
    brk : tuple
        Mach/Reynolds/thickness brackets (``NO_BRACKET`` for an analytic section).
    blend : tuple of float
        The blend carried from the previous call (``NO_BLEND`` at first).

    Returns
    -------
    tuple
        (cl, cd, dcl/dalpha, dcd/dalpha, blend): coefficients [-], derivatives [1/rad] and the
        blend of the interval evaluated (``NO_BLEND`` where none applies), for the next call.
    """
    return _blended_by_kind(kind, params, blob, alpha, reynolds, mach, has_bracket, brk, blend)


@njit(cache=True, _nrt=False)
def section_walk_blended(kind, params, blob, alphas, reynolds, mach, out):
    """Evaluate one packed section along ``alphas`` at fixed (Re, M) as the small-angle BEMT does
    (brackets once, the alpha-interval blend carried from call to call); ``out[k]`` = (cl, cd,
    dcl, dcd) minus :func:`section_eval`'s (a check of the fast path of
    :func:`section_eval_blended`, used by the tests).

    Parameters
    ----------
    kind : int
        Section kind: ``KIND_ANALYTIC`` or a table (``base.py``).
    params : ndarray of float64
        Packed parameters of the section (layout in ``base.py``).
    blob : ndarray of float64
        Packed table data (unused by an analytic section).
    alphas : ndarray of float64
        Angles of attack [rad], in the order evaluated.
    reynolds : float
        Reynolds number [-]; <= 0 means not given.
    mach : float
        Mach number [-].
    out : ndarray of float64, shape (len(alphas), 4)
        Filled with the differences.
    """
    has, brk = section_bracket(kind, params, blob, reynolds, mach)
    blend = NO_BLEND
    for k in range(alphas.size):
        ref = section_eval(kind, params, blob, alphas[k], reynolds, mach)
        cl, cd, dcl, dcd, blend = section_eval_blended(kind, params, blob, alphas[k], reynolds, mach, has, brk, blend)
        out[k, 0] = cl - ref[0]
        out[k, 1] = cd - ref[1]
        out[k, 2] = dcl - ref[2]
        out[k, 3] = dcd - ref[3]


@njit(cache=True, _nrt=False, inline="always")
def section_bracket(kind, params, blob, reynolds, mach):
    """(has_bracket, bracket) for :func:`section_eval_bracketed` and :func:`section_eval_blended` at
    fixed (Re, M): tables only; serves the small-angle BEMT station kernels (``bemt.kernels``).

    Parameters
    ----------
    kind : int
        Section kind: ``KIND_ANALYTIC`` or a table (``base.py``).
    params : ndarray of float64
        Packed parameters of the section (layout in ``base.py``).
    blob : ndarray of float64
        Packed table data (unused by an analytic section).
    reynolds : float
        Reynolds number [-]; <= 0 means not given.
    mach : float
        Mach number [-].

    Returns
    -------
    tuple
        (False, ``NO_BRACKET``) for an analytic section, else (True, :func:`table_bracket`).
    """
    return _bracket_by_kind(kind, params, blob, reynolds, mach)


@njit(cache=True, _nrt=False)
def section_eval_bracketed(kind, params, blob, alpha, reynolds, mach, has_bracket, brk):
    """:func:`section_eval`, with the (Re, M) brackets of a table precomputed when ``has_bracket``.

    Serves solvers whose station (Re, M) stay fixed while alpha iterates; no caller in the package
    at present (the BEMT station kernels use :func:`section_eval_blended`, which extends it).

    Parameters
    ----------
    kind : int
        Section kind: ``KIND_ANALYTIC`` or a table (``base.py``).
    params : ndarray of float64
        Packed parameters of the section (layout in ``base.py``).
    blob : ndarray of float64
        Packed table data (unused by an analytic section).
    alpha : float
        Angle of attack [rad].
    reynolds : float
        Reynolds number [-]; <= 0 means not given (used only without a bracket).
    mach : float
        Mach number [-] (used only without a bracket).
    has_bracket : bool
        Whether ``brk`` holds the table's brackets (from :func:`section_bracket`).
    brk : tuple
        Mach/Reynolds/thickness brackets (``NO_BRACKET`` for an analytic section).

    Returns
    -------
    tuple of float
        (cl, cd, dcl/dalpha, dcd/dalpha): coefficients [-] and derivatives [1/rad].
    """
    if has_bracket:
        cl, cd, _, dcl, dcd = table_interp(params, blob, alpha, brk, False)
        return cl, cd, dcl, dcd
    return section_eval(kind, params, blob, alpha, reynolds, mach)


@njit(cache=True, _nrt=False, inline="always")
def section_eval(kind, params, blob, alpha, reynolds, mach):
    """Lift and drag of one packed section with their alpha-derivatives; serves the BEMT station
    kernels (``bemt.kernels``) and the free-wake lifting line
    (through :func:`section_eval_many`).

    Parameters
    ----------
    kind : int
        Section kind: ``KIND_ANALYTIC`` or a table (``base.py``).
    params : ndarray of float64
        Packed parameters of the section (layout in ``base.py``).
    blob : ndarray of float64
        Packed table data (unused by an analytic section).
    alpha : float
        Angle of attack [rad].
    reynolds : float
        Reynolds number [-]; <= 0 means not given.
    mach : float
        Mach number [-].

    Returns
    -------
    tuple of float
        (cl, cd, dcl/dalpha, dcd/dalpha): coefficients [-] and derivatives [1/rad].
    """
    if kind == KIND_ANALYTIC:
        return analytic_eval(params, alpha, reynolds, mach)
    return table_eval(params, blob, alpha, reynolds, mach)


@njit(cache=True, _nrt=False)
def section_eval_cm(kind, params, blob, alpha, reynolds, mach):
    """Lift, drag and moment of one packed section (the Python face; the solvers use
    :func:`section_eval`); serves Python callers of the compiled section (none inside the
    package at present: the section models use :func:`evaluate_compiled_full`).

    Parameters
    ----------
    kind : int
        Section kind: ``KIND_ANALYTIC`` or a table (``base.py``).
    params : ndarray of float64
        Packed parameters of the section (layout in ``base.py``).
    blob : ndarray of float64
        Packed table data (unused by an analytic section).
    alpha : float
        Angle of attack [rad].
    reynolds : float
        Reynolds number [-]; <= 0 means not given.
    mach : float
        Mach number [-].

    Returns
    -------
    tuple of float
        (cl, cd, cm) [-].
    """
    if kind == KIND_ANALYTIC:
        cl, cd, cm, _, _ = analytic_full(params, alpha, reynolds, mach)
        return cl, cd, cm
    cl, cd, cm, _, _ = table_core(params, blob, alpha, reynolds, mach, True)
    return cl, cd, cm


@njit(cache=True, _nrt=False)
def section_eval_many(kinds, params, blob, alpha, reynolds, mach, cl, cd):
    """Vectorised :func:`section_eval` over stations/points, each with its own section; used by the
    free-wake lifting line (``fvm.lifting_line``).

    Parameters
    ----------
    kinds : ndarray of int
        Section kind of each point.
    params : ndarray of float64, shape (n, n_params)
        Packed parameters of each point's section (row i for point i).
    blob : ndarray of float64
        Packed table data shared by the sections.
    alpha, reynolds, mach : ndarray of float64, shape (n,)
        Angle of attack [rad], Reynolds number [-] (<= 0: not given) and Mach number [-] per point.
    cl, cd : ndarray of float64, shape (n,)
        Filled with the lift and drag coefficients [-].
    """
    for i in range(alpha.size):
        c1, c2, _, _ = section_eval(kinds[i], params[i], blob, alpha[i], reynolds[i], mach[i])
        cl[i] = c1
        cd[i] = c2


@njit(cache=True, _nrt=False)
def _eval_one_model(kind, params, blob, alpha, reynolds, mach, cl, cd, cm, dcl, dcd):
    """Evaluation of one packed section over the points of ``alpha``, filling cl, cd, cm, dcl, dcd;
    helper of :func:`evaluate_compiled_full` (analytic: :func:`analytic_full`, table:
    :func:`table_core`).
    """
    for i in range(alpha.size):
        if kind == KIND_ANALYTIC:
            c1, c2, c3, c4, c5 = analytic_full(params, alpha[i], reynolds[i], mach[i])
        else:
            c1, c2, c3, c4, c5 = table_core(params, blob, alpha[i], reynolds[i], mach[i], True)
        cl[i] = c1
        cd[i] = c2
        cm[i] = c3
        dcl[i] = c4
        dcd[i] = c5


def evaluate_compiled_full(compiled, alpha, reynolds=None, mach=None):
    """Python face over a compiled section, broadcasting its inputs; serves the section models'
    ``evaluate`` methods (``AnalyticSection``, ``TabulatedSection``, spanwise sections).

    Parameters
    ----------
    compiled : CompiledSection
        The packed section (``kind``, ``params``, ``blob``; see ``base.py``).
    alpha : array_like
        Angle of attack [rad].
    reynolds : array_like, optional
        Reynolds number [-]; None (default) or <= 0 means not given.
    mach : array_like, optional
        Mach number [-]; None (default) means 0 (incompressible).

    Returns
    -------
    tuple of ndarray
        (cl, cd, cm, dcl/dalpha, dcd/dalpha), of the broadcast shape of the inputs: coefficients
        [-] and derivatives [1/rad].
    """
    alpha = np.asarray(alpha, dtype=float)
    re = np.zeros(1) if reynolds is None else np.asarray(reynolds, dtype=float)
    ma = np.zeros(1) if mach is None else np.asarray(mach, dtype=float)
    alpha_b, re_b, ma_b = np.broadcast_arrays(alpha, re, ma)
    shape = np.broadcast_shapes(alpha.shape, np.shape(reynolds) if reynolds is not None else (),
                                np.shape(mach) if mach is not None else ())
    a = np.array(alpha_b, dtype=np.float64).ravel()
    n = a.size
    out = [np.empty(n) for _ in range(5)]
    blob = compiled.blob if compiled.blob.size else np.zeros(1)
    _eval_one_model(
        compiled.kind,
        np.ascontiguousarray(compiled.params, dtype=np.float64),
        blob,
        a,
        np.array(re_b, dtype=np.float64).ravel(),
        np.array(ma_b, dtype=np.float64).ravel(),
        *out,
    )
    return tuple(o.reshape(shape) for o in out)


def evaluate_compiled(compiled, alpha, reynolds=None, mach=None):
    """Python face over a compiled section (broadcasting): :func:`evaluate_compiled_full` without
    cm and the derivatives; a helper of callers that need only (cl, cd) (none inside the package
    at present).

    Parameters
    ----------
    compiled : CompiledSection
        The packed section (see ``base.py``).
    alpha : array_like
        Angle of attack [rad].
    reynolds : array_like, optional
        Reynolds number [-]; None (default) or <= 0 means not given.
    mach : array_like, optional
        Mach number [-]; None (default) means 0.

    Returns
    -------
    tuple of ndarray
        (cl, cd) [-], of the broadcast shape of the inputs.
    """
    cl, cd, _, _, _ = evaluate_compiled_full(compiled, alpha, reynolds, mach)
    return cl, cd


@njit(cache=True, _nrt=False)
def post_stall_many(a, ap, clp, cdp, an, cln, cdn, cdmax, krev, cdr0, model, blend, cl, cd, dcl, dcd):
    """Vectorised :func:`post_stall` over the angles ``a`` (used by the table builder, ``tables.py``).

    Parameters
    ----------
    a : ndarray of float64
        Angles of attack [rad], in [-pi, pi), outside [an, ap].
    ap, clp, cdp, an, cln, cdn, cdmax, krev, cdr0, model, blend
        As in :func:`post_stall`.
    cl, cd, dcl, dcd : ndarray of float64, shape of ``a``
        Filled with the coefficients [-] and their derivatives in ``a`` [1/rad].
    """
    for i in range(a.size):
        c1, c2, c3, c4 = post_stall(a[i], ap, clp, cdp, an, cln, cdn, cdmax, krev, cdr0, model, blend)
        cl[i] = c1
        cd[i] = c2
        dcl[i] = c3
        dcd[i] = c4


@njit(cache=True, _nrt=False)
def post_stall_moment_many(a, cl, cd, ap, cmp_, clp, cdp, an, cmn, cln, cdn, cm):
    """Vectorised :func:`post_stall_moment` (used by the table builder, ``tables.py``).

    Parameters
    ----------
    a, cl, cd : ndarray of float64
        Angles of attack [rad] outside [an, ap] and the lift and drag coefficients [-] there.
    ap, cmp_, clp, cdp, an, cmn, cln, cdn : float
        As in :func:`post_stall_moment`.
    cm : ndarray of float64, shape of ``a``
        Filled with the pitching-moment coefficients [-].
    """
    for i in range(a.size):
        cm[i] = post_stall_moment(a[i], cl[i], cd[i], ap, cmp_, clp, cdp, an, cmn, cln, cdn)


# ------------------------------------------------------------------------------------------------
# the section kind's type chooses the code compiled (first contact: an analytic-only rotor compiles
# no table code)
# ------------------------------------------------------------------------------------------------
def analytic_only_kind(kind_type) -> bool:
    """Whether a section kind of numba type ``kind_type`` can only be analytic (used by the overloads
    below, which serve :func:`section_bracket` and :func:`section_eval_blended`, the small-angle
    BEMT's section calls): ``base.pack_sections`` stores the kinds of stations that are all
    analytic as int8 (tables make them int64), so the small-angle kernels compiled for such a rotor
    leave out the table code (about 4.5 s of compilation on a 2-core machine, issue 14's first
    contact). Both types run the same source; the choice is made while numba types the call.
    :func:`section_eval` (the general form, the free wake) dispatches on the kind's value and
    compiles the table code for either type: routed through an overload it was either a call per
    evaluation (the general-form solve 10 % slower) or, inlined, tripped numba's IR check.

    Parameters
    ----------
    kind_type : numba.types.Type
        The numba type of a section kind.

    Returns
    -------
    bool
        True for an int8 kind (analytic sections only).
    """
    return isinstance(kind_type, types.Integer) and kind_type.bitwidth == 8


def _bracket_by_kind(kind, params, blob, reynolds, mach):
    """The dispatch on the kind that serves :func:`section_bracket` (compiled code only)."""
    raise NotImplementedError("compiled code only")


def _blended_by_kind(kind, params, blob, alpha, reynolds, mach, has_bracket, brk, blend):
    """The dispatch on the kind that serves :func:`section_eval_blended` (compiled code only)."""
    raise NotImplementedError("compiled code only")


@overload(_bracket_by_kind, inline="always")
def _bracket_by_kind_typed(kind, params, blob, reynolds, mach):
    """Typing of :func:`_bracket_by_kind` (serves :func:`section_bracket`): no bracket for an int8
    kind, else a table's (Re, M) bracket where the kind is a table."""
    if analytic_only_kind(kind):
        def analytic(kind, params, blob, reynolds, mach):
            return False, NO_BRACKET
        return analytic

    def any_kind(kind, params, blob, reynolds, mach):
        if kind == KIND_ANALYTIC:
            return False, NO_BRACKET
        return True, table_bracket(params, blob, reynolds, mach)
    return any_kind


@overload(_blended_by_kind, inline="always")
def _blended_by_kind_typed(kind, params, blob, alpha, reynolds, mach, has_bracket, brk, blend):
    """Typing of :func:`_blended_by_kind` (serves :func:`section_eval_blended`): the analytic model
    alone for an int8 kind, else the blended table interval or the section by its kind."""
    if analytic_only_kind(kind):
        def analytic(kind, params, blob, alpha, reynolds, mach, has_bracket, brk, blend):
            cl, cd, dcl, dcd = analytic_eval(params, alpha, reynolds, mach)
            return cl, cd, dcl, dcd, NO_BLEND
        return analytic

    def any_kind(kind, params, blob, alpha, reynolds, mach, has_bracket, brk, blend):
        if has_bracket:
            if blend[0] <= alpha < blend[0] + blend[1]:
                cl, cd, dcl, dcd = blend_eval(blend, alpha)
                return cl, cd, dcl, dcd, blend
            b = table_blend(params, blob, alpha, brk)
            if b[0] <= alpha < b[0] + b[1]:
                cl, cd, dcl, dcd = blend_eval(b, alpha)
                return cl, cd, dcl, dcd, b
            cl, cd, _, dcl, dcd = table_interp(params, blob, alpha, brk, False)
            return cl, cd, dcl, dcd, NO_BLEND
        cl, cd, dcl, dcd = section_eval(kind, params, blob, alpha, reynolds, mach)
        return cl, cd, dcl, dcd, NO_BLEND
    return any_kind
