"""Reader for measured CT-CP files in the column layout of the Harrington files
(configuration, tip_speed_ft_s, CT, CP; optional rotors_running; '#' comment lines allowed)."""

from __future__ import annotations

import csv
import math
from dataclasses import dataclass

from .text import read_user_text


class DataFileError(ValueError):
    """A malformed measurement file: names the file, the row and the problem."""


@dataclass(frozen=True)
class MeasuredPoint:
    """One measured point of a rotor-format file (Harrington's column layout).

    Parameters
    ----------
    configuration : str
        ``"coaxial"`` or ``"single"``.
    rotors_running : str
        Which rotors ran (``"upper+lower"`` for a coaxial, ``"single"``, or as the file says).
    tip_speed_ft_s : float
        Tip speed Omega R [ft/s] (as measured; converted to SI by the caller).
    CT : float
        Thrust coefficient [-] on one rotor's disk area (system thrust for a coaxial).
    CP : float
        Power coefficient [-] on one rotor's disk area (system power for a coaxial).
    """

    configuration: str
    rotors_running: str
    tip_speed_ft_s: float
    CT: float
    CP: float


REQUIRED = ("configuration", "tip_speed_ft_s", "CT", "CP")
# physical limits (a value outside can only be a mistake): tip speed at most Mach 1.5 at sea level,
# rotorcraft coefficients on one rotor's disk area
MAX_TIP_SPEED_FT_S = 1675.0
MAX_CT = 0.2
MAX_CP = 0.1


def read_text_lines(path) -> list[tuple[int, str]]:
    """Return the non-blank, non-comment lines of a UTF-8 text file with their line numbers.

    A missing or non-text file raises :class:`DataFileError` naming the file (and the line of a bad byte).

    Parameters
    ----------
    path : str or os.PathLike
        The file (a leading byte-order mark is accepted).

    Returns
    -------
    list of (int, str)
        ``(line number, text)`` of each line kept, numbered from 1.
    """
    path = str(path)
    text = read_user_text(path, DataFileError, "a CSV file", encoding="utf-8-sig")
    return [(i + 1, ln) for i, ln in enumerate(text.splitlines()) if ln.strip() and not ln.lstrip().startswith("#")]


def read_measurements(path, skipped: list | None = None) -> list[MeasuredPoint]:
    """Read the measured points of a rotor-format file.

    Columns ``configuration, tip_speed_ft_s, CT, CP`` (optional ``rotors_running``), ``#`` comments.
    Values outside physical limits (tip speed above Mach 1.5, CP outside (0, 0.1], CT above 0.2) raise
    :class:`DataFileError` naming the line.

    Parameters
    ----------
    path : str or os.PathLike
        The CSV file.
    skipped : list, optional
        If given, rows with CT <= 0 (which no thrust trim can fly) are left out and their line numbers
        appended to it; a file with no row of positive CT is then an error. Without it such rows are kept.

    Returns
    -------
    list of MeasuredPoint
    """
    path = str(path)
    lines = read_text_lines(path)
    if not lines:
        raise DataFileError(f"{path}: no header line and no data")
    reader = csv.reader([ln for _, ln in lines])
    rows = list(reader)
    header = [h.strip() for h in rows[0]]
    missing = [c for c in REQUIRED if c not in header]
    if missing:
        raise DataFileError(f"{path}: line {lines[0][0]}: missing column(s) {', '.join(missing)} "
                            f"(need {', '.join(REQUIRED)})")
    col = {h: i for i, h in enumerate(header)}
    out = []
    for (lineno, _), row in zip(lines[1:], rows[1:]):
        if len(row) != len(header):
            raise DataFileError(f"{path}: line {lineno}: {len(row)} fields, expected {len(header)}")
        conf = row[col["configuration"]].strip()
        if conf not in ("coaxial", "single"):
            raise DataFileError(f"{path}: line {lineno}: configuration = {conf!r}: expected 'coaxial' or 'single'")
        vals = {}
        for name in ("tip_speed_ft_s", "CT", "CP"):
            text = row[col[name]].strip()
            try:
                v = float(text)
            except ValueError:
                raise DataFileError(f"{path}: line {lineno}: {name} = {text!r}: expected a number") from None
            if not math.isfinite(v):
                raise DataFileError(f"{path}: line {lineno}: {name} = {text!r}: expected a finite number")
            vals[name] = v
        if not 0 < vals["tip_speed_ft_s"] <= MAX_TIP_SPEED_FT_S:
            raise DataFileError(f"{path}: line {lineno}: tip_speed_ft_s = {vals['tip_speed_ft_s']:g}: expected a tip "
                                f"speed in (0, {MAX_TIP_SPEED_FT_S:g}] ft/s (Mach 1.5 at sea level)")
        if not 0 < vals["CP"] <= MAX_CP:
            raise DataFileError(f"{path}: line {lineno}: CP = {vals['CP']:g}: expected a power coefficient in "
                                f"(0, {MAX_CP:g}] (rotorcraft convention, one rotor's disk area)")
        if not vals["CT"] <= MAX_CT:
            raise DataFileError(f"{path}: line {lineno}: CT = {vals['CT']:g}: expected a thrust coefficient of at most "
                                f"{MAX_CT:g} (rotorcraft convention, one rotor's disk area)")
        if skipped is not None and vals["CT"] <= 0:
            skipped.append(lineno)
            continue
        running = row[col["rotors_running"]].strip() if "rotors_running" in col else (
            "upper+lower" if conf == "coaxial" else "single")
        out.append(MeasuredPoint(conf, running, vals["tip_speed_ft_s"], vals["CT"], vals["CP"]))
    if not out and skipped:
        raise DataFileError(f"{path}: no row with CT > 0 ({len(skipped)} row(s) with CT <= 0: a trim needs a "
                            "positive thrust)")
    if not out:
        raise DataFileError(f"{path}: no data rows")
    return out


# ---- test-stand files: per-rotor thrust / torque / power in SI or coefficients ----------------
DELIMITERS = (",", ";", "\t")


def split_fields(line: str, delimiter: str | None) -> list[str]:
    """Return the fields of one line.

    Parameters
    ----------
    line : str
        The line.
    delimiter : str or None
        ``","``, ``";"`` or a tab (CSV quoting honoured); None: runs of spaces.

    Returns
    -------
    list of str
        The fields, stripped.
    """
    if delimiter is None:
        return line.split()
    return [f.strip() for f in next(csv.reader([line], delimiter=delimiter))]


def detect_delimiter(header_line: str) -> str | None:
    """Return the delimiter of a header line: comma, semicolon or tab where present, else None (spaces).

    Parameters
    ----------
    header_line : str
        The file's header line.

    Returns
    -------
    str or None
    """
    for d in DELIMITERS:
        if d in header_line:
            return d
    return None


# the measured quantities a test-stand file may hold: column -> (quantity, rotor, unit); the
# rotor is "upper", "lower" or "" (the system, or the single rotor)
QUANTITY_UNITS = {"thrust": "N", "torque": "Nm", "power": "W"}
COEFFICIENTS = {"thrust": "CT", "torque": "CQ", "power": "CP"}


def quantity_columns() -> dict:
    """Return the measured-quantity columns a test-stand file may hold.

    Returns
    -------
    dict
        Column name -> ``(quantity, rotor, kind)``: quantity ``"thrust"``, ``"torque"`` or ``"power"``;
        rotor ``"upper"``, ``"lower"`` or ``""`` (the system, or the single rotor); kind ``"SI"`` (columns
        ``thrust_upper_N``, ``torque_Nm``, ``power_lower_W`` in N, N m, W) or ``"coefficient"``
        (``CT_upper``, ``CQ``, ``CP_lower``).
    """
    out = {}
    for q, unit in QUANTITY_UNITS.items():
        for rotor in ("upper", "lower", ""):
            sfx = f"_{rotor}" if rotor else ""
            out[f"{q}{sfx}_{unit}"] = (q, rotor, "SI")
            out[f"{COEFFICIENTS[q]}{sfx}"] = (q, rotor, "coefficient")
    return out


QUANTITY_COLUMNS = quantity_columns()
SPEED_COLUMNS = {"rpm": 1.0, "rotor_speed_rpm": 1.0, "rpm_upper": 1.0, "rotor_speed_upper_rpm": 1.0}  # the (upper) rotor's
LOWER_SPEED_COLUMNS = {"rpm_lower": 1.0, "rotor_speed_lower_rpm": 1.0}  # a coaxial's lower rotor on its own motor
TIP_SPEED_COLUMNS = {"tip_speed": 1.0, "tip_speed_m_s": 1.0, "tip_speed_ft_s": 0.3048}
COLLECTIVE_COLUMNS = ("collective_deg", "collective_upper_deg", "collective_lower_deg")


@dataclass(frozen=True)
class StandRow:
    """One row of a test-stand file: its line, every column's text, and the numbers read.

    Parameters
    ----------
    line : int
        Line number in the file (from 1).
    text : dict
        Column -> field text.
    values : dict
        Numeric column -> float, in the column's unit (NaN where empty).
    """

    line: int
    text: dict  # column -> field text
    values: dict  # numeric column -> float (nan where empty)


@dataclass(frozen=True)
class StandData:
    """A test-stand file as read by :func:`read_stand_data`.

    Parameters
    ----------
    path : str
        The file.
    header : tuple of str
        The column names.
    rows : tuple of StandRow
        The rows kept.
    quantities : tuple of str
        The measured-quantity columns present, in :data:`QUANTITY_COLUMNS` order.
    dropped : tuple of (int, str)
        ``(line, reason)`` of each row left out (a non-finite value).
    """

    path: str
    header: tuple
    rows: tuple  # StandRow
    quantities: tuple  # the measured quantity columns present, in QUANTITY_COLUMNS order
    dropped: tuple  # (line, reason)


def is_stand_header(columns) -> bool:
    """Whether ``columns`` is a test-stand header rather than a rotor-format one.

    A test-stand header has any per-rotor or SI column (thrust_upper_N, CT_lower, power_W, CQ, ...), or
    rotor-format columns with an rpm column instead of tip_speed_ft_s (and no advance ratio ``J``).

    Parameters
    ----------
    columns : iterable of str
        The header's column names.

    Returns
    -------
    bool
    """
    cols = {c.strip() for c in columns}
    if any(c in QUANTITY_COLUMNS and QUANTITY_COLUMNS[c] not in (("thrust", "", "coefficient"),
                                                                 ("power", "", "coefficient")) for c in cols):
        return True
    return bool(cols & set(SPEED_COLUMNS)) and "J" not in cols


def read_stand_data(path) -> StandData:
    """Read a test-stand file.

    A header naming the columns (comma, semicolon, tab or space separated, ``#`` comments), one row per
    measured point. Columns: the measured quantities (:data:`QUANTITY_COLUMNS`: ``thrust_upper_N``,
    ``torque_lower_Nm``, ``power_W``, ``CT_upper``, ``CQ_lower``, ``CP`` ...), the rotor speed (``rpm``
    or a tip speed, ``tip_speed_m_s`` / ``tip_speed_ft_s``; a coaxial on two motors: ``rpm_upper`` and
    ``rpm_lower``), optional collectives (``collective_deg``,
    ``collective_upper_deg``, ``collective_lower_deg``), optional ``configuration`` / ``rotors_running``
    and any other columns (e.g. to group by). Rows with an empty or non-numeric measured value are kept
    with NaN there; the caller says why a row is not compared. Malformed files raise
    :class:`DataFileError` naming the line.

    Parameters
    ----------
    path : str or os.PathLike
        The file.

    Returns
    -------
    StandData
    """
    path = str(path)
    lines = read_text_lines(path)
    if not lines:
        raise DataFileError(f"{path}: no header line and no data")
    delim = detect_delimiter(lines[0][1])
    header = [h.strip() for h in split_fields(lines[0][1], delim)]
    quantities = tuple(c for c in QUANTITY_COLUMNS if c in header)
    if not quantities:
        raise DataFileError(f"{path}: line {lines[0][0]}: no measured quantity column (expected some of "
                            f"thrust_upper_N, thrust_lower_N, thrust_N, torque_*_Nm, power_*_W or CT_upper, CQ_upper, CP, "
                            f"...; found {', '.join(header)})")
    dup = sorted({h for h in header if header.count(h) > 1})
    if dup:
        raise DataFileError(f"{path}: line {lines[0][0]}: column(s) {', '.join(dup)} given twice")
    numeric = (set(quantities) | set(SPEED_COLUMNS) | set(LOWER_SPEED_COLUMNS) | set(TIP_SPEED_COLUMNS)
               | set(COLLECTIVE_COLUMNS))
    rows, dropped = [], []
    for lineno, ln in lines[1:]:
        f = split_fields(ln, delim)
        if len(f) != len(header):
            raise DataFileError(f"{path}: line {lineno}: {len(f)} fields, expected {len(header)} (the header's columns)")
        text = dict(zip(header, f))
        vals = {}
        bad = None
        for c in header:
            if c not in numeric:
                continue
            t = text[c]
            if t == "" or t.lower() in ("nan", "na", "-"):
                vals[c] = math.nan
                continue
            try:
                v = float(t)
            except ValueError:
                raise DataFileError(f"{path}: line {lineno}: {c} = {t!r}: expected a number") from None
            if not math.isfinite(v):
                bad = bad or f"{c} = {t!r} is not finite"
                v = math.nan
            vals[c] = v
        if bad:
            dropped.append((lineno, bad))
            continue
        rows.append(StandRow(lineno, text, vals))
    if not rows and not dropped:
        raise DataFileError(f"{path}: no data rows")
    return StandData(path, tuple(header), tuple(rows), quantities, tuple(dropped))
