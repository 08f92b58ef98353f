"""A coaxial whose rotors run at their own speeds (``OperatingPoint.lower_speed_ratio``).

A test rig with a motor per rotor runs the upper and lower rotors at speeds that differ by a few per
cent. The lower rotor's stations are solved in its own tip-speed units and the slipstream
velocities converted between the rotors; these tests check the conversions against dimensional
statements that hold whatever the normalisation: what arrives at the lower rotor in m/s, a lower
rotor in a still slipstream equal to an isolated rotor at its own speed, torque balance and equal
thrust in N m and N, and the trim Jacobian against central differences.
"""

import math

import numpy as np
import pytest

from coaxrotor import AnalyticSection, BEMTSettings, Blade, CoaxialRotor, InputError, OperatingPoint, Rotor
from coaxrotor.bemt import solve_coaxial, solve_rotor
from coaxrotor.trim import trim_coaxial
from coaxrotor.bemt.solver import RotorAir, prepare_coaxial
from coaxrotor.trim import CoaxialEvaluator

R = 0.4  # a coaxial drone rotor pair [m]


def pair(separation=0.08, twist_deg=-10.0):
    sec = AnalyticSection(lift_slope=5.7, d0=0.012, d2=0.5, cl_max=1.3, cl_min=-1.0)
    stations = (0.15, 1.0)

    def rotor(rotation):
        return Rotor(Blade(radius=R, n_blades=2, chord=(0.05, 0.025), stations=stations,
                           twist=(0.0, math.radians(twist_deg)), root_cutout=0.15, section=sec), rotation)

    return CoaxialRotor(rotor("clockwise"), rotor("counterclockwise"), separation=separation)


SETTINGS = (BEMTSettings(), BEMTSettings(form="general", swirl=True, lower_swirl="slipstream"),
            BEMTSettings(upper_inflow="lower-induced"), BEMTSettings(lower_inflow="developed"))


def op(rpm_upper, ratio=1.0, climb=0.0):
    return OperatingPoint(rotor_speed=rpm_upper * 2 * math.pi / 60, climb_speed=climb, lower_speed_ratio=ratio)


@pytest.mark.parametrize("settings", SETTINGS[:2] + SETTINGS[3:], ids=["paper", "general-swirl", "developed"])
def test_lower_rotor_meets_the_same_slipstream_in_m_per_s(settings):
    """One-way coupling: the upper rotor does not see the lower's speed, so the velocities arriving
    at the lower rotor [m/s] are the same at any lower-rotor speed; in its own units they are
    1/s of them."""
    coax = pair()
    base = solve_coaxial(coax, op(4000.0, 1.0, climb=2.0), math.radians(12.0), math.radians(13.0), settings)
    fast = solve_coaxial(coax, op(4000.0, 1.3, climb=2.0), math.radians(12.0), math.radians(13.0), settings)
    assert base.converged and fast.converged
    np.testing.assert_array_equal(base.upper.inflow_ratio, fast.upper.inflow_ratio)
    v_base = base.lower.normalisation.tip_speed
    v_fast = fast.lower.normalisation.tip_speed
    assert v_fast == pytest.approx(1.3 * v_base, rel=1e-15)
    np.testing.assert_allclose(fast.lower.incoming_inflow * v_fast, base.lower.incoming_inflow * v_base,
                               rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(fast.lower.incoming_swirl * v_fast, base.lower.incoming_swirl * v_base,
                               rtol=1e-12, atol=1e-12)
    assert fast.lower.climb_ratio == pytest.approx(base.lower.climb_ratio / 1.3, rel=1e-14)
    # a faster lower rotor makes more thrust at the same pitch
    assert fast.lower.thrust > base.lower.thrust


@pytest.mark.parametrize("ratio", [0.8, 1.0, 1.25])
def test_lower_rotor_in_a_still_slipstream_is_the_isolated_rotor_at_its_own_speed(ratio):
    """An untwisted upper rotor at zero pitch (symmetric section, hover) induces nothing: the lower
    rotor is then an isolated rotor at its own speed, in coefficients and in SI."""
    coax = pair(twist_deg=0.0)
    res = solve_coaxial(coax, op(5000.0, ratio), 0.0, math.radians(10.0))
    assert np.max(np.abs(res.upper.inflow_ratio)) < 1e-14
    alone = solve_rotor(coax.lower, OperatingPoint(rotor_speed=5000.0 * ratio * 2 * math.pi / 60), math.radians(10.0))
    assert res.lower.CT == pytest.approx(alone.CT, rel=1e-12)
    assert res.lower.CQ == pytest.approx(alone.CQ, rel=1e-12)
    assert res.lower.thrust == pytest.approx(alone.thrust, rel=1e-12)
    assert res.lower.power == pytest.approx(alone.power, rel=1e-12)
    # the system coefficients are the dimensional totals on the upper rotor's basis
    unit = res.normalisation
    assert res.CT * unit.thrust_unit == pytest.approx(res.upper.thrust + res.lower.thrust, rel=1e-12)
    assert res.CP * unit.power_unit == pytest.approx(res.upper.power + res.lower.power, rel=1e-12)
    assert res.CQ * unit.torque_unit == pytest.approx(res.upper.torque + res.lower.torque, rel=1e-12)
    assert res.thrust == pytest.approx(res.upper.thrust + res.lower.thrust, rel=1e-12)


@pytest.mark.parametrize("settings", SETTINGS, ids=["paper", "general-swirl", "lower-induced", "developed"])
@pytest.mark.parametrize("ratio", [0.9, 1.07])
def test_torque_balance_and_equal_thrust_hold_in_si(settings, ratio):
    coax = pair()
    o = op(4500.0, ratio)
    tb = trim_coaxial(coax, o, 0.012, "torque-balance", settings)
    assert tb.converged, tb.message
    assert tb.upper.torque == pytest.approx(tb.lower.torque, rel=1e-7)
    assert tb.thrust == pytest.approx(0.012 * tb.normalisation.thrust_unit, rel=1e-7)
    assert abs(tb.torque_imbalance) < 1e-7 * tb.upper.CQ
    et = trim_coaxial(coax, o, 0.012, "equal-thrust", settings)
    assert et.converged, et.message
    assert et.upper.thrust == pytest.approx(et.lower.thrust, rel=1e-7)
    assert et.thrust_sharing == pytest.approx(1.0, rel=1e-7)
    # the trim is the fixed-collective solve at its collectives
    again = solve_coaxial(coax, o, et.upper.collective, et.lower.collective, settings)
    assert again.CT == pytest.approx(et.CT, rel=1e-9)
    assert again.CP == pytest.approx(et.CP, rel=1e-9)


def test_a_faster_lower_rotor_needs_less_pitch_for_torque_balance():
    coax = pair()
    slow = trim_coaxial(coax, op(4500.0, 0.95), 0.012)
    fast = trim_coaxial(coax, op(4500.0, 1.05), 0.012)
    assert slow.converged and fast.converged
    assert fast.lower.collective < slow.lower.collective


# (the developed slipstream's Jacobian leaves out the contraction's own dependence on the loading,
# about 1% of dCTl/dtheta_u at any speed ratio: kernels.lower_wrt_upper_collective)
@pytest.mark.parametrize("settings", SETTINGS[:2], ids=["paper", "general-swirl"])
def test_trim_jacobian_matches_central_differences_at_unequal_speeds(settings):
    coax = pair()
    prep = prepare_coaxial(coax, settings)
    air = RotorAir(op(4500.0, 1.2, climb=1.0), R)
    ev = CoaxialEvaluator(prep, air, settings)
    ev.cold = True
    cu, cl = math.radians(11.0), math.radians(12.0)
    _, d = ev.run(cu, cl)
    dCTu, dCQu, dCTl_u, dCQl_u, dCTl_l, dCQl_l, dCTu_l, dCQu_l = d
    h = 1e-6
    (p_u, _), (m_u, _) = ev.run(cu + h, cl), ev.run(cu - h, cl)
    (p_l, _), (m_l, _) = ev.run(cu, cl + h), ev.run(cu, cl - h)
    fd_u = [(a - b) / (2 * h) for a, b in zip(p_u, m_u)]
    fd_l = [(a - b) / (2 * h) for a, b in zip(p_l, m_l)]
    np.testing.assert_allclose([dCTu, dCQu, dCTl_u, dCQl_u], fd_u, rtol=2e-5, atol=1e-9)
    np.testing.assert_allclose([dCTu_l, dCQu_l, dCTl_l, dCQl_l], fd_l, rtol=2e-5, atol=1e-9)
    # and the totals are the result's, on the upper rotor's basis
    totals, _ = ev.run(cu, cl)
    res = solve_coaxial(coax, air_op := op(4500.0, 1.2, climb=1.0), cu, cl, settings)
    assert air_op.lower_speed_ratio == 1.2
    assert totals[0] + totals[2] == pytest.approx(res.CT, rel=1e-12)
    assert totals[1] - totals[3] == pytest.approx(res.torque_imbalance, rel=1e-9, abs=1e-15)


def test_speed_ratio_one_is_the_default_and_bit_identical():
    coax = pair()
    a = solve_coaxial(coax, op(4000.0), math.radians(12.0), math.radians(13.0))
    b = solve_coaxial(coax, OperatingPoint(rotor_speed=4000.0 * 2 * math.pi / 60), math.radians(12.0),
                      math.radians(13.0))
    assert a.CT == b.CT and a.CP == b.CP and a.torque_imbalance == b.torque_imbalance
    assert a.CP == a.CQ  # one rotor speed: CP = CQ for the system as for each rotor


@pytest.mark.parametrize("ratio, expected", [(0.0, "[0.2, 5]"), (10.0, "[0.2, 5]"), (float("nan"), "finite"),
                                             ("1.1", "number")])
def test_speed_ratio_limits(ratio, expected):
    with pytest.raises(InputError, match="lower_speed_ratio") as e:
        OperatingPoint(tip_speed=200.0, lower_speed_ratio=ratio)
    assert expected in str(e.value)


def test_lower_tip_mach_limit():
    with pytest.raises(InputError, match="lower-rotor tip speed"):
        OperatingPoint(tip_speed=400.0, lower_speed_ratio=1.5)


def test_solvers_that_run_one_speed_say_so():
    from coaxrotor.design import ideal_coaxial

    with pytest.raises(InputError, match="operating.lower_speed_ratio.*ideal"):
        ideal_coaxial(pair(), op(4000.0, 1.02), 0.01)


def test_lower_tip_mach_limit_given_a_rotor_speed():
    """OperatingPoint cannot check the lower rotor's tip Mach from a rotor speed (no radius): the
    solve does, before any work."""
    o = OperatingPoint(rotor_speed=1200.0, lower_speed_ratio=2.0)  # R = 0.4 m: 480 and 960 m/s
    with pytest.raises(InputError, match="lower_speed_ratio.*lower-rotor tip speed of at most Mach 1.5"):
        solve_coaxial(pair(), o, 0.1, 0.1)
    with pytest.raises(InputError, match="lower_speed_ratio"):
        trim_coaxial(pair(), o, 0.01)


def test_case_file_lower_tip_mach_names_the_key(tmp_path):
    from coaxrotor.io.case import TEMPLATE, CaseError, load_case

    p = tmp_path / "c.toml"
    text = TEMPLATE.replace("tip_speed_ft_s = 500.0 ", "rotor_speed_rpm = 1200.0").replace(
        '[lower]\nrotation = "counterclockwise"', '[lower]\nrotation = "counterclockwise"\nrotor_speed_rpm = 3000')
    p.write_text(text, encoding="utf-8")
    with pytest.raises(CaseError, match=r"lower.rotor_speed_rpm = 3000: the lower rotor's speed: expected a lower-rotor "
                                        r"tip speed of at most Mach 1.5"):
        load_case(p)
