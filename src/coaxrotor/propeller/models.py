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

    form : "general" (phi = atan(lambda / (r (1 - a'))), lift and drag resolved through phi) or
        "small-angle" (the paper's Eqs. 12-19).
    swirl : tangential induction (general form only).
    tip_loss, hub_loss : "prandtl-sine" (Glauert's propeller form f = (B/2)(1 - r)/(r sin phi)),
        "prandtl" (the paper's Eq. 10, phi in place of sin phi) or "none"; the hub factor uses
        (r - r_hub)/r_hub with r_hub the blade's root cutout.
    reynolds : "local" (section polars at each station's Reynolds number) or a reference Reynolds
        number used everywhere.
    mach : "local" (compressible tables at the station's helical Mach number) or "incompressible".
    transition : boundary-layer transition of the NeuralFoil polars, "tripped" (x/c = 0.05) or "free".
    n_stations, spacing : radial discretisation of the core BEMT.
    The BEMT switches default to the "propeller" preset (:mod:`coaxrotor.bemt.presets`).
    lift_scale : DIAGNOSTIC ONLY (default 1 = the model): section lift multiplied about the
        zero-lift angle, for the sensitivity studies of the validation note
        (``coaxrotor.propeller.sections``); not a physical model, never to be tuned into a default.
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
        """The core BEMT settings of these switches; ``overrides`` set further BEMTSettings fields
        (e.g. :data:`PAIR_OPTIONS` for a contra-rotating pair)."""
        base = {b: getattr(self, p) for p, b in _BEMT_FIELDS.items()}
        return BEMTSettings(**(base | overrides))

    @classmethod
    def fidelity(cls, name: str) -> "PropellerPhysics":
        """"best": the defaults (the "propeller" preset); "paper": the paper's BEMT (the
        "propeller-paper" preset: small-angle form, no swirl, Eq. 10 tip loss, no hub loss) on the
        same section tables."""
        return cls.from_preset(fidelity_preset(name, "propeller"))

    @classmethod
    def from_preset(cls, name: str, **changes) -> "PropellerPhysics":
        """The switches of a single-propeller preset of :data:`coaxrotor.bemt.presets.PRESETS` (one
        that sets no BEMTSettings field beyond these switches away from its default), ``changes``
        setting further PropellerPhysics fields."""
        s = bemt_preset(name)
        if _extra_fields(s):
            fits = [n for n in PRESETS if not _extra_fields(bemt_preset(n))]
            raise InputError("preset", name, "a single-propeller preset (" + ", ".join(repr(n) for n in fits)
                             + f"); {name!r} also sets " + ", ".join(_extra_fields(s)))
        return cls(**({p: getattr(s, b) for p, b in _BEMT_FIELDS.items()} | changes))

    def replace(self, **changes) -> "PropellerPhysics":
        return replace(self, **changes)

    def describe(self) -> str:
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
    ``blade_angle_reference`` says how the quoted blade angle relates to the chord line."""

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
        return 2.0 * self.rotor.radius

    @property
    def radius(self) -> float:
        return self.rotor.radius

    def with_blade_angle(self, beta075: float) -> "PropellerModel":
        """The same propeller with its blades set to the quoted angle ``beta075`` [rad] at 0.75R
        (valid for models whose collective is the quoted angle, e.g. NACA 658)."""
        if not self.name.startswith("naca658"):
            raise InputError("model", self.name, "a propeller with an adjustable blade angle (naca658)")
        deg = math.degrees(beta075)
        return replace(self, name=f"naca658-{deg:g}deg", collective=float(beta075), beta075=float(beta075))


def contra_rotating_pair(front: Rotor, rear: Rotor | None = None, separation: float = 0.0,
                         wake_contraction: float = 1.0) -> CoaxialRotor:
    """A contra-rotating pair from two rotors (the same blade front and rear by default): the front
    rotor is the coaxial's ``upper``, the rear its ``lower``; the rear turns the other way."""
    rear = rear if rear is not None else front
    other = "clockwise" if front.rotation == "counterclockwise" else "counterclockwise"
    return CoaxialRotor(front, Rotor(rear.blade, other), separation=separation, wake_contraction=wake_contraction)


__all__ = ["PAIR_OPTIONS", "PropellerPhysics", "PropellerModel", "contra_rotating_pair"]
