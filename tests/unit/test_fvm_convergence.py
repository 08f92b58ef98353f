"""The free wake's convergence-study function (coaxrotor.fvm.convergence_study), on coarse settings."""

import math

import numpy as np
import pytest

from coaxrotor._validation import InputError
from coaxrotor.fvm import FVMSettings, convergence_study
from coaxrotor.fvm.convergence import (CASES, DEFAULT_LEVELS, averaging_study, format_table, periodicity_check,
                                     settings_for_level, window_stop)

COARSE = FVMSettings.quick(azimuth_step=math.radians(20.0), n_panels=8, wake_revolutions=3.0,
                           free_wake_revolutions=2.0, min_revolutions=2.0, max_revolutions=3.0)  # fmt: skip


def test_settings_for_level_units_and_coupled_lengths():
    base = FVMSettings()
    assert settings_for_level(base, "azimuth_step", 5.0).azimuth_step == pytest.approx(math.radians(5.0))
    st = settings_for_level(base, "free_wake_revolutions", 8.0)
    assert st.free_wake_revolutions == 8.0
    assert st.wake_revolutions - st.free_wake_revolutions == pytest.approx(base.wake_revolutions - base.free_wake_revolutions)
    st = settings_for_level(base, "far_wake_revolutions", 0.0)
    assert st.wake_revolutions == base.free_wake_revolutions
    assert settings_for_level(base, "trailed_filaments", 32).n_panels == 32
    assert settings_for_level(base, "core_model", "scully").core_model == "scully"
    with pytest.raises(InputError):
        settings_for_level(base, "not_a_field", 1)
    assert set(DEFAULT_LEVELS["trailed_filaments"]) == {1, 2, 4, 8}
    assert len(CASES) == 4


def test_study_prints_a_table_with_changes_to_the_next_level():
    lines = []
    rows = convergence_study("trailed_filaments", (1, 2), case="harrington-1-single", settings=COARSE,
                             printer=lines.append)  # fmt: skip
    assert len(rows) == 2
    assert rows[0]["dCT"] == pytest.approx(rows[1]["CT"] / rows[0]["CT"] - 1.0)
    assert math.isnan(rows[1]["dCT"])
    assert all(r["CT"] > 0 and r["CP"] > 0 for r in rows)
    table = [ln for ln in lines if ln.startswith("|")]
    assert len(table) == 4 and "dCT to next" in table[0]
    assert format_table("trailed_filaments", rows)[2].startswith("| 1 |")


def test_periodicity_check_runs_twice_as_long():
    out = periodicity_check("harrington-1-single", settings=COARSE, printer=None)
    a, b = out["rows"]
    assert b["revolutions"] >= 4 > a["revolutions"]
    assert math.isfinite(out["dCT"]) and math.isfinite(out["dCP"])


def test_window_stop_replays_the_solvers_rule():
    """The replayed stopping rule on made-up histories: a step change holds the run until two
    whole windows after it agree; a constant history stops at max(n_min, 2 A)."""
    flat = [np.full(30, 0.002), np.full(30, 0.0018)]
    assert window_stop(flat, 4, 5e-3, 3) == 8
    assert window_stop(flat, 1, 5e-3, 11) == 11
    step = [np.r_[np.full(10, 0.002), np.full(20, 0.0021)], np.full(30, 0.0018)]
    assert window_stop(step, 3, 5e-3, 3) == 6  # before the step: constant
    assert window_stop(step, 3, 5e-3, 12) == 16  # revolutions 11-13 against 14-16: the first pair after the step
    assert window_stop([np.linspace(0.002, 0.004, 30)], 2, 1e-3, 3) is None


def test_averaging_study_matches_a_solve_with_that_window():
    """One march replays each window: the stop and the loads equal those of solve_fvm run with that
    averaging window (same march, same rule)."""
    from coaxrotor.fvm import solve_fvm
    from coaxrotor.fvm.convergence import case_system

    st = COARSE.replace(min_revolutions=None, max_revolutions=10.0, convergence_tolerance=2e-2)
    coll = math.radians(6.0)
    rows = averaging_study((1, 2), "harrington-1-single", settings=st, collectives=coll, revolutions=10, printer=None)
    system, op, _ = case_system("harrington-1-single")
    for r in rows:
        sol = solve_fvm(system, op, coll, st.replace(averaging_revolutions=r["level"]))
        assert sol.converged and sol.n_iterations == r["stop"]
        assert np.mean(np.sum([x.CT_history[-r["level"]:] for x in sol.rotors], axis=0)) == pytest.approx(r["CT"], rel=1e-12)


def test_command_line_values_are_parsed_as_switches_numbers_or_text():
    from coaxrotor.fvm.convergence import conv_number

    assert conv_number("false") is False and conv_number("True") is True
    assert conv_number("4") == 4 and isinstance(conv_number("4"), int)
    assert conv_number("7.5") == 7.5 and conv_number("vatistas") == "vatistas"
    assert settings_for_level(FVMSettings(), "sector_symmetry", True).sector_symmetry is True
