"""The paper's design results, reproduced with the package (printed against the paper's values)."""

import math

import numpy as np
import pytest

from coaxrotor import BEMTSettings
from coaxrotor.cases import harrington as H
from coaxrotor.cases import mtr
from coaxrotor.design import ideal_coaxial
from coaxrotor.design.performance import balanced_sweep
from coaxrotor.metrics import coaxial_figures_of_merit
from coaxrotor.trim import trim_coaxial


def kappa_net(res):
    return res.CP_induced / (res.CT**1.5 / 2.0)


def test_harrington_rotor2_induced_power_factor():
    """Fig. 30: net kappa_int*kappa about 1.45 (baseline) -> 1.37 (optimum); momentum estimate 1.34."""
    op = H.operating_point(327.0)
    co = H.harrington_rotor(2, "paper", wake_contraction=0.82)
    base = trim_coaxial(co, op, 0.008)
    opt = ideal_coaxial(co, op, 0.008, "torque-balance", 0.82).performance
    kb, ko = kappa_net(base), kappa_net(opt)
    print(f"Harrington rotor 2, CT = 0.008, r_c = 0.82: kappa_net baseline {kb:.3f} (paper ~1.45), "
          f"optimum {ko:.3f} (paper ~1.37, momentum estimate 1.34)")
    assert 1.42 < kb < 1.56
    assert 1.33 < ko < 1.42
    assert kb - ko > 0.05
    # without tip loss the optimum approaches the momentum-theory interference alone
    st = BEMTSettings(tip_loss="none")
    k0 = kappa_net(ideal_coaxial(co, op, 0.008, "torque-balance", 0.82, st).performance)
    print(f"  optimum without tip loss: {k0:.3f}")
    assert k0 < ko


def test_mtr_hover_optimum_figure_of_merit_and_twist():
    """Figs. 31-32: lower-rotor twist approaching 40 deg; maximum system FM about 0.62."""
    st = mtr.mtr_settings()
    d = ideal_coaxial(mtr.mtr_coaxial(), mtr.hover_operating(), mtr.HOVER_CT, "torque-balance", 0.82, st,
                      design_lift="linear")
    tw_l = math.degrees(np.ptp(d.pitch_lower))
    tw_u = math.degrees(np.ptp(d.pitch_upper))
    pts = balanced_sweep(d.coaxial.with_wake_contraction(0.82), mtr.hover_operating(), np.radians(np.arange(8.0, 24.0, 2.0)), st)
    fm = [coaxial_figures_of_merit(p.result).thrust_sharing for p in pts if p.ok and p.result.lower.CT > 0]
    print(f"MTR hover optimum: twist upper {tw_u:.1f} deg, lower {tw_l:.1f} deg (paper: lower approaching 40); "
          f"max FM (Eq. 30) {max(fm):.3f} (paper ~0.62)")
    assert 35.0 < tw_l < 50.0
    assert tw_l > tw_u
    assert 0.58 < max(fm) < 0.68


def test_axial_ideal_is_more_alike_between_rotors():
    """Fig. 42: in axial flight the pitch jump at r_c is much smaller than in hover."""
    st = mtr.mtr_settings()
    base = mtr.mtr_coaxial()
    hov = ideal_coaxial(base, mtr.hover_operating(), 0.016, "torque-balance", 0.82, st, design_lift="linear")
    ax = ideal_coaxial(base, mtr.axial_operating(0.5), 0.008, "torque-balance", 0.95, st, design_lift="linear")
    jump_h = np.max(-np.diff(hov.pitch_lower))
    jump_a = np.max(-np.diff(ax.pitch_lower))
    diff_h = np.mean(np.abs(hov.pitch_upper - hov.pitch_lower))
    diff_a = np.mean(np.abs(ax.pitch_upper - ax.pitch_lower))
    print(f"pitch jump at r_c: hover {math.degrees(jump_h):.2f} deg, axial {math.degrees(jump_a):.2f} deg")
    assert jump_a < 0.5 * jump_h
    assert diff_a < diff_h
