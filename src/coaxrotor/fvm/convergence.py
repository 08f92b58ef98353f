"""Convergence studies of the free-vortex wake: one discretisation or model parameter refined at a
time on Harrington's rotors (NACA TN 2318), single and coaxial, at fixed collectives or trimmed.

    >>> from coaxrotor.fvm import convergence_study
    >>> rows = convergence_study("trailed_filaments", (1, 2, 4, 8), case="harrington-2-coaxial")

prints, per level, the rotors' CT, the system CT and CP (trimmed: the collectives and CP), the
revolutions and seconds the run took, and the relative change of CT and CP to the next level.
From the shell::

    python -m coaxrotor.fvm.convergence trailed_filaments --case harrington-2-coaxial --levels 1 2 4 8
    python -m coaxrotor.fvm.convergence periodicity --case harrington-1-coaxial [--climb-ratio 0.05]

    python -m coaxrotor.fvm.convergence averaging --case harrington-1-coaxial --revolutions 64

(``periodicity``: :func:`periodicity_check`, the default stopping rule against a run twice as long;
``averaging``: :func:`averaging_study`, the averaging window A replayed on one long march.)

Parameters (``levels`` defaults in :data:`DEFAULT_LEVELS`): any :class:`FVMSettings` field, plus

* ``azimuth_step`` and ``core_age_offset``: levels in degrees;
* ``free_wake_revolutions``: the far wake's length is kept (``wake_revolutions`` moves with it);
* ``far_wake_revolutions``: the far wake's length, the free wake kept;
* ``core_model``: the core models in turn (a model comparison, not a refinement);
* ``squire_coefficient``: the core growth (Squire's a1);
* ``precision``: the Biot-Savart sums in double, then single precision (the default's check);
* ``sector_symmetry``: every marker summed, then the first sector's only (a switch: ``false true``).

Every level is run with ``min_revolutions`` left to the settings (by default the wake's
flush-through time), so a longer wake is also marched longer. Cases (:data:`CASES`):
``harrington-1-coaxial`` (500 ft/s), ``harrington-1-single`` (its lower rotor alone, 500 ft/s),
``harrington-2-coaxial`` (327 ft/s), ``harrington-2-single`` (lower alone, 262 ft/s), each with
two default thrusts. This module runs solvers and prints; the physics lives elsewhere.
"""

from __future__ import annotations

import argparse
import math
import time
from typing import Callable, Sequence

import numpy as np

from .._validation import InputError, choice
from .settings import FVMSettings
from .solver import _collective_guess, solve_fvm, trim_fvm, window_change

#: case name -> (Harrington rotor number, coaxial?, tip speed [ft/s], default system thrusts)
CASES = {
    "harrington-1-coaxial": (1, True, 500.0, (0.004, 0.006)),
    "harrington-1-single": (1, False, 500.0, (0.002, 0.003)),  # measured up to 0.0035: 0.004 is past stall
    "harrington-2-coaxial": (2, True, 327.0, (0.002, 0.005)),
    "harrington-2-single": (2, False, 262.0, (0.002, 0.004)),
}

DEFAULT_LEVELS = {
    "trailed_filaments": (1, 2, 4, 8),
    "azimuth_step": (15.0, 10.0, 7.5, 5.0),
    "free_wake_revolutions": (2.0, 4.0, 6.0, 8.0),
    "far_wake_revolutions": (0.0, 2.0, 4.0, 8.0),
    "core_model": ("vatistas", "scully", "lamb-oseen", "rankine"),
    "precision": ("double", "single"),
    "squire_coefficient": (2.0e-5, 6.5e-5, 2.0e-4),
    "core_age_offset": (15.0, 30.0, 60.0),
    "n_panels": (8, 12, 16, 24),
    "sector_symmetry": (False, True),
}
DEGREE_PARAMETERS = ("azimuth_step", "core_age_offset")
MODES = ("fixed", "trim")


def case_system(case: str, climb_ratio: float = 0.0):
    """Return the rotor (or coaxial), operating point and default thrusts of a named case.

    Parameters
    ----------
    case : str
        A key of :data:`CASES`.
    climb_ratio : float, optional
        lambda_inf = V / (Omega R) [-]; > 0 flies the case in axial climb (Harrington's tests are
        static; default 0).

    Returns
    -------
    tuple
        ``(Rotor or CoaxialRotor, OperatingPoint, default system thrusts CT [-])``.
    """
    from dataclasses import replace as _replace

    from ..cases.harrington import harrington_rotor, operating_point

    choice("case", case, tuple(CASES))
    number, coax, tip, thrusts = CASES[case]
    co = harrington_rotor(number, "best")
    op = operating_point(tip)
    if climb_ratio:
        op = _replace(op, climb_speed=float(climb_ratio) * op.tip_speed)
    return (co if coax else co.lower), op, thrusts


def settings_for_level(base: FVMSettings, parameter: str, level) -> FVMSettings:
    """Return ``base`` with one parameter set to ``level``.

    Parameters
    ----------
    base : FVMSettings
        The settings to change.
    parameter : str
        An FVMSettings field or one of the study's own parameters (module docstring).
    level : float, int or str
        The value, in degrees for ``azimuth_step`` and ``core_age_offset``, else in the field's unit.

    Returns
    -------
    FVMSettings
    """
    if parameter in DEGREE_PARAMETERS:
        return base.replace(**{parameter: math.radians(float(level))})
    if parameter == "free_wake_revolutions":
        far = base.wake_revolutions - base.free_wake_revolutions
        return base.replace(free_wake_revolutions=float(level), wake_revolutions=float(level) + far)
    if parameter == "far_wake_revolutions":
        return base.replace(wake_revolutions=base.free_wake_revolutions + float(level))
    from dataclasses import fields

    if parameter not in {f.name for f in fields(FVMSettings)}:
        raise InputError("parameter", parameter, "an FVMSettings field or far_wake_revolutions")
    if parameter == "trailed_filaments" and int(level) > base.n_panels:
        return base.replace(trailed_filaments=int(level), n_panels=int(level))
    return base.replace(**{parameter: level})


def _relative(a, b):
    return (b - a) / abs(a) if a and math.isfinite(a) and math.isfinite(b) else float("nan")


def convergence_study(parameter: str, levels: Sequence | None = None, case: str = "harrington-2-coaxial",
                      thrust: float | None = None, mode: str = "fixed", settings: FVMSettings | None = None,
                      collectives=None, printer: Callable[[str], None] | None = print,
                      climb_ratio: float = 0.0) -> list[dict]:  # fmt: skip
    """Run ``case`` at every level of ``parameter`` and print the table.

    Parameters
    ----------
    parameter : str
        The parameter refined (module docstring).
    levels : sequence, optional
        Its values (default :data:`DEFAULT_LEVELS`; degrees for angles).
    case : str, optional
        A key of :data:`CASES` (default ``"harrington-2-coaxial"``).
    thrust : float, optional
        System thrust coefficient CT [-] (default: the case's first thrust).
    mode : str, optional
        ``"fixed"`` (default): at fixed collectives, CT and CP per level; ``"trim"``: trimmed to
        ``thrust`` (a coaxial with torque balance), collectives and CP per level.
    settings : FVMSettings, optional
        The base settings (default ``FVMSettings()``).
    collectives : float or tuple of float, optional
        Fixed collectives [rad] for mode "fixed" (default: the uniform-inflow estimate for ``thrust``).
    printer : callable or None, optional
        Called with each line of output (default ``print``; None: silent).
    climb_ratio : float, optional
        lambda_inf = V / (Omega R) [-] (default 0, hover).

    Returns
    -------
    list of dict
        One per level: level, CT, CP, CT_rotors, collectives_deg, converged, message, revolutions,
        seconds, dCT and dCP (relative change to the next level; NaN on the last).
    """
    choice("mode", mode, MODES)
    system, op, thrusts = case_system(case, climb_ratio)
    target = float(thrust) if thrust is not None else thrusts[0]
    base = settings if settings is not None else FVMSettings()
    levels = tuple(levels) if levels is not None else DEFAULT_LEVELS.get(parameter)
    if not levels:
        raise InputError("levels", levels, f"levels for {parameter} (no default)")
    if mode == "fixed" and collectives is None:
        collectives = _collective_guess(system, op, target)
    rows = []
    if printer is not None:
        what = (f"fixed collectives {np.round(np.degrees(np.atleast_1d(collectives)), 3).tolist()} deg" if mode == "fixed"
                else f"trimmed to CT = {target:g}" + (" with torque balance" if np.ndim(collectives) or hasattr(system, "upper") else ""))
        printer(f"convergence in {parameter}: {case}{f', climb ratio {climb_ratio:g}' if climb_ratio else ', hover'}, {what}")
    for level in levels:
        st = settings_for_level(base, parameter, level)
        t0 = time.perf_counter()
        sol = solve_fvm(system, op, collectives, st) if mode == "fixed" else trim_fvm(system, op, target, st)
        rows.append(dict(
            level=level, CT=float(sol.CT), CP=float(sol.CP), CT_rotors=[float(r.CT) for r in sol.rotors],
            collectives_deg=[math.degrees(r.collective) for r in sol.rotors], converged=bool(sol.converged),
            message=sol.message, revolutions=int(sol.n_iterations), seconds=time.perf_counter() - t0,
        ))  # fmt: skip
        if printer is not None:
            r = rows[-1]
            printer(f"  {parameter} = {level}: CT = {r['CT']:.6f}, CP = {r['CP']:.6e}, {r['revolutions']} revolutions, "
                    f"{r['seconds']:.0f} s, {r['message']}")
    for a, b in zip(rows, rows[1:] + [None]):
        a["dCT"] = _relative(a["CT"], b["CT"]) if b else float("nan")
        a["dCP"] = _relative(a["CP"], b["CP"]) if b else float("nan")
    if printer is not None:
        for line in format_table(parameter, rows, mode):
            printer(line)
    return rows


def periodicity_check(case: str = "harrington-1-coaxial", thrust: float | None = None, mode: str = "fixed",
                      settings: FVMSettings | None = None, climb_ratio: float = 0.0, collectives=None,
                      printer: Callable[[str], None] | None = print) -> dict:  # fmt: skip
    """The settings' stopping rule against a run twice as long.

    CT and CP (and each rotor's CT) of a run with ``settings`` and of the same run with its minimum
    revolutions doubled, and their relative differences.

    Parameters
    ----------
    case : str, optional
        A key of :data:`CASES` (default ``"harrington-1-coaxial"``).
    thrust : float, optional
        System thrust coefficient CT [-] (default: the case's first thrust).
    mode : str, optional
        ``"fixed"`` or ``"trim"``, as in :func:`convergence_study`.
    settings : FVMSettings, optional
        Default ``FVMSettings()``.
    climb_ratio : float, optional
        lambda_inf = V / (Omega R) [-] (default 0).
    collectives : float or tuple of float, optional
        Fixed collectives [rad] for mode "fixed".
    printer : callable or None, optional
        Called with each line of output (default ``print``; None: silent).

    Returns
    -------
    dict
        ``rows`` (the two rows of :func:`convergence_study`), ``dCT``, ``dCP`` and ``dCT_rotors``
        (relative differences [-]).
    """
    base = settings if settings is not None else FVMSettings()
    n = base.effective_min_revolutions
    longer = base.replace(min_revolutions=2.0 * n, max_revolutions=max(base.max_revolutions, 2.0 * n + 1.0))
    rows = []
    for label, st in (("default", base), ("twice as long", longer)):
        r = convergence_study("min_revolutions", (st.effective_min_revolutions,), case, thrust, mode, st,
                              collectives, None, climb_ratio)[0]  # fmt: skip
        r["label"] = label
        rows.append(r)
    a, b = rows
    out = dict(rows=rows, dCT=_relative(a["CT"], b["CT"]), dCP=_relative(a["CP"], b["CP"]),
               dCT_rotors=[_relative(x, y) for x, y in zip(a["CT_rotors"], b["CT_rotors"])])  # fmt: skip
    if printer is not None:
        printer(f"periodicity: {case}, {'climb ratio %g' % climb_ratio if climb_ratio else 'hover'}, {mode}")
        for r in rows:
            printer(f"  {r['label']:14s} {r['revolutions']:3d} revolutions: CT = {r['CT']:.6f} "
                    f"(rotors {', '.join(f'{c:.6f}' for c in r['CT_rotors'])}), CP = {r['CP']:.6e}, {r['message']}")
        printer(f"  difference: CT {100 * out['dCT']:+.3f} %, CP {100 * out['dCP']:+.3f} %, rotors' CT "
                + ", ".join(f"{100 * d:+.3f} %" for d in out["dCT_rotors"]))
    return out


def window_stop(histories: Sequence[np.ndarray], n_avg: int, tolerance: float, n_min: int) -> int | None:
    """The revolution at which :func:`~coaxrotor.fvm.solver.solve_fvm`'s stopping rule stops a
    march whose per-revolution CT of each rotor is ``histories`` (serves :func:`averaging_study`).

    The rule: from revolution max(``n_min``, 2 ``n_avg``) on, stop when every rotor's CT averaged
    over the last ``n_avg`` revolutions differs from its average over the ``n_avg`` before by less
    than ``tolerance`` (relative).

    Parameters
    ----------
    histories : sequence of numpy.ndarray
        Each rotor's revolution-averaged CT, revolution 1 first.
    n_avg : int
        Revolutions per window (``averaging_revolutions``).
    tolerance : float
        ``convergence_tolerance`` [-].
    n_min : int
        ``effective_min_revolutions``.

    Returns
    -------
    int or None
        The stopping revolution (1-based), or None if the histories end first.
    """
    n_total = min(h.size for h in histories)
    for n in range(max(n_min, 2 * n_avg), n_total + 1):
        if window_change(histories, n_avg, end=n) < tolerance:
            return n
    return None


def averaging_study(levels: Sequence[int] = (1, 2, 3, 4, 5, 6, 8), case: str = "harrington-1-coaxial",
                    thrust: float | None = None, settings: FVMSettings | None = None, collectives=None,
                    revolutions: int = 64, climb_ratio: float = 0.0,
                    printer: Callable[[str], None] | None = print) -> list[dict]:  # fmt: skip
    """The averaging window A (``averaging_revolutions``) and its stopping rule, from one long march.

    At fixed collectives the march does not depend on A (A only decides when a run stops and which
    revolutions it averages), so one march of ``revolutions`` revolutions replays the stopping rule
    exactly for every A (:func:`window_stop`, with ``min_revolutions`` = wake length + A), and for
    the same run with its minimum doubled. Each level prints where the run stops, its CT and CP
    (the mean over its last A revolutions) against the mean of the whole march after the wake's
    flush-through time, and against the doubled run.

    Parameters
    ----------
    levels : sequence of int, optional
        The window lengths A tried [revolutions].
    case : str, optional
        A key of :data:`CASES` (default ``"harrington-1-coaxial"``).
    thrust : float, optional
        System CT [-] of the collectives' estimate (default: the case's first thrust).
    settings : FVMSettings, optional
        The base settings (default ``FVMSettings()``); its ``convergence_tolerance`` is the rule's.
    collectives : float or tuple of float, optional
        Fixed collectives [rad] (default: the uniform-inflow estimate for ``thrust``).
    revolutions : int, optional
        Length of the march [revolutions] (default 64).
    climb_ratio : float, optional
        lambda_inf = V / (Omega R) [-] (default 0, hover).
    printer : callable or None, optional
        Called with each line of output (default ``print``; None: silent).

    Returns
    -------
    list of dict
        One per A: level, stop and stop_doubled (revolutions or None), CT, CP (of the run),
        dCT_long, dCP_long (relative to the long-run mean), dCT_doubled, dCP_doubled (NaN where a
        run does not stop within the march).
    """
    system, op, thrusts = case_system(case, climb_ratio)
    target = float(thrust) if thrust is not None else thrusts[0]
    base = settings if settings is not None else FVMSettings()
    if collectives is None:
        collectives = _collective_guess(system, op, target)
    st = base.replace(min_revolutions=float(revolutions), max_revolutions=float(revolutions))
    t0 = time.perf_counter()
    sol = solve_fvm(system, op, collectives, st)
    ct_rot = [np.asarray(r.CT_history) for r in sol.rotors]
    ct = np.sum(ct_rot, axis=0)
    cp = np.sum([np.asarray(r.CQ_history) for r in sol.rotors], axis=0)
    flush = int(math.ceil(base.wake_revolutions))
    long_ct, long_cp = float(ct[flush:].mean()), float(cp[flush:].mean())
    if printer is not None:
        printer(f"averaging window: {case}, {f'climb ratio {climb_ratio:g}' if climb_ratio else 'hover'}, fixed "
                f"collectives {np.round(np.degrees(np.atleast_1d(collectives)), 3).tolist()} deg, one march of "
                f"{ct.size} revolutions ({time.perf_counter() - t0:.0f} s; {sol.message})")
        printer(f"  revolution to revolution after {flush}: CT wanders by {ct[flush:].std() / long_ct:.2%}, CP by "
                f"{cp[flush:].std() / long_cp:.2%} (standard deviation); mean CT {long_ct:.6f}, CP {long_cp:.6e}")
    rows = []
    for n_avg in levels:
        n_avg = int(n_avg)
        n_min = flush + n_avg
        stop = window_stop(ct_rot, n_avg, base.convergence_tolerance, n_min)
        stop2 = window_stop(ct_rot, n_avg, base.convergence_tolerance, 2 * n_min)
        row = dict(level=n_avg, stop=stop, stop_doubled=stop2, CT=float("nan"), CP=float("nan"), dCT_long=float("nan"),
                   dCP_long=float("nan"), dCT_doubled=float("nan"), dCP_doubled=float("nan"))  # fmt: skip
        if stop is not None:
            row["CT"], row["CP"] = float(ct[stop - n_avg:stop].mean()), float(cp[stop - n_avg:stop].mean())
            row["dCT_long"], row["dCP_long"] = row["CT"] / long_ct - 1.0, row["CP"] / long_cp - 1.0
            if stop2 is not None:
                row["dCT_doubled"] = float(ct[stop2 - n_avg:stop2].mean()) / row["CT"] - 1.0
                row["dCP_doubled"] = float(cp[stop2 - n_avg:stop2].mean()) / row["CP"] - 1.0
        rows.append(row)
    if printer is not None:
        printer(f"| A | stops at | CT | CP | CT to long-run mean | CP to long-run mean | doubled run stops at | "
                f"CT to doubled | CP to doubled |")
        printer("|---|---|---|---|---|---|---|---|---|")

        def pct(v):
            return "" if math.isnan(v) else f"{100 * v:+.2f} %"

        for r in rows:
            printer(f"| {r['level']} | {r['stop'] or 'not within the march'} | "
                    + (f"{r['CT']:.6f} | {r['CP']:.4e} | " if r["stop"] else " | | ")
                    + f"{pct(r['dCT_long'])} | {pct(r['dCP_long'])} | {r['stop_doubled'] or '-'} | "
                    f"{pct(r['dCT_doubled'])} | {pct(r['dCP_doubled'])} |")
    return rows


def format_table(parameter: str, rows: list[dict], mode: str = "fixed") -> list[str]:
    """Return a Markdown table of a study's rows.

    Parameters
    ----------
    parameter : str
        The parameter refined (the first column's heading).
    rows : list of dict
        The rows of :func:`convergence_study`.
    mode : str, optional
        ``"fixed"`` (default) or ``"trim"`` (adds the collectives [deg]).

    Returns
    -------
    list of str
        The table's lines.
    """
    n_rot = len(rows[0]["CT_rotors"]) if rows else 1
    rot_cols = ["CTu", "CTl"] if n_rot == 2 else []
    ctl_cols = (["theta_u", "theta_l"] if n_rot == 2 else ["theta"]) if mode == "trim" else []
    head = [parameter] + ctl_cols + rot_cols + ["CT", "CP", "dCT to next", "dCP to next", "revs", "s", "periodic"]
    out = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for r in rows:
        cells = [str(r["level"])]
        cells += [f"{c:.3f}" for c in r["collectives_deg"]] if mode == "trim" else []
        cells += [f"{c:.5f}" for c in r["CT_rotors"]] if n_rot == 2 else []
        cells += [f"{r['CT']:.5f}", f"{r['CP']:.4e}",
                  "" if math.isnan(r["dCT"]) else f"{100 * r['dCT']:+.2f} %",
                  "" if math.isnan(r["dCP"]) else f"{100 * r['dCP']:+.2f} %",
                  str(r["revolutions"]), f"{r['seconds']:.0f}", "yes" if r["converged"] else "no"]  # fmt: skip
        out.append("| " + " | ".join(cells) + " |")
    return out


def conv_number(text: str):
    """Return ``text`` as a bool ("true"/"false", any case), else an int, else a float, else the text
    itself (command-line levels and settings).

    Parameters
    ----------
    text : str
        A command-line value.
    """
    if text.lower() in ("true", "false"):
        return text.lower() == "true"
    for t in (int, float):
        try:
            return t(text)
        except ValueError:
            pass
    return text


def main(argv=None):
    """The command line ``python -m coaxrotor.fvm.convergence PARAMETER|periodicity|averaging [options]``.

    Parameters
    ----------
    argv : list of str, optional
        The arguments (default ``sys.argv[1:]``).
    """
    ap = argparse.ArgumentParser(prog="python -m coaxrotor.fvm.convergence", description=__doc__.split("\n")[0])
    ap.add_argument("parameter")
    ap.add_argument("--case", default="harrington-2-coaxial", choices=tuple(CASES))
    ap.add_argument("--levels", nargs="+", default=None)
    ap.add_argument("--thrust", type=float, default=None)
    ap.add_argument("--mode", default="fixed", choices=MODES)
    ap.add_argument("--collectives-deg", type=float, nargs="+", default=None)
    ap.add_argument("--quick", action="store_true", help="start from FVMSettings.quick()")
    ap.add_argument("--set", nargs="*", default=(), metavar="FIELD=VALUE", help="base settings changes")
    ap.add_argument("--climb-ratio", type=float, default=0.0)
    ap.add_argument("--revolutions", type=int, default=64, help="length of the march of the averaging study")
    a = ap.parse_args(argv)
    levels = None if a.levels is None else [conv_number(x) for x in a.levels]
    base = FVMSettings.quick() if a.quick else FVMSettings()
    changes = {}
    for item in a.set:
        k, v = item.split("=", 1)
        changes[k] = conv_number(v)
    if changes:
        base = FVMSettings.from_mapping(changes, base=base)
    coll = None
    if a.collectives_deg is not None:
        coll = tuple(math.radians(c) for c in a.collectives_deg)
        coll = coll[0] if len(coll) == 1 else coll
    if a.parameter == "periodicity":
        periodicity_check(a.case, a.thrust, a.mode, base, a.climb_ratio, coll)
    elif a.parameter == "averaging":
        averaging_study(levels or (1, 2, 3, 4, 5, 6, 8), a.case, a.thrust, base, coll, a.revolutions, a.climb_ratio)
    else:
        convergence_study(a.parameter, levels, a.case, a.thrust, a.mode, base, coll, climb_ratio=a.climb_ratio)


if __name__ == "__main__":
    main()
