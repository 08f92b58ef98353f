"""Propeller models: physics switches and the propeller ready to run (issue 6).

:class:`PropellerPhysics` gathers the switches that matter in axial flight (swirl, Prandtl tip and
hub loss, small-angle vs general-angle BEMT, section Reynolds and Mach dependence, boundary-layer
transition of the polars) and turns them into the core's :class:`~coaxrotor.bemt.BEMTSettings`
and section tables. :class:`PropellerModel` is a rotor with its collective and provenance;
:func:`contra_rotating_pair` makes a coaxial pair of two. The built-in propellers of the validation
(APC 10x7 SF, APC 4.2x4, NACA Report 658) are named cases: :mod:`coaxrotor.cases.propellers`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, fields, replace

from .._validation import InputError, choice, in_range
from ..bemt import BEMTSettings
from ..bemt.presets import FIDELITIES, PAIR_OPTIONS, PRESETS, bemt_preset, fidelity_preset
from ..geometry import CoaxialRotor, Rotor

# PAIR_OPTIONS (imported above, re-exported): the core's coaxial options for a contra-rotating pair in
# axial flight, defined with the presets in coaxrotor.bemt.presets ("contra-rotating" = "propeller" + them)

# PropellerPhysics field -> the BEMTSettings field it sets; its defaults are the "propeller" preset's
_BEMT_FIELDS = {"form": "form", "swirl": "swirl", "tip_loss": "tip_loss", "hub_loss": "root_loss",
                "n_stations": "n_stations", "spacing": "spacing"}
_BEST = bemt_preset("propeller")


@dataclass(frozen=True)
class PropellerPhysics:
    """Physics switches of a propeller calculation (strings, SI inside).

    The BEMT switches default to the "propeller" preset (:mod:`coaxrotor.bemt.presets`).

    Parameters
    ----------
    form : str
        "general" (phi = atan(lambda / (r (1 - a'))), lift and drag resolved through phi) or
        "small-angle" (the paper's Eqs. 12-19).
    swirl : bool
        Tangential induction (general form only).
    tip_loss : str
        "prandtl-sine" (Glauert's propeller form f = (B/2)(1 - r)/(r sin phi)), "prandtl" (the
        paper's Eq. 10, phi in place of sin phi) or "none".
    hub_loss : str
        The same choices for the hub; the hub factor uses (r - r_hub)/r_hub with r_hub the blade's
        root cutout.
    reynolds : str or float
        "local" (section polars at each station's Reynolds number) or a reference Reynolds number
        [-] used everywhere.
    mach : str
        "local" (compressible tables at the station's helical Mach number) or "incompressible".
    transition : str
        Boundary-layer transition of the NeuralFoil polars, "tripped" (x/c = 0.05) or "free".
    n_stations : int
        Number of annuli of the core BEMT.
    spacing : str
        Radial spacing of the annuli (a :class:`~coaxrotor.bemt.BEMTSettings` spacing).
    lift_scale : float
        DIAGNOSTIC ONLY (default 1 = the model): section lift multiplied about the zero-lift angle
        [-], for the sensitivity studies of the validation note (``coaxrotor.propeller.sections``);
        not a physical model, never to be tuned into a default.
    """

    form: str = _BEST.form
    swirl: bool = _BEST.swirl
    tip_loss: str = _BEST.tip_loss
    hub_loss: str = _BEST.root_loss
    reynolds: object = "local"
    mach: str = "local"
    transition: str = "tripped"
    n_stations: int = _BEST.n_stations
    spacing: str = _BEST.spacing
    lift_scale: float = 1.0

    def __post_init__(self):
        # BEMTSettings validates form/losses/swirl/stations
        self.bemt_settings()
        if isinstance(self.reynolds, str):
            choice("reynolds", self.reynolds, ("local",))
        else:
            in_range("reynolds", self.reynolds, 1.0, 1e9)
        choice("mach", self.mach, ("local", "incompressible"))
        choice("transition", self.transition, ("tripped", "free"))
        in_range("lift_scale", self.lift_scale, 0.5, 1.5)

    def bemt_settings(self, **overrides) -> BEMTSettings:
        """The core BEMT settings of these switches.

        Parameters
        ----------
        **overrides
            Further BEMTSettings fields (e.g. :data:`PAIR_OPTIONS` for a contra-rotating pair).

        Returns
        -------
        BEMTSettings
            The settings.
        """
        base = {b: getattr(self, p) for p, b in _BEMT_FIELDS.items()}
        return BEMTSettings(**(base | overrides))

    @classmethod
    def fidelity(cls, name: str) -> "PropellerPhysics":
        """The switches of a named fidelity.

        Parameters
        ----------
        name : str
            "best": the defaults (the "propeller" preset); "paper": the paper's BEMT (the
            "propeller-paper" preset: small-angle form, no swirl, Eq. 10 tip loss, no hub loss) on
            the same section tables.

        Returns
        -------
        PropellerPhysics
            The switches.
        """
        return cls.from_preset(fidelity_preset(name, "propeller"))

    @classmethod
    def from_preset(cls, name: str, **changes) -> "PropellerPhysics":
        """The switches of a single-propeller preset of :data:`coaxrotor.bemt.presets.PRESETS`.

        Parameters
        ----------
        name : str
            Preset name; one that sets no BEMTSettings field beyond these switches away from its
            default (else InputError).
        **changes
            Further PropellerPhysics fields.

        Returns
        -------
        PropellerPhysics
            The switches.
        """
        s = bemt_preset(name)
        if _extra_fields(s):
            fits = [n for n in PRESETS if not _extra_fields(bemt_preset(n))]
            raise InputError("preset", name, "a single-propeller preset (" + ", ".join(repr(n) for n in fits)
                             + f"); {name!r} also sets " + ", ".join(_extra_fields(s)))
        return cls(**({p: getattr(s, b) for p, b in _BEMT_FIELDS.items()} | changes))

    def replace(self, **changes) -> "PropellerPhysics":
        """A copy with ``changes`` (PropellerPhysics fields) applied.

        Returns
        -------
        PropellerPhysics
            The new switches (validated).
        """
        return replace(self, **changes)

    def describe(self) -> str:
        """One line stating the switches (written into the studies' outputs).

        Returns
        -------
        str
            The description.
        """
        return (f"{self.form} form, swirl {'on' if self.swirl else 'off'}, tip loss {self.tip_loss}, hub loss "
                f"{self.hub_loss}, Reynolds {self.reynolds}, Mach {self.mach}, transition {self.transition}, "
                f"{self.n_stations} stations"
                + ("" if self.lift_scale == 1.0 else f", DIAGNOSTIC lift scale {self.lift_scale:g}"))


def _extra_fields(settings: BEMTSettings) -> list[str]:
    """The BEMTSettings fields PropellerPhysics cannot hold that ``settings`` sets away from the defaults."""
    default = BEMTSettings()
    return [f.name for f in fields(BEMTSettings) if f.name not in _BEMT_FIELDS.values()
            and getattr(settings, f.name) != getattr(default, f.name)]


@dataclass(frozen=True)
class PropellerModel:
    """A propeller ready to run: the rotor, the collective added to its twist [rad], provenance.

    The blade angle at radius r is theta(r) = collective + twist(r) (chord line);
    ``blade_angle_reference`` says how the quoted blade angle relates to the chord line.

    Parameters
    ----------
    name : str
        Name of the propeller ("apc10x7sf", "naca658-25deg").
    rotor : Rotor
        The propeller as a rotor (twist = blade angle along the span on the chord line) [rad].
    collective : float
        Collective added to the twist [rad].
    description : str
        One line of provenance (geometry file, blades, diameter, section).
    blade_angle_reference : str, optional
        "chord" or "flat-face": the line the quoted blade angle is measured on.
    data_file : str or None, optional
        The measurement file of the validation (None: none).
    beta075 : float or None, optional
        Quoted blade angle at 0.75R [rad] (None: not a fixed setting).
    physics : PropellerPhysics, optional
        The physics switches the model was built with.
    """

    name: str
    rotor: Rotor
    collective: float
    description: str
    blade_angle_reference: str = "chord"
    data_file: str | None = None
    beta075: float | None = None  # quoted blade angle at 0.75R [rad] (None: not a fixed setting)
    physics: PropellerPhysics = field(default_factory=PropellerPhysics)

    @property
    def diameter(self) -> float:
        """Diameter D = 2R [m]."""
        return 2.0 * self.rotor.radius

    @property
    def radius(self) -> float:
        """Tip radius R [m]."""
        return self.rotor.radius

    def with_blade_angle(self, beta075: float) -> "PropellerModel":
        """The same propeller with its blades set to the quoted angle ``beta075`` [rad] at 0.75R
        (valid for models whose collective is the quoted angle, e.g. NACA 658).

        Parameters
        ----------
        beta075 : float
            Blade angle at 0.75R [rad].

        Returns
        -------
        PropellerModel
            The re-set propeller, named ``naca658-<deg>deg`` (InputError for another propeller).
        """
        if not self.name.startswith("naca658"):
            raise InputError("model", self.name, "a propeller with an adjustable blade angle (naca658)")
        deg = math.degrees(beta075)
        return replace(self, name=f"naca658-{deg:g}deg", collective=float(beta075), beta075=float(beta075))


def contra_rotating_pair(front: Rotor, rear: Rotor | None = None, separation: float = 0.0,
                         wake_contraction: float = 1.0) -> CoaxialRotor:
    """A contra-rotating pair from two rotors (the same blade front and rear by default): the front
    rotor is the coaxial's ``upper``, the rear its ``lower``; the rear turns the other way.

    Parameters
    ----------
    front : Rotor
        The front rotor.
    rear : Rotor, optional
        The rear rotor's blade (None: the front's); its rotation is set opposite to the front's.
    separation : float, optional
        Axial distance between the rotor planes [m].
    wake_contraction : float, optional
        Front slipstream radius at the rear rotor over R [-] (1: no contraction).

    Returns
    -------
    CoaxialRotor
        The pair.
    """
    rear = rear if rear is not None else front
    other = "clockwise" if front.rotation == "counterclockwise" else "counterclockwise"
    return CoaxialRotor(front, Rotor(rear.blade, other), separation=separation, wake_contraction=wake_contraction)


__all__ = ["PAIR_OPTIONS", "PropellerPhysics", "PropellerModel", "contra_rotating_pair"]
