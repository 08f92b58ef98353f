"""`coaxrotor presets` and the --preset option of `run` and `validate`."""

import json

import pytest

from coaxrotor.bemt.presets import PRESETS
from coaxrotor.cli.main import main

CASE = """
[case]
type = "single"
[blade]
radius = 2.0
n_blades = 3
chord = 0.15
twist_deg = [0.0, -10.0]
stations = [0.0, 1.0]
[operating]
tip_speed = 120.0
climb_speed = 10.0
[solver]
preset = "paper"
n_stations = 20
[run]
mode = "collective"
collective_deg = [12.0]
"""


def _ct(out_dir):
    lines = [ln for ln in (out_dir / "points.csv").read_text().splitlines() if not ln.startswith("#")]
    header, row = lines[0].split(","), lines[1].split(",")
    return float(row[header.index("CT")])


def test_presets_lists_the_registry(capsys):
    assert main(["presets"]) == 0
    out = capsys.readouterr().out
    for name, p in PRESETS.items():
        assert name in out and p.description in out


def test_run_preset_replaces_the_case_files_and_keeps_its_overrides(tmp_path, capsys):
    case = tmp_path / "c.toml"
    case.write_text(CASE)
    assert main(["run", str(case), "--out", str(tmp_path / "paper")]) == 0
    assert main(["run", str(case), "--out", str(tmp_path / "prop"), "--preset", "propeller"]) == 0
    span = [ln for ln in (tmp_path / "prop" / "spanwise.csv").read_text().splitlines() if not ln.startswith("#")]
    assert len(span) == 1 + 20  # the case file's n_stations still applies
    assert _ct(tmp_path / "prop") != _ct(tmp_path / "paper")
    capsys.readouterr()
    with pytest.raises(SystemExit) as e:
        main(["run", str(case), "--preset", "fastest"])
    assert e.value.code == 2
    assert "fastest" in capsys.readouterr().err


def test_validate_preset_with_a_case(tmp_path, capsys):
    case = tmp_path / "case.toml"
    main(["init", str(case)])
    data = tmp_path / "mine.csv"
    data.write_text("configuration,tip_speed_ft_s,CT,CP\ncoaxial,500,0.004,0.00030\n")
    capsys.readouterr()
    errors = {}
    for preset in ("paper", "best-physics"):
        assert main(["validate", "--rotor", str(case), "--data", str(data), "--json", "--preset", preset]) == 0
        errors[preset] = json.loads(capsys.readouterr().out)["points"][0]["error"]
    assert errors["paper"] != errors["best-physics"]
