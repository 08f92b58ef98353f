"""The bad-input corpus (issue 14): case files, data files, command lines and API calls that are
wrong. Each must end with exit status 2 and exactly one line on stderr (CLI) or an InputError
(API): no traceback, nothing left in the output folder, rejected before any heavy computation
(the CLI is called in-process; the whole file runs in a few seconds)."""

from __future__ import annotations

import copy
import math
import random

import numpy as np
import pytest
import tomli_w

from coaxrotor import Atmosphere, Blade, CoaxialRotor, InputError, OperatingPoint, Rotor
from coaxrotor.io.design_case import TEMPLATE as DESIGN_TEMPLATE
from coaxrotor.cli.main import main

DELETE = object()

BASE = {
    "case": {"name": "corpus", "type": "coaxial"},
    "blade": {"radius": 3.81, "n_blades": 2, "chord": 0.2, "root_cutout": 0.1,
              "section": {"model": "analytic", "lift_slope": 5.73, "d0": 0.011}},
    "coaxial": {"separation": 0.71, "wake_contraction": 0.82},
    "operating": {"tip_speed_ft_s": 500.0},
    "solver": {"n_stations": 20},
    "run": {"CT": [0.004]},
}


def mutate(*changes):
    doc = copy.deepcopy(BASE)
    for keys, value in changes:
        t = doc
        for k in keys[:-1]:
            t = t.setdefault(k, {})
        if value is DELETE:
            t.pop(keys[-1], None)
        else:
            t[keys[-1]] = value
    return doc


NAN, INF = float("nan"), float("inf")
B, S, O, R, C, V = ("blade",), ("blade", "section"), ("operating",), ("run",), ("coaxial",), ("solver",)

# (id, document or raw bytes, text the message must contain)
RUN_CASES = []


def add(ident, changes, needle=""):
    RUN_CASES.append((ident, mutate(*changes), needle))


for v in (1e300, -1.0, 0.0, 1e-5, 5000.0, "3", True, [3.0], NAN, INF):
    add(f"radius={v!r}", [(B + ("radius",), v)], "blade.radius")
for v in (2.5, 0, -2, 1e6, "2", True, 1000, NAN):
    add(f"n_blades={v!r}", [(B + ("n_blades",), v)], "blade.n_blades")
for v in (1e300, -0.1, 0.0, 5.0, "0.2", [0.1, 0.2], [], [0.1, "a"], True, NAN):
    add(f"chord={v!r}", [(B + ("chord",), v)], "blade.chord")
for v in (1e300, 200.0, "x", [1.0, 2.0], -INF):
    add(f"twist_deg={v!r}", [(B + ("twist_deg",), v)], "blade.twist_deg")
for v in (1.0, -0.1, 2, "0.1", True):
    add(f"root_cutout={v!r}", [(B + ("root_cutout",), v)], "blade.root_cutout")
for st in ([0.5, 0.2], [0.0, 2.0], "a", [0.0], [0.0, "b"]):
    add(f"stations={st!r}", [(B + ("stations",), st), (B + ("chord",), [0.3, 0.1])], "blade.")
add("unknown blade key", [(B + ("spin",), 3)], "blade.spin")
add("radius and radius_ft", [(B + ("radius_ft",), 12.5)], "radius_ft")
add("radius_ft=1e300", [(B + ("radius",), DELETE), (B + ("radius_ft",), 1e300)], "blade.radius_ft")
add("chord_in=1e300", [(B + ("chord",), DELETE), (B + ("chord_in",), 1e300)], "blade.chord_in")
add("missing radius", [(B + ("radius",), DELETE)], "blade.radius")
add("missing n_blades", [(B + ("n_blades",), DELETE)], "blade.n_blades")
add("missing chord", [(B + ("chord",), DELETE)], "blade.chord")
add("blade not a table", [(B, 3)], "blade")
# keys inherited from [blade] by [upper]/[lower] are reported as blade.*, overrides as upper.*
add("inherited chord", [(B + ("chord",), 1e300), (("upper", "rotation"), "clockwise")], "blade.chord")
add("upper chord override", [(("upper", "chord"), -1.0)], "upper.chord")
add("lower radius override", [(("lower", "radius"), 1e300)], "lower.radius")
add("lower radius differs", [(("lower", "radius"), 3.0)], "lower.radius")
add("rotation bogus", [(("upper", "rotation"), "up")], "upper.rotation")
add("rotation number", [(("lower", "rotation"), 3)], "lower.rotation")
add("same rotation", [(("upper", "rotation"), "clockwise"), (("lower", "rotation"), "clockwise")], "rotation")
add("upper not a table", [(("upper",), 3)], "upper")
add("upper unknown key", [(("upper", "colour"), "red")], "upper.colour")
# sections
for k, v in (("model", "xfoil-live"), ("model", 3), ("lift_slope", "a"), ("lift_slope", NAN), ("cl_max", "x"),
             ("stall", 3), ("stall", "bogus"), ("bogus", 1.0), ("zero_lift_angle_deg", 1e300),
             ("compressibility", "maybe"), ("drag_rise", 7), ("d2", INF)):
    add(f"section {k}={v!r}", [(S + (k,), v)], "blade.section")
add("section not a table", [(S, 3)], "blade.section")
add("naca4 without thickness", [(S, {"model": "naca4"})], "blade.section.thickness")
add("naca4 thickness 5", [(S, {"model": "naca4", "thickness": 5.0})], "blade.section.thickness")
add("naca4 transition", [(S, {"model": "naca4", "thickness": 0.12, "transition": "x"})], "transition")
add("naca4 stations", [(S, {"model": "naca4", "thickness": [0.12, 0.2]})], "blade.section.stations")
add("naca0012 extra key", [(S, {"model": "naca0012", "lift_slope": 6.0})], "blade.section.lift_slope")
add("naca0012 drag_scale", [(S, {"model": "naca0012", "drag_scale": -1.0})], "drag_scale")
add("table missing file key", [(S, {"model": "table"})], "blade.section.file")
add("table file missing", [(S, {"model": "table", "file": "nope.c81"})], "blade.section")
add("table file number", [(S, {"model": "table", "file": 3})], "blade.section.file")
add("upper section override", [(("upper", "section"), {"lift_slope": "x"})], "upper.section.lift_slope")
add("inherited section key", [(S + ("cl_max",), "x"), (("upper", "section"), {"d0": 0.01})], "blade.section.cl_max")
# coaxial
for k, v in (("separation", -1.0), ("separation", 1e300), ("separation", "a"), ("wake_contraction", 0.0),
             ("wake_contraction", 1.5), ("wake_contraction", -1.0), ("wake_contraction", "x"),
             ("index_angle_deg", 1000.0), ("index_angle_deg", NAN), ("spacing", 1.0)):
    add(f"coaxial {k}={v!r}", [(C + (k,), v)], "coaxial.")
add("coaxial not a table", [(C, 3)], "coaxial")
add("separation and separation_ft", [(C + ("separation_ft",), 2.0)], "separation_ft")
# operating
for k, v in (("tip_speed_ft_s", 1e300), ("tip_speed_ft_s", 0.0), ("tip_speed_ft_s", -5.0), ("tip_speed_ft_s", "x"),
             ("tip_speed_ft_s", NAN), ("tip_speed_ft_s", INF), ("tip_speed_ft_s", 3000.0)):
    add(f"operating {k}={v!r}", [(O + (k,), v)], f"operating.{k}")
for k, v in (("tip_speed", 1e300), ("rotor_speed_rpm", 1e300), ("rotor_speed_rpm", 1e7), ("rotor_speed", 1e300),
             ("rotor_speed", -1.0)):
    add(f"operating {k}={v!r}", [(O + ("tip_speed_ft_s",), DELETE), (O + (k,), v)], f"operating.{k}")
add("no rotor speed", [(O + ("tip_speed_ft_s",), DELETE)], "tip_speed")
add("two rotor speeds", [(O + ("tip_speed",), 150.0)], "tip_speed")
for v in (1e300, -1000.0, 1000.0, "x", NAN, -INF):
    add(f"climb_speed={v!r}", [(O + ("climb_speed",), v)], "operating.climb_speed")
for v in (10.0, -4.0, "x"):
    add(f"climb_ratio={v!r}", [(O + ("climb_ratio",), v)], "operating.climb_ratio")
add("climb speed and ratio", [(O + ("climb_speed",), 1.0), (O + ("climb_ratio",), 0.01)], "climb")
for v in (1e6, -1e4, "x", NAN):
    add(f"altitude={v!r}", [(O + ("altitude",), v)], "operating.altitude")
for k, v in (("density", 0.0), ("density", 1e300), ("density", "x"), ("viscosity", 1e300), ("speed_of_sound", 0.0),
             ("speed_of_sound", 1e300)):
    add(f"operating {k}={v!r}", [(O + ("density",), 1.2), (O + (k,), v)], f"operating.{k}")
add("density with altitude", [(O + ("density",), 1.2), (O + ("altitude",), 100.0)], "altitude")
add("viscosity without density", [(O + ("viscosity",), 1.8e-5)], "operating.viscosity")
for v in (-1.0, 100.0, "x"):
    add(f"max_tip_mach={v!r}", [(O + ("max_tip_mach",), v)], "operating.max_tip_mach")
add("tip Mach 1.6", [(O + ("tip_speed_ft_s",), 1800.0)], "max_tip_mach")
add("operating unknown key", [(O + ("speed",), 3.0)], "operating.speed")
add("operating not a table", [(O, [1, 2])], "operating")
# solver
for k, v in (("n_stations", 10_000_000), ("n_stations", 0), ("n_stations", 2.5), ("n_stations", "100"),
             ("n_stations", 3), ("form", "bogus"), ("form", 3), ("tip_loss", "x"), ("swirl", "yes"), ("swirl", 1),
             ("tolerance", 1.0), ("tolerance", "x"), ("preset", "bogus"), ("preset", 3), ("bogus", 1),
             ("max_iterations", 0), ("max_iterations", -1), ("spacing", 5), ("lower_inflow", "everywhere"),
             ("high_thrust", True), ("root_loss", "maybe")):
    add(f"solver {k}={v!r}", [(V + (k,), v)], f"solver.{k}")
add("swirl with small-angle form", [(V + ("swirl",), True)], "solver.swirl")
add("solver not a table", [(V, "fast")], "solver")
# run
for v in ([-0.005], 0.0, -1.0, [0.5], "x", [], [0.004, "a"], NAN, 1e300, [0.004, -0.001], [True]):
    add(f"CT={v!r}", [(R + ("CT",), v)], "run.CT")
add("CT missing", [(R + ("CT",), DELETE)], "run.CT")
add("mode bogus", [(R + ("mode",), "x")], "run.mode")
add("trim bogus", [(R + ("trim",), "x")], "run.trim")
add("collective mode without collectives", [(R + ("mode",), "collective")], "run.collective_deg")
for v in (200.0, [1e300], "x", [5.0, NAN], -95.0):
    add(f"collective_deg={v!r}", [(R + ("mode",), "collective"), (R + ("collective_deg",), v)], "run.collective_deg")
add("collective_lower length", [(R + ("mode",), "collective"), (R + ("collective_deg",), [5.0, 6.0]),
                                (R + ("collective_lower_deg",), [5.0])], "run.collective_lower_deg")
add("collective_lower 1000", [(R + ("mode",), "collective"), (R + ("collective_deg",), [5.0]),
                              (R + ("collective_lower_deg",), [1000.0])], "run.collective_lower_deg")
add("run unknown key", [(R + ("points",), 3)], "run.points")
add("too many points", [(R + ("CT",), [0.004] * 100_001)], "run.CT")
# case and top level
add("case type", [(("case", "type"), "triple")], "case.type")
add("case name", [(("case", "name"), 3)], "case.name")
add("case unknown key", [(("case", "author"), "me")], "case.author")
add("case not a table", [(("case",), "x")], "case")
add("top-level unknown table", [(("foo",), {"a": 1})], "foo")
add("upper in a single case", [(("case", "type"), "single"), (("upper", "chord"), 0.2)], "upper")
add("single in a coaxial case", [(("single", "chord"), 0.2)], "single")
add("single rotation", [(("case", "type"), "single"), (("single", "rotation"), "sideways")], "single.rotation")
add("single radius", [(("case", "type"), "single"), (("single", "radius"), -3.0)], "single.radius")
add("fvm not a table", [(("fvm",), 3)], "fvm")

RAW_CASES = [
    ("latin-1 comment", "# r\xe9sum\xe9 of the case\n[blade]\nradius = 3.0\n".encode("latin-1"), "line 1"),
    ("latin-1 in a value", b'[case]\nname = "caf\xe9"\n', "line 2"),
    ("NUL byte", b"[blade]\nradius = 3.0\x00\n", "NUL"),
    ("UTF-16", "[blade]\nradius = 3.0\n".encode("utf-16"), "UTF-8"),
    ("bad TOML", b"this is not toml = = 3", "TOML"),
    ("unclosed table", b"[blade\nradius = 3", "TOML"),
    ("duplicate key", b"[blade]\nradius = 3\nradius = 4\n", "TOML"),
    ("empty file", b"", "blade"),
    ("only a comment", b"# nothing\n", "blade"),
    ("unterminated string", b'[case]\nname = "abc\n', "TOML"),
]
rng = random.Random(14)
for i in range(12):
    RAW_CASES.append((f"random bytes {i}", bytes(rng.randrange(256) for _ in range(rng.randrange(1, 400))), ""))


def _write(tmp_path, doc):
    p = tmp_path / "bad.toml"
    if isinstance(doc, bytes):
        p.write_bytes(doc)
    else:
        p.write_text(tomli_w.dumps(doc), encoding="utf-8")
    return p


def _check_rejected(capsys, argv, out, needle=""):
    rc = main(argv)
    captured = capsys.readouterr()
    err = captured.err.strip()
    assert rc == 2, (argv, err, captured.out[-500:])
    assert len(err.splitlines()) == 1, err
    assert "Traceback" not in captured.err and "Traceback" not in captured.out
    assert needle in err, (needle, err)
    assert not out.exists() or not any(out.iterdir()), sorted(p.name for p in out.iterdir())
    return err


@pytest.mark.parametrize("ident, doc, needle", RUN_CASES, ids=[c[0] for c in RUN_CASES])
def test_bad_case_file_run(tmp_path, capsys, ident, doc, needle):
    case = _write(tmp_path, doc)
    out = tmp_path / "o"
    err = _check_rejected(capsys, ["run", str(case), "--out", str(out)], out, needle)
    assert "bad.toml" in err


@pytest.mark.parametrize("ident, data, needle", RAW_CASES, ids=[c[0] for c in RAW_CASES])
def test_bad_bytes_case_file(tmp_path, capsys, ident, data, needle):
    case = _write(tmp_path, data)
    out = tmp_path / "o"
    err = _check_rejected(capsys, ["run", str(case), "--out", str(out)], out, needle)
    assert "bad.toml" in err


def test_not_utf8_names_the_byte_offset(tmp_path, capsys):
    case = _write(tmp_path, b"[blade]\n# caf\xe9\n")
    err = _check_rejected(capsys, ["run", str(case), "--out", str(tmp_path / "o")], tmp_path / "o")
    assert "offset 13" in err and "line 2" in err and "0xe9" in err


def test_missing_case_and_folder_as_case(tmp_path, capsys):
    _check_rejected(capsys, ["run", str(tmp_path / "nope.toml"), "--out", str(tmp_path / "o")], tmp_path / "o",
                    "not found")
    (tmp_path / "dir.toml").mkdir()
    _check_rejected(capsys, ["run", str(tmp_path / "dir.toml"), "--out", str(tmp_path / "o")], tmp_path / "o",
                    "folder")


# ---- free wake ----------------------------------------------------------------------------------
FVM_CASES = [
    ("wake_revolutions 1e6", {"wake_revolutions": 1.0e6}, "fvm.wake_revolutions"),
    ("wake_revolutions 5000", {"wake_revolutions": 5000.0}, "markers"),
    ("wake_revolutions 3 vs default free wake", {"wake_revolutions": 3}, "fvm.wake_revolutions = 3"),
    ("wake_revolutions -1", {"wake_revolutions": -1.0}, "fvm.wake_revolutions"),
    ("azimuth_step_deg 45", {"azimuth_step_deg": 45.0}, "30] deg"),
    ("azimuth_step_deg 0.01", {"azimuth_step_deg": 0.01}, "0.5"),
    ("azimuth_step_deg text", {"azimuth_step_deg": "x"}, "fvm.azimuth_step_deg"),
    ("n_panels 2.5", {"n_panels": 2.5}, "fvm.n_panels"),
    ("n_panels text", {"n_panels": "16"}, "fvm.n_panels"),
    ("core_model", {"core_model": "x"}, "fvm.core_model"),
    ("integrator number", {"integrator": 3}, "fvm.integrator"),
    ("unknown key", {"wake_turns": 4}, "fvm.wake_turns"),
    ("collective_limits_deg short", {"collective_limits_deg": [1.0]}, "fvm.collective_limits_deg"),
    ("collective_limits_deg reversed", {"collective_limits_deg": [40.0, -10.0]}, "collective_limits"),
    ("quick text", {"quick": "yes"}, "fvm.quick"),
    ("trailed_filaments 1000", {"trailed_filaments": 1000}, "fvm.trailed_filaments"),
    ("max_revolutions 1e9", {"max_revolutions": 1e9}, "fvm.max_revolutions"),
    ("keep_wake text", {"keep_wake": "no"}, "fvm.keep_wake"),
    ("both radians and degrees", {"azimuth_step": 0.1, "azimuth_step_deg": 10.0}, "azimuth_step"),
    ("min above max revolutions", {"min_revolutions": 50.0}, "fvm.min_revolutions"),
]


@pytest.mark.parametrize("ident, fvm, needle", FVM_CASES, ids=[c[0] for c in FVM_CASES])
def test_bad_fvm_settings(tmp_path, capsys, ident, fvm, needle):
    case = _write(tmp_path, mutate((("fvm",), fvm)))
    out = tmp_path / "o"
    _check_rejected(capsys, ["fvm", str(case), "--out", str(out), "--quiet"], out, needle)


def test_fvm_rejects_negative_thrust_and_bad_step_option(tmp_path, capsys):
    out = tmp_path / "o"
    case = _write(tmp_path, mutate((R + ("CT",), [-0.005])))
    _check_rejected(capsys, ["fvm", str(case), "--out", str(out), "--quiet"], out, "run.CT")
    case = _write(tmp_path, BASE)
    _check_rejected(capsys, ["fvm", str(case), "--out", str(out), "--quiet", "--azimuth-step-deg", "100"], out,
                    "azimuth")


def test_wake_revolutions_conflict_names_the_users_key(tmp_path, capsys):
    case = _write(tmp_path, mutate((("fvm",), {"wake_revolutions": 3})))
    err = _check_rejected(capsys, ["fvm", str(case), "--out", str(tmp_path / "o")], tmp_path / "o")
    assert "fvm.wake_revolutions = 3" in err and "free_wake_revolutions" in err and "default" in err


# ---- --out ---------------------------------------------------------------------------------------
@pytest.mark.parametrize("command", ["run", "fvm", "design", "reproduce"])
def test_out_existing_file_fails_before_computing(tmp_path, capsys, command):
    target = tmp_path / "taken"
    target.write_text("keep me")
    if command == "design":
        case = tmp_path / "d.toml"
        case.write_text(DESIGN_TEMPLATE)
        argv = ["design", str(case), "--out", str(target), "--no-progress"]
    elif command == "reproduce":
        argv = ["reproduce", "--out", str(target)]
    else:
        argv = [command, str(_write(tmp_path, BASE)), "--out", str(target)]
    rc = main(argv)
    err = capsys.readouterr().err.strip()
    assert rc == 2 and len(err.splitlines()) == 1 and "not a folder" in err
    assert target.read_text() == "keep me"
    under = tmp_path / "taken" / "sub"
    assert main([a if a != str(target) else str(under) for a in argv]) == 2
    assert "is a file" in capsys.readouterr().err


# ---- design ---------------------------------------------------------------------------------------
DESIGN_CASES = [
    ("hybrid_weight 2", ("hybrid_weight = 0.5", "hybrid_weight = 2.0"), "design.hybrid_weight"),
    ("hybrid_weight text", ("hybrid_weight = 0.5", 'hybrid_weight = "half"'), "design.hybrid_weight"),
    ("cl_margin -1", ("cl_margin = 0.1", "cl_margin = -1.0"), "design.cl_margin"),
    ("cl_margin 5", ("cl_margin = 0.1", "cl_margin = 5.0"), "design.cl_margin"),
    ("twist_limit_deg 100", ("twist_limit_deg = 60.0", "twist_limit_deg = 100.0"), "design.twist_limit_deg"),
    ("twist_limit_deg 0", ("twist_limit_deg = 60.0", "twist_limit_deg = 0.0"), "design.twist_limit_deg"),
    ("n_twist 2", ("n_twist = 8", "n_twist = 2"), "design.n_twist"),
    ("n_chord 2.5", ("n_chord = 6", "n_chord = 2.5"), "design.n_chord"),
    ("chord_min 0", ("chord_min = 0.4", "chord_min = 0.0"), "design.chord_min"),
    ("chord_max below min", ("chord_max = 2.5", "chord_max = 0.1"), "design.chord_max"),
    ("max_iterations 0", ("max_iterations = 300", "max_iterations = 0"), "design.max_iterations"),
    ("start bogus", ('start = "hybrid"', 'start = "random"'), "design.start"),
    ("monotone_chord text", ("monotone_chord = true", 'monotone_chord = "yes"'), "design.monotone_chord"),
    ("condition CT -1", ("CT = 0.016", "CT = -1.0"), "design.condition[0].CT"),
    ("condition CT 5", ("CT = 0.016", "CT = 5.0"), "design.condition[0].CT"),
    ("condition weight -1", ("weight = 0.1", "weight = -1.0"), "design.condition[0].weight"),
    ("condition metric", ('metric = "FM"', 'metric = "speed"'), "design.condition[0].metric"),
    ("condition tip speed 1e300", ("tip_speed = 206.0", "tip_speed = 1e300"), "design.condition[0].tip_speed"),
    ("condition climb ratio 10", ("climb_ratio = 0.0", "climb_ratio = 10.0"), "design.condition[0].climb_ratio"),
    ("condition wake_contraction 2", ("wake_contraction = 0.82", "wake_contraction = 2.0"),
     "design.condition[0].wake_contraction"),
    ("condition altitude 1e6", ("altitude = 0.0", "altitude = 1e6"), "altitude"),
    ("condition unknown key", ('name = "hover"', 'name = "hover"\nspin = 3'), "design.condition[0].spin"),
    ("duplicate condition names", ('name = "cruise"', 'name = "hover"'), "name"),
    ("design unknown key", ("cl_margin = 0.1", "cl_margin = 0.1\nbogus = 3"), "design.bogus"),
    ("solidity -1", ("cl_margin = 0.1", "cl_margin = 0.1\nsolidity = -1.0"), "design.solidity"),
    ("blade radius 1e300", ("radius = 5.0 ", "radius = 1e300 "), "blade.radius"),
    ("solver n_stations huge", ("n_stations = 100", "n_stations = 10000000"), "solver.n_stations"),
    ("solver swirl", ('tip_loss = "prandtl"', 'tip_loss = 3'), "solver.tip_loss"),
]


@pytest.mark.parametrize("ident, edit, needle", DESIGN_CASES, ids=[c[0] for c in DESIGN_CASES])
def test_bad_design_case(tmp_path, capsys, ident, edit, needle):
    text = DESIGN_TEMPLATE.replace(edit[0], edit[1], 1)
    assert text != DESIGN_TEMPLATE, ident
    case = tmp_path / "bad.toml"
    case.write_text(text)
    out = tmp_path / "o"
    err = _check_rejected(capsys, ["design", str(case), "--out", str(out), "--no-progress"], out, needle)
    assert "bad.toml" in err


# ---- validate ----------------------------------------------------------------------------------------
HEADER = "configuration,tip_speed_ft_s,CT,CP\n"
DATA_CASES = [
    ("empty", b"", "empty"),
    ("header only", HEADER.encode(), "no data rows"),
    ("comments only", b"# nothing\n# here\n", "no header"),
    ("latin-1", ("# r\xe9sum\xe9\n" + HEADER + "coaxial,500,0.004,0.0003\n").encode("latin-1"), "line 1"),
    ("random bytes", bytes(random.Random(3).randrange(256) for _ in range(300)), ""),
    ("all CT negative", (HEADER + "coaxial,500,-0.004,0.0003\ncoaxial,500,-0.002,0.0002\n").encode(), "CT <= 0"),
    ("tip speed 1e300", (HEADER + "coaxial,1e300,0.004,0.0003\n").encode(), "tip_speed_ft_s"),
    ("tip speed 0", (HEADER + "coaxial,0,0.004,0.0003\n").encode(), "tip_speed_ft_s"),
    ("CP text", (HEADER + "coaxial,500,0.004,abc\n").encode(), "CP"),
    ("CP nan", (HEADER + "coaxial,500,0.004,nan\n").encode(), "CP"),
    ("CP 1e300", (HEADER + "coaxial,500,0.004,1e300\n").encode(), "CP"),
    ("CT 1e300", (HEADER + "coaxial,500,1e300,0.0003\n").encode(), "CT"),
    ("configuration", (HEADER + "triple,500,0.004,0.0003\n").encode(), "configuration"),
    ("missing column", b"configuration,CT,CP\ncoaxial,0.004,0.0003\n", "tip_speed_ft_s"),
    ("short row", (HEADER + "coaxial,500,0.004\n").encode(), "fields"),
]


@pytest.mark.parametrize("ident, data, needle", DATA_CASES, ids=[c[0] for c in DATA_CASES])
def test_bad_data_file_validate(tmp_path, capsys, ident, data, needle):
    f = tmp_path / "data.csv"
    f.write_bytes(data)
    _check_rejected(capsys, ["validate", "--rotor", "harrington-1", "--data", str(f)], tmp_path / "o", needle)


def test_validate_missing_data_and_unknown_rotor(tmp_path, capsys):
    _check_rejected(capsys, ["validate", "--rotor", "harrington-1", "--data", str(tmp_path / "no.csv")],
                    tmp_path / "o", "not found")
    f = tmp_path / "data.csv"
    f.write_text(HEADER + "coaxial,500,0.004,0.0003\n")
    err = _check_rejected(capsys, ["validate", "--rotor", "harrington-3", "--data", str(f)], tmp_path / "o",
                          "harrington-3")
    assert "harrington-1" in err and "harrington-2" in err
    bad_case = _write(tmp_path, mutate((B + ("radius",), "3")))
    _check_rejected(capsys, ["validate", "--rotor", str(bad_case), "--data", str(f)], tmp_path / "o", "blade.radius")


# ---- the Python API ---------------------------------------------------------------------------------
BLADE = dict(radius=3.0, n_blades=2, chord=0.2)
API_CASES = []


def api(ident, fn, needle):
    API_CASES.append((ident, fn, needle))


for k, v in (("radius", "3"), ("radius", 1e300), ("radius", -1.0), ("radius", True), ("radius", 1e-6),
             ("radius", 3 + 0j), ("radius", [3.0]), ("radius", None), ("n_blades", 2.5), ("n_blades", True),
             ("n_blades", "2"), ("n_blades", 0), ("n_blades", 10**6), ("n_blades", NAN), ("chord", 1e300),
             ("chord", "0.2"), ("chord", NAN), ("chord", -0.2), ("chord", 3.5), ("chord", True),
             ("root_cutout", 1.0), ("root_cutout", "0.1"), ("twist", "x"), ("twist", INF)):
    api(f"Blade {k}={v!r}", lambda k=k, v=v: Blade(**{**BLADE, k: v}), k)
api("Blade chord strings", lambda: Blade(3.0, 2, chord=["0.1", "0.2"], stations=[0.0, 1.0]), "chord")
api("Blade chord bools", lambda: Blade(3.0, 2, chord=np.array([True, True]), stations=[0.0, 1.0]), "chord")
api("Blade stations text", lambda: Blade(3.0, 2, chord=[0.1, 0.2], stations="ab"), "stations")
api("Blade section", lambda: Blade(3.0, 2, chord=0.2, section="naca0012"), "section")
for k, v in (("tip_speed", 1e300), ("tip_speed", "150"), ("tip_speed", True), ("tip_speed", 600.0),
             ("climb_speed", 1e300), ("climb_speed", -1000.0), ("climb_speed", "0"), ("max_tip_mach", -1.0),
             ("max_tip_mach", "2"), ("atmosphere", "sea level")):
    api(f"OperatingPoint {k}={v!r}", lambda k=k, v=v: OperatingPoint(**{"tip_speed": 150.0, k: v}), k)
api("OperatingPoint rotor_speed 1e300", lambda: OperatingPoint(rotor_speed=1e300), "rotor_speed")
api("OperatingPoint both speeds", lambda: OperatingPoint(tip_speed=150.0, rotor_speed=40.0), "tip_speed")
api("OperatingPoint no speed", lambda: OperatingPoint(), "tip_speed")
for k, v in (("density", 0.0), ("density", 1e300), ("density", "1.2"), ("viscosity", 1e300),
             ("speed_of_sound", 1e300), ("speed_of_sound", False)):
    api(f"Atmosphere {k}={v!r}", lambda k=k, v=v: Atmosphere(**{k: v}), k)
api("Atmosphere.isa 1e6", lambda: Atmosphere.isa(1e6), "altitude")
api("Atmosphere.isa text", lambda: Atmosphere.isa("0"), "altitude")
_b = Blade(**BLADE)
api("Rotor rotation", lambda: Rotor(_b, "up"), "rotation")
api("Rotor blade", lambda: Rotor("blade"), "blade")
api("CoaxialRotor same rotation", lambda: CoaxialRotor(Rotor(_b, "clockwise"), Rotor(_b, "clockwise")), "rotation")
api("CoaxialRotor wake_contraction 0",
    lambda: CoaxialRotor(Rotor(_b, "clockwise"), Rotor(_b), wake_contraction=0.0), "wake_contraction")
api("CoaxialRotor separation -1", lambda: CoaxialRotor(Rotor(_b, "clockwise"), Rotor(_b), separation=-1.0),
    "separation")
api("CoaxialRotor separation text", lambda: CoaxialRotor(Rotor(_b, "clockwise"), Rotor(_b), separation="1"),
    "separation")
api("CoaxialRotor radii", lambda: CoaxialRotor(Rotor(_b, "clockwise"), Rotor(Blade(2.0, 2, 0.2))), "radius")


@pytest.mark.parametrize("ident, fn, needle", API_CASES, ids=[c[0] for c in API_CASES])
def test_bad_api_input(ident, fn, needle):
    with pytest.raises(InputError) as info:
        fn()
    msg = str(info.value)
    assert len(msg.splitlines()) == 1 and needle in msg


def test_blade_stores_validated_types():
    b = Blade(radius=np.float64(3.0), n_blades=2.0, chord=0.2)
    assert type(b.n_blades) is int and b.n_blades == 2 and type(b.radius) is float
    assert OperatingPoint(tip_speed=150.0, max_tip_mach=2.5).max_tip_mach == 2.5  # the explicit override
    assert OperatingPoint(tip_speed=700.0, max_tip_mach=2.5).tip_speed == 700.0


def test_corpus_size():
    n = len(RUN_CASES) + len(RAW_CASES) + 2 + len(FVM_CASES) + 2 + 2 * 4 + len(DESIGN_CASES) + len(DATA_CASES) + 3 \
        + len(API_CASES)
    print(f"bad-input corpus: {n} inputs")
    assert n >= 200
