"""The documentation site builds with warnings as errors, its examples run, its generated pages hold
what the code says (the equation index, the case-file keys)."""

import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


@pytest.mark.skipif(shutil.which("mkdocs") is None and not any(
    (Path(p) / "mkdocs").exists() for p in sys.path), reason="mkdocs not installed (pip install '.[test]')")
def test_site_builds_strict_with_executed_examples(tmp_path):
    out = tmp_path / "site"
    # (no -q: it hides the warnings that --strict turns into a failure)
    proc = subprocess.run([sys.executable, "-m", "mkdocs", "build", "--strict", "-f", str(ROOT / "mkdocs.yml"),
                           "-d", str(out)], cwd=ROOT, capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
    assert "WARNING" not in proc.stderr, proc.stderr[-3000:]
    # the Sphinx-style roles of the docstrings are rendered as code spans, not as ":func:" text
    api = (out / "api" / "index.html").read_text()
    assert ":func:" not in api and ":class:" not in api and ":mod:" not in api
    pages = sorted(p.relative_to(out).as_posix() for p in out.rglob("index.html"))
    print(f"\n{len(pages)} pages, {(out / 'executed_examples.txt').read_text().strip()} executed examples")
    for page in ("equations/index.html", "case_files/index.html", "api/index.html", "validation/index.html",
                 "examples/index.html", "theory/index.html", "sweeps/index.html"):
        assert page in pages, page
    assert int((out / "executed_examples.txt").read_text()) >= 5
    eq = (out / "equations" / "index.html").read_text()
    assert "37 of 37 equations are cited by the code" in eq
    assert "coaxrotor.bemt.solver.solve_rotor" in eq or "bemt.solver" in eq
    keys = (out / "case_files" / "index.html").read_text()
    assert "rotor_speed_rpm" in keys and "preset" in keys
