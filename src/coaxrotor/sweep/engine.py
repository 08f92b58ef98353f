"""Evaluation of a sweep chunk by chunk, in-process or scheduled by Dask, streamed to a zarr store.

One function evaluates a chunk (:func:`evaluate_chunk`: points i0..i1-1 of a
:class:`~coaxrotor.sweep.spec.SweepSpec`), the same whether it runs here or on a Dask worker, so a
sweep's results do not depend on the scheduler (bit-identical). Inside a chunk the points are
grouped by their case-file values (one case parsed and discretised per group); fixed-collective
coaxial groups go through the batched compiled kernel (:func:`coaxrotor.sweeps.batch_coaxial`),
trims through the one trim driver point by point. A point that fails carries ``converged = False``
and its message; a failed point never stops the sweep.

The store (:mod:`coaxrotor.sweep.store`) is written chunk by chunk as results arrive; a chunk is
marked done only after its data are written, so a killed sweep resumes where it stopped without
recomputing finished chunks, and memory is bounded by the chunks in flight, not by the sweep.
"""

from __future__ import annotations

import math
import os
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..io.case import CaseError, load_case
from .spec import RUN_AXES, SweepError, SweepSpec, case_document

# per-point outputs: name -> (dtype, units, description)
OUTPUTS = {
    "CT": ("f8", "1", "system thrust coefficient (one rotor's disk area; CT_upper + CT_lower)"),
    "CP": ("f8", "1", "system power coefficient (= CQ)"),
    "CT_upper": ("f8", "1", "upper (or only) rotor thrust coefficient"),
    "CT_lower": ("f8", "1", "lower rotor thrust coefficient (NaN for a single rotor)"),
    "CP_upper": ("f8", "1", "upper (or only) rotor power coefficient"),
    "CP_lower": ("f8", "1", "lower rotor power coefficient (NaN for a single rotor)"),
    "collective_upper": ("f8", "rad", "upper (or only) rotor collective"),
    "collective_lower": ("f8", "rad", "lower rotor collective (NaN for a single rotor)"),
    "FM": ("f8", "1", "figure of merit, Eq. 23 with computed power (hover meaning)"),
    "efficiency": ("f8", "1", "propulsive efficiency CT lambda_inf / CP (Eq. 31)"),
    "thrust": ("f8", "N", "system thrust"),
    "power": ("f8", "W", "system power"),
    "residual": ("f8", "1", "trim residual (relative) or station residual"),
    "n_iterations": ("i8", "1", "trim evaluations or station iterations"),
    "converged": ("?", "1", "the point met its tolerances"),
    "message": ("<U160", "", "why not, where converged is false ('converged' otherwise)"),
}


@dataclass(frozen=True)
class ChunkResult:
    """The values of one chunk of a sweep (:func:`evaluate_chunk`).

    Parameters
    ----------
    index : int
        Chunk number k.
    i0 : int
        First flat point index of the chunk.
    i1 : int
        One past its last point: the chunk covers [i0, i1).
    values : dict
        Output variable name (the keys of ``OUTPUTS``) -> array of the chunk's points, in the units
        ``OUTPUTS`` states.
    seconds : float
        Wall time of the evaluation [s].
    """

    index: int
    i0: int
    i1: int
    values: dict
    seconds: float

    @property
    def n_failed(self) -> int:
        """Number of points of the chunk that did not converge."""
        return int(np.sum(~self.values["converged"]))


_CASES: dict = {}


def _case_for(spec: SweepSpec, key: tuple, values: dict):
    """The parsed case of one combination of case-key values (cached per process)."""
    ck = (spec.fingerprint(), key)
    case = _CASES.get(ck)
    if case is None:
        import tomli_w

        doc = case_document(spec, values)
        fd, tmp = tempfile.mkstemp(suffix=".toml", prefix="coaxrotor-sweep-")
        try:
            with os.fdopen(fd, "wb") as fh:
                tomli_w.dump(doc, fh)
            case = load_case(tmp)
        except CaseError as exc:
            # name the axis values, not the temporary file
            text = str(exc).replace(tmp, "case")
            raise SweepError(f"{spec.path}: at {_describe(values)}: {text}") from None
        finally:
            Path(tmp).unlink(missing_ok=True)
        if len(_CASES) > 256:
            _CASES.clear()
        _CASES[ck] = case
    return case


def _describe(values: dict) -> str:
    return ", ".join(f"{k} = {v}" for k, v in values.items())


def _empty(n: int) -> dict:
    out = {}
    for name, (dtype, _, _) in OUTPUTS.items():
        if dtype == "f8":
            out[name] = np.full(n, np.nan)
        elif dtype == "i8":
            out[name] = np.zeros(n, dtype=np.int64)
        elif dtype == "?":
            out[name] = np.zeros(n, dtype=bool)
        else:
            out[name] = np.full(n, "", dtype=dtype)
    return out


def _fm(ct, cp):
    """Figure of merit (Eq. 23 with computed power; one rotor: CT^1.5/(sqrt 2 CP)) from the one
    implementation in :mod:`coaxrotor.metrics`; NaN where CT or CP is not positive."""
    from ..metrics import figure_of_merit_coleman

    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where((ct > 0) & (cp > 0), figure_of_merit_coleman(ct, cp), np.nan)


def _eta(ct, cp, climb_ratio):
    """Propulsive efficiency (Eq. 31, :func:`coaxrotor.metrics.propulsive_efficiency`) where climbing."""
    from ..metrics import propulsive_efficiency

    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where((cp > 0) & (climb_ratio > 0), propulsive_efficiency(ct, cp, climb_ratio), np.nan)


def _put(out, j, res, coaxial: bool):
    """Store one solver result (RotorResult or CoaxialResult) at index j."""
    norm = res.normalisation
    if coaxial:
        out["CT_upper"][j], out["CT_lower"][j] = res.upper.CT, res.lower.CT
        out["CP_upper"][j], out["CP_lower"][j] = res.upper.CP, res.lower.CP
        out["collective_upper"][j], out["collective_lower"][j] = res.upper.collective, res.lower.collective
    else:
        out["CT_upper"][j], out["CP_upper"][j], out["collective_upper"][j] = res.CT, res.CP, res.collective
    ct, cp = res.CT, res.CP
    out["CT"][j], out["CP"][j] = ct, cp
    out["FM"][j] = res.figure_of_merit if coaxial else _fm(np.array([ct]), np.array([cp]))[0]
    out["efficiency"][j] = _eta(np.array([ct]), np.array([cp]), np.array([res.climb_ratio]))[0]
    out["thrust"][j] = ct * norm.thrust_unit
    out["power"][j] = cp * norm.power_unit
    out["residual"][j] = res.residual
    out["n_iterations"][j] = res.n_iterations
    out["converged"][j] = bool(res.converged)
    out["message"][j] = str(res.message)[:160]


def evaluate_chunk(spec: SweepSpec, k: int) -> ChunkResult:
    """Evaluate chunk ``k`` of the sweep (the unit of work of every scheduler).

    Points are grouped by their case-key values; a point that fails is marked (``converged`` false and
    its message), never raised.

    Parameters
    ----------
    spec : SweepSpec
        The validated sweep.
    k : int
        Chunk number, 0 <= k < ``spec.n_chunks``.

    Returns
    -------
    ChunkResult
        The chunk's output values and its wall time.
    """
    from ..bemt import prepare_coaxial, prepare_rotor, solve_coaxial, solve_rotor
    from ..sweeps import batch_coaxial
    from ..trim import trim_coaxial, trim_rotor

    t0 = time.perf_counter()
    i0, i1 = spec.chunk_range(k)
    n = i1 - i0
    vals = spec.axis_values(i0, i1)
    out = _empty(n)
    case_names = [a.name for a in spec.axes if not a.is_run_axis]
    keys = [tuple(vals[nm][j] for nm in case_names) for j in range(n)] if case_names else [()] * n
    groups: dict = {}
    for j, key in enumerate(keys):
        groups.setdefault(key, []).append(j)
    for key, idx in groups.items():
        case_values = dict(zip(case_names, key))
        try:
            case = _case_for(spec, key, case_values)
        except SweepError as exc:
            for j in idx:
                out["message"][j] = str(exc)[:160]
            continue
        idx = np.asarray(idx)
        settings, op = case.settings, case.operating
        coaxial = spec.evaluate in ("fixed-collective", "torque-balance", "equal-thrust")
        prep = prepare_coaxial(case.rotor, settings) if coaxial else prepare_rotor(case.rotor, settings)

        def run_col(name, default):
            if name in vals:
                return np.asarray(vals[name], dtype=float)[idx]
            return np.full(idx.size, default)

        if spec.evaluate == "fixed-collective":
            cu = np.radians(run_col("collective_deg", _first(case.run.collective, 0.0, deg=True)))
            cl = np.radians(run_col("collective_lower_deg", math.nan)) if "collective_lower_deg" in vals else cu
            if settings.upper_inflow == "isolated" and op.lower_speed_ratio == 1.0:  # the batch: one rotor speed
                try:
                    b = batch_coaxial(prep, op.tip_speed_for(prep.upper.radius),
                                      op.climb_speed / op.tip_speed_for(prep.upper.radius), cu, cl, settings,
                                      op.atmosphere)
                except Exception as exc:  # noqa: BLE001 - an invalid point is a reported outcome
                    for j in idx:
                        out["message"][j] = f"{type(exc).__name__}: {exc}"[:160]
                    continue
                _put_batch(out, idx, b, prep, op)
                continue
            for j, a, c in zip(idx, cu, cl):
                _guarded(out, j, lambda: solve_coaxial(prep, op, float(a), float(c), settings), True)
        elif spec.evaluate in ("torque-balance", "equal-thrust"):
            cts = run_col("CT", _first(case.run.CT, math.nan))
            for j, ct in zip(idx, cts):
                _guarded(out, j, lambda: trim_coaxial(prep, op, float(ct), spec.evaluate, settings), True)
        elif spec.evaluate == "single-thrust":
            cts = run_col("CT", _first(case.run.CT, math.nan))
            for j, ct in zip(idx, cts):
                _guarded(out, j, lambda: trim_rotor(prep, op, float(ct), settings), False)
        else:
            cols = np.radians(run_col("collective_deg", _first(case.run.collective, 0.0, deg=True)))
            for j, c in zip(idx, cols):
                _guarded(out, j, lambda: solve_rotor(prep, op, float(c), settings), False)
    return ChunkResult(k, i0, i1, out, time.perf_counter() - t0)


def _first(values, default, deg=False):
    if not values:
        return default
    return math.degrees(values[0]) if deg else values[0]


def _guarded(out, j, fn, coaxial):
    try:
        _put(out, j, fn(), coaxial)
    except Exception as exc:  # noqa: BLE001 - one bad point must not stop a sweep; it is reported
        out["converged"][j] = False
        out["message"][j] = f"{type(exc).__name__}: {exc}"[:160]


def _put_batch(out, idx, b, prep, op):
    """Store a batch of fixed-collective coaxial solutions."""
    from ..results import Normalisation

    ts = b.tip_speed
    area = prep.coaxial.disk_area
    rho = op.atmosphere.density
    ct, cp = b.CT, b.CP
    out["CT_upper"][idx], out["CT_lower"][idx] = b.CT_upper, b.CT_lower
    out["CP_upper"][idx], out["CP_lower"][idx] = b.CQ_upper, b.CQ_lower
    out["collective_upper"][idx], out["collective_lower"][idx] = b.collective_upper, b.collective_lower
    out["CT"][idx], out["CP"][idx] = ct, cp
    out["FM"][idx] = _fm(ct, cp)
    out["efficiency"][idx] = _eta(ct, cp, b.climb_ratio)
    norm = Normalisation(area, 1.0, rho, prep.coaxial.radius)
    out["thrust"][idx] = ct * norm.thrust_unit * ts**2
    out["power"][idx] = cp * norm.power_unit * ts**3
    out["residual"][idx] = 0.0
    out["converged"][idx] = b.converged
    out["message"][idx] = np.where(b.converged, "converged", "unconverged stations")
