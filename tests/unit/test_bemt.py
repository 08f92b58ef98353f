import math

import numpy as np
import pytest

from coaxrotor import AnalyticSection, BEMTSettings, Blade, CoaxialRotor, InputError, OperatingPoint, Rotor
from coaxrotor.bemt import kernels as K
from coaxrotor.bemt import prepare_coaxial, solve_coaxial, solve_rotor

R = 5.0
OP = OperatingPoint(tip_speed=200.0)


def rotor(chord=0.35, twist=0.0, n_blades=3, root_cutout=0.0, section=None, rotation="counterclockwise"):
    b = Blade(radius=R, n_blades=n_blades, chord=chord, twist=twist, root_cutout=root_cutout,
              section=section or AnalyticSection())
    return Rotor(b, rotation)


def test_matches_closed_form_eq15_with_tip_loss():
    rot = rotor()
    res = solve_rotor(rot, OP, math.radians(9.0))
    assert res.converged and res.message == "converged"
    sigma = 3 * 0.35 / (math.pi * R)
    lam = np.array([K.eq15_inflow(sigma, 2 * math.pi, math.radians(9.0), r, 0.0, F)
                    for r, F in zip(res.r, res.tip_loss_factor)])
    assert np.max(np.abs(lam - res.inflow_ratio)) < 1e-14
    # F from Eq. 9-10 at the converged inflow
    f = 1.5 * (1 - res.r) / (res.r * (res.inflow_ratio / res.r))
    assert np.allclose(res.tip_loss_factor, 2 / math.pi * np.arccos(np.exp(-f)), atol=1e-14)
    # momentum = blade element at each annulus
    mom = 4 * res.tip_loss_factor * res.inflow_ratio**2 * res.r
    assert np.allclose(mom, res.dCT_dr, rtol=1e-10, atol=1e-15)


def test_climb_closed_form():
    op = OperatingPoint(tip_speed=200.0, climb_speed=10.0)
    res = solve_rotor(rotor(), op, math.radians(12.0), BEMTSettings(tip_loss="none"))
    sigma = 3 * 0.35 / (math.pi * R)
    lam = np.array([K.eq15_inflow(sigma, 2 * math.pi, math.radians(12.0), r, 0.05, 1.0) for r in res.r])
    normal = res.station_state == K.STATE_NORMAL
    assert normal.sum() > 70
    assert np.allclose(lam[normal], res.inflow_ratio[normal], rtol=0, atol=1e-14)
    # inboard, where theta r is small, Eq. 15's root lies below lambda_inf/2 (turbulent-wake state):
    # the solver flags those annuli instead of returning the invalid root
    brake = res.station_state == K.STATE_BRAKE
    assert np.all(lam[brake] < 0.025) and np.allclose(res.inflow_ratio[brake], 0.025)
    assert res.CP_useful == pytest.approx(res.CT * 0.05)


def test_power_decomposition_and_units():
    res = solve_rotor(rotor(section=AnalyticSection(d0=0.01, d2=0.3)), OP, math.radians(8.0))
    assert res.CP == pytest.approx(res.CP_induced + res.CP_profile + res.CP_useful, rel=1e-12)
    # profile power = int sigma/2 cd r^3 dr (small-angle form)
    sigma = 3 * 0.35 / (math.pi * R)
    p0 = np.sum(0.5 * sigma * res.cd * res.r**3 * res.dr)
    assert res.CP_profile == pytest.approx(p0, rel=1e-12)
    rho_a_vt2 = 1.225 * math.pi * R**2 * 200.0**2
    assert res.thrust == pytest.approx(res.CT * rho_a_vt2)
    assert res.power == pytest.approx(res.CP * rho_a_vt2 * 200.0)


def test_general_form_tends_to_small_angle_at_low_inflow():
    rot = rotor(chord=0.2)
    a = solve_rotor(rot, OP, math.radians(4.0), BEMTSettings(form="small-angle"))
    b = solve_rotor(rot, OP, math.radians(4.0), BEMTSettings(form="general"))
    assert b.CT == pytest.approx(a.CT, rel=0.01)
    assert b.CP == pytest.approx(a.CP, rel=0.02)
    s = solve_rotor(rot, OP, math.radians(4.0), BEMTSettings(form="general", swirl=True))
    assert s.converged and s.CT == pytest.approx(b.CT, rel=0.02)
    assert np.all(s.swirl_factor > 0)


def test_upper_rotor_is_isolated_and_lower_outside_rc_sees_free_stream():
    up, lo = rotor(rotation="clockwise"), rotor()
    co = CoaxialRotor(up, lo, separation=1.0, wake_contraction=0.8)
    res = solve_coaxial(co, OP, math.radians(8.0), math.radians(8.0))
    iso = solve_rotor(up, OP, math.radians(8.0))
    assert np.allclose(res.upper.inflow_ratio, iso.inflow_ratio, rtol=0, atol=1e-15)
    out = res.lower.r > 0.8
    assert np.allclose(res.lower.incoming_inflow[out], 0.0)
    lam_outer = solve_rotor(lo, OP, math.radians(8.0)).inflow_ratio[out]
    assert np.allclose(res.lower.inflow_ratio[out], lam_outer, atol=1e-15)
    # inside r_c: Eq. 18 with the streamtube mapping lambda_iu(r / r_c) / r_c^2
    inside = res.lower.r <= 0.8
    expected = np.interp(res.lower.r[inside] / 0.8, res.upper.r, res.upper.inflow_ratio) / 0.64
    assert np.allclose(res.lower.incoming_inflow[inside], expected, rtol=1e-12)
    # the lower rotor carries less thrust at the same pitch
    assert res.lower.CT < res.upper.CT


def test_lower_inflow_variants():
    co = CoaxialRotor(rotor(rotation="clockwise"), rotor(), wake_contraction=0.82)
    same = solve_coaxial(co, OP, 0.14, 0.14, BEMTSettings(lower_inflow="same-radius"))
    inside = same.lower.r <= 0.82
    assert np.allclose(same.lower.incoming_inflow[inside], same.upper.inflow_ratio[inside] / 0.82**2)
    avg = solve_coaxial(co, OP, 0.14, 0.14, BEMTSettings(lower_inflow="disk-average"))
    mean = np.sum(avg.upper.inflow_ratio * 2 * avg.upper.r * avg.upper.dr)
    assert np.allclose(avg.lower.incoming_inflow[avg.lower.r <= 0.82], mean / 0.82**2)


def test_wake_contraction_override():
    co = CoaxialRotor(rotor(rotation="clockwise"), rotor(), wake_contraction=0.82)
    a = solve_coaxial(co.with_wake_contraction(0.95), OP, 0.14, 0.14)
    assert a.wake_contraction == 0.95
    assert np.all(a.lower.incoming_inflow[(a.lower.r > 0.82) & (a.lower.r <= 0.95)] > 0)


def test_station_states_are_reported_not_nan():
    op = OperatingPoint(tip_speed=200.0, climb_speed=60.0)
    res = solve_rotor(rotor(), op, math.radians(2.0), BEMTSettings(form="general"))
    assert np.all(np.isfinite(res.inflow_ratio))
    assert res.CT < 0
    assert set(np.unique(res.station_state)) <= {K.STATE_WINDMILL, K.STATE_BRAKE}
    assert "windmill" in res.message or "brake" in res.message
    rev = solve_rotor(rotor(), OP, math.radians(-4.0))
    assert rev.CT < 0 and np.all(rev.station_state == K.STATE_REVERSE)


def test_stall_clip_limits_cl():
    sec = AnalyticSection(cl_max=1.0)
    res = solve_rotor(rotor(section=sec), OP, math.radians(25.0))
    assert res.cl.max() == pytest.approx(1.0)
    assert res.converged


def test_root_cutout_and_root_loss():
    a = solve_rotor(rotor(root_cutout=0.2), OP, 0.15)
    assert a.r.min() > 0.2
    b = solve_rotor(rotor(root_cutout=0.2), OP, 0.15, BEMTSettings(root_loss="prandtl"))
    assert b.tip_loss_factor[0] < a.tip_loss_factor[0]
    assert b.CT < a.CT


def test_reynolds_and_mach_per_station():
    res = solve_rotor(rotor(), OP, 0.12)
    w = np.hypot(res.r, 0.0) * 200.0  # small-angle form uses the in-plane speed
    assert np.allclose(res.reynolds, 1.225 * w * 0.35 / 1.7894e-5, rtol=1e-12)
    assert np.allclose(res.mach, w / 340.294, rtol=1e-12)


def test_settings_validation():
    with pytest.raises(InputError, match="swirl"):
        BEMTSettings(swirl=True)
    with pytest.raises(InputError, match="form"):
        BEMTSettings(form="exact")
    with pytest.raises(InputError, match="n_stations"):
        BEMTSettings(n_stations=2)
    with pytest.raises(InputError, match="collective"):
        solve_rotor(rotor(), OP, 3.0)


def test_convergence_with_station_count():
    rot = rotor(chord=0.3)
    cts = [solve_rotor(rot, OP, 0.14, BEMTSettings(n_stations=n)).CT for n in (50, 100, 200, 400)]
    errs = np.abs(np.diff(cts))
    assert errs[2] < errs[1] < errs[0]
    assert abs(cts[-1] - cts[1]) / cts[-1] < 2e-3


def test_station_state_is_the_state_at_the_returned_inflow():
    """The solver may take its last (tiny) Newton step by a first-order update instead of a new
    section evaluation: the written cl/cd must still be those of the returned inflow, and the
    annulus balance must hold, for an analytic and a tabulated section."""
    import warnings

    from coaxrotor.airfoils import naca0012
    from coaxrotor.cases import harrington as H

    op = H.operating_point(500)
    settings = BEMTSettings(n_stations=60)
    for section in (None, naca0012()):
        co = H.harrington_rotor(1, "paper") if section is None else H.harrington_rotor(1, "paper", section=section)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            res = solve_rotor(co.upper, op, math.radians(9.0), settings)
        sec = co.upper.blade.section if section is None else section
        alpha = res.pitch - res.inflow_ratio / res.r
        fresh = sec.evaluate(alpha, res.reynolds, res.mach)
        np.testing.assert_allclose(res.cl, fresh.cl, rtol=0, atol=1e-13)
        np.testing.assert_allclose(res.cd, fresh.cd, rtol=0, atol=1e-14)
        F = res.tip_loss_factor
        momentum = 4.0 * F * res.inflow_ratio * (res.inflow_ratio - res.climb_ratio) * res.r
        np.testing.assert_allclose(res.dCT_dr, momentum, rtol=1e-11, atol=1e-15)


def test_fast_assembled_result_equals_the_dataclass_built_one():
    from coaxrotor.cases import harrington as H

    """rotor_result builds RotorResult without the per-field __init__: same fields, same values."""
    import dataclasses

    from coaxrotor.results import RotorResult

    co = H.harrington_rotor(1, "paper")
    res = solve_rotor(co.upper, H.operating_point(500), math.radians(8.0))
    values = {f.name: getattr(res, f.name) for f in dataclasses.fields(RotorResult)}
    assert set(vars(res)) >= set(values)
    built = RotorResult(**values)
    for name, v in values.items():
        w = getattr(built, name)
        assert (np.array_equal(v, w) if isinstance(v, np.ndarray) else v == w), name
