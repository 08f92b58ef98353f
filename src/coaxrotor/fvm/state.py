"""The free wake's state: one object that integrators advance, checkpoints store and tests compare.

Following OpenFAST's free-wake module OLAF, the wake is a state plus a derivative function
(``RotorWakeProblem.derivative``, docs/fvm.md "Solver structure"): an integrator
(``coaxrotor.fvm.integrators``) takes a :class:`WakeState` and returns the next one; it owns no
positions. A state holds everything the march needs to continue from time level k:

* the Lagrangian marker positions of level k per family of lines (the lumped free filaments,
  then the near-wake trailers), and the older levels a multi-level scheme differences (PC2B);
* the filament segment circulations of the last accepted level and that level's index;
* the warm start of the blade's circulation iteration (bound circulation and pitch correction);
* the controls and the far-wake descent speed the march set: collectives, far-wake speed;
* the node where the root filament leaves each rotor's blade (placed from the first loading).

Core radii are not stored: they follow from the wake age of every segment (its index) and its
circulation (``coaxrotor.fvm.cores.core_radius``).

A state is immutable (frozen, read-only arrays), so the derivative cannot modify it; ``replace``
makes the next one, sharing the arrays that did not change. ``to_arrays`` / ``from_arrays`` (and
``save`` / ``load``, a NumPy ``.npz`` file) round-trip it bit for bit.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, NamedTuple

import numpy as np

from .._validation import InputError


class WakeDiverged(RuntimeError):
    """Non-finite positions, velocities or circulation appeared during the time march."""


def _frozen_array(a, dtype=float) -> np.ndarray:
    """``a`` as a read-only array (a copy when it is not already a read-only array of ``dtype``)."""
    if isinstance(a, np.ndarray) and a.dtype == dtype and not a.flags.writeable:
        return a
    out = np.array(a, dtype=dtype)
    out.flags.writeable = False
    return out


def _families(levels) -> tuple[np.ndarray, ...]:
    return tuple(_frozen_array(p) for p in levels)


@dataclass(frozen=True, eq=False)
class WakeState:
    """State of a free-vortex wake at time level k (``time_index``), azimuth k * step_angle.

    Parameters
    ----------
    time_index : int
        Time level k of ``positions`` (blade azimuth k * step_angle from the start [rad]).
    positions : sequence of arrays
        Marker positions [m], inertial frame, one array (n_lines, n_ages + 1, 3) per family:
        for a rotor wake 0 = lumped free filaments, 1 = near-wake trailers. Age 0 is the
        trailing-edge node the line leaves from.
    older : sequence of sequences of arrays
        Positions [m] of levels k-1, k-2 (newest first, at most two), for multi-level schemes;
        empty at the start.
    strength : array (n_filaments, n_ages)
        Circulation [m^2/s] of every filament segment (sign: about the segment direction, from
        the younger to the older marker) of level ``strength_level``; empty for a wake without
        filament strengths (a canonical marker problem).
    strength_level : int
        Level whose blade solution gave ``strength``: k (accepted) or k-1 (level k not yet
        evaluated on its final geometry); -1 before the first step.
    bound_circulation : array (n_panels_total,)
        Bound circulation [m^2/s] of every panel of every blade of the last blade solve: the warm
        start of the next.
    pitch_correction : array (n_panels_total,)
        Decambering pitch correction dtheta [rad] of every panel (warm start).
    collectives : tuple of float
        Collective pitch [rad] of each rotor (upper first) at r = 0.
    far_wake_speed : float
        Descent speed [m/s] of the prescribed far wake.
    root_release : tuple of (int, int)
        Per rotor, the trailing-edge node where the root filament leaves the blade and the node of
        peak circulation it was placed from (``RotorWakeProblem.place_root_vortex``); empty when the
        release nodes of the discretisation are used.
    """

    time_index: int
    positions: tuple[np.ndarray, ...]
    older: tuple[tuple[np.ndarray, ...], ...] = ()
    strength: np.ndarray = field(default_factory=lambda: _frozen_array(np.zeros((0, 0))))
    strength_level: int = -1
    bound_circulation: np.ndarray = field(default_factory=lambda: _frozen_array(np.zeros(0)))
    pitch_correction: np.ndarray = field(default_factory=lambda: _frozen_array(np.zeros(0)))
    collectives: tuple[float, ...] = ()
    far_wake_speed: float = 0.0
    root_release: tuple[tuple[int, int], ...] = ()

    def __post_init__(self):
        put = object.__setattr__
        put(self, "time_index", int(self.time_index))
        put(self, "positions", _families(self.positions))
        put(self, "older", tuple(_families(level) for level in self.older)[:2])
        for level in self.older:
            if len(level) != len(self.positions):
                raise InputError("older", len(level), f"{len(self.positions)} families per level, as positions")
        put(self, "strength", _frozen_array(self.strength))
        put(self, "strength_level", int(self.strength_level))
        put(self, "bound_circulation", _frozen_array(self.bound_circulation))
        put(self, "pitch_correction", _frozen_array(self.pitch_correction))
        put(self, "collectives", tuple(float(c) for c in self.collectives))
        put(self, "far_wake_speed", float(self.far_wake_speed))
        put(self, "root_release", tuple((int(a), int(b)) for a, b in self.root_release))

    def replace(self, **changes: Any) -> "WakeState":
        """Returns a new state with ``changes`` (keyword arguments named as the constructor's
        fields); the arrays that do not change are shared."""
        return dataclasses.replace(self, **changes)

    def copy(self) -> "WakeState":
        """Returns a state equal to this one that shares no arrays with it."""
        return WakeState.from_arrays({k: np.array(v, copy=True) for k, v in self.to_arrays().items()})

    # ------------------------------------------------------------------ checkpoints
    def to_arrays(self) -> dict[str, np.ndarray]:
        """Returns every field as a dict of NumPy arrays (the names ``from_arrays`` expects;
        ``np.savez``-ready): positions as ``positions_<family>``, older levels as
        ``older_<level>_<family>``."""
        out = {
            "time_index": np.array(self.time_index),
            "strength_level": np.array(self.strength_level),
            "strength": np.array(self.strength),
            "bound_circulation": np.array(self.bound_circulation),
            "pitch_correction": np.array(self.pitch_correction),
            "collectives": np.array(self.collectives, dtype=float),
            "far_wake_speed": np.array(self.far_wake_speed),
            "root_release": np.array(self.root_release, dtype=np.int64).reshape(-1, 2),
            "n_families": np.array(len(self.positions)),
            "n_older": np.array(len(self.older)),
        }
        for f, p in enumerate(self.positions):
            out[f"positions_{f}"] = np.array(p)
        for j, level in enumerate(self.older):
            for f, p in enumerate(level):
                out[f"older_{j}_{f}"] = np.array(p)
        return out

    @classmethod
    def from_arrays(cls, arrays) -> "WakeState":
        """Returns the state written by :meth:`to_arrays`; ``arrays`` is a mapping of arrays (e.g.
        an open ``.npz`` file). Raises ``InputError`` naming a missing key."""
        try:
            n_fam = int(arrays["n_families"])
            n_older = int(arrays["n_older"])
            return cls(
                time_index=int(arrays["time_index"]),
                positions=[arrays[f"positions_{f}"] for f in range(n_fam)],
                older=[[arrays[f"older_{j}_{f}"] for f in range(n_fam)] for j in range(n_older)],
                strength=arrays["strength"], strength_level=int(arrays["strength_level"]),
                bound_circulation=arrays["bound_circulation"], pitch_correction=arrays["pitch_correction"],
                collectives=tuple(np.asarray(arrays["collectives"], dtype=float)),
                far_wake_speed=float(arrays["far_wake_speed"]),
                root_release=tuple(map(tuple, np.asarray(arrays["root_release"]).reshape(-1, 2))),
            )  # fmt: skip
        except KeyError as exc:
            raise InputError("wake state arrays", sorted(arrays), f"the keys of WakeState.to_arrays (missing {exc})") from None

    def save(self, path) -> Path:
        """Write the state to ``path`` (a NumPy ``.npz`` file, suffix added if missing).
        Returns the path written."""
        path = Path(path)
        if path.suffix != ".npz":
            path = path.with_name(path.name + ".npz")
        np.savez(path, **self.to_arrays())
        return path

    @classmethod
    def load(cls, path) -> "WakeState":
        """Returns the state saved by :meth:`save` at ``path`` (a ``.npz`` file)."""
        with np.load(Path(path)) as data:
            return cls.from_arrays(data)

    def __eq__(self, other) -> bool:
        """Bitwise equality of every field (arrays compared element by element, shapes included)."""
        if not isinstance(other, WakeState):
            return NotImplemented
        a, b = self.to_arrays(), other.to_arrays()
        return a.keys() == b.keys() and all(
            a[k].shape == b[k].shape and np.array_equal(a[k], b[k], equal_nan=True) for k in a
        )

    __hash__ = None  # mutable-looking arrays: states are compared, not hashed


class Evaluation(NamedTuple):
    """What a wake problem's derivative returns for one state.

    velocities : marker velocities [m/s], one array per family, shaped as the state's positions;
    state : the state to continue from (the evaluated one with its warm start updated and, for
    an accepted evaluation, the evaluated level's filament strengths committed);
    blade : the blade (lifting-line) solution behind the velocities (``lifting_line.BladeSolution``),
    None for problems without blades."""

    velocities: list
    state: WakeState
    blade: Any = None
