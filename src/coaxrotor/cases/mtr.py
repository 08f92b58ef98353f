"""The MTR coaxial proprotor of the paper's design studies, with the parameters the paper leaves open.

Stated in the paper ("Optimum MTR Proprotor" to "Composite Efficiency Metric"): 5 blades per rotor,
net solidity 0.129 (0.0645 per rotor), hover design CT = 0.016 at torque balance, root cut-out 0.2,
upper-wake contraction 0.82 in hover and 0.95 in axial flight, axial design point CT = 0.008 at a
tip speed ratio lambda_inf = 0.5, cruise at about 200 kt and 20,000 ft, Cl_max = 1.65 and a
root cut-out of 0.15 for the hybrid blade. The paper's Fig. 31 caption says "ideal wake
contraction assumed" for the hover design while its text twice gives 0.82 for it; 0.82 is used.

Chosen here (not stated in the paper; documented, realistic values):

* Tip speed Omega R = 206 m/s (676 ft/s), the same in hover and cruise, so that lambda_inf = 0.5
  is V = 103 m/s = 200 kt; hover tip Mach number 0.61 at sea level, helical tip Mach number 0.73
  at lambda_inf = 0.5 and 20,000 ft.
* Hover studies at ISA sea level; axial-flight studies at ISA 20,000 ft (6096 m). The
  non-dimensional results depend on the air only through the Mach number.
* Radius R = 5 m (only dimensional outputs depend on it; the Reynolds-number scaling of the drag is
  off, so the coefficients do not).
* Section (:func:`mtr_section`): lift slope 2 pi with the Prandtl-Glauert correction (the paper's
  "Glauert correction"), zero-lift angle 0, drag polar cd = 0.008 + 0.40 alpha^2 (the curvature of
  the NACA 0012 polar used by Bailey and Gessow, with a lower minimum drag for a modern section),
  Cl_max = 1.65 (the paper's "state-of-the-art airfoil") and Cl_min = -1.2 with Viterna post-stall
  lift and drag (so the lift falls after stall and the FM curves "double back", as in the paper's
  Fig. 32), and Korn/Lock drag rise for a 9 %-thick conventional section (kappa_a = 0.87; drag
  divergence Mach number 0.73 at cl = 0.5), which limits the efficiency above lambda_inf ~ 0.6-0.7.
* BEMT in the general form (phi = atan(lambda/r); the small-angle form is not trustworthy at
  lambda_inf ~ 0.5), Prandtl tip loss (Eq. 10), no swirl, 100 annuli.
* Axial-flight sweeps use r_c = 0.95 at every lambda_inf > 0 (the paper's cruise value); hover
  results use 0.82.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

from ..airfoils import AnalyticSection
from ..bemt import BEMTSettings
from ..design.ideal import tapered_chord
from ..geometry import Blade, CoaxialRotor, Rotor
from ..operating import Atmosphere, OperatingPoint

N_BLADES = 5
NET_SOLIDITY = 0.129
SOLIDITY = NET_SOLIDITY / 2.0  # per rotor
RADIUS = 5.0  # m
TIP_SPEED = 206.0  # m/s
CRUISE_ALTITUDE = 6096.0  # m (20,000 ft)
HOVER_CT = 0.016
HOVER_WAKE_CONTRACTION = 0.82
AXIAL_CT = 0.008
AXIAL_CLIMB_RATIO = 0.5
AXIAL_WAKE_CONTRACTION = 0.95
ROOT_CUTOUT = 0.2
HYBRID_ROOT_CUTOUT = 0.15
CL_MAX = 1.65
SEPARATION = 0.1 * RADIUS


def mtr_section(cl_max: float = CL_MAX) -> AnalyticSection:
    """The section model chosen for the MTR studies (see the module docstring).

    Parameters
    ----------
    cl_max : float, optional
        Maximum lift coefficient [-] (default 1.65, the paper's "state-of-the-art airfoil").

    Returns
    -------
    AnalyticSection
        2 pi lift slope with Prandtl-Glauert, cd = 0.008 + 0.40 alpha^2, Viterna post-stall, Korn drag rise.
    """
    return AnalyticSection(lift_slope=2.0 * math.pi, zero_lift_angle=0.0, d0=0.008, d1=0.0, d2=0.40,
                           cl_max=cl_max, cl_min=-1.2, stall="viterna", compressibility="prandtl-glauert",
                           drag_rise="korn", korn_kappa=0.87, thickness=0.09)


def mtr_settings(n_stations: int = 100) -> BEMTSettings:
    """BEMT settings of the MTR studies: general form (no small-angle approximation), Prandtl tip loss.

    Parameters
    ----------
    n_stations : int, optional
        Number of annuli per blade.

    Returns
    -------
    BEMTSettings
        The settings.
    """
    return BEMTSettings(form="general", tip_loss="prandtl", n_stations=n_stations)


def mtr_coaxial(root_cutout: float = ROOT_CUTOUT, taper_ratio: float = 1.0, solidity: float = SOLIDITY,
                wake_contraction: float = HOVER_WAKE_CONTRACTION, section=None) -> CoaxialRotor:
    """The MTR planform (untwisted; the designs supply the pitch): 5 blades per rotor, linear taper
    c(root cut-out)/c(tip) = ``taper_ratio`` at the given thrust-weighted solidity per rotor.

    Parameters
    ----------
    root_cutout : float, optional
        Root cut-out r_0 as a fraction of R [-] (default 0.2; the hybrid blade uses 0.15).
    taper_ratio : float, optional
        Chord at the root cut-out over chord at the tip [-] (1: untapered).
    solidity : float, optional
        Thrust-weighted solidity of one rotor [-] (default 0.0645, half the net 0.129).
    wake_contraction : float, optional
        r_c, the upper wake's radius at the lower rotor over R [-] (default 0.82, hover).
    section : optional
        Section model of both rotors; None: :func:`mtr_section`.

    Returns
    -------
    CoaxialRotor
        Upper clockwise, lower counter-clockwise, R = 5 m, separation 0.1 R.
    """
    chord = tapered_chord(RADIUS, N_BLADES, solidity, taper_ratio, root_cutout)
    sec = mtr_section() if section is None else section
    blade = Blade(radius=RADIUS, n_blades=N_BLADES, chord=chord, twist=0.0, root_cutout=root_cutout, section=sec)
    return CoaxialRotor(Rotor(blade, "clockwise"), Rotor(blade, "counterclockwise"), separation=SEPARATION,
                        wake_contraction=wake_contraction)


# the paper does not state the MTR's tip speed; 206 m/s is this project's choice (module docstring);
# the tip-speed study of ``coaxrotor reproduce`` (fig_mtr_tip_speed) repeats the axial studies at this one
ALTERNATIVE_TIP_SPEED = 240.0  # m/s


def hover_operating(tip_speed: float = TIP_SPEED) -> OperatingPoint:
    """Hover at ISA sea level, Omega R = ``tip_speed`` (default 206 m/s).

    Parameters
    ----------
    tip_speed : float, optional
        Tip speed Omega R [m/s].

    Returns
    -------
    OperatingPoint
        The hover operating point.
    """
    return OperatingPoint(tip_speed=tip_speed, atmosphere=Atmosphere.isa(0.0))


def axial_operating(climb_ratio: float, tip_speed: float = TIP_SPEED) -> OperatingPoint:
    """Axial flight at ISA 20,000 ft, Omega R = ``tip_speed`` (default 206 m/s), V = lambda_inf Omega R.

    Parameters
    ----------
    climb_ratio : float
        Tip speed ratio lambda_inf = V / (Omega R) [-].
    tip_speed : float, optional
        Tip speed Omega R [m/s].

    Returns
    -------
    OperatingPoint
        The axial-flight operating point.
    """
    return OperatingPoint(tip_speed=tip_speed, climb_speed=climb_ratio * tip_speed,
                          atmosphere=Atmosphere.isa(CRUISE_ALTITUDE))


@dataclass(frozen=True)
class MTRParameters:
    """The values above as one record (written into the CSV headers of the studies).

    Parameters
    ----------
    n_blades : int
        Blades per rotor.
    net_solidity : float
        Solidity of both rotors together [-].
    radius : float
        Rotor radius R [m].
    tip_speed : float
        Tip speed Omega R [m/s] (chosen here; the paper does not state it).
    cruise_altitude : float
        Altitude of the axial-flight studies [m].
    hover_CT : float
        Hover design thrust coefficient CTu + CTl [-].
    hover_wake_contraction : float
        r_c in hover [-].
    axial_CT : float
        Axial-flight design thrust coefficient [-].
    axial_climb_ratio : float
        Axial design tip speed ratio lambda_inf [-].
    axial_wake_contraction : float
        r_c in axial flight [-].
    root_cutout : float
        Root cut-out over R [-].
    hybrid_root_cutout : float
        Root cut-out of the hybrid blade over R [-].
    cl_max : float
        Section maximum lift coefficient [-].
    """

    n_blades: int = N_BLADES
    net_solidity: float = NET_SOLIDITY
    radius: float = RADIUS
    tip_speed: float = TIP_SPEED
    cruise_altitude: float = CRUISE_ALTITUDE
    hover_CT: float = HOVER_CT
    hover_wake_contraction: float = HOVER_WAKE_CONTRACTION
    axial_CT: float = AXIAL_CT
    axial_climb_ratio: float = AXIAL_CLIMB_RATIO
    axial_wake_contraction: float = AXIAL_WAKE_CONTRACTION
    root_cutout: float = ROOT_CUTOUT
    hybrid_root_cutout: float = HYBRID_ROOT_CUTOUT
    cl_max: float = CL_MAX

    def describe(self) -> str:
        """One line stating the parameters (the studies' CSV header).

        Returns
        -------
        str
            The description.
        """
        return (f"MTR: {self.n_blades} blades/rotor, net solidity {self.net_solidity}, R = {self.radius} m, "
                f"Omega R = {self.tip_speed} m/s, section 2 pi + Prandtl-Glauert, cd = 0.008 + 0.4 alpha^2, "
                f"Cl_max {self.cl_max} (Viterna post-stall), Korn drag rise (t/c 0.09, kappa_a 0.87); hover ISA "
                f"sea level, axial ISA {self.cruise_altitude:.0f} m; general-form BEMT, Prandtl tip loss")


@lru_cache(maxsize=None)
def hybrid(taper_ratio: float = 1.0, root_cutout: float = HYBRID_ROOT_CUTOUT, weight: float = 0.5,
           settings: BEMTSettings | None = None):
    """The paper's hybrid blade for an MTR planform: ``weight`` x the hover ideal (CT 0.016, r_c 0.82,
    sea level) + (1 - weight) x the axial ideal (CT 0.008, lambda_inf 0.5, r_c 0.95, 20,000 ft), both
    designed with the attached-flow lift curve for this planform. Memoised: the two inverse designs
    run once per set of arguments.

    Parameters
    ----------
    taper_ratio : float, optional
        Root-to-tip chord ratio of the planform [-].
    root_cutout : float, optional
        Root cut-out over R [-] (default 0.15, the paper's hybrid blade).
    weight : float, optional
        Weight w of the hover ideal's pitch [-] (the paper: 0.5).
    settings : BEMTSettings, optional
        BEMT settings of the two designs; None: :func:`mtr_settings`.

    Returns
    -------
    tuple
        (hybrid, hover ideal, axial ideal): a :class:`~coaxrotor.design.ideal.HybridDesign` and two
        :class:`~coaxrotor.design.ideal.IdealCoaxialDesign`.
    """
    from ..design.ideal import hybrid_design, ideal_coaxial

    st = mtr_settings() if settings is None else settings
    base = mtr_coaxial(root_cutout, taper_ratio)
    hd = ideal_coaxial(base, hover_operating(), HOVER_CT, "torque-balance", HOVER_WAKE_CONTRACTION, st,
                       design_lift="linear")
    ad = ideal_coaxial(base, axial_operating(AXIAL_CLIMB_RATIO), AXIAL_CT, "torque-balance", AXIAL_WAKE_CONTRACTION,
                       st, design_lift="linear")
    return hybrid_design(hd, ad, weight, HOVER_WAKE_CONTRACTION), hd, ad


def two_point_conditions(hover_weight: float = 0.15):
    """The paper's two design points as optimiser conditions: hover FM (Eq. 30) at CT = 0.016 and
    cruise propulsive efficiency (Eq. 31) at CT = 0.008, lambda_inf = 0.5 (weights w, 1 - w).

    Parameters
    ----------
    hover_weight : float, optional
        Weight w of the hover condition [-]; the cruise condition gets 1 - w.

    Returns
    -------
    tuple of DesignCondition
        (hover, cruise).
    """
    from ..design.optimize import DesignCondition

    return (DesignCondition("hover", HOVER_CT, hover_operating(), "FM", hover_weight, HOVER_WAKE_CONTRACTION),
            DesignCondition("cruise", AXIAL_CT, axial_operating(AXIAL_CLIMB_RATIO), "eta", 1.0 - hover_weight,
                            AXIAL_WAKE_CONTRACTION))
