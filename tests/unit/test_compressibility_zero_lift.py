"""The compressibility similarity map of the generated tables is taken about the zero-lift angle.

``coaxrotor.airfoils.generated.compressible_polar``: cl(alpha, M) = r cl0(alpha_0 + (alpha - alpha_0)
g / r), so the zero-lift angle alpha_0 of a cambered section does not move with Mach number (the map
about alpha = 0 used before shrank |alpha_0| by r/g), while symmetric sections (alpha_0 = 0) are
exactly as before. ``coaxrotor.propeller.sections`` uses the same function."""

import math

import numpy as np
import pytest
from scipy.interpolate import PchipInterpolator

from coaxrotor._validation import InputError
from coaxrotor.airfoils import generated as G
from coaxrotor.airfoils.kernels import compressibility_factor, korn_drag_rise
from coaxrotor.propeller import sections as S

DEG = math.pi / 180.0
ALPHA = np.round(np.arange(-20.0, 20.0 + 1e-9, 0.5), 2)


def linear_cambered_polar(alpha0_deg):
    """Thin-airfoil polar of a cambered section on the ALPHA grid [deg]: cl0 = 2 pi (alpha - alpha_0),
    a drag bucket and a moment linear in the lift, all trusted (confidence 1)."""
    x = (ALPHA - alpha0_deg) * DEG
    return 2.0 * math.pi * x, 0.008 + 0.02 * x**2, -0.08 + 0.1 * x, np.ones(ALPHA.size)


@pytest.mark.parametrize("alpha0", [-4.0, -2.3])
def test_zero_lift_angle_of_a_cambered_section_is_mach_invariant(alpha0):
    cl0, cd0, cm0, conf = linear_cambered_polar(alpha0)
    out = {m: G.compressible_polar(ALPHA, cl0, cd0, cm0, conf, 0.12, m) for m in (0.0, 0.5)}
    slope = {}
    for m, (cl, cd, cm) in out.items():
        k = np.isfinite(cl)
        assert k.sum() > 20
        z = G.zero_lift_angle_deg(ALPHA[k], cl[k])
        assert z == pytest.approx(alpha0, abs=1e-6)  # the map about alpha = 0 gave alpha0 r / g (-2.5 deg)
        j = int(np.argmin(np.abs(ALPHA - alpha0)))
        slope[m] = (cl[j + 1] - cl[j - 1]) / ((ALPHA[j + 1] - ALPHA[j - 1]) * DEG)
        # drag and moment at zero lift are those of the incompressible section (no wave drag at
        # M = 0.5, t/c = 0.12, cl = 0)
        assert np.interp(alpha0, ALPHA[k], cm[k]) == pytest.approx(-0.08, abs=1e-9)
        assert np.interp(alpha0, ALPHA[k], cd[k]) == pytest.approx(0.008, abs=1e-5)
    g = 1.0 / math.sqrt(1.0 - 0.5**2)
    assert slope[0.0] == pytest.approx(2.0 * math.pi, rel=1e-9)
    # r cancels in the slope at zero lift: r (g / r) slope0 = g slope0
    assert slope[0.5] / slope[0.0] == pytest.approx(g, rel=1e-9)
    # so in the linear range the lift is the Prandtl-Glauert lift, cl(alpha, M) = cl0(alpha) / beta
    cl5 = out[0.5][0]
    k = np.isfinite(cl5)
    np.testing.assert_allclose(cl5[k], g * cl0[k], rtol=1e-9, atol=1e-12)
    # while Cl_max (here: the end of the trusted range) scales by r
    r = float(G.clmax_mach_ratio(0.5))
    assert np.nanmax(cl5) <= r * cl0.max() + 1e-12


def alpha_zero_reference(a, cl0, cd0, cm0, conf, thickness, mach):
    """The similarity map about alpha = 0 (the former generated.compressible_polar, defaults)."""
    i0 = int(np.argmin(np.abs(a)))
    lo, hi = G.trusted_range(np.asarray(conf), 0.5, i0)
    lo, hi = min(lo, i0 - 1), max(hi, i0 + 1)
    sl = slice(lo, hi + 1)
    g = compressibility_factor(1, mach, 0.95)
    r = float(G.clmax_mach_ratio(mach))
    k = g / r
    ap = a * k
    keep = (ap >= a[lo] - 1e-9) & (ap <= a[hi] + 1e-9)
    out = [np.full(a.size, np.nan) for _ in range(3)]
    x = ap[keep]
    clk = r * PchipInterpolator(a[sl], cl0[sl])(x)
    out[0][keep] = clk
    cdw = np.array([korn_drag_rise(c, min(mach, 0.95), thickness, 0.87)[0] for c in clk])
    out[1][keep] = PchipInterpolator(a[sl], cd0[sl])(x) + cdw
    out[2][keep] = PchipInterpolator(a[sl], cm0[sl])(x)
    return out


@pytest.mark.parametrize("thickness", [0.12, 0.33])
def test_symmetric_sections_are_unchanged(thickness):
    """alpha_0 = 0 for the symmetrised NACA 00xx polars, also for the NACA 0033 at low Reynolds
    numbers, whose lift slope at zero lift is negative (its nearest UPWARD zero crossings are at
    about -+3 deg; the map must be about the zero at alpha = 0 to keep the section symmetric)."""
    p = G.read_polar_cache()[("tripped", thickness)]
    a = p["alpha_deg"]
    for ir in range(p["reynolds"].size):
        args = (a, p["cl"][ir], p["cd"][ir], p["cm"][ir], p["confidence"][ir], thickness)
        for m in (0.0, 0.3, 0.5, 0.75):
            new = G.compressible_polar(*args, m)
            ref = alpha_zero_reference(*args, m)
            for x, y in zip(new, ref):
                np.testing.assert_array_equal(x, y)


def test_zero_lift_angle_crossing_direction():
    p = G.read_polar_cache()[("tripped", 0.33)]
    cl = p["cl"][0]  # Re = 2e5: negative lift slope at alpha = 0
    assert p["reynolds"][0] == 2e5
    assert G.zero_lift_angle_deg(p["alpha_deg"], cl, upward=False) == 0.0
    assert abs(G.zero_lift_angle_deg(p["alpha_deg"], cl)) > 2.0
    with pytest.raises(InputError):
        G.zero_lift_angle_deg([-1.0, 0.0, 1.0], [0.1, 0.2, 0.3])
    cl0, cd0, cm0, conf = linear_cambered_polar(-4.0)
    with pytest.raises(InputError):  # no zero lift in the trusted range
        G.compressible_polar(ALPHA, cl0 + 5.0, cd0, cm0, conf, 0.12, 0.3)


def test_propeller_sections_use_the_one_implementation():
    assert S.zero_lift_angle_deg is G.zero_lift_angle_deg
    pol = S.polars("clarky")[0.1]
    a = pol["alpha_deg"]
    ir = 2
    args = (a, pol["cl"][ir], pol["cd"][ir], pol["cm"][ir], pol["confidence"][ir], 0.1)
    for m in (0.0, 0.35, 0.6):
        prop = S.compressible_polar(*args, m, S.MIN_CONFIDENCE["clarky"])
        gen = G.compressible_polar(*args, m, korn_kappa=S.KORN_KAPPA, mach_cap=S.MACH_CAP,
                                   min_confidence=S.MIN_CONFIDENCE["clarky"])
        for x, y in zip(prop, gen):
            np.testing.assert_array_equal(x, y)
    # the Clark Y keeps its zero-lift angle (about -2.7 deg) at M = 0.35 (it moved by +0.39 deg before)
    z = [G.zero_lift_angle_deg(a[np.isfinite(c)], c[np.isfinite(c)])
         for c in (G.compressible_polar(*args, m)[0] for m in (0.0, 0.35))]
    assert z[0] < -2.0
    assert z[1] == pytest.approx(z[0], abs=2e-3)
    # compressible=False: the M = 0 polar whatever the Mach number
    off = S.compressible_polar(*args, 0.6, 0.5, False)
    for x, y in zip(off, S.compressible_polar(*args, 0.0, 0.5)):
        np.testing.assert_array_equal(x, y)
