"""Reader for measured CT-CP files in the column layout of the Harrington files
(configuration, tip_speed_ft_s, CT, CP; optional rotors_running; '#' comment lines allowed)."""

from __future__ import annotations

import csv
import math
from dataclasses import dataclass


class DataFileError(ValueError):
    """A malformed measurement file: names the file, the row and the problem."""


@dataclass(frozen=True)
class MeasuredPoint:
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
    """The non-blank, non-comment lines of a UTF-8 text file with their line numbers; a missing or
    non-text file raises :class:`DataFileError` naming the file (and the line of a bad byte)."""
    path = str(path)
    try:
        with open(path, "rb") as fh:
            data = fh.read()
    except FileNotFoundError:
        raise DataFileError(f"{path}: file not found") from None
    except IsADirectoryError:
        raise DataFileError(f"{path}: is a folder, not a CSV file") from None
    except OSError as e:
        raise DataFileError(f"{path}: cannot read the file ({e.strerror})") from None
    try:
        text = data.decode("utf-8-sig")
    except UnicodeDecodeError as e:
        line = data.count(b"\n", 0, e.start) + 1
        raise DataFileError(f"{path}: not a text (UTF-8) CSV file: byte 0x{data[e.start]:02x} at offset {e.start} "
                            f"(line {line})") from None
    if "\x00" in text:
        raise DataFileError(f"{path}: not a text CSV file (NUL characters)")
    return [(i + 1, ln) for i, ln in enumerate(text.splitlines()) if ln.strip() and not ln.lstrip().startswith("#")]


def read_measurements(path, skipped: list | None = None) -> list[MeasuredPoint]:
    """The measured points of a rotor-format file. With a list ``skipped``, rows with CT <= 0 (which
    no thrust trim can fly) are left out and their line numbers appended to it; a file with no row
    of positive CT is then an error."""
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
