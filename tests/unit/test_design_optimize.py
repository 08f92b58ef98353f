"""Multi-point optimiser: improves on its start, honours the constraints, reports infeasibility."""

import math

import numpy as np
import pytest

from coaxrotor import InputError
from coaxrotor.cases import mtr
from coaxrotor.design.optimize import (
    DesignCondition,
    Parameterisation,
    condition_performance,
    optimise,
    starting_design,
)

ST = mtr.mtr_settings(n_stations=50)


@pytest.fixture(scope="module")
def setup():
    template = mtr.mtr_coaxial(mtr.HYBRID_ROOT_CUTOUT, 1.0)
    conds = mtr.two_point_conditions(0.1)
    start = starting_design(template, conds, ST, "hybrid")
    return template, conds, start


def test_two_point_optimum_beats_the_hybrid_and_is_stall_free(setup):
    template, conds, start = setup
    par = Parameterisation(n_twist=8, n_chord=6, solidity_split=True)
    res = optimise(template, conds, start, ST, par, cl_margin=0.1, require_improvement=True, max_iterations=300)
    print(res.message, [(p.name, p.value) for p in res.start_performance], [(p.name, p.value) for p in res.performance])
    assert res.feasible and res.converged, res.message
    for ps, po in zip(res.start_performance, res.performance):
        assert po.converged
        assert po.value >= ps.value - 1e-6  # no condition worse than the hybrid
        assert abs(po.CT - conds[[c.name for c in conds].index(po.name)].CT) < 1e-9
        assert abs(po.torque_imbalance) < 1e-8
        assert po.min_stall_margin > -math.radians(0.05)  # below the lift limit everywhere
    assert res.performance[0].value > res.start_performance[0].value + 0.002  # hover FM gain
    assert res.start_performance[0].min_stall_margin < 0  # the hybrid is stalled in hover
    # net solidity held
    assert res.coaxial.upper.solidity + res.coaxial.lower.solidity == pytest.approx(2 * mtr.SOLIDITY, rel=2e-3)
    assert res.wall_time < 120


def test_infeasible_thrust_returns_least_infeasible_point(setup):
    template, _, start = setup
    conds = [DesignCondition("hover", 0.06, mtr.hover_operating(), "FM", 1.0, 0.82)]  # far beyond stall
    res = optimise(template, conds, start, ST, Parameterisation(n_twist=5, n_chord=4), max_iterations=25)
    assert not res.feasible
    assert res.message.startswith("infeasible")
    assert np.all(np.isfinite(res.geometry.twist_upper))


def test_bounds_excluding_every_design(setup):
    template, conds, start = setup
    # chord bounds far below the reference chord: the solidity cannot be held
    par = Parameterisation(n_twist=5, n_chord=4, chord_min=0.1, chord_max=0.2)
    res = optimise(template, conds, start, ST, par, max_iterations=20)
    assert not res.feasible
    assert res.message.startswith("infeasible") and "violation" in res.message


def test_bad_conditions():
    with pytest.raises(InputError):
        DesignCondition("hover", -0.01, mtr.hover_operating())
    with pytest.raises(InputError):
        DesignCondition("hover", 0.01, mtr.hover_operating(), metric="eta")  # eta is zero in hover
    with pytest.raises(InputError):
        Parameterisation(n_twist=3)
    with pytest.raises(InputError):
        Parameterisation(chord_min=2.0, chord_max=1.0)


def test_exported_design_reproduces_the_optimiser(setup):
    template, conds, start = setup
    res = optimise(template, conds, start, ST, Parameterisation(n_twist=5, n_chord=4), max_iterations=60)
    again = condition_performance(res.coaxial, conds[1], ST)
    assert again.value == pytest.approx(res.performance[1].value, rel=1e-9)
    # the exported blade's chord is the spline at the design stations
    r = res.geometry.r
    np.testing.assert_allclose(res.coaxial.upper.blade.chord_at(r), res.geometry.chord_upper, rtol=1e-9)


def test_multistart_on_the_sweep_engine_ranks_the_results(setup):
    """optimise_multistart runs optimise from each start (here in-process; the same tasks go to Dask
    with scheduler=None or an address) and returns them best first, each equal to a direct call."""
    from coaxrotor.design.optimize import optimise_multistart

    template, conds, start = setup
    par = Parameterisation(n_twist=5, n_chord=4)
    other = starting_design(template, conds, ST, "ideal")
    res = optimise_multistart(template, conds, [start, other], ST, par, max_iterations=20)
    assert len(res) == 2
    assert res[0].feasible >= res[1].feasible
    if res[0].feasible and res[1].feasible:
        assert res[0].objective >= res[1].objective
    direct = optimise(template, conds, start, ST, par, max_iterations=20)
    assert any(r.objective == direct.objective for r in res)
    with pytest.raises(InputError, match="starts"):
        optimise_multistart(template, conds, [], ST, par)
