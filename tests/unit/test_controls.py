"""The one trim driver (coaxrotor.controls) and the one rotor-pair result family."""

import math

import numpy as np
import pytest

from coaxrotor.controls import (ControlResiduals, bracketed_root, find_brackets, newton_step, solve_newton,
                                solve_scalar)


def test_newton_step_closed_forms_match_linear_solve_and_limit():
    J = np.array([[2.0, 0.5], [0.3, 1.5]])
    g = np.array([0.4, -0.2])
    assert np.allclose(newton_step(g, J), -np.linalg.solve(J, g), rtol=1e-14)
    J3 = np.array([[2.0, 0.1, 0.0], [0.0, 1.0, 0.2], [0.3, 0.0, 4.0]])
    g3 = np.array([1.0, 2.0, 3.0])
    assert np.allclose(newton_step(g3, J3), -np.linalg.solve(J3, g3))
    s = newton_step(g, J, max_step=0.01)
    assert math.isclose(np.max(np.abs(s)), 0.01)
    # direction kept
    full = newton_step(g, J)
    assert np.allclose(s / np.linalg.norm(s), full / np.linalg.norm(full))
    assert newton_step([1.0], [[0.0]]) is None
    assert newton_step(g, np.ones((2, 2))) is None


def test_solve_scalar_newton_converges_quadratically():
    calls = []

    def f(x):
        calls.append(x)
        return x**3 - 2.0, 3 * x**2

    sol = solve_scalar(f, 1.0, 0.0, 3.0)
    assert sol.converged and sol.method == "newton"
    assert abs(sol.x[0] - 2 ** (1 / 3)) < 1e-12
    assert sol.n_evaluations <= 7


def test_solve_scalar_falls_back_to_brent_past_a_maximum():
    # "stall": rising then falling; Newton from the falling side with increasing=True must not walk away
    f = lambda x: (math.sin(x) - 0.5, math.cos(x))
    sol = solve_scalar(f, 2.5, 0.0, 3.0, increasing=True)
    assert sol.converged and sol.method == "bracketing"
    assert abs(sol.x[0] - math.pi / 6) < 1e-12


def test_solve_scalar_reports_unreachable_target_with_samples():
    sol = solve_scalar(lambda x: (math.sin(x) - 2.0, math.cos(x)), 0.5, 0.0, 3.0, increasing=True)
    assert not sol.converged
    xs, vals = sol.samples
    assert len(xs) == len(vals) and max(vals) < 0
    assert "no sign change" in sol.message


def test_solve_scalar_prefers_the_root_nearest_the_guess():
    # two roots (0.5 and 2.5) and a flat derivative so that Newton cannot start
    f = lambda x: ((x - 0.5) * (x - 2.5), math.nan)
    assert abs(solve_scalar(f, 2.4, 0.0, 3.0, prefer=2.4).x[0] - 2.5) < 1e-12
    assert abs(solve_scalar(f, 2.4, 0.0, 3.0).x[0] - 0.5) < 1e-12


def test_solve_newton_two_controls_and_backtracking():
    def evaluate(x):
        g = (math.atan(x[0] + x[1]) - 0.3, x[0] - 2 * x[1])
        d = 1.0 / (1.0 + (x[0] + x[1]) ** 2)
        return ControlResiduals(g, ((d, d), (1.0, -2.0)), max(abs(g[0]), abs(g[1])))

    sol, last = solve_newton(evaluate, [0.5, -0.4], -2.0, 2.0, max_step=10.0)
    assert sol.converged and last.norm <= 1e-10
    s = math.tan(0.3)
    assert np.allclose(sol.x, (2 * s / 3, s / 3), atol=1e-10)


def test_solve_newton_stops_when_not_usable():
    ev = lambda x: ControlResiduals((x[0] - 1.0,), ((1.0,),), abs(x[0] - 1.0), newton_usable=False)
    sol, _ = solve_newton(ev, [0.0], -2.0, 2.0)
    assert not sol.converged and sol.n_evaluations == 1


def test_find_brackets_all_and_bracketed_root():
    found, (xs, vals) = find_brackets(lambda x: math.cos(3 * x), 0.0, 3.0, 40, first_only=False)
    assert len(found) == 3
    x, n = bracketed_root(lambda x: math.cos(3 * x), *found[1])
    assert abs(x - math.pi / 2) < 1e-12 and n > 0


def test_one_rotor_pair_family_and_one_figure_of_merit():
    from coaxrotor.cases import harrington as H
    from coaxrotor.fvm.results import FVMSolution
    from coaxrotor.metrics import coaxial_figures_of_merit, figure_of_merit_coleman
    from coaxrotor.results import CoaxialResult, RotorSystem
    from coaxrotor.trim import trim_coaxial

    assert issubclass(CoaxialResult, RotorSystem) and issubclass(FVMSolution, RotorSystem)
    res = trim_coaxial(H.harrington_rotor(2, "paper"), H.operating_point(470.0), 0.004)
    assert res.converged
    assert res.CT == pytest.approx(res.upper.CT + res.lower.CT, rel=1e-15)
    assert res.figure_of_merit == pytest.approx(float(figure_of_merit_coleman(res.CT, res.CP)), rel=1e-15)
    assert res.figures_of_merit() == coaxial_figures_of_merit(res)
    assert abs(res.torque_imbalance) <= 1e-9 * res.upper.CQ
