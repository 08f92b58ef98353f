"""Comparison of a propeller model with measured J-CT-CP points; RMS errors per data set.

For each measured point the model is run at the measured J and rpm (and, for files with a
``beta075_deg`` column, at the measured blade angle). Errors: CT and CP relative,
(model - measured) / measured; efficiency absolute, model - measured (efficiency points). The RMS
of each is taken over the points whose MEASURED efficiency exceeds ``efficiency_threshold``
(issue 6: 0.3) with positive measured thrust and power (a windmilling point, CT < 0 and CP < 0, has a
positive J CT/CP that is no efficiency), per data set (one UIUC run, i.e. one rpm, or one blade
angle). Floors (issue 6):
RMS CT and CP errors within 10% and RMS efficiency error within 0.05.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..bemt.solver import prepare_rotor
from ..bemt import solve_rotor
from ..operating import Atmosphere
from .conventions import operating_point
from .models import PropellerModel, PropellerPhysics
from .solver import SEA_LEVEL, point_from_result

EFFICIENCY_THRESHOLD = 0.3
FLOOR_CT = 0.10
FLOOR_CP = 0.10
FLOOR_ETA = 0.05


@dataclass(frozen=True)
class MeasuredPropellerPoint:
    """One measured point in the propeller convention (:mod:`coaxrotor.propeller.conventions`).

    Parameters
    ----------
    J : float
        Advance ratio V / (n D) [-].
    CT_prop : float
        T / (rho n^2 D^4) [-].
    CP_prop : float
        P / (rho n^3 D^5) [-].
    rpm : float
        Rotational speed [rev/min].
    group : str
        The data set it belongs to (a run name, or "beta=25deg", or "rpm=5000").
    beta075 : float, optional
        Blade angle at 0.75R [rad] when the file gives it (NaN otherwise).
    efficiency : float, optional
        As given in the file (NaN if absent).
    line : int, optional
        Line number in the file.
    """

    J: float
    CT_prop: float
    CP_prop: float
    rpm: float
    group: str
    beta075: float = math.nan
    efficiency: float = math.nan
    line: int = 0

    @property
    def efficiency_from_coefficients(self) -> float:
        """Efficiency J CT_prop / CP_prop [-] (NaN where CP_prop = 0)."""
        return self.J * self.CT_prop / self.CP_prop if self.CP_prop != 0 else math.nan

    @property
    def measured_efficiency(self) -> float:
        """The file's efficiency column if present, else J CT/CP."""
        return self.efficiency if math.isfinite(self.efficiency) else self.efficiency_from_coefficients



@dataclass(frozen=True)
class PointComparison:
    """One measured propeller point against the model (:func:`compare_propeller`).

    Parameters
    ----------
    group : str
        The data set.
    J : float
        Advance ratio [-].
    rpm : float
        Rotational speed [rev/min].
    beta075 : float
        Blade angle at 0.75R [rad] (NaN where the file gives none).
    CT_measured : float
        Measured CT_prop [-].
    CP_measured : float
        Measured CP_prop [-].
    efficiency_measured : float
        Measured efficiency [-] (the file's, else J CT/CP).
    CT_model : float
        Model CT_prop [-].
    CP_model : float
        Model CP_prop [-].
    efficiency_model : float
        Model efficiency [-].
    used : bool
        Counted in the RMS: measured efficiency above the threshold, positive measured thrust and power.
    state : str
        The model's flow state.
    converged : bool
        The model's solve converged.
    message : str
        The model's message.
    """

    group: str
    J: float
    rpm: float
    beta075: float
    CT_measured: float
    CP_measured: float
    efficiency_measured: float
    CT_model: float
    CP_model: float
    efficiency_model: float
    used: bool  # measured efficiency above the threshold
    state: str
    converged: bool
    message: str

    @property
    def CT_error(self) -> float:
        """Relative CT error (model - measured) / measured [-] (NaN where the measurement is 0)."""
        return (self.CT_model - self.CT_measured) / self.CT_measured if self.CT_measured != 0 else math.nan

    @property
    def CP_error(self) -> float:
        """Relative CP error (model - measured) / measured [-] (NaN where the measurement is 0)."""
        return (self.CP_model - self.CP_measured) / self.CP_measured if self.CP_measured != 0 else math.nan

    @property
    def efficiency_error(self) -> float:
        """Absolute efficiency error, model - measured [-]."""
        return self.efficiency_model - self.efficiency_measured


@dataclass(frozen=True)
class GroupSummary:
    """RMS errors of one data set over its ``n_used`` points (NaN when none): CT, CP relative; efficiency absolute.

    Parameters
    ----------
    group : str
        The data set.
    rpm : float
        Median rotational speed of its points [rev/min].
    beta075 : float
        Blade angle at 0.75R [rad] (NaN where none).
    n_points : int
        Points compared.
    n_used : int
        Points counted in the RMS (measured efficiency above the threshold).
    rms_CT : float
        RMS relative CT error [-].
    rms_CP : float
        RMS relative CP error [-].
    rms_efficiency : float
        RMS absolute efficiency error [-].
    bias_CT : float
        Mean relative CT error [-].
    bias_CP : float
        Mean relative CP error [-].
    bias_efficiency : float
        Mean efficiency error [-].
    rms_CT_fullscale : float, optional
        RMS of (model - measured) / the set's largest measured CT [-] (a diagnostic: the relative
        error of a point with CT near zero is large for any model).
    rms_CP_fullscale : float, optional
        The same for CP [-].
    """

    group: str
    rpm: float
    beta075: float
    n_points: int
    n_used: int
    rms_CT: float
    rms_CP: float
    rms_efficiency: float
    bias_CT: float
    bias_CP: float
    bias_efficiency: float
    rms_CT_fullscale: float = math.nan  # (model - measured) / max measured CT of the set, same points
    rms_CP_fullscale: float = math.nan

    def meets_floors(self, ct=FLOOR_CT, cp=FLOOR_CP, eta=FLOOR_ETA) -> bool:
        """Return whether the set meets the floors (issue 6: RMS CT and CP within 10%, efficiency within 0.05).

        Parameters
        ----------
        ct : float, optional
            Floor on ``rms_CT`` [-] (default 0.10).
        cp : float, optional
            Floor on ``rms_CP`` [-] (default 0.10).
        eta : float, optional
            Floor on ``rms_efficiency`` [-] (default 0.05).
        """
        return self.n_used > 0 and self.rms_CT <= ct and self.rms_CP <= cp and self.rms_efficiency <= eta


@dataclass(frozen=True)
class PropellerComparison:
    """A propeller model compared with measured points (:func:`compare_propeller`).

    Parameters
    ----------
    model : str
        The model's name.
    physics : str
        Its physics, in words.
    points : tuple of PointComparison
        Every point compared.
    summary : tuple of GroupSummary
        One per data set.
    efficiency_threshold : float
        Measured efficiency above which points are counted [-].
    """

    model: str
    physics: str
    points: tuple
    summary: tuple
    efficiency_threshold: float

    def group(self, name: str) -> GroupSummary:
        """Return the summary of one data set (KeyError if there is none).

        Parameters
        ----------
        name : str
            The data set's name.

        Returns
        -------
        GroupSummary
        """
        for s in self.summary:
            if s.group == name:
                return s
        raise KeyError(name)

    def table(self) -> str:
        """Return a plain-text table of the RMS errors (one line per data set)."""
        lines = [f"{self.model}: {self.physics}",
                 f"{'data set':>34s} {'rpm':>7s} {'beta':>6s} {'n':>3s} {'CT rms%':>8s} {'CP rms%':>8s} "
                 f"{'eta rms':>8s} {'CT bias%':>9s} {'CP bias%':>9s} {'CT fs%':>7s} {'CP fs%':>7s} {'floors':>6s}"]
        for s in self.summary:
            beta = "" if math.isnan(s.beta075) else f"{math.degrees(s.beta075):.0f}"
            lines.append(f"{s.group:>34s} {s.rpm:7.0f} {beta:>6s} {s.n_used:3d} {100 * s.rms_CT:8.2f} "
                         f"{100 * s.rms_CP:8.2f} {s.rms_efficiency:8.4f} {100 * s.bias_CT:9.2f} {100 * s.bias_CP:9.2f} "
                         f"{100 * s.rms_CT_fullscale:7.2f} {100 * s.rms_CP_fullscale:7.2f} "
                         f"{'met' if s.meets_floors() else 'NOT':>6s}")
        return "\n".join(lines)


def _rms(x):
    x = np.asarray(x, dtype=float)
    return float(np.sqrt(np.mean(x * x))) if x.size else math.nan


def _mean(x):
    x = np.asarray(x, dtype=float)
    return float(np.mean(x)) if x.size else math.nan


def compare_propeller(model: PropellerModel, measurements, atmosphere: Atmosphere = SEA_LEVEL,
                      efficiency_threshold: float = EFFICIENCY_THRESHOLD,
                      physics: PropellerPhysics | None = None) -> PropellerComparison:
    """Run the model at every measured point and summarise per data set (module docstring).

    Points with a blade angle (``beta075`` finite) use it as the collective when the model has no
    fixed blade angle; a model with a fixed blade angle keeps only the matching points.

    Parameters
    ----------
    model : PropellerModel
        The propeller.
    measurements : iterable of MeasuredPropellerPoint
        The measured points.
    atmosphere : Atmosphere, optional
        Air (default ISA sea level).
    efficiency_threshold : float, optional
        Measured efficiency above which a point counts in the RMS [-] (default 0.3).
    physics : PropellerPhysics, optional
        Defaults to the model's.

    Returns
    -------
    PropellerComparison
    """
    physics = physics or model.physics
    settings = physics.bemt_settings()
    prep = prepare_rotor(model.rotor, settings)
    pts = []
    for p in measurements:
        if not isinstance(p, MeasuredPropellerPoint):
            raise TypeError("measurements must be MeasuredPropellerPoint records")
        collective = model.collective
        if math.isfinite(p.beta075):
            if model.beta075 is not None:
                if abs(p.beta075 - model.beta075) > 1e-9:
                    continue
            else:
                collective = p.beta075
        op = operating_point(p.J, p.rpm, model.diameter, atmosphere)
        res = point_from_result(p.J, p.rpm, solve_rotor(prep, op, collective, settings))
        eta_m = p.measured_efficiency
        pts.append(PointComparison(
            p.group, p.J, p.rpm, p.beta075, p.CT_prop, p.CP_prop, eta_m, res.CT_prop, res.CP_prop, res.efficiency,
            bool(eta_m > efficiency_threshold and p.CT_prop > 0 and p.CP_prop > 0), res.state, res.converged,
            res.message))
    groups: dict[str, list[PointComparison]] = {}
    for c in pts:
        groups.setdefault(c.group, []).append(c)
    summary = []
    for g, cs in groups.items():
        used = [c for c in cs if c.used]
        ct_max = max((abs(c.CT_measured) for c in cs), default=math.nan)
        cp_max = max((abs(c.CP_measured) for c in cs), default=math.nan)
        summary.append(GroupSummary(
            g, float(np.median([c.rpm for c in cs])), cs[0].beta075, len(cs), len(used),
            _rms([c.CT_error for c in used]), _rms([c.CP_error for c in used]),
            _rms([c.efficiency_error for c in used]), _mean([c.CT_error for c in used]),
            _mean([c.CP_error for c in used]), _mean([c.efficiency_error for c in used]),
            _rms([(c.CT_model - c.CT_measured) / ct_max for c in used]),
            _rms([(c.CP_model - c.CP_measured) / cp_max for c in used])))
    return PropellerComparison(model.name, physics.describe(), tuple(pts), tuple(summary), efficiency_threshold)
