"""A user's own rotor and test data from case files alone (issue 12): `run` outputs per rotor in SI
and coefficients over an rpm sweep, `validate` for test-stand files. Every file here is synthetic:
polars written by the test, 'measurements' made by the model and perturbed by known factors."""

from __future__ import annotations

import csv
import json
import math

import numpy as np
import pytest

from coaxrotor.cli.main import main

RHO = 1.16

COAX = """\
[case]
name = "two-airfoil coaxial pair"
type = "coaxial"

[blade]
radius = 0.2
n_blades = 2
stations = [0.15, 0.5, 0.9]
chord = [0.030, 0.026, 0.016]
twist_deg = [18.0, 10.0, 6.0]
root_cutout = 0.15
extend_to_tip = true

[[blade.sections]]
r = 0.3
file = "inboard.dat"

[[blade.sections]]
r = 0.75
file = "outboard.dat"

[coaxial]
separation = 0.06

[operating]
density = {rho}
viscosity = 1.8e-5
speed_of_sound = 343.0

[solver]
n_stations = 40

[run]
mode = "collective"
collective_deg = [3.0]
collective_lower_deg = [4.0]
{speeds}
"""


def write_polar(path, slope, a0_deg, cd0, k):
    lines = ["# synthetic polar (written by tests/cli/test_own_rotor.py)", "alpha cl cd cm"]
    for a in np.arange(-25.0, 26.0, 1.0):
        x = math.radians(a - a0_deg)
        s = 1 / (1 + (abs(a) / 13.0) ** 8) ** 0.5
        cl = slope * x * s + 0.9 * math.sin(2 * x) * (1 - s)
        lines.append(f"{a:.1f} {cl:.5f} {cd0 + k * math.radians(a) ** 2:.5f} -0.02")
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")


@pytest.fixture
def coax_case(tmp_path):
    write_polar(tmp_path / "inboard.dat", 5.7, -1.5, 0.013, 0.9)
    write_polar(tmp_path / "outboard.dat", 6.1, -2.5, 0.009, 0.7)
    p = tmp_path / "pair.toml"
    p.write_text(COAX.format(rho=RHO, speeds="rotor_speed_rpm = [3000, 4000, 5000]"), encoding="utf-8")
    return p


def read_points(folder):
    rows = [ln for ln in (folder / "points.csv").read_text().splitlines() if not ln.startswith("#")]
    return list(csv.DictReader(rows))


def test_run_rpm_sweep_writes_per_rotor_si_and_coefficients(coax_case, tmp_path, capsys):
    import xarray as xr

    out = tmp_path / "out"
    assert main(["run", str(coax_case), "--out", str(out), "--quiet"]) == 0
    printed = capsys.readouterr().out
    assert "extend_to_tip" in printed and "rotor_speed_rpm" in printed
    rows = read_points(out)
    assert [float(r["rotor_speed_rpm"]) for r in rows] == [3000.0, 4000.0, 5000.0]
    area = math.pi * 0.2**2
    for r in rows:
        vt = float(r["rotor_speed_rpm"]) * 2 * math.pi / 60 * 0.2
        assert float(r["tip_speed_m_s"]) == pytest.approx(vt)
        for rotor in ("upper", "lower"):
            assert float(r[f"thrust_{rotor}_N"]) == pytest.approx(float(r[f"CT_{rotor}"]) * RHO * area * vt**2)
            assert float(r[f"torque_{rotor}_Nm"]) == pytest.approx(float(r[f"CQ_{rotor}"]) * RHO * area * vt**2 * 0.2)
            assert float(r[f"power_{rotor}_W"]) == pytest.approx(float(r[f"CP_{rotor}"]) * RHO * area * vt**3)
        assert float(r["thrust_N"]) == pytest.approx(float(r["thrust_upper_N"]) + float(r["thrust_lower_N"]))
        assert float(r["power_W"]) == pytest.approx(float(r["power_upper_W"]) + float(r["power_lower_W"]))
        assert float(r["torque_Nm"]) == pytest.approx(float(r["torque_upper_Nm"]) + float(r["torque_lower_Nm"]))
    ds = xr.open_dataset(out / "sweep.nc", engine="scipy")
    assert ds["thrust_upper_N"].attrs["units"] == "N" and ds["torque_lower_Nm"].attrs["units"] == "N m"
    assert ds["power_W"].attrs["units"] == "W" and ds["rotor_speed_rpm"].attrs["units"] == "rpm"
    assert ds["CT_upper"].attrs["units"] == "1"
    assert np.allclose(ds["thrust_N"].values, [float(r["thrust_N"]) for r in rows])
    ds.close()
    man = json.loads((out / "run.json").read_text())
    assert man["units"]["power_upper_W"] == "W" and any("extend_to_tip" in n for n in man["notes"])


def _stand_file(case, tmp_path, factors, name="stand.txt", coefficients=False, extra_rows=()):
    """'Measurements' of the fixed-pitch pair: the model's values times known factors."""
    out = tmp_path / "model"
    assert main(["run", str(case), "--out", str(out), "--quiet"]) == 0
    rows = read_points(out)
    cols = (["CT_upper", "CT_lower", "CQ_upper", "CQ_lower"] if coefficients else
            ["thrust_upper_N", "thrust_lower_N", "torque_upper_Nm", "torque_lower_Nm"])
    lines = ["# synthetic fixed-pitch test: model values times known factors", " ".join(["rpm", "stand"] + cols)]
    for k, r in enumerate(rows):
        f = factors[k % len(factors)]
        lines.append(" ".join([f"{float(r['rotor_speed_rpm']):.0f}", "A" if k < 2 else "B"]
                              + [f"{float(r[c]) * f:.8g}" for c in cols]))
    lines += list(extra_rows)
    p = tmp_path / name
    p.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return p, cols


def test_validate_fixed_pitch_coaxial_per_rotor_si(coax_case, tmp_path, capsys):
    data, cols = _stand_file(coax_case, tmp_path, [1.02, 0.97, 1.01],
                             extra_rows=["nan A 1 1 0.1 0.1", "4500 B nan 1.0 0.1 0.1"])
    capsys.readouterr()
    assert main(["validate", "--rotor", str(coax_case), "--data", str(data), "--json"]) == 0
    cap = capsys.readouterr()
    obj = json.loads(cap.out)
    assert obj["mode"] == "fixed-pitch" and obj["quantities"] == cols
    pts = [p for p in obj["points"] if p["rpm"] in (3000.0, 4000.0, 5000.0)]
    assert len(pts) == 3
    for p, f in zip(pts, [1.02, 0.97, 1.01]):
        for c in cols:
            assert p["error"][c] == pytest.approx(1 / f - 1, abs=1e-6)
        assert p["collective_upper_deg"] == pytest.approx(3.0) and p["collective_lower_deg"] == pytest.approx(4.0)
    overall = {s["quantity"]: s for s in obj["summary"] if s["group"] == "overall"}
    e = np.array([1 / f - 1 for f in (1.02, 0.97, 1.01)])
    # the row at 4500 rpm compares three of the four quantities
    assert overall["thrust_upper_N"]["n"] == 3
    assert overall["thrust_upper_N"]["rms_error"] == pytest.approx(float(np.sqrt(np.mean(e**2))), abs=1e-6)
    reasons = {d["line"]: d["reason"] for d in obj["dropped"]}
    assert any("rotor speed" in r for r in reasons.values())
    assert any("thrust_upper_N empty" in r for r in reasons.values())
    assert "not compared" in cap.err


def test_validate_coefficients_group_by_and_text_table(coax_case, tmp_path, capsys):
    data, cols = _stand_file(coax_case, tmp_path, [1.0, 1.05, 1.0], coefficients=True)
    capsys.readouterr()
    assert main(["validate", "--rotor", str(coax_case), "--data", str(data), "--group-by", "stand"]) == 0
    out = capsys.readouterr().out
    assert "RMS CT_upper error A:" in out and "RMS CQ_lower error B:" in out and "RMS CT_lower error overall" in out
    assert main(["validate", "--rotor", str(coax_case), "--data", str(data), "--group-by", "nothing"]) == 2
    assert "--group-by nothing: no such column" in capsys.readouterr().err


SINGLE = """\
[case]
name = "rotor with per-region C81 tables"
type = "single"

[blade]
radius = 0.6
n_blades = 3
stations = [0.12, 1.0]
chord = [0.06, 0.035]
twist_deg = [20.0, 2.0]
root_cutout = 0.12

[[blade.sections]]
r_from = 0.12
r_to = 0.55
file = "root.c81"

[[blade.sections]]
r_from = 0.55
r_to = 1.0
file = "tip.c81"

[operating]
rotor_speed_rpm = 2400
density = 1.2

[solver]
n_stations = 40

[run]
CT = [0.004, 0.006]
"""


@pytest.fixture
def single_case(tmp_path):
    from coaxrotor.airfoils import AnalyticSection, write_c81

    write_c81(tmp_path / "root.c81", AnalyticSection(lift_slope=5.6, d0=0.014, d2=0.9, cl_max=1.2, cl_min=-1.0,
                                                     stall="viterna"), name="SYNTH-ROOT")
    write_c81(tmp_path / "tip.c81", AnalyticSection(lift_slope=6.2, d0=0.009, d2=0.6, cl_max=1.35, cl_min=-1.1,
                                                    stall="viterna"), name="SYNTH-TIP")
    p = tmp_path / "single.toml"
    p.write_text(SINGLE, encoding="utf-8")
    return p


def test_single_rotor_trimmed_data_without_a_coaxial(single_case, tmp_path, capsys):
    out = tmp_path / "o"
    assert main(["run", str(single_case), "--out", str(out), "--quiet"]) == 0
    rows = read_points(out)
    lines = ["thrust_N;power_W;torque_Nm"]  # no rpm column: the case's 2400 rpm
    for r in rows:
        lines.append(f"{float(r['thrust_N']):.8g};{1.04 * float(r['power_W']):.8g};{float(r['torque_Nm']):.8g}")
    lines.append("-1.0;10;1")
    data = tmp_path / "single.csv"
    data.write_text("\n".join(lines) + "\n", encoding="utf-8")
    capsys.readouterr()
    assert main(["validate", "--rotor", str(single_case), "--data", str(data), "--json"]) == 0
    cap = capsys.readouterr()
    obj = json.loads(cap.out)
    assert obj["mode"] == "trimmed" and obj["quantities"] == ["torque_Nm", "power_W"]
    s = {x["quantity"]: x for x in obj["summary"] if x["group"] == "overall"}
    assert s["power_W"]["rms_error"] == pytest.approx(1 - 1 / 1.04, rel=1e-4) and s["power_W"]["bias"] < 0
    assert s["torque_Nm"]["rms_error"] < 1e-4
    assert "thrust <= 0" in cap.err


def test_harrington_format_with_a_case_prints_the_overall_rms(tmp_path, capsys):
    from coaxrotor.io.case import TEMPLATE

    case = tmp_path / "h.toml"
    case.write_text(TEMPLATE.replace("n_stations = 100", "n_stations = 30"), encoding="utf-8")
    data = tmp_path / "h.csv"
    data.write_text("configuration,tip_speed_ft_s,CT,CP\ncoaxial,500,0.004,0.0004\ncoaxial,500,0.003,0.0003\n")
    assert main(["validate", "--rotor", str(case), "--data", str(data)]) == 0
    out = capsys.readouterr().out
    assert "RMS CP error overall" in out
    # the same file through the test-stand path, grouped by configuration
    assert main(["validate", "--rotor", str(case), "--data", str(data), "--mode", "trimmed", "--json"]) == 0
    obj = json.loads(capsys.readouterr().out)
    assert obj["quantities"] == ["CP"] and obj["points"][0]["rpm"] == pytest.approx(500 * 0.3048 / 3.81 * 30 / math.pi)


PROP = """\
[case]
name = "test propeller"
type = "single"
[blade]
radius = 0.5
n_blades = 2
stations = [0.15, 0.5, 1.0]
chord = [0.06, 0.07, 0.03]
twist_deg = [22.0, 6.0, -4.0]
root_cutout = 0.15
[blade.section]
lift_slope = 5.8
zero_lift_angle_deg = -3.0
d0 = 0.01
d2 = 0.5
cl_max = 1.3
cl_min = -0.8
stall = "viterna"
[operating]
rotor_speed_rpm = 3000.0
[solver]
form = "general"
swirl = true
tip_loss = "prandtl-sine"
root_loss = "prandtl-sine"
n_stations = 30
[run]
mode = "collective"
collective_deg = [18.0]
"""


def test_propeller_data_without_rpm_space_separated(tmp_path, capsys):
    from coaxrotor.io.case import load_case
    from coaxrotor.propeller.models import PropellerModel, PropellerPhysics
    from coaxrotor.propeller.solver import solve_propeller

    cp = tmp_path / "prop.toml"
    cp.write_text(PROP, encoding="utf-8")
    case = load_case(cp)
    st = case.settings
    model = PropellerModel("t", case.rotor, case.run.collective[0], "t",
                           physics=PropellerPhysics(form=st.form, swirl=st.swirl, tip_loss=st.tip_loss,
                                                    hub_loss=st.root_loss, n_stations=st.n_stations))
    lines = ["# synthetic, no rpm column, spaces", "J CT CP"]
    for J in (0.2, 0.4, 0.6):
        p = solve_propeller(model, J, 3000.0)
        lines.append(f"{J} {p.CT_prop!r} {p.CP_prop!r}")
    data = tmp_path / "prop.txt"
    data.write_text("\n".join(lines) + "\n", encoding="utf-8")
    assert main(["validate", "--rotor", str(cp), "--data", str(data), "--json"]) == 0
    obj = json.loads(capsys.readouterr().out)
    assert len(obj["points"]) == 3 and all(p["rpm"] == 3000.0 for p in obj["points"])
    assert all(abs(p["CT_error"]) < 1e-9 for p in obj["points"])
    assert main(["validate", "--rotor", str(cp), "--data", str(data), "--rpm", "2000", "--json"]) == 0
    obj = json.loads(capsys.readouterr().out)
    assert all(p["rpm"] == 2000.0 for p in obj["points"])
    bad = tmp_path / "bad.txt"
    bad.write_text("J CT CP\n0.2 0.1\n", encoding="utf-8")
    assert main(["validate", "--rotor", str(cp), "--data", str(bad)]) == 2
    assert "bad.txt" in capsys.readouterr().err


def test_single_rotor_rows_of_a_coaxial_case_run_that_rotor_alone(coax_case, tmp_path, capsys):
    from coaxrotor.bemt import solve_rotor
    from coaxrotor.bemt.solver import prepare_coaxial
    from coaxrotor.io.case import load_case
    from coaxrotor.operating import OperatingPoint

    case = load_case(coax_case)
    prep = prepare_coaxial(case.rotor, case.settings)
    op = OperatingPoint(rotor_speed=4000 * 2 * math.pi / 60, atmosphere=case.operating.atmosphere)
    iso = solve_rotor(prep.lower, op, math.radians(4.0), case.settings)
    data = tmp_path / "lower_alone.csv"
    data.write_text("configuration,rotors_running,rpm,CT_lower,CQ_lower\n"
                    f"single,lower,4000,{iso.CT * 1.1!r},{iso.CQ!r}\n", encoding="utf-8")
    capsys.readouterr()
    assert main(["validate", "--rotor", str(coax_case), "--data", str(data), "--json"]) == 0
    obj = json.loads(capsys.readouterr().out)
    (p,) = obj["points"]
    assert p["group"] == "single (lower)" and p["collective_upper_deg"] == pytest.approx(4.0)
    assert p["error"]["CT_lower"] == pytest.approx(1 / 1.1 - 1, abs=1e-9) and abs(p["error"]["CQ_lower"]) < 1e-9


UNEQUAL = 'rotor_speed_rpm = [3000, 4000, 5000]\nlower_rotor_speed_rpm = [3039, 3960, 5050]'


def test_unequal_rotor_speeds_run_and_validate(tmp_path, capsys):
    """A rig with a motor per rotor: the lower rotor up to 1.3% off the upper's speed. `run` writes
    each rotor's speed and its SI values on its own speed; `validate` solves each row at both rotors'
    speeds (rpm_upper, rpm_lower columns) and finds the known factors; without the lower rotor's
    speed the same data show the speed difference as an error."""
    write_polar(tmp_path / "inboard.dat", 5.7, -1.5, 0.013, 0.9)
    write_polar(tmp_path / "outboard.dat", 6.1, -2.5, 0.009, 0.7)
    case = tmp_path / "pair.toml"
    case.write_text(COAX.format(rho=RHO, speeds=UNEQUAL), encoding="utf-8")
    out = tmp_path / "out"
    assert main(["run", str(case), "--out", str(out), "--quiet"]) == 0
    assert "rotor_speed_lower_rpm" in capsys.readouterr().out
    rows = read_points(out)
    assert [float(r["rotor_speed_lower_rpm"]) for r in rows] == pytest.approx([3039.0, 3960.0, 5050.0])
    area = math.pi * 0.2**2
    for r in rows:
        vu = float(r["rotor_speed_rpm"]) * 2 * math.pi / 60 * 0.2
        vl = float(r["rotor_speed_lower_rpm"]) * 2 * math.pi / 60 * 0.2
        assert float(r["tip_speed_lower_m_s"]) == pytest.approx(vl)
        for rotor, v in (("upper", vu), ("lower", vl)):  # each rotor's coefficients on its own tip speed
            assert float(r[f"thrust_{rotor}_N"]) == pytest.approx(float(r[f"CT_{rotor}"]) * RHO * area * v**2)
            assert float(r[f"power_{rotor}_W"]) == pytest.approx(float(r[f"CP_{rotor}"]) * RHO * area * v**3)
        # the system's on the upper rotor's
        assert float(r["thrust_N"]) == pytest.approx(float(r["CT"]) * RHO * area * vu**2)
        assert float(r["power_W"]) == pytest.approx(float(r["CP"]) * RHO * area * vu**3)
        assert float(r["CQ_upper_minus_lower"]) * RHO * area * vu**2 * 0.2 == pytest.approx(
            float(r["torque_upper_Nm"]) - float(r["torque_lower_Nm"]), rel=1e-9, abs=1e-12)
    # 'measurements': the model's per-rotor values times known factors, with both rotors' speeds
    factors = [1.02, 0.97, 1.01]
    cols = ["thrust_upper_N", "thrust_lower_N", "torque_upper_Nm", "torque_lower_Nm"]
    lines = ["# synthetic fixed-pitch test, a motor per rotor", " ".join(["rpm_upper", "rpm_lower"] + cols)]
    for r, f in zip(rows, factors):
        lines.append(" ".join([r["rotor_speed_rpm"], r["rotor_speed_lower_rpm"]]
                              + [f"{float(r[c]) * f:.10g}" for c in cols]))
    data = tmp_path / "stand.txt"
    data.write_text("\n".join(lines) + "\n", encoding="utf-8")
    capsys.readouterr()
    assert main(["validate", "--rotor", str(case), "--data", str(data), "--json"]) == 0
    obj = json.loads(capsys.readouterr().out)
    assert [p["rpm_lower"] for p in obj["points"]] == pytest.approx([3039.0, 3960.0, 5050.0])
    for p, f in zip(obj["points"], factors):
        for c in cols:
            assert p["error"][c] == pytest.approx(1 / f - 1, abs=1e-7)
    assert main(["validate", "--rotor", str(case), "--data", str(data)]) == 0
    text = capsys.readouterr().out
    assert "rpm l" in text and "3039.0" in text
    # the same data with the lower rotor at the upper's speed (1.3% slower at 3000 rpm): its thrust
    # falls by more than the dynamic pressure's (3000/3039)^2, the upper slipstream meeting the
    # slower blades at a larger inflow angle
    same = tmp_path / "same.txt"
    same.write_text("\n".join([lines[0], " ".join(["rpm"] + cols)] + [" ".join([ln.split()[0]] + ln.split()[2:])
                                                                      for ln in lines[2:]]) + "\n", encoding="utf-8")
    plain = tmp_path / "plain.toml"
    plain.write_text(COAX.format(rho=RHO, speeds="rotor_speed_rpm = [3000, 4000, 5000]"), encoding="utf-8")
    assert main(["validate", "--rotor", str(plain), "--data", str(same), "--json"]) == 0
    obj2 = json.loads(capsys.readouterr().out)
    p0 = obj2["points"][0]
    assert p0["error"]["thrust_upper_N"] == pytest.approx(1 / 1.02 - 1, abs=1e-7)  # the upper rotor is unchanged
    shift = (1 + p0["error"]["thrust_lower_N"]) * 1.02  # model(equal speeds) / model(lower at 3039 rpm)
    assert 0.9 < shift < (3000 / 3039) ** 2


@pytest.mark.parametrize("speeds, expected", [
    ("lower_rotor_speed_rpm = [3000]", "go with a speed sweep of the upper rotor"),
    ("rotor_speed_rpm = [3000, 4000]\nlower_rotor_speed_rpm = [3000]", "2 values, one per run.rotor_speed_rpm"),
    ("rotor_speed_rpm = [3000, 4000]\nlower_rotor_speed_rpm = [3000, 40000]",
     "run.lower_rotor_speed_rpm[1] = 40000: the lower rotor's speed"),
    ("rotor_speed_rpm = [3000]\nlower_rotor_speed_rpm = [100]", "[0.2, 5]"),
])
def test_lower_rotor_speed_errors_name_the_key(tmp_path, capsys, speeds, expected):
    write_polar(tmp_path / "inboard.dat", 5.7, -1.5, 0.013, 0.9)
    write_polar(tmp_path / "outboard.dat", 6.1, -2.5, 0.009, 0.7)
    case = tmp_path / "pair.toml"
    case.write_text(COAX.format(rho=RHO, speeds=speeds), encoding="utf-8")
    assert main(["run", str(case), "--out", str(tmp_path / "o"), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert expected in err and len(err.strip().splitlines()) == 1
    assert not (tmp_path / "o").exists()


def test_rotor_speeds_in_the_rotor_tables(tmp_path):
    from coaxrotor.io.case import CaseError, load_case

    write_polar(tmp_path / "inboard.dat", 5.7, -1.5, 0.013, 0.9)
    write_polar(tmp_path / "outboard.dat", 6.1, -2.5, 0.009, 0.7)
    text = COAX.format(rho=RHO, speeds="").replace("[coaxial]", "[upper]\nrotor_speed_rpm = 4000\n[lower]\n"
                                                                 "rotor_speed_rpm = 4050\n[coaxial]")
    case = tmp_path / "pair.toml"
    case.write_text(text, encoding="utf-8")
    c = load_case(case)
    assert c.operating.rotor_speed == pytest.approx(4000 * math.pi / 30)
    assert c.operating.lower_speed_ratio == pytest.approx(4050 / 4000)
    case.write_text(text.replace("[operating]", "[operating]\nrotor_speed_rpm = 4000"), encoding="utf-8")
    with pytest.raises(CaseError, match="upper.rotor_speed_rpm and operating.rotor_speed_rpm"):
        load_case(case)
    case.write_text(text.replace("rotor_speed_rpm = 4050", "rotor_speed_rpm = 40000"), encoding="utf-8")
    with pytest.raises(CaseError, match=r"lower.rotor_speed_rpm = 40000: the lower rotor's speed"):
        load_case(case)
    case.write_text(text.replace("rotor_speed_rpm = 4050", "rpm = 4050"), encoding="utf-8")
    with pytest.raises(CaseError, match="lower.rpm = 4050: expected one of tip_speed"):
        load_case(case)


def test_climb_sweep_inside_the_speed_sweep(tmp_path, capsys):
    """`[run] climb_speed = [...]` (m/s) or `climb_ratio = [...]`: every collective at every climb,
    inside the speed loop; each row is the fixed-collective solve at its speed and climb."""
    from coaxrotor.bemt import solve_coaxial
    from coaxrotor.io.case import load_case

    write_polar(tmp_path / "inboard.dat", 5.7, -1.5, 0.013, 0.9)
    write_polar(tmp_path / "outboard.dat", 6.1, -2.5, 0.009, 0.7)
    case = tmp_path / "pair.toml"
    case.write_text(COAX.format(rho=RHO, speeds="rotor_speed_rpm = [3000, 4000]\nclimb_speed = [0.0, 2.0, 4.0]"),
                    encoding="utf-8")
    out = tmp_path / "out"
    assert main(["run", str(case), "--out", str(out), "--quiet"]) == 0
    assert "climb_ratio" in capsys.readouterr().out
    rows = read_points(out)
    assert [(float(r["rotor_speed_rpm"]), float(r["climb_speed_m_s"])) for r in rows] == pytest.approx(
        [(3000, 0), (3000, 2), (3000, 4), (4000, 0), (4000, 2), (4000, 4)])
    c = load_case(case)
    op = c.operating_points()[4]
    ref = solve_coaxial(c.rotor, op, math.radians(3.0), math.radians(4.0), c.settings)
    assert float(rows[4]["CT"]) == pytest.approx(ref.CT, rel=1e-12)
    assert float(rows[4]["climb_ratio"]) == pytest.approx(2.0 / (4000 * math.pi / 30 * 0.2), rel=1e-12)
    assert float(rows[2]["thrust_N"]) < float(rows[1]["thrust_N"]) < float(rows[0]["thrust_N"])  # climb unloads
    # a climb ratio sweep scales with each speed; the limits name the key
    case.write_text(COAX.format(rho=RHO, speeds="rotor_speed_rpm = [3000, 4000]\nclimb_ratio = [0.05]"),
                    encoding="utf-8")
    ops = load_case(case).operating_points()
    assert [o.climb_ratio(0.2) for o in ops] == pytest.approx([0.05, 0.05])
    case.write_text(COAX.format(rho=RHO, speeds="climb_ratio = [0.1, 5.0]"), encoding="utf-8")
    assert main(["run", str(case), "--out", str(tmp_path / "o2"), "--quiet"]) == 2
    assert "run.climb_ratio[1]" in capsys.readouterr().err
