"""Case files for real rotors (issue 12 items 3-5): stations that must reach the tip, sections by
span position or region, rotor-speed sweeps. All polar files are synthetic, written here."""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest

from coaxrotor.airfoils import AnalyticSection, write_c81
from coaxrotor.io.case import CaseError, CaseWarning, load_case

ALPHA = np.arange(-30.0, 31.0, 1.0)


def write_polar(path, slope, a0_deg, cd0, k, sep=" "):
    """A synthetic plain polar (alpha cl cd cm) with a smooth stall (no padding rows)."""
    lines = ["# synthetic polar written by the test", sep.join(["alpha", "cl", "cd", "cm"])]
    for a in ALPHA:
        x = math.radians(a - a0_deg)
        cl = slope * math.sin(x) * math.cos(x) / (1 + (abs(a) / 14.0) ** 6) ** 0.5 + 0.9 * math.sin(2 * x) * (
            1 - 1 / (1 + (abs(a) / 14.0) ** 6) ** 0.5) / 2
        cd = cd0 + k * math.radians(a) ** 2
        lines.append(sep.join(f"{v:.5f}" for v in (a, cl, cd, -0.01)))
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path


BASE = """
[case]
name = "test"
type = "{kind}"
[blade]
radius = 0.3
n_blades = 2
chord = {chord}
twist_deg = {twist}
stations = {stations}
root_cutout = 0.15
{blade_extra}
{sections}
[operating]
rotor_speed_rpm = 3000
[run]
mode = "collective"
collective_deg = [4.0]
{run_extra}
"""


def case_file(tmp_path, kind="single", chord="[0.04, 0.02]", twist="[15.0, 5.0]", stations="[0.15, 1.0]",
              blade_extra="", sections="", run_extra="", extra=""):
    p = tmp_path / "case.toml"
    p.write_text(BASE.format(kind=kind, chord=chord, twist=twist, stations=stations, blade_extra=blade_extra,
                             sections=sections, run_extra=run_extra) + extra, encoding="utf-8")
    return p


# ---- item 3: stations reaching the tip ---------------------------------------------------------
def test_stations_short_of_the_tip_is_an_error_naming_key_and_value(tmp_path):
    p = case_file(tmp_path, stations="[0.15, 0.9]")
    with pytest.raises(CaseError) as e:
        load_case(p)
    msg = str(e.value)
    assert "blade.stations = [0.15, 0.9]" in msg and "tip" in msg and "extend_to_tip" in msg


def test_stations_after_the_root_cutout_is_an_error(tmp_path):
    p = case_file(tmp_path, stations="[0.3, 1.0]")
    with pytest.raises(CaseError, match=r"blade\.stations = \[0\.3, 1\.0\].*root cutout.*blade\.extend_to_tip"):
        load_case(p)


def test_extend_to_tip_holds_the_last_values_and_says_so(tmp_path):
    p = case_file(tmp_path, stations="[0.3, 0.9]", blade_extra="extend_to_tip = true")
    with pytest.warns(CaseWarning, match="held constant from 0.9 R to the tip"):
        case = load_case(p)
    assert any("0.9 R" in n for n in case.notes) and any("root cutout" in n for n in case.notes)
    b = case.rotor.blade
    assert b.stations[0] == pytest.approx(0.15) and b.stations[-1] == 1.0
    assert b.chord_at(np.array([0.95]))[0] == pytest.approx(0.02)
    assert math.degrees(b.twist_at(np.array([0.2]))[0]) == pytest.approx(15.0)


def test_extend_to_tip_must_be_a_bool(tmp_path):
    with pytest.raises(CaseError, match="blade.extend_to_tip"):
        load_case(case_file(tmp_path, blade_extra='extend_to_tip = "yes"'))


# ---- item 4: sections by span position ----------------------------------------------------------
def test_two_airfoils_blend_linearly_in_r(tmp_path):
    write_polar(tmp_path / "inboard.dat", 5.6, -1.0, 0.012, 0.9)
    write_polar(tmp_path / "outboard.csv", 6.2, -3.0, 0.008, 0.6, sep=",")
    sec = """
[[blade.sections]]
r = 0.3
file = "inboard.dat"
[[blade.sections]]
r = 0.7
file = "outboard.csv"
"""
    case = load_case(case_file(tmp_path, sections=sec))
    b = case.rotor.blade
    a = np.radians([0.0, 4.0, 8.0])
    cin = b.section_at(0.2).evaluate(a).cl
    cout = b.section_at(0.9).evaluate(a).cl
    assert np.allclose(b.section_at(0.3).evaluate(a).cl, cin, atol=1e-6)  # held inboard of the first
    mid = b.section_at(0.5).evaluate(a).cl
    assert np.allclose(mid, 0.5 * (cin + cout), atol=2e-3)
    q = b.section_at(0.4).evaluate(a).cl
    assert np.allclose(q, 0.75 * cin + 0.25 * cout, atol=2e-3)
    assert not np.allclose(cin, cout, atol=1e-2)


def test_analytic_sections_blend_their_parameters(tmp_path):
    sec = """
[[blade.sections]]
r = 0.2
lift_slope = 5.0
d0 = 0.02
[[blade.sections]]
r = 1.0
lift_slope = 6.0
d0 = 0.01
"""
    b = load_case(case_file(tmp_path, sections=sec)).rotor.blade
    s = b.section_at(0.6)
    assert s.lift_slope == pytest.approx(5.5) and s.d0 == pytest.approx(0.015)


def test_per_region_c81_tables(tmp_path):
    write_c81(tmp_path / "root.c81", AnalyticSection(lift_slope=5.5, d0=0.015, d2=1.0, cl_max=1.1, cl_min=-1.1),
              name="ROOT")
    write_c81(tmp_path / "tip.c81", AnalyticSection(lift_slope=6.3, d0=0.009, d2=0.7, cl_max=1.4, cl_min=-1.4),
              name="TIP")
    sec = """
[[blade.sections]]
r_from = 0.15
r_to = 0.6
file = "root.c81"
[[blade.sections]]
r_from = 0.6
r_to = 1.0
file = "tip.c81"
"""
    b = load_case(case_file(tmp_path, sections=sec)).rotor.blade
    a = np.radians([0.0, 5.0])
    root, tip = b.section_at(0.3).evaluate(a, mach=0.3), b.section_at(0.8).evaluate(a, mach=0.3)
    assert root.cd[0] == pytest.approx(0.015, rel=0.05) and tip.cd[0] == pytest.approx(0.009, rel=0.05)
    assert b.section_at(0.6) is b.section_at(0.9)


def test_regions_must_cover_the_span(tmp_path):
    write_c81(tmp_path / "root.c81", AnalyticSection(), name="ROOT")
    gap = """
[[blade.sections]]
r_from = 0.15
r_to = 0.5
file = "root.c81"
[[blade.sections]]
r_from = 0.6
r_to = 1.0
file = "root.c81"
"""
    with pytest.raises(CaseError, match="gap between r = 0.5 and 0.6"):
        load_case(case_file(tmp_path, sections=gap))
    short = gap.replace("r_from = 0.6", "r_from = 0.5").replace("r_to = 1.0", "r_to = 0.9")
    with pytest.raises(CaseError, match="reaching the tip"):
        load_case(case_file(tmp_path, sections=short))


def test_section_and_sections_together_and_mixed_kinds_are_errors(tmp_path):
    write_polar(tmp_path / "a.dat", 5.6, 0.0, 0.01, 0.8)
    both = '[blade.section]\nmodel = "analytic"\n[[blade.sections]]\nr = 0.5\nfile = "a.dat"\n'
    with pytest.raises(CaseError, match="not both"):
        load_case(case_file(tmp_path, sections=both))
    mixed = '[[blade.sections]]\nr = 0.3\nfile = "a.dat"\n[[blade.sections]]\nr = 0.8\nlift_slope = 6.0\n'
    with pytest.raises(CaseError, match="regions"):
        load_case(case_file(tmp_path, sections=mixed))
    missing = '[[blade.sections]]\nfile = "a.dat"\n'
    with pytest.raises(CaseError, match=r"blade\.sections\[0\]\.r"):
        load_case(case_file(tmp_path, sections=missing))


def test_upper_lower_override_sections(tmp_path):
    write_polar(tmp_path / "a.dat", 5.6, 0.0, 0.01, 0.8)
    write_polar(tmp_path / "b.dat", 6.2, -2.0, 0.02, 0.8)
    extra = '[upper]\n[[upper.sections]]\nr = 0.5\nfile = "b.dat"\n[lower]\n'
    sec = '[[blade.sections]]\nr = 0.5\nfile = "a.dat"\n'
    case = load_case(case_file(tmp_path, kind="coaxial", sections=sec, extra=extra))
    a = np.radians([2.0])
    cu = case.rotor.upper.blade.section_at(0.5).evaluate(a).cd[0]
    cl = case.rotor.lower.blade.section_at(0.5).evaluate(a).cd[0]
    assert cu > cl * 1.5


# ---- item 5: rotor-speed sweeps -----------------------------------------------------------------
def test_rpm_sweep_outer_product(tmp_path):
    p = case_file(tmp_path, run_extra="rotor_speed_rpm = [2000, 3000]").read_text().replace(
        "[operating]\nrotor_speed_rpm = 3000\n", "[operating]\n")
    p2 = tmp_path / "sweep.toml"
    p2.write_text(p.replace("collective_deg = [4.0]", "collective_deg = [2.0, 4.0, 6.0]"), encoding="utf-8")
    case = load_case(p2)
    assert case.run.n_points == 6
    ops = case.operating_points()
    assert [round(o.tip_speed_for(0.3) / 0.3 * 60 / (2 * math.pi)) for o in ops] == [2000, 3000]


def test_rpm_in_both_places_is_an_error(tmp_path):
    with pytest.raises(CaseError, match="not both"):
        load_case(case_file(tmp_path, run_extra="rotor_speed_rpm = [2000, 3000]"))
    extra = "[upper]\nrotor_speed_rpm = 3000\n[lower]\n"  # [operating] gives one too
    with pytest.raises(CaseError, match=r"upper\.rotor_speed_rpm and operating\.rotor_speed_rpm.*not both"):
        load_case(case_file(tmp_path, kind="coaxial", extra=extra))


def test_rpm_sweep_tip_mach_limit_names_the_run_key(tmp_path):
    text = case_file(tmp_path, run_extra="rotor_speed_rpm = [3000, 90000]").read_text().replace(
        "[operating]\nrotor_speed_rpm = 3000\n", "[operating]\n")
    p = tmp_path / "fast.toml"
    p.write_text(text, encoding="utf-8")
    with pytest.raises(CaseError, match="run.rotor_speed_rpm"):
        load_case(p)


def test_template_still_loads(tmp_path):
    from coaxrotor.io.case import TEMPLATE

    p = tmp_path / "t.toml"
    p.write_text(TEMPLATE, encoding="utf-8")
    with warnings.catch_warnings():
        warnings.simplefilter("error", CaseWarning)
        assert load_case(p).notes == ()


def test_rotor_sections_replace_the_blade_section(tmp_path):
    write_polar(tmp_path / "b.dat", 6.2, -2.0, 0.02, 0.8)
    sec = '[blade.section]\nmodel = "analytic"\nd0 = 0.011\n'
    extra = '[upper]\n[[upper.sections]]\nr = 0.5\nfile = "b.dat"\n[lower]\n'
    case = load_case(case_file(tmp_path, kind="coaxial", sections=sec, extra=extra))
    assert case.rotor.lower.blade.section_at(0.5).d0 == pytest.approx(0.011)
    assert case.rotor.upper.blade.section_at(0.5).evaluate(np.radians([2.0])).cd[0] > 0.015
