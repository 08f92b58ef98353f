"""Propeller physics switches, section tables from the shipped NeuralFoil polars, reference readers."""

import math

import numpy as np
import pytest

from coaxrotor import InputError
from coaxrotor.cases.propellers import builtin_propeller
from coaxrotor.io.measurements import DataFileError
from coaxrotor.io import propeller_data as ref
from coaxrotor.propeller.models import PropellerPhysics
from coaxrotor.propeller.polars import AIRFOILS, cache_path
from coaxrotor.propeller.sections import (
    CLARK_Y_FACE_SLOPE,
    CLARK_Y_REFERENCE_THICKNESS,
    clark_y_flat_face_angle,
    compressible_polar,
    polars,
    section_model,
    zero_lift_angle_deg,
)
from coaxrotor.propeller.solver import flow_state


def test_physics_switches_map_to_core_settings():
    s = PropellerPhysics().bemt_settings()
    assert (s.form, s.swirl, s.tip_loss, s.root_loss) == ("general", True, "prandtl-sine", "prandtl-sine")
    p = PropellerPhysics.fidelity("paper").bemt_settings()
    assert (p.form, p.swirl, p.tip_loss, p.root_loss) == ("small-angle", False, "prandtl", "none")
    for bad in ({"reynolds": "high"}, {"mach": "yes"}, {"transition": "half"}, {"form": "small-angle"},
                {"tip_loss": "goldstein"}, {"reynolds": -3.0}):
        with pytest.raises(InputError):
            PropellerPhysics(**bad)
    with pytest.raises(InputError):
        PropellerPhysics.fidelity("exact")


def test_flow_state_from_signs():
    assert flow_state(0.01, 0.002) == "propeller"
    assert flow_state(-0.01, 0.002) == "brake"
    assert flow_state(-0.01, -0.002) == "windmill"
    assert flow_state(0.01, -0.002) == "unknown"


def test_polar_caches_are_shipped_with_provenance():
    for name in AIRFOILS:
        p = cache_path(name)
        head = p.read_text(encoding="utf-8").splitlines()[:6]
        assert any("NeuralFoil" in h for h in head) and any("n_crit" in h for h in head)
        pol = polars(name, "tripped")
        assert pol and all(v["cl"].shape == (v["reynolds"].size, v["alpha_deg"].size) for v in pol.values())
    assert f"{CLARK_Y_FACE_SLOPE:.5f}" in cache_path("clarky").read_text(encoding="utf-8")[:2000]


def test_clark_y_flat_face_angle():
    assert math.degrees(clark_y_flat_face_angle(CLARK_Y_REFERENCE_THICKNESS)) == pytest.approx(2.103, abs=2e-3)
    assert clark_y_flat_face_angle(0.09) == pytest.approx(math.atan(CLARK_Y_FACE_SLOPE * 0.09 / 0.11707))
    np.testing.assert_allclose(clark_y_flat_face_angle(np.array([0.0, 0.2])), [0.0, math.atan(CLARK_Y_FACE_SLOPE * 0.2 / 0.11707)])


def test_compressibility_keeps_the_zero_lift_angle_of_a_cambered_section():
    """Prandtl-Glauert about alpha_0: the zero-lift angle is unchanged with Mach number and the
    lift slope there grows as 1/beta."""
    pol = polars("clarky")[0.1]
    a = pol["alpha_deg"]
    ir = 2
    cl0, _, _ = compressible_polar(a, pol["cl"][ir], pol["cd"][ir], pol["cm"][ir], pol["confidence"][ir], 0.1, 0.0, 0.5)
    cl5, _, _ = compressible_polar(a, pol["cl"][ir], pol["cd"][ir], pol["cm"][ir], pol["confidence"][ir], 0.1, 0.5, 0.5)
    k0 = np.isfinite(cl0)
    k5 = np.isfinite(cl5)
    z0 = zero_lift_angle_deg(a[k0], cl0[k0])
    z5 = zero_lift_angle_deg(a[k5], cl5[k5])
    assert z0 < -1.0
    assert z5 == pytest.approx(z0, abs=0.02)
    j = np.argmin(np.abs(a - (z0 + 2.0)))
    slope0 = cl0[j] / (a[j] - z0)
    slope5 = cl5[j] / (a[j] - z0)
    assert slope5 / slope0 == pytest.approx(1 / math.sqrt(1 - 0.25), rel=0.03)


def test_section_switches():
    local = section_model("e63")
    fixed = section_model("e63", reynolds=1e5, mach="incompressible")
    a = np.radians([0.0, 4.0])
    # the fixed-Reynolds section does not change with Re; the local one does
    np.testing.assert_allclose(fixed.evaluate(a, 3e4, 0.0).cd, fixed.evaluate(a, 3e5, 0.0).cd)
    assert not np.allclose(local.evaluate(a, 3e4, 0.0).cd, local.evaluate(a, 3e5, 0.0).cd)
    fam = section_model("clarky")
    assert fam.thickness_range == (0.06, 0.30)
    with pytest.raises(InputError):
        section_model("clarky", reynolds="low")


def test_read_propeller_measurements(tmp_path):
    f = tmp_path / "m.csv"
    f.write_text("# a comment\nJ,CT,CP,rpm,eta\n0.2,0.1,0.05,3000,0.4\n0.4,0.08,0.05,3000,\n", encoding="utf-8")
    pts = ref.read_propeller_measurements(f)
    assert len(pts) == 2 and pts[0].group == "rpm=3000"
    assert pts[1].measured_efficiency == pytest.approx(0.4 * 0.08 / 0.05)
    g = tmp_path / "g.csv"
    g.write_text("beta075_deg,J,CT,CP,eta,rpm\n25,0.5,0.1,0.1,0.5,800\n", encoding="utf-8")
    p = ref.read_propeller_measurements(g)[0]
    assert p.group == "beta=25deg" and p.beta075 == pytest.approx(math.radians(25))
    u = tmp_path / "u.csv"
    u.write_text("uiuc_file,rpm_nominal,J,CT,CP,eta\nx.txt,5003,0.3,0.1,0.06,0.5\n", encoding="utf-8")
    assert ref.read_propeller_measurements(u)[0].group == "x.txt (5003 rpm)"
    for text, match in (("J,CT,CP\n0.1,0.1,0.1\n", "columns"), ("J,CT,CP,rpm\n0.1,x,0.1,3000\n", "not a number"),
                        ("J,CT,CP,rpm\n0.1,0.1,0.1,-5\n", "positive"), ("J,CT,CP,rpm\n", "no data"),
                        ("J,CT,CP,rpm\n0.1,0.1\n", "values")):
        bad = tmp_path / "bad.csv"
        bad.write_text(text, encoding="utf-8")
        with pytest.raises(DataFileError, match=match):
            ref.read_propeller_measurements(bad)
    with pytest.raises(DataFileError, match="not found"):
        ref.read_propeller_measurements(tmp_path / "none.csv")


def test_reference_dir_environment(tmp_path, monkeypatch):
    monkeypatch.setenv(ref.ENV_VAR, str(tmp_path))
    assert ref.reference_dir() == tmp_path
    assert ref.reference_file("nothing.csv", required=False) is None
    with pytest.raises(FileNotFoundError):
        ref.reference_file("nothing.csv")


def test_builtin_names():
    with pytest.raises(InputError):
        builtin_propeller("apc11x8")


def test_lift_scale_scales_about_the_zero_lift_angle():
    """The diagnostic lift scale multiplies cl (alpha_0 unchanged); out-of-range values are refused."""
    base = section_model("e63", reynolds=1e5, mach="incompressible")
    half = section_model("e63", reynolds=1e5, mach="incompressible", lift_scale=0.8)
    for a in (-2.0, 0.0, 4.0):
        cl0 = base.evaluate(math.radians(a), reynolds=1e5, mach=0.0).cl
        cl1 = half.evaluate(math.radians(a), reynolds=1e5, mach=0.0).cl
        assert float(cl1) == pytest.approx(0.8 * float(cl0), rel=1e-6, abs=1e-9)
    with pytest.raises(InputError):
        section_model("e63", lift_scale=2.0)
    with pytest.raises(InputError):
        PropellerPhysics(lift_scale=0.1)


def test_measured_propeller_data_are_packaged_with_their_sources(tmp_path, monkeypatch):
    """An installed wheel has the measured data (UIUC, NACA Report 658) without the shared folder;
    model predictions of others are not packaged."""
    from coaxrotor.io import propeller_data as ref

    monkeypatch.setenv(ref.ENV_VAR, str(tmp_path / "absent"))
    for name in sorted(ref.PACKAGED):
        p = ref.packaged_file(name)
        assert p is not None and p.is_file() and "data/propellers" in p.as_posix(), name
        assert p.read_text(encoding="utf-8").startswith("# source:"), name
        assert ref.reference_file(name) == p
    assert ref.packaged_file(ref.NACA747_CURVES) is None and ref.packaged_file(ref.APC10X7E_DATA) is None
    pts = ref.read_propeller_measurements(ref.reference_file(ref.NACA658_DATA))
    assert len(pts) > 20
