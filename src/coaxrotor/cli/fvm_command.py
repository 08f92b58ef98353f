"""`coaxrotor fvm CASE.toml`: free-vortex wake runs of a case file, with a progress bar.

The case file is the one `coaxrotor run` reads (see `coaxrotor init`); an optional ``[fvm]`` table
sets :class:`coaxrotor.fvm.FVMSettings` fields (angles with a ``_deg`` suffix, e.g.
``azimuth_step_deg = 10``). Mode "thrust" trims to each CT (torque balance for a coaxial);
mode "collective" runs the fixed collectives. Writes points.csv, spanwise.csv and the final wake of
each point as VTK PolyData (wake_<point>.vtp) for ParaView.
"""

from __future__ import annotations

import math
from pathlib import Path

# problem size of a free-wake run: wake markers held at once (the geometry is stored several times
# over by the integrators, and the Biot-Savart cost per step grows with its square)
MAX_WAKE_MARKERS = 500_000
BYTES_PER_MARKER = 3 * 8  # x, y, z doubles


def _deg_expected(expected: str) -> str:
    """An InputError's expectation with the radian numbers in it quoted in degrees."""
    import re

    def conv(m):
        return f"{math.degrees(float(m.group(0))):.6g}"

    return re.sub(r"(?<![\w.])-?\d+(\.\d+)?(e[-+]?\d+)?(?![\w.])", conv, expected) + " deg"


def _user_key(table: dict, name: str) -> str:
    """The key of the [fvm] table that gave the FVMSettings field ``name``."""
    for k in (name, name + "_deg"):
        if k in table:
            return k
    return name


def fvm_settings_from_table(path: str, table: dict):
    """FVMSettings from a case file's [fvm] table (:meth:`FVMSettings.from_mapping`); errors as one
    line naming the file and the key as the user wrote it (angles given in degrees quoted in
    degrees), and a conflict with a default the user did not write says so.

    Parameters
    ----------
    path : str
        The case file (named in the errors).
    table : dict
        The case file's ``[fvm]`` table (keys as the user wrote them; ``quick`` is accepted).

    Returns
    -------
    FVMSettings
        The free-wake settings (CaseError on a bad key or value).
    """
    from .._validation import InputError
    from ..fvm import FVMSettings
    from ..io.case import CaseError, _err, _field_types, check_setting_types

    if not isinstance(table, dict):
        raise CaseError(f"{path}: fvm = {table!r}: expected a table ([fvm] with keys)")
    types = _field_types(FVMSettings)
    for k, v in table.items():
        if k == "quick":
            if not isinstance(v, bool):
                raise _err(path, "fvm.quick", v, "true or false")
            continue
        name = k[:-4] if k.endswith("_deg") and k[:-4] in FVMSettings.ANGLE_FIELDS else k
        if name == "collective_limits":
            if not isinstance(v, list) or len(v) != 2 or any(isinstance(x, bool) or not isinstance(x, (int, float))
                                                               for x in v):
                raise _err(path, f"fvm.{k}", v, "[min, max]" + (" in deg" if k.endswith("_deg") else " in rad"))
            continue
    check_setting_types(path, "fvm.", {k: v for k, v in table.items() if k != "quick" and
                                       not k.startswith("collective_limits")}, types)
    for k, v in table.items():
        if k in ("max_revolutions", "min_revolutions") and v > 10_000:  # the wake length: check_fvm_size
            raise _err(path, f"fvm.{k}", v, "at most 10,000 revolutions")
    try:
        return FVMSettings.from_mapping(table)
    except InputError as e:
        user = _user_key(table, e.field)
        if user not in table and e.field in ("free_wake_revolutions", "max_revolutions", "min_revolutions"):
            # a default the user did not write conflicts with a key the user did write
            default = getattr(FVMSettings.quick() if table.get("quick") else FVMSettings(), e.field)
            if default is None:  # min_revolutions: automatic, the wake's flush-through time
                default = "auto (the wake's flush-through time)"
            culprit = {"free_wake_revolutions": "wake_revolutions", "max_revolutions": "min_revolutions",
                       "min_revolutions": "max_revolutions"}[e.field]
            if culprit in table:
                raise CaseError(f"{path}: fvm.{culprit} = {table[culprit]!r} conflicts with the default "
                                f"{e.field} = {default if isinstance(default, str) else repr(default)}: expected {e.field} {e.expected.replace('a number ', '')}; "
                                f"set fvm.{e.field} too") from None
        if user.endswith("_deg"):
            raise CaseError(f"{path}: fvm.{user} = {table[user]!r}: expected {_deg_expected(e.expected)}") from None
        value = table.get(user, e.value)
        raise CaseError(f"{path}: fvm.{user} = {value!r}: expected {e.expected}") from None
    except (TypeError, ValueError) as e:
        raise CaseError(f"{path}: fvm: {e}") from None


def check_fvm_size(path: str, case, settings, table: dict):
    """Reject a free-wake problem too large to hold (estimated before anything is allocated).

    The wake may hold at most :data:`MAX_WAKE_MARKERS` markers: (blades x (trailed filaments + 1)) x
    (steps per revolution x wake revolutions + 1).

    Parameters
    ----------
    path : str
        The case file (named in the error).
    case : Case
        The loaded case (its rotor(s) give the blade counts).
    settings : FVMSettings
        The free-wake settings.
    table : dict
        The case file's ``[fvm]`` table (the error names the key the user wrote).

    Raises
    ------
    CaseError
        When the wake would be too large.
    """
    from ..io.case import CaseError

    rotors = [case.rotor.upper, case.rotor.lower] if case.kind == "coaxial" else [case.rotor]
    filaments = sum(r.n_blades for r in rotors) * (settings.trailed_filaments + 1)  # + the root vortex
    per_filament = settings.steps_per_revolution * settings.wake_revolutions + 1
    markers = int(filaments * per_filament)
    if markers > MAX_WAKE_MARKERS:
        key = next((k for k in ("wake_revolutions", "azimuth_step_deg", "azimuth_step", "trailed_filaments")
                    if k in table), "wake_revolutions")
        gib = markers * BYTES_PER_MARKER / 2**30
        raise CaseError(f"{path}: fvm.{key} = {table.get(key, getattr(settings, key, ''))!r}: the wake would hold "
                        f"{markers:,} markers ({filaments} filaments x {per_filament:,.0f}; {gib:.2g} GiB per copy of "
                        f"its geometry): expected at most {MAX_WAKE_MARKERS:,} (fewer wake_revolutions or a larger "
                        "azimuth step)")


def cmd_fvm(args) -> int:
    """`coaxrotor fvm`: free-vortex wake run of every point of a case file, with a progress bar per point.

    Trims to each CT (mode "thrust") or runs the fixed collectives; prints one line per point and
    writes points.csv, spanwise.csv and (unless ``--no-vtk``) wake_<point>.vtp with a run.json manifest.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed options: ``case``, ``out`` (default ``<case>_fvm``), ``azimuth_step_deg``
        (overrides the case's step, 0.5-30 deg), ``no_vtk`` and ``quiet``.

    Returns
    -------
    int
        Exit status 0 (also when a point did not converge: see its message). Errors the user can fix raise (UserError, CaseError, ...) and :func:`coaxrotor.cli.main.main` turns them into exit status 2.
    """
    from tqdm import tqdm

    from ..fvm import solve_fvm, trim_fvm
    from ..fvm.export import write_wake_vtk
    from ..io.case import CaseError, load_case
    from ..io.writers import OutputSet, csv_text, provenance_lines
    from .common import output_folder, progress_bar_callback
    from dataclasses import replace

    case = load_case(args.case)
    table = case.raw.get("fvm", {})
    settings = fvm_settings_from_table(case.path, table)
    if args.azimuth_step_deg is not None:
        if not 0.5 <= args.azimuth_step_deg <= 30.0:
            raise CaseError(f"--azimuth-step-deg {args.azimuth_step_deg:g}: expected a value in [0.5, 30] deg")
        settings = replace(settings, azimuth_step=math.radians(args.azimuth_step_deg))
    check_fvm_size(case.path, case, settings, table)
    out = output_folder(args.out, case.path, "_fvm")
    coax = case.kind == "coaxial"
    spec = case.run
    jobs = ([("thrust", ct) for ct in spec.CT] if spec.mode == "thrust"
            else [("collective", (cu, cl) if coax else cu) for cu, cl in zip(spec.collective, spec.collective_lower)])
    results = []
    for i, (kind, value) in enumerate(jobs):
        label = f"point {i + 1}/{len(jobs)}"
        with tqdm(total=1000, desc=label, unit="", bar_format="{desc}: {percentage:3.0f}%|{bar}| {postfix}",
                  disable=args.quiet) as bar:
            progress = progress_bar_callback(bar)
            if kind == "thrust":
                res = trim_fvm(case.rotor, case.operating, value, settings, progress=progress)
            else:
                res = solve_fvm(case.rotor, case.operating, value, settings, progress=progress)
        results.append(res)
    header = ["point", "converged", "CT", "CP", "CT_upper", "CT_lower", "CP_upper", "CP_lower",
              "collective_upper_deg", "collective_lower_deg", "wake_contraction", "revolutions", "message"]
    rows, srows = [], []
    for i, r in enumerate(results):
        up = r.rotors[0]
        lo = r.rotors[1] if len(r.rotors) > 1 else None
        rows.append([i, r.converged, r.CT, r.CP, up.CT, lo.CT if lo else math.nan, up.CP, lo.CP if lo else math.nan,
                     math.degrees(up.collective), math.degrees(lo.collective) if lo else math.nan,
                     r.wake_contraction, r.n_iterations, r.message])
        for name, rr in zip(("upper", "lower") if coax else ("single",), r.rotors):
            for j in range(rr.r.size):
                srows.append([i, name, rr.r[j], rr.inflow[j], rr.dCT_dr[j], rr.dCQ_dr[j], rr.cl[j], rr.alpha[j],
                              rr.circulation[j]])
    print(f"{case.name} (free-vortex wake, {case.kind}, {spec.mode})")
    for row in rows:
        print(f"  point {row[0]}: converged={row[1]} CT={row[2]:.5f} CP={row[3]:.6f} "
              f"r_c={row[10]:.3f} revolutions={row[11]}  {row[12]}")
    prov = provenance_lines(Path(case.path).read_text(encoding="utf-8"))
    n_vtk = 0
    with OutputSet(out, "fvm", {"case": str(case.path), "points": len(results)}) as outputs:
        outputs.add_text("points.csv", csv_text(header, rows, prov))
        outputs.add_text("spanwise.csv", csv_text(["point", "rotor", "r", "inflow_ratio", "dCT_dr", "dCQ_dr", "cl",
                                                   "alpha", "circulation"], srows, prov))
        if not args.no_vtk:
            for i, r in enumerate(results):
                if r.wake is not None:
                    outputs.add_file(f"wake_{i}.vtp", lambda tmp, w=r.wake: write_wake_vtk(w, tmp))
                    n_vtk += 1
        outputs.commit()
    print(f"wrote {out / 'points.csv'}, {out / 'spanwise.csv'}" + (f", {n_vtk} VTK wake file(s)" if n_vtk else "")
          + f" and {out / 'run.json'} (the manifest)")
    return 0


def add_parser(sub):
    """Register the ``fvm`` subcommand.

    Parameters
    ----------
    sub : argparse._SubParsersAction
        The subparsers of the ``coaxrotor`` parser.
    """
    p = sub.add_parser("fvm", help="free-vortex wake run of a case file (trim or fixed collectives), with VTK wakes")
    p.add_argument("case")
    p.add_argument("--out", help="output folder (default: <case>_fvm)")
    p.add_argument("--azimuth-step-deg", type=float, default=None, help="override the azimuth step [deg]")
    p.add_argument("--no-vtk", action="store_true", help="do not write the wake geometry")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(func=cmd_fvm)
