"""Single-rotor and coaxial BEMT at fixed collective (Leishman & Ananthan 2006, Eqs. 4-19).

The public functions take validated inputs (geometry, operating point, collectives in radians)
and return frozen results; the per-station work is done in compiled kernels (``kernels.py``).
A rotor is discretised once into a :class:`PreparedRotor`; trims and sweeps reuse it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from .._validation import InputError, choice, finite_float, in_range, positive_int
from ..airfoils import pack_sections
from ..geometry import CoaxialRotor, Rotor
from ..operating import OperatingPoint
from ..results import CoaxialResult, Normalisation, RotorResult, energy_check, station_summary_message
from . import kernels as K

FORMS = ("small-angle", "general")
LOSS_MODELS = ("prandtl", "prandtl-sine", "prandtl-tan", "none")
LOWER_INFLOW_MODELS = ("streamtube", "same-radius", "disk-average", "developed")
LOWER_SWIRL_MODELS = ("slipstream", "none")
UPPER_INFLOW_MODELS = ("isolated", "lower-induced")
HIGH_THRUST_MODELS = ("buhl", "none")
SPACINGS = ("uniform", "cosine")
_LOSS_CODES = {"prandtl": K.LOSS_PRANDTL, "prandtl-sine": K.LOSS_PRANDTL_SINE, "prandtl-tan": K.LOSS_PRANDTL_TAN,
               "none": K.LOSS_NONE}


@dataclass(frozen=True)
class BEMTSettings:
    """Numerical and physical options of the BEMT (the defaults are the paper's model).

    The named combinations are the presets of :mod:`coaxrotor.bemt.presets`
    (:func:`~coaxrotor.bemt.bemt_preset`); docs/theory.md, "Coaxial BEMT", describes each option.

    Parameters
    ----------
    form : {"small-angle", "general"}, optional
        "small-angle" (default; the paper's Eqs. 12-19: phi = lambda/r, thrust from cl only, exact
        for the paper's cases) or "general" (phi = atan(lambda / (r (1 - a'))), lift and drag
        resolved through phi; needed for proprotors in axial flight).
    tip_loss : {"prandtl", "prandtl-sine", "prandtl-tan", "none"}, optional
        Tip-loss factor F: "prandtl" (default; Eqs. 9-10, f = (Nb/2)(1 - r)/(r phi)),
        "prandtl-sine" (the propeller form with sin(phi) in place of phi), "prandtl-tan" (tan(phi):
        the wake advance ratio form of XROTOR/QPROP) or "none".
    root_loss : {"none", "prandtl", "prandtl-sine", "prandtl-tan"}, optional
        Root-loss factor (default "none"), the tip forms with (r - r_0)/r_0 in place of (1 - r)/r.
    swirl : bool, optional
        Tangential induction (general form only): each annulus' angular momentum balance (default
        False).
    high_thrust : {"buhl", "none"}, optional
        "buhl" (default; Buhl's 2005 empirical thrust where an annulus slows the arriving flow by
        more than 40%, the turbulent-wake state of a windmilling rotor; general form) or "none"
        (momentum theory everywhere; such stations are flagged). The small-angle form always flags
        them (the paper's momentum theory).
    lower_inflow : {"streamtube", "same-radius", "disk-average", "developed"}, optional
        How the upper slipstream reaches the lower rotor (Eqs. 18-19): "streamtube" (default, the
        choice of docs/theory.md, inside the geometry's r_c), "same-radius", "disk-average"
        (comparison variants) or "developed" (mass-conserving developed slipstream: the induced
        velocity grown with the separation as behind an actuator disk, the contraction following
        from streamtube continuity; see ``kernels.lower_incoming``).
    lower_swirl : {"slipstream", "none"}, optional
        "slipstream" (default; the upper rotor's swirl reaches the lower rotor, angular momentum
        conserved per streamtube; active with ``swirl``) or "none" (the former core's assumption).
    upper_inflow : {"isolated", "lower-induced"}, optional
        "isolated" (default; the paper: the upper rotor is unaffected by the lower) or
        "lower-induced" (beyond the paper: the lower rotor's wake, as nested semi-infinite vortex
        cylinders, induces inflow at the upper rotor a distance ``separation`` upstream; see
        ``coaxrotor.bemt.interference``). The two rotors are then solved by a fixed-point iteration.
    n_stations : int, optional
        Number of annuli (midpoint rule; default 100, at least 4); the paper asks for at least 100.
    spacing : {"uniform", "cosine"}, optional
        Annulus spacing (default "uniform"; "cosine" clusters the annuli towards the tip).
    tolerance : float, optional
        Per-station residual tolerance [-] (default 1e-12, in [1e-16, 1e-3]), relative to 1% of the
        annulus' thrust gradient at cl = 1, 0.01 (sigma/2) r^2 (Newton converges quadratically, so
        the inflow error is usually far smaller).
    max_iterations : int, optional
        Most iterations of one station's solve (default 60); a station that has not converged by
        then is flagged "not converged".
    """

    form: str = "small-angle"
    tip_loss: str = "prandtl"
    root_loss: str = "none"
    swirl: bool = False
    high_thrust: str = "buhl"
    lower_inflow: str = "streamtube"
    lower_swirl: str = "slipstream"
    upper_inflow: str = "isolated"
    n_stations: int = 100
    spacing: str = "uniform"
    tolerance: float = 1e-12
    max_iterations: int = 60

    def __post_init__(self):
        choice("form", self.form, FORMS)
        choice("tip_loss", self.tip_loss, LOSS_MODELS)
        choice("root_loss", self.root_loss, LOSS_MODELS)
        if not isinstance(self.swirl, (bool, np.bool_)):
            raise InputError("swirl", self.swirl, "true or false")
        if self.swirl and self.form != "general":
            raise InputError("swirl", self.swirl, "false with form='small-angle' (swirl needs the general form)")
        choice("high_thrust", self.high_thrust, HIGH_THRUST_MODELS)
        choice("lower_inflow", self.lower_inflow, LOWER_INFLOW_MODELS)
        choice("lower_swirl", self.lower_swirl, LOWER_SWIRL_MODELS)
        choice("upper_inflow", self.upper_inflow, UPPER_INFLOW_MODELS)
        n = positive_int("n_stations", self.n_stations)
        if n < 4:
            raise InputError("n_stations", n, "at least 4 stations")
        choice("spacing", self.spacing, SPACINGS)
        in_range("tolerance", self.tolerance, 1e-16, 1e-3)
        positive_int("max_iterations", self.max_iterations)

    @cached_property
    def _codes(self):
        """(form, tip loss, root loss, swirl, lower inflow, high thrust, lower swirl) kernel codes."""
        return (
            K.FORM_SMALL_ANGLE if self.form == "small-angle" else K.FORM_GENERAL,
            _LOSS_CODES[self.tip_loss],
            _LOSS_CODES[self.root_loss],
            1 if self.swirl else 0,
            LOWER_INFLOW_MODELS.index(self.lower_inflow),
            K.HT_BUHL if self.high_thrust == "buhl" else K.HT_NONE,
            bool(self.swirl and self.lower_swirl == "slipstream"),
        )


@dataclass(frozen=True, eq=False)
class PreparedRotor:
    """A rotor discretised into annuli, with its sections packed for the kernels.

    Made by :func:`prepare_rotor` (the arrays are read-only); radii are r = y / R.

    Parameters
    ----------
    rotor : Rotor
        The rotor discretised.
    r : numpy.ndarray
        Annulus midpoints r [-], from the root cutout to the tip.
    dr : numpy.ndarray
        Annulus widths dr [-] (they sum to 1 - r_0).
    chord : numpy.ndarray
        Chord c at each station [m].
    sigma : numpy.ndarray
        Local solidity N_b c / (pi R) [-] at each station.
    twist : numpy.ndarray
        Blade twist at each station [rad] (pitch = collective + twist).
    kinds : numpy.ndarray
        Section model code of each station (``coaxrotor.airfoils.base.KIND_*``).
    params : numpy.ndarray
        Packed section parameters, one row per station (:func:`coaxrotor.airfoils.pack_sections`),
        with each section's linear lift slope [1/rad] and zero-lift angle [rad] for Eq. 15's start.
    blob : numpy.ndarray
        The stations' section tables, packed into one array.
    n_stations : int
        Number of annuli (``BEMTSettings.n_stations``).
    spacing : str
        "uniform" or "cosine" (``BEMTSettings.spacing``).
    sections : tuple, optional
        The section model of each station.
    """

    rotor: Rotor
    r: np.ndarray
    dr: np.ndarray
    chord: np.ndarray  # [m]
    sigma: np.ndarray  # local solidity N_b c / (pi R)
    twist: np.ndarray  # [rad]
    kinds: np.ndarray
    params: np.ndarray
    blob: np.ndarray
    n_stations: int
    spacing: str
    sections: tuple = ()  # the section model of each station

    @property
    def radius(self) -> float:
        """Tip radius R [m]."""
        return self.rotor.radius

    @property
    def n_blades(self) -> int:
        """Number of blades N_b."""
        return self.rotor.n_blades

    @property
    def root_cutout(self) -> float:
        """Root cutout r_0 = y_0 / R [-]."""
        return self.rotor.blade.root_cutout

    @property
    def solidity(self) -> float:
        """The rotor's solidity sigma [-] (``Rotor.solidity``: thrust-weighted for a tapered blade)."""
        return self._solidity

    def __post_init__(self):
        object.__setattr__(self, "_solidity", self.rotor.solidity)
        object.__setattr__(self, "_has_tables", bool(np.any(self.kinds != 0)))
        # constant kernel inputs, made once (a solve's Python overhead is part of its cost). They stay
        # writable like the per-call arrays they stand in for (a warm-start guess, an incoming swirl):
        # numba compiles a read-only array as another type, so read-only constants made the station
        # kernel compile four versions instead of one. The kernel only reads them.
        n = self.r.size
        for name, value in (("no_guess", np.full(n, K.NO_GUESS)), ("zeros", np.zeros(n))):
            object.__setattr__(self, name, value)
        object.__setattr__(self, "_norms", {})
        object.__setattr__(self, "_brackets", {})

    def brackets_for(self, air: "RotorAir") -> np.ndarray:
        """The tables' (Re, M) brackets of every station at ``air`` (``kernels.station_brackets``),
        kept per tip speed and air: what the small-angle form holds fixed at a station, found once
        for a trim's passes, a batch's points and repeated solves instead of once per solve.
        A rotor without tables gets ``kernels.NO_BRACKETS`` (nothing to find).

        Parameters
        ----------
        air : RotorAir
            Tip speed and air of this rotor.

        Returns
        -------
        numpy.ndarray
            (kernels.N_BRACKET, n) rows, or no columns.
        """
        if not self._has_tables:
            return K.NO_BRACKETS
        key = (air.tip_speed, air.density, air.viscosity, air.sound)
        b = self._brackets.get(key)
        if b is None:
            b = np.empty((K.N_BRACKET, self.r.size))
            K.station_brackets(self.r, self.chord, self.kinds, self.params, self.blob, air.tip_speed, air.density,
                               air.viscosity, air.sound, b)
            _keep(self._brackets, key, b)
        return b

    def air_for(self, operating: "OperatingPoint") -> "RotorAir":
        """``RotorAir(operating, radius)``, kept for the operating point last asked for (an
        OperatingPoint is immutable, so the same object gives the same air).

        Parameters
        ----------
        operating : OperatingPoint
            Rotor speed, climb speed and air.

        Returns
        -------
        RotorAir
            This rotor's tip speed, air and climb ratio.
        """
        last = self.__dict__.get("_last_air")
        if last is not None and last[0] is operating:
            return last[1]
        air = RotorAir(operating, self.radius)
        object.__setattr__(self, "_last_air", (operating, air))
        return air

    def normalisation(self, air: "RotorAir") -> Normalisation:
        """The coefficients' basis of this rotor at ``air`` (cached per tip speed and density).

        Parameters
        ----------
        air : RotorAir
            Tip speed and density of this rotor.

        Returns
        -------
        Normalisation
            Disk area pi R^2 [m^2], tip speed [m/s], density [kg/m^3] and radius [m].
        """
        key = (air.tip_speed, air.density)
        norm = self._norms.get(key)
        if norm is None:
            norm = _keep(self._norms, key, Normalisation(self.rotor.disk_area, air.tip_speed, air.density, self.radius))
        return norm

    def check_section_range(self, reynolds, mach) -> None:
        """Warn (once per table, from coaxrotor.airfoils) where stations ask a tabulated section
        for Mach or Reynolds numbers outside its table (the kernels extrapolate silently).

        Parameters
        ----------
        reynolds : numpy.ndarray
            Reynolds number at each station [-].
        mach : numpy.ndarray
            Mach number at each station [-].
        """
        if not self._has_tables:
            return
        # the check itself is Python (tens of microseconds); repeat it only for new ranges
        re_lo, re_hi, m_lo, m_hi = K.station_ranges(np.ascontiguousarray(reynolds, dtype=np.float64),
                                                    np.ascontiguousarray(mach, dtype=np.float64))
        key = (round(math.log10(max(re_lo, 1.0)), 2), round(math.log10(max(re_hi, 1.0)), 2),
               round(m_lo, 3), round(m_hi, 3))
        seen = self.__dict__.setdefault("_ranges_checked", set())
        if key in seen:
            return
        seen.add(key)
        from ..airfoils.base import check_operating_range

        check_operating_range(list(self.sections), reynolds, mach)


KEPT_PER_ROTOR = 64  # values a prepared rotor keeps per air (normalisations, table brackets) before it forgets


def _keep(store: dict, key, value):
    """Store ``value`` under ``key`` in one of a prepared rotor's per-air caches, emptied first where
    it holds more than :data:`KEPT_PER_ROTOR` entries (a long sweep over tip speeds must not grow
    it without bound). Returns ``value``."""
    if len(store) > KEPT_PER_ROTOR:
        store.clear()
    store[key] = value
    return value


def annuli(root_cutout: float, n: int, spacing: str = "uniform") -> tuple[np.ndarray, np.ndarray]:
    """Midpoints and widths of n annuli from the root cutout to the tip (the midpoint rule of
    Eqs. 16-17).

    Parameters
    ----------
    root_cutout : float
        Root cutout r_0 [-] (the first annulus' inner edge).
    n : int
        Number of annuli.
    spacing : {"uniform", "cosine"}, optional
        "uniform" (default) or "cosine" (edges r_0 + (1 - r_0) sin(pi t / 2), clustered towards
        the tip).

    Returns
    -------
    tuple of numpy.ndarray
        Midpoints r [-] and widths dr [-], n of each.
    """
    if spacing == "uniform":
        edges = np.linspace(root_cutout, 1.0, n + 1)
    else:
        t = np.linspace(0.0, 1.0, n + 1)
        edges = root_cutout + (1.0 - root_cutout) * np.sin(0.5 * math.pi * t)
    return 0.5 * (edges[1:] + edges[:-1]), np.diff(edges)


_PREPARED: dict = {}  # (id(input), n_stations, spacing) -> (input, prepared): inputs are frozen
_PREPARED_MAX = 16


def _remember(obj, settings, make):
    """The prepared form of a frozen input, made once per (object, n_stations, spacing): a sweep or
    a series of trims of one rotor then pays the discretisation (sections per station) once. The
    input is held with its entry, so its id cannot be reused while the entry lives."""
    key = (id(obj), settings.n_stations, settings.spacing)
    hit = _PREPARED.get(key)
    if hit is not None and hit[0] is obj:
        return hit[1]
    prepared = make()
    if len(_PREPARED) >= _PREPARED_MAX:
        _PREPARED.pop(next(iter(_PREPARED)))
    _PREPARED[key] = (obj, prepared)
    return prepared


def prepare_rotor(rotor: Rotor, settings: BEMTSettings = BEMTSettings()) -> PreparedRotor:
    """Discretise a rotor for the BEMT kernels (made once per rotor, station count and spacing).

    Parameters
    ----------
    rotor : Rotor or PreparedRotor
        The rotor; a prepared rotor is returned as it is where its stations match ``settings``.
    settings : BEMTSettings, optional
        Its ``n_stations`` and ``spacing`` are used (default 100 uniform annuli).

    Returns
    -------
    PreparedRotor
        Stations, chords, solidities, twist and packed sections.
    """
    if isinstance(rotor, PreparedRotor):
        if rotor.n_stations == settings.n_stations and rotor.spacing == settings.spacing:
            return rotor
        rotor = rotor.rotor
    if not isinstance(rotor, Rotor):
        raise InputError("rotor", rotor, "a coaxrotor.Rotor")
    return _remember(rotor, settings, lambda: _prepare_rotor(rotor, settings))


def _prepare_rotor(rotor: Rotor, settings: BEMTSettings) -> PreparedRotor:
    blade = rotor.blade
    r, dr = annuli(blade.root_cutout, settings.n_stations, settings.spacing)
    chord = blade.chord_at(r)
    sigma = blade.n_blades * chord / (math.pi * blade.radius)
    twist = blade.twist_at(r)
    models = tuple(blade.section_at(float(x)) for x in r)
    kinds, params, blob = pack_sections([m.compile() for m in models])
    from ..airfoils.base import P_GUESS_ALPHA0, P_GUESS_SLOPE

    for j, m in enumerate(models):
        slope, alpha0 = m.linear_lift()
        params[j, P_GUESS_SLOPE] = slope
        params[j, P_GUESS_ALPHA0] = alpha0
    for a in (r, dr, chord, sigma, twist, kinds, params, blob):
        a.setflags(write=False)
    return PreparedRotor(rotor, r, dr, chord, sigma, twist, kinds, params, blob, settings.n_stations, settings.spacing,
                         models)


def _as_angle(name: str, value) -> float:
    if type(value) is float and -_HALF_PI <= value <= _HALF_PI:  # the common case, without the checks' calls
        return value
    return in_range(name, value, -_HALF_PI, _HALF_PI)


_HALF_PI = math.pi / 2


class RotorAir:
    """Operating quantities resolved for one rotor radius: tip speed [m/s], density [kg/m^3],
    viscosity [Pa s], speed of sound ``sound`` [m/s], the climb ratio V_c / (Omega R) [-] and
    ``lower_speed_ratio`` s = Omega_l / Omega_u [-]. Part of the station-level API
    (:func:`solve_stations`, :func:`rotor_result`) that the trims, the optimum design and the
    contra-rotating propeller model build on.

    Parameters
    ----------
    operating : OperatingPoint
        Rotor speed (of the upper rotor of a coaxial), climb speed and air.
    radius : float
        Tip radius R [m].
    """

    __slots__ = ("tip_speed", "density", "viscosity", "sound", "climb_ratio", "lower_speed_ratio", "_lower")

    def __init__(self, operating: OperatingPoint, radius: float):
        if not isinstance(operating, OperatingPoint):
            raise InputError("operating", operating, "a coaxrotor.OperatingPoint")
        self.tip_speed = operating.tip_speed_for(radius)
        self.density = operating.atmosphere.density
        self.viscosity = operating.atmosphere.viscosity
        self.sound = operating.atmosphere.speed_of_sound
        self.climb_ratio = operating.climb_speed / self.tip_speed
        self.lower_speed_ratio = operating.lower_speed_ratio
        self._lower = self if self.lower_speed_ratio == 1.0 else None
        if self.lower_speed_ratio > 1.0 and self.tip_speed * self.lower_speed_ratio > operating.max_tip_mach * self.sound:
            # (OperatingPoint checks this where it knows the tip speed; given a rotor speed, here)
            v = self.tip_speed * self.lower_speed_ratio
            raise InputError("operating.lower_speed_ratio", self.lower_speed_ratio,
                             f"a lower-rotor tip speed of at most Mach {operating.max_tip_mach:g} (got {v:.4g} m/s, Mach "
                             f"{v / self.sound:.3g}; set max_tip_mach to allow more)")

    def for_lower(self) -> "RotorAir":
        """The lower rotor's air of a coaxial: this one, or where the rotors run at different speeds
        (``lower_speed_ratio`` s = Omega_l / Omega_u) the same air at the tip speed s Omega R and
        climb ratio V_c / (s Omega R). The lower rotor's stations and coefficients are then in its own
        tip-speed units; the coaxial solver converts the velocities between the rotors (a velocity
        u in the upper rotor's units is u / s in the lower's).

        Returns
        -------
        RotorAir
            The lower rotor's air (``self`` at s = 1), with its own ``lower_speed_ratio`` 1.
        """
        if self._lower is None:
            low = object.__new__(RotorAir)
            low.tip_speed = self.tip_speed * self.lower_speed_ratio
            low.density, low.viscosity, low.sound = self.density, self.viscosity, self.sound
            low.climb_ratio = self.climb_ratio / self.lower_speed_ratio
            low.lower_speed_ratio = 1.0
            low._lower = low
            self._lower = low
        return self._lower


def solve_stations(prep: PreparedRotor, air: RotorAir, theta: np.ndarray, lam_in: np.ndarray, settings: BEMTSettings,
                   lam_guess: np.ndarray | None = None, vt_in: np.ndarray | None = None) -> np.ndarray:
    """Solve every annulus of a prepared rotor (Eq. 13 with F, Eqs. 9-10) at blade pitch ``theta``
    [rad, per station] with the axial ``lam_in`` and tangential ``vt_in`` (default 0; positive
    against the blades' motion) velocities arriving at each station, in Omega R units;
    ``lam_guess`` warm-starts the per-station iterations (a previous solution). Returns the raw
    station rows ``(kernels.N_OUT, n_stations)`` (rows ``kernels.O_*``), to be packaged by
    :func:`rotor_result`.

    Each station is ``kernels.solve_station``: in the small-angle form the root of Eq. 13 (Eq. 15
    for a linear lift curve; Eq. 18 for a lower rotor, whose ``lam_in`` carries the upper
    slipstream), in the general form Ning's residual in phi (docs/theory.md, "Coaxial BEMT").

    Parameters
    ----------
    prep : PreparedRotor
        The rotor's stations (:func:`prepare_rotor`).
    air : RotorAir
        This rotor's tip speed, air and climb ratio (the lower rotor's: :meth:`RotorAir.for_lower`).
    theta : numpy.ndarray
        Blade pitch at each station [rad] (collective + twist).
    lam_in : numpy.ndarray
        Axial inflow ratio arriving at each station, lambda_in [-] (lambda_inf for an isolated
        rotor).
    settings : BEMTSettings
        Solver options (form, losses, swirl, tolerance).
    lam_guess : numpy.ndarray or None, optional
        Starting inflow ratio per station [-] (default None: Eq. 15 with the section's linear lift).
    vt_in : numpy.ndarray or None, optional
        Tangential velocity arriving at each station [-] (Omega R units; default None: 0).

    Returns
    -------
    numpy.ndarray
        Station rows, shape ``(kernels.N_OUT, n_stations)``: inflow, angles, cl, cd, F, dCT/dr,
        dCQ/dr, their derivatives, the station state.
    """
    form, tip, root, swirl, _, high_thrust, _ = settings._codes
    n = prep.r.size
    out = np.empty((K.N_OUT, n))
    guess = lam_guess if lam_guess is not None else prep.no_guess
    vt = prep.zeros if vt_in is None else np.ascontiguousarray(vt_in, dtype=np.float64)
    K.solve_rotor_stations(
        prep.r, prep.dr, prep.sigma, np.ascontiguousarray(theta, dtype=np.float64),
        np.ascontiguousarray(lam_in, dtype=np.float64), vt, prep.chord, float(prep.n_blades), prep.root_cutout,
        tip, root, form, swirl, high_thrust, prep.kinds, prep.params, prep.blob,
        air.tip_speed, air.density, air.viscosity, air.sound, guess, settings.tolerance, settings.max_iterations, out,
        prep.brackets_for(air),
    )
    return out


def rotor_result(prep: PreparedRotor, air: RotorAir, collective: float, out: np.ndarray, *, n_iterations=None,
                 residual=None, trim=None, converged=None, message=None, summary=None) -> RotorResult:
    """Package a station solution. ``out`` must be owned by this result: it is made read-only and
    its rows become the result's arrays (no copies; the pitch and the incoming inflow and swirl are
    the rows the station kernels record, ``kernels.O_PITCH``, ``O_LAM_IN``, ``O_VT_IN``).

    Totals by the midpoint rule (Eqs. 16-17): CT = sum dCT/dr dr, CQ = CP = sum dCQ/dr dr, split
    into profile, useful (CT lambda_inf) and induced power (the rest); coefficients on the rotor's
    own disk area and tip speed (``air``).

    Parameters
    ----------
    prep : PreparedRotor
        The rotor's stations.
    air : RotorAir
        This rotor's tip speed, air and climb ratio.
    collective : float
        Collective theta_0 [rad].
    out : numpy.ndarray
        The station rows of :func:`solve_stations` (taken over, made read-only).
    n_iterations : int or None, optional
        Iterations to report (default: the most any station took).
    residual : float or None, optional
        Residual to report (default: the largest station residual).
    trim : TrimInfo or None, optional
        How a trim ended (default None: a fixed-collective solve).
    converged : bool or None, optional
        Convergence flag (default: True unless a station did not converge).
    message : str or None, optional
        Message (default: the stations' summary; a summary other than "converged" is appended).
    summary : tuple or None, optional
        ``kernels.summarize_rotor(out, prep.dr)`` where the caller has it (default None: summed here).

    Returns
    -------
    RotorResult
        The rotor's distributions and totals (the per-station rows are views of ``out``, made
        on first access).
    """
    if summary is None:
        summary = K.summarize_rotor(out, prep.dr)
    CT, CQ, CP0, n_it, res, n_wind, n_brake, n_nc, n_rev = summary
    ok, msg = station_summary_message(counts=(n_wind, n_brake, n_nc, n_rev))
    if message is None:
        message = msg
    elif msg != "converged":
        message = f"{message}; {msg}"
    if converged is None:
        converged = ok
    climb = air.climb_ratio
    CPu = CT * climb
    if prep._has_tables:
        prep.check_section_range(out[K.O_RE], out[K.O_MACH])
    out.setflags(write=False)
    return RotorResult.from_rows(out, _RESULT_ROWS, {
        "r": prep.r, "dr": prep.dr, "CT": CT, "CQ": CQ, "CP_induced": CQ - CP0 - CPu, "CP_profile": CP0,
        "CP_useful": CPu, "collective": float(collective), "climb_ratio": climb, "solidity": prep.solidity,
        "n_blades": prep.n_blades, "normalisation": prep.normalisation(air), "converged": bool(converged),
        "message": message, "n_iterations": int(n_it if n_iterations is None else n_iterations),
        "residual": float(res if residual is None else residual), "trim": trim,
        "incoming_swirl": out[K.O_VT_IN],  # (eager: the field has a class default)
    })


# the result fields read from the station rows on first access (RotorResult.from_rows)
_RESULT_ROWS = {
    "inflow_ratio": K.O_LAM, "inflow_angle": K.O_PHI, "angle_of_attack": K.O_ALPHA, "cl": K.O_CL, "cd": K.O_CD,
    "tip_loss_factor": K.O_F, "swirl_factor": K.O_SWIRL, "reynolds": K.O_RE, "mach": K.O_MACH,
    "dCT_dr": K.O_DCT, "dCQ_dr": K.O_DCQ, "dCP_profile_dr": K.O_DCP0, "station_state": K.O_STATE,
    "pitch": K.O_PITCH, "incoming_inflow": K.O_LAM_IN,
}


def solve_rotor(rotor, operating: OperatingPoint, collective: float,
                settings: BEMTSettings = BEMTSettings()) -> RotorResult:
    """Isolated rotor at a fixed collective pitch [rad] (Eqs. 15-17 with tip loss, Eq. 9).

    Every station sees the free stream, lambda_in = lambda_inf, and starts cold.

    Parameters
    ----------
    rotor : Rotor or PreparedRotor
        The rotor.
    operating : OperatingPoint
        Rotor speed, climb speed and air.
    collective : float
        Collective theta_0 [rad] in [-pi/2, pi/2] (pitch = collective + twist).
    settings : BEMTSettings, optional
        Solver options (default: the paper's).

    Returns
    -------
    RotorResult
        Distributions and totals (coefficients on pi R^2 and Omega R).
    """
    prep = prepare_rotor(rotor, settings)
    air = prep.air_for(operating)
    collective = _as_angle("collective", collective)
    form, tip, root, swirl, _, high_thrust, _ = settings._codes
    out = np.empty((K.N_OUT, prep.r.size))
    summary = K.solve_isolated_rotor(
        prep.r, prep.dr, prep.sigma, prep.twist, collective, air.climb_ratio, prep.zeros, prep.chord,
        float(prep.n_blades), prep.root_cutout, tip, root, form, swirl, high_thrust, prep.kinds, prep.params,
        prep.blob, air.tip_speed, air.density, air.viscosity, air.sound, prep.no_guess, settings.tolerance,
        settings.max_iterations, out, prep.brackets_for(air))
    return rotor_result(prep, air, collective, out, summary=summary)


@dataclass(frozen=True, eq=False)
class PreparedCoaxial:
    """Both rotors of a coaxial discretised for the kernels (:func:`prepare_coaxial`).

    Parameters
    ----------
    coaxial : CoaxialRotor
        The coaxial (separation [m], wake contraction r_c [-]).
    upper : PreparedRotor
        The upper rotor's stations.
    lower : PreparedRotor
        The lower rotor's stations.
    """

    coaxial: CoaxialRotor
    upper: PreparedRotor
    lower: PreparedRotor

    def with_wake_contraction(self, wake_contraction: float | None) -> "PreparedCoaxial":
        """The same prepared coaxial with another r_c (None: unchanged); the stations are shared.

        Parameters
        ----------
        wake_contraction : float or None
            Upper-wake contraction r_c at the lower rotor [-] (Eq. 18's A/A_c = 1 / r_c^2).

        Returns
        -------
        PreparedCoaxial
            ``self`` where r_c is unchanged, otherwise a copy on ``coaxial.with_wake_contraction``.
        """
        if wake_contraction is None or wake_contraction == self.coaxial.wake_contraction:
            return self
        return PreparedCoaxial(self.coaxial.with_wake_contraction(wake_contraction), self.upper, self.lower)

    def lower_to_upper(self) -> np.ndarray:
        """Influence matrix of the lower rotor's induced inflow on the upper rotor's stations.

        The lower rotor's far wake as nested semi-infinite vortex cylinders, a distance
        ``separation`` / R downstream (``upper_inflow="lower-induced"``,
        :func:`coaxrotor.bemt.interference.lower_to_upper_influence`).

        Returns
        -------
        numpy.ndarray
            G, shape (n upper stations, n lower stations) [-]: the upper rotor's added inflow is
            G @ lambda_i,lower (both in the upper rotor's Omega R units).
        """
        cached = self.__dict__.get("_lower_to_upper")
        if cached is not None:
            return cached
        from .interference import lower_to_upper_influence

        edges = np.concatenate([[self.lower.r[0] - 0.5 * self.lower.dr[0]], self.lower.r + 0.5 * self.lower.dr])
        G = lower_to_upper_influence(self.upper.r, edges, self.coaxial.separation / self.coaxial.radius)
        G.setflags(write=False)
        object.__setattr__(self, "_lower_to_upper", G)  # (made once: the stations and separation are fixed)
        return G


def prepare_coaxial(coaxial, settings: BEMTSettings = BEMTSettings()) -> PreparedCoaxial:
    """Discretise both rotors of a coaxial (made once per coaxial, station count and spacing).

    Parameters
    ----------
    coaxial : CoaxialRotor or PreparedCoaxial
        The coaxial; a prepared one is returned as it is where its stations match ``settings``.
    settings : BEMTSettings, optional
        Its ``n_stations`` and ``spacing`` are used (default 100 uniform annuli).

    Returns
    -------
    PreparedCoaxial
        Both rotors' stations.
    """
    if isinstance(coaxial, PreparedCoaxial):
        if coaxial.upper.n_stations == settings.n_stations and coaxial.upper.spacing == settings.spacing:
            return coaxial
        coaxial = coaxial.coaxial
    if not isinstance(coaxial, CoaxialRotor):
        raise InputError("coaxial", coaxial, "a coaxrotor.CoaxialRotor")
    return _remember(coaxial, settings, lambda: PreparedCoaxial(coaxial, prepare_rotor(coaxial.upper, settings),
                                                                prepare_rotor(coaxial.lower, settings)))


def lower_incoming_inflow(prep: PreparedCoaxial, upper_out: np.ndarray, climb_ratio: float,
                          settings: BEMTSettings, upper_incoming: np.ndarray | None = None):
    """Axial and tangential velocity arriving at the lower rotor (Eqs. 18-19 as docs/theory.md fixes
    them, or the developed slipstream; ``kernels.lower_incoming``); the upper rotor's own induced
    inflow is its total minus what arrives at it (``upper_incoming``, default lambda_inf).

    Parameters
    ----------
    prep : PreparedCoaxial
        Both rotors' stations and the coaxial's r_c and separation.
    upper_out : numpy.ndarray
        The upper rotor's station rows (:func:`solve_stations`).
    climb_ratio : float
        lambda_inf [-] in the upper rotor's units.
    settings : BEMTSettings
        ``lower_inflow`` and ``lower_swirl`` (with ``swirl``) choose the mapping.
    upper_incoming : numpy.ndarray or None, optional
        Axial inflow ratio that arrived at the upper stations [-] (default None: lambda_inf).

    Returns
    -------
    tuple
        ``(lam_in, vt_in, idx, w, inside, source_radius, r_c)``: the axial and tangential velocity
        arriving at each lower station [-] in the upper rotor's Omega R units, the interpolation
        data on the upper stations (index, weight, inside the slipstream) for the chain rule, the
        upper radius each lower station's streamtube came from [-] and the contraction r_c used [-].
    """
    rc = prep.coaxial.wake_contraction
    base = climb_ratio if upper_incoming is None else upper_incoming
    lam_iu = upper_out[K.O_LAM] - base
    codes = settings._codes
    return K.lower_incoming(
        prep.lower.r, climb_ratio, prep.upper.r, lam_iu, upper_out[K.O_SWIRL] * prep.upper.r, prep.upper.dr,
        prep.upper.root_cutout, rc, codes[4], prep.coaxial.separation / prep.coaxial.radius, codes[6],
    )


def coaxial_pass(prep: PreparedCoaxial, air: RotorAir, air_l: RotorAir, theta_u: np.ndarray, theta_l: np.ndarray,
                 lam_in_u: np.ndarray, settings: BEMTSettings, previous=None):
    """One pass of the coaxial in one compiled call (``kernels.coaxial_small_angle`` or
    ``kernels.coaxial_general``): the upper rotor's stations at ``lam_in_u``, the slipstream at the
    lower rotor (Eqs. 18-19, or the developed slipstream, as :func:`lower_incoming_inflow` gives it)
    and the lower rotor's stations in it (in its own units: the velocities divided by the speed ratio
    s = Omega_l / Omega_u).

    Parameters
    ----------
    prep : PreparedCoaxial
        Both rotors' stations, r_c and separation.
    air, air_l : RotorAir
        The upper rotor's and the lower rotor's (:meth:`RotorAir.for_lower`) air.
    theta_u, theta_l : numpy.ndarray
        Blade pitch per station of each rotor [rad].
    lam_in_u : numpy.ndarray
        Axial inflow ratio arriving at the upper stations [-].
    settings : BEMTSettings
        Solver options.
    previous : tuple or None, optional
        ``(out_u, lam_in_u, d_theta_u, out_l, lam_in_l, d_theta_l)``: a previous pass's station rows
        and incoming inflows and the collective changes since [rad], from which the stations start
        (``kernels.predicted_inflow``, the first-order prediction); None: cold, Eq. 15.

    Returns
    -------
    tuple
        ``(out_u, out_l, lam_in_l, vt_in_l, idx, w, inside, r_c, totals)``: the station rows of both
        rotors, the velocities arriving at the lower stations (its own units), the slipstream's
        interpolation data on the upper stations, the contraction used and the totals with their
        collective derivatives, ``[(CT, CQ, dCT, dCQ, n not converged) upper, the same lower (own
        units), (dCT_l, dCQ_l)/dtheta_u]`` (``kernels._pass_totals``).
    """
    form, tip, root, swirl, variant, high_thrust, carry = settings._codes
    static = prep.__dict__.get("_pass_arguments")
    if static is None:
        static = _pass_arguments(prep)
    (u_geometry, u_sections, l_geometry, l_sections, nu, nl, rc0, spacing, zeros_u) = static
    out_u = np.empty((K.N_OUT, nu))
    out_l = np.empty((K.N_OUT, nl))
    # the lower rotor's slipstream arrays: four float rows of one block, and the index and mask
    block = np.empty((4, nl))
    lam_in_l, vt_in_l, w, src = block
    idx = np.empty(nl, dtype=np.int64)
    inside = np.empty(nl, dtype=np.bool_)
    if previous is None:
        prev_u, prev_in_u, dth_u, prev_l, prev_in_l, dth_l = _NO_PREVIOUS, lam_in_u, 0.0, _NO_PREVIOUS, lam_in_l, 0.0
    else:
        prev_u, prev_in_u, dth_u, prev_l, prev_in_l, dth_l = previous
    if form == K.FORM_SMALL_ANGLE:
        rc, *totals = K.coaxial_small_angle(
            *u_geometry, theta_u, lam_in_u, *u_sections, air.tip_speed, prev_u, prev_in_u, float(dth_u),
            *l_geometry, theta_l, *l_sections, air_l.tip_speed, prev_l, prev_in_l, float(dth_l),
            tip, root, air.density, air.viscosity, air.sound, air.climb_ratio, air.lower_speed_ratio, rc0, variant,
            spacing, settings.tolerance, settings.max_iterations, out_u, out_l, lam_in_l, vt_in_l, idx, w, inside, src,
            True, prep.upper.brackets_for(air), prep.lower.brackets_for(air_l))
    else:
        rc, *totals = K.coaxial_general(
            *u_geometry, theta_u, lam_in_u, *u_sections, air.tip_speed, prev_u, prev_in_u, float(dth_u),
            *l_geometry, theta_l, *l_sections, air_l.tip_speed, prev_l, prev_in_l, float(dth_l),
            tip, root, swirl != 0, high_thrust, carry, air.density, air.viscosity, air.sound, air.climb_ratio,
            air.lower_speed_ratio, rc0, variant, spacing, settings.tolerance, settings.max_iterations, zeros_u, out_u,
            out_l, lam_in_l, vt_in_l, idx, w, inside, src, True)
    return out_u, out_l, lam_in_l, vt_in_l, idx, w, inside, rc, totals


def _pass_arguments(prep: PreparedCoaxial) -> tuple:
    """The arguments of :func:`coaxial_pass`'s kernel call that depend on the prepared coaxial alone,
    made once per prepared coaxial (a trim evaluates it several times)."""
    pu, pl = prep.upper, prep.lower
    co = prep.coaxial
    static = ((pu.r, pu.dr, pu.sigma), (pu.chord, float(pu.n_blades), pu.root_cutout, pu.kinds, pu.params, pu.blob),
              (pl.r, pl.dr, pl.sigma), (pl.chord, float(pl.n_blades), pl.root_cutout, pl.kinds, pl.params, pl.blob),
              pu.r.size, pl.r.size, co.wake_contraction, co.separation / co.radius, pu.zeros)
    object.__setattr__(prep, "_pass_arguments", static)
    return static


_NO_PREVIOUS = np.empty((K.N_OUT, 0))  # (writable, as the station rows it stands in for: one kernel type)


def solve_coaxial(coaxial, operating: OperatingPoint, collective_upper: float, collective_lower: float,
                  settings: BEMTSettings = BEMTSettings()) -> CoaxialResult:
    """Coaxial rotor at fixed collectives [rad]: upper rotor by Eq. 15, lower by Eqs. 18-19, with the
    geometry's r_c (another r_c: ``coaxial.with_wake_contraction(rc)``).

    Where the lower rotor runs at its own speed (``operating.lower_speed_ratio`` s), its stations
    are solved in its own units (docs/theory.md, "Rotors at different speeds"). The system message
    and flag include the energy check (:func:`with_energy_check`).

    Parameters
    ----------
    coaxial : CoaxialRotor or PreparedCoaxial
        The coaxial (its ``wake_contraction`` r_c and ``separation``).
    operating : OperatingPoint
        Upper rotor speed, climb speed, air and the lower rotor's speed ratio.
    collective_upper : float
        Upper-rotor collective [rad] in [-pi/2, pi/2].
    collective_lower : float
        Lower-rotor collective [rad] in [-pi/2, pi/2].
    settings : BEMTSettings, optional
        Solver options (default: the paper's).

    Returns
    -------
    CoaxialResult
        Both rotors (each on its own tip speed; one rotor's disk area) and the system totals (on the
        upper rotor's tip speed).
    """
    prep = prepare_coaxial(coaxial, settings)
    air = RotorAir(operating, prep.upper.radius)
    cu = _as_angle("collective_upper", collective_upper)
    cl_ = _as_angle("collective_lower", collective_lower)
    return _coaxial_from_angles(prep, air, cu, cl_, settings)


MUTUAL_TOLERANCE = 1e-13
MUTUAL_MAX_PASSES = 200


class CoaxialStations:
    """Station solutions of both rotors at fixed collectives (:func:`coaxial_stations`).

    Velocities are in each rotor's own Omega R units; each rotor's blade pitch is the row
    ``kernels.O_PITCH`` of its station rows.

    Parameters
    ----------
    out_u : numpy.ndarray
        The upper rotor's station rows (:func:`solve_stations`).
    lam_in_u : numpy.ndarray
        Axial inflow ratio arriving at the upper stations [-] (lambda_inf, plus the lower rotor's
        induced inflow with ``upper_inflow="lower-induced"``).
    out_l : numpy.ndarray
        The lower rotor's station rows.
    lam_in_l : numpy.ndarray
        Axial inflow ratio arriving at the lower stations [-] (Eqs. 18-19, its own units).
    vt_in_l : numpy.ndarray
        Tangential velocity arriving at the lower stations [-] (its own units).
    chain : tuple
        ``(idx, w, inside)``: the slipstream's interpolation data for the trim Jacobian.
    wake_contraction : float
        The contraction r_c used [-].
    n_passes : int
        Rotor-rotor passes (1 with ``upper_inflow="isolated"``).
    resid : float
        The coupling's residual, max |lambda_in,u(new) - lambda_in,u| of the last pass [-] (0 for
        one pass), stored as ``coupling_residual``.
    totals : list
        The last pass's totals and collective derivatives (:func:`coaxial_pass`).
    """

    __slots__ = ("out_u", "lam_in_u", "out_l", "lam_in_l", "vt_in_l", "chain", "wake_contraction", "n_passes",
                 "coupling_residual", "totals")

    def __init__(self, out_u, lam_in_u, out_l, lam_in_l, vt_in_l, chain, wake_contraction, n_passes, resid, totals):
        self.out_u, self.lam_in_u, self.out_l, self.lam_in_l, self.vt_in_l = out_u, lam_in_u, out_l, lam_in_l, vt_in_l
        self.chain, self.wake_contraction, self.n_passes, self.coupling_residual = chain, wake_contraction, n_passes, resid
        self.totals = totals


def coaxial_stations(prep: PreparedCoaxial, air, cu, cl_, settings, previous=None) -> CoaxialStations:
    """Station solutions of both rotors at fixed collectives: the upper rotor, then the lower rotor
    in the upper slipstream (axial and, with swirl, tangential). ``chain`` holds the slipstream's
    interpolation data for the trim Jacobian. With ``upper_inflow="isolated"`` one pass; with
    "lower-induced" a fixed-point iteration between the rotors (Aitken-accelerated).

    Parameters
    ----------
    prep : PreparedCoaxial
        Both rotors' stations.
    air : RotorAir
        The upper rotor's tip speed, air and climb ratio.
    cu : float
        Upper-rotor collective [rad].
    cl_ : float
        Lower-rotor collective [rad].
    settings : BEMTSettings
        Solver options.
    previous : tuple or None, optional
        ``(stations, collective_upper, collective_lower)`` of an earlier evaluation (a
        :class:`CoaxialStations` and its collectives [rad]), from which both rotors' stations
        start by first-order prediction; default None: both start cold, as :func:`solve_coaxial`.

    Returns
    -------
    CoaxialStations
        Both rotors' station rows and incoming velocities, the chain-rule data and the coupling's
        passes and residual.
    """
    th_u = cu + prep.upper.twist
    th_l = cl_ + prep.lower.twist
    prev = None
    if previous is not None:
        cs0, cu0, cl0 = previous
        prev = (cs0.out_u, cs0.lam_in_u, cu - cu0, cs0.out_l, cs0.lam_in_l, cl_ - cl0)
    lam_in_u = np.empty(prep.upper.r.size)
    lam_in_u.fill(air.climb_ratio)
    mutual = settings.upper_inflow == "lower-induced"
    G = prep.lower_to_upper() if mutual else None
    air_l = air.for_lower()
    s = air.lower_speed_ratio
    prev_delta = None
    n_pass = 0
    resid = 0.0
    while True:
        n_pass += 1
        out_u, out_l, lam_in_l, vt_in_l, idx, w, inside, rc, totals = coaxial_pass(prep, air, air_l, th_u, th_l,
                                                                                    lam_in_u, settings, prev)
        if not mutual:
            break
        prev = (out_u, lam_in_u, 0.0, out_l, lam_in_l, 0.0)
        # the lower rotor's induced inflow (its own units) in the upper rotor's units: times s
        target = air.climb_ratio + G @ ((out_l[K.O_LAM] - lam_in_l) * s)
        delta = target - lam_in_u
        resid = float(np.max(np.abs(delta)))
        if resid <= MUTUAL_TOLERANCE or n_pass >= MUTUAL_MAX_PASSES:
            break
        # Aitken (secant) relaxation on the scalar amplitude of the update
        omega = 0.7
        if prev_delta is not None:
            dd = delta - prev_delta
            denom = float(dd @ dd)
            if denom > 0:
                omega = min(max(-float(prev_omega * (prev_delta @ dd)) / denom, 0.2), 1.5)
        prev_delta, prev_omega = delta, omega
        lam_in_u = lam_in_u + omega * delta
    return CoaxialStations(out_u, lam_in_u, out_l, lam_in_l, vt_in_l, (idx, w, inside), float(rc), n_pass, resid,
                           totals)


def with_energy_check(up: RotorResult, lo: RotorResult, message: str, converged: bool) -> tuple[str, bool]:
    """The system message and flag of a pair with :func:`coaxrotor.results.energy_check`: a
    windmilling rotor is noted in the SYSTEM message (converged unchanged); a pair that creates
    energy is not converged, whatever its residuals.

    Parameters
    ----------
    up : RotorResult
        The upper rotor.
    lo : RotorResult
        The lower rotor.
    message : str
        The system message so far.
    converged : bool
        The system flag so far.

    Returns
    -------
    tuple of (str, bool)
        The message (with the energy check's note) and the flag (False where energy is created).
    """
    created, note = energy_check(up, lo)
    if not note:
        return message, converged
    if created:
        return (note if message == "converged" else f"{note}; {message}"), False
    return f"{message}; {note}", converged


def _coaxial_from_angles(prep, air, cu, cl_, settings, trim=None, **kw) -> CoaxialResult:
    cs = coaxial_stations(prep, air, cu, cl_, settings)
    n_pass, resid = cs.n_passes, cs.coupling_residual
    up = rotor_result(prep.upper, air, cu, cs.out_u)
    lo = rotor_result(prep.lower, air.for_lower(), cl_, cs.out_l)
    coupled = resid <= 1e-10
    converged = kw.pop("converged", up.converged and lo.converged and coupled)
    message = kw.pop("message", None)
    if message is None:
        message = "converged" if converged else f"upper: {up.message}; lower: {lo.message}"
        if not coupled:
            message += f"; rotor-rotor coupling not converged after {n_pass} passes (residual {resid:.2e})"
    message, converged = with_energy_check(up, lo, message, converged)
    rc = cs.wake_contraction
    return CoaxialResult.of(
        up, lo, float(rc), settings.lower_inflow, bool(converged), message,
        int(kw.pop("n_iterations", max(up.n_iterations, lo.n_iterations))),
        float(kw.pop("residual", max(up.residual, lo.residual))), trim,
    )
