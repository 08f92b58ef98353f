"""The free wake as a state plus a derivative: checkpoints, swappable integrators, a pure derivative."""

import math

import numpy as np
import pytest

from coaxrotor import Blade, CoaxialRotor, OperatingPoint, Rotor
from coaxrotor._validation import InputError
from coaxrotor.fvm import FVMSettings, solve_fvm, trim_fvm, trim_sweep_fvm
from coaxrotor.fvm.integrators import ExplicitEuler, PredictorCorrector
from coaxrotor.fvm.solver import _build, _March
from coaxrotor.fvm.state import WakeState

BLADE = Blade(radius=1.0, n_blades=2, chord=0.06, root_cutout=0.15)
OP = OperatingPoint(tip_speed=100.0)
THETA = (math.radians(8.0), math.radians(8.5))
# one trailed filament with the root vortex placed from the loading (the state carries the
# release node), PC2B with c != 0 (the state carries the older levels it differences)
SETTINGS = FVMSettings.quick(
    azimuth_step=math.radians(20.0), n_panels=8, wake_revolutions=3.0, free_wake_revolutions=2.0,
    trailed_filaments=1, root_vortex="centroid", integrator="pc2b", pc2b_constant=1 / 16,
)  # fmt: skip


def _coaxial():
    return CoaxialRotor(Rotor(BLADE, "clockwise"), Rotor(BLADE, "counterclockwise"), separation=0.2)


def _march(state=None, settings=SETTINGS):
    problem, st = _build(_coaxial(), OP, THETA, settings)
    march = _March(problem, st)
    march.start(state)
    return problem, march


@pytest.fixture(scope="module")
def marched():
    """A coaxial wake one revolution and three steps into its march (far-wake speed already reset)."""
    problem, march = _march()
    march.revolution()
    for _ in range(3):
        march.step()
    return problem, march.state


def test_checkpoint_restored_and_marched_is_bit_identical(marched, tmp_path):
    _, state = marched
    assert state.root_release and len(state.older) == 2
    # uninterrupted: the same march goes on for one revolution
    problem, march = _march()
    march.revolution()
    for _ in range(3):
        march.step()
    assert march.state == state
    totals = march.revolution()
    # interrupted: the state written to disk, read back into a new problem and march
    path = state.save(tmp_path / "wake")
    restored = WakeState.load(path)
    assert restored == state and restored is not state
    _, resumed = _march(restored)
    assert resumed.revolution() == totals  # bitwise equal floats
    assert resumed.state == march.state
    for a, b in zip(resumed.records, march.records[-len(resumed.records):]):
        assert a["level"] == b["level"]
        for ra, rb in zip(a["rotors"], b["rotors"]):
            assert all(np.array_equal(ra[key], rb[key]) for key in ra)


def test_state_round_trips_through_arrays(marched):
    _, state = marched
    arrays = state.to_arrays()
    again = WakeState.from_arrays(arrays)
    assert again == state
    assert again.collectives == state.collectives and again.root_release == state.root_release
    moved = state.replace(positions=[p + 1e-12 for p in state.positions])
    assert moved != state
    assert state.replace(far_wake_speed=state.far_wake_speed * (1 + 1e-15)) != state
    del arrays["strength"]
    with pytest.raises(InputError):
        WakeState.from_arrays(arrays)


def test_derivative_does_not_modify_the_state(marched):
    problem, state = marched
    before = state.copy()
    first = problem.derivative(state, True)
    assert state == before
    # read-only arrays: the derivative (or anything else) cannot write into a state
    with pytest.raises(ValueError):
        state.positions[0][0, 0, 0] = 0.0
    # a pure function of the state: the same velocities again, and from (state, blade solution)
    second = problem.derivative(state, True)
    for a, b, c in zip(first.velocities, second.velocities, problem.marker_velocities(state, first.blade)):
        assert np.array_equal(a, b) and np.array_equal(a, c)
    # accepting commits this level's strengths (newest segment from the blade solve) in the new state
    assert first.state.strength_level == state.time_index
    assert np.array_equal(first.state.strength[:, 0], first.blade.fresh)
    assert np.array_equal(first.state.strength[:, 1:], state.strength[:, :-1])
    guess = problem.derivative(state, False)
    assert guess.state.strength_level == state.strength_level
    assert np.array_equal(guess.state.bound_circulation, first.blade.gamma)


def test_both_integrators_advance_the_same_state(marched):
    problem, state = marched
    before = state.copy()
    pc, pc_accepted = PredictorCorrector(1 / 16, "rotating").advance(problem, state)
    eu, eu_accepted = ExplicitEuler().advance(problem, state)
    assert state == before
    for s in (pc, eu):
        assert s.time_index == state.time_index + 1
        assert np.array_equal(s.older[0][0], state.positions[0])
        assert s.strength_level == state.time_index
    # the same accepted evaluation of the level they leave
    for a, b in zip(pc_accepted.velocities, eu_accepted.velocities):
        assert np.array_equal(a, b)
    # Euler is the explicit step along the characteristics with those velocities
    dt = problem.step_angle / problem.rotor_speed
    fil, v = state.positions[0], eu_accepted.velocities[0]
    assert np.array_equal(eu.positions[0][:, 1:], fil[:, :-1] + dt * v[:, :-1])
    # the corrector moves the markers differently, but by less than one step of convection
    diff = np.max(np.abs(pc.positions[0] - eu.positions[0]))
    assert 0.0 < diff < dt * np.max(np.abs(v))
    # and each scheme goes on from the other's state
    assert ExplicitEuler().advance(problem, pc)[0].time_index == state.time_index + 2
    assert PredictorCorrector(1 / 16).advance(problem, eu)[0].time_index == state.time_index + 2


def test_state_validates_families():
    with pytest.raises(InputError):
        WakeState(time_index=0, positions=[np.zeros((1, 3, 3)), np.zeros((1, 2, 3))], older=[[np.zeros((1, 3, 3))]])


def test_unequal_rotor_speeds_are_refused():
    op = OperatingPoint(tip_speed=100.0, lower_speed_ratio=1.1)
    for call in (lambda: solve_fvm(_coaxial(), op, THETA, SETTINGS),
                 lambda: trim_fvm(_coaxial(), op, 0.005, SETTINGS),
                 lambda: trim_sweep_fvm(_coaxial(), op, [0.004, 0.005], SETTINGS)):  # fmt: skip
        with pytest.raises(InputError, match="lower_speed_ratio"):
            call()
