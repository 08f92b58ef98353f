"""The paper's design figure set: files written atomically, index entries well formed."""

from pathlib import Path

import pytest

from coaxrotor.reproduce import design as studies


def _check(items, out: Path):
    for it in items:
        assert set(it) >= {"figure", "title", "caption", "png", "csv"}
        assert Path(it["png"]).is_file() and Path(it["png"]).stat().st_size > 1000
        text = Path(it["csv"]).read_text()
        assert text.startswith("# written by coaxrotor")
        assert not list(out.glob(".*.tmp"))


def test_harrington_figures(tmp_path):
    ctx = studies._Ctx(tmp_path, True)
    studies.harrington_study(ctx)
    assert [it["figure"] for it in ctx.items] == [f"Fig. {n}" for n in (23, 24, 26, 27, 25, 28, 29, 30)]
    _check(ctx.items, tmp_path)
    k_b, k_o, _, _ = ctx.notes["harrington_kappa"]
    assert k_o < k_b


@pytest.mark.slow
def test_reproduce_figures_full_set(tmp_path):
    items = studies.reproduce_figures(tmp_path, quick=True)
    figs = {it["figure"] for it in items}
    expected = {f"Fig. {n}" for n in list(range(23, 40)) + list(range(42, 54))} | {f"Opt. {n}" for n in range(1, 5)}
    assert figs == expected
    _check(items, tmp_path)
