"""`coaxrotor design`: example case, outputs usable by `coaxrotor run`, one-line errors."""

import csv

import pytest

from coaxrotor.io.design_case import TEMPLATE
from coaxrotor.cli.main import main


def small_case(tmp_path, **replace):
    text = TEMPLATE.replace("n_stations = 100", "n_stations = 40").replace("max_iterations = 300",
                                                                            "max_iterations = 80")
    text = text.replace("n_twist = 8", "n_twist = 5").replace("n_chord = 6", "n_chord = 4")
    for a, b in replace.items():
        text = text.replace(a, b)
    p = tmp_path / "case.toml"
    p.write_text(text)
    return p


def test_init_writes_template_and_refuses_to_overwrite(tmp_path, capsys):
    p = tmp_path / "d.toml"
    assert main(["design", "--init", str(p)]) == 0
    assert p.read_text() == TEMPLATE
    assert main(["design", "--init", str(p)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "exists" in err[0]


def test_design_writes_a_runnable_case(tmp_path, capsys):
    case = small_case(tmp_path)
    out = tmp_path / "out"
    assert main(["design", str(case), "--out", str(out), "--no-progress"]) == 0
    text = capsys.readouterr().out
    assert "hover" in text and "cruise" in text and "objective" in text
    for f in ("designed.toml", "designed_hover.toml", "designed_cruise.toml", "blade.csv", "comparison.csv",
              "design_geometry.png", "design_history.png"):
        assert (out / f).is_file(), f
    assert main(["run", str(out / "designed_cruise.toml"), "--out", str(tmp_path / "run")]) == 0
    with open(tmp_path / "run" / "points.csv") as fh:
        rows = list(csv.DictReader(ln for ln in fh if not ln.startswith("#")))
    assert rows[0]["converged"] == "True"
    assert float(rows[0]["CT"]) == pytest.approx(0.008, rel=1e-8)
    with open(out / "comparison.csv") as fh:
        comp = list(csv.DictReader(ln for ln in fh if not ln.startswith("#")))
    opt = [r for r in comp if r["design"] == "optimum" and r["condition"] == "cruise"][0]
    assert float(rows[0]["eta_propulsive"]) == pytest.approx(float(opt["eta"]), rel=1e-6)


def test_malformed_case_is_a_one_line_error(tmp_path, capsys):
    case = small_case(tmp_path, **{"cl_margin = 0.1": "cl_margin = 0.1\nbogus = 3"})
    assert main(["design", str(case), "--no-progress"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "bogus" in err[0]
    case = small_case(tmp_path, **{'metric = "eta"': 'metric = "speed"'})
    assert main(["design", str(case), "--no-progress"]) == 2
    assert "metric" in capsys.readouterr().err


def test_infeasible_request_ends_with_a_message_and_the_best_point(tmp_path, capsys):
    case = small_case(tmp_path, **{"CT = 0.016": "CT = 0.06", "max_iterations = 80": "max_iterations = 15"})
    out = tmp_path / "o"
    assert main(["design", str(case), "--out", str(out), "--no-progress"]) == 1
    err = [ln for ln in capsys.readouterr().err.strip().splitlines() if ln.strip()]
    assert len(err) == 1 and "infeasible" in err[0]
    assert (out / "designed.toml").is_file()
