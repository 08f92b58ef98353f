"""The one trim driver: controls -> residuals, Newton with the model's Jacobian, bracketing fallback.

Every trim of the package is a root of residuals g(x) = 0 in a few controls x (collectives, a
differential collective, a thrust split) inside bounds. The paper trims "by finding a trim Jacobian
and iterating the controls" with Newton-Raphson (section "Optimum Hovering Coaxial Rotor"); where
the model gives the Jacobian exactly (the BEMT's implicit derivatives, the design sensitivities)
Newton converges quadratically, and where it does not (stall flattens the lift curve, a step leaves
the bounds) a bracketing method on one control takes over. The pieces, each written once:

* :func:`newton_step` -- the limited Newton step -J^-1 g (used directly by the free-wake trim,
  whose residuals are revolution averages of a marching wake);
* :func:`solve_newton` -- damped Newton in n controls (backtracking on the scaled residual norm);
* :func:`solve_scalar` -- one control: safeguarded Newton (bisection inside a known bracket), then
  a scan for a sign change and Brent's method;
* :func:`find_brackets` / :func:`bracketed_root` -- the bracketing fallback, for callers that must
  choose among several roots (the fold-back of a torque-balanced sweep through stall).

Callers keep the contract of a trim that cannot be met: they receive a :class:`ControlSolution`
with ``converged = False``, the best point and the reason, never an exception for a physical
impossibility.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable, NamedTuple

import numpy as np
from scipy.optimize import brentq

RELATIVE_TOLERANCE = 1e-10  # the trims' default on scaled residuals (the paper: 0.05%)


class ControlResiduals(NamedTuple):
    """One evaluation of a trim: residuals, their Jacobian and how to judge them (an immutable named
    tuple: a trim makes one per evaluation, and a frozen dataclass' field-by-field construction
    cost a microsecond and a half of each).

    Attributes
    ----------
    values : tuple of float
        Residuals g(x), n of them (scaled as the caller chooses, e.g. relative thrust error).
    jacobian : tuple or None
        dg/dx, n x n (nested tuples, row-major), or None where the model gives none.
    norm : float
        The scaled residual norm compared with the tolerance.
    newton_usable : bool, optional
        False stops Newton (e.g. a rotor past stall, thrust falling with collective). Default True.
    settled : bool, optional
        False while the inner solves have not converged (a trim converges only when settled). Default True.
    """

    values: tuple
    jacobian: tuple | None
    norm: float
    newton_usable: bool = True
    settled: bool = True


@dataclass(frozen=True)
class ControlSolution:
    """Outcome of a trim: the controls reached, whether the residuals met the tolerance, and how.

    Parameters
    ----------
    x : tuple of float
        The controls reached (e.g. collectives [rad]).
    converged : bool
        The scaled residual met the tolerance (and the inner solves settled).
    n_evaluations : int
        Residual evaluations used.
    residual : float
        The final scaled residual norm.
    method : str
        ``"newton"`` or ``"bracketing"``.
    message : str
        ``"converged"``, or why not.
    samples : tuple, optional
        ``(xs, gs)`` of a failed scan, for the caller's explanation (empty otherwise).
    """

    x: tuple
    converged: bool
    n_evaluations: int
    residual: float
    method: str  # "newton" or "bracketing"
    message: str
    samples: tuple = ()  # (x, g) of a failed scan, for the caller's explanation


def newton_step(values, jacobian, max_step: float = math.inf):
    """The Newton step s solving J s = -g, scaled down so that max|s| <= ``max_step``.

    1x1 and 2x2 systems are solved in closed form on Python floats (the trims' sizes; a trim's own
    overhead counts against its speed), larger ones by LU.

    Parameters
    ----------
    values : sequence of float or numpy.ndarray
        Residuals g, n of them.
    jacobian : nested sequence or numpy.ndarray
        dg/dx, n x n.
    max_step : float, optional
        Largest control change of any component (in the controls' unit, e.g. rad; default unlimited).

    Returns
    -------
    numpy.ndarray or None
        The step s (n,), or None where J is singular or not finite.
    """
    s = _newton_step(values, jacobian, max_step)
    return None if s is None else np.array(s)


def _newton_step(values, jacobian, max_step):
    """:func:`newton_step` as a list of floats (what :func:`solve_newton` iterates on)."""
    if type(values) is tuple and len(values) == 2 and type(jacobian) is tuple:
        # the coaxial trims' case (two residuals, a nested-tuple Jacobian): no conversions
        g = values
        (a, b), (c, d) = jacobian
        n = 2
    else:
        g = [float(v) for v in np.ravel(values)] if isinstance(values, np.ndarray) else [float(v) for v in values]
        n = len(g)
        if n <= 2:
            flat = [float(v) for v in (np.ravel(jacobian) if isinstance(jacobian, np.ndarray) else _flat(jacobian))]
            if n == 2:
                a, b, c, d = flat
    if n == 1:
        d = flat[0]
        if not math.isfinite(d) or d == 0.0:
            return None
        s = [-g[0] / d]
    elif n == 2:
        det = a * d - b * c
        if not math.isfinite(det) or abs(det) < 1e-30:
            return None
        s = [-(d * g[0] - b * g[1]) / det, -(a * g[1] - c * g[0]) / det]
    else:
        try:
            s = list(-np.linalg.solve(np.asarray(jacobian, dtype=float), np.asarray(g)))
        except np.linalg.LinAlgError:
            return None
    if not all(math.isfinite(v) for v in s):
        return None
    big = max(abs(v) for v in s)
    if big > max_step:
        s = [v * (max_step / big) for v in s]
    return s


def _flat(nested):
    out = []
    for row in nested:
        if isinstance(row, (tuple, list)):
            out.extend(row)
        else:
            out.append(row)
    return out


def solve_newton(evaluate: Callable[[np.ndarray], ControlResiduals], x0, low: float, high: float, *,
                 tolerance: float = RELATIVE_TOLERANCE, max_evaluations: int = 60, max_step: float = 0.1,
                 max_halvings: int = 10) -> tuple[ControlSolution, ControlResiduals]:
    """Damped Newton-Raphson on n controls within [low, high] (the paper's trim-Jacobian iteration).

    Each step is limited to ``max_step`` and halved until the scaled residual norm decreases (so a
    nearly singular Jacobian cannot make the iteration oscillate); Newton stops when an evaluation is
    not ``newton_usable``, the Jacobian is singular or no halving helps.

    Parameters
    ----------
    evaluate : callable
        ``evaluate(x) -> ControlResiduals``, x the controls as a tuple of floats.
    x0 : array_like
        Starting controls (clipped into [low, high]).
    low : float
        Lower bound of every control (e.g. a collective [rad]).
    high : float
        Upper bound of every control.
    tolerance : float, optional
        Converged when the scaled residual norm <= tolerance and the evaluation is settled
        (default :data:`RELATIVE_TOLERANCE`).
    max_evaluations : int, optional
        Largest number of evaluations (default 60).
    max_step : float, optional
        Largest change of a control per step (default 0.1, in the controls' unit).
    max_halvings : int, optional
        Step halvings tried before Newton gives up (default 10).

    Returns
    -------
    tuple of (ControlSolution, ControlResiduals)
        The solution and the last accepted evaluation (the caller's model is left at the last
        evaluated point, which is the accepted one unless a rejected trial came last: callers
        re-evaluate when they need it).
    """
    x = tuple(min(max(float(v), low), high) for v in np.ravel(x0))
    cur = evaluate(x)
    n_eval = 1

    def done(r: ControlResiduals):
        return r.norm <= tolerance and r.settled

    while n_eval < max_evaluations and not done(cur):
        if not cur.newton_usable or cur.jacobian is None:
            break
        step = _newton_step(cur.values, cur.jacobian, max_step)
        if step is None:
            break
        t = 1.0
        accepted = False
        for _ in range(max_halvings):
            trial = tuple([xi + t * si for xi, si in zip(x, step)])
            if low <= min(trial) and max(trial) <= high:
                new = evaluate(trial)
                n_eval += 1
                if new.norm < cur.norm or new.norm <= tolerance:
                    x, cur, accepted = trial, new, True
                    break
            t *= 0.5
        if not accepted:
            break
    ok = done(cur)
    msg = "converged" if ok else f"Newton stopped at scaled residual {cur.norm:.3g}"
    return ControlSolution(x, ok, n_eval, float(cur.norm), "newton", msg), cur


def find_brackets(f: Callable[[float], float], low: float, high: float, n: int = 24, *, first_only: bool = True):
    """Sign changes of ``f`` on an n-point grid over [low, high].

    Parameters
    ----------
    f : callable
        ``f(x) -> float``.
    low : float
        Start of the grid.
    high : float
        End of the grid.
    n : int, optional
        Grid points (default 24).
    first_only : bool, optional
        Stop at the first sign change (default True).

    Returns
    -------
    tuple
        ``(intervals, (xs, values))``: a list of (a, b) intervals with a sign change and the samples
        evaluated.
    """
    xs = np.linspace(low, high, n)
    vals = []
    found = []
    for i, x in enumerate(xs):
        v = float(f(float(x)))
        vals.append(v)
        if i and math.isfinite(v) and math.isfinite(vals[i - 1]) and vals[i - 1] * v <= 0.0:
            found.append((float(xs[i - 1]), float(x)))
            if first_only:
                break
    return found, (xs[: len(vals)], np.asarray(vals))


class _NonFinite(Exception):
    pass


def bracketed_root(f: Callable[[float], float], a: float, b: float, xtol: float = 1e-13):
    """Brent's method on a sign-change interval [a, b].

    Never raises for the function's sake: where f at the ends does not change sign (a bracket found on
    another evaluation of a path-dependent function) or f is not finite somewhere inside, the finite
    sample with the smallest |f| is returned (the midpoint where there is none), so the caller judges
    the residual at x and reports a trim that was not met.

    Parameters
    ----------
    f : callable
        ``f(x) -> float``.
    a : float
        One end of the interval.
    b : float
        The other end.
    xtol : float, optional
        Absolute tolerance on x (default 1e-13).

    Returns
    -------
    tuple of (float, int)
        The root x and the number of calls of f.
    """
    calls = [0]
    best = [0.5 * (a + b), math.inf]

    def fc(x):
        calls[0] += 1
        v = float(f(x))
        if not math.isfinite(v):
            raise _NonFinite
        if abs(v) < best[1]:
            best[0], best[1] = float(x), abs(v)
        return v

    try:
        x = brentq(fc, a, b, xtol=xtol, rtol=4 * np.finfo(float).eps, maxiter=200)
    except (_NonFinite, ValueError, RuntimeError):
        return float(best[0]), calls[0]
    return float(x), calls[0]


def solve_scalar(evaluate: Callable[[float], tuple], x0: float, low: float, high: float, *,
                 tolerance: float = RELATIVE_TOLERANCE, scale: float = 1.0, increasing: bool = False,
                 max_step: float = math.inf, max_newton: int = 40, scan_points: int = 24,
                 scan_range: tuple | None = None, prefer: float | None = None,
                 xtol: float = 1e-13) -> ControlSolution:
    """One control x in [low, high] with g(x) = 0.

    Safeguarded Newton: once the residual has changed sign, the interval is kept and a step that
    leaves it is replaced by bisection. Before a sign change is seen, a step that leaves [low, high],
    a non-finite slope, or (with ``increasing``) a slope <= 0 ends Newton; then a scan over
    ``scan_range`` looks for a sign change and Brent's method finds the root. Without one, the sample
    closest to zero is returned with ``converged = False`` and the scan's samples for the caller's
    message.

    Parameters
    ----------
    evaluate : callable
        ``evaluate(x) -> (g, dg/dx)``.
    x0 : float
        Starting value (clipped into [low, high]).
    low : float
        Lower bound of x (e.g. a collective [rad]).
    high : float
        Upper bound of x.
    tolerance : float, optional
        Converged when |g| <= tolerance * scale (default :data:`RELATIVE_TOLERANCE`).
    scale : float, optional
        Scale of g (default 1).
    increasing : bool, optional
        g must rise with x (as thrust with collective): a slope <= 0 ends Newton. Default False.
    max_step : float, optional
        Largest Newton step (default unlimited).
    max_newton : int, optional
        Largest number of Newton evaluations (default 40).
    scan_points : int, optional
        Grid points of the scan (default 24).
    scan_range : tuple of float, optional
        (low, high) of the scan (default [low, high]).
    prefer : float, optional
        Pick the sign change nearest this x (e.g. the previous point of a continuation) rather than
        the first.
    xtol : float, optional
        Brent's absolute tolerance on x (default 1e-13).

    Returns
    -------
    ControlSolution
        ``x`` is a 1-tuple.
    """
    x = min(max(float(x0), low), high)
    x_neg = x_pos = None  # latest samples with g < 0 and g > 0: a sign-change interval once both exist
    n = 0
    for n in range(1, max_newton + 1):
        g, dg = evaluate(x)
        if not math.isfinite(g):
            break
        if abs(g) <= tolerance * scale:
            return ControlSolution((x,), True, n, abs(g) / scale, "newton", "converged")
        if g > 0:
            x_pos = x
        else:
            x_neg = x
        slope_ok = math.isfinite(dg) and dg != 0.0 and (dg > 0.0 or not increasing)
        cand = x - g / dg if slope_ok else math.nan
        if math.isfinite(cand) and abs(cand - x) > max_step:
            cand = x + math.copysign(max_step, cand - x)
        if x_neg is not None and x_pos is not None:
            a, b = min(x_neg, x_pos), max(x_neg, x_pos)
            if not (a < cand < b):
                cand = 0.5 * (a + b)
        elif not slope_ok or not (low <= cand <= high):
            break
        x = cand
    return _scan_solution(lambda v: evaluate(v)[0], scan_range or (low, high), scan_points, tolerance, scale,
                          n, xtol, prefer)


def _scan_solution(f, scan_range, scan_points, tolerance, scale, n_prev, xtol, prefer):
    count = [0]

    def fc(v):
        count[0] += 1
        return f(v)

    found, (xs, vals) = find_brackets(fc, scan_range[0], scan_range[1], scan_points, first_only=prefer is None)
    if not found:
        finite = np.isfinite(vals)
        k = int(np.nanargmin(np.where(finite, np.abs(vals), np.nan))) if finite.any() else len(xs) // 2
        return ControlSolution((float(xs[k]),), False, n_prev + count[0], float(abs(vals[k])) / scale,
                               "bracketing", "no sign change of the residual in the range",
                               (tuple(map(float, xs)), tuple(map(float, vals))))
    pick = found[0] if prefer is None else min(found, key=lambda ab: abs(0.5 * (ab[0] + ab[1]) - prefer))
    x, calls = bracketed_root(f, *pick, xtol=xtol)
    g = f(x)
    res = abs(g) / scale
    ok = res <= max(tolerance, 1e-8)
    return ControlSolution((x,), ok, n_prev + count[0] + calls + 1, res, "bracketing",
                           "converged" if ok else f"bracketing ended with relative residual {res:.3g}")
