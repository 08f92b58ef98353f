"""Analytic section model: linear lift with stall, quadratic drag polar, Reynolds and Mach effects.

The paper's baseline (Leishman & Ananthan 2006, BEMT section) is a linear lift curve
Cl = Cl_alpha (alpha - alpha_0) with Cl_alpha = 2 pi and a constant Cd0 = 0.011:
``AnalyticSection()`` with defaults is exactly that (no stall clip is reached below Cl_max = 10).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .._validation import InputError, choice, finite_float, in_range, non_negative, positive
from .base import (
    KIND_ANALYTIC,
    N_PARAMS,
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
    P_THICKNESS,
    CompiledSection,
    SectionCoefficients,
)

STALL_MODELS = ("clip", "viterna", "flat-plate")
COMPRESSIBILITY_MODELS = ("none", "prandtl-glauert", "karman-tsien")
DRAG_RISE_MODELS = ("none", "korn")
MAX_STALL_ANGLE = math.radians(60.0)


@dataclass(frozen=True)
class AnalyticSection:
    """Linear-lift section with a quadratic drag polar, stall, and Reynolds and Mach effects.

    Attached flow (alpha_e = alpha - alpha_0, alpha folded into [-pi, pi)):
        cl = K(Cl_alpha alpha_e, M),  cd = (d0 + d1 alpha_e + d2 alpha_e^2) (Re_ref / Re)^n,
        cm = cm0,
    with K the compressibility correction of the lift:

    * ``"none"``: K(x) = x;
    * ``"prandtl-glauert"``: K(x) = x / beta, beta = sqrt(1 - M^2) (Glauert 1928);
    * ``"karman-tsien"``: the Karman-Tsien rule Cp = Cp0 / (beta + M^2/(1+beta) Cp0/2) (von Karman
      1941) applied to both surfaces of a thin, uniformly loaded section, which gives
      K(x) = x beta / (beta^2 - q^2), q = M^2 x / (4 (1 + beta)): odd in x, equal to
      Prandtl-Glauert for small lift, larger at high lift (see ``kernels.compressible_lift``).

    The Mach number in K and in the drag rise is capped at ``mach_cap`` (< 1).

    Stall (the lift reaches ``cl_max`` at alpha_s+ and ``cl_min`` at alpha_s-, both moving with Mach
    number through K):

    * ``"clip"``: cl held at Cl_max / Cl_min, drag polar continued (the paper's model);
    * ``"viterna"``: Viterna-Corrigan extrapolation (NASA CP-2230, 1982) matched in value at the
      stall points, flat-plate drag ``cd_max`` at 90 deg, then, as in NREL's AirfoilPrep, the
      lift reflected about 90 deg and scaled by ``reverse_lift_factor`` (0.7) up to 180 deg - alpha_s,
      and a reverse-flow linear lift through zero at 180 deg (drag returning to d0 there). The
      negative side mirrors the positive one, so a symmetric section (alpha_0 = 0,
      cl_min = -cl_max) has an odd cl and an even cd over the whole circle, and every coefficient
      is continuous including across +-180 deg;
    * ``"flat-plate"``: flat-plate normal-force model cl = cd_max sin a cos a,
      cd = d0 + cd_max sin^2 a (Hoerner, Fluid-Dynamic Lift, 1985), blended from the stall point
      over ``stall_blend`` radians with a smoothstep (continuous).

    Post-stall pitching moment: a flat-plate normal force with the centre of pressure moving from
    the quarter chord (0 deg) to mid-chord (90 deg) and the 3/4 chord (180 deg), matched to cm0 at
    the stall points (``kernels.post_stall_moment``).

    Drag rise (``drag_rise="korn"``): Korn's relation generalised by Mason (Configuration
    Aerodynamics, Sect. 7.5.2), M_dd = kappa_a - |cl|/10 - t/c, with Lock's law
    cd_w = 20 (M - M_cr)^4 above M_cr = M_dd - (0.1/80)^(1/3) (so dcd/dM = 0.1 at M_dd).

    Reynolds number: the drag polar scales as (Re_ref / Re)^n (n = 0.2 for a turbulent boundary
    layer, flat-plate skin friction; 0.5 laminar); ``reynolds_ref = 0`` (default) disables it, as
    does a Reynolds number <= 0 or None.

    Parameters
    ----------
    lift_slope : float, optional
        Cl_alpha at low Mach [1/rad]; default 2 pi (thin-airfoil theory, the paper's value).
    zero_lift_angle : float, optional
        alpha_0 [rad] (default 0).
    d0 : float, optional
        Drag polar constant Cd0 [-] (default 0.011, the paper's).
    d1 : float, optional
        Drag polar linear coefficient [1/rad] (default 0).
    d2 : float, optional
        Drag polar quadratic coefficient [1/rad^2] (>= 0; default 0).
    cl_max : float, optional
        Positive stall limit of the lift coefficient [-] (default 10: no stall).
    cl_min : float, optional
        Negative stall limit [-] (default -10).
    stall : str, optional
        ``"clip"`` (default), ``"viterna"`` or ``"flat-plate"``.
    cd_max : float, optional
        Flat-plate drag at 90 deg for the post-stall models [-] (1.1 + 0.018 AR after Viterna for a
        blade of aspect ratio AR; about 2 for an infinite plate; default 1.3).
    reverse_lift_factor : float, optional
        Lift scaling in reverse flow, beyond 90 deg [-] (AirfoilPrep uses 0.7, the default).
    stall_blend : float, optional
        Blend width of the flat-plate post-stall model [rad] (default 10 deg).
    compressibility : str, optional
        ``"none"`` (default), ``"prandtl-glauert"`` or ``"karman-tsien"``.
    mach_cap : float, optional
        Mach number cap (< 1) of the compressibility and drag-rise models (default 0.95).
    drag_rise : str, optional
        ``"none"`` (default) or ``"korn"``.
    korn_kappa : float, optional
        Korn's technology factor kappa_a [-] (0.87 conventional sections, the default; 0.95 supercritical).
    thickness : float, optional
        t/c [-], used by the drag-rise model (default 0.12).
    reynolds_ref : float, optional
        Reference Reynolds number of the drag polar's scaling (default 0: no scaling).
    reynolds_exponent : float, optional
        Exponent n of (Re_ref / Re)^n (default 0.2, turbulent).
    cm0 : float, optional
        Quarter-chord pitching moment coefficient in attached flow [-] (default 0).
    """

    lift_slope: float = 2.0 * math.pi
    zero_lift_angle: float = 0.0
    d0: float = 0.011
    d1: float = 0.0
    d2: float = 0.0
    cl_max: float = 10.0
    cl_min: float = -10.0
    stall: str = "clip"
    cd_max: float = 1.3
    reverse_lift_factor: float = 0.7
    stall_blend: float = math.radians(10.0)
    compressibility: str = "none"
    mach_cap: float = 0.95
    drag_rise: str = "none"
    korn_kappa: float = 0.87
    thickness: float = 0.12
    reynolds_ref: float = 0.0
    reynolds_exponent: float = 0.2
    cm0: float = 0.0

    def __post_init__(self):
        positive("lift_slope", self.lift_slope)
        in_range("zero_lift_angle", self.zero_lift_angle, -0.5, 0.5)
        finite_float("d0", self.d0)
        finite_float("d1", self.d1)
        finite_float("d2", self.d2)
        if self.d0 < 0:
            raise InputError("d0", self.d0, "a drag coefficient >= 0")
        if self.d2 < 0:
            raise InputError("d2", self.d2, "a drag-polar curvature >= 0 (drag must not fall with incidence)")
        finite_float("cl_max", self.cl_max)
        finite_float("cl_min", self.cl_min)
        if not self.cl_max > 0.0:
            raise InputError("cl_max", self.cl_max, "a positive maximum lift coefficient")
        if not self.cl_min < 0.0:
            raise InputError("cl_min", self.cl_min, "a negative minimum lift coefficient")
        choice("stall", self.stall, STALL_MODELS)
        positive("cd_max", self.cd_max)
        in_range("reverse_lift_factor", self.reverse_lift_factor, 0.0, 1.0)
        in_range("stall_blend", self.stall_blend, 0.0, math.radians(45.0), low_open=True)
        choice("compressibility", self.compressibility, COMPRESSIBILITY_MODELS)
        in_range("mach_cap", self.mach_cap, 0.0, 1.0, low_open=True, high_open=True)
        choice("drag_rise", self.drag_rise, DRAG_RISE_MODELS)
        in_range("korn_kappa", self.korn_kappa, 0.5, 1.2)
        in_range("thickness", self.thickness, 0.0, 0.5)
        non_negative("reynolds_ref", self.reynolds_ref)
        # the attached drag polar d0 + d1 a + d2 a^2 must not go negative over the attached range
        lo, hi = self.cl_min / self.lift_slope, self.cl_max / self.lift_slope
        cands = [lo, hi] + ([min(max(-self.d1 / (2 * self.d2), lo), hi)] if self.d2 > 0 else [])
        worst = min(cands, key=lambda a: self.d0 + self.d1 * a + self.d2 * a * a)
        cd_min = self.d0 + self.d1 * worst + self.d2 * worst * worst
        if cd_min < 0.0:
            raise InputError("d1", self.d1, f"a drag polar d0 + d1 alpha + d2 alpha^2 that stays >= 0 in the attached "
                             f"range (it reaches {cd_min:.4g} at alpha = {math.degrees(worst):.2f} deg)")
        in_range("reynolds_exponent", self.reynolds_exponent, 0.0, 1.0)
        finite_float("cm0", self.cm0)
        if self.stall != "clip":
            a_pos = self.zero_lift_angle + self.cl_max / self.lift_slope
            a_neg = self.zero_lift_angle + self.cl_min / self.lift_slope
            if a_pos > MAX_STALL_ANGLE or a_neg < -MAX_STALL_ANGLE:
                raise InputError(
                    "cl_max/cl_min",
                    (self.cl_max, self.cl_min),
                    f"stall angles within +-60 deg for stall={self.stall!r} (they are "
                    f"{math.degrees(a_neg):.1f} and {math.degrees(a_pos):.1f} deg with lift_slope = "
                    f"{self.lift_slope:.4g}/rad); lower cl_max/cl_min or use stall='clip'",
                )

    def compile(self) -> CompiledSection:
        """Return the section packed for the compiled kernels (``KIND_ANALYTIC``, its parameters)."""
        p = np.zeros(N_PARAMS)
        p[P_CLA] = self.lift_slope
        p[P_ALPHA0] = self.zero_lift_angle
        p[P_D0] = self.d0
        p[P_D1] = self.d1
        p[P_D2] = self.d2
        p[P_CLMAX] = self.cl_max
        p[P_CLMIN] = self.cl_min
        p[P_STALL] = STALL_MODELS.index(self.stall)
        p[P_COMPRESS] = COMPRESSIBILITY_MODELS.index(self.compressibility)
        p[P_MACH_CAP] = self.mach_cap
        p[P_DRAG_RISE] = DRAG_RISE_MODELS.index(self.drag_rise)
        p[P_KORN_KA] = self.korn_kappa
        p[P_THICKNESS] = self.thickness
        p[P_CD_MAX] = self.cd_max
        p[P_RE_REF] = self.reynolds_ref
        p[P_RE_EXP] = self.reynolds_exponent
        p[P_CM0] = self.cm0
        p[P_REV_LIFT] = self.reverse_lift_factor
        p[P_STALL_BLEND] = self.stall_blend
        return CompiledSection(KIND_ANALYTIC, p, np.zeros(0))

    def evaluate(self, alpha, reynolds=None, mach=None) -> SectionCoefficients:
        """Return the coefficients at ``alpha``, Reynolds and Mach number (broadcast).

        Parameters
        ----------
        alpha : array_like
            Angle of attack [rad] (any angle).
        reynolds : array_like, optional
            Chord Reynolds number [-] (None: no Reynolds scaling).
        mach : array_like, optional
            Mach number [-] (None: 0).

        Returns
        -------
        SectionCoefficients
            cl, cd, cm [-].
        """
        from .kernels import evaluate_compiled_full

        cl, cd, cm, _, _ = evaluate_compiled_full(self.compile(), alpha, reynolds, mach)
        return SectionCoefficients(cl=cl, cd=cd, cm=cm)

    def derivatives(self, alpha, reynolds=None, mach=None) -> tuple[np.ndarray, np.ndarray]:
        """Return (dcl/dalpha, dcd/dalpha) [1/rad] as the compiled kernels see them.

        Parameters
        ----------
        alpha : array_like
            Angle of attack [rad] (any angle).
        reynolds : array_like, optional
            Chord Reynolds number [-] (None: no Reynolds scaling).
        mach : array_like, optional
            Mach number [-] (None: 0).
        """
        from .kernels import evaluate_compiled_full

        _, _, _, dcl, dcd = evaluate_compiled_full(self.compile(), alpha, reynolds, mach)
        return dcl, dcd

    def linear_lift(self) -> tuple[float, float]:
        """Return (lift slope [1/rad], zero-lift angle [rad]) of the attached-flow range at low Mach.

        Used for initial guesses and for the paper's closed-form inflow (Eq. 15).
        """
        return self.lift_slope, self.zero_lift_angle

    def stall_angles(self, mach: float = 0.0) -> tuple[float, float]:
        """Return (alpha_s+, alpha_s-) [rad] where the lift reaches cl_max and cl_min at Mach number ``mach``.

        Parameters
        ----------
        mach : float, optional
            Mach number [-] (default 0).
        """
        from .kernels import _analytic_stall_angles

        return tuple(float(x) for x in _analytic_stall_angles(self.compile().params, float(mach)))
