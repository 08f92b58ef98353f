"""Orchestration on top of the solvers: interference factors that need extra isolated runs,
hover sweeps, and the comparison of a model with measured CT-CP points."""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from .bemt.solver import BEMTSettings, prepare_coaxial, prepare_rotor
from .controls import bracketed_root, find_brackets
from .geometry import CoaxialRotor
from .metrics import CoaxialInducedFactors, coaxial_induced_factors, induced_power_factor
from .operating import OperatingPoint
from .results import CoaxialResult, RotorResult
from .trim import CollectiveRange, trim_coaxial, trim_rotor


def interference_factors(coaxial, operating: OperatingPoint, result: CoaxialResult,
                         settings: BEMTSettings = BEMTSettings()) -> CoaxialInducedFactors:
    """Induced power factors kappa_net, kappa_int, kappa_upper, kappa_lower of a coaxial solution.

    Runs the lower rotor alone, trimmed to its coaxial thrust (docs/theory.md, Metrics: kappa_int is
    interference only).

    Parameters
    ----------
    coaxial : CoaxialRotor
        The coaxial that ``result`` was computed for.
    operating : OperatingPoint
        Its flight condition.
    result : CoaxialResult
        The coaxial solution.
    settings : BEMTSettings, optional
        BEMT settings (default ``BEMTSettings()``, the paper's).

    Returns
    -------
    CoaxialInducedFactors
    """
    prep = prepare_coaxial(coaxial, settings)
    iso = trim_rotor(prep.lower, operating, result.lower.CT, settings)
    return coaxial_induced_factors(result, iso)


@dataclass(frozen=True)
class HoverSweep:
    """Trimmed hover (or climb) solutions over a list of thrust coefficients.

    Parameters
    ----------
    target_CT : numpy.ndarray
        The thrust coefficients asked for [-] (the system's for a coaxial).
    results : tuple
        RotorResult or CoaxialResult per point.
    converged : numpy.ndarray of bool
        Whether each trim converged.
    """

    target_CT: np.ndarray
    results: tuple  # RotorResult or CoaxialResult per point
    converged: np.ndarray

    def values(self, fn) -> np.ndarray:
        """Return ``fn(result)`` of every point, NaN where the trim did not converge.

        Parameters
        ----------
        fn : callable
            ``fn(result) -> float``, e.g. ``lambda r: r.CP``.

        Returns
        -------
        numpy.ndarray
        """
        return np.array([fn(r) if c else np.nan for r, c in zip(self.results, self.converged)])


def sweep_single(rotor, operating, targets, settings=BEMTSettings(), collective_range=CollectiveRange()) -> HoverSweep:
    """Trim a single rotor to each thrust coefficient of ``targets``.

    Parameters
    ----------
    rotor : Rotor
        The rotor.
    operating : OperatingPoint
        Flight condition.
    targets : sequence of float
        Thrust coefficients CT [-].
    settings : BEMTSettings, optional
        BEMT settings (default ``BEMTSettings()``, the paper's).
    collective_range : CollectiveRange, optional
        Collective limits [rad] the trims search (default -10 .. 40 deg).

    Returns
    -------
    HoverSweep
    """
    prep = prepare_rotor(rotor, settings)
    res = tuple(trim_rotor(prep, operating, float(t), settings, collective_range) for t in targets)
    return HoverSweep(np.asarray(targets, float), res, np.array([r.converged for r in res]))


def sweep_coaxial(coaxial, operating, targets, mode="torque-balance", settings=BEMTSettings(),
                  collective_range=CollectiveRange()) -> HoverSweep:
    """Trim a coaxial to each system thrust coefficient of ``targets``.

    Parameters
    ----------
    coaxial : CoaxialRotor
        The coaxial.
    operating : OperatingPoint
        Flight condition.
    targets : sequence of float
        System thrust coefficients CW = CTu + CTl [-].
    mode : str, optional
        ``"torque-balance"`` (CQu = CQl, default) or ``"equal-thrust"``.
    settings : BEMTSettings, optional
        BEMT settings (default ``BEMTSettings()``, the paper's).
    collective_range : CollectiveRange, optional
        Collective limits [rad] the trims search (default -10 .. 40 deg).

    Returns
    -------
    HoverSweep
    """
    prep = prepare_coaxial(coaxial, settings)
    res = tuple(trim_coaxial(prep, operating, float(t), mode, settings, collective_range) for t in targets)
    return HoverSweep(np.asarray(targets, float), res, np.array([r.converged for r in res]))


# ---- comparison with measurements -------------------------------------------------------------
@dataclass(frozen=True)
class PointComparison:
    """One measured point against the model (:func:`compare_with_measurements`).

    Parameters
    ----------
    configuration : str
        ``"coaxial"`` or ``"single"``.
    rotors_running : str
        Which rotors ran.
    tip_speed_ft_s : float
        Tip speed [ft/s], as measured.
    CT : float
        Measured thrust coefficient [-] (the model is trimmed to it).
    CP_measured : float
        Measured power coefficient [-].
    CP_model : float
        The model's power coefficient [-] (NaN where the trim failed).
    relative_error : float
        (model - measured) / measured [-].
    converged : bool
        The trim converged.
    message : str
        The trim's message.
    collective_upper : float
        Upper (or the single rotor's) collective [rad].
    collective_lower : float
        Lower collective [rad] (NaN for single runs).
    """

    configuration: str
    rotors_running: str
    tip_speed_ft_s: float
    CT: float
    CP_measured: float
    CP_model: float
    relative_error: float  # (model - measured) / measured
    converged: bool
    message: str
    collective_upper: float  # [rad] (the single rotor's collective for single runs)
    collective_lower: float  # [rad] (nan for single runs)


@dataclass(frozen=True)
class SetSummary:
    """Errors of one measured set (configuration, rotors running, tip speed).

    Parameters
    ----------
    configuration : str
        ``"coaxial"`` or ``"single"``.
    rotors_running : str
        Which rotors ran.
    tip_speed_ft_s : float
        Tip speed [ft/s].
    n : int
        Converged points.
    rms_error : float
        RMS relative CP error [-] (a fraction) over the converged points.
    max_abs_error : float
        Largest |relative CP error| [-].
    """

    configuration: str
    rotors_running: str
    tip_speed_ft_s: float
    n: int
    rms_error: float  # RMS relative CP error (fraction) over converged points
    max_abs_error: float


@dataclass(frozen=True)
class Comparison:
    """A model compared with measured points.

    Parameters
    ----------
    points : tuple of PointComparison
        Every point compared.
    summary : tuple of SetSummary
        One per measured set, in the order first met.
    """

    points: tuple[PointComparison, ...]
    summary: tuple[SetSummary, ...]

    def summary_for(self, rotors_running: str, tip_speed_ft_s: float) -> SetSummary:
        """Return the summary of one set (KeyError if there is none).

        Parameters
        ----------
        rotors_running : str
            Which rotors ran.
        tip_speed_ft_s : float
            Tip speed [ft/s].

        Returns
        -------
        SetSummary
        """
        for s in self.summary:
            if s.rotors_running == rotors_running and math.isclose(s.tip_speed_ft_s, tip_speed_ft_s):
                return s
        raise KeyError((rotors_running, tip_speed_ft_s))


def _fvm_trims(coaxial: CoaxialRotor, points, atmosphere, fvm_settings, progress) -> list:
    """Free-wake trims of ``points`` (helper of :func:`compare_with_measurements`): one
    :func:`coaxrotor.fvm.trim_sweep_fvm` per configuration, rotors running and tip speed, its
    points in increasing thrust; returns the solutions in the order of ``points``."""
    from .fvm.settings import FVMSettings
    from .fvm.solver import trim_sweep_fvm
    from .operating import FT

    fvm_settings = fvm_settings if fvm_settings is not None else FVMSettings()
    groups: dict = {}
    for i, p in enumerate(points):
        groups.setdefault((p.configuration, p.rotors_running, p.tip_speed_ft_s), []).append(i)
    solved = [None] * len(points)
    for (config, running, tip_ft_s), idx in groups.items():
        idx = sorted(idx, key=lambda i: points[i].CT)
        system = coaxial if config == "coaxial" else (coaxial.lower if "lower" in running else coaxial.upper)
        op = OperatingPoint(tip_speed=tip_ft_s * FT, atmosphere=atmosphere)
        callback = progress(f"{config} ({running}) at {tip_ft_s:g} ft/s", len(idx)) if progress else None
        for i, sol in zip(idx, trim_sweep_fvm(system, op, [points[i].CT for i in idx], fvm_settings,
                                              progress=callback)):
            solved[i] = sol
    return solved


def compare_with_measurements(coaxial: CoaxialRotor, points, settings: BEMTSettings = BEMTSettings(),
                              *, min_CT: float = 0.0, max_CT_over_sigma: float = math.inf,
                              atmosphere=None, model: str = "bemt", fvm_settings=None,
                              fvm_progress=None) -> Comparison:
    """Trim the model to each measured thrust as that configuration was flown and compare CP.

    Torque balance for a coaxial, the rotor alone otherwise. ``model="fvm"`` trims the free-vortex
    wake instead of the BEMT (:func:`coaxrotor.fvm.trim_sweep_fvm`: the points of one
    configuration and tip speed in order of thrust, one wake continued from point to point).

    Parameters
    ----------
    coaxial : CoaxialRotor
        The model.
    points : iterable
        Objects with configuration, rotors_running, tip_speed_ft_s, CT, CP (e.g.
        :func:`coaxrotor.cases.harrington.load_measurements` or :class:`coaxrotor.io.measurements.MeasuredPoint`).
    settings : BEMTSettings, optional
        BEMT settings (default ``BEMTSettings()``).
    min_CT : float, optional
        Points with CT <= min_CT [-] are skipped (default 0).
    max_CT_over_sigma : float, optional
        Points with CT / sigma above it (sigma of the rotors running) are skipped (default no limit).
    atmosphere : Atmosphere, optional
        Air (default ``Atmosphere()``, ISA sea level).
    model : str, optional
        "bemt" (default, with ``settings``) or "fvm" (the free-vortex wake with ``fvm_settings``).
    fvm_settings : FVMSettings, optional
        Free-wake settings for ``model="fvm"`` (default ``FVMSettings()``, the converged defaults).
    fvm_progress : callable, optional
        For ``model="fvm"``: called as ``fvm_progress(label, n_points)`` before each configuration's
        sweep, and it returns the progress callback of that sweep (or None).

    Returns
    -------
    Comparison
    """
    from .operating import FT, Atmosphere

    if model not in ("bemt", "fvm"):
        raise ValueError(f"model = {model!r}: expected 'bemt' or 'fvm'")
    atm = atmosphere if atmosphere is not None else Atmosphere()
    prep = prepare_coaxial(coaxial, settings)
    kept = []
    for p in points:
        coax = p.configuration == "coaxial"
        sigma = prep.coaxial.solidity if coax else prep.upper.solidity
        if p.CT <= min_CT or p.CT / sigma > max_CT_over_sigma:
            continue
        kept.append(p)
    if model == "fvm":
        solved = _fvm_trims(coaxial, kept, atm, fvm_settings, fvm_progress)
    rows = []
    for i, p in enumerate(kept):
        op = OperatingPoint(tip_speed=p.tip_speed_ft_s * FT, atmosphere=atm)
        if model == "fvm":
            res = solved[i]
            cp, cu = res.CP, res.rotors[0].collective
            cl = res.rotors[1].collective if res.is_coaxial else math.nan
        elif p.configuration == "coaxial":
            res = trim_coaxial(prep, op, p.CT, "torque-balance", settings)
            cp, cu, cl = res.CP, res.upper.collective, res.lower.collective
        else:
            rotor = prep.lower if "lower" in p.rotors_running else prep.upper
            res = trim_rotor(rotor, op, p.CT, settings)
            cp, cu, cl = res.CP, res.collective, math.nan
        err = cp / p.CP - 1.0 if res.converged else math.nan
        rows.append(PointComparison(p.configuration, p.rotors_running, p.tip_speed_ft_s, p.CT, p.CP,
                                    cp if res.converged else math.nan, err, res.converged, res.message, cu, cl))
    keys = []
    for r in rows:
        k = (r.configuration, r.rotors_running, r.tip_speed_ft_s)
        if k not in keys:
            keys.append(k)
    summary = []
    for k in keys:
        errs = np.array([r.relative_error for r in rows
                         if (r.configuration, r.rotors_running, r.tip_speed_ft_s) == k and r.converged])
        n = errs.size
        rms = float(np.sqrt(np.mean(errs**2))) if n else math.nan
        mx = float(np.max(np.abs(errs))) if n else math.nan
        summary.append(SetSummary(k[0], k[1], k[2], n, rms, mx))
    return Comparison(tuple(rows), tuple(summary))


def torque_balanced_collective_sweep(coaxial, operating, collectives_upper, settings: BEMTSettings = BEMTSettings(),
                                     lower_offset_range=(math.radians(-8.0), math.radians(15.0))):
    """For each upper collective, the lower collective that balances the torque (CQu = CQl).

    Found by the trim driver's bracketing (a scan for sign changes, then Brent's method) on the lower
    collective; the thrust is whatever results. Unlike a thrust trim this follows the rotor through
    stall, where thrust falls as the collective rises (the fold-back of the paper's Figs. 32-33).

    Parameters
    ----------
    coaxial : CoaxialRotor
        The coaxial.
    operating : OperatingPoint
        Flight condition.
    collectives_upper : array_like
        Upper collectives [rad].
    settings : BEMTSettings, optional
        BEMT settings (default ``BEMTSettings()``).
    lower_offset_range : tuple of float, optional
        Range of the lower collective relative to the upper [rad] (default -8 .. 15 deg).

    Returns
    -------
    tuple of CoaxialResult
        One per upper collective; a point with no balance in the range has ``converged=False`` and
        says so.
    """
    from .bemt import solve_coaxial

    prep = prepare_coaxial(coaxial, settings)
    out = []
    for cu in np.atleast_1d(collectives_upper):
        cu = float(cu)

        def imbalance(cl):
            return solve_coaxial(prep, operating, cu, cl, settings).torque_imbalance

        lo, hi = cu + lower_offset_range[0], cu + lower_offset_range[1]
        lo, hi = max(lo, -math.pi / 2 + 1e-6), min(hi, math.pi / 2 - 1e-6)
        changes, (grid, vals) = find_brackets(imbalance, lo, hi, 12, first_only=False)
        if not changes:
            j = int(np.argmin(np.abs(vals)))
            r = solve_coaxial(prep, operating, cu, float(grid[j]), settings)
            out.append(replace(r, converged=False, message=f"no torque balance for lower collective in "
                                                           f"[{math.degrees(lo):.1f}, {math.degrees(hi):.1f}] deg"))
            continue
        # at low lower pitch a second balance can exist with the lower rotor in the brake state
        # (negative thrust, the turbulent-wake correction): the first balance with lifting lower
        # rotor is taken, the first of all where there is none
        first = None
        for a, b in changes:
            cl, _ = bracketed_root(imbalance, a, b, xtol=1e-12)
            r = solve_coaxial(prep, operating, cu, cl, settings)
            first = first or r
            if r.lower.CT > 0:
                break
        else:
            r = first
        out.append(r)
    return tuple(out)
