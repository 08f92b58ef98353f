"""Reliability of the BEMT solves, trims and batches over random valid rotors and operating states
(issue 14): no NaN or inf in a converged result; converged trims meet their targets and torque
balance and are the fixed-collective solve at their collectives; FM <= 1 and induced power >= 0 in
hover where converged (or the message says why not); batches equal looped single solves; the same
input twice gives bit-identical results; no exception for a valid input.

The default run draws 500 cases (``N_DEFAULT``); ``pytest -m slow`` runs the 10,000-case variant.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings, strategies as st

from coaxrotor import AnalyticSection, BEMTSettings, Blade, CoaxialRotor, OperatingPoint, Rotor
from coaxrotor.bemt import solve_coaxial, solve_rotor
from coaxrotor.sweeps import batch_coaxial
from coaxrotor.trim import TRIM_LIMIT, trim_coaxial, trim_rotor

N_DEFAULT = 500
N_SLOW = 10_000
REPRODUCE = 1e-6  # relative agreement of a trim with the solve at its collectives
ARRAYS = ("inflow_ratio", "incoming_inflow", "inflow_angle", "angle_of_attack", "cl", "cd", "tip_loss_factor",
          "swirl_factor", "reynolds", "mach", "dCT_dr", "dCQ_dr", "dCP_profile_dr")
TOTALS = ("CT", "CQ", "CP_induced", "CP_profile", "CP_useful", "collective")


@st.composite
def cases(draw):
    radius = draw(st.floats(0.1, 10.0))
    n_blades = draw(st.integers(1, 8))
    solidity = draw(st.floats(0.02, 0.2))
    chord = solidity * math.pi * radius / n_blades
    taper = draw(st.floats(0.3, 1.0))  # tip chord / root chord
    twist = math.radians(draw(st.floats(-25.0, 5.0)))
    cutout = draw(st.floats(0.0, 0.35))
    cl_max = draw(st.floats(0.8, 1.8))
    section = AnalyticSection(lift_slope=draw(st.floats(5.0, 6.6)), d0=draw(st.floats(0.006, 0.02)),
                              d2=draw(st.floats(0.0, 1.0)), cl_max=cl_max, cl_min=-cl_max)
    c_root = 2.0 * chord / (1.0 + taper)
    blade = Blade(radius=radius, n_blades=n_blades, chord=lambda r: c_root * (1.0 - (1.0 - taper) * r) / 1.0,
                  twist=lambda r: twist * (r - 0.75), root_cutout=cutout, section=section)
    coax = CoaxialRotor(Rotor(blade, "clockwise"), Rotor(blade, "counterclockwise"),
                        separation=draw(st.floats(0.02, 1.0)) * radius,
                        wake_contraction=draw(st.floats(0.5, 1.0)))
    tip_speed = draw(st.floats(40.0, 250.0))
    hover = draw(st.booleans())
    climb = 0.0 if hover else draw(st.floats(-0.05, 0.3)) * tip_speed
    op = OperatingPoint(tip_speed=tip_speed, climb_speed=climb)
    form = draw(st.sampled_from(["small-angle", "general"]))
    swirl = form == "general" and draw(st.booleans())
    bemt = BEMTSettings(
        form=form, swirl=swirl,
        tip_loss=draw(st.sampled_from(["prandtl", "prandtl-sine", "prandtl-tan", "none"])),
        root_loss=draw(st.sampled_from(["none", "prandtl"])),
        high_thrust=draw(st.sampled_from(["buhl", "none"])),
        lower_inflow=draw(st.sampled_from(["streamtube", "same-radius", "disk-average", "developed"])),
        lower_swirl=draw(st.sampled_from(["slipstream", "none"])),
        upper_inflow=draw(st.sampled_from(["isolated"] * 4 + ["lower-induced"])),
        n_stations=draw(st.integers(20, 40)),
        spacing=draw(st.sampled_from(["uniform", "cosine"])),
    )
    target = draw(st.floats(0.1, 1.2)) * 0.1 * solidity  # CT/sigma 0.01-0.12 per rotor
    mode = draw(st.sampled_from(["torque-balance", "equal-thrust"]))
    collectives = (math.radians(draw(st.floats(-5.0, 25.0))), math.radians(draw(st.floats(-5.0, 25.0))))
    return coax, op, bemt, target, mode, collectives


def _finite(result) -> bool:
    rotors = result.rotors if hasattr(result, "rotors") else (result,)
    for r in rotors:
        if not all(math.isfinite(getattr(r, n)) for n in TOTALS):
            return False
        if not all(np.all(np.isfinite(getattr(r, n))) for n in ARRAYS):
            return False
    return math.isfinite(result.residual)


def _flagged(result) -> bool:
    return not result.converged or "windmilling" in result.message or "energy created" in result.message


def _close(a, b, scale):
    return abs(a - b) <= REPRODUCE * max(abs(a), abs(b), scale)


def _same(a, b):
    """Bit-identical results (totals, arrays, flags, messages)."""
    ra = a.rotors if hasattr(a, "rotors") else (a,)
    rb = b.rotors if hasattr(b, "rotors") else (b,)
    assert a.converged == b.converged and a.message == b.message
    assert a.residual == b.residual or (math.isnan(a.residual) and math.isnan(b.residual))
    for x, y in zip(ra, rb):
        for n in TOTALS:
            assert getattr(x, n) == getattr(y, n) or (math.isnan(getattr(x, n)) and math.isnan(getattr(y, n)))
        for n in ARRAYS:
            np.testing.assert_array_equal(getattr(x, n), getattr(y, n))


def _check_rotor_trim(rotor, op, bemt, target):
    res = trim_rotor(rotor, op, target, bemt)
    assert math.isfinite(res.residual)
    if res.converged:
        assert res.message.startswith("converged")
        assert _finite(res)
        scale = max(abs(target), 1e-6)
        assert abs(res.CT - target) <= TRIM_LIMIT * scale
        assert res.residual <= TRIM_LIMIT
        again = solve_rotor(rotor, op, res.collective, bemt)
        assert _close(again.CT, res.CT, 1e-12) and _close(again.CP, res.CP, 1e-12)
        if op.climb_speed == 0.0 and res.CT > 0:
            assert res.CP_induced >= -1e-12
            fm = res.CT**1.5 / (math.sqrt(2.0) * res.CP)
            assert fm <= 1.0 + 1e-9
    else:
        assert not res.message.startswith("converged")
    return res


def _check_coaxial(result, op, target=None, mode=None, coax=None, bemt=None):
    assert math.isfinite(result.residual)
    if not result.converged:
        assert not result.message.startswith("converged")
        return
    assert _finite(result)
    if target is not None:
        scale = max(abs(target), 1e-6)
        assert result.residual <= TRIM_LIMIT
        if mode == "torque-balance":
            assert abs(result.CT - target) <= TRIM_LIMIT * scale
            assert abs(result.upper.CQ - result.lower.CQ) <= TRIM_LIMIT * max(abs(result.upper.CQ),
                                                                              abs(result.lower.CQ), 1e-12)
        else:
            assert abs(result.upper.CT - 0.5 * target) <= TRIM_LIMIT * scale
            assert abs(result.lower.CT - 0.5 * target) <= TRIM_LIMIT * scale
        again = solve_coaxial(coax, op, result.upper.collective, result.lower.collective, bemt)
        for a, b in zip(again.rotors, result.rotors):
            assert _close(a.CT, b.CT, 1e-12) and _close(a.CQ, b.CQ, 1e-12), (a.CT, b.CT, a.CQ, b.CQ)
    if op.climb_speed == 0.0 and result.CT > 0:
        fm = result.figure_of_merit
        if not _flagged(result):
            assert result.CP_induced >= -1e-12
            assert fm <= 1.0 + 1e-9, (fm, result.message)
        if result.extracts_energy:
            assert math.isnan(fm)


def _run_case(case):
    coax, op, bemt, target, mode, (cu, cl) = case
    # single rotor trim (the lower rotor of the pair, isolated)
    r1 = _check_rotor_trim(coax.upper, op, bemt, target)
    _same(r1, trim_rotor(coax.upper, op, target, bemt))
    # coaxial trim, twice
    t1 = trim_coaxial(coax, op, 2.0 * target, mode, bemt)
    _check_coaxial(t1, op, 2.0 * target, mode, coax, bemt)
    _same(t1, trim_coaxial(coax, op, 2.0 * target, mode, bemt))
    # fixed collectives, and the same points in a batch
    s1 = solve_coaxial(coax, op, cu, cl, bemt)
    _check_coaxial(s1, op)
    if bemt.upper_inflow == "isolated":
        cus = np.array([cu, cl, t1.upper.collective])
        cls = np.array([cl, cu, t1.lower.collective])
        batch = batch_coaxial(coax, op.tip_speed, op.climb_speed / op.tip_speed, cus, cls, bemt)
        for k in range(cus.size):
            single = solve_coaxial(coax, op, float(cus[k]), float(cls[k]), bemt)
            assert batch.CT_upper[k] == single.upper.CT and batch.CT_lower[k] == single.lower.CT
            assert batch.CQ_upper[k] == single.upper.CQ and batch.CQ_lower[k] == single.lower.CQ
            assert bool(batch.converged[k]) == single.converged, (batch.message, single.message)


_HC = [HealthCheck.too_slow, HealthCheck.data_too_large, HealthCheck.filter_too_much]


@settings(max_examples=N_DEFAULT, deadline=None, suppress_health_check=_HC, derandomize=True)
@given(cases())
def test_reliability(case):
    _run_case(case)


@pytest.mark.slow
@settings(max_examples=N_SLOW, deadline=None, suppress_health_check=_HC)
@given(cases())
def test_reliability_slow(case):
    _run_case(case)
