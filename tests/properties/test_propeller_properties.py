"""Invariants of propeller mode for random propellers and operating points (hypothesis)."""

import math

import numpy as np
from hypothesis import given, settings, strategies as st

from coaxrotor import AnalyticSection, Blade, OperatingPoint, Rotor
from coaxrotor.bemt import solve_coaxial, solve_rotor
from coaxrotor.propeller.conventions import PropellerCoefficients
from coaxrotor.propeller.models import PAIR_OPTIONS, PropellerPhysics, contra_rotating_pair

PH = PropellerPhysics(n_stations=20)


def ideal_efficiency(CT, lam):
    """Froude: eta_i = 2 / (1 + sqrt(1 + 2 CT / lambda^2)) (CT on the rotorcraft convention)."""
    return 2.0 / (1.0 + math.sqrt(1.0 + 2.0 * CT / lam**2))


def rotor(n_blades, chord, pitch_ratio, d0, root):
    sec = AnalyticSection(lift_slope=5.8, zero_lift_angle=math.radians(-2.5), d0=d0, d2=0.6, cl_max=1.3,
                          cl_min=-0.8, stall="viterna")
    twist = lambda r: np.arctan(pitch_ratio / (math.pi * np.maximum(r, 0.05))) - math.atan(pitch_ratio / (0.75 * math.pi))
    return Rotor(Blade(radius=1.0, n_blades=n_blades, chord=chord, twist=twist, root_cutout=root, section=sec))


rotors = st.builds(rotor, st.integers(2, 5), st.floats(0.04, 0.14), st.floats(0.3, 2.0), st.floats(0.0, 0.02),
                   st.floats(0.1, 0.3))


@settings(max_examples=30, deadline=None)
@given(st.floats(1e-4, 10.0), st.floats(-0.05, 0.05), st.floats(0.0, 2.0))
def test_conversion_round_trip(ct, cp, lam):
    c = PropellerCoefficients.from_rotor(ct, cp, lam)
    back = c.to_rotor()
    assert np.allclose(back, (ct, cp, lam), rtol=1e-14, atol=0)


@settings(max_examples=25, deadline=None)
@given(rotors, st.floats(0.05, 0.6), st.floats(-0.05, 0.3))
def test_efficiency_below_froude(rot, lam, collective_offset):
    """A propeller making thrust is less efficient than the ideal actuator disk at its thrust, with
    and without the high-thrust correction; finite."""
    op = OperatingPoint(tip_speed=120.0, climb_speed=lam * 120.0)
    c = 0.1 + collective_offset
    for res in (solve_rotor(rot, op, c, PH.bemt_settings()), solve_rotor(rot, op, c, PH.bemt_settings(high_thrust="none"))):
        assert np.isfinite(res.CT) and np.isfinite(res.CP)
        if res.CT > 1e-6 and res.CP > 0:
            assert res.CT * lam / res.CP < ideal_efficiency(res.CT, lam)


@settings(max_examples=15, deadline=None)
@given(rotors, st.floats(0.1, 0.5), st.floats(0.05, 0.25), st.floats(-0.05, 0.05), st.floats(0.0, 0.5))
def test_contra_pair_below_froude_and_finite(rot, lam, cf, dc, z):
    """A contra-rotating pair (with swirl recovery) is still bounded by the ideal disk of its
    total thrust; the coupled solution is finite."""
    p = contra_rotating_pair(rot, separation=z)
    op = OperatingPoint(tip_speed=120.0, climb_speed=lam * 120.0)
    r = solve_coaxial(p, op, cf, cf + dc, PH.bemt_settings(**PAIR_OPTIONS))
    assert np.isfinite(r.CT) and np.isfinite(r.CP)
    assert np.all(np.isfinite(r.lower_incoming_swirl))
    if r.CT > 1e-6 and r.CP > 0 and r.upper.CT > 0 and r.lower.CT > 0:
        assert r.efficiency < ideal_efficiency(r.CT, lam)
