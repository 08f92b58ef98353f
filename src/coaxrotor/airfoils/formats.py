"""Readers and writers of airfoil table files: C81, OpenFAST AeroDyn, XFOIL polars, CSV.

This is the only module of ``coaxrotor.airfoils`` that touches files. Every reader raises
:class:`AirfoilFileError` for a malformed file, naming the file, the line and the problem.

Why our own readers: the maintained Python options were checked. ``c81utils`` (PyPI) splits lines
on whitespace, so it misreads fixed-width C81 fields that run together ("-1.0255-0.994"), assumes a
continuation line from 9 Mach numbers on (9 fit on one line), and reports no line numbers;
OpenFAST's Python toolbox reads AeroDyn files through a generic input-file parser and is not on
PyPI under a stable name. The formats are small and fully specified below, so careful readers
with precise error messages are less code and less risk than a dependency.

C81 (the rotorcraft industry format; layout as documented in MBDyn's ``c81data.cc`` and used by
CAMRAD, RCAS, DUST): a header ``A30, 6I2`` (name; number of Mach numbers and angles for cl, cd,
cm), then for each coefficient a Mach line ``7X, 9F7.0`` (continued on further lines for more
than 9 Mach numbers) and one row per angle ``F7.0, 9F7.0`` with continuation lines
``7X, 9F7.0``. Angles in degrees, strictly increasing. Fields are fixed 7-character columns;
this reader also accepts whitespace-separated rows with the right count. Lines after the cm table
that start with ``#`` or ``!`` are comments (this writer puts the provenance there; other C81
readers stop after the cm table and never see them).

AeroDyn (OpenFAST AirfoilInfo v1.01): ``value keyword ! comment`` lines; ``NumTabs`` tables, each
with ``Re`` (millions), ``UserProp``/``Ctrl``, ``InclUAdata`` (and, if true, the unsteady
parameters), ``NumAlf`` and that many rows of alpha [deg], cl, cd[, cm[, cpmin]].

XFOIL polar save files (``PACC``; also XFLR5 exports): header with ``Mach = .. Re = .. e ..
Ncrit = ..``, a column line naming alpha, CL, CD, ..., CM, a dashed line, then rows. Only
fixed-Re, fixed-Mach polars (type 1) are accepted; rows are sorted by alpha (XFOIL appends
sweeps in run order) and a repeated angle keeps its last value.

CSV (this package's own multi-dimensional format): ``# key: value`` metadata lines (name,
source, thickness), then a header with ``alpha_deg, cl, cd`` and optionally ``cm, mach,
reynolds``.
"""

from __future__ import annotations

import csv
import io
import math
import re
from pathlib import Path
from typing import Iterable, Sequence

import numpy as np

from .base import SectionModel
from .tables import CoefficientTable, TabulatedSection


class AirfoilFileError(ValueError):
    """A malformed airfoil table file: ``path``, ``line`` (1-based, or None) and ``problem``."""

    def __init__(self, path, line, problem):
        self.path = str(path)
        self.line = line
        self.problem = problem
        where = f"{self.path}, line {line}" if line is not None else self.path
        super().__init__(f"{where}: {problem}")


def _read_lines(path) -> list[str]:
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8", errors="replace")
    except OSError as exc:
        raise AirfoilFileError(path, None, f"cannot be read ({exc.strerror or exc})") from None
    return text.splitlines()


def _float(tok: str) -> float:
    return float(tok.strip().replace("D", "E").replace("d", "e"))


# ================================================================================================
# C81
# ================================================================================================
C81_FIELD = 7
C81_PER_LINE = 9


def _c81_counts(line: str, path) -> tuple[str, list[int]]:
    fixed = line[30:42]
    try:
        counts = [int(fixed[2 * k : 2 * k + 2]) for k in range(6)]
        if len(fixed) == 12:
            return line[:30].rstrip(), counts
    except ValueError:
        pass
    toks = line.split()
    if toks and re.fullmatch(r"\d{12}", toks[-1]):
        t = toks[-1]
        return line[: line.rfind(t)].rstrip(), [int(t[2 * k : 2 * k + 2]) for k in range(6)]
    if len(toks) >= 6 and all(re.fullmatch(r"\d+", t) for t in toks[-6:]):
        name = line
        for t in reversed(toks[-6:]):
            name = name[: name.rfind(t)]
        return name.rstrip(), [int(t) for t in toks[-6:]]
    raise AirfoilFileError(
        path, 1, "C81 header must hold the name in columns 1-30 and six 2-digit counts "
        f"(NML NAL NMD NAD NMM NAM) in columns 31-42; found {line!r}"
    )


def _c81_fields(line: str, n: int, first_row: bool, path, lineno: int, what: str) -> list[float]:
    """n numbers from one C81 line (fixed 7-column fields, or whitespace-separated)."""
    toks = line.split()
    if len(toks) == n:
        try:
            return [_float(t) for t in toks]
        except ValueError:
            pass
    out = []
    start = 0 if first_row else C81_FIELD
    for k in range(n):
        f = line[start + C81_FIELD * k : start + C81_FIELD * (k + 1)]
        if not f.strip():
            break
        try:
            out.append(_float(f))
        except ValueError:
            raise AirfoilFileError(path, lineno, f"{what}: cannot read the number {f.strip()!r} in columns "
                                   f"{start + C81_FIELD * k + 1}-{start + C81_FIELD * (k + 1)}") from None
    if len(out) != n:
        raise AirfoilFileError(path, lineno, f"{what}: expected {n} numbers, found {len(out) if out else len(toks)}")
    return out


def _c81_block(lines, pos, nm, na, path, coef):
    """Parse one coefficient block starting at line index pos: (mach, alpha_deg, values, new pos)."""
    def need(i):
        if i >= len(lines):
            raise AirfoilFileError(path, len(lines), f"file ends inside the {coef} table (expected {nm} Mach numbers "
                                   f"and {na} angles)")
        return lines[i]

    mach = []
    while len(mach) < nm:
        k = min(C81_PER_LINE, nm - len(mach))
        mach += _c81_fields(need(pos), k, False, path, pos + 1, f"{coef} Mach numbers")
        pos += 1
    alpha = []
    values = np.empty((na, nm))
    for ia in range(na):
        k = min(C81_PER_LINE, nm)
        row = _c81_fields(need(pos), k + 1, True, path, pos + 1, f"{coef} row {ia + 1} (angle and {nm} values)")
        first_line = pos + 1
        pos += 1
        vals = row[1:]
        while len(vals) < nm:
            k = min(C81_PER_LINE, nm - len(vals))
            vals += _c81_fields(need(pos), k, False, path, pos + 1, f"{coef} row {ia + 1} continuation")
            pos += 1
        a = row[0]
        if not -180.0 - 1e-6 <= a <= 180.0 + 1e-6:
            raise AirfoilFileError(path, first_line, f"{coef} angle {a:g} deg is outside [-180, 180]")
        if alpha and a <= alpha[-1]:
            raise AirfoilFileError(path, first_line, f"{coef} angles must increase: {a:g} deg follows {alpha[-1]:g} deg")
        if not all(math.isfinite(v) for v in vals):
            raise AirfoilFileError(path, first_line, f"{coef} row at {a:g} deg holds a non-finite value")
        alpha.append(a)
        values[ia] = vals
    m = np.array(mach)
    if np.any(np.diff(m) <= 0) or m[0] < 0:
        raise AirfoilFileError(path, None, f"{coef} Mach numbers must be >= 0 and increase: {mach}")
    return m, np.array(alpha), values, pos


def read_c81(path, *, reynolds: float = 0.0, **kwargs) -> TabulatedSection:
    """Read a C81 table (format: module docstring). ``reynolds``: the table's Reynolds number if
    known (0: unknown, the table then ignores Re). Extra keyword arguments go to
    :class:`TabulatedSection` (``cd_max``, ``thickness``...).

    Parameters
    ----------
    path : str or os.PathLike
        The file.
    reynolds : float, optional
        The table's Reynolds number [-] (default 0: unknown).
    **kwargs
        Further fields of :class:`TabulatedSection` (``cd_max``, ``thickness``, ``name``, ...).

    Returns
    -------
    TabulatedSection
    """
    lines = _read_lines(path)
    if not lines:
        raise AirfoilFileError(path, 1, "empty file (expected a C81 header)")
    name, counts = _c81_counts(lines[0], path)
    if any(c < 1 for c in counts):
        raise AirfoilFileError(path, 1, f"C81 counts must be >= 1, found {counts}")
    pos = 1
    blocks = {}
    for k, coef in enumerate(("cl", "cd", "cm")):
        nm, na = counts[2 * k], counts[2 * k + 1]
        m, a, v, pos = _c81_block(lines, pos, nm, na, path, coef)
        if na < 2:
            raise AirfoilFileError(path, 1, f"{coef} table needs at least 2 angles, header gives {na}")
        blocks[coef] = CoefficientTable(alpha=np.radians(a), mach=m, values=v.T[None, :, :])
    comments = []
    for i in range(pos, len(lines)):
        s = lines[i].strip()
        if not s:
            continue
        if s[0] in "#!":
            comments.append(s[1:].strip())
            continue
        raise AirfoilFileError(path, i + 1, f"unexpected content after the cm table ({s[:40]!r}); check the "
                               "header counts or mark comments with '#'")
    source = kwargs.pop("source", None) or " ".join(c for c in comments if c) or f"C81 file {Path(path).name}"
    return TabulatedSection(
        cl=blocks["cl"], cd=blocks["cd"], cm=blocks["cm"], reynolds=np.array([float(reynolds)]),
        name=kwargs.pop("name", None) or name.strip(), source=source, **kwargs,
    )


def _f7(x: float) -> str:
    """A number in at most 6 characters (so every 7-column field starts with a blank)."""
    if not math.isfinite(x):
        raise ValueError(f"cannot write the non-finite value {x} to a C81 table")
    if abs(x) < 5e-6:
        return "     0."
    for d in range(5, -1, -1):
        s = f"{x:.{d}f}"
        if s.startswith("0.") and d > 0:
            s = s[1:]
        elif s.startswith("-0.") and d > 0:
            s = "-" + s[2:]
        if len(s) <= 6:
            return "     0." if float(s) == 0.0 else f"{s:>7}"
    raise ValueError(f"{x} does not fit a 7-character C81 field")


DEFAULT_C81_ALPHA_DEG = np.concatenate([
    np.arange(-180.0, -30.0, 10.0), [-30.0, -27.0, -24.0, -22.0], np.arange(-20.0, 20.5, 1.0),
    [22.0, 24.0, 27.0, 30.0], np.arange(40.0, 180.5, 10.0),
])


def _c81_lines_block(mach: np.ndarray, alpha_deg: np.ndarray, values: np.ndarray) -> list[str]:
    out = []
    nm = mach.size
    for k in range(0, nm, C81_PER_LINE):
        out.append(" " * C81_FIELD + "".join(_f7(m) for m in mach[k : k + C81_PER_LINE]))
    for ia, a in enumerate(alpha_deg):
        row = values[ia]
        out.append(_f7(a) + "".join(_f7(v) for v in row[:C81_PER_LINE]))
        for k in range(C81_PER_LINE, nm, C81_PER_LINE):
            out.append(" " * C81_FIELD + "".join(_f7(v) for v in row[k : k + C81_PER_LINE]))
    return out


def write_c81(path, section: SectionModel, *, alpha=None, mach=None, reynolds=None, name=None, source=None) -> Path:
    """Write a section as a C81 table.

    A :class:`TabulatedSection` with complete rectangular data at one Reynolds number (its only
    one, or ``reynolds`` equal to a tabulated value) is written as stored when ``alpha`` and
    ``mach`` are not given. Otherwise the section (any model) is evaluated on ``alpha`` [rad]
    (default: 79 angles over +-180 deg, 1 deg steps within +-20 deg) and ``mach`` (default: the
    table's Mach numbers, or 0, 0.1, ..., 0.9) at ``reynolds``. At most 99 angles and Mach numbers
    (the format's 2-digit counts). Provenance goes to ``#`` lines after the tables.

    Parameters
    ----------
    path : str or os.PathLike
        The file to write.
    section : SectionModel
        The section.
    alpha : array_like, optional
        Angles of attack [rad] to evaluate it at.
    mach : array_like, optional
        Mach numbers [-] to evaluate it at.
    reynolds : float, optional
        Reynolds number [-] of the evaluation (a tabulated section's own by default).
    name : str, optional
        Title line (default the section's name).
    source : str, optional
        Provenance (default the section's).

    Returns
    -------
    pathlib.Path
        The file written.
    """
    path = Path(path)
    blocks = None
    if isinstance(section, TabulatedSection) and alpha is None and mach is None:
        ir = None
        if section.reynolds.size == 1 and (reynolds is None or section.reynolds[0] in (0.0, reynolds)):
            ir = 0
        elif reynolds is not None:
            hits = np.nonzero(np.isclose(section.reynolds, reynolds, rtol=1e-9))[0]
            ir = int(hits[0]) if hits.size else None
        tabs = [section.cl, section.cd, section.cm]
        if ir is not None and all(t is None or np.all(np.isfinite(t.values[ir])) for t in tabs):
            blocks = []
            for t in tabs:
                if t is None:
                    t = CoefficientTable(alpha=section.cl.alpha, mach=section.cl.mach,
                                         values=np.zeros_like(section.cl.values))
                blocks.append((t.mach, np.degrees(t.alpha), t.values[ir].T))
    if blocks is None:
        a = np.asarray(alpha, dtype=float) if alpha is not None else np.radians(DEFAULT_C81_ALPHA_DEG)
        if mach is None:
            if isinstance(section, TabulatedSection):
                mach = np.unique(np.concatenate([t.mach for t in (section.cl, section.cd, section.cm) if t is not None]))
            else:
                mach = np.round(np.arange(0.0, 0.95, 0.1), 2)
        m = np.asarray(mach, dtype=float)
        c = section.evaluate(a[None, :], reynolds, m[:, None])
        ad = np.degrees(a)
        blocks = [(m, ad, np.asarray(c.cl).T), (m, ad, np.asarray(c.cd).T), (m, ad, np.asarray(c.cm).T)]
    counts = []
    for m, a, _ in blocks:
        if m.size > 99 or a.size > 99:
            raise ValueError(f"C81 allows at most 99 Mach numbers and angles per coefficient, got {m.size} and {a.size}")
        counts += [m.size, a.size]
    label = name if name is not None else getattr(section, "name", "") or "coaxrotor section"
    lines = [f"{label[:30]:<30}" + "".join(f"{c:2d}" for c in counts)]
    for m, a, v in blocks:
        lines += _c81_lines_block(m, a, v)
    src = source if source is not None else getattr(section, "source", "")
    if reynolds is not None:
        lines.append(f"# Reynolds number: {reynolds:.6g}")
    for chunk in _wrap_comment(src):
        lines.append("# " + chunk)
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path


def _wrap_comment(text: str, width: int = 100) -> list[str]:
    out = []
    for para in (text or "").splitlines():
        words = para.split()
        line = ""
        for w in words:
            if line and len(line) + 1 + len(w) > width:
                out.append(line)
                line = w
            else:
                line = f"{line} {w}" if line else w
        if line:
            out.append(line)
    return out


# ================================================================================================
# AeroDyn
# ================================================================================================
def _ad_split(line: str) -> list[str]:
    body = line.split("!", 1)[0]
    return body.split()


def read_aerodyn(path, **kwargs) -> TabulatedSection:
    """Read an AeroDyn airfoil file: OpenFAST AirfoilInfo v1.0x (AeroDyn v15) or the older AeroDyn
    v13 layout that QBlade and AirfoilPrep export (format: module docstring).

    Each table becomes one Reynolds number of the section (``Re`` is in millions in the file);
    Mach number is not part of the format (tables are taken at M = 0).

    Parameters
    ----------
    path : str or os.PathLike
        The file.
    **kwargs
        Further fields of :class:`TabulatedSection` (``cd_max``, ``thickness``, ``name``, ...).

    Returns
    -------
    TabulatedSection
    """
    lines = _read_lines(path)
    i = 0
    n_tabs = None
    tables = []

    def keyword_line(i, key):
        toks = _ad_split(lines[i])
        return len(toks) >= 2 and toks[1].lower() == key.lower()

    def value(i, key, kind):
        toks = _ad_split(lines[i])
        try:
            return kind(toks[0].strip('"'))
        except (ValueError, IndexError):
            raise AirfoilFileError(path, i + 1, f"{key} must be {'an integer' if kind is int else 'a number'}, "
                                   f"found {toks[0] if toks else lines[i]!r}") from None

    while i < len(lines):
        if keyword_line(i, "NumTabs"):
            n_tabs = value(i, "NumTabs", int)
            i += 1
            break
        i += 1
    if n_tabs is None:
        if _is_aerodyn13(lines):
            return _read_aerodyn13(path, lines, **kwargs)
        raise AirfoilFileError(path, None, "no 'NumTabs' line (AeroDyn v15) and no 'Number of airfoil tables' line "
                               "(AeroDyn v13, QBlade exports): not an AeroDyn airfoil file")
    if n_tabs < 1:
        raise AirfoilFileError(path, i, f"NumTabs must be >= 1, found {n_tabs}")
    for it in range(n_tabs):
        re_val = None
        re_line = None
        while i < len(lines) and not keyword_line(i, "NumAlf"):
            if keyword_line(i, "Re"):
                re_val = value(i, "Re", float)
                re_line = i + 1
            i += 1
        if i >= len(lines):
            raise AirfoilFileError(path, len(lines), f"table {it + 1} of {n_tabs}: no 'NumAlf' line before the end of file")
        if re_val is None:
            raise AirfoilFileError(path, i + 1, f"table {it + 1}: no 'Re' line before NumAlf")
        n_alf = value(i, "NumAlf", int)
        if n_alf < 2:
            raise AirfoilFileError(path, i + 1, f"NumAlf must be >= 2, found {n_alf}")
        i += 1
        rows = []
        ncol = None
        while len(rows) < n_alf:
            if i >= len(lines):
                raise AirfoilFileError(path, len(lines), f"table {it + 1}: file ends after {len(rows)} of "
                                       f"NumAlf = {n_alf} rows")
            s = lines[i].strip()
            if not s or s[0] in "!#":
                i += 1
                continue
            toks = _ad_split(lines[i])
            try:
                vals = [_float(t) for t in toks]
            except ValueError:
                raise AirfoilFileError(path, i + 1, f"table {it + 1}: expected a row of numbers (alpha, cl, cd[, cm]),"
                                       f" found {s[:60]!r}") from None
            if len(vals) < 3:
                raise AirfoilFileError(path, i + 1, f"table {it + 1}: a row needs at least alpha, cl and cd, found "
                                       f"{len(vals)} numbers")
            if ncol is None:
                ncol = len(vals)
            elif len(vals) != ncol:
                raise AirfoilFileError(path, i + 1, f"table {it + 1}: {len(vals)} columns where earlier rows have {ncol}")
            if not all(math.isfinite(v) for v in vals):
                raise AirfoilFileError(path, i + 1, f"table {it + 1}: non-finite value")
            if not -180.0 - 1e-6 <= vals[0] <= 180.0 + 1e-6:
                raise AirfoilFileError(path, i + 1, f"table {it + 1}: angle {vals[0]:g} deg outside [-180, 180]")
            if rows and vals[0] <= rows[-1][0]:
                raise AirfoilFileError(path, i + 1, f"table {it + 1}: angles must increase ({vals[0]:g} deg follows "
                                       f"{rows[-1][0]:g} deg)")
            rows.append(vals)
            i += 1
        tables.append((re_val * 1e6, re_line, np.array(rows)))
    res = [t[0] for t in tables]
    if len(set(res)) != len(res):
        dup = next(t for t in tables if res.count(t[0]) > 1)
        raise AirfoilFileError(path, dup[1], f"two tables at Re = {dup[0] / 1e6:g} million (tables differing only in "
                               "UserProp are not supported)")
    if len(tables) > 1 and min(res) <= 0:
        raise AirfoilFileError(path, None, "several tables need positive Reynolds numbers")
    order = np.argsort(res)
    tables = [tables[k] for k in order]
    return _checked_section(
        path, [(t[0], 0.0, t[2][:, 0], t[2][:, 1], t[2][:, 2], t[2][:, 3] if t[2].shape[1] > 3 else None)
               for t in tables], kwargs, f"AeroDyn airfoil file {Path(path).name}")

# AeroDyn v13 (also QBlade's and AirfoilPrep's exports): two title lines, then
# "<n> Number of airfoil tables in this file", and per table: a table ID (QBlade and AirfoilPrep
# write the Reynolds number in millions there), ten scalar lines (stall angle, three unused, zero-lift
# angle, Cn slope, Cn at +/- stall, alpha and value of minimum cd), rows "alpha cl cd [cm]" and
# "EOT" ending the table.
_AD13_COUNT = re.compile(r"^\s*(\d+)\s+.*number\s+of\s+airfoil\s+tables", re.IGNORECASE)


def _is_aerodyn13(lines) -> bool:
    return any(_AD13_COUNT.match(line) for line in lines[:6])


def _read_aerodyn13(path, lines, **kwargs) -> TabulatedSection:
    i = next(k for k, line in enumerate(lines[:6]) if _AD13_COUNT.match(line))
    n_tabs = int(_AD13_COUNT.match(lines[i]).group(1))
    if n_tabs < 1:
        raise AirfoilFileError(path, i + 1, f"the number of airfoil tables must be >= 1, found {n_tabs}")
    i += 1
    tables = []
    for it in range(n_tabs):
        scalars = []
        while len(scalars) < 11:
            if i >= len(lines):
                raise AirfoilFileError(path, len(lines), f"table {it + 1} of {n_tabs}: the file ends inside the "
                                       "table header (a table ID and ten scalar lines)")
            toks = lines[i].split()
            if toks:
                try:
                    scalars.append((_float(toks[0]), i + 1))
                except ValueError:
                    raise AirfoilFileError(path, i + 1, f"table {it + 1}: header line {len(scalars) + 1} of 11 must "
                                           f"start with a number, found {lines[i].strip()[:60]!r}") from None
            i += 1
        rows = []
        while True:
            if i >= len(lines):
                raise AirfoilFileError(path, len(lines), f"table {it + 1}: no 'EOT' line ending the table")
            s = lines[i].strip()
            i += 1
            if not s or s[0] in "!#":
                continue
            if s.upper().startswith("EOT"):
                break
            try:
                vals = [_float(t) for t in s.split()]
            except ValueError:
                raise AirfoilFileError(path, i, f"table {it + 1}: expected a row of numbers (alpha, cl, cd[, cm]) "
                                       f"or 'EOT', found {s[:60]!r}") from None
            if len(vals) < 3:
                raise AirfoilFileError(path, i, f"table {it + 1}: a row needs at least alpha, cl and cd")
            _check_row(path, i, vals[:4], rows, f"table {it + 1}: ")
            rows.append(vals[:4])
        if len(rows) < 2:
            raise AirfoilFileError(path, i, f"table {it + 1}: fewer than two rows")
        width = min(len(r) for r in rows)
        tables.append((scalars[0][0], scalars[0][1], np.array([r[:width] for r in rows])))
    ids = [t[0] for t in tables]
    # the table ID is the Reynolds number in millions where the IDs differ; one table: Re unknown
    by_re = len(tables) > 1 and len(set(ids)) == len(ids) and min(ids) > 0
    if len(tables) > 1 and not by_re:
        raise AirfoilFileError(path, tables[0][1], "several tables need distinct positive table IDs (the Reynolds "
                               f"number in millions); found {ids}")
    tables.sort(key=lambda t: t[0])
    polars = [((t[0] * 1e6 if by_re else kwargs.pop("reynolds", 0.0)), 0.0, t[2][:, 0], t[2][:, 1], t[2][:, 2],
               t[2][:, 3] if t[2].shape[1] > 3 else None) for t in tables]
    return _checked_section(path, polars, kwargs, f"AeroDyn v13 airfoil file {Path(path).name}")


# ================================================================================================
# row checks and data checks shared by the readers
# ================================================================================================
class AirfoilDataWarning(UserWarning):
    """A table that loads but looks suspect (padding rows, spikes, an implausible lift slope)."""


def _check_row(path, lineno, vals, rows, what="", increasing=True):
    if not all(math.isfinite(v) for v in vals):
        raise AirfoilFileError(path, lineno, f"{what}non-finite value")
    if not -180.0 - 1e-6 <= vals[0] <= 180.0 + 1e-6:
        raise AirfoilFileError(path, lineno, f"{what}angle {vals[0]:g} deg outside [-180, 180]")
    if increasing and rows and vals[0] <= rows[-1][0]:
        raise AirfoilFileError(path, lineno, f"{what}angles must increase ({vals[0]:g} deg follows {rows[-1][0]:g} deg)")


def polar_findings(alpha_deg, cl, cd) -> list[str]:
    """What looks suspect in one polar (alpha [deg], cl, cd), each finding with its numbers:

    * padding rows: a run of four or more rows with the same cl (e.g. cl held constant below
      -9 deg) or a cd that is implausibly low broadside (cd < 0.3 at 45-135 deg, e.g.
      cd 0.09 at 90 deg where a flat plate has about 1.2-2);
    * cd spikes: a point with cd over three times both neighbours' mean within |alpha| <= 20 deg;
    * an implausible lift slope: dcl/dalpha near the zero-lift angle outside 3-8 per radian (thin
      airfoil theory: 2 pi);
    * negative drag.
    The readers warn with these (:class:`AirfoilDataWarning`); ``coaxrotor.airfoils.formats`` users
    can call it on any table.

    Parameters
    ----------
    alpha_deg : array_like
        Angles of attack [deg].
    cl : array_like
        Lift coefficient [-].
    cd : array_like
        Drag coefficient [-].

    Returns
    -------
    list of str
        The findings (empty when nothing looks suspect).
    """
    a = np.asarray(alpha_deg, dtype=float)
    cl = np.asarray(cl, dtype=float)
    cd = np.asarray(cd, dtype=float)
    out = []
    if np.any(cd < 0):
        k = int(np.argmin(cd))
        out.append(f"negative drag (cd = {cd[k]:.4g} at {a[k]:g} deg)")
    # runs of equal cl outside the attached range
    run_start = 0
    for k in range(1, a.size + 1):
        if k == a.size or cl[k] != cl[run_start]:
            n = k - run_start
            if n >= 4 and (abs(a[run_start]) > 5 or abs(a[k - 1]) > 5):
                out.append(f"padding rows: cl = {cl[run_start]:.4g} held over {n} rows from {a[run_start]:g} to "
                           f"{a[k - 1]:g} deg")
            run_start = k
    far = (np.abs(a) >= 45.0) & (np.abs(a) <= 135.0)
    if np.any(far & (cd < 0.3)):
        k = int(np.nonzero(far & (cd < 0.3))[0][np.argmax(np.abs(a[far & (cd < 0.3)]))])
        out.append(f"padding rows: cd = {cd[k]:.4g} at {a[k]:g} deg (a flat plate has cd about 1.2-2 at 90 deg; "
                   "the table's post-stall rows look filled in rather than measured)")
    for k in range(1, a.size - 1):
        if abs(a[k]) <= 20.0:
            ref = 0.5 * (cd[k - 1] + cd[k + 1])
            if ref > 0 and cd[k] > 3.0 * ref:
                out.append(f"cd spike: {cd[k]:.4g} at {a[k]:g} deg against {cd[k - 1]:.4g} and {cd[k + 1]:.4g} beside it")
    attached = np.abs(a) <= 6.0
    if attached.sum() >= 3:
        slope = float(np.polyfit(np.radians(a[attached]), cl[attached], 1)[0])
        if not 3.0 <= slope <= 8.0:
            out.append(f"implausible lift slope: dcl/dalpha = {slope:.3g} per rad over |alpha| <= 6 deg "
                       "(expected 3-8; thin-airfoil theory gives 2 pi; are the angles in degrees?)")
    return out


def _warn_findings(path, label, polars):
    import warnings

    for re_, m, a, l, d, _ in polars:
        for f in polar_findings(a, l, d):
            where = f" (Re = {re_:.3g}, M = {m:g})" if (len(polars) > 1) else ""
            warnings.warn(f"{path}: {label}{where}: {f}", AirfoilDataWarning, stacklevel=4)


def _checked_section(path, polars, kwargs, default_source) -> TabulatedSection:
    """Section from polars with the data checks; errors name the file."""
    _warn_findings(path, Path(path).name, polars)
    try:
        return _section_from_polars(
            polars,
            name=kwargs.pop("name", None) or Path(path).stem,
            source=kwargs.pop("source", None) or default_source,
            **kwargs,
        )
    except ValueError as exc:
        raise AirfoilFileError(path, None, str(exc)) from None


def _section_from_polars(polars, **kwargs) -> TabulatedSection:
    """Section from (Re, Mach, alpha_deg, cl, cd, cm|None) polars on a rectangular Re x Mach grid."""
    res = np.unique([p[0] for p in polars])
    machs = np.unique([p[1] for p in polars])
    alpha = np.unique(np.concatenate([np.asarray(p[2], dtype=float) for p in polars]))
    has_cm = all(p[5] is not None for p in polars)
    shape = (res.size, machs.size, alpha.size)
    cl = np.full(shape, np.nan)
    cd = np.full(shape, np.nan)
    cm = np.full(shape, np.nan)
    seen = set()
    for re_, m, a, l, d, mo in polars:
        ir = int(np.searchsorted(res, re_))
        im = int(np.searchsorted(machs, m))
        ia = np.searchsorted(alpha, a)
        cl[ir, im, ia] = l
        cd[ir, im, ia] = d
        if has_cm:
            cm[ir, im, ia] = mo
        seen.add((ir, im))
    if len(seen) != res.size * machs.size:
        missing = [(res[r], machs[m]) for r in range(res.size) for m in range(machs.size) if (r, m) not in seen]
        raise ValueError(f"polars must cover every Reynolds x Mach combination; missing (Re, M) = {missing[:5]}")
    return TabulatedSection.from_arrays(np.radians(alpha), cl, cd, cm if has_cm else None, mach=machs,
                                        reynolds=res, **kwargs)


# ================================================================================================
# XFOIL
# ================================================================================================
_XF_RE = re.compile(r"Re\s*=\s*([0-9.]+)\s*e\s*([-+]?\d+)", re.IGNORECASE)
_XF_MACH = re.compile(r"Mach\s*=\s*([0-9.]+)", re.IGNORECASE)


_DB_RE = re.compile(r"^\s*reynolds\s+number\s*[,;:\t]\s*([0-9.eE+-]+)\s*$", re.IGNORECASE)
_DB_MACH = re.compile(r"^\s*mach\s*[,;:\t]\s*([0-9.eE+-]+)\s*$", re.IGNORECASE)


def _read_database_polar(path, lines):
    """The online airfoil database's polar export: "key,value" lines (Reynolds number, Ncrit,
    Mach, ...), then a header "Alpha,Cl,Cd,Cdp,Cm,Top_Xtr,Bot_Xtr" and comma-separated rows."""
    re_val = mach = None
    for i, line in enumerate(lines):
        mr, mm = _DB_RE.match(line), _DB_MACH.match(line)
        try:
            if mr:
                re_val = _float(mr.group(1))
            elif mm:
                mach = _float(mm.group(1))
        except ValueError:
            raise AirfoilFileError(path, i + 1, f"cannot read the number in {line.strip()!r}") from None
        cols = [c.strip().lower() for c in line.split(",")]
        if cols and cols[0] == "alpha" and "cl" in cols and "cd" in cols:
            header = i
            break
    else:
        raise AirfoilFileError(path, None, "no column line 'Alpha,Cl,Cd,...' after the polar's key,value lines")
    icl, icd = cols.index("cl"), cols.index("cd")
    icm = cols.index("cm") if "cm" in cols else None
    rows = {}
    for i in range(header + 1, len(lines)):
        s = lines[i].strip()
        if not s:
            continue
        try:
            vals = [_float(t) for t in s.split(",")]
        except ValueError:
            raise AirfoilFileError(path, i + 1, f"expected comma-separated numbers, found {s[:60]!r}") from None
        if len(vals) < len(cols):
            raise AirfoilFileError(path, i + 1, f"row has {len(vals)} numbers, the header names {len(cols)} columns")
        row = [vals[0], vals[icl], vals[icd], vals[icm] if icm is not None else 0.0]
        _check_row(path, i + 1, row, [], "", increasing=False)
        rows[vals[0]] = tuple(row[1:])
    if re_val is None:
        raise AirfoilFileError(path, None, "no 'Reynolds number,<value>' line")
    if len(rows) < 2:
        raise AirfoilFileError(path, None, f"fewer than two polar points ({len(rows)})")
    a = np.array(sorted(rows))
    v = np.array([rows[k] for k in a])
    return re_val, (mach or 0.0), a, v[:, 0], v[:, 1], v[:, 2]


def _read_xfoil_one(path):
    lines = _read_lines(path)
    if any(_DB_RE.match(line) for line in lines[:15]):
        return _read_database_polar(path, lines)
    re_val = mach = None
    header = None
    for i, line in enumerate(lines):
        if "varied" in line.lower() and "reynolds" in line.lower():
            raise AirfoilFileError(path, i + 1, "only fixed-Reynolds, fixed-Mach polars (XFOIL type 1) are supported")
        if re_val is None:
            mr = _XF_RE.search(line)
            mm = _XF_MACH.search(line)
            if mr and mm:
                re_val = float(mr.group(1)) * 10.0 ** int(mr.group(2))
                mach = float(mm.group(1))
                continue
        toks = line.lower().split()
        if toks and toks[0] == "alpha" and "cl" in toks and "cd" in toks:
            header = (i, toks)
            break
    if re_val is None:
        raise AirfoilFileError(path, None, "no 'Mach = ... Re = ... e ...' line: not an XFOIL polar file")
    if header is None:
        raise AirfoilFileError(path, None, "no column line starting with 'alpha' and naming CL and CD")
    i0, toks = header
    names = toks[: toks.index("top")] if "top" in toks else toks
    names = [n.replace("top_xtr", "top") for n in names]
    icl, icd = names.index("cl"), names.index("cd")
    icm = names.index("cm") if "cm" in names else None
    need = max(icl, icd, icm or 0) + 1
    rows = {}
    start = i0 + 1
    if start < len(lines) and set(lines[start].strip()) <= set("- "):
        start += 1
    for i in range(start, len(lines)):
        s = lines[i].strip()
        if not s:
            continue
        parts = s.split()
        try:
            vals = [_float(t) for t in parts]
        except ValueError:
            raise AirfoilFileError(path, i + 1, f"expected a row of numbers, found {s[:60]!r}") from None
        if len(vals) < need:
            raise AirfoilFileError(path, i + 1, f"row has {len(vals)} numbers, the columns need {need}")
        if not all(math.isfinite(v) for v in vals[:need]):
            raise AirfoilFileError(path, i + 1, "non-finite value")
        if not -180.0 <= vals[0] <= 180.0:
            raise AirfoilFileError(path, i + 1, f"angle {vals[0]:g} deg outside [-180, 180]")
        rows[vals[0]] = (vals[icl], vals[icd], vals[icm] if icm is not None else 0.0)
    if len(rows) < 2:
        raise AirfoilFileError(path, None, f"fewer than two polar points ({len(rows)})")
    a = np.array(sorted(rows))
    v = np.array([rows[k] for k in a])
    return re_val, mach, a, v[:, 0], v[:, 1], v[:, 2]


def read_xfoil(paths, **kwargs) -> TabulatedSection:
    """Read one or more XFOIL polar files (one Re and Mach each; together a rectangular
    Re x Mach grid) into one section.

    Parameters
    ----------
    paths : str, os.PathLike or sequence of them
        The polar files.
    **kwargs
        Further fields of :class:`TabulatedSection` (``cd_max``, ``thickness``, ``name``, ...).

    Returns
    -------
    TabulatedSection
    """
    if isinstance(paths, (str, Path)):
        paths = [paths]
    polars = [_read_xfoil_one(p) for p in paths]
    keys = [(p[0], p[1]) for p in polars]
    if len(set(keys)) != len(keys):
        raise AirfoilFileError(paths[keys.index(next(k for k in keys if keys.count(k) > 1))], None,
                               "two polars at the same Reynolds and Mach number")
    return _checked_section(", ".join(str(p) for p in paths), polars,
                            {"name": Path(paths[0]).stem, **kwargs},
                            "XFOIL polars " + ", ".join(Path(p).name for p in paths))


# ================================================================================================
# plain tables: alpha, cl, cd (, cm) with any delimiter and an optional header
# ================================================================================================
_PLAIN_NAMES = {
    "alpha": ("alpha", "alpha_deg", "alpha(deg)", "alpha[deg]", "aoa", "aoa_deg", "aoa(deg)", "angle", "a"),
    "cl": ("cl", "c_l", "lift"),
    "cd": ("cd", "c_d", "drag"),
    "cm": ("cm", "c_m", "moment"),
}


def _split_plain(line: str, delimiter):
    if delimiter is None:
        return line.split()
    return [t.strip() for t in line.split(delimiter)]


def read_plain_table(path, *, delimiter: str | None = None, reynolds: float = 0.0, mach: float = 0.0,
                     alpha_unit: str = "deg", **kwargs) -> TabulatedSection:
    """A plain polar table: columns alpha, cl, cd and optionally cm, separated by commas,
    semicolons, tabs or spaces (detected from the first data line unless ``delimiter`` is given),
    with an optional header line naming the columns (alpha/aoa, cl, cd, cm in any order and case;
    without one the order is alpha, cl, cd[, cm]). Lines starting with ``#``, ``!`` or ``%`` are
    comments. ``alpha_unit``: "deg" (default) or "rad". ``reynolds``/``mach``: the polar's
    conditions (0: unknown/incompressible).

    Parameters
    ----------
    path : str or os.PathLike
        The file.
    delimiter : str, optional
        Column separator (default: detected).
    reynolds : float, optional
        The polar's Reynolds number [-] (default 0: unknown).
    mach : float, optional
        The polar's Mach number [-] (default 0).
    alpha_unit : str, optional
        ``"deg"`` (default) or ``"rad"``.
    **kwargs
        Further fields of :class:`TabulatedSection` (``cd_max``, ``thickness``, ``name``, ...).

    Returns
    -------
    TabulatedSection
    """
    if alpha_unit not in ("deg", "rad"):
        raise AirfoilFileError(path, None, f"alpha_unit must be 'deg' or 'rad', found {alpha_unit!r}")
    lines = _read_lines(path)
    header = None
    rows = []
    for i, line in enumerate(lines):
        s = line.strip()
        if not s or s[0] in "#!%":
            continue
        if delimiter is None and not rows and header is None:
            for cand in (",", ";", "\t"):
                if cand in s:
                    delimiter = cand
                    break
        toks = [t for t in _split_plain(s, delimiter) if t != ""] if delimiter is None else _split_plain(s, delimiter)
        try:
            vals = [_float(t) for t in toks if t != ""]
        except ValueError:
            if header is None and not rows:
                names = [t.strip().strip('"').lower() for t in toks]
                idx = {}
                for key, aliases in _PLAIN_NAMES.items():
                    hit = [k for k, n in enumerate(names) if n in aliases]
                    if hit:
                        idx[key] = hit[0]
                missing = [k for k in ("alpha", "cl", "cd") if k not in idx]
                if missing:
                    raise AirfoilFileError(path, i + 1, f"the header names no column for {missing} (found {names}); "
                                           "expected alpha (or aoa), cl, cd and optionally cm") from None
                header = idx
                continue
            raise AirfoilFileError(path, i + 1, f"expected a row of numbers, found {s[:60]!r}") from None
        cols = header or {"alpha": 0, "cl": 1, "cd": 2, **({"cm": 3} if len(vals) > 3 else {})}
        need = max(cols.values()) + 1
        if len(vals) < need:
            raise AirfoilFileError(path, i + 1, f"row has {len(vals)} numbers, {need} expected")
        row = [vals[cols["alpha"]], vals[cols["cl"]], vals[cols["cd"]], vals[cols["cm"]] if "cm" in cols else 0.0]
        if alpha_unit == "rad":
            row[0] = math.degrees(row[0])
        _check_row(path, i + 1, row, rows)
        rows.append(row)
    if len(rows) < 2:
        raise AirfoilFileError(path, None, f"fewer than two rows of alpha, cl, cd ({len(rows)})")
    t = np.array(rows)
    has_cm = header is not None and "cm" in header or header is None and t.shape[1] > 3
    return _checked_section(path, [(reynolds, mach, t[:, 0], t[:, 1], t[:, 2], t[:, 3] if has_cm else None)],
                            kwargs, f"plain polar table {Path(path).name}")


# ================================================================================================
# CSV
# ================================================================================================
CSV_COLUMNS = ("reynolds", "mach", "alpha_deg", "cl", "cd", "cm")


def write_table_csv(path, section: TabulatedSection, *, extra_header: Sequence[str] = ()) -> Path:
    """Write a tabulated section's data (every sub-table's points) as CSV with ``#`` metadata.

    Parameters
    ----------
    path : str or os.PathLike
        The file to write.
    section : TabulatedSection
        The section.
    extra_header : sequence of str, optional
        Further ``#`` lines.

    Returns
    -------
    pathlib.Path
        The file written.
    """
    path = Path(path)
    buf = io.StringIO()
    buf.write("# coaxrotor airfoil table (columns: Reynolds number, Mach number, alpha [deg], cl, cd, cm)\n")
    buf.write(f"# name: {section.name}\n")
    if section.thickness is not None:
        buf.write(f"# thickness: {section.thickness:.6g}\n")
    for chunk in _wrap_comment(section.source):
        buf.write(f"# source: {chunk}\n")
    for line in extra_header:
        buf.write(f"# {line}\n")
    buf.write(",".join(CSV_COLUMNS) + "\n")
    tabs = (section.cl, section.cd, section.cm)
    alpha = np.unique(np.concatenate([t.alpha for t in tabs if t is not None]))
    mach = np.unique(np.concatenate([t.mach for t in tabs if t is not None]))
    for ir, re_ in enumerate(section.reynolds):
        for m in mach:
            cols = []
            for t in tabs:
                if t is None:
                    cols.append(np.zeros(alpha.size))
                    continue
                v = np.full(alpha.size, np.nan)
                jm = np.nonzero(np.isclose(t.mach, m))[0]
                if jm.size:
                    ia = np.searchsorted(alpha, t.alpha)
                    v[ia] = t.values[ir, jm[0]]
                cols.append(v)
            ok = np.all(np.isfinite(np.array(cols)), axis=0)
            for ia in np.nonzero(ok)[0]:
                buf.write(f"{re_:.8g},{m:.8g},{math.degrees(alpha[ia]):.8g},{cols[0][ia]:.7g},{cols[1][ia]:.7g},"
                          f"{cols[2][ia]:.7g}\n")
    path.write_text(buf.getvalue(), encoding="utf-8")
    return path


def read_table_csv(path, **kwargs) -> TabulatedSection:
    """Read this package's CSV table format (see :func:`write_table_csv`).

    Parameters
    ----------
    path : str or os.PathLike
        The file.
    **kwargs
        Further fields of :class:`TabulatedSection` (override the file's metadata).

    Returns
    -------
    TabulatedSection
    """
    lines = _read_lines(path)
    meta: dict[str, list[str]] = {}
    header = None
    rows = []
    for i, line in enumerate(lines):
        s = line.strip()
        if not s:
            continue
        if s.startswith("#"):
            body = s[1:].strip()
            if ":" in body:
                k, v = body.split(":", 1)
                meta.setdefault(k.strip().lower(), []).append(v.strip())
            continue
        if header is None:
            header = [h.strip().lower() for h in next(csv.reader([s]))]
            for req in ("alpha_deg", "cl", "cd"):
                if req not in header:
                    raise AirfoilFileError(path, i + 1, f"the header must name the column {req!r}, found {header}")
            unknown = [h for h in header if h not in CSV_COLUMNS]
            if unknown:
                raise AirfoilFileError(path, i + 1, f"unknown columns {unknown}; expected some of {list(CSV_COLUMNS)}")
            continue
        vals = next(csv.reader([s]))
        if len(vals) != len(header):
            raise AirfoilFileError(path, i + 1, f"{len(vals)} values where the header has {len(header)} columns")
        try:
            row = [float(v) for v in vals]
        except ValueError:
            raise AirfoilFileError(path, i + 1, f"not a row of numbers: {s[:60]!r}") from None
        if not all(math.isfinite(v) for v in row):
            raise AirfoilFileError(path, i + 1, "non-finite value")
        rows.append((i + 1, dict(zip(header, row))))
    if header is None or not rows:
        raise AirfoilFileError(path, None, "no header line and data rows")
    groups: dict[tuple[float, float], list] = {}
    for lineno, r in rows:
        key = (r.get("reynolds", 0.0), r.get("mach", 0.0))
        groups.setdefault(key, []).append((lineno, r))
    polars = []
    for (re_, m), g in groups.items():
        a = np.array([r["alpha_deg"] for _, r in g])
        if np.any(np.diff(a) <= 0):
            bad = int(np.nonzero(np.diff(a) <= 0)[0][0]) + 1
            raise AirfoilFileError(path, g[bad][0], f"angles must increase within (Re = {re_:g}, M = {m:g})")
        polars.append((re_, m, a, np.array([r["cl"] for _, r in g]), np.array([r["cd"] for _, r in g]),
                       np.array([r.get("cm", 0.0) for _, r in g])))
    thickness = kwargs.pop("thickness", None)
    if thickness is None and "thickness" in meta:
        thickness = float(meta["thickness"][0])
    try:
        return _section_from_polars(
            polars,
            name=kwargs.pop("name", None) or (meta.get("name", [Path(path).stem])[0]),
            source=kwargs.pop("source", None) or " ".join(meta.get("source", [])) or f"CSV table {Path(path).name}",
            thickness=thickness,
            **kwargs,
        )
    except ValueError as exc:
        raise AirfoilFileError(path, None, str(exc)) from None


def detect_format(path) -> str:
    """The format of an airfoil table file from its content (the extension only breaks ties):
    "c81", "aerodyn" (v15 or v13/QBlade), "xfoil" (XFOIL/XFLR5 polars and the online airfoil
    database's exports), "csv" (this package's own) or "plain".

    Parameters
    ----------
    path : str or os.PathLike
        The file.

    Returns
    -------
    str
    """
    p = Path(path)
    lines = _read_lines(p)
    text = "\n".join(lines[:40])
    if re.search(r"\bNumTabs\b", "\n".join(lines)) or _is_aerodyn13(lines):
        return "aerodyn"
    if _XF_RE.search(text) and _XF_MACH.search(text) or any(_DB_RE.match(line) for line in lines[:15]):
        return "xfoil"
    first = next((line for line in lines if line.strip() and not line.lstrip().startswith("#")), "")
    if "alpha_deg" in first.lower() and "," in first:
        return "csv"
    if p.suffix.lower() == ".c81":
        return "c81"
    try:
        _c81_counts(first, p)
        return "c81"
    except AirfoilFileError:
        return "plain"


def read_table(path, **kwargs) -> TabulatedSection:
    """Read an airfoil table of any supported format (:func:`detect_format`): C81, AeroDyn v15 and
    v13 (QBlade exports), XFOIL and online-database polars, this package's CSV, or a plain
    alpha / cl / cd (/ cm) table with any delimiter.

    Parameters
    ----------
    path : str or os.PathLike
        The file.
    **kwargs
        Passed to the reader of the detected format.

    Returns
    -------
    TabulatedSection
    """
    readers = {"c81": read_c81, "aerodyn": read_aerodyn, "xfoil": read_xfoil, "csv": read_table_csv,
               "plain": read_plain_table}
    return readers[detect_format(path)](Path(path), **kwargs)


__all__: Iterable[str] = (
    "AirfoilFileError",
    "read_c81",
    "write_c81",
    "read_aerodyn",
    "read_xfoil",
    "read_table_csv",
    "write_table_csv",
    "read_table",
    "read_plain_table",
    "detect_format",
    "polar_findings",
    "AirfoilDataWarning",
)
