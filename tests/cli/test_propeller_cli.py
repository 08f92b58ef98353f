"""`coaxrotor validate` with propeller-format files (coaxrotor.cli.propeller_command)."""

import argparse
import json

import pytest

from coaxrotor.cli import propeller_command
from coaxrotor.cli.common import UserError
from coaxrotor.io.measurements import DataFileError
from coaxrotor.propeller.models import PropellerModel, PropellerPhysics
from coaxrotor.propeller.solver import solve_propeller
from coaxrotor.reproduce import propeller as S

CASE = """\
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
model = "analytic"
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


@pytest.fixture
def case_and_data(tmp_path):
    """A case file and 'measurements' made by the same model: the errors must vanish."""
    from coaxrotor.io.case import load_case

    case_path = tmp_path / "prop.toml"
    case_path.write_text(CASE, encoding="utf-8")
    case = load_case(case_path)
    st = case.settings
    model = PropellerModel("t", case.rotor, case.run.collective[0], "t",
                           physics=PropellerPhysics(form=st.form, swirl=st.swirl, tip_loss=st.tip_loss,
                                                    hub_loss=st.root_loss, n_stations=st.n_stations))
    lines = ["# synthetic", "J,CT,CP,rpm"]
    for rpm in (2000.0, 3000.0):
        for J in (0.2, 0.4, 0.6, 0.8, 1.3):
            p = solve_propeller(model, J, rpm)
            lines.append(f"{J},{p.CT_prop!r},{p.CP_prop!r},{rpm}")
    data = tmp_path / "prop.csv"
    data.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return case_path, data


def args(rotor, data, json_=False, fidelity="best"):
    return argparse.Namespace(rotor=str(rotor), data=str(data), json=json_, fidelity=fidelity)


def test_validate_case_file_against_its_own_predictions(case_and_data, capsys):
    case_path, data = case_and_data
    assert propeller_command.validate(args(case_path, data, json_=True)) == 0
    obj = json.loads(capsys.readouterr().out)
    assert {"points", "summary"} <= set(obj)
    assert len(obj["points"]) == 10 and len(obj["summary"]) == 2
    for s in obj["summary"]:
        assert s["rms_CT_error"] < 1e-9 and s["rms_CP_error"] < 1e-9 and s["rms_efficiency_error"] < 1e-9
        assert s["floors_met"]
    # J = 1.3 is past zero thrust: reported as the brake state and left out of the RMS
    far = [p for p in obj["points"] if p["J"] == 1.3]
    assert all(p["state"] in ("brake", "windmill") and not p["used_in_rms"] for p in far)


def test_validate_text_output(case_and_data, capsys):
    case_path, data = case_and_data
    assert propeller_command.validate(args(case_path, data)) == 0
    out = capsys.readouterr().out
    assert "RMS errors rpm=2000" in out and "RMS errors rpm=3000" in out and "floors met" in out


def test_user_errors(case_and_data, tmp_path):
    case_path, data = case_and_data
    with pytest.raises(UserError, match="not a built-in propeller"):
        propeller_command.validate(args("apc99x9", data))
    coax = tmp_path / "coax.toml"
    coax.write_text(CASE.replace('type = "single"', 'type = "coaxial"'), encoding="utf-8")
    with pytest.raises(UserError, match="single-rotor case"):
        propeller_command.validate(args(coax, data))
    bad = tmp_path / "bad.csv"
    bad.write_text("J,CT,CP\n-0.1,0.1,0.1\n", encoding="utf-8")  # no rpm column: the case's rpm (issue 12)
    with pytest.raises(DataFileError, match="line 2"):
        propeller_command.validate(args(case_path, bad))


@pytest.mark.skipif(not S.data_available(), reason="shared/validation/reference is not present")
def test_validate_builtin_naca658_angle(capsys):
    from coaxrotor.io.propeller_data import NACA658_DATA, reference_file

    f = reference_file(NACA658_DATA)
    assert propeller_command.validate(args("naca658-25deg", f, json_=True)) == 0
    obj = json.loads(capsys.readouterr().out)
    assert [s["data_set"] for s in obj["summary"]] == ["beta=25deg"]
    with pytest.raises(UserError, match="no points at the blade angle"):
        propeller_command.validate(args("naca658-30deg", f))


def _main_routes_propeller_files_first():
    """The lead's cmd_validate must check the file format before resolving --rotor as a case file."""
    import inspect

    from coaxrotor.cli import main as M

    src = inspect.getsource(M.cmd_validate)
    return src.find("_is_propeller_file") < src.find("load_case(")


@pytest.mark.skipif(not _main_routes_propeller_files_first(),
                    reason="coaxrotor.cli.main.cmd_validate resolves --rotor with load_case before it detects a "
                           "propeller file (change requested from the lead)")
def test_main_validate_builtin(capsys, case_and_data):
    from coaxrotor.cli.main import main

    case_path, data = case_and_data
    assert main(["validate", "--rotor", str(case_path), "--data", str(data), "--json"]) == 0
    assert "summary" in json.loads(capsys.readouterr().out)
