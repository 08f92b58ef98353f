"""Propeller mode against measured propellers (issue 6): UIUC APC 10x7 SF at every rpm, NACA
Report 658 propeller 5868-9 at 15, 25, 35 (and 55) deg. Reads shared/validation/reference (skips
when absent) and prints the RMS errors (CT, CP relative; efficiency absolute; points with measured
efficiency > 0.3). Floors: CT, CP <= 10%, efficiency <= 0.05.

Where a floor is not met the test is an expected failure (strict: it fails the day the floor is
met, so the note can be updated); every data set also has a regression bound at the errors of the
model as written (docs/propeller.md), so a change for the worse fails."""

import math

import pytest

from coaxrotor.cases.propellers import builtin_propeller
from coaxrotor.propeller.models import PropellerPhysics
from coaxrotor.io.propeller_data import NACA658_DATA, UIUC_APC10X7SF_AXIAL, read_propeller_measurements, reference_file
from coaxrotor.propeller.solver import sweep_advance_ratio
from coaxrotor.reproduce import propeller as S

pytestmark = pytest.mark.skipif(not S.data_available(), reason="shared/validation/reference is not present")

# RMS errors of the model as written (CT %, CP %, efficiency), rounded up: regression bounds
REGRESSION = {
    ("apc10x7sf", "3008"): (50, 15, 0.23), ("apc10x7sf", "4011"): (22, 10, 0.10), ("apc10x7sf", "3999"): (88, 28, 0.45),
    ("apc10x7sf", "5003"): (8, 8, 0.02), ("apc10x7sf", "5006"): (72, 25, 0.40), ("apc10x7sf", "6006"): (10, 13, 0.02),
    ("apc10x7sf", "6014"): (63, 26, 0.37), ("naca658", "beta=15deg"): (19, 15, 0.04),
    ("naca658", "beta=25deg"): (17, 16, 0.07), ("naca658", "beta=35deg"): (40, 33, 0.12),
    ("naca658", "beta=55deg"): (80, 33, 0.20),
}
# where the floors hold with the model as written
FLOORS_MET = {("apc10x7sf", "5003")}


def _key(name, group):
    if name == "apc10x7sf":
        return name, group.split("(")[1].split()[0]
    return name, group


@pytest.fixture(scope="module")
def comparisons():
    return S.validation_comparisons(PropellerPhysics())


def test_print_errors(comparisons, capsys):
    with capsys.disabled():
        print()
        for c in comparisons.values():
            print(c.table())


def _floor_cases():
    out = []
    for name, group in REGRESSION:
        if name == "naca658" and group == "beta=55deg":
            continue  # no floor at 55 deg
        mark = [] if (name, group) in FLOORS_MET else [pytest.mark.xfail(strict=True, reason=(
            "floor not met: see docs/propeller.md, 'What the misses come from' (APC 10x7 SF: CT(J) near zero "
            "thrust 34% steeper than measured, set by the tripped E63 polar at cl ~ 0, and a Reynolds/aeroelastic "
            "loading trend the model has at one third of its size; NACA 658: attached-flow loading ~15% high at a "
            "right zero-thrust J, points at the data's 0.001 reading resolution, 35 deg stalled-blade power)"))]
        out.append(pytest.param(name, group, marks=mark, id=f"{name}-{group}"))
    return out


def _summary(comparisons, name, group):
    for s in comparisons[name].summary:
        if _key(name, s.group) == (name, group):
            return s
    raise KeyError(group)


@pytest.mark.parametrize("name,group", _floor_cases())
def test_floors(comparisons, name, group):
    s = _summary(comparisons, name, group)
    assert s.n_used >= 5
    assert s.rms_CT <= 0.10 and s.rms_CP <= 0.10 and s.rms_efficiency <= 0.05, (
        f"{name} {group}: CT {100 * s.rms_CT:.1f}%, CP {100 * s.rms_CP:.1f}%, eta {s.rms_efficiency:.3f}")


@pytest.mark.parametrize("name,group", list(REGRESSION))
def test_no_worse_than_written(comparisons, name, group):
    s = _summary(comparisons, name, group)
    ct, cp, eta = REGRESSION[(name, group)]
    assert 100 * s.rms_CT <= ct and 100 * s.rms_CP <= cp and s.rms_efficiency <= eta, (
        f"{name} {group}: CT {100 * s.rms_CT:.1f}%, CP {100 * s.rms_CP:.1f}%, eta {s.rms_efficiency:.3f}")
    # every compared point converged (windmill/brake states are reported, not failures)
    assert all(p.converged for p in comparisons[name].points if _key(name, p.group) == (name, group))


@pytest.mark.parametrize("beta,J0_measured", [(15, 0.81), (25, 1.285), (35, 1.835)])
def test_naca658_zero_thrust_advance_ratio(beta, J0_measured):
    """The zero-thrust advance ratio (blade angle vs aerodynamic pitch) within 4%."""
    m = builtin_propeller(f"naca658-{beta}deg")
    J = [J0_measured * x for x in (0.9, 0.95, 1.0, 1.05, 1.1)]
    J0 = sweep_advance_ratio(m, J, 800.0).zero_thrust_advance_ratio()
    assert J0 == pytest.approx(J0_measured, rel=0.04)


def test_physics_switches_matter_at_35deg():
    """The general-angle form with swirl beats the paper's small-angle form, and swirl helps the
    efficiency, at NACA 658 35 deg (lambda up to 0.6)."""
    pts = [p for p in read_propeller_measurements(reference_file(NACA658_DATA)) if abs(math.degrees(p.beta075) - 35) < 1e-6]
    from coaxrotor.propeller.validation import compare_propeller

    best = compare_propeller(builtin_propeller("naca658-35deg"), pts).summary[0]
    paper = compare_propeller(builtin_propeller("naca658-35deg", PropellerPhysics.fidelity("paper")), pts).summary[0]
    noswirl = compare_propeller(builtin_propeller("naca658-35deg", PropellerPhysics(swirl=False)), pts).summary[0]
    assert best.rms_efficiency < 0.5 * paper.rms_efficiency
    assert best.rms_CT < paper.rms_CT
    assert best.rms_efficiency < noswirl.rms_efficiency


def test_apc_reynolds_trend():
    """Measured CT rises with rpm (Reynolds number) at fixed J; the model's does too."""
    m = builtin_propeller("apc10x7sf")
    lo = sweep_advance_ratio(m, [0.3], 3000.0).CT_prop[0]
    hi = sweep_advance_ratio(m, [0.3], 6000.0).CT_prop[0]
    pts = read_propeller_measurements(reference_file(UIUC_APC10X7SF_AXIAL))
    near = lambda rpm: min((p for p in pts if abs(p.rpm - rpm) < 50), key=lambda p: abs(p.J - 0.3)).CT_prop
    assert hi > lo and near(6006) > near(3008)


def test_lift_scale_is_diagnostic_only():
    """The sensitivity knob is off by default and says so when on."""
    assert PropellerPhysics().lift_scale == 1.0
    assert "DIAGNOSTIC" not in PropellerPhysics().describe()
    assert "DIAGNOSTIC" in PropellerPhysics(lift_scale=0.9).describe()


def test_sensitivity_evidence_naca658_15deg():
    """Evidence of the note: section lift x 0.9 about alpha_0 meets the 15-deg floor and keeps the
    zero-thrust advance ratio, a -0.5 deg pitch does not (docs/propeller.md)."""
    rows = S.sensitivity_study([c for c in S.SENSITIVITY_CASES if c[1] == "naca658" and c[0] in (
        "lift x 0.90 about alpha_0", "pitch -0.5 deg (uniform)")])
    by = {(r["case"], r["data_set"]): r for r in rows}
    assert by[("lift x 0.90 about alpha_0", "beta=15deg")]["floors_met"]
    assert not by[("pitch -0.5 deg (uniform)", "beta=15deg")]["floors_met"]
    m = builtin_propeller("naca658-15deg", PropellerPhysics(lift_scale=0.9))
    J0 = sweep_advance_ratio(m, [0.77, 0.79, 0.81, 0.83, 0.85], 1000.0).zero_thrust_advance_ratio()
    assert J0 == pytest.approx(0.81, rel=0.02)


def test_sensitivity_evidence_apc_uniform_pitch():
    """Evidence of the note: +1 deg of uniform pitch meets the floors of the low-J APC runs (4011,
    5003, 6006 rpm) but leaves every high-J run (3999, 5006, 6014 rpm) above 30% CT."""
    rows = S.sensitivity_study([c for c in S.SENSITIVITY_CASES if c[0] == "pitch +1 deg (uniform)"])
    met = {r["data_set"].split("(")[1].split()[0] for r in rows if r["floors_met"]}
    assert met == {"4011", "5003", "6006"}
    for r in rows:
        if any(k in r["data_set"] for k in ("3999", "5006", "6014")):
            assert r["rms_CT"] > 0.30


def test_naca658_reading_resolution():
    """CT, CP read to 0.001: the efficiency RMS the quantisation alone allows at 25 deg is close to
    the 0.05 floor (docs/propeller.md)."""
    res = S.reading_resolution(read_propeller_measurements(reference_file(NACA658_DATA)))
    assert res["beta=25deg"][2] == pytest.approx(0.044, abs=0.002)
    assert res["beta=15deg"][0] == pytest.approx(0.058, abs=0.002)
