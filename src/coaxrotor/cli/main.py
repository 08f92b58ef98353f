"""The `coaxrotor` command: one small function per subcommand, on the public API only.

Errors a user can fix (a malformed case or data file, an invalid value, an unusable ``--out``)
print one line on stderr and exit with status 2; they are found before any computation and nothing
is written in that case. Ctrl-C (or SIGTERM) prints one line and exits with status 130 (143),
leaving no temporary file. A command's output files are written as one set with a manifest
(``run.json``) written last (:class:`coaxrotor.io.writers.OutputSet`).
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

from .._validation import InputError
from . import design_command, fvm_command, sweep_command
from .common import EXIT_INTERRUPTED, EXIT_USAGE, UserError, output_folder, progress_bar_callback

SPANWISE_LIMIT = 200  # `run` writes the spanwise table for at most this many points unless asked
PROGRESS_MIN_POINTS = 20  # `run` shows a progress bar for sweeps of at least this many points


# ---------------------------------------------------------------------------------------------
def cmd_reproduce(args) -> int:
    """`coaxrotor reproduce`: write the paper's tables and figures, the validation table and an index page.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed options: ``out`` (the output folder) and ``full`` (longer, finer runs).

    Returns
    -------
    int
        Exit status 0 (an unusable ``--out``: exit status 2).
    """
    from ..io.writers import check_output_folder
    from ..reproduce import reproduce

    check_output_folder(args.out)

    def progress(msg):
        print(msg, file=sys.stderr, flush=True)

    rep = reproduce(args.out, quick=not args.full, progress=progress)
    print(f"wrote {len(rep.items)} tables/figures to {Path(args.out).resolve()} (index.html, index.md)")
    for n in rep.notes:
        print("  " + n)
    return 0


def cmd_init(args) -> int:
    """`coaxrotor init`: write the annotated example case file (Harrington rotor 1 coaxial).

    Parameters
    ----------
    args : argparse.Namespace
        The parsed options: ``path`` (default case.toml) and ``force`` (overwrite).

    Returns
    -------
    int
        Exit status 0 (an existing file without ``--force``: exit status 2).
    """
    from ..io.case import TEMPLATE
    from ..io.writers import atomic_write_text

    path = Path(args.path)
    if path.exists() and not args.force:
        raise UserError(f"{path}: exists already (use --force to overwrite)")
    atomic_write_text(path, TEMPLATE)
    print(f"wrote {path}: Harrington rotor 1 coaxial; run it with `coaxrotor run {path}`")
    return 0


def progress_bar(total: int, desc: str, disable: bool = False):
    """The progress bar of the long commands (tqdm on stderr, as `coaxrotor fvm` shows it).

    Parameters
    ----------
    total : int
        Number of points.
    desc : str
        Label in front of the bar.
    disable : bool, optional
        No bar (a context manager that does nothing visible).

    Returns
    -------
    tqdm.tqdm
        The bar (use as a context manager, ``update(1)`` per point).
    """
    from tqdm import tqdm

    return tqdm(total=total, desc=desc, unit="pt", file=sys.stderr, leave=False, disable=disable)


def _run_points(case, quiet: bool = False):
    """Solve every point of the case: each rotor speed of a ``[run]`` speed sweep (the outer loop)
    with every thrust target or collective."""
    from ..bemt import solve_coaxial, solve_rotor
    from ..bemt.solver import prepare_coaxial, prepare_rotor
    from ..trim import trim_coaxial, trim_rotor

    results = []
    spec = case.run
    jobs = []
    for op in case.operating_points():
        if case.kind == "single":
            prep = prepare_rotor(case.rotor, case.settings) if not jobs else prep
            if spec.mode == "thrust":
                jobs += [lambda ct=ct, op=op: trim_rotor(prep, op, ct, case.settings) for ct in spec.CT]
            else:
                jobs += [lambda c=c, op=op: solve_rotor(prep, op, c, case.settings) for c in spec.collective]
        else:
            prep = prepare_coaxial(case.rotor, case.settings) if not jobs else prep
            if spec.mode == "thrust":
                jobs += [lambda ct=ct, op=op: trim_coaxial(prep, op, ct, spec.trim, case.settings) for ct in spec.CT]
            else:
                jobs += [lambda cu=cu, cl=cl, op=op: solve_coaxial(prep, op, cu, cl, case.settings)
                         for cu, cl in zip(spec.collective, spec.collective_lower)]
    with progress_bar(len(jobs), "points", disable=quiet or len(jobs) < PROGRESS_MIN_POINTS) as bar:
        for job in jobs:
            results.append(job())
            bar.update(1)
    return results


# units of the point columns (points.csv header comment, sweep.nc attrs); the rest are coefficients
# on one rotor's disk area (rotorcraft convention) or flags
POINT_UNITS = {"tip_speed_m_s": "m/s", "rotor_speed_rpm": "rpm", "tip_speed_lower_m_s": "m/s",
               "rotor_speed_lower_rpm": "rpm", "climb_speed_m_s": "m/s", "collective_deg": "deg",
               "collective_upper_deg": "deg", "collective_lower_deg": "deg"}
for _r in ("", "_upper", "_lower"):
    POINT_UNITS.update({f"thrust{_r}_N": "N", f"torque{_r}_Nm": "N m", f"power{_r}_W": "W"})
SI_COLUMNS = tuple(k for k in POINT_UNITS if k.endswith(("_N", "_Nm", "_W"))) + ("tip_speed_m_s", "tip_speed_lower_m_s",
                                                                                  "climb_speed_m_s")


def _point_rows(case, results):
    """One row per point: collectives, coefficients (one rotor's disk area), the figures of merit,
    thrust [N], torque [N m] and power [W] per rotor and of the system, the tip speed and rpm (a
    coaxial: the upper rotor's, and the lower rotor's in ``*_lower_*``). Each rotor's coefficients
    use its own tip speed, the system's the upper rotor's (the same where both run at one speed)."""
    from ..metrics import (
        composite_efficiency,
        figure_of_merit,
        figure_of_merit_coleman,
        figure_of_merit_thrust_sharing,
        propulsive_efficiency,
    )

    rows = []
    R = case.rotor.radius

    given = case.run.speeds_given if case.run.speed_key == "rotor_speed_rpm" else ()
    per_speed = max(1, len(results) // max(1, len(given)))

    def speed(r, i):
        """climb ratio, climb speed [m/s], tip speed [m/s] and rpm of the (upper) rotor."""
        v = r.normalisation.tip_speed
        rpm = float(given[i // per_speed]) if given else v / R * 60 / (2 * math.pi)
        return [r.climb_ratio, r.climb_ratio * v, v, rpm]

    if case.kind == "single":
        header = ["point", "converged", "collective_deg", "CT", "CQ", "CP", "CT_over_sigma", "FM", "eta_propulsive",
                  "CP_induced", "CP_profile", "climb_ratio", "climb_speed_m_s", "tip_speed_m_s", "rotor_speed_rpm",
                  "thrust_N", "torque_Nm", "power_W",
                  "message"]
        for i, r in enumerate(results):
            rows.append([i, r.converged, math.degrees(r.collective), r.CT, r.CQ, r.CP, r.blade_loading,
                         float(figure_of_merit(r.CT, r.CP)), float(propulsive_efficiency(r.CT, r.CP, r.climb_ratio)),
                         r.CP_induced, r.CP_profile, *speed(r, i), r.thrust, r.torque, r.power, r.message])
    else:
        header = ["point", "converged", "collective_upper_deg", "collective_lower_deg", "CT", "CT_upper", "CT_lower",
                  "CP", "CP_upper", "CP_lower", "CQ", "CQ_upper", "CQ_lower", "CQ_upper_minus_lower", "FM_coleman",
                  "FM_thrust_sharing", "eta_propulsive", "eta_composite", "climb_ratio", "climb_speed_m_s",
                  "tip_speed_m_s", "rotor_speed_rpm",
                  "tip_speed_lower_m_s", "rotor_speed_lower_rpm", "thrust_upper_N", "thrust_lower_N", "thrust_N", "torque_upper_Nm", "torque_lower_Nm", "torque_Nm",
                  "power_upper_W", "power_lower_W", "power_W", "message"]
        for i, r in enumerate(results):
            u, lo = r.upper, r.lower
            ctl = r.on_system_basis(lo)[0]  # the lower rotor's thrust on the system's basis
            v_lo = lo.normalisation.tip_speed
            rows.append([i, r.converged, math.degrees(u.collective), math.degrees(lo.collective), r.CT,
                         u.CT, lo.CT, r.CP, u.CP, lo.CP, r.CQ, u.CQ, lo.CQ, r.torque_imbalance,
                         float(figure_of_merit_coleman(r.CT, r.CP)),
                         float(figure_of_merit_thrust_sharing(u.CT, ctl, r.CP)),
                         float(propulsive_efficiency(r.CT, r.CP, r.climb_ratio)),
                         float(composite_efficiency(u.CT, ctl, r.CP, r.climb_ratio)), *speed(u, i),
                         v_lo, v_lo / R * 60 / (2 * math.pi), u.thrust, lo.thrust, u.thrust + lo.thrust, u.torque, lo.torque, u.torque + lo.torque,
                         u.power, lo.power, u.power + lo.power, r.message])
    return header, rows


def _spanwise_rows(case, results):
    cols = ["r", "inflow_ratio", "incoming_inflow", "inflow_angle", "angle_of_attack", "pitch", "cl", "cd",
            "tip_loss_factor", "reynolds", "mach", "dCT_dr", "dCQ_dr", "dCP_profile_dr", "station_state"]
    header = ["point", "rotor"] + cols
    rows = []
    for i, r in enumerate(results):
        rotors = [("single", r)] if case.kind == "single" else [("upper", r.upper), ("lower", r.lower)]
        for name, rr in rotors:
            arrays = [getattr(rr, c) for c in cols]
            for j in range(rr.r.size):
                rows.append([i, name] + [float(a[j]) for a in arrays])
    return header, rows


def _sweep_dataset(case, results, header, rows, case_text, spanwise: bool = True):
    """The sweep as an xarray Dataset: totals over 'point', spanwise arrays over (point, rotor, station)
    (left out with ``spanwise=False``)."""
    import numpy as np
    import xarray as xr

    from .. import __version__

    ds = xr.Dataset()
    for k, name in enumerate(header):
        col = [row[k] for row in rows]
        if name in ("point", "message"):
            continue
        ds[name] = ("point", np.array(col, dtype=float if not isinstance(col[0], bool) else np.int8))
    ds["message"] = ("point", np.array([str(row[-1]) for row in rows], dtype=object))
    rotors = ["single"] if case.kind == "single" else ["upper", "lower"]
    cols = ["inflow_ratio", "angle_of_attack", "cl", "cd", "tip_loss_factor", "dCT_dr", "dCQ_dr", "reynolds", "mach"]
    per = []
    for r in results:
        per.append([r] if case.kind == "single" else [r.upper, r.lower])
    ds = ds.assign_coords(point=np.arange(len(rows)), rotor=rotors, station=np.arange(per[0][0].r.size))
    ds["r"] = (("rotor", "station"), np.array([rr.r for rr in per[0]]))
    if spanwise:
        for c in cols:
            ds[c] = (("point", "rotor", "station"), np.array([[getattr(rr, c) for rr in p] for p in per]))
    for name in ds.data_vars:
        if name in POINT_UNITS:
            ds[name].attrs["units"] = POINT_UNITS[name]
        elif name.startswith(("CT", "CP", "CQ")):
            ds[name].attrs["units"] = "1"
            ds[name].attrs["long_name"] = name + " (rotorcraft coefficient on one rotor's disk area)"
    ds.attrs.update({"coaxrotor_version": __version__, "case": case_text,
                     "normalisation": "coefficients on one rotor's disk area, each rotor's on its own tip speed and "
                                      "the system's on the upper rotor's; CP = CQ at one rotor speed; angles in rad"})
    return ds


def _write_netcdf(path, ds):
    """Write the dataset to ``path`` (an OutputSet temporary)."""
    ds = ds.copy()
    ds["message"] = ds["message"].astype(str)
    ds.to_netcdf(path, engine="scipy")


def cmd_run(args) -> int:
    """`coaxrotor run`: solve every point of a case file (BEMT), print a table and write points.csv,
    spanwise.csv (up to ``--spanwise-limit`` points) and sweep.nc with a run.json manifest.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed options: ``case``, ``out``, ``preset``, ``spanwise_limit`` and ``quiet``.

    Returns
    -------
    int
        Exit status 0 (points that did not converge are reported on stderr). Errors in the case
        file or options: exit status 2.
    """
    import warnings

    from ..io.case import CaseWarning, load_case
    from ..io.writers import OutputSet, csv_text, provenance_lines

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", CaseWarning)  # said in the output below (case.notes)
        case = load_case(args.case, preset=args.preset)
    out = output_folder(args.out, case.path)
    limit = SPANWISE_LIMIT if args.spanwise_limit is None else args.spanwise_limit
    results = _run_points(case, quiet=args.quiet)
    header, rows = _point_rows(case, results)
    # table on stdout
    unequal = case.kind == "coaxial" and any(op.lower_speed_ratio != 1.0 for op in case.operating_points())
    show = [h for h in header if h not in SI_COLUMNS and (h != "rotor_speed_rpm" or case.run.tip_speeds or unequal)
            and (h != "rotor_speed_lower_rpm" or unequal) and (h != "climb_ratio" or case.run.climbs)]
    idx = [header.index(h) for h in show]
    for n in case.notes:
        print(f"note: {n}")
    print(f"{case.name} ({case.kind}, {case.run.mode})")
    print("  ".join(f"{h:>12s}" if h != "message" else h for h in show))
    for row in rows:
        cells = []
        for k in idx:
            v = row[k]
            if header[k] == "message":
                cells.append(str(v))
            elif isinstance(v, bool):
                cells.append(f"{str(v):>12s}")
            elif isinstance(v, float):
                cells.append(f"{v:12.5g}")
            else:
                cells.append(f"{v:>12}")
        print("  ".join(cells))
    case_text = Path(case.path).read_text(encoding="utf-8")
    prov = provenance_lines(case_text)
    spanwise = len(results) <= limit
    data = _sweep_dataset(case, results, header, rows, case_text, spanwise=spanwise)
    names = ["points.csv"]
    meta = {"case": str(case.path), "points": len(results), "units": {k: v for k, v in POINT_UNITS.items() if k in header}}
    if case.notes:
        meta["notes"] = list(case.notes)
    with OutputSet(out, "run", meta) as outputs:
        outputs.add_text("points.csv", csv_text(header, rows, prov))
        if spanwise:
            sh, srows = _spanwise_rows(case, results)
            outputs.add_text("spanwise.csv", csv_text(sh, srows, prov))
            names.append("spanwise.csv")
        outputs.add_file("sweep.nc", lambda tmp: _write_netcdf(tmp, data))
        names.append("sweep.nc")
        outputs.commit()
    print(f"wrote {', '.join(str(out / n) for n in names)} and {out / 'run.json'} (the manifest)")
    if not spanwise:
        n_rows = len(results) * (1 if case.kind == "single" else 2) * case.settings.n_stations
        print(f"spanwise.csv and the spanwise arrays of sweep.nc not written: {len(results):,} points is more than "
              f"--spanwise-limit {limit:,} ({n_rows:,} rows, about {n_rows * 280 / 1e6:.0f} MB); "
              f"give --spanwise-limit {len(results)} to write them")
    n_bad = sum(1 for r in results if not r.converged)
    if n_bad:
        print(f"{n_bad} of {len(results)} point(s) did not converge (see the message column)", file=sys.stderr)
    return 0


def _header_columns(path) -> list[str]:
    """The header's columns of a measurement file (comma, semicolon, tab or space separated)."""
    from ..io.measurements import detect_delimiter, split_fields

    try:
        with open(path, encoding="utf-8-sig") as fh:
            for line in fh:
                if line.strip() and not line.lstrip().startswith("#"):
                    return [c.strip() for c in split_fields(line.strip(), detect_delimiter(line))]
    except (OSError, UnicodeDecodeError, StopIteration):
        return []
    return []


def _is_propeller_file(path) -> bool:
    """True for propeller-format measurement files (columns J, CT, CP; an rpm column, or the rpm
    from --rpm or the case)."""
    return {"J", "CT", "CP"} <= set(_header_columns(path))


BUILTIN_ROTORS = ("harrington-1", "harrington-2")


def _check_data_file(path):
    """Reject a missing, empty or non-text data file at once (before importing the models)."""
    p = Path(path)
    if not p.exists():
        raise UserError(f"--data {path}: file not found")
    if p.is_dir():
        raise UserError(f"--data {path}: is a folder, not a CSV file")
    if p.stat().st_size == 0:
        raise UserError(f"--data {path}: the file is empty (expected a header line and data rows)")


def _use_stand_path(args) -> bool:
    """The test-stand comparison (per-rotor SI or coefficients, fixed pitch or trimmed, any
    grouping) for files in that layout, for a single-rotor case, or when asked for by an option;
    the Harrington-format files with a built-in or coaxial case keep the rotor-format path."""
    from ..io.measurements import REQUIRED, is_stand_header

    cols = _header_columns(args.data)
    if args.mode or args.group_by or args.rpm is not None:
        return True
    if is_stand_header(cols):
        return True
    if args.rotor not in BUILTIN_ROTORS and Path(args.rotor).is_file():
        from ..io.case import read_toml

        if not set(REQUIRED) <= set(cols):
            return True  # e.g. CT, CP without a speed column: the case's speed
        return read_toml(args.rotor).get("case", {}).get("type", "coaxial") == "single"
    return False


def _fmt(x, spec):
    return f"{x:{spec}}" if isinstance(x, float) and math.isfinite(x) else f"{'-':>{spec.split('.')[0]}}"


def cmd_validate_stand(args) -> int:
    """`validate` for test-stand files (:mod:`coaxrotor.io.stand`): per-point errors and RMS per group.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed options of ``validate``: ``rotor`` (built-in Harrington rotor or a case file),
        ``data``, ``fidelity``, ``preset``, ``mode``, ``group_by``, ``rpm`` and ``json``.

    Returns
    -------
    int
        Exit status 0 (errors the user can fix raise: exit status 2).
    """
    import warnings

    from ..io.case import CaseWarning, load_case
    from ..io.measurements import read_stand_data
    from ..io.stand import compare_stand

    data = read_stand_data(args.data)
    trim = "torque-balance"
    if args.rotor in BUILTIN_ROTORS:
        from ..bemt.presets import bemt_preset
        from ..cases import harrington as H
        from ..operating import Atmosphere

        model = H.harrington_rotor(int(args.rotor[-1]), args.fidelity)
        settings = bemt_preset(args.preset) if args.preset else H.bemt_settings(args.fidelity)
        atm, run, tip, lower_ratio = Atmosphere(), None, None, 1.0
    else:
        p = Path(args.rotor)
        if not p.is_file():
            raise UserError(f"--rotor {args.rotor}: not a built-in rotor ({', '.join(BUILTIN_ROTORS)}) and no such case "
                            "file" + (" (a folder)" if p.is_dir() else ""))
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", CaseWarning)
            case = load_case(args.rotor, preset=args.preset)
        for n in case.notes:
            print(f"coaxrotor validate: note: {n}", file=sys.stderr)
        model = case.rotor if case.kind == "coaxial" else case.rotor
        settings, atm, run, trim = case.settings, case.operating.atmosphere, case.run, case.run.trim
        tip = case.operating.tip_speed_for(case.rotor.radius)
        lower_ratio = case.operating.lower_speed_ratio
    if args.rpm is not None:
        if not (args.rpm > 0 and math.isfinite(args.rpm)):
            raise UserError(f"--rpm {args.rpm:g}: expected a positive rotor speed in rpm")
        tip = args.rpm * 2 * math.pi / 60 * model.radius
    cmp = compare_stand(model, data, settings, atm, mode=args.mode, case_run=run, default_tip_speed=tip,
                        group_by=args.group_by, trim=trim, lower_speed_ratio=lower_ratio)
    for line, why in cmp.dropped:
        print(f"coaxrotor validate: note: {args.data}, line {line}: {why}", file=sys.stderr)
    if args.json:
        def num(x):
            return None if not (isinstance(x, float) and math.isfinite(x)) else x

        obj = {"mode": cmp.mode, "group_by": cmp.group_by, "quantities": list(cmp.quantities),
               "points": [{"line": p.line, "group": p.group, "configuration": p.configuration,
                           "rotors_running": p.rotors_running, "rpm": p.rpm, "rpm_lower": num(p.rpm_lower),
                           "collective_upper_deg": num(p.collective_upper_deg),
                           "collective_lower_deg": num(p.collective_lower_deg),
                           "measured": {k: num(v) for k, v in p.measured.items()},
                           "model": {k: num(v) for k, v in p.model.items()},
                           "error": {k: num(v) for k, v in p.error.items()},
                           "converged": p.converged, "message": p.message} for p in cmp.points],
               "summary": [{"group": s.group, "quantity": s.quantity, "n": s.n, "rms_error": num(s.rms_error),
                            "max_abs_error": num(s.max_abs_error), "bias": num(s.bias)} for s in cmp.summary],
               "dropped": [{"line": ln, "reason": why} for ln, why in cmp.dropped]}
        print(json.dumps(obj, indent=1))
        return 0
    q = cmp.quantities
    print(f"{cmp.mode} comparison of {args.data} with {args.rotor} (errors: model / measured - 1; "
          f"groups: {cmp.group_by})")
    two_speeds = any(math.isfinite(p.rpm_lower) and p.rpm_lower != p.rpm for p in cmp.points)
    head = f"{'line':>5s} {'group':>22s} {'rpm':>8s}" + (f" {'rpm l':>8s}" if two_speeds else "") + \
        f" {'coll u':>7s} {'coll l':>7s}"
    for c in q:
        head += f" {c + ' meas':>17s} {c + ' model':>17s} {'err %':>7s}"
    print(head)
    for p in cmp.points:
        cells = f"{p.line:5d} {p.group:>22s} {p.rpm:8.1f}" + (f" {_fmt(p.rpm_lower, '8.1f')}" if two_speeds else "") + \
            f" {_fmt(p.collective_upper_deg, '7.2f')} {_fmt(p.collective_lower_deg, '7.2f')}"
        for c in q:
            if c in p.error:
                cells += f" {_fmt(p.measured[c], '17.5g')} {_fmt(p.model[c], '17.5g')} {_fmt(100 * p.error[c], '7.2f')}"
            else:
                cells += f" {_fmt(p.measured[c], '17.5g')} {'(trim target)':>17s} {'':>7s}"
        print(cells + ("" if p.converged else f"  ({p.message})"))
    print()
    for s in cmp.summary:
        where = "overall" if s.group == "overall" else s.group
        print(f"RMS {s.quantity} error {where}: {_fmt(100 * s.rms_error, '.2f')}% over {s.n} points "
              f"(max {_fmt(100 * s.max_abs_error, '.2f')}%, bias {_fmt(100 * s.bias, '+.2f')}%)")
    return 0


def cmd_validate(args) -> int:
    """`coaxrotor validate`: compare the model with measured points and print errors and RMS.

    Propeller-format files (J, CT, CP) go to :func:`coaxrotor.cli.propeller_command.validate`,
    test-stand files (or ``--mode``/``--group-by``/``--rpm``, or a single-rotor case) to
    :func:`cmd_validate_stand`; Harrington-format files (configuration, tip_speed_ft_s, CT, CP) are
    compared here: CP at the measured CT, RMS per configuration and rotors running.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed options: ``rotor``, ``data``, ``fidelity``, ``preset``, ``json`` (and ``mode``,
        ``group_by``, ``rpm`` for the test-stand path).

    Returns
    -------
    int
        Exit status 0 (a missing or malformed file, a bad ``--rotor``: exit status 2).
    """
    from ..io.measurements import read_measurements

    _check_data_file(args.data)
    fvm = getattr(args, "model", "bemt") == "fvm"
    if getattr(args, "fvm_quick", False) and not fvm:
        raise UserError("--fvm-quick: only with --model fvm")
    if _is_propeller_file(args.data):
        if fvm:
            raise UserError(f"--model fvm: {args.data} is propeller-format data (J, CT, CP); the free wake is "
                            "compared with Harrington-format data (configuration, tip_speed_ft_s, CT, CP)")
        from . import propeller_command

        return propeller_command.validate(args)
    if _use_stand_path(args):
        if fvm:
            raise UserError(f"--model fvm: {args.data} is test-stand data; the free wake is compared with "
                            "Harrington-format data (configuration, tip_speed_ft_s, CT, CP)")
        return cmd_validate_stand(args)
    skipped = []
    points = read_measurements(args.data, skipped=skipped)  # a bad file is rejected before the model is built
    builtin = args.rotor in BUILTIN_ROTORS
    if not builtin:
        p = Path(args.rotor)
        if not p.is_file():
            raise UserError(f"--rotor {args.rotor}: not a built-in rotor ({', '.join(BUILTIN_ROTORS)}) and no such case "
                            "file" + (" (a folder)" if p.is_dir() else ""))
        from ..io.case import load_case

        case = load_case(args.rotor, preset=args.preset)
        if case.kind != "coaxial":
            raise UserError(f"{args.rotor}: validate needs a coaxial case (case.type = \"coaxial\"); the single-rotor "
                            "points are run on its upper rotor alone")
    if skipped:
        lines = ", ".join(str(n) for n in skipped[:10]) + (", ..." if len(skipped) > 10 else "")
        print(f"coaxrotor validate: note: skipped {len(skipped)} of {len(skipped) + len(points)} row(s) of {args.data} "
              f"with CT <= 0 (line {lines}): a trim needs a positive thrust", file=sys.stderr)
    from ..analysis import compare_with_measurements
    from ..bemt.presets import bemt_preset

    if builtin:
        from ..cases import harrington as H

        model = H.harrington_rotor(int(args.rotor[-1]), args.fidelity)
        settings = bemt_preset(args.preset) if args.preset else H.bemt_settings(args.fidelity)
    else:
        model, settings = case.rotor, case.settings
    fvm_settings, fvm_progress = None, None
    if fvm:
        from ..fvm import FVMSettings
        from .fvm_command import fvm_settings_from_table

        if args.fvm_quick:
            fvm_settings = FVMSettings.quick()
        elif not builtin and "fvm" in case.raw:
            fvm_settings = fvm_settings_from_table(case.path, case.raw["fvm"])
        fvm_progress = _fvm_progress_bars(quiet=args.json)
    cmp = compare_with_measurements(model, points, settings,
                                    atmosphere=None if builtin else case.operating.atmosphere,
                                    model="fvm" if fvm else "bemt", fvm_settings=fvm_settings,
                                    fvm_progress=fvm_progress)
    if args.json:
        obj = {
            "points": [{"configuration": p.configuration, "rotors_running": p.rotors_running,
                        "tip_speed_ft_s": p.tip_speed_ft_s, "CT": p.CT, "CP_measured": p.CP_measured,
                        "CP_model": None if math.isnan(p.CP_model) else p.CP_model,
                        "error": None if math.isnan(p.relative_error) else p.relative_error,
                        "converged": p.converged, "message": p.message} for p in cmp.points],
            "summary": [{"configuration": s.configuration, "rotors_running": s.rotors_running,
                         "tip_speed_ft_s": s.tip_speed_ft_s, "n": s.n,
                         "rms_error": None if math.isnan(s.rms_error) else s.rms_error} for s in cmp.summary],
        }
        print(json.dumps(obj, indent=1))
        return 0
    if fvm:
        print("model: free-vortex wake" + (" (FVMSettings.quick(): coarse, not converged)" if args.fvm_quick else ""))
    print(f"{'configuration':>12s} {'running':>12s} {'tip ft/s':>8s} {'CT':>10s} {'CP meas':>11s} {'CP model':>11s} {'error %':>8s}")
    for p in cmp.points:
        print(f"{p.configuration:>12s} {p.rotors_running:>12s} {p.tip_speed_ft_s:8.1f} {p.CT:10.6f} {p.CP_measured:11.4e} "
              f"{p.CP_model:11.4e} {100 * p.relative_error:8.2f}" + ("" if p.converged else f"  ({p.message})"))
    print()
    # one group per configuration and rotors running, whatever the number of tip speeds (an rpm sweep
    # is one test); the tip speeds of each group are listed
    groups = {}
    for p in cmp.points:
        groups.setdefault((p.configuration, p.rotors_running), []).append(p)
    for (conf, running), pts in groups.items():
        e = [p.relative_error for p in pts if p.converged and math.isfinite(p.relative_error)]
        speeds = sorted({p.tip_speed_ft_s for p in pts})
        at = f"{speeds[0]:g} ft/s" if len(speeds) == 1 else f"{speeds[0]:g}-{speeds[-1]:g} ft/s ({len(speeds)} speeds)"
        rms = 100 * math.sqrt(sum(x * x for x in e) / len(e)) if e else math.nan
        print(f"RMS CP error {conf} ({running}) at {at}: {rms:.2f}% over {len(e)} points")
    errs = [p.relative_error for p in cmp.points if p.converged and math.isfinite(p.relative_error)]
    if errs:
        print(f"RMS CP error overall: {100 * math.sqrt(sum(e * e for e in errs) / len(errs)):.2f}% over "
              f"{len(errs)} points")
    return 0


def _fvm_progress_bars(quiet: bool):
    """The ``fvm_progress`` of :func:`coaxrotor.analysis.compare_with_measurements` for ``validate
    --model fvm``: one progress bar (stderr) per configuration's free-wake sweep, or one line each
    where ``quiet`` (``--json``)."""
    from tqdm import tqdm

    def start(label, n_points):
        print(f"coaxrotor validate: free wake, {label}: {n_points} point(s)", file=sys.stderr)
        if quiet:
            return None
        return progress_bar_callback(tqdm(total=1000, desc=label, unit="",
                                          bar_format="{desc}: {percentage:3.0f}%|{bar}| {postfix}", file=sys.stderr))

    return start


def cmd_presets(args) -> int:
    """`coaxrotor presets`: print the named BEMT physics presets.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed options (none read).

    Returns
    -------
    int
        Exit status 0.
    """
    from ..bemt.presets import describe_presets

    print(describe_presets())
    return 0


# ---------------------------------------------------------------------------------------------
def build_parser() -> argparse.ArgumentParser:
    """The ``coaxrotor`` argument parser with every subcommand (each sets ``func`` to its command).

    Returns
    -------
    argparse.ArgumentParser
        The parser.
    """
    p = argparse.ArgumentParser(prog="coaxrotor", description="Coaxial rotor aerodynamics: momentum theory, BEMT, "
                                "trims and metrics (Leishman & Ananthan 2006).")
    from .. import __version__
    from ..bemt.presets import FIDELITIES, PRESETS

    preset_help = "BEMT physics preset (" + ", ".join(PRESETS) + "; `coaxrotor presets` describes them)"
    p.add_argument("--version", action="version", version=f"coaxrotor {__version__}")
    sub = p.add_subparsers(dest="command", required=True)
    r = sub.add_parser("reproduce", help="write the paper's tables and figures, validation table and an index page")
    r.add_argument("--out", default="reproduce_out", help="output folder (default: reproduce_out)")
    r.add_argument("--full", action="store_true", help="longer, finer runs of the expensive studies")
    r.set_defaults(func=cmd_reproduce)
    i = sub.add_parser("init", help="write an annotated example case file (Harrington rotor 1 coaxial)")
    i.add_argument("path", nargs="?", default="case.toml")
    i.add_argument("--force", action="store_true", help="overwrite an existing file")
    i.set_defaults(func=cmd_init)
    u = sub.add_parser("run", help="run a case file: one point or a sweep, print a table, write CSV")
    u.add_argument("case")
    u.add_argument("--out", help="output folder (default: the case file's name without .toml)")
    u.add_argument("--preset", choices=tuple(PRESETS), metavar="NAME",
                   help=preset_help + ": replaces the case file's solver.preset; its other [solver] keys still apply")
    u.add_argument("--spanwise-limit", type=int, default=None, metavar="N",
                   help=f"write spanwise.csv (and the spanwise arrays of sweep.nc) only for runs of at most N points "
                        f"(default {SPANWISE_LIMIT}; large sweeps write the totals only)")
    u.add_argument("--quiet", action="store_true", help="no progress bar (shown for sweeps of "
                   f"{PROGRESS_MIN_POINTS} points or more)")
    u.set_defaults(func=cmd_run)
    v = sub.add_parser("validate", help="compare the model with measured CT-CP points (rotor or propeller format)")
    v.add_argument("--rotor", required=True,
                   help="harrington-1, harrington-2 or a case file (coaxial) for rotor-format data; for propeller-format "
                        "data a built-in propeller (apc10x7sf, apc4.2x4, naca658, naca658-<angle>deg) or a single-rotor case")
    v.add_argument("--data", required=True,
                   help="CSV with configuration, tip_speed_ft_s, CT, CP (rotor format, rotorcraft coefficients) or with "
                        "J, CT, CP, rpm (propeller format: CT = T/(rho n^2 D^4), CP = P/(rho n^3 D^5)); '#' comments allowed")
    v.add_argument("--fidelity", default="best", choices=FIDELITIES,
                   help="for the built-in rotors and propellers: the blade model and BEMT preset (default: best)")
    v.add_argument("--preset", choices=tuple(PRESETS), metavar="NAME",
                   help=preset_help + ": the BEMT settings in place of the fidelity's (the fidelity still picks the "
                        "built-in blade model) or of a case file's solver.preset")
    v.add_argument("--json", action="store_true", help="print one JSON object")
    v.add_argument("--mode", choices=("fixed-pitch", "trimmed"), default=None,
                   help="test-stand data (per-rotor thrust_upper_N, torque_lower_Nm, power_W, CT_upper, CQ_lower, ...): "
                        "fixed-pitch solves each row at its rpm and collectives (columns collective_deg, "
                        "collective_upper_deg, collective_lower_deg, or the case's run.collective_deg); trimmed trims "
                        "to the row's thrust (default: fixed-pitch where collectives are given)")
    v.add_argument("--group-by", default=None, metavar="COLUMN",
                   help="group the RMS errors by this column of the data file (default: configuration and rotors "
                        "running)")
    v.add_argument("--rpm", type=float, default=None,
                   help="rotor speed [rpm] of data without an rpm column (default: the case file's [operating] speed)")
    v.add_argument("--model", choices=("bemt", "fvm"), default="bemt",
                   help="the model compared: bemt (default) or fvm, the free-vortex wake trimmed to each measured "
                        "thrust (Harrington-format data; a case file's [fvm] table sets it up, otherwise the "
                        "converged defaults: minutes per point)")
    v.add_argument("--fvm-quick", action="store_true",
                   help="with --model fvm: the coarse, not converged FVMSettings.quick() (seconds per point)")
    v.set_defaults(func=cmd_validate)
    s = sub.add_parser("presets", help="list the named BEMT physics presets (case files: [solver] preset = NAME)")
    s.set_defaults(func=cmd_presets)
    for module in (fvm_command, design_command, sweep_command):  # each registers its subcommand
        module.add_parser(sub)
    return p


def _one_line(e) -> str:
    return " ".join(str(e).split())


def main(argv=None) -> int:
    """Run the ``coaxrotor`` command: parse ``argv`` and call the subcommand.

    Parameters
    ----------
    argv : list of str, optional
        The arguments (None: ``sys.argv[1:]``).

    Returns
    -------
    int
        Exit status: the command's (0, or 1 for an infeasible design), 2 for an error the user can
        fix (one line on stderr), 130 on Ctrl-C.
    """
    from ..io.case import CaseError
    from ..io.measurements import DataFileError

    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return int(args.func(args) or 0)
    except (UserError, CaseError, DataFileError, InputError) as e:
        print(f"coaxrotor {args.command}: error: {_one_line(e)}", file=sys.stderr)
        return EXIT_USAGE
    except OSError as e:
        print(f"coaxrotor {args.command}: error: {_one_line(e)}", file=sys.stderr)
        return EXIT_USAGE
    except KeyboardInterrupt:
        print(f"coaxrotor {args.command}: interrupted; no output written for the unfinished set", file=sys.stderr)
        return EXIT_INTERRUPTED


def _terminate(signum, frame):  # SIGTERM: unwind like Ctrl-C, so temporaries are removed
    _INTERRUPTED.append(signum)
    raise SystemExit(128 + signum)


_INTERRUPTED = []  # set by the console script's SIGINT/SIGTERM handlers


def _interrupt(signum, frame):  # SIGINT: note it, then unwind as Python's default handler does
    _INTERRUPTED.append(signum)
    raise KeyboardInterrupt


def _quiet_interrupt_in_finalizer(unraisable, default=sys.unraisablehook):
    """``sys.unraisablehook`` of the console script: once Ctrl-C (or SIGTERM) has arrived, an
    exception in a finalizer (e.g. llvmlite's ``__del__`` of an object the interrupt left half
    built while numba compiled) is part of that interruption, which :func:`main` reports in its one
    line, not a second traceback; anything else goes to the default hook."""
    if _INTERRUPTED or isinstance(unraisable.exc_value, (KeyboardInterrupt, SystemExit)):
        return
    default(unraisable)


def entry_point():  # console script
    """The console script: :func:`main` with SIGTERM unwinding like Ctrl-C (exit status 143); exits the process."""
    import signal

    sys.unraisablehook = _quiet_interrupt_in_finalizer
    try:
        signal.signal(signal.SIGINT, _interrupt)
        signal.signal(signal.SIGTERM, _terminate)
    except (ValueError, OSError, AttributeError):  # pragma: no cover - not the main thread / platform
        pass
    sys.exit(main())
