"""The reproduce index lists a study's warnings, but not the compiler's note on its inlined IR
(a cold run, on an empty numba cache, compiles while the studies record warnings)."""

import warnings

from numba.core.errors import NumbaIRAssumptionWarning

from coaxrotor.reproduce import recording_warnings


def test_recording_keeps_study_warnings_and_drops_the_inlining_note():
    with recording_warnings() as caught:
        warnings.warn("variable '_blended_by_kind_typed__locals__x_2.1' is not in scope.\n\nThis warning came "
                      "from an internal pedantic check.", NumbaIRAssumptionWarning)
        warnings.warn("a table's Reynolds number range", UserWarning)
        warnings.warn("a table's Reynolds number range", UserWarning)  # ("always": both recorded)
    messages = [str(w.message) for w in caught]
    assert messages == ["a table's Reynolds number range"] * 2, messages


def test_recording_leaves_the_filters_as_they_were():
    before = list(warnings.filters)
    with recording_warnings():
        pass
    assert warnings.filters == before
