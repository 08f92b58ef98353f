"""Operating state: atmosphere (density, viscosity, speed of sound) and rotor speed / climb speed."""

from __future__ import annotations

import math
from dataclasses import dataclass

from ._validation import InputError, finite_float, in_range, limited, positive

# ISA sea level (ICAO Doc 7488)
SEA_LEVEL_TEMPERATURE = 288.15  # K
SEA_LEVEL_PRESSURE = 101325.0  # Pa
GAS_CONSTANT_AIR = 287.05287  # J/(kg K)
GAMMA_AIR = 1.4
LAPSE_RATE = 0.0065  # K/m, troposphere
GRAVITY = 9.80665
FT = 0.3048  # m per foot

# physical limits on the operating state: a value outside can only be a mistake (units, a typo)
DEFAULT_MAX_TIP_MACH = 1.5  # tip speed over the speed of sound; OperatingPoint(max_tip_mach=...) overrides it
MAX_CLIMB_RATIO = 3.0  # |V| / (Omega R): a propeller at J = 3 pi (climb) or a rotor in a dive (descent)
LOWER_SPEED_RATIO_LIMITS = (0.2, 5.0)  # Omega_lower / Omega_upper of a coaxial on two motors
MAX_DENSITY = 2000.0  # [kg/m^3] (water: 1000)
MAX_VISCOSITY = 1.0  # [Pa s]
SPEED_OF_SOUND_LIMITS = (1.0, 1.0e4)  # [m/s]


@dataclass(frozen=True)
class Atmosphere:
    """Air properties: density, dynamic viscosity and speed of sound (default: ISA sea level).

    Parameters
    ----------
    density : float, optional
        Air density rho [kg/m^3] (default 1.225).
    viscosity : float, optional
        Dynamic viscosity mu [Pa s] (default 1.7894e-5), for the sections' Reynolds number.
    speed_of_sound : float, optional
        Speed of sound a [m/s] (default 340.294), for the sections' Mach number and the tip-Mach limit.
    """

    density: float = 1.225
    viscosity: float = 1.7894e-5
    speed_of_sound: float = 340.294

    def __post_init__(self):
        positive("density", self.density)
        limited("density", self.density, 0.0, MAX_DENSITY, "kg/m^3")
        positive("viscosity", self.viscosity)
        limited("viscosity", self.viscosity, 0.0, MAX_VISCOSITY, "Pa s")
        limited("speed_of_sound", self.speed_of_sound, *SPEED_OF_SOUND_LIMITS, "m/s")

    @classmethod
    def isa(cls, altitude: float = 0.0, temperature_offset: float = 0.0) -> "Atmosphere":
        """International Standard Atmosphere (ICAO Doc 7488): the troposphere and the isothermal layer to 20 km.

        Pressure from the standard temperature profile; density from the perfect-gas law at the
        offset temperature; viscosity from Sutherland's law (mu_ref = 1.716e-5 Pa s at 273.15 K,
        S = 110.4 K).

        Parameters
        ----------
        altitude : float, optional
            Geometric altitude h [m], -500 to 20000 (default 0, sea level).
        temperature_offset : float, optional
            ISA temperature offset Delta T [K], -80 to 80 (default 0); the pressure stays the
            standard one.

        Returns
        -------
        Atmosphere
            Density [kg/m^3], viscosity [Pa s] and speed of sound [m/s] at that altitude.
        """
        h = in_range("altitude", altitude, -500.0, 20000.0)
        dt = in_range("temperature_offset", temperature_offset, -80.0, 80.0)
        if h <= 11000.0:
            t_std = SEA_LEVEL_TEMPERATURE - LAPSE_RATE * h
            p = SEA_LEVEL_PRESSURE * (t_std / SEA_LEVEL_TEMPERATURE) ** (GRAVITY / (GAS_CONSTANT_AIR * LAPSE_RATE))
        else:
            t11 = SEA_LEVEL_TEMPERATURE - LAPSE_RATE * 11000.0
            p11 = SEA_LEVEL_PRESSURE * (t11 / SEA_LEVEL_TEMPERATURE) ** (GRAVITY / (GAS_CONSTANT_AIR * LAPSE_RATE))
            t_std = t11
            p = p11 * math.exp(-GRAVITY * (h - 11000.0) / (GAS_CONSTANT_AIR * t11))
        t = t_std + dt
        rho = p / (GAS_CONSTANT_AIR * t)
        mu = 1.716e-5 * (t / 273.15) ** 1.5 * (273.15 + 110.4) / (t + 110.4)
        a = math.sqrt(GAMMA_AIR * GAS_CONSTANT_AIR * t)
        return cls(density=rho, viscosity=mu, speed_of_sound=a)


@dataclass(frozen=True)
class OperatingPoint:
    """Rotor speed and axial (climb) speed in an atmosphere.

    Exactly one of ``tip_speed`` [m/s] (Omega R) or ``rotor_speed`` [rad/s] (Omega) is given; the
    other follows from the rotor radius (:meth:`rotor_speed_for`, :meth:`tip_speed_for`).
    ``climb_speed`` V_inf [m/s] is the axial speed, positive in climb (flow down through the disk).
    ``lower_speed_ratio`` is Omega_lower / Omega_upper for a coaxial whose rotors run at their own
    speeds (a test rig with a motor per rotor; default 1, a geared pair): ``tip_speed`` /
    ``rotor_speed`` are then the upper rotor's, the lower rotor turns at ``lower_speed_ratio`` times
    it (:meth:`lower_tip_speed_for`), and the system coefficients use the upper rotor's tip speed
    (each rotor's own coefficients its own; docs/theory.md, "Rotors at different speeds"). A single
    rotor ignores it.

    Physical limits (a value outside can only be a mistake): the tip Mach number at most
    ``max_tip_mach`` (default 1.5; raise it explicitly for a supersonic-tip study), and
    |climb_speed| at most 3 times the tip speed (when ``rotor_speed`` is given, the radius is not
    known here: at most 3 times the largest allowed tip speed).

    Parameters
    ----------
    tip_speed : float or None, optional
        Tip speed Omega R [m/s] (of the upper rotor of a coaxial); give this or ``rotor_speed``.
    rotor_speed : float or None, optional
        Rotor speed Omega [rad/s] (of the upper rotor of a coaxial); give this or ``tip_speed``.
    climb_speed : float, optional
        Axial speed V_inf [m/s], positive in climb (default 0, hover).
    atmosphere : Atmosphere, optional
        The air (default ISA sea level).
    max_tip_mach : float, optional
        Largest tip Mach number accepted [-] (default 1.5), checked for both rotors where
        ``tip_speed`` is given.
    lower_speed_ratio : float, optional
        s = Omega_lower / Omega_upper [-] of a coaxial, in [0.2, 5] (default 1).
    """

    tip_speed: float | None = None
    rotor_speed: float | None = None
    climb_speed: float = 0.0
    atmosphere: Atmosphere = Atmosphere()
    max_tip_mach: float = DEFAULT_MAX_TIP_MACH
    lower_speed_ratio: float = 1.0

    def __post_init__(self):
        if (self.tip_speed is None) == (self.rotor_speed is None):
            raise InputError(
                "tip_speed/rotor_speed", (self.tip_speed, self.rotor_speed), "exactly one of the two to be given"
            )
        if not isinstance(self.atmosphere, Atmosphere):
            raise InputError("atmosphere", self.atmosphere, "a coaxrotor.Atmosphere")
        in_range("max_tip_mach", self.max_tip_mach, 0.0, 10.0, low_open=True)
        a = self.atmosphere.speed_of_sound
        v_max = self.max_tip_mach * a  # the largest tip speed allowed
        if self.tip_speed is not None:
            positive("tip_speed", self.tip_speed)
            if self.tip_speed > v_max:
                raise InputError("tip_speed", self.tip_speed,
                                 f"a tip speed of at most Mach {self.max_tip_mach:g} = {v_max:.4g} m/s (got Mach "
                                 f"{self.tip_speed / a:.3g}; set max_tip_mach to allow more)")
        if self.rotor_speed is not None:
            positive("rotor_speed", self.rotor_speed)
            from .geometry import MIN_RADIUS

            if self.rotor_speed > v_max / MIN_RADIUS:
                raise InputError("rotor_speed", self.rotor_speed,
                                 f"at most {v_max / MIN_RADIUS:.4g} rad/s (Mach {self.max_tip_mach:g} at the tip of "
                                 f"the smallest rotor, R = {MIN_RADIUS:g} m)")
        ratio = limited("lower_speed_ratio", self.lower_speed_ratio, *LOWER_SPEED_RATIO_LIMITS, "",
                        "the lower rotor's speed over the upper rotor's, Omega_lower / Omega_upper")
        object.__setattr__(self, "lower_speed_ratio", float(ratio))
        if self.tip_speed is not None and ratio > 1.0 and self.tip_speed * ratio > v_max:
            raise InputError("lower_speed_ratio", self.lower_speed_ratio,
                             f"a lower-rotor tip speed of at most Mach {self.max_tip_mach:g} = {v_max:.4g} m/s (got "
                             f"{self.tip_speed * ratio:.4g} m/s, Mach {self.tip_speed * ratio / a:.3g}; set "
                             "max_tip_mach to allow more)")
        climb = finite_float("climb_speed", self.climb_speed)
        v_tip = self.tip_speed if self.tip_speed is not None else v_max
        if abs(climb) > MAX_CLIMB_RATIO * v_tip:
            raise InputError("climb_speed", self.climb_speed,
                             f"|climb_speed| at most {MAX_CLIMB_RATIO:g} times the "
                             + (f"tip speed ({MAX_CLIMB_RATIO * v_tip:.4g} m/s)" if self.tip_speed is not None else
                                f"largest allowed tip speed ({MAX_CLIMB_RATIO * v_tip:.4g} m/s)"))

    def rotor_speed_for(self, radius: float) -> float:
        """Rotor speed Omega of a rotor of this radius (of the upper rotor of a coaxial).

        Parameters
        ----------
        radius : float
            Tip radius R [m] (unused where ``rotor_speed`` is given).

        Returns
        -------
        float
            Omega [rad/s].
        """
        if self.rotor_speed is not None:
            return float(self.rotor_speed)
        return float(self.tip_speed) / radius

    def tip_speed_for(self, radius: float) -> float:
        """Tip speed of a rotor of this radius (of the upper rotor of a coaxial).

        Parameters
        ----------
        radius : float
            Tip radius R [m] (unused where ``tip_speed`` is given).

        Returns
        -------
        float
            Omega R [m/s].
        """
        if self.tip_speed is not None:
            return float(self.tip_speed)
        return float(self.rotor_speed) * radius

    def lower_tip_speed_for(self, radius: float) -> float:
        """The lower rotor's tip speed of a coaxial (``lower_speed_ratio`` times the upper's).

        Parameters
        ----------
        radius : float
            Tip radius R [m] of the lower rotor (both rotors of a coaxial have one radius).

        Returns
        -------
        float
            Omega_l R [m/s].
        """
        return self.tip_speed_for(radius) * self.lower_speed_ratio

    def climb_ratio(self, radius: float) -> float:
        """Climb ratio on the (upper) rotor's tip speed (the paper's 'tip speed ratio' in axial flight).

        Parameters
        ----------
        radius : float
            Tip radius R [m].

        Returns
        -------
        float
            lambda_inf = V_inf / (Omega R) [-] (the lower rotor of a coaxial at its own speed sees
            lambda_inf / ``lower_speed_ratio``).
        """
        return self.climb_speed / self.tip_speed_for(radius)

    @property
    def density(self) -> float:
        """Air density rho [kg/m^3] (of ``atmosphere``)."""
        return self.atmosphere.density

    def with_climb_ratio(self, climb_ratio: float, radius: float) -> "OperatingPoint":
        """The same rotor speed and air with the climb speed set from a climb ratio.

        Parameters
        ----------
        climb_ratio : float
            lambda_inf = V_inf / (Omega R) [-], on the (upper) rotor's tip speed.
        radius : float
            Tip radius R [m], converting it to V_inf = lambda_inf Omega R.

        Returns
        -------
        OperatingPoint
            A copy with ``climb_speed`` = lambda_inf Omega R [m/s].
        """
        from dataclasses import replace

        return replace(self, climb_speed=float(climb_ratio) * self.tip_speed_for(radius))


def require_equal_rotor_speeds(operating: OperatingPoint, what: str) -> None:
    """Raise :class:`~coaxrotor.InputError` where a coaxial operating point has rotors at different
    speeds (``operating.lower_speed_ratio`` not 1) and ``what`` (a solver, named in the message) runs
    both rotors at one speed."""
    ratio = getattr(operating, "lower_speed_ratio", 1.0)
    if ratio != 1.0:
        raise InputError("operating.lower_speed_ratio", ratio, f"1 (equal rotor speeds): {what} runs both rotors at "
                         "one speed (rotors at their own speeds: solve_coaxial, trim_coaxial, the case-file run and "
                         "validate)")
