"""Outputs of the CLI as one set (issue 14): a manifest written last, the umask honoured, no
temporary file left by a failure or Ctrl-C, large sweeps without a huge spanwise table."""

import json
import os
import signal
import subprocess
import sys
import time

import pytest

from coaxrotor.cli import main as cli
from coaxrotor.cli.main import main

SINGLE = """
[case]
type = "single"
[blade]
radius = 2.0
n_blades = 3
chord = 0.15
[operating]
tip_speed = 150.0
[solver]
n_stations = 20
[run]
CT = {ct}
"""


def _case(tmp_path, ct="[0.004, 0.005]"):
    p = tmp_path / "c.toml"
    p.write_text(SINGLE.format(ct=ct))
    return p


def _leftovers(folder):
    return [p.name for p in folder.iterdir() if p.name.endswith(".tmp") or ".tmp." in p.name]


def test_run_writes_a_manifest_last_and_honours_the_umask(tmp_path, capsys):
    old = os.umask(0o027)
    try:
        out = tmp_path / "o"
        assert main(["run", str(_case(tmp_path)), "--out", str(out)]) == 0
    finally:
        os.umask(old)
    man = json.loads((out / "run.json").read_text())
    assert man["complete"] and man["command"] == "run"
    assert [f["name"] for f in man["files"]] == ["points.csv", "spanwise.csv", "sweep.nc"]
    for f in man["files"]:
        assert (out / f["name"]).stat().st_size == f["bytes"]
    for name in ("points.csv", "spanwise.csv", "sweep.nc", "run.json"):
        assert (out / name).stat().st_mode & 0o777 == 0o640, name
    assert _leftovers(out) == []
    assert "run.json" in capsys.readouterr().out


def test_a_second_run_replaces_the_whole_set(tmp_path, capsys):
    out = tmp_path / "o"
    assert main(["run", str(_case(tmp_path)), "--out", str(out)]) == 0
    (out / ".points.csv.999999999-0123abcd.tmp").write_text("left by a killed run")
    assert main(["run", str(_case(tmp_path)), "--out", str(out), "--spanwise-limit", "1"]) == 0
    printed = capsys.readouterr().out
    assert "spanwise.csv and the spanwise arrays of sweep.nc not written" in printed
    man = json.loads((out / "run.json").read_text())
    assert [f["name"] for f in man["files"]] == ["points.csv", "sweep.nc"]
    assert not (out / "spanwise.csv").exists()  # the previous run's table does not stay beside the new set
    assert _leftovers(out) == []


@pytest.mark.parametrize("where", ["_run_points", "_write_netcdf"])
def test_ctrl_c_prints_one_line_exits_130_and_leaves_nothing(tmp_path, capsys, monkeypatch, where):
    def interrupt(*a, **k):
        raise KeyboardInterrupt

    monkeypatch.setattr(cli, where, interrupt)
    out = tmp_path / "o"
    assert main(["run", str(_case(tmp_path)), "--out", str(out)]) == 130
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "interrupted" in err[0]
    assert not out.exists()


def test_failure_while_writing_keeps_the_previous_set(tmp_path, capsys, monkeypatch):
    out = tmp_path / "o"
    assert main(["run", str(_case(tmp_path)), "--out", str(out)]) == 0
    before = (out / "run.json").read_text()

    def broken(path, ds):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(cli, "_write_netcdf", broken)
    assert main(["run", str(_case(tmp_path, "[0.006]")), "--out", str(out)]) == 2
    assert len(capsys.readouterr().err.strip().splitlines()) == 1
    assert (out / "run.json").read_text() == before and _leftovers(out) == []


def test_large_sweep_shows_progress_and_skips_the_spanwise_table(tmp_path, capsys):
    cts = "[" + ", ".join(f"{0.002 + 1e-5 * i:.6f}" for i in range(250)) + "]"
    out = tmp_path / "o"
    assert main(["run", str(_case(tmp_path, cts)), "--out", str(out)]) == 0
    cap = capsys.readouterr()
    assert "points" in cap.err  # the progress bar
    assert "--spanwise-limit 250" in cap.out
    assert not (out / "spanwise.csv").exists() and (out / "points.csv").exists()


def test_validate_reports_skipped_rows(tmp_path, capsys):
    case = tmp_path / "case.toml"
    main(["init", str(case)])
    data = tmp_path / "d.csv"
    data.write_text("configuration,tip_speed_ft_s,CT,CP\ncoaxial,500,0.004,0.00030\ncoaxial,500,-0.001,0.0001\n")
    capsys.readouterr()
    assert main(["validate", "--rotor", str(case), "--data", str(data), "--json"]) == 0
    cap = capsys.readouterr()
    assert "skipped 1 of 2 row(s)" in cap.err and "line 3" in cap.err
    assert len(json.loads(cap.out)["points"]) == 1


@pytest.mark.skipif(sys.platform == "win32", reason="POSIX signals")
def test_sigint_in_a_real_process(tmp_path):
    cts = "[" + ", ".join(f"{0.002 + 1e-6 * i:.6f}" for i in range(20000)) + "]"
    case = _case(tmp_path, cts)
    out = tmp_path / "o"
    code = "from coaxrotor.cli.main import entry_point; entry_point()"
    proc = subprocess.Popen([sys.executable, "-c", code, "run", str(case), "--out", str(out)],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    proc.stderr.read(6)  # the progress bar has started: the run is computing
    time.sleep(0.3)
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130
    assert "Traceback" not in err and err.strip().splitlines()[-1].endswith("no output written for the unfinished set")
    assert not out.exists() or _leftovers(out) == []


@pytest.mark.skipif(sys.platform == "win32", reason="POSIX signals")
@pytest.mark.parametrize("signum, status, lines", [(signal.SIGINT, 130, (1,)), (signal.SIGTERM, 143, (0, 1))])
def test_a_signal_to_reproduce_and_its_figure_helper_ends_both_quietly(tmp_path, signum, status, lines):
    # Ctrl-C reaches the whole process group (reproduce and the helper that renders its figures),
    # as does a job scheduler's SIGTERM
    out = tmp_path / "rep"
    code = "from coaxrotor.cli.main import entry_point; entry_point()"
    proc = subprocess.Popen([sys.executable, "-c", code, "reproduce", "--out", str(out)], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, start_new_session=True)
    assert "done" in proc.stderr.readline()  # "Table 1: done": the helper has been forked, figures follow
    proc.stderr.readline()  # a group of figures has been handed to the helper
    os.killpg(proc.pid, signum)
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == status, err
    assert "Traceback" not in err and len([ln for ln in err.splitlines() if "done in" not in ln]) in lines
    assert not out.exists()
    time.sleep(0.5)
    with pytest.raises(ProcessLookupError):  # the helper has gone with its parent
        os.killpg(proc.pid, 0)
