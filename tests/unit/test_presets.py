"""The one registry of named BEMT physics presets (coaxrotor.bemt.presets) and its users."""

import pytest

from coaxrotor import BEMTSettings, InputError, bemt_preset
from coaxrotor.bemt import presets as P
from coaxrotor.cases import harrington as H
from coaxrotor.io.case import TEMPLATE, CaseError, load_case
from coaxrotor.propeller import models as M
from coaxrotor.propeller.models import PAIR_OPTIONS, PropellerPhysics

# the settings harrington.bemt_settings and PropellerPhysics built before the registry (literal values)
PAPER = BEMTSettings()
BEST = BEMTSettings(form="general", swirl=True, upper_inflow="lower-induced")
PROPELLER = BEMTSettings(form="general", swirl=True, tip_loss="prandtl-sine", root_loss="prandtl-sine", n_stations=50)
PROPELLER_PAPER = BEMTSettings(n_stations=50)
PAIR = {"lower_inflow": "developed", "upper_inflow": "lower-induced", "lower_swirl": "slipstream"}


def test_each_preset_constructs_and_is_described():
    assert set(P.PRESETS) >= {"paper", "best-physics", "propeller", "propeller-paper", "contra-rotating"}
    table = P.describe_presets()
    for name, p in P.PRESETS.items():
        assert p.name == name and p.description and "\n" not in p.description
        assert isinstance(bemt_preset(name), BEMTSettings)
        assert name in table and name in TEMPLATE
        hash(p)  # frozen and hashable


def test_presets_are_what_harrington_and_propellers_used():
    assert bemt_preset("paper") == PAPER == H.bemt_settings("paper")
    assert bemt_preset("best-physics") == BEST == H.bemt_settings("best")
    assert H.bemt_settings("best", n_stations=40) == BEMTSettings(form="general", swirl=True,
                                                                   upper_inflow="lower-induced", n_stations=40)
    assert bemt_preset("propeller") == PROPELLER == PropellerPhysics().bemt_settings()
    assert bemt_preset("propeller-paper") == PROPELLER_PAPER == PropellerPhysics.fidelity("paper").bemt_settings()
    assert dict(PAIR_OPTIONS) == PAIR
    assert bemt_preset("contra-rotating") == BEMTSettings(**(PROPELLER.__dict__ | PAIR)) \
        == PropellerPhysics().bemt_settings(**PAIR_OPTIONS)
    assert PropellerPhysics.fidelity("paper").bemt_settings(**PAIR_OPTIONS) == BEMTSettings(n_stations=50, **PAIR)
    assert PropellerPhysics.fidelity("best") == PropellerPhysics()
    assert PropellerPhysics.fidelity("paper") == PropellerPhysics(form="small-angle", swirl=False, tip_loss="prandtl",
                                                                  hub_loss="none")


def test_fidelities_are_defined_once():
    assert H.FIDELITIES is P.FIDELITIES and M.FIDELITIES is P.FIDELITIES
    assert M.PAIR_OPTIONS is P.PAIR_OPTIONS
    assert P.fidelity_preset("best") == "best-physics" and P.fidelity_preset("best", "propeller") == "propeller"
    with pytest.raises(InputError, match="fidelity"):
        P.fidelity_preset("best-ever")
    with pytest.raises(TypeError):
        PAIR_OPTIONS["lower_inflow"] = "same-radius"  # read-only


def test_unknown_preset_and_bad_override():
    with pytest.raises(InputError) as e:
        bemt_preset("fast")
    assert e.value.field == "preset"
    msg = str(e.value)
    assert "'fast'" in msg and all(repr(n) in msg for n in P.PRESETS)
    with pytest.raises(InputError, match="form"):
        bemt_preset("paper", form="exact")
    with pytest.raises(InputError, match="swirl"):
        bemt_preset("best-physics", form="small-angle")  # swirl needs the general form
    with pytest.raises(InputError, match="override.*'n_station'"):
        bemt_preset("paper", n_station=20)
    assert bemt_preset("best-physics", n_stations=30).n_stations == 30


def test_propeller_physics_from_preset():
    assert PropellerPhysics.from_preset("propeller") == PropellerPhysics()
    assert PropellerPhysics.from_preset("paper").n_stations == 100
    assert PropellerPhysics.from_preset("propeller", transition="free").transition == "free"
    with pytest.raises(InputError, match="lower_inflow"):
        PropellerPhysics.from_preset("contra-rotating")


CASE = """
[case]
type = "single"
[blade]
radius = 2.0
n_blades = 2
chord = 0.1
[operating]
tip_speed = 100.0
[run]
CT = 0.004
"""


def test_case_file_preset_with_override(tmp_path):
    path = tmp_path / "c.toml"
    path.write_text(CASE)
    assert load_case(path).settings == PAPER
    path.write_text(CASE + '[solver]\npreset = "best-physics"\nn_stations = 40\n')
    assert load_case(path).settings == bemt_preset("best-physics", n_stations=40)
    assert load_case(path, preset="propeller").settings == bemt_preset("propeller", n_stations=40)
    path.write_text(CASE + '[solver]\npreset = "best"\n')
    with pytest.raises(CaseError) as e:
        load_case(path)
    msg = str(e.value)
    assert "solver.preset = 'best'" in msg and "'best-physics'" in msg and len(msg.splitlines()) == 1
