"""The free wake's convergence-study function (coaxrotor.fvm.convergence_study), on coarse settings."""

import math

import pytest

from coaxrotor._validation import InputError
from coaxrotor.fvm import FVMSettings, convergence_study
from coaxrotor.fvm.convergence import CASES, DEFAULT_LEVELS, format_table, periodicity_check, settings_for_level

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
