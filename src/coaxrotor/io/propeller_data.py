"""Measured propeller data: packaged measurements, the shared reference folder, and readers.

The measured data of the propeller validation (the UIUC propeller database runs of the APC 10x7 SF
and 4.2x4, NACA Report 658's propeller 5868-9 and their geometries) ship with the package, in
``coaxrotor/data/propellers/``, each file with its source lines unchanged (:data:`PACKAGED`): an
installed wheel reproduces the propeller validation and figures. Model predictions of other
projects (and second-hand curves) are not packaged: they stay in ``shared/validation/reference/``
beside the repository, read only by optional comparisons. :func:`reference_file` returns the
packaged copy of a packaged name, else looks in :func:`reference_dir` (environment variable
``COAXROTOR_REFERENCE_DIR`` first, then ``<repo>/../shared/validation/reference`` and
``<repo>/shared/validation/reference`` for the source checkout, then the same beside the working
directory) and returns None (or raises) when it is absent, so callers can skip cleanly.

Readers return plain frozen records in the propeller convention (J, CT_prop, CP_prop, rpm); file
problems raise :class:`coaxrotor.io.measurements.DataFileError` naming the file, the row and the
problem. The generic :func:`read_propeller_measurements` accepts any CSV with the columns J, CT,
CP and rpm (``rpm_nominal`` and ``RPM`` are accepted for rpm), '#' comment lines, and optional
``eta``, ``beta075_deg`` (blade angle at 0.75R) and ``uiuc_file`` (run name) columns.
"""

from __future__ import annotations

import csv
import math
import os
from dataclasses import dataclass
from pathlib import Path

from ..propeller.validation import MeasuredPropellerPoint
from .measurements import DataFileError, read_text_lines

ENV_VAR = "COAXROTOR_REFERENCE_DIR"

# file names in shared/validation/reference (see its README)
UIUC_APC10X7SF_AXIAL = "uiuc_apc10x7sf_axial_ct_cp.csv"
UIUC_APC10X7SF_GEOMETRY = "uiuc_apc10x7sf_geometry.csv"
UIUC_APC10X7SF_STATIC = "uiuc_apc10x7sf_static_ct_cp.csv"
UIUC_APC42X4_AXIAL = "uiuc_apc4.2x4_axial_ct_cp.csv"
UIUC_APC42X4_GEOMETRY = "uiuc_apc4.2x4_geometry.csv"
NACA658_DATA = "naca658_5868-9_3blade_ct_cp_pyavia.csv"
NACA658_GEOMETRY = "naca658_5868-9_geometry_pyavia.csv"
NACA747_CURVES = "biermann_hartman_naca747_via_leishman2008_oort.csv"
APC10X7E_DATA = "mccrink_gregory_apc10x7e_ct_cq_eta_flowunsteady.csv"
APC10X7E_CHORD = "flowunsteady_apc10x7_chorddist.csv"
APC10X7E_PITCH = "flowunsteady_apc10x7_pitchdist.csv"

RPM_COLUMNS = ("rpm", "rpm_nominal", "RPM")

# measured data packaged with their source lines (coaxrotor/data/propellers/)
PACKAGED = frozenset({
    UIUC_APC10X7SF_AXIAL, UIUC_APC10X7SF_GEOMETRY, UIUC_APC10X7SF_STATIC, UIUC_APC42X4_AXIAL,
    UIUC_APC42X4_GEOMETRY, "uiuc_apc4.2x4_static_ct_cp.csv", NACA658_DATA, NACA658_GEOMETRY,
})


def packaged_file(name: str) -> Path | None:
    """Return the packaged copy of a measured-data file, or None if ``name`` is not packaged.

    Parameters
    ----------
    name : str
        The file name (one of :data:`PACKAGED`).
    """
    if name not in PACKAGED:
        return None
    p = Path(__file__).resolve().parents[1] / "data" / "propellers" / name
    return p if p.is_file() else None


def _repo_root() -> Path:
    # src/coaxrotor/io/propeller_data.py -> parents[3] is the repository root
    return Path(__file__).resolve().parents[3]


def reference_dir(required: bool = False) -> Path | None:
    """Return the shared reference-data folder, or None if absent.

    Looked for in ``$COAXROTOR_REFERENCE_DIR`` (:data:`ENV_VAR`), then beside the source checkout,
    then beside the working directory.

    Parameters
    ----------
    required : bool, optional
        Raise FileNotFoundError instead of returning None (default False).
    """
    candidates = []
    env = os.environ.get(ENV_VAR)
    if env:
        candidates.append(Path(env))
    # beside the source checkout (editable installs), then beside the working directory (an
    # installed package run from the repository root, as in CI)
    for root in (_repo_root(), Path.cwd()):
        candidates += [root.parent / "shared" / "validation" / "reference", root / "shared" / "validation" / "reference"]
    for c in candidates:
        if c.is_dir():
            return c
    if required:
        raise FileNotFoundError(
            "the shared validation data (shared/validation/reference) were not found beside the repository; "
            f"set {ENV_VAR} to their folder")
    return None


def reference_file(name: str, required: bool = True) -> Path | None:
    """Return the path of one reference file: the packaged copy of measured data, else the shared folder's file.

    Parameters
    ----------
    name : str
        The file name.
    required : bool, optional
        Raise FileNotFoundError when absent (default True); False returns None.

    Returns
    -------
    pathlib.Path or None
    """
    packaged = packaged_file(name)
    if packaged is not None:
        return packaged
    d = reference_dir(required=required)
    if d is None:
        return None
    p = d / name
    if not p.is_file():
        if required:
            raise FileNotFoundError(f"{p}: shared reference file not found")
        return None
    return p


def read_rows(path) -> tuple[list[str], list[tuple[int, dict]]]:
    """Read a CSV with '#' comment lines (:class:`DataFileError` naming the line for a malformed row).

    Parameters
    ----------
    path : str or os.PathLike
        The CSV file ('#' comment lines allowed).

    Returns
    -------
    tuple
        ``(header, [(line number, row dict)])``, the values as stripped text.
    """
    path = Path(path)
    lines = read_text_lines(path)
    if not lines:
        raise DataFileError(f"{path}: no header line and no data")
    rows = list(csv.reader([ln for _, ln in lines]))
    header = [h.strip() for h in rows[0]]
    out = []
    for (lineno, _), row in zip(lines[1:], rows[1:]):
        if len(row) != len(header):
            raise DataFileError(f"{path}, line {lineno}: {len(row)} values where the header has {len(header)}")
        out.append((lineno, {h: v.strip() for h, v in zip(header, row)}))
    return header, out


def _num(path, lineno, row, col) -> float:
    try:
        v = float(row[col])
    except ValueError:
        raise DataFileError(f"{path}, line {lineno}: column {col} = {row[col]!r} is not a number") from None
    if not math.isfinite(v):
        raise DataFileError(f"{path}, line {lineno}: column {col} = {row[col]!r} is not finite")
    return v


def is_propeller_header(columns) -> bool:
    """Return whether ``columns`` is a propeller-format header (J, CT, CP and an rpm column).

    Parameters
    ----------
    columns : iterable of str
        The header's column names.
    """
    cols = {c.strip() for c in columns}
    return {"J", "CT", "CP"} <= cols and any(c in cols for c in RPM_COLUMNS)


def read_propeller_measurements(path) -> list[MeasuredPropellerPoint]:
    """Read the points of a propeller-format CSV (columns J, CT, CP, rpm; see the module docstring).

    Groups: the ``uiuc_file`` column if present (one UIUC run each), else ``beta075_deg`` (one blade
    angle each, e.g. NACA Report 658), else the rpm value. CT and CP are in the propeller convention.

    Parameters
    ----------
    path : str or os.PathLike
        The CSV file ('#' comment lines allowed).

    Returns
    -------
    list of MeasuredPropellerPoint
    """
    header, rows = read_rows(path)
    if not is_propeller_header(header):
        raise DataFileError(f"{path}: expected the columns J, CT, CP and rpm (found {', '.join(header)})")
    rpm_col = next(c for c in RPM_COLUMNS if c in header)
    pts = []
    for lineno, row in rows:
        J = _num(path, lineno, row, "J")
        ct = _num(path, lineno, row, "CT")
        cp = _num(path, lineno, row, "CP")
        rpm = _num(path, lineno, row, rpm_col)
        if rpm <= 0:
            raise DataFileError(f"{path}, line {lineno}: {rpm_col} = {rpm:g} must be positive")
        if J < 0:
            raise DataFileError(f"{path}, line {lineno}: J = {J:g} must be >= 0 (axial flight, propeller mode)")
        beta = math.radians(_num(path, lineno, row, "beta075_deg")) if "beta075_deg" in header else math.nan
        eta = _num(path, lineno, row, "eta") if "eta" in header and row["eta"] != "" else math.nan
        if "uiuc_file" in header:
            group = f"{row['uiuc_file']} ({rpm:g} rpm)"
        elif "beta075_deg" in header:
            group = f"beta={row['beta075_deg']}deg"
        else:
            group = f"rpm={rpm:g}"
        pts.append(MeasuredPropellerPoint(J, ct, cp, rpm, group, beta, eta, lineno))
    if not pts:
        raise DataFileError(f"{path}: a header but no data rows")
    return pts


@dataclass(frozen=True)
class BladeTable:
    """A blade description read from a reference file.

    Parameters
    ----------
    r : tuple of float
        Stations r/R [-].
    chord_over_radius : tuple of float
        chord / R [-] at each station.
    beta : tuple of float
        Blade angle [rad] at each station.
    thickness_ratio : tuple of float or None
        t/c [-] at each station, if given.
    radius : float
        Tip radius R [m].
    n_blades : int
        Number of blades.
    source : str
        The file read.
    """

    r: tuple
    chord_over_radius: tuple
    beta: tuple
    thickness_ratio: tuple | None
    radius: float
    n_blades: int
    source: str


def read_uiuc_geometry(path, diameter: float, n_blades: int = 2) -> BladeTable:
    """Read a UIUC geometry file (columns r_R, c_R, beta_deg).

    Parameters
    ----------
    path : str or os.PathLike
        The CSV file ('#' comment lines allowed).
    diameter : float
        Propeller diameter D [m] (the file gives none).
    n_blades : int, optional
        Number of blades (default 2).

    Returns
    -------
    BladeTable
    """
    header, rows = read_rows(path)
    for c in ("r_R", "c_R", "beta_deg"):
        if c not in header:
            raise DataFileError(f"{path}: missing column {c}")
    r = tuple(_num(path, n, row, "r_R") for n, row in rows)
    c = tuple(_num(path, n, row, "c_R") for n, row in rows)
    b = tuple(math.radians(_num(path, n, row, "beta_deg")) for n, row in rows)
    return BladeTable(r, c, b, None, 0.5 * diameter, n_blades, str(path))


def read_naca658_geometry(path) -> BladeTable:
    """Read NACA Report 658 propeller 5868-9's geometry.

    Columns r_ft, chord_ft, thickness_ft, beta_r_deg; R = 5 ft, 3 blades.

    ``beta`` is the local blade angle minus the angle at 0.75R.

    Parameters
    ----------
    path : str or os.PathLike
        The CSV file ('#' comment lines allowed).

    Returns
    -------
    BladeTable
    """
    header, rows = read_rows(path)
    for col in ("r_ft", "chord_ft", "thickness_ft", "beta_r_deg"):
        if col not in header:
            raise DataFileError(f"{path}: missing column {col}")
    R_ft = 5.0
    r = tuple(_num(path, n, row, "r_ft") / R_ft for n, row in rows)
    c = tuple(_num(path, n, row, "chord_ft") / R_ft for n, row in rows)
    t = tuple(_num(path, n, row, "thickness_ft") / _num(path, n, row, "chord_ft") for n, row in rows)
    b = tuple(math.radians(_num(path, n, row, "beta_r_deg")) for n, row in rows)
    return BladeTable(r, c, b, t, R_ft * 0.3048, 3, str(path))


def read_two_column(path, xcol: str, ycol: str) -> tuple[tuple, tuple]:
    """Return two columns of a CSV as tuples of numbers.

    Parameters
    ----------
    path : str or os.PathLike
        The CSV file ('#' comment lines allowed).
    xcol : str
        First column's name.
    ycol : str
        Second column's name.

    Returns
    -------
    tuple of (tuple, tuple)
        The x and y values.
    """
    header, rows = read_rows(path)
    for col in (xcol, ycol):
        if col not in header:
            raise DataFileError(f"{path}: missing column {col}")
    return (tuple(_num(path, n, row, xcol) for n, row in rows), tuple(_num(path, n, row, ycol) for n, row in rows))


@dataclass(frozen=True)
class CurvePoint:
    """A point of a digitised curve: configuration, quantity, curve index (-1 if unknown), x, y."""

    configuration: str
    quantity: str
    curve: int
    x: float
    y: float


def read_naca747_curves(path) -> list[CurvePoint]:
    """Read the second-hand NACA Report 747 curves (x = V/(Omega R), y = CT/sigma or CP/sigma).

    Parameters
    ----------
    path : str or os.PathLike
        The CSV file ('#' comment lines allowed).

    Returns
    -------
    list of CurvePoint
    """
    header, rows = read_rows(path)
    for col in ("configuration", "quantity", "curve_guess", "V_over_OmegaR", "value"):
        if col not in header:
            raise DataFileError(f"{path}: missing column {col}")
    out = []
    for n, row in rows:
        cg = row["curve_guess"]
        out.append(CurvePoint(row["configuration"], row["quantity"], int(cg) if cg not in ("", None) else -1,
                              _num(path, n, row, "V_over_OmegaR"), _num(path, n, row, "value")))
    return out


def read_quantity_curves(path) -> dict[str, tuple[tuple, tuple]]:
    """Read files with columns quantity, J, value (McCrink & Gregory APC 10x7E).

    Parameters
    ----------
    path : str or os.PathLike
        The CSV file ('#' comment lines allowed).

    Returns
    -------
    dict
        quantity -> (J values, values).
    """
    header, rows = read_rows(path)
    for col in ("quantity", "J", "value"):
        if col not in header:
            raise DataFileError(f"{path}: missing column {col}")
    out: dict[str, tuple[list, list]] = {}
    for n, row in rows:
        xs, ys = out.setdefault(row["quantity"], ([], []))
        xs.append(_num(path, n, row, "J"))
        ys.append(_num(path, n, row, "value"))
    return {k: (tuple(v[0]), tuple(v[1])) for k, v in out.items()}
