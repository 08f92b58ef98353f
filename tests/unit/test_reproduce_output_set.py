"""`reproduce` writes its outputs as one set (coaxrotor.io.writers.OutputSet): staged in a hidden
folder, moved into place together with run.json last; an interrupted run leaves the previous set.

The studies are replaced by small stand-ins (each writes one figure's PNG and CSV), so these tests
check the writing, not the physics (tests/cli/test_cli.py runs the real BEMT studies)."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import pytest

import coaxrotor.reproduce as R

STEPS = ("table_1", "figs_4_5", "figs_6_7_20_21_22", "fig_8", "stall_sweep", "validation_table")


def _stand_ins(monkeypatch, fail_at=None, label="first"):
    def make(name):
        def step(rep, settings=None):
            if name == fail_at:
                raise KeyboardInterrupt
            (rep.out / f"{name}.png").write_bytes(b"png " + label.encode())
            (rep.out / f"{name}.csv").write_text(f"x\n{label}\n")
            rep.add(R.Item(name, name, "caption", png=f"{name}.png", csv=f"{name}.csv"))
        return step

    for name in STEPS:
        monkeypatch.setattr(R, name, make(name))


def _listing(folder):
    return sorted(p.name for p in folder.iterdir())


def test_the_outputs_are_one_set_with_a_manifest(tmp_path, monkeypatch):
    _stand_ins(monkeypatch)
    out = tmp_path / "rep"
    rep = R.reproduce(out, include_extras=False)
    names = sorted([f"{s}.{e}" for s in STEPS for e in ("png", "csv")] + ["index.md", "index.html"])
    assert _listing(out) == sorted(names + ["run.json"])  # no staging folder or temporary left
    man = json.loads((out / "run.json").read_text())
    assert man["command"] == "reproduce" and man["complete"] and man["quick"] is True
    assert [f["name"] for f in man["files"]] == names
    assert rep.out == out and len(rep.items) == len(STEPS)
    assert "figs_4_5.png" in (out / "index.html").read_text()


def test_an_interrupted_run_leaves_the_previous_set(tmp_path, monkeypatch):
    out = tmp_path / "rep"
    _stand_ins(monkeypatch)
    R.reproduce(out, include_extras=False)
    before = {n: (out / n).read_bytes() for n in _listing(out)}
    _stand_ins(monkeypatch, fail_at="stall_sweep", label="second")
    with pytest.raises(KeyboardInterrupt):
        R.reproduce(out, include_extras=False)
    assert {n: (out / n).read_bytes() for n in _listing(out)} == before  # nothing of the second run


def test_an_interrupted_first_run_leaves_no_folder(tmp_path, monkeypatch):
    _stand_ins(monkeypatch, fail_at="figs_4_5")
    with pytest.raises(KeyboardInterrupt):
        R.reproduce(tmp_path / "rep", include_extras=False)
    assert not (tmp_path / "rep").exists()


def test_the_staging_folder_of_a_killed_run_is_removed(tmp_path, monkeypatch):
    dead = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"], capture_output=True,
                          text=True, check=True)
    pid = int(dead.stdout)  # a process that has ended
    out = tmp_path / "rep"
    left = out / f".reproduce.{pid}-abc123.staging"
    left.mkdir(parents=True)
    (left / "fig04.png").write_bytes(b"half a run")
    mine = out / f".reproduce.{os.getpid()}-live0000.staging"  # a running process's: kept
    mine.mkdir()
    _stand_ins(monkeypatch)
    R.reproduce(out, include_extras=False)
    assert not left.exists() and mine.exists()
    assert "fig04.png" not in _listing(out)


def _group_stand_ins(monkeypatch, fail_in=None):
    """Stand-ins for STUDIES: the free wake by parts (as reproduce runs it in two processes), the
    others whole; each entry's caption records the process that wrote it."""
    from coaxrotor.reproduce import fvm

    parts_all = [name for name, _ in fvm.PARTS]

    def entry(out, stem):
        if stem == fail_in:
            raise ValueError(f"{stem} failed")
        (out / f"{stem}.png").write_bytes(b"png")
        (out / f"{stem}.csv").write_text("x\n1\n")
        return dict(figure=stem, title=stem, caption=str(os.getpid()), png=str(out / f"{stem}.png"),
                    csv=str(out / f"{stem}.csv"))

    def free_wake(out, quick=True, progress=None, parts=None):
        chosen = [p for p in parts_all if parts is None or p in parts]
        items = []
        for p in chosen:
            items.append(entry(out, "fvm " + p))
            if progress:
                progress(p)
        return items

    monkeypatch.setattr(R, "STUDIES", (("free-vortex wake", free_wake),
                                       ("optimum design", lambda out, quick=True: [entry(out, "design")]),
                                       ("propellers", lambda out, quick=True: [entry(out, "propellers")])))
    monkeypatch.setattr(R, "_beside_possible", lambda: True)
    return parts_all


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="the studies run beside in a forked process on Linux")
def test_studies_run_beside_the_free_wake_and_merge_in_index_order(tmp_path, monkeypatch):
    _stand_ins(monkeypatch)
    parts = _group_stand_ins(monkeypatch)
    lines = []
    rep = R.reproduce(tmp_path / "rep", include_extras=True, progress=lines.append)
    keys = [it.key for it in rep.items]
    fvm_keys = ["fvm " + p for p in parts]
    assert keys == list(STEPS) + fvm_keys + ["design", "propellers"]  # the index order of one process
    by_key = {it.key: it.caption for it in rep.items}
    here = str(os.getpid())
    beside = {k for k, pid in by_key.items() if pid not in ("caption", here)}
    assert beside == {"fvm " + p for p in R.FVM_PARTS_BESIDE} | {"design"}  # written by the forked process
    assert any(ln.startswith("optimum design: done") for ln in lines)  # its progress reached the caller
    names = _listing(tmp_path / "rep")
    assert "run.json" in names and all(f"{k}.png" in names for k in fvm_keys + ["design", "propellers"])


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="the studies run beside in a forked process on Linux")
def test_a_failure_beside_the_free_wake_is_raised_and_writes_nothing(tmp_path, monkeypatch):
    _stand_ins(monkeypatch)
    _group_stand_ins(monkeypatch, fail_in="design")
    with pytest.raises(ValueError, match="design failed"):
        R.reproduce(tmp_path / "rep", include_extras=True)
    assert not (tmp_path / "rep").exists()
