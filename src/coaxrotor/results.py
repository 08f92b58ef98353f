"""Frozen result types shared by the solvers (BEMT now; the free wake uses the same conventions).

Every result carries ``converged``, ``message``, ``n_iterations``, ``residual`` and the
normalisation used for its coefficients (one rotor's disk area, its tip speed, the density).
Per-rotor values live on ``.upper`` / ``.lower`` of a coaxial result, system totals on the parent.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, fields
from typing import Any

import numpy as np

from .metrics import figure_of_merit_coleman


@dataclass(frozen=True)
class Normalisation:
    """What the coefficients are based on: CT = T / (rho A (Omega R)^2) with A = pi R^2 of ONE rotor.

    CP = P / (rho A (Omega R)^3), CQ = Q / (rho A (Omega R)^2 R) (docs/theory.md, "Conventions").

    Parameters
    ----------
    reference_area : float
        Disk area A = pi R^2 of one rotor [m^2].
    tip_speed : float
        Tip speed Omega R [m/s] (a system's: the upper rotor's).
    density : float
        Air density rho [kg/m^3].
    radius : float
        Tip radius R [m].
    """

    reference_area: float  # [m^2]
    tip_speed: float  # Omega R [m/s]
    density: float  # [kg/m^3]
    radius: float  # [m]

    @property
    def thrust_unit(self) -> float:
        """rho A (Omega R)^2 [N]: multiply CT by this to get thrust."""
        return self.density * self.reference_area * self.tip_speed**2

    @property
    def power_unit(self) -> float:
        """rho A (Omega R)^3 [W]."""
        return self.density * self.reference_area * self.tip_speed**3

    @property
    def torque_unit(self) -> float:
        """rho A (Omega R)^2 R [N m]."""
        return self.thrust_unit * self.radius


def _assemble(cls, values: dict):
    """A frozen dataclass instance from a complete field dict, without the per-field __init__
    (the solvers give every field; ``tests/unit/test_bemt.py`` checks the result equals the
    dataclass-built one)."""
    obj = object.__new__(cls)
    obj.__dict__.update(values)
    return obj


class _StationRows:
    """Per-station fields of a result kept as rows of the solver's station array until first read:
    an attribute named in ``row_index`` (name -> row) that is not yet in the instance dict is made
    a read-only view of that row there (``station_state`` as int64), so a solve does not build a
    dozen array views nobody reads. Mixed into :class:`RotorResult`; the fields stay dataclass
    fields (equality, ``dataclasses.fields``, ``replace`` and pickling see them as usual)."""

    __slots__ = ()

    def __getattr__(self, name):
        d = self.__dict__
        index = d.get("_row_index")
        if index is None or name not in index:
            raise AttributeError(f"{type(self).__name__!r} object has no attribute {name!r}")
        row = d["_rows"][index[name]]
        if name == "station_state":
            row = row.astype(np.int64)
            row.setflags(write=False)
        d[name] = row
        return row


@dataclass(frozen=True)
class TrimInfo:
    """How a trimmed result was obtained.

    Parameters
    ----------
    mode : str
        The trim: "thrust" (a single rotor to a CT), "equal-thrust" or "torque-balance" (a
        coaxial); "fixed" is reserved for a fixed-collective solve (no solver sets it today).
    target_CT : float or None
        The thrust coefficient aimed at [-] (a coaxial's system CW on the upper rotor's tip speed);
        None for a fixed-collective solve.
    n_iterations : int
        Evaluations of the model used by the trim.
    residual : float
        Largest relative residual of the trim equations [-].
    method : str
        "newton" or "bracketing".
    """

    mode: str  # "fixed", "thrust", "equal-thrust", "torque-balance"
    target_CT: float | None
    n_iterations: int
    residual: float  # largest relative residual of the trim equations
    method: str  # "newton" or "bracketing"


class Dimensional:
    """Thrust [N], power [W] and torque [N m] from the coefficients and their ``normalisation``
    (one rotor, or a system's sums)."""

    __slots__ = ()

    @property
    def thrust(self) -> float:
        """Thrust T = CT rho A (Omega R)^2 [N]."""
        return self.CT * self.normalisation.thrust_unit

    @property
    def power(self) -> float:
        """Power P = CP rho A (Omega R)^3 [W]."""
        return self.CP * self.normalisation.power_unit

    @property
    def torque(self) -> float:
        """Torque Q = CQ rho A (Omega R)^2 R [N m] (a system's: the sum of the rotors' torques)."""
        return self.CQ * self.normalisation.torque_unit


@dataclass(frozen=True)
class RotorResult(_StationRows, Dimensional):
    """One rotor's BEMT solution: spanwise distributions (arrays over stations) and totals.

    Coefficients are based on this rotor's disk area and tip speed (docs/theory.md,
    "Conventions"; the lower rotor of a coaxial at its own speed: its own tip speed); CQ == CP.
    ``CP_induced`` is the induced part of the power (lambda - lambda_inf) dCT integrated, swirl
    included; ``CP_useful`` = CT lambda_inf is the climb (propulsive) power; ``CP_profile`` is the
    section-drag part. CP = CP_induced + CP_profile + CP_useful. Radii are r = y / R; velocities
    are in Omega R units. Made by :func:`coaxrotor.bemt.solver.rotor_result`.

    Parameters
    ----------
    r : numpy.ndarray
        Station (annulus midpoint) radii r [-].
    dr : numpy.ndarray
        Annulus widths dr [-].
    inflow_ratio : numpy.ndarray
        Total inflow ratio lambda at the disk [-] (positive down).
    incoming_inflow : numpy.ndarray
        Inflow ratio arriving at each annulus, lambda_in [-] (lambda_inf, or with the upper wake,
        Eqs. 18-19).
    inflow_angle : numpy.ndarray
        Inflow angle phi [rad] (lambda / r in the small-angle form).
    angle_of_attack : numpy.ndarray
        Section angle of attack alpha = theta - phi [rad].
    pitch : numpy.ndarray
        Blade pitch theta = collective + twist [rad].
    cl : numpy.ndarray
        Section lift coefficient [-].
    cd : numpy.ndarray
        Section drag coefficient [-].
    tip_loss_factor : numpy.ndarray
        Prandtl loss factor F [-] (Eqs. 9-10; tip and root losses together).
    swirl_factor : numpy.ndarray
        Tangential induction a' = u_t / r [-] (0 without swirl).
    reynolds : numpy.ndarray
        Section Reynolds number [-].
    mach : numpy.ndarray
        Section Mach number [-].
    dCT_dr : numpy.ndarray
        Thrust gradient dCT/dr [-].
    dCQ_dr : numpy.ndarray
        Torque (= power) gradient dCQ/dr [-].
    dCP_profile_dr : numpy.ndarray
        Profile part of dCP/dr [-].
    station_state : numpy.ndarray
        Flow state per station: 0 normal, 1 windmill, 2 brake/turbulent wake, 3 not converged,
        4 reverse (docs/theory.md, "Flow states").
    CT : float
        Thrust coefficient T / (rho A (Omega R)^2) [-] (Eq. 16 with tip loss).
    CQ : float
        Torque coefficient Q / (rho A (Omega R)^2 R) [-] (= CP).
    CP_induced : float
        Induced power coefficient [-] (swirl included).
    CP_profile : float
        Profile power coefficient [-].
    CP_useful : float
        Useful (climb) power coefficient CT lambda_inf [-].
    collective : float
        Collective theta_0 [rad].
    climb_ratio : float
        lambda_inf = V / (Omega R) [-] on this rotor's tip speed.
    solidity : float
        The rotor's (thrust-weighted) solidity sigma [-].
    n_blades : int
        Number of blades N_b.
    normalisation : Normalisation
        The coefficients' basis (this rotor's disk area and tip speed, the density).
    converged : bool
        Whether the solve (or trim) converged.
    message : str
        "converged", or what went wrong (station states, trim failure).
    n_iterations : int
        Iterations: the most any station took, or a trim's evaluations.
    residual : float
        Largest station residual, or a trim's relative residual [-].
    trim : TrimInfo or None, optional
        How a trim ended (None: a fixed-collective solve).
    incoming_swirl : numpy.ndarray or None, optional
        Tangential velocity arriving at each station [-] (Omega R units; the lower rotor of a
        contra-rotating pair meets the upper rotor's swirl).
    """

    r: np.ndarray
    dr: np.ndarray
    inflow_ratio: np.ndarray  # total lambda at the disk
    incoming_inflow: np.ndarray  # lambda arriving at the annulus (lambda_inf, or with the upper wake)
    inflow_angle: np.ndarray  # phi [rad]
    angle_of_attack: np.ndarray  # [rad]
    pitch: np.ndarray  # theta = collective + twist [rad]
    cl: np.ndarray
    cd: np.ndarray
    tip_loss_factor: np.ndarray
    swirl_factor: np.ndarray
    reynolds: np.ndarray
    mach: np.ndarray
    dCT_dr: np.ndarray
    dCQ_dr: np.ndarray
    dCP_profile_dr: np.ndarray
    station_state: np.ndarray  # 0 normal, 1 windmill, 2 brake/turbulent wake, 3 not converged, 4 reverse
    CT: float
    CQ: float
    CP_induced: float
    CP_profile: float
    CP_useful: float
    collective: float
    climb_ratio: float
    solidity: float
    n_blades: int
    normalisation: Normalisation
    converged: bool
    message: str
    n_iterations: int
    residual: float
    trim: TrimInfo | None = None
    incoming_swirl: np.ndarray | None = None  # tangential velocity arriving (Omega R units; lower rotor)

    @classmethod
    def from_rows(cls, rows: np.ndarray, row_index: dict, values: dict) -> "RotorResult":
        """Build from already validated solver output without the dataclass' per-field __init__ (a
        frozen dataclass sets its 36 fields one by one, a fifth of a solve's time): the
        per-station fields named in ``row_index`` (field -> row of ``rows``) are read from the
        read-only station array ``rows`` on first access (no copies).

        Parameters
        ----------
        rows : numpy.ndarray
            The solver's station rows, read-only, owned by the result.
        row_index : dict of str to int
            Row of each per-station field; ``values`` gives every other field.
        values : dict
            Every other field by name (taken over).

        Returns
        -------
        RotorResult
            Equal to ``RotorResult(**all fields)``.
        """
        values["_rows"] = rows
        values["_row_index"] = row_index
        return _assemble(cls, values)

    @property
    def CP(self) -> float:
        """Power coefficient P / (rho A (Omega R)^3) [-] (= CQ for one rotor)."""
        return self.CQ

    @property
    def induced_inflow(self) -> np.ndarray:
        """Induced inflow ratio lambda_i = lambda - lambda_in at each station [-]."""
        return self.inflow_ratio - self.incoming_inflow

    @property
    def blade_loading(self) -> float:
        """Blade loading coefficient CT / sigma [-]."""
        return self.CT / self.solidity

    @property
    def brake_fraction(self) -> float:
        """Fraction of the lifting span (by dr) in the brake/turbulent-wake or unconverged states [-]."""
        bad = self.station_state >= 2
        return float(np.sum(self.dr[bad]) / np.sum(self.dr))

    def spanwise(self) -> dict[str, np.ndarray]:
        """The per-station arrays as a column dict (SI, radians).

        Returns
        -------
        dict of str to numpy.ndarray
            Each per-station field by name (``r``, ``inflow_ratio``, ``cl``, ...) and
            ``induced_inflow``.
        """
        out = {}
        for f in fields(self):
            v = getattr(self, f.name)
            if isinstance(v, np.ndarray) and v.shape == self.r.shape:
                out[f.name] = v
        out["induced_inflow"] = self.induced_inflow
        return out

    def to_dataframe(self):
        """Returns the per-station arrays of :meth:`spanwise` as a ``pandas.DataFrame`` (one row a station)."""
        import pandas as pd

        return pd.DataFrame(self.spanwise())

    def totals(self) -> dict[str, Any]:
        """Returns the rotor's totals as a dict: CT, CP, CQ, CP_induced, CP_profile, CP_useful [-],
        collective [rad], climb_ratio [-], CT_over_sigma [-] and converged."""
        return {
            "CT": self.CT,
            "CP": self.CP,
            "CQ": self.CQ,
            "CP_induced": self.CP_induced,
            "CP_profile": self.CP_profile,
            "CP_useful": self.CP_useful,
            "collective": self.collective,
            "climb_ratio": self.climb_ratio,
            "CT_over_sigma": self.blade_loading,
            "converged": self.converged,
        }


def speed_ratio(rotor, reference) -> float:
    """Omega R of ``rotor`` over that of ``reference`` from their normalisations (1 where either has
    none, or where both run at one tip speed).

    Parameters
    ----------
    rotor : RotorResult or RotorSystem
        A result with a ``normalisation`` (e.g. the lower rotor of a coaxial).
    reference : RotorResult or RotorSystem
        The result whose tip speed is the reference (e.g. the upper rotor, or the system).

    Returns
    -------
    float
        The tip-speed ratio [-] (s = Omega_l / Omega_u for the lower rotor against the upper).
    """
    n, ref = getattr(rotor, "normalisation", None), getattr(reference, "normalisation", None)
    if n is None or ref is None or n is ref or n.tip_speed == ref.tip_speed:
        return 1.0
    return n.tip_speed / ref.tip_speed


def _system_total(name: str, power: int, doc: str) -> property:
    """A property summing one total over the rotors of a system on the system's normalisation: each
    rotor's coefficient times (its Omega R over the system's)^power (2 for thrust and torque, 3 for
    power; 1 for every rotor where the rotors run at one speed)."""
    return property(lambda self: float(sum(getattr(r, name) * self.speed_ratio_of(r) ** power
                                           for r in self.rotors)), doc=doc)


class RotorSystem(Dimensional):
    """The one rotor-pair result family: system totals of one rotor or an upper/lower pair.

    Shared by the coaxial BEMT (:class:`CoaxialResult`, also the contra-rotating pair) and the
    free wake (:class:`coaxrotor.fvm.FVMSolution`); a subclass provides ``rotors`` (one, or upper
    then lower, each with CT, CQ, CP and solidity on ONE rotor's disk area), ``upper`` and
    ``lower`` (a pair), ``climb_ratio`` and ``normalisation``. System coefficients are sums over
    the rotors: CT = CTu + CTl = CW. The figures of merit are computed once, in
    :mod:`coaxrotor.metrics`.

    Where the rotors of a coaxial run at different speeds (``OperatingPoint.lower_speed_ratio``
    s = Omega_l / Omega_u), each rotor's own coefficients use its own tip speed and the system's use
    the upper rotor's (``normalisation``): CT = CTu + s^2 CTl, CQ = CQu + s^2 CQl, CP = CPu + s^3 CPl
    (then CP differs from CQ), i.e. the totals of the dimensional thrust, torque and power;
    :meth:`on_system_basis` gives a rotor's coefficients on the system's basis."""

    __slots__ = ()

    @property
    def is_coaxial(self) -> bool:
        """True for an upper/lower pair, False for a single rotor."""
        return len(self.rotors) == 2

    def speed_ratio_of(self, rotor) -> float:
        """A rotor's tip speed over the system's reference tip speed (1 at one rotor speed).

        Parameters
        ----------
        rotor : RotorResult
            One of :attr:`rotors`.

        Returns
        -------
        float
            Its Omega R over the system's (the upper rotor's) [-].
        """
        return speed_ratio(rotor, self)

    def on_system_basis(self, rotor) -> tuple[float, float, float]:
        """(CT, CQ, CP) of one rotor of the system on the system's normalisation (its own where the
        rotors run at one speed).

        Parameters
        ----------
        rotor : RotorResult
            One of :attr:`rotors`.

        Returns
        -------
        tuple of float
            (k^2 CT, k^2 CQ, k^3 CP) [-], k its tip speed over the system's.
        """
        k = self.speed_ratio_of(rotor)
        return rotor.CT * k**2, rotor.CQ * k**2, rotor.CP * k**3

    CT = _system_total("CT", 2, "System thrust coefficient CW = CTu + s^2 CTl [-] (one rotor's disk area).")
    CQ = _system_total("CQ", 2, "System torque coefficient CQu + s^2 CQl [-].")
    CP = _system_total("CP", 3, "System power coefficient CPu + s^3 CPl [-] (= CQ at one rotor speed, s = 1).")
    solidity = _system_total("solidity", 0, "System solidity sigma_u + sigma_l [-].")

    @property
    def torque_imbalance(self) -> float:
        """Torque imbalance CQu - CQl [-] on the system's basis (zero at torque balance: equal torques [N m])."""
        return self.upper.CQ - self.on_system_basis(self.lower)[1]

    @property
    def thrust_sharing(self) -> float:
        """Thrust sharing CTu / CTl [-], the ratio of the rotors' thrusts (on the system's basis)."""
        low = self.on_system_basis(self.lower)[0]
        return self.upper.CT / low if low != 0 else math.inf

    @property
    def extracts_energy(self) -> bool:
        """True where a rotor of the system absorbs power from the flow (CP < 0, windmilling), the
        system's total power is not positive, or in hover its power is below the ideal of one disk
        area (Coleman figure of merit above 1, energy created: :func:`energy_check`): a figure of
        merit has no meaning there."""
        cp, ct = self.CP, self.CT
        if cp <= 0 or any(r.CP < 0 for r in self.rotors):
            return True
        from .metrics import figure_of_merit_coleman

        return self.climb_ratio == 0.0 and ct > 0 and float(figure_of_merit_coleman(ct, cp)) > 1.0 + FM_MARGIN

    @property
    def figure_of_merit(self) -> float:
        """System figure of merit: Coleman's Eq. 23 with computed power, CW^1.5 / (sqrt 2 CP) (a
        single rotor's CT^1.5 / (sqrt 2 CP)); NaN where CT or CP is not positive or a rotor
        extracts energy (:attr:`extracts_energy`)."""
        from .metrics import figure_of_merit_coleman

        if not (self.CP > 0 and self.CT > 0) or self.extracts_energy:
            return math.nan
        return float(figure_of_merit_coleman(self.CT, self.CP))

    def figures_of_merit(self):
        """Every coaxial figure of merit (Eqs. 23, 27, 30 and each rotor's), see
        :func:`coaxrotor.metrics.coaxial_figures_of_merit`; the system's are NaN where CT or CP is
        not positive or a rotor extracts energy (:attr:`extracts_energy`), each rotor's where its
        own CT or CP is not positive.

        Returns
        -------
        CoaxialFiguresOfMerit
            ``coleman`` (Eq. 23), ``equal_sharing`` (Eq. 27), ``thrust_sharing`` (Eq. 30),
            ``upper`` and ``lower`` [-] (:func:`coaxrotor.metrics.coaxial_figures_of_merit`).
        """
        from dataclasses import replace

        from .metrics import coaxial_figures_of_merit

        fm = coaxial_figures_of_merit(self)
        nan = math.nan
        if not (self.CP > 0 and self.CT > 0) or self.extracts_energy:
            fm = replace(fm, coleman=nan, equal_sharing=nan, thrust_sharing=nan)
        if not (self.upper.CP > 0 and self.upper.CT > 0):
            fm = replace(fm, upper=nan)
        if not (self.lower.CP > 0 and self.lower.CT > 0):
            fm = replace(fm, lower=nan)
        return fm

    @property
    def efficiency(self) -> float:
        """Propulsive efficiency of the system, CT lambda_inf / CP [-] (Eq. 31); NaN at zero power."""
        return self.CT * self.climb_ratio / self.CP if self.CP != 0 else math.nan



@dataclass(frozen=True)
class CoaxialResult(RotorSystem):
    """Coaxial BEMT solution (also a contra-rotating pair): ``upper`` and ``lower`` rotor results
    and the system totals of :class:`RotorSystem`.

    System coefficients are sums over the two rotors on ONE rotor's disk area: CT = CTu + CTl = CW
    (rotors at different speeds: on the upper rotor's tip speed, CT = CTu + s^2 CTl; docs/theory.md,
    "Rotors at different speeds").

    Parameters
    ----------
    upper : RotorResult
        The upper (front) rotor, on its own tip speed.
    lower : RotorResult
        The lower (rear) rotor, on its own tip speed.
    wake_contraction : float
        Upper-wake contraction r_c at the lower rotor [-] (the geometry's, or the developed
        slipstream's).
    lower_inflow_model : str
        ``BEMTSettings.lower_inflow`` used ("streamtube", "same-radius", "disk-average",
        "developed").
    converged : bool
        Whether both rotors, the rotor-rotor coupling and any trim converged and no energy is
        created (:func:`energy_check`).
    message : str
        "converged", or what went wrong (each rotor's, the coupling's, the trim's, the energy check's).
    n_iterations : int
        The most station iterations of either rotor, or a trim's evaluations.
    residual : float
        The largest station residual of either rotor, or a trim's relative residual [-].
    trim : TrimInfo or None, optional
        How a trim ended (None: a fixed-collective solve).
    """

    upper: RotorResult
    lower: RotorResult
    wake_contraction: float
    lower_inflow_model: str
    converged: bool
    message: str
    n_iterations: int
    residual: float
    trim: TrimInfo | None = None

    @classmethod
    def of(cls, upper, lower, wake_contraction, lower_inflow_model, converged, message, n_iterations, residual,
           trim=None) -> "CoaxialResult":
        """Build from validated solver output without the frozen dataclass' field-by-field
        ``__init__`` (the coaxial solve's and trims' packaging; equal to ``CoaxialResult(...)``).

        Parameters
        ----------
        upper, lower, wake_contraction, lower_inflow_model, converged, message, n_iterations, residual, trim
            The fields, as the class documents them (taken as given: floats, bools and ints).

        Returns
        -------
        CoaxialResult
            The result.
        """
        return _assemble(cls, {"upper": upper, "lower": lower, "wake_contraction": wake_contraction,
                               "lower_inflow_model": lower_inflow_model, "converged": converged,
                               "message": message, "n_iterations": n_iterations, "residual": residual,
                               "trim": trim})

    @property
    def rotors(self) -> tuple:
        """The rotors, ``(upper, lower)``."""
        return (self.upper, self.lower)

    @property
    def CP_induced(self) -> float:
        """System induced power coefficient CP_i,u + s^3 CP_i,l [-] (upper rotor's tip speed)."""
        return self.upper.CP_induced + self.lower.CP_induced * self.speed_ratio_of(self.lower) ** 3

    @property
    def CP_profile(self) -> float:
        """System profile power coefficient CP_0,u + s^3 CP_0,l [-] (upper rotor's tip speed)."""
        return self.upper.CP_profile + self.lower.CP_profile * self.speed_ratio_of(self.lower) ** 3

    @property
    def CP_useful(self) -> float:
        """System useful (climb) power coefficient CW lambda_inf [-] (upper rotor's tip speed)."""
        return self.upper.CP_useful + self.lower.CP_useful * self.speed_ratio_of(self.lower) ** 3

    @property
    def climb_ratio(self) -> float:
        """lambda_inf = V / (Omega R) [-] on the upper rotor's tip speed."""
        return self.upper.climb_ratio

    @property
    def normalisation(self) -> Normalisation:
        """The system coefficients' basis: the upper rotor's (disk area, tip speed, density)."""
        return self.upper.normalisation

    # swirl in the slipstream (Omega R units, positive in the upper rotor's sense of rotation)
    @property
    def upper_outgoing_swirl(self) -> np.ndarray:
        """Swirl left just behind the upper rotor, 2 u_t,u per station [-] (Omega R; twice its value at the disk)."""
        return 2.0 * self.upper.swirl_factor * self.upper.r

    @property
    def lower_incoming_swirl(self) -> np.ndarray:
        """Upper-rotor swirl arriving at the lower rotor's stations [-] (its Omega R; 0 without swirl transport)."""
        return self.lower.incoming_swirl if self.lower.incoming_swirl is not None else np.zeros_like(self.lower.r)

    @property
    def lower_outgoing_swirl(self) -> np.ndarray:
        """Swirl left behind the pair per lower station [-]: the arriving swirl minus the lower rotor's own 2 u_t,l."""
        return self.lower_incoming_swirl - 2.0 * self.lower.swirl_factor * self.lower.r

    @staticmethod
    def _swirl_loss(rotor: "RotorResult", swirl: np.ndarray) -> float:
        # kinetic energy flux of the swirl, per rho pi R^2 (Omega R)^3: mass flux rho lambda 2 pi r dr
        return float(np.sum(rotor.inflow_ratio * swirl**2 * rotor.r * rotor.dr))

    @property
    def CP_swirl(self) -> float:
        """Swirl kinetic-energy loss left behind the pair, int lambda_l w^2 r dr [-] (a CP, system basis)."""
        return self._swirl_loss(self.lower, self.lower_outgoing_swirl) * self.speed_ratio_of(self.lower) ** 3

    @property
    def CP_swirl_upper(self) -> float:
        """Swirl loss the upper rotor alone leaves behind it [-] (a CP; what the lower rotor can recover)."""
        return self._swirl_loss(self.upper, self.upper_outgoing_swirl)

    def totals(self) -> dict[str, Any]:
        """Returns the system's totals as a dict: CT, CP (system), CT_upper, CT_lower, CP_upper, CP_lower
        (each rotor on its own tip speed), CP_induced, CP_profile, torque_imbalance [-],
        collective_upper, collective_lower [rad], climb_ratio [-] and converged."""
        return {
            "CT": self.CT,
            "CP": self.CP,
            "CT_upper": self.upper.CT,
            "CT_lower": self.lower.CT,
            "CP_upper": self.upper.CP,
            "CP_lower": self.lower.CP,
            "CP_induced": self.CP_induced,
            "CP_profile": self.CP_profile,
            "collective_upper": self.upper.collective,
            "collective_lower": self.lower.collective,
            "torque_imbalance": self.torque_imbalance,
            "climb_ratio": self.climb_ratio,
            "converged": self.converged,
        }


FM_MARGIN = 1e-9  # a hover figure of merit above 1 + FM_MARGIN is energy created


def energy_check(upper, lower) -> tuple[bool, str]:
    """Returns (energy_created, note) of a rotor pair (docs/theory.md, "Energy balance of a pair").

    A rotor with CP < 0 windmills: it takes power from the flow arriving at it (the lower rotor
    from the upper rotor's slipstream, either rotor from the free stream in climb). That is noted;
    it is possible up to what the flow carries. Energy is created where the pair's induced power,
    CP - CP_profile - CT lambda_inf summed over both rotors (the kinetic energy its far wake
    carries, never negative), is negative: the lower rotor then takes more from the upper
    slipstream than the upper rotor put into it (in hover the pair's power may even be negative).
    The model is then outside its validity (e.g. a strongly contracted slipstream, r_c <= 0.66,
    whose prescribed speed is not slowed by what the lower rotor extracts). In hover the same
    excess shows where no rotor windmills as a whole: the Coleman figure of merit above 1 (power
    below the ideal of one disk area, the lower rotor's inner annuli windmilling in a slipstream
    faster than momentum theory allows); that is reported as energy created too.

    Parameters
    ----------
    upper : RotorResult
        The upper rotor (its tip speed is the reference).
    lower : RotorResult
        The lower rotor (on its own tip speed; converted with :func:`speed_ratio`).

    Returns
    -------
    tuple of (bool, str)
        Whether the pair creates energy, and the note for the system message ("energy created:
        ...", "... rotor windmilling ...", or "" where there is nothing to note).
    """
    cpu, cpl = upper.CQ, lower.CQ  # (CP = CQ)
    notes = []
    for name, rotor in (("upper", upper), ("lower", lower)):
        if rotor.CQ < 0.0:
            notes.append(f"{name} rotor windmilling (CP = {rotor.CQ:.3g}, CT = {rotor.CT:.3g}): it takes power "
                         f"from the flow")
    k = speed_ratio(lower, upper)  # the lower rotor's coefficients on the upper's basis (1 at one speed)
    k3 = k * k * k
    induced = upper.CP_induced + lower.CP_induced * k3
    created = induced < -1e-9 * max(abs(cpu) + abs(cpl * k3), 1e-12)
    cw, cp = upper.CT + lower.CT * k * k, cpu + cpl * k3
    fm = float(figure_of_merit_coleman(cw, cp)) if (cw > 0 and cp > 0) else 0.0
    if not created and upper.climb_ratio == 0.0 and fm > 1.0 + FM_MARGIN:
        created = True
        notes.insert(0, f"energy created: figure of merit {fm:.4g} above 1 in hover (power CP = {cp:.3g} below the "
                        f"ideal CW^1.5/sqrt 2 of one disk area), outside the model's validity")
    elif created:
        notes.insert(0, f"energy created: the pair's induced power is negative (CP_induced = {induced:.3g}, "
                        f"CP = {cp:.3g}): the lower rotor takes more power from the upper "
                        f"slipstream than the upper rotor put into it, outside the model's validity")
    return bool(created), "; ".join(notes)


def station_summary_message(state: np.ndarray | None = None, counts=None) -> tuple[bool, str]:
    """(ok, message) describing the flow states of a rotor's stations (from the state array, or
    from counts (n_windmill, n_brake, n_not_converged, n_reverse)).

    Parameters
    ----------
    state : numpy.ndarray or None, optional
        Station states (``RotorResult.station_state`` codes).
    counts : tuple of int or None, optional
        ``(n_windmill, n_brake, n_not_converged, n_reverse)``, used in place of ``state``.

    Returns
    -------
    tuple of (bool, str)
        ``ok`` (False only where a station did not converge) and "converged" or the states counted.
    """
    if counts is None:
        counts = tuple(int(np.sum(state == k)) for k in (1, 2, 3, 4))
    n_wind, n_brake, n_nc, n_rev = counts
    if not (n_wind or n_brake or n_nc or n_rev):
        return True, "converged"
    parts = []
    if n_nc:
        parts.append(f"{n_nc} station(s) did not converge")
    if n_brake:
        parts.append(f"{n_brake} station(s) in the turbulent-wake/brake state (momentum theory invalid)")
    if n_wind:
        parts.append(f"{n_wind} station(s) in the windmill state (negative thrust)")
    if n_rev:
        parts.append(f"{n_rev} station(s) with negative thrust (reverse flow)")
    ok = n_nc == 0
    return ok, "; ".join(parts) if parts else "converged"
