"""Free-vortex wake solver: conventions, options, failures and outputs on a small rotor."""

import dataclasses
import math
import xml.etree.ElementTree as ET

import meshio
import numpy as np
import pytest

from coaxrotor import Blade, CoaxialRotor, OperatingPoint, Rotor
from coaxrotor._validation import InputError
from coaxrotor.fvm import FVMSettings, solve_fvm, trim_fvm
from coaxrotor.fvm.export import write_wake_series, write_wake_vtk
from coaxrotor.fvm.solver import RotorWakeProblem, _build

BLADE = Blade(radius=1.0, n_blades=2, chord=0.06, root_cutout=0.15)
OP = OperatingPoint(tip_speed=100.0)
FAST = FVMSettings.quick(
    azimuth_step=math.radians(20.0), n_panels=8, wake_revolutions=3.0, free_wake_revolutions=2.0,
    min_revolutions=2.0, max_revolutions=4.0,
)  # fmt: skip
THETA = math.radians(8.0)


@pytest.fixture(scope="module")
def hover_ccw():
    return solve_fvm(Rotor(BLADE, "counterclockwise"), OP, THETA, FAST)


def test_hover_solution_is_physical(hover_ccw):
    res = hover_ccw
    assert res.CT > 0 and res.CP > 0 and res.CQ == res.CP
    r = res.rotor
    assert np.all(r.inflow[1:-1] > 0)  # flow down through the disk
    assert np.all(np.isfinite(r.dCT_dr)) and np.all(r.dCT_dr > 0)
    assert r.CT == pytest.approx(res.CT)
    # the power exceeds the ideal induced power of momentum theory (FM < 1)
    assert 0.2 < res.figure_of_merit < 0.9
    # coefficient normalisation is one rotor's disk and tip speed
    assert res.reference_area == pytest.approx(math.pi)
    assert res.tip_speed == pytest.approx(100.0)
    assert res.normalisation.radius == pytest.approx(1.0)
    assert res.wake_contraction < 1.0


def test_results_are_frozen(hover_ccw):
    with pytest.raises(dataclasses.FrozenInstanceError):
        hover_ccw.CT = 1.0
    with pytest.raises(AttributeError):
        _ = hover_ccw.lower


def test_rotation_senses_are_mirror_images(hover_ccw):
    cw = solve_fvm(Rotor(BLADE, "clockwise"), OP, THETA, FAST)
    assert cw.CT == pytest.approx(hover_ccw.CT, rel=1e-6)
    assert cw.CQ == pytest.approx(hover_ccw.CQ, rel=1e-6)
    assert np.allclose(cw.rotor.inflow, hover_ccw.rotor.inflow, rtol=1e-5)
    # the wake turns the other way: mirrored y coordinates
    assert np.allclose(cw.wake.filaments[..., 1], -hover_ccw.wake.filaments[..., 1], atol=1e-6)


def test_coaxial_geometry_sets_phase_and_senses():
    co = CoaxialRotor(Rotor(BLADE, "clockwise"), Rotor(BLADE, "counterclockwise"), separation=0.2,
                      index_angle=math.radians(30.0))
    problem, _ = _build(co, OP, (THETA, THETA), FAST)
    assert problem.entries[1].hub_height == pytest.approx(-0.2)
    assert problem.blade_azimuth(0, 2) == pytest.approx(math.radians(30.0))  # lower reference blade
    # upper clockwise: azimuth decreases with time; lower counterclockwise: increases
    assert problem.blade_azimuth(1, 0) < problem.blade_azimuth(0, 0)
    assert problem.blade_azimuth(1, 2) > problem.blade_azimuth(0, 2)


def test_coaxial_lower_rotor_sees_the_upper_wake():
    co = CoaxialRotor(Rotor(BLADE, "clockwise"), Rotor(BLADE, "counterclockwise"), separation=0.2)
    res = solve_fvm(co, OP, (THETA, THETA), FAST)
    assert res.is_coaxial
    # same pitch: the lower rotor, in the upper slipstream, makes less thrust
    assert res.lower.CT < res.upper.CT
    assert res.CT == pytest.approx(res.upper.CT + res.lower.CT)
    assert 0.6 < res.wake_contraction < 1.0
    assert np.mean(res.lower.inflow) > np.mean(res.upper.inflow)


def test_axial_climb_reduces_thrust_and_raises_inflow(hover_ccw):
    climb = OperatingPoint(tip_speed=100.0, climb_speed=8.0)
    res = solve_fvm(Rotor(BLADE), climb, THETA, FAST)
    assert res.climb_ratio == pytest.approx(0.08)
    assert res.CT < hover_ccw.CT
    # the loaded outer blade adds induced inflow to the climb ratio (the inboard sections, at
    # -10 to -17 deg incidence on this untwisted blade, carry negative lift and see upwash)
    r = res.rotor
    assert np.all(r.inflow[r.r > 0.5] > 0.08)
    assert np.all(r.circulation[r.r < 0.2] < 0)


@pytest.mark.parametrize(
    "changes",
    [dict(trailed_filaments=3), dict(trailed_filaments=8), dict(integrator="pc2b"),
     dict(integrator="pc2b", marching_frame="inertial", pc2b_constant=1 / 16), dict(root_vortex="root"), dict(root_vortex="none"), dict(integrator="euler"),
     dict(core_model="lamb-oseen"), dict(wake_revolutions=2.0), dict(near_wake="free")],
)  # fmt: skip
def test_options_run(changes):
    res = solve_fvm(Rotor(BLADE), OP, THETA, FAST.replace(max_revolutions=2.0, **changes))
    assert np.isfinite(res.CT) and res.CT > 0


def test_single_rotor_trim_meets_the_target():
    res = trim_fvm(Rotor(BLADE), OP, 0.004, FAST.replace(max_revolutions=12.0), initial_collectives=math.radians(4.0))
    assert res.converged, res.message
    assert res.CT == pytest.approx(0.004, rel=1.5 * FAST.trim_tolerance)
    assert res.target_CT == 0.004 and res.n_trim_updates >= 1
    assert res.rotor.collective > math.radians(5.0)


def test_periodicity_compares_whole_averaging_windows():
    """With loads averaged over A revolutions, a plain solve compares the mean of the last A
    revolutions with the mean of the A before them: it cannot stop before 2 A revolutions, even
    with a tolerance every run meets."""
    for n_avg, first_stop in ((1, 2), (2, 4), (3, 6)):
        st = FAST.replace(averaging_revolutions=n_avg, min_revolutions=1.0, max_revolutions=8.0, convergence_tolerance=1.0)
        res = solve_fvm(Rotor(BLADE), OP, THETA, st)
        assert res.converged and res.n_iterations == first_stop, (n_avg, res.message)
        assert res.CT == pytest.approx(float(np.mean(res.rotor.CT_history[-n_avg:])), rel=2e-2)


def test_trim_converges_on_the_averaged_loads_it_reports():
    """The trim's residual is taken over the averaging window, and the window that meets it follows
    the last control update by more than the settling revolutions; the reported loads (the mean
    over that window) therefore meet the target as well."""
    st = FAST.replace(max_revolutions=16.0, averaging_revolutions=2)
    texts = []
    res = trim_fvm(Rotor(BLADE), OP, 0.004, st, initial_collectives=math.radians(4.0),
                   progress=lambda f, t: texts.append(t))
    assert res.converged, res.message
    assert any("over 2 revolutions" in t for t in texts)
    assert res.CT == pytest.approx(0.004, rel=2.0 * st.trim_tolerance)
    # the reported loads are the mean of the window that met the tolerance (2 to 4 revolutions)
    w = res.averaged_revolutions
    assert 2 <= w <= 4 and f"averaged over the last {w}" in res.message
    assert float(np.mean(res.rotor.CT_history[-w:])) == pytest.approx(0.004, rel=st.trim_tolerance)
    assert res.CT == pytest.approx(float(np.mean(res.rotor.CT_history[-w:])), rel=2e-2)


def test_unreachable_trim_is_reported_not_raised():
    st = FAST.replace(max_revolutions=8.0, collective_limits=(math.radians(-2.0), math.radians(6.0)))
    res = trim_fvm(Rotor(BLADE), OP, 0.02, st)
    assert not res.converged
    assert "not reachable" in res.message
    assert np.isfinite(res.CT) and np.isfinite(res.CP)


def test_full_trailed_sheet_runs():
    """trailed_filaments = n_panels (every trailing-edge node releases a filament, no near-wake
    trailer left) used to fail on an empty (0,) boundary array (issue 14)."""
    res = solve_fvm(Rotor(BLADE), OP, THETA, FAST.replace(max_revolutions=2.0, trailed_filaments=FAST.n_panels))
    assert np.isfinite(res.CT) and res.CT > 0


def test_divergence_detection_on_unstable_scheme():
    """A wake that blows up (here c = 0.45, far above the c = 1/8 stability limit of the psi
    difference) ends as 'wake diverged' with NaN loads, never with CT ~ 1e6 reported as periodic or
    'not periodic' with finite-looking loads (issue 14: a 1e-6 m Rankine core, Euler at 30 deg)."""
    st = FAST.replace(integrator="pc2b", marching_frame="rotating", pc2b_constant=0.45, min_revolutions=2.0,
                      max_revolutions=6.0)  # fmt: skip
    res = solve_fvm(Rotor(BLADE), OP, THETA, st)
    assert "diverged" in res.message and not res.converged and np.isnan(res.CT), res.message


def test_trim_guess_is_clipped_to_the_collective_limits():
    st = FAST.replace(max_revolutions=3.0)
    res = trim_fvm(Rotor(BLADE), OP, 0.5, st)
    lo, hi = st.collective_limits
    assert not res.converged
    assert lo <= res.rotor.collective <= hi


def test_minimum_revolutions_follow_the_wake_length():
    st = FVMSettings()
    assert st.min_revolutions is None
    assert st.effective_min_revolutions == math.ceil(st.wake_revolutions) + st.averaging_revolutions
    assert FVMSettings(wake_revolutions=14.0).effective_min_revolutions == 14.0 + st.averaging_revolutions
    assert FVMSettings(min_revolutions=3.0).effective_min_revolutions == 3.0
    assert FVMSettings(max_revolutions=5.0).effective_min_revolutions == 5.0


def test_progress_callback():
    calls = []
    solve_fvm(Rotor(BLADE), OP, THETA, FAST.replace(max_revolutions=2.0), progress=lambda f, t: calls.append((f, t)))
    assert calls and all(0.0 <= f <= 1.0 for f, _ in calls) and calls[-1][0] == 1.0


def test_input_validation():
    with pytest.raises(InputError):
        FVMSettings(azimuth_step=math.radians(45.0))
    with pytest.raises(InputError):
        FVMSettings(free_wake_revolutions=12.0, wake_revolutions=10.0)
    with pytest.raises(InputError):
        FVMSettings(core_model="gaussian")
    with pytest.raises(InputError):
        FVMSettings(trailed_filaments=40, n_panels=16)
    with pytest.raises(InputError):
        solve_fvm(Rotor(BLADE), OP, (THETA, THETA), FAST)
    co = CoaxialRotor(Rotor(BLADE, "clockwise"), Rotor(BLADE, "counterclockwise"), separation=0.2)
    with pytest.raises(InputError):
        solve_fvm(co, OP, THETA, FAST)
    with pytest.raises(InputError):
        trim_fvm(Rotor(BLADE), OP, -0.001, FAST)
    assert FVMSettings(azimuth_step=math.radians(7.0)).steps_per_revolution == 51


def test_vtk_output(tmp_path, hover_ccw):
    p = write_wake_vtk(hover_ccw.wake, tmp_path / "wake.vtp")
    piece = ET.parse(p).getroot().find("PolyData/Piece")
    n_lines = hover_ccw.wake.filaments.shape[0] + hover_ccw.wake.near_wake.shape[0] + hover_ccw.wake.blades.shape[0]
    assert int(piece.get("NumberOfLines")) == n_lines
    n_pts = int(piece.get("NumberOfPoints"))
    coords = np.array(piece.find("Points/DataArray").text.split(), dtype=float)
    assert coords.size == 3 * n_pts
    mesh = meshio.read(write_wake_vtk(hover_ccw.wake, tmp_path / "wake", "vtu"))
    assert mesh.points.shape == (n_pts, 3)
    assert set(mesh.point_data) == {"rotor", "kind", "wake_age", "free"}
    pvd = write_wake_series([hover_ccw.wake, hover_ccw.wake], tmp_path / "series")
    assert len(ET.parse(pvd).getroot().findall("Collection/DataSet")) == 2


def test_problem_exposes_the_marker_interface():
    problem, st = _build(Rotor(BLADE), OP, THETA, FAST)
    assert isinstance(problem, RotorWakeProblem)
    pos = problem.initial_positions()
    assert pos[0].shape == (problem.n_fl, problem.n_ages + 1, 3)
    b = problem.boundary(0)
    assert np.allclose(b[0], pos[0][:, 0])


def test_bemt_takes_the_contraction_from_the_fvm():
    from coaxrotor.fvm.coupling import bemt_with_fvm_contraction

    co = CoaxialRotor(Rotor(BLADE, "clockwise"), Rotor(BLADE, "counterclockwise"), separation=0.2,
                      wake_contraction=0.99)
    bemt, fvm = bemt_with_fvm_contraction(co, OP, 0.006, fvm_settings=FAST.replace(max_revolutions=8.0))
    assert 0.6 < fvm.wake_contraction < 0.95
    assert bemt.converged
    # the BEMT lower rotor sees the upper slipstream inside the FVM's contracted radius
    inside = bemt.lower.r < fvm.wake_contraction - 0.02
    outside = bemt.lower.r > fvm.wake_contraction + 0.02
    assert bemt.lower.incoming_inflow[inside].min() > bemt.lower.incoming_inflow[outside].max()


def test_settings_from_a_case_table():
    st = FVMSettings.from_mapping({"azimuth_step_deg": 5.0, "n_panels": 20, "collective_limits_deg": [-5, 30]})
    assert st.steps_per_revolution == 72 and st.n_panels == 20
    assert st.collective_limits == pytest.approx((math.radians(-5), math.radians(30)))
    assert FVMSettings.from_mapping({"quick": True}).azimuth_step == pytest.approx(math.radians(15))
    with pytest.raises(InputError):
        FVMSettings.from_mapping({"azimuth_stepp": 0.1})
    with pytest.raises(InputError):
        FVMSettings.from_mapping({"azimuth_step": 0.1, "azimuth_step_deg": 5.0})


def test_a_trim_stopped_by_the_revolution_limit_says_why():
    """A trim whose last window met the tolerance but followed an update too closely is not
    converged, and its message says so instead of quoting a residual below the tolerance alone."""
    st = FAST.replace(max_revolutions=3.0, min_revolutions=1.0, averaging_revolutions=3, trim_tolerance=0.5)
    res = trim_fvm(Rotor(BLADE), OP, 0.004, st, initial_collectives=math.radians(4.0))
    assert not res.converged
    assert "not converged after 3 revolutions" in res.message
    assert ("within the tolerance" in res.message) == (res.residual < st.trim_tolerance), res.message


def test_a_run_shorter_than_two_windows_reports_a_finite_change():
    """max_revolutions below two averaging windows: not converged, and the residual is the change
    between the shorter windows that fit (a number, not inf), with the reason in the message."""
    res = solve_fvm(Rotor(BLADE), OP, THETA, FAST.replace(averaging_revolutions=4, min_revolutions=1.0,
                                                          max_revolutions=3.0))  # fmt: skip
    assert not res.converged and math.isfinite(res.residual)
    assert "8 revolutions are needed" in res.message, res.message


def _coaxial(n_upper: int, n_lower: int) -> CoaxialRotor:
    up = Rotor(dataclasses.replace(BLADE, n_blades=n_upper), "counterclockwise")
    lo = Rotor(dataclasses.replace(BLADE, n_blades=n_lower), "clockwise")
    return CoaxialRotor(up, lo, separation=0.2)


@pytest.mark.parametrize("blades, sectors", [((2, 2), 2), ((4, 2), 2), ((3, 3), 3), ((3, 2), 1)])
def test_sector_images_map_every_line_onto_its_rotated_counterpart(blades, sectors):
    problem, _ = _build(_coaxial(*blades), OP, (THETA, THETA), FAST)
    t = problem.topology
    assert t.sector_count == sectors
    start = problem.initial_positions()[0][:, 0]  # trailing-edge release points of the filaments
    images = t.sector_images(0)
    assert images.sectors == sectors
    assert images.fundamental.size * sectors == t.n_fl
    for line in range(t.n_fl):
        angle = 2.0 * math.pi * images.rotation[line] / sectors
        c, s = math.cos(angle), math.sin(angle)
        x, y, z = start[images.fundamental[images.source[line]]]
        assert np.allclose(start[line], (c * x - s * y, s * x + c * y, z), atol=1e-12)


@pytest.mark.parametrize("near_wake", ["prescribed", "free"])
@pytest.mark.parametrize("blades", [(2, 2), (4, 2), (3, 2)])
def test_sector_symmetry_gives_the_velocities_of_the_full_sum(blades, near_wake):
    co = _coaxial(*blades)
    out = []
    for symmetric in (False, True):
        st = FAST.replace(sector_symmetry=symmetric, precision="double", near_wake=near_wake)
        problem, _ = _build(co, OP, (THETA, THETA), st)
        out.append(problem.derivative(problem.start_state(), accept=False).velocities)
    for full, sector in zip(*out):  # filaments, near wake
        scale = np.max(np.abs(full))
        assert np.max(np.abs(sector - full)) < 1e-10 * scale


def test_sector_symmetry_keeps_a_coaxial_run_and_is_a_switch():
    co = _coaxial(2, 2)
    settings = FAST.replace(precision="double")
    runs = [solve_fvm(co, OP, (THETA, THETA), settings.replace(sector_symmetry=s)) for s in (False, True)]
    assert runs[1].CT == pytest.approx(runs[0].CT, rel=1e-9)
    assert runs[1].CP == pytest.approx(runs[0].CP, rel=1e-9)
    assert np.allclose(runs[1].wake.filaments, runs[0].wake.filaments, rtol=0, atol=1e-9)
    with pytest.raises(InputError, match="sector_symmetry"):
        FVMSettings(sector_symmetry="no")
