"""Settings of the free-vortex wake solver (frozen, validated, SI and radians)."""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

from .._validation import InputError, choice, finite_float, flag, in_range, non_negative, positive, positive_int
from .backend import BACKENDS
from .blades import PANEL_SPACINGS
from .cores import check_core_model
from .integrators import DEFAULT_PC2B_CONSTANT, INTEGRATORS, MARCHING_FRAMES

ROOT_VORTEX_MODELS = ("centroid", "root", "none")
NEAR_WAKE_MODELS = ("prescribed", "free")
PRECISIONS = ("double", "single")


@dataclass(frozen=True)
class FVMSettings:
    """Discretisation, physical models and convergence controls of the free-vortex wake.

    Discretisation
    --------------
    azimuth_step : Delta psi = Delta zeta [rad]; rounded so that a revolution holds a whole number
        of steps. Default 10 deg (the issue's ceiling for the benchmark; 5 deg for finer work).
    wake_revolutions : total wake length in rotor revolutions (free part plus far wake). Default 10
        (8 free + 2 far; trimmed, 2 more revolutions of far wake change CP by 0.8 %, docs/fvm.md).
    free_wake_revolutions : length of the free (force-free, Biot-Savart convected) part; older markers
        form the far wake, which keeps its helical shape and descends at the fully developed
        slipstream speed of momentum theory, V + 2 v_i for the system thrust (so the end of the free
        wake does not roll up into a starting vortex that would pollute the rotor inflow; see the
        wake-length study in docs/fvm.md). Default 8, chosen by the trimmed convergence study
        (Harrington rotor 1 coaxial, CT = 0.004, torque balance): 6 free revolutions gave 1.7 %
        less CP than 8, and 10 gave 0.4 % less than 8.
    far_wake_coarsening : the far wake enters the Biot-Savart sums with every n-th marker (a
        coarser helix; its own velocity is prescribed, so it is only a source). Default 3.
    n_panels : Weissinger-L panels per blade (default 16), ``panel_spacing`` "cosine" or "uniform".
    near_wake_extent : age [rad] over which the full trailed vortex sheet is kept behind every blade
        before it is lumped into the free filaments (default 30 deg, as in the Maryland FVM).
    trailed_filaments : K, number of lumped free filaments trailed per blade: K = 1 is the tip
        vortex (strength = peak bound circulation, plus a root vortex); K > 1 splits the span into
        K bands (the outermost band's filament carries its peak circulation, inner bands their
        mean); K = n_panels is a full-span trailed sheet. Default 4, chosen by the convergence
        study (docs/fvm.md): one filament loses a third of the thrust at fixed pitch on Harrington
        rotor 2 coaxial (issue 11).
    near_wake : "prescribed" (default: the near-wake sheet keeps its shape behind the blade and
        descends at the blade's local inflow) or "free" (its markers are Biot-Savart convected like
        the filaments; the closely spaced trailers then roll up violently within a few steps).
    root_vortex : where the innermost lumped filament (the root vortex) leaves the blade:
        "centroid" (default; for K = 1 the node nearest the centroid of the inboard trailed
        vorticity of the initial solution, so a blade whose circulation rises gradually from the
        root does not shed a concentrated vortex of the whole peak circulation at the cutout;
        panels inboard of it keep their vorticity in the near wake), "root" (at the root cutout)
        or "none" (dropped; a comparison option that violates Kelvin's theorem at the root).

    Vortex cores (``coaxrotor.fvm.cores``)
    --------------------------------------
    core_model : "vatistas" (n = 2, default), "scully", "rankine" or "lamb-oseen".
    core_age_offset : zeta_0 [rad] of the Squire/Lamb-Oseen growth law (default 30 deg).
    initial_core_radius : r0 [m]; when given it replaces the age offset.
    squire_coefficient : a1 in delta = 1 + a1 |Gamma| / nu (default 6.5e-5).
    blade_core_fraction : core radius of the bound vortex and of the near wake's closing line as a
        fraction of the local chord (default 0.25: the bound circulation is really spread over the
        chord; at the control points, 0.5 c away, the Vatistas core changes the induced velocity by
        3 %, which the circulation iteration absorbs). Chordwise legs and near-wake trailers use half
        the local trailer spacing.
    self_induction_correction : add the locally curved filament's self-induced velocity that
        straight segments miss (default True; ``coaxrotor.fvm.solver`` docstring).
    sector_symmetry : sum the Biot-Savart velocities at the first sector's markers only (default
        False). The free wake is axial (hover or climb) and every rotor's blades are equally spaced,
        so rotating the whole system by 2 pi / g about the shaft (g the greatest common divisor of the
        rotors' blade counts, 2 for two 2-bladed rotors) maps it onto itself: True sums at the
        markers of the blades of the first sector and rotates those velocities to the others (g
        times less of the wake's dominant work; 1.55 times as fast a revolution at the defaults on
        Harrington rotor 1 coaxial) and keeps the wake exactly symmetric. The two agree to round-off
        until a full sum's round-off has grown into a disturbance that breaks the symmetry (after
        about 18 revolutions there); after it the full sum's loads settle while the symmetric wake's
        lower rotor keeps wandering (its revolution CT by 4 % against 1.5 %), and the default trim at CT = 0.004 with True
        did not meet its tolerance in 40 revolutions (docs/fvm.md, "Sector symmetry"). So the
        default sums at every marker.

    Time marching and convergence
    -----------------------------
    integrator : "pc2c" (default), "pc2b" or "euler" (``coaxrotor.fvm.integrators``). "pc2b" is
        Bhagwat & Leishman's PC2B with its published constant ``pc2b_constant`` c = 1/8 (other
        constants, e.g. the 1/16 of a public copy of the original code, are variants given here);
        "pc2c" is the same predictor-corrector with c = 0 (central differences, trapezoidal rule
        along the characteristics). The default was chosen by step refinement and long runs
        (docs/fvm.md): PC2C in the rotating frame is second order, 55-430 times more accurate than
        Euler on the canonical problem, and has no parasitic modes; PC2B with c = 1/8 has an
        undamped parasitic mode (von Neumann) and wanders on a long rotor run.
    marching_frame : "rotating" (default) or "inertial": where the predictor-corrector takes its
        fixed-age differences and the four-corner velocity average. "inertial" is the published
        form; on a rotor wake the markers of one age lie on a circle turning with the blades, so
        those differences carry the rotation (an error of order c Delta psi^2 R, larger than
        Euler's at 10 deg steps); "rotating" turns the older levels and the off-characteristic
        corners about the shaft to the current blade azimuth first (same order, no rotation error).
    min_revolutions : simulated revolutions before a run may stop. None (default): the wake's
        flush-through time, ``wake_revolutions`` + ``averaging_revolutions``: every marker of
        the free and far wake below the rotors has then been trailed during the run (it has
        convected the whole wake length from the blades), so no part of the starting helix is left
        to bias the loads (``effective_min_revolutions``). A number overrides it (the quick preset
        uses 3, which is not periodic to 0.5 %).
    max_revolutions : the most revolutions a solve (or each trim target) may take (default 40).
    averaging_revolutions : A, the revolutions averaged for the reported loads and for the trim's
        residuals (default 4). A coaxial free wake is not periodic: at the defaults its revolution
        averages wander by 0.5 % in CT and 1.2 % in the torque imbalance, slowly (over 5-10
        revolutions), so one revolution's loads are a sample, not the answer (docs/fvm.md,
        "Periodicity": A = 4 with the tolerance below reproduces a run twice as long within 0.2 %).
        A trim averages its settled revolutions over a window growing from A to 2 A.
    convergence_tolerance : a plain solve stops when every rotor's CT averaged over the last A
        revolutions differs by less than this fraction from its average over the A revolutions
        before (default 5e-3; so never before 2 A revolutions).
    circulation_iterations, circulation_tolerance, circulation_relaxation : the circulation
        (decambering) iteration that couples the Weissinger-L solution to the section data; the
        tolerance is on |cl_section - cl_circulation| (default 30, 1e-4, 1.0).

    Trim
    ----
    trim_tolerance : relative tolerance on the revolution-averaged trim residuals (thrust error over
        target CT, torque imbalance over the mean rotor CQ; default 3e-3: a free wake is not exactly
        periodic, its revolution averages wander by a few tenths of a percent).
    trim_thrust_floor, trim_torque_floor : absolute tolerances on CT and on CQ_u - CQ_l below which
        a residual counts as met whatever the relative tolerance says (defaults 1.5e-5 and 2e-6: the
        wander of A-revolution averages; on Harrington rotor 1 coaxial at CT 0.004 the 4-revolution
        means of CT wander by 1.3e-5 (one standard deviation) and of CQ_u - CQ_l by 1.1e-6).
    trim_start_revolution : revolutions simulated before the first control update (default 2).
    trim_settle_revolutions : revolutions the wake is left to settle after a control update before
        the next one (default 1).
    jacobian_step : collective perturbation [rad] of the frozen-wake trim Jacobian (default 0.25 deg).
    max_collective_step : largest collective change per update [rad] (default 2 deg).
    collective_limits : (min, max) collective [rad] a trim may use (default -10 to 40 deg); a target
        that needs more is reported as unreachable.

    Other
    -----
    contraction_plane_distance : distance [m] below the upper (single) rotor at which the tip
        vortex radius is reported as the wake contraction; None: the coaxial separation, or 0.2 R
        for a single rotor.
    backend : Biot-Savart backend name (``coaxrotor.fvm.backend``; "cpu").
    precision : arithmetic of the wake's Biot-Savart sums, "single" (default: float32 sums with the
        Vatistas core on the CPU's reciprocal-square-root estimates, 3.6 times as fast on the
        development machine; a sum's error is about 4e-6 of the largest velocity) or
        "double". The blade influence matrices stay in double precision, and the other cores run in
        double whatever this says. Chosen by comparison (docs/fvm.md, "Single precision"): on the
        default Harrington rotor 1 coaxial hover the system CP moves by 0.3 %, less than the
        double-precision run itself moves between its 21st and 30th revolution (0.7 %).
    keep_wake : store the final wake geometry in the result (default True).
    """

    azimuth_step: float = math.radians(10.0)
    wake_revolutions: float = 10.0
    free_wake_revolutions: float = 8.0
    far_wake_coarsening: int = 3
    n_panels: int = 16
    panel_spacing: str = "cosine"
    near_wake_extent: float = math.radians(30.0)
    trailed_filaments: int = 4
    near_wake: str = "prescribed"
    root_vortex: str = "centroid"
    core_model: str = "vatistas"
    core_age_offset: float = math.radians(30.0)
    initial_core_radius: float | None = None
    squire_coefficient: float = 6.5e-5
    blade_core_fraction: float = 0.25
    self_induction_correction: bool = True
    sector_symmetry: bool = False
    integrator: str = "pc2c"
    pc2b_constant: float = DEFAULT_PC2B_CONSTANT
    marching_frame: str = "rotating"
    min_revolutions: float | None = None
    max_revolutions: float = 40.0
    convergence_tolerance: float = 5e-3
    averaging_revolutions: int = 4
    circulation_iterations: int = 30
    circulation_tolerance: float = 1e-4
    circulation_relaxation: float = 1.0
    trim_tolerance: float = 3e-3
    trim_thrust_floor: float = 1.5e-5
    trim_torque_floor: float = 2e-6
    trim_start_revolution: float = 2.0
    trim_settle_revolutions: float = 1.0
    jacobian_step: float = math.radians(0.25)
    max_collective_step: float = math.radians(2.0)
    collective_limits: tuple[float, float] = (math.radians(-10.0), math.radians(40.0))
    contraction_plane_distance: float | None = None
    backend: str = "cpu"
    precision: str = "single"
    keep_wake: bool = True

    def __post_init__(self):
        step = in_range("azimuth_step", self.azimuth_step, math.radians(0.5), math.radians(30.0))
        n = max(1, round(2.0 * math.pi / step))
        object.__setattr__(self, "azimuth_step", 2.0 * math.pi / n)
        positive("wake_revolutions", self.wake_revolutions)
        in_range("free_wake_revolutions", self.free_wake_revolutions, 0.5, self.wake_revolutions)
        positive_int("far_wake_coarsening", self.far_wake_coarsening)
        positive_int("n_panels", self.n_panels)
        choice("panel_spacing", self.panel_spacing, PANEL_SPACINGS)
        in_range("near_wake_extent", self.near_wake_extent, 0.0, math.pi, low_open=True)
        positive_int("trailed_filaments", self.trailed_filaments)
        if self.trailed_filaments > self.n_panels:
            raise InputError("trailed_filaments", self.trailed_filaments, f"at most n_panels = {self.n_panels}")
        choice("near_wake", self.near_wake, NEAR_WAKE_MODELS)
        choice("root_vortex", self.root_vortex, ROOT_VORTEX_MODELS)
        check_core_model(self.core_model)
        non_negative("core_age_offset", self.core_age_offset)
        if self.initial_core_radius is not None:
            positive("initial_core_radius", self.initial_core_radius)
        elif self.core_age_offset <= 0.0:
            raise InputError("core_age_offset", self.core_age_offset, "> 0 when no initial_core_radius is given")
        non_negative("squire_coefficient", self.squire_coefficient)
        in_range("blade_core_fraction", self.blade_core_fraction, 0.0, 0.4, low_open=True)
        choice("integrator", self.integrator, INTEGRATORS)
        in_range("pc2b_constant", self.pc2b_constant, 0.0, 0.5, high_open=True)
        choice("marching_frame", self.marching_frame, MARCHING_FRAMES)
        if self.min_revolutions is not None:
            positive("min_revolutions", self.min_revolutions)
            in_range("max_revolutions", self.max_revolutions, self.min_revolutions, 10000.0)
        else:
            in_range("max_revolutions", self.max_revolutions, 1.0, 10000.0)
        positive("convergence_tolerance", self.convergence_tolerance)
        positive_int("averaging_revolutions", self.averaging_revolutions)
        positive_int("circulation_iterations", self.circulation_iterations)
        positive("circulation_tolerance", self.circulation_tolerance)
        in_range("circulation_relaxation", self.circulation_relaxation, 0.0, 2.0, low_open=True)
        positive("trim_tolerance", self.trim_tolerance)
        non_negative("trim_thrust_floor", self.trim_thrust_floor)
        non_negative("trim_torque_floor", self.trim_torque_floor)
        non_negative("trim_start_revolution", self.trim_start_revolution)
        positive("trim_settle_revolutions", self.trim_settle_revolutions)
        positive("jacobian_step", self.jacobian_step)
        positive("max_collective_step", self.max_collective_step)
        lo, hi = (finite_float("collective_limits", v) for v in self.collective_limits)
        if not lo < hi:
            raise InputError("collective_limits", self.collective_limits, "(min, max) with min < max [rad]")
        object.__setattr__(self, "collective_limits", (lo, hi))
        if self.contraction_plane_distance is not None:
            positive("contraction_plane_distance", self.contraction_plane_distance)
        choice("backend", self.backend, tuple(BACKENDS))
        choice("precision", self.precision, PRECISIONS)
        for name in ("self_induction_correction", "sector_symmetry", "keep_wake"):
            object.__setattr__(self, name, flag(name, getattr(self, name)))
        for name in ("far_wake_coarsening", "n_panels", "trailed_filaments", "averaging_revolutions",
                     "circulation_iterations"):  # whole numbers given as 4.0 (case files) are stored as int
            object.__setattr__(self, name, int(getattr(self, name)))

    @property
    def effective_min_revolutions(self) -> float:
        """``min_revolutions``, or when None the wake's flush-through time (``wake_revolutions`` +
        ``averaging_revolutions``), at most ``max_revolutions``."""
        if self.min_revolutions is not None:
            return float(self.min_revolutions)
        return float(min(self.max_revolutions, math.ceil(self.wake_revolutions) + self.averaging_revolutions))

    @property
    def steps_per_revolution(self) -> int:
        """Time steps per rotor revolution, 2 pi / ``azimuth_step`` rounded."""
        return round(2.0 * math.pi / self.azimuth_step)

    @classmethod
    def quick(cls, **changes) -> "FVMSettings":
        """Coarse settings for fast figures and tests, NOT converged: 15 deg steps, 6 revolutions
        of wake (4 free), 12 panels, 2 trailed filaments per blade (the default 4; see the
        convergence tables in docs/fvm.md: 2 filaments give about 20 % less thrust at fixed pitch
        on Harrington rotor 2), at least 3 revolutions (not the wake's flush-through time), the loads of the last
        revolution alone (not averaged), and the wake's sector symmetry (``sector_symmetry``: a quick
        run is mostly over before a full sum's round-off breaks the symmetry; the MTR's 2 x 5-bladed
        hover wake of Fig. 40 is periodic after 4 revolutions in 4.0 s instead of 12 in 15.6 s, CT
        0.7 % apart; docs/fvm.md, "Sector symmetry").

        Parameters
        ----------
        **changes
            Fields set over the coarse values.

        Returns
        -------
        FVMSettings
        """
        base = dict(
            trailed_filaments=2,
            azimuth_step=math.radians(15.0),
            wake_revolutions=6.0,
            free_wake_revolutions=4.0,
            far_wake_coarsening=2,
            n_panels=12,
            min_revolutions=3.0,
            max_revolutions=24.0,
            averaging_revolutions=1,
            convergence_tolerance=4e-3,
            trim_tolerance=5e-3,
            sector_symmetry=True,
        )
        base.update(changes)
        return cls(**base)

    def replace(self, **changes) -> "FVMSettings":
        """Return a copy with ``changes`` applied (validated as at construction).

        Parameters
        ----------
        **changes
            Field name -> new value (SI, radians).

        Returns
        -------
        FVMSettings
        """
        return replace(self, **changes)

    #: fields in radians; case files may give them in degrees with a ``_deg`` suffix
    ANGLE_FIELDS = ("azimuth_step", "near_wake_extent", "core_age_offset", "jacobian_step",
                    "max_collective_step", "collective_limits")

    @classmethod
    def from_mapping(cls, mapping, base: "FVMSettings | None" = None) -> "FVMSettings":
        """Return settings from a case-file table.

        Keys are the field names, angles either in radians (``azimuth_step``) or in degrees with a ``_deg``
        suffix (``azimuth_step_deg``); ``quick = true`` starts from :meth:`quick`. Unknown keys raise
        InputError naming them.

        Parameters
        ----------
        mapping : Mapping
            The ``[fvm]`` table (key -> value).
        base : FVMSettings, optional
            Settings the table's keys change (default: :meth:`quick` where ``quick = true``, else the
            defaults).

        Returns
        -------
        FVMSettings
        """
        from dataclasses import fields

        data = dict(mapping)
        quick = bool(data.pop("quick", False))
        names = {f.name for f in fields(cls)}
        out = {}
        for key, value in data.items():
            if key.endswith("_deg") and key[:-4] in cls.ANGLE_FIELDS:
                name = key[:-4]
                value = tuple(math.radians(v) for v in value) if name == "collective_limits" else math.radians(value)
            elif key in names:
                name = key
            else:
                raise InputError(key, value, "a field of FVMSettings (angles may carry a _deg suffix): "
                                 + ", ".join(sorted(names)))
            if name in out:
                raise InputError(key, value, f"{name} given once (radians or _deg, not both)")
            out[name] = tuple(value) if name == "collective_limits" else value
        start = base if base is not None else (cls.quick() if quick else cls())
        return replace(start, **out)
