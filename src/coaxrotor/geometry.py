"""Rotor geometry: Blade, Rotor, CoaxialRotor. Frozen, validated on construction, SI units.

Radial positions are non-dimensional, r = y / R (docs/theory.md, Conventions). Chord is in metres,
twist in radians (positive nose-up, added to the collective pitch). A distribution can be given as

* a number (constant along the span),
* a callable ``f(r) -> value`` of the non-dimensional radius (vectorised), or
* an array sampled at ``stations`` (r values, strictly increasing, covering the blade), linearly
  interpolated.

Solidity follows the paper: sigma = N_b c / (pi R) of ONE rotor; for a tapered blade the
thrust-weighted solidity sigma_e = 3 int_0^1 sigma(r) r^2 dr is reported (Harrington's convention).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from functools import cached_property
from typing import Any, Callable, Sequence, Union

import numpy as np

from ._validation import InputError, choice, finite_array, finite_float, in_range, limited, non_negative, positive_int
from .airfoils import AnalyticSection, SectionModel

# r_c of the upper wake at the lower rotor when a coaxial does not give one: the paper's hover
# value (Figs. 4-5, and the MTR hover designs); defined here once
DEFAULT_WAKE_CONTRACTION = 0.82

Distribution = Union[float, Callable[[np.ndarray], np.ndarray], Sequence[float], np.ndarray]

ROTATIONS = ("counterclockwise", "clockwise")

# physical limits on the planform: a value outside can only be a mistake (units, a typo)
MIN_RADIUS, MAX_RADIUS = 1e-3, 1e3  # tip radius [m]: a 1 mm micro rotor to a 1 km one
MAX_BLADES = 100  # blades per rotor
MAX_CHORD_OVER_RADIUS = 1.0  # chord / R over the lifting span


def _eval_distribution(name: str, value: Any, stations: np.ndarray | None, r: np.ndarray) -> np.ndarray:
    if callable(value):
        out = np.asarray(value(np.asarray(r, dtype=float)), dtype=float)
        out = np.broadcast_to(out, np.shape(r)).astype(float)
    elif np.ndim(value) == 0:
        out = np.full(np.shape(r), float(value))
    else:
        out = np.interp(r, stations, np.asarray(value, dtype=float))
    if not np.all(np.isfinite(out)):
        raise InputError(name, value, "finite values along the span (no NaN or infinity)")
    return out


@dataclass(frozen=True)
class Blade:
    """One blade of a rotor (all blades of a rotor are identical).

    Parameters
    ----------
    radius : float
        Tip radius R [m] (1 mm to 1 km).
    n_blades : int
        Number of blades N_b (1 to 100); stored on the blade so a Blade describes a rotor's planform
        fully (solidity needs it).
    chord : float, callable or array_like
        Chord c [m] (number, callable of r, or array at ``stations``); positive and below R over the
        lifting span.
    twist : float, callable or array_like, optional
        Built-in twist [rad] added to the collective (number, callable, or array); 0 (default) = untwisted.
    root_cutout : float, optional
        r_0 [-], the start of the lifting blade (0 <= r_0 < 1; default 0).
    section : SectionModel, callable or sequence of SectionModel, optional
        A section model (see ``coaxrotor.airfoils``; default :class:`AnalyticSection`), or a callable
        ``f(r) -> SectionModel`` for a section that varies along the span, or a sequence of models,
        one per entry of ``stations``, in which case each discretised station takes the nearest one.
    stations : array_like, optional
        r values [-] of the array distributions (strictly increasing, inside [0, 1]).
    thickness : float, callable or array_like, optional
        Thickness ratio t/c [-] along the span (number, callable or array), for section models that
        depend on it.
    """

    radius: float
    n_blades: int
    chord: Distribution
    twist: Distribution = 0.0
    root_cutout: float = 0.0
    section: Any = field(default_factory=AnalyticSection)
    stations: Any = None
    thickness: Distribution | None = None

    def __post_init__(self):
        object.__setattr__(self, "radius", limited("radius", self.radius, MIN_RADIUS, MAX_RADIUS, "m",
                                                   "the tip radius of a rotor"))
        object.__setattr__(self, "n_blades", positive_int("n_blades", self.n_blades, MAX_BLADES, "blades per rotor"))
        object.__setattr__(self, "root_cutout", in_range("root_cutout", self.root_cutout, 0.0, 1.0, high_open=True))
        for name in ("chord", "twist", "thickness"):
            v = getattr(self, name)
            if v is not None and not callable(v) and np.ndim(v) == 0:
                object.__setattr__(self, name, finite_float(name, v))  # a number: a real one, stored as float
        st = None
        arrays = [
            (n, v)
            for n, v in (("chord", self.chord), ("twist", self.twist), ("thickness", self.thickness))
            if v is not None and not callable(v) and np.ndim(v) > 0
        ]
        if self.stations is not None:
            st = finite_array("stations", self.stations)
            if st.size < 2 or np.any(np.diff(st) <= 0):
                raise InputError("stations", self.stations, "at least two strictly increasing r values")
            if st[0] < 0 or st[-1] > 1.0 + 1e-12:
                raise InputError("stations", self.stations, "r values inside [0, 1]")
            object.__setattr__(self, "stations", st)
        for name, value in arrays:
            if st is None:
                raise InputError(name, value, "a number or callable, or an array together with 'stations'")
            arr = finite_array(name, value)
            if arr.size != st.size:
                raise InputError(name, value, f"{st.size} values, one per entry of stations")
            object.__setattr__(self, name, arr)
        if isinstance(self.section, (list, tuple)):
            if st is None or len(self.section) != st.size:
                raise InputError("section", self.section, "one section model per entry of stations")
            for s in self.section:
                if not isinstance(s, SectionModel):
                    raise InputError("section", s, "a section model (evaluate/compile/linear_lift)")
        elif not callable(self.section) or isinstance(self.section, SectionModel):
            if not isinstance(self.section, SectionModel):
                raise InputError("section", self.section, "a section model (evaluate/compile/linear_lift)")
        # the chord must be positive over the lifting span (checked at interior points, so a
        # hyperbolic twist theta_tip / r with no root cutout is allowed)
        edges = np.linspace(self.root_cutout, 1.0, 201)
        r = 0.5 * (edges[1:] + edges[:-1])
        c = self.chord_at(r)
        if np.any(c <= 0.0):
            raise InputError("chord", self.chord, "a positive chord over the blade span")
        if np.any(c >= MAX_CHORD_OVER_RADIUS * self.radius):
            raise InputError("chord", self.chord, f"a chord below the radius R = {self.radius:g} m over the blade "
                             f"span (chord/R < {MAX_CHORD_OVER_RADIUS:g}; the largest is {float(np.max(c)) / self.radius:.3g})")
        self.twist_at(r)

    # distributions ---------------------------------------------------------------------------
    def chord_at(self, r) -> np.ndarray:
        """Return the chord c [m] at non-dimensional radius ``r``.

        Parameters
        ----------
        r : array_like
            r = y/R [-].
        """
        return _eval_distribution("chord", self.chord, self.stations, r)

    def twist_at(self, r) -> np.ndarray:
        """Return the built-in twist [rad] at ``r``.

        Parameters
        ----------
        r : array_like
            r = y/R [-].
        """
        return _eval_distribution("twist", self.twist, self.stations, r)

    def thickness_at(self, r) -> np.ndarray | None:
        """Return the thickness ratio t/c [-] at ``r``, or None where the blade gives no thickness.

        Parameters
        ----------
        r : array_like
            r = y/R [-].
        """
        if self.thickness is None:
            return None
        return _eval_distribution("thickness", self.thickness, self.stations, r)

    def section_at(self, r: float) -> SectionModel:
        """Return the section model at one radius.

        Parameters
        ----------
        r : float
            r = y/R [-] (for a sequence of sections: the nearest station's).

        Returns
        -------
        SectionModel
        """
        if isinstance(self.section, (list, tuple)):
            return self.section[int(np.argmin(np.abs(self.stations - r)))]
        if callable(self.section) and not isinstance(self.section, SectionModel):
            s = self.section(float(r))
            if not isinstance(s, SectionModel):
                raise InputError("section", s, "a section model returned by the section callable")
            return s
        return self.section

    def solidity_at(self, r) -> np.ndarray:
        """Return the local solidity sigma(r) = N_b c(r) / (pi R) [-].

        Parameters
        ----------
        r : array_like
            r = y/R [-].
        """
        return self.n_blades * self.chord_at(r) / (math.pi * self.radius)

    @cached_property
    def solidity(self) -> float:
        """Thrust-weighted solidity sigma_e = 3 int_0^1 sigma(r) r^2 dr (equals N_b c / pi R untapered)."""
        r = np.linspace(0.0, 1.0, 2001)
        f = self.solidity_at(r) * r**2
        return float(3.0 * np.sum(0.5 * (f[1:] + f[:-1]) * np.diff(r)))

    @property
    def disk_area(self) -> float:
        """Disk area A = pi R^2 [m^2]."""
        return math.pi * self.radius**2

    def replace(self, **changes) -> "Blade":
        """Return a copy with ``changes`` applied (validated as at construction).

        Parameters
        ----------
        **changes
            Field name -> new value.

        Returns
        -------
        Blade
        """
        from dataclasses import replace

        return replace(self, **changes)


@dataclass(frozen=True)
class Rotor:
    """A rotor: a blade and its rotation sense (seen from above, thrust up).

    Parameters
    ----------
    blade : Blade
        The blade (every blade of the rotor is identical).
    rotation : str, optional
        ``"counterclockwise"`` (default) or ``"clockwise"``.
    """

    blade: Blade
    rotation: str = "counterclockwise"

    def __post_init__(self):
        if not isinstance(self.blade, Blade):
            raise InputError("blade", self.blade, "a coaxrotor.Blade")
        choice("rotation", self.rotation, ROTATIONS)

    @property
    def radius(self) -> float:
        """Tip radius R [m]."""
        return self.blade.radius

    @property
    def n_blades(self) -> int:
        """Number of blades N_b."""
        return self.blade.n_blades

    @property
    def solidity(self) -> float:
        """Thrust-weighted solidity sigma_e [-] of this rotor (:attr:`Blade.solidity`)."""
        return self.blade.solidity

    @property
    def disk_area(self) -> float:
        """Disk area A = pi R^2 [m^2]."""
        return self.blade.disk_area

    @property
    def rotation_sign(self) -> int:
        """+1 for counterclockwise rotation, -1 for clockwise."""
        return 1 if self.rotation == "counterclockwise" else -1


@dataclass(frozen=True)
class CoaxialRotor:
    """Two contra-rotating rotors on one axis; the upper rotor is not affected by the lower (paper).

    Parameters
    ----------
    upper : Rotor
        The upper rotor.
    lower : Rotor
        The lower rotor: the opposite rotation sense (a coaxial is contra-rotating) and the same radius
        (coefficients use one rotor's disk area).
    separation : float, optional
        Axial distance between the rotor planes [m] (>= 0; default 0); used by the free-vortex wake.
    wake_contraction : float, optional
        r_c [-], the radius of the upper rotor's contracted wake at the lower rotor over R, in (0, 1]
        (ideal 2**-0.5 = 0.707; the paper uses 0.82 in hover, the default, and 0.95 in cruise).
    index_angle : float, optional
        Azimuth of the lower rotor's reference blade relative to the upper's at t = 0 [rad]
        (free-vortex wake; default 0).
    """

    upper: Rotor
    lower: Rotor
    separation: float = 0.0
    wake_contraction: float = DEFAULT_WAKE_CONTRACTION
    index_angle: float = 0.0

    def __post_init__(self):
        if not isinstance(self.upper, Rotor):
            raise InputError("upper", self.upper, "a coaxrotor.Rotor")
        if not isinstance(self.lower, Rotor):
            raise InputError("lower", self.lower, "a coaxrotor.Rotor")
        non_negative("separation", self.separation)
        in_range("wake_contraction", self.wake_contraction, 0.0, 1.0, low_open=True)
        in_range("index_angle", self.index_angle, -2 * math.pi, 2 * math.pi)
        if self.upper.rotation == self.lower.rotation:
            raise InputError(
                "lower.rotation", self.lower.rotation, f"the opposite of upper.rotation = {self.upper.rotation!r}"
            )
        if not math.isclose(self.upper.radius, self.lower.radius, rel_tol=1e-9):
            raise InputError(
                "lower.blade.radius",
                self.lower.radius,
                f"the upper rotor's radius {self.upper.radius} (coefficients use one rotor's disk area)",
            )

    @property
    def radius(self) -> float:
        """Tip radius R [m] (both rotors')."""
        return self.upper.radius

    def with_wake_contraction(self, wake_contraction: float) -> "CoaxialRotor":
        """Return the same coaxial with another r_c: the one way to change it, for every solver.

        For example the paper's 0.95 in axial flight, or a value taken from a free-wake run.

        Parameters
        ----------
        wake_contraction : float
            r_c [-], in (0, 1].

        Returns
        -------
        CoaxialRotor
            ``self`` where r_c is unchanged.
        """
        if wake_contraction == self.wake_contraction:
            return self
        return replace(self, wake_contraction=wake_contraction)

    @property
    def disk_area(self) -> float:
        """One rotor's disk area A = pi R^2 [m^2] (the reference of every coefficient)."""
        return self.upper.disk_area

    @property
    def solidity(self) -> float:
        """Solidity of the system (sum of the two rotors')."""
        return self.upper.solidity + self.lower.solidity
