import math

import numpy as np
import pytest

from coaxrotor import AnalyticSection, BEMTSettings, Blade, CoaxialRotor, OperatingPoint, Rotor
from coaxrotor.bemt import solve_coaxial, solve_rotor
from coaxrotor.trim import CollectiveRange, CoaxialEvaluator, trim_coaxial, trim_rotor
from coaxrotor.bemt.solver import RotorAir, prepare_coaxial

R = 5.0
OP = OperatingPoint(tip_speed=200.0)


def coax(section=None, rc=0.82, twist=0.0):
    b = Blade(radius=R, n_blades=3, chord=0.35, twist=twist, section=section or AnalyticSection())
    return CoaxialRotor(Rotor(b, "clockwise"), Rotor(b), separation=1.0, wake_contraction=rc)


def test_single_trim_to_thrust():
    rot = coax().upper
    res = trim_rotor(rot, OP, 0.006)
    assert res.converged and res.trim.residual <= 1e-8
    assert res.CT == pytest.approx(0.006, rel=1e-8)
    again = solve_rotor(rot, OP, res.collective)
    assert again.CT == pytest.approx(0.006, rel=1e-8)


@pytest.mark.parametrize("climb", [0.0, 10.0])
def test_torque_balance_trim(climb):
    op = OperatingPoint(tip_speed=200.0, climb_speed=climb)
    res = trim_coaxial(coax(), op, 0.008, "torque-balance")
    assert res.converged, res.message
    assert res.CT == pytest.approx(0.008, rel=1e-8)
    assert abs(res.upper.CQ - res.lower.CQ) / res.upper.CQ <= 1e-8
    assert res.upper.CT > res.lower.CT  # the upper rotor carries more thrust at torque balance
    assert res.trim.mode == "torque-balance"
    check = solve_coaxial(coax(), op, res.upper.collective, res.lower.collective)
    assert check.CT == pytest.approx(0.008, rel=1e-8)


def test_equal_thrust_trim():
    res = trim_coaxial(coax(), OP, 0.008, "equal-thrust")
    assert res.converged
    assert res.upper.CT == pytest.approx(0.004, rel=1e-8)
    assert res.lower.CT == pytest.approx(0.004, rel=1e-8)
    assert res.lower.collective > res.upper.collective


def test_jacobian_matches_finite_differences():
    prep = prepare_coaxial(coax(twist=lambda r: -0.1 * r), BEMTSettings())
    ev = CoaxialEvaluator(prep, RotorAir(OP, R), BEMTSettings())
    x = (0.15, 0.16)
    f0, d = ev.run(*x)
    h = 1e-6
    fu = ev.run(x[0] + h, x[1])[0]
    fl = ev.run(x[0], x[1] + h)[0]
    dCTu, dCQu, dCTl_u, dCQl_u, dCTl_l, dCQl_l, dCTu_l, dCQu_l = d
    fd_u = [(a - b) / h for a, b in zip(fu, f0)]
    fd_l = [(a - b) / h for a, b in zip(fl, f0)]
    assert dCTu == pytest.approx(fd_u[0], rel=1e-4)
    assert dCQu == pytest.approx(fd_u[1], rel=1e-4)
    assert dCTl_u == pytest.approx(fd_u[2], rel=1e-3)
    assert dCQl_u == pytest.approx(fd_u[3], rel=1e-3)
    assert dCTl_l == pytest.approx(fd_l[2], rel=1e-4)
    assert dCQl_l == pytest.approx(fd_l[3], rel=1e-4)
    assert dCTu_l == 0.0 and dCQu_l == 0.0  # one-way coupling: the upper rotor does not see the lower


MUTUAL = [
    dict(upper_inflow="lower-induced"),
    dict(upper_inflow="lower-induced", lower_inflow="disk-average"),
    dict(upper_inflow="lower-induced", lower_inflow="same-radius", form="general", swirl=True),
    dict(upper_inflow="lower-induced", lower_inflow="developed", form="general", swirl=True),
    dict(upper_inflow="lower-induced", form="general", swirl=True),
]


@pytest.mark.parametrize("kw", MUTUAL, ids=["small-angle", "disk-average", "same-radius-swirl", "developed-swirl",
                                            "streamtube-swirl"])
def test_mutual_coupling_jacobian_matches_central_differences(kw):
    """With upper_inflow="lower-induced" the trim Jacobian differentiates the rotor-rotor fixed
    point (trim._mutual_terms, axial and swirl parts): all eight derivatives within 2e-6 (1e-5 for the
    developed slipstream) of
    central differences of cold evaluations (the stations' own tolerance limits the differences;
    the one-way terms alone miss by up to 1e-2)."""
    st = BEMTSettings(n_stations=40, **kw)
    prep = prepare_coaxial(coax(twist=lambda r: -0.1 * r), st)
    ev = CoaxialEvaluator(prep, RotorAir(OP, R), st)
    x = (0.15, 0.16)
    _, d = ev.run(*x, cold=True)
    h = 1e-6
    fd = []
    for step in ((h, 0.0), (0.0, h)):
        plus = ev.run(x[0] + step[0], x[1] + step[1], cold=True)[0]
        minus = ev.run(x[0] - step[0], x[1] - step[1], cold=True)[0]
        fd.append([(a - b) / (2 * h) for a, b in zip(plus, minus)])
    analytic_u = d[0:4]  # (CTu, CQu, CTl, CQl) / d collective_upper
    analytic_l = (d[6], d[7], d[4], d[5])  # the same / d collective_lower
    # the developed slipstream's contraction is held in the Jacobian (its dependence on the loading
    # is left out, second order): a few 1e-6 there
    rel = 1e-5 if kw.get("lower_inflow") == "developed" else 2e-6
    for a, f in zip(analytic_u + analytic_l, fd[0] + fd[1]):
        assert a == pytest.approx(f, rel=rel, abs=1e-12)
    assert abs(d[6]) > 1e-6  # the upper rotor does see the lower rotor's collective


def test_mutual_coupling_trim_converges_quadratically():
    """The exact mutual Jacobian: a lower-induced torque-balance trim in as few Newton evaluations
    as the one-way model (4 here; without the mutual terms Newton converged linearly, 11)."""
    st = BEMTSettings(upper_inflow="lower-induced")
    res = trim_coaxial(coax(twist=lambda r: -0.1 * r), OP, 0.005, "torque-balance", st)
    assert res.converged and res.trim.method == "newton"
    assert res.trim.n_iterations <= 5
    assert res.trim.residual <= 1e-10


def test_stall_limited_trim_is_a_reported_outcome():
    sec = AnalyticSection(cl_max=0.6, cl_min=-0.6)
    res = trim_coaxial(coax(section=sec), OP, 0.03, "torque-balance")
    assert not res.converged
    assert "stall" in res.message or "no torque balance" in res.message
    assert np.isfinite(res.CP)
    single = trim_rotor(coax(section=sec).upper, OP, 0.03)
    assert not single.converged and "stall" in single.message


def test_negative_thrust_target_reported():
    res = trim_coaxial(coax(), OP, -0.002)
    assert not res.converged and "negative thrust" in res.message


def test_newton_failure_falls_back_to_bracketing():
    # a narrow collective range where Newton's first step leaves the range
    rng = CollectiveRange(math.radians(9.0), math.radians(30.0))
    res = trim_coaxial(coax(), OP, 0.012, "torque-balance", collective_range=rng)
    assert res.converged, res.message
    assert abs(res.torque_imbalance) / res.upper.CQ <= 1e-8
