"""`coaxrotor validate` for propeller-format measurement files (columns J, CT, CP, rpm).

The main CLI (``coaxrotor.cli.main.cmd_validate``) hands files whose header has the columns J, CT,
CP and rpm to :func:`validate`. ``--rotor`` names a built-in propeller (``apc10x7sf``, ``apc4.2x4``,
``naca658`` (blade angle from the file's ``beta075_deg`` column) or ``naca658-<angle>deg``; their
geometry is read from ``shared/validation/reference``) or a single-rotor case file (its first
``run.collective_deg`` is the blade setting, its [solver] table the BEMT options). For the built-in
propellers ``--fidelity`` "best" runs the general-angle BEMT with
swirl, Prandtl tip and hub loss and Reynolds/Mach-dependent tables; "paper" the paper's small-angle
form; ``--preset`` names a single-propeller preset of :mod:`coaxrotor.bemt.presets` instead
(for a case file: in place of its solver.preset). Errors in CT and CP (relative) and efficiency (absolute) are reported per point and as RMS
per data set (one rpm, run or blade angle) over the points with measured efficiency > 0.3.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

from .common import UserError


def _physics(args):
    """The built-in propellers' physics: --preset (a single-propeller preset) or --fidelity."""
    from ..propeller.models import PropellerPhysics

    preset = getattr(args, "preset", None)
    if preset:
        return PropellerPhysics.from_preset(preset)
    return PropellerPhysics.fidelity(getattr(args, "fidelity", "best") or "best")


def _model(args):
    from ..cases.propellers import BUILTIN_NAMES, builtin_propeller
    from ..propeller.models import PropellerModel, PropellerPhysics

    name = str(args.rotor)
    if name.lower().endswith(".toml") or Path(name).is_file():
        from ..io.case import load_case

        case = load_case(name, preset=getattr(args, "preset", None))
        if case.kind != "single":
            raise UserError(f"{name}: a propeller validation needs a single-rotor case (case.type = \"single\")")
        cols = case.run.collective if case.run.mode == "collective" else ()
        collective = float(cols[0]) if cols else 0.0
        st = case.settings  # a case file's own [solver] options (--fidelity is for the built-in propellers)
        own = PropellerPhysics(form=st.form, swirl=st.swirl, tip_loss=st.tip_loss, hub_loss=st.root_loss,
                               n_stations=st.n_stations, spacing=st.spacing)
        return PropellerModel(case.name, case.rotor, collective, f"case file {name}", physics=own)
    physics = _physics(args)
    try:
        return builtin_propeller(name, physics)
    except FileNotFoundError as e:
        raise UserError(f"--rotor {name}: {e}") from None
    except ValueError as e:
        raise UserError(f"--rotor {name}: not a built-in propeller ({', '.join(BUILTIN_NAMES)}) or a case file: "
                          f"{e}") from None


def _num(x):
    return None if x is None or (isinstance(x, float) and not math.isfinite(x)) else float(x)


def _case_rpm(args):
    """The rotor speed [rpm] of a case file given as --rotor (its [operating] speed), else None."""
    name = str(args.rotor)
    if not (name.lower().endswith(".toml") or Path(name).is_file()):
        return None
    from ..io.case import load_case

    case = load_case(name, preset=getattr(args, "preset", None))
    return case.operating.rotor_speed_for(case.rotor.radius) * 60 / (2 * math.pi)


def _read_points(args, model):
    """The measured points; a space-, tab- or semicolon-separated file, or one without an rpm column
    (the rpm from --rpm or the case's [operating] speed), is read as the comma-separated layout with
    the same line numbers (errors name the user's file)."""
    from ..io.measurements import DataFileError, detect_delimiter, read_text_lines, split_fields
    from ..io.propeller_data import RPM_COLUMNS, read_propeller_measurements

    path = str(args.data)
    lines = read_text_lines(path)
    delim = detect_delimiter(lines[0][1]) if lines else ","
    header = [c.strip() for c in split_fields(lines[0][1], delim)] if lines else []
    has_rpm = any(c in header for c in RPM_COLUMNS)
    rpm = getattr(args, "rpm", None)
    if has_rpm and delim == "," and rpm is None:
        return read_propeller_measurements(path)
    if has_rpm and rpm is not None:
        raise UserError(f"--rpm {rpm:g}: {path} has an rpm column already")
    if not has_rpm:
        rpm = rpm if rpm is not None else _case_rpm(args)
        if rpm is None:
            raise UserError(f"{path}: no rpm column: give --rpm (or a case file with [operating] rotor_speed_rpm)")
        if not (rpm > 0 and math.isfinite(rpm)):
            raise UserError(f"--rpm {rpm:g}: expected a positive rotor speed in rpm")
    import csv
    import io
    import tempfile

    n_lines = lines[-1][0] if lines else 0
    out = ["#"] * n_lines
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="")
    for k, (lineno, ln) in enumerate(lines):
        f = split_fields(ln, delim)
        if not has_rpm:
            f = f + (["rpm"] if k == 0 else [f"{rpm:.10g}"])
        buf.seek(0)
        buf.truncate()
        w.writerow(f)
        out[lineno - 1] = buf.getvalue()
    with tempfile.TemporaryDirectory() as tmp:
        t = Path(tmp) / Path(path).name
        t.write_text("\n".join(out) + "\n", encoding="utf-8")
        try:
            return read_propeller_measurements(t)
        except DataFileError as e:
            raise DataFileError(str(e).replace(str(t), path)) from None


def validate(args) -> int:
    """Run the comparison and print it (a table, or one JSON object with ``--json``).

    Parameters
    ----------
    args : argparse.Namespace
        The parsed options of ``validate``: ``rotor`` (a built-in propeller or a single-rotor case
        file), ``data``, and when present ``fidelity``, ``preset``, ``rpm`` and ``json``.

    Returns
    -------
    int
        Exit status 0 (no comparable points, a bad ``--rotor`` or data file: exit status 2).
    """
    from ..io.propeller_data import read_propeller_measurements
    from ..propeller.validation import compare_propeller

    model = _model(args)
    points = _read_points(args, model)
    if any(math.isfinite(p.beta075) for p in points) and model.beta075 is not None:
        if not any(math.isfinite(p.beta075) and abs(p.beta075 - model.beta075) < 1e-9 for p in points):
            have = sorted({round(math.degrees(p.beta075), 3) for p in points if math.isfinite(p.beta075)})
            raise UserError(f"{args.data}: no points at the blade angle of --rotor {args.rotor} "
                              f"({math.degrees(model.beta075):g} deg); the file has {have} deg")
    cmp = compare_propeller(model, points)
    if not cmp.points:
        raise UserError(f"{args.data}: no points to compare with {args.rotor}")
    if getattr(args, "json", False):
        obj = {
            "rotor": model.name, "physics": cmp.physics, "efficiency_threshold": cmp.efficiency_threshold,
            "points": [{"data_set": p.group, "J": p.J, "rpm": p.rpm,
                        "beta075_deg": _num(math.degrees(p.beta075)) if math.isfinite(p.beta075) else None,
                        "CT_measured": p.CT_measured, "CP_measured": p.CP_measured,
                        "efficiency_measured": _num(p.efficiency_measured), "CT_model": _num(p.CT_model),
                        "CP_model": _num(p.CP_model), "efficiency_model": _num(p.efficiency_model),
                        "CT_error": _num(p.CT_error), "CP_error": _num(p.CP_error),
                        "efficiency_error": _num(p.efficiency_error), "used_in_rms": p.used, "state": p.state,
                        "converged": p.converged, "message": p.message} for p in cmp.points],
            "summary": [{"data_set": s.group, "rpm": s.rpm,
                         "beta075_deg": _num(math.degrees(s.beta075)) if math.isfinite(s.beta075) else None,
                         "n_points": s.n_points, "n_used": s.n_used, "rms_CT_error": _num(s.rms_CT),
                         "rms_CP_error": _num(s.rms_CP), "rms_efficiency_error": _num(s.rms_efficiency),
                         "bias_CT": _num(s.bias_CT), "bias_CP": _num(s.bias_CP),
                         "bias_efficiency": _num(s.bias_efficiency),
                         "rms_CT_error_fullscale": _num(s.rms_CT_fullscale),
                         "rms_CP_error_fullscale": _num(s.rms_CP_fullscale), "floors_met": s.meets_floors()}
                        for s in cmp.summary],
        }
        print(json.dumps(obj, indent=1))
        return 0
    print(f"{model.name}: {model.description}")
    print(f"physics: {cmp.physics}")
    print(f"{'data set':>34s} {'J':>6s} {'rpm':>6s} {'CT meas':>8s} {'CT model':>8s} {'CP meas':>8s} {'CP model':>8s} "
          f"{'eta meas':>8s} {'eta mod':>8s} {'dCT %':>7s} {'dCP %':>7s} {'deta':>7s}  state")
    for p in cmp.points:
        mark = "" if p.used else "  (eta <= 0.3: not in RMS)"
        print(f"{p.group:>34s} {p.J:6.3f} {p.rpm:6.0f} {p.CT_measured:8.4f} {p.CT_model:8.4f} {p.CP_measured:8.4f} "
              f"{p.CP_model:8.4f} {p.efficiency_measured:8.3f} {p.efficiency_model:8.3f} {100 * p.CT_error:7.1f} "
              f"{100 * p.CP_error:7.1f} {p.efficiency_error:7.3f}  {p.state}{mark}"
              + ("" if p.converged else f"  ({p.message})"))
    print()
    for s in cmp.summary:
        beta = f", {math.degrees(s.beta075):g} deg" if math.isfinite(s.beta075) else ""
        print(f"RMS errors {s.group} ({s.rpm:.0f} rpm{beta}) over {s.n_used} points with efficiency > "
              f"{cmp.efficiency_threshold:g}: CT {100 * s.rms_CT:.2f}%, CP {100 * s.rms_CP:.2f}%, "
              f"efficiency {s.rms_efficiency:.4f}  [{'floors met' if s.meets_floors() else 'floors not met'}]")
    return 0
