"""Properties of every section model: finite, continuous, periodic, symmetric, faces agree."""

import math

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from coaxrotor.airfoils import AnalyticSection, TabulatedSection, naca4_section, pack_sections
from coaxrotor.airfoils.kernels import section_eval

DEG = math.pi / 180.0
FAST = settings(max_examples=40, deadline=None)

analytic_sections = st.builds(
    AnalyticSection,
    lift_slope=st.floats(4.0, 7.5),
    zero_lift_angle=st.floats(-0.06, 0.06),
    d0=st.floats(0.005, 0.02),
    d1=st.floats(-0.01, 0.01),
    d2=st.floats(0.0, 1.0),
    cl_max=st.floats(0.8, 2.0),
    cl_min=st.floats(-2.0, -0.6),
    stall=st.sampled_from(["viterna", "flat-plate"]),
    compressibility=st.sampled_from(["none", "prandtl-glauert", "karman-tsien"]),
    drag_rise=st.sampled_from(["none", "korn"]),
    thickness=st.floats(0.06, 0.3),
    cd_max=st.floats(1.1, 2.0),
    reynolds_ref=st.sampled_from([0.0, 1e6]),
)
machs = st.floats(0.0, 0.9)


def _jumps(section, reynolds, mach, n=40001):
    a = np.linspace(-math.pi, math.pi, n)
    c = section.evaluate(a, reynolds, mach)
    return a[1] - a[0], c


@FAST
@given(analytic_sections, machs, st.floats(2e5, 1e7))
def test_analytic_models_are_finite_and_continuous(section, mach, reynolds):
    h, c = _jumps(section, reynolds, mach)
    for f in (c.cl, c.cd, c.cm):
        assert np.all(np.isfinite(f))
        # Lipschitz bound: no jump; slopes stay within a few times the compressible lift slope
        # (a / sqrt(1 - M^2) steepens towards the cap; the stall corner adds its own rounding)
        bound = max(40.0, 3.0 * section.lift_slope / math.sqrt(max(1.0 - min(mach, section.mach_cap) ** 2, 1e-3)))
        assert np.max(np.abs(np.diff(f))) < bound * h
    assert np.all(c.cd > 0)
    seam = section.evaluate(np.array([math.pi - 1e-10, -math.pi]), reynolds, mach)
    assert abs(seam.cl[0] - seam.cl[1]) < 1e-6 and abs(seam.cd[0] - seam.cd[1]) < 1e-6


@FAST
@given(st.floats(4.0, 7.5), st.floats(0.8, 2.0), machs, st.sampled_from(["viterna", "flat-plate"]))
def test_symmetric_analytic_section_is_odd_and_even(cla, clmax, mach, stall):
    s = AnalyticSection(lift_slope=cla, cl_max=clmax, cl_min=-clmax, stall=stall, d0=0.01, d2=0.5,
                        compressibility="karman-tsien", drag_rise="korn")
    a = np.linspace(0.0, math.pi - 1e-9, 2001)
    p, m = s.evaluate(a, None, mach), s.evaluate(-a, None, mach)
    np.testing.assert_allclose(p.cl, -m.cl, atol=1e-12)
    np.testing.assert_allclose(p.cd, m.cd, atol=1e-12)


@st.composite
def tables(draw):
    na = draw(st.integers(6, 40))
    half = draw(st.floats(8.0, 30.0)) * DEG
    a = np.linspace(-half, half, na)
    nm = draw(st.integers(1, 4))
    mach = np.sort(np.array(draw(st.lists(st.floats(0.0, 0.85), min_size=nm, max_size=nm, unique=True))))
    slope = draw(st.floats(3.0, 7.0))
    cl = np.array([slope / math.sqrt(1 - m * m) * np.sin(a) * np.cos(a) ** 2 for m in mach])
    cd = np.array([0.008 + 0.02 * m + draw(st.floats(0.1, 1.5)) * np.sin(a) ** 2 for m in mach])
    noise = draw(st.floats(0.0, 0.05))
    rng = np.random.default_rng(draw(st.integers(0, 2**31)))
    cl = cl + noise * rng.standard_normal(cl.shape)
    return TabulatedSection.from_arrays(a, cl, cd, mach=mach, cd_max=draw(st.floats(1.1, 2.0)))


@FAST
@given(tables(), machs, st.floats(-4 * math.pi, 4 * math.pi))
def test_tables_are_finite_periodic_and_faces_agree(table, mach, alpha):
    lo, hi = table.mach_range
    mach = min(max(mach, lo), hi)
    h, c = _jumps(table, None, mach, 20001)
    assert np.all(np.isfinite(c.cl)) and np.all(np.isfinite(c.cd)) and np.all(np.isfinite(c.cm))
    assert np.max(np.abs(np.diff(c.cl))) < 200 * h  # a continuous curve (noisy data: steep but no jumps)
    one = table.evaluate(alpha, None, mach)
    again = table.evaluate(alpha + 2 * math.pi, None, mach)
    assert abs(float(one.cl) - float(again.cl)) < 1e-9
    kinds, params, blob = pack_sections([table.compile()])
    cl, cd, dcl, dcd = section_eval(kinds[0], params[0], blob, alpha, 0.0, mach)
    assert cl == float(one.cl) and cd == float(one.cd)
    # the derivative is that of the evaluated curve
    e = 1e-7
    fd = (float(table.evaluate(alpha + e, None, mach).cl) - float(table.evaluate(alpha - e, None, mach).cl)) / (2 * e)
    assert abs(fd - dcl) < 1e-4 * (1 + abs(dcl)) or abs(fd - dcl) < 5e-3


@FAST
@given(st.floats(0.09, 0.33), st.floats(2e5, 1e7), machs, st.floats(-math.pi, math.pi))
def test_generated_family_faces_agree_everywhere(thickness, reynolds, mach, alpha):
    s = naca4_section(thickness)
    py = s.evaluate(alpha, reynolds, mach)
    kinds, params, blob = pack_sections([s.compile()])
    cl, cd, _, _ = section_eval(kinds[0], params[0], blob, alpha, reynolds, mach)
    assert cl == float(py.cl) and cd == float(py.cd)
    assert math.isfinite(cl) and 0 < cd < 3
