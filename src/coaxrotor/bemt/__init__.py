"""Blade element momentum theory for single and coaxial rotors (Leishman & Ananthan 2006, Eqs. 4-19)."""

from .solver import (
    BEMTSettings,
    PreparedCoaxial,
    PreparedRotor,
    RotorAir,
    prepare_coaxial,
    prepare_rotor,
    rotor_result,
    solve_coaxial,
    solve_rotor,
    solve_stations,
)
from .presets import FIDELITIES, PAIR_OPTIONS, PRESETS, Preset, bemt_preset, describe_presets, fidelity_preset

__all__ = [
    "BEMTSettings",
    # named physics presets (the one registry: coaxrotor.bemt.presets)
    "PRESETS",
    "Preset",
    "bemt_preset",
    "describe_presets",
    "fidelity_preset",
    "FIDELITIES",
    "PAIR_OPTIONS",
    "PreparedCoaxial",
    "PreparedRotor",
    "prepare_coaxial",
    "prepare_rotor",
    "solve_coaxial",
    "solve_rotor",
    # station-level API (trims, optimum design, contra-rotating propellers build on it)
    "RotorAir",
    "solve_stations",
    "rotor_result",
]
