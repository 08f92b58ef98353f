"""The model against test-stand data: per-rotor thrust, torque and power (SI or coefficients).

A test stand measures what it measures: a fixed-pitch rig runs the rotors over rpm at set
collectives and records each rotor's thrust and torque; a trimmed test flies a thrust and records
the power. :func:`compare_stand` takes a :class:`~coaxrotor.io.measurements.StandData` (read by
:func:`~coaxrotor.io.measurements.read_stand_data`) and

* ``mode = "fixed-pitch"``: solves each row at its rpm and collectives (the row's
  ``collective_*_deg`` columns, else the case's first ``run.collective_deg``) and compares every
  measured quantity;
* ``mode = "trimmed"``: trims to the row's system thrust (``CT`` or ``thrust_N``, or the sum of
  the per-rotor thrusts) as the configuration was flown (torque balance for a coaxial) and compares
  the other quantities.

SI columns are compared with the model's SI values at the row's rotor speed in the case's
atmosphere (density, viscosity, speed of sound), coefficient columns with its coefficients (one
rotor's disk area, rotorcraft convention). A coaxial whose rotors run on their own motors gives
each rotor's speed (``rpm_upper``/``rpm`` and ``rpm_lower``, else the case's lower-rotor speed);
per-rotor coefficients are then on each rotor's own tip speed, the system's on the upper rotor's
(docs/theory.md, "Rotors at different speeds"). Errors are relative, (model - measured) / measured;
RMS per group (a column the user names, default configuration and rotors running) and overall,
per quantity. Every row left out is listed with the reason.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .measurements import (
    COLLECTIVE_COLUMNS,
    LOWER_SPEED_COLUMNS,
    QUANTITY_COLUMNS,
    SPEED_COLUMNS,
    TIP_SPEED_COLUMNS,
    DataFileError,
    StandData,
)

MODES = ("fixed-pitch", "trimmed")


@dataclass(frozen=True)
class StandPoint:
    """One row of a stand file compared with the model.

    Parameters
    ----------
    line : int
        Line of the row in the file.
    group : str
        The row's group (the ``group_by`` column's value, else "configuration (rotors running)").
    configuration : str
        "coaxial" or "single".
    rotors_running : str
        "upper+lower", "upper", "lower" or "single" (the file's ``rotors_running``).
    rpm : float
        Rotor speed [rpm] (the upper rotor's of a coaxial; the lower rotor's where it runs alone).
    collective_upper_deg : float
        Collective of the (upper or single) rotor [deg] (solved for, or trimmed).
    collective_lower_deg : float
        Lower-rotor collective [deg] (NaN for a single rotor).
    measured : dict
        Column name -> measured value (SI or coefficient, as the column says).
    model : dict
        Column name -> the model's value (NaN where the model did not converge).
    error : dict
        Column name -> relative error (model - measured) / measured [-] (NaN where undefined).
    converged : bool
        Whether the model's solve or trim converged.
    message : str
        The model's message.
    rpm_lower : float, optional
        A coaxial's lower-rotor speed [rpm] (equal to ``rpm`` at one rotor speed; NaN for a single
        rotor).
    """

    line: int
    group: str
    configuration: str
    rotors_running: str
    rpm: float  # the (upper) rotor's
    collective_upper_deg: float
    collective_lower_deg: float
    measured: dict  # column -> value
    model: dict  # column -> value (nan where not converged)
    error: dict  # column -> (model - measured) / measured
    converged: bool
    message: str
    rpm_lower: float = math.nan  # a coaxial's lower rotor (the same as rpm at one rotor speed)


@dataclass(frozen=True)
class QuantitySummary:
    """Relative errors of one quantity over one group of rows (converged, finite ones).

    Parameters
    ----------
    group : str
        The group, or "overall" for all rows.
    quantity : str
        The column compared (e.g. ``thrust_N``, ``CP_upper``).
    n : int
        Number of rows with a finite error.
    rms_error : float
        RMS of (model - measured) / measured [-] (NaN where n = 0).
    max_abs_error : float
        Largest |relative error| [-].
    bias : float
        Mean relative error [-] (positive: the model over-predicts).
    """

    group: str  # "overall" for all groups
    quantity: str
    n: int
    rms_error: float
    max_abs_error: float
    bias: float


@dataclass(frozen=True)
class StandComparison:
    """The outcome of :func:`compare_stand`: every row compared, the error summaries and the rows left out.

    Parameters
    ----------
    mode : str
        "fixed-pitch" or "trimmed".
    quantities : tuple of str
        The columns compared.
    points : tuple of StandPoint
        One per row compared.
    summary : tuple of QuantitySummary
        Per group and quantity, then "overall" per quantity.
    dropped : tuple
        ``(line, reason)`` of each row (or quantity of a row) left out, sorted by line.
    group_by : str
        The column grouping the rows, or "configuration (rotors running)".
    """

    mode: str
    quantities: tuple  # the columns compared
    points: tuple  # StandPoint
    summary: tuple  # QuantitySummary per group and quantity, then "overall"
    dropped: tuple  # (line, reason)
    group_by: str

    def rms(self, quantity: str, group: str = "overall") -> float:
        """RMS relative error [-] of a quantity in a group (``KeyError`` where that pair has no summary).

        Parameters
        ----------
        quantity : str
            The column (e.g. ``thrust_N``).
        group : str, optional
            The group (default "overall").

        Returns
        -------
        float
            :attr:`QuantitySummary.rms_error` of that group and quantity [-].
        """
        for s in self.summary:
            if s.group == group and s.quantity == quantity:
                return s.rms_error
        raise KeyError((group, quantity))


def default_mode(data: StandData, case_run=None) -> str:
    """Fixed pitch where the file gives collectives or the case runs fixed collectives; trimmed else.

    Parameters
    ----------
    data : StandData
        The stand file (its header's collective columns are looked for).
    case_run : RunSpec or None, optional
        The case's run (its ``mode`` "collective" means fixed pitch).

    Returns
    -------
    str
        "fixed-pitch" or "trimmed".
    """
    if any(c in data.header for c in COLLECTIVE_COLUMNS):
        return "fixed-pitch"
    if case_run is not None and case_run.mode == "collective":
        return "fixed-pitch"
    return "trimmed"


def _model_value(res, column, single_rotor_name):
    q, rotor, unit = QUANTITY_COLUMNS[column]
    if hasattr(res, "upper"):
        target = res if rotor == "" else getattr(res, rotor)
    else:  # a single-rotor result
        if rotor not in ("", single_rotor_name):
            return math.nan
        target = res
    if unit == "SI":
        return float(getattr(target, q))
    return float(getattr(target, {"thrust": "CT", "torque": "CQ", "power": "CP"}[q]))


def compare_stand(rotor, data: StandData, settings, atmosphere, *, mode: str | None = None, case_run=None,
                  default_tip_speed: float | None = None, group_by: str | None = None,
                  trim: str = "torque-balance", lower_speed_ratio: float = 1.0) -> StandComparison:
    """Compare the model (a ``Rotor`` or ``CoaxialRotor``) with a test-stand file (module docstring).

    Parameters
    ----------
    rotor : Rotor or CoaxialRotor
        The model's geometry.
    data : StandData
        The stand file (:func:`~coaxrotor.io.measurements.read_stand_data`).
    settings : BEMTSettings
        Solver options.
    atmosphere : Atmosphere
        The air of the test (density [kg/m^3], viscosity [Pa s], speed of sound [m/s]).
    mode : {"fixed-pitch", "trimmed"} or None, optional
        The comparison (default None: :func:`default_mode`).
    case_run : RunSpec or None, optional
        The case's :class:`~coaxrotor.io.case.RunSpec` (collectives for fixed pitch).
    default_tip_speed : float or None, optional
        Tip speed [m/s] of rows without an rpm or tip-speed column (the case's, or ``--rpm``).
    group_by : str or None, optional
        A column of the file grouping the rows in the summary (default: configuration and rotors
        running).
    trim : {"torque-balance", "equal-thrust"}, optional
        A coaxial's trim in the "trimmed" mode (default "torque-balance").
    lower_speed_ratio : float, optional
        Omega_l / Omega_u [-] of a coaxial's rows without a lower-rotor rpm column (the case's;
        default 1).

    Returns
    -------
    StandComparison
        Each row's measured and model values and relative errors, the RMS summaries and the rows
        left out with their reasons.
    """
    from ..bemt import solve_coaxial, solve_rotor
    from ..bemt.solver import prepare_coaxial, prepare_rotor
    from ..geometry import CoaxialRotor
    from ..operating import OperatingPoint
    from ..trim import trim_coaxial, trim_rotor

    path = data.path
    mode = mode or default_mode(data, case_run)
    if mode not in MODES:
        raise DataFileError(f"mode {mode!r}: expected one of {', '.join(MODES)}")
    if group_by is not None and group_by not in data.header:
        raise DataFileError(f"{path}: --group-by {group_by}: no such column (the file has {', '.join(data.header)})")
    coax = isinstance(rotor, CoaxialRotor)
    prep = prepare_coaxial(rotor, settings) if coax else prepare_rotor(rotor, settings)
    R = rotor.radius
    area = math.pi * R**2
    rho = atmosphere.density
    speed_col = next((c for c in SPEED_COLUMNS if c in data.header), None)
    tip_col = next((c for c in TIP_SPEED_COLUMNS if c in data.header), None)
    lower_col = next((c for c in LOWER_SPEED_COLUMNS if c in data.header), None)
    if lower_col is not None and speed_col is None:
        raise DataFileError(f"{path}: a {lower_col} column goes with the upper rotor's rpm column (rpm_upper or rpm)")
    if speed_col is None and tip_col is None and default_tip_speed is None:
        raise DataFileError(f"{path}: no rpm, tip_speed or tip_speed_ft_s column: give --rpm, or a case file with a rotor speed")
    cols_here = {c for c in COLLECTIVE_COLUMNS if c in data.header}
    run_cu = run_cl = None
    if case_run is not None and case_run.mode == "collective" and case_run.collective:
        run_cu, run_cl = case_run.collective[0], case_run.collective_lower[0]
    if mode == "fixed-pitch" and not cols_here and run_cu is None:
        raise DataFileError(f"{path}: a fixed-pitch comparison needs the collectives: columns collective_deg (or "
                            "collective_upper_deg / collective_lower_deg), or a case with run.mode = \"collective\"")
    points, dropped = [], list(data.dropped)
    for row in data.rows:
        v, t = row.values, row.text
        conf = t.get("configuration", "coaxial" if coax else "single").strip() or ("coaxial" if coax else "single")
        if conf not in ("coaxial", "single"):
            raise DataFileError(f"{path}: line {row.line}: configuration = {conf!r}: expected 'coaxial' or 'single'")
        running = t.get("rotors_running", "").strip() or ("upper+lower" if conf == "coaxial" else "single")
        if conf == "coaxial" and not coax:
            dropped.append((row.line, "a coaxial row, and the model is a single rotor"))
            continue
        if speed_col is not None:
            rpm = v[speed_col]
            tip = rpm * 2 * math.pi / 60 * R
        elif tip_col is not None:
            tip = v[tip_col] * TIP_SPEED_COLUMNS[tip_col]
            rpm = tip / R * 60 / (2 * math.pi)
        else:
            tip = default_tip_speed
            rpm = tip / R * 60 / (2 * math.pi)
        if not (tip > 0):
            dropped.append((row.line, f"no positive rotor speed ({speed_col or tip_col} = {t.get(speed_col or tip_col)!r})"))
            continue
        ratio = lower_speed_ratio
        if lower_col is not None and math.isfinite(v[lower_col]):
            ratio = v[lower_col] / rpm
        if not (ratio > 0):
            dropped.append((row.line, f"no positive lower-rotor speed ({lower_col} = {t.get(lower_col)!r})"))
            continue
        if conf == "single" and "lower" in running and ratio != 1.0:  # the lower rotor alone, at its own speed
            tip, rpm, ratio = tip * ratio, rpm * ratio, 1.0
        try:
            op = OperatingPoint(tip_speed=tip, atmosphere=atmosphere, lower_speed_ratio=ratio if conf == "coaxial" else 1.0)
        except Exception as e:  # the tip Mach limit, named in the reason
            dropped.append((row.line, f"rotor speed {rpm:.6g} rpm (lower rotor {rpm * ratio:.6g} rpm): "
                                      f"{' '.join(str(e).split())}"))
            continue
        unit_T = rho * area * tip**2
        measured = {c: v[c] for c in data.quantities}
        if mode == "fixed-pitch":
            def col(name, fallback):
                x = v.get(name, math.nan)
                return math.radians(x) if math.isfinite(x) else fallback

            base = col("collective_deg", run_cu)
            cu = col("collective_upper_deg", base)
            cl = col("collective_lower_deg", base if "collective_deg" in cols_here else run_cl)
            if cu is None or (conf == "coaxial" and cl is None) or not math.isfinite(cu):
                dropped.append((row.line, "no collective (empty collective column and none in the case)"))
                continue
            if conf == "coaxial":
                res = solve_coaxial(prep, op, cu, cl, settings)
                single_name = ""
            else:
                which = "lower" if "lower" in running else "upper"
                rp = (getattr(prep, which) if coax else prep)
                c1 = cl if (coax and which == "lower") else cu
                res = solve_rotor(rp, op, c1, settings)
                single_name = which if coax else ""
                cu, cl = (c1, math.nan)
            compared = list(data.quantities)
        else:
            if "CT" in measured and math.isfinite(measured["CT"]):
                ct, target = measured["CT"], ("CT",)
            elif "thrust_N" in measured and math.isfinite(measured["thrust_N"]):
                ct, target = measured["thrust_N"] / unit_T, ("thrust_N",)
            elif conf == "coaxial" and all(math.isfinite(measured.get(c, math.nan)) for c in ("thrust_upper_N", "thrust_lower_N")):
                ct, target = (measured["thrust_upper_N"] + measured["thrust_lower_N"]) / unit_T, ()
            elif conf == "coaxial" and all(math.isfinite(measured.get(c, math.nan)) for c in ("CT_upper", "CT_lower")):
                # each rotor's coefficient on its own tip speed: the system's on the upper rotor's
                ct, target = measured["CT_upper"] + measured["CT_lower"] * op.lower_speed_ratio ** 2, ()
            else:
                dropped.append((row.line, "no thrust to trim to (CT or thrust_N empty or missing)"))
                continue
            if not ct > 0:
                dropped.append((row.line, f"thrust <= 0 (CT = {ct:.4g}): a trim needs a positive thrust"))
                continue
            if conf == "coaxial":
                res = trim_coaxial(prep, op, ct, trim, settings)
                cu, cl, single_name = res.upper.collective, res.lower.collective, ""
            else:
                which = "lower" if "lower" in running else "upper"
                rp = (getattr(prep, which) if coax else prep)
                res = trim_rotor(rp, op, ct, settings)
                cu, cl, single_name = res.collective, math.nan, (which if coax else "")
            compared = [c for c in data.quantities if c not in target]
        model, error = {}, {}
        for c in compared:
            m = _model_value(res, c, single_name) if res.converged else math.nan
            model[c] = m
            meas = measured[c]
            error[c] = m / meas - 1.0 if (math.isfinite(meas) and meas != 0 and math.isfinite(m)) else math.nan
        empty = [c for c in compared if not math.isfinite(measured[c])]
        if empty:
            dropped.append((row.line, f"{', '.join(empty)} empty: that quantity not compared (the row's others are)"))
        group = t[group_by] if group_by else f"{conf} ({running})"
        points.append(StandPoint(row.line, group, conf, running, rpm, math.degrees(cu), math.degrees(cl)
                                 if math.isfinite(cl) else math.nan, measured, model, error, bool(res.converged),
                                 res.message, rpm * op.lower_speed_ratio if conf == "coaxial" else math.nan))
    quantities = tuple(c for c in data.quantities if any(c in p.error for p in points))
    summary = []
    groups = list(dict.fromkeys(p.group for p in points))
    for g in groups + ["overall"]:
        for c in quantities:
            e = np.array([p.error[c] for p in points if (g == "overall" or p.group == g) and c in p.error])
            e = e[np.isfinite(e)]
            if g != "overall" and e.size == 0 and not any(p.group == g and c in p.error for p in points):
                continue
            n = int(e.size)
            summary.append(QuantitySummary(g, c, n, float(np.sqrt(np.mean(e**2))) if n else math.nan,
                                           float(np.max(np.abs(e))) if n else math.nan,
                                           float(np.mean(e)) if n else math.nan))
    for p in points:
        if not p.converged:
            dropped.append((p.line, f"the model did not converge ({p.message}): not in the RMS"))
    kept = {p.line for p in points}
    dropped = [(ln, why if ln in kept else "row left out: " + why) for ln, why in dropped]
    return StandComparison(mode, quantities, tuple(points), tuple(summary), tuple(sorted(dropped)),
                           group_by or "configuration (rotors running)")
