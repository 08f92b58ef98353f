"""`coaxrotor validate --model fvm`: the free wake checked against measured data exactly as the BEMT
(issue 11, item 7), on Harrington's rotor 1 (NACA TN 2318) points, with the coarse quick settings
so that the test takes seconds. The tolerance is the quick preset's: it is not converged (the
converged defaults' errors are the validation tests' and docs/fvm.md's)."""

from __future__ import annotations

import json
import math

import pytest

from coaxrotor.cases.harrington import load_measurements
from coaxrotor.cli.main import main

QUICK_CP_TOLERANCE = 0.08  # |CP_fvm / CP_measured - 1| with FVMSettings.quick() on rotor 1


def _measured(config, running, ct):
    """The measured point of ``config``/``running`` at 500 ft/s nearest to ``ct``."""
    pts = [m for m in load_measurements(1)
           if m.configuration == config and m.rotors_running == running and m.tip_speed_ft_s == 500.0]
    return min(pts, key=lambda m: abs(m.CT - ct))


def test_validate_fvm_against_harrington_rotor_1(tmp_path, capsys):
    coax = _measured("coaxial", "upper+lower", 0.004)
    lower = _measured("single", "lower only", 0.002)
    data = tmp_path / "h1.csv"
    data.write_text("# Harrington (NACA TN 2318) rotor 1, measured\nconfiguration,rotors_running,tip_speed_ft_s,CT,CP\n"
                    f"coaxial,upper+lower,500,{coax.CT},{coax.CP}\nsingle,lower only,500,{lower.CT},{lower.CP}\n")
    assert main(["validate", "--rotor", "harrington-1", "--data", str(data), "--model", "fvm", "--fvm-quick",
                 "--json"]) == 0
    captured = capsys.readouterr()
    obj = json.loads(captured.out)
    assert "free wake, coaxial (upper+lower) at 500 ft/s: 1 point(s)" in captured.err
    assert [p["configuration"] for p in obj["points"]] == ["coaxial", "single"]
    for p in obj["points"]:
        with capsys.disabled():
            print(f"FVM (quick) {p['configuration']} at CT {p['CT']:.5f}: CP error {100 * p['error']:+.1f}% "
                  f"(tolerance {100 * QUICK_CP_TOLERANCE:.0f}%)")
        assert p["converged"], p["message"]
        assert math.isfinite(p["error"]) and abs(p["error"]) < QUICK_CP_TOLERANCE
    # the BEMT comparison of the same file is a different model: its errors differ
    assert main(["validate", "--rotor", "harrington-1", "--data", str(data), "--json"]) == 0
    bemt = json.loads(capsys.readouterr().out)
    assert all(a["CP_model"] != b["CP_model"] for a, b in zip(obj["points"], bemt["points"]))


@pytest.mark.parametrize("extra, expected", [
    (["--fvm-quick"], "--fvm-quick: only with --model fvm"),
    (["--model", "fvm", "--mode", "trimmed"], "--model fvm:"),
])
def test_validate_fvm_refusals_are_one_line(tmp_path, capsys, extra, expected):
    data = tmp_path / "d.csv"
    data.write_text("configuration,tip_speed_ft_s,CT,CP\ncoaxial,500,0.004,0.00030\n")
    assert main(["validate", "--rotor", "harrington-1", "--data", str(data), *extra]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and expected in err[0], err
