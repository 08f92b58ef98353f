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

EXIT_USAGE = 2
EXIT_INTERRUPTED = 130
SPANWISE_LIMIT = 200  # `run` writes the spanwise table for at most this many points unless asked
PROGRESS_MIN_POINTS = 20  # `run` shows a progress bar for sweeps of at least this many points


class UserError(Exception):
    """An error to report in one line."""


# ---------------------------------------------------------------------------------------------
def cmd_reproduce(args) -> int:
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
    from ..io.case import TEMPLATE
    from ..io.writers import atomic_write_text

    path = Path(args.path)
    if path.exists() and not args.force:
        raise UserError(f"{path}: exists already (use --force to overwrite)")
    atomic_write_text(path, TEMPLATE)
    print(f"wrote {path}: Harrington rotor 1 coaxial; run it with `coaxrotor run {path}`")
    return 0


def progress_bar(total: int, desc: str, disable: bool = False):
    """The progress bar of the long commands (tqdm on stderr, as `coaxrotor fvm` shows it)."""
    from tqdm import tqdm

    return tqdm(total=total, desc=desc, unit="pt", file=sys.stderr, leave=False, disable=disable)


def _run_points(case, quiet: bool = False):
    from ..bemt import solve_coaxial, solve_rotor
    from ..bemt.solver import prepare_coaxial, prepare_rotor
    from ..trim import trim_coaxial, trim_rotor

    results = []
    spec = case.run
    if case.kind == "single":
        prep = prepare_rotor(case.rotor, case.settings)
        if spec.mode == "thrust":
            jobs = [lambda ct=ct: trim_rotor(prep, case.operating, ct, case.settings) for ct in spec.CT]
        else:
            jobs = [lambda c=c: solve_rotor(prep, case.operating, c, case.settings) for c in spec.collective]
    else:
        prep = prepare_coaxial(case.rotor, case.settings)
        if spec.mode == "thrust":
            jobs = [lambda ct=ct: trim_coaxial(prep, case.operating, ct, spec.trim, case.settings) for ct in spec.CT]
        else:
            jobs = [lambda cu=cu, cl=cl: solve_coaxial(prep, case.operating, cu, cl, case.settings)
                    for cu, cl in zip(spec.collective, spec.collective_lower)]
    with progress_bar(len(jobs), "points", disable=quiet or len(jobs) < PROGRESS_MIN_POINTS) as bar:
        for job in jobs:
            results.append(job())
            bar.update(1)
    return results


def _point_rows(case, results):
    from ..metrics import (
        composite_efficiency,
        figure_of_merit,
        figure_of_merit_coleman,
        figure_of_merit_thrust_sharing,
        propulsive_efficiency,
    )

    rows = []
    if case.kind == "single":
        header = ["point", "converged", "collective_deg", "CT", "CP", "CT_over_sigma", "FM", "eta_propulsive",
                  "CP_induced", "CP_profile", "thrust_N", "power_W", "message"]
        for i, r in enumerate(results):
            rows.append([i, r.converged, math.degrees(r.collective), r.CT, r.CP, r.blade_loading,
                         float(figure_of_merit(r.CT, r.CP)), float(propulsive_efficiency(r.CT, r.CP, r.climb_ratio)),
                         r.CP_induced, r.CP_profile, r.thrust, r.power, r.message])
    else:
        header = ["point", "converged", "collective_upper_deg", "collective_lower_deg", "CT", "CT_upper", "CT_lower",
                  "CP", "CP_upper", "CP_lower", "CQ_upper_minus_lower", "FM_coleman", "FM_thrust_sharing",
                  "eta_propulsive", "eta_composite", "thrust_N", "power_W", "message"]
        for i, r in enumerate(results):
            rows.append([i, r.converged, math.degrees(r.upper.collective), math.degrees(r.lower.collective), r.CT,
                         r.upper.CT, r.lower.CT, r.CP, r.upper.CP, r.lower.CP, r.torque_imbalance,
                         float(figure_of_merit_coleman(r.CT, r.CP)),
                         float(figure_of_merit_thrust_sharing(r.upper.CT, r.lower.CT, r.CP)),
                         float(propulsive_efficiency(r.CT, r.CP, r.climb_ratio)),
                         float(composite_efficiency(r.upper.CT, r.lower.CT, r.CP, r.climb_ratio)),
                         r.upper.thrust + r.lower.thrust, r.upper.power + r.lower.power, r.message])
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
    ds.attrs.update({"coaxrotor_version": __version__, "case": case_text,
                     "normalisation": "coefficients on one rotor's disk area; CP = CQ; angles in rad"})
    return ds


def _write_netcdf(path, ds):
    """Write the dataset to ``path`` (an OutputSet temporary)."""
    ds = ds.copy()
    ds["message"] = ds["message"].astype(str)
    ds.to_netcdf(path, engine="scipy")


def output_folder(args_out, case_path, suffix: str = "") -> Path:
    """The output folder (``--out`` or the case file's name without .toml, plus ``suffix``),
    checked before any computation."""
    from ..io.writers import check_output_folder

    p = Path(case_path)
    out = Path(args_out) if args_out else p.with_name(p.stem + suffix)
    return check_output_folder(out)


def cmd_run(args) -> int:
    from ..io.case import load_case
    from ..io.writers import OutputSet, csv_text, provenance_lines

    case = load_case(args.case, preset=args.preset)
    out = output_folder(args.out, case.path)
    limit = SPANWISE_LIMIT if args.spanwise_limit is None else args.spanwise_limit
    results = _run_points(case, quiet=args.quiet)
    header, rows = _point_rows(case, results)
    # table on stdout
    show = [h for h in header if h not in ("thrust_N", "power_W")]
    idx = [header.index(h) for h in show]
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
    with OutputSet(out, "run", {"case": str(case.path), "points": len(results)}) as outputs:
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


def _is_propeller_file(path) -> bool:
    """True for propeller-format measurement files (columns J, CT, CP and an rpm column)."""
    from ..propeller.reference import is_propeller_header

    try:
        with open(path, encoding="utf-8") as fh:
            for line in fh:
                if line.strip() and not line.lstrip().startswith("#"):
                    return is_propeller_header(line.split(","))
    except (OSError, UnicodeDecodeError):
        return False
    return False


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


def cmd_validate(args) -> int:
    from ..io.measurements import read_measurements

    _check_data_file(args.data)
    if _is_propeller_file(args.data):
        from . import propeller_command

        return propeller_command.validate(args)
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
        from ..data import harrington as H

        model = H.harrington_rotor(int(args.rotor[-1]), args.fidelity)
        settings = bemt_preset(args.preset) if args.preset else H.bemt_settings(args.fidelity)
    else:
        model, settings = case.rotor, case.settings
    cmp = compare_with_measurements(model, points, settings)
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
    print(f"{'configuration':>12s} {'running':>12s} {'tip ft/s':>8s} {'CT':>10s} {'CP meas':>11s} {'CP model':>11s} {'error %':>8s}")
    for p in cmp.points:
        print(f"{p.configuration:>12s} {p.rotors_running:>12s} {p.tip_speed_ft_s:8.1f} {p.CT:10.6f} {p.CP_measured:11.4e} "
              f"{p.CP_model:11.4e} {100 * p.relative_error:8.2f}" + ("" if p.converged else f"  ({p.message})"))
    print()
    for s in cmp.summary:
        print(f"RMS CP error {s.configuration} ({s.rotors_running}) at {s.tip_speed_ft_s:g} ft/s: "
              f"{100 * s.rms_error:.2f}% over {s.n} points")
    return 0


def cmd_presets(args) -> int:
    from ..bemt.presets import describe_presets

    print(describe_presets())
    return 0


# ---------------------------------------------------------------------------------------------
def build_parser() -> argparse.ArgumentParser:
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
    v.set_defaults(func=cmd_validate)
    s = sub.add_parser("presets", help="list the named BEMT physics presets (case files: [solver] preset = NAME)")
    s.set_defaults(func=cmd_presets)
    _add_optional_commands(sub)
    return p


OPTIONAL_COMMANDS = ("fvm_command", "design_command", "sweep_command")  # modules of this package providing add_parser(sub)


def _add_optional_commands(sub):
    """Subcommands contributed by other modules (free wake, design): each module
    ``coaxrotor.cli.<name>`` provides ``add_parser(subparsers)`` that registers its subcommand
    with ``set_defaults(func=...)``."""
    import importlib

    for name in OPTIONAL_COMMANDS:
        try:
            mod = importlib.import_module(f"{__package__}.{name}")
        except ModuleNotFoundError as e:
            if e.name == f"{__package__}.{name}":
                continue
            raise
        mod.add_parser(sub)


def _one_line(e) -> str:
    return " ".join(str(e).split())


def main(argv=None) -> int:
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
    raise SystemExit(128 + signum)


def entry_point():  # console script
    import signal

    try:
        signal.signal(signal.SIGTERM, _terminate)
    except (ValueError, OSError, AttributeError):  # pragma: no cover - not the main thread / platform
        pass
    sys.exit(main())
