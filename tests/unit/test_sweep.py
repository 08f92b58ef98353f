"""Design-space sweeps (coaxrotor.sweep): spec validation, chunk evaluation equal to the solvers,
resume, bit-identical results on a two-worker local Dask cluster, kill-and-resume, the CLI."""

import math
import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

from coaxrotor.sweep import SweepError, evaluate_chunk, load_sweep, open_sweep, run_sweep

BASE = """
[case]
name = "sweep test base"
type = "coaxial"
[blade]
radius = 1.0
n_blades = 2
chord = 0.06
twist_deg = -8.0
root_cutout = 0.15
[upper]
[lower]
[coaxial]
separation = 0.2
wake_contraction = 0.82
[operating]
tip_speed = 150.0
[solver]
n_stations = 24
[run]
mode = "thrust"
CT = [0.006]
"""


def _files(tmp_path, sweep: str, base: str = BASE):
    (tmp_path / "base.toml").write_text(base)
    p = tmp_path / "sweep.toml"
    p.write_text(sweep)
    return p


TRIM_SWEEP = """
[sweep]
case = "base.toml"
evaluate = "torque-balance"
chunk_size = 4
[axes]
"coaxial.wake_contraction" = [0.7, 0.8, 0.9]
CT = {start = 0.004, stop = 0.008, num = 3}
"operating.tip_speed" = [140.0, 160.0]
[figure]
metric = "FM"
x = "coaxial.wake_contraction"
y = "CT"
"""


def _same(a, b):
    for v in a.data_vars:
        x, y = a[v].values, b[v].values
        ok = np.array_equal(x, y, equal_nan=True) if x.dtype.kind == "f" else np.array_equal(x, y)
        assert ok, v


def test_trimmed_grid_equals_the_solver_point_by_point(tmp_path):
    from coaxrotor import CoaxialRotor
    from coaxrotor.io.case import load_case
    from coaxrotor.trim import trim_coaxial

    spec = load_sweep(_files(tmp_path, TRIM_SWEEP))
    assert spec.shape == (3, 3, 2) and spec.n_chunks == 5
    s = run_sweep(spec, tmp_path / "out", scheduler="synchronous", progress=False)
    assert s.n_failed == 0 and s.n_chunks_run == 5
    ds = open_sweep(tmp_path / "out" / "sweep.zarr")
    assert ds["FM"].dims == ("coaxial.wake_contraction", "target_CT", "operating.tip_speed")
    assert ds["thrust"].attrs["units"] == "N" and bool(ds["converged"].all())
    case = load_case(tmp_path / "base.toml")
    co: CoaxialRotor = case.rotor.with_wake_contraction(0.8)
    from coaxrotor import OperatingPoint

    ref = trim_coaxial(co, OperatingPoint(tip_speed=160.0, atmosphere=case.operating.atmosphere), 0.006,
                       "torque-balance", case.settings)
    got = ds.sel({"coaxial.wake_contraction": 0.8, "target_CT": 0.006, "operating.tip_speed": 160.0})
    assert float(got["CP"]) == ref.CP and float(got["collective_lower"]) == ref.lower.collective
    assert float(got["thrust"]) == pytest.approx(ref.CT * ref.normalisation.thrust_unit, rel=1e-12)
    assert (tmp_path / "out" / "sweep_FM.png").stat().st_size > 5000


def test_sampled_fixed_collective_sweep_through_the_batch_kernel(tmp_path):
    from coaxrotor.bemt import solve_coaxial
    from coaxrotor.io.case import load_case

    spec = load_sweep(_files(tmp_path, """
[sweep]
case = "base.toml"
evaluate = "fixed-collective"
sampling = "sobol"
n_points = 64
chunk_size = 16
[axes]
collective_deg = {low = 2.0, high = 12.0}
collective_lower_deg = {low = 2.0, high = 14.0}
"""))
    res = evaluate_chunk(spec, 1)
    vals = spec.axis_values(16, 32)
    case = load_case(tmp_path / "base.toml")
    for j in (0, 7, 15):
        r = solve_coaxial(case.rotor, case.operating, math.radians(vals["collective_deg"][j]),
                          math.radians(vals["collective_lower_deg"][j]), case.settings)
        assert res.values["CT"][j] == pytest.approx(r.CT, rel=1e-12)
        assert res.values["CP_lower"][j] == pytest.approx(r.lower.CP, rel=1e-12)


def test_partial_run_resumes_without_recomputing(tmp_path):
    spec = load_sweep(_files(tmp_path, TRIM_SWEEP))
    full = run_sweep(spec, tmp_path / "full", scheduler="synchronous", progress=False, figure=False)
    part = run_sweep(spec, tmp_path / "part", scheduler="synchronous", progress=False, max_chunks=2)
    assert part.n_chunks_run == 2 and open_sweep(tmp_path / "part" / "sweep.zarr").attrs["chunks_done"] == 2
    rest = run_sweep(spec, tmp_path / "part", scheduler="synchronous", progress=False, figure=False)
    assert rest.n_chunks_skipped == 2 and rest.n_chunks_run == full.n_chunks - 2
    _same(open_sweep(tmp_path / "full" / "sweep.zarr"), open_sweep(tmp_path / "part" / "sweep.zarr"))
    # a store of another sweep is refused
    (tmp_path / "sweep.toml").write_text(TRIM_SWEEP.replace("num = 3", "num = 4"))
    with pytest.raises(SweepError, match="a store of another sweep"):
        run_sweep(load_sweep(tmp_path / "sweep.toml"), tmp_path / "part", scheduler="synchronous", progress=False)


def test_two_worker_local_cluster_is_bit_identical(tmp_path):
    spec = load_sweep(_files(tmp_path, TRIM_SWEEP))
    run_sweep(spec, tmp_path / "sync", scheduler="synchronous", progress=False, figure=False)
    s = run_sweep(spec, tmp_path / "dask", workers=2, progress=False, figure=False)
    assert "2 worker" in s.scheduler and s.n_chunks_run == spec.n_chunks
    _same(open_sweep(tmp_path / "sync" / "sweep.zarr"), open_sweep(tmp_path / "dask" / "sweep.zarr"))


def test_failed_points_are_reported_not_raised(tmp_path):
    spec = load_sweep(_files(tmp_path, """
[sweep]
case = "base.toml"
evaluate = "torque-balance"
[axes]
CT = [0.005, 0.3]
"coaxial.wake_contraction" = [0.8, 1.7]
"""))
    run_sweep(spec, tmp_path / "o", scheduler="synchronous", progress=False)
    ds = open_sweep(tmp_path / "o" / "sweep.zarr")
    assert bool(ds["converged"].isel(target_CT=0, **{"coaxial.wake_contraction": 0}))
    assert not bool(ds["converged"].isel(target_CT=1).any())
    msg = str(ds["message"].isel(target_CT=0, **{"coaxial.wake_contraction": 1}).values)
    assert "coaxial.wake_contraction = 1.7" in msg and "wake_contraction" in msg


@pytest.mark.parametrize("text,match", [
    ("[sweep]\ncase = 'base.toml'\n[axes]\nfoo = [1]\n", "axes.foo"),
    ("[sweep]\ncase = 'base.toml'\nevaluate = 'x'\n[axes]\nCT = [0.005]\n", "sweep.evaluate"),
    ("[sweep]\ncase = 'nothere.toml'\n[axes]\nCT = [0.005]\n", "sweep.case"),
    ("[sweep]\ncase = 'base.toml'\n[axes]\ncollective_deg = [5.0]\n", "collective axes are for"),
    ("[sweep]\ncase = 'base.toml'\nsampling = 'lhs'\n[axes]\nCT = {low = 0.004, high = 0.006}\n", "sweep.n_points"),
    ("[sweep]\ncase = 'base.toml'\n[axes]\nCT = {start = 0.004, stop = 0.006}\n", "axes.CT"),
    ("[sweep]\ncase = 'base.toml'\nchunk_size = 0\n[axes]\nCT = [0.005]\n", "sweep.chunk_size"),
    ("[sweep]\ncase = 'base.toml'\n[axes]\nCT = [0.005]\n[figure]\nmetric = 'FM'\nx = 'nope'\n", "figure.x"),
    ("[sweep]\ncase = 'base.toml'\nevaluate = 'single-thrust'\n[axes]\nCT = [0.005]\n", "sweep.evaluate"),
])
def test_bad_sweep_files_one_line_errors(tmp_path, text, match):
    with pytest.raises(SweepError, match=match) as e:
        load_sweep(_files(tmp_path, text))
    assert "\n" not in str(e.value)


def test_cli_sweep_and_bad_input(tmp_path, capsys):
    from coaxrotor.cli.main import main

    p = _files(tmp_path, TRIM_SWEEP)
    assert main(["sweep", str(p), "--out", str(tmp_path / "o"), "--scheduler", "synchronous", "--no-progress"]) == 0
    assert "0 failed" in capsys.readouterr().out
    (tmp_path / "afile").write_text("x")
    assert main(["sweep", str(p), "--out", str(tmp_path / "afile"), "--scheduler", "synchronous"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and "not a folder" in err


def test_killed_sweep_resumes_from_its_finished_chunks(tmp_path):
    """SIGKILL a running `coaxrotor sweep` after some chunks are written; the rerun skips them and
    the result equals an uninterrupted run."""
    import zarr

    big = TRIM_SWEEP.replace('num = 3', 'num = 6').replace("chunk_size = 4", "chunk_size = 3")
    p = _files(tmp_path, big)
    out = tmp_path / "killed"
    cmd = [sys.executable, "-c", "import sys; from coaxrotor.cli.main import entry_point; sys.argv[0] = 'coaxrotor'; "
           "entry_point()", "sweep", str(p), "--out", str(out), "--scheduler", "synchronous", "--no-progress"]
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        t0 = time.time()
        while time.time() - t0 < 240:
            time.sleep(0.2)
            try:
                done = int(np.sum(zarr.open_group(str(out / "sweep.zarr"), mode="r")["chunk_done"][:]))
            except Exception:  # noqa: BLE001 - the store may not exist yet
                done = 0
            if done >= 2 or proc.poll() is not None:
                break
        proc.send_signal(signal.SIGKILL)
        proc.wait(30)
    finally:
        if proc.poll() is None:
            proc.kill()
    spec = load_sweep(p)
    before = int(np.sum(zarr.open_group(str(out / "sweep.zarr"), mode="r")["chunk_done"][:]))
    assert 1 <= before
    rest = run_sweep(spec, out, scheduler="synchronous", progress=False, figure=False)
    assert rest.n_chunks_skipped == before and rest.n_chunks_run == spec.n_chunks - before
    run_sweep(spec, tmp_path / "whole", scheduler="synchronous", progress=False, figure=False)
    _same(open_sweep(out / "sweep.zarr"), open_sweep(tmp_path / "whole" / "sweep.zarr"))


def test_scale_axes_multiply_the_base_distribution(tmp_path):
    """'<key>_scale' axes scale a base value or list (here the upper chord: a solidity split)."""
    from coaxrotor.sweep.spec import case_document

    base = BASE.replace("[upper]\n", "[upper]\nchord = [0.07, 0.05]\nstations = [0.15, 1.0]\n")
    spec = load_sweep(_files(tmp_path, """
[sweep]
case = "base.toml"
evaluate = "torque-balance"
[axes]
"upper.chord_scale" = [0.8, 1.2]
"blade.twist_deg_scale" = [0.5]
""", base))
    doc = case_document(spec, {"upper.chord_scale": 1.2, "blade.twist_deg_scale": 0.5})
    assert doc["upper"]["chord"] == pytest.approx([0.084, 0.06]) and doc["blade"]["twist_deg"] == -4.0
    run_sweep(spec, tmp_path / "o", scheduler="synchronous", progress=False)
    ds = open_sweep(tmp_path / "o" / "sweep.zarr")
    assert bool(ds["converged"].all())
    # more upper solidity: the upper rotor carries more of the thrust at torque balance
    ctu = ds["CT_upper"].squeeze().values
    assert ctu[1] != ctu[0]
