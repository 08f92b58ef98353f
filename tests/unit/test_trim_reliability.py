"""Solver reliability (issue 14): cases found by the random-input corpus, each of which failed before."""

from __future__ import annotations

import math

import numpy as np
import pytest

from coaxrotor import BEMTSettings, Blade, CoaxialRotor, OperatingPoint, Rotor
from coaxrotor._validation import InputError
from coaxrotor.bemt import solve_coaxial, solve_rotor
from coaxrotor.bemt.interference import _gauss_unit, cylinder_axial_velocity
from coaxrotor.controls import bracketed_root
from coaxrotor.sweeps import _coaxial_batch_kernel, batch_coaxial
from coaxrotor.trim import TRIM_LIMIT, trim_coaxial, trim_rotor

BLADE = Blade(radius=2.0, n_blades=3, chord=0.12, root_cutout=0.15)
DESCENT = OperatingPoint(tip_speed=150.0, climb_speed=-20.0)
HOVER = OperatingPoint(tip_speed=150.0)


def _coax(rc=0.82, separation=0.6, blade=BLADE):
    return CoaxialRotor(Rotor(blade, "clockwise"), Rotor(blade, "counterclockwise"), separation=separation,
                        wake_contraction=rc)


def _consistent(res):
    """The flag and the message agree; the residual is a finite number."""
    assert math.isfinite(res.residual)
    if res.converged:
        assert res.message.startswith("converged")
    else:
        assert not res.message.startswith("converged"), res.message


# ---- 1: the torque-balance trim's bracketing fallback never raises ------------------------------
@pytest.mark.parametrize("target", [0.0005, 0.001, 0.0002])
@pytest.mark.parametrize("rc", [0.82, 0.7, 0.9])
def test_bracketing_fallback_returns_a_flagged_result(rc, target):
    """Raised scipy's ValueError ("f(a) and f(b) must have different signs") before: the warm-started
    station guesses made the bracketed function path-dependent."""
    res = trim_coaxial(_coax(rc), DESCENT, target, settings=BEMTSettings(n_stations=40))
    _consistent(res)
    again = trim_coaxial(_coax(rc), DESCENT, target, settings=BEMTSettings(n_stations=40))
    assert (again.converged, again.message, again.upper.CT, again.lower.CT) == (
        res.converged, res.message, res.upper.CT, res.lower.CT)


def test_bracketed_root_never_raises():
    x, n = bracketed_root(lambda v: v * v + 1.0, -1.0, 1.0)  # no sign change at the ends
    assert -1.0 <= x <= 1.0 and n >= 2
    x, n = bracketed_root(lambda v: math.nan if v > 0.3 else v - 0.5, 0.0, 1.0)  # NaN on the way
    assert 0.0 <= x <= 1.0
    x, _ = bracketed_root(lambda v: v - 0.25, 0.0, 1.0)
    assert abs(x - 0.25) < 1e-12


# ---- 2: a trim's result is the fixed-collective solve at its collectives -------------------------
CASES_2 = [
    dict(rc=0.5, lower_inflow="same-radius", form="general", swirl=True),
    dict(rc=0.5, lower_inflow="streamtube", form="general", swirl=True),
    dict(rc=0.6, lower_inflow="same-radius", form="general", swirl=False),
    dict(rc=0.82, lower_inflow="developed", form="general", swirl=True),
]


@pytest.mark.parametrize("case", CASES_2)
@pytest.mark.parametrize("mode", ["torque-balance", "equal-thrust"])
def test_trim_is_reproduced_by_the_solve(case, mode):
    s = BEMTSettings(form=case["form"], swirl=case["swirl"], lower_inflow=case["lower_inflow"], n_stations=30)
    coax = _coax(case["rc"], separation=0.3)
    for target in np.linspace(0.002, 0.02, 7):
        res = trim_coaxial(coax, HOVER, float(target), mode, s)
        _consistent(res)
        if not res.converged:
            continue
        again = solve_coaxial(coax, HOVER, res.upper.collective, res.lower.collective, s)
        for a, b in zip(again.rotors, res.rotors):
            assert a.CT == b.CT and a.CQ == b.CQ
            np.testing.assert_array_equal(a.inflow_ratio, b.inflow_ratio)


def test_rotor_trim_is_reproduced_by_the_solve():
    s = BEMTSettings(form="general", swirl=True, n_stations=30)
    for target in np.linspace(0.001, 0.03, 9):
        res = trim_rotor(Rotor(BLADE), HOVER, float(target), s)
        _consistent(res)
        if res.converged:
            again = solve_rotor(Rotor(BLADE), HOVER, res.collective, s)
            assert again.CT == res.CT and again.CQ == res.CQ
            assert abs(res.CT - target) <= TRIM_LIMIT * target


# ---- 3: energy created is never "converged"; a windmilling rotor is named in the system message ---
def test_energy_created_is_flagged():
    """r_c 0.5, separation 0.4 R, collectives 20 and 0 deg in hover: converged=True, "converged",
    CP < 0 before."""
    res = solve_coaxial(_coax(0.5, separation=0.8), HOVER, math.radians(20.0), 0.0)
    assert res.CP < 0 and res.CT > 0
    assert not res.converged
    assert res.message.startswith("energy created")
    assert "lower rotor windmilling" in res.message
    assert res.extracts_energy
    assert math.isnan(res.figure_of_merit)
    fm = res.figures_of_merit()
    assert math.isnan(fm.coleman) and math.isnan(fm.thrust_sharing) and math.isnan(fm.lower)


def test_windmilling_lower_rotor_is_noted_in_the_system_message():
    res = solve_coaxial(_coax(0.7, separation=0.8), HOVER, math.radians(20.0), 0.0)
    assert res.lower.CP < 0 < res.CP
    assert res.converged  # the pair's induced power is positive: possible, but no figure of merit
    assert res.message.startswith("converged;") and "lower rotor windmilling" in res.message
    assert math.isnan(res.figure_of_merit) and math.isnan(res.figures_of_merit().thrust_sharing)


def test_batch_flags_energy_created_as_the_solve_does():
    coax = _coax(0.5, separation=0.8)
    b = batch_coaxial(coax, 150.0, 0.0, np.radians([20.0, 8.0, 6.0]), np.radians([0.0, 8.0, 10.0]))
    singles = [solve_coaxial(coax, HOVER, float(u), float(l)) for u, l in
               zip(b.collective_upper, b.collective_lower)]
    assert list(b.converged) == [s.converged for s in singles] == [False, False, True]
    assert "create energy" in b.message
    assert "figure of merit" in singles[1].message and math.isnan(singles[1].figure_of_merit)


# ---- 4: messages state the real reason; residuals are finite ------------------------------------
def test_stall_results_carry_a_finite_residual():
    res = trim_coaxial(_coax(0.82), DESCENT, 0.0002, settings=BEMTSettings(form="general", n_stations=40,
                                                                           lower_inflow="developed"))
    _consistent(res)
    assert not res.converged and math.isfinite(res.residual) and res.residual > 0


def test_rotor_trim_message_agrees_with_the_flag():
    for form in ("small-angle", "general"):
        for climb in (-40.0, -20.0, 0.0, 30.0):
            for target in (-0.002, 0.0005, 0.004, 0.03, 0.2):
                res = trim_rotor(Rotor(BLADE), OperatingPoint(tip_speed=150.0, climb_speed=climb), target,
                                 BEMTSettings(form=form, n_stations=30))
                _consistent(res)
                if res.converged:
                    assert abs(res.CT - target) <= TRIM_LIMIT * max(abs(target), 1e-6)


# ---- 5/6: batch inputs --------------------------------------------------------------------------
def test_batch_rejects_collectives_the_solve_rejects():
    coax = _coax()
    with pytest.raises(InputError, match="collective_upper"):
        batch_coaxial(coax, 150.0, 0.0, 2.0, 0.1)
    with pytest.raises(InputError, match="collective_lower"):
        batch_coaxial(coax, 150.0, 0.0, np.array([0.1, 0.2]), np.array([0.1, -3.0]))
    with pytest.raises(InputError):
        solve_coaxial(coax, HOVER, 2.0, 0.1)


def test_one_point_batch_compiles_no_new_specialisation():
    coax = _coax()
    s = BEMTSettings(n_stations=20)
    batch_coaxial(coax, 150.0, 0.0, np.array([0.1, 0.2]), 0.1, s)
    n_sig = len(_coaxial_batch_kernel.signatures)
    ro = np.array([0.15])
    ro.setflags(write=False)
    one = batch_coaxial(coax, np.array([150.0]), np.array([0.0]), ro, np.array([0.1]), s)
    assert len(_coaxial_batch_kernel.signatures) == n_sig
    single = solve_coaxial(coax, HOVER, 0.15, 0.1, s)
    assert one.CT_upper[0] == single.upper.CT and one.CT_lower[0] == single.lower.CT


def test_gauss_nodes_are_computed_once():
    a = _gauss_unit(200)
    assert _gauss_unit(200) is a
    # the cached nodes give the documented value: 1/2 at the start of a unit cylinder, on its axis
    assert abs(float(cylinder_axial_velocity(0.0, 0.0, 1.0)[0]) - 0.5) < 1e-6
