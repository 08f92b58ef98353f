"""Vectorised sweeps: many coaxial (or single-rotor) BEMT solutions at fixed collectives in one
compiled, multi-threaded call (numba ``prange`` over operating points).

One bad point never stops a sweep: each point carries its own flags (``converged``, counts of
stations in the windmill/brake states). The batch solver implements the paper's one-way coupling
(``upper_inflow="isolated"``); use :func:`coaxrotor.bemt.solve_coaxial` for the mutual model.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numba
import numpy as np
from numba import njit, prange

from ._validation import InputError, finite_array, in_range
from .bemt import kernels as K
from .bemt.solver import BEMTSettings, prepare_coaxial
from .metrics import figure_of_merit_coleman
from .operating import Atmosphere
from .results import FM_MARGIN


@njit(cache=True, error_model="numpy")
def _coaxial_batch_point(
    p,
    tip_speed, climb_ratio, coll_u, coll_l,
    ru, dru, sigu, twu, chu, kindu, paru, nbu, rootu,
    rl, drl, sigl, twl, chl, kindl, parl, nbl, rootl,
    blob, density, viscosity, sound, rc, variant, form, tip, root, swirl, high_thrust, carry_swirl, separation,
    tol, max_iter, totals, outu, outl, th_u, lam_u, th_l, lam_in_l, vt_in_l, w, src, zeros_u, cold, idx, inside,
    bru, brl,
):
    """Point ``p`` of :func:`_coaxial_batch_kernel`: one coaxial pass (``kernels.coaxial_small_angle``
    or ``kernels.coaxial_general``, the compiled call :func:`coaxrotor.bemt.solver.solve_coaxial`
    makes, so a batch point equals that solve bit for bit) and the totals row ``totals[p]``, in the
    caller's workspace (``outu`` .. ``inside``: the arrays that call writes, allocated once per chunk
    of points; ``bru``, ``brl`` the rotors' table brackets at this point's tip speed, or no
    columns). A function of its own: inlined into the parallel loop's body, the station kernels
    were rounded differently (in the last bits)."""
    nu = ru.size
    nl = rl.size
    # a literal False, deliberately (bemt.kernels, 'Runtime flags'): the batch's passes get a version
    # of their own with the derivative rows compiled out (5 % of a batch point), at the price of
    # compiling the station solves once more in a process that runs a batch (the sweep engine)
    no_derivatives = False
    for j in range(nu):
        th_u[j] = coll_u[p] + twu[j]
        lam_u[j] = climb_ratio[p]
    for j in range(nl):
        th_l[j] = coll_l[p] + twl[j]
    if form == K.FORM_SMALL_ANGLE:
        K.coaxial_small_angle(ru, dru, sigu, th_u, lam_u, chu, nbu, rootu, kindu, paru, blob, tip_speed[p], cold, lam_u, 0.0,
                              rl, drl, sigl, th_l, chl, nbl, rootl, kindl, parl, blob, tip_speed[p], cold, lam_u, 0.0, tip, root,
                              density, viscosity, sound, climb_ratio[p], 1.0, rc, variant, separation, tol, max_iter,
                              outu, outl, lam_in_l, vt_in_l, idx, w, inside, src, no_derivatives, bru, brl)
    else:
        K.coaxial_general(ru, dru, sigu, th_u, lam_u, chu, nbu, rootu, kindu, paru, blob, tip_speed[p], cold, lam_u, 0.0,
                          rl, drl, sigl, th_l, chl, nbl, rootl, kindl, parl, blob, tip_speed[p], cold, lam_u, 0.0, tip, root,
                          swirl != 0, high_thrust, carry_swirl, density, viscosity, sound, climb_ratio[p], 1.0, rc,
                          variant, separation, tol, max_iter, zeros_u, outu, outl, lam_in_l, vt_in_l, idx, w,
                          inside, src, no_derivatives)
    # totals and station counts of each rotor (the same midpoint sums as the single solves)
    ctu, cqu, cp0u, _, _, _, brake_u, bad_u, _ = K.summarize_rotor(outu, dru)
    ctl, cql, cp0l, _, _, _, brake_l, bad_l, _ = K.summarize_rotor(outl, drl)
    bad = float(bad_u + bad_l)
    brake = float(brake_u + brake_l)
    totals[p, 0] = ctu
    totals[p, 1] = cqu
    totals[p, 2] = cp0u
    totals[p, 3] = ctl
    totals[p, 4] = cql
    totals[p, 5] = cp0l
    totals[p, 6] = bad
    totals[p, 7] = brake


BATCH_CHUNK = 64  # points per workspace (an allocation per chunk, not per point: 12% of a point's time)


@njit(cache=True, parallel=True)
def _coaxial_batch_kernel(
    tip_speed, climb_ratio, coll_u, coll_l,
    ru, dru, sigu, twu, chu, kindu, paru, nbu, rootu,
    rl, drl, sigl, twl, chl, kindl, parl, nbl, rootl,
    blob, density, viscosity, sound, rc, variant, form, tip, root, swirl, high_thrust, carry_swirl, separation,
    tol, max_iter, totals,
):
    """Every point of a coaxial batch in parallel (numba ``prange`` over chunks of
    :data:`BATCH_CHUNK` points, each chunk with its own workspace), each point by
    :func:`_coaxial_batch_point`."""
    n = tip_speed.size
    n_chunks = (n + BATCH_CHUNK - 1) // BATCH_CHUNK
    nu = ru.size
    nl = rl.size
    tables = False
    for j in range(nu):
        tables = tables or kindu[j] != 0
    for j in range(nl):
        tables = tables or kindl[j] != 0
    for c in prange(n_chunks):
        # what a point writes: both rotors' station rows, pitch and inflow, the slipstream at the lower rotor
        outu = np.empty((K.N_OUT, nu))
        outl = np.empty((K.N_OUT, nl))
        th_u = np.empty(nu)
        lam_u = np.empty(nu)
        zeros_u = np.zeros(nu)  # no swirl arriving at the upper rotor (read, never written)
        th_l = np.empty(nl)
        lam_in_l = np.empty(nl)
        vt_in_l = np.empty(nl)
        w = np.empty(nl)
        src = np.empty(nl)
        idx = np.empty(nl, dtype=np.int64)
        inside = np.empty(nl, dtype=np.bool_)
        cold = np.empty((K.N_OUT, 0))  # no previous solution: the stations start from Eq. 15
        # the small-angle form's table brackets, found once per tip speed (not once per point)
        bru = np.empty((K.N_BRACKET, nu if tables and form == K.FORM_SMALL_ANGLE else 0))
        brl = np.empty((K.N_BRACKET, nl if tables and form == K.FORM_SMALL_ANGLE else 0))
        bracket_speed = math.nan
        for p in range(c * BATCH_CHUNK, min(n, (c + 1) * BATCH_CHUNK)):
            if bru.shape[1] > 0 and tip_speed[p] != bracket_speed:
                K.station_brackets(ru, chu, kindu, paru, blob, tip_speed[p], density, viscosity, sound, bru)
                K.station_brackets(rl, chl, kindl, parl, blob, tip_speed[p], density, viscosity, sound, brl)
                bracket_speed = tip_speed[p]
            _coaxial_batch_point(p, tip_speed, climb_ratio, coll_u, coll_l, ru, dru, sigu, twu, chu, kindu, paru, nbu,
                                 rootu, rl, drl, sigl, twl, chl, kindl, parl, nbl, rootl, blob, density, viscosity,
                                 sound, rc, variant, form, tip, root, swirl, high_thrust, carry_swirl, separation, tol,
                                 max_iter, totals, outu, outl, th_u, lam_u, th_l, lam_in_l, vt_in_l, w, src, zeros_u,
                                 cold, idx, inside, bru, brl)


@dataclass(frozen=True)
class CoaxialBatchResult:
    """Totals of a batch of coaxial solutions (coefficients on one rotor's disk area and tip speed).

    Returned by :func:`batch_coaxial`; one entry per operating point.

    Attributes
    ----------
    tip_speed : numpy.ndarray
        Tip speed Omega R [m/s].
    climb_ratio : numpy.ndarray
        Climb inflow ratio lambda_inf [-].
    collective_upper, collective_lower : numpy.ndarray
        Collective pitch of the upper and lower rotor [rad].
    CT_upper, CQ_upper, CP_profile_upper : numpy.ndarray
        Upper rotor's thrust, torque (= power) and profile power coefficients [-] (Eqs. 16-17).
    CT_lower, CQ_lower, CP_profile_lower : numpy.ndarray
        The same for the lower rotor [-].
    converged : numpy.ndarray of bool
        All stations converged and no energy created (negative induced power of the pair, or a
        hover figure of merit above 1), as :func:`coaxrotor.bemt.solve_coaxial` checks.
    n_brake_stations : numpy.ndarray of int
        Stations of both rotors in the turbulent-wake/brake state.
    message : str
        "converged", or what went wrong at how many points.
    """

    tip_speed: np.ndarray
    climb_ratio: np.ndarray
    collective_upper: np.ndarray
    collective_lower: np.ndarray
    CT_upper: np.ndarray
    CQ_upper: np.ndarray
    CP_profile_upper: np.ndarray
    CT_lower: np.ndarray
    CQ_lower: np.ndarray
    CP_profile_lower: np.ndarray
    converged: np.ndarray  # all stations converged and no energy created (as solve_coaxial)
    n_brake_stations: np.ndarray
    message: str

    @property
    def CT(self):
        """Total thrust coefficient CT_upper + CT_lower per point [-]."""
        return self.CT_upper + self.CT_lower

    @property
    def CP(self):
        """Total power coefficient CQ_upper + CQ_lower per point [-] (CP = CQ)."""
        return self.CQ_upper + self.CQ_lower

    def to_xarray(self):
        """The batch as an ``xarray.Dataset`` (requires xarray).

        Returns
        -------
        xarray.Dataset
            Every field but ``message``, plus ``CT`` and ``CP``, on the dimension ``point``; units in the
            variables' attributes.
        """
        import xarray as xr

        dims = ("point",)
        data = {name: (dims, getattr(self, name)) for name in (
            "tip_speed", "climb_ratio", "collective_upper", "collective_lower", "CT_upper", "CQ_upper",
            "CP_profile_upper", "CT_lower", "CQ_lower", "CP_profile_lower", "converged", "n_brake_stations")}
        ds = xr.Dataset(data)
        ds["CT"] = (dims, self.CT)
        ds["CP"] = (dims, self.CP)
        ds.attrs["normalisation"] = "one rotor's disk area and tip speed; CP = CQ"
        ds["collective_upper"].attrs["units"] = "rad"
        ds["collective_lower"].attrs["units"] = "rad"
        ds["tip_speed"].attrs["units"] = "m/s"
        return ds


def _shared_sections(prep):
    """One section blob for both rotors (the lower rotor's table offsets rebased), made once per
    prepared coaxial."""
    cached = prep.__dict__.get("_batch_sections")
    if cached is None:
        from .airfoils.base import KIND_TABLE, P_TAB_OFFSET

        up, lo = prep.upper, prep.lower
        blob = np.concatenate([up.blob, lo.blob])
        parl = lo.params.copy()
        parl[lo.kinds == KIND_TABLE, P_TAB_OFFSET] += up.blob.size
        # read-only like the prepared rotors' arrays: the station kernels are specialised on the
        # arrays' flags, and writable ones here would compile a second copy of every station kernel
        blob.setflags(write=False)
        parl.setflags(write=False)
        cached = (blob, parl)
        object.__setattr__(prep, "_batch_sections", cached)
    return cached


POINTS_PER_THREAD = 128


def _run_batch_kernel(ts, cr, cu, cl, prep, blob, parl, settings, atmosphere, totals):
    up, lo = prep.upper, prep.lower
    form, tip, root, swirl, variant, high_thrust, carry_swirl = settings._codes
    _coaxial_batch_kernel(
        ts, cr, cu, cl,
        up.r, up.dr, up.sigma, up.twist, up.chord, up.kinds, up.params, float(up.n_blades), up.root_cutout,
        lo.r, lo.dr, lo.sigma, lo.twist, lo.chord, lo.kinds, parl, float(lo.n_blades), lo.root_cutout,
        blob, atmosphere.density, atmosphere.viscosity, atmosphere.speed_of_sound, prep.coaxial.wake_contraction,
        variant, form, tip, root, swirl, high_thrust, carry_swirl, prep.coaxial.separation / prep.coaxial.radius,
        settings.tolerance, settings.max_iterations, totals,
    )


def batch_coaxial(coaxial, tip_speed, climb_ratio, collective_upper, collective_lower,
                  settings: BEMTSettings = BEMTSettings(), atmosphere: Atmosphere = Atmosphere()) -> CoaxialBatchResult:
    """Coaxial BEMT at many operating points at once (one compiled, multi-threaded call).

    The paper's one-way coupling (``settings.upper_inflow="isolated"``, Eqs. 18-19) at fixed
    collectives; no trim. The operating-point arrays broadcast together.

    Parameters
    ----------
    coaxial : CoaxialRotor or PreparedCoaxial
        The coaxial rotor.
    tip_speed : array_like
        Tip speed Omega R [m/s], positive.
    climb_ratio : array_like
        Climb inflow ratio lambda_inf [-].
    collective_upper, collective_lower : array_like
        Collective pitch of each rotor [rad], |collective| <= pi/2.
    settings : BEMTSettings, optional
        Solver settings; ``upper_inflow`` must be ``"isolated"``.
    atmosphere : Atmosphere, optional
        Air density, viscosity and speed of sound.

    Returns
    -------
    CoaxialBatchResult
        Totals and flags per point (a bad point never stops the batch).

    Raises
    ------
    InputError
        For non-finite inputs, a tip speed <= 0, a collective beyond pi/2 or another upper-inflow
        model.
    """
    if settings.upper_inflow != "isolated":
        raise InputError("settings.upper_inflow", settings.upper_inflow,
                         "'isolated' for batch solves (use solve_coaxial for the mutual model)")
    ts, cr, cu, cl = np.broadcast_arrays(*(finite_array(n, np.atleast_1d(v)) for n, v in (
        ("tip_speed", tip_speed), ("climb_ratio", climb_ratio), ("collective_upper", collective_upper),
        ("collective_lower", collective_lower))))
    if np.any(ts <= 0):
        raise InputError("tip_speed", tip_speed, "positive tip speeds")
    # the ranges solve_coaxial accepts (one message per field, naming the first bad point)
    for name, arr in (("collective_upper", cu), ("collective_lower", cl)):
        bad = np.flatnonzero(np.abs(arr) > 0.5 * math.pi)
        if bad.size:
            in_range(f"{name}[{int(bad[0])}]", float(arr.ravel()[bad[0]]), -0.5 * math.pi, 0.5 * math.pi)
    # always fresh, writable, contiguous float64 arrays: the compiled kernel is specialised on the
    # arrays' flags, and a broadcast view or a caller's read-only array would compile another one
    ts, cr, cu, cl = (np.array(a, dtype=np.float64, order="C", copy=True).reshape(-1) for a in (ts, cr, cu, cl))
    prep = prepare_coaxial(coaxial, settings)
    blob, parl = _shared_sections(prep)
    totals = np.zeros((ts.size, 8))
    # threads only where a batch is large enough to pay their start and join (an OpenMP team's
    # fixed cost is 0.05 ms on an idle machine but 5-10 ms on a loaded one; a point costs about
    # 0.07 ms at 100 stations per rotor)
    n_threads = numba.get_num_threads()
    use = max(1, min(n_threads, ts.size // POINTS_PER_THREAD))
    if use != n_threads:
        numba.set_num_threads(use)
    try:
        _run_batch_kernel(ts, cr, cu, cl, prep, blob, parl, settings, atmosphere, totals)
    finally:
        if use != n_threads:
            numba.set_num_threads(n_threads)
    stations_ok = totals[:, 6] == 0
    # as solve_coaxial: a pair whose induced power is negative creates energy (results.energy_check)
    cp = totals[:, 1] + totals[:, 4]
    induced = cp - totals[:, 2] - totals[:, 5] - (totals[:, 0] + totals[:, 3]) * cr
    created = induced < -1e-9 * np.maximum(np.abs(totals[:, 1]) + np.abs(totals[:, 4]), 1e-12)
    cw = totals[:, 0] + totals[:, 3]
    with np.errstate(all="ignore"):
        fm = np.where((cw > 0) & (cp > 0), figure_of_merit_coleman(cw, cp), 0.0)
    created |= (cr == 0.0) & (fm > 1.0 + FM_MARGIN)
    ok = stations_ok & ~created
    n_bad = int(np.sum(~stations_ok))
    parts = []
    if n_bad:
        parts.append(f"{n_bad} of {ts.size} point(s) had unconverged stations")
    if np.any(created):
        parts.append(f"{int(np.sum(created))} of {ts.size} point(s) create energy (negative induced power of the "
                     f"pair, or a hover figure of merit above 1; not converged)")
    msg = "; ".join(parts) if parts else "converged"
    return CoaxialBatchResult(ts, cr, cu, cl, totals[:, 0], totals[:, 1], totals[:, 2], totals[:, 3],
                              totals[:, 4], totals[:, 5], ok, totals[:, 7].astype(int), msg)
