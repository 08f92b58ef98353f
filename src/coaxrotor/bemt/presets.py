"""Named BEMT physics presets: the one registry of the settings the package's studies use.

Each :class:`Preset` names a set of :class:`~coaxrotor.bemt.BEMTSettings` field values; the fields
it does not set keep the BEMTSettings defaults (which are the paper's). :func:`bemt_preset` builds
the settings, with overrides; :func:`describe_presets` prints the table. The "fidelities" of the
built-in models (:data:`FIDELITIES`, "paper" and "best", e.g. ``harrington_rotor(1, "best")`` or
``PropellerPhysics.fidelity("paper")``) select a preset per model family through
:func:`fidelity_preset`: "best" is the "best-physics" preset for the rotors and "propeller" for the
propellers. Case files take ``[solver] preset = "<name>"``; the CLI ``--preset``.
"""

from __future__ import annotations

from dataclasses import dataclass, fields
from types import MappingProxyType

from .._validation import InputError, choice
from .solver import BEMTSettings

FIDELITIES = ("paper", "best")

# the core's coaxial options for a contra-rotating pair in axial flight: the developed, mass-conserving
# slipstream (carrying the front rotor's swirl to the rear rotor with ``swirl``) and the rear rotor's
# induced velocity at the front rotor
PAIR_OPTIONS = MappingProxyType({"lower_inflow": "developed", "upper_inflow": "lower-induced",
                                 "lower_swirl": "slipstream"})

_SETTINGS_FIELDS = tuple(f.name for f in fields(BEMTSettings))


@dataclass(frozen=True)
class Preset:
    """A named set of BEMTSettings field values.

    Parameters
    ----------
    name : str
        The registry key (used in case files and on the command line).
    description : str
        One line: what the preset models and where it is used.
    values : tuple or dict
        ``((field, value), ...)`` of the BEMTSettings fields it sets; the others keep their defaults.
        Validated at construction (each field must exist and the settings must build).
    """

    name: str
    description: str
    values: tuple = ()

    def __post_init__(self):
        object.__setattr__(self, "values", tuple((str(k), v) for k, v in dict(self.values).items()))
        for k, _ in self.values:
            choice(f"preset {self.name!r} field", k, _SETTINGS_FIELDS)
        self.settings()  # BEMTSettings validates the values

    def as_dict(self) -> dict:
        """Return the field values it sets, as a new dict."""
        return dict(self.values)

    def settings(self, **overrides) -> BEMTSettings:
        """Return the BEMTSettings of this preset.

        Parameters
        ----------
        **overrides
            Further BEMTSettings fields (validated there; an unknown field raises InputError).

        Returns
        -------
        BEMTSettings
            The preset's values over the defaults, then the overrides.
        """
        for k, v in overrides.items():
            if k not in _SETTINGS_FIELDS:
                raise InputError("override", k, "a BEMTSettings field (" + ", ".join(_SETTINGS_FIELDS) + ")")
        return BEMTSettings(**(self.as_dict() | overrides))


def _registry(*presets: Preset):
    return MappingProxyType({p.name: p for p in presets})


_PROPELLER = {"form": "general", "swirl": True, "tip_loss": "prandtl-sine", "root_loss": "prandtl-sine",
              "n_stations": 50, "spacing": "uniform"}

PRESETS = _registry(
    Preset("paper", "Leishman & Ananthan 2006: small-angle form (Eqs. 12-19), Prandtl tip loss (Eq. 10), "
           "upper rotor isolated (one-way coupling)"),
    Preset("best-physics", "Harrington 'best' fidelity: general-angle form with swirl, the lower rotor's induced "
           "inflow at the upper rotor", {"form": "general", "swirl": True, "upper_inflow": "lower-induced"}),
    Preset("propeller", "propeller 'best' fidelity (PropellerPhysics()): general form, swirl, Glauert "
           "(prandtl-sine) tip and hub loss, 50 uniform stations", _PROPELLER),
    Preset("propeller-paper", "propeller 'paper' fidelity: the paper's small-angle form, no swirl, Prandtl tip "
           "loss, no hub loss, 50 uniform stations",
           {"form": "small-angle", "swirl": False, "tip_loss": "prandtl", "root_loss": "none", "n_stations": 50,
            "spacing": "uniform"}),
    Preset("contra-rotating", "contra-rotating propeller pair in axial flight: the propeller preset with the "
           "developed slipstream, the front rotor's swirl at the rear rotor and the rear rotor's inflow at the front",
           _PROPELLER | PAIR_OPTIONS),
)

# the preset each fidelity selects, per family of built-in models
FIDELITY_PRESETS = MappingProxyType({
    "rotor": MappingProxyType({"paper": "paper", "best": "best-physics"}),
    "propeller": MappingProxyType({"paper": "propeller-paper", "best": "propeller"}),
})


def preset(name: str) -> Preset:
    """Return the registered :class:`Preset` called ``name``.

    Parameters
    ----------
    name : str
        A key of :data:`PRESETS` (InputError naming "preset" otherwise).

    Returns
    -------
    Preset
    """
    if not isinstance(name, str) or name not in PRESETS:
        raise InputError("preset", name, "one of " + ", ".join(repr(n) for n in PRESETS))
    return PRESETS[name]


def bemt_preset(name: str, **overrides) -> BEMTSettings:
    """Return the BEMTSettings of preset ``name`` (see :data:`PRESETS`).

    Parameters
    ----------
    name : str
        The preset, a key of :data:`PRESETS`.
    **overrides
        Further BEMTSettings fields, validated there.

    Returns
    -------
    BEMTSettings
    """
    return preset(name).settings(**overrides)


def fidelity_preset(fidelity: str, family: str = "rotor") -> str:
    """Return the preset name a model fidelity selects for a family of built-in models.

    Parameters
    ----------
    fidelity : str
        ``"paper"`` or ``"best"`` (:data:`FIDELITIES`).
    family : str, optional
        ``"rotor"`` (default; the Harrington rotors: "best" is "best-physics") or ``"propeller"``
        ("best" is "propeller").

    Returns
    -------
    str
        A key of :data:`PRESETS`.
    """
    choice("family", family, tuple(FIDELITY_PRESETS))
    choice("fidelity", fidelity, FIDELITIES)
    return FIDELITY_PRESETS[family][fidelity]


def describe_presets() -> str:
    """Return a printable table of the presets: name, description and the fields each sets."""
    width = max(len(n) for n in PRESETS)
    lines = [f"{'preset':<{width}s}  description / BEMTSettings fields set (the others keep their defaults)"]
    for p in PRESETS.values():
        sets = ", ".join(f"{k}={v!r}" for k, v in p.values) or "(none: the BEMTSettings defaults)"
        lines.append(f"{p.name:<{width}s}  {p.description}")
        lines.append(f"{'':<{width}s}    {sets}")
    return "\n".join(lines)


__all__ = ["FIDELITIES", "FIDELITY_PRESETS", "PAIR_OPTIONS", "PRESETS", "Preset", "bemt_preset", "describe_presets",
           "fidelity_preset", "preset"]
