"""The one station kernel (coaxrotor.bemt.kernels.solve_station) in its general form: the momentum
identities it must close annulus by annulus, the turbulent-wake correction, incoming swirl, the
developed slipstream, and its implicit-differentiation rows against central differences.

Each of the six defects of the former core kernel (docs/propeller.md, "Defects found in the core")
has a test here or in test_compressibility_zero_lift.py (item 6)."""

import math

import numpy as np
import pytest

from coaxrotor import AnalyticSection, Blade, CoaxialRotor, OperatingPoint, Rotor
from coaxrotor.bemt import BEMTSettings, solve_coaxial, solve_rotor
from coaxrotor.bemt import kernels as K
from coaxrotor.bemt.solver import RotorAir, prepare_coaxial, prepare_rotor, solve_stations
from coaxrotor.trim import CollectiveRange, trim_coaxial

SECTION = AnalyticSection(lift_slope=5.9, zero_lift_angle=math.radians(-3.0), d0=0.009, d2=0.8, cl_max=1.3,
                          cl_min=-0.9, stall="viterna", reynolds_ref=5e5, reynolds_exponent=0.2,
                          compressibility="prandtl-glauert")
# no Reynolds or Mach dependence: the implicit derivatives are then exact
PLAIN = AnalyticSection(lift_slope=5.9, zero_lift_angle=math.radians(-3.0), d0=0.009, d2=0.8, cl_max=1.3,
                        cl_min=-0.9, stall="viterna")


def propeller(section=SECTION, n_blades=3):
    return Rotor(Blade(radius=1.0, n_blades=n_blades, chord=lambda r: 0.12 - 0.05 * r,
                       twist=lambda r: np.arctan(0.5 / (math.pi * np.maximum(r, 0.05)))
                       - math.atan(0.5 / (0.75 * math.pi)),
                       root_cutout=0.2, section=section))


def general(**kw):
    return BEMTSettings(**{"form": "general", "swirl": True, "tip_loss": "prandtl-sine", "root_loss": "prandtl-sine",
                           "n_stations": 30, **kw})


def _stations(rot, op, collective, st, vt_extra=0.0):
    prep = prepare_rotor(rot, st)
    air = RotorAir(op, prep.radius)
    lam_in = np.full(prep.r.size, air.climb_ratio)
    out = solve_stations(prep, air, collective + prep.twist, lam_in, st, None, vt_extra * prep.r)
    return prep, air, out


@pytest.mark.parametrize("vt_extra", [0.0, 0.05])
@pytest.mark.parametrize("lam,collective_deg", [(0.0, 12.0), (0.15, 20.0), (0.3, 28.0)])
def test_both_balances_closed_in_every_annulus(lam, collective_deg, vt_extra):
    """Defect 1: blade element = momentum for thrust AND torque to round-off (the former kernel's
    swirl fixed point left up to 6e-4 of dCT/dr open), hover included, with or without incoming swirl."""
    rot = propeller()
    op = OperatingPoint(tip_speed=150.0, climb_speed=lam * 150.0)
    prep, air, out = _stations(rot, op, math.radians(collective_deg), general(), vt_extra)
    assert np.all(out[K.O_STATE] == K.STATE_NORMAL)
    F, lam_d, r = out[K.O_F], out[K.O_LAM], prep.r
    u_t = out[K.O_SWIRL] * r
    scale = np.max(np.abs(out[K.O_DCT]))
    np.testing.assert_allclose(out[K.O_DCT], 4 * F * lam_d * (lam_d - air.climb_ratio) * r, rtol=0, atol=1e-10 * scale)
    np.testing.assert_allclose(out[K.O_DCQ], 4 * F * lam_d * u_t * r * r, rtol=0, atol=1e-10 * np.max(out[K.O_DCQ]))
    # the inflow angle closes the velocity triangle: tan(phi) = lam / (r + vt_in - u_t)
    np.testing.assert_allclose(np.tan(out[K.O_PHI]), lam_d / (r + vt_extra * r - u_t), rtol=1e-12)


def test_general_form_root_is_the_lambda_residuals_root():
    """Without swirl the phi solution is a root of the explicit lambda residual used by the small-angle
    Newton iteration and the design sensitivities (same equations, two unknowns)."""
    rot = propeller()
    st = general(swirl=False)
    op = OperatingPoint(tip_speed=150.0, climb_speed=0.2 * 150.0)
    prep, air, out = _stations(rot, op, math.radians(22.0), st)
    for j in range(prep.r.size):
        r = prep.r[j]
        k_tip = 0.5 * prep.n_blades * (1 - r) / r
        k_root = 0.5 * prep.n_blades * (r - prep.root_cutout) / prep.root_cutout
        res = K.station_residual(out[K.O_LAM, j], r, prep.sigma[j], math.radians(22.0) + prep.twist[j],
                                 air.climb_ratio, prep.chord[j], k_tip, k_root, K.FORM_GENERAL,
                                 K.LOSS_PRANDTL_SINE, K.LOSS_PRANDTL_SINE, prep.kinds[j], prep.params[j], prep.blob,
                                 air.tip_speed, air.density, air.viscosity, air.sound, False, K.NO_BRACKET,
                                 K.NO_BLEND)
        assert abs(res[0]) <= 1e-10 * max(abs(res[3]), 1e-6)
        assert res[3] == pytest.approx(out[K.O_DCT, j], rel=1e-10)


def test_windmill_swirl_is_not_clamped():
    """Defect 2: far beyond zero thrust the hub annulus has a' < -0.5 (the former kernel clamped it,
    leaving 2% of its torque balance open); every annulus converged and balanced."""
    rot = propeller()
    op = OperatingPoint(tip_speed=150.0, climb_speed=0.75 * 150.0)
    prep, air, out = _stations(rot, op, math.radians(20.0), general(high_thrust="none"))
    assert not np.any(out[K.O_STATE] == K.STATE_NOT_CONVERGED)
    assert np.min(out[K.O_SWIRL]) < -0.5
    F, lam_d, r = out[K.O_F], out[K.O_LAM], prep.r
    np.testing.assert_allclose(out[K.O_DCQ], 4 * F * lam_d * out[K.O_SWIRL] * r**3, rtol=1e-9, atol=1e-14)
    res = solve_rotor(rot, op, math.radians(20.0), general())
    assert res.converged and res.CT < 0


def test_turbulent_wake_state_follows_buhl():
    """Defect 3: an annulus that slows the arriving flow by more than 40% (a windmilling proprotor at
    low pitch) is given Buhl's empirical thrust, reported as the brake/turbulent-wake state and
    converged; below a = 0.4 momentum theory is kept."""
    rot = propeller(PLAIN)
    op = OperatingPoint(tip_speed=150.0, climb_speed=0.3 * 150.0)
    prep, air, out = _stations(rot, op, math.radians(-12.0), general(swirl=False))
    vx = air.climb_ratio
    a = 1.0 - out[K.O_LAM] / vx
    brake = out[K.O_STATE] == K.STATE_BRAKE
    assert brake.any() and (~brake).any()
    assert np.all(a[brake] > 0.4 - 1e-12) and np.all(a[~brake] <= 0.4 + 1e-12)
    F, r = out[K.O_F], prep.r
    buhl = 8 / 9 + (4 * F - 40 / 9) * a + (50 / 9 - 4 * F) * a**2
    np.testing.assert_allclose(-out[K.O_DCT][brake], (vx**2 * r * buhl)[brake], rtol=1e-9)
    mom = 4 * F * a * (1 - a)
    np.testing.assert_allclose(-out[K.O_DCT][~brake], (vx**2 * r * mom)[~brake], rtol=1e-9)
    res = solve_rotor(rot, op, math.radians(-12.0), general(swirl=False))
    assert res.converged and "turbulent-wake" in res.message


def _pair(separation=0.3, rc=0.9):
    rot = propeller(PLAIN)
    other = Rotor(rot.blade, "counterclockwise" if rot.rotation == "clockwise" else "clockwise")
    return CoaxialRotor(rot, other, separation=separation, wake_contraction=rc)


@pytest.mark.parametrize("lam", [0.0, 0.3])
def test_developed_slipstream_conserves_mass(lam):
    """Defect 4: the developed slipstream carries the upper rotor's mass flux to the lower plane (the
    THEORY.md mapping with a fixed r_c loses lambda_inf (1/r_c^2 - 1) of it in climb)."""
    co = _pair()
    st = general(lower_inflow="developed", n_stations=200)
    op = OperatingPoint(tip_speed=150.0, climb_speed=lam * 150.0)
    res = solve_coaxial(co, op, math.radians(24.0), math.radians(22.0), st)
    up, lo = res.upper, res.lower
    flux_upper = np.sum(up.inflow_ratio * 2 * up.r * up.dr)
    inside = lo.incoming_inflow != lam
    z = co.separation / co.radius
    kappa = K.development_factor(z)
    assert 0.72 < res.wake_contraction < 1.0
    # the slipstream's own flux at the lower plane: the arriving velocity over the contracted tube
    rl = lo.r[inside]
    flux_lower = np.sum(lo.incoming_inflow[inside] * 2 * rl * lo.dr[inside])
    assert flux_lower == pytest.approx(flux_upper, rel=2e-2)
    # each streamtube's induced velocity has grown by kappa(z) on its way
    assert np.max(lo.incoming_inflow[inside] - lam) == pytest.approx(kappa * np.max(up.induced_inflow), rel=2e-2)


def test_lower_rotor_receives_the_upper_swirl_and_recovers_it():
    """Defect 5: with swirl on, the lower rotor meets vt_in = 2 u_t,u(r_u) r_u / r_l (angular
    momentum per streamtube) and leaves less swirl behind the pair than the upper rotor alone."""
    co = _pair()
    op = OperatingPoint(tip_speed=150.0, climb_speed=0.3 * 150.0)
    on = solve_coaxial(co, op, math.radians(26.0), math.radians(25.0), general(lower_swirl="slipstream"))
    off = solve_coaxial(co, op, math.radians(26.0), math.radians(25.0), general(lower_swirl="none"))
    assert on.converged and off.converged
    inside = on.lower.incoming_inflow != on.climb_ratio
    rc = on.wake_contraction
    ru = on.lower.r[inside] / rc
    expect = 2 * np.interp(ru, on.upper.r, on.upper.swirl_factor * on.upper.r) * ru / on.lower.r[inside]
    np.testing.assert_allclose(on.lower_incoming_swirl[inside], expect, rtol=1e-10)
    assert np.all(off.lower_incoming_swirl == 0.0)
    # counter-swirl raises the lower rotor's thrust and torque at the same pitch
    assert on.lower.CT > off.lower.CT and on.lower.CQ > off.lower.CQ
    assert on.CP_swirl < on.CP_swirl_upper


def _station_out(theta, vx, vt, section, j=12):
    rot = propeller(section)
    st = general()
    prep = prepare_rotor(rot, st)
    air = RotorAir(OperatingPoint(tip_speed=150.0), prep.radius)
    out = np.zeros((K.N_OUT, 1))
    r = prep.r[j]
    K.solve_station(r, prep.sigma[j], theta, vx, vt, prep.chord[j], 3.0, prep.root_cutout, K.LOSS_PRANDTL_SINE,
                    K.LOSS_PRANDTL_SINE, K.FORM_GENERAL, 1, K.HT_BUHL, prep.kinds[j], prep.params[j], prep.blob,
                    air.tip_speed, air.density, air.viscosity, air.sound, K.NO_GUESS, 1e-14, 80, out, 0)
    return out[:, 0], r


@pytest.mark.parametrize("section,rtol", [(PLAIN, 2e-6), (SECTION, 2e-2)])
@pytest.mark.parametrize("which", ["theta", "lam_in", "vt_in"])
def test_implicit_derivatives_match_central_differences(section, rtol, which):
    """The total derivative rows (trim Jacobians, optimiser gradients) against central differences;
    exact for a section without Reynolds/Mach dependence (the rows leave that dependence out)."""
    x = {"theta": 0.35, "lam_in": 0.15, "vt_in": 0.03}
    rows = {"theta": (K.O_DLAM_DTHETA, K.O_DCT_DTHETA, K.O_DCQ_DTHETA, K.O_DUT_DTHETA),
            "lam_in": (K.O_DLAM_DLAMIN, K.O_DCT_DLAMIN, K.O_DCQ_DLAMIN, K.O_DUT_DLAMIN),
            "vt_in": (K.O_DLAM_DVT, K.O_DCT_DVT, K.O_DCQ_DVT, K.O_DUT_DVT)}[which]
    o, r = _station_out(x["theta"], x["lam_in"], x["vt_in"], section)
    h = 1e-6
    xp, xm = dict(x), dict(x)
    xp[which] += h
    xm[which] -= h
    p, _ = _station_out(xp["theta"], xp["lam_in"], xp["vt_in"], section)
    m, _ = _station_out(xm["theta"], xm["lam_in"], xm["vt_in"], section)
    ut = lambda o: o[K.O_SWIRL] * r
    fd = [(p[K.O_LAM] - m[K.O_LAM]) / (2 * h), (p[K.O_DCT] - m[K.O_DCT]) / (2 * h),
          (p[K.O_DCQ] - m[K.O_DCQ]) / (2 * h), (ut(p) - ut(m)) / (2 * h)]
    for row, d in zip(rows, fd):
        assert o[row] == pytest.approx(d, rel=rtol, abs=1e-9)


def test_trim_jacobian_with_swirl_is_exact():
    """Torque-balance trim of a pair with swirl transport: Newton on the exact Jacobian (the lower
    rotor's dependence on the upper swirl included) converges in a few steps."""
    co = _pair()
    op = OperatingPoint(tip_speed=150.0, climb_speed=0.3 * 150.0)
    st = general(lower_swirl="slipstream")
    single = solve_rotor(co.upper, op, math.radians(30.0), st)
    res = trim_coaxial(co, op, single.CT, "torque-balance", st,
                       CollectiveRange(math.radians(-5.0), math.radians(80.0)))
    assert res.converged, res.message
    assert res.trim.method == "newton" and res.trim.n_iterations <= 30
    assert abs(res.torque_imbalance) <= 1e-9 * res.upper.CQ


def test_hover_and_reverse_flow_are_solved():
    """Hover (lam_in = 0) needs no special case; a pitch below zero lift in hover gives flow up through
    the disk (reverse state), converged."""
    rot = propeller(PLAIN)
    op = OperatingPoint(tip_speed=150.0)
    pos = solve_rotor(rot, op, math.radians(10.0), general())
    neg = solve_rotor(rot, op, math.radians(-25.0), general())
    assert pos.converged and pos.CT > 0
    assert neg.converged and neg.CT < 0
    assert np.any(neg.station_state == K.STATE_REVERSE)


def test_small_angle_start_takes_a_newton_step_on_the_tip_loss_iteration():
    """The start of the small-angle iteration (kernels._initial_inflow): Eq. 15 at F = 1, then one
    Newton step on lambda = Eq15(F(lambda)). At the tip annuli it lands closer to the root than the
    paper's fixed-point step Eq15(F(lambda_1)), and the stations need fewer residual evaluations
    (1.64 per annulus with the fixed-point start at 8 deg, Harrington rotor 1, 100 stations)."""
    from coaxrotor.cases import harrington as H

    st = BEMTSettings(n_stations=100)
    prep = prepare_rotor(H.harrington_rotor(1, "paper").upper, st)
    op = H.operating_point(500)
    air = RotorAir(op, prep.radius)
    theta = math.radians(8.0) + prep.twist
    out = solve_stations(prep, air, theta, np.zeros(prep.r.size), st)
    closer = 0
    tip = np.flatnonzero(prep.r > 0.85)
    for j in tip:
        r, sigma = prep.r[j], prep.sigma[j]
        k_tip, _ = K._loss_constants(r, float(prep.n_blades), prep.root_cutout, K.LOSS_PRANDTL, K.LOSS_NONE)
        lam1, F1, _dF = K._first_estimate(r, sigma, theta[j], 0.0, k_tip, prep.kinds[j], prep.params[j])
        fixed_point = K._eq15_linear(r, sigma, theta[j], 0.0, 2.0 * math.pi, F1)
        start = K._initial_inflow(r, sigma, theta[j], 0.0, k_tip, prep.kinds[j], prep.params[j])
        closer += abs(start - out[K.O_LAM, j]) < 0.5 * abs(fixed_point - out[K.O_LAM, j])
    assert closer == tip.size
    mean_evaluations = float(out[K.O_ITER].mean())
    print(f"\nresidual evaluations per annulus, Harrington rotor 1 at 8 deg: {mean_evaluations:.2f}")
    assert mean_evaluations <= 1.45


def test_analytic_rotors_compile_without_table_code_and_agree_with_the_full_code():
    """An all-analytic rotor packs its section kinds as int8, from which the kernels compile without
    the table code (airfoils.kernels.analytic_only_kind); with the kinds as int64 (the full code,
    as a rotor with a table gets it) every station row is the same to the last bit."""
    import dataclasses

    from coaxrotor.airfoils import naca0012
    from coaxrotor.cases import harrington as H

    st = BEMTSettings(n_stations=40)
    prep = prepare_rotor(H.harrington_rotor(1, "paper").upper, st)
    assert prep.kinds.dtype == np.int8
    assert prepare_rotor(H.harrington_rotor(1, "paper", section=naca0012()).upper, st).kinds.dtype == np.int64
    full = dataclasses.replace(prep, kinds=prep.kinds.astype(np.int64))
    op = H.operating_point(500)
    air = RotorAir(op, prep.radius)
    for form in ("small-angle", "general"):
        s = dataclasses.replace(st, form=form, swirl=form == "general")
        theta = math.radians(9.0) + prep.twist
        a = solve_stations(prep, air, theta, np.zeros(prep.r.size), s)
        b = solve_stations(full, air, theta, np.zeros(prep.r.size), s)
        assert np.array_equal(a, b, equal_nan=True), form
