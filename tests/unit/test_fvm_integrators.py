"""Time-marching schemes on the canonical (psi, zeta) problem, alone (no rotor involved)."""

import math

import numpy as np
import pytest

from coaxrotor._validation import InputError
from coaxrotor.fvm import FVMSettings
from coaxrotor.fvm.canonical import PrescribedFieldProblem
from coaxrotor.fvm.integrators import (
    DEFAULT_PC2B_CONSTANT,
    PC2B_CONSTANT,
    PredictorCorrector,
    make_integrator,
    pc2b_amplification,
)


def _error(integrator, steps_per_rev, wake_revs=2.0, march_revs=1.0, exact_history=True):
    d = 2.0 * math.pi / steps_per_rev
    n_ages = int(round(wake_revs * steps_per_rev)) + 1
    pb = PrescribedFieldProblem(d, n_ages)
    older = [[pb.exact(-1)], [pb.exact(-2)]] if exact_history else ()
    integrator.initialize([pb.exact(0)], older)
    k_end = int(round(march_revs * steps_per_rev))
    for k in range(1, k_end + 1):
        integrator.step(pb, k)
    return float(np.max(np.linalg.norm(integrator.positions[0] - pb.exact(k_end), axis=-1))), pb


def _order(make, ns=(18, 36, 72)):
    errs = np.array([_error(make(), n)[0] for n in ns])
    return np.log2(errs[:-1] / errs[1:]), errs


@pytest.mark.parametrize("constant", [0.0, 1.0 / 16.0, 1.0 / 8.0])
def test_pc2b_is_second_order_in_the_step(constant):
    orders, errs = _order(lambda: PredictorCorrector(constant))
    print(f"PC2B c={constant:.4f}: errors {errs}, observed orders {orders}")
    assert np.all(orders > 1.8) and np.all(orders < 2.3)


def test_euler_is_first_order():
    orders, _ = _order(lambda: make_integrator("euler"))
    assert np.all(orders > 0.9) and np.all(orders < 1.15)


def test_pc2b_error_constant_grows_with_c():
    """Step refinement part of the choice of c (docs/fvm.md): the error constant grows with c."""
    e0 = _error(PredictorCorrector(0.0), 36)[0]
    e16 = _error(PredictorCorrector(1 / 16), 36)[0]
    e8 = _error(PredictorCorrector(1 / 8), 36)[0]
    assert e0 < e16 < e8


def test_two_velocity_sweeps_per_step():
    err, pb = _error(make_integrator("pc2b"), 18, march_revs=1.0)
    assert pb.n_evaluations == 2 * 18
    _, pb = _error(make_integrator("euler"), 18, march_revs=1.0)
    assert pb.n_evaluations == 18


def test_start_without_history_is_still_second_order():
    errs = [_error(PredictorCorrector(1 / 16), n, exact_history=False)[0] for n in (18, 36, 72)]
    orders = np.log2(np.array(errs[:-1]) / np.array(errs[1:]))
    assert np.all(orders > 1.7)


def test_long_run_on_the_canonical_problem_stays_bounded():
    """20 revolutions: the PC2B error stays at its one-revolution level (no growing mode)."""
    d = 2.0 * math.pi / 24
    pb = PrescribedFieldProblem(d, 49)
    integ = PredictorCorrector(1 / 16)
    integ.initialize([pb.exact(0)])
    errors = []
    for k in range(1, 20 * 24 + 1):
        integ.step(pb, k)
        if k % 24 == 0:
            errors.append(np.max(np.linalg.norm(integ.positions[0] - pb.exact(k), axis=-1)))
    assert max(errors[2:]) < 1.5 * errors[2]


def test_parasitic_modes_choice_of_constant():
    """Von Neumann analysis for pure convection: c = 1/8 leaves a parasitic root on the unit circle
    (undamped saw-tooth modes); c = 1/16 damps all parasitic roots; c > 1/8 is unstable."""

    def worst_parasitic(c, growth=0.0):
        worst = 0.0
        for th in np.linspace(0.0, math.pi, 361):
            roots = pc2b_amplification(c, growth, th)
            phys = np.argmin(np.abs(roots - np.exp(-1j * th + growth)))
            others = np.delete(roots, phys)
            if others.size:
                worst = max(worst, float(np.max(np.abs(others))))
        return worst

    assert worst_parasitic(1 / 8) == pytest.approx(1.0, abs=1e-6)
    assert worst_parasitic(1 / 16) < 0.75
    assert worst_parasitic(0.2) > 1.0
    assert DEFAULT_PC2B_CONSTANT == PC2B_CONSTANT == 1 / 8  # the published PC2B
    # the physical root is never amplified; long waves keep their amplitude, short ones are damped
    mags = []
    for th in np.linspace(0.0, math.pi, 181):
        roots = pc2b_amplification(1 / 16, 0.0, th)
        mags.append(abs(roots[np.argmin(np.abs(roots - np.exp(-1j * th)))]))
    assert max(mags) <= 1.0 + 1e-12
    assert mags[6] > 0.9999  # theta = 6 deg per step
    assert min(mags) < 0.95


def test_integrator_options_are_validated():
    with pytest.raises(InputError):
        make_integrator("rk4")
    with pytest.raises(InputError):
        PredictorCorrector(0.6)


def _default_scheme():
    st = FVMSettings()
    return make_integrator(st.integrator, st.pc2b_constant, st.marching_frame)


def test_default_scheme_is_second_order_and_beats_euler_at_every_step():
    """The default (PC2C with rotating-frame differences) against first-order Euler, step
    refinement on the canonical problem (docs/fvm.md, FVM-B)."""
    ns = (18, 36, 72)
    e_def = np.array([_error(_default_scheme(), n)[0] for n in ns])
    e_eul = np.array([_error(make_integrator("euler"), n)[0] for n in ns])
    orders = np.log2(e_def[:-1] / e_def[1:])
    print(f"default {e_def}, Euler {e_eul}, orders {orders}")
    assert np.all(orders > 1.8)
    assert np.all(e_def < 0.1 * e_eul)


@pytest.mark.parametrize("constant", [0.0, 1.0 / 16.0, 1.0 / 8.0])
def test_rotating_frame_is_second_order(constant):
    orders, errs = _order(lambda: PredictorCorrector(constant, "rotating"))
    assert np.all(orders > 1.8) and np.all(orders < 2.3)
    # a wake steady in the blade frame carries no rotation error: far below the inertial form
    assert errs[1] < 0.2 * _error(PredictorCorrector(constant), 36)[0]


def test_default_long_run_stays_bounded_and_published_pc2b_rotating_does_not():
    """20 revolutions from a start without history: the default stays at its one-revolution error;
    c = 1/8 in the rotating frame excites its undamped parasitic mode (docs/fvm.md)."""
    d = 2.0 * math.pi / 18

    def run(integ, revs=20):
        pb = PrescribedFieldProblem(d, 37)
        integ.initialize([pb.exact(0)])
        errs = []
        for k in range(1, revs * 18 + 1):
            integ.step(pb, k)
            if k % 18 == 0:
                errs.append(np.max(np.linalg.norm(integ.positions[0] - pb.exact(k), axis=-1)))
        return errs

    e = run(_default_scheme())
    assert max(e[2:]) < 1.5 * e[2]
    assert run(PredictorCorrector(1 / 8, "rotating"), 10)[-1] > 1.0


def test_rotating_frame_needs_rotation_senses():
    class Bare:
        step_angle, rotor_speed = 0.1, 1.0

        def boundary(self, k):
            return [np.zeros((1, 3))]

        def velocity(self, k, positions, final):
            return [np.zeros_like(p) for p in positions]

    integ = PredictorCorrector(0.0, "rotating")
    integ.initialize([np.zeros((1, 4, 3))])
    with pytest.raises(InputError):
        integ.step(Bare(), 1)
